"""`hybrid.rollout_steps` picked on the validation split, with the windows the pipeline built.

    python benchmarks/hybrid_rollout_steps.py [--steps 1 5 10]
        [--out benchmarks/hybrid_rollout_steps]

For each K it trains the hybrid as `train_hybrid` does (params.yaml `hybrid`, `train`, `seed`;
the configuration of reports/search/best.json when `hybrid.config: search`; run
`dvc repro train_hybrid` first) with `hybrid.rollout_steps` = K, and scores it as `evaluate`
does (`evaluation.score`: one-step MSE, and open-loop rollouts of `common.horizons` steps from
every window end that leaves room for the longest) on the validation split, the windows of the
identification log after the first `window.n_train`, and on the test trajectory.

The choice is made on validation only: the K with the smallest validation position error after
the longest horizon (against the recorded states, the figure `evaluate` puts in metrics.json for
the test trajectory); the test figures are written beside it, for the README, and decide
nothing. Writes OUT.csv (one row per K, split, target and horizon: the multi-step errors, the
split's one-step MSE, epochs run, best epoch, train seconds) and OUT.json (the rule, the
validation figure per K, the choice).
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
from auvid.models.training import predictor, rows_read, train_settings, train_with_bar
from auvid.params import load_params


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, nargs="+", default=[1, 5, 10])
    parser.add_argument("--out", default="benchmarks/hybrid_rollout_steps")
    args = parser.parse_args()
    torch.set_num_threads(int(os.environ.get("OMP_NUM_THREADS") or 1))
    params = load_params()
    cfg = params.hybrid
    config = hybrid_config(cfg.config)
    windows, tables, truths = load_inputs("data/windows", "data/prepared")  # val and test
    splits = {"train": load_windows("data/windows/train.npz"), **windows}
    scaler = MinMaxScaler.load("data/windows/scaler.json")
    options = HybridFamily.options(
        params, residual_base(params.hybrid.residual, "models/graybox.pt")
    )
    settings = train_settings(params, epochs=cfg.epochs, patience=cfg.patience)
    horizons, rows = params.common.horizons, []
    for steps in args.steps:
        options["rollout_steps"] = steps
        family = HybridFamily.fit(
            splits["train"], scaler, params.prepare.dt, config.time_step, **options
        )
        result = train_with_bar(family, config, splits, settings, f"hybrid K={steps}")
        predict = predictor(result.model, family)
        read = rows_read(result.model, family, splits["train"]["inputs"].shape[1])
        one_step, multi, *_ = score(
            f"hybrid_k{steps}", predict, read, windows, tables, scaler, horizons, truths
        )
        for row in multi:
            rows.append(
                {
                    "rollout_steps": steps,
                    "epochs_run": len(result.val_loss),
                    "best_epoch": result.best_epoch,
                    "train_seconds": round(result.seconds, 1),
                    "one_step_mse": one_step[f"{row['split']}_mse"],
                }
                | row
            )
        print(
            f"K={steps}: {len(result.val_loss)} epochs (best {result.best_epoch}), "
            f"{result.seconds:.0f} s; val MSE {one_step['val_mse']:.3g}; position error after "
            f"{horizons[-1]} steps: "
            + ", ".join(
                f"{r['split']} {r['target']} {r['position_error_m']:.3f} m"
                for r in rows
                if r["rollout_steps"] == steps and r["horizon"] == horizons[-1]
            ),
            flush=True,
        )
    table = pd.DataFrame(rows)
    table.to_csv(f"{args.out}.csv", index=False)
    pick = table[
        (table["split"] == "val")
        & (table["target"] == "recorded")
        & (table["horizon"] == max(horizons))
    ].set_index("rollout_steps")["position_error_m"]
    choice = int(pick.idxmin())
    summary = {
        "rule": (
            f"smallest validation position error after {max(horizons)} steps, against the "
            "recorded states (split val: the windows after the first window.n_train)"
        ),
        "configuration": config.label,
        "val_position_error_m": {str(k): float(v) for k, v in pick.items()},
        "chosen": choice,
        "params_yaml_when_run": cfg.rollout_steps,
        "command": "python benchmarks/hybrid_rollout_steps.py --steps "
        + " ".join(map(str, args.steps)),
    }
    Path(f"{args.out}.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(f"chosen on validation: rollout_steps = {choice} -> {args.out}.csv, {args.out}.json")


if __name__ == "__main__":
    main()
