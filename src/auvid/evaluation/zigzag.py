"""Whole-trial scores of a simulated zigzag against the measured one (docs/vessels.md): heading,
yaw-rate and track RMSE over the whole trial, and the figures of merit SIMMAN compares, the first
and second overshoot angles and the times at which the heading reaches the switching angle.

The heading change counts from the heading at the first rudder execute. A simulation that
replays the measured rudder has the measured reversals, and the switching angle of reversal i is
the measured heading change at it; a simulation under the zigzag rule (`ZigzagRule`, the
manoeuvre as SIMMAN simulates it) reverses its own rudder, at its own switching angles. Overshoot
i is how far the heading goes beyond the switching angle before the next reversal, in degrees.

A prediction of a trial (`given`, docs/vessels.md "Predictions") reads its inputs whole and its
states only up to its first rudder execute (the approach), or through the model's first window
where that is longer: every later state is NaN in what the simulation gets, so a simulation that
read one would show it.
"""

from dataclasses import dataclass

import numpy as np
import pandas as pd

from auvid.data.runs import ALL_CHANNELS, Trial
from auvid.data.scaling import MinMaxScaler
from auvid.errors import AuvidError
from auvid.evaluation.wholerun import run_errors, simulate_run
from auvid.models.base import Family
from auvid.models.deadreckoning import dr_predictor
from auvid.models.network import IdentificationLSTM
from auvid.models.rollout import Predictor
from auvid.models.training import predictor
from auvid.physics.kinematics import wrap_angle
from auvid.physics.vehicle import CONTROL_NAMES, STATE_NAMES

Trained = tuple[IdentificationLSTM | None, Family]  # a network (None: none) and its family
# the states as they are: dead reckoning and the gray-box fit read physical units
UNIT = MinMaxScaler(ALL_CHANNELS, np.zeros(len(ALL_CHANNELS)), np.ones(len(ALL_CHANNELS)))

RUDDERS = ("measured", "zigzag rule")  # a trial replayed, and the manoeuvre as SIMMAN simulates it
RUDDER, HEADING = CONTROL_NAMES.index("delta_r"), STATE_NAMES.index("psi")
COLUMNS = ["t", "x", "y", "psi", "u", "v", "r"]


def reversals(delta: np.ndarray, still: float = np.radians(0.02)) -> np.ndarray:
    """Rows where the rudder starts to move to the other side: the execute is the first, every
    switch of the zigzag after it. A move counts once the rudder is past half its largest angle
    on the other side; it started at the last row before it where the rudder stood still (moved
    less than `still` in one step)."""
    big = np.abs(delta) > 0.5 * np.abs(delta).max()
    side = pd.Series(np.where(big, np.sign(delta), np.nan)).ffill().fillna(0).to_numpy()
    starts = []
    for k in np.flatnonzero(np.diff(side) != 0):
        while k > 0 and abs(delta[k] - delta[k - 1]) > still:
            k -= 1
        starts.append(k)
    return np.unique(np.array(starts, dtype=int))  # two switches may walk back to one start


@dataclass
class ZigzagRule:
    """The zigzag manoeuvre's rudder: at the execute row to `angle` on `side`, then reversed, at
    `rate` (rad/s), each time the heading has changed by `switch` (rad) from `psi0` in the
    direction the rudder drives it (`response`: +1 when a positive rudder turns the heading
    positive), `lag` rows after the heading got there (the helm's delay). A fresh rule per
    simulation: it keeps the side it is on."""

    execute: int
    side: float
    angle: float
    switch: float
    rate: float
    dt: float
    psi0: float
    response: float
    lag: int = 0
    reached: int | None = None  # the row the heading reached the switching angle, till reversed

    @classmethod
    def of(
        cls, table: pd.DataFrame, check: float | None = None, response: float | None = None
    ) -> "ZigzagRule":
        """The rule a zigzag followed: its execute, rudder angle and rate, and as switching angle
        `check` (rad, the nominal check angle) with the rudder's `response` (a prediction: of
        the heading only its value at the execute is read) or, without them, the median of the
        measured heading changes at the reversals (the check angle plus the ship's reaction; a
        diagnostic) and the response they show."""
        delta, psi = table["delta_r"].to_numpy(), table["psi"].to_numpy()
        rows = reversals(delta)
        side = np.sign(delta[rows[1]]) if len(rows) > 1 else np.sign(delta[-1])
        if check is None:
            change = wrap_angle(psi[rows[1:]] - psi[rows[0]])
            check, response = float(np.median(np.abs(change))), np.sign(change[0]) * side
        step, dt = np.abs(np.diff(delta)), float(np.median(np.diff(table["t"])))
        return cls(
            execute=int(rows[0]),
            side=float(side),
            angle=float(np.median(np.abs(delta)[np.abs(delta) > 0.9 * np.abs(delta).max()])),
            switch=float(check),
            rate=float(np.median(step[step > 0.5 * step.max()]) / dt),
            dt=dt,
            psi0=float(psi[rows[0]]),
            response=float(response),
        )

    def __call__(self, row: int, psi: float, delta: float) -> float:
        if row <= self.execute:
            return delta
        turned = self.response * self.side * wrap_angle(psi - self.psi0)
        if self.reached is None and turned >= self.switch:
            self.reached = row
        if self.reached is not None and row >= self.reached + self.lag:
            self.side, self.reached = -self.side, None
        target = self.side * self.angle
        return float(delta + np.clip(target - delta, -self.rate * self.dt, self.rate * self.dt))


def reads(model: Trained | None) -> int:
    """The rows of a trial a model reads before its first step: its network's window, the
    current row for a family without one (the gray-box) and for dead reckoning (None)."""
    return 1 if model is None or model[0] is None else model[0].config.time_step


def simulator(model: Trained | None, dt: float) -> tuple[Predictor, MinMaxScaler, int]:
    """What a `rollout` of a trial's states takes of `model`: its predictor, the scaler its
    windows are normalised by (its family's; dead reckoning, None: the unit scale) and the rows
    it reads (`reads`)."""
    if model is None:
        return dr_predictor(UNIT, dt), UNIT, 1
    return predictor(*model), model[1].scaler, reads(model)


def replay(model: Trained | None, trial: Trial, rule: ZigzagRule | None = None) -> pd.DataFrame:
    """The trial simulated open-loop by `model` (None: dead reckoning) through `rollout`
    (`simulator`): from its first state after the model's window of measured rows, with the
    measured propeller, the measured rudder or the angle `rule` sets from the simulated
    heading. Columns COLUMNS and delta_r, the rudder angle used."""
    table = trial.states
    predict, scaler, history = simulator(model, trial.dt)
    rudder = table["delta_r"].to_numpy().copy()

    def ruled(rows, states, recorded, previous):
        commands, row = recorded.copy(), int(rows[0])
        rudder[row] = rule(row, float(states[0, HEADING]), float(previous[0, RUDDER]))
        commands[0, RUDDER] = rudder[row]
        return commands

    controls = None if rule is None else ruled
    steps = len(table) - history
    simulated = simulate_run(predict, table, scaler, history - 1, steps, history, controls)
    return simulated[COLUMNS].assign(delta_r=rudder[history - 1 :])


def zigzag_marks(
    t: np.ndarray, measured: np.ndarray, delta: np.ndarray, psi: np.ndarray, count: int = 2
) -> dict:
    """First `count` overshoot angles (deg) and the times the heading reached the switching angle
    (s) of the heading trace `psi`, under the measured rudder `delta`; the switching angles and
    turn directions are the `measured` heading's."""
    rows = reversals(delta)
    reference = np.degrees(wrap_angle(measured - measured[rows[0]]))
    change = np.degrees(wrap_angle(psi - psi[rows[0]]))
    marks = {}
    for i in range(1, min(count, len(rows) - 1) + 1):
        end = rows[i + 1] if i + 1 < len(rows) else len(t)
        turn = np.sign(reference[rows[i]])  # the direction the heading was going at the switch
        switch = abs(reference[rows[i]])
        marks[f"overshoot_{i}_deg"] = float(np.max(turn * change[rows[i] : end]) - switch)
        reached = np.flatnonzero(turn * change[rows[i - 1] : end] >= switch)
        marks[f"switch_{i}_s"] = float(t[rows[i - 1] + reached[0]]) if len(reached) else np.nan
    return marks


def trial_scores(measured: pd.DataFrame, simulated: pd.DataFrame, own_rudder: bool = False) -> dict:
    """The whole-run errors (`wholerun.run_errors`: heading, yaw-rate, track and surge RMSE),
    and the overshoots and switch times of both; `own_rudder`: the simulation set its
    rudder itself (the zigzag rule), so its marks come from its own reversals."""
    rows = measured.set_index("t").loc[simulated["t"]]
    t, delta = simulated["t"].to_numpy(), rows["delta_r"].to_numpy()
    scores = run_errors(measured, simulated)
    heading_measured = rows["psi"].to_numpy()
    measured_marks = zigzag_marks(t, heading_measured, delta, heading_measured)
    course = simulated["psi"].to_numpy()
    if own_rudder:
        predicted_marks = zigzag_marks(t, course, simulated["delta_r"].to_numpy(), course)
    else:
        predicted_marks = zigzag_marks(t, heading_measured, delta, course)
    for key, value in measured_marks.items():
        scores[f"measured_{key}"] = value
        scores[f"predicted_{key}"] = predicted_marks.get(key, np.nan)
    return scores


@dataclass(frozen=True)
class Helm:
    """How a vessel's zigzags were steered, from its fitted trials: the side a positive rudder
    turns its heading (`response`, +1 or -1) and the rows from the heading reaching the check
    angle to the rudder's first move back (`lag`)."""

    response: float
    lag: int

    @classmethod
    def of(cls, trials: list[Trial]) -> "Helm":
        """The sign most of `trials` show, and the median lag over their reversals (0 where no
        trial gives a check angle)."""
        responses, lags = [], []
        for trial in trials:
            rule = ZigzagRule.of(trial.table)
            responses.append(rule.response)
            if trial.check is not None:
                lags += reversal_lags(trial, rule)
        response = float(np.sign(np.median(responses)) or 1.0)
        return cls(response, int(np.median(lags)) if lags else 0)


def reversal_lags(trial: Trial, rule: ZigzagRule) -> list[int]:
    """Per reversal after the execute, the rows from the measured heading reaching the trial's
    check angle (to the side the rudder drove it) to the rudder's first move back."""
    rows = reversals(trial.table["delta_r"].to_numpy())
    change = wrap_angle(trial.table["psi"].to_numpy() - rule.psi0)
    lags = []
    for i in range(1, len(rows)):
        turn = rule.response * rule.side * (-1.0) ** (i - 1)
        reached = np.flatnonzero(turn * change[rows[i - 1] : rows[i] + 1] >= trial.check)
        lags += [int(rows[i] + 1 - rows[i - 1] - reached[0])] if len(reached) else []
    return lags


def given(trial: Trial, model: Trained | None) -> Trial:
    """What a prediction of `trial` by `model` may read (`Trial.given`): its states up to its
    first rudder execute, or through the model's first window where that is longer."""
    execute = int(reversals(trial.table["delta_r"].to_numpy())[0])
    return trial.given(max(execute + 1, reads(model)))


def nominal_rule(trial: Trial, helm: Helm) -> ZigzagRule:
    """The zigzag rule of a prediction of `trial`: reversing `helm.lag` rows after the heading
    reached its nominal check angle."""
    if trial.check is None:
        raise AuvidError(
            f"{trial.name}: no nominal check angle for the zigzag rule; give the run's check_deg "
            "in prepare.runs (an HSVA trial's header gives it: Z20/5 is 5 deg)"
        )
    rule = ZigzagRule.of(trial.table, trial.check, helm.response)
    rule.lag = helm.lag
    return rule


def simulate_both(
    model: Trained | None, trial: Trial, helm: Helm
) -> dict[str, tuple[pd.DataFrame, dict]]:
    """Predictions of the trial by `model` (`replay` of what `given` leaves of it) under each of
    `RUDDERS`, each with its `trial_scores` against the whole trial: the measured rudder, and
    a fresh `nominal_rule` steered as `helm` (a rule keeps the side it is on)."""
    known, both = given(trial, model), {}
    for rudder in RUDDERS:
        rule = nominal_rule(known, helm) if rudder == "zigzag rule" else None
        simulated = replay(model, known, rule)
        both[rudder] = simulated, trial_scores(trial.table, simulated, own_rudder=rule is not None)
    return both
