"""Train the "unoptimised" LSTM of Table 5 and score it beside the reference predictors.

Reads params.yaml (seed, train, train_baseline, common.ridge_alpha for the linear reference;
simulate.noise and prepare.source for the noise floor), WINDOWS_DIR/{train,val,test}.npz and
SCALER. Writes MODEL (models/baseline.pt: state dict, configuration, scaler), OUT_DIR
(reports/train_baseline/): details.json (every score), metrics.json (a few headline numbers,
MSEs x 1e6) and loss.csv (epoch, train_loss, val_loss); and one
MLflow run in the project store.
"""

import json
from pathlib import Path

import pandas as pd

from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import TARGET_NAMES, load_windows
from auvid.errors import stage_cli
from auvid.evaluation.metrics import headline, noise_floor_mse
from auvid.evaluation.onestep import reference_metrics, split_scores
from auvid.models.checkpoint import save_checkpoint
from auvid.models.lstm import LSTMFamily
from auvid.models.network import LSTMConfig
from auvid.models.training import train_settings, train_with_bar
from auvid.outputs import staged_files
from auvid.params import load_params
from auvid.tracking import log_training


def main(
    windows_dir: str, scaler_path: str, model_path: str, out_dir: str, params_path="params.yaml"
) -> None:
    params = load_params(params_path)
    cfg, train = params.train_baseline, params.train
    config = LSTMConfig(*cfg.config)
    splits = {
        name: load_windows(Path(windows_dir) / f"{name}.npz") for name in ("train", "val", "test")
    }
    scaler = MinMaxScaler.load(scaler_path)
    span = scaler.select(TARGET_NAMES).span
    settings = train_settings(params)
    family = LSTMFamily.fit(splits["train"], scaler, params.prepare.dt, config.time_step)

    result = train_with_bar(family, config, splits, settings, f"train_baseline {config.label}")

    metrics = split_scores(result.model, family, splits)
    metrics |= reference_metrics(splits, config.time_step, params.common.ridge_alpha, span)
    if params.prepare.source == "simulated":
        metrics["noise_floor_mse"] = noise_floor_mse(params.simulate.noise.model_dump(), span)
        metrics["val_mse_over_noise_floor"] = metrics["val_mse"] / metrics["noise_floor_mse"]
    metrics |= {"train_seconds": result.seconds, "best_epoch": result.best_epoch}

    losses = {"train_loss": result.train_loss, "val_loss": result.val_loss}
    epochs = pd.DataFrame({"epoch": range(1, len(result.train_loss) + 1), **losses})
    run_params = config.as_dict() | train.model_dump() | {"seed": params.seed}
    names = ["loss.csv", "details.json", "metrics.json"]
    outputs = [model_path, *(Path(out_dir) / name for name in names)]
    headline_keys = ["val_mse", "test_mse", "val_mse_linear", "noise_floor_mse", "train_seconds"]
    with staged_files(*outputs) as (model_file, loss_file, details_file, metrics_file):
        save_checkpoint(model_file, result.model, family)  # all of them, only if MLflow succeeds
        epochs.to_csv(loss_file, index=False)
        details_file.write_text(json.dumps(metrics, indent=2) + "\n")
        metrics_file.write_text(json.dumps(headline(metrics, headline_keys), indent=2) + "\n")
        log_training(
            "train_baseline",
            run_params,
            losses,
            metrics,
            [model_file],
            result.span,
            tags={"stage": "train_baseline"},
        )
    print(
        f"train_baseline {config.label}: val MSE {metrics['val_mse']:.3g} (zero change "
        f"{metrics['val_mse_zero_change']:.3g}, linear {metrics['val_mse_linear']:.3g}), "
        f"test MSE {metrics['test_mse']:.3g}, {result.seconds:.0f} s -> {model_path}"
    )


if __name__ == "__main__":
    stage_cli(main, __doc__, "windows_dir", "scaler", "model", "out_dir")
