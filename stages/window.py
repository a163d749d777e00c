"""Fit the scaler on the training part and cut the prepared logs into windows.

Reads params.yaml (window: its length, history and the training share) and PREPARED_DIR
(ident.csv, test.csv). Writes OUT_DIR (data/windows/): scaler.json (min-max, Eq. 23, fitted on
the rows the training windows touch, so nothing of validation or test leaks into it), train.npz
and val.npz (the chronological window.n_train / rest split of the identification log, or, where
prepare wrote val.csv from its val runs, every identification window / the val runs') and
test.npz (the test log), each with `inputs` (n, history + T_max, 12), `targets` (n, 12), `t` and the
feature and target names, and, where prepare.profile leaves states out, `present` (which of the
12 targets the log records: the only ones scored).
"""

from pathlib import Path

import numpy as np
import pandas as pd

from auvid.data.profiles import present_states
from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import (
    FEATURE_NAMES,
    TARGET_NAMES,
    make_windows,
    split,
    train_count,
    training_rows,
    window_ends,
)
from auvid.errors import AuvidError, stage_cli
from auvid.outputs import staged_dir
from auvid.params import load_params
from auvid.physics.vehicle import CONTROL_NAMES, STATE_NAMES


def main(prepared_dir: str, out_dir: str, params_path: str = "params.yaml") -> None:
    params = load_params(params_path)
    prepared = Path(prepared_dir)
    longest = params.window.length
    ident, test_log = (pd.read_csv(prepared / f"{name}.csv") for name in ("ident", "test"))
    if len(window_ends(test_log["segment"].to_numpy(), longest)) == 0:
        raise AuvidError(
            f"{prepared / 'test.csv'}: after cleaning, the test log has no stretch of "
            f"{longest + 1} rows without a gap, so no test window at time step {longest}; supply "
            "a longer test log (prepare.test_source or prepare.test_fraction)"
        )
    segment, val_log, history = (
        ident["segment"].to_numpy(),
        prepared / "val.csv",
        params.window.history,
    )
    if val_log.exists():  # runs with the role val validate: every identification row trains
        rows = len(ident)
    else:
        n_train = train_count(len(window_ends(segment, longest)), params.window.n_train, longest)
        rows = training_rows(segment, longest, n_train)
    scaler = MinMaxScaler.fit(ident.iloc[:rows], STATE_NAMES + CONTROL_NAMES)
    windows = make_windows(ident, scaler, longest, history)
    if val_log.exists():
        train, val = windows, make_windows(pd.read_csv(val_log), scaler, longest, history)
    else:
        train, val = split(windows, n_train)
    test = make_windows(test_log, scaler, longest, history)

    names = {"feature_names": np.array(FEATURE_NAMES), "target_names": np.array(TARGET_NAMES)}
    present = present_states(params.prepare.profile)
    if not present.all():  # an AUV's windows stay as they were
        names["present"] = present
    with staged_dir(out_dir) as tmp:
        scaler.save(tmp / "scaler.json")
        for name, windows in [("train", train), ("val", val), ("test", test)]:
            np.savez(tmp / f"{name}.npz", **windows, **names)
    print(
        f"window: scaler fitted on {rows} rows; train {len(train['targets'])}, val "
        f"{len(val['targets'])}, test {len(test['targets'])} windows of {longest} steps after "
        f"{history} of history -> {out_dir}"
    )


if __name__ == "__main__":
    stage_cli(main, __doc__, "prepared_dir", "out_dir")
