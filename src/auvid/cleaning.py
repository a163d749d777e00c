"""Cleaning what real sensors produce, on a log already in the log format.

In order: drop rows without a time, sort out-of-order rows, drop duplicated timestamps, blank
non-finite readings, unwrap the heading, blank frozen readings and spikes, then resample every
channel onto the fixed grid t0 + k dt. A channel is judged by its own behaviour: one that is
constant or quantised by nature (many readings repeat the previous one) is never frozen, and the
spike filter's scale never falls below a floor per state group, so that a noise-free or filtered
log is not "repaired" at every kink; more spikes than a small share of one channel is an error
naming the channel and the params keys. A gap up to `max_gap_s` is bridged by interpolation
(zero-order hold for the commands, which are piecewise constant); a longer gap is never bridged:
it ends a segment, and windows never cross segments. Every row or cell touched is counted under
its reason.
"""

from pathlib import Path

import numpy as np
import pandas as pd

from auvid.errors import AuvidError
from auvid.logformat import LOG_COLUMNS, read_log
from auvid.params import Prepare
from auvid.vehicle import CONTROL_NAMES, STATE_GROUPS, STATE_NAMES

ON_GRID = 0.25  # a sample within this fraction of dt of a grid time is a reading of that time
GROUP_OF = {n: g for g, names in STATE_GROUPS.items() for n in names}  # state -> its group
NATURAL_REPEATS = 0.05  # a channel whose readings repeat this often is constant or quantised
MAX_BLANKED = 0.05  # more spikes than this in one channel is an error, not a repair


def read_source(path: str | Path, cfg: Prepare, field: bool = True) -> pd.DataFrame:
    """A log read and validated with the `prepare` settings; a field log (not the simulator's)
    also with its column names and units."""
    options = {}
    if field:
        options = {"columns": cfg.columns, "angle_unit": cfg.angle_unit}
        options["propeller_unit"] = cfg.propeller_unit
    return read_log(path, min_rows=cfg.min_rows, time_unit=cfg.time_unit, dt=cfg.dt, **options)


def clean_log(
    log: pd.DataFrame, cfg: Prepare, source: str = "the log"
) -> tuple[pd.DataFrame, dict[str, int]]:
    """Return (cleaned table with LOG_COLUMNS and a `segment` column, counts per reason)."""
    dt = cfg.dt
    counts = {"rows_in": len(log)}
    log = order_rows(log, dt, counts)
    sensors = blank_bad_readings(log, cfg, counts, source)
    t = log["t"].to_numpy()
    grid = t[0] + dt * np.arange(int(round((t[-1] - t[0]) / dt)) + 1)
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
    frozen = frozen_mask(sensors, cfg.frozen_samples)  # at most NATURAL_REPEATS of a channel
    sensors = sensors.mask(frozen)
    # Spikes are judged on the log's own sampling grid, so that a missing row is a gap to the
    # filter, not a jump.
    t = log["t"].to_numpy()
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


def frozen_mask(sensors: pd.DataFrame, run_length: int) -> pd.DataFrame:
    """True for every reading that repeats the previous one in a run of at least `run_length`
    identical readings (the first of the run is the last genuine one), in a channel that
    otherwise varies: one whose readings repeat the previous one more often than
    NATURAL_REPEATS (a constant or quantised channel) is never frozen. 0 turns it off."""
    same = sensors.eq(sensors.shift())
    if run_length == 0:
        return same & False
    run_id = (~same).cumsum()
    sizes = run_id.apply(lambda ids: ids.map(ids.value_counts()))
    varies = same.mean() <= NATURAL_REPEATS
    return same & (sizes >= run_length) & varies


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


def hold_out_tail(table: pd.DataFrame, fraction: float) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Split a cleaned log in time: the last `fraction` of its rows become a separate test log."""
    cut = int(round(len(table) * (1 - fraction)))
    head, tail = table.iloc[:cut].copy(), table.iloc[cut:].reset_index(drop=True)
    tail["segment"] -= tail["segment"].iloc[0] if len(tail) else 0
    return head, tail


def truth_at(table: pd.DataFrame, truth: pd.DataFrame, dt: float, path: str) -> pd.DataFrame:
    """The noise-free states of a simulated log (`truth`, read from `path`) at the rows of its
    prepared table: the same t and segment, so that every score can be taken against either."""
    by_step = truth.set_index(np.rint(truth["t"].to_numpy() / dt).astype(np.int64))
    steps = np.rint(table["t"].to_numpy() / dt).astype(np.int64)
    missing = ~np.isin(steps, by_step.index)
    if missing.any():
        raise AuvidError(
            f"{path}: has no row at t = {table['t'].to_numpy()[missing][0]:g} s of the recorded "
            "log; the truth and recorded logs of one run share their times (dvc repro simulate)"
        )
    aligned = by_step.loc[steps, list(STATE_NAMES)].reset_index(drop=True)
    aligned.insert(0, "t", table["t"].to_numpy())
    aligned["segment"] = table["segment"].to_numpy()
    return aligned
