"""The headline numbers of the families trained from random weights, over training seeds.

    python benchmarks/seed_spread.py [--seeds 2022 1 2] [--out benchmarks/seed_spread.csv]

The hybrid (params.yaml `hybrid`) and the optimized paper LSTM (the configuration of
reports/search/best.json, trained as the search trains it: `train`) are trained with each seed
on the windows the pipeline built (run `dvc repro` first) and scored as `evaluate` scores them
on the test trajectory: the position error after 10 s (the longest `common.horizons`) against
the recorded states and the truth, M^H at that horizon against the truth, and the one-step test
MSE. One torch thread (OMP_NUM_THREADS overrides), so that it can run beside other work. Writes
OUT (a row per family and seed) and prints each family's mean, standard deviation and range.
"""

import argparse
import json
import os
from pathlib import Path

import pandas as pd
import torch

from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import load_windows
from auvid.evaluation.score import load_inputs, score
from auvid.models.checkpoint import residual_base
from auvid.models.hybrid import HybridFamily, hybrid_config
from auvid.models.lstm import LSTMFamily
from auvid.models.network import LSTMConfig
from auvid.models.training import predictor, rows_read, train_settings, train_with_bar
from auvid.params import load_params


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[2022, 1, 2])
    parser.add_argument("--out", default="benchmarks/seed_spread.csv")
    args = parser.parse_args()
    torch.set_num_threads(int(os.environ.get("OMP_NUM_THREADS") or 1))
    params = load_params()
    best = LSTMConfig(**json.loads(Path("reports/search/best.json").read_text())["configuration"])
    hybrid = hybrid_config(params.hybrid.config)
    windows, tables, truths = load_inputs("data/windows", "data/prepared")  # val and test
    splits = {"train": load_windows("data/windows/train.npz"), **windows}
    scaler, dt = MinMaxScaler.load("data/windows/scaler.json"), params.prepare.dt
    horizon, rows = max(params.common.horizons), []
    base = residual_base(params.hybrid.residual, "models/graybox.pt")
    options = HybridFamily.options(params, base)
    for seed in args.seeds:
        for name, config in (("hybrid", hybrid), ("optimized", best)):
            if name == "hybrid":
                family = HybridFamily.fit(
                    splits["train"],
                    scaler,
                    dt,
                    config.time_step,
                    **options,
                )
                overrides = {"epochs": params.hybrid.epochs, "patience": params.hybrid.patience}
            else:
                family, overrides = LSTMFamily(scaler, dt), {}
            settings = train_settings(params, seed=seed, **overrides)
            result = train_with_bar(family, config, splits, settings, f"{name} seed {seed}")
            one_step, multi, *_ = score(
                name,
                predictor(result.model, family),
                rows_read(result.model, family, splits["train"]["inputs"].shape[1]),
                windows,
                tables,
                scaler,
                [horizon],
                truths,
            )
            at = {(r["target"]): r for r in multi if r["split"] == "test"}
            rows.append(
                {"family": name, "seed": seed, "configuration": config.label}
                | {"test_mse": one_step["test_mse"], "train_seconds": round(result.seconds, 1)}
                | {"position_error_m_recorded": at["recorded"]["position_error_m"]}
                | {"position_error_m_truth": at["truth"]["position_error_m"]}
                | {"m_h_truth": at["truth"]["m_h"], "horizon": horizon}
            )
            print(
                f"{name} seed {seed}: {rows[-1]['position_error_m_truth']:.3f} m after {horizon} "
                f"steps (truth), {result.seconds:.0f} s",
                flush=True,
            )
    table = pd.DataFrame(rows)
    table.to_csv(args.out, index=False)
    columns = ["position_error_m_recorded", "position_error_m_truth", "m_h_truth", "test_mse"]
    print(table.groupby("family")[columns].agg(["mean", "std", "min", "max"]).T.to_string())


if __name__ == "__main__":
    main()
