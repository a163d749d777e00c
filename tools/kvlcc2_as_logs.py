"""Write the KVLCC2 tank trials as two CSV logs of a ship's logger, for the main pipeline.

The trials (data/external/kvlcc2_hsva/, read as vessels/ reads them) become
data/external/kvlcc2_ident.csv (the six `ident` trials of vessels/kvlcc2/params.yaml, then its
`val` trial, Z_10_05) and data/external/kvlcc2_test.csv (its two `test` trials), each trial 5 s
after the last, so that every trial is a segment of its own (windows never cross one). Only the
surface channels are written: t x y psi u v r n delta_r (SI units, n in rev/s).

    python tools/kvlcc2_as_logs.py
    dvc exp run -S prepare.source=data/external/kvlcc2_ident.csv \\
        -S prepare.test_source=data/external/kvlcc2_test.csv -S prepare.profile=surface \\
        -S prepare.propeller_unit=rps -S window.n_train=9366 -S search.max_trainings=10

`window.n_train: 9366` is the windows of the six ident trials after cleaning, so that Z_10_05
alone validates; 10 trainings keep the search near 10 minutes on 2 cores (the windows are 2.3
times the simulated log's). README, "Your own vehicle's logs", gives what that run measured.
"""

from pathlib import Path

import numpy as np
import pandas as pd

from auvid.data.hsva import read_hsva

TRIALS = Path("data/external/kvlcc2_hsva")
IDENT = ["Z_10_01", "Z_10_10_P", "Z_15_01", "Z_20_05", "Z_25_05", "Z_30_05", "Z_10_05"]
TEST = ["Z_15_05", "Z_20_10_S"]
CHANNELS = ["t", "x", "y", "psi", "u", "v", "r", "n", "delta_r"]
GAP_S = 5.0  # longer than prepare.max_gap_s: a new segment


def one_log(names: list[str]) -> pd.DataFrame:
    parts, start = [], 0.0
    for name in names:
        trial = read_hsva(TRIALS / f"HSVA_CPMC_KVLCC2_{name}.dat")
        trial["t"] = np.round(trial["t"] - trial["t"].iloc[0] + start, 4)
        start = float(np.ceil(trial["t"].iloc[-1] + GAP_S))
        parts.append(trial[CHANNELS])
    return pd.concat(parts, ignore_index=True)


if __name__ == "__main__":
    for names, out in [(IDENT, "kvlcc2_ident.csv"), (TEST, "kvlcc2_test.csv")]:
        one_log(names).to_csv(Path("data/external") / out, index=False)
        print(f"{' '.join(names)} -> data/external/{out}")
