"""Replay a log as a vehicle receives it: check the model's accuracy online and re-identify it
when the vehicle changes (README "Monitoring").

Reads params.yaml (seed, prepare for reading and cleaning the log, monitor), the log
(monitor.source: `simulated` is RAW_DIR/changed_recorded.csv, the vehicle that changes part-way,
with RAW_DIR/changed.json saying when), WINDOWS_DIR/{train,val}.npz and PREPARED_DIR (the log of
the val windows, ident.csv or with val runs val.csv: the validation errors that scale the score,
the original data mixed into a fine-tuning), and the model (monitor.model: a method of
evaluate.methods, its checkpoint). Writes OUT_DIR (reports/monitor/): checks.csv (one row per
check), events.csv (alarms, re-identifications: swap or keep), details.json (every figure of the
replay) and metrics.json (a few of them); MODEL (models/reidentified.pt: the model in use at the
end of the log); MLflow: a run `monitor` with a nested run per re-identification. A field log
without `monitor.source`: nothing to check.
"""

import json
from pathlib import Path

import pandas as pd

from auvid.data.cleaning import read_source
from auvid.data.windowing import source_log
from auvid.errors import AuvidError, stage_cli
from auvid.evaluation.metrics import headline
from auvid.models.checkpoint import save_checkpoint
from auvid.models.device import pick_device
from auvid.monitor.online import (
    EVENTS,
    load_model,
    reidentification_logger,
    replay,
    summary,
    write_nothing_checked,
)
from auvid.outputs import staged_files
from auvid.params import load_params
from auvid.tracking import close_parent, open_parent

HEADLINE = [  # metrics.json; details.json has every figure of `monitor.summary`
    "false_alarms",
    "detection_delay_s",
    "after_change_score",
    "after_change_score_never_retrained",
    "reidentify_seconds_max",
    "reidentify_seconds_per_data_second_max",
]
PATHS = ("raw_dir", "windows_dir", "prepared_dir", "model", "out_dir")


def main(
    raw_dir: str,
    windows_dir: str,
    prepared_dir: str,
    model_path: str,
    out_dir: str,
    params_path: str = "params.yaml",
) -> None:
    params = load_params(params_path)
    cfg, prep = params.monitor, params.prepare
    field, change_at = cfg.source != "simulated", None
    method = params.evaluate.methods[cfg.model]
    path = method.checkpoint
    if not field and prep.source != "simulated":  # the simulated log is another vehicle's
        reason = write_nothing_checked(prep.source, path, model_path, out_dir)
        print(f"monitor: nothing to check: {reason}")
        return
    if field:
        source = Path(cfg.source)
    else:
        source = Path(raw_dir) / "changed_recorded.csv"
        change_at = json.loads((Path(raw_dir) / "changed.json").read_text())["at_s"]
    log = read_source(source, prep, field)
    duration = log["t"].max() - log["t"].min()
    if cfg.window_s + cfg.check_every_s > duration:
        raise AuvidError(
            f"monitor.window_s = {cfg.window_s} s plus one check interval is longer than "
            f"{source} ({duration:.1f} s); shorten monitor.window_s or use a longer log"
        )
    pick_device("cpu")  # what a vehicle's computer would run it on
    val_log = source_log(prepared_dir, "val")
    model, original = load_model(path, method.family, windows_dir, val_log, cfg.drift_s)

    parent = open_parent("monitor", {"source": str(source)} | cfg.model_dump())

    try:
        logged = reidentification_logger(cfg, parent)
        checks, events, final = replay(
            log, model, original, cfg, prep, params.seed, str(source), logged
        )
    except BaseException:
        close_parent(parent, [], "FAILED")
        raise
    metrics = summary(checks, events, change_at, cfg)
    names = ["checks.csv", "events.csv", "details.json", "metrics.json"]
    with staged_files(model_path, *(Path(out_dir) / n for n in names)) as files:
        save_checkpoint(files[0], final.network, final.family)
        checks.to_csv(files[1], index=False)
        pd.DataFrame(events, columns=EVENTS).to_csv(files[2], index=False)
        files[3].write_text(json.dumps(metrics, indent=2) + "\n")
        files[4].write_text(json.dumps(headline(metrics, HEADLINE), indent=2) + "\n")
        close_parent(parent, files[1:])
    print(
        f"monitor {cfg.model} on {source}: {metrics['alarms']} alarmed checks of "
        f"{metrics['checks']}, {metrics['reidentifications']} re-identifications "
        f"({metrics['swaps']} swapped in) -> {out_dir}"
    )


if __name__ == "__main__":
    stage_cli(main, __doc__, *PATHS)
