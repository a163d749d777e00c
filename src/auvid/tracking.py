"""MLflow tracking (docs/definitions.md, "Tracking"): one SQLite store in the project, one
experiment.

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
# MLflow 3's UI opens an experiment of this kind on its runs table (not the GenAI overview).
EXPERIMENT_KIND = {"mlflow.experimentKind": "custom_model_development"}


def project_root() -> Path:
    cwd = Path.cwd().resolve()
    if ".dvc" in cwd.parts:  # a temporary DVC experiment workspace inside the project
        return Path(*cwd.parts[: cwd.parts.index(".dvc")])
    return cwd


def tracking_uri() -> str:
    return os.environ.get("MLFLOW_TRACKING_URI") or f"sqlite:///{project_root()}/.mlflow/mlflow.db"


@contextmanager
def store_errors() -> Iterator[None]:
    """Any failure of the store (outside our control) becomes one AuvidError naming it."""
    try:
        yield
    except Exception as exc:
        raise AuvidError(
            f"MLflow store {tracking_uri()}: {type(exc).__name__}: {exc}; check "
            "MLFLOW_TRACKING_URI and that the store is writable"
        ) from None


def experiment_id() -> str:
    """The project's experiment, created on first use with its artifacts beside the database
    (unless MLFLOW_TRACKING_URI points elsewhere)."""
    import mlflow

    uri = tracking_uri()
    mlflow.set_tracking_uri(uri)
    experiment = mlflow.get_experiment_by_name(EXPERIMENT)
    if experiment is not None:
        if experiment.tags.get("mlflow.experimentKind") is None:  # a store from before the tag
            for key, value in EXPERIMENT_KIND.items():
                mlflow.MlflowClient(uri).set_experiment_tag(experiment.experiment_id, key, value)
        return experiment.experiment_id
    artifacts = None
    if uri.startswith("sqlite:///"):
        artifacts = (Path(uri.removeprefix("sqlite:///")).parent / "artifacts").as_uri()
    return mlflow.create_experiment(EXPERIMENT, artifact_location=artifacts, tags=EXPERIMENT_KIND)


def log_epochs(run_id: str, series: dict[str, list[float]]) -> None:
    """Per-epoch series (e.g. train_loss, val_loss) in one batch call: one SQLite write."""
    log_metrics(
        run_id,
        [(key, v, step) for key, values in series.items() for step, v in enumerate(values, 1)],
    )


def log_metrics(run_id: str, points: list[tuple[str, float, int]]) -> None:
    """(key, value, step) points in one batch call."""
    from mlflow import MlflowClient
    from mlflow.entities import Metric

    now = int(time.time() * 1000)
    metrics = [Metric(key, float(value), now, step) for key, value, step in points]
    MlflowClient(tracking_uri()).log_batch(run_id, metrics=metrics)


def log_training(
    run_name: str,
    params: dict,
    series: dict[str, list[float]],
    metrics: dict[str, float],
    artifacts: list[Path],
    span: tuple[float, float],
    tags: dict[str, str] | None = None,
    parent_run_id: str | None = None,
) -> str:
    """One complete run (nested under `parent_run_id` if given) of a training that ran over
    `span` (start, end: time.time() seconds), so that the UI's Created and Duration columns are
    the training's own: parameters, per-epoch series, final metrics and files. Returns its id."""
    with store_errors():
        from mlflow import MlflowClient
        from mlflow.entities import Param
        from mlflow.utils.mlflow_tags import MLFLOW_PARENT_RUN_ID

        client = MlflowClient(tracking_uri())
        tags = dict(tags or {}) | ({MLFLOW_PARENT_RUN_ID: parent_run_id} if parent_run_id else {})
        start, end = (int(1000 * t) for t in span)
        run = client.create_run(experiment_id(), start, tags, run_name)
        run_id = run.info.run_id
        client.log_batch(run_id, params=[Param(k, str(v)) for k, v in params.items()])
        log_epochs(run_id, series)
        log_metrics(run_id, [(key, value, 0) for key, value in metrics.items()])
        for path in artifacts:
            client.log_artifact(run_id, str(path))
        client.set_terminated(run_id, "FINISHED", end)
        return run_id


def open_parent(run_name: str, params: dict, resume_run_id: str | None = None) -> str:
    """A parent run for a search (or the one it resumes, set running again); returns its id.
    It stays open while the children are logged; `close_parent` ends it."""
    with store_errors():
        from mlflow import MlflowClient

        client = MlflowClient(tracking_uri())
        if resume_run_id is not None:
            client.update_run(resume_run_id, status="RUNNING")
            return resume_run_id
        from mlflow.entities import Param

        run = client.create_run(experiment_id(), run_name=run_name, tags={"stage": run_name})
        batch = [Param(key, str(value)) for key, value in params.items()]
        client.log_batch(run.info.run_id, params=batch)
        return run.info.run_id


def log_step(run_id: str, step: int, metrics: dict[str, float]) -> None:
    with store_errors():
        log_metrics(run_id, [(key, value, step) for key, value in metrics.items()])


def add_artifacts(run_id: str, artifacts: list[Path]) -> None:
    """Files logged on a run, finished or not (e.g. the optimised model on the run that trained
    it)."""
    with store_errors():
        from mlflow import MlflowClient

        client = MlflowClient(tracking_uri())
        for path in artifacts:
            client.log_artifact(run_id, str(path))


def close_parent(run_id: str, artifacts: list[Path], status: str = "FINISHED") -> None:
    add_artifacts(run_id, artifacts)
    with store_errors():
        from mlflow import MlflowClient

        MlflowClient(tracking_uri()).set_terminated(run_id, status=status)
