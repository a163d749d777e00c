"""The HSVA free-running trial format (`.dat`, data/external/kvlcc2_hsva/README.md): 4 header lines
(cp1252), then 12 whitespace-separated columns: t (s), x0, y0 (m, earth-fixed), psi (deg), the
earth-fixed velocities dx0/dt, dy0/dt (m/s), r (deg/s), phi (deg), the rudder angle (deg), the
propeller speed (rev/s), its thrust (N) and torque (N m).

A trial is read into SI units and the body frame: angles in radians, the earth-fixed velocities
rotated by the heading into surge u and sway v (the horizontal plane: a surface ship has no
depth, pitch, heave or pitch rate to record).
"""

import re
from pathlib import Path

import numpy as np
import pandas as pd

from auvid.errors import AuvidError

HEADER_LINES = 4
RAW = ["t", "x", "y", "psi", "x_dot", "y_dot", "r", "phi", "delta_r", "n", "thrust", "torque"]
DEGREES = ["psi", "r", "phi", "delta_r"]
COLUMNS = ["t", "x", "y", "psi", "u", "v", "r", "phi", "delta_r", "n", "thrust", "torque"]


def read_hsva(path: str | Path) -> pd.DataFrame:
    """A trial as `COLUMNS` (SI units, body-frame u and v, n in rev/s)."""
    path = Path(path)
    try:
        raw = pd.read_csv(path, sep=r"\s+", skiprows=HEADER_LINES, header=None, encoding="cp1252")
    except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
        raise AuvidError(
            f"{path}: not an HSVA trial ({exc}); expected 4 header lines, then 12 numeric columns"
        ) from None
    if raw.shape[1] != len(RAW):
        raise AuvidError(
            f"{path}: {raw.shape[1]} columns where an HSVA trial has {len(RAW)} ({', '.join(RAW)})"
        )
    raw.columns = RAW
    numbers = raw.apply(pd.to_numeric, errors="coerce")
    bad = numbers.isna().any(axis=1)
    if bad.any():
        line = HEADER_LINES + 1 + int(np.flatnonzero(bad)[0])
        column = numbers.columns[numbers.loc[bad.idxmax()].isna()][0]
        raise AuvidError(f"{path}, line {line}: {column} is not a number; fix or drop the row")
    numbers[DEGREES] = np.radians(numbers[DEGREES])
    return body_velocities(numbers)[COLUMNS]


def body_velocities(numbers: pd.DataFrame) -> pd.DataFrame:
    """`numbers` with the earth-fixed velocities x_dot, y_dot rotated by the heading psi into
    the body's u (ahead) and v (starboard)."""
    cos, sin = np.cos(numbers["psi"]), np.sin(numbers["psi"])
    numbers["u"] = cos * numbers["x_dot"] + sin * numbers["y_dot"]
    numbers["v"] = -sin * numbers["x_dot"] + cos * numbers["y_dot"]
    return numbers


def check_angle(path: str | Path) -> float | None:
    """A zigzag trial's nominal check angle (deg) from its header's name of the manoeuvre
    (`Z20°/5°`: 5), None where the header names none."""
    with open(path, encoding="cp1252") as file:
        header = [next(file, "") for _ in range(HEADER_LINES)]
    found = re.search(r"\bZ\s*\d+(?:\.\d+)?\W*/\s*(\d+(?:\.\d+)?)", " ".join(header))
    return float(found.group(1)) if found else None
