"""Identify a vessel's manoeuvring models on its trials; choose every setting on trials left out.

Reads the vessel's params file (runs, read, graybox, lstm, train; e.g.
vessels/kvlcc2/params.yaml) and its trials. Every gray-box candidate (term library, penalty, one
intercept or one per trial, K) is scored by whole-trial simulations of trials it was not fitted
on (`graybox.selection`: `val`, or `leave_one_out` over the `ident` and `val` trials); the best
is the gray-box, the best of the linear terms alone the linear model, each then fitted on every
trial its folds fitted on. The paper's LSTM: its configuration from the Q-learning search (the
agent of params.yaml's `search`) over `lstm.space`, the pipeline's `lstm` family trained on the
`ident` trials with `train`, scored by the `val` trials' one-step MSE, every training an MLflow
run. The hybrid: the pipeline's `hybrid` family, that configuration on the gray-box. Writes
OUT_DIR: models.json (graybox, linear), lstm.pt, hybrid.pt, coefficients.csv, selection.csv
(every candidate's scores), lstm_search.csv (every search step) and details.json.
"""

import shutil
import time
from dataclasses import asdict, replace
from pathlib import Path

import pandas as pd

from auvid.data.runs import read_trials, trial_scaler, trial_windows
from auvid.errors import stage_cli
from auvid.evaluation.trialfolds import select_graybox, train_network
from auvid.hpo.qlearning import Grid, agent_settings
from auvid.hpo.search import SearchSpec, finish, run_search
from auvid.hpo.trials import LstmTrials
from auvid.models.checkpoint import load_checkpoint, save_checkpoint
from auvid.outputs import staged_dir, write_json
from auvid.params import load_params
from auvid.vesselparams import VesselParams, load_vessel_params


def main(params_path: str, out_dir: str) -> None:
    params = load_vessel_params(params_path)
    trials = read_trials(params)
    ident = [t for t in trials if t.role == "ident"]
    val = [t for t in trials if t.role == "val"]
    grid = params.graybox
    selection, graybox, linear = select_graybox(trials, grid)

    started = time.perf_counter()
    scaler = trial_scaler(ident)  # the networks' normalisation
    lstm_path, search = search_lstm(trials, scaler, params, Path(params_path).parent.name)
    lstm_seconds = time.perf_counter() - started
    config = load_checkpoint(lstm_path)[0].config
    print(f"identify: the search chose {config.label} in {lstm_seconds:.0f} s")
    # the hybrid: the search's configuration on what the gray-box leaves
    settings = params.train, params.seed
    network, hybrid = train_network("hybrid", ident, val, config, *settings, graybox)

    with staged_dir(out_dir) as tmp:
        models = {"graybox": graybox.to_dict(), "linear": linear.to_dict()}
        write_json(tmp / "models.json", models)
        shutil.copy(lstm_path, tmp / "lstm.pt")
        save_checkpoint(tmp / "hybrid.pt", network, hybrid)
        coefficients = pd.DataFrame(graybox.coefficient_table())
        coefficients.to_csv(tmp / "coefficients.csv", index=False)
        selection.to_csv(tmp / "selection.csv", index=False)
        pd.DataFrame(search).to_csv(tmp / "lstm_search.csv", index=False)
        details = {
            "trials": {r.role: [t.name for t in trials if t.role == r.role] for r in params.runs}
        }
        details |= {"graybox": graybox.label, "linear": linear.label}
        details |= {"selection": grid.selection, "lstm": f"LSTM {config.label}"}
        details |= {"lstm_seconds": lstm_seconds, "hybrid": f"LSTM {config.label} on the gray-box"}
        write_json(tmp / "details.json", details)
    print(f"identify: chose {graybox.label} -> {out_dir}")


def search_lstm(trials: list, scaler, params: VesselParams, name: str) -> tuple[Path, list[dict]]:
    """The paper's search (hpo/search.py) over `lstm.space` with the agent of the project's
    params.yaml (DVC runs this from the project root) and `lstm.max_trainings`, each
    configuration the paper's LSTM (`hpo.trials.LstmTrials`) trained on the `ident` trials'
    windows with `train`, scored on the `val` trials': the best one's checkpoint and one row per
    search step."""
    agent = replace(agent_settings(load_params().search), max_trainings=params.lstm.max_trainings)
    space = params.lstm.space.model_dump()
    spec = SearchSpec(Grid(space), agent, params.seed, space | asdict(agent))
    longest = max(space["time_step"])
    splits = {
        "train": trial_windows([t for t in trials if t.role == "ident"], scaler, longest),
        "val": trial_windows([t for t in trials if t.role == "val"], scaler, longest),
    }
    trainer = LstmTrials(params.train, params.seed, splits, scaler, trials[0].dt)
    outcome = run_search(trainer, spec, name=f"{name} lstm search")
    model = outcome.cache.model_path(outcome.trials[outcome.agent.best].config)
    finish(outcome, [], model)
    return model, outcome.rows


if __name__ == "__main__":
    stage_cli(main, __doc__, "params", "out_dir")
