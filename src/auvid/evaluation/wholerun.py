"""Whole-run scores (docs/definitions.md, "Whole-run error"): a held-out run simulated open-loop
from the end of its first window to its end, with its recorded controls and the model's own
states fed back, against what was recorded: heading, yaw-rate, track and surge RMSE over the
whole run. The same errors score a ship's zigzag trial (evaluation/zigzag.py) and the AUV's
test trajectory."""

import numpy as np
import pandas as pd

from auvid.data.scaling import MinMaxScaler
from auvid.models.rollout import Controls, Predictor, rollout
from auvid.physics.kinematics import wrap_angle
from auvid.physics.vehicle import STATE_NAMES

ERRORS = ("heading_rmse_deg", "yaw_rate_rmse_deg_s", "track_rmse_m", "surge_rmse_m_s")
PATH_COLUMNS = ["t", "x", "y", "z", "psi"]  # of whole_run_paths.csv, after the method


def run_errors(measured: pd.DataFrame, simulated: pd.DataFrame) -> dict[str, float]:
    """RMSE of heading (deg), yaw rate (deg/s), track (m) and surge (m/s) over the rows both
    cover (matched on `t`; columns t, x, y, psi, u, r)."""
    rows = measured.set_index("t").loc[simulated["t"]]
    heading = np.degrees(wrap_angle(simulated["psi"].to_numpy() - rows["psi"].to_numpy()))
    track = np.hypot(simulated["x"].to_numpy() - rows["x"], simulated["y"].to_numpy() - rows["y"])
    return {
        "heading_rmse_deg": float(np.sqrt(np.mean(heading**2))),
        "yaw_rate_rmse_deg_s": float(
            np.degrees(np.sqrt(np.mean((simulated["r"].to_numpy() - rows["r"]) ** 2)))
        ),
        "track_rmse_m": float(np.sqrt(np.mean(track**2))),
        "surge_rmse_m_s": float(np.sqrt(np.mean((simulated["u"].to_numpy() - rows["u"]) ** 2))),
    }


def longest_run(table: pd.DataFrame, window_t: np.ndarray) -> tuple[int, int]:
    """The start row and the steps of the longest whole run a log's windows allow: from the
    first window end of a segment to that segment's last row."""
    ends = np.flatnonzero(np.isin(table["t"].to_numpy(), window_t))
    segment = table["segment"].to_numpy()
    last = {s: int(np.flatnonzero(segment == s)[-1]) for s in np.unique(segment[ends])}
    firsts = {s: int(ends[segment[ends] == s][0]) for s in last}
    start = max(firsts, key=lambda s: last[s] - firsts[s])
    return firsts[start], last[start] - firsts[start]


def run_frame(states: np.ndarray, table: pd.DataFrame, start: int) -> pd.DataFrame:
    """Rolled-out states (steps + 1, 12) from row `start` of `table` as t and STATE_NAMES."""
    simulated = pd.DataFrame(states, columns=list(STATE_NAMES))
    simulated.insert(0, "t", table["t"].to_numpy()[start : start + len(states)])
    return simulated


def simulate_run(
    predict: Predictor,
    table: pd.DataFrame,
    scaler: MinMaxScaler,
    start: int,
    steps: int,
    time_step: int,
    controls: Controls | None = None,
) -> pd.DataFrame:
    """`steps` rows of `table` from row `start` simulated open-loop by `predict` (`rollout`,
    with the recorded commands or those `controls` sets), as `run_frame`."""
    with np.errstate(all="ignore"):  # a diverged simulation: its errors are inf
        states, _ = rollout(predict, table, scaler, np.array([start]), steps, time_step, controls)
    return run_frame(states[0], table, start)


def whole_run(
    predict: Predictor,
    table: pd.DataFrame,
    window_t: np.ndarray,
    scaler: MinMaxScaler,
    time_step: int,
) -> pd.DataFrame:
    """The longest whole run of a log (`longest_run`) simulated by `predict`."""
    start, steps = longest_run(table, window_t)
    return simulate_run(predict, table, scaler, start, steps, time_step)


def run_path(method: str, run: pd.DataFrame) -> pd.DataFrame:
    """A whole run's rows of whole_run_paths.csv: the method, then PATH_COLUMNS."""
    return run[PATH_COLUMNS].assign(method=method)[["method", *PATH_COLUMNS]]


def run_rows(
    method: str, simulated: pd.DataFrame, references: dict[str, pd.DataFrame]
) -> list[dict]:
    """whole_run.csv's rows of a method's whole run: per target (recorded, truth), the seconds
    simulated and `run_errors` (inf where the simulation diverged)."""
    seconds = float(simulated["t"].iloc[-1] - simulated["t"].iloc[0])
    rows = []
    for target, reference in references.items():
        with np.errstate(all="ignore"):
            errors = run_errors(reference, simulated)
        errors = {k: v if np.isfinite(v) else np.inf for k, v in errors.items()}
        rows.append({"method": method, "target": target, "seconds": seconds} | errors)
    return rows
