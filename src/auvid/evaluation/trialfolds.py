"""A vessel's gray-box candidates scored on whole trials they were not fitted on (docs/vessels.md,
"Models"): on the `val` trials, or on each `ident` and `val` trial left out in turn."""

import os
import time
from concurrent.futures import ProcessPoolExecutor
from itertools import product

import numpy as np
import pandas as pd

from auvid.data.runs import Trial, trial_scaler, trial_windows
from auvid.evaluation.yawbalance import balanced_scores
from auvid.evaluation.zigzag import UNIT, Trained, simulate_both
from auvid.models.families import family_class
from auvid.models.graybox import GrayboxFamily
from auvid.models.network import LSTMConfig
from auvid.models.training import TrainSettings, train_model
from auvid.params import Train


def train_network(
    kind: str,
    ident: list[Trial],
    val: list[Trial],
    config: LSTMConfig,
    train: Train,
    seed: int,
    graybox: GrayboxFamily | None = None,
) -> Trained:
    """A network family (`lstm`, or `hybrid` on `graybox`) trained with `train` from `seed` on
    the windows of the `ident` trials (normalised by their scaler), its epoch chosen on the
    `val` trials': the network and its family."""
    scaler = trial_scaler(ident)
    windows = [trial_windows(trials, scaler, config.time_step) for trials in (ident, val)]
    options = {} if graybox is None else {"graybox": graybox}
    family = family_class(kind).fit(windows[0], scaler, ident[0].dt, config.time_step, **options)
    settings = TrainSettings(**train.model_dump(), seed=seed)
    return train_model(family, config, *windows, settings).model, family


def fit_graybox(
    trials: list[Trial], groups: list[str], alpha: float, trial_offsets: bool, sum_steps: int
) -> GrayboxFamily:
    """The gray-box family with the ship's library (`mmg`) fitted on trials: each rate's change
    over K = `sum_steps` rows on the terms' sums over them, no actuator lag, and with
    `trial_offsets` an intercept per trial."""
    windows, dt = trial_windows(trials, UNIT, 1), trials[0].dt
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
        model = None, fit_graybox(fitted_on, *candidate)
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


def select_graybox(trials: list[Trial], grid) -> tuple[pd.DataFrame, GrayboxFamily, GrayboxFamily]:
    """Every candidate of a vessel's `graybox` section (the linear terms alone among them)
    scored on its folds, one process per core: selection.csv (`chosen`: the lowest score is the
    gray-box, the lowest of the linear terms the linear model), and those two fitted on every
    trial their folds fitted on."""
    libraries = [list(terms) for terms in grid.terms]
    if ["linear"] not in libraries:
        libraries.insert(0, ["linear"])
    pool = [t for t in trials if t.role == "ident" or (grid.selection != "val" and t.role == "val")]
    candidates = product(libraries, grid.ridge_alpha, grid.trial_offsets, grid.sum_steps)
    jobs = [(trials, pool, candidate, grid.selection, grid.balance) for candidate in candidates]
    rows, fitted = [], []
    with ProcessPoolExecutor(min(len(jobs), os.cpu_count() or 1)) as workers:
        for row, model in workers.map(score_candidate, jobs):  # in their order
            rows.append(row)
            fitted.append(model)
            print(f"identify: {model.label}, alpha {row['ridge_alpha']:g}: {row['score']:.2f} deg")
    selection = pd.DataFrame(rows).assign(chosen="")
    best, linear = (
        selection["score"].idxmin(),
        selection.query("terms == 'linear'")["score"].idxmin(),
    )
    selection.loc[linear, "chosen"] = "linear"
    selection.loc[best, "chosen"] = "graybox"  # the linear terms may be the best library too
    return selection, fitted[best], fitted[linear]
