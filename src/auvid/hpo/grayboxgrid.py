"""The gray-box family's settings searched exhaustively on validation: a fit takes a fraction
of a second, so every candidate of the grid is fitted and scored by its open-loop rollouts, and
the table of all of them is written (reports/train_graybox/candidates.csv); the optimizers are
replayed on that table as on the LSTM's (`replay_candidates`)."""

import itertools
import sys
import time
from typing import NamedTuple

import numpy as np
import pandas as pd
from tqdm import tqdm

from auvid.data.scaling import MinMaxScaler
from auvid.errors import AuvidError
from auvid.evaluation.score import open_loop_errors
from auvid.evaluation.trialfolds import identify_on_runs
from auvid.hpo.hpobench import optimizers, replay, summary
from auvid.hpo.qlearning import AgentSettings, Grid
from auvid.hpo.trials import DIVERGED_M
from auvid.models.graybox import Design, GrayboxFamily
from auvid.models.library import DOFS

REPLAY_AT = (5, 10, 20, 40)  # budgets (fits) of the replay's summary


class Identified(NamedTuple):
    family: GrayboxFamily  # the candidate kept
    best: pd.Series  # its row of `candidates`
    candidates: pd.DataFrame  # every candidate: lags, K per degree of freedom, val score
    fit_seconds: float  # the slowest fit (design and solve)


def choose_graybox(
    params, splits: dict, val_log: pd.DataFrame, scaler: MinMaxScaler, prepared_dir: str
) -> tuple[GrayboxFamily, dict, pd.DataFrame, float, GrayboxFamily | None, dict]:
    """The train_graybox stage's gray-box: on the val rollouts' drift over
    search.space.graybox (`identify`), or with graybox.selection on whole held-out runs
    (`trialfolds.identify_on_runs`, with the best linear candidate); the kept family, its
    settings, every candidate's scores, the slowest fit's seconds, the linear model (None) and
    the grid."""
    cfg, horizon = params.graybox, max(params.common.horizons)
    if cfg.selection is not None:
        chosen = identify_on_runs(prepared_dir, scaler, cfg.library, cfg.selection)
        return *chosen, cfg.selection.model_dump()
    grid, options = params.search.space.graybox.model_dump(), GrayboxFamily.options(params)
    kept = identify(splits, val_log, scaler, params.prepare.dt, horizon, grid, **options)
    return *kept, None, grid


def identify(
    splits: dict[str, dict[str, np.ndarray]],
    val_log: pd.DataFrame,
    scaler: MinMaxScaler,
    dt: float,
    horizon: int,
    grid: dict[str, list],
    groups: tuple[str, ...],
    alpha: float,
    integration: str,
    instruments: int,
    hull_m: tuple[float, float],
    library: str = "fossen",
) -> Identified:
    """The gray-box kept on validation, beside every candidate's score.

    For each pair of lags of `grid` (propeller_lag_s x fin_lag_s) the terms are fitted at every
    K of grid["sum_steps"], and once more with each degree of freedom at the K whose val
    rollouts end with the smallest error in it (fast modes such as roll want few steps, slow
    ones such as surge many), each in the step's form `integration`, with `instruments` (and the
    hull's extent `hull_m`, the cross-flow integral's; the term `library`). Of
    those (of the one-K fits when the grid has one K), the candidate whose val rollouts (from
    `splits["val"]`, cut from `val_log`) end nearest in position after `horizon` steps is kept
    (the first of equals; a diverged rollout counts as the worst): the position hardly sees
    roll, so a K that wrecks the roll could win it by a hair. Test is never looked at."""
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
        settings = groups, lags, integration, hull_m, library
        design = Design.of(train, scaler, dt, time_step, *settings)
        velocity_errors = {}
        built = time.perf_counter() - start  # a fit is the design and its solve
        for steps in [*grid["sum_steps"], *per_dof]:
            if steps == "per dof":
                steps = [
                    min(velocity_errors, key=lambda k: velocity_errors[k][d])
                    for d in range(len(DOFS))
                ]
            start = time.perf_counter()
            family = design.fit(alpha, steps, instruments)
            slowest = max(slowest, built + time.perf_counter() - start)
            predict = family.predictor(family.regress)
            position, velocity = open_loop_errors(predict, time_step, val, val_log, scaler, horizon)
            if isinstance(steps, int):
                velocity_errors[steps] = np.nan_to_num(velocity, nan=np.inf)
            competes = not per_dof or not isinstance(steps, int)
            if competes and (kept is None or position < kept_error):  # nan never is
                kept, kept_error, best = family, position, len(rows)
            rows.append(
                {
                    "propeller_lag_s": lags[0],
                    "fin_lag_s": lags[1],
                    "sum_steps": " ".join(map(str, family.sum_steps)),
                    "val_position_error_m": position,
                }
            )
    if not np.isfinite(kept_error):
        print(
            "graybox: warning: every candidate's validation rollouts diverge; identify on more "
            "data or switch off term groups (graybox.terms)",
            file=sys.stderr,
        )
    candidates = pd.DataFrame(rows)
    return Identified(kept, candidates.loc[best], candidates, slowest)


def candidate_matrix(candidates: pd.DataFrame, grid: Grid) -> np.ndarray:
    """The val position error of the grid's configurations (one K for every degree of freedom)
    as (configurations in grid order, 1): the table the optimizers are replayed on. A diverged
    candidate scores DIVERGED_M, as in the search."""
    scores = np.full((grid.size, 1), np.nan)
    for row in candidates.to_dict("records"):
        steps = {int(k) for k in str(row["sum_steps"]).split()}
        if len(steps) > 1:
            continue  # a candidate with a K per degree of freedom: not a point of the grid
        config = {"propeller_lag_s": row["propeller_lag_s"], "fin_lag_s": row["fin_lag_s"]}
        config["sum_steps"] = steps.pop()
        if not all(config[n] in v for n, v in zip(grid.names, grid.values, strict=True)):
            continue
        state, error = grid.state(config), row["val_position_error_m"]
        if np.isnan(scores[state, 0]):  # the first of a configuration listed twice
            scores[state, 0] = error if np.isfinite(error) else DIVERGED_M
    if np.isnan(scores).any():
        raise AuvidError(
            f"the gray-box's candidates lack {int(np.isnan(scores).sum())} configurations of "
            "search.space.graybox; rebuild them (dvc repro train_graybox)"
        )
    return scores


def replay_candidates(
    candidates: pd.DataFrame, grid: Grid, settings: AgentSettings, seed: int, repeats: int = 100
) -> pd.DataFrame:
    """Every optimizer of `hpobench.optimizers` replayed on the gray-box's exhaustive table (a
    fit is deterministic: one column, the optimizers' own draws make the repeats differ): per
    optimizer, the median regret and the share of repeats that had fitted a top-1 % candidate
    after each budget of REPLAY_AT (the grid's size at most)."""
    scores, at = candidate_matrix(candidates, grid), sorted({min(t, grid.size) for t in REPLAY_AT})
    results = {
        name: replay(make, grid, scores, at[-1], repeats, seed)
        for name, make in optimizers(settings, at[-1]).items()
    }
    return summary(results, at)
