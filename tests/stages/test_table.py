"""The exhaustive table on a two-worker local Ray instance: two trainings, through the search's
trial cache, each an MLflow run, and nothing trained twice."""

import importlib
import sys
from pathlib import Path

import pandas as pd
import pytest
from helpers import REPO, write_params
from mlflow import MlflowClient
from stage_scripts import search

import auvid.hpo.hpobench
import auvid.hpo.table
import auvid.hpo.trialcache
from auvid.errors import AuvidError, run_stage
from auvid.tracking import EXPERIMENT

sys.path.insert(0, str(REPO / "benchmarks/hpo"))
table = importlib.import_module("table")
GRID = {
    "search.space.lstm.n_n1": [8],
    "search.space.lstm.n_n2": [8],
    "search.space.lstm.batch_size": [64],
    "search.space.lstm.time_step": [5, 10],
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


def test_a_build_under_another_key_keeps_every_row(built, mlflow_store, tmp_path, monkeypatch):
    write_params(built / "params.yaml", **GRID, **{"table.seeds": [3], "table.workers": 2})
    assert run_stage(table.main, *ARGS) == 0
    path = built / "benchmarks/hpo/table.csv"
    under_a = pd.read_csv(path)
    monkeypatch.setenv("AUVID_STATE", str(tmp_path / "elsewhere"))  # another machine's cache
    monkeypatch.setattr(auvid.hpo.trialcache, "code_fingerprint", lambda family: "edited model.py")
    assert run_stage(table.main, *ARGS) == 0
    both = pd.read_csv(path)
    assert len(both) == 4 and set(under_a["key"]) < set(both["key"])
    kept = both[both["key"].isin(under_a["key"])].reset_index(drop=True)
    assert kept.equals(under_a)  # every row of key A as it was, B's beside them
    assert set(both["code"]) == {under_a["code"][0], "edited model.py"}
    edited = both.loc[both["code"] == "edited model.py", "provenance"].iloc[0]
    rows, line = auvid.hpo.hpobench.one_provenance(both, edited[:6])
    assert len(rows) == 2 and (rows["code"] == "edited model.py").all() and "2 rows" in line
    with pytest.raises(AuvidError, match="equal size"):
        auvid.hpo.hpobench.one_provenance(both)  # two complete provenances: no silent choice


def test_a_kill_during_a_write_leaves_the_previous_table(tmp_path, monkeypatch):
    path = tmp_path / "table.csv"
    row = {"n_n1": 8, "n_n2": 8, "batch_size": 64, "time_step": 5, "seed": 3, "val_mse": 1.0}
    row |= {"key": "a", "provenance": "p", "code": "c"}
    auvid.hpo.table.write_table(path, {"a": row})
    before = path.read_bytes()

    def killed(self, target, **kwargs):
        Path(target).write_text("n_n1,n_n2\n8,")  # half a file, then the kill
        raise KeyboardInterrupt

    monkeypatch.setattr(pd.DataFrame, "to_csv", killed)
    with pytest.raises(KeyboardInterrupt):
        auvid.hpo.table.write_table(path, {"a": row, "b": row | {"key": "b", "seed": 4}})
    assert path.read_bytes() == before and list(tmp_path.iterdir()) == [path]


def test_a_table_without_provenance_is_refused(tmp_path):
    path = tmp_path / "table.csv"
    pd.DataFrame({c: [1] for c in [*auvid.hpo.table.COLUMNS, "key"]}).to_csv(path, index=False)
    with pytest.raises(AuvidError, match="no column provenance"):
        auvid.hpo.table.read_table(path)


def test_the_search_reuses_the_tables_trainings(built, mlflow_store, monkeypatch):
    changes = {**GRID, "table.seeds": [2022], "table.workers": 2, "search.max_trainings": 2}
    write_params(built / "params.yaml", **changes)
    assert run_stage(table.main, *ARGS) == 0
    monkeypatch.setenv("OMP_NUM_THREADS", "1")  # the table's threads: part of the trial key
    out = ("data/windows", "data/windows/scaler.json", "data/prepared", "models/best.pt")
    assert run_stage(search.main, *out, "reports/search") == 0
    trials = pd.read_csv(built / "reports/search/trials.csv")
    assert set(trials["source"]) <= {"cached", "revisit"}
