"""Model families: what a network of the four hyperparameters reads, what it learns, and how its
outputs become the 12 normalised one-step state changes on which every method is scored.

`lstm` is the paper's: the normalised window in, the 12 normalised changes out. `hybrid`
(`auvid.hybrid`) learns only the body-frame dynamics and integrates the kinematics. A family is
fitted on the training windows (whatever it standardises), saved in the checkpoint beside the
weights, and turns any regressor of its inputs (the LSTM, a ridge model) into a rollout
`Predictor`. A new family is a subclass registered in `FAMILIES`.
"""

from collections.abc import Callable
from typing import ClassVar

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from auvid.errors import AuvidError
from auvid.model import IdentificationLSTM, LSTMConfig
from auvid.rollout import Predictor
from auvid.scaling import MinMaxScaler
from auvid.windowing import FEATURE_NAMES

Regressor = Callable[[np.ndarray], np.ndarray]  # family inputs (n, T, F) -> outputs (n, targets)


class Family:
    name: ClassVar[str] = "lstm"
    n_features: ClassVar[int] = len(FEATURE_NAMES)
    n_targets: ClassVar[int] = 12

    def __init__(self, scaler: MinMaxScaler, dt: float):
        self.scaler, self.dt = scaler, dt

    @classmethod
    def fit(cls, train: dict[str, np.ndarray], scaler: MinMaxScaler, dt: float) -> "Family":
        """The family fitted on the training windows (the paper's has nothing to fit)."""
        return cls(scaler, dt)

    def build(self, config: LSTMConfig) -> IdentificationLSTM:
        return IdentificationLSTM(config, self.n_features, self.n_targets)

    def inputs(self, windows: np.ndarray) -> np.ndarray:
        """Normalised windows (n, T, 12) -> what the network reads (n, T, n_features)."""
        return np.ascontiguousarray(windows, dtype=np.float32)

    def targets(self, windows: dict[str, np.ndarray]) -> np.ndarray:
        """What the network learns (n, n_targets), from a split of windows."""
        return np.ascontiguousarray(windows["targets"], dtype=np.float32)

    def training_arrays(
        self, windows: dict[str, np.ndarray], time_step: int
    ) -> tuple[np.ndarray, np.ndarray]:
        """(inputs, targets) that `loss` trains on; by default one step ahead."""
        return self.inputs(windows["inputs"][:, -time_step:]), self.targets(windows)

    def loss(self, model: nn.Module, inputs: torch.Tensor, targets: torch.Tensor) -> torch.Tensor:
        return one_step_loss(model, inputs, targets)

    def changes(self, outputs: np.ndarray, states: np.ndarray) -> np.ndarray:
        """Network outputs and the current physical states (n, 12) -> normalised changes."""
        return np.asarray(outputs, dtype=np.float64)

    def to_dict(self) -> dict:
        return {"kind": self.name, "dt": self.dt}

    def settings(self) -> dict:
        """What, besides the data, makes this family's trainings differ: for the trial cache."""
        return {"kind": self.name, "dt": self.dt}

    @classmethod
    def from_dict(cls, data: dict, scaler: MinMaxScaler) -> "Family":
        return cls(scaler, data["dt"])

    def predictor(self, regress: Regressor) -> Predictor:
        return lambda windows, states: self.changes(regress(self.inputs(windows)), states)


def one_step_loss(model: nn.Module, inputs: torch.Tensor, targets: torch.Tensor) -> torch.Tensor:
    """The paper's loss (Eq. 17): the MSE of the one-step outputs."""
    return F.mse_loss(model(inputs), targets)


def current_states(windows: np.ndarray, scaler: MinMaxScaler) -> np.ndarray:
    """The physical states (n, 12) at the end of normalised windows; positions, which no window
    holds, are 0 (no family's change depends on them)."""
    states = scaler.select(FEATURE_NAMES).inverse(windows[:, -1].astype(np.float64))
    return np.concatenate([np.zeros((len(states), 3)), states[:, :9]], axis=1)


def family_class(kind: str) -> type[Family]:
    from auvid.hybrid import HybridFamily

    families = {cls.name: cls for cls in (Family, HybridFamily)}
    if kind not in families:
        raise AuvidError(f"unknown model family {kind!r}; choose one of {sorted(families)}")
    return families[kind]
