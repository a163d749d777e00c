"""Cut the prepared logs into windows for the one-step model.

Reads params.yaml (window; search.space.time_step for the longest time step) and PREPARED_DIR
(ident.csv, test.csv, scaler.json). Writes OUT_DIR (data/windows/): train.npz and val.npz (the
chronological window.n_train / rest split of the identification log) and test.npz (the test log),
each with `inputs` (n, T_max, 12), `targets` (n, 12), `t` and the feature and target names.
"""

from pathlib import Path

import numpy as np
import pandas as pd

from auvid.errors import stage_cli
from auvid.outputs import staged_dir
from auvid.params import load_params
from auvid.scaling import MinMaxScaler
from auvid.windowing import FEATURE_NAMES, TARGET_NAMES, make_windows, split


def main(prepared_dir: str, out_dir: str, params_path: str = "params.yaml") -> None:
    params = load_params(params_path)
    prepared = Path(prepared_dir)
    scaler = MinMaxScaler.load(prepared / "scaler.json")
    longest = max(params.search.space.time_step)
    ident = pd.read_csv(prepared / "ident.csv")
    train, val = split(make_windows(ident, scaler, longest), params.window.n_train)
    test = make_windows(pd.read_csv(prepared / "test.csv"), scaler, longest)

    names = {"feature_names": np.array(FEATURE_NAMES), "target_names": np.array(TARGET_NAMES)}
    with staged_dir(out_dir) as tmp:
        for name, windows in [("train", train), ("val", val), ("test", test)]:
            np.savez(tmp / f"{name}.npz", **windows, **names)
    print(
        f"window: train {len(train['targets'])}, val {len(val['targets'])}, "
        f"test {len(test['targets'])} windows of {longest} steps -> {out_dir}"
    )


if __name__ == "__main__":
    stage_cli(main, __doc__, "prepared_dir", "out_dir")
