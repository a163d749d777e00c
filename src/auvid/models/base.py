"""What every model family is: what its network reads, what it learns, and how its outputs
become the 12 normalised one-step state changes on which every method is scored.

A family is fitted on the training windows (whatever it standardises) by one `fit` signature,
saved in the checkpoint beside the weights (`to_dict` / `from_dict`), keys the trial cache by
`settings`, and turns any regressor of its inputs (its network, a ridge model) into a rollout
`Predictor`. A family registers itself by subclassing `Family` with a `name`; `models.families`
imports every family module, so that a checkpoint of any kind can be read. A new family is one
module here, one import line there and its params section.
"""

from abc import ABC, abstractmethod
from collections.abc import Callable
from typing import Any, ClassVar

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import FEATURE_NAMES
from auvid.errors import AuvidError
from auvid.models.network import IdentificationLSTM, LSTMConfig
from auvid.models.rollout import Predictor

Regressor = Callable[[np.ndarray], np.ndarray]  # family inputs (n, T, F) -> outputs (n, targets)
FAMILIES: dict[str, type["Family"]] = {}  # name -> class, filled as each family module loads


class Family(ABC):
    name: ClassVar[str]
    n_features: ClassVar[int]
    n_targets: ClassVar[int]

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        if "name" in cls.__dict__:
            FAMILIES[cls.name] = cls

    def __init__(self, scaler: MinMaxScaler, dt: float):
        self.scaler, self.dt = scaler, dt

    # -- what the family is: fitted on the training windows, read from params -------------------
    @classmethod
    @abstractmethod
    def fit(
        cls,
        train: dict[str, np.ndarray],
        scaler: MinMaxScaler,
        dt: float,
        time_step: int,
        **options: Any,
    ) -> "Family":
        """The family fitted on the training windows (`time_step`: the network's window), with
        the `options` of `options(params)`."""

    @classmethod
    def options(cls, params) -> dict[str, Any]:
        """The keyword options of `fit` from params.yaml (the family's own section)."""
        return {}

    @abstractmethod
    def inputs(self, windows: np.ndarray) -> np.ndarray:
        """Normalised windows (n, T, 12) -> what the network reads (n, T, n_features)."""

    @abstractmethod
    def targets(self, windows: dict[str, np.ndarray]) -> np.ndarray:
        """What the network learns (n, n_targets), from a split of windows."""

    @abstractmethod
    def changes(self, outputs: np.ndarray, states: np.ndarray) -> np.ndarray:
        """Network outputs and the current physical states (n, 12) -> normalised changes."""

    # -- training -------------------------------------------------------------------------------
    def build(self, config: LSTMConfig) -> IdentificationLSTM:
        return IdentificationLSTM(config, self.n_features, self.n_targets)

    def rows(self, time_step: int, stored: int) -> int:
        """How many of a window's `stored` rows the family reads when its network reads the
        last `time_step`: those, unless the family's own terms need more."""
        return time_step

    def read(self, windows: np.ndarray, time_step: int) -> np.ndarray:
        """What the family reads of normalised windows (n, T, 12): `inputs` of its `rows`."""
        return self.inputs(windows[:, -self.rows(time_step, windows.shape[1]) :])

    def training_arrays(
        self, windows: dict[str, np.ndarray], time_step: int
    ) -> tuple[np.ndarray, np.ndarray]:
        """(inputs, targets) that `loss` trains on; by default one step ahead."""
        return self.read(windows["inputs"], time_step), self.targets(windows)

    def loss(self, model: nn.Module, inputs: torch.Tensor, targets: torch.Tensor) -> torch.Tensor:
        return one_step_loss(model, inputs, targets)

    def refit(
        self, model: nn.Module, windows: dict[str, np.ndarray], time_step: int, alpha: float
    ) -> "Family":
        """The family re-identified in closed form on new windows, before any epochs of its
        network (the monitor's first step); a family without a linear part returns itself."""
        return self

    # -- prediction, checkpoint, trial key ------------------------------------------------------
    def predictor(self, regress: Regressor) -> Predictor:
        return lambda windows, states: self.changes(regress(self.inputs(windows)), states)

    def to_dict(self) -> dict:
        return {"kind": self.name, "dt": self.dt}

    @classmethod
    def from_dict(cls, data: dict, scaler: MinMaxScaler) -> "Family":
        return cls(scaler, data["dt"])

    def settings(self) -> dict:
        """What, besides the data, makes this family's trainings differ: for the trial cache."""
        return {"kind": self.name, "dt": self.dt}


def one_step_loss(model: nn.Module, inputs: torch.Tensor, targets: torch.Tensor) -> torch.Tensor:
    """The paper's loss (Eq. 17): the MSE of the one-step outputs."""
    return F.mse_loss(model(inputs), targets)


def current_states(windows: np.ndarray, scaler: MinMaxScaler) -> np.ndarray:
    """The physical states (n, 12) at the end of normalised windows; positions, which no window
    holds, are 0 (no family's change depends on them)."""
    states = scaler.select(FEATURE_NAMES).inverse(windows[:, -1].astype(np.float64))
    return np.concatenate([np.zeros((len(states), 3)), states[:, :9]], axis=1)


def registered(kind: str) -> type[Family]:
    """The family class named `kind` among those loaded."""
    if kind not in FAMILIES:
        raise AuvidError(f"unknown model family {kind!r}; choose one of {sorted(FAMILIES)}")
    return FAMILIES[kind]
