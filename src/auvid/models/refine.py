"""The gray-box refined on its own simulation error (docs/graybox.md, "Refined on rollouts").

The closed-form fit minimises an equation error: the change over one step (or K) against the
terms of the readings. In a fast, lightly damped mode such as roll (12 steps a period) the
readings' noise leaves that fit off in a way the rollouts show. Here the coefficients of the
chosen degrees of freedom are scaled by trainable factors (1 + s), one per term, so that a
K-step open-loop rollout from each training window follows the recorded velocities: the
hybrid's multi-step loss (`HybridFamily.loss`) with no network. Adam; the factors of the epoch
with the lowest validation loss are kept, and training stops after PATIENCE epochs without a
lower one. A factor is scale-free, so one learning rate suits coefficients of every size.
"""

import copy

import numpy as np
import torch
from torch import nn
from tqdm import tqdm

from auvid.data.scaling import MinMaxScaler
from auvid.models.graybox import GrayboxFamily
from auvid.models.hybrid import HybridFamily
from auvid.models.library import DOFS

BATCH = 256  # rollouts per gradient step; with the learning rate, chosen on the val M^H
LEARNING_RATE = 2e-2  # of the factors' Adam (docs/graybox.md)
PATIENCE = 3  # epochs without a lower validation loss before stopping


class Factors(nn.Module):
    """The factors (1 + s) of a gray-box's coefficients, s trainable in the chosen degrees of
    freedom; as a network beside the gray-box it adds nothing (its output is zero)."""

    def __init__(self, coefficients: np.ndarray, dofs: list[str]):
        super().__init__()
        self.base = torch.as_tensor(coefficients, dtype=torch.float32)
        self.mask = torch.zeros(len(DOFS))
        self.mask[[DOFS.index(d) for d in dofs]] = 1.0
        self.s = nn.Parameter(torch.zeros_like(self.base))

    def coefficients(self) -> torch.Tensor:
        return self.base * (1 + self.s * self.mask)

    def forward(self, inputs: torch.Tensor) -> torch.Tensor:
        return inputs.new_zeros(len(inputs), len(DOFS))


def refine(
    graybox: GrayboxFamily,
    splits: dict[str, dict[str, np.ndarray]],
    scaler: MinMaxScaler,
    dofs: list[str],
    rollout_steps: int,
    epochs: int,
    seed: int,
) -> tuple[GrayboxFamily, list[dict]]:
    """A copy of `graybox` with the coefficients of `dofs` refined on `rollout_steps`-step
    rollouts of splits["train"], stopped on splits["val"], and the loss per epoch (epoch 0: the
    closed-form fit's). No `dofs`: the gray-box unchanged, no epochs."""
    if not dofs:
        return graybox, []
    refined = copy.copy(graybox)
    # the hybrid's rollout loss on the gray-box; its time step only sizes a ridge base: none here
    family = HybridFamily.fit(
        splits["train"], scaler, graybox.dt, 1, rollout_steps=rollout_steps, graybox=refined
    )
    length = splits["train"]["inputs"].shape[1]
    train, val = (
        [torch.as_tensor(a) for a in family.training_arrays(splits[s], length)]
        for s in ("train", "val")
    )
    factors = Factors(graybox.coefficients, dofs)

    def loss(inputs: torch.Tensor, targets: torch.Tensor) -> torch.Tensor:
        refined.coefficients = factors.coefficients()
        return family.loss(factors, inputs, targets)

    def val_loss() -> float:
        with torch.no_grad():
            return float(loss(*val))

    generator = torch.Generator().manual_seed(seed)
    optimiser = torch.optim.Adam(factors.parameters(), lr=LEARNING_RATE)
    history = [{"epoch": 0, "val_loss": val_loss()}]
    best = (history[0]["val_loss"], factors.s.detach().clone(), 0)
    for epoch in tqdm(range(1, epochs + 1), desc="graybox refine", mininterval=5):
        for batch in torch.randperm(len(train[0]), generator=generator).split(BATCH):
            optimiser.zero_grad()
            loss(train[0][batch], train[1][batch]).backward()
            optimiser.step()
        history.append({"epoch": epoch, "val_loss": val_loss()})
        if history[-1]["val_loss"] < best[0]:
            best = (history[-1]["val_loss"], factors.s.detach().clone(), epoch)
        elif epoch - best[2] >= PATIENCE:
            break
    scale = (best[1] * factors.mask).double().numpy()
    refined.coefficients = graybox.coefficients * (1 + scale)
    return refined, history
