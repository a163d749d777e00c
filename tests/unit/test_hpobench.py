"""The optimizers' replay against a tiny table with known answers."""

import numpy as np
import pytest
from helpers import REPO

from auvid.hpobench import RandomSearch, optimizers, replay, summary, top_states
from auvid.params import load_params
from auvid.qlearning import Grid
from auvid.search import agent_settings

GRID = Grid({"a": [1, 2], "b": [1, 2], "c": [1, 2, 3], "d": [1, 2]})  # 24 configurations
DEFAULT = agent_settings(load_params(REPO / "params.yaml").search)


def table(noise: float = 0.0) -> np.ndarray:
    """Seed-mean MSEs in a bowl, 3 seeds that differ by `noise` (0: the seeds agree)."""
    rng = np.random.default_rng(0)
    base = 1.0 + rng.permutation(GRID.size) / GRID.size
    return base[:, None] + noise * rng.standard_normal((GRID.size, 3))


def test_grid_order_has_regret_zero_from_the_training_of_the_best_configuration():
    by_seed = table()
    best = int(np.argmin(by_seed.mean(axis=1)))
    regret, found = replay(optimizers(DEFAULT, 24)["grid order"], GRID, by_seed, 24, 3, 0)
    assert (regret[:, best:] == 0).all() and (regret[:, :best] > 0).all()
    assert found[:, best:].all() and best in top_states(by_seed)


def test_random_search_without_replacement_trains_every_configuration_once():
    search, trained = RandomSearch(GRID, 5), []
    while (state := search.ask()) is not None:
        search.tell(state, 1.0)
        trained.append(state)
    assert sorted(trained) == list(range(GRID.size))
    regret, found = replay(RandomSearch, GRID, table(), GRID.size, 20, 1)
    assert (regret[:, -1] == 0).all() and found[:, -1].all()


@pytest.mark.parametrize("name", list(optimizers(DEFAULT, 10)))
def test_same_seed_same_curves_and_regret_never_rises(name):
    make = optimizers(DEFAULT, 10)[name]
    a = replay(make, GRID, table(0.05), 10, 5, 7)
    b = replay(make, GRID, table(0.05), 10, 5, 7)
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1], b[1])
    agreed, _ = replay(make, GRID, table(), 10, 5, 7)  # seeds that agree: what it sees is true
    assert (np.diff(agreed, axis=1) <= 1e-12).all()


def test_summary_reads_the_curves():
    results = {"grid order": replay(optimizers(DEFAULT, 24)["grid order"], GRID, table(), 24, 2, 0)}
    row = summary(results, at=(10, 24)).iloc[0]
    assert row["optimizer"] == "grid order" and row["top-1% trained @24"] == 1.0
    assert row["median regret @24"] == 0.0
