"""The exhaustive table of the LSTM's search grid: every configuration of `search.space.lstm`
trained with the `train` settings once per seed of `table.seeds`, so that optimizers can be
replayed against it (the tabular benchmarks of NAS-Bench and HPOBench) instead of training again.

Trainings are Ray tasks, one CPU and one torch thread each: a local Ray instance with a worker per
core by default, or the cluster that RAY_ADDRESS (or `table.address`) names. They go through the
search's trial cache: the driver stores each finished training there (checkpoint and scores) and
logs it as an MLflow run nested under the table's parent run, so a configuration the search
trained is not trained again and the search reuses the table's. The table file itself is the
record across machines, and it never loses a row: every row carries its key (the cache entry)
and its provenance (torch, device, threads, code, data: `TrialCache.provenance`), a build trains
only the keys it lacks, and a build under another provenance (other code, another torch, a GPU)
adds its rows beside the rows it cannot reproduce. Readers take the rows of one provenance
(`hpobench.one_provenance`), never a mix.
"""

import os
import time
from pathlib import Path

import pandas as pd
from tqdm import tqdm

from auvid.data.scaling import MinMaxScaler
from auvid.errors import AuvidError
from auvid.hpo.qlearning import Grid
from auvid.hpo.trialcache import Trial, TrialCache, store_training, trial_cache
from auvid.models.base import Family
from auvid.models.lstm import LSTMFamily
from auvid.models.network import LSTMConfig
from auvid.models.training import TrainResult, TrainSettings, train_model, train_settings
from auvid.params import Params
from auvid.physics.vehicle import STATE_GROUPS
from auvid.tracking import close_parent, open_parent

COLUMNS = ["n_n1", "n_n2", "batch_size", "time_step", "seed"]
SCORES = [f"{s}_mse{g}" for s in ("val", "test") for g in ["", *(f"_{g}" for g in STATE_GROUPS)]]
PROVENANCE = ["provenance", "torch", "device", "threads", "code", "data", "test"]
THREADS = 1  # torch threads per training: a Ray task has one CPU


def train_one(
    family: Family, config: LSTMConfig, splits: dict, settings: TrainSettings
) -> TrainResult:
    """One training in a Ray worker, with the thread count its cache key holds."""
    os.environ["OMP_NUM_THREADS"] = str(THREADS)
    return train_model(family, config, splits["train"], splits["val"], settings)


def table_row(config: LSTMConfig, seed: int, cache: TrialCache, trial: Trial) -> dict:
    return {
        **config.as_dict(),
        "seed": seed,
        **{name: trial.scores[name] for name in SCORES},
        "seconds": trial.seconds,
        "epochs": len(trial.val_loss),
        "best_epoch": trial.best_epoch,
        "key": cache.entry(config).name,
        **cache.provenance(),
    }


def read_table(path: Path) -> pd.DataFrame:
    """The table at `path` (every provenance), or an empty one."""
    if not path.exists():
        return pd.DataFrame(columns=[*COLUMNS, "key", *PROVENANCE])
    text = {name: str for name in ["key", *PROVENANCE] if name != "threads"}
    table = pd.read_csv(path, dtype=text)
    missing = [name for name in [*COLUMNS, "key", *PROVENANCE] if name not in table]
    if missing:
        raise AuvidError(
            f"{path}: no column {', '.join(missing)}; a table without provenance cannot be "
            "extended safely: rebuild it elsewhere or restore it from git"
        )
    return table


def build_table(
    params: Params, splits: dict, scaler: MinMaxScaler, out: Path, workers: int | None = None
) -> pd.DataFrame:
    """Train what the table at `out` lacks under this provenance, writing it after every
    training (the rows of other provenances kept); returns this provenance's rows."""
    import ray

    family = LSTMFamily.fit(
        splits["train"], scaler, params.prepare.dt, max(params.search.space.lstm.time_step)
    )
    grid = Grid(params.search.space.lstm.model_dump())
    done = read_table(out)
    rows = dict(zip(done["key"], done.to_dict("records"), strict=True))  # every row, kept
    todo = []  # (config, seed, cache) of the trainings this provenance lacks
    for seed in params.table.seeds:
        cache = trial_cache(params.train, seed, family, splits, threads=THREADS)
        for state in range(grid.size):
            config = LSTMConfig(**grid.config(state))
            key = cache.entry(config).name
            if key in rows:
                continue
            if (trial := cache.get(config)) is not None and trial.scores:  # the search's
                rows[key] = table_row(config, seed, cache, trial)
            else:
                todo.append((config, seed, cache))
    write_table(out, rows)
    if not todo:
        return own_rows(out, cache)

    address = os.environ.get("RAY_ADDRESS") or params.table.address
    cpus = None if address else (workers or params.table.workers or os.cpu_count())
    ray.init(address=address, num_cpus=cpus, include_dashboard=False, log_to_driver=False)
    parent = open_parent("table", {"seeds": str(params.table.seeds), "trainings": len(todo)})
    try:
        remote = ray.remote(num_cpus=1)(train_one)
        data = ray.put(splits)
        pending = {}
        for config, seed, cache in todo:
            settings = train_settings(params, seed=seed)
            pending[remote.remote(family, config, data, settings)] = (config, seed, cache)
        with tqdm(total=len(todo), desc="table", unit="training") as bar:
            while pending:
                (ready,), _ = ray.wait(list(pending), num_returns=1)
                config, seed, cache = pending.pop(ready)
                result = ray.get(ready)
                tags = {"stage": "table", "seed": str(seed)}
                trial = store_training(cache, family, config, result, splits, tags, parent)
                rows[cache.entry(config).name] = table_row(config, seed, cache, trial)
                write_table(out, rows)
                bar.update()
                bar.set_postfix_str(f"{config.label} seed {seed} val {trial.scores['val_mse']:.3g}")
    except BaseException:
        close_parent(parent, [], "KILLED")
        raise
    finally:
        ray.shutdown()
    close_parent(parent, [out])
    return own_rows(out, cache)


def own_rows(out: Path, cache: TrialCache) -> pd.DataFrame:
    table = read_table(out)
    return table[table["provenance"] == cache.provenance()["provenance"]]


def write_table(out: Path, rows: dict[str, dict]) -> None:
    """The table, sorted by provenance, configuration and seed, replacing the old file at once:
    a kill during the write leaves the previous file."""
    table = pd.DataFrame(list(rows.values()))
    if len(table):
        table = table.sort_values(["provenance", *COLUMNS], kind="stable")
    tmp = out.with_name(f".{out.name}.{os.getpid()}.{time.monotonic_ns()}")
    out.parent.mkdir(parents=True, exist_ok=True)
    try:
        table.to_csv(tmp, index=False, float_format="%.6g")
        tmp.replace(out)
    finally:
        tmp.unlink(missing_ok=True)


def seed_spread(table: pd.DataFrame) -> pd.DataFrame:
    """Per configuration: the mean, standard deviation, min and max of the val MSE over seeds."""
    grouped = table.groupby(COLUMNS[:4])["val_mse"]
    return grouped.agg(["mean", "std", "min", "max", "count"]).reset_index()
