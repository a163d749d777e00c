"""Train the "unoptimised" LSTM of Table 5 and score it beside the reference predictors.

Reads params.yaml (seed, train, train_baseline, search.space for a `random` configuration;
simulate.noise and prepare.source for the noise floor), WINDOWS_DIR/{train,val,test}.npz and
SCALER. Writes MODEL (models/baseline.pt: state dict, configuration, scaler), OUT_DIR
(reports/train_baseline/): metrics.json and loss.csv (epoch, train_loss, val_loss); and one
MLflow run in the project store.
"""

import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd
from tqdm import tqdm

from auvid.errors import run_stage
from auvid.metrics import noise_floor_mse, summarize
from auvid.model import LSTMConfig, random_config
from auvid.outputs import staged_file, write_json
from auvid.params import load_params
from auvid.reference import reference_metrics
from auvid.scaling import MinMaxScaler
from auvid.tracking import log_epochs, mlflow_run
from auvid.training import TrainSettings, predict_windows, save_checkpoint, train_model
from auvid.windowing import TARGET_NAMES, load_windows


def main(
    windows_dir: str, scaler_path: str, model_path: str, out_dir: str, params_path="params.yaml"
) -> None:
    params = load_params(params_path)
    cfg, train = params.train_baseline, params.train
    if cfg.config == "random":
        config = random_config(params.search.space.model_dump(), np.random.default_rng(params.seed))
    else:
        config = LSTMConfig(*cfg.config)
    splits = {
        name: load_windows(Path(windows_dir) / f"{name}.npz") for name in ("train", "val", "test")
    }
    scaler = MinMaxScaler.load(scaler_path)
    span = scaler.select(TARGET_NAMES).span
    settings = TrainSettings(
        train.epochs, train.learning_rate, train.patience, params.seed, train.device
    )

    with tqdm(total=settings.epochs, desc=f"train_baseline {config.label}", unit="epoch") as bar:

        def progress(epoch: int, train_loss: float, val_loss: float) -> None:
            bar.set_postfix(train=f"{train_loss:.3g}", val=f"{val_loss:.3g}")
            bar.update()

        result = train_model(config, splits["train"], splits["val"], settings, progress)

    metrics = {}
    for split in ("val", "test"):
        predictions = predict_windows(result.model, splits[split])
        metrics |= summarize(split, predictions, splits[split]["targets"], span)
    metrics |= reference_metrics(splits, config.time_step, cfg.ridge_alpha, span)
    if params.prepare.source == "simulated":
        metrics["noise_floor_mse"] = noise_floor_mse(params.simulate.noise.model_dump(), span)
        metrics["val_mse_over_noise_floor"] = metrics["val_mse"] / metrics["noise_floor_mse"]
    metrics |= {"train_seconds": result.seconds, "best_epoch": result.best_epoch}

    with staged_file(model_path) as tmp:
        save_checkpoint(tmp, result.model, scaler)
    losses = {"train_loss": result.train_loss, "val_loss": result.val_loss}
    epochs = pd.DataFrame({"epoch": range(1, len(result.train_loss) + 1), **losses})
    with staged_file(Path(out_dir) / "loss.csv") as tmp:
        epochs.to_csv(tmp, index=False)
    write_json(Path(out_dir) / "metrics.json", metrics)

    with mlflow_run("train_baseline", tags={"stage": "train_baseline"}) as run:
        import mlflow

        mlflow.log_params(config.as_dict() | train.model_dump() | {"seed": params.seed})
        log_epochs(run.info.run_id, losses)
        mlflow.log_metrics(metrics)
        mlflow.log_artifact(model_path)
    print(
        f"train_baseline {config.label}: val MSE {metrics['val_mse']:.3g} (zero change "
        f"{metrics['val_mse_zero_change']:.3g}, linear {metrics['val_mse_linear']:.3g}), "
        f"test MSE {metrics['test_mse']:.3g}, {result.seconds:.0f} s -> {model_path}"
    )


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    for name in ["windows_dir", "scaler", "model", "out_dir"]:
        parser.add_argument(name)
    args = parser.parse_args()
    sys.exit(run_stage(main, args.windows_dir, args.scaler, args.model, args.out_dir))
