"""Gray-box candidates scored on whole runs they were not fitted on (`graybox.selection`,
docs/vessels.md "Models"): on the `val` runs, or on each `ident` and `val` run left out in turn."""

import os
import time
from concurrent.futures import ProcessPoolExecutor
from itertools import product

import numpy as np
import pandas as pd

from auvid.data.runs import Trial, prepared_runs, trial_windows
from auvid.data.scaling import MinMaxScaler
from auvid.evaluation.yawbalance import predicted
from auvid.evaluation.zigzag import UNIT, Helm
from auvid.models.graybox import GrayboxFamily
from auvid.schema import WholeRuns


def fit_graybox(
    trials: list[Trial],
    library: str,
    groups: list[str],
    alpha: float,
    run_offsets: bool,
    sum_steps: int,
    scaler: MinMaxScaler = UNIT,
) -> GrayboxFamily:
    """The gray-box family with the term `library` fitted on trials: each rate's change over
    K = `sum_steps` rows on the terms' sums over them, no actuator lag, and with `run_offsets`
    an intercept per trial; its windows normalised by `scaler` (what it is fitted on is in
    physical units: the scaler changes its coefficients by rounding only)."""
    windows, dt = trial_windows(trials, scaler, 1), trials[0].dt
    settings = {"groups": tuple(groups), "lags_s": (0.0, 0.0), "alpha": alpha}
    settings |= {"sum_steps": sum_steps, "library": library, "run_offsets": run_offsets}
    return GrayboxFamily.fit(windows, scaler, dt, 1, **settings)


def folds(trials: list[Trial], selection: str) -> list[tuple[list[Trial], list[Trial]]]:
    """(fitted on, scored on) per fold: the ident trials and the val trials, or each ident and
    val trial left out of them in turn."""
    ident = [t for t in trials if t.role == "ident"]
    val = [t for t in trials if t.role == "val"]
    if selection == "val":
        return [(ident, val)]
    pool = ident + val
    return [([t for t in pool if t is not held], [held]) for held in pool]


def fitted_on(trials: list[Trial], selection: str) -> list[Trial]:
    """The trials the chosen candidate is fitted on: the ident trials, and unless `selection`
    is `val` the val trials too."""
    return [t for t in trials if t.role == "ident" or (selection != "val" and t.role == "val")]


def fold_scores(
    trials: list[Trial], library: str, candidate: tuple, selection: str, balance: str
) -> dict[str, float]:
    """A candidate's predictions (`yawbalance.predicted`, with the yaw balance `balance`) of
    the trials its folds score: the mean heading RMSE under the measured rudder and under the
    zigzag rule, the track RMSE, and `score`, what is minimised, the mean of the two heading
    RMSEs, over them all and per scored trial (`score_<run>`). A diverged simulation scores
    inf."""
    scores, per_trial = [], {}
    for fitted_on, scored_on in folds(trials, selection):
        model = None, fit_graybox(fitted_on, library, *candidate)
        helm = Helm.of(fitted_on)
        for trial in scored_on:
            with np.errstate(all="ignore"):
                (_, replay), (_, ruled) = predicted(model, trial, helm, balance).values()
            scores.append(
                {key: replay[key] for key in ("heading_rmse_deg", "track_rmse_m")}
                | {"heading_rmse_deg_zigzag_rule": ruled["heading_rmse_deg"]}
            )
            both = (replay["heading_rmse_deg"] + ruled["heading_rmse_deg"]) / 2
            per_trial[f"score_{trial.name}"] = both if np.isfinite(both) else np.inf
    means = pd.DataFrame(scores).fillna(np.inf).mean()  # a diverged fold: inf, not skipped
    score = (means["heading_rmse_deg"] + means["heading_rmse_deg_zigzag_rule"]) / 2
    return means.to_dict() | {"score": score} | per_trial


def chosen_candidate(selection: pd.DataFrame, name: str = "graybox") -> tuple:
    """The candidate (groups, alpha, run_offsets, sum_steps) of a selection table (the train_graybox
    stage's candidates.csv) chosen as `name`."""
    chosen = selection[selection["chosen"].fillna("").str.split("+").map(lambda c: name in c)]
    chosen = chosen.iloc[0]
    candidate = chosen["terms"].split("+"), float(chosen["ridge_alpha"])
    return candidate + (bool(chosen["run_offsets"]), int(chosen["sum_steps"]))


def score_candidate(job: tuple) -> dict:
    """A gray-box candidate fitted on `fit_on` (timed) and scored on the folds (`fold_scores`):
    its row of the candidates' table."""
    trials, fit_on, library, candidate, selection, balance = job
    started = time.perf_counter()
    fit_graybox(fit_on, library, *candidate)
    seconds = time.perf_counter() - started
    groups, alpha, offsets, sum_steps = candidate
    row = {"terms": "+".join(groups), "ridge_alpha": alpha, "run_offsets": offsets}
    row |= {"sum_steps": sum_steps, "fit_seconds": seconds}
    return row | fold_scores(trials, library, candidate, selection, balance)


def select_graybox(trials: list[Trial], library: str, grid: WholeRuns) -> pd.DataFrame:
    """Every candidate of `grid` (`graybox.selection`; the linear terms alone among them) with
    the term `library` scored on its folds, one process per core: the candidates' table
    (`chosen`: the lowest score is the gray-box, the lowest of the linear terms the linear
    model)."""
    libraries = [list(terms) for terms in grid.terms]
    if ["linear"] not in libraries:
        libraries.insert(0, ["linear"])
    pool = fitted_on(trials, grid.folds)
    candidates = product(libraries, grid.ridge_alpha, grid.run_offsets, grid.sum_steps)
    jobs = [(trials, pool, library, c, grid.folds, grid.balance) for c in candidates]
    rows = []
    with ProcessPoolExecutor(min(len(jobs), os.cpu_count() or 1)) as workers:
        for row in workers.map(score_candidate, jobs):  # in their order
            rows.append(row)
            print(
                f"train_graybox: {row['terms']}, alpha {row['ridge_alpha']:g}, intercepts per "
                f"run {row['run_offsets']}, K {row['sum_steps']}: {row['score']:.2f} deg"
            )
    selection = pd.DataFrame(rows).assign(chosen="")
    best, linear = (
        selection["score"].idxmin(),
        selection.query("terms == 'linear'")["score"].idxmin(),
    )
    selection.loc[linear, "chosen"] = "linear"
    selection.loc[best, "chosen"] = "graybox" if best != linear else "graybox+linear"
    return selection


def identify_on_runs(
    prepared_dir: str, scaler: MinMaxScaler, library: str, grid: WholeRuns
) -> tuple[GrayboxFamily, dict, pd.DataFrame, float, GrayboxFamily]:
    """The train_graybox stage's choice on whole runs (`select_graybox` over the prepared
    `ident` and `val` runs): the gray-box, its settings (as `grayboxgrid.identify` gives
    them), the candidates' table, the slowest fit's seconds and the linear model, these two
    fitted again on the pipeline's windows' `scaler`."""
    trials = prepared_runs(prepared_dir, ("ident", "val"))
    candidates = select_graybox(trials, library, grid)
    family, linear = (
        fit_graybox(
            fitted_on(trials, grid.folds), library, *chosen_candidate(candidates, name), scaler
        )
        for name in ("graybox", "linear")
    )
    best = {"propeller_lag_s": 0.0, "fin_lag_s": 0.0, "sum_steps": family.sum_steps[0]}
    return family, best, candidates, float(candidates["fit_seconds"].max()), linear
