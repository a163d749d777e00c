"""The paper's Q-learning search for a vessel's LSTM (vessels/identify.py): the agent of the main
pipeline's search (`qlearning`, with params.yaml's `search` settings) over the vessel's
`lstm.space`, each configuration trained on the `ident` trials and scored by its best one-step
MSE on the `val` trials (the paper's objective); one MLflow parent run per search, a nested run
per training."""

import time

import pandas as pd

from auvid.data.runs import Trial
from auvid.hpo.qlearning import AgentSettings, Grid, QSearch, run
from auvid.models.network import LSTMConfig
from auvid.models.surface import Lstm
from auvid.tracking import close_parent, log_training, open_parent
from auvid.vesselparams import Lstm as LstmParams

# params.yaml's `search` defaults, but the budget: one hyperparameter one grid step per move,
# every episode after the first from the best so far (the paper's improvement)
AGENT = dict(actions="neighbour", start="best", alpha=0.5, gamma=0.5, epsilon_start=1.0)
AGENT |= dict(epsilon_end=0.1, epsilon_decay=0.7, steps_per_episode=3, max_episodes=100, replay=0)


def search_lstm(
    ident: list[Trial], val: list[Trial], cfg: LstmParams, seed: int, name: str
) -> tuple[Lstm, pd.DataFrame]:
    """The best configuration's network and one row per search step (the configuration, its val
    MSE, whether it was trained then, the best so far)."""
    grid = Grid(cfg.space.model_dump())
    agent = QSearch(grid, AgentSettings(max_trainings=cfg.max_trainings, **AGENT), seed)
    parent = open_parent(f"{name} lstm search", cfg.space.model_dump() | AGENT)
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

    steps = run(agent, evaluate)
    close_parent(parent, [])
    rows = [
        {"episode": s.episode, "step": s.step}
        | grid.config(s.next_state)
        | {"val_mse": s.mse, "trained": s.new, "best": grid.label(s.best_state)}
        for s in steps
    ]
    return fitted[agent.best], pd.DataFrame(rows)
