"""A vessel's families trained from random weights (the hybrid and the paper's LSTM), over training
seeds, scored on the held-out trials as vessels/evaluate.py scores them.

    python benchmarks/vessel_seed_spread.py [--params vessels/kvlcc2/params.yaml]
        [--identified reports/kvlcc2/identify] [--seeds 2022 2025 2028]
        [--out benchmarks/vessel_seed_spread.csv]

Each seed s trains the configuration the search chose (IDENTIFIED/lstm.pt) as vessels/identify.py
trains the hybrid with `seed: s` (`trialfolds.train_network`): the LSTM on the `ident` trials'
windows of its own length, the hybrid on what the chosen gray-box (models.json) leaves, each stopped
on the `val` trials. Every `test` trial is simulated whole, with the measured rudder and under the
zigzag rule. Writes OUT (a row per family, seed, trial and rudder: heading and track RMSE, the first
two overshoots) and prints the mean and range per family. Torch's default threads, as the stage
trains: with another thread count the same seed trains a slightly different network, and a whole-
trial simulation magnifies the difference.
"""

import argparse
import json
from pathlib import Path

import pandas as pd

from auvid.data.runs import read_trials
from auvid.evaluation.trialfolds import train_network
from auvid.evaluation.zigzag import UNIT, simulate_both
from auvid.models.checkpoint import load_checkpoint
from auvid.models.graybox import GrayboxFamily
from auvid.vesselparams import load_vessel_params

COLUMNS = ["heading_rmse_deg", "track_rmse_m", "predicted_overshoot_1_deg"]
COLUMNS += ["predicted_overshoot_2_deg", "measured_overshoot_1_deg", "measured_overshoot_2_deg"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--params", default="vessels/kvlcc2/params.yaml")
    parser.add_argument("--identified", default="reports/kvlcc2/identify")
    parser.add_argument("--seeds", type=int, nargs="+", default=[2022, 2025, 2028])
    parser.add_argument("--out", default="benchmarks/vessel_seed_spread.csv")
    args = parser.parse_args()
    params, identified = load_vessel_params(args.params), Path(args.identified)
    trials = read_trials(params)
    ident = [t for t in trials if t.role == "ident"]
    val = [t for t in trials if t.role == "val"]
    stored = json.loads((identified / "models.json").read_text())["graybox"]
    base = GrayboxFamily.from_dict(stored, UNIT)
    config = load_checkpoint(identified / "lstm.pt")[0].config
    rows = []
    for seed in args.seeds:
        for family in ("hybrid", "lstm"):
            graybox = base if family == "hybrid" else None
            model = train_network(family, ident, val, config, params.train, seed, graybox)
            for trial in (t for t in trials if t.role == "test"):
                for rudder, (_, scores) in simulate_both(model, trial).items():
                    rows.append({"family": family, "seed": seed, "trial": trial.name})
                    rows[-1] |= {"rudder": rudder} | {c: scores[c] for c in COLUMNS}
            print(f"{family} seed {seed}: {config.label}", flush=True)
    table = pd.DataFrame(rows)
    table.to_csv(args.out, index=False)
    summary = table.groupby(["family", "trial", "rudder"])["heading_rmse_deg"]
    print(summary.agg(["mean", "min", "max"]).round(2).to_string())
    print(f"-> {args.out}")


if __name__ == "__main__":
    main()
