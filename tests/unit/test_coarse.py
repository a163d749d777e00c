"""Logs printed with too few digits: a full-scale trial at three significant digits has its time
rebuilt from the row index and its positions from the kinematics; a log whose rows came
irregularly keeps its own time."""

import numpy as np
import pandas as pd
import pytest
from helpers import REPO

from auvid.data.coarse import rebuilt_time
from auvid.data.hsva import read_hsva
from auvid.data.logformat import read_log
from auvid.physics.froude import froude_scaled

TRIAL = REPO / "data/external/kvlcc2_hsva/HSVA_CPMC_KVLCC2_Z_20_05.dat"
SCALE = 45.7  # the KVLCC2 model's scale: the trial at the ship's, 1197 s


def printed(values: pd.Series, digits: int = 3) -> pd.Series:
    return values.map(lambda v: float(f"{v:.{digits}g}"))


def test_a_full_scale_log_printed_to_three_digits_is_rebuilt(tmp_path, capsys):
    ship = froude_scaled(read_hsva(TRIAL), SCALE).drop(columns=["phi", "thrust", "torque"])
    ship["n"] *= 60.0  # the log format's rpm
    log = ship.assign(**{c: printed(ship[c]) for c in ("t", "x", "y")})
    assert log["t"].duplicated().mean() > 0.5  # 10 s steps past 1000 s, a row every 0.34 s
    log.to_csv(tmp_path / "ship.csv", index=False)
    channels = ("x", "y", "psi", "u", "v", "r", "delta_r", "n")
    table = read_log(tmp_path / "ship.csv", channels=channels)
    assert "time rebuilt from the row index" in capsys.readouterr().out
    assert np.abs(table["t"] - ship["t"]).max() < 0.02  # s
    printed_error = np.hypot(log["x"] - ship["x"], log["y"] - ship["y"]).max()
    error = np.hypot(table["x"] - ship["x"], table["y"] - ship["y"]).max()
    assert printed_error > 4.0 and error < 1.0  # m


@pytest.mark.parametrize(
    "t",
    [
        np.concatenate([np.arange(0, 50, 0.1), np.arange(60, 100, 0.1)]),  # a gap
        np.insert(np.arange(0, 100, 0.1), 500, 50.0),  # one row twice
        np.arange(0, 100, 0.1),
    ],
)
def test_a_time_column_that_is_not_printed_coarsely_is_kept(t):
    assert rebuilt_time(t) is None
