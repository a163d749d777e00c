"""Rigid-body kinematics of the paper's Eq. 2-5, shared by the simulator and dead reckoning.

Every function accepts scalars or equally shaped arrays (leading axes are batch axes), so the same
code rotates one state inside the integrator and a whole trajectory in a navigation baseline.
"""

import numpy as np


def body_to_ned(phi, theta, psi) -> np.ndarray:
    """T1 (Eq. 2): takes body velocities [u v w] to NED position rates; shape (..., 3, 3)."""
    cf, sf = np.cos(phi), np.sin(phi)
    ct, st = np.cos(theta), np.sin(theta)
    cp, sp = np.cos(psi), np.sin(psi)
    rows = [
        [cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf],
        [sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf],
        [-st, ct * sf, ct * cf],
    ]
    return _matrix(rows)


def euler_rate_matrix(phi, theta) -> np.ndarray:
    """T2 (Eq. 4): takes body rates [p q r] to Euler-angle rates. Singular at |theta| = 90 deg."""
    cf, sf = np.cos(phi), np.sin(phi)
    ct, tt = np.cos(theta), np.tan(theta)
    rows = [[1.0, sf * tt, cf * tt], [0.0, cf, -sf], [0.0, sf / ct, cf / ct]]
    return _matrix(rows)


def _matrix(rows: list[list]) -> np.ndarray:
    if np.ndim(rows[0][1]) == 0:  # one attitude: the integrator's hot path
        return np.array(rows, dtype=float)
    entries = np.broadcast_arrays(*[np.asarray(e, dtype=float) for row in rows for e in row])
    return np.stack(entries, axis=-1).reshape(entries[0].shape + (3, 3))


def wrap_angle(angle):
    """Wrap to [-pi, pi): used on heading *differences*, never on the stored heading."""
    return (np.asarray(angle) + np.pi) % (2 * np.pi) - np.pi


def euler_from_matrix(rotation: np.ndarray) -> np.ndarray:
    """(phi, theta, psi) (..., 3) of body-to-NED rotations (..., 3, 3), the inverse of T1."""
    phi = np.arctan2(rotation[..., 2, 1], rotation[..., 2, 2])
    theta = -np.arcsin(np.clip(rotation[..., 2, 0], -1.0, 1.0))
    psi = np.arctan2(rotation[..., 1, 0], rotation[..., 0, 0])
    return np.stack([phi, theta, psi], axis=-1)


def pose_step(attitude: np.ndarray, velocity: np.ndarray, rates: np.ndarray, dt: float):
    """Position change (NED) and attitude change over dt under constant body velocities [u v w]
    and rates [p q r], all (n, 3): the exact rigid-body motion (the SE(3) exponential), so a
    straight run and a steady turn or helix are reproduced to rounding. The heading change is
    wrapped; add it to an unwrapped heading."""
    rotation = body_to_ned(attitude[:, 0], attitude[:, 1], attitude[:, 2])
    angle = rates * dt
    theta = np.linalg.norm(angle, axis=1)[:, None, None]
    skew = np.zeros(angle.shape + (3,))
    skew[:, 0, 1], skew[:, 0, 2], skew[:, 1, 2] = -angle[:, 2], angle[:, 1], -angle[:, 0]
    skew -= skew.transpose(0, 2, 1)
    skew2 = skew @ skew
    small = theta < 1e-4  # series below: cancellation in the closed forms
    t2 = np.where(small, 1.0, theta) ** 2
    a = np.where(small, 1 - theta**2 / 6, np.sin(theta) / np.sqrt(t2))
    b = np.where(small, 0.5 - theta**2 / 24, (1 - np.cos(theta)) / t2)
    c = np.where(small, 1 / 6 - theta**2 / 120, (theta - np.sin(theta)) / (t2 * np.sqrt(t2)))
    eye = np.eye(3)
    turn = eye + a * skew + b * skew2  # exp of the rotation over the step
    advance = eye + b * skew + c * skew2  # integrates the velocity along the turning frame
    position = np.einsum("nij,nj->ni", rotation @ advance, velocity * dt)
    new = euler_from_matrix(rotation @ turn)
    return position, wrap_angle(new - attitude)
