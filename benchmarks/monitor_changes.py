"""The monitor over change kinds and simulation seeds, with the models the pipeline built.

    python benchmarks/monitor_changes.py [--seeds 2022 4 5 6] [--change thrust=0.7 mass=1.5]
        [--set ridge_alpha=0.1 epochs=5] [--out benchmarks/monitor_changes.csv]

For each change and seed it simulates a changed-vehicle log as the simulate stage does (params.yaml
`simulate`, the change at `simulate.change.at_s`; seed 2022 is the pipeline's own log; seeds 1-3
chose the monitor's defaults, so the reported ones are 2022 and 4-6) and replays it with
`monitor` params (`--set` overrides some) and the model of `monitor.model` (models/*.pt,
data/windows, data/prepared: run `dvc repro train_hybrid` first). Writes OUT, one row per change
and seed: false alarms before the change and the highest score there, the detection delay, the
re-identifications and swaps, the mean score over the windows wholly after the change and after
the first swap, with and without re-identification, the worst re-identification time per
second of data, and the 10 s position error of the model in use at the replay's end on the
changed vehicle beside the never-retrained model's there and on the unchanged vehicle, all on
another log of the same change that the replay never read (seed + FRESH_SEED: a fixed set of
rows, where the rows after the last swap moved with the swaps; `position_errors`); and OUT with
the suffix .medians.csv: their medians over the seeds per change, and the ratio.
"""

import argparse
import os
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd
import torch
import yaml

from auvid.data.cleaning import clean_log, read_source
from auvid.data.logformat import write_log
from auvid.models.device import pick_device
from auvid.monitor.online import load_model, replay, summary
from auvid.monitor.scoring import DRIFT_START_EVERY, Model, drift
from auvid.params import Monitor, Params, load_params
from auvid.physics.simulation import changed_trial

UNCHANGED = {"thrust": 1.0, "rudder": 1.0, "mass": 1.0}
FRESH_SEED = 10_000  # the position errors of seed s are measured on the log of s + FRESH_SEED
# the monitor settings each row records
RECORDED = (
    "model",
    "sigma",
    "ridge_alpha",
    "epochs",
    "change_start",
    "min_data_s",
    "original_share",
    "holdout_s",
    "follow_s",
    "max_data_s",
)


def changed_log(params: Params, change: str, seed: int) -> pd.DataFrame:
    """The recorded changed-vehicle log of `change` ("thrust=0.7": one multiplier, the others 1)
    and `seed`, as the simulate stage writes data/raw/changed_recorded.csv for its own seed."""
    sim = params.simulate
    name, factor = change.split("=")
    factors = sim.change.model_copy(update=UNCHANGED | {name: float(factor)})
    _, recorded, _ = changed_trial(sim, factors, seed)
    with tempfile.TemporaryDirectory() as tmp:  # through the CSV, as the stage reads its log
        path = Path(tmp) / "changed_recorded.csv"
        write_log(recorded, path)
        return read_source(path, params.prepare, field=False)


def pipeline_model(params: Params, cfg: Monitor) -> tuple[Model, tuple[np.ndarray, np.ndarray]]:
    """The model of `monitor.model`, calibrated on its validation split as the stage does, on
    one torch thread (OMP_NUM_THREADS overrides): with two each on a busy 2-core machine, one
    replay took over 17 minutes, with one 42 s."""
    pick_device("cpu")
    torch.set_num_threads(int(os.environ.get("OMP_NUM_THREADS") or 1))
    path, kind = {
        "hybrid": ("models/hybrid.pt", "hybrid"),
        "optimized": ("models/best.pt", "lstm"),
        "graybox": ("models/graybox.pt", "graybox"),
    }[cfg.model]
    return load_model(path, kind, "data/windows", "data/prepared/ident.csv", cfg.drift_s)


def replay_row(
    log: pd.DataFrame,
    model: Model,
    original: tuple[np.ndarray, np.ndarray],
    cfg: Monitor,
    params: Params,
    fresh: pd.DataFrame | None = None,
) -> tuple[dict, pd.DataFrame]:
    """One replay's figures (`monitor.summary`, plus the highest score before the change and
    the replay's seconds), with `fresh` (a log of the same change never replayed) the position
    errors on it (`position_errors`), and the checks."""
    at, start = params.simulate.change.at_s, time.perf_counter()
    checks, events, final = replay(log, model, original, cfg, params.prepare, params.seed)
    m = summary(checks, events, at, cfg)
    row = {
        "false_alarms": m["false_alarms"],
        "max_score_before_change": float(checks.loc[checks["t"] <= at, "score"].max()),
        "delay_s": m["detection_delay_s"],
        "reidentifications": m["reidentifications"],
        "swaps": m["swaps"],
        "first_swap_s": m.get("first_swap_s"),
        "after_change_score": m["after_change_score"],
        "after_change_never_retrained": m["after_change_score_never_retrained"],
        "after_swap_score": m.get("after_first_swap_score"),
        "after_swap_never_retrained": m.get("after_first_swap_score_never_retrained"),
        "after_swap_reduction": m.get("after_first_swap_score_reduction"),
        "worst_s_per_data_s": m.get("reidentify_seconds_per_data_second_max"),
        "replay_s": round(time.perf_counter() - start, 1),
    }
    if fresh is not None:
        row |= position_errors(fresh, model, final, at, params)
    return row, checks


def position_errors(
    fresh: pd.DataFrame, model: Model, final: Model, at: float, params: Params
) -> dict:
    """The mean position error after 10 s of open-loop rollout (against the recorded log) on
    `fresh`, a log of the same change with its own excitation that the replay never read: of
    the model in use at the replay's end and of the never-retrained model, from every 5th row
    after its change, and of the never-retrained model on the unchanged vehicle before it."""
    table, _ = clean_log(fresh, params.prepare)
    times = table["t"].to_numpy()
    t = times - fresh["t"].min()
    after = times[t > at][::DRIFT_START_EVERY]
    before = times[t < at - 10.0][::DRIFT_START_EVERY]
    return {
        "position_10s_reidentified_m": drift(final, table, after, 10.0),
        "position_10s_never_retrained_m": drift(model, table, after, 10.0),
        "position_10s_unchanged_m": drift(model, table, before, 10.0),
    }


def medians(table: pd.DataFrame) -> pd.DataFrame:
    """Per change, the medians over the seeds of the delay, the three position errors and the
    ratio of the re-identified model's to the unchanged model's on the unchanged vehicle."""
    positions = [c for c in table.columns if c.startswith("position_10s_")]
    ratio = table["position_10s_reidentified_m"] / table["position_10s_unchanged_m"]
    columns = table[["change", "delay_s", *positions]].assign(ratio=ratio)
    return columns.groupby("change", sort=False).median()


def with_overrides(cfg: Monitor, overrides: list[str]) -> Monitor:
    """`monitor` params with KEY=VALUE overrides (values read as YAML: 0.1, 5, null), checked."""
    update = {k: yaml.safe_load(v) for k, v in (o.split("=", 1) for o in overrides)}
    return Monitor.model_validate(cfg.model_dump() | update)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[2022, 4, 5, 6])
    parser.add_argument("--change", nargs="+", default=["thrust=0.7", "rudder=0.3", "mass=1.5"])
    parser.add_argument("--set", nargs="*", default=[], metavar="KEY=VALUE")
    parser.add_argument("--out", default="benchmarks/monitor_changes.csv")
    args = parser.parse_args()
    params = load_params()
    cfg = with_overrides(params.monitor, args.set)
    model, original = pipeline_model(params, cfg)
    rows = []
    for change in args.change:
        for seed in args.seeds:
            log, fresh = (changed_log(params, change, s) for s in (seed, seed + FRESH_SEED))
            row, _ = replay_row(log, model, original, cfg, params, fresh)
            rows.append({"change": change, "seed": seed} | row)
            print(f"{change} seed {seed}: {row}", flush=True)
    table = pd.DataFrame(rows)
    for key in RECORDED:
        table[key] = getattr(cfg, key)
    table.to_csv(args.out, index=False)
    summary = medians(table)
    summary.to_csv(Path(args.out).with_suffix(".medians.csv"))
    print(f"{cfg.model} model, change at {params.simulate.change.at_s:g} s, sigma {cfg.sigma:g}:")
    print(table.drop(columns=["model"]).round(3).to_string(index=False))
    print(summary.round(4).to_string())
    print(f"-> {args.out}")


if __name__ == "__main__":
    main()
