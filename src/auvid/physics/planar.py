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
    along = np.sinc(angle / np.pi)  # sin(a) / a, and (1 - cos a) / a below, without cancellation
    across = 0.5 * angle * np.sinc(angle / (2 * np.pi)) ** 2
    ahead, aside = (along * u - across * v) * dt, (across * u + along * v) * dt
    c, s = np.cos(psi), np.sin(psi)
    position, turn = np.zeros_like(velocity), np.zeros_like(attitude)
    position[:, 0], position[:, 1] = c * ahead - s * aside, s * ahead + c * aside
    turn[:, 2] = wrap_angle(angle)
    return position, turn
