"""The hyperparameter search (README, "The hyperparameter search"), one for every vehicle: the
Q-learning agent of `qlearning` driven by real trainings of a trainer (`trials`: the family
`search.family` on the pipeline's windows, or a vessel's LSTM on its trials), scored by its val
MSE or another objective, with the trial cache, a checkpoint after every step, and MLflow runs
(one parent per search, a nested child per training).

A search is identified by its params (`SearchSpec`) and its trainer's cache context (the data
fingerprint, the training settings, the seed, the code). Its checkpoint
`<state>/searches/<key>.json` holds the agent, the rows so far and the parent run; running the
same search again after a kill continues from it, with every finished training a cache hit, and
ends exactly where an uninterrupted run ends.
"""

import contextlib
import json
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import pandas as pd
from tqdm import tqdm

from auvid.errors import AuvidError
from auvid.hpo.qlearning import (
    AgentSettings,
    Grid,
    QSearch,
    Step,
    agent_settings,
    config_label,
    run,
)
from auvid.hpo.trialcache import Trial, TrialCache, digest, state_folder
from auvid.hpo.trials import Trainer
from auvid.outputs import write_json
from auvid.params import Params
from auvid.tracking import add_artifacts, close_parent, log_step, log_training, open_parent


@dataclass
class SearchOutcome:
    agent: QSearch
    rows: list[dict]  # one per agent step: trials.csv
    trials: dict[int, Trial]  # every configuration evaluated, by state
    cache: TrialCache
    checkpoint: Path
    parent_run_id: str
    seconds: float  # wall time over every execution of this search
    trained_now: int  # trainings done by this execution


@dataclass(frozen=True)
class SearchSpec:
    """What a search is, besides what it trains: the grid, the agent's settings (its budget
    among them), the seed, and the parameters its MLflow parent run records, which with the
    trainer's cache context also name its checkpoint."""

    grid: Grid
    agent: AgentSettings
    seed: int
    run_params: dict


def search_spec(params: Params) -> SearchSpec:
    """The search of params.yaml: `search` over the grid of `search.family`."""
    search = params.search
    grid = Grid(getattr(search.space, search.family).model_dump())
    run_params = {"seed": params.seed} | _flatten(search.model_dump())
    return SearchSpec(grid, agent_settings(search), params.seed, run_params)


Objective = Callable[[dict, Trial], float]  # a configuration and its trial -> what is minimised


def run_search(
    trainer: Trainer,
    spec: SearchSpec,
    objective: Objective | None = None,
    state_dir: Path | None = None,
    records: Path | None = None,
    name: str = "search",
) -> SearchOutcome:
    """Run (or resume) a search until its budget is spent, each configuration trained by
    `trainer` (`hpo.trials`: its cache and `train`) and scored by `objective` (None: its val
    MSE, the paper's; one that rolls the model out needs it trained here). `records`: a file of
    committed trial records standing in for trainings (`TrialCache.adopt`). `name`: the MLflow
    parent run's and the checkpoint's stage."""
    state_dir = Path(state_dir or state_folder())
    cache, grid = trainer.cache, spec.grid
    cache.adopt(records)
    key = digest({"search": spec.run_params, **cache.context})
    checkpoint = state_dir / "searches" / f"{key}.json"

    agent = QSearch(grid, spec.agent, spec.seed)
    saved = json.loads(checkpoint.read_text()) if checkpoint.exists() else None
    rows: list[dict] = saved["rows"] if saved else []
    if saved:
        agent.load_state_dict(saved["agent"])
    trials = {state: _cached(cache, grid, state, checkpoint) for state in agent.mse}
    restored: set[int] = set()  # configurations this execution took from the records
    parent = open_parent(name, spec.run_params, saved and saved["parent_run_id"])
    budget = min(spec.agent.max_trainings, grid.size)
    bar = tqdm(total=budget, initial=agent.evaluations, desc=name, unit="training")
    trained_now, start, earlier = 0, time.perf_counter(), saved["seconds"] if saved else 0.0

    def score(state: int) -> float:
        """The objective of a configuration: cached, restored from a record, or trained."""
        nonlocal trained_now
        config, needs_model = grid.config(state), objective is not None
        tags = {"episode": str(agent.episode), "step": str(agent.step), "stage": name}
        trial, record = cache.get(config), cache.records.get(cache.entry(config).name)
        if trial is None and record is not None and not needs_model:
            trial = restore(cache, record, tags, parent)
            restored.add(state)
        if trial is None or (needs_model and not cache.has_model(config)):
            trial = trainer.train(config, tags, parent, bar.set_postfix_str)
            trained_now += 1
        trials[state] = trial
        return trial.metrics["val_mse"] if objective is None else objective(config, trial)

    def record(step: Step) -> None:
        """A row of trials.csv, the parent's step metrics, and the checkpoint."""
        rows.append(trial_row(agent, step, trials[step.next_state], parent))
        if step.new and step.next_state in restored:
            rows[-1]["source"] = "restored"
        log_step(parent, len(rows) - 1, {"reward": step.reward, "best_score": step.best_mse})
        seconds = earlier + time.perf_counter() - start
        saved = {"parent_run_id": parent, "agent": agent.state_dict(), "rows": rows}
        write_json(checkpoint, saved | {"seconds": seconds})
        bar.update(int(step.new))
        bar.set_postfix_str(f"episode {step.episode} step {step.step} best {step.best_mse:.3g}")

    try:
        run(agent, score, record)  # ask and tell; revisited configurations cost nothing
        if not cache.has_model(grid.config(agent.best)):  # a record's: trained again, checked
            trials[agent.best] = train_again(trainer, trials[agent.best], parent, bar, name)
            trained_now += 1
    except BaseException as exc:  # Ctrl-C, a kill signal Python sees, or an error
        bar.close()
        with contextlib.suppress(AuvidError):  # keep the first error, not the store's
            close_parent(parent, [], "KILLED" if isinstance(exc, KeyboardInterrupt) else "FAILED")
        print(
            f"search stopped after {agent.steps} steps and {agent.evaluations} configurations, "
            f"checkpointed in {checkpoint}; run it again to resume",
            file=sys.stderr,
        )
        raise
    bar.close()
    seconds = earlier + time.perf_counter() - start
    return SearchOutcome(agent, rows, trials, cache, checkpoint, parent, seconds, trained_now)


def finish(outcome: SearchOutcome, artifacts: list[Path], model: Path) -> None:
    """Log the outputs on the parent run and the best model on it and on the run that trained
    it, end the parent, and drop the checkpoint: the search is done."""
    add_artifacts(outcome.trials[outcome.agent.best].run_id, [model])
    close_parent(outcome.parent_run_id, artifacts + [model])
    outcome.checkpoint.unlink(missing_ok=True)


def restore(cache: TrialCache, record: Trial, tags: dict[str, str], parent: str) -> Trial:
    """A committed record into the cache (without a model) and into MLflow: a run under this
    search that holds its losses and scores, tagged `source: restored`."""
    now = time.time()
    series = {"train_loss": record.train_loss, "val_loss": record.val_loss}
    run_id = log_training(
        config_label(record.config),
        record.config | cache.context,
        {k: v for k, v in series.items() if v},
        record.scores | {"train_seconds": record.seconds, "best_epoch": record.best_epoch},
        [],
        (now - record.seconds, now),
        tags=tags | {"source": "restored"},
        parent_run_id=parent,
    )
    trial = replace(record, run_id=run_id)
    cache.put(record.config, trial)
    return trial


def train_again(trainer: Trainer, record: Trial, parent: str, bar: tqdm, stage: str) -> Trial:
    """The configuration of a committed record trained here (for its model); a line says so
    when it scores otherwise than its record (another machine's arithmetic)."""
    trial = trainer.train(record.config, {"stage": stage}, parent, bar.set_postfix_str)
    old, new = record.metrics["val_mse"], trial.metrics["val_mse"]
    if not np.isclose(old, new, rtol=1e-9, atol=0):
        print(
            f"search: {config_label(record.config)}'s committed record has val MSE {old:.6g}, "
            f"its training here {new:.6g}: the records come from another machine; delete "
            f"{trainer.cache.records_path} to train every configuration here",
            file=sys.stderr,
        )
    return trial


def _cached(cache: TrialCache, grid: Grid, state: int, checkpoint: Path) -> Trial:
    trial = cache.get(grid.config(state))
    if trial is None:
        raise AuvidError(
            f"{checkpoint}: resumes a search whose trained configuration {grid.label(state)} is "
            f"no longer in the trial cache {cache.folder}; delete the checkpoint to start over"
        )
    return trial


def _flatten(data: dict, prefix: str = "") -> dict:
    out = {}
    for key, value in data.items():
        if isinstance(value, dict):
            out |= _flatten(value, f"{prefix}{key}.")
        else:
            out[f"{prefix}{key}"] = value
    return out


# -- the tables of reports/search --------------------------------------------------------------
def trial_row(agent: QSearch, step: Step, trial: Trial, parent_run_id: str) -> dict:
    grid = agent.grid
    if not step.new:
        source = "revisit"
    else:
        source = "trained" if trial.parent_run_id == parent_run_id else "cached"
    return {
        "episode": step.episode,
        "step": step.step,
        "state": "" if step.state is None else grid.label(step.state),
        "action": agent.describe(step.action),
        "configuration": grid.label(step.next_state),
        **grid.config(step.next_state),
        "val_mse": trial.metrics["val_mse"],
        "score": step.mse,  # the search.objective's value
        "reward": step.reward,
        "epsilon": step.epsilon,
        "best_configuration": grid.label(step.best_state),
        "best_score": step.best_mse,
        "source": source,
        "run_id": trial.run_id,
    }


def episodes_table(outcome: SearchOutcome) -> pd.DataFrame:
    """Per episode, the best configuration so far and its metrics (paper Table 4)."""
    trials = pd.DataFrame(outcome.rows)
    trials["evaluated"] = (trials["source"] != "revisit").cumsum()
    trials["steps"] = np.arange(len(trials))
    by_label = {outcome.agent.grid.label(s): t for s, t in outcome.trials.items()}
    rows = []
    for episode, group in trials.groupby("episode", sort=True):
        last = group.iloc[-1]
        best = by_label[last["best_configuration"]]
        rows.append(
            {
                "episode": episode,
                "steps": int(last["steps"]),
                "trainings": int(last["evaluated"]),
                "configuration": last["best_configuration"],
                **best.config,
                "val_mae": best.metrics["val_mae"],
                "val_mse": best.metrics["val_mse"],
                "val_rmse": best.metrics["val_rmse"],
                "score": last["best_score"],
                "run_id": best.run_id,
            }
        )
    return pd.DataFrame(rows)


def q_table(agent: QSearch) -> pd.DataFrame:
    rows = [
        {
            "state": agent.grid.label(s),
            "action": agent.describe(a),
            "next_configuration": agent.grid.label(agent.move(s, a)),
            "q": q,
        }
        for (s, a), q in sorted(agent.q.items())
    ]
    return pd.DataFrame(rows, columns=["state", "action", "next_configuration", "q"])


def loss_table(outcome: SearchOutcome) -> pd.DataFrame:
    """Per-epoch losses of every configuration evaluated (the curves of paper Fig. 8)."""
    frames = [
        pd.DataFrame(
            {
                "configuration": outcome.agent.grid.label(s),
                "epoch": np.arange(1, len(t.train_loss) + 1),
                "train_loss": t.train_loss,
                "val_loss": t.val_loss,
            }
        )
        for s, t in outcome.trials.items()
    ]
    return pd.concat(frames, ignore_index=True)
