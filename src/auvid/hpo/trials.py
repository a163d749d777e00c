"""What a search trains (a `Trainer`), per family (`search.family`), and the score it minimises
(`search.objective`). Each goes through the trial cache, so a
configuration is trained (or fitted) once per data, settings, seed and code: the paper's LSTM by
Adam, the gray-box in closed form in a fraction of a second."""

import time
from collections.abc import Callable
from pathlib import Path
from typing import Protocol

import numpy as np
import pandas as pd

from auvid.data.scaling import MinMaxScaler
from auvid.evaluation.onestep import split_scores
from auvid.evaluation.score import open_loop_errors
from auvid.hpo.qlearning import config_label
from auvid.hpo.trialcache import (
    Trial,
    TrialCache,
    code_fingerprint,
    data_fingerprint,
    state_folder,
    store_training,
    trial_cache,
)
from auvid.models.checkpoint import load_checkpoint, save_checkpoint
from auvid.models.graybox import Design, GrayboxFamily
from auvid.models.lstm import LSTMFamily
from auvid.models.network import LSTMConfig
from auvid.models.training import TrainSettings, predictor, rows_read, train_model
from auvid.params import Params, Train
from auvid.tracking import log_training

Progress = Callable[[str], None]  # a line for the progress bar
DIVERGED_M = 1e6  # the position score of a diverged rollout: the worst, and still a number


class LstmTrials:
    """The paper's LSTM: (n_n1, n_n2, batch_size, time_step) trained on `splits` (train, val,
    and test if given: scored) with the settings of a `train` section and `seed`, of any
    vehicle."""

    def __init__(self, train: Train, seed: int, splits: dict, scaler: MinMaxScaler, dt: float):
        self.family = LSTMFamily.fit(
            splits["train"], scaler, dt, splits["train"]["inputs"].shape[1]
        )
        self.cache = trial_cache(train, seed, self.family, splits, state_folder())
        self.settings, self.splits = TrainSettings(**train.model_dump(), seed=seed), splits

    def train(self, config: dict, tags: dict, parent: str, progress: Progress) -> Trial:
        config = LSTMConfig(**config)
        epochs = self.settings.epochs

        def epoch(done: int, train_loss: float, val_loss: float) -> None:
            progress(f"{config.label} epoch {done}/{epochs}")

        train, val = self.splits["train"], self.splits["val"]
        result = train_model(self.family, config, train, val, self.settings, epoch)
        return store_training(self.cache, self.family, config, result, self.splits, tags, parent)


class GrayboxTrials:
    """The gray-box: (propeller_lag_s, fin_lag_s, sum_steps) fitted with `graybox.library`,
    `graybox.terms`, `graybox.integration`, `graybox.instruments`, `graybox.hull_m` and
    `common.ridge_alpha`; the design is built once per pair of lags."""

    def __init__(self, params: Params, splits: dict, scaler: MinMaxScaler, state_dir: Path):
        options = GrayboxFamily.options(params)
        self.groups, self.alpha = options["groups"], options["alpha"]
        self.integration, self.instruments = options["integration"], options["instruments"]
        self.hull_m, self.library = options["hull_m"], options["library"]
        self.splits, self.scaler, self.dt = splits, scaler, params.prepare.dt
        self.designs: dict[tuple[float, float], Design] = {}
        context = {
            "seed": params.seed,  # a fit draws nothing; kept so that the key reads as the LSTM's
            "family": {"kind": "graybox", "groups": list(self.groups), "alpha": self.alpha}
            | {"integration": self.integration, "instruments": self.instruments}
            | {"hull_m": list(self.hull_m)}
            | ({} if self.library == "fossen" else {"library": self.library}),
            "code": code_fingerprint("models/graybox"),
            "test": data_fingerprint(splits["test"]) if "test" in splits else None,
        }
        fingerprint = data_fingerprint(splits["train"], splits["val"])
        self.cache = TrialCache(Path(state_dir) / "trials", fingerprint, context)

    def train(self, config: dict, tags: dict, parent: str, progress: Progress) -> Trial:
        started, start = time.time(), time.perf_counter()
        lags = (config["propeller_lag_s"], config["fin_lag_s"])
        if lags not in self.designs:
            train = self.splits["train"]
            length = train["inputs"].shape[1]
            settings = self.groups, lags, self.integration, self.hull_m, self.library
            design = Design.of(train, self.scaler, self.dt, length, *settings)
            self.designs[lags] = design
        family = self.designs[lags].fit(self.alpha, config["sum_steps"], self.instruments)
        seconds = time.perf_counter() - start
        save_checkpoint(self.cache.model_path(config), None, family)
        scores = split_scores(None, family, self.splits)
        run_id = log_training(
            config_label(config),
            config | self.cache.context,
            {},
            scores | {"fit_seconds": seconds},
            [],
            (started, time.time()),
            tags=tags,
            parent_run_id=parent,
        )
        metrics = {k: scores[k] for k in ("val_mae", "val_mse", "val_rmse")}
        trial = Trial(config, [], [], metrics, 0, seconds, run_id, parent, scores)
        self.cache.put(config, trial)
        return trial


def trainer(params: Params, splits: dict, scaler: MinMaxScaler) -> "Trainer":
    """What the search of params.yaml trains (`search.family`) on the windows `splits`."""
    if params.search.family == "lstm":
        return LstmTrials(params.train, params.seed, splits, scaler, params.prepare.dt)
    return GrayboxTrials(params, splits, scaler, state_folder())


class Trainer(Protocol):
    """What a search trains with: a trial cache, and a training of a configuration."""

    cache: TrialCache

    def train(self, config: dict, tags: dict, parent: str, progress: Progress) -> Trial: ...


def position_objective(
    cache: TrialCache, val: dict[str, np.ndarray], val_log: pd.DataFrame, horizon: int
) -> Callable[[dict, Trial], float]:
    """`search.objective: position`: the mean open-loop position error after `horizon` steps
    from the val windows' ends (m), of a configuration's model in `cache`; the paper's `mse` is
    the search's default, the val MSE."""

    def position(config: dict, trial: Trial) -> float:
        model, family = load_checkpoint(cache.model_path(config))
        time_step = rows_read(model, family, val["inputs"].shape[1])
        error, _ = open_loop_errors(
            predictor(model, family), time_step, val, val_log, family.scaler, horizon
        )
        return error if np.isfinite(error) else DIVERGED_M

    return position
