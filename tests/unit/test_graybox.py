"""The gray-box family: its actuator lags, its closed-form fit, its checkpoint."""

import typing

import numpy as np
import pytest

from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import FEATURE_NAMES
from auvid.models.checkpoint import load_checkpoint, save_checkpoint
from auvid.models.graybox import GROUPS, VELOCITIES, GrayboxFamily, lagged, term_names, terms
from auvid.models.training import predict_windows
from auvid.params import TermGroup
from auvid.physics.vehicle import CONTROL_NAMES, STATE_NAMES

DT = 0.1
LO = np.array([-1, -1, -1, -1, -1, -1, 0.5, -0.3, -0.3, -0.2, -0.2, -0.3, 600, -0.26, -0.17])
SCALER = MinMaxScaler(STATE_NAMES + CONTROL_NAMES, LO, LO + 2 * np.abs(LO) + 1)


def test_the_params_name_every_term_group():
    assert set(typing.get_args(TermGroup)) == set(GROUPS)


def test_a_lag_follows_a_step_command_as_a_first_order_system():
    commands = np.zeros((1, 11, 3))
    commands[:, 1:] = 1.0  # a unit step after the first sample
    position = lagged(commands, DT, np.array([1.0, 0.1, 0.0]))
    np.testing.assert_allclose(position[0, :2], 1 - np.exp(-10 * DT / np.array([1.0, 0.1])))
    assert position[0, 2] == 1.0  # no lag: the command itself


def windows(n: int, rng: np.random.Generator, length: int = 8) -> dict[str, np.ndarray]:
    inputs = rng.uniform(0.1, 0.9, size=(n, length, len(FEATURE_NAMES))).astype(np.float32)
    return {"inputs": inputs, "targets": np.zeros((n, 12), dtype=np.float32)}


def test_the_fit_recovers_coefficients_that_generated_the_changes():
    rng = np.random.default_rng(0)
    train, groups = windows(3000, rng), ["linear", "thrust", "fins", "restoring"]
    family = GrayboxFamily(SCALER, DT, groups, [0.5, 0.1, 0.1])
    x = family.inputs(train["inputs"])[:, -1]
    theta = rng.normal(size=(x.shape[1], 6)) * 1e-3
    span = SCALER.select(STATE_NAMES).span
    train["targets"][:, VELOCITIES] = (x @ theta + 2e-3) / span[VELOCITIES]
    fitted = GrayboxFamily.fit(train, SCALER, DT, 8, groups, (0.5, 0.1), alpha=0.0)
    np.testing.assert_allclose(fitted.coefficients, theta, atol=1e-6)
    np.testing.assert_allclose(fitted.intercept, 2e-3, atol=1e-6)
    assert len(fitted.coefficient_table()) == 6 * (len(term_names(groups)) + 1)
    assert (fitted.standard_errors < 1e-6).all()  # noise-free data: nothing left unexplained


def test_every_term_group_gives_its_named_terms():
    rng = np.random.default_rng(1)
    states, actuators = rng.normal(size=(5, 8)), rng.normal(size=(5, 3))
    for group in GROUPS:
        assert terms(states, actuators, [group]).shape == (5, len(GROUPS[group]))


def test_a_graybox_checkpoint_has_no_network_and_predicts_the_same(tmp_path):
    rng = np.random.default_rng(2)
    train = windows(500, rng)
    train["targets"] = rng.normal(scale=1e-3, size=(500, 12)).astype(np.float32)
    family = GrayboxFamily.fit(train, SCALER, DT, 8)
    save_checkpoint(tmp_path / "g.pt", None, family)
    model, loaded = load_checkpoint(tmp_path / "g.pt", "graybox")
    assert model is None and loaded.label == family.label
    np.testing.assert_array_equal(
        predict_windows(None, loaded, train), predict_windows(None, family, train)
    )
    with pytest.raises(Exception, match="'graybox' checkpoint where a 'lstm' one"):
        load_checkpoint(tmp_path / "g.pt", "lstm")
