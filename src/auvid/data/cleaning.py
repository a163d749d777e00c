"""Cleaning what real sensors produce, on a log already in the log format.

A single field log is first split in time (`split_tail`), on its raw rows, so that nothing of
the test part reaches the cleaning of the identification part; each part is then cleaned alone.
In order: drop rows without a time, sort out-of-order rows, drop duplicated timestamps, blank
non-finite readings, unwrap the heading, blank frozen readings and spikes, then resample every
channel onto the fixed grid t0 + k dt. A run of identical readings is frozen only where something
says the channel should have moved: its own noise (a noisy sensor never repeats exactly by
chance) or, for a position or an angle, the velocities or rates it integrates; a still vehicle,
a steady turn or a command held at its limit is not a stuck sensor. A constant or quantised
channel (many readings repeat the previous one) is never frozen, and the spike filter's scale
never falls below a floor per state group, so that a noise-free or filtered log is not
"repaired" at every kink; more spikes than a small share of one channel is an error naming the
channel and the params keys. A gap up to `max_gap_s` is bridged by interpolation (zero-order
hold for the commands, which are piecewise constant); a longer gap is never bridged: it ends a
segment, and windows never cross segments. Every row or cell touched is counted under its reason.
"""

from pathlib import Path

import numpy as np
import pandas as pd

from auvid.data.consistency import INTEGRATED, implied_rates
from auvid.data.logformat import LOG_COLUMNS, read_log
from auvid.data.profiles import declared
from auvid.errors import AuvidError
from auvid.params import Prepare
from auvid.physics.vehicle import CONTROL_NAMES, STATE_GROUPS, STATE_NAMES

ON_GRID = 0.25  # a sample within this fraction of dt of a grid time is a reading of that time
GROUP_OF = {n: g for g, names in STATE_GROUPS.items() for n in names}  # state -> its group
NATURAL_REPEATS = 0.05  # a channel whose readings repeat this often is constant or quantised
MAX_BLANKED = 0.05  # more spikes than this in one channel is an error, not a repair


def read_source(path: str | Path, cfg: Prepare, field: bool = True) -> pd.DataFrame:
    """A log read and validated with the `prepare` settings; a field log (not the simulator's)
    also with its column names, units and channels (`prepare.profile`)."""
    options = {}
    if field:
        options = {"columns": cfg.columns, "angle_unit": cfg.angle_unit}
        options |= {"propeller_unit": cfg.propeller_unit, "channels": declared(cfg.profile)}
        options |= {"speed_unit": cfg.speed_unit}
        if cfg.format == "hsva":  # its own units: SI, rev/s
            options |= {"angle_unit": "rad", "propeller_unit": "rps", "log_format": "hsva"}
            options |= {"speed_unit": "m/s"}
    return read_log(path, min_rows=cfg.min_rows, time_unit=cfg.time_unit, dt=cfg.dt, **options)


def join_runs(parts: list[pd.DataFrame], dt: float, gap_s: float) -> pd.DataFrame:
    """Cleaned runs as one log: each its own segment, each after the first shifted in time to
    start a whole number of steps, more than `gap_s`, after the run before it ends."""
    joined = parts[:1]
    for part in parts[1:]:
        start = joined[-1]["t"].iloc[-1] + dt * (np.floor(gap_s / dt) + 1)
        segment = joined[-1]["segment"].max() + 1
        shifted = part["t"] - part["t"].iloc[0] + start
        joined.append(part.assign(t=shifted, segment=part["segment"] + segment))
    return joined[0] if len(joined) == 1 else pd.concat(joined, ignore_index=True)


def clean_log(
    log: pd.DataFrame, cfg: Prepare, source: str = "the log", origin: float | None = None
) -> tuple[pd.DataFrame, dict[str, int]]:
    """Return (cleaned table with LOG_COLUMNS and a `segment` column, counts per reason). The
    grid is t0 + k dt from the first reading, or from `origin` (the first reading of the whole
    log, when `log` is a part of it: its grid times are then the whole log's, bit for bit)."""
    dt = cfg.dt
    counts = {"rows_in": len(log)}
    log = order_rows(log, dt, counts)
    sensors = blank_bad_readings(log, cfg, counts, source)
    t = log["t"].to_numpy()
    origin = t[0] if origin is None else origin
    first = int(np.ceil((t[0] - origin) / dt - ON_GRID))
    grid = origin + dt * np.arange(first, int(round((t[-1] - origin) / dt)) + 1)
    columns, filled, bridged = {"t": grid}, [], []
    for name in LOG_COLUMNS[1:]:
        hold = name in CONTROL_NAMES
        source = log[name] if hold else sensors[name]
        columns[name], ok, gap = resample(t, source.to_numpy(), grid, dt, cfg.max_gap_s, hold)
        filled.append(ok)
        bridged.append(gap)
    keep = np.all(filled, axis=0)
    counts["repaired_rows"] = int((np.any(bridged, axis=0) & keep).sum())
    counts["gap_rows"] = int((~keep).sum())
    table = pd.DataFrame(columns).assign(segment=np.cumsum(~keep))  # constant between gaps
    table = table[keep].reset_index(drop=True)
    table["segment"] = pd.factorize(table["segment"])[0]
    counts["segments"] = int(table["segment"].nunique())
    counts["rows_out"] = len(table)
    return table, counts


def order_rows(log: pd.DataFrame, dt: float, counts: dict[str, int]) -> pd.DataFrame:
    """Drop rows without a time, sort out-of-order rows, drop duplicated timestamps."""
    timed = log["t"].notna()
    counts["nan_time_rows"] = int((~timed).sum())
    log = log[timed]
    t = log["t"].to_numpy()
    counts["out_of_order_rows"] = int((t < np.maximum.accumulate(t)).sum())
    log = log.sort_values("t", kind="stable")
    duplicate = np.r_[False, np.diff(log["t"].to_numpy()) < 1e-3 * dt]
    counts["duplicate_rows"] = int(duplicate.sum())
    log = log[~duplicate].reset_index(drop=True)
    values = log[list(STATE_NAMES + CONTROL_NAMES)]
    infinite = np.isinf(values.to_numpy())
    counts["nonfinite_cells"] = int(infinite.sum())
    log = log.copy()
    log[list(values.columns)] = values.mask(infinite)
    counts["nan_rows"] = int(log[list(values.columns)].isna().any(axis=1).sum())
    return log


def blank_bad_readings(
    log: pd.DataFrame, cfg: Prepare, counts: dict[str, int], source: str = "the log"
) -> pd.DataFrame:
    """The sensor channels with the heading unwrapped and frozen readings and spikes set to NaN."""
    sensors = log[list(STATE_NAMES)].copy()
    psi = sensors["psi"]
    sensors.loc[psi.notna(), "psi"] = np.unwrap(psi.dropna().to_numpy())
    t = log["t"].to_numpy()
    frozen = frozen_mask(sensors, cfg.frozen_samples, t)  # the commands are never judged
    sensors = sensors.mask(frozen)
    # Spikes are judged on the log's own sampling grid, so that a missing row is a gap to the
    # filter, not a jump.
    slot = np.round((t - t[0]) / np.median(np.diff(t))).astype(int)
    on_grid = pd.DataFrame(np.nan, index=range(slot[-1] + 1), columns=sensors.columns)
    on_grid.iloc[slot] = sensors.to_numpy()
    floor = np.array([getattr(cfg.spike_floor, GROUP_OF[n]) for n in STATE_NAMES])
    spikes = spike_mask(on_grid, cfg.spike_window, cfg.spike_threshold, floor).to_numpy()[slot]
    spikes = pd.DataFrame(spikes, index=sensors.index, columns=sensors.columns)
    share = spikes.mean()
    if share.max() > MAX_BLANKED:
        name = share.idxmax()
        raise AuvidError(
            f"{source}: cleaning would blank {int(spikes[name].sum())} of {len(spikes)} readings "
            f"of '{name}' as spikes, more than {MAX_BLANKED:.0%}; if the channel is genuine, "
            f"raise prepare.spike_threshold or prepare.spike_floor.{GROUP_OF[name]}, otherwise "
            "fix or drop the channel"
        )
    counts["frozen_cells"] = int(frozen.to_numpy().sum())
    counts["spike_cells"] = int(spikes.to_numpy().sum())
    return sensors.mask(spikes)


def frozen_mask(sensors: pd.DataFrame, run_length: int, t: np.ndarray) -> pd.DataFrame:
    """True for every reading that repeats the previous one in a frozen run: at least
    `run_length` identical readings (the first of the run is the last genuine one) where the
    channel should have moved, because it is noisy (`zigzags`) or because the velocities or rates
    that it integrates moved it, over the run, by more than its typical change in one sample. A
    constant or quantised channel (readings repeat more often than NATURAL_REPEATS) is never
    frozen; a velocity or rate holds in a steady state, so only its noise judges it. `t` gives
    the readings' times. 0 turns it off."""
    same = sensors.eq(sensors.shift())
    frozen = pd.DataFrame(False, index=sensors.index, columns=sensors.columns)
    if run_length == 0:
        return frozen
    rates = implied_rates(sensors)
    for name in sensors.columns:
        repeats = same[name].to_numpy()
        runs = repeated_runs(repeats, run_length)
        in_runs = np.zeros(len(repeats), dtype=bool)
        for first, last in runs:
            in_runs[first + 1 : last + 1] = True
        # judged on the repeats outside the runs: a long freeze must not make the channel look
        # quantised (in a short log, one frozen stretch is a large share of its readings)
        if not runs or (repeats & ~in_runs).mean() > NATURAL_REPEATS:
            continue
        readings = sensors[name].to_numpy()
        noisy, step = zigzags(readings), typical_step(readings)
        for first, last in runs:
            moved = name in INTEGRATED and change_over(rates[name], t, first, last) > step
            if noisy or moved:
                frozen.iloc[first + 1 : last + 1, frozen.columns.get_loc(name)] = True
    return frozen


def repeated_runs(same: np.ndarray, run_length: int) -> list[tuple[int, int]]:
    """(first, last) positions of each run of at least `run_length` identical readings, from
    `same` (a reading equals the previous one): `first` is the genuine reading, the rest repeat
    it."""
    edges = np.diff(np.r_[0, same.astype(int), 0])
    starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    return [(a - 1, b - 1) for a, b in zip(starts, stops, strict=True) if b - a + 1 >= run_length]


def distinct(readings: np.ndarray) -> np.ndarray:
    """The readings without NaN and without those that repeat the previous one."""
    x = readings[~np.isnan(readings)]
    return x[np.r_[True, np.diff(x) != 0]]


def zigzags(readings: np.ndarray) -> bool:
    """True for a channel whose changes are noise, not motion: away from repeats, its third
    differences are larger than its second (differencing white noise makes it larger, by 1.8 in
    the median; a smooth motion, noise-free or filtered, smaller)."""
    x = distinct(readings)
    if len(x) < 4:
        return False
    return bool(np.median(np.abs(np.diff(x, 3))) > np.median(np.abs(np.diff(x, 2))))


def typical_step(readings: np.ndarray) -> float:
    """The median change from one reading to the next, away from repeats (inf if none)."""
    x = distinct(readings)
    return float(np.median(np.abs(np.diff(x)))) if len(x) > 1 else np.inf


def change_over(rate: pd.Series, t: np.ndarray, first: int, last: int) -> float:
    """How far a channel moves from reading `first` to `last` at the median of its implied
    `rate` there (robust to a spike in one velocity; 0 where the rate is unknown)."""
    during = rate.to_numpy()[first : last + 1]
    if np.isnan(during).all():
        return 0.0
    return float(abs(np.nanmedian(during)) * (t[last] - t[first]))


def spike_mask(
    sensors: pd.DataFrame, window: int, threshold: float, floor: np.ndarray | float = 0.0
) -> pd.DataFrame:
    """True for a reading that both straight-line extrapolations miss, from the two readings
    before it and from the two after it, by more than `threshold` robust standard deviations
    (1.4826 times the median miss over the `window` readings around it, or over the whole channel
    if that is larger, or the channel's `floor`). A kink, such as a rate when a fin steps, is
    followed by one side; a spike by neither. The local scale tolerates oscillations that the
    channel's scale would flag; the floor keeps a smooth log's scale from falling to zero."""
    x = sensors.to_numpy(dtype=float)
    padded = np.pad(x, ((2, 2), (0, 0)), constant_values=np.nan)
    from_left = x - (2 * padded[1:-3] - padded[:-4])
    from_right = x - (2 * padded[3:-1] - padded[4:])
    miss = np.fmin(np.abs(from_left), np.abs(from_right))  # NaN only where both sides are
    local = pd.DataFrame(miss).rolling(window, center=True, min_periods=1).median().to_numpy()
    channel = np.fmax(np.nan_to_num(np.nanmedian(miss, axis=0)), floor)
    scale = 1.4826 * np.fmax(local, channel)  # never below the channel's own, nor its floor
    spikes = miss > threshold * scale
    return pd.DataFrame(spikes, index=sensors.index, columns=sensors.columns)


def resample(
    t: np.ndarray, x: np.ndarray, grid: np.ndarray, dt: float, max_gap: float, hold: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One channel onto the grid. Returns (values, filled, bridged): `filled` is False inside a
    gap longer than `max_gap`; `bridged` marks grid times with no reading of their own."""
    ok = ~np.isnan(x)
    tv, xv = t[ok], x[ok]
    if len(tv) == 0:
        nothing = np.zeros(len(grid), dtype=bool)
        return np.full(len(grid), np.nan), nothing, nothing
    tol = ON_GRID * dt
    hi = np.clip(np.searchsorted(tv, grid), 0, len(tv) - 1)
    lo = np.clip(hi - 1, 0, len(tv) - 1)
    nearest = np.where(np.abs(tv[hi] - grid) <= np.abs(tv[lo] - grid), hi, lo)
    read = np.abs(tv[nearest] - grid) <= tol
    inside = (tv[lo] <= grid) & (grid <= tv[hi])
    bridged = ~read & inside & (tv[hi] - tv[lo] <= max_gap + tol)
    filled = read | bridged
    if hold:
        last = np.clip(np.searchsorted(tv, grid + tol, side="right") - 1, 0, len(tv) - 1)
        values = xv[last]
    else:
        values = np.interp(grid, tv, xv)
    return np.where(filled, values, np.nan), filled, bridged


def split_tail(
    log: pd.DataFrame, cfg: Prepare, source: str = "the log"
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Split a raw log in time, before any cleaning: (identification part, test part), the test
    part the last `prepare.test_fraction` of it. The cut is set on the raw times' span, t0 to
    t_end (their minimum and maximum, so that out-of-order rows do not move it): of the N grid
    times t0 + k dt that span the log, the first round((1 - test_fraction) N) are
    identification, and the cut lies halfway to the next, so that jitter and duplicated rows
    stay on one side. A row without a time goes with the row before it (the first rows, with the
    row after)."""
    t = log["t"]
    t0, span = t.min(), t.max() - t.min()
    grid_times = int(round(span / cfg.dt)) + 1
    cut = t0 + (round((1 - cfg.test_fraction) * grid_times) - 0.5) * cfg.dt
    in_test = (t >= cut).astype(float).where(t.notna()).ffill().bfill().astype(bool)
    parts = log[~in_test].reset_index(drop=True), log[in_test].reset_index(drop=True)
    for name, part in zip(("identification", "test"), parts, strict=True):
        if len(part) < cfg.min_rows:
            raise AuvidError(
                f"{source}: holding out the last prepare.test_fraction = {cfg.test_fraction:g} "
                f"as test leaves {len(part)} rows in the {name} part, fewer than "
                f"prepare.min_rows = {cfg.min_rows}; change prepare.test_fraction or give a "
                "second log as prepare.test_source"
            )
    return parts


def truth_at(table: pd.DataFrame, truth: pd.DataFrame, dt: float, path: str) -> pd.DataFrame:
    """The true states of a log (`truth`, read from `path`: a simulated log's noise-free one, or
    a field log's reference) at the rows of its prepared table: the same t and segment, so that
    every score can be taken against either."""
    by_step = truth.set_index(np.rint(truth["t"].to_numpy() / dt).astype(np.int64))
    steps = np.rint(table["t"].to_numpy() / dt).astype(np.int64)
    missing = ~np.isin(steps, by_step.index)
    if missing.any():
        raise AuvidError(
            f"{path}: has no row at t = {table['t'].to_numpy()[missing][0]:g} s of the recorded "
            "log; a reference has a row at every time of its log (the simulator's: dvc repro "
            "simulate)"
        )
    aligned = by_step.loc[steps, list(STATE_NAMES)].reset_index(drop=True)
    if aligned.isna().any(axis=None):
        row, channel = np.argwhere(aligned.isna().to_numpy())[0]
        raise AuvidError(
            f"{path}: {STATE_NAMES[channel]} is missing at t = {table['t'].to_numpy()[row]:g} s "
            "of the test log; a reference needs every state at every time the log is scored"
        )
    aligned.insert(0, "t", table["t"].to_numpy())
    aligned["segment"] = table["segment"].to_numpy()
    return aligned
