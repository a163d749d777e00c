"""Which settings of the Q-learning agent work best at the search's own budget, on the table.

    python benchmarks/hpo/agent_sweep.py [--repeats 200]

Replays (as benchmarks/hpo/replay.py does, against benchmarks/hpo/table.csv) the agent of
params.yaml `search` and variants that change one setting at a time, with random search and TPE
beside them, at a budget of `search.max_trainings` distinct trainings; prints the median regret
and the share of repeats that trained a top-1 % configuration, best first. Writes nothing.
"""

import argparse
from dataclasses import replace
from functools import partial

import numpy as np
import pandas as pd

from auvid.hpobench import TPE, RandomSearch, replay
from auvid.params import load_params
from auvid.qlearning import Grid, QSearch
from auvid.search import agent_settings
from auvid.table import COLUMNS

VARIANTS = {  # one setting changed at a time from params.yaml's agent
    "actions": ["neighbour", "any"],
    "start": ["best", "random"],
    "steps_per_episode": [1, 3, 5],
    "epsilon_decay": [0.3, 0.7, 1.0],
    "epsilon_end": [0.0, 0.1, 0.3],
    "alpha": [0.1, 0.5, 0.9],
    "gamma": [0.0, 0.5, 0.9],
    "replay": [0, 10],
}


def agent(grid: Grid, seed: int, settings) -> QSearch:
    return QSearch(grid, settings, seed)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=200)
    args = parser.parse_args()
    params = load_params("params.yaml")
    grid = Grid(params.search.space.model_dump())
    table = pd.read_csv("benchmarks/hpo/table.csv")
    by_seed = table.pivot_table(index=COLUMNS[:4], columns="seed", values="val_mse")
    by_seed = by_seed.sort_index()[params.table.seeds].to_numpy()
    default = agent_settings(params.search)
    budget = default.max_trainings
    agents = {"params.yaml's agent": default}
    for name, values in VARIANTS.items():
        for value in values:
            if value != getattr(default, name):
                agents[f"{name}: {value}"] = replace(default, **{name: value})
    makers = {name: partial(agent, settings=s) for name, s in agents.items()}
    makers |= {"random search": RandomSearch, "TPE (Optuna)": TPE}
    rows = []
    for name, make in makers.items():
        regret, found = replay(make, grid, by_seed, budget, args.repeats, params.seed)
        last = regret[:, -1]
        rows.append(
            {
                "agent": name,
                f"median regret @{budget}": float(np.nanmedian(last)),
                f"mean regret @{budget}": float(np.nanmean(last)),
                f"top-1% trained @{budget}": float(found[:, -1].mean()),
            }
        )
    out = pd.DataFrame(rows).sort_values(f"median regret @{budget}", kind="stable")
    print(out.to_string(index=False, float_format=lambda v: f"{v:.3f}"))


if __name__ == "__main__":
    main()
