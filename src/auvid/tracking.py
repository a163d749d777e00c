"""MLflow tracking (PIPELINE.md "Tracking"): one SQLite store in the project, one experiment.

The store is `<project>/.mlflow/mlflow.db` with artifacts in `<project>/.mlflow/artifacts`, as
absolute URIs, so that `dvc exp run --temp/--queue` (which runs in `<project>/.dvc/tmp/exps/...`)
logs to it too; `MLFLOW_TRACKING_URI` overrides it. MLflow is imported only here, and only when a
run starts, because it takes seconds to import.
"""

import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

EXPERIMENT = "auvid"


def project_root() -> Path:
    cwd = Path.cwd().resolve()
    if ".dvc" in cwd.parts:  # a temporary DVC experiment workspace inside the project
        return Path(*cwd.parts[: cwd.parts.index(".dvc")])
    return cwd


def tracking_uri() -> str:
    return os.environ.get("MLFLOW_TRACKING_URI") or f"sqlite:///{project_root()}/.mlflow/mlflow.db"


@contextmanager
def mlflow_run(run_name: str, tags: dict[str, str] | None = None) -> Iterator[object]:
    """Start a run in the project's experiment (created on first use, with its artifacts in the
    project store unless MLFLOW_TRACKING_URI points elsewhere)."""
    import mlflow

    uri = tracking_uri()
    if uri.startswith("sqlite:///") and "MLFLOW_TRACKING_URI" not in os.environ:
        (project_root() / ".mlflow/artifacts").mkdir(parents=True, exist_ok=True)
    mlflow.set_tracking_uri(uri)
    experiment = mlflow.get_experiment_by_name(EXPERIMENT)
    if experiment is None:
        artifacts = None
        if uri.startswith("sqlite:///"):
            artifacts = (Path(uri.removeprefix("sqlite:///")).parent / "artifacts").as_uri()
        experiment_id = mlflow.create_experiment(EXPERIMENT, artifact_location=artifacts)
    else:
        experiment_id = experiment.experiment_id
    with mlflow.start_run(run_name=run_name, experiment_id=experiment_id, tags=tags) as run:
        yield run


def log_epochs(run_id: str, series: dict[str, list[float]]) -> None:
    """Per-epoch series (e.g. train_loss, val_loss) in one batch call: one SQLite write."""
    import time

    from mlflow import MlflowClient
    from mlflow.entities import Metric

    now = int(time.time() * 1000)
    metrics = [
        Metric(key, float(value), now, step)
        for key, values in series.items()
        for step, value in enumerate(values, start=1)
    ]
    MlflowClient().log_batch(run_id, metrics=metrics)
