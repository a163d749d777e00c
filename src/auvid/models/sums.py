"""The sums the gray-box regresses (docs/graybox.md): of terms and changes over runs of K
consecutive windows, never across a gap between a log's segments or a ship's trials."""

import numpy as np


def run_starts(t: np.ndarray, dt: float, steps: int) -> np.ndarray:
    """The first window of every run of `steps` consecutive windows (never across a gap)."""
    return np.flatnonzero(np.isclose(t[steps - 1 :] - t[: len(t) - steps + 1], (steps - 1) * dt))


def step_sums(values: np.ndarray, t: np.ndarray, dt: float, steps: int) -> np.ndarray:
    """Sums of `values` (n, k) over every run of `steps` consecutive windows."""
    return values[run_starts(t, dt, steps)[:, None] + np.arange(steps)].sum(axis=1)


def lagged_sums(
    x: np.ndarray, y: np.ndarray, t: np.ndarray, dt: float, steps: int, lag: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The sums of the terms x and the changes y over every run of `steps` windows with a run
    `lag` windows before it, the terms' sums over that run (instruments), and the first
    window of each."""
    starts = run_starts(t, dt, steps)
    later = starts[np.isin(starts - lag, starts)]
    later = later[np.isclose(t[later] - t[later - lag], lag * dt)]
    rows = later[:, None] + np.arange(steps)
    return x[rows].sum(axis=1), y[rows].sum(axis=1), x[rows - lag].sum(axis=1), later


def run_parts(t: np.ndarray, dt: float, first: np.ndarray) -> list[tuple[int, int]]:
    """Row ranges of the sums starting at windows `first` (in order) that lie in one run of
    windows `dt` apart (a log's segment, a ship's trial)."""
    run = np.r_[0, np.cumsum(~np.isclose(np.diff(t), dt))][first]
    ends = np.r_[np.flatnonzero(np.diff(run)) + 1, len(run)]
    return list(zip(np.r_[0, ends[:-1]], ends, strict=True))
