"""The monitor over mission-length logs of the unchanged vehicle: false alarms per hour, and
how much faster than real time a replay runs.

    python benchmarks/monitor_mission.py [--hours 2.5] [--seeds 11 12 13 14]
        [--set model=graybox] [--out benchmarks/monitor_mission.csv]

For each seed it simulates `--hours` of the unchanged vehicle as the simulate stage does
(params.yaml `simulate`: the random excitation, the depth hold and the envelope; the seeds are
other than the pipeline's 2022 and the tuning's 1-3), replays it with the `monitor` params
(`--set` overrides some) and the pipeline's model of `monitor.model` (run `dvc repro
train_graybox train_hybrid` first), on one torch thread. Every alarm on these logs is a false
one. Writes OUT, one row per seed: hours, checks, alarms, re-identifications, false alarms per
hour, the highest score, the seconds to simulate and to replay, and the replay's speed in hours
of log per hour of computing; prints the total over the seeds.
"""

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd
from monitor_changes import pipeline_model, with_overrides

from auvid.data.cleaning import read_source
from auvid.data.logformat import write_log
from auvid.monitor.online import replay
from auvid.params import Params, load_params
from auvid.physics.simulation import add_sensor_noise, simulate_trial
from auvid.physics.vehicle import VehicleModel


def mission_log(params: Params, hours: float, seed: int) -> pd.DataFrame:
    """`hours` of the unchanged vehicle's recorded log, through the CSV as the stage reads it."""
    sim = params.simulate
    rng = np.random.default_rng([seed, 7])  # a stream of its own
    truth = simulate_trial(VehicleModel(), sim, round(hours * 3600 / sim.dt), rng, "mission")
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "mission.csv"
        write_log(add_sensor_noise(truth, sim.noise, rng), path)
        return read_source(path, params.prepare, field=False)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--hours", type=float, default=2.5)
    parser.add_argument("--seeds", type=int, nargs="+", default=[11, 12, 13, 14])
    parser.add_argument("--set", nargs="*", default=[], metavar="KEY=VALUE")
    parser.add_argument("--out", default="benchmarks/monitor_mission.csv")
    args = parser.parse_args()
    params = load_params()
    cfg = with_overrides(params.monitor, args.set)
    model, original = pipeline_model(params, cfg)
    rows = []
    for seed in args.seeds:
        start = time.perf_counter()
        log = mission_log(params, args.hours, seed)
        simulated = time.perf_counter() - start
        checks, events, _ = replay(log, model, original, cfg, params.prepare, params.seed)
        replayed = time.perf_counter() - start - simulated
        hours = (log["t"].max() - log["t"].min()) / 3600
        rows.append(
            {
                "seed": seed,
                "hours": round(hours, 3),
                "checks": len(checks),
                "alarms": int(checks["alarm"].sum()),
                "reidentifications": sum(e["event"] in ("swap", "keep") for e in events),
                "false_alarms_per_hour": int(checks["alarm"].sum()) / hours,
                "max_score": float(checks["score"].max()),
                "simulate_s": round(simulated, 1),
                "replay_s": round(replayed, 1),
                "x_real_time": round(hours * 3600 / replayed),
            }
        )
        print(f"seed {seed}: {rows[-1]}", flush=True)
    table = pd.DataFrame(rows).assign(model=cfg.model, sigma=cfg.sigma)
    table.to_csv(args.out, index=False)
    hours, alarms = table["hours"].sum(), table["alarms"].sum()
    print(table.round(3).to_string(index=False))
    print(
        f"{cfg.model}, sigma {cfg.sigma:g}: {alarms} false alarms in {hours:.1f} h "
        f"({alarms / hours:.2f} per hour), replays at {table['x_real_time'].min():g}x real time "
        f"or faster -> {args.out}"
    )


if __name__ == "__main__":
    main()
