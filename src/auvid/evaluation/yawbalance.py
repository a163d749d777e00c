"""A trial's yaw balance (docs/vessels.md "The yaw balance"): the constant yaw acceleration that,
added to a model's, makes its replay of the measured rudder fit the trial best.

A nearly course-unstable ship replaying its measured rudder integrates any error of its yaw
balance into the heading, and that balance differs from run to run by more than any model fitted
on other runs can know (KVLCC2: a standard deviation of 3e-4 rad/s^2 over its trials,
benchmarks/vessel_yaw_balance.py). Three ways to find a trial's:
- `approach` (a prediction, `zigzag.given`): the shift that fits the trial's heading over its
  approach, the rows up to its first rudder execute;
- `reversals` (calibrated on the scored heading): the shift whose replay is at the zigzag's
  switching heading at each of the rudder's reversals, the switching angle the median of the
  measured heading changes there (`ZigzagRule.of`);
- `own` (calibrated on the scored heading): the shift that fits the trial's measured heading best.
The two calibrated ones read the heading they are then scored on: diagnostics of what a model's
dynamics are worth apart from the balance, never a prediction (`CASES`).
"""

import copy
from collections.abc import Callable

import numpy as np
import pandas as pd

from auvid.data.runs import Trial
from auvid.data.windowing import TARGET_NAMES
from auvid.evaluation.zigzag import (
    Helm,
    Trained,
    ZigzagRule,
    given,
    reads,
    replay,
    reversals,
    simulate_both,
    simulator,
    trial_scores,
)
from auvid.models.rollout import rollout
from auvid.physics.kinematics import wrap_angle
from auvid.physics.vehicle import STATE_NAMES

LIMIT = 1e-3  # rad/s^2: the largest shift searched, three times the KVLCC2 folds' deviation
GRID, ROUNDS = 33, 4  # shifts per batched replay, and grids, each around the last one's best
CASES = {  # a calibrated balance -> the rudder case of a trial's scores
    "reversals": "measured, balance from the reversals (calibrated on the scored heading)",
    "own": "measured, own yaw balance (calibrated on the scored heading)",
}


def yaw_shifted(model: Trained, shift: float | np.ndarray) -> Trained:
    """`model` with its yaw acceleration shifted by `shift` (rad/s^2; an array: one per row of a
    batch): its family's one-step changes plus the shift's on r over the step and, through the
    step's mean yaw rate, on the heading."""
    network, family = model
    unit = np.zeros(len(STATE_NAMES))
    unit[STATE_NAMES.index("r")], unit[STATE_NAMES.index("psi")] = family.dt, 0.5 * family.dt**2
    extra = np.atleast_1d(shift)[:, None] * unit / family.scaler.select(TARGET_NAMES).span
    shifted, changes = copy.copy(family), family.changes
    shifted.changes = lambda outputs, states: changes(outputs, states) + extra
    return network, shifted


def replayed_headings(
    model: Trained, trial: Trial, shifts: np.ndarray, steps: int | None = None
) -> np.ndarray:
    """The headings (rad, (shifts, steps + 1)) of `model` replaying the measured rudder with each
    yaw shift, one batched rollout, from the model's first row (`reads` - 1) over `steps` rows
    (None: to the trial's end)."""
    predict, scaler, history = simulator(yaw_shifted(model, shifts), trial.dt)
    table = trial.states
    starts = np.full(len(shifts), history - 1)
    steps = len(table) - history if steps is None else steps
    with np.errstate(all="ignore"):  # a diverged replay: its errors are inf or nan
        states, _ = rollout(predict, table, scaler, starts, steps, history)
    return states[:, :, STATE_NAMES.index("psi")]


def heading_errors(headings: np.ndarray, trial: Trial, history: int) -> np.ndarray:
    """Replayed minus measured headings (rad) over the rows replayed."""
    measured = trial.table["psi"].to_numpy()[history - 1 : history - 1 + headings.shape[1]]
    return wrap_angle(headings - measured)


def switch_rows(trial: Trial, history: int) -> np.ndarray:
    """The rows of the rudder's reversals after the execute that a replay from row
    `history` - 1 covers."""
    rows = reversals(trial.table["delta_r"].to_numpy())[1:]
    return rows[rows >= history - 1]


def reversal_errors(headings: np.ndarray, trial: Trial, history: int) -> np.ndarray:
    """The replayed heading change from the course at each reversal of the rudder after the
    execute, minus the switching angle the zigzag rule reversed at (rad)."""
    rule, rows = ZigzagRule.of(trial.table), switch_rows(trial, history)
    turns = rule.response * rule.side * (-1.0) ** np.arange(len(rows))
    return wrap_angle(headings[:, rows - history + 1] - rule.psi0) - turns * rule.switch


ERRORS: dict[str, Callable[[np.ndarray, Trial, int], np.ndarray]] = {
    "approach": heading_errors,  # over the rows a prediction knows
    "own": heading_errors,
    "reversals": reversal_errors,
}


def yaw_balance(model: Trained, trial: Trial, balance: str) -> float:
    """The yaw shift (rad/s^2) within +-LIMIT minimising the sum of the squared
    `ERRORS[balance]` of the trial: the best of a grid of GRID shifts, replayed as one batch,
    then of a grid around it over the two cells beside it, ROUNDS times (to 1.5e-8 rad/s^2);
    a grid also finds the balance of a replay that diverges without it (a diverged replay's
    errors count as 10 rad). `approach` fits the rows a prediction may read (`given`). 0 where
    there is nothing to fit (a trial without a reversal after its execute, an approach the
    model's first window covers)."""
    history, steps = reads(model), None
    if balance == "approach":  # a prediction: the rows of the approach it may read
        trial = given(trial, model)
        steps = int(trial.table["psi"].notna().sum()) - history
    if (balance == "reversals" and not len(switch_rows(trial, history))) or steps == 0:
        return 0.0
    low, high = -LIMIT, LIMIT
    for _ in range(ROUNDS):
        shifts = np.linspace(low, high, GRID)
        headings = replayed_headings(model, trial, shifts, steps)
        errors = ERRORS[balance](headings, trial, history)
        best = int(np.argmin((np.where(np.isfinite(errors), errors, 10.0) ** 2).sum(axis=1)))
        step = shifts[1] - shifts[0]
        low, high = max(shifts[best] - step, -LIMIT), min(shifts[best] + step, LIMIT)
    return float(shifts[best])


def predicted(
    model: Trained | None, trial: Trial, helm: Helm, balance: str = "fitted"
) -> dict[str, tuple[pd.DataFrame, dict]]:
    """The predictions of `zigzag.simulate_both` by `model` with the yaw balance `balance`:
    `fitted`, the model's own (the runs it was fitted on); `approach`, shifted by the trial's
    from its approach (found on `given`). Each case's scores with the shift, `yaw_shift`."""
    shift = 0.0
    if balance == "approach" and model is not None:
        shift = yaw_balance(model, trial, "approach")
        model = yaw_shifted(model, shift)
    both = simulate_both(model, trial, helm)
    return {
        rudder: (path, scores | {"yaw_shift": shift}) for rudder, (path, scores) in both.items()
    }


def balanced_scores(model: Trained, trial: Trial, balance: str) -> tuple[pd.DataFrame, dict]:
    """The trial replayed under the measured rudder by `model` with the trial's yaw balance
    calibrated on its heading (`own` or `reversals`: a diagnostic), and its `trial_scores`
    with the shift (`yaw_shift`, rad/s^2)."""
    shift = yaw_balance(model, trial, balance)
    with np.errstate(all="ignore"):
        simulated = replay(yaw_shifted(model, shift), trial)
    return simulated, trial_scores(trial.table, simulated) | {"yaw_shift": shift}
