"""Each stage's main() on tiny inputs: outputs written, and clear errors that keep old outputs."""

import json
import shutil

import numpy as np
import pandas as pd
import pytest
from helpers import REPO, snapshot, write_params
from stage_scripts import prepare, simulate, window

from auvid.data.cleaning import clean_log
from auvid.data.logformat import read_log, write_log
from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import window_ends
from auvid.errors import run_stage
from auvid.params import load_params
from auvid.physics.simulation import add_sensor_noise, simulate_trial
from auvid.physics.vehicle import CONTROL_NAMES, STATE_NAMES, VehicleModel


def test_the_three_stages_write_their_outputs(built):
    raw = built / "data/raw"
    for name in ["ident", "test"]:
        for kind in ["truth", "recorded"]:
            assert len(pd.read_csv(raw / f"{name}_{kind}.csv")) == {"ident": 400, "test": 120}[name]
    injected = json.loads((raw / "ident_faulty.json").read_text())["counts"]
    assert injected["dropout"] == 4
    metrics = json.loads((built / "reports/prepare/metrics.json").read_text())
    assert metrics["ident_rows_in"] == metrics["ident_rows_out"] == 400
    scaler = json.loads((built / "data/windows/scaler.json").read_text())
    assert tuple(scaler) == STATE_NAMES + CONTROL_NAMES
    ident = pd.read_csv(built / "data/prepared/ident.csv")
    fitted = MinMaxScaler.fit(ident.iloc[: 250 + 10], STATE_NAMES + CONTROL_NAMES)  # training rows
    assert scaler == fitted.to_dict()
    sizes = {"train": 250, "val": 400 - 10 - 250, "test": 120 - 10}
    for split, n in sizes.items():
        with np.load(built / f"data/windows/{split}.npz") as data:
            assert data["inputs"].shape == (n, 10 + 10, 12)  # history + length
            assert data["targets"].shape == (n, 12)
            assert list(data["target_names"])[:3] == ["x", "y", "z"]


def test_same_seed_same_data(built, tmp_path):
    again = tmp_path / "again"
    assert run_stage(simulate.main, str(again)) == 0
    for name in ["ident_recorded.csv", "test_truth.csv", "ident_faulty.csv"]:
        assert (again / name).read_bytes() == (built / "data/raw" / name).read_bytes()


def test_a_field_log_is_cleaned_and_its_tail_held_out(built):
    write_params(built / "params.yaml", **{"prepare.source": "data/raw/ident_faulty.csv"})
    assert run_stage(prepare.main, "data/raw", "data/prepared", "reports/prepare/metrics.json") == 0
    metrics = json.loads((built / "reports/prepare/details.json").read_text())
    injected = json.loads((built / "data/raw/ident_faulty.json").read_text())["counts"]
    for reason, kind in [("duplicate_rows", "duplicate"), ("nan_rows", "dropout")]:
        assert metrics[f"ident_{reason}"] + metrics[f"test_{reason}"] == injected[kind]
    assert metrics["test_split"] == "tail"
    test = pd.read_csv(built / "data/prepared/test.csv")
    assert len(test) == pytest.approx(0.2 * 400, abs=1)


def test_runs_with_roles_are_each_a_segment_and_the_val_runs_validate(built):
    """Tank trials in the HSVA format, listed with their roles: each run a segment of its
    split, times increasing across them; the val runs are the validation windows."""
    roles = {"Z_10_01": "ident", "Z_20_05": "ident", "Z_10_05": "val", "Z_15_05": "test"}
    folder = built / "data/external/kvlcc2_hsva"
    folder.mkdir(parents=True)
    runs = []
    for name, role in roles.items():
        file = f"HSVA_CPMC_KVLCC2_{name}.dat"
        shutil.copy(REPO / "data/external/kvlcc2_hsva" / file, folder)
        runs.append({"path": f"data/external/kvlcc2_hsva/{file}", "role": role})
    write_params(
        built / "params.yaml",
        **{"prepare.source": "runs", "prepare.runs": runs, "prepare.format": "hsva"},
        **{"prepare.profile": "surface", "prepare.dt": 0.05, "monitor.check_every_s": 1.0},
    )
    assert run_stage(prepare.main, "data/raw", "data/prepared", "reports/prepare/metrics.json") == 0
    assert run_stage(window.main, "data/prepared", "data/windows") == 0
    tables = {n: pd.read_csv(built / f"data/prepared/{n}.csv") for n in ("ident", "val", "test")}
    # each run its own segments (a run with a long dropout is two)
    assert tables["ident"]["segment"].nunique() >= 2 and tables["val"]["segment"].nunique() >= 1
    assert (np.diff(tables["ident"]["t"]) > 0).all()
    details = json.loads((built / "reports/prepare/details.json").read_text())
    assert details["test_split"] == "runs" and details["ident_segments"] >= 2
    length = load_params(built / "params.yaml").window.length
    for split, log in [("train", "ident"), ("val", "val"), ("test", "test")]:
        with np.load(built / f"data/windows/{split}.npz") as windows:
            ends = window_ends(tables[log]["segment"].to_numpy(), length)
            np.testing.assert_array_equal(windows["t"], tables[log]["t"].to_numpy()[ends])


def test_the_simulators_noise_free_logs_are_not_repaired(built):
    cfg = load_params(built / "params.yaml").prepare
    for name in ["ident_truth", "test_truth"]:
        _, counts = clean_log(read_log(built / f"data/raw/{name}.csv"), cfg)
        assert counts["frozen_cells"] == counts["spike_cells"] == counts["repaired_rows"] == 0


def test_a_5000_row_field_log_runs_through_with_the_default_split(built):
    params = load_params(REPO / "params.yaml")
    rng = np.random.default_rng(11)
    truth = simulate_trial(VehicleModel(), params.simulate, 5000, rng, "field")
    (built / "data/external").mkdir(parents=True, exist_ok=True)
    write_log(
        add_sensor_noise(truth, params.simulate.noise, rng), built / "data/external/trial.csv"
    )
    write_params(  # the default split and windows; the tiny params elsewhere
        built / "params.yaml",
        **{"prepare.source": "data/external/trial.csv", "window.n_train": "paper"},
        **{"search.space.lstm.time_step": params.search.space.lstm.time_step, "window.length": 20},
    )
    assert run_stage(prepare.main, "data/raw", "data/prepared", "reports/prepare/metrics.json") == 0
    assert run_stage(window.main, "data/prepared", "data/windows") == 0
    with (
        np.load(built / "data/windows/train.npz") as train,
        np.load(built / "data/windows/val.npz") as val,
    ):
        n_train, n_val = len(train["targets"]), len(val["targets"])
    assert n_train == round((n_train + n_val) * 4000 / 4990) and n_val > 0


@pytest.mark.parametrize(
    ("changes", "log", "message"),
    [
        ({"prepare.spike_threshold": "high"}, None, "prepare.spike_threshold: Input should be"),
        ({"prepare.source": "data/external/trial.csv"}, "t,x\n0,1\n", "column 'y' is missing"),
        ({"prepare.source": "data/external/missing.csv"}, None, "file not found"),
    ],
)
def test_a_failing_prepare_leaves_earlier_outputs_intact(built, capsys, changes, log, message):
    before = snapshot(built / "data/prepared", built / "reports")
    if log is not None:
        (built / "data/external").mkdir(parents=True, exist_ok=True)
        (built / "data/external/trial.csv").write_text(log)
    write_params(built / "params.yaml", **changes)
    assert run_stage(prepare.main, "data/raw", "data/prepared", "reports/prepare/metrics.json") == 1
    error = capsys.readouterr().err
    assert error.startswith("error: ") and message in error and error.count("\n") == 1
    assert snapshot(built / "data/prepared", built / "reports") == before


def test_a_log_whose_heading_contradicts_its_yaw_rate_stops_prepare(built, capsys):
    log = read_log(built / "data/raw/ident_recorded.csv")  # heading in degrees, the rest in rad
    (built / "data/external").mkdir(parents=True, exist_ok=True)
    write_log(log.assign(psi=np.degrees(log["psi"])), built / "data/external/trial.csv")
    before = snapshot(built / "data/prepared", built / "reports")
    write_params(built / "params.yaml", **{"prepare.source": "data/external/trial.csv"})
    assert run_stage(prepare.main, "data/raw", "data/prepared", "reports/prepare/metrics.json") == 1
    error = capsys.readouterr().err
    assert "data/external/trial.csv: '" in error and "psi looks like degrees" in error
    assert error.count("\n") == 1
    assert snapshot(built / "data/prepared", built / "reports") == before


def test_leaving_the_envelope_is_a_clear_error(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    write_params(tmp_path / "params.yaml", **{"simulate.envelope.max_pitch_deg": 1.0})
    assert run_stage(simulate.main, "data/raw") == 1
    error = capsys.readouterr().err
    assert "ident trajectory: pitch reached" in error and "simulate.envelope.max_pitch_deg" in error
    assert not (tmp_path / "data/raw").exists()


def test_a_missing_input_is_one_clear_line(tmp_path, tiny_params, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert run_stage(window.main, "data/prepared", "data/windows") == 1
    error = capsys.readouterr().err
    assert (
        error == "error: data/prepared/ident.csv: not found; run the stages before this one "
        "(dvc repro)\n"
    )
