"""A ship through the pipeline's stages (stages/*.py) on its own params file, as
vessels/kvlcc2/ runs it, on short copies of the KVLCC2 trials: the gray-box chosen on whole
held-out runs, every test run scored whole as a zigzag and reported, a further run needs only
its line in the runs, bad params change nothing."""

import json
import shutil

import pandas as pd
import pytest
import stage_scripts
import yaml
from helpers import REPO, snapshot, work_in, write_params
from mlflow import MlflowClient
from stage_scripts import STAGE_ARGS

from auvid.data.runs import prepared_runs
from auvid.errors import run_stage
from auvid.tracking import experiment_id, tracking_uri

SOURCE = REPO / "data/external/kvlcc2_hsva"
RUNS = {"Z_10_01": "ident", "Z_20_05": "ident", "Z_10_05": "val", "Z_15_05": "test"}
SHIP = {  # what the ship's params file changes of the project's (tiny) params.yaml
    "prepare": {"source": "runs", "format": "hsva", "profile": "surface", "dt": 0.05},
    "window": {"length": 5, "history": 0},
    "train_baseline": {"config": [8, 8, 64, 3]},
    "graybox": {
        "library": "mmg",
        "terms": ["linear", "second"],
        "refine_dofs": [],
        "observer": {"rows": 10, "attitude": [1.0], "velocity": [1.0]},
        "selection": {
            "terms": [["linear", "second"]],
            "ridge_alpha": [1e-6],
            "run_offsets": [False, True],
            "sum_steps": [1, 20],
            "folds": "leave_one_out",
            "balance": "approach",
        },
    },
    "hybrid": {"rollout_steps": 1},
    "evaluate": {
        "zigzag": True,
        "manoeuvres": {
            "length_m": 7.0,
            "scale": 45.714,
            "turns_deg": [35.0],
            "zigzags_deg": [[10.0, 10.0]],
            "seconds": 60.0,
        },
    },  # fmt: skip
    "monitor": {"source": "simulated"},  # nothing to check
}
METHODS = ("unoptimized", "optimized", "hybrid", "graybox", "linear")


def short_copy(name: str, folder, rows: int = 1200) -> str:
    """The first `rows` samples (60 s) of a trial, header kept."""
    path = SOURCE / f"HSVA_CPMC_KVLCC2_{name}.dat"
    lines = path.read_bytes().splitlines(keepends=True)
    (folder / path.name).write_bytes(b"".join(lines[: 4 + rows]))
    return f"data/external/ship/{path.name}"


def ship_folder(folder) -> None:
    """Short copies of RUNS, a tiny params.yaml (search.alpha 0.3) and ship.yaml, which extends
    it with SHIP, in `folder`."""
    ship = folder / "data/external/ship"
    ship.mkdir(parents=True)
    space = {"n_n1": [8], "n_n2": [8], "batch_size": [64], "time_step": [3, 5]}
    write_params(folder / "params.yaml", **{"search.alpha": 0.3, "search.space.lstm": space})
    raw = {"extends": "params.yaml", **SHIP}
    raw["prepare"] = raw["prepare"] | {"frozen_samples": 0}
    raw["prepare"]["runs"] = [{"path": short_copy(n, ship), "role": r} for n, r in RUNS.items()]
    raw["search"] = {"max_trainings": 2, "space": {"lstm": space, "graybox": GRAYBOX_SPACE}}
    base = yaml.safe_load((folder / "params.yaml").read_text())["evaluate"]["methods"]
    methods = {n: base[n] for n in METHODS if n != "linear"}
    methods["linear"] = base["graybox"] | {"checkpoint": "models/linear.pt"}
    raw["evaluate"]["methods"] = methods | {n: base[n] for n in ("ridge", "ridge_structured")}
    (folder / "ship.yaml").write_text(yaml.safe_dump(raw, sort_keys=False))


GRAYBOX_SPACE = {"propeller_lag_s": [0.0], "fin_lag_s": [0.0], "sum_steps": [1]}


def run_stages(*names: str) -> None:
    for name in names:
        args = STAGE_ARGS[name]
        assert run_stage(getattr(stage_scripts, name).main, *args, "ship.yaml") == 0, name


@pytest.fixture(scope="session")
def ship_run(tmp_path_factory, mlflow_template):
    """Every stage but simulate run once on the ship folder, with its own MLflow store."""
    folder = tmp_path_factory.mktemp("ship")
    ship_folder(folder)
    shutil.copy(mlflow_template, folder / "mlflow-test.db")
    with pytest.MonkeyPatch.context() as patch:
        work_in(folder, patch)
        run_stages(*(name for name in STAGE_ARGS if name != "simulate"))
    return folder


@pytest.fixture
def ship(ship_run, tmp_path, monkeypatch):
    shutil.copytree(ship_run, tmp_path, dirs_exist_ok=True)
    work_in(tmp_path, monkeypatch)
    return tmp_path


def test_every_method_is_scored_on_the_whole_test_run_and_reported(ship_run, monkeypatch):
    work_in(ship_run, monkeypatch)
    scores = pd.read_csv(ship_run / "reports/evaluate/zigzag.csv")
    assert set(scores["run"]) == {"HSVA_CPMC_KVLCC2_Z_15_05"}  # the val run chose: not scored
    cases = scores.groupby("method")["rudder"].apply(set)
    balanced = {f"measured, {b} (calibrated on the scored heading)" for b in
                ("balance from the reversals", "own yaw balance")}  # fmt: skip
    for name in METHODS:
        assert cases[name] == {"measured", "zigzag rule"} | balanced, name
    assert cases["dr"] == {"measured", "zigzag rule"}  # no dynamics for a balance to shift
    metrics = json.loads((ship_run / "reports/evaluate/metrics.json").read_text())
    # the predictions only: nothing calibrated on the scored heading
    assert set(metrics["graybox"]) >= {"heading_rmse_deg", "heading_rmse_deg_zigzag_rule"}
    assert not any("balance" in key for key in metrics["graybox"])
    prepared = json.loads((ship_run / "data/prepared/runs.json").read_text())
    assert prepared["check_deg"]["HSVA_CPMC_KVLCC2_Z_15_05"] == 5.0  # from the header: Z15/5
    report = (ship_run / "reports/REPORT.md").read_text()
    assert "## Whole runs as zigzags" in report
    assert "### Test runs, balance from the reversals (calibrated)" in report
    assert "| term | u | v | r |" in report  # the mmg library's coefficients
    figure = ship_run / "reports/figures/zigzag_HSVA_CPMC_KVLCC2_Z_15_05.png"
    assert figure.stat().st_size > 10_000


def test_every_model_sails_the_standard_manoeuvres_at_both_scales(ship_run):
    table = pd.read_csv(ship_run / "reports/evaluate/manoeuvres.csv")
    assert len(table) == len(METHODS) * 2 * 2  # a turning circle and a zigzag, at two scales
    turns = table[table["manoeuvre"] == "turning circle +35 deg"].set_index(["method", "scale"])
    ship, model = turns.xs("ship", level="scale"), turns.xs("model", level="scale")
    assert ship["advance_m"].to_numpy() == pytest.approx(45.714 * model["advance_m"].to_numpy())
    assert ship["time_to_90_deg_s"].to_numpy() == pytest.approx(
        45.714**0.5 * model["time_to_90_deg_s"].to_numpy()
    )
    assert ship["advance_per_length"].to_numpy() == pytest.approx(
        model["advance_per_length"].to_numpy()
    )  # Froude's law keeps the ship's proportions
    assert "## Standard manoeuvres" in (ship_run / "reports/REPORT.md").read_text()
    assert (ship_run / "reports/figures/turning_circles.png").stat().st_size > 10_000


def test_the_graybox_is_the_best_candidate_on_whole_held_out_runs(ship_run):
    candidates = pd.read_csv(ship_run / "reports/train_graybox/candidates.csv")
    assert len(candidates) == 8  # (linear, linear+second) x run_offsets x sum_steps
    chosen = candidates["chosen"].fillna("").str.split("+")
    assert candidates.loc[chosen.map(lambda c: "graybox" in c), "score"].item() == min(
        candidates["score"]
    )
    folds = [c for c in candidates if c.startswith("score_")]  # a score per held-out run
    assert len(folds) == 3
    assert candidates[folds].mean(axis=1).to_numpy() == pytest.approx(candidates["score"])
    assert (ship_run / "models/linear.pt").exists()
    details = json.loads((ship_run / "reports/train_graybox/details.json").read_text())
    assert details["candidates"] == 8


def test_the_search_takes_the_projects_agent_and_the_ships_budget(ship_run, monkeypatch):
    work_in(ship_run, monkeypatch)
    trials = pd.read_csv(ship_run / "reports/search/trials.csv")
    assert sorted(trials.loc[trials["source"] != "revisit", "time_step"]) == [3, 5]
    client = MlflowClient(tracking_uri())
    (parent,) = client.search_runs([experiment_id()], "params.alpha = '0.3'")
    assert parent.data.params["max_trainings"] == "2"


def test_a_further_run_needs_only_its_line_in_the_runs(ship):
    raw = yaml.safe_load((ship / "ship.yaml").read_text())
    path = short_copy("Z_20_10_S", ship / "data/external/ship")
    raw["prepare"]["runs"].append({"path": path, "role": "test"})
    (ship / "ship.yaml").write_text(yaml.safe_dump(raw, sort_keys=False))
    run_stages("prepare", "window", "evaluate")
    scores = pd.read_csv(ship / "reports/evaluate/zigzag.csv")
    assert set(scores["run"]) == {"HSVA_CPMC_KVLCC2_Z_15_05", "HSVA_CPMC_KVLCC2_Z_20_10_S"}


def full_scale_copy(name: str, folder, scale: float) -> str:
    """A short copy of a trial as the ship would log it, `scale` times the model (Froude)."""
    source = folder / f"HSVA_CPMC_KVLCC2_{name}.dat"
    lines = source.read_bytes().splitlines(keepends=True)
    powers = [0.5, 1, 1, 0, 0.5, 0.5, -0.5, 0, 0, -0.5, 0, 0]  # t x y psi x_dot y_dot r phi d n
    rows = [
        " ".join(f"{float(v) * scale**p:.9f}" for v, p in zip(line.split(), powers, strict=True))
        for line in lines[4:]
    ]
    target = folder / f"full_scale_{name}.dat"
    target.write_bytes(b"".join(lines[:4]) + "\n".join(rows).encode() + b"\n")
    return f"data/external/ship/{target.name}"


def test_a_full_scale_trial_is_read_at_the_models_scale(ship):
    raw = yaml.safe_load((ship / "ship.yaml").read_text())
    full = full_scale_copy("Z_15_05", ship / "data/external/ship", 45.714)
    raw["prepare"]["runs"].append({"path": full, "role": "test", "scale": 45.714})
    (ship / "ship.yaml").write_text(yaml.safe_dump(raw, sort_keys=False))
    run_stages("prepare")
    runs = prepared_runs(ship / "data/prepared", ("test",))
    model, ship_run = (r.table for r in runs)
    assert runs[1].check == runs[0].check  # the header's check angle
    pd.testing.assert_frame_equal(model, ship_run, atol=1e-6, rtol=1e-6)


def test_bad_params_stop_the_stages_and_change_nothing(ship, capsys):
    before = snapshot(ship / "data", ship / "models", ship / "reports")
    raw = yaml.safe_load((ship / "ship.yaml").read_text())
    raw["graybox"]["selection"]["terms"] = [["linear", "thrust"]]  # a term of the AUV's library
    (ship / "ship.yaml").write_text(yaml.safe_dump(raw, sort_keys=False))
    for name in ("prepare", "train_graybox", "evaluate"):
        assert run_stage(getattr(stage_scripts, name).main, *STAGE_ARGS[name], "ship.yaml") == 1
    message = capsys.readouterr().err
    assert "ship.yaml" in message and "graybox.selection.terms: thrust" in message
    assert snapshot(ship / "data", ship / "models", ship / "reports") == before
