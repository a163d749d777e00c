"""Train the physics-structured `hybrid` model (README "Model families").

Reads params.yaml (seed, train, hybrid, common.ridge_alpha for its base, prepare.dt),
WINDOWS_DIR/{train,val,test}.npz, SCALER, SEARCH_BEST (reports/search/best.json: the
configuration when `hybrid.config: search`) and GRAYBOX (models/graybox.pt: the base when
`hybrid.residual: graybox`). Writes MODEL (models/hybrid.pt: weights,
configuration, the fitted family, scaler), OUT_DIR (reports/train_hybrid/): details.json
(one-step val and test errors on the 12 normalised changes, train seconds, best epoch),
metrics.json (a few of them, MSEs x 1e6) and
loss.csv (epoch, train_loss, val_loss in the family's own units); and one MLflow run.
"""

import json
from dataclasses import asdict
from pathlib import Path

import pandas as pd

from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import load_windows
from auvid.errors import stage_cli
from auvid.evaluation.metrics import headline
from auvid.evaluation.onestep import split_scores
from auvid.models.checkpoint import residual_base, save_checkpoint
from auvid.models.hybrid import HybridFamily, hybrid_config
from auvid.models.training import train_settings, train_with_bar
from auvid.outputs import staged_files
from auvid.params import load_params
from auvid.tracking import log_training


def main(
    windows_dir: str,
    scaler_path: str,
    search_best: str,
    graybox_path: str,
    model_path: str,
    out_dir: str,
    params_path: str = "params.yaml",
) -> None:
    params = load_params(params_path)
    cfg = params.hybrid
    config = hybrid_config(cfg.config, search_best)
    splits = {s: load_windows(Path(windows_dir) / f"{s}.npz") for s in ("train", "val", "test")}
    scaler = MinMaxScaler.load(scaler_path)
    options = HybridFamily.options(params, residual_base(cfg.residual, graybox_path))
    family = HybridFamily.fit(
        splits["train"],
        scaler,
        params.prepare.dt,
        config.time_step,
        **options,
    )
    settings = train_settings(params, epochs=cfg.epochs, patience=cfg.patience)

    result = train_with_bar(family, config, splits, settings, f"train_hybrid {config.label}")

    metrics = split_scores(result.model, family, splits)
    metrics |= {"train_seconds": result.seconds, "best_epoch": result.best_epoch}

    losses = {"train_loss": result.train_loss, "val_loss": result.val_loss}
    epochs = pd.DataFrame({"epoch": range(1, len(result.train_loss) + 1), **losses})
    run_params = config.as_dict() | cfg.model_dump() | asdict(settings) | {"family": "hybrid"}
    names = ["loss.csv", "details.json", "metrics.json"]
    outputs = [model_path, *(Path(out_dir) / name for name in names)]
    headline_keys = ["val_mse", "test_mse", "best_epoch", "train_seconds"]
    with staged_files(*outputs) as (model_file, loss_file, details_file, metrics_file):
        save_checkpoint(model_file, result.model, family)
        epochs.to_csv(loss_file, index=False)
        details_file.write_text(json.dumps(metrics, indent=2) + "\n")
        metrics_file.write_text(json.dumps(headline(metrics, headline_keys), indent=2) + "\n")
        tags = {"stage": "train_hybrid"}
        log_training(
            "train_hybrid", run_params, losses, metrics, [model_file], result.span, tags=tags
        )
    print(
        f"train_hybrid {config.label}: val MSE {metrics['val_mse']:.3g}, test MSE "
        f"{metrics['test_mse']:.3g}, best epoch {result.best_epoch}, {result.seconds:.0f} s "
        f"-> {model_path}"
    )


if __name__ == "__main__":
    stage_cli(main, __doc__, "windows_dir", "scaler", "search_best", "graybox", "model", "out_dir")
