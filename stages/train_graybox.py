"""Identify the gray-box model from the equations of motion (docs/graybox.md).

Reads params.yaml (graybox, common.ridge_alpha, common.horizons, prepare.dt), WINDOWS_DIR
({train,val,test}.npz, scaler.json) and PREPARED_DIR (ident.csv, test.csv: the logs the windows
were cut from, for the validation rollouts). Fits the terms by ridge least squares for every
pair of actuator lags in graybox.propeller_lag_s x graybox.fin_lag_s and keeps the pair whose
validation rollouts drift least after the longest of common.horizons (the test split is never
looked at to choose). Writes
MODEL (models/graybox.pt: the family with its coefficients, no network), OUT_DIR
(reports/train_graybox/): coefficients.csv (term, dof, value, standard_error), lags.csv (every
pair of lags and its validation score), details.json (one-step val and test scores, the chosen
lags, fit seconds) and metrics.json; and one MLflow run.
"""

import json
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import load_windows
from auvid.errors import stage_cli
from auvid.evaluation.metrics import headline
from auvid.evaluation.onestep import split_scores
from auvid.evaluation.score import load_inputs, position_error
from auvid.models.checkpoint import save_checkpoint
from auvid.models.graybox import GrayboxFamily
from auvid.outputs import staged_files
from auvid.params import load_params
from auvid.tracking import log_training


def main(
    windows_dir: str, prepared_dir: str, model_path: str, out_dir: str, params_path="params.yaml"
) -> None:
    params = load_params(params_path)
    cfg, dt = params.graybox, params.prepare.dt
    windows, tables, _ = load_inputs(windows_dir, prepared_dir)  # val and test, and their logs
    splits = {"train": load_windows(Path(windows_dir) / "train.npz"), **windows}
    scaler = MinMaxScaler.load(Path(windows_dir) / "scaler.json")
    val = windows["val"]
    time_step, horizon = splits["train"]["inputs"].shape[1], max(params.common.horizons)
    options = GrayboxFamily.options(params)

    started, start, rows, fitted = time.time(), time.perf_counter(), [], {}
    for propeller in cfg.propeller_lag_s:
        for fin in cfg.fin_lag_s:
            family = GrayboxFamily.fit(
                splits["train"], scaler, dt, time_step, lags_s=(propeller, fin), **options
            )
            predict = family.predictor(family.regress)
            error = position_error(predict, time_step, val, tables["val"], scaler, horizon)
            rows.append(
                {"propeller_lag_s": propeller, "fin_lag_s": fin, "val_position_error_m": error}
            )
            fitted[propeller, fin] = family
    lags = pd.DataFrame(rows)
    drift = lags["val_position_error_m"].fillna(np.inf)  # a rollout that diverged is the worst
    best = lags.loc[drift.idxmin()]
    if not np.isfinite(drift).any():
        print(
            "train_graybox: warning: every candidate's validation rollouts diverge; identify "
            "on more data or switch off term groups (graybox.terms)",
            file=sys.stderr,
        )
    family = fitted[best["propeller_lag_s"], best["fin_lag_s"]]
    seconds = time.perf_counter() - start

    metrics = split_scores(None, family, splits)
    metrics |= {
        "propeller_lag_s": float(best["propeller_lag_s"]),
        "fin_lag_s": float(best["fin_lag_s"]),
        f"val_position_error_m_at_{horizon}": float(best["val_position_error_m"]),
        "fit_seconds": seconds,
        "terms": len(family.coefficients),
    }
    names = ["coefficients.csv", "lags.csv", "details.json", "metrics.json"]
    outputs = [model_path, *(Path(out_dir) / name for name in names)]
    headline_keys = [f"val_position_error_m_at_{horizon}", "fit_seconds"]
    with staged_files(*outputs) as (
        model_file,
        coefficients_file,
        lags_file,
        details_file,
        metrics_file,
    ):
        save_checkpoint(model_file, None, family)
        pd.DataFrame(family.coefficient_table()).to_csv(coefficients_file, index=False)
        lags.to_csv(lags_file, index=False)
        details_file.write_text(json.dumps(metrics, indent=2) + "\n")
        metrics_file.write_text(json.dumps(headline(metrics, headline_keys), indent=2) + "\n")
        run_params = cfg.model_dump() | options | {"family": "graybox"}
        span, tags = (started, time.time()), {"stage": "train_graybox"}
        log_training("train_graybox", run_params, {}, metrics, [model_file], span, tags=tags)
    print(
        f"train_graybox: {metrics['terms']} terms, lags {best['propeller_lag_s']:g} s (propeller), "
        f"{best['fin_lag_s']:g} s (fins), val position error after {horizon} steps "
        f"{best['val_position_error_m']:.3f} m, {seconds:.1f} s -> {model_path}"
    )


if __name__ == "__main__":
    stage_cli(main, __doc__, "windows_dir", "prepared_dir", "model", "out_dir")
