"""A corpus of field-like logs, written here: every valid one is accepted with nothing dropped
that is not a fault, every faulty one has its faults removed, and every refusal names the
channel (or column) and the params key."""

import numpy as np
import pandas as pd
import pytest
from helpers import params_dict

from auvid.data.cleaning import clean_log
from auvid.data.logformat import read_log, write_log
from auvid.errors import AuvidError
from auvid.params import Params
from auvid.physics.faults import inject_faults
from auvid.physics.simulation import add_sensor_noise, simulate_trial
from auvid.physics.vehicle import STATE_NAMES, VehicleModel

PARAMS = Params.model_validate(params_dict())
CFG = PARAMS.prepare
REPAIRS = ("nonfinite_cells", "frozen_cells", "spike_cells", "repaired_rows", "gap_rows")


@pytest.fixture(scope="module")
def truth() -> pd.DataFrame:
    return simulate_trial(VehicleModel(), PARAMS.simulate, 1500, np.random.default_rng(3), "ident")


@pytest.fixture(scope="module")
def recorded(truth) -> pd.DataFrame:
    return add_sensor_noise(truth, PARAMS.simulate.noise, np.random.default_rng(4))


def read_and_clean(table: pd.DataFrame, tmp_path, name: str = "log.csv", **options):
    path = tmp_path / name
    write_log(table, path)
    return clean_log(read_log(path, dt=CFG.dt, **options), CFG, str(path))


def untouched(counts: dict, rows: int) -> bool:
    return counts["rows_out"] == rows and not any(counts[k] for k in REPAIRS)


def constant_channels(log: pd.DataFrame) -> pd.DataFrame:
    """A sensor that reports 0 for a state it does not measure, a level run, a fin held."""
    return log.assign(w=0.0, p=0.0, phi=0.0, delta_s=0.05)


def quantised(log: pd.DataFrame) -> pd.DataFrame:
    """A depth gauge in centimetres, an AHRS in 0.1 degree, a DVL in mm/s."""
    return log.assign(
        z=log["z"].round(2), psi=np.round(log["psi"] / np.radians(0.1)) * np.radians(0.1)
    ).assign(u=log["u"].round(3))


@pytest.mark.parametrize(
    "variant", [lambda t: t, constant_channels, quantised], ids=["truth", "constant", "quantised"]
)
def test_a_valid_smooth_log_is_accepted_with_nothing_dropped(truth, tmp_path, variant):
    log = variant(truth)
    cleaned, counts = read_and_clean(log, tmp_path)
    assert untouched(counts, len(log)), counts
    np.testing.assert_allclose(cleaned[list(STATE_NAMES)], log[list(STATE_NAMES)], atol=1e-9)


@pytest.mark.parametrize("variant", [constant_channels, quantised], ids=["constant", "quantised"])
def test_a_valid_noisy_log_is_accepted_with_nothing_dropped(recorded, tmp_path, variant):
    log = variant(recorded)
    _, counts = read_and_clean(log, tmp_path)
    assert untouched(counts, len(log)), counts


def test_a_long_freeze_in_a_short_log_is_found(recorded, tmp_path):
    log = recorded.iloc[:300].copy()  # 40 frozen readings of 300: more than natural repeats
    stuck = log.index[100:140]
    log.loc[stuck, ["u", "q", "z"]] = log.loc[stuck[0], ["u", "q", "z"]].to_numpy()
    _, counts = read_and_clean(log, tmp_path)
    assert counts["frozen_cells"] == 3 * 39 and counts["segments"] == 2


def test_inf_readings_are_blanked_and_bridged(recorded, tmp_path):
    log = recorded.copy()
    log.loc[[100, 500, 900], ["u", "q", "z"]] = [np.inf, -np.inf, np.inf]
    cleaned, counts = read_and_clean(log, tmp_path)
    assert counts["nonfinite_cells"] == 9 and counts["rows_out"] == len(log)
    assert np.isfinite(cleaned[list(STATE_NAMES)].to_numpy()).all()


def test_a_log_appended_twice_is_read_once(recorded, tmp_path):
    cleaned, counts = read_and_clean(pd.concat([recorded, recorded]), tmp_path)
    assert counts["duplicate_rows"] == len(recorded) and counts["rows_out"] == len(recorded)
    np.testing.assert_allclose(cleaned["u"], recorded["u"])


def test_the_simulators_faults_are_all_removed_from_a_log_with_constant_channels(
    recorded, tmp_path
):
    faulty, record = inject_faults(
        constant_channels(recorded), PARAMS.simulate.faults, np.random.default_rng(5)
    )
    cleaned, counts = read_and_clean(faulty, tmp_path)
    injected = record["counts"]
    assert counts["duplicate_rows"] == injected["duplicate"]
    assert counts["nan_rows"] == injected["dropout"]
    # faults in a constant channel change nothing there; every other one is found
    in_constant = sum(
        f["column"] in ("w", "p", "phi") for f in record["faults"] if f["kind"] == "spike"
    )
    assert counts["spike_cells"] >= injected["spike"] - in_constant
    assert counts["rows_out"] == len(recorded)


def test_timestamps_and_milliseconds(recorded, tmp_path):
    stamps = pd.Timestamp("2026-06-01T10:00:00Z") + pd.to_timedelta(recorded["t"], unit="s")
    iso = recorded.assign(t=stamps.dt.strftime("%Y-%m-%dT%H:%M:%S.%fZ"))
    cleaned, counts = read_and_clean(iso, tmp_path, "iso.csv")
    assert untouched(counts, len(recorded))
    np.testing.assert_allclose(cleaned["t"], recorded["t"], atol=1e-6)
    ms = recorded.assign(t=recorded["t"] * 1000)
    with pytest.raises(AuvidError, match="column 't' .* milliseconds; set prepare.time_unit: ms"):
        read_and_clean(ms, tmp_path, "ms.csv")
    cleaned, _ = read_and_clean(ms, tmp_path, "ms.csv", time_unit="ms")
    np.testing.assert_allclose(cleaned["t"], recorded["t"], atol=1e-9)


def test_a_semicolon_separated_log_is_read(recorded, tmp_path):
    path = tmp_path / "semicolon.csv"
    recorded.to_csv(path, sep=";", index=False)
    table = read_log(path, dt=CFG.dt)
    np.testing.assert_allclose(table["u"], recorded["u"])


def test_a_short_log_is_accepted(recorded, tmp_path):
    short = recorded.iloc[:150]
    _, counts = read_and_clean(short, tmp_path)
    assert untouched(counts, 150)


def test_a_channel_that_is_mostly_spikes_is_refused_naming_it_and_the_key(recorded, tmp_path):
    log = recorded.copy()
    rows = np.arange(5, len(log), 10)  # every tenth reading of q off by a lot
    log.loc[rows, "q"] += 0.5 * np.where(rows % 20 == 5, 1, -1)
    with pytest.raises(AuvidError, match="of 'q' as spikes.*prepare.spike_floor.angular_velocity"):
        read_and_clean(log, tmp_path)


def test_a_log_outside_data_external_is_refused():
    with pytest.raises(ValueError, match="outside data/external/"):
        Params.model_validate(params_dict(**{"prepare.source": "/home/me/trial.csv"}))
