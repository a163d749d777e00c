"""What a vessel's whole-run simulation costs, the figure that sets how long `make kvlcc2` takes:
its train_graybox stage scores 100 gray-box candidates, each by 7 folds of replays (the measured
rudder, the zigzag rule and the batched yaw-balance search), every replay a step of
`models/rollout` per row of the run.

    python benchmarks/vessel_replay.py [--name kvlcc2]

Prints, for the chosen gray-box and linear model (models/NAME/graybox.pt, linear.pt), the
microseconds per simulated row of a replay of each test run of data/NAME/prepared
(`zigzag.replay`), and the seconds one candidate's folds take (`trialfolds.fold_scores`, one
process) for the linear and the chosen library (reports/NAME/train_graybox/candidates.csv).
"""

import argparse
import time

import pandas as pd

from auvid.data.runs import prepared_runs
from auvid.evaluation.trialfolds import chosen_candidate, fold_scores
from auvid.evaluation.zigzag import replay
from auvid.models.checkpoint import load_checkpoint
from auvid.params import load_params


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--name", default="kvlcc2")
    args = parser.parse_args()
    cfg = load_params(f"vessels/{args.name}/params.yaml").graybox
    runs = prepared_runs(f"data/{args.name}/prepared", ("ident", "val", "test"))
    candidates = pd.read_csv(f"reports/{args.name}/train_graybox/candidates.csv")
    for name in ("graybox", "linear"):
        model = load_checkpoint(f"models/{args.name}/{name}.pt")
        for run in (r for r in runs if r.role == "test"):
            started = time.perf_counter()
            replay(model, run)
            per_row = (time.perf_counter() - started) / len(run.table) * 1e6
            print(f"{name} replay of {run.name}: {per_row:.1f} us a row")
        candidate = chosen_candidate(candidates, name)
        started = time.perf_counter()
        fold_scores(runs, cfg.library, candidate, cfg.selection.folds, cfg.selection.balance)
        print(f"{name}: one candidate's folds {time.perf_counter() - started:.1f} s")


if __name__ == "__main__":
    main()
