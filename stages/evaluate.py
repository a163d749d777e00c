"""Score every identified model one step and many steps ahead (paper Eq. 24-25).

Reads params.yaml (common.horizons, common.ridge_alpha, search.family, simulate.substeps,
prepare.source),
WINDOWS_DIR ({train,val,test}.npz, scaler.json), PREPARED_DIR ({ident,test}.csv and, for
simulated logs, their *_truth.csv; for a field log, test_truth.csv with prepare.test_truth),
BASELINE, BEST, HYBRID and GRAYBOX (models/*.pt). Methods:
the unoptimised paper LSTM, the optimised one (the search's best, of search.family), the
hybrid, the gray-box and two ridge references fitted here at the hybrid's time step: `ridge`
(the paper's formulation) and `ridge_structured` (the hybrid's); on simulated logs the
multi-step rows and open-loop paths add `limit`, the simulator's own vehicle model from the
recorded state. Writes OUT_DIR (reports/evaluate/): metrics.json (per method: one-step val and
test MSE x 1e6, the test position error at the longest horizon), details.json (every one-step
score, per state group and state, against the recorded states and the truth), multistep.csv
(method, split, target, horizon, m_h, state_mse_at_h, position_error_m, starts),
position_error_test.csv (the DVC plot), series.csv (the one-step predicted test states) and
trajectories.csv (open-loop test positions from a few start points, and the truth's).
"""

import pandas as pd

from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import load_windows
from auvid.errors import stage_cli
from auvid.evaluation.limit import limit_rows
from auvid.evaluation.score import (
    load_inputs,
    method_headline,
    reference_paths,
    score,
    test_paths,
    true_series,
    write_scores,
)
from auvid.models.checkpoint import load_checkpoint
from auvid.models.hybrid import HybridFamily
from auvid.models.lstm import LSTMFamily
from auvid.models.ridge import ridge_predictor
from auvid.models.rollout import start_rows
from auvid.models.training import predictor, rows_read
from auvid.params import load_params


def main(
    windows_dir: str,
    prepared_dir: str,
    baseline_path: str,
    best_path: str,
    hybrid_path: str,
    graybox_path: str,
    out_dir: str,
    params_path: str = "params.yaml",
) -> None:
    params = load_params(params_path)
    windows, tables, truths = load_inputs(windows_dir, prepared_dir)
    train = load_windows(f"{windows_dir}/train.npz")
    length, methods = train["inputs"].shape[1], {}
    for name, path, kind in [
        ("unoptimized", baseline_path, "lstm"),
        ("optimized", best_path, params.search.family),
        ("hybrid", hybrid_path, "hybrid"),
        ("graybox", graybox_path, "graybox"),
    ]:
        model, family = load_checkpoint(path, kind)
        label = family.label if model is None else model.config.label
        methods[name] = (predictor(model, family), rows_read(model, family, length), label)
        if name == "hybrid":  # the ridge references read the hybrid network's time step
            time_step = model.config.time_step
    scaler, dt = MinMaxScaler.load(f"{windows_dir}/scaler.json"), family.dt
    alpha = params.common.ridge_alpha
    for name, family in [
        ("ridge", LSTMFamily(scaler, dt)),
        ("ridge_structured", HybridFamily.fit(train, scaler, dt, time_step)),
    ]:
        label = f"ridge, time step {time_step}"
        methods[name] = (ridge_predictor(family, train, time_step, alpha), time_step, label)

    metrics, details, rows, series, paths = {}, {}, [], [], []
    for name, (predict, steps, label) in methods.items():
        one_step, multi, predicted, path = score(
            name, predict, steps, windows, tables, scaler, params.common.horizons, truths
        )
        paths.append(path)
        details[name] = one_step | {"configuration": label}
        metrics[name] = method_headline(one_step, multi)
        rows += multi
        series.append(predicted)
        longest = [r for r in multi if r["split"] == "test" and r["target"] == "recorded"][-1]
        print(
            f"evaluate {name} {label}: val MSE {one_step['val_mse']:.3g}, test MSE "
            f"{one_step['test_mse']:.3g}, position error after {longest['horizon']} steps "
            f"{longest['position_error_m']:.2f} m (test)"
        )
    if params.prepare.source == "simulated":  # its own vehicle model is the limit
        horizons = params.common.horizons
        starts = {s: start_rows(tables[s], windows[s]["t"], max(horizons)) for s in tables}
        limit, states = limit_rows(
            tables, truths, starts, scaler, horizons, dt, params.simulate.substeps
        )
        rows += limit
        last = [r for r in limit if r["split"] == "test" and r["target"] == "truth"][-1]
        print(f"evaluate limit: {last['position_error_m']:.4f} m after {last['horizon']} steps")
        paths.append(test_paths("limit", states["test"], starts["test"], tables["test"]))
    series = pd.concat(
        [true_series(tables["test"], series[0])] + [s.iloc[:, 1:] for s in series], axis=1
    )
    reference = truths.get("test", tables["test"])
    paths.insert(0, reference_paths(paths[0], reference, "truth" if truths else "recorded"))
    write_scores(out_dir, metrics, details, rows, series, pd.concat(paths))


if __name__ == "__main__":
    stage_cli(
        main,
        __doc__,
        "windows_dir",
        "prepared_dir",
        "baseline",
        "best",
        "hybrid",
        "graybox",
        "out_dir",
    )
