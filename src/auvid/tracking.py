"""MLflow tracking (PIPELINE.md "Tracking"): one SQLite store in the project, one experiment.

The store is `<project>/.mlflow/mlflow.db` with artifacts in `<project>/.mlflow/artifacts`, as
absolute URIs, so that `dvc exp run --temp/--queue` (which runs in `<project>/.dvc/tmp/exps/...`)
logs to it too; `MLFLOW_TRACKING_URI` overrides it. MLflow is imported only here, and only when a
run starts, because it takes seconds to import.
"""

import os
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from auvid.errors import AuvidError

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
    from mlflow import MlflowClient
    from mlflow.entities import Metric

    now = int(time.time() * 1000)
    metrics = [
        Metric(key, float(value), now, step)
        for key, values in series.items()
        for step, value in enumerate(values, start=1)
    ]
    MlflowClient().log_batch(run_id, metrics=metrics)


def log_training(
    run_name: str,
    params: dict,
    series: dict[str, list[float]],
    metrics: dict[str, float],
    artifacts: list[Path],
    tags: dict[str, str] | None = None,
) -> str:
    """One complete run: parameters, per-epoch series, final metrics and files. Returns the run
    id; any failure of the store becomes an AuvidError naming it."""
    try:
        import mlflow

        with mlflow_run(run_name, tags) as run:
            mlflow.log_params(params)
            log_epochs(run.info.run_id, series)
            mlflow.log_metrics(metrics)
            for path in artifacts:
                mlflow.log_artifact(str(path))
            return run.info.run_id
    except Exception as exc:  # the store is outside our control: report it, do not crash
        raise AuvidError(
            f"MLflow store {tracking_uri()}: {type(exc).__name__}: {exc}; check "
            "MLFLOW_TRACKING_URI and that the store is writable"
        ) from None
