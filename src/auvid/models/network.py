"""The paper's one-step dynamic model P: (x'_t, u'_t) -> dy'_t (Sec. 3.2, Fig. 3).

Two stacked LSTM layers of N_n1 and N_n2 units read a window of N_ts steps; a linear head maps
the last hidden state to the 12 state changes. The four hyperparameters travel as one
`LSTMConfig`, the same object the search moves through its grid.
"""

from dataclasses import asdict, dataclass

import torch
from torch import nn

N_FEATURES = 12  # phi..r and the 3 commands
N_TARGETS = 12  # the change of every state


@dataclass(frozen=True, order=True)
class LSTMConfig:
    n_n1: int  # units of the first LSTM layer
    n_n2: int  # units of the second LSTM layer
    batch_size: int
    time_step: int  # window length N_ts

    @property
    def label(self) -> str:
        return f"({self.n_n1}, {self.n_n2}, {self.batch_size}, {self.time_step})"

    def as_dict(self) -> dict[str, int]:
        return asdict(self)


class IdentificationLSTM(nn.Module):
    def __init__(
        self, config: LSTMConfig, n_features: int = N_FEATURES, n_targets: int = N_TARGETS
    ):
        super().__init__()
        self.config = config
        self.lstm1 = nn.LSTM(n_features, config.n_n1, batch_first=True)
        self.lstm2 = nn.LSTM(config.n_n1, config.n_n2, batch_first=True)
        self.head = nn.Linear(config.n_n2, n_targets)

    def forward(self, windows: torch.Tensor) -> torch.Tensor:
        """(batch, T, features) -> (batch, targets), reading the last time_step rows (a family
        may hand it longer windows, for its own terms)."""
        hidden, _ = self.lstm1(windows[:, -self.config.time_step :])
        hidden, _ = self.lstm2(hidden)
        return self.head(hidden[:, -1])
