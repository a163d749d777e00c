"""The gray-box's term libraries, one mechanism for every craft: a library is named groups of
regressors that compose (any of them, in order), each term a product of the craft's variables;
a craft's library is a module of its own (`fossen`: a 6-DOF underwater vehicle, docs/graybox.md;
`mmg`: a surface ship in the horizontal plane, docs/vessels.md). And what every library's
variables are made of: the actuator positions from lagged commands, roll and pitch over a step.
Numpy arrays or torch tensors alike (the hybrid trains on the gray-box through them)."""

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import torch

DOFS = ("u", "v", "w", "p", "q", "r")  # the body velocities whose changes a library models
Columns = Callable[..., dict[str, Callable[[], object]]]  # variables -> group -> its (n, k) block


@dataclass(frozen=True)
class Library:
    """Term groups (group -> the terms' names), `columns`, which maps a craft's variables
    (phi, theta, u..r (n, 8) and the actuator positions n, delta_r, delta_s (n, 3)) to a block
    (n, terms) per group, built only when asked for (a simulation calls it per step), and the
    degrees of freedom whose changes it models (a ship in the horizontal plane: u, v, r)."""

    groups: dict[str, list[str]]
    columns: Columns
    dofs: tuple[str, ...] = DOFS

    def names(self, groups: list[str]) -> list[str]:
        return [name for g in groups for name in self.groups[g]]

    def terms(self, groups: list[str], *variables, **options):
        """The regressors (n, terms) of `groups`, in that order, from the variables."""
        xp = torch if isinstance(variables[0], torch.Tensor) else np
        blocks = self.columns(*variables, **options)
        return xp.concatenate([blocks[g]() for g in groups], 1)


def lagged(commands: np.ndarray, dt: float, tau: np.ndarray) -> np.ndarray:
    """Actuator positions (n, 3) over the step after command windows (n, T, 3) under first-order
    lags of time constants `tau` (3,) s: the lag's state at the last row (started at the window's
    first command, each row's command held over the step after it), then its mean over the next
    step, when it moves towards the last command (the force acts over the whole step); tau 0:
    the command. Numpy arrays or torch tensors (the hybrid trains on the gray-box through it)."""
    if commands.shape[1] == 1:  # the lag starts at the command: it is the command
        return commands[:, -1]
    tau = np.maximum(tau, 1e-9)
    keep, rows = np.exp(-dt / tau), commands.shape[1]
    # the lag unrolled: its state at the last row is a weighted sum of the commands before it
    weights = (1 - keep) * keep ** np.arange(rows - 2, -2, -1)[:, None].clip(0)
    weights[-1] = 0.0  # the last command acts over the next step only
    weights[0] += keep ** (rows - 1)
    if isinstance(commands, torch.Tensor):
        like = {"dtype": commands.dtype, "device": commands.device}
        tau, keep, weights = (torch.as_tensor(a, **like) for a in (tau, keep, weights))
    position = (commands * weights).sum(axis=1)
    command = commands[:, -1]
    return command + (position - command) * tau / dt * (1 - keep)


def advanced(states: np.ndarray, change: np.ndarray, dt: float) -> np.ndarray:
    """phi, theta, u..r (n, 8) after one step of velocity change `change` (n, 6): roll and pitch
    by their Euler rates at the step's mean rates; numpy arrays or torch tensors."""
    xp = torch if isinstance(states, torch.Tensor) else np
    phi, theta = states[:, 0], states[:, 1]
    velocities = states[:, 2:] + change
    p, q, r = (states[:, 5:] + 0.5 * change[:, 3:]).T
    roll = phi + (p + (q * xp.sin(phi) + r * xp.cos(phi)) * xp.tan(theta)) * dt
    pitch = theta + (q * xp.cos(phi) - r * xp.sin(phi)) * dt
    return xp.concatenate([xp.stack([roll, pitch], 1), velocities], 1)
