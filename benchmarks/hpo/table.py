"""Train the exhaustive table of the search grid (every configuration x `table.seeds`) on Ray.

Reads params.yaml (seed, prepare.dt, train, search.space.lstm, table),
WINDOWS_DIR/{train,val,test}.npz and SCALER. Writes OUT (benchmarks/hpo/table.csv: per
configuration and seed the val and test MSE overall and per state group, seconds, epochs, the
trial-cache key), rewritten after every training; MLflow: a parent run `table` with a nested run
per training. Run again after a kill: it trains only what is missing.
"""

import signal
from pathlib import Path

from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import load_windows
from auvid.errors import stage_cli
from auvid.hpo.table import build_table, seed_spread
from auvid.params import load_params


def interrupt(signum: int, frame: object) -> None:
    raise KeyboardInterrupt  # a kill ends the build as Ctrl-C does: parent run KILLED, rows kept


def main(windows_dir: str, scaler_path: str, out: str, params_path: str = "params.yaml") -> None:
    params = load_params(params_path)
    signal.signal(signal.SIGTERM, interrupt)
    splits = {s: load_windows(Path(windows_dir) / f"{s}.npz") for s in ("train", "val", "test")}
    table = build_table(params, splits, MinMaxScaler.load(scaler_path), Path(out))
    spread = seed_spread(table)
    relative = (spread["std"] / spread["mean"]).median()
    print(
        f"table: {len(table)} trainings, {len(spread)} configurations x up to "
        f"{int(spread['count'].max())} seeds; median seed-to-seed spread of the val MSE "
        f"{100 * relative:.1f} % of its mean -> {out}"
    )


if __name__ == "__main__":
    stage_cli(main, __doc__, "windows_dir", "scaler", "out")
