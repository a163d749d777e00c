"""The standard manoeuvres from an identified model, against a first-order (Nomoto) ship whose
turning circle is known in closed form, and Froude's scaling of a run to another scale."""

import numpy as np
import pandas as pd
import pytest
from helpers import REPO

from auvid.data.consistency import check_kinematics
from auvid.data.hsva import read_hsva
from auvid.evaluation.manoeuvres import turning_circle, turning_marks, zigzag
from auvid.evaluation.zigzag import UNIT
from auvid.models.graybox import GrayboxFamily
from auvid.physics.froude import froude_scaled

DT, SPEED, N = 0.1, 1.0, 600.0  # s, m/s, rpm
K, T = 0.1, 2.0  # the yaw rate per rad of rudder (1/s) and its time constant (s)
FAST = np.radians(200.0)  # rad/s: a rudder put over within a step


def nomoto() -> tuple[None, GrayboxFamily]:
    """The gray-box with the ship's linear terms whose only motion is T r' + r = K delta: the
    surge speed held, no sway."""
    coefficients = np.zeros((4, 6))  # terms u, v, r, delta -> changes of u, v, w, p, q, r
    coefficients[2, 5], coefficients[3, 5] = -DT / T, K * DT / T
    zeros = np.zeros(6)
    return None, GrayboxFamily(
        UNIT, DT, ["linear"], [0.0] * 3, coefficients, zeros, coefficients * 0, library="mmg"
    )


def test_a_turning_circle_of_a_first_order_ship_is_its_closed_form():
    rudder = np.radians(20.0)
    radius = SPEED / (K * rudder)  # of the steady turn, 28.6 m
    path, marks = turning_circle(nomoto(), SPEED, N, rudder, 300.0, DT, FAST)
    assert marks["steady_diameter_m"] == pytest.approx(2 * radius, rel=1e-3)
    assert marks["speed_loss"] == pytest.approx(0.0, abs=1e-9)
    # past the yaw's lag T the ship is on the steady circle, entered U T further along
    assert marks["advance_m"] == pytest.approx(radius + SPEED * T, rel=0.03)
    assert marks["transfer_m"] == pytest.approx(radius, rel=0.03)
    assert marks["tactical_diameter_m"] == pytest.approx(2 * radius, rel=0.03)
    assert marks["time_to_90_deg_s"] == pytest.approx(T + np.pi / 2 * radius / SPEED, rel=0.01)
    assert marks["time_to_180_deg_s"] == pytest.approx(T + np.pi * radius / SPEED, rel=0.01)
    # to port: the same circle, mirrored
    mirrored = turning_circle(nomoto(), SPEED, N, -rudder, 300.0, DT, FAST)[1]
    assert mirrored == pytest.approx(marks)


def test_a_turn_that_ends_early_has_no_tactical_diameter():
    marks = turning_circle(nomoto(), SPEED, N, np.radians(20.0), 60.0, DT, FAST)[1]
    assert np.isfinite(marks["advance_m"]) and np.isnan(marks["tactical_diameter_m"])


def test_a_zigzag_under_the_rule_overshoots_its_check_angle_and_reverses_there():
    check = np.radians(10.0)
    path, figures = zigzag(nomoto(), SPEED, N, check, check, 120.0, DT, np.radians(2.32))
    assert figures["time_to_execute_s"] == pytest.approx(0.0, abs=DT)
    for i in (1, 2):
        assert figures[f"overshoot_{i}_past_check_deg"] > 0
        # the rule reverses within a step of the check angle: the two overshoots agree to a
        # step's heading change
        step = np.degrees(K * check * DT) * 2
        assert figures[f"overshoot_{i}_deg"] == pytest.approx(
            figures[f"overshoot_{i}_past_check_deg"], abs=step
        )
    assert figures["time_to_overshoot_1_s"] < figures["time_to_overshoot_2_s"]
    # a larger switching angle (the measured one of a trial, past the check angle) reverses later
    later = zigzag(nomoto(), SPEED, N, check, check, 120.0, DT, np.radians(2.32), 1.5 * check)[1]
    assert later["switch_1_s"] > figures["switch_1_s"]


def test_froude_scaling_and_back_is_the_identity_and_keeps_the_kinematics():
    trial = read_hsva(REPO / "data/external/kvlcc2_hsva/HSVA_CPMC_KVLCC2_Z_20_05.dat")
    ship = froude_scaled(trial, 45.7)  # KVLCC2: the tank model at 1:45.7
    pd.testing.assert_frame_equal(froude_scaled(ship, 1 / 45.7), trial, rtol=1e-12)
    assert ship["x"].iloc[-1] == pytest.approx(45.7 * trial["x"].iloc[-1])
    assert ship["t"].iloc[-1] == pytest.approx(np.sqrt(45.7) * trial["t"].iloc[-1])
    np.testing.assert_allclose(ship["psi"], trial["psi"])  # angles unchanged
    check_kinematics(ship, "the ship-scale trial")  # positions still move as u, v, r say


def test_a_manoeuvre_at_the_ships_scale_is_the_tank_models_scaled():
    path, marks = turning_circle(nomoto(), SPEED, N, np.radians(20.0), 300.0, DT, FAST)
    scaled = turning_marks(froude_scaled(path, 45.7))
    for key in ("advance_m", "transfer_m", "tactical_diameter_m", "steady_diameter_m"):
        assert scaled[key] == pytest.approx(45.7 * marks[key])
    assert scaled["time_to_90_deg_s"] == pytest.approx(np.sqrt(45.7) * marks["time_to_90_deg_s"])
    assert scaled["speed_loss"] == pytest.approx(marks["speed_loss"], abs=1e-12)


def test_a_scale_factor_must_be_positive():
    with pytest.raises(ValueError, match="positive"):
        froude_scaled(pd.DataFrame({"x": [1.0]}), 0.0)
