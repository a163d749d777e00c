"""A vessel's gray-box candidates scored on whole trials they were not fitted on (docs/vessels.md,
"Models"): on the `val` trials, or on each `ident` and `val` trial left out in turn."""

import time

import numpy as np
import pandas as pd

from auvid.data.runs import Trial
from auvid.data.windowing import FEATURE_NAMES, TARGET_NAMES, state_changes
from auvid.evaluation.yawbalance import balanced_scores
from auvid.evaluation.zigzag import simulate_both
from auvid.models.graybox import GrayboxFamily
from auvid.models.surface import UNIT

GAP = 10  # sampling intervals between two trials' windows: a sum of K never spans both


def trial_windows(trials: list[Trial]) -> dict[str, np.ndarray]:
    """The one-step windows of trials (`Trial.states`, physical units, float64): inputs (n, 1,
    12), targets (n, 12) and times, each trial's after the last's and a gap."""
    inputs, targets, times, start = [], [], [], 0.0
    for trial in trials:
        table, t = trial.states, trial.states["t"].to_numpy(float)
        inputs.append(table[list(FEATURE_NAMES)].to_numpy(float)[:-1, None])
        targets.append(state_changes(table[list(TARGET_NAMES)].to_numpy(float)))
        times.append(t[:-1] - t[0] + start)
        start = times[-1][-1] + GAP * trial.dt
    arrays = inputs, targets, times
    return dict(zip(("inputs", "targets", "t"), map(np.concatenate, arrays), strict=True))


def fit_graybox(
    trials: list[Trial], groups: list[str], alpha: float, trial_offsets: bool, sum_steps: int
) -> GrayboxFamily:
    """The gray-box family with the ship's library (`mmg`) fitted on trials: each rate's change
    over K = `sum_steps` rows on the terms' sums over them, no actuator lag, and with
    `trial_offsets` an intercept per trial."""
    windows, dt = trial_windows(trials), trials[0].dt
    settings = {"groups": tuple(groups), "lags_s": (0.0, 0.0), "alpha": alpha}
    settings |= {"sum_steps": sum_steps, "library": "mmg", "run_offsets": trial_offsets}
    return GrayboxFamily.fit(windows, UNIT, dt, 1, **settings)


def folds(trials: list[Trial], selection: str) -> list[tuple[list[Trial], list[Trial]]]:
    """(fitted on, scored on) per fold: the ident trials and the val trials, or each ident and
    val trial left out of them in turn."""
    ident = [t for t in trials if t.role == "ident"]
    val = [t for t in trials if t.role == "val"]
    if selection == "val":
        return [(ident, val)]
    pool = ident + val
    return [([t for t in pool if t is not held], [held]) for held in pool]


def fold_scores(
    trials: list[Trial], candidate: tuple, selection: str, balance: str
) -> dict[str, float]:
    """A candidate's mean heading RMSE over the trials its folds score: under the measured rudder
    with the yaw balance of the trials it was fitted on, and, unless `balance` is `fitted`, with
    each scored trial's own balance of that kind (`own` or `reversals`, `balanced_scores`); under
    the zigzag rule; and the track RMSE. `score`, what is minimised, is the mean of the zigzag
    rule's and the measured rudder's with the `balance` asked for: the replayed rudder leaves a
    nearly course-unstable ship's heading at the mercy of a yaw balance no other trial tells. A
    diverged simulation scores inf."""
    scores, column = [], "heading_rmse_deg" + ("" if balance == "fitted" else f"_{balance}_balance")
    for fitted_on, scored_on in folds(trials, selection):
        model = fit_graybox(fitted_on, *candidate)
        for trial in scored_on:
            with np.errstate(all="ignore"):
                (_, replay), (_, ruled) = simulate_both(model, trial).values()
                balanced = (
                    replay if balance == "fitted" else balanced_scores(model, trial, balance)[1]
                )
            scores.append(
                {key: replay[key] for key in ("heading_rmse_deg", "track_rmse_m")}
                | {column: balanced["heading_rmse_deg"]}
                | {"heading_rmse_deg_zigzag_rule": ruled["heading_rmse_deg"]}
            )
    means = pd.DataFrame(scores).mean().fillna(np.inf)
    return means.to_dict() | {"score": (means[column] + means["heading_rmse_deg_zigzag_rule"]) / 2}


def chosen_candidate(selection: pd.DataFrame, name: str = "graybox") -> tuple:
    """The candidate (groups, alpha, trial_offsets, sum_steps) of selection.csv chosen as
    `name`."""
    chosen = selection[selection["chosen"] == name].iloc[0]
    candidate = chosen["terms"].split("+"), float(chosen["ridge_alpha"])
    return candidate + (bool(chosen["trial_offsets"]), int(chosen["sum_steps"]))


def score_candidate(job: tuple) -> tuple[dict, GrayboxFamily]:
    """A gray-box candidate fitted on `fit_on` and scored on the folds (`fold_scores`): its
    selection.csv row and the model."""
    trials, fit_on, candidate, selection, balance = job
    started = time.perf_counter()
    model = fit_graybox(fit_on, *candidate)
    seconds = time.perf_counter() - started
    groups, alpha, offsets, sum_steps = candidate
    row = {"terms": "+".join(groups), "ridge_alpha": alpha, "trial_offsets": offsets}
    row |= {"sum_steps": sum_steps, "fit_seconds": seconds}
    return row | fold_scores(trials, candidate, selection, balance), model
