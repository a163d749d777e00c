"""The kinematic check passes consistent logs, simulated and recorded, and refuses the exports that
usually go wrong, naming the channel and the fix."""

import numpy as np
import pandas as pd
import pytest
from helpers import REPO, params_dict

from auvid.data.consistency import KNOT, check_kinematics
from auvid.data.hsva import read_hsva
from auvid.errors import AuvidError
from auvid.params import Params
from auvid.physics.simulation import add_sensor_noise, simulate_trial
from auvid.physics.vehicle import VehicleModel

PARAMS = Params.model_validate(params_dict())
TRIALS = sorted((REPO / "data/external/kvlcc2_hsva").glob("*.dat"))
DEGREES = ("phi", "theta", "psi", "p", "q", "r")


@pytest.fixture(scope="module")
def recorded() -> pd.DataFrame:
    truth = simulate_trial(VehicleModel(), PARAMS.simulate, 600, np.random.default_rng(3), "ident")
    return add_sensor_noise(truth, PARAMS.simulate.noise, np.random.default_rng(4))


@pytest.fixture(scope="module")
def zigzag() -> pd.DataFrame:
    return read_hsva(REPO / "data/external/kvlcc2_hsva/HSVA_CPMC_KVLCC2_Z_20_05.dat")


def in_degrees(log: pd.DataFrame) -> pd.DataFrame:
    return log.assign(**{c: np.degrees(log[c]) for c in DEGREES if c in log})


def east_north_up(log: pd.DataFrame) -> pd.DataFrame:
    log = log.rename(columns={"x": "y", "y": "x"})
    return log.assign(z=-log["z"]) if "z" in log else log


def in_knots(log: pd.DataFrame) -> pd.DataFrame:
    return log.assign(**{c: log[c] / KNOT for c in ("u", "v", "w") if c in log})


CORPUS = {  # export -> (the log as exported, the channel named, the fix named)
    "degrees": (in_degrees, "disagree", "prepare.angle_unit: deg"),
    "east-north-up": (east_north_up, "disagree", "east-north-up"),
    "z up": (lambda log: log.assign(z=-log["z"]), "'z'", "positive down; negate it"),
    "knots": (in_knots, "disagree", "set prepare.speed_unit: kn"),
    "u and v swapped": (lambda log: log.rename(columns={"u": "v", "v": "u"}), "'", "u and v"),
}


def test_a_simulated_log_passes_on_every_channel(recorded):
    misfit = check_kinematics(recorded, "log.csv")
    assert {"x", "y", "z", "theta", "psi"} <= set(misfit)  # the roll barely moves in 60 s
    assert max(misfit.values()) < 0.15, misfit


@pytest.mark.parametrize("path", TRIALS, ids=lambda p: p.stem)
def test_every_kvlcc2_trial_passes_on_the_channels_it_has(path):
    misfit = check_kinematics(read_hsva(path), path.name)
    assert set(misfit) == {"x", "y", "psi"}  # no z, pitch or roll rate on a surface ship
    assert max(misfit.values()) < 0.05, misfit


@pytest.mark.parametrize("export", CORPUS, ids=str)
def test_a_wrong_export_of_a_simulated_log_is_refused_with_the_channel_and_the_fix(
    recorded, export
):
    change, channel, fix = CORPUS[export]
    with pytest.raises(AuvidError, match="log.csv: '") as error:
        check_kinematics(change(recorded), "log.csv")
    assert channel in str(error.value) and fix in str(error.value)


@pytest.mark.parametrize("export", ["degrees", "east-north-up", "knots", "u and v swapped"])
def test_a_wrong_export_of_a_ship_trial_is_refused_with_the_fix(zigzag, export):
    change, _, fix = CORPUS[export]
    with pytest.raises(AuvidError, match="trial.dat: 'x' does not move") as error:
        check_kinematics(change(zigzag), "trial.dat")
    assert fix in str(error.value)


def test_an_error_without_a_known_fix_names_the_channel_and_what_drives_it(recorded):
    with pytest.raises(
        AuvidError, match=r"'psi' .* check the unit, sign and frame of 'psi'.*\(r\)"
    ):
        check_kinematics(recorded.assign(r=-recorded["r"]), "log.csv")


def test_a_channel_that_is_not_logged_is_not_judged(recorded):
    assert "z" not in check_kinematics(recorded.drop(columns="w"), "log.csv")
