"""Identify the gray-box model from the equations of motion (docs/graybox.md).

Reads params.yaml (seed, graybox, search.space.graybox, common.ridge_alpha, common.horizons,
prepare.dt, prepare.source), WINDOWS_DIR ({train,val,test}.npz, scaler.json) and PREPARED_DIR
(the logs the windows were cut from, `windowing.source_log`, for the val rollouts). Fits
the terms by ridge least squares for every candidate of search.space.graybox: propeller_lag_s x
fin_lag_s x sum_steps (and per pair of lags, each degree of freedom at its best K) and keeps the
one whose validation rollouts drift least after the longest of common.horizons
(`grayboxgrid.identify`; test is never looked at), or every candidate of graybox.selection on
whole held-out runs (`trialfolds.identify_on_runs`; the best linear one: linear.pt), then
refines graybox.refine_dofs on rollouts (`refine`; seed: the batches' order) and picks the
observer's gains (graybox.observer, on val M^H: `choose_observer`). Writes MODEL
(models/graybox.pt: the family with its coefficients, no network) and OUT_DIR
(reports/train_graybox/): coefficients.csv (term, dof, value, standard_error, and for the
simulated vehicle `implied`, the value its own equations of motion give a term that maps one to
one), candidates.csv (every candidate and its validation score), observers.csv (every
observer's), details.json (one-step val and test scores, the chosen candidate, the slowest
fit's seconds) and metrics.json; and one MLflow run.
"""

import time
from pathlib import Path

import pandas as pd

from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import load_windows
from auvid.errors import stage_cli
from auvid.evaluation.metrics import headline
from auvid.evaluation.onestep import split_scores
from auvid.evaluation.score import load_inputs
from auvid.hpo.grayboxgrid import choose_graybox
from auvid.models.checkpoint import save_checkpoint
from auvid.models.graybox import GrayboxFamily
from auvid.models.observer import choose_observer
from auvid.models.refine import refine
from auvid.outputs import staged_files, write_json
from auvid.params import load_params
from auvid.physics.implied import implied_coefficients
from auvid.physics.vehicle import VehicleModel
from auvid.tracking import log_training


def main(
    windows_dir: str, prepared_dir: str, model_path: str, out_dir: str, params_path="params.yaml"
) -> None:
    params = load_params(params_path)
    dt = params.prepare.dt
    windows, tables, _ = load_inputs(windows_dir, prepared_dir)  # val and test, and their logs
    splits = {"train": load_windows(Path(windows_dir) / "train.npz"), **windows}
    scaler = MinMaxScaler.load(Path(windows_dir) / "scaler.json")
    horizon, options = max(params.common.horizons), GrayboxFamily.options(params)

    started, start = time.time(), time.perf_counter()
    cfg = params.graybox
    family, best, candidates, fit_seconds, linear, grid = choose_graybox(
        params, splits, tables["val"], scaler, prepared_dir
    )
    seconds = time.perf_counter() - start
    refine_args = cfg.refine_steps, cfg.refine_epochs, params.seed
    family, history = refine(family, splits, scaler, cfg.refine_dofs, *refine_args)
    observer_args = horizon, cfg.observer.rows, cfg.observer.attitude, cfg.observer.velocity
    family.observer, observers = choose_observer(
        family, splits["val"], tables["val"], scaler, *observer_args
    )
    drift = float(observers.loc[observers["chosen"], "position_error_m"].iloc[0])
    closed = float(best.get("val_position_error_m", drift))  # whole runs: no closed-form score

    metrics = split_scores(None, family, splits)
    metrics |= {
        "propeller_lag_s": float(best["propeller_lag_s"]),
        "fin_lag_s": float(best["fin_lag_s"]),
        "sum_steps": family.sum_steps,
        "integration": family.integration,
        "instruments": family.instruments,
        f"val_position_error_m_at_{horizon}": drift,  # refined, from the observer's estimate
        f"val_position_error_m_at_{horizon}_closed_form": closed,
        "refine_epochs": max(len(history) - 1, 0),
        "observer_gains": family.observer["gains"] if family.observer else [1.0, 1.0],
        "fit_seconds": fit_seconds,  # the slowest fit
        "candidates": len(candidates),
        "candidates_seconds": seconds,
        "terms": len(family.coefficients),
    }
    names = ["coefficients.csv", "candidates.csv", "observers.csv", "details.json", "metrics.json"]
    outputs = [model_path, *(Path(out_dir) / name for name in names)]
    outputs += [Path(model_path).with_name("linear.pt")] if linear else []
    headline_keys = [f"val_position_error_m_at_{horizon}", "fit_seconds"]
    with staged_files(*outputs) as staged:
        model_file, coefficients_file, candidates_file, observers_file, *rest = staged
        details_file, metrics_file, *linear_file = rest
        for file, model in zip([model_file, *linear_file], [family, linear], strict=False):
            save_checkpoint(file, None, model)
        coefficients = pd.DataFrame(family.coefficient_table())
        if params.prepare.source == "simulated":  # beside what the simulator's equations imply
            implied = pd.DataFrame(implied_coefficients(VehicleModel(), dt))
            coefficients = coefficients.merge(implied, on=["term", "dof"], how="left")
        coefficients.to_csv(coefficients_file, index=False)
        candidates.to_csv(candidates_file, index=False)
        observers.to_csv(observers_file, index=False)
        write_json(details_file, metrics)
        write_json(metrics_file, headline(metrics, headline_keys))
        chosen = {"family": "graybox", "chosen_sum_steps": family.sum_steps}
        run_params = params.graybox.model_dump() | grid | options | chosen
        words = ("sum_steps", "integration", "observer_gains")  # MLflow: numbers only
        scores = {k: v for k, v in metrics.items() if k not in words}
        span, tags = (started, time.time()), {"stage": "train_graybox"}
        series = {"refine_val_loss": [h["val_loss"] for h in history]}
        log_training("train_graybox", run_params, series, scores, [model_file], span, tags=tags)
    print(
        f"train_graybox: {metrics['terms']} terms, lags {best['propeller_lag_s']:g} s (propeller), "
        f"{best['fin_lag_s']:g} s (fins), sums of K = {best['sum_steps']} steps, val position "
        f"error after {horizon} steps {closed:.4f} m (refined "
        f"{drift:.4f} m, observer gains {metrics['observer_gains']}), {len(candidates)} "
        f"candidates in {seconds:.1f} s -> {model_path}"
    )


if __name__ == "__main__":
    stage_cli(main, __doc__, "windows_dir", "prepared_dir", "model", "out_dir")
