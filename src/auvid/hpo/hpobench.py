"""Optimizers replayed against the exhaustive table: is the search worth it?

Every optimizer is driven by ask and tell over the grid's states (flat indices). In each repeat it
sees, for each configuration, the val MSE of one seed drawn at random (what one real run sees),
and is run to a budget of distinct trainings; its incumbent after t trainings is the
configuration with the best MSE it saw, and its regret is that configuration's seed-mean MSE,
normalised so that 0 is the grid's best seed-mean and 1 its median.

Optimizers: the paper's literal Q-learning (`any`), the improved agent (the default
`neighbour` + `start: best`), plain Q-learning (`start: random`), random search without
replacement, grid order, Optuna's TPE, and a greedy local search.

The table is read and checked against the grid by `load_table`; per-repeat regrets are compared
by `median_differences` (a paired bootstrap: in a repeat every optimizer sees the same seeds).
"""

import itertools
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd

from auvid.errors import AuvidError
from auvid.hpo.qlearning import AgentSettings, Grid, QSearch

REBUILD = "rebuild it with `dvc repro benchmarks/hpo/dvc.yaml`"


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


def regrets(mean: np.ndarray) -> np.ndarray:
    """Each configuration's regret from its seed-mean MSE: 0 for the best, 1 for the median."""
    best, median = mean.min(), np.median(mean)
    return (mean - best) / (median - best)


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
    regret_of = regrets(by_seed.mean(axis=1))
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
            regret[r, t], found[r, t] = regret_of[incumbent], hit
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


# -- the table -------------------------------------------------------------------------------
def _examples(configs: Sequence[tuple], limit: int = 3) -> str:
    shown = ", ".join(str(tuple(c)) for c in sorted(configs)[:limit])
    return shown + (f" and {len(configs) - limit} more" if len(configs) > limit else "")


def one_provenance(table: pd.DataFrame, provenance: str | None = None) -> tuple[pd.DataFrame, str]:
    """The rows of one provenance and a line that says which: the one whose digest starts with
    `provenance`, or by default the one with the most rows (a tie is refused: name one)."""
    counts = table["provenance"].value_counts()
    listing = "; ".join(f"{name} ({n} rows)" for name, n in counts.items())
    if provenance is not None:
        names = [name for name in counts.index if str(name).startswith(provenance)]
        if len(names) != 1:
            raise AuvidError(
                f"provenance {provenance!r} matches {len(names)} of the table's provenances "
                f"({listing}): give a longer prefix of one"
            )
        name = names[0]
    elif len(counts) == 0:
        raise AuvidError("the table has no rows: build it (dvc repro benchmarks/hpo/dvc.yaml)")
    elif len(counts) > 1 and counts.iloc[0] == counts.iloc[1]:
        raise AuvidError(
            f"the table holds provenances of equal size ({listing}): name one (--provenance)"
        )
    else:
        name = counts.index[0]
    rows = table[table["provenance"] == name]
    first = rows.iloc[0]
    keys = ("torch", "device", "threads", "code", "data")
    parts = [f"{k} {first[k]}" for k in keys if k in rows and pd.notna(first[k])]
    line = f"provenance {name}: {len(rows)} rows" + "".join(f", {part}" for part in parts)
    others = len(table) - len(rows)
    return rows, line + (
        f" (the table's other {others} rows left out: {listing})" if others else ""
    )


def load_table(
    path: str | Path, space: dict[str, list[int]], seeds: list[int], provenance: str | None = None
) -> tuple[pd.DataFrame, str]:
    """The rows of one provenance (`one_provenance`) of the exhaustive table at `path`, checked
    to hold one val MSE per configuration of the grid `space` (params.yaml search.space.lstm) and
    seed of `seeds` (table.seeds): the rows the replay uses, and the line that says whose.
    Anything else is an AuvidError that names what differs."""
    table = pd.read_csv(path, dtype={"provenance": str})
    if "provenance" not in table:
        raise AuvidError(f"{path}: no column provenance; {REBUILD}")
    table, line = one_provenance(table, provenance)
    names = list(space)
    lacking = [c for c in [*names, "seed", "val_mse"] if c not in table.columns]
    if lacking:
        raise AuvidError(f"{path}: no column {', '.join(lacking)}; {REBUILD}")
    if table[[*names, "seed", "val_mse"]].isna().any().any():
        raise AuvidError(f"{path}: empty cells in {', '.join(names)}, seed or val_mse; {REBUILD}")
    keys = [tuple(int(v) for v in row) for row in table[names].itertuples(index=False)]
    grid = set(itertools.product(*(sorted(v) for v in space.values())))
    present, problems = set(keys), []
    if outside := present - grid:
        problems.append(f"{len(outside)} configurations not in the grid: {_examples(outside)}")
    if missing := grid - present:
        problems.append(
            f"{len(missing)} of the grid's configurations missing: {_examples(missing)}"
        )
    by_seed = pd.Series(keys).groupby(table["seed"].to_numpy()).agg(set)
    for seed in seeds:
        if lacks := (present & grid) - by_seed.get(seed, set()):
            problems.append(f"seed {seed} lacks {len(lacks)} configurations: {_examples(lacks)}")
    if extra := sorted(set(by_seed.index) - set(seeds)):
        problems.append(f"seeds {extra} are not in table.seeds")
    if (twice := pd.Series(list(zip(keys, table["seed"], strict=True))).duplicated()).any():
        problems.append(f"{int(twice.sum())} (configuration, seed) pairs have more than one row")
    if problems:
        raise AuvidError(
            f"{path} is not the table of search.space.lstm ({len(grid)} configurations) x "
            f"table.seeds {seeds}: {'; '.join(problems)}. Restore those params or {REBUILD}"
        )
    return table, line


def seed_matrix(table: pd.DataFrame, grid: Grid, seeds: list[int]) -> np.ndarray:
    """The val MSE of a checked table as (configurations in grid order) x `seeds`."""
    by_seed = np.full((grid.size, len(seeds)), np.nan)
    column = {seed: j for j, seed in enumerate(seeds)}
    for row in table.to_dict("records"):
        state = grid.state({name: int(row[name]) for name in grid.names})
        by_seed[state, column[row["seed"]]] = row["val_mse"]
    return by_seed


# -- comparing optimizers --------------------------------------------------------------------
def paired_median_difference(
    a: np.ndarray, b: np.ndarray, level: float = 0.95, resamples: int = 10_000, seed: int = 0
) -> tuple[float, float, float]:
    """median(a) - median(b) and its percentile bootstrap interval at `level`, resampling the
    pairs (a[i], b[i]) together: the regrets of two optimizers in the same repeat, which saw the
    same seed draws. Pairs with a NaN (an optimizer that had stopped) are left out."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape or a.ndim != 1:
        raise ValueError(f"paired samples need one shape, not {a.shape} and {b.shape}")
    kept = ~(np.isnan(a) | np.isnan(b))
    a, b = a[kept], b[kept]
    if not len(a):
        return np.nan, np.nan, np.nan
    picks = np.random.default_rng(seed).integers(len(a), size=(resamples, len(a)))
    spread = np.median(a[picks], axis=1) - np.median(b[picks], axis=1)
    low, high = np.quantile(spread, [(1 - level) / 2, (1 + level) / 2])
    return float(np.median(a) - np.median(b)), float(low), float(high)


def regret_at(
    results: dict[str, tuple[np.ndarray, np.ndarray]], at: Sequence[int] = (10, 25, 50, 100)
) -> pd.DataFrame:
    """The per-repeat rows behind `summary`: optimizer, repeat, trainings (of `at`), regret and
    whether it had trained a top-1 % configuration."""
    rows = [
        {"optimizer": name, "repeat": r, "trainings": t}
        | {"regret": float(regret[r, t - 1]), "top-1% trained": bool(found[r, t - 1])}
        for name, (regret, found) in results.items()
        for t in at
        if t <= regret.shape[1]
        for r in range(regret.shape[0])
    ]
    return pd.DataFrame(rows)


def median_differences(
    repeats: pd.DataFrame, optimizer: str, others: dict[str, str | float], level: float = 0.95
) -> pd.DataFrame:
    """Per other (the name of an optimizer of `repeats`, or a fixed regret per budget, e.g. a
    configuration's) and budget: the median regret of `optimizer` minus the other's, with its
    paired bootstrap interval. `repeats` as `regret_at` writes it."""
    by = repeats.pivot(index=["trainings", "repeat"], columns="optimizer", values="regret")
    rows = []
    for versus, other in others.items():
        for t, one in by.groupby(level="trainings"):
            b = one[other].to_numpy() if isinstance(other, str) else np.full(len(one), other)
            difference, low, high = paired_median_difference(one[optimizer].to_numpy(), b, level)
            rows.append({"optimizer": optimizer, "versus": versus, "trainings": int(t)})
            rows[-1] |= {"difference": difference, "low": low, "high": high}
    return pd.DataFrame(rows)
