"""Score dead reckoning on exactly the targets of the networks (paper Tables 5-6).

Reads params.yaml (prepare.dt, evaluate.horizons), WINDOWS_DIR/{val,test}.npz and PREPARED_DIR
(ident.csv, test.csv, scaler.json). Writes OUT_DIR (reports/compare/): metrics.json (headline),
details.json, multistep.csv and series.csv, in the formats of the evaluate stage (method `dr`).
"""

import argparse
import json
import sys
from contextlib import ExitStack
from pathlib import Path

import pandas as pd

from auvid.deadreckoning import dr_predictor
from auvid.errors import run_stage
from auvid.evaluation import headline, score
from auvid.outputs import staged_file
from auvid.params import load_params
from auvid.scaling import MinMaxScaler
from auvid.windowing import load_windows

FILES = ["metrics.json", "details.json", "multistep.csv", "series.csv"]


def main(windows_dir: str, prepared_dir: str, out_dir: str, params_path="params.yaml") -> None:
    params = load_params(params_path)
    prepared = Path(prepared_dir)
    windows = {s: load_windows(Path(windows_dir) / f"{s}.npz") for s in ("val", "test")}
    tables = {
        "val": pd.read_csv(prepared / "ident.csv"),
        "test": pd.read_csv(prepared / "test.csv"),
    }
    scaler = MinMaxScaler.load(prepared / "scaler.json")
    predict = dr_predictor(scaler, params.prepare.dt)
    details, rows, series = score(
        "dr", predict, 1, windows, tables, scaler, params.evaluate.horizons
    )
    with ExitStack() as stack:
        files = {name: stack.enter_context(staged_file(Path(out_dir) / name)) for name in FILES}
        files["metrics.json"].write_text(
            json.dumps({"dr": headline(details, rows)}, indent=2) + "\n"
        )
        files["details.json"].write_text(json.dumps({"dr": details}, indent=2) + "\n")
        pd.DataFrame(rows).to_csv(files["multistep.csv"], index=False)
        series.to_csv(files["series.csv"], index=False)
    print(
        f"compare dr: val MSE {details['val_mse']:.3g}, test MSE {details['test_mse']:.3g}, "
        f"position error after {rows[-1]['horizon']} steps {rows[-1]['position_error_m']:.2f} m"
    )


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    for name in ["windows_dir", "prepared_dir", "out_dir"]:
        parser.add_argument(name)
    a = parser.parse_args()
    sys.exit(run_stage(main, a.windows_dir, a.prepared_dir, a.out_dir))
