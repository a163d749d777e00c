"""What a vessel's search trains (docs/vessels.md): the paper's LSTM on its trials, a `Trainer`
of the pipeline's search (hpo/search.py), through the trial cache."""

import hashlib
import time
from pathlib import Path

import pandas as pd
import torch

from auvid.data.runs import Trial as RunTrial
from auvid.hpo.qlearning import config_label
from auvid.hpo.trialcache import Trial, TrialCache, code_fingerprint
from auvid.hpo.trials import Progress
from auvid.models.network import LSTMConfig
from auvid.models.surface import Lstm
from auvid.tracking import log_training
from auvid.vesselparams import LstmSearch


class VesselLstmTrials:
    """A vessel's LSTM (models/surface.py, docs/vessels.md): (n_n1, n_n2, batch_size,
    time_step) trained on the `ident` trials with `lstm.epochs` and `lstm.learning_rate`, its
    epoch chosen on, and scored by, the `val` trials' one-step MSE."""

    def __init__(self, trials: list[RunTrial], cfg: LstmSearch, seed: int, name: str, state: Path):
        self.ident = [t for t in trials if t.role == "ident"]
        self.val = [t for t in trials if t.role == "val"]
        self.cfg, self.seed, self.name = cfg, seed, name
        tables = b"".join(t.table.to_numpy().tobytes() for t in self.ident + self.val)
        context = {"seed": seed, "epochs": cfg.epochs, "learning_rate": cfg.learning_rate}
        context |= {"family": {"kind": "vessel lstm"}, "code": code_fingerprint("models/surface")}
        fingerprint = hashlib.sha256(tables).hexdigest()[:20]
        self.cache = TrialCache(Path(state) / "trials", fingerprint, context)

    def train(self, config: dict, tags: dict, parent: str, progress: Progress) -> Trial:
        started, cfg = time.time(), self.cfg
        progress(f"{config_label(config)} {cfg.epochs} epochs")
        model, history = Lstm.fit(
            self.ident, self.val, LSTMConfig(**config), cfg.epochs, cfg.learning_rate, self.seed
        )
        losses = pd.DataFrame(history)
        val_mse, seconds = float(losses["val_loss"].min()), time.time() - started
        torch.save(model.to_dict(), self.cache.model_path(config))
        run_id = log_training(
            f"{self.name} {model.label}",
            config | {"epochs": cfg.epochs, "learning_rate": cfg.learning_rate},
            {"train_loss": losses["train_loss"].tolist(), "val_loss": losses["val_loss"].tolist()},
            {"val_mse": val_mse, "train_seconds": seconds},
            [],
            (started, time.time()),
            tags=tags,
            parent_run_id=parent,
        )
        best_epoch = int(losses["val_loss"].idxmin()) + 1
        trial = Trial(
            config,
            *(losses[c].tolist() for c in ("train_loss", "val_loss")),
            {"val_mse": val_mse},
            best_epoch,
            seconds,
            run_id,
            parent,
        )
        self.cache.put(config, trial)
        return trial
