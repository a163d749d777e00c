"""Simulate the Sailfish-210 AUV under random excitation.

Reads params.yaml (seed, simulate). Writes to OUT_DIR (data/raw/):
  ident_truth.csv, ident_recorded.csv  identification trajectory, noise-free and with sensor noise
  test_truth.csv, test_recorded.csv    independent test trajectory (its own excitation seed)
  ident_faulty.csv, ident_faulty.json  a faulty field-like copy of ident_recorded and its faults
  changed_truth.csv, changed_recorded.csv, changed.json
                                       a trial during which the vehicle changes (simulate.change),
                                       and what changed when (for the monitor stage)
"""

import numpy as np

from auvid.data.logformat import write_log
from auvid.errors import stage_cli
from auvid.outputs import staged_dir, write_json
from auvid.params import load_params
from auvid.physics.faults import inject_faults
from auvid.physics.simulation import add_sensor_noise, changed_trial, simulate_trial
from auvid.physics.vehicle import VehicleModel

STREAMS = {"ident": 0, "test": 1, "faults": 2}  # one random stream per product, from one seed;
# the changed log's is simulation.CHANGED_STREAM


def main(out_dir: str, params_path: str = "params.yaml") -> None:
    params = load_params(params_path)
    cfg = params.simulate
    model = VehicleModel()
    logs = {}
    for name, n_samples in [("ident", cfg.ident_samples), ("test", cfg.test_samples)]:
        rng = np.random.default_rng([params.seed, STREAMS[name]])
        truth = simulate_trial(model, cfg, n_samples, rng, name)
        logs[f"{name}_truth"] = truth
        logs[f"{name}_recorded"] = add_sensor_noise(truth, cfg.noise, rng)
    change = cfg.change
    logs["changed_truth"], logs["changed_recorded"], at = changed_trial(cfg, change, params.seed)
    rng = np.random.default_rng([params.seed, STREAMS["faults"]])
    logs["ident_faulty"], injected = inject_faults(logs["ident_recorded"], cfg.faults, rng)

    with staged_dir(out_dir) as tmp:
        for name, table in logs.items():
            write_log(table, tmp / f"{name}.csv")
        write_json(tmp / "ident_faulty.json", injected)
        write_json(tmp / "changed.json", change.model_dump() | {"at_sample": at})
    ident = logs["ident_truth"]
    print(
        f"simulate: {len(ident)} + {len(logs['test_truth'])} samples at {cfg.dt} s; "
        f"ident depth {ident.z.min():.1f}-{ident.z.max():.1f} m, "
        f"|pitch| <= {np.degrees(ident.theta.abs().max()):.1f} deg -> {out_dir}"
    )


if __name__ == "__main__":
    stage_cli(main, __doc__, "out_dir")
