"""Fixtures shared by every test folder."""

import os
import shutil
from pathlib import Path

import pytest
import stage_scripts
import torch
from helpers import work_in, write_params
from pydantic import BaseModel
from stage_scripts import STAGE_ARGS

from auvid.errors import run_stage
from auvid.params import load_params

if os.environ.get("PYTEST_XDIST_WORKER"):  # `make test`: one worker per core
    # torch's own threads would spin against the other worker's (small ops, many of them)
    torch.set_num_threads(1)
    os.environ["OMP_NUM_THREADS"] = "1"  # and the stages a test runs as subprocesses (dvc)


@pytest.fixture
def tiny_params(tmp_path: Path) -> Path:
    """A params.yaml small enough that every stage runs in a second or two."""
    return write_params(tmp_path / "params.yaml")


@pytest.fixture
def built(tmp_path: Path, tiny_params: Path, monkeypatch) -> Path:
    """simulate -> prepare -> window in tmp_path (the working directory) with the tiny params."""
    from stage_scripts import prepare, simulate, window

    from auvid.errors import run_stage

    monkeypatch.chdir(tmp_path)
    assert run_stage(simulate.main, "data/raw") == 0
    assert run_stage(prepare.main, "data/raw", "data/prepared", "reports/prepare/metrics.json") == 0
    assert run_stage(window.main, "data/prepared", "data/windows") == 0
    return tmp_path


@pytest.fixture(scope="session")
def mlflow_template(tmp_path_factory) -> Path:
    """One MLflow SQLite store with the project's experiment, created once (it takes seconds)."""
    from mlflow import MlflowClient

    from auvid.tracking import EXPERIMENT

    folder = tmp_path_factory.mktemp("mlflow")
    # a client, not mlflow.set_tracking_uri: that would export the URI to the whole session
    client = MlflowClient(f"sqlite:///{folder}/mlflow.db")
    client.create_experiment(EXPERIMENT, artifact_location=(folder / "artifacts").as_uri())
    return folder / "mlflow.db"


@pytest.fixture
def mlflow_store(mlflow_template: Path, tmp_path: Path, monkeypatch) -> str:
    """A private copy of the template store, made the tracking URI for this test."""
    db = tmp_path / "mlflow-test.db"
    shutil.copy(mlflow_template, db)
    uri = f"sqlite:///{db}"
    monkeypatch.setenv("MLFLOW_TRACKING_URI", uri)
    return uri


class Recorder:
    """A params model that records the dotted key of everything read from it; `model_dump`
    reads the whole (sub)section."""

    def __init__(self, model: BaseModel, path: str, seen: set[str]):
        self._model, self._path, self._seen = model, path, seen

    def __getattr__(self, name: str):
        if name == "model_dump":  # the whole (sub)section; at the top, every section
            self._seen.update([self._path] if self._path else type(self._model).model_fields)
            return self._model.model_dump
        value = getattr(self._model, name)
        key = f"{self._path}.{name}" if self._path else name
        if isinstance(value, BaseModel):
            return Recorder(value, key, self._seen)
        self._seen.add(key)
        return value


@pytest.fixture(scope="session")
def pipeline(tmp_path_factory, mlflow_template: Path) -> tuple[Path, dict[str, set[str]]]:
    """Every stage run once on the tiny params in a fresh folder (its own MLflow store),
    recording the params keys each reads; returns the folder (with every output) and those keys
    by stage. Read it, or copy it (`reported`) to change it."""
    folder = tmp_path_factory.mktemp("pipeline")
    write_params(folder / "params.yaml")
    shutil.copy(mlflow_template, folder / "mlflow-test.db")
    seen_by: dict[str, set[str]] = {}
    with pytest.MonkeyPatch.context() as patch:
        work_in(folder, patch)
        for name, args in STAGE_ARGS.items():
            module, seen = getattr(stage_scripts, name), set()
            patch.setattr(
                module, "load_params", lambda path, s=seen: Recorder(load_params(path), "", s)
            )
            assert run_stage(module.main, *args) == 0, name
            seen_by[name] = seen
    return folder, seen_by


@pytest.fixture
def reported(pipeline, tmp_path, monkeypatch):
    """A copy of every stage's outputs on the tiny params, with its MLflow store, to change."""
    shutil.copytree(pipeline[0], tmp_path, dirs_exist_ok=True)
    work_in(tmp_path, monkeypatch)
    return tmp_path
