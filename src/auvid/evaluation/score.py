"""Scoring a predictor the same way for every method of Tables 5-6: one-step metrics on a split's
windows, multi-step rollouts from the split's rows, and the one-step predicted series of the
fitting figures (10-13). The evaluate and compare stages read and write through here, so that
their outputs share one format.

Every score is taken against the recorded (noisy) states, the paper's targets, and, where the
prepared logs come with the simulator's noise-free truth, against the truth too (keys
`<split>_truth_*`, multi-step rows with `target` = truth): a one-step model gains on the recorded
targets by predicting the noise of the current reading, which a model of the dynamics should not
be rewarded for."""

import json
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pandas as pd

from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import TARGET_NAMES, load_windows, source_log, state_changes
from auvid.errors import AuvidError
from auvid.evaluation.metrics import headline, summarize
from auvid.evaluation.wholerun import run_path, run_rows, whole_run
from auvid.models.base import current_states
from auvid.models.rollout import Predictor, multistep_errors, rollout, start_rows
from auvid.outputs import staged_files
from auvid.physics.vehicle import STATE_NAMES

FILES = (
    "metrics.json",
    "details.json",
    "multistep.csv",
    "position_error_test.csv",  # multistep.csv's test rows, a column per curve: the DVC plot
    "series.csv",
    "trajectories.csv",
    "whole_run.csv",  # the test log's longest run simulated whole: errors per method and target
    "whole_run_paths.csv",  # and its path
)
N_PATHS = 4  # open-loop test trajectories drawn in the report, from evenly spaced start points
SPLITS = ("val", "test")  # the splits scored


def load_inputs(windows_dir: str, prepared_dir: str) -> tuple[dict, dict, dict]:
    """The val and test windows, the prepared logs they were cut from, and those logs' truth
    (by split; empty for a field log)."""
    windows = {s: load_windows(Path(windows_dir) / f"{s}.npz") for s in SPLITS}
    logs = {s: source_log(prepared_dir, s) for s in SPLITS}
    tables = {s: pd.read_csv(path) for s, path in logs.items()}
    truth = {s: path.with_name(path.stem + "_truth.csv") for s, path in logs.items()}
    truths = {s: pd.read_csv(path) for s, path in truth.items() if path.exists()}
    return windows, tables, truths


class Scores(NamedTuple):
    details: dict  # one-step metrics by split (and against the truth)
    rows: list[dict]  # multi-step errors: multistep.csv
    series: pd.DataFrame  # one-step predicted test states (Figures 10-13)
    paths: pd.DataFrame  # open-loop test positions from N_PATHS start points
    run_rows: list[dict]  # the whole test run's errors: whole_run.csv
    run: pd.DataFrame  # its simulated path


def write_scores(
    out_dir: str,
    metrics: dict,
    details: dict,
    rows: list,
    series: pd.DataFrame,
    paths: pd.DataFrame,
    run_rows: list[dict],
    runs: pd.DataFrame,
    tables: dict[str, pd.DataFrame] | None = None,
) -> None:
    """The outputs (FILES, and `tables` by file name), replacing the old ones together."""
    tables = tables or {}
    names = [*FILES, *tables]
    with staged_files(*(Path(out_dir) / name for name in names)) as staged:
        files = dict(zip(names, staged, strict=True))
        for name, table in tables.items():
            table.to_csv(files[name], index=False)
        files["metrics.json"].write_text(json.dumps(metrics, indent=2) + "\n")
        files["details.json"].write_text(json.dumps(details, indent=2) + "\n")
        pd.DataFrame(rows).to_csv(files["multistep.csv"], index=False)
        position_error_table(rows).to_csv(files["position_error_test.csv"], index=False)
        series.to_csv(files["series.csv"], index=False)
        paths.to_csv(files["trajectories.csv"], index=False)
        pd.DataFrame(run_rows).to_csv(files["whole_run.csv"], index=False)
        runs.to_csv(files["whole_run_paths.csv"], index=False, float_format="%.6g")


def position_error_table(rows: list[dict], split: str = "test") -> pd.DataFrame:
    """multistep.csv's position error of one split, plot-ready (DVC plots cannot filter rows):
    one row per horizon, one column `<method>_<target>` per curve, in the rows' order."""
    table = pd.DataFrame(rows)
    table = table[table["split"] == split]
    wide = table.pivot(index="horizon", columns=["method", "target"], values="position_error_m")
    wide = wide[list(dict.fromkeys(zip(table["method"], table["target"], strict=True)))]
    wide.columns = [f"{method}_{target}" for method, target in wide.columns]
    return wide.reset_index()


def score(
    name: str,
    predict: Predictor,
    time_step: int,
    windows: dict[str, dict[str, np.ndarray]],
    tables: dict[str, pd.DataFrame],
    scaler: MinMaxScaler,
    horizons: list[int],
    truths: dict[str, pd.DataFrame] | None = None,
) -> Scores:
    """The scores of one method (see `Scores`). Rollouts start at the split's window ends that
    leave room for the longest horizon, so every method and horizon is scored from the same
    start points."""
    span = scaler.select(TARGET_NAMES).span
    truths = truths or {}
    details, rows = {}, []
    for split, win in windows.items():
        last = current_states(win["inputs"], scaler)
        pred = predict(win["inputs"][:, -time_step:].astype(float), last)
        present = win.get("present")  # the states the log records: the only ones scored
        details |= summarize(split, pred, win["targets"], span, present)
        longest = max(horizons)
        ends = start_rows(tables[split], win["t"], 0)
        if len(ends) != len(win["t"]):
            raise AuvidError(
                f"the {split} windows do not match the prepared log they should come from; "
                "rebuild both (dvc repro)"
            )
        starts = start_rows(tables[split], win["t"], longest)
        if len(starts) == 0:
            raise AuvidError(
                f"common.horizons: no {split} window leaves room for {longest} steps ahead "
                f"({len(tables[split])} rows); shorten the longest horizon"
            )
        path, changes = rollout(predict, tables[split], scaler, starts, longest, time_step)
        references = {"recorded": tables[split]}
        if split in truths:
            truth = truths[split][list(STATE_NAMES)].to_numpy(dtype=float)
            true_changes = scaler.select(TARGET_NAMES).scale_change(state_changes(truth))
            details |= summarize(f"{split}_truth", pred, true_changes[ends], span, present)
            references["truth"] = truths[split]
        for target, reference in references.items():
            per_horizon = multistep_errors(
                path, changes, reference, scaler, starts, horizons, present
            )
            for row in per_horizon:
                rows.append({"method": name, "split": split, "target": target, **row})
        if split == "test":
            paths = test_paths(name, path, starts, tables["test"])
    test = tables["test"]
    starts = start_rows(test, windows["test"]["t"], 1)
    path, _ = rollout(predict, test, scaler, starts, 1, time_step)
    series = pd.DataFrame(path[:, 1], columns=[f"{s}_{name}" for s in STATE_NAMES])
    series.insert(0, "t", test["t"].to_numpy()[starts + 1])
    run = whole_run(predict, test, windows["test"]["t"], scaler, time_step)
    references = {"recorded": test} | ({"truth": truths["test"]} if "test" in truths else {})
    return Scores(
        details, rows, series, paths, run_rows(name, run, references), run_path(name, run)
    )


def open_loop_errors(
    predict: Predictor,
    time_step: int,
    windows: dict[str, np.ndarray],
    table: pd.DataFrame,
    scaler: MinMaxScaler,
    horizon: int,
) -> tuple[float, np.ndarray]:
    """Open-loop errors after `horizon` steps from a split's window ends, against the log it was
    cut from (recorded states): the mean position error (m) and the rms error of each of u..r
    (6,): what a choice among settings is made on."""
    starts = start_rows(table, windows["t"], horizon)
    if len(starts) == 0:
        raise AuvidError(f"no window leaves room for {horizon} steps ahead; shorten it")
    with np.errstate(over="ignore", invalid="ignore"):  # a diverged rollout scores inf or nan
        path, _ = rollout(predict, table, scaler, starts, horizon, time_step)
        error = path[:, horizon] - table[list(STATE_NAMES)].to_numpy(dtype=float)[starts + horizon]
        position = float(np.linalg.norm(error[:, :3], axis=1).mean())
        return position, np.sqrt((error[:, 6:] ** 2).mean(axis=0))


def test_paths(name: str, path: np.ndarray, starts: np.ndarray, test: pd.DataFrame) -> pd.DataFrame:
    """The open-loop paths of the report's figure: N_PATHS of the rolled-out states (n, H + 1, 12)
    from evenly spaced start points."""
    chosen = np.unique(np.linspace(0, len(starts) - 1, N_PATHS).round().astype(int))
    return open_loop_paths(name, path[chosen], test["t"].to_numpy()[starts[chosen]])


def open_loop_paths(method: str, states: np.ndarray, start_t: np.ndarray) -> pd.DataFrame:
    """Long format (method, start_t, step, x, y, z) of rolled-out states (n, H + 1, 12)."""
    n, steps = states.shape[:2]
    return pd.DataFrame(
        {
            "method": method,
            "start_t": np.repeat(start_t, steps),
            "step": np.tile(np.arange(steps), n),
            **{c: states[:, :, i].ravel() for i, c in enumerate("xyz")},
        }
    )


def reference_paths(paths: pd.DataFrame, reference: pd.DataFrame, method: str) -> pd.DataFrame:
    """The recorded (or true) positions along the same start points and steps as `paths`."""
    one = paths[paths["method"] == paths["method"].iloc[0]]
    k = np.searchsorted(reference["t"].to_numpy(), one["start_t"].to_numpy()) + one["step"]
    xyz = reference[["x", "y", "z"]].to_numpy()[k.to_numpy()]
    return one.assign(method=method, x=xyz[:, 0], y=xyz[:, 1], z=xyz[:, 2])


def method_headline(details: dict, rows: list[dict]) -> dict:
    """A method's DVC metrics: its one-step MSE (val, test) and its test position error at the
    longest horizon, against the recorded states; the rest is in details.json and
    multistep.csv."""
    longest = max(r["horizon"] for r in rows)
    (row,) = [
        r
        for r in rows
        if r["horizon"] == longest and r["target"] == "recorded" and r["split"] == "test"
    ]
    return headline(details, ["val_mse", "test_mse"]) | {
        f"test_position_error_m_h{longest}": row["position_error_m"]
    }


def true_series(test: pd.DataFrame, series: pd.DataFrame) -> pd.DataFrame:
    """The recorded test states at the times of a predicted series."""
    true = test.set_index("t").loc[series["t"], list(STATE_NAMES)].reset_index(drop=True)
    return pd.concat([series[["t"]], true.add_suffix("_true")], axis=1)
