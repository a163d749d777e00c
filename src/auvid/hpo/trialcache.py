"""The trial cache (docs/definitions.md, "Reproducibility and cost"): a configuration is
trained once per (configuration, data fingerprint, training settings, seed, family, code) and
kept outside the DVC outputs, so a revisit, a re-run, a resumed search or an edited grid reuses
it.

An entry is `<folder>/<key>/`: `model.pt` (the checkpoint) and `trial.json` (losses, metrics and
the MLflow run that trained it), written last, so that an entry cut short by a kill is retrained.

Committed records (`TrialCache.records`, the search's `records.json`): the trials of an earlier
search, each with its key. One whose key is this cache's for its configuration stands in for a
training the cache lacks (a fresh clone): its scores are used, its model is trained again when
one is needed (the best configuration's, an objective that rolls the model out).
"""

import hashlib
import json
import os
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import torch

from auvid.errors import AuvidError
from auvid.evaluation.metrics import error_metrics
from auvid.evaluation.onestep import split_scores
from auvid.models import device
from auvid.models.base import Family
from auvid.models.checkpoint import save_checkpoint
from auvid.models.network import LSTMConfig
from auvid.models.training import TrainResult
from auvid.outputs import write_json
from auvid.params import Train
from auvid.sources import PACKAGE, import_closure, module_name
from auvid.tracking import log_training, project_root


def state_folder() -> Path:
    """Where searches keep their cache and checkpoints: `<project>/.auvid`, or $AUVID_STATE."""
    return Path(os.environ.get("AUVID_STATE") or project_root() / ".auvid")


def digest(data: object) -> str:
    return hashlib.sha256(json.dumps(data, sort_keys=True).encode()).hexdigest()[:20]


def data_fingerprint(*splits: dict[str, np.ndarray]) -> str:
    """A hash of the windows' inputs and targets: the data a training sees."""
    sha = hashlib.sha256()
    for windows in splits:
        for key in ("inputs", "targets"):
            array = np.ascontiguousarray(windows[key])
            sha.update(f"{key}{array.shape}{array.dtype}".encode() + array.tobytes())
    return sha.hexdigest()[:20]


def code_fingerprint(family: str) -> str:
    """A hash of the code a cached training of `family` (its module, `models/lstm`) and its
    scores depend on (the trainer, the scoring, the family and every auvid module they import:
    network, metrics...) and the torch version: a change to any makes the family's cached
    trainings stale; another family's module does not."""
    modules = {"models/training", "evaluation/onestep", family}
    for name in list(modules):
        modules |= import_closure(PACKAGE / f"{name}.py")
    sources = [(PACKAGE / f"{name}.py").read_bytes() for name in sorted(modules)]
    return hashlib.sha256(b"".join(sources) + torch.__version__.encode()).hexdigest()[:20]


@dataclass(frozen=True)
class Trial:
    config: dict[str, int | float]
    train_loss: list[float]
    val_loss: list[float]
    metrics: dict[str, float]  # val_mae, val_mse, val_rmse
    best_epoch: int
    seconds: float
    run_id: str  # the MLflow run that trained it
    parent_run_id: str | None  # the search (or table) it was trained in
    # val and test, overall, per group and per state (split_scores); empty in older entries
    scores: dict[str, float] = field(default_factory=dict)


class TrialCache:
    def __init__(self, folder: Path, fingerprint: str, settings: dict):
        """`settings`: everything besides the configuration and data that changes a training's
        result or what it stores (epochs, learning rate, patience, seed, device type, threads,
        family, code, the test split it is scored on)."""
        self.folder, self.context = Path(folder), {"data": fingerprint, **settings}
        self.records: dict[str, Trial] = {}  # committed records by key (`adopt`)
        self.records_path: Path | None = None  # the file they came from

    def entry(self, config: LSTMConfig | dict) -> Path:
        """A configuration's folder: an LSTMConfig, or any family's configuration as a dict."""
        config = config.as_dict() if isinstance(config, LSTMConfig) else config
        return self.folder / digest({"config": config, **self.context})

    def provenance(self) -> dict[str, str | int | None]:
        """What a table row records of where its training came from: the digest of the whole
        context but the seed (rows of one provenance differ only in configuration and seed),
        and its parts a reader can check."""
        context = {k: v for k, v in self.context.items() if k != "seed"}
        parts = {k: self.context.get(k) for k in ("device", "threads", "code", "data", "test")}
        return {"provenance": digest(context), "torch": torch.__version__, **parts}

    def get(self, config: LSTMConfig | dict) -> Trial | None:
        path = self.entry(config) / "trial.json"
        if not path.exists():
            return None
        data = json.loads(path.read_text())
        data.pop("context")  # written for a reader of the cache
        return Trial(**data)

    def has_model(self, config: LSTMConfig | dict) -> bool:
        return (self.entry(config) / "model.pt").exists()

    def adopt(self, path: Path | None) -> None:
        """Keep the committed records at `path` (a list of `record`s; none if it is None or does
        not exist) whose key is this cache's for their configuration: those of the same data,
        settings, seed and code."""
        self.records_path = path
        try:
            records = json.loads(path.read_text()) if path and path.exists() else []
            for data in records:
                data = dict(data)
                key = data.pop("key")
                if self.entry(data["config"]).name == key:
                    self.records[key] = Trial(**data)
        except (ValueError, TypeError, KeyError) as exc:
            raise AuvidError(
                f"{path}: not a list of trial records ({exc!r}); delete it (the search then "
                "trains what its trial cache lacks)"
            ) from None

    def record(self, trial: Trial) -> dict:
        """A trial as a committed record: the trial and its key."""
        return asdict(trial) | {"key": self.entry(trial.config).name}

    def model_path(self, config: LSTMConfig | dict) -> Path:
        """Where the checkpoint of `config` goes (write it before `put`)."""
        folder = self.entry(config)
        folder.mkdir(parents=True, exist_ok=True)
        return folder / "model.pt"

    def put(self, config: LSTMConfig | dict, trial: Trial) -> None:
        write_json(self.entry(config) / "trial.json", asdict(trial) | {"context": self.context})


def trial_cache(
    train: Train,
    seed: int,
    family: Family,
    splits: dict,
    folder: Path | None = None,
    threads: int | None = None,
) -> TrialCache:
    """The cache of the trainings with these settings and seed on these windows (train and val
    train and select; test is scored and stored). `threads`: the torch threads the trainings
    run with, by default this process's (`device.cpu_threads`); on a GPU none."""
    kind = device.device_type(train.device)
    context = train.model_dump() | {
        "seed": seed,
        "device": kind,
        # 1, 2 threads give bit-identical trainings here, 8 do not (docs/definitions.md)
        "threads": (threads or device.cpu_threads()) if kind == "cpu" else None,
        "family": family.settings(),
        "code": code_fingerprint(module_name(type(family).__module__)),
        "test": data_fingerprint(splits["test"]) if "test" in splits else None,
    }
    fingerprint = data_fingerprint(splits["train"], splits["val"])
    return TrialCache(Path(folder or state_folder()) / "trials", fingerprint, context)


def store_training(
    cache: TrialCache,
    family: Family,
    config: LSTMConfig,
    result: TrainResult,
    splits: dict[str, dict[str, np.ndarray]],
    tags: dict[str, str],
    parent_run_id: str,
) -> Trial:
    """A finished training into the trial cache (checkpoint, then the record) and MLflow (a run
    nested under the search's or the table's, with the training's own start and end)."""
    save_checkpoint(cache.model_path(config), result.model, family)
    scores = split_scores(result.model, family, splits)
    val = splits["val"]
    objective = error_metrics(result.val_predictions, val["targets"], val.get("present"))
    run_id = log_training(
        config.label,
        config.as_dict() | cache.context,
        {"train_loss": result.train_loss, "val_loss": result.val_loss},
        scores | {"train_seconds": result.seconds, "best_epoch": result.best_epoch},
        [],
        result.span,
        tags=tags,
        parent_run_id=parent_run_id,
    )
    trial = Trial(
        config=config.as_dict(),
        train_loss=result.train_loss,
        val_loss=result.val_loss,
        metrics={f"val_{name}": value for name, value in objective.items()},
        best_epoch=result.best_epoch,
        seconds=result.seconds,
        run_id=run_id,
        parent_run_id=parent_run_id,
        scores=scores,
    )
    cache.put(config, trial)
    return trial
