"""Is the hybrid better as the mean of several seeds' trainings? Chosen on the `ident` and `val`
trials only, by leaving each out in turn, as the gray-box's settings are (vessels/identify.py).

    python benchmarks/vessel_ensemble.py [--params vessels/kvlcc2/params.yaml]
        [--identified reports/kvlcc2/identify] [--seeds 2022 2023 2024]
        [--out benchmarks/vessel_ensemble.csv]

Per fold, one of the `ident` and `val` trials is held out: the chosen gray-box candidate
(IDENTIFIED/selection.csv) is fitted on the other six, and the hybrid (the search's
configuration, IDENTIFIED/lstm.pt) is trained on what it leaves of their rates, from each seed,
stopped on the `val` trial (on the first `ident` trial when the `val` trial is the one held
out; that trial is then not trained on). The held-out trial, seen by neither, is simulated
whole by each seed's hybrid and by their mean (`Ensemble`), with the measured rudder and under
the zigzag rule, and replayed once more with the trial's yaw balance that `graybox.balance`
names (evaluation/yawbalance.py). Writes OUT (a row
per fold, model and rudder case, appended as each fold finishes: an interrupted run resumes at
the next fold) and prints each model's mean score as identify scores a gray-box candidate (the
mean heading RMSE under the zigzag rule and the measured rudder, this one with the yaw balance
`graybox.balance` names).
"""

import argparse
from pathlib import Path

import pandas as pd
import torch

from auvid.data.runs import read_trials
from auvid.evaluation.trialfolds import chosen_candidate, fit_graybox
from auvid.evaluation.yawbalance import CASES, balanced_scores
from auvid.evaluation.zigzag import simulate_both
from auvid.models.surface import Ensemble, Lstm
from auvid.vesselparams import load_vessel_params


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--params", default="vessels/kvlcc2/params.yaml")
    parser.add_argument("--identified", default="reports/kvlcc2/identify")
    parser.add_argument("--seeds", type=int, nargs="+", default=[2022, 2023, 2024])
    parser.add_argument("--out", default="benchmarks/vessel_ensemble.csv")
    args = parser.parse_args()
    params, identified, out = load_vessel_params(args.params), Path(args.identified), Path(args.out)
    balance = params.graybox.balance
    trials = read_trials(params, roles=("ident", "val"))
    pool = [t for t in trials if t.role == "ident"] + [t for t in trials if t.role == "val"]
    selection = pd.read_csv(identified / "selection.csv")
    candidate = chosen_candidate(selection)
    config = Lstm.from_dict(torch.load(identified / "lstm.pt", weights_only=True)).network.config
    done = set(pd.read_csv(out)["held_out"]) if out.exists() else set()
    for held in pool:
        if held.name in done:
            continue
        others = [t for t in pool if t is not held]
        stop = next(t for t in others if t.role == "val") if held.role != "val" else others[0]
        base = fit_graybox(others, *candidate)
        trained = [t for t in others if t is not stop]
        members = {
            f"seed {seed}": Lstm.fit(
                trained, [stop], config, params.lstm.epochs, params.lstm.learning_rate, seed, base
            )[0]
            for seed in args.seeds
        }
        models = members | {f"mean of {len(members)} seeds": Ensemble(list(members.values()))}
        rows = []
        for name, model in models.items():
            cases = simulate_both(model, held)
            if balance in CASES:
                cases[CASES[balance]] = balanced_scores(model, held, balance)
            for rudder, (_, scores) in cases.items():
                rows.append({"held_out": held.name, "stopped_on": stop.name, "model": name})
                rows[-1] |= {"rudder": rudder, "heading_rmse_deg": scores["heading_rmse_deg"]}
                rows[-1] |= {"track_rmse_m": scores["track_rmse_m"]}
        pd.DataFrame(rows).to_csv(out, mode="a", header=not out.exists(), index=False)
        print(pd.DataFrame(rows).round(2).to_string(index=False), flush=True)
    table = pd.read_csv(out)
    replay = CASES.get(balance, "measured")
    table = table[table["rudder"].isin([replay, "zigzag rule"])]
    per_fold = table.groupby(["model", "held_out"])["heading_rmse_deg"].mean()
    print(per_fold.groupby("model").mean().round(2).rename("score (deg)").to_string())
    print(f"-> {out}")


if __name__ == "__main__":
    main()
