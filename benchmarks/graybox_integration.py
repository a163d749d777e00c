"""The gray-box's step in either form (`graybox.integration`: euler | trapezoidal), and its fit
by least squares or by instrumental variables (`graybox.instruments`), each identified as
`train_graybox` identifies it (every candidate of search.space.graybox, the one kept whose
validation rollouts drift least) and scored as `evaluate` scores it: the open-loop change error
M^H and the position error at every horizon of common.horizons. The defaults are chosen on the
validation split; test, against the recorded states and the simulator's truth, is only reported.

Run after `dvc repro` (it reads data/windows and data/prepared):
    python benchmarks/graybox_integration.py   # both forms: benchmarks/graybox_integration.csv
    python benchmarks/graybox_integration.py --integrations trapezoidal --instruments 0 1 2 3 \
        --out benchmarks/graybox_instruments.csv
"""

import argparse
from itertools import product
from pathlib import Path

import pandas as pd
from graybox_terms import pipeline_data, scored

from auvid.hpo.grayboxgrid import identify
from auvid.models.graybox import INTEGRATIONS, GrayboxFamily
from auvid.params import load_params


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default="benchmarks/graybox_integration.csv")
    parser.add_argument("--integrations", nargs="+", default=list(INTEGRATIONS))
    parser.add_argument("--instruments", nargs="+", type=int, help="default: graybox.instruments")
    args = parser.parse_args()
    params = load_params()
    data = pipeline_data()
    scaler, train, windows, tables, _ = data
    splits, horizons = {"train": train, **windows}, params.common.horizons
    grid = params.search.space.graybox.model_dump()
    rows = []
    for integration, lag in product(args.integrations, args.instruments or [None]):
        options = GrayboxFamily.options(params) | {"integration": integration}
        options["instruments"] = options["instruments"] if lag is None else lag
        family = identify(
            splits, tables["val"], scaler, params.prepare.dt, max(horizons), grid, **options
        ).family
        variant = f"{integration}, instruments {options['instruments']}"
        scores = scored(variant, family, horizons, data)
        rows += [r | {"model": family.label} for r in scores.rows]
        print(f"{variant}: {family.label}", flush=True)
    table = pd.DataFrame(rows).rename(columns={"method": "variant"})
    table = table[["variant", "split", "target", "horizon", "m_h", "position_error_m", "model"]]
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    table.to_csv(args.out, index=False)
    wide = table.pivot_table(
        index=["split", "target", "horizon"],
        columns="variant",
        values=["m_h", "position_error_m"],
    )
    print(wide.to_string(float_format=lambda v: f"{v:.3g}"))


if __name__ == "__main__":
    main()
