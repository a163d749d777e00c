"""Logs printed with too few digits (a full-scale trial's table at three significant digits: its
time to 10 s past 1000 s, its positions to 10 m): the time rebuilt from the row index where the
rows come at a constant rate, and the positions then from the kinematics (the velocities rotated
by the heading, integrated), placed where they fit the printed ones best."""

import numpy as np
import pandas as pd

REPEATS = 0.1  # the share of rows whose time repeats the one before: a coarse print, not a slip


def rebuilt_time(t: np.ndarray) -> np.ndarray | None:
    """The time of each row at the log's constant rate (a line fitted to the row index), where
    its time column repeats (REPEATS of the rows or more) while every printed time is within the
    column's coarsest step of the rebuilt one: a time printed coarsely, not rows that came
    irregularly. None where the column does not repeat, goes back, or is not at a constant rate."""
    steps = np.diff(t)
    if len(t) < 3 or (steps < 0).any() or np.mean(steps == 0) < REPEATS or t[-1] <= t[0]:
        return None
    index = np.arange(len(t))
    slope, start = np.polyfit(index, t, 1)
    rebuilt = start + slope * index
    return rebuilt if np.abs(t - rebuilt).max() <= steps.max() else None


def kinematic_positions(table: pd.DataFrame) -> pd.DataFrame:
    """`table` (t, x, y, psi, u, v) with x and y the integral of the earth-fixed velocities
    (u, v rotated by psi; trapezoidal) plus the offsets that fit the recorded x and y in least
    squares."""
    cos, sin = np.cos(table["psi"].to_numpy()), np.sin(table["psi"].to_numpy())
    u, v, t = table["u"].to_numpy(), table["v"].to_numpy(), table["t"].to_numpy()
    smoothed = table.copy()
    for axis, rate in (("x", u * cos - v * sin), ("y", u * sin + v * cos)):
        path = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(t))])
        smoothed[axis] = path + np.mean(table[axis].to_numpy() - path)
    return smoothed
