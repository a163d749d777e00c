"""The log as a vehicle receives it: at each check, the received rows a check reads cleaned as
`prepare` would, over a fixed lag, so that a check costs what its span costs, not what the
elapsed log costs (monitor.online)."""

import numpy as np
import pandas as pd

from auvid.data.cleaning import clean_log
from auvid.params import Prepare

CLEAN_MARGIN_S = 30.0  # cleaned before a check's oldest row: the filters' reach (a spike window,
# a bridged gap, a frozen run) and readings enough for a channel's statistics (is it noisy?)


class Receiver:
    """The raw log as the vehicle receives it, cleaned at each check from a given time on."""

    def __init__(self, log: pd.DataFrame, prepare: Prepare, source: str):
        self.log = log.iloc[np.argsort(log["t"].to_numpy(), kind="stable")]  # no time: last
        self.times, self.prepare, self.source = self.log["t"].to_numpy(), prepare, source
        self.origin, self.last = float(np.nanmin(self.times)), None

    def cleaned(self, start: float, until: float) -> pd.DataFrame:
        """The rows received by `until` with a time from `start` on, cleaned (-inf: all)."""
        lo, hi = np.searchsorted(self.times, [start, until + 1e-9])
        rows = self.log.iloc[lo:hi]
        table, _ = clean_log(rows, self.prepare, self.source, self.origin)
        if self.last is not None:  # the heading as the last check unwrapped it
            same = np.intersect1d(table["t"], self.last["t"])
            if len(same):
                at = same[-1]
                jump = self.last.loc[self.last["t"] == at, "psi"].iloc[0]
                jump -= table.loc[table["t"] == at, "psi"].iloc[0]
                table["psi"] += 2 * np.pi * np.round(jump / (2 * np.pi))
        self.last = table
        return table
