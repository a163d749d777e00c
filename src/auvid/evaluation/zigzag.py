"""Whole-trial scores of a simulated zigzag against the measured one (docs/vessels.md): heading,
yaw-rate and track RMSE over the whole trial, and the figures of merit SIMMAN compares, the first
and second overshoot angles and the times at which the heading reaches the switching angle.

The rudder's reversals are read from the measured rudder (the simulation replays it); the heading
change counts from the heading at the first rudder execute; the switching angle of reversal i is
the measured heading change at it. Overshoot i is how far the heading goes beyond that angle
before the next reversal, in degrees.
"""

import numpy as np
import pandas as pd

from auvid.physics.kinematics import wrap_angle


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
    return np.array(starts, dtype=int)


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


def trial_scores(measured: pd.DataFrame, simulated: pd.DataFrame) -> dict:
    """RMSE of heading (deg), yaw rate (deg/s), track (m) and surge (m/s) over the rows both
    cover, and the overshoots and switch times of both."""
    rows = measured.set_index("t").loc[simulated["t"]]
    heading = np.degrees(wrap_angle(simulated["psi"].to_numpy() - rows["psi"].to_numpy()))
    track = np.hypot(simulated["x"].to_numpy() - rows["x"], simulated["y"].to_numpy() - rows["y"])
    t, delta = simulated["t"].to_numpy(), rows["delta_r"].to_numpy()
    scores = {
        "heading_rmse_deg": float(np.sqrt(np.mean(heading**2))),
        "yaw_rate_rmse_deg_s": float(
            np.degrees(np.sqrt(np.mean((simulated["r"].to_numpy() - rows["r"]) ** 2)))
        ),
        "track_rmse_m": float(np.sqrt(np.mean(track**2))),
        "surge_rmse_m_s": float(np.sqrt(np.mean((simulated["u"].to_numpy() - rows["u"]) ** 2))),
    }
    heading_measured = rows["psi"].to_numpy()
    measured_marks = zigzag_marks(t, heading_measured, delta, heading_measured)
    predicted_marks = zigzag_marks(t, heading_measured, delta, simulated["psi"].to_numpy())
    for key, value in measured_marks.items():
        scores[f"measured_{key}"] = value
        scores[f"predicted_{key}"] = predicted_marks.get(key, np.nan)
    return scores
