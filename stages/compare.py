"""Score dead reckoning on exactly the targets of the networks (paper Tables 5-6).

Reads params.yaml (prepare.dt, common.horizons), WINDOWS_DIR ({val,test}.npz, scaler.json) and
PREPARED_DIR (the logs of the val and test windows, `windowing.source_log`, and for simulated
logs their *_truth.csv). Writes OUT_DIR (reports/compare/): metrics.json (method_headline),
details.json (with its title and style), multistep.csv, position_error_test.csv, series.csv,
trajectories.csv, whole_run.csv and whole_run_paths.csv, in the formats of the evaluate stage
(method `dr`).
"""

from pathlib import Path

from auvid.data.scaling import MinMaxScaler
from auvid.errors import stage_cli
from auvid.evaluation.score import load_inputs, method_headline, score, write_scores
from auvid.models.deadreckoning import STYLE, TITLE, dr_predictor
from auvid.params import load_params


def main(windows_dir: str, prepared_dir: str, out_dir: str, params_path="params.yaml") -> None:
    params = load_params(params_path)
    windows, tables, truths = load_inputs(windows_dir, prepared_dir)
    scaler = MinMaxScaler.load(Path(windows_dir) / "scaler.json")
    predict = dr_predictor(scaler, params.prepare.dt)
    details, rows, series, paths, run_rows, run = score(
        "dr", predict, 1, windows, tables, scaler, params.common.horizons, truths
    )
    metrics = {"dr": method_headline(details, rows)}
    shown = {"configuration": "dead reckoning", "title": TITLE, "style": STYLE, "source": "fitted"}
    write_scores(out_dir, metrics, {"dr": details | shown}, rows, series, paths, run_rows, run)
    longest = [r for r in rows if r["target"] == "recorded"][-1]
    print(
        f"compare dr: val MSE {details['val_mse']:.3g}, test MSE {details['test_mse']:.3g}, "
        f"position error after {longest['horizon']} steps {longest['position_error_m']:.2f} m"
    )


if __name__ == "__main__":
    stage_cli(main, __doc__, "windows_dir", "prepared_dir", "out_dir")
