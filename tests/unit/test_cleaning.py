"""Cleaning against a faulty log whose faults are known, and reading malformed logs."""

import numpy as np
import pandas as pd
import pytest
from helpers import params_dict

from auvid.cleaning import blank_bad_readings, clean_log, order_rows
from auvid.errors import AuvidError
from auvid.faults import inject_faults
from auvid.logformat import ANGLE_COLUMNS, LOG_COLUMNS, read_log, write_log
from auvid.params import Params
from auvid.simulation import add_sensor_noise, simulate_trial
from auvid.vehicle import STATE_GROUPS, STATE_NAMES, VehicleModel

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
