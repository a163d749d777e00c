"""The paper's Q-learning search for a vessel's LSTM (vessels/identify.py): the agent of the main
pipeline's search (`qlearning`, with the settings of params.yaml's `search`, but the vessel's
budget) over the vessel's `lstm.space`, each configuration trained on the `ident` trials and
scored by its best one-step MSE on the `val` trials (the paper's objective); one MLflow parent
run per search, a nested run per training."""

import time
from dataclasses import asdict, replace

import pandas as pd

from auvid.data.runs import Trial
from auvid.hpo.qlearning import AgentSettings, Grid, QSearch, run
from auvid.models.network import LSTMConfig
from auvid.models.surface import Lstm
from auvid.tracking import close_parent, log_training, open_parent
from auvid.vesselparams import Lstm as LstmParams


def search_lstm(
    ident: list[Trial],
    val: list[Trial],
    cfg: LstmParams,
    agent: AgentSettings,
    seed: int,
    name: str,
) -> tuple[Lstm, pd.DataFrame]:
    """The best configuration's network and one row per search step (the configuration, its val
    MSE, whether it was trained then, the best so far). `agent`: the main search's settings;
    its budget is the vessel's `lstm.max_trainings`."""
    grid = Grid(cfg.space.model_dump())
    settings = replace(agent, max_trainings=cfg.max_trainings)
    searcher = QSearch(grid, settings, seed)
    parent = open_parent(f"{name} lstm search", cfg.space.model_dump() | asdict(settings))
    fitted: dict[int, Lstm] = {}

    def evaluate(state: int) -> float:
        config, started = grid.config(state), time.time()
        model, history = Lstm.fit(
            ident, val, LSTMConfig(**config), cfg.epochs, cfg.learning_rate, seed
        )
        losses = pd.DataFrame(history)
        val_mse = float(losses["val_loss"].min())
        log_training(
            f"{name} {model.label}",
            config | {"epochs": cfg.epochs, "learning_rate": cfg.learning_rate},
            {"train_loss": losses["train_loss"].tolist(), "val_loss": losses["val_loss"].tolist()},
            {"val_mse": val_mse, "train_seconds": time.time() - started},
            [],
            (started, time.time()),
            tags={"stage": f"{name} identify"},
            parent_run_id=parent,
        )
        fitted[state] = model
        print(f"identify: {model.label} val MSE {val_mse:.4g}", flush=True)
        return val_mse

    steps = run(searcher, evaluate)
    close_parent(parent, [])
    rows = [
        {"episode": s.episode, "step": s.step}
        | grid.config(s.next_state)
        | {"val_mse": s.mse, "trained": s.new, "best": grid.label(s.best_state)}
        for s in steps
    ]
    return fitted[searcher.best], pd.DataFrame(rows)
