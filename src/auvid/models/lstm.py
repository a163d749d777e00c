"""The paper's family `lstm` (Sec. 3.2): the normalised window in, the 12 normalised one-step
state changes out; nothing to fit besides the network."""

import numpy as np

from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import FEATURE_NAMES
from auvid.models.base import Family


class LSTMFamily(Family):
    name = "lstm"
    n_features = len(FEATURE_NAMES)
    n_targets = 12

    @classmethod
    def fit(
        cls, train: dict[str, np.ndarray], scaler: MinMaxScaler, dt: float, time_step: int
    ) -> "LSTMFamily":
        return cls(scaler, dt)

    def inputs(self, windows: np.ndarray) -> np.ndarray:
        return np.ascontiguousarray(windows, dtype=np.float32)

    def targets(self, windows: dict[str, np.ndarray]) -> np.ndarray:
        return np.ascontiguousarray(windows["targets"], dtype=np.float32)

    def changes(self, outputs: np.ndarray, states: np.ndarray) -> np.ndarray:
        return np.asarray(outputs, dtype=np.float64)
