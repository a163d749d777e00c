"""What each term group of the gray-box family is worth: the family fitted with every group, and
with each group left out, at the actuator lags and K that `train_graybox` chose, scored as
`evaluate` scores it. The validation split judges; the test trajectory is only reported.

Run after `dvc repro` (it reads data/windows, data/prepared and reports/train_graybox/details.json):
    python benchmarks/graybox_terms.py     # writes benchmarks/graybox_terms.csv
"""

import argparse
import json
import warnings
from pathlib import Path

import pandas as pd

from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import load_windows
from auvid.evaluation.score import load_inputs, score
from auvid.models.fossen import GROUPS
from auvid.models.graybox import GrayboxFamily
from auvid.params import load_params


def pipeline_data() -> tuple[MinMaxScaler, dict, dict, dict, dict]:
    """What `evaluate` scores on, from `dvc repro`'s outputs: the scaler, the train windows, the
    val and test windows, their prepared logs and the simulator's truths."""
    scaler = MinMaxScaler.load("data/windows/scaler.json")
    windows, tables, truths = load_inputs("data/windows", "data/prepared")
    return scaler, load_windows("data/windows/train.npz"), windows, tables, truths


def scored(label: str, family: GrayboxFamily, horizons: list[int], data: tuple):
    """`family` scored as `evaluate` scores it, on `pipeline_data()`."""
    scaler, train, windows, tables, truths = data
    length = train["inputs"].shape[1]
    predict = family.predictor(family.regress)
    return score(label, predict, length, windows, tables, scaler, horizons, truths)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default="benchmarks/graybox_terms.csv")
    args = parser.parse_args()
    params = load_params()
    chosen = json.loads(Path("reports/train_graybox/details.json").read_text())
    lags = (chosen["propeller_lag_s"], chosen["fin_lag_s"])
    data = pipeline_data()
    scaler, train = data[:2]
    length, horizon = train["inputs"].shape[1], max(params.common.horizons)
    rows = []
    for left_out in [None, *GROUPS]:
        groups = tuple(g for g in params.graybox.terms if g != left_out)
        family = GrayboxFamily.fit(
            train,
            scaler,
            params.prepare.dt,
            length,
            groups,
            lags,
            params.common.ridge_alpha,
            chosen["sum_steps"],
            params.graybox.integration,
            params.graybox.instruments,
            params.graybox.hull_m,
        )
        with warnings.catch_warnings():  # a rollout without thrust or fins diverges: inf, not noise
            warnings.simplefilter("ignore", RuntimeWarning)
            multi = scored("graybox", family, [horizon], data).rows
        error = {r["split"]: r["position_error_m"] for r in multi if r["target"] == "recorded"}
        rows.append(
            {
                "left_out": left_out or "none",
                "terms": len(family.coefficients),
                f"val_position_error_m_at_{horizon}": error["val"],
                f"test_position_error_m_at_{horizon}": error["test"],
            }
        )
        print(rows[-1], flush=True)
    pd.DataFrame(rows).to_csv(args.out, index=False)
    print(f"-> {args.out}")


if __name__ == "__main__":
    main()
