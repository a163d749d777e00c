"""Min-max normalisation (paper Eq. 23), fitted on the training part only and saved as JSON.

States and controls are scaled to [0, 1] over the training rows; a one-step state change is scaled
by the same span, so that it equals the change of the normalised state (paper Eq. 22).
"""

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd


@dataclass(frozen=True)
class MinMaxScaler:
    columns: tuple[str, ...]
    minimum: np.ndarray
    maximum: np.ndarray

    @classmethod
    def fit(cls, table: pd.DataFrame, columns: tuple[str, ...]) -> "MinMaxScaler":
        values = table[list(columns)].to_numpy(dtype=float)
        return cls(tuple(columns), values.min(axis=0), values.max(axis=0))

    @property
    def span(self) -> np.ndarray:
        """max - min, with 1 for a channel that is constant in the training part."""
        span = self.maximum - self.minimum
        return np.where(span > 0, span, 1.0)

    def select(self, columns: tuple[str, ...]) -> "MinMaxScaler":
        idx = [self.columns.index(c) for c in columns]
        return MinMaxScaler(tuple(columns), self.minimum[idx], self.maximum[idx])

    def transform(self, values: np.ndarray) -> np.ndarray:
        return (values - self.minimum) / self.span

    def inverse(self, values: np.ndarray) -> np.ndarray:
        return values * self.span + self.minimum

    def scale_change(self, change: np.ndarray) -> np.ndarray:
        return change / self.span

    def unscale_change(self, change: np.ndarray) -> np.ndarray:
        return change * self.span

    def to_dict(self) -> dict[str, dict[str, float]]:
        return {
            c: {"min": float(lo), "max": float(hi)}
            for c, lo, hi in zip(self.columns, self.minimum, self.maximum, strict=True)
        }

    @classmethod
    def from_dict(cls, data: dict[str, dict[str, float]]) -> "MinMaxScaler":
        return cls(
            tuple(data),
            np.array([v["min"] for v in data.values()]),
            np.array([v["max"] for v in data.values()]),
        )

    def save(self, path: str | Path) -> None:
        Path(path).write_text(json.dumps(self.to_dict(), indent=2) + "\n")

    @classmethod
    def load(cls, path: str | Path) -> "MinMaxScaler":
        return cls.from_dict(json.loads(Path(path).read_text()))
