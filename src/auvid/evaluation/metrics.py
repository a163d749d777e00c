"""Error measures (paper Eq. 24, 26), defined once and used by every stage.

Overall metrics are over all 12 targets in normalised units, the paper's scale, or over the
states the log records (`present`, from prepare.profile). Group metrics split them by kind of
state, because one group (the earth-frame position changes) can hide the others. Per-state
metrics are in physical units (m, rad, m/s, rad/s per step).
Keys: `<split>_<metric>[_<group or state>]`, e.g. `val_mse`, `val_mse_attitude`, `test_rmse_u`.
"""

import numpy as np

from auvid.physics.vehicle import STATE_GROUPS, STATE_NAMES


def error_metrics(
    pred: np.ndarray, target: np.ndarray, present: np.ndarray | None = None
) -> dict[str, float]:
    """MAE, MSE and RMSE over every element (of the `present` columns, when given)."""
    error = np.asarray(pred, dtype=np.float64) - np.asarray(target, dtype=np.float64)
    if present is not None:
        error = error[:, np.asarray(present, dtype=bool)]
    mse = float(np.mean(error**2))
    return {"mae": float(np.mean(np.abs(error))), "mse": mse, "rmse": float(np.sqrt(mse))}


def summarize(
    split: str,
    pred: np.ndarray,
    target: np.ndarray,
    span: np.ndarray,
    present: np.ndarray | None = None,
) -> dict:
    """Overall and per-group metrics in normalised units, per-state RMSE in physical units.
    `span` is the scaler's max - min of each of the 12 states (a change in normalised units times
    its span is the physical change). `present`: which states the log records (all when None);
    the others are not scored, and a group with none of them has no key."""
    kept = np.ones(len(STATE_NAMES), bool) if present is None else np.asarray(present, bool)
    out = {f"{split}_{k}": v for k, v in error_metrics(pred, target, present).items()}
    for group, names in STATE_GROUPS.items():
        idx = [STATE_NAMES.index(n) for n in names if kept[STATE_NAMES.index(n)]]
        if idx:
            out[f"{split}_mse_{group}"] = error_metrics(pred[:, idx], target[:, idx])["mse"]
    physical = (np.asarray(pred, np.float64) - target) * span
    for j, name in enumerate(STATE_NAMES):
        if kept[j]:
            out[f"{split}_rmse_{name}"] = float(np.sqrt(np.mean(physical[:, j] ** 2)))
    return out


def headline(details: dict[str, float], keys: list[str]) -> dict[str, float]:
    """A stage's DVC metrics: a handful of its `details`, each MSE in units of 1e-6 (key suffix
    `_x1e6`) so that `dvc metrics show` and `dvc exp show` print it readably (2.1649e-05 would
    show as 2e-05 at DVC's default precision). A figure that is None (a change never detected)
    is left out."""
    return {
        f"{key}_x1e6" if "mse" in key else key: details[key] * (1e6 if "mse" in key else 1)
        for key in keys
        if details.get(key) is not None
    }


def noise_floor_mse(group_std: dict[str, float], span: np.ndarray) -> float:
    """Smallest one-step MSE (normalised units) that white sensor noise, one standard deviation
    per state group, leaves to any model. A recorded change is the true change plus
    e[k+1] - e[k]: e[k+1] is unpredictable for every state, and e[k] too for the positions, which
    are not model inputs (for the others a model could in principle infer part of e[k])."""
    std = np.array([group_std[g] for g, names in STATE_GROUPS.items() for _ in names])
    unpredictable = np.where(np.isin(STATE_NAMES, STATE_GROUPS["position"]), 2.0, 1.0)
    return float(np.mean(unpredictable * (std / span) ** 2))
