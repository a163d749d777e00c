"""The library of a surface ship in the horizontal plane (an MMG / Abkowitz-type model,
docs/vessels.md): its terms by group over the surge and sway speeds, the yaw rate and the
rudder angle (Yasukawa & Yoshimura 2015; Abkowitz 1964)."""

import numpy as np

from auvid.models.library import Library

GROUPS = {  # term group -> the terms' names
    "linear": ["u", "v", "r", "delta"],  # hull derivatives Y_v, N_r ..., the rudder's lift slope
    "second": ["u^2", "v^2", "r^2", "v*r", "u*v", "u*r", "delta^2"],  # X_vv, X_vr, X_rr, speed
    "cubic": ["v^3", "v^2*r", "v*r^2", "r^3"],  # the hull's nonlinear sway and yaw forces
    "rudder": ["u^2*delta", "u^2*delta^3", "u*v*delta", "u*r*delta", "u^2*delta^2"],  # inflow
    "asymmetric": ["u*|v|", "u*|r|"],  # a single screw's side-dependent flow straightening
}


def columns(inputs: np.ndarray) -> dict:
    """Per group, its block of terms from rows (m, 5) of u, v, r, delta, n."""
    u, v, r, d, _ = inputs.T
    return {
        "linear": lambda: np.stack([u, v, r, d], 1),
        "second": lambda: np.stack([u * u, v * v, r * r, v * r, u * v, u * r, d * d], 1),
        "cubic": lambda: np.stack([v**3, v * v * r, v * r * r, r**3], 1),
        "rudder": lambda: np.stack(
            [u * u * d, u * u * d**3, u * v * d, u * r * d, u * u * d * d], 1
        ),
        "asymmetric": lambda: np.stack([u * np.abs(v), u * np.abs(r)], 1),
    }


MMG = Library(GROUPS, columns)
