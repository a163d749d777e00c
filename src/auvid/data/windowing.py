"""Windows for the one-step model (paper Eq. 21-23), as docs/definitions.md defines them.

A window ending at row k holds the normalised inputs of rows k-T+1 .. k (the 9 non-position
states phi..r and the 3 commands) and targets the normalised change of all 12 states from row k
to row k+1, the heading change wrapped. Windows never cross a segment boundary. They are built at
the longest time step of the search space; a shorter time step T is the slice [:, -T:], so every
configuration is scored on the same targets. Rows of history before that (`window.history`) are
for the gray-box's actuator lags, which must forget where they started.
"""

from pathlib import Path

import numpy as np
import pandas as pd

from auvid.data.scaling import MinMaxScaler
from auvid.errors import AuvidError
from auvid.physics.kinematics import wrap_angle
from auvid.physics.vehicle import CONTROL_NAMES, STATE_NAMES

FEATURE_NAMES = STATE_NAMES[3:] + CONTROL_NAMES
TARGET_NAMES = STATE_NAMES
HEADING = STATE_NAMES.index("psi")


def window_ends(segment: np.ndarray, length: int) -> np.ndarray:
    """Rows k whose window (k-length+1 .. k) and next row k+1 all lie in one segment."""
    k = np.arange(length - 1, len(segment) - 1)
    return k[segment[k - length + 1] == segment[k + 1]]


def state_changes(states: np.ndarray) -> np.ndarray:
    """Row-to-row change of the 12 states (N-1, 12), heading change wrapped to [-pi, pi)."""
    change = np.diff(states, axis=0)
    change[:, HEADING] = wrap_angle(change[:, HEADING])
    return change


def window_rows(segment: np.ndarray, ends: np.ndarray, length: int) -> np.ndarray:
    """Row indices (n, length) of the windows ending at rows `ends`; a row before its window's
    segment (contiguous labels) is the segment's first row."""
    first = np.r_[True, segment[1:] != segment[:-1]]
    segment_start = np.maximum.accumulate(np.where(first, np.arange(len(segment)), 0))
    return np.maximum(ends[:, None] + np.arange(1 - length, 1), segment_start[ends][:, None])


def make_windows(
    table: pd.DataFrame, scaler: MinMaxScaler, length: int, history: int = 0
) -> dict[str, np.ndarray]:
    """Inputs (n, history + length, 12), targets (n, 12) (float32) and the time of each window's
    last row. Windows end where `length` rows and the next fit in a segment; the `history` rows
    before them (what the gray-box's actuator lags read) repeat the segment's first row where
    they would reach before it."""
    segment = table["segment"].to_numpy()
    ends = window_ends(segment, length)
    features = scaler.select(FEATURE_NAMES).transform(table[list(FEATURE_NAMES)].to_numpy())
    changes = scaler.select(TARGET_NAMES).scale_change(
        state_changes(table[list(TARGET_NAMES)].to_numpy())
    )
    rows = window_rows(segment, ends, history + length)
    return {
        "inputs": np.ascontiguousarray(features[rows], dtype=np.float32),
        "targets": changes[ends].astype(np.float32),
        "t": table["t"].to_numpy()[ends],
    }


def load_windows(path: str | Path) -> dict[str, np.ndarray]:
    """One split written by the window stage: inputs, targets, t and the names."""
    with np.load(path) as data:
        return {key: data[key] for key in data.files}


PAPER_SHARE = 4000 / 4990  # the paper's split: 4000 of its 4990 windows train


def train_count(n_windows: int, n_train: int | float | str, length: int) -> int:
    """`window.n_train` as a number of training windows: a count, a share (0 < x < 1), or
    `paper` (the paper's share, 4000 of 4990: exactly 4000 on the simulated log)."""
    share = PAPER_SHARE if n_train == "paper" else n_train
    count = n_train if isinstance(n_train, int) else round(share * n_windows)
    if not 1 <= count < n_windows:
        raise AuvidError(
            f"window.n_train = {n_train!r} gives {count} training windows, but the "
            f"identification log gives {n_windows} windows at time step {length}; use fewer, "
            "or a share of them (e.g. 0.8, or `paper`), so that some train and some validate"
        )
    return count


def training_rows(segment: np.ndarray, length: int, n_train: int) -> int:
    """Number of leading rows that the first `n_train` windows touch: the training part, on which
    the scaler is fitted. No later window's target uses any of those rows as its next state."""
    ends = window_ends(segment, length)
    if len(ends) <= n_train:
        raise AuvidError(
            f"window.n_train = {n_train}, but the identification log gives {len(ends)} windows "
            f"at time step {length}; lower window.n_train below that so that some validate"
        )
    return int(ends[n_train - 1]) + 2


def split(windows: dict[str, np.ndarray], n_train: int) -> tuple[dict, dict]:
    """Chronological split: the first n_train windows train, the rest validate."""
    head = {k: v[:n_train] for k, v in windows.items()}
    tail = {k: v[n_train:] for k, v in windows.items()}
    return head, tail


def source_log(prepared_dir: str | Path, split: str) -> Path:
    """The prepared log a split's windows were cut from: test.csv for `test`; for `val`, val.csv
    where prepare wrote one (its val runs), else the identification log (its tail); ident.csv
    for `train`."""
    folder = Path(prepared_dir)
    if split == "test":
        return folder / "test.csv"
    if split == "val" and (folder / "val.csv").exists():
        return folder / "val.csv"
    return folder / "ident.csv"
