"""The gray-box's start state: a fixed-gain observer along the window (docs/graybox.md, "The
start state"). A rollout from the recorded state carries the reading's noise into every step: a roll
angle off by its noise excites a roll oscillation the vehicle never had, a velocity off by its
noise moves the position all along. The observer runs the model over the window's last `rows`
rows, each step's prediction moved towards the reading by a gain (one for roll and pitch, one
for u..r; 1 is the reading itself), and the rollout starts from its estimate at the last row.
"""

import copy
import itertools

import numpy as np
import pandas as pd

from auvid.data.scaling import MinMaxScaler
from auvid.models.library import advanced, lagged
from auvid.models.rollout import multistep_errors, rollout, start_rows

OBSERVED = [3, 4, 6, 7, 8, 9, 10, 11]  # phi, theta, u..r among the 12 states


def estimate(family, windows: np.ndarray, rows: int, gains: list[float]) -> np.ndarray:
    """phi, theta, u..r (n, 8) at the last row of normalised windows (n, T, 12), observed over
    their last `rows` rows with `gains` (attitude, velocities)."""
    return observe(family, *family.readings(windows), rows, gains)


def observe(
    family, readings: np.ndarray, commands: np.ndarray, rows: int, gains: list[float]
) -> np.ndarray:
    """`estimate` from the windows' readings (n, T, 8: phi, theta, u..r) and commands (n, T, 3),
    as `GrayboxFamily.readings` gives them."""
    gain = np.repeat(np.asarray(gains, dtype=float), [2, 6])
    first = readings.shape[1] - min(rows, readings.shape[1])
    state, tau = readings[:, first], np.asarray(family.lags_s)
    for j in range(first + 1, readings.shape[1]):
        actuators = lagged(commands[:, :j], family.dt, tau)  # over the step after row j - 1
        predicted = advanced(state, family.step(state, actuators), family.dt)
        state = predicted + gain * (readings[:, j] - predicted)
    return state


def choose_observer(
    family,
    windows: dict[str, np.ndarray],
    table: pd.DataFrame,
    scaler: MinMaxScaler,
    horizon: int,
    rows: int,
    attitude: list[float],
    velocity: list[float],
) -> tuple[dict | None, pd.DataFrame]:
    """The observer (rows, gains of `attitude` x `velocity`) whose rollouts from the val windows
    have the lowest M^H after `horizon` steps against the recorded states (None: the gains 1,
    the recorded state), and every candidate's scores (`chosen` marks the one kept)."""
    starts = start_rows(table, windows["t"], horizon)
    length, scores = windows["inputs"].shape[1], []
    for pair in itertools.product(attitude, velocity):
        candidate = copy.copy(family)
        candidate.observer = {"rows": rows, "gains": list(pair)}
        predict = candidate.predictor(candidate.regress)
        path, changes = rollout(predict, table, scaler, starts, horizon, length)
        (errors,) = multistep_errors(path, changes, table, scaler, starts, [horizon])
        scores.append({"attitude_gain": pair[0], "velocity_gain": pair[1]} | errors)
    scores = pd.DataFrame(scores)
    best = scores.loc[scores["m_h"].fillna(np.inf).idxmin()]  # a diverged rollout: the worst
    scores["chosen"] = scores.index == best.name
    chosen = [float(best["attitude_gain"]), float(best["velocity_gain"])]
    return (None if chosen == [1.0, 1.0] else {"rows": rows, "gains": chosen}), scores
