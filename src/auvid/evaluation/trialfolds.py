"""A vessel's gray-box candidates scored on whole trials they were not fitted on (docs/vessels.md,
"Models"): on the `val` trials, or on each `ident` and `val` trial left out in turn."""

import numpy as np
import pandas as pd

from auvid.data.runs import Trial
from auvid.evaluation.zigzag import simulate_both
from auvid.models.surface import Graybox


def folds(trials: list[Trial], selection: str) -> list[tuple[list[Trial], list[Trial]]]:
    """(fitted on, scored on) per fold: the ident trials and the val trials, or each ident and
    val trial left out of them in turn."""
    ident = [t for t in trials if t.role == "ident"]
    val = [t for t in trials if t.role == "val"]
    if selection == "val":
        return [(ident, val)]
    pool = ident + val
    return [([t for t in pool if t is not held], [held]) for held in pool]


def fold_scores(trials: list[Trial], candidate: tuple, selection: str) -> dict[str, float]:
    """A candidate's mean heading RMSE over the trials its folds score, under the measured rudder
    and under the zigzag rule, the mean of the two (`score`, what is minimised: the replayed
    rudder alone leaves a nearly course-unstable ship's heading at the mercy of its yaw balance),
    and the track RMSE; a simulation that diverges scores inf."""
    scores = []
    for fitted_on, scored_on in folds(trials, selection):
        model = Graybox.fit(fitted_on, *candidate)
        for trial in scored_on:
            with np.errstate(all="ignore"):
                (_, replay), (_, ruled) = simulate_both(model, trial).values()
            scores.append(
                {"heading_rmse_deg": replay["heading_rmse_deg"]}
                | {"heading_rmse_deg_zigzag_rule": ruled["heading_rmse_deg"]}
                | {"track_rmse_m": replay["track_rmse_m"]}
            )
    means = pd.DataFrame(scores).mean().fillna(np.inf)
    score = (means["heading_rmse_deg"] + means["heading_rmse_deg_zigzag_rule"]) / 2
    return means.to_dict() | {"score": score}
