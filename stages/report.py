"""Render reports/REPORT.md and reports/figures/*.png in the paper's format (Sec. 4).

Reads params.yaml and REPORTS_DIR: prepare/metrics.json (`test_split`: how the test split is
named), train_baseline/ (loss.csv, details.json), search/ (episodes.csv, losses.csv,
summary.json), train_hybrid/details.json, train_graybox/
(details.json, coefficients.csv, candidates.csv: the optimizers are replayed on it here, in
seconds), evaluate/ and compare/ (details.json, multistep.csv, series.csv, trajectories.csv,
whole_run.csv, whole_run_paths.csv), monitor/ (checks.csv, events.csv, details.json). Writes
REPORT (Tables 4, 5 and, for a field log, 6, each beside the paper's numbers; per-group,
multi-step and whole-run tables, against the recorded states and, for simulated logs, the
truth; the run's settings) and FIGURES_DIR (Figures 7-13, the multi-step error against horizon,
the open-loop trajectories, the whole run, the monitor's score). HPO_DIR (benchmarks/hpo/):
spread.csv, summary.csv and repeats.csv of the exhaustive table's replay, for "Is the search
worth it?", if there (for a field log headed as the simulated AUV's, without this run's
configurations looked up in it). DETECTION_DIR (benchmarks/monitor_detection/): the monitor's
operating characteristic (summary.csv, choice.json), if there. evaluate.zigzag's and
evaluate.manoeuvres' tables and paths: "Whole runs as zigzags", "Standard manoeuvres", figures.
"""

import json
from pathlib import Path

import pandas as pd

from auvid.data.profiles import declared
from auvid.errors import stage_cli
from auvid.hpo.grayboxgrid import replay_candidates
from auvid.hpo.qlearning import Grid, agent_settings
from auvid.outputs import staged_dir, staged_file
from auvid.params import load_params
from auvid.report import figures, manoeuvres, operating, sections, splits, tables, wholerun, zigzag


def main(
    reports_dir: str,
    report_path: str,
    figures_dir: str,
    hpo_dir: str,
    detection_dir: str,
    params_path: str = "params.yaml",
) -> None:
    params, r = load_params(params_path), Path(reports_dir)

    def read(name: str) -> dict:
        return json.loads((r / name).read_text())

    def both(name: str) -> pd.DataFrame:  # compare's rows (dead reckoning), then evaluate's
        return pd.concat([pd.read_csv(r / f"{s}/{name}") for s in ("compare", "evaluate")])

    stages = tables.stage_episodes(pd.read_csv(r / "search/episodes.csv"))
    details = read("compare/details.json") | read("evaluate/details.json")  # the tables' order
    multistep = both("multistep.csv")
    series = pd.read_csv(r / "evaluate/series.csv").merge(pd.read_csv(r / "compare/series.csv"))
    split = splits.split_name(params, read("prepare/metrics.json"), str(r / "prepare/metrics.json"))
    # checked before anything is read for the text, so that a bad stretch fails first
    stretch = figures.stretch(series, params.report.stretch_s, split.short)
    baseline, monitor = read("train_baseline/details.json"), read("monitor/details.json")
    candidates = pd.read_csv(r / "train_graybox/candidates.csv")
    grid, agent = Grid(params.search.space.graybox.model_dump()), agent_settings(params.search)
    replayed = None  # the optimizers on the gray-box's grid: not one chosen on whole runs
    if params.graybox.selection is None:
        replayed = replay_candidates(candidates, grid, agent, params.seed)
    characteristic = operating.load(detection_dir)  # the monitor's, from a benchmark
    lines = sections.document(
        params,
        split,
        stages=stages,
        details=details,
        multistep=multistep,
        runs=both("whole_run.csv"),
        baseline=baseline,
        search=read("search/summary.json"),
        best=read("search/best.json"),
        hybrid=read("train_hybrid/details.json"),
        graybox=read("train_graybox/details.json"),
        coefficients=pd.read_csv(r / "train_graybox/coefficients.csv"),
        graybox_replay=replayed,
        monitor=monitor,
        operating=characteristic,
        hpo=sections.load_hpo(hpo_dir),
    )
    at, scored = lines.index("## Figures"), r / "evaluate"  # a vessel's sections before it
    if params.evaluate.manoeuvres is not None:  # the standard manoeuvres from every model
        lines[at:at] = manoeuvres.section(params, scored / "manoeuvres.csv", details)
    if params.evaluate.zigzag:  # every test run simulated whole as a zigzag
        lines[at:at] = zigzag.section(params, scored / "zigzag.csv", candidates, details)
    with staged_dir(figures_dir) as folder, staged_file(report_path) as report:
        figures.draw_all(
            folder,
            baseline_loss=pd.read_csv(r / "train_baseline/loss.csv"),
            baseline_label=details["unoptimized"]["configuration"],
            stages=stages,
            stage_losses=pd.read_csv(r / "search/losses.csv"),
            stretch=stretch,
            multistep=multistep,
            paths=both("trajectories.csv"),
            details=details,
            checks=pd.read_csv(r / "monitor/checks.csv"),
            events=pd.read_csv(r / "monitor/events.csv"),
            change_at=monitor.get("change_at_s"),
            dt=params.prepare.dt,
            monitor=params.monitor,
            split=split.short,
            recorded=declared(params.prepare.profile),
            operating=None if characteristic is None else characteristic["summary"],
        )
        wholerun.run_figure(folder, both("whole_run_paths.csv"), details, split.short)
        if params.evaluate.zigzag:
            zigzag.run_figures(folder, pd.read_csv(scored / "zigzag_paths.csv"), details)
        if params.evaluate.manoeuvres is not None:
            manoeuvres.turning_figure(folder, scored / "manoeuvres_paths.csv", details)
        report.write_text("\n".join(lines))
    print(f"report: {report_path} and {len(list(Path(figures_dir).glob('*.png')))} figures")


if __name__ == "__main__":
    stage_cli(main, __doc__, "reports_dir", "report", "figures_dir", "hpo_dir", "detection_dir")
