"""Shared test helpers: the repository root and small params files."""

from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[1]


def params_dict(**changes) -> dict:
    """The repository's params.yaml as a dict, with dotted-key changes applied
    (e.g. `simulate__ident_samples=400` or {"simulate.ident_samples": 400})."""
    params = yaml.safe_load((REPO / "params.yaml").read_text())
    for dotted, value in changes.items():
        *parents, leaf = dotted.replace("__", ".").split(".")
        node = params
        for key in parents:
            node = node[key]
        node[leaf] = value
    return params


TINY = {
    "simulate.ident_samples": 400,
    "simulate.test_samples": 120,
    "window.n_train": 250,
    "search.space.n_n1": [8, 16],
    "search.space.n_n2": [8, 16],
    "search.space.batch_size": [32, 64],
    "search.space.time_step": [5, 10],
    "search.max_trainings": 5,
    "search.max_episodes": 4,
    "search.steps_per_episode": 2,
    "evaluate.horizons": [1, 5, 20],
    "prepare.min_rows": 50,
    "train.epochs": 2,
    "train_baseline.config": [16, 16, 32, 10],
}


def write_params(path: Path, **changes) -> Path:
    path.write_text(yaml.safe_dump(params_dict(**(TINY | changes)), sort_keys=False))
    return path


def snapshot(*folders: Path) -> dict[str, bytes]:
    """Every file below the folders, by path: to check that a failed stage changed nothing."""
    return {str(p): p.read_bytes() for f in folders for p in Path(f).rglob("*") if p.is_file()}
