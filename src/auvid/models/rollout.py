"""Multi-step prediction (paper Eq. 25, docs/definitions.md, "Multi-step error").

From a start row k, a predictor is rolled forward H steps with the recorded controls and its own
predicted states: the window is refilled with the predicted 9 input states (phi..r), positions
are accumulated from the predicted changes. Every start point runs at once, as a batch.

A predictor maps (windows (n, T, 12) of normalised features, current states (n, 12) in physical
units) to the normalised one-step changes (n, 12); the LSTM reads the windows, dead reckoning the
states. Errors: M^H (Eq. 25) is the mean over h = 1..H of 0.5 ||change error||^2 in normalised
units, where the change at h is predicted from fed-back inputs (at H = 1, 6 times the one-step
MSE over the same start rows); beside it the normalised state MSE and the position error (m) at H.
"""

from collections.abc import Callable

import numpy as np
import pandas as pd

from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import FEATURE_NAMES, TARGET_NAMES, state_changes, window_rows
from auvid.physics.vehicle import STATE_NAMES

Predictor = Callable[[np.ndarray, np.ndarray], np.ndarray]
# (rows k + h (n,), predicted states (n, 12) there, recorded commands (n, 3) there, the commands
# of the step before (n, 3)) -> the commands of row k + h: a rule such as a zigzag's closing the
# loop on the predicted state, in place of the recorded commands
Controls = Callable[[np.ndarray, np.ndarray, np.ndarray, np.ndarray], np.ndarray]
N_INPUT_STATES = 9  # phi..r: the states among the features


def start_rows(table: pd.DataFrame, times: np.ndarray, horizon: int) -> np.ndarray:
    """Rows k of `table` at the given window-end times whose next `horizon` rows lie in k's
    segment. Where a window would reach before the segment, `rollout` repeats the segment's
    first row, as `make_windows` does for a window's history."""
    k = np.flatnonzero(np.isin(table["t"].to_numpy(), times))
    segment = table["segment"].to_numpy()
    k = k[k + horizon < len(table)]
    return k[segment[k] == segment[k + horizon]]


def rollout(
    predict: Predictor,
    table: pd.DataFrame,
    scaler: MinMaxScaler,
    starts: np.ndarray,
    horizon: int,
    time_step: int,
    controls: Controls | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Predicted states (n, horizon + 1, 12), physical, [:, 0] the recorded start state, and the
    predicted normalised changes (n, horizon, 12); the recorded commands, or those `controls`
    sets."""
    features, targets = scaler.select(FEATURE_NAMES), scaler.select(TARGET_NAMES)
    low, span, change_span = features.minimum, features.span, targets.span  # once, not per step
    raw_features = table[list(FEATURE_NAMES)].to_numpy(dtype=float)
    rows = window_rows(table["segment"].to_numpy(), starts, time_step)
    window = features.transform(raw_features[rows])
    state = table[list(STATE_NAMES)].to_numpy(dtype=float)[starts]
    commands = raw_features[starts, N_INPUT_STATES:]
    states, changes = [state], []
    for h in range(1, horizon + 1):
        change = predict(window, state)
        state = state + change * change_span
        states.append(state)
        changes.append(change)
        recorded = raw_features[starts + h, N_INPUT_STATES:]
        commands = recorded if controls is None else controls(starts + h, state, recorded, commands)
        row = np.concatenate(
            [state[:, 3:], commands], axis=1
        )  # the states with row k + h's commands
        window = np.concatenate([window[:, 1:], ((row - low) / span)[:, None]], axis=1)
    return np.stack(states, axis=1), np.stack(changes, axis=1)


def multistep_errors(
    states: np.ndarray,
    changes: np.ndarray,
    table: pd.DataFrame,
    scaler: MinMaxScaler,
    starts: np.ndarray,
    horizons: list[int],
    present: np.ndarray | None = None,
) -> list[dict[str, float]]:
    """Per horizon H: m_h (Eq. 25), state_mse_at_h (normalised) and position_error_m at H, over
    the `present` states (the ones the log records; all when None)."""
    targets = scaler.select(TARGET_NAMES)
    recorded = table[list(STATE_NAMES)].to_numpy(dtype=float)
    steps = starts[:, None] + np.arange(states.shape[1])
    true_states = recorded[steps]
    true_changes = targets.scale_change(state_changes(recorded))[steps[:, :-1]]
    kept = slice(None) if present is None else np.asarray(present, dtype=bool)
    half_sq = 0.5 * ((changes - true_changes)[..., kept] ** 2).sum(axis=-1)  # (n, H)
    state_error = targets.scale_change(states - true_states)[..., kept]
    position = np.linalg.norm(states[:, :, :3] - true_states[:, :, :3], axis=-1)
    return [
        {
            "horizon": h,
            "m_h": float(half_sq[:, :h].mean()),
            "state_mse_at_h": float((state_error[:, h] ** 2).mean()),
            "position_error_m": float(position[:, h].mean()),
            "starts": len(starts),
        }
        for h in horizons
    ]
