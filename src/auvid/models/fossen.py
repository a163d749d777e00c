"""The library of a 6-DOF underwater vehicle (a Fossen-type model, docs/graybox.md): its terms
by group over roll, pitch, the body velocities and the actuator positions; the cross-flow drag
integrated along the hull; and the groups a change in service acts through."""

import numpy as np
import torch

from auvid.models.library import DOFS, Library
from auvid.models.ridge import standardised_ridge
from auvid.models.sums import step_sums

PAIRS = [(a, b) for i, a in enumerate(DOFS) for b in DOFS[i:]]
PAIR_ROWS, PAIR_COLUMNS = ([DOFS.index(pair[k]) for pair in PAIRS] for k in (0, 1))
STRIPS = 40  # of the cross-flow integral: midpoints of equal strips along the hull
# term group -> the terms' names; every name is a product of the variables `columns` computes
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


def columns(states, actuators, hull_m: list[float]) -> dict:
    """Per group, its block of terms from physical states phi, theta, u..r (n, 8) and actuator
    positions n (rev/s), delta_r, delta_s (n, 3); `hull_m`: the hull's extent along x
    (`crossflow`)."""
    xp = torch if isinstance(states, torch.Tensor) else np
    phi, theta, nu = states[:, 0], states[:, 1], states[:, 2:8]
    n, dr, ds = actuators[:, 0], actuators[:, 1], actuators[:, 2]
    u, v, u2 = nu[:, 0], nu[:, 1], nu[:, 0] * nu[:, 0]
    return {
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


FOSSEN = Library(GROUPS, columns)


def service_groups(groups: list[str]) -> list[list[int]]:
    """The library's terms (their indices) in disjoint groups that a change in service acts
    through: the propeller's (n|n|, n u), the rudder's, the stern planes', the Coriolis products
    (rigid-body mass, a payload) and the rest; groups switched off are left out."""
    names = FOSSEN.names(groups)
    chosen = [("n|n|", "n*u"), [n for n in names if "delta_r" in n]]
    chosen += [[n for n in names if "delta_s" in n], GROUPS["coriolis"]]
    rows = [[i for i, name in enumerate(names) if name in c] for c in chosen]
    rows.append([i for i in range(len(names)) if not any(i in r for r in rows)])
    return [r for r in rows if r]


def rigid_body_coriolis(groups: list[str]) -> list[np.ndarray]:
    """Per degree of freedom, weights (terms, parts) that make the library's Coriolis products
    into the parts of the rigid-body force (`RIGID_BODY`; none without the Coriolis group): a
    payload scales these and not the added mass's, which share the products."""
    names = FOSSEN.names(groups)
    weights = [np.zeros((len(names), len(RIGID_BODY[d]) * ("coriolis" in groups))) for d in DOFS]
    for d, w in zip(DOFS, weights, strict=True):
        for j, part in enumerate(RIGID_BODY[d][: w.shape[1]]):
            for name, sign in part.items():
                w[names.index(name), j] = sign
    return weights


def service_refit(family, design, alpha: float) -> tuple[np.ndarray, np.ndarray]:
    """The coefficients and intercept of a gray-box `family` of this library re-identified on a
    `design` (`graybox.Design`) of new windows (`GrayboxFamily.refit`): per degree of freedom,
    the `service_groups` scaled by (1 + s), the other degrees of freedom's modelled changes added
    with weights m and the `rigid_body_coriolis` parts with weights c, and the intercept moved,
    all fitted by the standardised ridge (penalty `alpha`) to the residual's K-step sums."""
    modelled = design.x @ family.coefficients + family.intercept
    groups, rigid = service_groups(family.groups), rigid_body_coriolis(family.groups)
    coefficients, intercept = family.coefficients.copy(), family.intercept.copy()
    for d, k in enumerate(family.sum_steps):
        others = [e for e in range(len(DOFS)) if e != d]
        parts = [design.x[:, r] @ family.coefficients[r, d] for r in groups]
        parts = np.column_stack([*parts, modelled[:, others], design.x @ rigid[d]])
        y = design.y[:, [d]] - modelled[:, [d]]
        sums = [step_sums(a, design.t, family.dt, k) for a in (parts, y)]
        weights, offset, _ = standardised_ridge(*sums, alpha)
        split = [len(groups), len(groups) + len(others)]
        factors, mixed, rigid_body = np.split(weights[:, 0], split)
        for rows, factor in zip(groups, factors, strict=True):
            coefficients[rows, d] *= 1 + factor
        coefficients[:, d] += family.coefficients[:, others] @ mixed + rigid[d] @ rigid_body
        intercept[d] += family.intercept[others] @ mixed + offset[0] / k
    return coefficients, intercept
