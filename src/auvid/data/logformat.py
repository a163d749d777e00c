"""The one CSV log format of every trajectory, simulated or recorded on a vehicle, and reading it.

Columns (SI units): t [s]; x y z [m, NED, z down]; phi theta psi [rad, psi unwrapped];
u v w [m/s, body]; p q r [rad/s, body]; n [rpm]; delta_r delta_s [rad].
A field log with other names or units is read through `prepare.columns`, `prepare.angle_unit`,
`prepare.propeller_unit` and `prepare.speed_unit`; one that records only some channels declares
them with `prepare.profile` (auvid.data.profiles), and the others are set to 0. A tank trial in
the HSVA format (`prepare.format: hsva`, auvid.data.hsva) is read into the same columns. A log
with the earth-fixed velocities x_dot, y_dot (north, east) in place of u, v has them turned into
the body frame by its heading.
"""

import difflib
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pandera.pandas as pa

from auvid.data.coarse import kinematic_positions, rebuilt_time
from auvid.data.consistency import KNOT
from auvid.data.hsva import body_velocities, check_angle, read_hsva
from auvid.errors import AuvidError
from auvid.physics.vehicle import CONTROL_NAMES, STATE_NAMES

LOG_COLUMNS = ("t", *STATE_NAMES, *CONTROL_NAMES)
ANGLE_COLUMNS = ("phi", "theta", "psi", "p", "q", "r", "delta_r", "delta_s")
CSV_FLOAT_FORMAT = "%.10g"
# Names field logs often use, so that a missing column can be matched to what is there.
ALIASES = {"time": "t", "roll": "phi", "pitch": "theta", "yaw": "psi", "heading": "psi"}
ALIASES |= {"depth": "z", "rpm": "n", "rps": "n", "rudder": "delta_r", "elevator": "delta_s"}

NUMERIC = pa.DataFrameSchema({c: pa.Column(float, coerce=True, nullable=True) for c in LOG_COLUMNS})


def _at_most(limit: float, hint: str) -> pa.Check:
    # The 99th percentile, not the maximum, so that a few spikes do not look like a unit error.
    return pa.Check(lambda s: bool(s.abs().quantile(0.99) <= limit), error=hint)


def _plausible(*checks: pa.Check) -> pa.Column:
    return pa.Column(checks=list(checks), nullable=True)


_DEG = "looks like degrees; set prepare.angle_unit: deg"
_RPS = pa.Check(  # under 40 "rpm" is a log in rev/s (a ship turns 50-120 rpm, a model 5-40 rps)
    lambda s: bool(s.abs().max() == 0 or s.abs().quantile(0.99) >= 40),
    error="looks like rev/s (under 40 rpm); set prepare.propeller_unit: rps",
)
PLAUSIBLE = pa.DataFrameSchema(  # limits in SI units, after the unit options are applied
    {
        "phi": _plausible(_at_most(math.pi / 2, _DEG)),
        "theta": _plausible(_at_most(math.pi / 2, _DEG)),
        "delta_r": _plausible(_at_most(0.7, _DEG)),
        "delta_s": _plausible(_at_most(0.7, _DEG)),
        "p": _plausible(_at_most(math.pi, _DEG + " (deg/s)")),
        "q": _plausible(_at_most(math.pi, _DEG + " (deg/s)")),
        "r": _plausible(_at_most(math.pi, _DEG + " (deg/s)")),
        "u": _plausible(_at_most(20.0, "is not in m/s")),
        "n": _plausible(
            _at_most(1e4, "exceeds 10000 rpm; if it is in rpm, set prepare.propeller_unit: rpm"),
            _RPS,
        ),
    }
)


def read_log(
    path: str | Path,
    columns: dict[str, str] | None = None,
    angle_unit: str = "rad",
    propeller_unit: str = "rpm",
    min_rows: int = 2,
    time_unit: str = "s",
    dt: float | None = None,
    channels: tuple[str, ...] = STATE_NAMES + CONTROL_NAMES,
    log_format: str = "csv",
    speed_unit: str = "m/s",
) -> pd.DataFrame:
    """Read a log into the log format (float columns in LOG_COLUMNS order, SI units). The
    delimiter (comma, semicolon, tab or bar) is taken from the header; `t` may be seconds,
    milliseconds (`time_unit: ms`) or timestamps (ISO 8601: seconds from the first). Only the
    declared `channels` are read; the other states and commands are 0 (not recorded).

    A time column printed coarsely (it repeats while the rows come at a constant rate) is
    rebuilt from the row index, and the positions then from the kinematics (data/coarse.py).

    Raises AuvidError with the file, the column or row, and the fix for: an unreadable or empty
    file, too few rows, a missing column, a non-numeric value, a time column that cannot order
    the rows or whose step does not fit `dt` (milliseconds read as seconds), and units that are
    not plausible.
    """
    path = Path(path)
    try:
        if log_format == "hsva":  # the HSVA tank's .dat trials, in SI units and rev/s
            raw = read_hsva(path)
        else:
            raw = pd.read_csv(path, skipinitialspace=True, sep=_delimiter(path))
    except FileNotFoundError:
        raise AuvidError(f"{path}: file not found; check prepare.source") from None
    except pd.errors.EmptyDataError:
        raise AuvidError(f"{path}: the file is empty; it needs a header row and data") from None
    except pd.errors.ParserError as exc:
        raise AuvidError(f"{path}: not a readable CSV table ({exc})") from None
    raw = raw.rename(columns=lambda c: str(c).strip()).rename(columns=columns or {})
    if {"x_dot", "y_dot", "psi"} <= set(raw) and not {"u", "v"} & set(raw):  # earth-fixed
        numbers = raw[["x_dot", "y_dot", "psi"]].apply(pd.to_numeric, errors="coerce")
        numbers["psi"] *= np.pi / 180 if angle_unit == "deg" else 1.0
        raw = raw.assign(**body_velocities(numbers)[["u", "v"]])
    _require_columns(path, raw, ("t", *channels))
    raw = raw.assign(**{c: 0.0 for c in LOG_COLUMNS[1:] if c not in channels})
    if len(raw) < min_rows:
        raise AuvidError(
            f"{path}: {len(raw)} data rows; at least {min_rows} are needed (prepare.min_rows)"
        )
    raw["t"] = _seconds(raw["t"], time_unit)
    try:
        table = NUMERIC.validate(raw[list(LOG_COLUMNS)], lazy=True)
    except pa.errors.SchemaErrors as exc:
        raise AuvidError(_first_bad_value(path, exc.failure_cases)) from None
    _require_orderable_time(path, table["t"], dt)
    empty = [c for c in ("t", *channels) if table[c].isna().all()]
    if empty:
        raise AuvidError(f"{path}: column '{empty[0]}' holds no values; fill it or drop the log")
    if angle_unit == "deg":
        table[list(ANGLE_COLUMNS)] = np.radians(table[list(ANGLE_COLUMNS)])
    if propeller_unit == "rps":
        table["n"] *= 60.0
    if speed_unit == "kn":
        table[["u", "v", "w"]] *= KNOT
    rebuilt = rebuilt_time(table["t"].to_numpy()) if table["t"].notna().all() else None
    if rebuilt is not None:  # printed with too few digits: the rows' constant rate is the truth
        print(
            f"{path}: column 't' repeats while the rows come at a constant rate (printed "
            f"coarsely): time rebuilt from the row index, {rebuilt[1] - rebuilt[0]:.4g} s a row; "
            "x and y from the velocities and heading"
        )
        table["t"] = rebuilt
        if {"x", "y", "psi", "u", "v"} <= set(channels):
            table = kinematic_positions(table)
    try:
        PLAUSIBLE.validate(table, lazy=True)
    except pa.errors.SchemaErrors as exc:
        case = exc.failure_cases.iloc[0]
        raise AuvidError(f"{path}: column '{case['column']}' {case['check']}") from None
    return table


def nominal_check(path: str | Path, log_format: str) -> float | None:
    """A zigzag log's nominal check angle (deg) where its format records one (an HSVA trial's
    header), else None."""
    return check_angle(path) if log_format == "hsva" else None


def _require_columns(path: Path, raw: pd.DataFrame, needed: tuple[str, ...]) -> None:
    missing = [c for c in needed if c not in raw.columns]
    if not missing:
        return
    spare = [c for c in raw.columns if c not in LOG_COLUMNS]
    name = missing[0]
    aliases = [c for c in spare if ALIASES.get(c.lower().split("_")[0]) == name]
    close = aliases or difflib.get_close_matches(name, spare, n=1, cutoff=0.5)
    seen = f"; found '{close[0]}'" if close else ""
    mapping = f"{{{close[0] if close else 'your_name'}: {name}}}"
    raise AuvidError(
        f"{path}: column '{name}' is missing{seen} (missing: {', '.join(missing)}); rename it or "
        f"map it with prepare.columns: {mapping}; a vehicle that does not record it declares "
        "the channels it has with prepare.profile (surface: x y psi u v r n delta_r, or a list)"
    )


def _first_bad_value(path: Path, cases: pd.DataFrame) -> str:
    case = cases.dropna(subset=["index"]).sort_values("index").iloc[0]
    row = int(case["index"])
    return (
        f"{path}: column '{case['column']}', data row {row + 1} (line {row + 2}): "
        f"{case['failure_case']!r} is not a number; correct or delete that row"
    )


def _delimiter(path: Path) -> str:
    """The separator the header line uses most, of comma, semicolon, tab and bar."""
    try:
        with open(path, encoding="utf-8", errors="replace") as file:
            header = file.readline()
    except (FileNotFoundError, IsADirectoryError):
        return ","  # read_csv reports it
    return max([",", ";", "\t", "|"], key=header.count)


def _seconds(t: pd.Series, time_unit: str) -> pd.Series:
    """`t` as seconds: numbers in `time_unit`, or timestamps as seconds from the first."""
    numbers = pd.to_numeric(t, errors="coerce")
    if numbers.notna().sum() < 0.5 * t.notna().sum():  # mostly not numbers: timestamps?
        stamps = pd.to_datetime(t, errors="coerce", utc=True, format="ISO8601")
        if stamps.notna().sum() >= 0.5 * t.notna().sum():
            seconds = (stamps - stamps.dropna().iloc[0]).dt.total_seconds()
            return seconds.where(stamps.notna(), t)  # unparsed entries stay, to be reported
        return t
    return t.where(numbers.isna(), numbers / 1000.0) if time_unit == "ms" else t


def _require_orderable_time(path: Path, t: pd.Series, dt: float | None) -> None:
    if t.notna().sum() < 2 or t.nunique() < 2:
        raise AuvidError(
            f"{path}: column 't' is constant or empty, so it cannot order the rows; "
            "it must hold the sample time in seconds"
        )
    step = float(np.median(np.abs(np.diff(t.dropna().to_numpy()))))
    if dt is not None and step > 50 * dt:
        raise AuvidError(
            f"{path}: column 't' advances by {step:g} per sample, {step / dt:.0f} times "
            f"prepare.dt = {dt} s: it looks like milliseconds; set prepare.time_unit: ms (or "
            "give t in seconds)"
        )


def write_log(table: pd.DataFrame, path: str | Path) -> None:
    table.to_csv(path, index=False, float_format=CSV_FLOAT_FORMAT)
