"""The gray-box's step in either form (`graybox.integration`: euler | trapezoidal), each
identified as `train_graybox` identifies it (every candidate of search.space.graybox, the one
kept whose validation rollouts drift least) and scored as `evaluate` scores it: the open-loop
change error M^H and the position error at every horizon of common.horizons. The default is
chosen on the validation split (recorded states); test, against the recorded states and the
simulator's truth, is only reported.

Run after `dvc repro` (it reads data/windows and data/prepared):
    python benchmarks/graybox_integration.py   # writes benchmarks/graybox_integration.csv
"""

import argparse
from pathlib import Path

import pandas as pd
from graybox_terms import pipeline_data, scored

from auvid.hpo.grayboxgrid import identify
from auvid.models.graybox import INTEGRATIONS, GrayboxFamily
from auvid.params import load_params


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default="benchmarks/graybox_integration.csv")
    args = parser.parse_args()
    params = load_params()
    data = pipeline_data()
    scaler, train, windows, tables, _ = data
    splits, horizons = {"train": train, **windows}, params.common.horizons
    grid = params.search.space.graybox.model_dump()
    rows = []
    for integration in INTEGRATIONS:
        options = GrayboxFamily.options(params) | {"integration": integration}
        family = identify(
            splits, tables["val"], scaler, params.prepare.dt, max(horizons), grid, **options
        ).family
        scores = scored(integration, family, horizons, data)
        rows += [r | {"model": family.label} for r in scores.rows]
        print(f"{integration}: {family.label}", flush=True)
    table = pd.DataFrame(rows).rename(columns={"method": "integration"})
    table = table[["integration", "split", "target", "horizon", "m_h", "position_error_m", "model"]]
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    table.to_csv(args.out, index=False)
    wide = table.pivot_table(
        index=["split", "target", "horizon"],
        columns="integration",
        values=["m_h", "position_error_m"],
    )
    print(wide.to_string(float_format=lambda v: f"{v:.3g}"))


if __name__ == "__main__":
    main()
