"""Score every method of params.yaml `evaluate.methods` one step and many steps ahead (paper
Eq. 24-25).

Reads params.yaml (evaluate.methods, common.horizons, common.ridge_alpha, prepare.dt,
prepare.source, simulate.substeps, and a fitted family's own section), WINDOWS_DIR
({train,val,test}.npz, scaler.json), PREPARED_DIR ({ident,test}.csv and, for simulated logs,
their *_truth.csv; for a field log, test_truth.csv with prepare.test_truth) and each method's
checkpoint. A method is a family's checkpoint or a family fitted here (evaluation/methods.py: a
family with a network as its ridge reference); by default the unoptimised paper LSTM, the
optimised one (the search's best), the hybrid, the gray-box and the ridge references of the
paper's formulation (`ridge`) and of the hybrid's (`ridge_structured`). On simulated logs the
multi-step rows and open-loop paths add `limit`, the simulator's own vehicle model from the
recorded state. Writes OUT_DIR (reports/evaluate/): metrics.json (per method: one-step val and
test MSE x 1e6, the test position error at the longest horizon), details.json (per method its
title, style and configuration and every one-step score, per state group and state, against the
recorded states and the truth), multistep.csv (method, split, target, horizon, m_h,
state_mse_at_h, position_error_m, starts), position_error_test.csv (the DVC plot), series.csv
(the one-step predicted test states), trajectories.csv (open-loop test positions from a few
start points, and the truth's), whole_run.csv (the test log's longest run simulated whole:
heading, yaw-rate, track and surge RMSE per method and target, evaluation/wholerun.py) and
whole_run_paths.csv (those runs' paths, and the reference's); with evaluate.zigzag, zigzag.csv
and zigzag_paths.csv (every test run simulated whole as a zigzag, evaluation/trialruns.py); with
evaluate.manoeuvres, manoeuvres.csv and manoeuvres_paths.csv (the standard manoeuvres).
"""

import pandas as pd

from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import load_windows
from auvid.errors import stage_cli
from auvid.evaluation.limit import limit_rows, limit_run
from auvid.evaluation.methods import scored_methods
from auvid.evaluation.score import (
    load_inputs,
    method_headline,
    reference_paths,
    score,
    test_paths,
    true_series,
    write_scores,
)
from auvid.evaluation.trialruns import manoeuvre_tables, zigzag_scores
from auvid.evaluation.wholerun import run_path
from auvid.models.rollout import start_rows
from auvid.params import load_params


def main(
    windows_dir: str, prepared_dir: str, out_dir: str, params_path: str = "params.yaml"
) -> None:
    params = load_params(params_path)
    windows, tables, truths = load_inputs(windows_dir, prepared_dir)
    train = load_windows(f"{windows_dir}/train.npz")
    scaler, dt = MinMaxScaler.load(f"{windows_dir}/scaler.json"), params.prepare.dt
    listed = params.evaluate.methods
    methods = scored_methods(listed, train, scaler, dt, params.common.ridge_alpha, params)

    metrics, details, rows, series, paths, run_rows, runs = {}, {}, [], [], [], [], []
    for name, (predict, steps, label, source) in methods.items():
        one_step, multi, predicted, path, run_errors, run = score(
            name, predict, steps, windows, tables, scaler, params.common.horizons, truths
        )
        paths.append(path)
        run_rows += run_errors
        runs.append(run)
        shown = {"title": listed[name].title, "style": listed[name].style, "source": source}
        details[name] = one_step | {"configuration": label} | shown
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
        test, test_t = tables["test"], windows["test"]["t"]
        limit = limit_run(test, truths["test"], test_t, scaler, dt, params.simulate.substeps)
        run_rows += limit[0]
        runs.append(limit[1])
    series = pd.concat(
        [true_series(tables["test"], series[0])] + [s.iloc[:, 1:] for s in series], axis=1
    )
    reference = truths.get("test", tables["test"])
    paths.insert(0, reference_paths(paths[0], reference, "truth" if truths else "recorded"))
    along = reference[reference["t"].isin(runs[0]["t"])]  # the reference over the whole run
    runs.insert(0, run_path("truth" if truths else "recorded", along))
    tables = {}
    if params.evaluate.zigzag:  # every test run simulated whole, as the zigzag it was
        selection = params.graybox.selection  # its balance makes every method's predictions
        balance = "fitted" if selection is None else selection.balance
        zigzags, zigzag_paths, means = zigzag_scores(listed, prepared_dir, balance)
        tables = {"zigzag.csv": zigzags, "zigzag_paths.csv": zigzag_paths}
        metrics = {n: metrics.get(n, {}) | means.get(n, {}) for n in {**metrics, **means}}
    if params.evaluate.manoeuvres is not None:  # the standard manoeuvres from every model
        tables |= manoeuvre_tables(listed, prepared_dir, params.evaluate.manoeuvres)
    args = metrics, details, rows, series, pd.concat(paths), run_rows, pd.concat(runs)
    write_scores(out_dir, *args, tables)


if __name__ == "__main__":
    stage_cli(main, __doc__, "windows_dir", "prepared_dir", "out_dir")
