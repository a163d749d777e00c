"""Leave-one-trial-out over every trial of a vessel (its ident, val and test runs alike): each
trial predicted by the gray-box selected and fitted without it, the selection included.

    python benchmarks/vessel_leave_one_trial_out.py [--name kvlcc2]
        [--out benchmarks/vessel_leave_one_trial_out.csv]

Per trial T of data/NAME/prepared: the other trials go through the train_graybox stage's
selection (`trialfolds.select_graybox` with vessels/NAME/params.yaml's graybox.selection, each of
them left out in turn); the chosen candidate, fitted on them all, predicts T as the evaluate
stage does (`yawbalance.predicted`: T's inputs and its approach, the selection's yaw balance, the
rule at T's nominal check angle steered as the others were). Writes OUT, a row per trial (the
chosen candidate; heading, track RMSE and the first two overshoots, measured and predicted,
under the measured rudder and the zigzag rule), after each trial: a stopped run resumes from
the trials it has. Prints the median and the worst. About 6 minutes a trial on 2 cores.
"""

import argparse
import dataclasses
from pathlib import Path

import numpy as np
import pandas as pd

from auvid.data.runs import prepared_runs
from auvid.evaluation.trialfolds import chosen_candidate, fit_graybox, select_graybox
from auvid.evaluation.yawbalance import predicted
from auvid.evaluation.zigzag import Helm
from auvid.params import load_params

SCORES = ["heading_rmse_deg", "track_rmse_m"]
SCORES += [f"{who}_overshoot_{i}_deg" for i in (1, 2) for who in ("measured", "predicted")]


def held_out_row(trials: list, held, library: str, grid) -> dict:
    """The selection on every trial but `held` (as ident runs), and its prediction of `held`."""
    others = [dataclasses.replace(t, role="ident") for t in trials if t is not held]
    candidates = select_graybox(others, library, grid.model_copy(update={"folds": "leave_one_out"}))
    candidate = chosen_candidate(candidates)
    model = None, fit_graybox(others, library, *candidate)
    row = {"run": held.name, "role": held.role, "terms": "+".join(candidate[0])}
    row |= dict(zip(("ridge_alpha", "run_offsets", "sum_steps"), candidate[1:], strict=True))
    with np.errstate(all="ignore"):
        cases = predicted(model, held, Helm.of(others), grid.balance)
    for rudder, (_, scores) in cases.items():
        row |= {f"{key} ({rudder})": scores[key] for key in SCORES}
    return row


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--name", default="kvlcc2")
    parser.add_argument("--out", default="benchmarks/vessel_leave_one_trial_out.csv")
    args = parser.parse_args()
    graybox = load_params(f"vessels/{args.name}/params.yaml").graybox
    trials = prepared_runs(f"data/{args.name}/prepared", ("ident", "val", "test"))
    out = Path(args.out)
    rows = pd.read_csv(out).to_dict("records") if out.exists() else []
    done = {row["run"] for row in rows}
    for held in (t for t in trials if t.name not in done):
        rows.append(held_out_row(trials, held, graybox.library, graybox.selection))
        pd.DataFrame(rows).to_csv(out, index=False)
        print(f"{held.name}: {rows[-1]['heading_rmse_deg (measured)']:.2f} deg", flush=True)
    table = pd.DataFrame(rows)
    for rudder in ("measured", "zigzag rule"):
        column = table[f"heading_rmse_deg ({rudder})"]
        print(f"{rudder}: median {column.median():.2f} deg, worst {column.max():.2f} deg")
    print(table.round(2).to_string(index=False))
    print(f"-> {out}")


if __name__ == "__main__":
    main()
