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
lengths in the units of the model's states. `standard_manoeuvres` (the evaluate stage's, with
`evaluate.manoeuvres`) runs them all for every method, from the approach of a vessel's trials, at
the model's scale and at the ship's by Froude's law (`physics.froude`)."""

from dataclasses import dataclass

import numpy as np
import pandas as pd

from auvid.data.runs import CHANNELS, Trial
from auvid.evaluation.zigzag import Trained, ZigzagRule, reads, replay, reversals, zigzag_marks
from auvid.physics.froude import froude_scaled
from auvid.schema import Manoeuvres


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


def trials_approach(trials: list[Trial]) -> dict[str, float]:
    """The approach a vessel's trials share: the medians of their surge speed and propeller
    speed at the first rudder execute, of their rudder rate (`ZigzagRule.of`) and of their step."""
    rows = [(t, int(reversals(t.table["delta_r"].to_numpy())[0])) for t in trials]
    return {
        "speed": float(np.median([t.table["u"].iloc[row] for t, row in rows])),
        "n": float(np.median([t.table["n"].iloc[row] for t, row in rows])),
        "rate": float(np.median([ZigzagRule.of(t.table).rate for t in trials])),
        "dt": float(np.median([t.dt for t in trials])),
    }


def standard_manoeuvres(
    models: dict[str, Trained | None], trials: list[Trial], cfg: Manoeuvres
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Every model's turning circles (`cfg.turns_deg`) and zigzags (`cfg.zigzags_deg`) from the
    trials' approach (`trials_approach`), `cfg.seconds` each, at the model's scale and at the
    ship's (x `cfg.scale`, Froude): their figures (a row per method, manoeuvre and scale;
    lengths also per ship length, `cfg.length_m` at the model's scale) and the turning
    circles' paths (t, x, y, psi per method, manoeuvre and scale)."""
    at = trials_approach(trials)
    speed, n, rate, dt = (at[k] for k in ("speed", "n", "rate", "dt"))
    scales = {"model": 1.0, "ship": cfg.scale}
    rows, paths = [], []
    for method, model in models.items():
        for angle in cfg.turns_deg:
            turn, name = np.radians(angle), f"turning circle {angle:+g} deg"
            path, _ = turning_circle(model, speed, n, turn, cfg.seconds, dt, rate)
            for scale, factor in scales.items():
                scaled, length = froude_scaled(path, factor), cfg.length_m * factor
                marks = turning_marks(scaled)
                marks |= {f"{k[:-2]}_per_length": v / length for k, v in marks.items()
                          if k.endswith("_m")}  # fmt: skip
                rows.append({"method": method, "manoeuvre": name, "scale": scale} | marks)
                path_rows = scaled[["t", "x", "y", "psi"]].assign(method=method, manoeuvre=name)
                paths.append(path_rows.assign(scale=scale))
        for angle, check in cfg.zigzags_deg:
            name, turns = f"zigzag {angle:g}/{check:g}", np.radians([angle, check])
            path, _ = zigzag(model, speed, n, *turns, cfg.seconds, dt, rate)
            for scale, factor in scales.items():
                figures = zigzag_figures(froude_scaled(path, factor), turns[1])
                rows.append({"method": method, "manoeuvre": name, "scale": scale} | figures)
        print(f"evaluate: {method}'s standard manoeuvres simulated")
    table = pd.DataFrame(rows)
    table.insert(3, "approach_speed_m_s", speed * np.sqrt(table["scale"].map(scales)))
    return table, pd.concat(paths, ignore_index=True).round(4)
