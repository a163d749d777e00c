"""Replay the optimizers against the exhaustive table (benchmarks/hpo/table.csv): regret curves,
the chance to have trained a top-1 % configuration, and the seed-to-seed spread.

    python benchmarks/hpo/replay.py [--repeats 200] [--budget 100] [--table T] [--out DIR]

Checks that the table holds every configuration of params.yaml's search.space.lstm once per seed of
table.seeds (and nothing else), then writes to DIR (benchmarks/hpo/): regret.csv (per optimizer
and budget: median and quartiles of the regret), summary.csv (median regret and top-1 % share at
10, 25, 50 and 100 trainings), repeats.csv (the regret of every repeat at those budgets),
differences.csv (the improved Q-learning's median regret minus random search's, TPE's and the
baseline configuration's, with 95 % paired bootstrap intervals), spread.csv (per configuration:
the seed mean, std, min, max of the val MSE and its rank by the mean) and regret.png; the report
reads spread.csv, summary.csv and repeats.csv. Prints the summary, the differences, the seed
spread and the rank of the search's winner (reports/search/best.json) among the configurations.
"""

import argparse
import json
import sys
import time
from pathlib import Path

import matplotlib
import numpy as np
import pandas as pd

from auvid.errors import run_stage
from auvid.hpo.hpobench import (
    load_table,
    median_differences,
    optimizers,
    regret_at,
    regrets,
    replay,
    seed_matrix,
    summary,
)
from auvid.hpo.qlearning import Grid, agent_settings
from auvid.hpo.table import COLUMNS, seed_spread
from auvid.params import load_params

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).parent
AT = (10, 25, 50, 100)  # the budgets of summary.csv and repeats.csv
AGENT = "Q-learning, improved (default)"


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=200)
    parser.add_argument("--budget", type=int, default=100)
    parser.add_argument("--table", default=str(HERE / "table.csv"))
    parser.add_argument("--out", default=str(HERE))
    parser.add_argument("--params", default="params.yaml")
    parser.add_argument("--provenance", help="a prefix of the table's provenance to replay")
    args = parser.parse_args(argv)
    params, out = load_params(args.params), Path(args.out)
    space, seeds = params.search.space.lstm.model_dump(), params.table.seeds
    grid = Grid(space)
    table, provenance = load_table(args.table, space, seeds, args.provenance)
    print(f"table: {provenance}")
    by_seed = seed_matrix(table, grid, seeds)
    start, results = time.perf_counter(), {}
    for name, make in optimizers(agent_settings(params.search), args.budget).items():
        results[name] = replay(make, grid, by_seed, args.budget, args.repeats, params.seed)
    curves = [
        {"optimizer": name, "trainings": t + 1, "median": np.nanmedian(r[:, t])}
        | {"q25": np.nanpercentile(r[:, t], 25), "q75": np.nanpercentile(r[:, t], 75)}
        for name, (r, _) in results.items()
        for t in range(args.budget)
    ]
    out.mkdir(parents=True, exist_ok=True)
    pd.DataFrame(curves).to_csv(out / "regret.csv", index=False)
    table_out = summary(results, AT)
    table_out.to_csv(out / "summary.csv", index=False)
    repeats = regret_at(results, AT)
    repeats.to_csv(out / "repeats.csv", index=False)
    differences = median_differences(repeats, AGENT, versus(params, grid, by_seed))
    differences.to_csv(out / "differences.csv", index=False, float_format="%.6g")
    figure(pd.DataFrame(curves), out / "regret.png")

    spread = seed_spread(table)
    print(table_out.to_string(index=False, float_format=lambda v: f"{v:.3f}"))
    print(differences.to_string(index=False, float_format=lambda v: f"{v:+.3f}"))
    print(
        f"\n{args.repeats} repeats x {len(results)} optimizers in "
        f"{time.perf_counter() - start:.0f} s; seed-to-seed spread of the val MSE (std / mean), "
        f"median over configurations: {(spread['std'] / spread['mean']).median():.1%}"
    )
    spread["rank"] = spread["mean"].rank(method="min").astype(int)
    spread.sort_values("rank").to_csv(out / "spread.csv", index=False, float_format="%.6g")
    best, spread = Path("reports/search/best.json"), spread.set_index(COLUMNS[:4])
    config = json.loads(best.read_text())["configuration"] if best.exists() else {}
    if (key := tuple(config.get(c) for c in COLUMNS[:4])) in spread.index:  # this grid's search
        row = spread.loc[key]
        print(
            f"the search's winner {tuple(config.values())}: rank {int(row['rank'])} of "
            f"{len(spread)} by seed mean, val MSE {row['mean']:.3g} +- {row['std']:.2g} over "
            f"{int(row['count'])} seeds"
        )


def versus(params, grid: Grid, by_seed: np.ndarray) -> dict[str, str | float]:
    """What the improved agent is compared with: random search, TPE and, when it is a
    configuration of the grid, the baseline's fixed regret (what not searching gets)."""
    others: dict[str, str | float] = {"random search": "random search", "TPE": "TPE (Optuna)"}
    config = params.train_baseline.config
    if isinstance(config, list) and all(v in grid.values[i] for i, v in enumerate(config)):
        state = grid.state(dict(zip(grid.names, config, strict=True)))
        others[f"the baseline {tuple(config)}"] = float(regrets(by_seed.mean(axis=1))[state])
    return others


def figure(curves: pd.DataFrame, path: Path) -> None:
    fig, ax = plt.subplots(figsize=(8, 5))
    for name, one in curves.groupby("optimizer", sort=False):
        ax.plot(one["trainings"], one["median"], label=name)
        ax.fill_between(one["trainings"], one["q25"], one["q75"], alpha=0.15)
    ax.set(xlabel="distinct trainings", ylabel="regret (0: best configuration, 1: grid median)")
    ax.set_yscale("symlog", linthresh=0.01)
    ax.legend(fontsize=8)
    ax.set_title("Optimizers replayed against the exhaustive table (median, interquartile band)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(run_stage(main))
