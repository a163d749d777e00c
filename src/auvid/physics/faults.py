"""Turn a recorded log into a faulty field-like one, with the truth about every fault injected,
so that the cleaning stage can be tested against faults whose positions are known."""

import numpy as np
import pandas as pd

from auvid.errors import AuvidError
from auvid.params import Faults
from auvid.physics.vehicle import STATE_NAMES


def inject_faults(
    log: pd.DataFrame, cfg: Faults, rng: np.random.Generator
) -> tuple[pd.DataFrame, dict]:
    """Return (faulty log, record): the record has the number of each kind of fault (`counts`)
    and every fault (`faults`: kind, the time of the row in the clean log, and the channel).

    Each fault gets its own slot of rows, far enough from the others that they never overlap:
    dropouts (every sensor channel NaN), spikes (one channel off by `spike_size` standard
    deviations), frozen readings (one channel repeats its last value), duplicated rows and rows
    swapped with their successor. Timestamps get white jitter.
    """
    n = len(log)
    counts = {
        "dropout": round(cfg.dropout_rate * n),
        "spike": round(cfg.spike_rate * n),
        "frozen": cfg.frozen_runs,
        "duplicate": round(cfg.duplicate_rate * n),
        "out_of_order": round(cfg.out_of_order_rate * n),
    }
    width = cfg.frozen_length + 4
    slots = (n - 1) // width
    if sum(counts.values()) > slots:
        raise AuvidError(
            f"simulate.faults: {sum(counts.values())} faults do not fit in {n} rows "
            f"({slots} slots of {width}); lower the rates or frozen_runs"
        )
    starts = iter(rng.choice(slots, size=sum(counts.values()), replace=False) * width + 2)
    at = {kind: sorted(next(starts) for _ in range(k)) for kind, k in counts.items()}

    faulty = log.copy()
    sensors = faulty[list(STATE_NAMES)].to_numpy(copy=True)
    scale = sensors.std(axis=0)
    times = log["t"].to_numpy()
    row_faults = [(kind, k) for kind in ("dropout", "duplicate", "out_of_order") for k in at[kind]]
    faults = [{"kind": kind, "t": float(times[k]), "column": None} for kind, k in row_faults]
    sensors[at["dropout"], :] = np.nan
    for k in at["spike"]:
        j = rng.integers(len(STATE_NAMES))
        sensors[k, j] += rng.choice([-1.0, 1.0]) * cfg.spike_size * scale[j]
        faults.append({"kind": "spike", "t": float(times[k]), "column": STATE_NAMES[j]})
    for k in at["frozen"]:
        j = rng.integers(len(STATE_NAMES))
        sensors[k : k + cfg.frozen_length, j] = sensors[k - 1, j]
        for row in range(k, k + cfg.frozen_length):
            faults.append({"kind": "frozen", "t": float(times[row]), "column": STATE_NAMES[j]})
    faulty[list(STATE_NAMES)] = sensors
    faulty["t"] += rng.normal(0.0, cfg.time_jitter_s, n)

    order = np.arange(n)
    for k in at["out_of_order"]:
        order[[k, k + 1]] = order[[k + 1, k]]
    duplicates = np.array(at["duplicate"], dtype=int)  # slots never overlap, so row d sits at d
    order = np.insert(order, duplicates + 1, duplicates)
    counts["frozen_cells"] = cfg.frozen_runs * cfg.frozen_length
    faults.sort(key=lambda f: f["t"])
    return faulty.iloc[order].reset_index(drop=True), {"counts": counts, "faults": faults}
