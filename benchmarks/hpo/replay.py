"""Replay the optimizers against the exhaustive table (benchmarks/hpo/table.csv): regret curves,
the chance to have trained a top-1 % configuration, and the seed-to-seed spread.

    python benchmarks/hpo/replay.py [--repeats 200] [--budget 100]

Writes benchmarks/hpo/regret.csv (per optimizer and budget: median and quartiles of the regret),
benchmarks/hpo/summary.csv (median regret and top-1 % share at 10, 25, 50 and 100 trainings),
benchmarks/hpo/spread.csv (per configuration: the seed mean, std, min, max of the val MSE and its
rank by the mean; the report reads it and summary.csv) and benchmarks/hpo/regret.png, and prints
the summary, the seed spread, and the rank of the search's winner (reports/search/best.json)
among the configurations. Needs the complete table.
"""

import argparse
import json
import sys
import time
from pathlib import Path

import matplotlib
import numpy as np
import pandas as pd

from auvid.hpobench import optimizers, replay, summary
from auvid.params import load_params
from auvid.qlearning import Grid
from auvid.search import agent_settings
from auvid.table import COLUMNS, seed_spread

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).parent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=200)
    parser.add_argument("--budget", type=int, default=100)
    args = parser.parse_args()
    params = load_params("params.yaml")
    grid = Grid(params.search.space.model_dump())
    table = pd.read_csv(HERE / "table.csv")
    seeds = params.table.seeds
    expected = grid.size * len(seeds)
    if len(table) < expected:
        sys.exit(
            f"error: {HERE / 'table.csv'} has {len(table)} of {expected} trainings; complete it "
            "with `dvc repro benchmarks/hpo/dvc.yaml`"
        )
    by_seed = table.pivot_table(index=COLUMNS[:4], columns="seed", values="val_mse")
    by_seed = by_seed.sort_index()[seeds].to_numpy()  # grid order: sorted values, row-major
    start, results = time.perf_counter(), {}
    for name, make in optimizers(agent_settings(params.search), args.budget).items():
        results[name] = replay(make, grid, by_seed, args.budget, args.repeats, params.seed)
    curves = [
        {"optimizer": name, "trainings": t + 1, "median": np.nanmedian(r[:, t])}
        | {"q25": np.nanpercentile(r[:, t], 25), "q75": np.nanpercentile(r[:, t], 75)}
        for name, (r, _) in results.items()
        for t in range(args.budget)
    ]
    pd.DataFrame(curves).to_csv(HERE / "regret.csv", index=False)
    table_out = summary(results)
    table_out.to_csv(HERE / "summary.csv", index=False)
    figure(pd.DataFrame(curves), HERE / "regret.png")

    spread = seed_spread(table)
    print(table_out.to_string(index=False, float_format=lambda v: f"{v:.3f}"))
    print(
        f"\n{args.repeats} repeats x {len(results)} optimizers in "
        f"{time.perf_counter() - start:.0f} s; seed-to-seed spread of the val MSE (std / mean), "
        f"median over configurations: {(spread['std'] / spread['mean']).median():.1%}"
    )
    spread["rank"] = spread["mean"].rank(method="min").astype(int)
    spread.sort_values("rank").to_csv(HERE / "spread.csv", index=False, float_format="%.6g")
    best = Path("reports/search/best.json")
    if best.exists():
        config = json.loads(best.read_text())["configuration"]
        row = spread.set_index(COLUMNS[:4]).loc[tuple(config[c] for c in COLUMNS[:4])]
        print(
            f"the search's winner {tuple(config.values())}: rank {int(row['rank'])} of "
            f"{len(spread)} by seed mean, val MSE {row['mean']:.3g} +- {row['std']:.2g} over "
            f"{int(row['count'])} seeds"
        )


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
    main()
