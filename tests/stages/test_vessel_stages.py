"""The vessel stages (vessels/identify.py, vessels/evaluate.py) on short copies of the KVLCC2
trials: they run through, a further trial needs only its line in the runs, bad params change
nothing."""

import importlib.util
import json

import pandas as pd
import pytest
import yaml
from helpers import REPO, snapshot

from auvid.errors import run_stage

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


@pytest.fixture
def vessel(tmp_path, monkeypatch, mlflow_store):
    monkeypatch.chdir(tmp_path)
    folder = tmp_path / "data/external/ship"
    folder.mkdir(parents=True)
    raw = yaml.safe_load((REPO / "vessels/kvlcc2/params.yaml").read_text())
    raw["runs"] = [{"path": short_copy(n, folder), "role": r} for n, r in TRIALS.items()]
    raw["graybox"] = {"terms": [["linear", "second"]], "ridge_alpha": [1e-6]}
    raw["graybox"] |= {"trial_offsets": [False, True], "sum_steps": [1, 20]}
    raw["graybox"]["selection"] = "leave_one_out"
    space = {"n_n1": [8], "n_n2": [8], "batch_size": [64], "time_step": [3, 5]}
    raw["lstm"] = {"space": space, "max_trainings": 2, "epochs": 1, "learning_rate": 0.001}
    (tmp_path / "params.yaml").write_text(yaml.safe_dump(raw))
    return tmp_path


def run_both() -> None:
    assert run_stage(identify.main, "params.yaml", "out/identify") == 0
    assert run_stage(evaluate.main, "params.yaml", "out/identify", "out/evaluate") == 0


@pytest.mark.parametrize("selection", ["leave_one_out", "val"])
def test_the_stages_score_every_family_on_the_held_out_trials(vessel, selection):
    raw = yaml.safe_load((vessel / "params.yaml").read_text())
    raw["graybox"]["selection"] = selection
    (vessel / "params.yaml").write_text(yaml.safe_dump(raw))
    run_both()
    details = json.loads((vessel / "out/identify/details.json").read_text())
    assert details["trials"]["test"] == ["HSVA_CPMC_KVLCC2_Z_15_05"]
    metrics = json.loads((vessel / "out/evaluate/metrics.json").read_text())
    families = ("graybox", "linear", "hybrid", "lstm", "dead_reckoning")
    assert set(metrics) == {
        f"{f}{rule}_heading_rmse_deg" for f in families for rule in ("", "_zigzag_rule")
    }
    report = (vessel / "out/evaluate/REPORT.md").read_text()
    assert "reported on HSVA_CPMC_KVLCC2_Z_15_05" in report
    assert (vessel / "out/evaluate/HSVA_CPMC_KVLCC2_Z_15_05.png").stat().st_size > 10_000
    # a leave-one-out selection fits the chosen models on the val trial: it is not scored
    scored = set(pd.read_csv(vessel / "out/evaluate/scores.csv")["trial"])
    assert ("HSVA_CPMC_KVLCC2_Z_10_05" in scored) == (selection == "val")
    selection_csv = pd.read_csv(vessel / "out/identify/selection.csv")
    assert (selection_csv["chosen"] == "graybox").sum() == 1
    best = selection_csv.loc[selection_csv["chosen"] == "graybox", "score"].item()
    assert best == selection_csv["score"].min()
    # the LSTM: the search's best of the configurations it trained
    search = pd.read_csv(vessel / "out/identify/lstm_search.csv")
    trained = search[search["trained"]]
    assert sorted(trained["time_step"]) == [3, 5]
    chosen = trained.loc[trained["val_mse"].idxmin(), "time_step"]
    assert details["lstm"] == f"LSTM (8, 8, 64, {chosen})"
    assert details["hybrid"] == f"LSTM (8, 8, 64, {chosen}) on the gray-box"


def test_a_further_trial_needs_only_its_line_in_the_runs(vessel):
    raw = yaml.safe_load((vessel / "params.yaml").read_text())
    path = short_copy("Z_20_10_S", vessel / "data/external/ship")
    raw["runs"].append({"path": path, "role": "test"})
    (vessel / "params.yaml").write_text(yaml.safe_dump(raw))
    run_both()
    scores = (vessel / "out/evaluate/scores.csv").read_text()
    assert "HSVA_CPMC_KVLCC2_Z_20_10_S,test,zigzag rule,graybox" in scores


def test_bad_params_stop_the_stages_and_change_nothing(vessel, capsys):
    run_both()
    before = snapshot(vessel / "out")
    raw = yaml.safe_load((vessel / "params.yaml").read_text())
    raw["read"]["format"] = "xlsx"
    (vessel / "params.yaml").write_text(yaml.safe_dump(raw))
    assert run_stage(identify.main, "params.yaml", "out/identify") == 1
    assert run_stage(evaluate.main, "params.yaml", "out/identify", "out/evaluate") == 1
    assert "read.format" in capsys.readouterr().err
    assert snapshot(vessel / "out") == before
