"""The test split of a field log is cut on the raw log before any cleaning, so that its rows
cannot change the prepared identification log, and `prepare` counts and names every split."""

import json

import numpy as np
import pandas as pd
import pytest
from helpers import params_dict, write_params
from stage_scripts import prepare

from auvid.data.cleaning import blank_bad_readings, clean_log, order_rows, split_tail
from auvid.data.logformat import write_log
from auvid.errors import AuvidError
from auvid.params import Params
from auvid.physics.faults import inject_faults
from auvid.physics.simulation import add_sensor_noise, simulate_trial
from auvid.physics.vehicle import STATE_NAMES, VehicleModel

PARAMS = Params.model_validate(params_dict())
CFG = PARAMS.prepare
PREPARE_ARGS = ("data/raw", "data/prepared", "reports/prepare/metrics.json", "params.yaml")


@pytest.fixture(scope="module")
def trial() -> tuple[pd.DataFrame, pd.DataFrame]:
    """(truth, recorded) of a 1500-sample trial."""
    rng = np.random.default_rng(21)
    truth = simulate_trial(VehicleModel(), PARAMS.simulate, 1500, rng, "split")
    return truth, add_sensor_noise(truth, PARAMS.simulate.noise, rng)


def run_prepare(project, **changes) -> dict:
    """prepare's main() in `project` with the tiny params and `changes`; its details.json."""
    write_params(project / "params.yaml", **changes)
    prepare.main(*(str(project / p) for p in PREPARE_ARGS))
    return json.loads((project / "reports/prepare/details.json").read_text())


def test_the_cut_is_on_the_raw_times_whatever_their_order_or_duplicates(trial):
    log = trial[1]
    ident, test = split_tail(log, CFG)
    assert len(ident) == round((1 - CFG.test_fraction) * len(log)) and len(test) == 300
    rng = np.random.default_rng(0)
    messy = pd.concat([log, log.iloc[::7]]).sample(frac=1.0, random_state=1)  # shuffled, doubled
    messy["t"] += rng.normal(0.0, 0.001, len(messy))  # jitter: 1 % of dt
    messy_ident, messy_test = split_tail(messy, CFG)
    for part, clean in [(messy_ident, ident), (messy_test, test)]:
        steps = np.unique(np.rint(part["t"] / CFG.dt))
        np.testing.assert_array_equal(steps, np.rint(clean["t"] / CFG.dt))


def test_the_tail_cannot_change_the_prepared_identification_log(trial, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "data/external").mkdir(parents=True)
    field, _ = inject_faults(trial[1], PARAMS.simulate.faults, np.random.default_rng(5))
    ident, _ = split_tail(field, CFG)
    last = field.index[field["t"] == ident["t"].max()]
    field.loc[last, list(STATE_NAMES)] = np.nan  # the last identification row: a dropout
    tail = field["t"] > ident["t"].max()
    corrupted = field.copy()  # the tail's readings, not its times (they set the cut)
    noise = np.random.default_rng(6).normal(0.0, 0.02, (tail.sum(), 2))
    # twice the noise of x and y: another spike scale (noisier angles would fail the kinematics)
    corrupted.loc[tail, ["x", "y"]] += noise
    stuck = tail[tail].index[20:60]  # three sensors frozen for 4 s: blanked, a long gap
    corrupted.loc[stuck, ["u", "q", "z"]] = corrupted.loc[stuck[0], ["u", "q", "z"]].to_numpy()
    outputs = {}
    for name, log in [("field", field), ("corrupted", corrupted)]:
        write_log(log, tmp_path / f"data/external/{name}.csv")
        details = run_prepare(tmp_path, **{"prepare.source": f"data/external/{name}.csv"})
        prepared = tmp_path / "data/prepared"
        outputs[name] = (prepared / "ident.csv").read_bytes(), (prepared / "test.csv").read_bytes()
        outputs[name] += ({k: v for k, v in details.items() if k.startswith("ident_")},)
    assert outputs["corrupted"][0] == outputs["field"][0]  # ident.csv byte for byte
    assert outputs["corrupted"][2] == outputs["field"][2]  # and its counts
    assert outputs["corrupted"][1] != outputs["field"][1]  # while the test split did change


def test_every_injected_fault_is_found_in_its_part(trial):
    faulty, record = inject_faults(trial[1], PARAMS.simulate.faults, np.random.default_rng(5))
    parts = split_tail(faulty, CFG)
    cut = (parts[0]["t"].max() + parts[1]["t"].min()) / 2
    width = PARAMS.simulate.faults.frozen_length + 2
    assert all(abs(f["t"] - cut) > width * CFG.dt for f in record["faults"])  # none straddles
    found, totals = set(), {}
    for part in parts:
        counts = {}
        log = order_rows(part, CFG.dt, counts)
        blanked = blank_bad_readings(log, CFG, counts).isna() & log[list(STATE_NAMES)].notna()
        found |= {(round(t, 1), c) for c in STATE_NAMES for t in log["t"][blanked[c]]}
        _, counts = clean_log(part, CFG)
        assert counts["segments"] == 1
        totals = {k: totals.get(k, 0) + n for k, n in counts.items()}
    cells = [f for f in record["faults"] if f["kind"] in ("spike", "frozen")]
    assert found == {(round(f["t"], 1), f["column"]) for f in cells}
    injected = record["counts"]
    assert totals["nan_rows"] == injected["dropout"]
    assert totals["duplicate_rows"] == injected["duplicate"]
    assert totals["out_of_order_rows"] == injected["out_of_order"]
    assert totals["rows_out"] == len(trial[1])


def test_a_tail_shorter_than_min_rows_is_refused(trial):
    cfg = CFG.model_copy(update={"test_fraction": 0.05})
    with pytest.raises(AuvidError, match="log.csv: .* leaves 75 rows in the test part, fewer than"):
        split_tail(trial[1], cfg, "log.csv")


@pytest.fixture
def project(trial, tmp_path, monkeypatch):
    """A project folder with the simulator's raw logs (a 400- and a 120-sample trial) and a field
    log under data/external/."""
    monkeypatch.chdir(tmp_path)
    raw, external = tmp_path / "data/raw", tmp_path / "data/external"
    raw.mkdir(parents=True)
    external.mkdir(parents=True)
    truth, recorded = trial
    for name, rows in [("ident", slice(0, 400)), ("test", slice(400, 520))]:
        write_log(truth.iloc[rows], raw / f"{name}_truth.csv")
        write_log(recorded.iloc[rows], raw / f"{name}_recorded.csv")
    write_log(recorded, external / "trial.csv")
    write_log(recorded.iloc[:300], external / "second.csv")
    return tmp_path


@pytest.mark.parametrize(
    ("changes", "split", "rows"),
    [
        ({}, "independent", (400, 120)),
        ({"prepare.source": "data/external/trial.csv", "prepare.test_source": None}, "tail", None),
        (
            {"prepare.source": "data/external/trial.csv"}
            | {"prepare.test_source": "data/external/second.csv"},
            "second_log",
            (1500, 300),
        ),
    ],
)
def test_prepare_names_the_test_split_and_counts_both(project, changes, split, rows):
    details = run_prepare(project, **changes)
    metrics = json.loads((project / "reports/prepare/metrics.json").read_text())
    assert metrics["test_split"] == details["test_split"] == split
    rows = rows or (1200, 300)  # the tail: the last test_fraction (0.2) of 1500 rows
    for name, n in zip(["ident", "test"], rows, strict=True):
        prepared = pd.read_csv(project / f"data/prepared/{name}.csv")
        assert metrics[f"{name}_rows_in"] == metrics[f"{name}_rows_out"] == len(prepared) == n
        assert metrics[f"{name}_segments"] == 1
        assert details[f"{name}_spike_cells"] == details[f"{name}_frozen_cells"] == 0


@pytest.mark.parametrize("test_source", [None, "data/external/second.csv"])
def test_a_field_log_is_scored_against_its_reference_at_the_test_rows(project, trial, test_source):
    """prepare.test_truth: the reference of the test log (the tail or a second log), read as
    that log is and aligned to its cleaned rows; without one, no truth is written."""
    truth = trial[0]
    write_log(truth, project / "data/external/trial_truth.csv")
    field = {"prepare.source": "data/external/trial.csv", "prepare.test_source": test_source}
    run_prepare(project, **field)
    assert not (project / "data/prepared/test_truth.csv").exists()
    run_prepare(project, **field, **{"prepare.test_truth": "data/external/trial_truth.csv"})
    test = pd.read_csv(project / "data/prepared/test.csv")
    reference = pd.read_csv(project / "data/prepared/test_truth.csv")
    assert not (project / "data/prepared/ident_truth.csv").exists()
    np.testing.assert_array_equal(reference["t"], test["t"])
    rows = np.rint(test["t"].to_numpy() / CFG.dt).astype(int)
    np.testing.assert_allclose(reference[list(STATE_NAMES)], truth.iloc[rows][list(STATE_NAMES)])


def test_a_reference_without_a_state_at_a_test_time_is_refused(project, trial):
    truth = trial[0].copy()
    truth.loc[1400, "r"] = np.nan
    write_log(truth, project / "data/external/trial_truth.csv")
    field = {"prepare.source": "data/external/trial.csv", "prepare.test_truth": None}
    run_prepare(project, **field)  # an earlier run's outputs, which the refusal leaves alone
    before = (project / "data/prepared/test.csv").read_bytes()
    with pytest.raises(AuvidError, match=r"trial_truth.csv: r is missing at t = 140 s"):
        run_prepare(project, **field | {"prepare.test_truth": "data/external/trial_truth.csv"})
    assert (project / "data/prepared/test.csv").read_bytes() == before
