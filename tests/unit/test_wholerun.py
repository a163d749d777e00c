"""Whole-run scores: the longest run a log's windows allow, simulated open loop and scored."""

import numpy as np
import pandas as pd
import pytest
from helpers import DT, prepared

from auvid.evaluation.wholerun import longest_run, run_errors, run_rows, whole_run
from auvid.models.deadreckoning import dr_predictor


def straight_run(rows: int = 200) -> tuple[pd.DataFrame, object]:
    """2 m/s ahead on a constant heading at a constant depth: what dead reckoning predicts."""
    states = np.zeros((rows, 12))
    states[:, 2], states[:, 5], states[:, 6] = 10.0, 0.3, 2.0
    states[:, 0] = 2.0 * DT * np.arange(rows) * np.cos(0.3)
    states[:, 1] = 2.0 * DT * np.arange(rows) * np.sin(0.3)
    commands = np.tile([1200.0, 0.0, 0.0], (rows, 1))
    return prepared(states, commands)


def test_the_longest_run_starts_at_its_segments_first_window():
    table, _ = straight_run()
    table["segment"] = np.repeat([0, 1], [80, 120])
    window_t = table["t"].to_numpy()[[9, 10, 85, 95, 150]]
    assert longest_run(table, window_t) == (85, 199 - 85)


def test_dead_reckoning_follows_a_straight_run_whole():
    table, scaler = straight_run()
    run = whole_run(dr_predictor(scaler, DT), table, table["t"].to_numpy()[9:], scaler, 1)
    assert len(run) == 200 - 9 and run["t"].iloc[0] == table["t"].iloc[9]
    errors = run_errors(table, run)
    assert errors == pytest.approx(dict.fromkeys(errors, 0.0), abs=1e-9)


def test_the_heading_error_wraps_and_a_diverged_run_scores_inf():
    table, _ = straight_run(10)
    measured = table.assign(psi=np.radians(350.0))
    simulated = table.assign(psi=np.radians(10.0))
    assert run_errors(measured, simulated)["heading_rmse_deg"] == pytest.approx(20.0)
    diverged = table.assign(x=np.inf)
    (row,) = run_rows("m", diverged, {"recorded": table})
    assert row["track_rmse_m"] == np.inf and row["seconds"] == pytest.approx(0.9)
