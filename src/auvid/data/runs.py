"""A vessel's trials, each read into the channels of a surface craft in SI units and the body frame
(t, x, y, psi, u, v, r, phi, delta_r, n: s, m, rad, m/s, rad/s, rev/s), checked against its own
kinematics, and given its role: `ident` trials identify, the `val` trial chooses every setting,
`test` trials are reported. A trial is never cut: windows and simulations stay inside one.

Two formats: the HSVA free-running format (auvid.data.hsva), and any CSV whose columns and units
are named in params (`read.columns`, `read.units`), so that a logger's format is a params block.
"""

from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np
import pandas as pd

from auvid.data.consistency import KNOT, check_kinematics
from auvid.data.hsva import body_velocities, read_hsva
from auvid.data.profiles import PROFILES
from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import make_windows
from auvid.errors import AuvidError
from auvid.physics.vehicle import CONTROL_NAMES, STATE_NAMES
from auvid.vesselparams import Read, VesselParams

CHANNELS = ("t", "x", "y", "psi", "u", "v", "r", "phi", "delta_r", "n")
REQUIRED = ("t", "x", "y", "psi", "r", "delta_r", "n")  # and u, v or x_dot, y_dot
ALL_CHANNELS = (*STATE_NAMES, *CONTROL_NAMES)
GAP = 10  # sampling intervals between two trials' windows: no run of windows spans both
TO_SI = {"ms": 1e-3, "kn": KNOT, "deg": np.pi / 180, "deg/s": np.pi / 180, "rpm": 1 / 60}


@dataclass(frozen=True)
class Trial:
    name: str  # the file's stem
    role: str
    table: pd.DataFrame  # CHANNELS (phi 0 where it is not logged)
    dt: float = field(init=False)  # the sampling interval, s

    def __post_init__(self):
        object.__setattr__(self, "dt", float(np.median(np.diff(self.table["t"]))))

    @cached_property
    def states(self) -> pd.DataFrame:
        """The trial as the pipeline's states and commands: t, the 12 states and 3 commands of
        a 6-DOF craft (those outside the `surface` profile 0, roll included) and one segment."""
        surface, table = PROFILES["surface"], self.table
        channels = {c: table[c].to_numpy(float) if c in surface else 0.0 for c in ALL_CHANNELS}
        return pd.DataFrame({"t": table["t"].to_numpy(float), **channels, "segment": 0})


def read_csv_run(path: Path, read: Read) -> pd.DataFrame:
    """A CSV trial through the column map and units of `read`."""
    try:
        raw = pd.read_csv(path, sep=None, engine="python")
    except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
        raise AuvidError(f"{path}: not a readable CSV ({exc})") from None
    table = raw.rename(columns=read.columns)
    missing = [c for c in REQUIRED if c not in table]
    if not {"u", "v"} <= set(table) and not {"x_dot", "y_dot"} <= set(table):
        missing.append("u and v (or x_dot and y_dot)")
    if missing:
        raise AuvidError(
            f"{path}: no channel {', '.join(missing)} (columns: {', '.join(map(str, raw))}); "
            "map the log's columns to them in read.columns, e.g. {heading: psi}"
        )
    numbers = table.apply(pd.to_numeric, errors="coerce")
    for channel, unit in read.units.items():
        numbers[channel] = numbers[channel] * TO_SI.get(unit, 1.0)
    return numbers if "u" in numbers else body_velocities(numbers)


def read_trial(path: str | Path, role: str, read: Read) -> Trial:
    """One trial, read, checked (no missing value, time increasing, kinematics consistent)."""
    path = Path(path)
    table = read_hsva(path) if read.format == "hsva" else read_csv_run(path, read)
    table = table.assign(phi=table.get("phi", 0.0))[list(CHANNELS)]
    bad = table.isna().any(axis=1)
    if bad.any():
        column = table.columns[table[bad].iloc[0].isna()][0]
        raise AuvidError(
            f"{path}: row {int(np.flatnonzero(bad)[0]) + 1} has no number for '{column}'; "
            "fix or drop the row"
        )
    if not (np.diff(table["t"]) > 0).all():
        raise AuvidError(f"{path}: the time 't' does not increase row by row; sort the log")
    check_kinematics(table, str(path))
    return Trial(path.stem, role, table.reset_index(drop=True))


def read_trials(
    params: VesselParams, roles: tuple[str, ...] = ("ident", "val", "test")
) -> list[Trial]:
    """The trials of `params.runs` with one of `roles`, in their order; all at one sampling
    interval."""
    runs = [run for run in params.runs if run.role in roles]
    trials = [read_trial(run.path, run.role, params.read) for run in runs]
    rates = {round(trial.dt, 6) for trial in trials}
    if len(rates) > 1:
        raise AuvidError(
            f"the trials are sampled at {sorted(rates)} s; resample them to one interval"
        )
    return trials


def trial_scaler(trials: list[Trial]) -> MinMaxScaler:
    """The min-max scaler of the trials' states and commands (the `ident` trials': a network's
    normalisation, Eq. 23)."""
    return MinMaxScaler.fit(pd.concat([t.states for t in trials]), ALL_CHANNELS)


def trial_windows(trials: list[Trial], scaler: MinMaxScaler, length: int) -> dict[str, np.ndarray]:
    """The windows of `length` rows of every trial (`make_windows` of its `Trial.states`), one
    split: each trial's times after the last's and a gap, so that no window, and no run of
    windows a gray-box sums over, spans two trials."""
    splits, start = [], 0.0
    for trial in trials:
        windows = make_windows(trial.states, scaler, length)
        windows["t"] = windows["t"] - windows["t"][0] + start
        start = windows["t"][-1] + GAP * trial.dt
        splits.append(windows)
    return {key: np.concatenate([w[key] for w in splits]) for key in splits[0]}
