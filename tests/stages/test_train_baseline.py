"""The train_baseline stage on tiny windows: every output, and one MLflow run."""

import json

import pandas as pd
import pytest
from helpers import snapshot, write_params
from mlflow import MlflowClient
from stage_scripts import train_baseline

from auvid.errors import run_stage
from auvid.models.checkpoint import load_checkpoint
from auvid.tracking import EXPERIMENT

ARGS = ("data/windows", "data/windows/scaler.json", "models/baseline.pt", "reports/train_baseline")
REQUIRED = [
    "val_mae",
    "val_mse",
    "val_rmse",
    "test_mae",
    "test_mse",
    "test_rmse",
    "val_mse_zero_change",
    "val_mse_linear",
    "noise_floor_mse",
    "train_seconds",
    "val_mse_position",
    "val_mse_attitude_linear",
    "test_rmse_u",
]


def test_train_baseline_writes_every_output_and_one_mlflow_run(built, mlflow_store):
    assert run_stage(train_baseline.main, *ARGS) == 0
    model, family = load_checkpoint(built / "models/baseline.pt", "lstm")
    assert model.config.label == "(16, 16, 32, 10)"
    assert family.scaler.columns[:3] == ("x", "y", "z")
    metrics = json.loads((built / "reports/train_baseline/details.json").read_text())
    headline = json.loads((built / "reports/train_baseline/metrics.json").read_text())
    assert (
        headline["val_mse_x1e6"] == pytest.approx(1e6 * metrics["val_mse"]) and len(headline) == 5
    )
    for key in REQUIRED:
        assert isinstance(metrics[key], float), key
    assert 0 < metrics["noise_floor_mse"] < metrics["val_mse_zero_change"]
    loss = pd.read_csv(built / "reports/train_baseline/loss.csv")
    assert list(loss.columns) == ["epoch", "train_loss", "val_loss"] and len(loss) == 2

    client = MlflowClient(mlflow_store)
    runs = client.search_runs([client.get_experiment_by_name(EXPERIMENT).experiment_id])
    assert len(runs) == 1
    run = runs[0]
    assert run.data.params["n_n1"] == "16" and run.data.params["epochs"] == "2"
    assert run.data.metrics["val_mse"] == pytest.approx(metrics["val_mse"])
    assert [m.step for m in client.get_metric_history(run.info.run_id, "val_loss")] == [1, 2]


def test_a_failing_mlflow_store_keeps_the_earlier_outputs(built, mlflow_store, monkeypatch, capsys):
    assert run_stage(train_baseline.main, *ARGS) == 0
    before = snapshot(built / "models", built / "reports/train_baseline")
    write_params(built / "params.yaml", **{"train.epochs": 1})
    (built / "a_file").write_text("not a folder")
    monkeypatch.setenv("MLFLOW_TRACKING_URI", f"sqlite:///{built}/a_file/mlflow.db")
    capsys.readouterr()
    assert run_stage(train_baseline.main, *ARGS) == 1
    last = capsys.readouterr().err.splitlines()[-1]  # after the training's progress bar
    assert last.startswith("error: MLflow store sqlite:///") and "MLFLOW_TRACKING_URI" in last
    assert snapshot(built / "models", built / "reports/train_baseline") == before
