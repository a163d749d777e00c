"""The equations of motion of `VehicleModel` for many states at once: the same forces, term by
term, on arrays (m,) per component, so that the true model can be rolled out from every start
point of a log together (the evaluate stage's physical limit). `VehicleModel.derivatives` stays
the simulator's scalar hot path; tests/unit/test_vehicle.py holds the two equal."""

import numpy as np

from auvid.physics.kinematics import body_to_ned, euler_rate_matrix
from auvid.physics.vehicle import VehicleModel, _cross


def coriolis_force(model: VehicleModel, nu: np.ndarray) -> np.ndarray:
    """C(nu) nu (6, m) of body velocities nu (6, m), as `VehicleModel.coriolis_force`."""
    m, rg = model.c.mass_kg, model.c.cg_m
    v1, w = list(nu[:3]), list(nu[3:])
    a1 = [m * (a + b) for a, b in zip(v1, _cross(w, rg), strict=True)]
    i_w = list(model.inertia_origin @ nu[3:])
    a2 = [m * a + b for a, b in zip(_cross(rg, v1), i_w, strict=True)]
    added = model.added_mass
    u, v, ww, p, q, r = nu
    lin = _cross(w, a1)
    rot = [a + b for a, b in zip(_cross(v1, a1), _cross(w, a2), strict=True)]
    rot_added = _cross(w, [added[3] * p, added[4] * q, added[5] * r])
    return np.stack(
        [
            lin[0],
            lin[1] - p * added[2] * ww,
            lin[2] + p * added[1] * v,
            rot[0] + (added[2] - added[1]) * v * ww + rot_added[0],
            rot[1] + rot_added[1],
            rot[2] + rot_added[2],
        ]
    )


def forces(model: VehicleModel, nu: np.ndarray, eta: np.ndarray, act: np.ndarray) -> np.ndarray:
    """External generalised forces (6, m), as `VehicleModel.forces`."""
    c, rho = model.c, model.c.rho_kgm3
    u, v, w, p, q, r = nu
    n_rpm, delta_r, delta_s = act
    speed = np.sqrt(u * u + v * v + w * w)
    tau = -model.linear_damping[:, None] * nu
    tau[:2] *= np.exp(-3 * speed)
    tau[0] -= 0.5 * rho * c.cd_axial * c.frontal_area_m2 * u * np.abs(u)
    u_xz2 = u * u + w * w
    alpha = np.arctan2(w, u)
    lift = np.where(u_xz2 > 0, 0.5 * rho * u_xz2 * model.lift_area * model.cl_alpha * alpha, 0.0)
    tau[0] += np.sin(alpha) * lift
    tau[2] -= np.cos(alpha) * lift
    v_loc = v + model.strip_x[:, None] * r
    w_loc = w - model.strip_x[:, None] * q
    dy = -model.strip_coeff * np.abs(v_loc) * v_loc
    dz = -model.strip_coeff * np.abs(w_loc) * w_loc
    tau[1] += dy.sum(axis=0)
    tau[2] += dz.sum(axis=0)
    tau[4] -= model.strip_x @ dz
    tau[5] += model.strip_x @ dy
    q_rudder = 0.5 * rho * (u * u + v * v) * c.fin_area_m2
    q_stern = 0.5 * rho * (u * u + w * w) * c.fin_area_m2
    y_rudder = -q_rudder * c.cl_delta_rudder * delta_r
    z_stern = -q_stern * c.cl_delta_stern * delta_s
    tau[0] += y_rudder * delta_r + z_stern * delta_s
    tau[1] += y_rudder
    tau[2] += z_stern
    tau[4] -= c.x_fin_m * z_stern
    tau[5] += c.x_fin_m * y_rudder
    n_rps = n_rpm / 60.0
    running = n_rps > 0
    d = c.prop_diameter_m
    j = np.clip(u * (1 - c.wake_fraction) / np.where(running, n_rps * d, 1.0), 0.0, 1.0)
    k_t = c.k_t[0] + c.k_t[1] * j + c.k_t[2] * j * j
    tau[0] += np.where(running, (1 - c.thrust_deduction) * rho * n_rps**2 * d**4 * k_t, 0.0)
    phi, theta = eta[3], eta[4]
    tau[3] -= model.righting_nm * np.cos(theta) * np.sin(phi)
    tau[4] -= model.righting_nm * np.sin(theta)
    return tau


def derivatives(model: VehicleModel, states: np.ndarray, commands: np.ndarray) -> np.ndarray:
    """Time derivatives (m, 15) of 15-number states (m, 15) under held, saturated commands (m, 3),
    as `VehicleModel.derivatives` row by row."""
    eta, nu, act = states[:, :6].T, states[:, 6:12].T, states[:, 12:].T
    out = np.empty_like(states)
    rotation = body_to_ned(eta[3], eta[4], eta[5])
    out[:, :3] = np.einsum("nij,nj->ni", rotation, states[:, 6:9])
    out[:, 3:6] = np.einsum("nij,nj->ni", euler_rate_matrix(eta[3], eta[4]), states[:, 9:12])
    out[:, 6:12] = (model.mass_inv @ (forces(model, nu, eta, act) - coriolis_force(model, nu))).T
    out[:, 12:] = (commands - states[:, 12:]) / model.actuator_lags
    return out
