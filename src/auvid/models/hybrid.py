"""The physics-structured family `hybrid`: the network learns only the body-frame dynamics, the
change of (u, v, w, p, q, r) over one step, from inputs that carry no heading or position (the
velocities and rates, roll and pitch as sin and cos, the commands). Position and attitude then
follow from the rigid-body kinematics over the step, with the mean of the current and the
predicted velocities (`kinematics.pose_step`); nothing there is learned.

Dynamics do not depend on where the vehicle is or which way it heads; an unwrapped heading as an
input would make the network extrapolate on every new course.

Two options, both in params.yaml (`hybrid`): the network as a residual on top of the structured
ridge model (`base`: it learns what the linear model misses) or of the identified gray-box model
(`graybox`: what the equations of motion miss), and a multi-step training loss
(`rollout_steps`: the velocity error of a K-step open-loop rollout, the truncated simulation loss
of system identification), which sees the slow drift that a one-step loss drowns in noise.
"""

import copy
import hashlib
import json
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import FEATURE_NAMES, TARGET_NAMES
from auvid.errors import AuvidError
from auvid.models.base import Family, registered
from auvid.models.network import LSTMConfig
from auvid.models.ridge import RidgeOneStep
from auvid.physics.kinematics import pose_step
from auvid.physics.planar import in_plane, plane_step

VELOCITIES = slice(6, 12)  # u v w p q r among the 12 states


def body_changes(
    velocity_change: np.ndarray, states: np.ndarray, dt: float, span: np.ndarray
) -> np.ndarray:
    """Physical velocity changes (n, 6) over one step and the current states (n, 12) -> the
    normalised changes of all 12 states: position and attitude by the kinematics with the step's
    mean velocities (every family that learns only the body-frame dynamics)."""
    mean_velocities = states[:, VELOCITIES] + 0.5 * velocity_change
    pose = states[:, 3:6], mean_velocities[:, :3], mean_velocities[:, 3:]
    step = plane_step if in_plane(*pose) else pose_step  # the same motion, 5 times cheaper
    position, attitude = step(*pose, dt)
    return np.concatenate([position, attitude, velocity_change], axis=1) / span


def hybrid_config(
    config: str | list[int], search_best: str | Path = "reports/search/best.json"
) -> LSTMConfig:
    """The hybrid's network (`hybrid.config`): the given [N_n1, N_n2, N_b, N_ts], or with
    `search` the configuration the search found (its best.json)."""
    if config == "search":
        return LSTMConfig(**json.loads(Path(search_best).read_text())["configuration"])
    return LSTMConfig(*config)


def base_digest(base: dict) -> str:
    return hashlib.sha256(json.dumps(base, sort_keys=True).encode()).hexdigest()[:20]


class HybridFamily(Family):
    name = "hybrid"
    n_features = 13  # sin/cos of roll and pitch, u..r and the 3 commands (min-max normalised)
    n_targets = 6  # standardised changes of u..r

    def __init__(
        self,
        scaler: MinMaxScaler,
        dt: float,
        mean: np.ndarray,
        std: np.ndarray,
        rollout_steps: int = 1,
        base: dict | None = None,
        graybox: Family | None = None,
    ):
        """`base`: {"weights" (T * 13, 6), "bias" (6,)} of a linear model of the flattened
        window that the network's output is added to; `graybox`: an identified gray-box family
        (`models.graybox`) whose velocity change it is added to; neither: the network alone."""
        super().__init__(scaler, dt)
        self.mean, self.std = np.asarray(mean, dtype=float), np.asarray(std, dtype=float)
        self.rollout_steps, self.base, self.graybox = rollout_steps, base, graybox
        self.features = scaler.select(FEATURE_NAMES)
        self.span = scaler.select(TARGET_NAMES).span

    @classmethod
    def fit(
        cls,
        train: dict[str, np.ndarray],
        scaler: MinMaxScaler,
        dt: float,
        time_step: int,
        rollout_steps: int = 1,
        base_alpha: float | None = None,
        graybox: Family | None = None,
    ) -> "HybridFamily":
        """Targets standardised per channel on the training windows, so each counts alike; with
        `base_alpha`, the structured ridge model (windows of `time_step`) as the base; with
        `graybox`, that identified model (the network learns what it misses)."""
        span = scaler.select(TARGET_NAMES).span[VELOCITIES]
        change = train["targets"][:, VELOCITIES].astype(np.float64) * span
        std = change.std(axis=0)
        family = cls(scaler, dt, change.mean(axis=0), np.where(std > 0, std, 1.0), rollout_steps)
        family.graybox = graybox
        if base_alpha is not None:
            inputs = family.inputs(train["inputs"][:, -time_step:])
            ridge = RidgeOneStep(base_alpha).fit(inputs, family.targets(train))
            family.base = ridge.linear()
        return family

    @classmethod
    def options(cls, params, graybox: Family | None = None) -> dict:
        """`hybrid.residual`: ridge, the structured ridge (common.ridge_alpha) as the base;
        graybox, the identified gray-box model `graybox` (`checkpoint.residual_base`)."""
        cfg = params.hybrid
        if cfg.residual == "graybox" and graybox is None:
            raise AuvidError(
                "hybrid.residual: graybox, but no gray-box model was given; identify it first "
                "(stage train_graybox: models/graybox.pt)"
            )
        alpha = params.common.ridge_alpha  # read whatever the base: DVC tracks it for the stage
        base_alpha = alpha if cfg.residual == "ridge" else None
        graybox = graybox if cfg.residual == "graybox" else None
        return {"rollout_steps": cfg.rollout_steps, "base_alpha": base_alpha, "graybox": graybox}

    def rows(self, time_step: int, stored: int) -> int:
        return time_step if self.graybox is None else self.graybox.rows(time_step, stored)

    def inputs(self, windows: np.ndarray) -> np.ndarray:
        lo, span = self.features.minimum[:2], self.features.span[:2]
        roll_pitch = windows[..., :2].astype(np.float64) * span + lo
        encoded = np.concatenate([np.sin(roll_pitch), np.cos(roll_pitch)], axis=-1)
        return np.concatenate([encoded, windows[..., 3:]], axis=-1).astype(np.float32)

    def targets(self, windows: dict[str, np.ndarray]) -> np.ndarray:
        change = windows["targets"][:, VELOCITIES].astype(np.float64) * self.span[VELOCITIES]
        return ((change - self.mean) / self.std).astype(np.float32)

    def changes(self, outputs: np.ndarray, states: np.ndarray) -> np.ndarray:
        velocity_change = np.asarray(outputs, dtype=np.float64) * self.std + self.mean
        return body_changes(velocity_change, states, self.dt, self.span)

    def graybox_outputs(self, inputs):
        """The gray-box model's standardised velocity changes (n, 6) from the family's inputs
        (n, T, 13): numpy arrays or torch tensors (its training adds them to the network's)."""
        lo, span = self.features.minimum, self.features.span
        constants = [lo[3:], span[3:], np.array([1 / 60, 1.0, 1.0]), self.mean, self.std]
        if isinstance(inputs, torch.Tensor):
            like = {"dtype": inputs.dtype, "device": inputs.device}
            constants = [torch.as_tensor(c, **like) for c in constants]
        xp = torch if isinstance(inputs, torch.Tensor) else np
        lo, span, per_second, mean, std = constants
        last = inputs[:, -1]
        angles = [xp.arctan2(last[:, 0], last[:, 2]), xp.arctan2(last[:, 1], last[:, 3])]
        velocities = last[:, 4:10] * span[:6] + lo[:6]
        states = xp.concatenate([xp.stack(angles, 1), velocities], 1)
        commands = (inputs[..., 10:13] * span[6:] + lo[6:]) * per_second  # n in rev/s
        change = self.graybox.velocity_change(states, commands)
        return (change - mean) / std

    def predictor(self, regress):
        def predict(windows: np.ndarray, states: np.ndarray) -> np.ndarray:
            inputs = self.inputs(windows)
            outputs = regress(inputs)
            if self.graybox is not None:
                outputs = outputs + self.graybox_outputs(inputs.astype(np.float64))
            if self.base is not None:
                flat = inputs.reshape(len(inputs), -1).astype(np.float64)
                outputs = outputs + flat @ np.asarray(self.base["weights"]) + self.base["bias"]
            return self.changes(outputs, states)

        return predict

    @torch.no_grad()
    def refit(
        self, model: nn.Module, windows: dict[str, np.ndarray], time_step: int, alpha: float
    ) -> "HybridFamily":
        """A copy re-identified on `windows` in closed form: the gray-box base's factors first
        (`GrayboxFamily.refit`: its term groups, the mixing of the degrees of freedom and the
        intercept, what a change acts through), then the linear part, the old one plus a ridge
        fit of the model's one-step residual; with a strong penalty it shifts the dynamics the
        new data show without following their noise. (The gray-box's factors first: on changed
        logs of seeds 1-3, a mean score after the change of 9.9 against 36.2 for the linear
        part alone.)"""
        family = copy.copy(self)
        if self.graybox is not None:
            family.graybox = self.graybox.refit(None, windows, time_step, alpha)
        inputs = self.read(windows["inputs"], time_step)
        model.eval()
        residual = self.targets(windows) - family.forward(model, torch.from_numpy(inputs)).numpy()
        fit = RidgeOneStep(alpha).fit(inputs, residual).linear()
        old = self.base or {"weights": np.zeros_like(fit["weights"]), "bias": np.zeros(6)}
        family.base = {k: (np.asarray(old[k]) + np.asarray(fit[k])).tolist() for k in old}
        return family

    def to_dict(self) -> dict:
        return super().to_dict() | {
            "mean": self.mean.tolist(),
            "std": self.std.tolist(),
            "rollout_steps": self.rollout_steps,
            "base": self.base,
            "graybox": None if self.graybox is None else self.graybox.to_dict(),
        }

    def settings(self) -> dict:
        return super().settings() | {
            "rollout_steps": self.rollout_steps,
            # the base's coefficients: they carry its penalty, time step and training windows
            "base": None if self.base is None else base_digest(self.base),
            "graybox": None if self.graybox is None else base_digest(self.graybox.to_dict()),
        }

    @classmethod
    def from_dict(cls, data: dict, scaler: MinMaxScaler) -> "HybridFamily":
        gray = data.get("graybox")  # None in checkpoints from before it
        graybox = None if gray is None else registered("graybox").from_dict(gray, scaler)
        return cls(
            scaler,
            data["dt"],
            data["mean"],
            data["std"],
            data["rollout_steps"],
            data["base"],
            graybox,
        )

    # -- training: the network's output on its inputs, and the multi-step loss -------------------
    def forward(self, model: nn.Module, inputs: torch.Tensor) -> torch.Tensor:
        """Standardised velocity changes: the network's output, plus the base models'."""
        outputs = model(inputs)
        if self.graybox is not None:
            outputs = outputs + self.graybox_outputs(inputs)
        if self.base is None:
            return outputs
        weights = torch.as_tensor(self.base["weights"], dtype=inputs.dtype, device=inputs.device)
        bias = torch.as_tensor(self.base["bias"], dtype=inputs.dtype, device=inputs.device)
        return outputs + inputs.flatten(1) @ weights + bias

    def training_arrays(
        self, windows: dict[str, np.ndarray], time_step: int
    ) -> tuple[np.ndarray, np.ndarray]:
        """With `rollout_steps` K > 1: the first window of every run of K consecutive windows,
        and as its targets, per step i = 1..K, the recorded commands (normalised) and physical
        velocities u..r of row k + i, read off the later windows' last rows."""
        steps = self.rollout_steps
        if steps == 1:
            return super().training_arrays(windows, time_step)
        t, last = windows["t"], windows["inputs"][:, -1].astype(np.float64)
        starts = np.flatnonzero(np.isclose(t[steps:] - t[:-steps], steps * self.dt))
        later = starts[:, None] + np.arange(1, steps + 1)
        velocities = self.features.inverse(last)[:, 3:9]
        future = np.concatenate([last[:, 9:], velocities], axis=1)[later]
        return self.read(windows["inputs"][starts], time_step), future.astype(np.float32)

    def loss(self, model: nn.Module, inputs: torch.Tensor, targets: torch.Tensor) -> torch.Tensor:
        """One step: MSE of the standardised changes. K steps: mean squared velocity error over a
        K-step open-loop rollout, in units of the per-step change's spread (at K = 1 the same);
        roll and pitch for the fed-back inputs advance by their Euler rates."""
        if self.rollout_steps == 1:
            return F.mse_loss(self.forward(model, inputs), targets)
        like = {"dtype": inputs.dtype, "device": inputs.device}
        mean, std = (torch.as_tensor(a, **like) for a in (self.mean, self.std))
        lo = torch.as_tensor(self.features.minimum[3:9], **like)
        span = torch.as_tensor(self.features.span[3:9], **like)
        last = inputs[:, -1]
        phi, theta = torch.atan2(last[:, 0], last[:, 2]), torch.atan2(last[:, 1], last[:, 3])
        velocity, window, total = last[:, 4:10] * span + lo, inputs, 0.0
        for i in range(self.rollout_steps):
            change = self.forward(model, window) * std + mean
            p, q, r = (velocity + 0.5 * change)[:, 3:].unbind(1)
            phi, theta = (
                phi + (p + (q * torch.sin(phi) + r * torch.cos(phi)) * torch.tan(theta)) * self.dt,
                theta + (q * torch.cos(phi) - r * torch.sin(phi)) * self.dt,
            )
            velocity = velocity + change
            total = total + F.mse_loss(velocity / std, targets[:, i, 3:] / std)
            angles = torch.stack([phi, theta], dim=1)
            row = torch.cat(
                [torch.sin(angles), torch.cos(angles), (velocity - lo) / span, targets[:, i, :3]],
                dim=1,
            )
            window = torch.cat([window[:, 1:], row[:, None]], dim=1)
        return total / self.rollout_steps
