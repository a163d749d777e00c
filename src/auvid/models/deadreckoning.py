"""Dead reckoning (docs/definitions.md, "Dead reckoning"), the navigation baseline of Tables 5-6.

From the current attitude and body velocities, position advances by T1 [u v w] dt and attitude by
T2 [p q r] dt; velocities and rates are held. One step: that increment is the predicted change
(zero for velocities and rates). Many steps: the same propagation from the start state, never
re-measured (a `rollout` predictor that reads only the state it is given).
"""

import numpy as np

from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import TARGET_NAMES
from auvid.models.rollout import Predictor
from auvid.physics.kinematics import body_to_ned, euler_rate_matrix

TITLE, STYLE = "DR", ["tab:green", ":"]  # its row in the report's tables, its line in figures


def dr_change(states: np.ndarray, dt: float) -> np.ndarray:
    """Physical one-step change (n, 12) of states (n, 12) in the order x..r."""
    phi, theta, psi = states[:, 3], states[:, 4], states[:, 5]
    change = np.zeros_like(states)
    change[:, :3] = np.einsum("nij,nj->ni", body_to_ned(phi, theta, psi), states[:, 6:9]) * dt
    change[:, 3:6] = np.einsum("nij,nj->ni", euler_rate_matrix(phi, theta), states[:, 9:12]) * dt
    return change


def dr_predictor(scaler: MinMaxScaler, dt: float) -> Predictor:
    """Dead reckoning as a rollout predictor: normalised changes from the current state."""
    targets = scaler.select(TARGET_NAMES)
    return lambda windows, states: targets.scale_change(dr_change(states, dt))
