"""The optimizers' replay against a tiny table with known answers, the table's check against
the grid, the replay scripts, and the paired bootstrap that compares optimizers."""

import importlib.util
import itertools

import numpy as np
import pandas as pd
import pytest
from helpers import REPO, write_params

from auvid.errors import AuvidError, run_stage
from auvid.hpo.hpobench import (
    RandomSearch,
    load_table,
    median_differences,
    optimizers,
    paired_median_difference,
    regret_at,
    replay,
    seed_matrix,
    summary,
    top_states,
)
from auvid.hpo.qlearning import Grid, agent_settings
from auvid.params import load_params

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


# -- the table, its check against the grid, and the scripts that read it ----------------------
SPACE = {"n_n1": [8, 16], "n_n2": [8, 16], "batch_size": [32, 64], "time_step": [5, 10]}
SEEDS = [2022, 1, 2]  # the tiny params' search.space.lstm and table.seeds (helpers.TINY)


def long_table(space: dict, seeds: list[int], seed: int = 0) -> pd.DataFrame:
    """A table as benchmarks/hpo/table.py writes it, val MSEs at random."""
    configs = list(itertools.product(*space.values()))
    rows = [dict(zip(space, c, strict=True)) | {"seed": s} for c in configs for s in seeds]
    table = pd.DataFrame(rows)
    table["val_mse"] = 1e-5 * (1 + np.random.default_rng(seed).random(len(table)))
    table["provenance"] = "a1"
    return table


def test_load_table_names_every_way_the_table_differs_from_the_grid(tmp_path):
    table = long_table(SPACE, SEEDS)
    wrong = table.drop(index=[0, 1, 2, 5])  # (8, 8, 32, 5) at every seed; (8, 8, 32, 10) seed 2
    stray = table.iloc[[7]].assign(n_n1=200)
    extra = table.iloc[[8]].assign(seed=7)
    path = tmp_path / "table.csv"
    pd.concat([wrong, stray, extra]).to_csv(path, index=False)
    with pytest.raises(AuvidError) as error:
        load_table(path, SPACE, SEEDS)
    message = str(error.value)
    assert str(path) in message and "search.space.lstm" in message and "\n" not in message
    assert "1 configurations not in the grid: (200, 8, 64, 5)" in message
    assert "1 of the grid's configurations missing: (8, 8, 32, 5)" in message
    assert "seed 2 lacks 1 configurations: (8, 8, 32, 10)" in message
    assert "seeds [7] are not in table.seeds" in message
    table.drop(columns="val_mse").to_csv(path, index=False)
    with pytest.raises(AuvidError, match="no column val_mse"):
        load_table(path, SPACE, SEEDS)
    table.to_csv(path, index=False)
    assert len(load_table(path, SPACE, SEEDS)[0]) == len(table)


def test_load_table_replays_one_provenance_and_says_which(tmp_path):
    table = long_table(SPACE, SEEDS)
    newer = long_table(SPACE, SEEDS, seed=1).assign(provenance="b2").iloc[:5]  # half built
    path = tmp_path / "table.csv"
    pd.concat([table, newer]).to_csv(path, index=False)
    rows, line = load_table(path, SPACE, SEEDS)  # the complete one, never a mix
    assert rows.equals(table) and line.startswith(f"provenance a1: {len(table)} rows")
    assert "other 5 rows left out" in line
    with pytest.raises(AuvidError, match="configurations missing"):
        load_table(path, SPACE, SEEDS, provenance="b")
    with pytest.raises(AuvidError, match="matches 0"):
        load_table(path, SPACE, SEEDS, provenance="c")


def test_seed_matrix_follows_the_grid_whatever_the_row_order():
    table = long_table(SPACE, SEEDS).sample(frac=1.0, random_state=3)
    grid = Grid(SPACE)
    by_seed = seed_matrix(table, grid, SEEDS)
    row = table.iloc[0]
    state = grid.state({name: int(row[name]) for name in SPACE})
    assert by_seed[state, SEEDS.index(row["seed"])] == row["val_mse"]
    assert not np.isnan(by_seed).any()


def script(name: str):
    spec = importlib.util.spec_from_file_location(name, REPO / f"benchmarks/hpo/{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("name", ["replay", "agent_sweep"])
def test_a_replay_over_a_table_of_another_grid_stops_with_a_clear_error(
    tmp_path, monkeypatch, capsys, name
):
    monkeypatch.chdir(tmp_path)
    write_params(tmp_path / "params.yaml")
    other = SPACE | {"n_n2": [8, 32]}  # one value of another grid: rows silently misaligned
    long_table(other, SEEDS).to_csv(tmp_path / "table.csv", index=False)
    args = ["--table", "table.csv", "--out", "out", "--repeats", "2"]
    assert run_stage(script(name).main, args) == 1
    err = capsys.readouterr().err
    assert err.startswith("error: table.csv is not the table of search.space.lstm")
    assert "(8, 32" in err
    assert not (tmp_path / "out").exists()


def test_the_replay_writes_the_repeats_behind_its_summary(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    write_params(tmp_path / "params.yaml")
    long_table(SPACE, SEEDS).to_csv(tmp_path / "table.csv", index=False)
    args = ["--table", "table.csv", "--out", "out", "--repeats", "8", "--budget", "12"]
    assert run_stage(script("replay").main, args) == 0
    summary_csv = pd.read_csv("out/summary.csv").set_index("optimizer")
    repeats = pd.read_csv("out/repeats.csv")
    assert set(repeats["trainings"]) == {10} and repeats["repeat"].nunique() == 8
    medians = repeats.groupby("optimizer")["regret"].median()
    assert np.allclose(medians[summary_csv.index], summary_csv["median regret @10"])
    differences = pd.read_csv("out/differences.csv")
    assert list(differences["versus"]) == ["random search", "TPE", "the baseline (16, 16, 32, 10)"]
    assert (differences["low"] <= differences["difference"]).all()
    assert (differences["difference"] <= differences["high"]).all()


# -- the paired bootstrap ----------------------------------------------------------------------
def test_a_paired_bootstrap_sees_a_shift_that_the_spread_between_repeats_hides():
    common = np.random.default_rng(0).random(200)  # what each repeat's seed draw costs everyone
    difference, low, high = paired_median_difference(common + 0.01, common)
    assert difference == pytest.approx(0.01) and low == pytest.approx(0.01)
    assert high == pytest.approx(0.01)
    noisy = common + np.random.default_rng(1).normal(0, 0.3, 200)  # no shift, much noise
    difference, low, high = paired_median_difference(noisy, common)
    assert low < 0 < high and low < difference < high


def test_the_paired_bootstrap_is_seeded_and_drops_pairs_with_a_stopped_optimizer():
    rng = np.random.default_rng(2)
    a, b = rng.random(50), rng.random(50)
    assert paired_median_difference(a, b) == paired_median_difference(a, b)
    a_stopped = np.append(a, np.nan)
    assert paired_median_difference(a_stopped, np.append(b, 5.0)) == paired_median_difference(a, b)
    with pytest.raises(ValueError):
        paired_median_difference(a, b[:-1])


def test_median_differences_compares_with_optimizers_and_a_fixed_regret():
    results = {
        "grid order": replay(optimizers(DEFAULT, 24)["grid order"], GRID, table(), 24, 4, 0),
        "random search": replay(RandomSearch, GRID, table(), 24, 4, 0),
    }
    repeats = regret_at(results, at=(10, 24))
    assert len(repeats) == 2 * 2 * 4
    out = median_differences(repeats, "random search", {"grid": "grid order", "fixed": 0.5})
    assert list(out["versus"]) == ["grid", "grid", "fixed", "fixed"]
    last = out[(out["versus"] == "grid") & (out["trainings"] == 24)].iloc[0]
    assert last["difference"] == last["low"] == last["high"] == 0.0  # both trained everything
    fixed = out[out["versus"] == "fixed"].set_index("trainings")["difference"]
    at_ten = np.median(results["random search"][0][:, 9])
    assert fixed[10] == pytest.approx(at_ten - 0.5) and fixed[24] == pytest.approx(-0.5)


def test_the_graybox_candidates_become_the_replayed_table():
    from auvid.hpo.grayboxgrid import candidate_matrix, replay_candidates
    from auvid.hpo.qlearning import agent_settings
    from auvid.hpo.trials import DIVERGED_M
    from auvid.params import load_params

    grid = Grid({"propeller_lag_s": [0.8, 1.0], "fin_lag_s": [0.1], "sum_steps": [1, 5]})
    rows = [
        (0.8, 0.1, "1 1 1 1 1 1", 0.3),
        (0.8, 0.1, "5 5 5 5 5 5", 0.1),
        (0.8, 0.1, "5 5 5 5 5 5", 9.0),  # the per-degree-of-freedom candidate, all at K = 5
        (0.8, 0.1, "1 5 5 1 5 5", 0.05),  # not a point of the grid
        (1.0, 0.1, "1 1 1 1 1 1", float("nan")),  # diverged
        (1.0, 0.1, "5 5 5 5 5 5", 0.2),
    ]
    names = ["propeller_lag_s", "fin_lag_s", "sum_steps", "val_position_error_m"]
    candidates = pd.DataFrame(rows, columns=names)
    scores = candidate_matrix(candidates, grid)[:, 0]
    assert list(scores) == [0.3, 0.1, DIVERGED_M, 0.2]  # grid order, the first of equals
    summary = replay_candidates(candidates, grid, agent_settings(load_params().search), 0, 5)
    assert (summary["median regret @4"] == 0).all()  # 4 configurations: every one tried
    with pytest.raises(AuvidError, match="lack 1 configurations of search.space.graybox"):
        candidate_matrix(candidates.iloc[:-1], grid)
