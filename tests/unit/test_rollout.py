"""Multi-step rollouts (Eq. 25) and dead reckoning on trajectories with known answers."""

import math

import numpy as np
import pytest
from helpers import DT, prepared, turning_run

from auvid.data.windowing import TARGET_NAMES, make_windows, state_changes
from auvid.models.deadreckoning import dr_predictor
from auvid.models.rollout import multistep_errors, rollout, start_rows
from auvid.physics.vehicle import CONTROL_NAMES, STATE_NAMES


def test_an_oracle_rollout_reproduces_the_trajectory():
    table, scaler = turning_run()
    starts = start_rows(table, table["t"].to_numpy(), 50)
    true = scaler.select(TARGET_NAMES).scale_change(
        state_changes(table[list(STATE_NAMES)].to_numpy())
    )
    h = {"step": 0}

    def oracle(windows, states):  # knows the recorded change of every start at step h
        change = true[starts + h["step"]]
        h["step"] += 1
        return change

    states, changes = rollout(oracle, table, scaler, starts, 50, 10)
    recorded = table[list(STATE_NAMES)].to_numpy()[starts[:, None] + np.arange(51)]
    np.testing.assert_allclose(states, recorded, atol=1e-9)
    errors = multistep_errors(states, changes, table, scaler, starts, [1, 10, 50])
    assert all(e["m_h"] < 1e-20 and e["position_error_m"] < 1e-9 for e in errors)


def test_a_rollout_reads_the_windows_the_window_stage_cuts_history_included():
    table, scaler = turning_run()
    windows = make_windows(table, scaler, 20, history=40)
    starts = start_rows(table, windows["t"], 5)
    seen = []

    def record(window, states):
        seen.append(window)
        return np.zeros((len(window), 12))

    rollout(record, table, scaler, starts, 1, 60)
    np.testing.assert_allclose(seen[0], windows["inputs"][: len(starts)], atol=1e-6)


def test_horizon_one_is_the_one_step_error():
    table, scaler = turning_run()
    starts = start_rows(table, table["t"].to_numpy(), 1)
    rng = np.random.default_rng(0)
    weights = rng.normal(size=(12, 12)) * 1e-3

    def linear(windows, states):
        return windows[:, -1] @ weights

    states, changes = rollout(linear, table, scaler, starts, 1, 10)
    windows = scaler.select(STATE_NAMES[3:] + CONTROL_NAMES).transform(
        table[list(STATE_NAMES[3:] + CONTROL_NAMES)].to_numpy()
    )[starts]
    targets = scaler.select(TARGET_NAMES).scale_change(
        state_changes(table[list(STATE_NAMES)].to_numpy())
    )[starts]
    one_step_mse = np.mean((windows @ weights - targets) ** 2)
    (error,) = multistep_errors(states, changes, table, scaler, starts, [1])
    assert error["state_mse_at_h"] == pytest.approx(one_step_mse, rel=1e-9)
    assert error["m_h"] == pytest.approx(0.5 * 12 * one_step_mse, rel=1e-9)


def test_dead_reckoning_is_exact_on_a_constant_velocity_straight_run():
    n = 300
    states = np.zeros((n, 15))
    states[:, 2], states[:, 6], states[:, 8] = 50.0, 1.5, 0.1  # surge and a slow sink
    states[:, 4] = 0.05  # a constant pitch, to exercise T1
    velocity_ned = np.array(
        [
            math.cos(0.05) * 1.5 + math.sin(0.05) * 0.1,
            0.0,
            -math.sin(0.05) * 1.5 + math.cos(0.05) * 0.1,
        ]
    )
    states[:, :3] = np.array([0.0, 0.0, 50.0]) + np.arange(n)[:, None] * DT * velocity_ned
    table, scaler = prepared(states, np.tile([900.0, 0.0, 0.0], (n, 1)))
    starts = start_rows(table, table["t"].to_numpy(), 100)
    path, changes = rollout(dr_predictor(scaler, DT), table, scaler, starts, 100, 1)
    errors = multistep_errors(path, changes, table, scaler, starts, [1, 10, 100])
    assert max(e["position_error_m"] for e in errors) < 1e-9
    assert max(e["m_h"] for e in errors) < 1e-20


def test_dead_reckoning_error_grows_with_horizon_on_a_turn():
    table, scaler = turning_run()
    starts = start_rows(table, table["t"].to_numpy(), 100)
    path, changes = rollout(dr_predictor(scaler, DT), table, scaler, starts, 100, 1)
    errors = multistep_errors(path, changes, table, scaler, starts, [1, 5, 20, 50, 100])
    position = [e["position_error_m"] for e in errors]
    state_mse = [e["state_mse_at_h"] for e in errors]
    assert position == sorted(position) and position[-1] > 10 * position[0] > 0
    assert state_mse == sorted(state_mse)


def test_a_rule_sets_the_commands_the_window_reads_in_place_of_the_recorded_ones():
    table, scaler = turning_run()
    starts = start_rows(table, table["t"].to_numpy(), 5)[:3]
    seen, asked = [], []

    def record(window, states):
        seen.append(scaler.select(STATE_NAMES[3:] + CONTROL_NAMES).inverse(window[:, -1]))
        return np.zeros((len(window), 12))

    def rule(rows, states, recorded, previous):  # each step one more than the step before
        asked.append(rows.copy())
        return previous + 1.0

    rollout(record, table, scaler, starts, 5, 10, rule)
    recorded = table[list(CONTROL_NAMES)].to_numpy()
    np.testing.assert_array_equal(asked[0], starts + 1)
    for h, window_end in enumerate(seen):  # the window at step h ends on row k + h's commands
        np.testing.assert_allclose(window_end[:, -3:], recorded[starts] + h, atol=1e-9)
