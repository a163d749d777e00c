"""The vessel stages (vessels/identify.py, vessels/evaluate.py) on short copies of the KVLCC2
trials: they run through, a further trial needs only its line in the runs, bad params change
nothing; the search takes its agent from the project's params.yaml."""

import importlib.util
import json
import shutil

import pandas as pd
import pytest
import yaml
from helpers import REPO, params_dict, snapshot, work_in
from mlflow import MlflowClient

from auvid.errors import run_stage
from auvid.tracking import experiment_id, tracking_uri

SOURCE = REPO / "data/external/kvlcc2_hsva"
TRIALS = {"Z_10_01": "ident", "Z_20_05": "ident", "Z_10_05": "val", "Z_15_05": "test"}


def script(name: str):
    spec = importlib.util.spec_from_file_location(name, REPO / "vessels" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


identify, evaluate = script("identify"), script("evaluate")


def short_copy(name: str, folder, rows: int = 1200) -> str:
    """The first `rows` samples (60 s) of a trial, header kept."""
    path = SOURCE / f"HSVA_CPMC_KVLCC2_{name}.dat"
    lines = path.read_bytes().splitlines(keepends=True)
    (folder / path.name).write_bytes(b"".join(lines[: 4 + rows]))
    return f"data/external/ship/{path.name}"


def vessel_folder(folder) -> None:
    """Short copies of TRIALS, the vessel's params (a small grid) as vessel.yaml, and the
    project's params.yaml (search.alpha 0.3: the agent's settings come from it) in `folder`."""
    ship = folder / "data/external/ship"
    ship.mkdir(parents=True)
    raw = yaml.safe_load((REPO / "vessels/kvlcc2/params.yaml").read_text())
    raw["runs"] = [{"path": short_copy(n, ship), "role": r} for n, r in TRIALS.items()]
    raw["graybox"] = {"terms": [["linear", "second"]], "ridge_alpha": [1e-6]}
    raw["graybox"] |= {"trial_offsets": [False, True], "sum_steps": [1, 20]}
    raw["graybox"] |= {"selection": "leave_one_out", "balance": "reversals"}
    space = {"n_n1": [8], "n_n2": [8], "batch_size": [64], "time_step": [3, 5]}
    raw["lstm"] = {"space": space, "max_trainings": 2}
    raw["train"] = {"epochs": 1, "learning_rate": 0.001, "patience": None, "device": "cpu"}
    (folder / "vessel.yaml").write_text(yaml.safe_dump(raw))
    (folder / "params.yaml").write_text(yaml.safe_dump(params_dict(**{"search.alpha": 0.3})))


@pytest.fixture
def vessel(tmp_path, monkeypatch, mlflow_store):
    monkeypatch.chdir(tmp_path)
    vessel_folder(tmp_path)
    return tmp_path


@pytest.fixture(scope="session")
def vessel_run(tmp_path_factory, mlflow_template):
    """Both stages run once on the vessel folder (leave_one_out), with its own MLflow store."""
    folder = tmp_path_factory.mktemp("vessel")
    vessel_folder(folder)
    shutil.copy(mlflow_template, folder / "mlflow-test.db")
    with pytest.MonkeyPatch.context() as patch:
        work_in(folder, patch)
        run_both()
    return folder


def run_both() -> None:
    assert run_stage(identify.main, "vessel.yaml", "out/identify") == 0
    assert run_stage(evaluate.main, "vessel.yaml", "out/identify", "out/evaluate") == 0


def test_the_stages_score_every_family_on_the_held_out_trials(vessel_run, monkeypatch):
    work_in(vessel_run, monkeypatch)
    scored_the_held_out_trials(vessel_run, "leave_one_out")


def test_a_val_selection_scores_the_val_trial_too(vessel):
    raw = yaml.safe_load((vessel / "vessel.yaml").read_text())
    raw["graybox"]["selection"] = "val"
    (vessel / "vessel.yaml").write_text(yaml.safe_dump(raw))
    run_both()
    scored_the_held_out_trials(vessel, "val")


def scored_the_held_out_trials(vessel, selection: str) -> None:
    """Every family scored on the test trial (and, with a val selection, the val trial), the
    gray-box the best candidate, the LSTM the search's best, with the project's agent."""
    details = json.loads((vessel / "out/identify/details.json").read_text())
    assert details["trials"]["test"] == ["HSVA_CPMC_KVLCC2_Z_15_05"]
    metrics = json.loads((vessel / "out/evaluate/metrics.json").read_text())
    families = ("graybox", "linear", "hybrid", "lstm", "dead_reckoning")
    rules = ("", "_zigzag_rule", "_own_balance", "_reversals_balance")
    balanced = {f"dead_reckoning_{b}_balance_heading_rmse_deg" for b in ("own", "reversals")}
    expected = {f"{f}{rule}_heading_rmse_deg" for f in families for rule in rules}
    assert set(metrics) == expected - balanced
    report = (vessel / "out/evaluate/REPORT.md").read_text()
    assert "reported on HSVA_CPMC_KVLCC2_Z_15_05" in report
    assert "## Test trials, measured rudder, balance from the reversals" in report
    assert (vessel / "out/evaluate/HSVA_CPMC_KVLCC2_Z_15_05.png").stat().st_size > 10_000
    # a leave-one-out selection fits the chosen models on the val trial: it is not scored
    scored = set(pd.read_csv(vessel / "out/evaluate/scores.csv")["trial"])
    assert ("HSVA_CPMC_KVLCC2_Z_10_05" in scored) == (selection == "val")
    selection_csv = pd.read_csv(vessel / "out/identify/selection.csv")
    assert (selection_csv["chosen"] == "graybox").sum() == 1
    best = selection_csv.loc[selection_csv["chosen"] == "graybox", "score"].item()
    assert best == selection_csv["score"].min()
    # the LSTM: the search's best of the configurations it trained
    search = pd.read_csv(vessel / "out/identify/lstm_search.csv")  # the search's trials.csv
    trained = search[search["source"] != "revisit"]
    assert sorted(trained["time_step"]) == [3, 5]
    chosen = trained.loc[trained["val_mse"].idxmin(), "time_step"]
    assert details["lstm"] == f"LSTM (8, 8, 64, {chosen})"
    assert details["hybrid"] == f"LSTM (8, 8, 64, {chosen}) on the gray-box"
    # with the agent of the project's params.yaml (search.alpha 0.3 there) and lstm's budget
    client = MlflowClient(tracking_uri())
    (parent,) = client.search_runs([experiment_id()], "params.alpha = '0.3'")
    assert parent.data.params["max_trainings"] == "2"


def test_a_further_trial_needs_only_its_line_in_the_runs(vessel):
    raw = yaml.safe_load((vessel / "vessel.yaml").read_text())
    path = short_copy("Z_20_10_S", vessel / "data/external/ship")
    raw["runs"].append({"path": path, "role": "test"})
    (vessel / "vessel.yaml").write_text(yaml.safe_dump(raw))
    run_both()
    scores = (vessel / "out/evaluate/scores.csv").read_text()
    assert "HSVA_CPMC_KVLCC2_Z_20_10_S,test,zigzag rule,graybox" in scores


def test_bad_params_stop_the_stages_and_change_nothing(vessel_run, tmp_path, monkeypatch, capsys):
    vessel = tmp_path / "vessel"
    shutil.copytree(vessel_run, vessel)
    work_in(vessel, monkeypatch)
    before = snapshot(vessel / "out")
    raw = yaml.safe_load((vessel / "vessel.yaml").read_text())
    raw["read"]["format"] = "xlsx"
    (vessel / "vessel.yaml").write_text(yaml.safe_dump(raw))
    assert run_stage(identify.main, "vessel.yaml", "out/identify") == 1
    assert run_stage(evaluate.main, "vessel.yaml", "out/identify", "out/evaluate") == 1
    assert "read.format" in capsys.readouterr().err
    assert snapshot(vessel / "out") == before
