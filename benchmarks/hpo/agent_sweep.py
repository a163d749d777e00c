"""Which settings of the Q-learning agent work best at the search's own budget, on the table.

    python benchmarks/hpo/agent_sweep.py [--repeats 200] [--table T] [--out DIR]

Replays (as benchmarks/hpo/replay.py does, against the checked benchmarks/hpo/table.csv) the
agent of params.yaml `search` and variants that change one setting at a time, with random search
and TPE beside them, at a budget of `search.max_trainings` distinct trainings. Writes
DIR/agent_sweep.csv (benchmarks/hpo/), one row per variant, best first: the variant, trainings
(the budget), its median and mean regret there, the share of repeats that trained a top-1 %
configuration, and `difference`, its median regret minus that of params.yaml's agent, with the
95 % paired bootstrap interval `low`-`high` (every variant sees the same seed draws in a repeat).
Prints the same.
"""

import argparse
import sys
import time
from dataclasses import replace
from functools import partial
from pathlib import Path

import numpy as np
import pandas as pd

from auvid.errors import run_stage
from auvid.hpo.hpobench import (
    TPE,
    RandomSearch,
    load_table,
    paired_median_difference,
    replay,
    seed_matrix,
)
from auvid.hpo.qlearning import AgentSettings, Grid, QSearch, agent_settings
from auvid.params import load_params

HERE = Path(__file__).parent
DEFAULT = "params.yaml's agent"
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


def agent(grid: Grid, seed: int, settings: AgentSettings) -> QSearch:
    return QSearch(grid, settings, seed)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=200)
    parser.add_argument("--table", default=str(HERE / "table.csv"))
    parser.add_argument("--out", default=str(HERE))
    parser.add_argument("--params", default="params.yaml")
    parser.add_argument("--provenance", help="a prefix of the table's provenance to replay")
    args = parser.parse_args(argv)
    params = load_params(args.params)
    space, seeds = params.search.space.lstm.model_dump(), params.table.seeds
    grid = Grid(space)
    table, provenance = load_table(args.table, space, seeds, args.provenance)
    print(f"table: {provenance}")
    by_seed = seed_matrix(table, grid, seeds)
    default = agent_settings(params.search)
    budget = default.max_trainings
    agents = {DEFAULT: default}
    for name, values in VARIANTS.items():
        for value in values:
            if value != getattr(default, name):
                agents[f"{name}: {value}"] = replace(default, **{name: value})
    makers = {name: partial(agent, settings=s) for name, s in agents.items()}
    makers |= {"random search": RandomSearch, "TPE (Optuna)": TPE}
    start, last = time.perf_counter(), {}
    rows = []
    for name, make in makers.items():
        regret, found = replay(make, grid, by_seed, budget, args.repeats, params.seed)
        last[name] = regret[:, -1]
        rows.append(
            {"variant": name, "trainings": budget, "median regret": np.nanmedian(last[name])}
            | {"mean regret": np.nanmean(last[name]), "top-1% trained": found[:, -1].mean()}
        )
    for row in rows:  # the same repeats saw the same seeds: a paired comparison
        difference = paired_median_difference(last[row["variant"]], last[DEFAULT])
        row |= dict(zip(("difference", "low", "high"), difference, strict=True))
    out = pd.DataFrame(rows).sort_values("median regret", kind="stable")
    Path(args.out).mkdir(parents=True, exist_ok=True)
    out.to_csv(Path(args.out) / "agent_sweep.csv", index=False, float_format="%.6g")
    print(out.to_string(index=False, float_format=lambda v: f"{v:.3f}"))
    seconds = time.perf_counter() - start
    print(f"\n{args.repeats} repeats x {len(makers)} variants in {seconds:.0f} s")


if __name__ == "__main__":
    sys.exit(run_stage(main))
