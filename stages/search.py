"""Search the hyperparameters of `search.family` with improved Q-learning (paper Sec. 3.3,
Tables 2-4): the paper's LSTM by default, or the gray-box's lags and K.

Reads params.yaml (seed, train, search, prepare.dt, common.horizons, graybox.terms,
common.ridge_alpha), WINDOWS_DIR/{train,val,test}.npz (test only for the scores on each
training's MLflow run), SCALER and PREPARED_DIR (the log of the val windows, ident.csv or with
val runs val.csv, for `search.objective: position`). Writes MODEL (models/best.pt, the best
configuration's checkpoint) and OUT_DIR (reports/search/): trials.csv (one row per agent step),
episodes.csv (the best so far per episode: Table 4), losses.csv (per-epoch losses of every
configuration: Fig. 8; none for the gray-box), q_table.csv, best.json, summary.json and
metrics.json (its headline: best val MSE x 1e6, configurations, trained, cached, seconds); and
MLflow runs: a parent for the search, a nested child per training. Trainings are cached in
.auvid/ (or $AUVID_STATE) and the search checkpoints every step: run it again after a kill and
it resumes.
"""

import json
import shutil
import signal
from pathlib import Path

import pandas as pd

from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import load_windows, source_log
from auvid.errors import stage_cli
from auvid.evaluation.metrics import headline
from auvid.hpo.search import episodes_table, finish, loss_table, q_table, run_search, search_spec
from auvid.hpo.trials import position_objective, trainer
from auvid.outputs import staged_files
from auvid.params import load_params

TABLES = ["trials.csv", "episodes.csv", "losses.csv", "q_table.csv", "best.json", "summary.json"]
HEADLINE = ["best_val_mse", "configurations", "trained", "cached", "search_seconds"]
RECORDS = "records.json"


def interrupt(signum: int, frame: object) -> None:
    raise KeyboardInterrupt  # a termination request (kill, a job queue) ends the run as Ctrl-C does


def main(
    windows_dir: str,
    scaler_path: str,
    prepared_dir: str,
    model_path: str,
    out_dir: str,
    params_path="params.yaml",
) -> None:
    params = load_params(params_path)
    signal.signal(signal.SIGTERM, interrupt)
    splits = {s: load_windows(Path(windows_dir) / f"{s}.npz") for s in ("train", "val", "test")}
    scaler, search = MinMaxScaler.load(scaler_path), params.search
    trains = trainer(params, splits, scaler)
    objective = None  # the paper's: the val MSE
    if search.objective == "position":
        val_log = pd.read_csv(source_log(prepared_dir, "val"))
        horizon = max(params.common.horizons)
        objective = position_objective(trains.cache, splits["val"], val_log, horizon)
    records = Path(out_dir) / RECORDS
    outcome = run_search(trains, search_spec(params), objective, None, records)

    agent = outcome.agent
    best = outcome.trials[agent.best]
    sources = [row["source"] for row in outcome.rows]
    label = agent.grid.label(agent.best)
    first_found = next(r for r in outcome.rows if r["configuration"] == label)
    summary = {
        "family": params.search.family,
        "objective": params.search.objective,
        "configuration": best.config,
        "label": label,
        **best.metrics,
        "score": agent.mse[agent.best],
        "episode": first_found["episode"],
        "step": first_found["step"],
        "run_id": best.run_id,
    }
    metrics = {f"best_{k}": v for k, v in best.metrics.items()} | {
        "configurations": agent.evaluations,
        "trained": sources.count("trained"),
        "cached": sources.count("cached"),
        "restored": sources.count("restored"),
        "revisits": sources.count("revisit"),
        "steps": agent.steps,
        "episodes": agent.episode,
        "grid_size": agent.grid.size,
        "search_seconds": outcome.seconds,
    }

    names = [*TABLES, "metrics.json", RECORDS]
    with staged_files(model_path, *(Path(out_dir) / name for name in names)) as staged:
        model_file, files = staged[0], dict(zip(names, staged[1:], strict=True))
        shutil.copyfile(outcome.cache.model_path(best.config), model_file)
        pd.DataFrame(outcome.rows).to_csv(files["trials.csv"], index=False)
        episodes_table(outcome).to_csv(files["episodes.csv"], index=False)
        loss_table(outcome).to_csv(files["losses.csv"], index=False)
        q_table(agent).to_csv(files["q_table.csv"], index=False)
        files["best.json"].write_text(json.dumps(summary, indent=2) + "\n")
        files["summary.json"].write_text(json.dumps(metrics, indent=2) + "\n")
        files["metrics.json"].write_text(json.dumps(headline(metrics, HEADLINE), indent=2) + "\n")
        kept = [outcome.cache.record(t) for t in outcome.trials.values()]
        kept.sort(key=lambda record: record["key"])
        files[RECORDS].write_text(json.dumps(kept, indent=1) + "\n")
    finish(outcome, [Path(out_dir) / name for name in TABLES], Path(model_path))
    print(
        f"search: {agent.evaluations} configurations in {agent.episode} episodes and "
        f"{agent.steps} steps ({outcome.trained_now} trained now, {metrics['cached']} from the "
        f"cache, {metrics['restored']} from {RECORDS}, {metrics['revisits']} revisits), "
        f"{outcome.seconds:.0f} s; best "
        f"{params.search.family} {summary['label']} {params.search.objective} "
        f"{summary['score']:.3g} (val MSE {best.metrics['val_mse']:.3g}) -> {model_path}"
    )


if __name__ == "__main__":
    stage_cli(main, __doc__, "windows_dir", "scaler", "prepared_dir", "model", "out_dir")
