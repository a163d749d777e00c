"""What a vessel's whole-trial simulation costs, the figure that sets how long `make kvlcc2` takes:
the identify stage scores 100 gray-box candidates, each by 7 folds of replays (the measured
rudder, the zigzag rule and 7-12 replays of the yaw-balance search), every replay a step of
`models/rollout` per row of the trial.

    python benchmarks/vessel_replay.py [--params vessels/kvlcc2/params.yaml]
        [--identified reports/kvlcc2/identify]

Prints, for the chosen gray-box and linear model of IDENTIFIED/models.json, the microseconds per
simulated row of a replay of each `test` trial (`zigzag.replay`), and the seconds one candidate's
folds take (`trialfolds.fold_scores`, one process) for the linear and the chosen library.
"""

import argparse
import json
import time
from pathlib import Path

import pandas as pd

from auvid.data.runs import read_trials
from auvid.evaluation.trialfolds import chosen_candidate, fold_scores
from auvid.evaluation.zigzag import UNIT, replay
from auvid.models.graybox import GrayboxFamily
from auvid.vesselparams import load_vessel_params


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--params", default="vessels/kvlcc2/params.yaml")
    parser.add_argument("--identified", default="reports/kvlcc2/identify")
    args = parser.parse_args()
    params = load_vessel_params(args.params)
    trials = read_trials(params)
    stored = json.loads((Path(args.identified) / "models.json").read_text())
    selection = pd.read_csv(Path(args.identified) / "selection.csv")
    for name in ("graybox", "linear"):
        model = None, GrayboxFamily.from_dict(stored[name], UNIT)
        for trial in (t for t in trials if t.role == "test"):
            started = time.perf_counter()
            replay(model, trial)
            per_row = (time.perf_counter() - started) / len(trial.table) * 1e6
            print(f"{name} replay of {trial.name}: {per_row:.1f} us a row")
        candidate = chosen_candidate(selection, name)
        started = time.perf_counter()
        fold_scores(trials, candidate, params.graybox.selection, params.graybox.balance)
        print(f"{name}: one candidate's folds {time.perf_counter() - started:.1f} s")


if __name__ == "__main__":
    main()
