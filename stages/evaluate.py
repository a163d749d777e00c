"""Score the unoptimised and optimised networks one step and many steps ahead (paper Eq. 24-25).

Reads params.yaml (evaluate.horizons), WINDOWS_DIR/{val,test}.npz, PREPARED_DIR/{ident,test}.csv,
BASELINE and BEST (models/baseline.pt, models/best.pt). Writes OUT_DIR (reports/evaluate/):
metrics.json (headline: overall one-step MAE, MSE, RMSE and the longest rollout, per model and
split), details.json (also per state group and per state in physical units), multistep.csv
(method, split, horizon, m_h, state_mse_at_h, position_error_m, starts) and series.csv (the
recorded and one-step predicted test states, for Figures 10-13).
"""

import pandas as pd

from auvid.errors import stage_cli
from auvid.evaluation import headline, load_inputs, score, true_series, write_scores
from auvid.params import load_params
from auvid.training import load_checkpoint, predictor


def main(
    windows_dir: str,
    prepared_dir: str,
    baseline_path: str,
    best_path: str,
    out_dir: str,
    params_path: str = "params.yaml",
) -> None:
    params = load_params(params_path)
    windows, tables = load_inputs(windows_dir, prepared_dir)
    metrics, details, rows, series = {}, {}, [], []
    for name, path in [("unoptimized", baseline_path), ("optimized", best_path)]:
        model, scaler = load_checkpoint(path)
        one_step, multi, predicted = score(
            name,
            predictor(model),
            model.config.time_step,
            windows,
            tables,
            scaler,
            params.evaluate.horizons,
        )
        details[name] = one_step | {"configuration": model.config.label}
        metrics[name] = headline(one_step, multi)
        rows += multi
        series.append(predicted)
        print(
            f"evaluate {name} {model.config.label}: val MSE {one_step['val_mse']:.3g}, test MSE "
            f"{one_step['test_mse']:.3g}, position error after {multi[-1]['horizon']} steps "
            f"{multi[-1]['position_error_m']:.2f} m (test)"
        )
    series = pd.concat(
        [true_series(tables["test"], series[0])] + [s.iloc[:, 1:] for s in series], axis=1
    )
    write_scores(out_dir, metrics, details, rows, series)


if __name__ == "__main__":
    stage_cli(main, __doc__, "windows_dir", "prepared_dir", "baseline", "best", "out_dir")
