"""The gray-box family's settings searched exhaustively on validation: a fit takes a fraction
of a second, so every candidate of the grid is fitted and scored by its open-loop rollouts, and
the table of all of them is written (reports/train_graybox/candidates.csv)."""

import itertools
import time
from typing import NamedTuple

import numpy as np
import pandas as pd
from tqdm import tqdm

from auvid.data.scaling import MinMaxScaler
from auvid.evaluation.score import open_loop_errors
from auvid.models.graybox import DOFS, Design, GrayboxFamily


class Identified(NamedTuple):
    family: GrayboxFamily  # the candidate kept
    best: pd.Series  # its row of `candidates`
    candidates: pd.DataFrame  # every candidate: lags, K per degree of freedom, val score
    fit_seconds: float  # the slowest fit (design and solve)


def identify(
    splits: dict[str, dict[str, np.ndarray]],
    val_log: pd.DataFrame,
    scaler: MinMaxScaler,
    dt: float,
    horizon: int,
    grid: dict[str, list],
    groups: tuple[str, ...],
    alpha: float,
) -> Identified:
    """The gray-box kept on validation, beside every candidate's score.

    For each pair of lags of `grid` (propeller_lag_s x fin_lag_s) the terms are fitted at every
    K of grid["sum_steps"], and once more with each degree of freedom at the K whose val
    rollouts end with the smallest error in it (fast modes such as roll want few steps, slow
    ones such as surge many). The candidate whose val rollouts (from `splits["val"]`, cut from
    `val_log`) end nearest in position after `horizon` steps is kept (the first of equals; a
    diverged rollout counts as the worst); test is never looked at."""
    train, val = splits["train"], splits["val"]
    time_step, rows, slowest = train["inputs"].shape[1], [], 0.0
    kept, kept_error = None, np.inf
    per_dof = ["per dof"] if len(grid["sum_steps"]) > 1 else []
    for lags in tqdm(
        list(itertools.product(grid["propeller_lag_s"], grid["fin_lag_s"])),
        desc="graybox candidates",
        mininterval=5,
    ):
        start = time.perf_counter()
        design, velocity_errors = Design.of(train, scaler, dt, time_step, groups, lags), {}
        built = time.perf_counter() - start  # a fit is the design and its solve
        for steps in [*grid["sum_steps"], *per_dof]:
            if steps == "per dof":
                steps = [
                    min(velocity_errors, key=lambda k: velocity_errors[k][d])
                    for d in range(len(DOFS))
                ]
            start = time.perf_counter()
            family = design.fit(alpha, steps)
            slowest = max(slowest, built + time.perf_counter() - start)
            predict = family.predictor(family.regress)
            position, velocity = open_loop_errors(predict, time_step, val, val_log, scaler, horizon)
            if isinstance(steps, int):
                velocity_errors[steps] = np.nan_to_num(velocity, nan=np.inf)
            if kept is None or position < kept_error:  # nan never is
                kept, kept_error, best = family, position, len(rows)
            rows.append(
                {
                    "propeller_lag_s": lags[0],
                    "fin_lag_s": lags[1],
                    "sum_steps": " ".join(map(str, family.sum_steps)),
                    "val_position_error_m": position,
                }
            )
    candidates = pd.DataFrame(rows)
    return Identified(kept, candidates.loc[best], candidates, slowest)
