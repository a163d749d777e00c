"""The physics-structured family: exact kinematics over a step, standardisation, the oracle
rollout and the multi-step training targets."""

import numpy as np
import pytest
import torch
from helpers import DT, turning_run

from auvid.data.windowing import TARGET_NAMES, make_windows, state_changes
from auvid.models.base import current_states
from auvid.models.hybrid import HybridFamily
from auvid.models.network import LSTMConfig
from auvid.models.rollout import rollout, start_rows
from auvid.physics.kinematics import body_to_ned, pose_step
from auvid.physics.vehicle import STATE_NAMES


def integrate(attitude, velocity, rates, steps: int):
    """Position and attitude after `steps` pose steps under constant body velocities."""
    position, attitude = np.zeros((1, 3)), np.array([attitude], dtype=float)
    velocity, rates = np.array([velocity], dtype=float), np.array([rates], dtype=float)
    for _ in range(steps):
        dp, da = pose_step(attitude, velocity, rates, DT)
        position, attitude = position + dp, attitude + da
    return position[0], attitude[0]


def test_a_constant_velocity_straight_run_is_exact():
    attitude, velocity = (0.05, -0.1, 2.0), (1.4, 0.05, -0.02)
    position, final = integrate(attitude, velocity, (0, 0, 0), 100)
    expected = body_to_ned(*attitude) @ np.array(velocity) * 100 * DT
    np.testing.assert_allclose(position, expected, atol=1e-9)
    np.testing.assert_allclose(final, attitude, atol=1e-12)


def test_a_steady_turn_is_exact():
    u, v, r, psi0 = 1.5, 0.1, 0.2, 0.3
    position, attitude = integrate((0, 0, psi0), (u, v, 0), (0, 0, r), 100)
    psi = psi0 + r * 100 * DT
    north = (u * (np.sin(psi) - np.sin(psi0)) + v * (np.cos(psi) - np.cos(psi0))) / r
    east = (-u * (np.cos(psi) - np.cos(psi0)) + v * (np.sin(psi) - np.sin(psi0))) / r
    np.testing.assert_allclose(position, [north, east, 0], atol=1e-9)
    np.testing.assert_allclose(attitude, [0, 0, psi], atol=1e-9)


@pytest.fixture(scope="module")
def run():
    table, scaler = turning_run()
    return table, scaler, make_windows(table, scaler, 10)


def test_standardised_targets_round_trip_to_the_velocity_changes(run):
    table, scaler, windows = run
    family = HybridFamily.fit(windows, scaler, DT, 5)
    targets = family.targets(windows)
    np.testing.assert_allclose(targets.mean(axis=0), 0, atol=1e-5)
    np.testing.assert_allclose(targets.std(axis=0), 1, atol=1e-4)
    changes = family.changes(targets, current_states(windows["inputs"], scaler))
    np.testing.assert_allclose(changes[:, 6:], windows["targets"][:, 6:], atol=1e-6)
    again = HybridFamily.from_dict(family.to_dict(), scaler)
    np.testing.assert_array_equal(again.targets(windows), targets)


def test_the_inputs_carry_no_heading(run):
    table, scaler, windows = run
    family = HybridFamily.fit(windows, scaler, DT, 5)
    turned = windows["inputs"].copy()
    turned[..., 2] += 0.3  # another heading, the same motion
    np.testing.assert_array_equal(family.inputs(turned), family.inputs(windows["inputs"]))


def test_an_oracle_velocity_predictor_reproduces_the_trajectory(run):
    table, scaler, windows = run
    family = HybridFamily(scaler, DT, np.zeros(6), np.ones(6))  # outputs are physical changes
    recorded = table[list(STATE_NAMES)].to_numpy()
    true = state_changes(recorded)[:, 6:]
    starts = start_rows(table, table["t"].to_numpy(), 50)
    h = {"step": 0}

    def oracle(inputs):  # the true velocity change of every start at step h
        h["step"] += 1
        return true[starts + h["step"] - 1]

    states, _ = rollout(family.predictor(oracle), table, scaler, starts, 50, 10)
    expected = recorded[starts[:, None] + np.arange(51)]
    np.testing.assert_allclose(states[..., 6:], expected[..., 6:], atol=1e-9)
    position_error = np.linalg.norm(states[:, -1, :3] - expected[:, -1, :3], axis=1)
    attitude_error = np.abs(states[:, -1, 3:6] - expected[:, -1, 3:6])
    assert position_error.max() < 2e-3 and attitude_error.max() < 5e-4  # over 5 s, ~10 m


def test_the_multi_step_targets_are_the_later_rows(run):
    table, scaler, windows = run
    family = HybridFamily.fit(windows, scaler, DT, 5, rollout_steps=3)
    inputs, targets = family.training_arrays(windows, 5)
    assert inputs.shape == (len(windows["t"]) - 3, 5, 13) and targets.shape == (len(inputs), 3, 9)
    rows = np.searchsorted(table["t"].to_numpy(), windows["t"][:3])
    velocities = table[list(TARGET_NAMES[6:])].to_numpy()
    np.testing.assert_allclose(targets[0, :, 3:], velocities[rows[0] + 1 : rows[0] + 4], atol=1e-4)
    model = family.build(LSTMConfig(8, 8, 8, 5))
    loss = family.loss(model, torch.from_numpy(inputs[:16]), torch.from_numpy(targets[:16]))
    assert loss.ndim == 0 and torch.isfinite(loss)
