"""The monitor over change kinds and simulation seeds, with the models the pipeline built.

    python benchmarks/monitor_changes.py [--seeds 2022 1 2] [--change thrust=0.7 mass=1.5]

For each change and seed it simulates a changed-vehicle log as the simulate stage does (params.yaml
`simulate`, the change at `simulate.change.at_s`) and replays it with `monitor` params and the
model of `monitor.model` (models/*.pt, data/windows, data/prepared: run `dvc repro` first). Prints
per run the false alarms before the change, the detection delay, the mean score after the first
swap with and without re-identification, and the worst re-identification time per second of data;
writes nothing.
"""

import argparse

import numpy as np
import pandas as pd

from auvid.monitor import load_model, replay, summary
from auvid.params import load_params
from auvid.simulation import add_sensor_noise, changed_vehicle, simulate_trial
from auvid.training import pick_device
from auvid.vehicle import VehicleModel

CHANGED_STREAM = 3  # the simulate stage's random stream of the changed log


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[2022, 1, 2])
    parser.add_argument("--change", nargs="+", default=["thrust=0.7", "rudder=0.3", "mass=1.5"])
    args = parser.parse_args()
    params = load_params()
    sim, cfg = params.simulate, params.monitor
    pick_device("cpu")
    path, kind = (
        ("models/hybrid.pt", "hybrid") if cfg.model == "hybrid" else ("models/best.pt", "lstm")
    )
    model, original = load_model(path, kind, "data/windows", "data/prepared/ident.csv", cfg.drift_s)
    at, rows = sim.change.at_s, []
    for change in args.change:
        name, factor = change.split("=")
        unchanged = {"thrust": 1.0, "rudder": 1.0, "mass": 1.0}
        factors = sim.change.model_copy(update=unchanged | {name: float(factor)})
        for seed in args.seeds:
            rng = np.random.default_rng([seed, CHANGED_STREAM])
            changed = (round(at / sim.dt), changed_vehicle(factors))
            truth = simulate_trial(VehicleModel(), sim, factors.samples, rng, "changed", changed)
            log = add_sensor_noise(truth, sim.noise, rng)
            checks, events, _ = replay(log, model, original, cfg, params.prepare, params.seed)
            m = summary(checks, events, at, cfg)
            rows.append(
                {
                    "change": change,
                    "seed": seed,
                    "false_alarms": m["false_alarms"],
                    "delay_s": m["detection_delay_s"],
                    "swaps": m["swaps"],
                    "score_after_swap": m.get("after_first_swap_score"),
                    "never_retrained": m.get("after_first_swap_score_never_retrained"),
                    "reduction": m.get("after_first_swap_score_reduction"),
                    "worst_s_per_data_s": m.get("reidentify_seconds_per_data_second_max"),
                }
            )
    print(f"{cfg.model} model, change at {at:g} s, sigma {cfg.sigma:g}; after the first swap:")
    print(pd.DataFrame(rows).round(3).to_string(index=False))


if __name__ == "__main__":
    main()
