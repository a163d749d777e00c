"""Fixtures shared by every test folder."""

import shutil
from pathlib import Path

import pytest
from helpers import write_params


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
