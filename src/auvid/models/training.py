"""Training the identification LSTM, fast where it matters: at batch size 8 an epoch is 500
optimiser steps, so each step does nothing but the model's own work.

The windows live on the device as tensors, sliced once to the configuration's time step; a batch
is an index into them (no DataLoader, no per-batch copies); the epoch loss is accumulated on the
device and read once per epoch; Adam runs as one fused kernel; validation runs in large batches
without gradients. Shuffling is seeded, so the same seed gives the same losses and weights.
"""

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import torch
from torch import nn
from tqdm import tqdm

from auvid.models.base import Family, current_states, one_step_loss
from auvid.models.device import pick_device
from auvid.models.network import IdentificationLSTM, LSTMConfig
from auvid.models.rollout import Predictor

EVAL_BATCH = 4096


@dataclass(frozen=True)
class TrainSettings:
    epochs: int
    learning_rate: float
    patience: int | None  # epochs without a better validation loss before stopping; None: fixed
    seed: int
    device: str = "auto"


def train_settings(params, **overrides) -> TrainSettings:
    """The settings of a training from params.yaml (`train` and `seed`), by keyword; keyword
    overrides (e.g. the hybrid's own epochs and patience) replace them."""
    train = params.train
    shared = {
        "epochs": train.epochs,
        "learning_rate": train.learning_rate,
        "patience": train.patience,
        "seed": params.seed,
        "device": train.device,
    }
    return TrainSettings(**(shared | overrides))


@dataclass
class TrainResult:
    model: IdentificationLSTM
    train_loss: list[float] = field(default_factory=list)
    val_loss: list[float] = field(default_factory=list)
    best_epoch: int = 0  # 1-based epoch whose weights the model holds
    seconds: float = 0.0
    span: tuple[float, float] = (0.0, 0.0)  # wall-clock start and end (time.time())
    val_predictions: np.ndarray | None = None  # of the weights the model holds


def as_tensors(
    family: Family, windows: dict[str, np.ndarray], time_step: int, device: torch.device
):
    """The family's training inputs (at `time_step`) and targets as device tensors."""
    inputs, targets = family.training_arrays(windows, time_step)
    return torch.from_numpy(inputs).to(device), torch.from_numpy(targets).to(device)


@torch.no_grad()
def evaluate_loss(
    model: IdentificationLSTM, family: Family, inputs: torch.Tensor, targets: torch.Tensor
) -> float:
    """The family's loss over a whole split, in large batches without gradients."""
    model.eval()
    total = sum(
        family.loss(model, inputs[i : i + EVAL_BATCH], targets[i : i + EVAL_BATCH]).item()
        * len(inputs[i : i + EVAL_BATCH])
        for i in range(0, len(inputs), EVAL_BATCH)
    )
    return total / len(inputs)


@torch.no_grad()
def predict(model: IdentificationLSTM, inputs: torch.Tensor) -> torch.Tensor:
    model.eval()
    return torch.cat([model(inputs[i : i + EVAL_BATCH]) for i in range(0, len(inputs), EVAL_BATCH)])


def rows_read(model: IdentificationLSTM | None, family: Family, stored: int) -> int:
    """The rows of windows of `stored` rows that a model reads: its network's time step, or more
    where its family's terms need them (`Family.rows`); no network: the family's."""
    return family.rows(stored if model is None else model.config.time_step, stored)


def predictor(model: IdentificationLSTM | None, family: Family) -> Predictor:
    """The model as a `rollout` predictor: normalised windows (n, T, 12) and states (n, 12) ->
    normalised changes (n, 12). No network (None): a family identified in closed form, which
    regresses by itself."""
    if model is None:
        return family.predictor(family.regress)
    device = next(model.parameters()).device

    def regress(inputs: np.ndarray) -> np.ndarray:
        return predict(model, torch.from_numpy(inputs).to(device)).cpu().numpy()

    return family.predictor(regress)


def predict_windows(
    model: IdentificationLSTM | None, family: Family, windows: dict[str, np.ndarray]
) -> np.ndarray:
    """One-step normalised changes (n, 12) for a split of windows, from the rows the model reads
    (`rows_read`)."""
    inputs = windows["inputs"][:, -rows_read(model, family, windows["inputs"].shape[1]) :]
    return predictor(model, family)(inputs, current_states(inputs, family.scaler))


def train_epoch(
    model: IdentificationLSTM,
    optimiser: torch.optim.Optimizer,
    inputs: torch.Tensor,
    targets: torch.Tensor,
    batch_size: int,
    shuffle: torch.Generator,
    loss_of: Callable[[nn.Module, torch.Tensor, torch.Tensor], torch.Tensor] = one_step_loss,
) -> float:
    """One pass over the training windows in seeded random order; returns the mean batch loss.
    `loss_of(model, inputs, targets)`: the family's loss (by default the paper's)."""
    model.train()
    n = len(inputs)
    order = torch.randperm(n, generator=shuffle).to(inputs.device)
    total = torch.zeros((), device=inputs.device)
    for i in range(0, n, batch_size):
        idx = order[i : i + batch_size]
        loss = loss_of(model, inputs[idx], targets[idx])
        optimiser.zero_grad(set_to_none=True)
        loss.backward()
        optimiser.step()
        total += loss.detach() * len(idx)
    return total.item() / n


def make_optimiser(model: IdentificationLSTM, learning_rate: float) -> torch.optim.Optimizer:
    """Adam as one fused kernel rather than a loop of small ops per parameter."""
    return torch.optim.Adam(model.parameters(), lr=learning_rate, fused=True)


def silence_unrecorded(model: IdentificationLSTM, targets: np.ndarray) -> None:
    """Hold at exactly 0 every output whose training targets are all 0 (a state the log does not
    record, prepare.profile): its head row zeroed and its gradient masked, so that no capacity
    and no loss go to it. A log that records every state trains as before."""
    silent = torch.from_numpy(np.all(targets == 0, axis=0)).to(model.head.weight.device)
    if not silent.any():
        return
    keep = (~silent).to(model.head.weight.dtype)
    with torch.no_grad():
        model.head.weight[silent], model.head.bias[silent] = 0.0, 0.0
    model.head.weight.register_hook(lambda grad: grad * keep[:, None])
    model.head.bias.register_hook(lambda grad: grad * keep)


def train_model(
    family: Family,
    config: LSTMConfig,
    train: dict[str, np.ndarray],
    val: dict[str, np.ndarray],
    settings: TrainSettings,
    on_epoch: Callable[[int, float, float], None] | None = None,
) -> TrainResult:
    """Train one configuration of a family; with `patience`, stop early and keep the best
    validation weights. The losses are on the family's own targets, the metrics on the 12
    normalised changes (the same for every family)."""
    device = pick_device(settings.device)
    torch.manual_seed(settings.seed)
    model = family.build(config).to(device)
    silence_unrecorded(model, family.targets(train))
    optimiser = make_optimiser(model, settings.learning_rate)
    x_train, y_train = as_tensors(family, train, config.time_step, device)
    x_val, y_val = as_tensors(family, val, config.time_step, device)
    shuffle = torch.Generator().manual_seed(settings.seed)
    result, best, best_state = TrainResult(model), math.inf, None
    start, started = time.perf_counter(), time.time()
    for epoch in range(1, settings.epochs + 1):
        result.train_loss.append(
            train_epoch(model, optimiser, x_train, y_train, config.batch_size, shuffle, family.loss)
        )
        result.val_loss.append(evaluate_loss(model, family, x_val, y_val))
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
    result.seconds, result.span = time.perf_counter() - start, (started, time.time())
    result.val_predictions = predict_windows(model, family, val)
    return result


def train_with_bar(
    family: Family,
    config: LSTMConfig,
    splits: dict[str, dict[str, np.ndarray]],
    settings: TrainSettings,
    desc: str,
) -> TrainResult:
    """`train_model` on the train and val splits, with a progress bar of epochs and losses."""
    with tqdm(total=settings.epochs, desc=desc, unit="epoch") as bar:

        def progress(epoch: int, train_loss: float, val_loss: float) -> None:
            bar.set_postfix(train=f"{train_loss:.3g}", val=f"{val_loss:.3g}")
            bar.update()

        return train_model(family, config, splits["train"], splits["val"], settings, progress)
