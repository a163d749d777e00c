"""Kinematic consistency of a log: does it move the way its own velocities and rates say?

Positions integrate the body velocities rotated by the attitude (Eq. 2), the Euler angles the
body rates (Eq. 4). Over every stretch of `BASELINE_S` inside one segment, the measured change
of each position and angle is compared with the integral of the rate that the other channels
imply; a channel whose motion they do not explain stops the log with one line naming it and
the likely fix. The fix is found by trying what usually goes wrong in a logger's export (angles
in degrees, east-north-up positions, z up, speeds in knots, two columns swapped) and naming the
one under which the log becomes consistent.

Works on any set of channels (a surface ship has no z, theta, w, p, q): a missing velocity,
rate or angle counts as zero, and only channels whose own rate is determined are judged.
"""

from collections.abc import Callable

import numpy as np
import pandas as pd

from auvid.errors import AuvidError
from auvid.physics.kinematics import body_to_ned, euler_rate_matrix, wrap_angle

INTEGRATED = ("x", "y", "z", "phi", "theta", "psi")  # channels whose rate the others give
# a channel is judged only where what drives its rate is logged
DRIVERS = {"x": ("u", "v"), "y": ("u", "v"), "z": ("w",), "phi": ("p",), "theta": ("q",)}
DRIVERS |= {"psi": ("r",)}
ANGLES = ("phi", "theta", "psi", "p", "q", "r")
BASELINE_S = 1.0  # long enough that sensor noise is small against the motion
MOVES = {"x": 0.05, "y": 0.05, "z": 0.05, "phi": 0.003, "theta": 0.003, "psi": 0.003}  # m, rad
TOLERANCE = 0.35  # rms misfit over rms motion above this: the channel disagrees
KNOT = 0.514444  # m/s


def implied_rates(table: pd.DataFrame) -> pd.DataFrame:
    """The rates of the positions and angles that the body velocities and rates give (Eq. 2 and
    4), row by row, a channel that is not logged counting as zero."""

    def channel(name: str) -> np.ndarray:
        return table[name].to_numpy(float) if name in table else np.zeros(len(table))

    phi, theta, psi = (channel(n) for n in ("phi", "theta", "psi"))
    velocity = np.stack([channel(n) for n in ("u", "v", "w")], axis=1)
    rates = np.stack([channel(n) for n in ("p", "q", "r")], axis=1)
    ned = np.einsum("nij,nj->ni", body_to_ned(phi, theta, psi), velocity)
    euler = np.einsum("nij,nj->ni", euler_rate_matrix(phi, theta), rates)
    return pd.DataFrame(np.hstack([ned, euler]), index=table.index, columns=list(INTEGRATED))


def misfits(table: pd.DataFrame) -> dict[str, float]:
    """For each judged channel, the rms of (measured - implied) change over BASELINE_S stretches
    divided by the rms of the larger of the two motions; channels that barely move are left out."""
    t = table["t"].to_numpy(float)
    segment = table["segment"].to_numpy() if "segment" in table else np.zeros(len(t))
    steps = max(1, round(BASELINE_S / np.median(np.diff(t))))
    start = np.arange(len(t) - steps)
    start = start[segment[start] == segment[start + steps]]
    rates = implied_rates(table).to_numpy()
    # the implied change: the trapezoidal integral of the rate from each start over `steps` rows
    pieces = 0.5 * (rates[1:] + rates[:-1]) * np.diff(t)[:, None]
    cumulative = np.vstack([np.zeros(rates.shape[1]), np.cumsum(pieces, axis=0)])
    implied = cumulative[start + steps] - cumulative[start]
    result = {}
    for j, name in enumerate(INTEGRATED):
        if name not in table or not all(d in table for d in DRIVERS[name]):
            continue
        values = table[name].to_numpy(float)
        measured = values[start + steps] - values[start]
        if name == "psi":
            measured = wrap_angle(measured)
        ok = np.isfinite(measured) & np.isfinite(implied[:, j])
        moved, said = measured[ok], implied[ok, j]
        scale = max(np.sqrt(np.mean(moved**2)), np.sqrt(np.mean(said**2)))
        if len(moved) and scale > MOVES[name]:
            result[name] = float(np.sqrt(np.mean((moved - said) ** 2)) / scale)
    return result


def _swap(a: str, b: str) -> Callable[[pd.DataFrame], pd.DataFrame]:
    return lambda table: table.rename(columns={a: b, b: a})


def _scaled(columns: tuple[str, ...], factor: float) -> Callable[[pd.DataFrame], pd.DataFrame]:
    return lambda table: table.assign(**{c: table[c] * factor for c in columns if c in table})


# what usually goes wrong in a logger's export, and the fix that says so
CANDIDATES: list[tuple[str, Callable[[pd.DataFrame], pd.DataFrame]]] = [
    ("the angles look like degrees: set prepare.angle_unit: deg", _scaled(ANGLES, np.pi / 180)),
    (
        "psi looks like degrees where the other angles are radians: convert psi to radians",
        _scaled(("psi",), np.pi / 180),
    ),
    (
        "z looks positive up: the log format's z is depth, positive down; negate it",
        _scaled(("z",), -1.0),
    ),
    (
        "x, y, z look east-north-up: map north to x and east to y (prepare.columns) and give z "
        "positive down",
        lambda table: _scaled(("z",), -1.0)(_swap("x", "y")(table)),
    ),
    (
        "u, v, w look like knots: set prepare.speed_unit: kn",
        _scaled(("u", "v", "w"), KNOT),
    ),
    ("u and v look swapped: map them the other way round in prepare.columns", _swap("u", "v")),
    ("x and y look swapped: map them the other way round in prepare.columns", _swap("x", "y")),
    ("phi and theta look swapped: map them the other way round", _swap("phi", "theta")),
    ("p and q look swapped: map them the other way round", _swap("p", "q")),
]


def check_kinematics(table: pd.DataFrame, source: str) -> dict[str, float]:
    """The misfit of every judged channel (see `misfits`); raises AuvidError naming the worst
    channel and the likely fix when any exceeds TOLERANCE."""
    found = misfits(table)
    bad = {name: e for name, e in found.items() if e > TOLERANCE}
    if not bad:
        return found
    worst = max(bad, key=bad.get)
    what = "the velocities rotated by the attitude" if worst in "xyz" else "the body rates"
    problem = (
        f"{source}: '{worst}' does not move as {what} say ({bad[worst]:.0%} of its motion "
        f"unexplained over {BASELINE_S:g} s; {', '.join(sorted(bad))} disagree)"
    )
    for fix, change in CANDIDATES:
        if all(e <= TOLERANCE for e in misfits(change(table)).values()):
            raise AuvidError(f"{problem}; {fix}")
    raise AuvidError(
        f"{problem}; check the unit, sign and frame of '{worst}' and of what drives it "
        f"({', '.join(DRIVERS[worst])}): positions NED in m, body velocities in m/s, angles and "
        "rates in rad"
    )
