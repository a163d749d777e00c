"""Validate, clean and normalise the identification and test logs.

Reads params.yaml (prepare) and either RAW_DIR/{ident,test}_recorded.csv (prepare.source:
simulated), the logs of prepare.runs by their roles (source: runs; each run read at the model's
scale and cleaned on its own, a segment of its split), or a field log, with prepare.test_source
as its test log or, without one, its last prepare.test_fraction held out as test (cut on the raw
log, before any cleaning).
A cleaned log whose positions and angles do not move as its own velocities and rates say stops
the stage, with the channel and the likely fix (auvid.data.consistency).
Writes OUT_DIR (data/prepared/): ident.csv, test.csv (cleaned, resampled, with a `segment`
column), val.csv where runs have the role val, with runs runs.json (the run of each segment,
per split, and each zigzag's nominal check angle, check_deg), for simulated logs
{ident,test}_truth.csv (the noise-free states at the same rows, for the scores against the
truth), for a field log with prepare.test_truth test_truth.csv; METRICS (how the test split
was made, `test_split`: independent, runs, second_log or tail; rows in and out, per split) and
beside it details.json (rows and cells per cleaning reason and the kinematic misfit per channel,
per split; the worst run's).
"""

from collections import Counter
from pathlib import Path

import pandas as pd

from auvid.data.cleaning import clean_log, join_runs, read_source, split_tail, truth_at
from auvid.data.consistency import check_kinematics
from auvid.data.logformat import nominal_check, read_log, write_log
from auvid.data.profiles import PROFILES, declared
from auvid.errors import AuvidError, stage_cli
from auvid.outputs import staged_dir, write_json
from auvid.params import Prepare, load_params
from auvid.physics.froude import froude_scaled

HEADLINE = ["test_split", "ident_rows_in", "ident_rows_out", "ident_segments"]
HEADLINE += ["test_rows_in", "test_rows_out", "test_segments"]


def main(raw_dir: str, out_dir: str, metrics_path: str, params_path: str = "params.yaml") -> None:
    cfg = load_params(params_path).prepare
    logs, split = raw_logs(raw_dir, cfg)
    channels = declared(cfg.profile)
    tables, metrics, segments = {}, {"test_split": split}, {}
    for name, runs in logs.items():  # each split cleaned on its own rows only, run by run
        parts, counts, segments[name] = [], Counter(), []
        for source, log in runs.items():
            part, found = clean_log(log, cfg, source)
            # stops a log that contradicts itself; judged on the channels it records
            misfit = check_kinematics(part[["t", "segment", *channels]], source)
            counts.update(found)
            for channel, e in misfit.items():  # the worst run's
                key, e = f"kinematic_misfit_{channel}", round(e, 4)
                counts[key] = max(counts[key], e) if key in counts else e
            parts.append(part)
            segments[name] += [Path(source).stem] * part["segment"].nunique()  # the run's name
        tables[name] = join_runs(parts, cfg.dt, cfg.max_gap_s)
        metrics |= {f"{name}_{reason}": n for reason, n in counts.items()}
    if split == "independent":
        for name in list(tables):
            path = Path(raw_dir) / f"{name}_truth.csv"
            tables[f"{name}_truth"] = truth_at(tables[name], read_log(path), cfg.dt, str(path))
    elif cfg.test_truth is not None:  # read as the test log is, never cleaned: a reference
        truth = read_source(cfg.test_truth, cfg)
        tables["test_truth"] = truth_at(tables["test"], truth, cfg.dt, cfg.test_truth)

    with staged_dir(out_dir) as tmp:
        for name, table in tables.items():
            write_log(table, tmp / f"{name}.csv")
        if split == "runs":  # each segment's run, by split, and the check angles (data/runs.py)
            checks = {Path(r.path).stem: r.check_deg or nominal_check(r.path, cfg.format)
                      for r in cfg.runs}  # fmt: skip
            checks = {name: angle for name, angle in checks.items() if angle}
            write_json(tmp / "runs.json", segments | {"check_deg": checks})
    absent = [c for c in PROFILES["auv6"] if c not in channels]
    write_json(Path(metrics_path).with_name("details.json"), metrics | {"absent_channels": absent})
    write_json(metrics_path, {k: metrics[k] for k in HEADLINE})
    print(
        f"prepare: ident {metrics['ident_rows_in']} -> {metrics['ident_rows_out']} rows "
        f"({metrics['ident_segments']} segments), test ({split}) {metrics['test_rows_in']} -> "
        f"{metrics['test_rows_out']} rows -> {out_dir}"
    )


def raw_logs(raw_dir: str, cfg: Prepare) -> tuple[dict[str, dict[str, pd.DataFrame]], str]:
    """Per split (ident, test and with val runs val), its raw logs by where each came from (for
    the error messages), read and validated; and how the test split was made: `independent`
    (the simulated test trajectory), `runs` (prepare.runs), `second_log` (prepare.test_source)
    or `tail` (the last prepare.test_fraction of the identification log)."""
    if cfg.source == "simulated":
        if declared(cfg.profile) != PROFILES["auv6"]:
            raise AuvidError(
                f"prepare.profile = {cfg.profile}, but the simulated AUV records every channel; "
                "set prepare.profile: auv6, or give a field log as prepare.source"
            )
        paths = {name: str(Path(raw_dir) / f"{name}_recorded.csv") for name in ("ident", "test")}
        return {n: {p: read_source(p, cfg, field=False)} for n, p in paths.items()}, "independent"
    if cfg.source == "runs":  # each at the model's scale (a full-scale trial: Froude's law)
        roles = [role for role in ("ident", "val", "test") if any(r.role == role for r in cfg.runs)]
        runs = {role: [r for r in cfg.runs if r.role == role] for role in roles}
        return {
            role: {r.path: froude_scaled(read_source(r.path, cfg), 1 / r.scale) for r in listed}
            for role, listed in runs.items()
        }, "runs"
    if cfg.test_source is not None:
        paths = {"ident": cfg.source, "test": cfg.test_source}
        return {n: {p: read_source(p, cfg)} for n, p in paths.items()}, "second_log"
    ident, test = split_tail(read_source(cfg.source, cfg), cfg, cfg.source)
    return {
        "ident": {cfg.source: ident},
        "test": {f"{cfg.source} (its held-out tail)": test},
    }, "tail"


if __name__ == "__main__":
    stage_cli(main, __doc__, "raw_dir", "out_dir", "metrics")
