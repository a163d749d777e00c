"""Identify a vessel's manoeuvring models on its `ident` trials; choose on its `val` trials.

Reads the vessel's params file (runs, read, graybox, lstm; e.g. vessels/kvlcc2/params.yaml) and the
trials it lists. Every candidate term library, ridge penalty and intercept (one, or one per `ident`
trial) of `graybox` is fitted on the `ident` trials and simulated over each whole `val` trial; the
one whose heading follows best (lowest mean heading RMSE) is the gray-box, the best with the linear
terms alone the linear model. The paper's LSTM is trained on the `ident` trials, its epoch chosen
on the `val` trials' one-step loss. Writes OUT_DIR: models.json (graybox, linear), lstm.pt,
coefficients.csv (term, rate, value, standard error), selection.csv (every candidate's val scores),
lstm_epochs.csv and details.json (the trials by role, what was chosen, the fitting times).
"""

import time
from itertools import product

import pandas as pd
import torch

from auvid.data.runs import read_trials
from auvid.errors import stage_cli
from auvid.evaluation.zigzag import trial_scores
from auvid.models.network import LSTMConfig
from auvid.models.surface import Graybox, Lstm, simulate
from auvid.outputs import staged_dir, write_json
from auvid.vesselparams import load_vessel_params


def main(params_path: str, out_dir: str) -> None:
    params = load_vessel_params(params_path)
    trials = read_trials(params)
    ident = [t for t in trials if t.role == "ident"]
    val = [t for t in trials if t.role == "val"]
    libraries = [list(terms) for terms in params.graybox.terms]
    if ["linear"] not in libraries:
        libraries.insert(0, ["linear"])
    rows, fitted = [], []
    grid = params.graybox
    candidates = product(libraries, grid.ridge_alpha, grid.trial_offsets, grid.sum_steps)
    for groups, alpha, offsets, sum_steps in candidates:
        started = time.perf_counter()
        model = Graybox.fit(ident, groups, alpha, offsets, sum_steps)
        seconds = time.perf_counter() - started
        scores = pd.DataFrame([trial_scores(t.table, simulate(model, t)) for t in val])
        rows.append(
            {"terms": "+".join(groups), "ridge_alpha": alpha, "trial_offsets": offsets}
            | {"sum_steps": sum_steps}
            | {"fit_seconds": seconds}
            | scores[["heading_rmse_deg", "track_rmse_m"]].mean().to_dict()
        )
        fitted.append(model)
        print(f"identify: {model.label}: val heading RMSE {rows[-1]['heading_rmse_deg']:.2f}")
    selection = pd.DataFrame(rows)
    best = int(selection["heading_rmse_deg"].idxmin())
    linear = int(selection[selection["terms"] == "linear"]["heading_rmse_deg"].idxmin())
    selection["chosen"] = ""
    selection.loc[linear, "chosen"] = "linear"
    selection.loc[best, "chosen"] = "graybox"  # the linear terms may be the best library too

    started = time.perf_counter()
    cfg = params.lstm
    lstm, epochs = Lstm.fit(
        ident, val, LSTMConfig(*cfg.config), cfg.epochs, cfg.learning_rate, params.seed
    )
    lstm_seconds = time.perf_counter() - started
    print(f"identify: {lstm.label} trained in {lstm_seconds:.0f} s")

    with staged_dir(out_dir) as tmp:
        models = {"graybox": fitted[best].to_dict(), "linear": fitted[linear].to_dict()}
        write_json(tmp / "models.json", models)
        torch.save(lstm.to_dict(), tmp / "lstm.pt")
        fitted[best].coefficient_table().to_csv(tmp / "coefficients.csv", index=False)
        selection.to_csv(tmp / "selection.csv", index=False)
        pd.DataFrame(epochs).to_csv(tmp / "lstm_epochs.csv", index=False)
        roles = {
            role: [t.name for t in trials if t.role == role] for role in ("ident", "val", "test")
        }
        write_json(
            tmp / "details.json",
            {"trials": roles, "graybox": fitted[best].label, "linear": fitted[linear].label}
            | {"lstm": lstm.label, "lstm_seconds": lstm_seconds},
        )
    print(f"identify: chose {fitted[best].label} -> {out_dir}")


if __name__ == "__main__":
    stage_cli(main, __doc__, "params", "out_dir")
