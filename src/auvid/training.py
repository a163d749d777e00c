"""Training the identification LSTM, fast where it matters: at batch size 8 an epoch is 500
optimiser steps, so each step does nothing but the model's own work.

The windows live on the device as tensors, sliced once to the configuration's time step; a batch
is an index into them (no DataLoader, no per-batch copies); the epoch loss is accumulated on the
device and read once per epoch; Adam runs as one fused kernel; validation runs in large batches
without gradients. Shuffling is seeded, so the same seed gives the same losses and weights.
"""

import math
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F

from auvid.errors import AuvidError
from auvid.metrics import error_metrics
from auvid.model import IdentificationLSTM, LSTMConfig
from auvid.scaling import MinMaxScaler

EVAL_BATCH = 4096


@dataclass(frozen=True)
class TrainSettings:
    epochs: int
    learning_rate: float
    patience: int | None  # epochs without a better validation loss before stopping; None: fixed
    seed: int
    device: str = "auto"


@dataclass
class TrainResult:
    model: IdentificationLSTM
    train_loss: list[float] = field(default_factory=list)
    val_loss: list[float] = field(default_factory=list)
    best_epoch: int = 0  # 1-based epoch whose weights the model holds
    seconds: float = 0.0
    val_predictions: np.ndarray | None = None  # of the weights the model holds
    metrics: dict[str, float] = field(default_factory=dict)  # val_mae, val_mse, val_rmse


def pick_device(name: str) -> torch.device:
    """`auto` is CUDA when present, else the CPU with one thread per core (at most 8: the
    matrices of this model are too small to feed more)."""
    if name == "cuda" and not torch.cuda.is_available():
        raise AuvidError("train.device: cuda, but no CUDA device is available; use auto or cpu")
    if name == "auto":
        name = "cuda" if torch.cuda.is_available() else "cpu"
    if name == "cpu":
        torch.set_num_threads(max(1, min(len(os.sched_getaffinity(0)), 8)))
    else:  # same seed, same numbers on a GPU too, at some cost in speed
        torch.backends.cudnn.deterministic = True
        torch.backends.cudnn.benchmark = False
    return torch.device(name)


def as_tensors(windows: dict[str, np.ndarray], time_step: int, device: torch.device):
    """(inputs sliced to the last `time_step` steps, targets) as contiguous device tensors."""
    inputs = np.ascontiguousarray(windows["inputs"][:, -time_step:], dtype=np.float32)
    targets = np.ascontiguousarray(windows["targets"], dtype=np.float32)
    return torch.from_numpy(inputs).to(device), torch.from_numpy(targets).to(device)


@torch.no_grad()
def predict(model: IdentificationLSTM, inputs: torch.Tensor) -> torch.Tensor:
    model.eval()
    return torch.cat([model(inputs[i : i + EVAL_BATCH]) for i in range(0, len(inputs), EVAL_BATCH)])


def predict_windows(model: IdentificationLSTM, windows: dict[str, np.ndarray]) -> np.ndarray:
    """Predictions for a split of windows, sliced to the model's own time step."""
    device = next(model.parameters()).device
    inputs, _ = as_tensors(windows, model.config.time_step, device)
    return predict(model, inputs).cpu().numpy()


def predictor(model: IdentificationLSTM):
    """The model as a `rollout` predictor: normalised windows (n, T, 12) -> changes (n, 12)."""
    device = next(model.parameters()).device

    def predict_changes(windows: np.ndarray, states: np.ndarray) -> np.ndarray:
        inputs = torch.from_numpy(np.ascontiguousarray(windows, dtype=np.float32)).to(device)
        return predict(model, inputs).cpu().numpy().astype(np.float64)

    return predict_changes


def train_epoch(
    model: IdentificationLSTM,
    optimiser: torch.optim.Optimizer,
    inputs: torch.Tensor,
    targets: torch.Tensor,
    batch_size: int,
    shuffle: torch.Generator,
) -> float:
    """One pass over the training windows in seeded random order; returns the mean batch loss."""
    model.train()
    n = len(inputs)
    order = torch.randperm(n, generator=shuffle).to(inputs.device)
    total = torch.zeros((), device=inputs.device)
    for i in range(0, n, batch_size):
        idx = order[i : i + batch_size]
        loss = F.mse_loss(model(inputs[idx]), targets[idx])
        optimiser.zero_grad(set_to_none=True)
        loss.backward()
        optimiser.step()
        total += loss.detach() * len(idx)
    return total.item() / n


def make_optimiser(model: IdentificationLSTM, learning_rate: float) -> torch.optim.Optimizer:
    """Adam as one fused kernel rather than a loop of small ops per parameter."""
    return torch.optim.Adam(model.parameters(), lr=learning_rate, fused=True)


def train_model(
    config: LSTMConfig,
    train: dict[str, np.ndarray],
    val: dict[str, np.ndarray],
    settings: TrainSettings,
    on_epoch: Callable[[int, float, float], None] | None = None,
) -> TrainResult:
    """Train one configuration; with `patience`, stop early and keep the best validation weights."""
    device = pick_device(settings.device)
    torch.manual_seed(settings.seed)
    model = IdentificationLSTM(config).to(device)
    optimiser = make_optimiser(model, settings.learning_rate)
    x_train, y_train = as_tensors(train, config.time_step, device)
    x_val, y_val = as_tensors(val, config.time_step, device)
    shuffle = torch.Generator().manual_seed(settings.seed)
    result, best, best_state = TrainResult(model), math.inf, None
    start = time.perf_counter()
    for epoch in range(1, settings.epochs + 1):
        result.train_loss.append(
            train_epoch(model, optimiser, x_train, y_train, config.batch_size, shuffle)
        )
        result.val_loss.append(F.mse_loss(predict(model, x_val), y_val).item())
        if on_epoch is not None:
            on_epoch(epoch, result.train_loss[-1], result.val_loss[-1])
        if result.val_loss[-1] < best:
            best, result.best_epoch = result.val_loss[-1], epoch
            if settings.patience is not None:
                best_state = {k: v.detach().clone() for k, v in model.state_dict().items()}
        elif settings.patience is not None and epoch - result.best_epoch >= settings.patience:
            break
    if best_state is not None:
        model.load_state_dict(best_state)
    else:
        result.best_epoch = len(result.val_loss)  # fixed epochs: the model holds the last weights
    result.seconds = time.perf_counter() - start
    result.val_predictions = predict(model, x_val).cpu().numpy()
    scores = error_metrics(result.val_predictions, val["targets"])
    result.metrics = {f"val_{name}": value for name, value in scores.items()}
    return result


def save_checkpoint(path: str | Path, model: IdentificationLSTM, scaler: MinMaxScaler) -> None:
    """The state dict, the configuration and the scaler the model was trained against."""
    torch.save(
        {
            "state_dict": {k: v.cpu() for k, v in model.state_dict().items()},
            "config": model.config.as_dict(),
            "scaler": scaler.to_dict(),
        },
        path,
    )


def load_checkpoint(path: str | Path) -> tuple[IdentificationLSTM, MinMaxScaler]:
    data = torch.load(path, map_location="cpu", weights_only=True)
    model = IdentificationLSTM(LSTMConfig(**data["config"]))
    model.load_state_dict(data["state_dict"])
    return model, MinMaxScaler.from_dict(data["scaler"])
