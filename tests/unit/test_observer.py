"""The gray-box's start-state observer: gains 1 are the reading, smaller gains filter its noise
along the model, and a rollout continues from the estimate."""

import numpy as np
from helpers import SCALER

from auvid.data.windowing import FEATURE_NAMES
from auvid.models.checkpoint import load_checkpoint, save_checkpoint
from auvid.models.graybox import GrayboxFamily
from auvid.models.library import advanced, lagged
from auvid.models.observer import OBSERVED, estimate
from auvid.physics.vehicle import STATE_NAMES

DT, ROWS, N = 0.1, 12, 400


def damped() -> GrayboxFamily:
    """Every velocity decays by 5 % a step, roll and pitch follow their rates."""
    family = GrayboxFamily(SCALER, DT, ["linear"], [0.5, 0.1, 0.1])
    family.coefficients, family.intercept = -0.05 * np.eye(6), np.zeros(6)
    family.standard_errors = np.full((6, 6), np.nan)
    return family


def trajectories(family: GrayboxFamily, rng: np.random.Generator) -> np.ndarray:
    """The model's own motion (N, ROWS, 8: phi, theta, u..r) from random states."""
    states = [np.c_[rng.uniform(-0.2, 0.2, (N, 2)), rng.uniform(0.5, 1.0, (N, 1)),
                    rng.uniform(-0.2, 0.2, (N, 5))]]  # fmt: skip
    commands = np.full((N, ROWS, 3), [15.0, 0.0, 0.0])
    for j in range(1, ROWS):
        step = family.step(states[-1], lagged(commands[:, :j], DT, np.asarray(family.lags_s)))
        states.append(advanced(states[-1], step, DT))
    return np.stack(states, axis=1)


def normalised(states: np.ndarray) -> np.ndarray:
    """Windows (N, ROWS, 12) of the features: the states, heading 0, the propeller at 900 rpm."""
    physical = np.zeros(states.shape[:2] + (len(FEATURE_NAMES),))
    physical[..., [0, 1, 3, 4, 5, 6, 7, 8]] = states
    physical[..., 9] = 900.0
    return SCALER.select(FEATURE_NAMES).transform(physical.reshape(-1, 12)).reshape(physical.shape)


def test_gains_of_one_give_the_reading_and_smaller_ones_filter_its_noise_along_the_model():
    rng = np.random.default_rng(0)
    family = damped()
    truth = trajectories(family, rng)
    noisy = truth + rng.normal(scale=0.01, size=truth.shape)
    windows = normalised(noisy)
    np.testing.assert_allclose(estimate(family, windows, ROWS, [1.0, 1.0]), noisy[:, -1])
    filtered = estimate(family, windows, ROWS, [0.3, 0.3])
    reading_error = np.sqrt(((noisy[:, -1] - truth[:, -1]) ** 2).mean())
    filtered_error = np.sqrt(((filtered - truth[:, -1]) ** 2).mean())
    assert filtered_error < 0.7 * reading_error
    clean = estimate(family, normalised(truth), ROWS, [0.3, 0.3])
    np.testing.assert_allclose(clean, truth[:, -1], atol=1e-9)  # the model's own motion: kept


def test_a_rollout_step_continues_from_the_estimate_and_the_checkpoint_keeps_it(tmp_path):
    rng = np.random.default_rng(1)
    family = damped()
    windows = normalised(trajectories(family, rng) + rng.normal(scale=0.01, size=(N, ROWS, 8)))
    states = np.zeros((N, len(STATE_NAMES)))
    states[:, 3:] = SCALER.select(FEATURE_NAMES).inverse(windows[:, -1])[:, :9]
    plain = family.predictor(family.regress)(windows, states)
    assert "observer" not in family.settings()  # trial keys from before the observer hold
    family.observer = {"rows": ROWS, "gains": [0.3, 0.3]}
    observed = family.predictor(family.regress)(windows, states)
    span = SCALER.select(STATE_NAMES).span
    start = estimate(family, windows, ROWS, [0.3, 0.3])
    end = advanced(start, family.step(start, family.inputs(windows)[:, -1, 8:]), DT)
    moved = states[:, OBSERVED] + observed[:, OBSERVED] * span[OBSERVED]
    np.testing.assert_allclose(moved[:, 2:], end[:, 2:])  # the velocities exactly
    np.testing.assert_allclose(moved[:, :2], end[:, :2], atol=1e-4)  # roll and pitch: the
    # rollout's exact rigid-body step, the observer's by the Euler rates
    assert not np.allclose(observed, plain)
    save_checkpoint(tmp_path / "graybox.pt", None, family)
    _, loaded = load_checkpoint(tmp_path / "graybox.pt", "graybox")
    assert loaded.observer == family.observer
    np.testing.assert_allclose(loaded.predictor(loaded.regress)(windows, states), observed)
