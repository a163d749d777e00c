"""The project's MLflow store moves with the project: a moved or copied folder logs its new runs'
artifacts into itself, and still reads the old runs' artifacts."""

import shutil
import time
from pathlib import Path

import pytest

from auvid import tracking


def log_run(folder: Path, name: str) -> str:
    note = folder / f"{name}.txt"
    note.write_text(name)
    now = time.time()
    return tracking.log_training(name, {"n": 1}, {"loss": [1.0]}, {"mse": 0.5}, [note], (now, now))


@pytest.fixture
def project_a(tmp_path: Path, mlflow_template: Path, monkeypatch) -> Path:
    """A project folder whose store (the shared template, made elsewhere) holds one run."""
    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)  # the project's own store
    project = tmp_path / "a"
    (project / ".mlflow").mkdir(parents=True)
    shutil.copy(mlflow_template, project / ".mlflow/mlflow.db")
    monkeypatch.chdir(project)
    return project


@pytest.mark.parametrize("how", ["move", "copy"])
def test_a_moved_or_copied_project_logs_into_itself(project_a, tmp_path, monkeypatch, how):
    from mlflow import MlflowClient

    old_run = log_run(project_a, "old")
    old_file = project_a / ".mlflow/artifacts" / old_run / "artifacts/old.txt"
    assert old_file.read_text() == "old"

    project_b = tmp_path / "b"
    (shutil.move if how == "move" else shutil.copytree)(project_a, project_b)
    if how == "copy":  # the old folder's files, to see that nothing more lands there
        before = sorted(p.relative_to(project_a) for p in project_a.rglob("*"))
    monkeypatch.chdir(project_b)
    new_run = log_run(project_b, "new")

    root = project_b / ".mlflow/artifacts"
    assert (root / new_run / "artifacts/new.txt").read_text() == "new"
    if how == "move":
        assert not project_a.exists()
    else:
        assert sorted(p.relative_to(project_a) for p in project_a.rglob("*")) == before
    client = MlflowClient(tracking.tracking_uri())
    assert client.get_experiment(tracking.experiment_id()).artifact_location == root.as_uri()
    for run_id, name in [(old_run, "old"), (new_run, "new")]:
        assert client.get_run(run_id).info.artifact_uri == f"{root.as_uri()}/{run_id}/artifacts"
        copied = client.download_artifacts(run_id, f"{name}.txt", str(tmp_path))
        assert Path(copied).read_text() == name


def test_relocating_an_unmoved_store_changes_nothing(project_a):
    log_run(project_a, "here")
    assert not tracking.relocate()


def test_only_this_modules_layout_is_repointed():
    root = "file:///b/.mlflow/artifacts"
    assert tracking.moved("file:///a/.mlflow/artifacts", root)
    assert not tracking.moved(root, root)
    assert not tracking.moved("s3://bucket/artifacts", root)
    assert not tracking.moved("file:///data/big/mlruns", root)
    assert tracking.store_artifacts("http://127.0.0.1:5000") is None
    assert not tracking.relocate("http://127.0.0.1:5000")
