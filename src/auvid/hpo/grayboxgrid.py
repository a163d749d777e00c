"""The gray-box family's settings searched exhaustively on validation: a fit takes a fraction
of a second, so every candidate of the grid is fitted and scored by its open-loop rollouts, and
the table of all of them is written (reports/train_graybox/candidates.csv)."""

import itertools
import time

import numpy as np
import pandas as pd
from tqdm import tqdm

from auvid.data.scaling import MinMaxScaler
from auvid.evaluation.score import open_loop_errors
from auvid.models.graybox import DOFS, GrayboxFamily


def identify(
    splits: dict[str, dict[str, np.ndarray]],
    val_log: pd.DataFrame,
    scaler: MinMaxScaler,
    dt: float,
    horizon: int,
    grid: dict[str, list],
    **options,
) -> tuple[GrayboxFamily, pd.DataFrame, float]:
    """The gray-box kept on validation, every candidate's score and the slowest fit's seconds.

    For each pair of lags of `grid` (propeller_lag_s x fin_lag_s) the terms are fitted at every
    K of grid["sum_steps"], and once more with each degree of freedom at the K whose val
    rollouts end with the smallest error in it (fast modes such as roll want few steps, slow
    ones such as surge many). The candidate whose val rollouts (from `splits["val"]`, cut from
    `val_log`) end nearest in position after `horizon` steps is kept; test is never looked at."""
    train, val = splits["train"], splits["val"]
    time_step, rows, fitted, slowest = train["inputs"].shape[1], [], [], 0.0
    pairs = list(itertools.product(grid["propeller_lag_s"], grid["fin_lag_s"]))
    for lags in tqdm(pairs, desc="graybox candidates", mininterval=5):
        velocity_errors = {}
        per_dof = ["per dof"] if len(grid["sum_steps"]) > 1 else []
        for steps in [*grid["sum_steps"], *per_dof]:
            if steps == "per dof":
                steps = [
                    min(velocity_errors, key=lambda k: velocity_errors[k][d])
                    for d in range(len(DOFS))
                ]
            start = time.perf_counter()
            family = GrayboxFamily.fit(
                train, scaler, dt, time_step, lags_s=lags, sum_steps=steps, **options
            )
            slowest = max(slowest, time.perf_counter() - start)
            predict = family.predictor(family.regress)
            position, velocity = open_loop_errors(predict, time_step, val, val_log, scaler, horizon)
            if isinstance(steps, int):
                velocity_errors[steps] = np.nan_to_num(velocity, nan=np.inf)
            label = " ".join(map(str, family.sum_steps))
            rows.append(
                {
                    "propeller_lag_s": lags[0],
                    "fin_lag_s": lags[1],
                    "sum_steps": label,
                    "val_position_error_m": position,
                }
            )
            fitted.append(family)
    candidates = pd.DataFrame(rows)
    drift = candidates["val_position_error_m"].fillna(np.inf)  # a diverged rollout is the worst
    return fitted[drift.idxmin()], candidates, slowest
