"""Throughput of the exhaustive table's build: trainings per hour with 1 and with 2 local Ray
workers, on the same trainings, measured in one run (each in a fresh trial cache and MLflow
store, so nothing is reused).

    python benchmarks/hpo_throughput.py [--seeds 8]

Needs the windows of the default pipeline (`dvc repro window`). The trainings are 4
configurations of the default grid (50 or 100 units in the first layer, 50 in the second, batch
32, time step 5 or 10) at the `train` settings of params.yaml, once per seed.
"""

import argparse
import os
import tempfile
import time
from pathlib import Path

from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import load_windows
from auvid.hpo.table import build_table
from auvid.params import Params, load_params

SPACE = {"n_n1": [50, 100], "n_n2": [50], "batch_size": [32], "time_step": [5, 10]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=8)
    args = parser.parse_args()
    raw = load_params("params.yaml").model_dump()
    raw["search"]["space"] = SPACE
    raw["table"]["seeds"] = list(range(args.seeds))
    params = Params.model_validate(raw)
    splits = {s: load_windows(Path("data/windows") / f"{s}.npz") for s in ("train", "val", "test")}
    scaler = MinMaxScaler.load("data/windows/scaler.json")
    trainings = 4 * args.seeds
    rates = {}
    for workers in (1, 2):
        with tempfile.TemporaryDirectory() as tmp:
            os.environ["AUVID_STATE"] = tmp
            os.environ["MLFLOW_TRACKING_URI"] = f"sqlite:///{tmp}/mlflow.db"
            start = time.perf_counter()
            build_table(params, splits, scaler, Path(tmp) / "table.csv", workers=workers)
            seconds = time.perf_counter() - start
        rates[workers] = 3600 * trainings / seconds
        print(f"{workers} worker(s): {trainings} trainings in {seconds:.0f} s, "
              f"{rates[workers]:.0f} trainings per hour")  # fmt: skip
    print(f"speed-up with 2 workers: {rates[2] / rates[1]:.2f}x")


if __name__ == "__main__":
    main()
