"""The exhaustive table on a two-worker local Ray instance: two trainings, through the search's
trial cache, each an MLflow run, and nothing trained twice."""

import importlib
import sys

import pandas as pd
from helpers import REPO, write_params
from mlflow import MlflowClient
from stage_scripts import search

from auvid.errors import run_stage
from auvid.tracking import EXPERIMENT

sys.path.insert(0, str(REPO / "benchmarks/hpo"))
table = importlib.import_module("table")
GRID = {
    "search.space.n_n1": [8],
    "search.space.n_n2": [8],
    "search.space.batch_size": [64],
    "search.space.time_step": [5, 10],
}
ARGS = ("data/windows", "data/windows/scaler.json", "benchmarks/hpo/table.csv")


def test_two_trainings_on_two_ray_workers_then_none(built, mlflow_store, capsys):
    write_params(built / "params.yaml", **GRID, **{"table.seeds": [3], "table.workers": 2})
    assert run_stage(table.main, *ARGS) == 0
    rows = pd.read_csv(built / "benchmarks/hpo/table.csv")
    assert list(rows["time_step"]) == [5, 10] and set(rows["seed"]) == {3}
    assert (rows["val_mse"] > 0).all() and (rows["test_mse_attitude"] > 0).all()
    assert (rows["epochs"] == 2).all() and (rows["seconds"] > 0).all()
    client = MlflowClient(mlflow_store)
    runs = client.search_runs([client.get_experiment_by_name(EXPERIMENT).experiment_id])
    (parent,) = [r for r in runs if r.info.run_name == "table"]
    children = [r for r in runs if r.data.tags.get("mlflow.parentRunId") == parent.info.run_id]
    assert len(children) == 2 and parent.info.status == "FINISHED"

    assert run_stage(table.main, *ARGS) == 0  # complete: no Ray, no training
    assert pd.read_csv(built / "benchmarks/hpo/table.csv").equals(rows)
    assert len(client.search_runs([parent.info.experiment_id])) == len(runs)


def test_a_stale_row_is_dropped_and_trained_again(built, mlflow_store, tmp_path, monkeypatch):
    write_params(built / "params.yaml", **GRID, **{"table.seeds": [3], "table.workers": 2})
    assert run_stage(table.main, *ARGS) == 0
    path = built / "benchmarks/hpo/table.csv"
    rows = pd.read_csv(path)
    rows.loc[0, "key"] = "trained-by-older-code"
    rows.to_csv(path, index=False)
    monkeypatch.setenv("AUVID_STATE", str(tmp_path / "elsewhere"))  # another machine's cache
    assert run_stage(table.main, *ARGS) == 0
    again = pd.read_csv(path)
    assert len(again) == 2 and "trained-by-older-code" not in set(again["key"])
    assert again.loc[1, "key"] == rows.loc[1, "key"]  # kept without its cache entry


def test_the_search_reuses_the_tables_trainings(built, mlflow_store):
    changes = {**GRID, "table.seeds": [2022], "table.workers": 2, "search.max_trainings": 2}
    write_params(built / "params.yaml", **changes)
    assert run_stage(table.main, *ARGS) == 0
    out = ("data/windows", "data/windows/scaler.json", "models/best.pt", "reports/search")
    assert run_stage(search.main, *out) == 0
    trials = pd.read_csv(built / "reports/search/trials.csv")
    assert set(trials["source"]) <= {"cached", "revisit"}
