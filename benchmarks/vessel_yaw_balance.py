"""How much of the gray-box's whole-trial heading error under the measured rudder is the trial's own
yaw balance, and which balance a prediction should take: each trial predicted with the intercept
it gets (`mean`: the mean of the trials it was fitted on) and with the one fitted on its approach
(`approach`, `yaw_balance(..., "approach")`: on what a prediction may read), both predictions; and
simulated with the constant yaw intercept that fits its own measured heading best (`oracle`) and
with the one found from its rudder's reversals (`reversals`), both calibrated on the scored
heading, so diagnostics, not methods. The rule is the nominal one (`zigzag.nominal_rule`).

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
from auvid.evaluation.zigzag import Helm, Trained, simulate_both
from auvid.params import load_params

MARKS = ["measured_overshoot_1_deg", "measured_overshoot_2_deg"]
PREDICTED = ["heading_rmse_deg", "predicted_overshoot_1_deg", "predicted_overshoot_2_deg"]


def scored(model: Trained, trial: Trial, helm: Helm, shift: float, case: str) -> dict:
    row = {"run": trial.name, "role": trial.role, "case": case, "shift": shift}
    for rudder, (_, scores) in simulate_both(yaw_shifted(model, shift), trial, helm).items():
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
        model, helm = (None, fit_graybox(fitted_on, library, *settings)), Helm.of(fitted_on)
        for trial in scored_on:
            shifts = {"mean": 0.0, "approach": yaw_balance(model, trial, "approach")}
            shifts |= {"oracle": yaw_balance(model, trial, "own")}
            shifts |= {"reversals": yaw_balance(model, trial, "reversals")}
            rows += [scored(model, trial, helm, shift, case) for case, shift in shifts.items()]
            print(f"{trial.name}: " + ", ".join(f"{s:.2e} ({c})" for c, s in shifts.items()))
    table = pd.DataFrame(rows)
    table.to_csv(args.out, index=False)
    shifts = table[table["case"] == "oracle"]["shift"]
    print(table.round(2).to_string(index=False))
    print(f"oracle shifts: sd {shifts.std():.2e}, range {shifts.min():.2e} to {shifts.max():.2e}")
    held = table[table["role"] != "test"].groupby("case", sort=False)
    print("mean over the folds:", held[[c for c in table if "heading_rmse" in c]].mean().round(2))
    print(f"-> {args.out}")


if __name__ == "__main__":
    main()
