"""A vessel's networks (the hybrid and the paper's LSTM) trained from other seeds as the pipeline
trains them, each scored on the whole test runs as the evaluate stage scores them.

    python benchmarks/vessel_seed_spread.py [--name kvlcc2] [--seeds 2022 2025 2028]
        [--out benchmarks/vessel_seed_spread.csv]

Per seed s, a params file that extends vessels/NAME/params.yaml with `seed: s` (and, for the
LSTM, train_baseline.config the search's configuration, models/NAME/best.pt) drives
stages/train_hybrid.py (on models/NAME/graybox.pt) and stages/train_baseline.py over
data/NAME/windows, in a temporary folder with its own MLflow store. Every test run of
data/NAME/prepared is simulated whole, with the measured rudder and under the zigzag rule
(`zigzag.simulate_both`: predictions, the rule at the nominal check angle). Writes OUT (a row per
family, seed, run and rudder: heading and track RMSE, the first two overshoots) and prints the
mean and range per family. Seed 2022 is the pipeline's own: it gives its models to the last digit.
"""

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import pandas as pd
import yaml

from auvid.data.runs import prepared_runs
from auvid.evaluation.zigzag import Helm, simulate_both
from auvid.models.checkpoint import load_checkpoint

COLUMNS = ["heading_rmse_deg", "track_rmse_m", "predicted_overshoot_1_deg"]
COLUMNS += ["predicted_overshoot_2_deg", "measured_overshoot_1_deg", "measured_overshoot_2_deg"]


def trained(name: str, family: str, seed: int, folder: Path) -> Path:
    """The checkpoint of `family` trained from `seed` by its stage, in `folder`."""
    config = load_checkpoint(f"models/{name}/best.pt")[0].config
    params = {"extends": str(Path(f"vessels/{name}/params.yaml").resolve()), "seed": seed}
    params["train_baseline"] = {"config": list(config.as_dict().values())}
    (folder / "params.yaml").write_text(yaml.safe_dump(params))
    windows, model = f"data/{name}/windows", folder / f"{family}.pt"
    if family == "hybrid":
        args = [f"reports/{name}/search/best.json", f"models/{name}/graybox.pt", model]
        script = "stages/train_hybrid.py"
    else:
        args, script = [model], "stages/train_baseline.py"
    env = os.environ | {"MLFLOW_TRACKING_URI": f"sqlite:///{folder}/mlflow.db"}
    command = [sys.executable, script, windows, f"{windows}/scaler.json", *map(str, args)]
    command += [str(folder / family), "--params", str(folder / "params.yaml")]
    subprocess.run(command, check=True, env=env)
    return model


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--name", default="kvlcc2")
    parser.add_argument("--seeds", type=int, nargs="+", default=[2022, 2025, 2028])
    parser.add_argument("--out", default="benchmarks/vessel_seed_spread.csv")
    args = parser.parse_args()
    runs = prepared_runs(f"data/{args.name}/prepared", ("test",))
    helm = Helm.of(prepared_runs(f"data/{args.name}/prepared", ("ident", "val")))
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        for seed in args.seeds:
            for family in ("hybrid", "lstm"):
                model = load_checkpoint(trained(args.name, family, seed, Path(folder)))
                for run in runs:
                    for rudder, (_, scores) in simulate_both(model, run, helm).items():
                        rows.append({"family": family, "seed": seed, "run": run.name})
                        rows[-1] |= {"rudder": rudder} | {c: scores[c] for c in COLUMNS}
    table = pd.DataFrame(rows)
    table.to_csv(args.out, index=False)
    summary = table.groupby(["family", "run", "rudder"])["heading_rmse_deg"]
    print(summary.agg(["mean", "min", "max"]).round(2).to_string())
    print(f"-> {args.out}")


if __name__ == "__main__":
    main()
