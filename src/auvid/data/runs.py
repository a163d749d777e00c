"""A vehicle's runs (`prepare.runs`, as the prepare stage cleaned them) as whole trials, each in
the channels of a surface craft in SI units and the body frame (t, x, y, psi, u, v, r, phi,
delta_r, n: s, m, rad, m/s, rad/s, rpm) with its role: `ident` runs identify, `val` runs choose
every setting, `test` runs are reported. A trial is never cut: windows and simulations stay
inside one.
"""

import json
from dataclasses import dataclass, field, replace
from functools import cached_property
from pathlib import Path

import numpy as np
import pandas as pd

from auvid.data.profiles import PROFILES
from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import make_windows
from auvid.errors import AuvidError
from auvid.physics.vehicle import CONTROL_NAMES, STATE_NAMES

CHANNELS = ("t", "x", "y", "psi", "u", "v", "r", "phi", "delta_r", "n")
INPUTS = ("t", "delta_r", "n")  # what a prediction of a trial reads whole
ALL_CHANNELS = (*STATE_NAMES, *CONTROL_NAMES)
GAP = 10  # sampling intervals between two trials' windows: no run of windows spans both


@dataclass(frozen=True)
class Trial:
    name: str  # the file's stem
    role: str
    table: pd.DataFrame  # CHANNELS (phi 0 where it is not logged)
    check: float | None = None  # a zigzag's nominal check angle (rad), where the run gives it
    dt: float = field(init=False)  # the sampling interval, s

    def __post_init__(self):
        object.__setattr__(self, "dt", float(np.median(np.diff(self.table["t"]))))

    def given(self, rows: int) -> "Trial":
        """The trial as a prediction of it may read it: its inputs (INPUTS) whole, its states
        in the first `rows` rows only (NaN after them)."""
        table = self.table.copy()
        table.loc[rows:, [c for c in CHANNELS if c not in INPUTS]] = np.nan
        return replace(self, table=table)

    @cached_property
    def states(self) -> pd.DataFrame:
        """The trial as the pipeline's states and commands: t, the 12 states and 3 commands of
        a 6-DOF craft (those outside the `surface` profile 0, roll included) and one segment."""
        surface, table = PROFILES["surface"], self.table
        channels = {c: table[c].to_numpy(float) if c in surface else 0.0 for c in ALL_CHANNELS}
        return pd.DataFrame({"t": table["t"].to_numpy(float), **channels, "segment": 0})


def prepared_runs(prepared_dir: str | Path, roles: tuple[str, ...]) -> list[Trial]:
    """The runs of the splits `roles` of a prepared folder (the prepare stage's logs of
    `prepare.runs`, cleaned run by run), one Trial per segment, named by its run (runs.json),
    its time from 0 at its first row, with its nominal check angle where the run gives one."""
    folder = Path(prepared_dir)
    if not (folder / "runs.json").exists():
        raise AuvidError(
            f"{folder}: no runs.json; graybox.selection and evaluate.zigzag score whole runs: "
            "set prepare.source: runs and list the runs in prepare.runs"
        )
    names = json.loads((folder / "runs.json").read_text())
    trials = []
    for role in (r for r in roles if r in names):
        table = pd.read_csv(folder / f"{role}.csv")
        for segment, rows in table.groupby("segment", sort=True):
            name = names[role][int(segment)]
            if names[role].count(name) > 1:  # a run that a long gap cut in two
                name = f"{name}#{names[role][: int(segment) + 1].count(name)}"
            run = rows.assign(t=rows["t"] - rows["t"].iloc[0])[list(CHANNELS)]
            check = names.get("check_deg", {}).get(names[role][int(segment)])
            check = None if check is None else float(np.radians(check))
            trials.append(Trial(name, role, run.reset_index(drop=True), check))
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
