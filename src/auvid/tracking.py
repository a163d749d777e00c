"""MLflow tracking (docs/definitions.md, "Tracking"): one SQLite store in the project, one
experiment.

The store is `<project>/.mlflow/mlflow.db` with artifacts in `<project>/.mlflow/artifacts`, so
that `dvc exp run --temp/--queue` (which runs in `<project>/.dvc/tmp/exps/...`) logs to it too;
`MLFLOW_TRACKING_URI` overrides it. MLflow records artifact locations as absolute URIs and has no
relative form, so a project folder that was moved or copied would log into the old folder:
opening a SQLite store repoints its experiment and runs at the `artifacts` beside the database
(`relocate`). MLflow is imported only here, and only when a run starts, because it takes seconds
to import. `python -m auvid.tracking` relocates the project's store (`make ui` runs it first).
"""

import os
import sqlite3
import sys
import time
from collections.abc import Iterator
from contextlib import closing, contextmanager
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


def store_artifacts(uri: str) -> str | None:
    """Where a SQLite store's artifacts belong: `artifacts` beside its database (None for any
    other store, whose artifact root its server decides)."""
    if not uri.startswith("sqlite:///"):
        return None
    return (Path(uri.removeprefix("sqlite:///")).resolve().parent / "artifacts").as_uri()


def moved(location: str, root: str) -> bool:
    """A location of this module's layout (a local `.../artifacts`) elsewhere than `root`: the
    store was moved or copied. Any other location (s3://, a folder of another name) was chosen
    on purpose and is kept."""
    return location != root and location.startswith("file:") and location.endswith("/artifacts")


def relocate(uri: str | None = None) -> bool:
    """Repoint the experiment of the SQLite store at `uri` (the project's by default), its runs
    and its logged models from a moved or copied folder's artifacts to the artifacts beside the
    database, where the copied files are. Returns whether anything changed."""
    uri = uri or tracking_uri()
    root = store_artifacts(uri)
    db = Path(uri.removeprefix("sqlite:///"))
    if root is None or not db.is_file():
        return False
    with closing(sqlite3.connect(db, timeout=60)) as connection, connection:
        tables = {row[0] for row in connection.execute("SELECT name FROM sqlite_master")}
        if "experiments" not in tables:  # not yet initialised by MLflow
            return False
        row = connection.execute(
            "SELECT experiment_id, artifact_location FROM experiments WHERE name = ?",
            (EXPERIMENT,),
        ).fetchone()
        if row is None or not moved(row[1], root):
            return False
        experiment, old = row
        repointed: list[str] = []
        for table, key, column in [
            ("runs", "run_uuid", "artifact_uri"),
            ("logged_models", "model_id", "artifact_location"),
        ]:
            if table not in tables:  # a store of an MLflow before logged models
                continue
            rows = connection.execute(
                f"SELECT {key}, {column} FROM {table} WHERE experiment_id = ?", (experiment,)
            ).fetchall()
            updates = [
                (root + value.removeprefix(old), ident)
                for ident, value in rows
                if value and (value == old or value.startswith(old + "/"))
            ]
            connection.executemany(f"UPDATE {table} SET {column} = ? WHERE {key} = ?", updates)
            repointed += [ident for _, ident in updates]
        connection.execute(
            "UPDATE experiments SET artifact_location = ? WHERE experiment_id = ?",
            (root, experiment),
        )
    forget_artifact_repos(repointed)
    print(f"MLflow store {db}: artifacts moved from {old} to {root}", file=sys.stderr)
    return True


def forget_artifact_repos(ids: list[str]) -> None:
    """MLflow caches each run's artifact repository, at its old URI, for the process's life."""
    if "mlflow" not in sys.modules:
        return
    from mlflow.tracking._tracking_service import utils

    cache = getattr(utils, "_artifact_repos_cache", {})
    for ident in ids:
        cache.pop(ident, None)


def experiment_id() -> str:
    """The project's experiment, created on first use with its artifacts beside the database
    (unless MLFLOW_TRACKING_URI points elsewhere), and relocated there if the store moved."""
    from mlflow import MlflowClient

    # A client, not mlflow.set_tracking_uri: that also sets MLFLOW_TRACKING_URI in os.environ,
    # which would then pin tracking_uri() to this store for the rest of the process.
    uri = tracking_uri()
    client = MlflowClient(uri)
    experiment = client.get_experiment_by_name(EXPERIMENT)  # creates or migrates the schema
    if experiment is not None:
        relocate(uri)
        if experiment.tags.get("mlflow.experimentKind") is None:  # a store from before the tag
            for key, value in EXPERIMENT_KIND.items():
                client.set_experiment_tag(experiment.experiment_id, key, value)
        return experiment.experiment_id
    return client.create_experiment(
        EXPERIMENT, artifact_location=store_artifacts(uri), tags=EXPERIMENT_KIND
    )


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


if __name__ == "__main__":
    try:
        with store_errors():
            relocate()
    except AuvidError as exc:
        raise SystemExit(f"error: {exc}") from None
