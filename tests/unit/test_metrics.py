"""Metrics against hand-computed values."""

import numpy as np
import pytest

from auvid.data.scaling import MinMaxScaler
from auvid.evaluation.metrics import error_metrics, noise_floor_mse, summarize


def test_error_metrics_by_hand():
    pred = np.array([[1.0, 2.0], [3.0, 4.0]])
    target = np.array([[1.0, 0.0], [0.0, 4.0]])  # errors 0, 2, 3, 0
    scores = error_metrics(pred, target)
    assert scores["mae"] == pytest.approx(5 / 4)
    assert scores["mse"] == pytest.approx(13 / 4)
    assert scores["rmse"] == pytest.approx(np.sqrt(13 / 4))


def test_summarize_groups_and_physical_units():
    target = np.zeros((2, 12))
    pred = np.zeros((2, 12))
    pred[:, 0] = 0.1  # x off by 0.1 in normalised units
    pred[0, 9] = 0.2  # p off in one of two windows
    span = np.arange(1.0, 13.0)
    scores = summarize("val", pred, target, span)
    assert scores["val_mse"] == pytest.approx((2 * 0.01 + 0.04) / 24)
    assert scores["val_mse_position"] == pytest.approx(2 * 0.01 / 6)
    assert scores["val_mse_angular_velocity"] == pytest.approx(0.04 / 6)
    assert scores["val_mse_attitude"] == 0
    assert scores["val_rmse_x"] == pytest.approx(0.1 * 1.0)
    assert scores["val_rmse_p"] == pytest.approx(np.sqrt(0.04 * 10.0**2 / 2))


def test_changes_denormalise_and_round_trip():
    scaler = MinMaxScaler(("x", "psi"), np.array([10.0, -1.0]), np.array([30.0, 3.0]))
    change = np.array([[0.5, -0.25]])
    np.testing.assert_allclose(scaler.unscale_change(change), [[10.0, -1.0]])
    np.testing.assert_allclose(scaler.scale_change(scaler.unscale_change(change)), change)
    # a change in normalised units is the change of the normalised state
    a, b = np.array([[12.0, 0.0]]), np.array([[22.0, -1.0]])
    np.testing.assert_allclose(
        scaler.transform(b) - scaler.transform(a), scaler.scale_change(b - a)
    )


def test_noise_floor_by_hand():
    std = {"position": 1.0, "attitude": 0.0, "linear_velocity": 2.0, "angular_velocity": 0.0}
    span = np.full(12, 2.0)
    # positions: 2 (1/2)^2 each, 3 of them; velocities: (2/2)^2 each, 3 of them; over 12
    assert noise_floor_mse(std, span) == pytest.approx((3 * 0.5 + 3 * 1.0) / 12)
