"""Ridge (linear least squares) and zero-change predictors: the references any identification must
beat, on the same windows as the networks, and the hybrid's linear base; the standardised ridge
the gray-box families are identified with."""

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


def standardised_ridge(
    x: np.ndarray,
    y: np.ndarray,
    alpha: float,
    parts: list[tuple[int, int]] | None = None,
    instruments: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Ridge least squares of y (n, k) on the terms x (n, p), standardised, penalty `alpha` per
    sample: coefficients (p, k), intercept (k,) and the coefficients' standard errors,
    sqrt(diag(A W'W A')) times each column's residual deviation, A = (W'Z + aI)^-1.
    `parts`: row ranges each centred on its own, i.e. an unpenalised intercept per part (the
    mean of theirs is returned); by default one. `instruments` W (n, p), e.g. the terms of
    earlier rows: instrumental variables, W'(y - Z b) = 0, not biased by the terms' noise as
    least squares (W = Z, the default) is: it shrinks noisy terms' coefficients. The
    pseudo-inverse: a constant or repeated term leaves the gram matrix singular."""
    parts = parts or [(0, len(x))]
    mean, scale = x.mean(axis=0), x.std(axis=0)
    scale = np.where(scale > 0, scale, 1.0)

    def centred(values: np.ndarray) -> np.ndarray:
        values = values.copy()
        for a, b in parts:
            values[a:b] -= values[a:b].mean(axis=0)
        return values

    zc, yc = centred((x - mean) / scale), centred(y)
    wc = zc if instruments is None else centred((instruments - mean) / scale)
    inverse = np.linalg.pinv(wc.T @ zc + alpha * len(zc) * np.eye(zc.shape[1]))
    weights = inverse @ wc.T @ yc
    dof = max(len(zc) - zc.shape[1] - len(parts), 1)
    variance = ((yc - zc @ weights) ** 2).sum(axis=0) / dof
    spread = np.sqrt(np.outer(np.diag(inverse @ wc.T @ wc @ inverse.T), variance))
    coefficients = weights / scale[:, None]
    offsets = [y[a:b].mean(axis=0) - x[a:b].mean(axis=0) @ coefficients for a, b in parts]
    return coefficients, np.mean(offsets, axis=0), spread / scale[:, None]
