"""The network, the trainer, checkpoints and the reference predictors."""

import itertools

import numpy as np
import pytest
import torch

from auvid.data.scaling import MinMaxScaler
from auvid.errors import AuvidError
from auvid.models.checkpoint import load_checkpoint, save_checkpoint
from auvid.models.hybrid import HybridFamily
from auvid.models.lstm import LSTMFamily
from auvid.models.network import IdentificationLSTM, LSTMConfig
from auvid.models.ridge import RidgeOneStep, zero_change
from auvid.models.training import TrainSettings, predict_windows, train_model
from auvid.physics.vehicle import CONTROL_NAMES, STATE_NAMES

UNIT = MinMaxScaler(STATE_NAMES + CONTROL_NAMES, np.zeros(15), np.ones(15))
PAPER = LSTMFamily(UNIT, 0.1)


def windows(n: int, seed: int = 0, length: int = 20) -> dict[str, np.ndarray]:
    """Windows whose target is a smooth function of the last inputs, so there is something to
    learn."""
    rng = np.random.default_rng(seed)
    inputs = rng.uniform(0, 1, (n, length, 12)).astype(np.float32)
    targets = 0.1 * np.tanh(inputs[:, -1] - inputs[:, -2] + 0.5 * inputs[:, -3, ::-1])
    return {"inputs": inputs, "targets": targets.astype(np.float32)}


CORNERS = list(itertools.product([50, 200], [50, 200], [8, 64], [5, 20]))


@pytest.mark.parametrize(("n1", "n2", "batch", "steps"), CORNERS)
def test_every_corner_of_the_grid_maps_windows_to_12_changes(n1, n2, batch, steps):
    model = IdentificationLSTM(LSTMConfig(n1, n2, batch, steps))
    out = model(torch.zeros(batch, steps, 12))
    assert out.shape == (batch, 12)
    assert model.lstm1.hidden_size == n1 and model.lstm2.hidden_size == n2


def test_the_model_overfits_a_tiny_data_set():
    data = windows(16)
    settings = TrainSettings(epochs=300, learning_rate=1e-2, patience=None, seed=0, device="cpu")
    result = train_model(PAPER, LSTMConfig(32, 32, 16, 5), data, data, settings)
    assert result.train_loss[-1] < result.train_loss[0] / 100
    assert result.best_epoch == 300


def test_same_seed_same_losses_and_weights():
    train, val = windows(64, 1), windows(32, 2)
    settings = TrainSettings(epochs=3, learning_rate=1e-3, patience=None, seed=5, device="cpu")
    a = train_model(PAPER, LSTMConfig(16, 24, 8, 10), train, val, settings)
    b = train_model(PAPER, LSTMConfig(16, 24, 8, 10), train, val, settings)
    assert a.train_loss == b.train_loss and a.val_loss == b.val_loss
    weights_b = b.model.state_dict()
    for name, weight in a.model.state_dict().items():
        assert torch.equal(weight, weights_b[name]), name
    c = train_model(
        PAPER, LSTMConfig(16, 24, 8, 10), train, val, TrainSettings(3, 1e-3, None, 6, "cpu")
    )
    assert c.train_loss != a.train_loss


def test_early_stopping_keeps_the_best_validation_weights():
    train = windows(128, 3)
    val = windows(64, 4)
    val["targets"] = np.random.default_rng(9).normal(0, 0.1, val["targets"].shape)  # unlearnable
    val["targets"] = val["targets"].astype(np.float32)
    settings = TrainSettings(epochs=50, learning_rate=1e-2, patience=2, seed=0, device="cpu")
    result = train_model(PAPER, LSTMConfig(16, 16, 16, 5), train, val, settings)
    assert len(result.val_loss) < 50
    assert len(result.val_loss) - result.best_epoch == 2
    assert result.best_epoch == int(np.argmin(result.val_loss)) + 1
    kept = np.mean((predict_windows(result.model, PAPER, val) - val["targets"]) ** 2)
    assert kept == pytest.approx(min(result.val_loss), rel=1e-5)


def test_checkpoint_round_trips_weights_configuration_and_scaler(tmp_path):
    model = IdentificationLSTM(LSTMConfig(20, 30, 8, 5))
    save_checkpoint(tmp_path / "m.pt", model, PAPER)
    loaded, family = load_checkpoint(tmp_path / "m.pt", "lstm")
    data = windows(10)
    np.testing.assert_array_equal(
        predict_windows(loaded, family, data), predict_windows(model, PAPER, data)
    )
    assert loaded.config == model.config and family.name == "lstm"
    assert family.scaler.columns == UNIT.columns
    np.testing.assert_array_equal(family.scaler.minimum, UNIT.minimum)
    np.testing.assert_array_equal(family.scaler.maximum, UNIT.maximum)


def test_a_checkpoint_from_before_families_loads_as_the_papers_lstm(tmp_path):
    model = IdentificationLSTM(LSTMConfig(8, 8, 8, 5))
    state = {k: v for k, v in model.state_dict().items()}
    old = {"state_dict": state, "config": model.config.as_dict(), "scaler": UNIT.to_dict()}
    torch.save(old, tmp_path / "old.pt")
    loaded, family = load_checkpoint(tmp_path / "old.pt", "lstm")
    assert family.name == "lstm" and loaded.config == model.config


def test_a_checkpoint_of_one_kind_loaded_as_another_is_a_clear_error(tmp_path):
    train = windows(32)
    hybrid = HybridFamily.fit(train, UNIT, 0.1, 5, rollout_steps=3, base_alpha=1e-3)
    model = hybrid.build(LSTMConfig(8, 8, 8, 5))
    save_checkpoint(tmp_path / "h.pt", model, hybrid)
    with pytest.raises(AuvidError, match="'hybrid' checkpoint where a 'lstm' one is expected"):
        load_checkpoint(tmp_path / "h.pt", "lstm")
    loaded, family = load_checkpoint(tmp_path / "h.pt", "hybrid")
    assert family.rollout_steps == 3 and family.base is not None
    np.testing.assert_array_equal(
        predict_windows(loaded, family, train), predict_windows(model, hybrid, train)
    )


def test_ridge_recovers_a_linear_map_and_zero_change_is_zero():
    rng = np.random.default_rng(0)
    inputs = rng.normal(size=(500, 5, 12))
    weights = rng.normal(size=(60, 12))
    targets = inputs.reshape(500, -1) @ weights + 0.3
    ridge = RidgeOneStep(alpha=0.0).fit(inputs, targets)
    np.testing.assert_allclose(ridge.predict(inputs), targets, rtol=1e-4, atol=1e-4)
    assert not zero_change(inputs).any() and zero_change(inputs).shape == (500, 12)
