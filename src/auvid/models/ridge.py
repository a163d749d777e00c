"""Ridge (linear least squares) and zero-change predictors: the references any identification must
beat, on the same windows as the networks, and the hybrid's linear base."""

import numpy as np

from auvid.models.base import Family
from auvid.models.rollout import Predictor


def zero_change(inputs: np.ndarray, n_targets: int = 12) -> np.ndarray:
    """Predicts that nothing changes: the floor of floors."""
    return np.zeros((len(inputs), n_targets), dtype=np.float32)


class RidgeOneStep:
    """Linear least squares (ridge) from the flattened window to the 12 state changes."""

    def __init__(self, alpha: float):
        self.alpha = alpha

    def fit(self, inputs: np.ndarray, targets: np.ndarray) -> "RidgeOneStep":
        x = inputs.reshape(len(inputs), -1).astype(np.float64)
        y = targets.astype(np.float64)
        self.x_mean, self.y_mean = x.mean(axis=0), y.mean(axis=0)
        xc, yc = x - self.x_mean, y - self.y_mean
        gram = xc.T @ xc + self.alpha * len(x) * np.eye(x.shape[1])  # alpha per sample
        self.weights = np.linalg.solve(gram, xc.T @ yc)
        return self

    def linear(self) -> dict[str, list]:
        """The fit as weights (features, targets) and bias of the flattened input: JSON-ready."""
        bias = self.y_mean - self.x_mean @ self.weights
        return {"weights": self.weights.tolist(), "bias": bias.tolist()}

    def predict(self, inputs: np.ndarray) -> np.ndarray:
        x = inputs.reshape(len(inputs), -1).astype(np.float64)
        return ((x - self.x_mean) @ self.weights + self.y_mean).astype(np.float32)


def ridge_predictor(
    family: Family, train: dict[str, np.ndarray], time_step: int, alpha: float
) -> Predictor:
    """A ridge model in the place of a family's network (its inputs at `time_step` to its
    one-step targets) as a rollout predictor: what the family's formulation alone buys."""
    inputs = family.inputs(train["inputs"][:, -time_step:])
    return family.predictor(RidgeOneStep(alpha).fit(inputs, family.targets(train)).predict)
