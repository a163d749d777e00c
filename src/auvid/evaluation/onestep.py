"""One-step scores of a trained model and of the reference predictors on the val and test windows
(`metrics.summarize`: overall, per state group, per state), as the training stages, the search's
trials and the table record them."""

import numpy as np

from auvid.data.windowing import TARGET_NAMES
from auvid.evaluation.metrics import summarize
from auvid.models.base import Family
from auvid.models.network import IdentificationLSTM
from auvid.models.ridge import RidgeOneStep, zero_change
from auvid.models.training import predict_windows


def split_scores(
    model: IdentificationLSTM, family: Family, splits: dict[str, dict[str, np.ndarray]]
) -> dict[str, float]:
    """Overall, per-group and per-state one-step metrics (`metrics.summarize`) of a model on
    its val and test splits, where `splits` has them."""
    span = family.scaler.select(TARGET_NAMES).span
    out = {}
    for name in ("val", "test"):
        if name in splits:
            windows = splits[name]
            predictions = predict_windows(model, family, windows)
            out |= summarize(name, predictions, windows["targets"], span, windows.get("present"))
    return out


def reference_metrics(
    splits: dict[str, dict[str, np.ndarray]], time_step: int, alpha: float, span: np.ndarray
) -> dict[str, float]:
    """Overall and per-group metrics of the zero-change and the ridge predictor (fitted on
    `splits["train"]`, windows of `time_step`) on every other split, keys suffixed with
    `_zero_change` and `_linear` (e.g. `val_mse_linear`, `val_mse_attitude_zero_change`)."""
    train = splits["train"]
    ridge = RidgeOneStep(alpha).fit(train["inputs"][:, -time_step:], train["targets"])
    out = {}
    for split, windows in splits.items():
        if split == "train":
            continue
        predictions = {
            "zero_change": zero_change(windows["inputs"]),
            "linear": ridge.predict(windows["inputs"][:, -time_step:]),
        }
        for name, pred in predictions.items():
            scores = summarize(split, pred, windows["targets"], span, windows.get("present"))
            out |= {f"{k}_{name}": v for k, v in scores.items() if "_rmse_" not in k}
    return out
