"""The gray-box family's library: the terms of a Fossen-type model of the vehicle by group
(docs/graybox.md), the actuator positions from lagged commands, and roll and pitch over a step;
numpy arrays or torch tensors alike (the hybrid trains on the gray-box through them)."""

import numpy as np
import torch

DOFS = ("u", "v", "w", "p", "q", "r")
PAIRS = [(a, b) for i, a in enumerate(DOFS) for b in DOFS[i:]]
PAIR_ROWS, PAIR_COLUMNS = ([DOFS.index(pair[k]) for pair in PAIRS] for k in (0, 1))
STRIPS = 40  # of the cross-flow integral: midpoints of equal strips along the hull
# term group -> the terms' names; every name is a product of the variables `terms` computes
GROUPS = {
    "linear": list(DOFS),  # linear damping, and the linear part of every force
    "coriolis": [f"{a}*{b}" for a, b in PAIRS],  # rigid-body and added-mass Coriolis products
    "quadratic": [f"|{a}|{a}" for a in DOFS],  # quadratic damping
    "crossflow": [  # cross-flow drag integrated along the hull, at its stations x
        "int|v+xr|(v+xr)",
        "int x|v+xr|(v+xr)",
        "int|w-xq|(w-xq)",
        "int x|w-xq|(w-xq)",
    ],
    "restoring": ["sin(theta)", "cos(theta)sin(phi)", "cos(theta)cos(phi)"],  # weight, buoyancy
    "thrust": ["n|n|", "n*u", "u|u|"],  # K_T(J) rho n^2 D^4 with J = u (1 - w) / (n D)
    "fins": ["u^2*delta_r", "u^2*delta_s", "u^2*delta_r^2", "u^2*delta_s^2", "v*u*delta_r"],
}
# per degree of freedom, the parts of the rigid-body Coriolis force C_RB(nu) nu of a body whose
# centre of gravity lies below the origin: m (omega x v) in fixed ratios, and the CG's own terms
RIGID_BODY = {
    "u": [{"w*q": 1, "v*r": -1}, {"p*r": 1}],
    "v": [{"u*r": 1, "w*p": -1}, {"q*r": 1}],
    "w": [{"v*p": 1, "u*q": -1}, {"p*p": 1, "q*q": 1}],
    "p": [{"w*p": 1, "u*r": -1}, {"q*r": 1}],
    "q": [{"w*q": 1, "v*r": -1}, {"p*r": 1}],
    "r": [{"p*q": 1}],
}


def lagged(commands: np.ndarray, dt: float, tau: np.ndarray) -> np.ndarray:
    """Actuator positions (n, 3) over the step after command windows (n, T, 3) under first-order
    lags of time constants `tau` (3,) s: the lag's state at the last row (started at the window's
    first command, each row's command held over the step after it), then its mean over the next
    step, when it moves towards the last command (the force acts over the whole step); tau 0:
    the command. Numpy arrays or torch tensors (the hybrid trains on the gray-box through it)."""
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


def crossflow(nu: np.ndarray, hull_m: list[float]) -> np.ndarray:
    """The cross-flow integrals (n, 4) over the hull's stations x from hull_m[0] (aft) to
    hull_m[1] (fore), m along the body x axis: of the local sway flow v + x r, |.|(.) and x |.|(.)
    (sway force, yaw moment), and the same of the local heave flow w - x q (heave, pitch)."""
    xp = torch if isinstance(nu, torch.Tensor) else np
    aft, fore = hull_m
    dx = (fore - aft) / STRIPS
    x = aft + (np.arange(STRIPS) + 0.5) * dx
    if xp is torch:
        x = torch.as_tensor(x, dtype=nu.dtype, device=nu.device)
    sway = nu[:, 1:2] + nu[:, 5:6] * x
    heave = nu[:, 2:3] - nu[:, 4:5] * x
    parts = [xp.abs(f) * f * dx for f in (sway, heave)]
    return xp.stack([a for f in parts for a in (f.sum(1), (f * x).sum(1))], 1)


def terms(
    states: np.ndarray, actuators: np.ndarray, groups: list[str], hull_m: list[float]
) -> np.ndarray:
    """The library's regressors (n, terms) from physical states phi, theta, u..r (n, 8) and
    actuator positions n (rev/s), delta_r, delta_s (n, 3), in the order of `term_names`; numpy
    arrays or torch tensors. `hull_m`: the hull's extent along x (`crossflow`). Whole groups at
    once: the hybrid's training evaluates them at every step of its rollouts."""
    xp = torch if isinstance(states, torch.Tensor) else np
    phi, theta, nu = states[:, 0], states[:, 1], states[:, 2:8]
    n, dr, ds = actuators[:, 0], actuators[:, 1], actuators[:, 2]
    u, v, u2 = nu[:, 0], nu[:, 1], nu[:, 0] * nu[:, 0]
    columns = {
        "linear": lambda: nu,
        "coriolis": lambda: nu[:, PAIR_ROWS] * nu[:, PAIR_COLUMNS],
        "quadratic": lambda: xp.abs(nu) * nu,
        "crossflow": lambda: crossflow(nu, hull_m),
        "restoring": lambda: xp.stack(
            [xp.sin(theta), xp.cos(theta) * xp.sin(phi), xp.cos(theta) * xp.cos(phi)], 1
        ),
        "thrust": lambda: xp.stack([n * xp.abs(n), n * u, u * xp.abs(u)], 1),
        "fins": lambda: xp.stack([u2 * dr, u2 * ds, u2 * dr * dr, u2 * ds * ds, v * u * dr], 1),
    }
    return xp.concatenate([columns[g]() for g in groups], 1)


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


def term_names(groups: list[str]) -> list[str]:
    return [name for g in groups for name in GROUPS[g]]


def service_groups(groups: list[str]) -> list[list[int]]:
    """The library's terms (their indices) in disjoint groups that a change in service acts
    through: the propeller's (n|n|, n u), the rudder's, the stern planes', the Coriolis products
    (rigid-body mass, a payload) and the rest; groups switched off are left out."""
    names = term_names(groups)
    chosen = [("n|n|", "n*u"), [n for n in names if "delta_r" in n]]
    chosen += [[n for n in names if "delta_s" in n], GROUPS["coriolis"]]
    rows = [[i for i, name in enumerate(names) if name in c] for c in chosen]
    rows.append([i for i in range(len(names)) if not any(i in r for r in rows)])
    return [r for r in rows if r]


def rigid_body_coriolis(groups: list[str]) -> list[np.ndarray]:
    """Per degree of freedom, weights (terms, parts) that make the library's Coriolis products
    into the parts of the rigid-body force (`RIGID_BODY`; none without the Coriolis group): a
    payload scales these and not the added mass's, which share the products."""
    names = term_names(groups)
    weights = [np.zeros((len(names), len(RIGID_BODY[d]) * ("coriolis" in groups))) for d in DOFS]
    for d, w in zip(DOFS, weights, strict=True):
        for j, part in enumerate(RIGID_BODY[d][: w.shape[1]]):
            for name, sign in part.items():
                w[names.index(name), j] = sign
    return weights
