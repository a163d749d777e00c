"""The standard manoeuvres simulated from an identified model, open-loop from a steady approach
(IMO MSC.137(76), as SIMMAN compares them): the turning circle and the zigzag under the rule.

Each manoeuvre is a rollout of `zigzag.replay` over an `approach` run: the craft at a steady
speed on course 0, the propeller held, the rudder set by a rule from the execute on (`Turn`, or
`zigzag.ZigzagRule` reversing at the check angle). Turning circle (`turning_marks`): the advance
and transfer at 90 deg of heading change, the tactical diameter (the transfer at 180 deg), the
steady turning diameter (2 U / r at the end of the run), the speed loss and the times to 90 and
180 deg. Zigzag (`zigzag_figures`): each overshoot past the switching angle the rule reversed at
and past the nominal check angle (IMO's), the time to the first execute and to each overshoot's
peak, from the approach's start (the turning circle's times from its first simulated row);
lengths in the units of the model's states."""

from dataclasses import dataclass

import numpy as np
import pandas as pd

from auvid.data.runs import CHANNELS, Trial
from auvid.evaluation.zigzag import Trained, ZigzagRule, reads, replay, reversals, zigzag_marks


@dataclass
class Turn:
    """The turning circle's rudder: after the `execute` row to `angle` (rad) at `rate` (rad/s)."""

    execute: int
    angle: float
    rate: float
    dt: float

    def __call__(self, row: int, psi: float, delta: float) -> float:
        if row <= self.execute:
            return delta
        return float(delta + np.clip(self.angle - delta, -self.rate * self.dt, self.rate * self.dt))


def approach(speed: float, n: float, seconds: float, dt: float) -> Trial:
    """A run at `speed` ahead on course 0 with the propeller at `n` (the log format's rpm) and
    the rudder amidships, `seconds` long: what a manoeuvre's rule steers from its first rows."""
    t = np.arange(round(seconds / dt) + 1) * dt
    table = pd.DataFrame({c: np.zeros_like(t) for c in CHANNELS}).assign(t=t, x=speed * t)
    return Trial("approach", "test", table.assign(u=speed, n=n))


def turning_circle(
    model: Trained, speed: float, n: float, rudder: float, seconds: float, dt: float, rate: float
) -> tuple[pd.DataFrame, dict[str, float]]:
    """The path of a turn with the rudder at `rudder` (rad, its sign the side), put over at
    `rate` (rad/s) after the model's first window, and its `turning_marks`."""
    run = approach(speed, n, seconds, dt)
    path = replay(model, run, Turn(reads(model) - 1, rudder, rate, dt))
    return path, turning_marks(path)


def turning_marks(path: pd.DataFrame) -> dict[str, float]:
    """The turning circle's figures of merit (m, s; speed loss a share of the approach speed),
    NaN where the run ends before the heading has changed by 90 or 180 deg."""
    t, psi = path["t"].to_numpy(), np.unwrap(path["psi"].to_numpy())
    dx, dy = path["x"].to_numpy() - path["x"].iloc[0], path["y"].to_numpy() - path["y"].iloc[0]
    course, side = psi[0], np.sign(psi[-1] - psi[0]) or 1.0
    along = dx * np.cos(course) + dy * np.sin(course)
    across = side * (-dx * np.sin(course) + dy * np.cos(course))
    change = np.abs(psi - psi[0])
    speed = np.hypot(path["u"].to_numpy(), path["v"].to_numpy())
    marks = {}
    for degrees, names in ((90, ("advance_m", "transfer_m")), (180, (None, "tactical_diameter_m"))):
        reached = np.flatnonzero(change >= np.radians(degrees))
        at = reached[0] if len(reached) else None
        if names[0]:
            marks[names[0]] = float(along[at]) if at is not None else np.nan
        marks[names[1]] = float(across[at]) if at is not None else np.nan
        marks[f"time_to_{degrees}_deg_s"] = float(t[at] - t[0]) if at is not None else np.nan
    r_end = abs(float(path["r"].iloc[-1]))
    marks["steady_diameter_m"] = float(2 * speed[-1] / r_end) if r_end > 0 else np.inf
    marks["speed_loss"] = float(1 - speed[-1] / speed[0])
    return marks


def zigzag(
    model: Trained,
    speed: float,
    n: float,
    angle: float,
    check: float,
    seconds: float,
    dt: float,
    rate: float,
    switch: float | None = None,
) -> tuple[pd.DataFrame, dict[str, float]]:
    """The path of a zigzag under the rule: the rudder to `angle` (rad) to starboard after the
    model's first window, reversed at `rate` each time the heading has changed by `switch`
    (rad; by default the check angle `check`), and its `zigzag_figures`. The side a rudder
    turns the model is found by a short turn first."""
    execute = reads(model) - 1
    turned, _ = turning_circle(model, speed, n, angle, min(seconds, 20.0), dt, rate)
    response = float(np.sign(turned["psi"].iloc[-1] - turned["psi"].iloc[0])) or 1.0
    switch = check if switch is None else switch
    rule = ZigzagRule(execute, 1.0, angle, switch, rate, dt, 0.0, response)
    path = replay(model, approach(speed, n, seconds, dt), rule)
    return path, zigzag_figures(path, check)


def zigzag_figures(path: pd.DataFrame, check: float, count: int = 2) -> dict[str, float]:
    """The first `count` overshoots (deg) of a rule-driven zigzag past the switching angle at
    which the rule reversed (`zigzag_marks`) and past the nominal `check` angle (rad), the time
    to the first execute and to each overshoot's peak (s)."""
    t, delta, psi = (path[c].to_numpy() for c in ("t", "delta_r", "psi"))
    figures = zigzag_marks(t, psi, delta, psi, count)
    rows = reversals(delta)
    change = np.degrees(np.unwrap(psi) - np.unwrap(psi)[rows[0]])
    figures["time_to_execute_s"] = float(t[rows[0]])
    for i in range(1, min(count, len(rows) - 1) + 1):
        end = rows[i + 1] if i + 1 < len(rows) else len(t)
        turn = np.sign(change[rows[i]])
        peak = rows[i] + int(np.argmax(turn * change[rows[i] : end]))
        figures[f"overshoot_{i}_past_check_deg"] = float(turn * change[peak] - np.degrees(check))
        figures[f"time_to_overshoot_{i}_s"] = float(t[peak])
    return figures
