"""How much of the gray-box's whole-trial heading error under the measured rudder is the trial's own
yaw balance: each trial simulated with the intercept it gets (the mean of the trials it was fitted
on), with the one constant yaw intercept that fits its own measured heading best (an oracle: found
on the heading it is scored on, so a diagnostic, not a method), and with the one found from its
rudder's reversals (`yaw_balance(..., "reversals")`, a prediction).

    python benchmarks/vessel_yaw_balance.py [--name kvlcc2]
        [--out benchmarks/vessel_yaw_balance.csv]

The gray-box of the chosen settings (reports/NAME/train_graybox/candidates.csv) is fitted as the
train_graybox stage scores it, leaving each `ident` and `val` run of data/NAME/prepared out in
turn, and as it is reported: on them all, simulating the `test` runs. The oracle is the run's
own balance (`yaw_balance(..., "own")`: the yaw acceleration's shift, rad/s^2, that fits its
whole heading best). Writes OUT (a row per run and intercept: the shift, the heading RMSE and
overshoots, under the measured rudder and the zigzag rule) and prints it with the shifts'
spread. A minute on 2 cores.
"""

import argparse

import pandas as pd

from auvid.data.runs import Trial, prepared_runs
from auvid.evaluation.trialfolds import chosen_candidate, fit_graybox, folds
from auvid.evaluation.yawbalance import yaw_balance, yaw_shifted
from auvid.evaluation.zigzag import Trained, simulate_both
from auvid.params import load_params

MARKS = ["measured_overshoot_1_deg", "measured_overshoot_2_deg"]
PREDICTED = ["heading_rmse_deg", "predicted_overshoot_1_deg", "predicted_overshoot_2_deg"]


def scored(model: Trained, trial: Trial, shift: float, case: str) -> dict:
    row = {"run": trial.name, "role": trial.role, "case": case, "shift": shift}
    for rudder, (_, scores) in simulate_both(yaw_shifted(model, shift), trial).items():
        row |= {f"{key}_{rudder}": scores[key] for key in PREDICTED}
    return row | {key: scores[key] for key in MARKS}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--name", default="kvlcc2")
    parser.add_argument("--out", default="benchmarks/vessel_yaw_balance.csv")
    args = parser.parse_args()
    library = load_params(f"vessels/{args.name}/params.yaml").graybox.library
    trials = prepared_runs(f"data/{args.name}/prepared", ("ident", "val", "test"))
    candidates = pd.read_csv(f"reports/{args.name}/train_graybox/candidates.csv")
    settings = chosen_candidate(candidates)
    test = [t for t in trials if t.role == "test"]
    pool = [t for t in trials if t.role in ("ident", "val")]
    rows = []
    for fitted_on, scored_on in folds(trials, "leave_one_out") + [(pool, test)]:
        model = None, fit_graybox(fitted_on, library, *settings)
        for trial in scored_on:
            shift = yaw_balance(model, trial, "own")
            reversal = yaw_balance(model, trial, "reversals")
            rows += [scored(model, trial, 0.0, "mean"), scored(model, trial, shift, "oracle")]
            rows += [scored(model, trial, reversal, "reversals")]
            print(
                f"{trial.name}: shift {shift:.2e} (oracle), {reversal:.2e} (reversals)", flush=True
            )
    table = pd.DataFrame(rows)
    table.to_csv(args.out, index=False)
    shifts = table[table["case"] == "oracle"]["shift"]
    print(table.round(2).to_string(index=False))
    print(f"oracle shifts: sd {shifts.std():.2e}, range {shifts.min():.2e} to {shifts.max():.2e}")
    print(f"-> {args.out}")


if __name__ == "__main__":
    main()
