"""The exact rigid-body step of a craft in the horizontal plane (no roll, pitch, heave or their
rates: a surface ship) in closed form: `kinematics.pose_step`'s motion without its 3 x 3
matrices, which a whole-trial simulation of one craft pays for at every step."""

import numpy as np

from auvid.physics.kinematics import wrap_angle


def in_plane(attitude: np.ndarray, velocity: np.ndarray, rates: np.ndarray) -> bool:
    """Whether every row moves in the horizontal plane: roll, pitch, w, p and q all 0."""
    return not (attitude[:, :2].any() or velocity[:, 2].any() or rates[:, :2].any())


def plane_step(attitude: np.ndarray, velocity: np.ndarray, rates: np.ndarray, dt: float):
    """`pose_step` for rows `in_plane`: position change (n, 3) and attitude change (n, 3) under
    constant body velocities u, v and yaw rate r over dt, the turn integrated exactly."""
    psi, u, v = attitude[:, 2], velocity[:, 0], velocity[:, 1]
    angle = rates[:, 2] * dt
    small = np.abs(angle) < 1e-4  # series below: cancellation in the closed forms
    safe = np.where(small, 1.0, angle)
    along = np.where(small, 1 - angle**2 / 6, np.sin(safe) / safe)  # sin(a) / a
    across = np.where(small, angle / 2 - angle**3 / 24, (1 - np.cos(safe)) / safe)
    ahead, aside = (along * u - across * v) * dt, (across * u + along * v) * dt
    c, s = np.cos(psi), np.sin(psi)
    position = np.stack([c * ahead - s * aside, s * ahead + c * aside, np.zeros_like(u)], 1)
    return position, np.stack([np.zeros_like(u), np.zeros_like(u), wrap_angle(angle)], 1)
