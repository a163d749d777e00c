"""How many evaluations the search agents need to find the optimum of a synthetic reward table.

The table is a noisy bowl over the paper's 4 x 4 x 4 x 4 grid with its minimum at a random point
(one table per seed), so the optimum is known and no network is trained. Prints, per agent, the
share of seeds that evaluated the optimum within 20, 30, 40 and 60 evaluations and the median
number of evaluations (a search that never found it counts as budget + 1), and writes them to
benchmarks/search_synthetic.csv (the README quotes that file).

    python benchmarks/search_synthetic.py [--seeds 100] [--budget 60] [--out FILE]
"""

import argparse
from pathlib import Path

import numpy as np
import pandas as pd

from auvid.hpo.qlearning import AgentSettings, Grid, QSearch, run

GRID = Grid(
    {
        "n_n1": [50, 100, 150, 200],
        "n_n2": [50, 100, 150, 200],
        "batch_size": [8, 16, 32, 64],
        "time_step": [5, 10, 15, 20],
    }
)
AGENTS = {  # name: (actions, start, steps per episode)
    "neighbour, start best, 3 steps (default)": ("neighbour", "best", 3),
    "neighbour, start best, 5 steps": ("neighbour", "best", 5),
    "neighbour, start best, 10 steps": ("neighbour", "best", 10),
    "neighbour, start random, 3 steps": ("neighbour", "random", 3),
    "any, start best, 1 step (paper)": ("any", "best", 1),
    "any, start random, 1 step": ("any", "random", 1),
}


def table(seed: int) -> np.ndarray:
    rng = np.random.default_rng(1000 + seed)
    optimum, weight = rng.integers(4, size=4), rng.uniform(0.2, 1.0, 4)
    index = np.array(np.unravel_index(np.arange(GRID.size), GRID.shape)).T
    return 1 + ((index - optimum) ** 2 * weight).sum(axis=1) + 0.3 * rng.random(GRID.size)


def evaluations(order: list[int], optimum: int, budget: int) -> int:
    return order.index(optimum) + 1 if optimum in order else budget + 1


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=100)
    parser.add_argument("--budget", type=int, default=60)
    parser.add_argument("--out", type=Path, default=Path(__file__).with_suffix(".csv"))
    args = parser.parse_args()
    results = {name: [] for name in [*AGENTS, "random search"]}
    for seed in range(args.seeds):
        rewards = table(seed)
        optimum = int(np.argmin(rewards))
        for name, (actions, start, steps) in AGENTS.items():
            settings = AgentSettings(
                actions=actions,
                start=start,
                alpha=0.5,
                gamma=0.5,
                epsilon_start=1.0,
                epsilon_end=0.1,
                epsilon_decay=0.7,
                steps_per_episode=steps,
                max_trainings=args.budget,
                max_episodes=10_000,
                replay=0,
            )
            agent = QSearch(GRID, settings, seed)
            run(agent, rewards.__getitem__)
            results[name].append(evaluations(list(agent.mse), optimum, args.budget))
        order = list(np.random.default_rng(seed).permutation(GRID.size)[: args.budget])
        results["random search"].append(evaluations(order, optimum, args.budget))
    print(f"{args.seeds} synthetic tables, budget {args.budget} of {GRID.size} configurations")
    rows = []
    for name, found in results.items():
        found = np.array(found)
        shares = {f"share <= {n}": np.mean(found <= n) for n in (20, 30, 40, 60)}
        rows.append({"agent": name, **shares, "median evaluations": np.median(found)})
    summary = pd.DataFrame(rows)
    summary.to_csv(args.out, index=False)
    print(summary.to_string(index=False, float_format="%.2f"))
    print(f"-> {args.out}")


if __name__ == "__main__":
    main()
