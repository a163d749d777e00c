"""Reference predictors that any identification must beat, on the same windows as the LSTM."""

import numpy as np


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

    def predict(self, inputs: np.ndarray) -> np.ndarray:
        x = inputs.reshape(len(inputs), -1).astype(np.float64)
        return ((x - self.x_mean) @ self.weights + self.y_mean).astype(np.float32)
