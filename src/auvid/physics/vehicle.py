"""The Sailfish-210-like torpedo AUV of docs/vehicle.md: coefficients and 6-DOF equations of motion.

    M nu_dot + C(nu) nu + D(nu) nu + g(eta) = tau_prop + tau_fins + tau_hull_lift + tau_crossflow

about the centre of buoyancy (the body origin), M = M_RB + M_A, C = C_RB + C_A (Fossen 2021).
The simulated state is 15 numbers: the 12 vehicle states in the paper's order
(x y z phi theta psi u v w p q r) followed by the actuator positions (n rpm, delta_r, delta_s),
which lag behind the commands.
"""

import math
from dataclasses import dataclass

import numpy as np

from auvid.physics.kinematics import body_to_ned, euler_rate_matrix

STATE_NAMES = ("x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r")
CONTROL_NAMES = ("n", "delta_r", "delta_s")
STATE_GROUPS = {  # kinds of state, each measured by its own sensor
    "position": ("x", "y", "z"),
    "attitude": ("phi", "theta", "psi"),
    "linear_velocity": ("u", "v", "w"),
    "angular_velocity": ("p", "q", "r"),
}


@dataclass(frozen=True)
class Sailfish:
    """Default coefficients, SI units (docs/vehicle.md, "Default coefficients")."""

    length_m: float = 2.2
    diameter_m: float = 0.21
    mass_kg: float = 73.0
    inertia_cg_kgm2: tuple[float, float, float] = (0.4, 24.5, 24.5)  # Ix, Iy, Iz about the CG
    cg_m: tuple[float, float, float] = (0.0, 0.0, 0.02)  # CG relative to the CB (body origin)
    rho_kgm3: float = 1026.0
    gravity_ms2: float = 9.81
    lamb_k: tuple[float, float, float] = (0.0193, 0.9629, 0.8913)  # k1, k2, k' (prolate spheroid)
    roll_added_inertia_factor: float = 0.3  # added roll inertia = factor * Ix
    t_surge_s: float = 25.0  # linear-damping time constants
    t_sway_s: float = 25.0
    t_heave_s: float = 25.0
    t_yaw_s: float = 1.74
    zeta_roll: float = 0.3
    zeta_pitch: float = 0.8
    cd_axial: float = 0.52  # frontal drag coefficient, on the frontal area pi D^2 / 4
    cd_crossflow_2d: float = 1.2  # 2-D cross-flow drag coefficient of a hull strip
    crossflow_strips: int = 20
    fin_area_m2: float = 0.025  # one surface (a pair of fins)
    x_fin_m: float = -1.1  # fin arm, behind the CB
    cl_delta_rudder: float = 0.5  # per rad
    cl_delta_stern: float = 0.7  # per rad
    prop_diameter_m: float = 0.15
    thrust_deduction: float = 0.10
    wake_fraction: float = 0.056
    k_t: tuple[float, float, float] = (0.4592, -0.3600, -0.0899)  # K_T(J) = k0 + k1 J + k2 J^2
    n_max_rpm: float = 1500.0
    delta_max_rad: float = math.radians(15.0)
    t_delta_s: float = 0.1  # fin servo lag
    t_n_s: float = 1.0  # propeller speed lag

    @property
    def weight_n(self) -> float:
        return self.mass_kg * self.gravity_ms2

    @property
    def frontal_area_m2(self) -> float:
        return math.pi * self.diameter_m**2 / 4


def _skew(a: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def _cross(a, b) -> tuple[float, float, float]:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


class VehicleModel:
    """Equations of motion for one coefficient set; matrices that do not depend on the state are
    built once here so that `derivatives` (called four times per RK4 step) stays cheap."""

    def __init__(self, c: Sailfish = Sailfish()):
        self.c = c
        m, rg = c.mass_kg, np.array(c.cg_m)
        S = _skew(rg)
        self.inertia_origin = np.diag(c.inertia_cg_kgm2) - m * S @ S  # parallel-axis theorem
        self.m_rb = np.block([[m * np.eye(3), -m * S], [m * S, self.inertia_origin]])
        k1, k2, kp = c.lamb_k
        ix, iy, iz = c.inertia_cg_kgm2
        self.added_mass = np.array(
            [k1 * m, k2 * m, k2 * m, c.roll_added_inertia_factor * ix, kp * iy, kp * iz]
        )
        self.mass = self.m_rb + np.diag(self.added_mass)
        self.mass_inv = np.linalg.inv(self.mass)
        # Linear damping: translation by time constants, roll and pitch from the righting frequency.
        righting = c.weight_n * rg[2]  # W * BG, N m
        w_roll = math.sqrt(righting / self.mass[3, 3])
        w_pitch = math.sqrt(righting / self.mass[4, 4])
        self.linear_damping = np.array(
            [
                self.mass[0, 0] / c.t_surge_s,
                self.mass[1, 1] / c.t_sway_s,
                self.mass[2, 2] / c.t_heave_s,
                2 * c.zeta_roll * w_roll * self.mass[3, 3],
                2 * c.zeta_pitch * w_pitch * self.mass[4, 4],
                self.mass[5, 5] / c.t_yaw_s,
            ]
        )
        self.righting_nm = righting
        # Hull lift: a low-aspect-ratio wing of planform S = 0.7 L D.
        self.lift_area = 0.7 * c.length_m * c.diameter_m
        ar = c.diameter_m**2 / self.lift_area
        self.cl_alpha = math.pi * ar / (1 + math.sqrt(1 + (ar / 2) ** 2))
        # Cross-flow strips: Fossen's sum over n + 1 stations from tail to nose at spacing L / n
        # (the validation targets of docs/vehicle.md were measured with it).
        dx = c.length_m / c.crossflow_strips
        self.strip_x = np.linspace(-c.length_m / 2, c.length_m / 2, c.crossflow_strips + 1)
        self.strip_coeff = 0.5 * c.rho_kgm3 * c.diameter_m * c.cd_crossflow_2d * dx
        self.actuator_lags = np.array([c.t_n_s, c.t_delta_s, c.t_delta_s])

    def kinetic_energy(self, nu: np.ndarray) -> np.ndarray:
        """0.5 nu^T M nu for one or many body-velocity vectors (..., 6)."""
        return 0.5 * np.einsum("...i,ij,...j->...", nu, self.mass, nu)

    def coriolis_force(self, nu: list[float]) -> np.ndarray:
        """C(nu) nu: rigid body (Kirchhoff form) plus added mass with the Munk-moment couplings
        between surge and heave/sway and pitch/yaw removed (docs/vehicle.md)."""
        m, rg = self.c.mass_kg, self.c.cg_m
        v1, w = nu[:3], nu[3:]
        a1 = [m * (a + b) for a, b in zip(v1, _cross(w, rg), strict=True)]
        i_w = (self.inertia_origin @ w).tolist()
        a2 = [m * a + b for a, b in zip(_cross(rg, v1), i_w, strict=True)]
        A = self.added_mass.tolist()
        u, v, ww, p, q, r = nu
        lin = _cross(w, a1)
        rot = [a + b for a, b in zip(_cross(v1, a1), _cross(w, a2), strict=True)]
        rot_added = _cross(w, [A[3] * p, A[4] * q, A[5] * r])
        return np.array(
            [
                lin[0],
                lin[1] - p * A[2] * ww,
                lin[2] + p * A[1] * v,
                rot[0] + (A[2] - A[1]) * v * ww + rot_added[0],
                rot[1] + rot_added[1],
                rot[2] + rot_added[2],
            ]
        )

    def forces(self, nu: list[float], eta: list[float], actuators: list[float]) -> np.ndarray:
        """External generalised forces (everything but the inertial and Coriolis terms)."""
        c = self.c
        rho = c.rho_kgm3
        u, v, w, p, q, r = nu
        n_rpm, delta_r, delta_s = actuators
        speed = math.sqrt(u * u + v * v + w * w)
        tau = -self.linear_damping * np.array(nu)
        tau[:2] *= math.exp(-3 * speed)  # quadratic drag takes over at speed
        tau[0] -= 0.5 * rho * c.cd_axial * c.frontal_area_m2 * u * abs(u)
        # Hull lift in the x-z plane, acting perpendicular to the flow (it does no work).
        u_xz2 = u * u + w * w
        if u_xz2 > 0:
            alpha = math.atan2(w, u)
            lift = 0.5 * rho * u_xz2 * self.lift_area * self.cl_alpha * alpha
            tau[0] += math.sin(alpha) * lift
            tau[2] -= math.cos(alpha) * lift
        # Cross-flow drag, strip theory in sway/yaw and heave/pitch.
        v_loc = v + self.strip_x * r
        w_loc = w - self.strip_x * q
        dy = -self.strip_coeff * np.abs(v_loc) * v_loc
        dz = -self.strip_coeff * np.abs(w_loc) * w_loc
        tau[1] += dy.sum()
        tau[2] += dz.sum()
        tau[4] -= float(self.strip_x @ dz)
        tau[5] += float(self.strip_x @ dy)
        # Fins (Eq. 12): lift proportional to deflection, plus induced drag.
        q_rudder = 0.5 * rho * (u * u + v * v) * c.fin_area_m2
        q_stern = 0.5 * rho * (u * u + w * w) * c.fin_area_m2
        y_rudder = -q_rudder * c.cl_delta_rudder * delta_r
        z_stern = -q_stern * c.cl_delta_stern * delta_s
        tau[0] += y_rudder * delta_r + z_stern * delta_s  # induced drag -q A CL_delta delta^2
        tau[1] += y_rudder
        tau[2] += z_stern
        tau[4] -= c.x_fin_m * z_stern
        tau[5] += c.x_fin_m * y_rudder
        # Propeller (Eq. 9-10), n in rev/s.
        n_rps = n_rpm / 60.0
        if n_rps > 0:
            d = c.prop_diameter_m
            j = min(max(u * (1 - c.wake_fraction) / (n_rps * d), 0.0), 1.0)
            k_t = c.k_t[0] + c.k_t[1] * j + c.k_t[2] * j * j
            tau[0] += (1 - c.thrust_deduction) * rho * n_rps**2 * d**4 * k_t
        # Restoring (Eq. 7 with W = B): only the righting moments of the low CG.
        phi, theta = eta[3], eta[4]
        tau[3] -= self.righting_nm * math.cos(theta) * math.sin(phi)
        tau[4] -= self.righting_nm * math.sin(theta)
        return tau

    def saturate(self, command: np.ndarray) -> np.ndarray:
        """The command the actuators can follow: rpm in [0, n_max], fins within +-delta_max."""
        c = self.c
        return np.clip(
            command,
            [0.0, -c.delta_max_rad, -c.delta_max_rad],
            [c.n_max_rpm, c.delta_max_rad, c.delta_max_rad],
        )

    def derivatives(self, state: np.ndarray, command: np.ndarray) -> np.ndarray:
        """Time derivative of the 15-number state under a held, already saturated command
        (n, delta_r, delta_s); the actuators follow it with first-order lags."""
        values = state.tolist()  # Python floats: far cheaper than numpy scalars in this hot path
        eta, nu, act = values[:6], values[6:12], values[12:]
        phi, theta, psi = eta[3:6]
        out = np.empty(15)
        out[:3] = body_to_ned(phi, theta, psi) @ state[6:9]
        out[3:6] = euler_rate_matrix(phi, theta) @ state[9:12]
        out[6:12] = self.mass_inv @ (self.forces(nu, eta, act) - self.coriolis_force(nu))
        out[12:] = (command - state[12:]) / self.actuator_lags
        return out
