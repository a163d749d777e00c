"""The unoptimised paper LSTM of `train_baseline` at several epoch counts.

    python benchmarks/baseline_epochs.py [--epochs 10 20 100] [--out benchmarks/baseline_epochs.csv]

Trains `train_baseline.config` as the stage does (params.yaml `train`, `seed`; the windows of
data/windows: run `dvc repro window` first) once per epoch count, with `train.patience` as set
(null: fixed epochs, the model keeps the last weights), and writes one row per count: val and
test one-step MSE (normalised, the paper's scale), best epoch, train seconds and torch threads.
It picks no default: `train.epochs` (10) is set by the pipeline's cost, and this says what more
epochs would buy.
"""

import argparse
import os
from pathlib import Path

import pandas as pd
import torch

from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import load_windows
from auvid.evaluation.onestep import split_scores
from auvid.models.lstm import LSTMFamily
from auvid.models.network import LSTMConfig
from auvid.models.training import train_settings, train_with_bar
from auvid.params import load_params


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--epochs", type=int, nargs="+", default=[10, 20, 100])
    parser.add_argument("--out", default="benchmarks/baseline_epochs.csv")
    args = parser.parse_args()
    params = load_params()
    cfg = params.train_baseline
    config = LSTMConfig(*cfg.config)
    splits = {s: load_windows(Path("data/windows") / f"{s}.npz") for s in ("train", "val", "test")}
    scaler = MinMaxScaler.load("data/windows/scaler.json")
    family = LSTMFamily.fit(splits["train"], scaler, params.prepare.dt, config.time_step)
    rows = []
    for epochs in args.epochs:
        settings = train_settings(params, epochs=epochs)
        result = train_with_bar(family, config, splits, settings, f"baseline {epochs} epochs")
        scores = split_scores(result.model, family, splits)
        rows.append(
            {
                "configuration": config.label,
                "epochs": epochs,
                "best_epoch": result.best_epoch,
                "val_mse": scores["val_mse"],
                "test_mse": scores["test_mse"],
                "train_seconds": round(result.seconds, 1),
                "torch_threads": torch.get_num_threads(),
                "device": settings.device,
            }
        )
        print(
            f"{epochs} epochs: val MSE {scores['val_mse']:.3g}, test MSE "
            f"{scores['test_mse']:.3g}, {result.seconds:.0f} s",
            flush=True,
        )
    pd.DataFrame(rows).to_csv(args.out, index=False)
    print(f"-> {args.out} (OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS', 'unset')})")


if __name__ == "__main__":
    main()
