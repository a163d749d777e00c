"""The gray-box's refinement on rollouts (`graybox.refine_dofs`, `graybox.refine_steps`): the
closed-form fit identified as `train_graybox` identifies it, then refined with each variant, and
every variant scored as `evaluate` scores it (M^H and the position error at every horizon of
common.horizons). The defaults are chosen on the validation split (M^H after the longest
horizon, against the recorded states); test, against the recorded states and the simulator's
truth, is only reported.

Run after `dvc repro` (it reads data/windows and data/prepared; about 5 min here):
    python benchmarks/graybox_refine.py   # benchmarks/graybox_refine.csv
"""

import argparse
from pathlib import Path

import pandas as pd
from graybox_terms import pipeline_data, scored

from auvid.hpo.grayboxgrid import identify
from auvid.models.graybox import GrayboxFamily
from auvid.models.library import DOFS
from auvid.models.refine import refine
from auvid.params import load_params

VARIANTS = [([], 0), (["p"], 10), (["p"], 20), (["p"], 40), (list(DOFS), 20)]  # (dofs, K)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default="benchmarks/graybox_refine.csv")
    args = parser.parse_args()
    params = load_params()
    data = pipeline_data()
    scaler, train, windows, tables, _ = data
    splits, horizons = {"train": train, **windows}, params.common.horizons
    grid, options = params.search.space.graybox.model_dump(), GrayboxFamily.options(params)
    closed_form = identify(
        splits, tables["val"], scaler, params.prepare.dt, max(horizons), grid, **options
    ).family
    rows = []
    for dofs, steps in VARIANTS:
        epochs = params.graybox.refine_epochs
        family, history = refine(closed_form, splits, scaler, dofs, steps, epochs, params.seed)
        variant, run = f"{' '.join(dofs) or 'none'}, K {steps}", max(len(history) - 1, 0)
        rows += [r | {"epochs": run} for r in scored(variant, family, horizons, data).rows]
        print(f"{variant}: {run} epochs", flush=True)
    table = pd.DataFrame(rows).rename(columns={"method": "variant"})
    table = table[["variant", "split", "target", "horizon", "m_h", "position_error_m", "epochs"]]
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    table.to_csv(args.out, index=False)
    longest = table[table["horizon"] == max(horizons)]
    wide = longest.pivot_table(
        index="variant", columns=["split", "target"], values=["m_h", "position_error_m"]
    )
    print(wide.to_string(float_format=lambda v: f"{v:.4g}"))


if __name__ == "__main__":
    main()
