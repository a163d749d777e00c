"""Training speed: auvid's trainer against the textbook PyTorch loop, measured in the same run.

For each configuration it prints seconds per epoch and windows per second of both loops and
their ratio. The textbook loop is a DataLoader over a TensorDataset, nn.LSTM, per-batch
`.to(device)` and `loss.item()`; auvid's is `auvid.models.training.train_epoch` (device-resident
windows, index batches, fused Adam, one read of the loss per epoch). Both train the same model
class from the same initial weights on the same windows. The two loops alternate, and each figure
is the best of --repeats epochs, so that a busy machine penalises neither.

    python benchmarks/train_speed.py            # data/windows/train.npz if built, else synthetic
    python benchmarks/train_speed.py --profile  # and where the time goes at (200, 200, 8, 20)
"""

import argparse
import time
from pathlib import Path

import numpy as np
import torch
from torch import nn
from torch.utils.data import DataLoader, TensorDataset

from auvid.data.windowing import load_windows
from auvid.models.device import pick_device
from auvid.models.lstm import LSTMFamily
from auvid.models.network import IdentificationLSTM, LSTMConfig
from auvid.models.training import as_tensors, make_optimiser, train_epoch

CONFIGS = [
    LSTMConfig(50, 50, 64, 5),  # the cheapest corner
    LSTMConfig(50, 50, 8, 10),  # the paper's episode 0
    LSTMConfig(100, 150, 16, 15),
    LSTMConfig(200, 200, 8, 20),  # the costliest corner
]


def textbook_epoch(model, optimiser, loader, device) -> float:
    model.train()
    criterion = nn.MSELoss()
    running = 0.0
    for xb, yb in loader:
        xb, yb = xb.to(device), yb.to(device)
        optimiser.zero_grad()
        loss = criterion(model(xb), yb)
        loss.backward()
        optimiser.step()
        running += loss.item()
    return running / len(loader)


PAPER_FAMILY = LSTMFamily(scaler=None, dt=0.1)  # the paper's family uses neither


def timed(fn) -> float:
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def compare(config: LSTMConfig, windows: dict, device: torch.device, repeats: int) -> dict:
    torch.manual_seed(0)
    textbook_model = IdentificationLSTM(config).to(device)
    auvid_model = IdentificationLSTM(config).to(device)
    auvid_model.load_state_dict(textbook_model.state_dict())
    textbook_opt = torch.optim.Adam(textbook_model.parameters(), lr=1e-3)
    auvid_opt = make_optimiser(auvid_model, 1e-3)
    cpu_inputs = torch.from_numpy(np.ascontiguousarray(windows["inputs"][:, -config.time_step :]))
    dataset = TensorDataset(cpu_inputs, torch.from_numpy(windows["targets"]))
    loader = DataLoader(dataset, batch_size=config.batch_size, shuffle=True)
    x, y = as_tensors(PAPER_FAMILY, windows, config.time_step, device)
    shuffle = torch.Generator().manual_seed(0)
    textbook, ours = [], []
    for _ in range(repeats):
        textbook.append(timed(lambda: textbook_epoch(textbook_model, textbook_opt, loader, device)))
        ours.append(
            timed(lambda: train_epoch(auvid_model, auvid_opt, x, y, config.batch_size, shuffle))
        )
    n = len(x)
    return {"textbook": min(textbook), "auvid": min(ours), "windows": n}


def profile(config: LSTMConfig, windows: dict, device: torch.device, steps: int = 100) -> None:
    """Self time per operator over `steps` optimiser steps of auvid's loop."""
    from torch.profiler import ProfilerActivity
    from torch.profiler import profile as torch_profile

    model = IdentificationLSTM(config).to(device)
    optimiser = make_optimiser(model, 1e-3)
    x, y = as_tensors(PAPER_FAMILY, windows, config.time_step, device)
    x, y = x[: steps * config.batch_size], y[: steps * config.batch_size]
    shuffle = torch.Generator().manual_seed(0)
    train_epoch(model, optimiser, x[:160], y[:160], config.batch_size, shuffle)  # warm up
    with torch_profile(activities=[ProfilerActivity.CPU]) as prof:
        train_epoch(model, optimiser, x, y, config.batch_size, shuffle)
    events = prof.key_averages()
    total = sum(e.self_cpu_time_total for e in events)
    print(f"\nwhere the time goes, {config.label}, {steps} steps (self CPU time):")
    for e in sorted(events, key=lambda e: -e.self_cpu_time_total)[:8]:
        share = e.self_cpu_time_total / total
        print(f"  {share:6.1%}  {e.self_cpu_time_total / steps / 1e3:7.3f} ms/step  {e.key}")


def training_windows() -> tuple[dict, str]:
    path = Path("data/windows/train.npz")
    if path.exists():
        return load_windows(path), str(path)
    rng = np.random.default_rng(0)
    inputs = rng.uniform(0, 1, (4000, 20, 12)).astype(np.float32)
    targets = (0.01 * rng.normal(size=(4000, 12))).astype(np.float32)
    return {"inputs": inputs, "targets": targets}, "synthetic windows (run `make run` for real)"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=2, help="epochs per loop and config")
    parser.add_argument("--device", default="auto")
    parser.add_argument("--profile", action="store_true")
    args = parser.parse_args()
    device = pick_device(args.device)
    windows, source = training_windows()
    print(
        f"device {device}, {torch.get_num_threads()} threads, torch {torch.__version__}; "
        f"{len(windows['inputs'])} windows from {source}"
    )
    print(
        f"{'configuration':>20} {'textbook s/epoch':>17} {'auvid s/epoch':>14} "
        f"{'textbook win/s':>15} {'auvid win/s':>12} {'speed-up':>9}"
    )
    for config in CONFIGS:
        r = compare(config, windows, device, args.repeats)
        print(
            f"{config.label:>20} {r['textbook']:17.2f} {r['auvid']:14.2f} "
            f"{r['windows'] / r['textbook']:15.0f} {r['windows'] / r['auvid']:12.0f} "
            f"{r['textbook'] / r['auvid']:8.2f}x"
        )
    if args.profile:
        profile(CONFIGS[-1], windows, device)


if __name__ == "__main__":
    main()
