"""The physical limit on a simulated log: the simulator's own vehicle model (the truth's
equations, coefficients and integrator), started from the recorded state and driven by the
recorded commands. What it misses is what no identified model can recover: the noise of the
state it starts from, and the actuator positions, which the log does not record; they follow
from the recorded commands through the model's own first-order lags, run over the log from its
first row (or the segment's). Every method's multi-step error is shown as a multiple of it."""

import numpy as np
import pandas as pd

from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import TARGET_NAMES, state_changes
from auvid.evaluation.wholerun import longest_run, run_frame, run_path, run_rows
from auvid.models.rollout import multistep_errors
from auvid.physics.batch import derivatives
from auvid.physics.simulation import rk4_step
from auvid.physics.vehicle import CONTROL_NAMES, STATE_NAMES, VehicleModel


def actuator_positions(
    model: VehicleModel, commands: np.ndarray, segment: np.ndarray, dt: float, substeps: int
) -> np.ndarray:
    """The actuators (N, 3) at every row under the (saturated) commands (N, 3): each segment
    starts at its first command, then every command is held over its sample, as the simulator
    holds it."""
    positions = np.empty_like(commands)
    position = commands[0].copy()
    for k, command in enumerate(commands):
        if k == 0 or segment[k] != segment[k - 1]:
            position = command.copy()
        positions[k] = position
        for _ in range(substeps):
            position = rk4_step(
                lambda a, c: (c - a) / model.actuator_lags, position, command, dt / substeps
            )
    return positions


def limit_rollout(
    table: pd.DataFrame,
    scaler: MinMaxScaler,
    starts: np.ndarray,
    horizon: int,
    dt: float,
    substeps: int,
) -> tuple[np.ndarray, np.ndarray]:
    """The true model's states (n, horizon + 1, 12) from the recorded states at `starts`, and
    its normalised changes (n, horizon, 12), as `rollout` returns them for a predictor."""
    model = VehicleModel()
    commands = model.saturate(table[list(CONTROL_NAMES)].to_numpy(dtype=float))
    recorded = table[list(STATE_NAMES)].to_numpy(dtype=float)
    actuators = actuator_positions(model, commands, table["segment"].to_numpy(), dt, substeps)
    state = np.hstack([recorded[starts], actuators[starts]])
    path = [state[:, :12]]
    for h in range(horizon):
        held = commands[starts + h]
        for _ in range(substeps):
            state = rk4_step(lambda s, c: derivatives(model, s, c), state, held, dt / substeps)
        path.append(state[:, :12])
    states = np.stack(path, axis=1)
    changes = np.stack([state_changes(s) for s in states])
    return states, scaler.select(TARGET_NAMES).scale_change(changes)


def limit_rows(
    tables: dict[str, pd.DataFrame],
    truths: dict[str, pd.DataFrame],
    starts: dict[str, np.ndarray],
    scaler: MinMaxScaler,
    horizons: list[int],
    dt: float,
    substeps: int,
) -> tuple[list[dict], dict[str, np.ndarray]]:
    """multistep.csv's rows of the limit (method `limit`) per split and target, from the same
    start points as every method's, and its rolled-out states per split."""
    rows, paths = [], {}
    for split, table in tables.items():
        states, changes = limit_rollout(table, scaler, starts[split], max(horizons), dt, substeps)
        paths[split] = states
        for target, reference in (("recorded", table), ("truth", truths[split])):
            for row in multistep_errors(
                states, changes, reference, scaler, starts[split], horizons
            ):
                rows.append({"method": "limit", "split": split, "target": target, **row})
    return rows, paths


def limit_run(
    test: pd.DataFrame,
    truth: pd.DataFrame,
    window_t: np.ndarray,
    scaler: MinMaxScaler,
    dt: float,
    substeps: int,
) -> tuple[list[dict], pd.DataFrame]:
    """The limit's whole run of the test log (`wholerun.longest_run`): whole_run.csv's rows
    (against the recorded states and the truth) and its path."""
    start, steps = longest_run(test, window_t)
    states, _ = limit_rollout(test, scaler, np.array([start]), steps, dt, substeps)
    run = run_frame(states[0], test, start)
    return run_rows("limit", run, {"recorded": test, "truth": truth}), run_path("limit", run)
