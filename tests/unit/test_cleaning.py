"""Cleaning against a faulty log whose faults are known, and reading malformed logs."""

import numpy as np
import pandas as pd
import pytest
from helpers import params_dict

from auvid.data.cleaning import (
    NATURAL_REPEATS,
    blank_bad_readings,
    clean_log,
    order_rows,
    repeated_runs,
)
from auvid.data.logformat import ANGLE_COLUMNS, LOG_COLUMNS, read_log, write_log
from auvid.errors import AuvidError
from auvid.params import Params
from auvid.physics.faults import inject_faults
from auvid.physics.kinematics import body_to_ned, euler_rate_matrix
from auvid.physics.simulation import DepthHold, add_sensor_noise, simulate, simulate_trial, to_log
from auvid.physics.vehicle import STATE_GROUPS, STATE_NAMES, VehicleModel

PARAMS = Params.model_validate(params_dict())
NOISE = {n: getattr(PARAMS.simulate.noise, g) for g, names in STATE_GROUPS.items() for n in names}


@pytest.fixture(scope="module")
def logs():
    rng = np.random.default_rng(7)
    truth = simulate_trial(VehicleModel(), PARAMS.simulate, 2000, rng, "test")
    recorded = add_sensor_noise(truth, PARAMS.simulate.noise, rng)
    faulty, record = inject_faults(recorded, PARAMS.simulate.faults, rng)
    return truth, recorded, faulty, record


def test_clean_log_passes_a_good_log_through_unchanged(logs):
    _, recorded, _, _ = logs
    cleaned, counts = clean_log(recorded, PARAMS.prepare)
    assert counts["rows_out"] == counts["rows_in"] == len(recorded)
    assert counts["segments"] == 1
    assert all(counts[k] == 0 for k in counts if k not in ("rows_in", "rows_out", "segments"))
    np.testing.assert_allclose(cleaned[list(LOG_COLUMNS)], recorded[list(LOG_COLUMNS)])


def test_every_injected_fault_is_counted_and_the_result_matches_the_truth(logs):
    truth, _, faulty, record = logs
    injected = record["counts"]
    cleaned, counts = clean_log(faulty, PARAMS.prepare)
    assert injected["dropout"] > 0 and injected["spike"] > 0 and injected["duplicate"] > 0
    assert counts["nan_rows"] == injected["dropout"]
    assert counts["spike_cells"] == injected["spike"]
    assert counts["frozen_cells"] == injected["frozen_cells"]
    assert counts["duplicate_rows"] == injected["duplicate"]
    assert counts["out_of_order_rows"] == injected["out_of_order"]
    assert counts["rows_out"] == len(truth) and counts["segments"] == 1
    np.testing.assert_allclose(cleaned["t"], truth["t"], atol=0.25 * PARAMS.prepare.dt)
    for name in STATE_NAMES:
        rms = np.sqrt(np.mean((cleaned[name] - truth[name]) ** 2))
        assert rms < 1.1 * NOISE[name], name
    for name in ["n", "delta_r", "delta_s"]:
        np.testing.assert_array_equal(cleaned[name], truth[name])


def test_spikes_and_frozen_readings_are_found_where_they_were_injected(logs):
    _, _, faulty, record = logs
    counts = {}
    log = order_rows(faulty, PARAMS.prepare.dt, counts)
    cleaned = blank_bad_readings(log, PARAMS.prepare, counts)
    blanked = cleaned.isna() & log[list(STATE_NAMES)].notna()
    found = {(round(t, 1), c) for c in STATE_NAMES for t in log["t"][blanked[c]]}
    cells = [f for f in record["faults"] if f["kind"] in ("spike", "frozen")]
    injected = {(round(f["t"], 1), f["column"]) for f in cells}
    assert found == injected


def still_channels(log: pd.DataFrame) -> list[str]:
    """The channels the old frozen rule blanked: runs of frozen_samples identical readings in a
    channel that repeats no more than NATURAL_REPEATS."""
    same = log[list(STATE_NAMES)].eq(log[list(STATE_NAMES)].shift())
    runs = {c: repeated_runs(same[c].to_numpy(), PARAMS.prepare.frozen_samples) for c in same}
    return [c for c in same if runs[c] and same[c].mean() <= NATURAL_REPEATS]


def test_a_noise_free_vehicle_that_sits_still_in_some_channels_loses_nothing(tmp_path):
    """The simulator, no noise: a straight start (no rudder, so the lateral states and rates are
    exactly 0), the rudder driven into its limit, the propeller stopped twice; as a CSV, where a
    steady state repeats exactly (10 digits)."""
    legs = [(0, 4, 1200, 0.0), (4, 30, 1200, 0.5), (30, 50, 0, 0.5), (50, 80, 1300, -0.1)]
    legs += [
        (80, 110, 1500, -0.5),
        (110, 140, 0, 0.0),
        (140, 170, 1400, 0.2),
        (170, 200, 1000, -0.3),
    ]
    t = np.arange(2000) * PARAMS.prepare.dt
    commands = np.zeros((len(t), 3))
    for start, end, rpm, rudder in legs:  # 0.5 rad: beyond the 15 deg limit
        commands[(t >= start) & (t < end), :2] = rpm, rudder
    initial = np.zeros(15)
    initial[[2, 6, 12]] = 50.0, 1.5, 1200.0
    hold = DepthHold(50.0, 0.02, 0.3)
    states, applied = simulate(VehicleModel(), initial, commands, PARAMS.prepare.dt, 5, hold)
    write_log(to_log(states, applied, PARAMS.prepare.dt), tmp_path / "still.csv")
    log = read_log(tmp_path / "still.csv")
    assert {"y", "psi", "u", "p"} <= set(still_channels(log))
    cleaned, counts = clean_log(log, PARAMS.prepare)
    assert counts["frozen_cells"] == 0 and counts["spike_cells"] == 0
    assert counts["rows_out"] == len(log) and counts["segments"] == 1
    np.testing.assert_allclose(cleaned[list(LOG_COLUMNS)], log[list(LOG_COLUMNS)], rtol=1e-9)


def kinematic_log(seconds: float = 200.0) -> pd.DataFrame:
    """A noise-free log integrated from its velocities and rates (Eq. 2 and 4): smooth turns
    with the rudder at its limit, three 3 s straight legs on which every rate, v and w are
    exactly 0 (so the angles hold exactly), and the propeller stopped for 20 s."""
    dt = PARAMS.prepare.dt
    t = np.arange(round(seconds / dt)) * dt
    leg_starts = np.array([40.0, 100.0, 160.0])
    to_leg = np.min(np.abs(t[:, None] - (leg_starts[:, None] + [0.0, 3.0]).ravel()), axis=1)
    on_leg = np.any((t[:, None] >= leg_starts) & (t[:, None] < leg_starts + 3.0), axis=1)
    turning = np.where(on_leg, 0.0, np.clip(to_leg / 2.0, 0.0, 1.0))  # ramps onto each leg
    r = 0.15 * np.sin(2 * np.pi * t / 37) * turning
    rates = np.c_[0.02 * np.sin(2 * np.pi * t / 11), 0.01 * np.sin(2 * np.pi * t / 23), r]
    rates[:, :2] *= turning[:, None]
    velocity = np.c_[1.5 + 0.2 * np.sin(2 * np.pi * t / 60), -0.3 * r, 0.5 * rates[:, 1]]
    pose = np.zeros((len(t), 6))
    pose[0] = 0.0, 0.0, 50.0, 0.05, -0.02, 0.3
    for k in range(len(t) - 1):
        phi, theta, psi = pose[k, 3:]
        pose[k + 1, :3] = pose[k, :3] + body_to_ned(phi, theta, psi) @ velocity[k] * dt
        pose[k + 1, 3:] = pose[k, 3:] + euler_rate_matrix(phi, theta) @ rates[k] * dt
    log = pd.DataFrame(np.c_[t, pose, velocity, rates], columns=["t", *STATE_NAMES])
    return log.assign(
        n=np.where((t >= 120) & (t < 140), 0.0, 1200.0),
        delta_r=np.clip(4 * r, -np.radians(15), np.radians(15)),
        delta_s=0.0,
    )


def test_straight_legs_are_kept_and_a_stuck_position_or_angle_is_found():
    log = kinematic_log()
    assert {"phi", "psi", "v", "r"} <= set(still_channels(log))
    _, counts = clean_log(log, PARAMS.prepare)
    assert counts["frozen_cells"] == 0 and counts["rows_out"] == len(log)
    stuck = log.copy()
    stuck.loc[700:703, "x"] = stuck.loc[699, "x"]  # moving at 1.5 m/s
    turn = int(np.argmax(np.abs(log["r"].to_numpy()[800:]))) + 800
    stuck.loc[turn : turn + 3, "psi"] = stuck.loc[turn - 1, "psi"]  # turning hardest
    counts = {}
    ordered = order_rows(stuck, PARAMS.prepare.dt, counts)
    blanked = blank_bad_readings(ordered, PARAMS.prepare, counts).isna()
    assert counts["frozen_cells"] == 8 and counts["spike_cells"] == 0
    assert list(np.flatnonzero(blanked["x"])) == [700, 701, 702, 703]
    assert list(np.flatnonzero(blanked["psi"])) == list(range(turn, turn + 4))
    _, counts = clean_log(stuck, PARAMS.prepare)
    assert counts["rows_out"] == len(log) and counts["segments"] == 1


def test_a_long_gap_splits_the_log_instead_of_being_interpolated(logs):
    _, recorded, _, _ = logs
    gapped = recorded.drop(index=range(500, 530))  # 3 s missing
    cleaned, counts = clean_log(gapped, PARAMS.prepare)
    assert counts["segments"] == 2
    assert counts["gap_rows"] == 30
    assert not np.any(np.isin(np.round(cleaned["t"], 6), np.round(recorded["t"][500:530], 6)))
    first = cleaned[cleaned["segment"] == 0]
    assert first["t"].iloc[-1] == pytest.approx(recorded["t"][499])


def test_column_map_and_units_are_applied(logs, tmp_path):
    _, recorded, _, _ = logs
    field = recorded.copy()
    field[list(ANGLE_COLUMNS)] = np.degrees(field[list(ANGLE_COLUMNS)])
    field["n"] /= 60.0
    field = field.rename(columns={"phi": "roll", "n": "prop_rps"})
    write_log(field, tmp_path / "field.csv")
    table = read_log(
        tmp_path / "field.csv",
        columns={"roll": "phi", "prop_rps": "n"},
        angle_unit="deg",
        propeller_unit="rps",
    )
    np.testing.assert_allclose(table, recorded[list(LOG_COLUMNS)], rtol=1e-8, atol=1e-9)


def _write(tmp_path, table: pd.DataFrame | str) -> str:
    path = tmp_path / "log.csv"
    if isinstance(table, str):
        path.write_text(table)
    else:
        table.to_csv(path, index=False)
    return str(path)


def _malformed(recorded: pd.DataFrame, case: str):
    table = recorded.iloc[:200].copy()
    if case == "missing column":
        return table.rename(columns={"theta": "pitch"})
    if case == "non-numeric value":
        return table.astype({"u": object}).assign(u=lambda d: d["u"].where(d.index != 17, "abc"))
    if case == "empty file":
        return ""
    if case == "too few rows":
        return table.iloc[:10]
    if case == "constant time":
        return table.assign(t=1.0)
    if case == "non-numeric time":
        return table.astype({"t": object}).assign(t="noon")
    if case == "rev/s as rpm":
        return table.assign(n=table["n"] / 60.0)
    if case == "empty column":
        return table.assign(q=np.nan)
    if case == "degrees as radians":
        return table.assign(theta=np.degrees(table["theta"]) + 20.0)
    raise ValueError(case)


@pytest.mark.parametrize(
    ("case", "expected"),
    [
        ("missing column", ["column 'theta' is missing", "found 'pitch'", "prepare.columns"]),
        ("non-numeric value", ["column 'u'", "data row 18", "'abc' is not a number"]),
        ("empty file", ["the file is empty"]),
        ("too few rows", ["10 data rows", "prepare.min_rows"]),
        ("constant time", ["column 't' is constant", "cannot order the rows"]),
        ("non-numeric time", ["column 't'", "'noon' is not a number"]),
        ("empty column", ["column 'q' holds no values"]),
        ("rev/s as rpm", ["column 'n' looks like rev/s", "prepare.propeller_unit: rps"]),
        ("degrees as radians", ["column 'theta'", "prepare.angle_unit: deg"]),
    ],
)
def test_malformed_logs_get_one_clear_error(logs, tmp_path, case, expected):
    path = _write(tmp_path, _malformed(logs[1], case))
    with pytest.raises(AuvidError) as error:
        read_log(path, min_rows=50)
    message = str(error.value)
    assert message.startswith(path) and "\n" not in message
    for part in expected:
        assert part in message


def test_an_rpm_log_declared_as_rev_per_second_is_caught(logs, tmp_path):
    path = _write(tmp_path, logs[1].iloc[:200])
    with pytest.raises(AuvidError, match="exceeds 10000 rpm.*propeller_unit: rpm"):
        read_log(path, propeller_unit="rps")


def test_a_log_sampled_faster_than_dt_is_resampled_and_its_spikes_found(logs):
    truth = logs[0]
    fast_t = np.arange(0.0, truth["t"].iloc[-1] + 1e-9, 0.05)  # 20 Hz into the 10 Hz grid
    fast = pd.DataFrame({c: np.interp(fast_t, truth["t"], truth[c]) for c in LOG_COLUMNS})
    rng = np.random.default_rng(3)
    for group, names in STATE_GROUPS.items():
        sigma = getattr(PARAMS.simulate.noise, group)
        fast[list(names)] += rng.normal(0, sigma, (len(fast), len(names)))
    fast.loc[801, "u"] += 1.0
    cleaned, counts = clean_log(fast, PARAMS.prepare)
    assert counts["spike_cells"] == 1
    assert counts["rows_out"] == len(truth)
    np.testing.assert_allclose(cleaned["t"], truth["t"], atol=1e-9)
