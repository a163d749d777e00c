"""Online accuracy check and re-identification (the paper's Sec. 3.4, Fig. 6).

A log is replayed as the vehicle would receive it. Every `check_every_s` the current model is
scored on the last `window_s` seconds that have arrived (`monitor.scoring`); when its alarm rule
alarms (`monitor.detection`: the score above `sigma`, or the score's CUSUM), a change opens: from
then on the model in use at that alarm (the anchor) is re-identified (`fine_tune`: the family's
closed-form refit, then optionally epochs of the network with some original training windows
mixed in) on the data since the change, at most its newest `max_data_s` seconds, and the
candidate is swapped in only if it scores better on the newest `holdout_s` seconds, which it
did not train on. The change begins where, in the window that alarmed, the model's one-step
error rose (`change_start: change_point`, `monitor.scoring.change_point`; from the window's
start, `window`, the data held pre-change rows, and their refits kept alarming). It
re-identifies at every alarmed check, and after a swap also each time the data since the change
has doubled, alarm or not, until it spans `follow_s` seconds: 30 s pin a change's factors down
only roughly. Always from the anchor: a ridge refit iterated from its own result on the same
data sheds its penalty step by step (on the validation seeds the gray-box's chained refits
diverged on later rows).

The score is in units of the model's own validation error, so it needs no tuning on a new
vehicle: the larger of
  - the worst channel's one-step MSE over the window divided by that channel's validation MSE. A
    change shows in a few channels (surge after a thrust loss, yaw rate after a fin loss); the
    mean over all 12 would dilute it among the channels that sensor noise dominates;
  - the mean position error of `drift_s`-second open-loop rollouts from the window's rows,
    divided by the same on the validation data: a small persistent bias in the dynamics, lost
    in one step's noise, adds up along a rollout.
At time t the monitor reads only the rows with time <= t, and every window, rollout and training
set ends at or before t. Each check cleans, as `prepare` would, only the received rows it reads
(its window, and the data since the last re-identification) and CLEAN_MARGIN_S before them, on
the whole log's time grid and with the heading's unwrapping carried over from the last check
(`monitor.receiver`): a check costs what its span costs, not what the elapsed log costs, and
takes the decisions that cleaning the whole received log would (tests/unit/test_monitor.py).
"""

import copy
import json
import shutil
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import torch
from tqdm import tqdm

from auvid.data.windowing import load_windows
from auvid.models.base import Family
from auvid.models.checkpoint import load_checkpoint
from auvid.models.network import IdentificationLSTM
from auvid.models.training import (
    make_optimiser,
    predict_windows,
    rows_read,
    silence_unrecorded,
    train_epoch,
)
from auvid.monitor.detection import Detector
from auvid.monitor.receiver import CLEAN_MARGIN_S, Receiver
from auvid.monitor.scoring import (
    DRIFT_START_EVERY,
    Model,
    change_point,
    check_times,
    drift,
    score,
    span_windows,
)
from auvid.outputs import staged_files
from auvid.params import Monitor, Prepare
from auvid.tracking import log_training

EVENTS = ["t", "event", "score", "score_before", "since", "seconds"]  # events.csv


def calibrate(
    network: IdentificationLSTM,
    family: Family,
    val: dict[str, np.ndarray],
    ident: pd.DataFrame,
    drift_s: float,
) -> Model:
    """The model with its validation errors (the validation windows, and rollouts from them on
    the prepared identification log they come from)."""
    channel_mse = ((predict_windows(network, family, val) - val["targets"]) ** 2).mean(axis=0)
    if "present" in val:  # a state the log does not record is never scored (prepare.profile)
        channel_mse[~val["present"]] = np.inf
    time_step = rows_read(network, family, val["inputs"].shape[1])
    model = Model(network, family, channel_mse, 1.0, time_step)
    model.drift_m = drift(model, ident, val["t"][::DRIFT_START_EVERY], drift_s)
    return model


def load_model(
    path: str | Path,
    kind: str | None,
    windows_dir: str | Path,
    val_log: str | Path,
    drift_s: float,
) -> tuple[Model, tuple[np.ndarray, np.ndarray]]:
    """A checkpoint (of the family `kind`; None: any) calibrated on its validation windows
    (WINDOWS_DIR/val.npz and `val_log`, the prepared log they were cut from), and its original
    training arrays (WINDOWS_DIR/train.npz)."""
    network, family = load_checkpoint(path, kind)
    if family.name == "graybox":  # the alarm levels were set on its rollouts from the
        family.observer = None  # recorded state (docs/graybox.md, "The start state")
    val, train = (load_windows(Path(windows_dir) / f"{s}.npz") for s in ("val", "train"))
    model = calibrate(network, family, val, pd.read_csv(val_log), drift_s)
    return model, family.training_arrays(train, model.time_step)


@dataclass
class Reidentification:
    t: float  # when it ran (s of log time)
    since: float  # start of the data it trained on
    candidate: Model
    train_loss: list[float]
    windows: int  # new windows trained on
    original_windows: int  # original training windows mixed in
    seconds: float
    before: float  # the current model's score on the held-back seconds
    after: float  # the candidate's

    @property
    def swapped(self) -> bool:
        return self.after < self.before


def fine_tune(
    model: Model,
    windows: dict[str, np.ndarray],
    original: tuple[np.ndarray, np.ndarray],
    cfg: Monitor,
    seed: int,
) -> tuple[Model, list[float], int]:
    """A re-identified copy of the model: the family first re-identified in closed form
    (`Family.refit`: the hybrid's structured ridge, or the gray-box's coefficients, corrected by
    a ridge fit of the model's residual on the new windows; nothing for the paper's LSTM); then
    a network trains on from its weights for `cfg.epochs` on the new windows plus
    `cfg.original_share` as many of the original training arrays (inputs, targets). Returns it,
    its epoch losses and the number of original samples mixed in."""
    family, network = model.family, copy.deepcopy(model.network)
    if cfg.ridge_alpha is not None:
        family = family.refit(network, windows, model.time_step, cfg.ridge_alpha)
    if network is None:  # the gray-box: its refit is the re-identification
        return Model(None, family, model.channel_mse, model.drift_m, model.time_step), [], 0
    x_new, y_new = family.training_arrays(windows, model.time_step)
    silence_unrecorded(network, family.targets(windows))  # a copy does not keep the masks
    rng = np.random.default_rng(seed)
    count = min(len(original[0]), round(cfg.original_share * len(x_new)))
    pick = rng.choice(len(original[0]), size=count, replace=False)
    x = torch.from_numpy(np.concatenate([x_new, original[0][pick]]))
    y = torch.from_numpy(np.concatenate([y_new, original[1][pick]]))
    torch.manual_seed(seed)
    optimiser = make_optimiser(network, cfg.learning_rate)
    shuffle = torch.Generator().manual_seed(seed)
    batch = network.config.batch_size
    losses = [
        train_epoch(network, optimiser, x, y, batch, shuffle, family.loss)
        for _ in range(cfg.epochs)
    ]
    network.eval()
    return Model(network, family, model.channel_mse, model.drift_m, model.time_step), losses, count


def replay(
    log: pd.DataFrame,
    model: Model,
    original: tuple[np.ndarray, np.ndarray],
    cfg: Monitor,
    prepare: Prepare,
    seed: int,
    source: str = "the log",
    on_reidentify: Callable[[Reidentification], None] | None = None,
    fixed_lag: bool = True,
) -> tuple[pd.DataFrame, list[dict], Model]:
    """Replay a raw log (the log format, before cleaning) check by check. Returns the checks (t,
    the current model's score and its parts, the never-retrained model's, alarm, model version),
    the events (alarm, reidentify with swap or keep) and the model in use at the end.
    `fixed_lag` False cleans the whole received log at every check (the reference)."""
    first, times = log["t"].min(), check_times(log, cfg)
    active, version, since, alarmed, detector = model, 0, None, False, Detector(cfg)
    anchor, last_alarm = model, -np.inf  # a change's re-identifications start from the anchor
    follow = None  # after a swap: the seconds of data at which to re-identify again
    checks, events, receiver = [], [], Receiver(log, prepare, source)
    history = model.time_step * model.family.dt  # the rows before a window's last one
    for t in tqdm(times, desc=f"monitor {source}", unit="check", mininterval=5, leave=False):
        held = t - cfg.holdout_s  # a re-identification trains on (data_from, held]
        data_from = None if since is None else max(since, held - cfg.max_data_s)
        oldest = t - cfg.window_s if data_from is None else min(t - cfg.window_s, data_from)
        start = oldest - history - CLEAN_MARGIN_S if fixed_lag else -np.inf
        table = receiver.cleaned(start, t)  # what has arrived, from before what is read
        now = score(active, table, t - cfg.window_s, t, cfg.drift_s)
        base = now if version == 0 else score(model, table, t - cfg.window_s, t, cfg.drift_s)
        alarm = detector.update(now["score"])
        checks.append(
            {"t": t - first, "version": version, "alarm": alarm, **now}
            | {"statistic": detector.statistic}
            | {f"{k}_never_retrained": v for k, v in base.items() if k != "worst_channel"}
        )
        if alarm and not alarmed:
            events.append({"t": t - first, "event": "alarm", "score": now["score"]})
        if alarm and since is None:  # a change opens, seen by the window that ends now
            since, anchor, follow = t - cfg.window_s, active, None
            if cfg.change_start == "change_point":
                since = change_point(active, table, since, t)
        elif since is not None and follow is None and t - last_alarm >= cfg.max_data_s:
            since, anchor = None, active  # quiet for as long as a refit's data: it is over
        last_alarm, alarmed = t if alarm else last_alarm, alarm
        if since is None:
            continue
        due = follow is not None and held - since >= follow
        if not due and (not alarm or t - since < cfg.min_data_s):
            continue
        start, data_from = time.perf_counter(), max(since, held - cfg.max_data_s)
        trainable = span_windows(table, anchor, data_from, held)
        candidate, losses, mixed = fine_tune(anchor, trainable, original, cfg, seed + len(events))
        before = score(active, table, held, t, cfg.drift_s)["score"]
        after = score(candidate, table, held, t, cfg.drift_s)["score"]
        result = Reidentification(
            t - first,
            data_from - first,
            candidate,
            losses,
            len(trainable["t"]),
            mixed,
            time.perf_counter() - start,
            before,
            after,
        )
        events.append(
            {"t": t - first, "event": "swap" if result.swapped else "keep", "score": after}
            | {"score_before": before, "since": data_from - first, "seconds": result.seconds}
        )
        if on_reidentify is not None:
            on_reidentify(result)
        if result.swapped:
            active, version = candidate, version + 1
            detector.reset()
        data = held - since
        following = (result.swapped or follow is not None) and data < cfg.follow_s
        follow = min(2 * data, cfg.follow_s) if following else None
    return pd.DataFrame(checks), events, active


def reidentification_logger(cfg: Monitor, parent_run_id: str) -> Callable:
    """What `replay` calls after a re-identification: an MLflow run of it, nested under the
    monitor's, over its own span."""

    def log(r: Reidentification) -> None:
        end = time.time()
        metrics = {"score_before": r.before, "score_after": r.after, "seconds": r.seconds}
        metrics |= {"swapped": float(r.swapped), "data_s": r.t - r.since - cfg.holdout_s}
        run_params = {"t_s": r.t, "since_s": r.since, "epochs": cfg.epochs, "windows": r.windows}
        run_params["original_windows"] = r.original_windows
        series, span = {"train_loss": r.train_loss}, (end - r.seconds, end)
        name = f"reidentify t={r.t:.0f}s"
        log_training(name, run_params, series, metrics, [], span, None, parent_run_id)

    return log


def summary(
    checks: pd.DataFrame, events: list[dict], change_at: float | None, cfg: Monitor
) -> dict:
    """The figures of a replay: false alarms (alarmed checks whose window ends before the
    change), detection delay, the mean score and one-step MSE after the first swap and over the
    windows wholly after the change, with and without re-identification, and the cost of each
    re-identification against the seconds of data it covers."""
    out: dict = {"checks": len(checks), "alarms": int(checks["alarm"].sum())}
    runs = [e for e in events if e["event"] in ("swap", "keep")]
    out |= {"reidentifications": len(runs), "swaps": sum(e["event"] == "swap" for e in runs)}
    if runs:
        ratios = [e["seconds"] / (e["t"] - e["since"] - cfg.holdout_s) for e in runs]
        out["reidentify_seconds_max"] = max(e["seconds"] for e in runs)
        out["reidentify_seconds_per_data_second_max"] = max(ratios)
    if change_at is not None:
        before, after = checks[checks["t"] <= change_at], checks[checks["t"] > change_at]
        out |= {"change_at_s": change_at, "false_alarms": int(before["alarm"].sum())}
        detected = after[after["alarm"]]
        out["detection_delay_s"] = (
            float(detected["t"].iloc[0] - change_at) if len(detected) else None
        )
        changed = checks[checks["t"] - cfg.window_s >= change_at]
        out |= _compare("after_change", changed)
    swaps = [e["t"] for e in runs if e["event"] == "swap"]
    if swaps:
        out |= {"first_swap_s": swaps[0]} | _compare(
            "after_first_swap", checks[checks["t"] > swaps[0]]
        )
    return out


def _compare(name: str, checks: pd.DataFrame) -> dict:
    """Mean score and MSE of the checks, with re-identification and never retrained."""
    out = {}
    for key in ("score", "mse"):
        out[f"{name}_{key}"] = float(checks[key].mean())
        out[f"{name}_{key}_never_retrained"] = float(checks[f"{key}_never_retrained"].mean())
    out[f"{name}_score_reduction"] = out[f"{name}_score_never_retrained"] / out[f"{name}_score"]
    return out


def write_nothing_checked(source: str, model: str, model_path: str, out_dir: str) -> str:
    """The outputs of a monitor of a vehicle (`prepare.source`) that has no log of its own to
    check: the simulated changed log is another vehicle's. No checks, no events, the model
    unchanged, and the reason, returned and in details.json (the report prints it)."""
    reason = (
        f"the model is of {source}, and the simulated changed log is another vehicle's; "
        "set monitor.source to a log of this vehicle"
    )
    names = ["checks.csv", "events.csv", "details.json", "metrics.json"]
    with staged_files(model_path, *(Path(out_dir) / n for n in names)) as files:
        shutil.copyfile(model, files[0])
        pd.DataFrame(columns=["t", "score", "score_never_retrained"]).to_csv(files[1], index=False)
        pd.DataFrame(columns=EVENTS).to_csv(files[2], index=False)
        details = {"checks": 0, "alarms": 0, "reidentifications": 0, "swaps": 0}
        files[3].write_text(json.dumps(details | {"nothing_checked": reason}, indent=2) + "\n")
        files[4].write_text("{}\n")
    return reason
