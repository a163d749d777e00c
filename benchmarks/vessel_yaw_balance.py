"""How much of the gray-box's whole-trial heading error under the measured rudder is the trial's own
yaw balance: each trial simulated with the intercept it gets (the mean of the trials it was fitted
on), with the one constant yaw intercept that fits its own measured heading best (an oracle: found
on the heading it is scored on, so a diagnostic, not a method), and with the one found from its
rudder's reversals (`yaw_balance(..., "reversals")`, a prediction).

    python benchmarks/vessel_yaw_balance.py [--params vessels/kvlcc2/params.yaml]
        [--identified reports/kvlcc2/identify] [--out benchmarks/vessel_yaw_balance.csv]

The gray-box of the chosen settings (IDENTIFIED/selection.csv) is fitted as vessels/identify.py
scores it, leaving each `ident` and `val` trial out in turn, and as it is reported: on them all,
simulating the `test` trials. The oracle is the trial's own balance (`yaw_balance(..., "own")`: the
yaw acceleration's shift, rad/s^2, that fits its whole heading best). Writes OUT (a row per trial
and intercept: the shift, the heading RMSE and overshoots, under the measured rudder and the zigzag
rule) and prints it with the shifts' spread. A minute on 2 cores.
"""

import argparse
from pathlib import Path

import pandas as pd

from auvid.data.runs import Trial, read_trials
from auvid.evaluation.trialfolds import chosen_candidate, fit_graybox, folds
from auvid.evaluation.yawbalance import yaw_balance, yaw_shifted
from auvid.evaluation.zigzag import Trained, simulate_both
from auvid.vesselparams import load_vessel_params

MARKS = ["measured_overshoot_1_deg", "measured_overshoot_2_deg"]
PREDICTED = ["heading_rmse_deg", "predicted_overshoot_1_deg", "predicted_overshoot_2_deg"]


def scored(model: Trained, trial: Trial, shift: float, case: str) -> dict:
    row = {"trial": trial.name, "role": trial.role, "case": case, "shift": shift}
    for rudder, (_, scores) in simulate_both(yaw_shifted(model, shift), trial).items():
        row |= {f"{key}_{rudder}": scores[key] for key in PREDICTED}
    return row | {key: scores[key] for key in MARKS}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--params", default="vessels/kvlcc2/params.yaml")
    parser.add_argument("--identified", default="reports/kvlcc2/identify")
    parser.add_argument("--out", default="benchmarks/vessel_yaw_balance.csv")
    args = parser.parse_args()
    params = load_vessel_params(args.params)
    trials = read_trials(params)
    settings = chosen_candidate(pd.read_csv(Path(args.identified) / "selection.csv"))
    test = [t for t in trials if t.role == "test"]
    pool = [t for t in trials if t.role in ("ident", "val")]
    rows = []
    for fitted_on, scored_on in folds(trials, "leave_one_out") + [(pool, test)]:
        model = None, fit_graybox(fitted_on, *settings)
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
