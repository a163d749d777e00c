"""Identify a vessel's manoeuvring models on its trials; choose every setting on trials left out.

Reads the vessel's params file (runs, read, graybox, lstm, hybrid; e.g.
vessels/kvlcc2/params.yaml) and the trials it lists. Every candidate term library, ridge
penalty, intercept (one, or one per trial) and K of `graybox` is scored by whole-trial
simulations of trials it was not fitted on: `graybox.selection: val` fits it on the `ident`
trials and simulates each `val` trial; `leave_one_out` fits it on all but one of the `ident` and
`val` trials and simulates that one, each in turn. The candidate whose heading follows best (the
lowest mean heading RMSE, under the measured rudder and under the zigzag rule) is the gray-box,
the best with the linear terms alone the linear model, each then fitted on every trial its folds
fitted on. The paper's LSTM: its configuration found by the paper's Q-learning search (the agent
of params.yaml's `search`) over `lstm.space` (`max_trainings` of them trained on the `ident`
trials, each scored by, and its epoch chosen on, the `val` trials' one-step MSE; every training
an MLflow run). The hybrid: that configuration trained on what the gray-box leaves of the rates,
from `hybrid.seeds` seeds, the mean of their rates. Writes OUT_DIR: models.json (graybox,
linear), lstm.pt, hybrid.pt, coefficients.csv (term, dof, value, standard error), selection.csv
(every candidate's scores), lstm_search.csv (every search step) and details.json (the trials by
role, what was chosen, the fitting times).
"""

import os
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, replace
from itertools import product
from pathlib import Path

import pandas as pd
import torch

from auvid.data.runs import read_trials
from auvid.errors import stage_cli
from auvid.evaluation.trialfolds import score_candidate
from auvid.hpo.qlearning import Grid, agent_settings
from auvid.hpo.search import SearchSpec, finish, run_search
from auvid.hpo.trialcache import state_folder
from auvid.hpo.vesseltrials import VesselLstmTrials
from auvid.models.surface import Ensemble, Lstm
from auvid.outputs import staged_dir, write_json
from auvid.params import load_params
from auvid.vesselparams import VesselParams, load_vessel_params


def main(params_path: str, out_dir: str) -> None:
    params = load_vessel_params(params_path)
    trials = read_trials(params)
    ident = [t for t in trials if t.role == "ident"]
    val = [t for t in trials if t.role == "val"]
    libraries = [list(terms) for terms in params.graybox.terms]
    if ["linear"] not in libraries:
        libraries.insert(0, ["linear"])
    grid = params.graybox
    # the chosen candidate is fitted on every trial its folds fitted on
    fit_on = ident if grid.selection == "val" else ident + val
    candidates = product(libraries, grid.ridge_alpha, grid.trial_offsets, grid.sum_steps)
    jobs = [(trials, fit_on, candidate, grid.selection, grid.balance) for candidate in candidates]
    rows, fitted = [], []
    # each candidate's folds are independent: one process per core, the results in their order
    with ProcessPoolExecutor(min(len(jobs), os.cpu_count() or 1)) as pool:
        for row, model in pool.map(score_candidate, jobs):
            rows.append(row)
            fitted.append(model)
            alpha = f"alpha {row['ridge_alpha']:g}"
            print(f"identify: {model.label}, {alpha}: score {row['score']:.2f} deg")
    selection = pd.DataFrame(rows)
    best = int(selection["score"].idxmin())
    linear = int(selection[selection["terms"] == "linear"]["score"].idxmin())
    selection["chosen"] = ""
    selection.loc[linear, "chosen"] = "linear"
    selection.loc[best, "chosen"] = "graybox"  # the linear terms may be the best library too

    started = time.perf_counter()
    lstm, search = search_lstm(trials, params, Path(params_path).parent.name)
    lstm_seconds = time.perf_counter() - started
    print(f"identify: the search chose {lstm.label} in {lstm_seconds:.0f} s")
    cfg = params.lstm  # the hybrid: the search's configuration on what the gray-box leaves
    config, base = lstm.network.config, fitted[best]
    seeds = [params.seed + i for i in range(params.hybrid.seeds)]
    hybrid = Ensemble.fit(ident, val, config, cfg.epochs, cfg.learning_rate, seeds, base)

    with staged_dir(out_dir) as tmp:
        models = {"graybox": fitted[best].to_dict(), "linear": fitted[linear].to_dict()}
        write_json(tmp / "models.json", models)
        torch.save(lstm.to_dict(), tmp / "lstm.pt")
        torch.save(hybrid.to_dict(), tmp / "hybrid.pt")
        coefficients = pd.DataFrame(fitted[best].coefficient_table())
        coefficients.to_csv(tmp / "coefficients.csv", index=False)
        selection.to_csv(tmp / "selection.csv", index=False)
        pd.DataFrame(search).to_csv(tmp / "lstm_search.csv", index=False)
        roles = {
            role: [t.name for t in trials if t.role == role] for role in ("ident", "val", "test")
        }
        write_json(
            tmp / "details.json",
            {"trials": roles, "graybox": fitted[best].label, "linear": fitted[linear].label}
            | {"selection": grid.selection}
            | {"lstm": lstm.label, "lstm_seconds": lstm_seconds, "hybrid": hybrid.label},
        )
    print(f"identify: chose {fitted[best].label} -> {out_dir}")


def search_lstm(trials: list, params: VesselParams, name: str) -> tuple[Lstm, list[dict]]:
    """The paper's search (hpo/search.py) over `lstm.space` with the agent of the project's
    params.yaml (DVC runs this from the project root) and `lstm.max_trainings`: the best
    configuration's network and one row per search step."""
    agent = replace(agent_settings(load_params().search), max_trainings=params.lstm.max_trainings)
    space = params.lstm.space.model_dump()
    spec = SearchSpec(Grid(space), agent, params.seed, space | asdict(agent))
    trainer = VesselLstmTrials(trials, params.lstm, params.seed, name, state_folder())
    outcome = run_search(trainer, spec, name=f"{name} lstm search")
    model = outcome.cache.model_path(outcome.trials[outcome.agent.best].config)
    finish(outcome, [], model)
    return Lstm.from_dict(torch.load(model, weights_only=True)), outcome.rows


if __name__ == "__main__":
    stage_cli(main, __doc__, "params", "out_dir")
