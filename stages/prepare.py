"""Validate, clean and normalise the identification and test logs.

Reads params.yaml (prepare) and either RAW_DIR/{ident,test}_recorded.csv (prepare.source:
simulated) or a field log.
Writes OUT_DIR (data/prepared/): ident.csv, test.csv (cleaned, resampled, with a `segment`
column), for simulated logs {ident,test}_truth.csv (the noise-free states at the same rows, for
the scores against the truth); METRICS (rows in and out, per log) and beside it details.json
(rows and cells per cleaning reason).
"""

from pathlib import Path

from auvid.cleaning import clean_log, hold_out_tail, read_source, truth_at
from auvid.errors import stage_cli
from auvid.logformat import read_log, write_log
from auvid.outputs import staged_dir, write_json
from auvid.params import load_params

HEADLINE = ["ident_rows_in", "ident_rows_out", "ident_segments", "test_rows_in", "test_rows_out"]


def main(raw_dir: str, out_dir: str, metrics_path: str, params_path: str = "params.yaml") -> None:
    params = load_params(params_path)
    cfg = params.prepare
    field = cfg.source != "simulated"
    if not field:
        sources = {"ident": Path(raw_dir) / "ident_recorded.csv"}
        sources["test"] = Path(raw_dir) / "test_recorded.csv"
    else:
        sources = {"ident": Path(cfg.source)}
        if cfg.test_source is not None:
            sources["test"] = Path(cfg.test_source)

    tables, metrics = {}, {}
    for name, path in sources.items():
        tables[name], counts = clean_log(read_source(path, cfg, field), cfg, str(path))
        metrics |= {f"{name}_{reason}": n for reason, n in counts.items()}
    if "test" not in tables:
        tables["ident"], tables["test"] = hold_out_tail(tables["ident"], cfg.test_fraction)
    if not field:
        for name in list(tables):
            path = Path(raw_dir) / f"{name}_truth.csv"
            tables[f"{name}_truth"] = truth_at(tables[name], read_log(path), cfg.dt, str(path))

    with staged_dir(out_dir) as tmp:
        for name, table in tables.items():
            write_log(table, tmp / f"{name}.csv")
    write_json(Path(metrics_path).with_name("details.json"), metrics)
    write_json(metrics_path, {k: metrics[k] for k in HEADLINE if k in metrics})
    print(
        f"prepare: ident {metrics['ident_rows_in']} -> {len(tables['ident'])} rows "
        f"({tables['ident']['segment'].nunique()} segments), test {len(tables['test'])} rows "
        f"-> {out_dir}"
    )


if __name__ == "__main__":
    stage_cli(main, __doc__, "raw_dir", "out_dir", "metrics")
