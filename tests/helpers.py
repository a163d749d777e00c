"""Shared test helpers: the repository root and small params files."""

import math
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from auvid.data.scaling import MinMaxScaler
from auvid.physics.simulation import simulate, to_log
from auvid.physics.vehicle import CONTROL_NAMES, STATE_NAMES, VehicleModel

REPO = Path(__file__).resolve().parents[1]
# a scaler over states and controls of the simulated vehicle's size, for unit tests of families
LOW = np.array([-1, -1, -1, -1, -1, -1, 0.5, -0.3, -0.3, -0.2, -0.2, -0.3, 600, -0.26, -0.17])
SCALER = MinMaxScaler(STATE_NAMES + CONTROL_NAMES, LOW, LOW + 2 * np.abs(LOW) + 1)


def params_dict(**changes) -> dict:
    """The repository's params.yaml as a dict, with dotted-key changes applied
    (e.g. `simulate__ident_samples=400` or {"simulate.ident_samples": 400})."""
    params = yaml.safe_load((REPO / "params.yaml").read_text())
    for dotted, value in changes.items():
        *parents, leaf = dotted.replace("__", ".").split(".")
        node = params
        for key in parents:
            node = node[key]
        node[leaf] = value
    return params


TINY = {
    "simulate.ident_samples": 400,
    "simulate.test_samples": 120,
    "window.length": 10,
    "window.history": 10,
    "window.n_train": 250,
    "search.space.lstm.n_n1": [8, 16],
    "search.space.lstm.n_n2": [8, 16],
    "search.space.lstm.batch_size": [32, 64],
    "search.space.lstm.time_step": [5, 10],
    "search.max_trainings": 5,
    "search.max_episodes": 4,
    "search.steps_per_episode": 2,
    "common.horizons": [1, 5, 20],
    "prepare.min_rows": 50,
    "train.epochs": 2,
    "train_baseline.config": [16, 16, 32, 10],
    "hybrid.epochs": 2,
    "hybrid.rollout_steps": 3,
    "graybox.terms": ["linear", "restoring", "thrust", "fins"],  # 250 windows: a small library
    "search.space.graybox.propeller_lag_s": [0.8, 1.0],
    "search.space.graybox.fin_lag_s": [0.1],
    "search.space.graybox.sum_steps": [1, 5],  # 2 pairs of lags x (2 K + K per degree of freedom)
    "graybox.refine_steps": 5,
    "graybox.refine_epochs": 2,
    "simulate.change.samples": 900,
    "simulate.change.at_s": 45.0,
    "monitor.window_s": 10.0,
    "monitor.drift_s": 2.0,
    "monitor.min_data_s": 15.0,
    "monitor.holdout_s": 5.0,
}


def write_params(path: Path, **changes) -> Path:
    path.write_text(yaml.safe_dump(params_dict(**(TINY | changes)), sort_keys=False))
    return path


def work_in(folder: Path, patch) -> None:
    """Make `folder` the working directory and its own `mlflow-test.db` the MLflow store, through
    `patch` (a pytest MonkeyPatch), as the stages run in a project folder."""
    patch.chdir(folder)
    patch.setenv("MLFLOW_TRACKING_URI", f"sqlite:///{folder}/mlflow-test.db")


def snapshot(*folders: Path) -> dict[str, bytes]:
    """Every file below the folders, by path: to check that a failed stage changed nothing."""
    return {str(p): p.read_bytes() for f in folders for p in Path(f).rglob("*") if p.is_file()}


DT = 0.1


def prepared(states: np.ndarray, commands: np.ndarray) -> tuple[pd.DataFrame, MinMaxScaler]:
    table = to_log(states, commands, DT)
    table["segment"] = 0
    return table, MinMaxScaler.fit(table, STATE_NAMES + CONTROL_NAMES)


def turning_run(seconds: float = 60.0) -> tuple[pd.DataFrame, MinMaxScaler]:
    """Straight at 1200 rpm, then a 15 deg rudder step: a turn that tightens."""
    n = round(seconds / DT)
    commands = np.tile([1200.0, 0.0, 0.0], (n, 1))
    commands[n // 4 :, 1] = math.radians(15)
    initial = np.zeros(15)
    initial[[2, 6, 12]] = 50.0, 2.0, 1200.0
    states, applied = simulate(VehicleModel(), initial, commands, DT, 5)
    return prepared(states, applied)
