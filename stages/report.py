"""Render reports/REPORT.md and reports/figures/*.png in the paper's format (Sec. 4).

Reads params.yaml and REPORTS_DIR: prepare/metrics.json (`test_split`: how the test split is
named), train_baseline/ (loss.csv, details.json), search/
(episodes.csv, losses.csv, summary.json), train_hybrid/details.json, evaluate/ and compare/
(details.json, multistep.csv, series.csv, trajectories.csv), monitor/ (checks.csv, events.csv,
details.json). Writes REPORT (Tables 4, 5 and, for
a field log, 6, each beside the paper's numbers; per-group and multi-step tables, against the
recorded states and, for simulated logs, the truth; the run's settings) and FIGURES_DIR
(Figures 7-13, the multi-step error against horizon, the open-loop trajectories, the monitor's
score). HPO_DIR (benchmarks/hpo/): spread.csv, summary.csv and repeats.csv of the exhaustive
table's replay, for the section "Is the search worth it?", if they are there (for a field log
headed as the simulated AUV's, without this run's configurations looked up in it).
"""

import json
from contextlib import ExitStack
from pathlib import Path

import pandas as pd
import yaml

from auvid.errors import AuvidError, stage_cli
from auvid.outputs import staged_dir, staged_file
from auvid.params import load_params
from auvid.report import document as rp


def main(
    reports_dir: str,
    report_path: str,
    figures_dir: str,
    hpo_dir: str,
    params_path: str = "params.yaml",
) -> None:
    params = load_params(params_path)
    r = Path(reports_dir)

    def read(name: str) -> dict:
        return json.loads((r / name).read_text())

    episodes = pd.read_csv(r / "search/episodes.csv")
    stages = rp.stage_episodes(episodes)
    details = read("evaluate/details.json") | read("compare/details.json")
    multistep, paths = (
        pd.concat([pd.read_csv(r / f"{s}/{name}") for s in ("evaluate", "compare")])
        for name in ("multistep.csv", "trajectories.csv")
    )
    series = pd.read_csv(r / "evaluate/series.csv").merge(pd.read_csv(r / "compare/series.csv"))
    metrics = r / "prepare/metrics.json"
    split = rp.split_name(params, json.loads(metrics.read_text()), str(metrics))
    start, end = params.report.stretch_s
    t0 = series["t"].iloc[0]
    stretch = series[(series["t"] >= t0 + start) & (series["t"] <= t0 + end)]
    if len(stretch) < 2:
        raise AuvidError(
            f"report.stretch_s: {params.report.stretch_s} s leaves under two samples of the "
            f"{split.short} ({series['t'].iloc[-1] - t0:.1f} s long); choose a part of it"
        )
    baseline, search = read("train_baseline/details.json"), read("search/summary.json")
    hybrid = read("train_hybrid/details.json")
    floor = baseline.get("noise_floor_mse")

    def table(split: str) -> dict:
        return {
            m: {k: details[key][f"{split}_{k}"] for k in rp.METRICS}
            for m, key in rp.METHODS.items()
        }

    field = params.prepare.source != "simulated"
    lines = ["# auvid report", "", rp.intro(params, field), ""]
    lines += ["## Table 4. Results of LSTM hyperparameter optimization (validation)", ""]
    lines += [rp.table4(stages), "", rp.table4_note(search), ""]
    for part, title in [("val", "validation split (as the paper)"), ("test", split.title)]:
        values = table(part)
        paper = rp.PAPER_TABLE5 if part == "val" else None
        lines += [f"## Table 5. Error comparison of different methods: {title}", ""]
        lines += [rp.method_table(values, paper, floor), ""]
        lines += [rp.improvement_sentence(values, "Optimized method", ["Unoptimized", "DR"]), ""]
        hybrid_vs = ["Optimized method", "DR", "Ridge", "Ridge, physics-structured"]
        lines += [rp.improvement_sentence(values, "Hybrid (physics-structured)", hybrid_vs), ""]
    if field:
        values = {
            "Proposed method": table("val")["Optimized method"],
            "DR": table("val")["DR"],
            "Hybrid (physics-structured)": table("val")["Hybrid (physics-structured)"],
        }
        lines += ["## Table 6. Error comparison on the field log (validation)", ""]
        lines += [rp.field_label(params.prepare.source), ""]
        lines += [rp.method_table(values, rp.PAPER_TABLE6), "", rp.PAPER_TABLE6_NOTE, ""]
        lines += [rp.improvement_sentence(values, "Proposed method", ["DR"]), ""]
    lines += rp.accuracy_sections(details, multistep, split.short)
    monitor = read("monitor/details.json")
    checks, events = (pd.read_csv(r / f"monitor/{n}.csv") for n in ("checks", "events"))
    lines += rp.monitor_section(params.monitor, monitor)
    label = details["unoptimized"]["configuration"]  # "(50, 50, 8, 10)"
    base = tuple(int(v) for v in label.strip("()").split(","))
    winner = tuple(read("search/best.json")["configuration"][k] for k in rp.HPO_KEYS)
    run = rp.SearchRun(winner, base, baseline["val_mse"], search["best_val_mse"], field)
    lines += rp.search_worth_section(rp.load_hpo(hpo_dir), run)
    lines += ["## Figures", "", *rp.figure_links(field), ""]
    lines += ["## Settings of this run", ""]
    lines += [rp.settings(params, baseline, search, hybrid, details, split.short), ""]
    lines += ["```yaml", yaml.safe_dump(params.model_dump(), sort_keys=False).strip(), "```", ""]

    with ExitStack() as stack:
        figures = stack.enter_context(staged_dir(figures_dir))
        report = stack.enter_context(staged_file(report_path))
        rp.loss_figure(
            figures / "fig07_baseline_loss.png",
            pd.read_csv(r / "train_baseline/loss.csv"),
            f"Baseline {details['unoptimized']['configuration']} loss (paper Fig. 7)",
        )
        rp.stage_loss_figure(
            figures / "fig08_stage_losses.png", stages, pd.read_csv(r / "search/losses.csv")
        )
        rp.stage_error_figure(figures / "fig09_stage_errors.png", stages)
        for number in rp.STATE_FIGURES:
            rp.state_figure(
                figures / rp.state_figure_name(number),
                number,
                stretch,
                ["unoptimized", "optimized", "dr", "hybrid"],
                split.short,
            )
        rp.multistep_figure(figures / "multistep.png", multistep, "test")
        dt = params.prepare.dt
        rp.open_loop_figure(figures / "open_loop.png", paths, multistep, dt, split.short)
        change_at = monitor.get("change_at_s")
        rp.monitor_figure(figures / "monitor.png", checks, events, params.monitor.sigma, change_at)
        report.write_text("\n".join(lines))
    print(f"report: {report_path} and {len(list(Path(figures_dir).glob('*.png')))} figures")


if __name__ == "__main__":
    stage_cli(main, __doc__, "reports_dir", "report", "figures_dir", "hpo_dir")
