"""Manoeuvring models of a surface craft in the horizontal plane (docs/vessels.md): the rates of
surge u, sway v and yaw r from (u, v, r, rudder delta, propeller n), simulated open-loop over a
whole trial from its first state with the measured rudder and propeller.

`graybox`: an MMG / Abkowitz-type polynomial, each rate a linear combination of the terms of
`mmg.MMG`, identified in closed form by ridge least squares on the changes over K steps of the
`ident` trials (M^-1 mixes every force into every rate, so each rate regresses on the whole
library).
`linear` is the same with the linear terms only. `lstm`: the paper's network on the ship's
channels, reading a window of them; `hybrid`: the same network on what the gray-box leaves.
Each is simulated through `models/rollout` (`rates_predictor`), as every model is.
"""

from dataclasses import dataclass

import numpy as np
import pandas as pd
import torch
from torch import nn

from auvid.data.runs import Trial
from auvid.data.windowing import FEATURE_NAMES
from auvid.models.mmg import MMG
from auvid.models.network import IdentificationLSTM, LSTMConfig
from auvid.models.ridge import standardised_ridge
from auvid.models.rollout import Predictor
from auvid.models.training import train_epoch
from auvid.physics.vehicle import STATE_NAMES

STATES = ("u", "v", "r")
VELOCITIES = [STATE_NAMES.index(s) for s in STATES]
INPUTS = ("u", "v", "r", "delta_r", "n")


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


def sum_pairs(trial: Trial, groups: list[str], sum_steps: int) -> tuple[np.ndarray, np.ndarray]:
    """The mean terms over every K = `sum_steps` consecutive rows of a trial and the mean rates
    over them, (s[k+K] - s[k]) / (K dt): Euler steps summed, so K = 1 is the one-step change. A
    longer K averages out the noise that differencing 20 Hz readings amplifies."""
    values = trial.table[list(INPUTS)].to_numpy(float)
    library = MMG.terms(groups, values)
    cumulative = np.vstack([np.zeros((1, library.shape[1])), np.cumsum(library, axis=0)])
    k = np.arange(len(values) - sum_steps)
    change = values[k + sum_steps, :3] - values[k, :3]
    return (cumulative[k + sum_steps] - cumulative[k]) / sum_steps, change / (sum_steps * trial.dt)


@dataclass
class Graybox:
    groups: list[str]
    alpha: float
    coefficients: np.ndarray  # (terms, 3): rate of u, v, r per unit of each term
    intercept: np.ndarray  # (3,)
    standard_errors: np.ndarray  # (terms, 3)
    trial_offsets: bool = False
    sum_steps: int = 1
    history: int = 1

    @classmethod
    def fit(
        cls,
        trials: list[Trial],
        groups: list[str],
        alpha: float,
        trial_offsets: bool = False,
        sum_steps: int = 1,
    ) -> "Graybox":
        """Ridge least squares of the mean rates over K = `sum_steps` rows on the mean terms
        (`sum_pairs`), standardised (penalty `alpha` per sample), with the coefficients'
        standard errors. `trial_offsets`: every trial its own (unpenalised) intercept, so that a
        trial's own asymmetry (its neutral rudder angle, how it was set up) does not bias the
        shared coefficients; the model keeps the trials' mean intercept."""
        xs, ys = zip(*(sum_pairs(trial, groups, sum_steps) for trial in trials), strict=True)
        x, y = np.vstack(xs), np.vstack(ys)
        # centring within each trial is fitting an unpenalised intercept per trial
        ends = np.cumsum([0] + [len(part) for part in xs])
        parts = list(zip(ends[:-1], ends[1:], strict=True)) if trial_offsets else None
        coefficients, intercept, errors = standardised_ridge(x, y, alpha, parts)
        return cls(list(groups), alpha, coefficients, intercept, errors, trial_offsets, sum_steps)

    def predict(self, windows: np.ndarray) -> np.ndarray:
        """The rates (m, 3) at the last rows of windows (m, history, 5)."""
        return MMG.terms(self.groups, windows[:, -1]) @ self.coefficients + self.intercept

    @property
    def label(self) -> str:
        offsets = ", an offset per trial" if self.trial_offsets else ""
        size = f"{len(self.coefficients)} terms, alpha {self.alpha:g}, K {self.sum_steps}{offsets}"
        return f"{'+'.join(self.groups)} ({size})"

    def coefficient_table(self) -> pd.DataFrame:
        names = MMG.names(self.groups) + ["1"]
        values = np.vstack([self.coefficients, self.intercept])
        errors = np.vstack([self.standard_errors, np.full(3, np.nan)])
        return pd.DataFrame(
            [
                {"term": term, "rate": f"d{s}/dt", "value": value, "standard_error": error}
                for term, row, err in zip(names, values, errors, strict=True)
                for s, value, error in zip(STATES, row, err, strict=True)
            ]
        )

    def to_dict(self) -> dict:
        return {
            "groups": self.groups,
            "alpha": self.alpha,
            "coefficients": self.coefficients.tolist(),
            "intercept": self.intercept.tolist(),
            "standard_errors": self.standard_errors.tolist(),
            "trial_offsets": self.trial_offsets,
            "sum_steps": self.sum_steps,
        }

    @classmethod
    def from_dict(cls, data: dict) -> "Graybox":
        arrays = [np.asarray(data[k]) for k in ("coefficients", "intercept", "standard_errors")]
        return cls(
            data["groups"], data["alpha"], *arrays, data["trial_offsets"], data.get("sum_steps", 1)
        )


class Lstm:
    """The paper's two-layer LSTM on windows of the normalised INPUTS, predicting the normalised
    rates of u, v, r; min-max bounds and rate scales from the `ident` trials. With a `base`
    gray-box, the hybrid: the network predicts what the gray-box leaves of the rates."""

    def __init__(
        self,
        network: IdentificationLSTM,
        bounds: np.ndarray,
        rate_scale: np.ndarray,
        base: Graybox | None = None,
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
        base: Graybox | None = None,
    ) -> tuple["Lstm", list[dict]]:
        """Adam on the one-step MSE (of the rates, or of what `base` leaves of them); the epoch
        with the lowest val loss is kept. Returns the model and the loss per epoch."""
        torch.manual_seed(seed)
        windows, rates = one_step_pairs(ident, config.time_step)
        val_windows, val_rates = one_step_pairs(val, config.time_step)
        if base is not None:
            rates, val_rates = rates - base.predict(windows), val_rates - base.predict(val_windows)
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
        return out if self.base is None else out + self.base.predict(windows)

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
        base = Graybox.from_dict(data["base"]) if data.get("base") else None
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
        base: Graybox | None = None,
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
