"""The gray-box's start-state observer (`graybox.observer`): the model `train_graybox`
identified (models/graybox.pt), its rollouts started from the recorded state and from the
observer of every pair of gains of a finer grid than the default's, over 10 rows, then the
chosen pair over other numbers of rows; each scored as `evaluate` scores it (M^H and the
position error at every horizon of common.horizons). The defaults are chosen on the validation
split (M^H after the longest horizon, against the recorded states); test, against the recorded
states and the simulator's truth, is only reported.

Run after `dvc repro` (it reads models/graybox.pt, data/windows and data/prepared; about 4 min
here):
    python benchmarks/graybox_observer.py   # benchmarks/graybox_observer.csv
"""

import argparse
import itertools
from pathlib import Path

import pandas as pd
from graybox_terms import pipeline_data, scored

from auvid.models.checkpoint import load_checkpoint
from auvid.params import load_params

GAINS = [0.1, 0.2, 0.3, 0.5, 1.0]
ROWS = [5, 10, 20, 30]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default="benchmarks/graybox_observer.csv")
    args = parser.parse_args()
    horizons = load_params().common.horizons
    _, family = load_checkpoint("models/graybox.pt", "graybox")
    data, rows = pipeline_data(), []

    def run(observer_rows: int, gains: tuple[float, float]) -> float:
        family.observer = {"rows": observer_rows, "gains": list(gains)}
        label = f"{observer_rows} rows, gains {gains[0]:g} {gains[1]:g}"
        scores = scored(label, family, horizons, data).rows
        setting = {"rows": observer_rows, "attitude_gain": gains[0], "velocity_gain": gains[1]}
        rows.extend(r | setting for r in scores)
        (val,) = [
            r
            for r in scores
            if (r["split"], r["target"], r["horizon"]) == ("val", "recorded", max(horizons))
        ]
        print(f"{label}: val M^H {val['m_h']:.5g}, position {val['position_error_m']:.5f} m")
        return val["m_h"]

    scores = {gains: run(10, gains) for gains in itertools.product(GAINS, GAINS)}
    best = min(scores, key=scores.get)
    for observer_rows in ROWS:
        if observer_rows != 10:
            run(observer_rows, best)
    table = pd.DataFrame(rows).drop(columns="method")
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    table.to_csv(args.out, index=False)
    longest = table[table["horizon"] == max(horizons)]
    wide = longest.pivot_table(
        index=["rows", "attitude_gain", "velocity_gain"],
        columns=["split", "target"],
        values=["m_h", "position_error_m"],
    )
    print(wide.to_string(float_format=lambda v: f"{v:.4g}"))


if __name__ == "__main__":
    main()
