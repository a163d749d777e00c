"""A trial's own yaw balance (docs/vessels.md "The yaw balance"): the constant yaw acceleration
that, added to a model's, fits the trial's measured heading best under the measured rudder.

A nearly course-unstable ship replaying its measured rudder integrates any error of its yaw
balance into the heading, and that balance differs from run to run by more than any model fitted
on other runs can know (KVLCC2: a standard deviation of 2e-4 to 3e-4 rad/s^2 over its trials,
benchmarks/vessel_yaw_balance.py).
Scored with its own balance, a simulation shows what the identified dynamics are worth apart from
that one number; the balance is found on the heading it is scored on, so it is a diagnostic and
a way to rank candidates, never a prediction."""

from dataclasses import dataclass

import numpy as np
import pandas as pd

from auvid.data.runs import Trial
from auvid.evaluation.zigzag import trial_scores
from auvid.models.surface import simulate
from auvid.physics.kinematics import wrap_angle

PROBE = 1e-4  # rad/s^2: the step of the finite-difference sensitivity
OWN_BALANCE = "measured, own yaw balance"  # the rudder case of a trial's scores
LIMIT = 6e-4  # rad/s^2: the largest shift searched, twice the KVLCC2 trials' deviation


@dataclass
class YawShifted:
    """A model whose yaw acceleration is shifted by a constant (rad/s^2)."""

    model: object
    shift: float

    @property
    def history(self) -> int:
        return self.model.history

    def rates(self, window: np.ndarray) -> np.ndarray:
        return self.model.rates(window) + np.array([0.0, 0.0, self.shift])


def heading_errors(model, trial: Trial) -> np.ndarray:
    """Simulated minus measured heading (rad) over the trial, under the measured rudder."""
    with np.errstate(all="ignore"):
        simulated = simulate(model, trial)["psi"].to_numpy()
    return wrap_angle(simulated - trial.table["psi"].to_numpy()[model.history - 1 :])


def own_balance(model, trial: Trial, iterations: int = 2) -> float:
    """The yaw shift (rad/s^2) minimising the heading's squared error over the trial: Gauss-Newton
    steps on a finite-difference sensitivity (the heading responds to a constant shift almost
    linearly), within +-LIMIT; 0 where the simulation diverges."""
    shift = 0.0
    for _ in range(iterations):  # the errors after the last step are the caller's to simulate
        errors = heading_errors(YawShifted(model, shift), trial)
        slope = (heading_errors(YawShifted(model, shift + PROBE), trial) - errors) / PROBE
        if not (np.isfinite(slope).all() and np.isfinite(errors).all()):
            break
        shift = float(np.clip(shift - errors @ slope / (slope @ slope), -LIMIT, LIMIT))
    return shift


def own_balance_scores(model, trial: Trial) -> tuple[pd.DataFrame, dict]:
    """The trial replayed under the measured rudder by `model` with its own yaw balance, and its
    `trial_scores` with the shift (`yaw_shift`, rad/s^2)."""
    shifted = YawShifted(model, own_balance(model, trial))
    with np.errstate(all="ignore"):
        simulated = simulate(shifted, trial)
    return simulated, trial_scores(trial.table, simulated) | {"yaw_shift": shifted.shift}
