"""The library of a surface ship in the horizontal plane (an MMG / Abkowitz-type model,
docs/vessels.md): its terms by group over the surge and sway speeds, the yaw rate and the
rudder angle (Yasukawa & Yoshimura 2015; Abkowitz 1964)."""

import numpy as np
import torch

from auvid.models.library import Library

GROUPS = {  # term group -> the terms' names
    "linear": ["u", "v", "r", "delta"],  # hull derivatives Y_v, N_r ..., the rudder's lift slope
    "second": ["u^2", "v^2", "r^2", "v*r", "u*v", "u*r", "delta^2"],  # X_vv, X_vr, X_rr, speed
    "cubic": ["v^3", "v^2*r", "v*r^2", "r^3"],  # the hull's nonlinear sway and yaw forces
    "rudder": ["u^2*delta", "u^2*delta^3", "u*v*delta", "u*r*delta", "u^2*delta^2"],  # inflow
    "asymmetric": ["u*|v|", "u*|r|"],  # a single screw's side-dependent flow straightening
}


def columns(states, actuators) -> dict:
    """Per group, its block of terms from phi, theta, u..r (n, 8) and the actuator positions
    (n, 3): of u, v, r and the rudder angle delta."""
    xp = torch if isinstance(states, torch.Tensor) else np
    u, v, r, d = states[:, 2], states[:, 3], states[:, 7], actuators[:, 1]
    return {
        "linear": lambda: xp.stack([u, v, r, d], 1),
        "second": lambda: xp.stack([u * u, v * v, r * r, v * r, u * v, u * r, d * d], 1),
        "cubic": lambda: xp.stack([v**3, v * v * r, v * r * r, r**3], 1),
        "rudder": lambda: xp.stack(
            [u * u * d, u * u * d**3, u * v * d, u * r * d, u * u * d * d], 1
        ),
        "asymmetric": lambda: xp.stack([u * xp.abs(v), u * xp.abs(r)], 1),
    }


MMG = Library(GROUPS, columns, dofs=("u", "v", "r"))
