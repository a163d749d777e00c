"""Simulate every `test` trial of a vessel (and with `graybox.selection: val` every `val` trial)
with every family, over the whole trial.

Reads the vessel's params file and IDENTIFY_DIR (models.json, hybrid.pt, lstm.pt,
selection.csv, details.json). Each trial is simulated open-loop from its first state with the
measured propeller by the gray-box, the linear model, the hybrid (the LSTM on the gray-box), the
paper's LSTM and dead reckoning, twice: with the measured rudder replayed, and under the zigzag
rule the trial followed (the rudder reversed when the simulated heading reaches the switching
angle, as SIMMAN simulates a zigzag). Each but dead reckoning replays the measured rudder twice
more with the trial's yaw balance (evaluation/yawbalance.py): found from the rudder's reversals
(a prediction) and fitted on the heading (a diagnostic: the dynamics apart from the one number no
other trial tells). Writes OUT_DIR: scores.csv (per trial, rudder case and
family: heading, yaw-rate, track and surge RMSE, the first two overshoot angles and switch times
measured and predicted), metrics.json (each family's mean over the test trials), a figure per
trial (<trial>.png) and REPORT.md.
"""

import json
from pathlib import Path

import pandas as pd

from auvid.data.runs import read_trials
from auvid.errors import stage_cli
from auvid.evaluation.yawbalance import CASES, balanced_scores
from auvid.evaluation.zigzag import UNIT, simulate_both
from auvid.models.checkpoint import load_checkpoint
from auvid.models.graybox import GrayboxFamily
from auvid.outputs import staged_dir, write_json
from auvid.report.vessel import PANELS, document, trial_figure
from auvid.vesselparams import load_vessel_params


def main(params_path: str, identify_dir: str, out_dir: str) -> None:
    params = load_vessel_params(params_path)
    identified = Path(identify_dir)
    stored, methods = json.loads((identified / "models.json").read_text()), params.evaluate.methods
    families = {}
    for name in methods:  # (network, family) pairs; dead reckoning: None
        if name in stored:
            families[name] = None, GrayboxFamily.from_dict(stored[name], UNIT)
        elif name != "dead_reckoning":
            families[name] = load_checkpoint(identified / f"{name}.pt")
        else:
            families[name] = None  # zigzag.replay: the first state's velocities held
    details = json.loads((identified / "details.json").read_text())
    details["vessel"] = Path(params_path).parent.name.upper()
    details["balance"] = params.graybox.balance

    rows, traces = [], {}
    # a leave-one-out selection fitted the chosen models on the val trials too
    roles = ("val", "test") if params.graybox.selection == "val" else ("test",)
    for trial in read_trials(params, roles=roles):
        traces[trial.name] = {case: {} for case in PANELS} | {"measured": {"measured": trial.table}}
        for family, model in families.items():
            cases = simulate_both(model, trial)
            if family != "dead_reckoning":  # no dynamics for a yaw balance to shift
                cases |= {CASES[b]: balanced_scores(model, trial, b) for b in CASES}
            for rudder, (simulated, scores) in cases.items():
                if rudder in traces[trial.name]:
                    traces[trial.name][rudder][family] = simulated
                rows.append({"trial": trial.name, "role": trial.role, "rudder": rudder})
                rows[-1] |= {"family": family} | scores
        print(f"evaluate: {trial.name} simulated by {len(families)} families")
    scores = pd.DataFrame(rows)
    test = scores[scores["role"] == "test"]
    metrics, suffix = {}, {"measured": "", "zigzag rule": "_zigzag_rule"}
    suffix |= {case: f"_{balance}_balance" for balance, case in CASES.items()}
    for (rudder, family), group in test.groupby(["rudder", "family"], sort=False):
        metrics[f"{family}{suffix[rudder]}_heading_rmse_deg"] = float(
            group["heading_rmse_deg"].mean()
        )

    with staged_dir(out_dir) as tmp:
        scores.to_csv(tmp / "scores.csv", index=False)
        write_json(tmp / "metrics.json", metrics)
        for name, trial_traces in traces.items():
            trial_figure(tmp / f"{name}.png", name, trial_traces, methods)
        selection = pd.read_csv(identified / "selection.csv")
        report = document(details, selection, scores, list(traces), methods)
        (tmp / "REPORT.md").write_text(report)
    print(
        "evaluate: mean test heading RMSE "
        + ", ".join(
            f"{k.removesuffix('_heading_rmse_deg')} {v:.2f} deg" for k, v in metrics.items()
        )
        + f" -> {out_dir}"
    )


if __name__ == "__main__":
    stage_cli(main, __doc__, "params", "identify_dir", "out_dir")
