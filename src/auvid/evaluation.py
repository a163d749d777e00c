"""Scoring a predictor the same way for every method of Tables 5-6: one-step metrics on a split's
windows, multi-step rollouts from the split's rows, and the one-step predicted series of the
fitting figures (10-13). The evaluate and compare stages read and write through here, so that
their outputs share one format."""

import json
from pathlib import Path

import numpy as np
import pandas as pd

from auvid.errors import AuvidError
from auvid.metrics import summarize
from auvid.outputs import staged_files
from auvid.rollout import Predictor, multistep_errors, rollout, start_rows
from auvid.scaling import MinMaxScaler
from auvid.vehicle import STATE_NAMES
from auvid.windowing import FEATURE_NAMES, TARGET_NAMES, load_windows

HEADLINE = ("mae", "mse", "rmse")
FILES = ("metrics.json", "details.json", "multistep.csv", "series.csv")
SPLITS = {"val": "ident.csv", "test": "test.csv"}  # split: the prepared log its windows come from


def load_inputs(windows_dir: str, prepared_dir: str) -> tuple[dict, dict]:
    """The val and test windows and the prepared logs they were cut from."""
    windows = {s: load_windows(Path(windows_dir) / f"{s}.npz") for s in SPLITS}
    tables = {s: pd.read_csv(Path(prepared_dir) / name) for s, name in SPLITS.items()}
    return windows, tables


def write_scores(out_dir: str, metrics: dict, details: dict, rows: list, series) -> None:
    """The four outputs, replacing the old ones together."""
    with staged_files(*(Path(out_dir) / name for name in FILES)) as staged:
        files = dict(zip(FILES, staged, strict=True))
        files["metrics.json"].write_text(json.dumps(metrics, indent=2) + "\n")
        files["details.json"].write_text(json.dumps(details, indent=2) + "\n")
        pd.DataFrame(rows).to_csv(files["multistep.csv"], index=False)
        series.to_csv(files["series.csv"], index=False)


def score(
    name: str,
    predict: Predictor,
    time_step: int,
    windows: dict[str, dict[str, np.ndarray]],
    tables: dict[str, pd.DataFrame],
    scaler: MinMaxScaler,
    horizons: list[int],
) -> tuple[dict, list[dict], pd.DataFrame]:
    """(metrics by split, multi-step rows, one-step predicted test states) of one method.
    Rollouts start at the split's window ends that leave room for the longest horizon, so every
    method and horizon is scored from the same start points."""
    span = scaler.select(TARGET_NAMES).span
    details, rows = {}, []
    for split, win in windows.items():
        states = scaler.select(FEATURE_NAMES).inverse(win["inputs"][:, -1].astype(float))
        last = np.concatenate([np.zeros((len(states), 3)), states[:, :9]], axis=1)
        pred = predict(win["inputs"][:, -time_step:].astype(float), last)
        details |= summarize(split, pred, win["targets"], span)
        longest, window_length = max(horizons), win["inputs"].shape[1]
        if len(start_rows(tables[split], win["t"], 0, window_length)) != len(win["t"]):
            raise AuvidError(
                f"the {split} windows do not match the prepared log they should come from; "
                "rebuild both (dvc repro)"
            )
        starts = start_rows(tables[split], win["t"], longest, window_length)
        if len(starts) == 0:
            raise AuvidError(
                f"evaluate.horizons: no {split} window leaves room for {longest} steps ahead "
                f"({len(tables[split])} rows); shorten the longest horizon"
            )
        path, changes = rollout(predict, tables[split], scaler, starts, longest, time_step)
        for row in multistep_errors(path, changes, tables[split], scaler, starts, horizons):
            rows.append({"method": name, "split": split, **row})
    test = tables["test"]
    starts = start_rows(test, windows["test"]["t"], 1, windows["test"]["inputs"].shape[1])
    path, _ = rollout(predict, test, scaler, starts, 1, time_step)
    series = pd.DataFrame(path[:, 1], columns=[f"{s}_{name}" for s in STATE_NAMES])
    series.insert(0, "t", test["t"].to_numpy()[starts + 1])
    return details, rows, series


def headline(details: dict, rows: list[dict]) -> dict:
    """The metrics `dvc metrics show` lists: overall one-step errors and the longest rollout."""
    out = {k: v for k, v in details.items() if k.split("_", 1)[1] in HEADLINE}
    longest = max(r["horizon"] for r in rows)
    for row in rows:
        if row["horizon"] == longest:
            out[f"{row['split']}_m_h{row['horizon']}"] = row["m_h"]
            out[f"{row['split']}_position_error_m_h{row['horizon']}"] = row["position_error_m"]
    return out


def true_series(test: pd.DataFrame, series: pd.DataFrame) -> pd.DataFrame:
    """The recorded test states at the times of a predicted series."""
    true = test.set_index("t").loc[series["t"], list(STATE_NAMES)].reset_index(drop=True)
    return pd.concat([series[["t"]], true.add_suffix("_true")], axis=1)
