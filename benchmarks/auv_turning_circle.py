"""The identified gray-box's turning circle against the simulated AUV's own: the check that a
model identified from random excitation reproduces a standard manoeuvre it never saw.

    python benchmarks/auv_turning_circle.py [--model models/graybox.pt] [--rudder-deg 15]
        [--seconds 240] [--out benchmarks/auv_turning_circle.csv]

The simulator (physics/simulation.py, the default params' vehicle, its depth hold on) runs
straight at the default approach (params.yaml simulate.initial: its depth, propeller speed) for
60 s to settle, then puts the rudder over at 2.32 deg/s (IMO's minimum rate) to RUDDER_DEG, to
either side; the gray-box (`evaluation.manoeuvres.turning_circle`) does the same from the
settled speed, its stern plane amidships. Writes OUT (a row per side and source: the figures of
merit of `manoeuvres.turning_marks`) and prints each figure's difference in percent.
"""

import argparse

import numpy as np
import pandas as pd

from auvid.evaluation.manoeuvres import turning_circle, turning_marks
from auvid.models.checkpoint import load_checkpoint
from auvid.params import load_params
from auvid.physics.simulation import DepthHold, simulate, to_log
from auvid.physics.vehicle import VehicleModel

RATE = np.radians(2.32)  # rad/s


def simulated_turn(rudder: float, seconds: float, params) -> tuple[pd.DataFrame, float]:
    """The simulator's turn after a 60 s straight approach: its path from the execute, and the
    settled approach speed."""
    cfg = params.simulate
    dt, settle = params.prepare.dt, round(60.0 / params.prepare.dt)
    rows = settle + round(seconds / dt) + 1
    steps = np.clip(np.arange(rows) - settle, 0, None) * RATE * dt
    commands = np.zeros((rows, 3))
    commands[:, 0], commands[:, 1] = cfg.initial.n, np.sign(rudder) * np.minimum(steps, abs(rudder))
    initial = np.zeros(15)
    initial[[2, 6, 12]] = cfg.initial.z, cfg.initial.u, cfg.initial.n
    hold = DepthHold(cfg.depth_hold.z_ref, cfg.depth_hold.depth_gain, cfg.depth_hold.pitch_gain)
    states, applied = simulate(VehicleModel(), initial, commands, dt, cfg.substeps, hold)
    log = to_log(states, applied, dt).iloc[settle:].reset_index(drop=True)
    return log.assign(t=log["t"] - log["t"].iloc[0]), float(log["u"].iloc[0])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--model", default="models/graybox.pt")
    parser.add_argument("--rudder-deg", type=float, default=15.0)
    parser.add_argument("--seconds", type=float, default=240.0)
    parser.add_argument("--out", default="benchmarks/auv_turning_circle.csv")
    args = parser.parse_args()
    params = load_params()
    model = load_checkpoint(args.model)
    rows = []
    for side in (1.0, -1.0):
        rudder = side * np.radians(args.rudder_deg)
        truth, speed = simulated_turn(rudder, args.seconds, params)
        rows.append({"side": side, "source": "simulator"} | turning_marks(truth))
        n, dt = params.simulate.initial.n, params.prepare.dt
        marks = turning_circle(model, speed, n, rudder, args.seconds, dt, RATE)[1]
        rows.append({"side": side, "source": args.model} | marks)
    table = pd.DataFrame(rows)
    table.to_csv(args.out, index=False)
    print(table.round(3).to_string(index=False))
    figures = [c for c in table.columns if c not in ("side", "source")]
    for side, pair in table.groupby("side", sort=False):
        truth, identified = pair.iloc[0][figures], pair.iloc[1][figures]
        off = (identified.astype(float) / truth.astype(float) - 1) * 100
        print(f"side {side:+.0f}: " + ", ".join(f"{k} {v:+.1f} %" for k, v in off.items()))
    print(f"-> {args.out}")


if __name__ == "__main__":
    main()
