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
