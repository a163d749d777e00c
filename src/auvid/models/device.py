"""Where a training runs: `train.device` resolved, and the CPU threads. `device_type` and
`cpu_threads` have no side effects (the trial key is computed from them); `pick_device` sets the
process up for a training."""

import os

import torch

from auvid.errors import AuvidError


def device_type(name: str) -> str:
    """`train.device` resolved without side effects: `auto` is CUDA when present, else the CPU."""
    if name == "cuda" and not torch.cuda.is_available():
        raise AuvidError("train.device: cuda, but no CUDA device is available; use auto or cpu")
    if name == "auto":
        return "cuda" if torch.cuda.is_available() else "cpu"
    return name


def cpu_threads() -> int:
    """The torch threads a CPU training here uses: OMP_NUM_THREADS where that is set (Ray sets
    it to a worker's CPU share), else one per core, at most 8 (the matrices of this model are
    too small to feed more)."""
    cores = min(len(os.sched_getaffinity(0)), 8)
    return max(1, int(os.environ.get("OMP_NUM_THREADS") or cores))


def pick_device(name: str) -> torch.device:
    """The device of `device_type(name)`, set up for training: on the CPU `cpu_threads()`
    threads; on a GPU the deterministic kernels."""
    name = device_type(name)
    if name == "cpu":
        torch.set_num_threads(cpu_threads())
    else:  # same seed, same numbers on a GPU too, at some cost in speed
        torch.backends.cudnn.deterministic = True
        torch.backends.cudnn.benchmark = False
    return torch.device(name)
