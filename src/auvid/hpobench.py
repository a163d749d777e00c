"""Optimizers replayed against the exhaustive table: is the search worth it?

Every optimizer is driven by ask and tell over the grid's states (flat indices). In each repeat it
sees, for each configuration, the val MSE of one seed drawn at random (what one real run sees),
and is run to a budget of distinct trainings; its incumbent after t trainings is the
configuration with the best MSE it saw, and its regret is that configuration's seed-mean MSE,
normalised so that 0 is the grid's best seed-mean and 1 its median.

Optimizers: the paper's literal Q-learning (`any`), the improved agent (the default
`neighbour` + `start: best`), plain Q-learning (`start: random`), random search without
replacement, grid order, Optuna's TPE, and a greedy local search.
"""

from collections.abc import Callable
from dataclasses import replace

import numpy as np
import pandas as pd

from auvid.qlearning import AgentSettings, Grid, QSearch


class RandomSearch:
    """Configurations in a random order, without replacement."""

    def __init__(self, grid: Grid, seed: int):
        self.order = list(np.random.default_rng(seed).permutation(grid.size))

    def ask(self) -> int | None:
        return int(self.order[0]) if self.order else None

    def tell(self, state: int, mse: float) -> None:
        self.order.remove(state)


class GridOrder(RandomSearch):
    """Configurations in the grid's own order (the first hyperparameter slowest)."""

    def __init__(self, grid: Grid, seed: int):
        self.order = list(range(grid.size))


class LocalSearch:
    """Greedy: train the untried neighbours (one grid step in one hyperparameter) of the best
    configuration so far; where it has none, a random untried configuration."""

    def __init__(self, grid: Grid, seed: int):
        self.grid, self.rng, self.seen = grid, np.random.default_rng(seed), {}

    def ask(self) -> int | None:
        if len(self.seen) == self.grid.size:
            return None
        if self.seen:
            best = min(self.seen, key=self.seen.get)
            untried = [s for s in self.grid.neighbours(best) if s not in self.seen]
            if untried:
                return untried[0]
        untried = [s for s in range(self.grid.size) if s not in self.seen]
        return int(self.rng.choice(untried))

    def tell(self, state: int, mse: float) -> None:
        self.seen[state] = mse


class TPE:
    """Optuna's TPE sampler through its ask-and-tell interface, over the grid's values as
    categorical parameters; a configuration it suggests again is told its known MSE at once."""

    def __init__(self, grid: Grid, seed: int):
        import optuna

        optuna.logging.set_verbosity(optuna.logging.WARNING)
        self.grid, self.optuna, self.seen = grid, optuna, {}
        sampler = optuna.samplers.TPESampler(seed=seed)
        self.study = optuna.create_study(sampler=sampler)
        self.space = {
            name: optuna.distributions.CategoricalDistribution(list(values))
            for name, values in zip(grid.names, grid.values, strict=True)
        }
        self.trial = None

    def ask(self) -> int | None:
        for _ in range(50 * self.grid.size):  # repeats cost nothing; give up if it only repeats
            if self.trial is None:
                self.trial = self.study.ask(self.space)
            state = self.grid.state(self.trial.params)
            if state not in self.seen:
                return state
            self.study.tell(self.trial, self.seen[state])
            self.trial = None
        return None

    def tell(self, state: int, mse: float) -> None:
        self.seen[state] = mse
        self.study.tell(self.trial, mse)
        self.trial = None


def optimizers(default: AgentSettings, budget: int) -> dict[str, Callable[[Grid, int], object]]:
    """The optimizers compared, by name; the Q-learning agents with a budget of `budget`."""
    agent = replace(default, max_trainings=budget, max_episodes=100 * budget)

    def q(settings: AgentSettings) -> Callable[[Grid, int], QSearch]:
        return lambda grid, seed: QSearch(grid, settings, seed)

    return {
        "Q-learning, paper's literal (any)": q(replace(agent, actions="any", steps_per_episode=1)),
        "Q-learning, improved (default)": q(agent),
        "Q-learning, plain (start: random)": q(replace(agent, start="random")),
        "random search": RandomSearch,
        "grid order": GridOrder,
        "TPE (Optuna)": TPE,
        "local search": LocalSearch,
    }


def top_states(by_seed: np.ndarray, share: float = 0.01) -> set[int]:
    """The best `share` of the configurations by seed-mean MSE (at least one)."""
    count = max(1, int(np.ceil(share * len(by_seed))))
    return {int(s) for s in np.argsort(by_seed.mean(axis=1), kind="stable")[:count]}


def replay(
    make: Callable[[Grid, int], object],
    grid: Grid,
    by_seed: np.ndarray,
    budget: int,
    repeats: int,
    seed: int,
) -> tuple[np.ndarray, np.ndarray]:
    """(regret, found_top), each (repeats, budget), of one optimizer against a table `by_seed`
    (configurations in grid order x seeds, val MSE): the regret of its incumbent after t
    trainings and whether it has trained a top-1 % configuration by then (NaN and the last value
    after an optimizer that stops early)."""
    mean = by_seed.mean(axis=1)
    best, median = mean.min(), np.median(mean)
    top = top_states(by_seed)
    regret = np.full((repeats, budget), np.nan)
    found = np.zeros((repeats, budget), dtype=bool)
    for r in range(repeats):
        rng = np.random.default_rng([seed, r])
        seen = by_seed[np.arange(grid.size), rng.integers(by_seed.shape[1], size=grid.size)]
        optimizer = make(grid, int(rng.integers(2**31)))
        incumbent, hit = None, False
        for t in range(budget):
            state = optimizer.ask()
            if state is None:
                found[r, t:] = hit
                break
            optimizer.tell(state, seen[state])
            if incumbent is None or seen[state] < seen[incumbent]:
                incumbent = state
            hit = hit or state in top
            regret[r, t], found[r, t] = (mean[incumbent] - best) / (median - best), hit
    return regret, found


def summary(
    results: dict[str, tuple[np.ndarray, np.ndarray]], at=(10, 25, 50, 100)
) -> pd.DataFrame:
    """Per optimizer and budget of `at`: the median regret and the share of repeats that had
    trained a top-1 % configuration."""
    rows = []
    for name, (regret, found) in results.items():
        row = {"optimizer": name}
        for t in (t for t in at if t <= regret.shape[1]):
            row[f"median regret @{t}"] = float(np.nanmedian(regret[:, t - 1]))
            row[f"top-1% trained @{t}"] = float(found[:, t - 1].mean())
        rows.append(row)
    return pd.DataFrame(rows)
