"""A trial's yaw balance (docs/vessels.md "The yaw balance"): the constant yaw acceleration that,
added to a model's, makes its replay of the measured rudder fit the trial best.

A nearly course-unstable ship replaying its measured rudder integrates any error of its yaw
balance into the heading, and that balance differs from run to run by more than any model fitted
on other runs can know (KVLCC2: a standard deviation of 3e-4 rad/s^2 over its trials,
benchmarks/vessel_yaw_balance.py). Two ways to find a trial's:
- `own`: the shift that fits the trial's measured heading best. Found on the heading it is then
  scored on, it is a diagnostic and a way to rank candidates, never a prediction;
- `reversals`: the shift whose replay is at the zigzag's switching heading at each of the rudder's
  reversals. A zigzag reverses its rudder when the heading reaches the switching angle, so the
  rudder log itself says where the heading was at those instants; the switching angle is the
  zigzag rule's (`ZigzagRule.of`). Only the rudder and that one angle are used: a prediction.
"""

import copy
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy.optimize import least_squares

from auvid.data.runs import Trial
from auvid.evaluation.zigzag import ZigzagRule, reads, replay, reversals, trial_scores
from auvid.models.graybox import GrayboxFamily
from auvid.models.library import DOFS
from auvid.physics.kinematics import wrap_angle

LIMIT = 1e-3  # rad/s^2: the largest shift searched, three times the KVLCC2 folds' deviation
REPLAYS = 20  # the most replays a search makes (KVLCC2's gray-box: 7-12)
CASES = {  # a balance -> the rudder case of a trial's scores
    "own": "measured, own yaw balance",
    "reversals": "measured, balance from the reversals",
}


@dataclass
class YawShifted:
    """A rates model whose yaw acceleration is shifted by a constant (rad/s^2)."""

    model: object
    shift: float

    @property
    def history(self) -> int:
        return self.model.history

    def predict(self, windows: np.ndarray) -> np.ndarray:
        return self.model.predict(windows) + np.array([0.0, 0.0, self.shift])


def yaw_shifted(model, shift: float):
    """`model` with its yaw acceleration shifted by `shift` (rad/s^2): a gray-box family's
    intercept moved, a rates model wrapped (`YawShifted`)."""
    if not isinstance(model, GrayboxFamily):
        return YawShifted(model, shift)
    shifted = copy.copy(model)
    shifted.intercept = model.intercept + np.eye(len(DOFS))[DOFS.index("r")] * shift * model.dt
    return shifted


def replayed_heading(model, trial: Trial) -> np.ndarray:
    """The heading (rad) of `model` replaying the measured rudder, on the trial's rows from the
    model's first (`history` - 1)."""
    with np.errstate(all="ignore"):
        return replay(model, trial)["psi"].to_numpy()


def heading_errors(model, trial: Trial) -> np.ndarray:
    """Simulated minus measured heading (rad) over the trial, under the measured rudder."""
    measured = trial.table["psi"].to_numpy()[reads(model) - 1 :]
    return wrap_angle(replayed_heading(model, trial) - measured)


def switch_rows(model, trial: Trial) -> np.ndarray:
    """The rows of the rudder's reversals after the execute that `model`'s replay covers."""
    rows = reversals(trial.table["delta_r"].to_numpy())[1:]
    return rows[rows >= reads(model) - 1]


def reversal_errors(model, trial: Trial) -> np.ndarray:
    """The replay's heading change from the course at each reversal of the rudder after the
    execute, minus the switching angle the zigzag rule reversed at (rad)."""
    rule, rows = ZigzagRule.of(trial.table), switch_rows(model, trial)
    turns = rule.response * rule.side * (-1.0) ** np.arange(len(rows))
    change = wrap_angle(replayed_heading(model, trial)[rows - reads(model) + 1] - rule.psi0)
    return change - turns * rule.switch


ERRORS: dict[str, Callable[[object, Trial], np.ndarray]] = {
    "own": heading_errors,
    "reversals": reversal_errors,
}


def yaw_balance(model, trial: Trial, balance: str) -> float:
    """The yaw shift (rad/s^2) within +-LIMIT minimising the squared `ERRORS[balance]` of the
    trial: a bounded least-squares search (scipy, trust region), which also finds the balance of
    a replay that diverges without it; a diverged replay's errors count as 10 rad, and a replay
    that keeps diverging gets the best of `REPLAYS` tries. 0 where there is nothing to fit (a
    trial without a reversal after its execute)."""

    def errors(shift: np.ndarray) -> np.ndarray:
        found = ERRORS[balance](yaw_shifted(model, float(shift[0])), trial)
        return np.where(np.isfinite(found), found, 10.0)

    if balance == "reversals" and not len(switch_rows(model, trial)):
        return 0.0
    solution = least_squares(
        errors,
        [0.0],
        bounds=([-LIMIT], [LIMIT]),
        x_scale=[1e-4],
        diff_step=[1e-5],
        xtol=1e-4,
        max_nfev=REPLAYS,
    )
    return float(solution.x[0])


def balanced_scores(model, trial: Trial, balance: str) -> tuple[pd.DataFrame, dict]:
    """The trial replayed under the measured rudder by `model` with the trial's yaw balance
    (`own` or `reversals`), and its `trial_scores` with the shift (`yaw_shift`, rad/s^2)."""
    shift = yaw_balance(model, trial, balance)
    with np.errstate(all="ignore"):
        simulated = replay(yaw_shifted(model, shift), trial)
    return simulated, trial_scores(trial.table, simulated) | {"yaw_shift": shift}
