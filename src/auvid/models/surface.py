"""A surface craft's networks in the horizontal plane (docs/vessels.md): the rates of surge u,
sway v and yaw r from windows of (u, v, r, rudder delta, propeller n). `lstm`: the paper's
network on the ship's channels; `hybrid`: the same network on what the gray-box (the
`graybox` family with the `mmg` library) leaves. Each is simulated through `models/rollout`
(`rates_predictor`), as every model is.
"""

import numpy as np
import torch
from torch import nn

from auvid.data.runs import ALL_CHANNELS, Trial
from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import FEATURE_NAMES
from auvid.models.graybox import GrayboxFamily
from auvid.models.library import DOFS
from auvid.models.network import IdentificationLSTM, LSTMConfig
from auvid.models.rollout import Predictor
from auvid.models.training import train_epoch
from auvid.physics.vehicle import STATE_NAMES

STATES = ("u", "v", "r")
VELOCITIES = [STATE_NAMES.index(s) for s in STATES]
RATES = [DOFS.index(s) for s in STATES]
INPUTS = ("u", "v", "r", "delta_r", "n")
# the states as they are: a ship's models read physical units
UNIT = MinMaxScaler(ALL_CHANNELS, np.zeros(len(ALL_CHANNELS)), np.ones(len(ALL_CHANNELS)))


def one_step_pairs(trials: list[Trial], history: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Windows (m, history, 5) of INPUTS ending at row k and the rates (s[k+1] - s[k]) / dt,
    never across two trials."""
    windows, rates = [], []
    for trial in trials:
        values = trial.table[list(INPUTS)].to_numpy(float)
        ends = np.arange(history - 1, len(values) - 1)
        windows.append(values[ends[:, None] + np.arange(1 - history, 1)])
        rates.append((values[ends + 1, :3] - values[ends, :3]) / trial.dt)
    return np.concatenate(windows), np.concatenate(rates)


def graybox_rates(family: GrayboxFamily, windows: np.ndarray) -> np.ndarray:
    """A gray-box family's rates of u, v, r (m, 3) at the last rows of windows (m, T, 5) of
    INPUTS (physical units: the family's scaler is UNIT)."""
    features = np.zeros((len(windows), 1, len(FEATURE_NAMES)))
    features[:, 0, [FEATURE_NAMES.index(c) for c in INPUTS]] = windows[:, -1]
    return family.regress(family.inputs(features))[:, RATES] / family.dt


class Lstm:
    """The paper's two-layer LSTM on windows of the normalised INPUTS, predicting the normalised
    rates of u, v, r; min-max bounds and rate scales from the `ident` trials. With a `base`
    gray-box, the hybrid: the network predicts what the gray-box leaves of the rates."""

    def __init__(
        self,
        network: IdentificationLSTM,
        bounds: np.ndarray,
        rate_scale: np.ndarray,
        base: GrayboxFamily | None = None,
    ):
        self.network, self.bounds, self.rate_scale = network.eval(), bounds, rate_scale
        self.history, self.base = network.config.time_step, base
        on = "" if base is None else " on the gray-box"
        self.label = f"LSTM {network.config.label}{on}"

    def normalised(self, windows: np.ndarray) -> torch.Tensor:
        span = np.where(self.bounds[1] > self.bounds[0], self.bounds[1] - self.bounds[0], 1.0)
        return torch.as_tensor((windows - self.bounds[0]) / span, dtype=torch.float32)

    @classmethod
    def fit(
        cls,
        ident: list[Trial],
        val: list[Trial],
        config: LSTMConfig,
        epochs: int,
        lr: float,
        seed: int,
        base: GrayboxFamily | None = None,
    ) -> tuple["Lstm", list[dict]]:
        """Adam on the one-step MSE (of the rates, or of what `base` leaves of them); the epoch
        with the lowest val loss is kept. Returns the model and the loss per epoch."""
        torch.manual_seed(seed)
        windows, rates = one_step_pairs(ident, config.time_step)
        val_windows, val_rates = one_step_pairs(val, config.time_step)
        if base is not None:
            rates = rates - graybox_rates(base, windows)
            val_rates = val_rates - graybox_rates(base, val_windows)
        flat = windows.reshape(-1, windows.shape[-1])
        model = cls(
            IdentificationLSTM(config, len(INPUTS), len(STATES)),
            np.stack([flat.min(axis=0), flat.max(axis=0)]),
            rates.std(axis=0),
            base,
        )
        x, y = model.normalised(windows), torch.as_tensor(rates / model.rate_scale).float()
        vx = model.normalised(val_windows)
        vy = torch.as_tensor(val_rates / model.rate_scale).float()
        optimiser = torch.optim.Adam(model.network.parameters(), lr=lr)
        generator = torch.Generator().manual_seed(seed)
        best, history = (np.inf, None), []
        for epoch in range(1, epochs + 1):
            train_epoch(model.network, optimiser, x, y, config.batch_size, generator)
            model.network.eval()
            with torch.no_grad():
                train_loss = nn.functional.mse_loss(model.network(x), y).item()
                val_loss = nn.functional.mse_loss(model.network(vx), vy).item()
            history.append({"epoch": epoch, "train_loss": train_loss, "val_loss": val_loss})
            if val_loss < best[0]:
                best = (val_loss, {k: v.clone() for k, v in model.network.state_dict().items()})
        model.network.load_state_dict(best[1])
        return model, history

    def predict(self, windows: np.ndarray) -> np.ndarray:
        """The rates (m, 3) after windows (m, history, 5)."""
        with torch.no_grad():
            out = self.network(self.normalised(windows)).numpy() * self.rate_scale
        return out if self.base is None else out + graybox_rates(self.base, windows)

    def to_dict(self) -> dict:
        return {
            "config": self.network.config.as_dict(),
            "state_dict": self.network.state_dict(),
            "bounds": self.bounds.tolist(),
            "rate_scale": self.rate_scale.tolist(),
            "base": None if self.base is None else self.base.to_dict(),
        }

    @classmethod
    def from_dict(cls, data: dict) -> "Lstm":
        config = LSTMConfig(**data["config"])
        network = IdentificationLSTM(config, len(INPUTS), len(STATES))
        network.load_state_dict(data["state_dict"])
        base = GrayboxFamily.from_dict(data["base"], UNIT) if data.get("base") else None
        return cls(network, np.asarray(data["bounds"]), np.asarray(data["rate_scale"]), base)


class Ensemble:
    """The mean rates of several trainings of one configuration from different seeds: an
    open-loop simulation over a whole trial magnifies any one training's quirks, and the mean
    cancels part of them."""

    def __init__(self, members: list[Lstm]):
        self.members, self.history = members, max(m.history for m in members)
        self.label = f"{members[0].label}, the mean of {len(members)} seeds"

    def predict(self, windows: np.ndarray) -> np.ndarray:
        return np.mean([m.predict(windows[:, -m.history :]) for m in self.members], axis=0)

    def to_dict(self) -> dict:
        return {"members": [m.to_dict() for m in self.members]}

    @classmethod
    def fit(
        cls,
        ident: list[Trial],
        val: list[Trial],
        config: LSTMConfig,
        epochs: int,
        lr: float,
        seeds: list[int],
        base: GrayboxFamily | None = None,
    ) -> "Ensemble | Lstm":
        """`Lstm.fit` from each seed; one seed gives the network itself."""
        members = [Lstm.fit(ident, val, config, epochs, lr, seed, base)[0] for seed in seeds]
        return members[0] if len(members) == 1 else cls(members)

    @classmethod
    def from_dict(cls, data: dict) -> "Ensemble | Lstm":
        """An ensemble, or a single network (a checkpoint with no `members`)."""
        if "members" not in data:
            return Lstm.from_dict(data)
        return cls([Lstm.from_dict(member) for member in data["members"]])


def rates_predictor(model, dt: float) -> Predictor:
    """A model of the rates of u, v, r (its `predict`: windows of INPUTS -> rates) as a `rollout`
    predictor on the states of the `surface`
    profile (unit-scaled, `Trial.states`): the pose advances by the current body velocities and
    yaw rate (dead reckoning's kinematics in the horizontal plane), u, v, r by the model's rates,
    each over one step."""
    inputs = [FEATURE_NAMES.index(c) for c in INPUTS]

    def predict(windows: np.ndarray, states: np.ndarray) -> np.ndarray:
        psi, u, v, r = states[:, 5], states[:, 6], states[:, 7], states[:, 11]
        c, s = np.cos(psi), np.sin(psi)
        change = np.zeros_like(states)
        change[:, 0], change[:, 1], change[:, 5] = (
            (u * c - v * s) * dt,
            (u * s + v * c) * dt,
            r * dt,
        )
        change[:, VELOCITIES] = model.predict(windows[:, :, inputs]) * dt
        return change

    return predict
