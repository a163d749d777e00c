"""`dvc repro` of the whole pipeline on tiny params in a fresh git repository, twice."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from helpers import REPO, write_params

from auvid.data.hsva import read_hsva


def sh(*cmd: str, cwd: Path) -> str:
    env = os.environ | {
        "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}",
        "DVC_NO_ANALYTICS": "1",
    }
    done = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    assert done.returncode == 0, f"{' '.join(cmd)} failed:\n{done.stdout}\n{done.stderr}"
    return done.stdout


def flatten(data: dict) -> dict:
    out = {}
    for key, value in data.items():
        out |= (
            {f"{key}.{k}": v for k, v in flatten(value).items()}
            if isinstance(value, dict)
            else {key: value}
        )
    return out


STAGES = ["simulate", "prepare", "window", "train_baseline", "search", "train_hybrid"]
STAGES += ["train_graybox", "evaluate", "compare", "monitor", "report"]


def new_project(tmp_path: Path) -> Path:
    """A git and DVC repository with the pipeline, its code, data/external and the benchmark
    tables the report reads."""
    project = tmp_path / "project"
    project.mkdir()
    for name in ["stages", "src", "data/external"]:
        shutil.copytree(REPO / name, project / name, ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(REPO / "dvc.yaml", project)
    for folder, names in [  # the exhaustive table's replay and the monitor's, for the report
        ("benchmarks/hpo", ["spread.csv", "summary.csv", "repeats.csv"]),
        ("benchmarks/monitor_detection", ["summary.csv", "choice.json"]),
    ]:
        (project / folder).mkdir(parents=True)
        for name in names:
            shutil.copy(REPO / folder / name, project / folder)
    sh("git", "init", "-q", cwd=project)
    sh("dvc", "init", "-q", cwd=project)
    return project


def test_dvc_repro_builds_everything_then_does_nothing(tmp_path, mlflow_store):
    project = new_project(tmp_path)
    write_params(project / "params.yaml")

    first = sh("dvc", "repro", cwd=project)
    for stage in STAGES:
        assert f"Running stage '{stage}'" in first
    for name in ["ident_truth", "ident_recorded", "test_truth", "test_recorded", "ident_faulty"]:
        assert (project / "data/raw" / f"{name}.csv").is_file()
    assert (project / "data/windows/scaler.json").is_file()
    metrics = json.loads((project / "reports/prepare/metrics.json").read_text())
    assert metrics["ident_rows_out"] == 400
    with np.load(project / "data/windows/val.npz") as val:
        assert val["inputs"].shape == (140, 10 + 10, 12)  # history + length
    assert (project / "models/baseline.pt").is_file()
    assert "val_mse_x1e6" in json.loads(
        (project / "reports/train_baseline/metrics.json").read_text()
    )
    assert not (project / ".mlflow").exists()  # the test's store, never the project's
    assert (project / "models/best.pt").is_file() and (project / ".auvid/trials").is_dir()
    assert (project / "models/hybrid.pt").is_file() and (project / "models/graybox.pt").is_file()
    candidates = pd.read_csv(project / "reports/train_graybox/candidates.csv")
    # a candidate whose val rollouts diverge scores nan; the kept one is the best of the rest
    kept = json.loads((project / "reports/train_graybox/details.json").read_text())
    scores = candidates["val_position_error_m"]
    assert len(candidates) == 6 and scores.notna().sum() >= 3
    assert kept["val_position_error_m_at_20_closed_form"] == pytest.approx(scores.min())
    assert kept["refine_epochs"] >= 1  # then its roll refined on rollouts
    observers = pd.read_csv(project / "reports/train_graybox/observers.csv")  # and its start
    assert len(observers) == 9  # observed with the pair of gains of the lowest val M^H
    (best,) = [row for _, row in observers.iterrows() if row["chosen"]]
    assert best["m_h"] == observers["m_h"].min()
    assert kept["observer_gains"] == [best["attitude_gain"], best["velocity_gain"]]
    assert kept["val_position_error_m_at_20"] == pytest.approx(best["position_error_m"])
    coefficients = pd.read_csv(project / "reports/train_graybox/coefficients.csv")
    assert coefficients["implied"].notna().sum() >= 9  # the simulator's own, where one to one
    text = (project / "reports/REPORT.md").read_text()
    assert "## Table 5." in text and "## Monitoring" in text
    assert "identified / simulator" in text
    assert f"refined on the model's own rollouts ({kept['refine_epochs']} epochs" in text
    assert "Its rollouts start from" in text  # the observer's estimate, or the recorded state
    assert "## Is the search worth it?" in text
    assert "Reading: " in text and "seed-to-seed std" in text
    shown = sh("dvc", "metrics", "show", cwd=project)
    stages = ["prepare", "train_baseline", "search", "train_hybrid", "evaluate", "compare"]
    for name in [*stages, "monitor"]:
        assert f"reports/{name}/metrics.json" in shown
    assert "optimized.val_mse_x1e6" in shown and "best_val_mse_x1e6" in shown
    assert "dr.test_position_error_m_h20" in shown and "e-0" not in shown  # readable at DVC's
    every = json.loads(sh("dvc", "metrics", "show", "--json", cwd=project))  # default precision
    files = next(iter(every.values()))["data"]
    assert sum(len(flatten(f["data"])) for f in files.values()) <= 50  # a handful per stage

    second = sh("dvc", "repro", cwd=project)
    assert "Running stage" not in second
    assert "up to date" in second

    # the search over the gray-box's grid, its best the `optimized` method downstream
    family = {"search.family": "graybox", "search.objective": "position"}
    write_params(project / "params.yaml", **family, **{"hybrid.config": [16, 16, 32, 10]})
    third = sh("dvc", "repro", cwd=project)
    for stage in ["search", "evaluate", "report"]:
        assert f"Running stage '{stage}'" in third
    best = json.loads((project / "reports/search/best.json").read_text())
    assert best["family"] == "graybox" and "sum_steps" in best["configuration"]
    details = json.loads((project / "reports/evaluate/details.json").read_text())
    assert "terms, trapezoidal, lags" in details["optimized"]["configuration"]  # gray-box label
    assert "## Table 5." in (project / "reports/REPORT.md").read_text()


def test_a_ship_that_records_the_horizontal_plane_runs_through_on_its_channels(
    tmp_path, mlflow_store
):
    """A KVLCC2 tank trial (data/external/kvlcc2_hsva) as a logger would write it, with only
    the surface channels (and a roll column the profile leaves out): every stage runs, and
    nothing is predicted, trained or scored on the states the log does not record."""
    project = new_project(tmp_path)
    trials = project / "data/external/kvlcc2_hsva"
    for name, trial, seconds in [("ident", "Z_10_01", 60.0), ("test", "Z_15_05", 30.0)]:
        table = read_hsva(trials / f"HSVA_CPMC_KVLCC2_{trial}.dat")
        table = table[table["t"] <= seconds].rename(columns={"phi": "roll"})
        table[["t", "x", "y", "psi", "u", "v", "r", "roll", "n", "delta_r"]].to_csv(
            project / f"data/external/ship_{name}.csv", index=False
        )
    ship = {"prepare.source": "data/external/ship_ident.csv", "prepare.profile": "surface"}
    ship |= {"prepare.test_source": "data/external/ship_test.csv", "prepare.propeller_unit": "rps"}
    ship |= {"monitor.source": "data/external/ship_test.csv"}  # the monitor on a log of the ship
    ship |= {"graybox.library": "mmg", "graybox.terms": ["linear", "second"]}  # a ship's terms
    ship |= {"graybox.refine_dofs": ["r"]}
    write_params(project / "params.yaml", **ship)

    first = sh("dvc", "repro", cwd=project)
    for stage in STAGES:
        assert f"Running stage '{stage}'" in first
    absent = ["z", "phi", "theta", "w", "p", "q", "delta_s"]
    details = json.loads((project / "reports/prepare/details.json").read_text())
    assert details["absent_channels"] == absent
    with np.load(project / "data/windows/val.npz") as val:
        assert val["present"].sum() == 6
    scores = json.loads((project / "reports/evaluate/details.json").read_text())
    for method in ["optimized", "hybrid", "graybox"]:
        assert "test_rmse_r" in scores[method]
        assert not [k for k in scores[method] if k.split("_")[-1] in absent]
    series = pd.read_csv(project / "reports/evaluate/series.csv")
    unrecorded = [c for c in series if c.split("_")[0] in absent]
    assert unrecorded and (series[unrecorded] == 0).all().all()  # predicted as exactly 0
    text = (project / "reports/REPORT.md").read_text()
    assert "over the 6 state changes the log records (x, y, psi, u, v, r" in text
    assert "| term | u | v | r |" in text and "| u^2 |" in text  # the mmg library's table
    checks = pd.read_csv(project / "reports/monitor/checks.csv")
    assert len(checks) and checks["score"].notna().all()
    assert not checks["worst_channel"].isin(absent).any()
