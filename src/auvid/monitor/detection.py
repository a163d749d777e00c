"""The monitor's alarm rules on its score (monitor.online), and their levels for a target
false-alarm rate.

- `threshold`: an alarm while the score exceeds `sigma` (the paper's rule).
- `cusum`: a one-sided CUSUM of the log score, S_k = max(0, S_{k-1} + ln(score_k / reference)),
  an alarm while S_k exceeds `cusum_threshold`. A score above `reference` adds evidence, one
  below takes it away, so a change that keeps the score a little high is found over a few
  checks, and a single high check of an unchanged vehicle is not an alarm. The statistic
  restarts at 0 when a re-identified model is swapped in.

A rule's level for a false-alarm rate is read off unchanged logs (`level_for_rate`): the lowest
level at which the rule alarms at most rate x hours times (an alarm: a check that alarms after
one that did not).
"""

import numpy as np

from auvid.params import Monitor


class Detector:
    """The alarm rule of `cfg.test`, updated check by check."""

    def __init__(self, cfg: Monitor, level: float | None = None):
        self.cusum = cfg.test == "cusum"
        default = cfg.cusum_threshold if self.cusum else cfg.sigma
        self.reference, self.level = cfg.cusum_reference, default if level is None else level
        self.statistic = 0.0

    def update(self, score: float) -> bool:
        """The statistic after this check's score (nan: unchanged), and whether it alarms."""
        if not self.cusum:
            self.statistic = score
        elif not np.isnan(score):
            self.statistic = max(0.0, self.statistic + np.log(score / self.reference))
        return bool(self.statistic > self.level)

    def reset(self) -> None:
        self.statistic = 0.0


def statistic(scores: np.ndarray, cfg: Monitor) -> np.ndarray:
    """The rule's statistic over a log's checks, never reset (the model as identified)."""
    detector = Detector(cfg)
    out = np.empty(len(scores))
    for i, s in enumerate(scores):
        detector.update(s)
        out[i] = detector.statistic
    return out


def alarm_count(stat: np.ndarray, level: float) -> int:
    """Alarms at `level`: checks above it after one that was not."""
    above = stat > level
    return int(above[0] + (above[1:] & ~above[:-1]).sum()) if len(stat) else 0


def level_for_rate(stats: list[np.ndarray], hours: float, rate: float) -> float:
    """The lowest level (one of the statistics' values) at which the statistics of unchanged
    logs, `hours` long in all, alarm at most floor(rate x hours) times."""
    allowed = int(np.floor(rate * hours + 1e-9))
    level = np.inf
    for candidate in np.unique(np.concatenate(stats))[::-1]:
        if sum(alarm_count(s, candidate) for s in stats) > allowed:
            break
        level = float(candidate)
    return level


def first_alarm_after(t: np.ndarray, stat: np.ndarray, level: float, at: float) -> float:
    """Seconds from `at` to the first check after it that alarms (nan: none does)."""
    late = (t > at) & (stat > level)
    return float(t[late][0] - at) if late.any() else float("nan")
