"""The monitor's score of a model on the rows it has received (its definition: monitor.online),
for one check or for many at once: the rows, windows and rollouts that checks share are
predicted once (`check_scores`), so that a mission's checks are scored in seconds.
"""

from dataclasses import dataclass

import numpy as np
import pandas as pd

from auvid.data.cleaning import clean_log
from auvid.data.windowing import TARGET_NAMES, make_windows
from auvid.models.base import Family
from auvid.models.network import IdentificationLSTM
from auvid.models.rollout import Predictor, rollout, start_rows
from auvid.models.training import predict_windows, predictor
from auvid.params import Monitor, Prepare

DRIFT_START_EVERY = 5  # rows between rollout starts: neighbouring rollouts are nearly the same
CHUNK_CHECKS = 100  # checks scored together: their rows, windows and rollouts in memory at once


@dataclass
class Model:
    """A model as the monitor uses it, with its validation errors: the scale of every score."""

    network: IdentificationLSTM | None  # None: a family identified in closed form (gray-box)
    family: Family
    channel_mse: np.ndarray  # (12,) one-step validation MSE per normalised change; inf: unrecorded
    drift_m: float  # mean position error of a drift_s rollout on the validation data
    time_step: int  # rows a prediction reads: the network's, or the whole window

    @property
    def predict(self) -> Predictor:
        return predictor(self.network, self.family)


def drift_errors(model: Model, table: pd.DataFrame, starts: np.ndarray, steps: int) -> np.ndarray:
    """Position error (m) after `steps` of open-loop rollout from each row in `starts`."""
    if len(starts) == 0:
        return np.zeros(0)
    scaler = model.family.scaler
    states, _ = rollout(model.predict, table, scaler, starts, steps, model.time_step)
    recorded = table[["x", "y", "z"]].to_numpy(dtype=float)[starts + steps]
    return np.linalg.norm(states[:, steps, :3] - recorded, axis=-1)


def drift(model: Model, table: pd.DataFrame, times: np.ndarray, seconds: float) -> float:
    """Mean position error (m) after `seconds` of open-loop rollout from the rows at `times`."""
    steps = round(seconds / model.family.dt)
    errors = drift_errors(model, table, start_rows(table, times, steps), steps)
    return float(errors.mean()) if len(errors) else float("nan")


def span_windows(
    table: pd.DataFrame, model: Model, since: float, until: float
) -> dict[str, np.ndarray]:
    """The windows of the model's time step whose last row lies after `since` and whose next row
    (the target) has arrived by `until`."""
    history = model.time_step * model.family.dt + 1e-9
    rows = table[(table["t"] > since - history) & (table["t"] <= until)]
    windows = make_windows(rows.reset_index(drop=True), model.family.scaler, model.time_step)
    keep = windows["t"] > since
    return {k: v[keep] for k, v in windows.items()}


def change_point(model: Model, table: pd.DataFrame, since: float, until: float) -> float:
    """Where in the rows since < t <= until the model's one-step error stepped up: the time of
    the last row before the split that best divides the worst channel's normalised squared
    errors into a lower and a higher mean (the least-squares change point of a mean shift)."""
    windows = span_windows(table, model, since, until)
    if len(windows["t"]) < 3:
        return since
    errors = (predict_windows(model.network, model.family, windows) - windows["targets"]) ** 2
    ratio = errors / model.channel_mse
    worst = ratio[:, int(np.argmax(ratio.mean(axis=0)))]
    n, k = len(worst), np.arange(1, len(worst))
    head = np.cumsum(worst)[:-1]
    shift = head / k - (worst.sum() - head) / (n - k)  # mean before the split minus after
    split = np.where(shift < 0, shift**2 * k * (n - k) / n, 0.0)  # a rise only
    return float(windows["t"][int(np.argmax(split))]) if split.max() > 0 else since


def score(model: Model, table: pd.DataFrame, since: float, until: float, drift_s: float) -> dict:
    """The score of the rows since < t <= until (see monitor.online), its two parts, the worst
    channel and the plain one-step MSE over all 12 changes (the recorded ones)."""
    return check_scores(model, table, np.array([since]), np.array([until]), drift_s)[0]


def check_scores(
    model: Model, table: pd.DataFrame, sinces: np.ndarray, untils: np.ndarray, drift_s: float
) -> list[dict]:
    """`score` of each span (sinces[i], untils[i]], the spans in time order: each chunk of
    CHUNK_CHECKS spans predicts its windows and rolls out from its start rows once."""
    out = []
    for lo in range(0, len(untils), CHUNK_CHECKS):
        chunk = slice(lo, lo + CHUNK_CHECKS)
        out += _chunk_scores(model, table, sinces[chunk], untils[chunk], drift_s)
    return out


def _chunk_scores(
    model: Model, table: pd.DataFrame, sinces: np.ndarray, untils: np.ndarray, drift_s: float
) -> list[dict]:
    history = model.time_step * model.family.dt + 1e-9
    rows = table[(table["t"] > sinces.min() - history) & (table["t"] <= untils.max())]
    rows = rows.reset_index(drop=True)
    windows = make_windows(rows, model.family.scaler, model.time_step)
    t, times = windows["t"], rows["t"].to_numpy()
    arrived = times[np.searchsorted(times, t) + 1]  # each window's target row
    errors = (predict_windows(model.network, model.family, windows) - windows["targets"]) ** 2
    spans = [(t > since) & (arrived <= until) for since, until in zip(sinces, untils, strict=True)]
    starts = [
        t[span & (t <= until - drift_s + 1e-9)][::DRIFT_START_EVERY]
        for span, until in zip(spans, untils, strict=True)
    ]
    steps = round(drift_s / model.family.dt)
    rows_of = start_rows(rows, np.unique(np.concatenate(starts)), steps)
    at = dict(zip(times[rows_of], drift_errors(model, rows, rows_of, steps), strict=True))
    out = []
    for span, start in zip(spans, starts, strict=True):
        if not span.any():
            out.append({"score": np.nan, "one_step": np.nan, "drift": np.nan, "mse": np.nan})
            continue
        ratio = errors[span].mean(axis=0) / model.channel_mse
        moved = [at[s] for s in start if s in at]
        drift_ratio = (np.mean(moved) if moved else np.nan) / model.drift_m
        worst = int(np.argmax(ratio))
        out.append(
            {
                "score": float(np.nanmax([ratio[worst], drift_ratio])),
                "one_step": float(ratio[worst]),
                "drift": float(drift_ratio),
                "mse": float(errors[span][:, np.isfinite(model.channel_mse)].mean()),
                "worst_channel": TARGET_NAMES[worst],
            }
        )
    return out


def check_times(log: pd.DataFrame, cfg: Monitor) -> np.ndarray:
    """The log times (s) of the monitor's checks: every check_every_s, from one window in."""
    first = log["t"].min()
    return first + np.arange(cfg.window_s, log["t"].max() - first + 1e-9, cfg.check_every_s)


def unretrained_scores(
    model: Model, log: pd.DataFrame, cfg: Monitor, prepare: Prepare, source: str = "the log"
) -> pd.DataFrame:
    """The score of the model as identified at every check of a raw log (t from the log's
    start, score and its parts), the log cleaned once as a whole: what a replay's checks score
    until its first re-identification, in seconds for an hour of log (benchmarks)."""
    table, _ = clean_log(log, prepare, source)
    untils = check_times(log, cfg)
    scores = check_scores(model, table, untils - cfg.window_s, untils, cfg.drift_s)
    return pd.DataFrame(scores).assign(t=untils - log["t"].min())
