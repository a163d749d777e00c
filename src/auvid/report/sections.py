"""The report's sections in their order (Sec. 4): REPORT.md as Markdown lines, each section
put together from the tables (tables.py), the computed sentences (reading.py) and the links to
the figures (figures.py); and the replay of the optimizers (benchmarks/hpo/) that the section
"Is the search worth it?" reads."""

from pathlib import Path

import pandas as pd
import yaml

from auvid.data.profiles import declared
from auvid.errors import AuvidError
from auvid.hpo.hpobench import median_differences, regrets
from auvid.params import Monitor, Params, Prepare
from auvid.report import wholerun
from auvid.report.figures import figure_links
from auvid.report.operating import section as operating_section
from auvid.report.reading import (
    AGENT,
    GROUPS_NOTE,
    HPO_KEYS,
    RIVALS,
    SearchRun,
    change,
    differences_note,
    improvement_sentence,
    monitor_intro,
    rank_lines,
    search_reading,
    search_run,
    settings,
    table4_note,
)
from auvid.report.splits import SplitName, field_label, intro
from auvid.report.tables import (
    METRICS,
    PAPER_TABLE5,
    PAPER_TABLE6,
    PAPER_TABLE6_NOTE,
    coefficient_table,
    differences_table,
    fmt,
    group_table,
    implied_table,
    limit_table,
    markdown,
    method_table,
    monitor_table,
    multistep_table,
    table4,
)


def document(
    params: Params,
    split: SplitName,
    *,
    stages: pd.DataFrame,
    details: dict,
    multistep: pd.DataFrame,
    runs: pd.DataFrame,
    baseline: dict,
    search: dict,
    best: dict,
    hybrid: dict,
    graybox: dict,
    coefficients: pd.DataFrame,
    graybox_replay: pd.DataFrame | None,
    monitor: dict,
    operating: dict | None,
    hpo: dict[str, pd.DataFrame] | None,
) -> list[str]:
    """REPORT.md's lines, section by section: Tables 4, 5 and (a field log) 6, the per-group,
    multi-step and whole-run errors, the monitor, "Is the search worth it?", the figures and the
    settings."""
    field = params.prepare.source != "simulated"
    lines = ["# auvid report", "", intro(params, field), ""]
    family = {"lstm": "LSTM", "graybox": "gray-box"}[best.get("family", "lstm")]
    lines += [f"## Table 4. Results of {family} hyperparameter optimization (validation)", ""]
    lines += [table4(stages), "", table4_note(search, best), ""]
    lines += table5_sections(details, split, baseline.get("noise_floor_mse"))
    if field:
        lines += table6_section(details, params.prepare)
    lines += accuracy_sections(details, multistep, split.short)
    lines += wholerun.section(runs, details, split.short)
    lines += graybox_section(graybox, coefficients, graybox_replay, params.prepare.profile)
    lines += monitor_section(params.monitor, monitor)
    lines += operating_section(operating)
    lines += search_worth_section(hpo, search_run(details, best, baseline, search, field))
    lines += ["## Figures", "", *figure_links(field), ""]
    lines += ["## Settings of this run", ""]
    lines += [settings(params, baseline, search, hybrid, details, split.short), ""]
    dump = yaml.safe_dump(params.model_dump(), sort_keys=False).strip()
    return lines + ["```yaml", dump, "```", ""]


def method_values(details: dict, split: str) -> dict[str, dict[str, float]]:
    """Table 5's values on `split` (val or test): method's title -> metric -> value."""
    return {d["title"]: {k: d[f"{split}_{k}"] for k in METRICS} for d in details.values()}


# The report's comparisons: a method against others, where every one of them was evaluated.
COMPARISONS = [
    ("optimized", ["unoptimized", "dr"]),
    ("hybrid", ["optimized", "dr", "ridge", "ridge_structured"]),
    ("graybox", ["hybrid", "dr", "ridge_structured"]),
]


def table5_sections(details: dict, split: SplitName, floor: float | None) -> list[str]:
    """Table 5 on the validation split (beside the paper's) and on the test split, each with
    the paper's improvement sentence and the hybrid's."""
    lines = []
    for part, title in [("val", "validation split (as the paper)"), ("test", split.title)]:
        values = method_values(details, part)
        paper = PAPER_TABLE5 if part == "val" else None
        lines += [f"## Table 5. Error comparison of different methods: {title}", ""]
        lines += [method_table(values, paper, floor), ""]
        for method, others in COMPARISONS:
            if {method, *others} <= set(details):
                title, against = details[method]["title"], [details[o]["title"] for o in others]
                lines += [improvement_sentence(values, title, against), ""]
    return lines


def fit_method(instruments: int) -> str:
    if not instruments:
        return "ridge least squares"
    return f"ridge instrumental variables (the terms {instruments} windows earlier as instruments)"


def refined_note(epochs: int) -> str:
    if not epochs:
        return ""
    return (
        f" Then the coefficients of graybox.refine_dofs were refined on the model's own rollouts "
        f"({epochs} epochs; docs/graybox.md); their standard errors are the closed-form fit's."
    )


def observer_note(gains: list[float]) -> str:
    if gains == [1.0, 1.0]:
        return " Its rollouts start from the recorded state (the observer's gains 1 won on val)."
    return (
        " Its rollouts start from an observer's estimate of the current state along the window "
        f"(docs/graybox.md; gains {gains[0]:g} for roll and pitch, {gains[1]:g} for u..r, chosen "
        "on the validation rollouts)."
    )


def graybox_section(
    graybox: dict,
    coefficients: pd.DataFrame,
    replayed: pd.DataFrame | None,
    profile: str | list[str],
) -> list[str]:
    """The identified gray-box model: its actuator lags, its K, every coefficient (of the degrees
    of freedom the log records, `profile`), and beside the simulator's own values where a term
    maps one to one; then the optimizers replayed on its exhaustive table of candidates
    (`replayed`: grayboxgrid.replay_candidates)."""
    recorded = declared(profile)
    dofs = zip(("u", "v", "w", "p", "q", "r"), graybox["sum_steps"], strict=True)
    sums = ", ".join(f"{d} {k}" for d, k in dofs if d in recorded)
    kept = (
        f"for {graybox['candidates']} candidates of actuator lags and steps summed over; kept on "
        f"the validation rollouts: propeller {graybox['propeller_lag_s']:g} s, fins "
        f"{graybox['fin_lag_s']:g} s"
        if replayed is not None
        else f"chosen among {graybox['candidates']} candidates of terms, penalty, intercepts "
        'and K on whole held-out runs ("Whole runs as zigzags")'
    )
    lines = ["## The gray-box model's coefficients", ""]
    lines += [
        f"{graybox['terms']} terms of the equations of motion (docs/graybox.md), fitted by "
        f"{fit_method(graybox.get('instruments', 0))} ({graybox['fit_seconds']:.2f} s a fit), "
        "each step "
        f"{graybox.get('integration', 'euler')}, {kept}, "
        f"K = {sums}.{refined_note(graybox.get('refine_epochs', 0))}"
        f"{observer_note(graybox.get('observer_gains', [1.0, 1.0]))} Each value is the change "
        "of the degree of freedom over one step per unit of the term (SI units, n in rev/s), "
        "with its standard error in brackets.",
        "",
    ]
    lines += [coefficient_table(coefficients, recorded), ""]
    if "implied" in coefficients:
        lines += [
            "Beside the values the simulated vehicle's own equations of motion imply "
            "(docs/vehicle.md: dt M^-1 times the force per unit of the term), for the terms "
            "that map one to one:",
            "",
            implied_table(coefficients),
            "",
        ]
    if replayed is None:  # chosen on whole runs: the section "Whole runs as zigzags"
        return lines
    lines += ["### Optimizers replayed on the gray-box's candidates", ""]
    lines += [
        "Every configuration of `search.space.graybox` is fitted and scored in this run "
        '(reports/train_graybox/candidates.csv), so the optimizers of "Is the search worth '
        'it?" can be replayed on it: each is told the val position error of the configurations '
        "it asks for; regret is 0 for the best configuration and 1 for the grid's median, and "
        "top-1 % is the best configuration itself. A fit is deterministic, so the repeats differ "
        "only in the optimizers' own draws.",
        "",
        markdown(replayed.round(3)),
        "",
    ]
    return lines


def table6_section(details: dict, cfg: Prepare) -> list[str]:
    """Table 6, for a field log: the proposed method and DR on validation, beside the paper's."""
    val = method_values({m: details[m] for m in ("optimized", "dr", "hybrid")}, "val")
    titles = ["Proposed method", "DR", details["hybrid"]["title"]]  # the paper's names
    values = dict(zip(titles, val.values(), strict=True))
    lines = ["## Table 6. Error comparison on the field log (validation)", ""]
    lines += [field_label(cfg), ""]
    lines += [method_table(values, PAPER_TABLE6), "", PAPER_TABLE6_NOTE, ""]
    return lines + [improvement_sentence(values, "Proposed method", ["DR"]), ""]


def accuracy_sections(details: dict, multistep: pd.DataFrame, split: str) -> list[str]:
    """The per-group and multi-step sections on the test split, named `split`, against the
    recorded states and, for a simulated log, against the truth."""
    truth = "test_truth_mse" in next(iter(details.values()))
    lines = [f"## One-step MSE per state group ({split})", "", GROUPS_NOTE, ""]
    lines += ["Against the recorded states:", "", group_table(details, "test"), ""]
    if truth:
        lines += ["Against the truth:", "", group_table(details, "test", "_truth"), ""]
    lines += [f"## Multi-step error ({split})", "", "Against the recorded states:", ""]
    lines += [multistep_table(multistep, "test"), ""]
    if truth:
        lines += ["Against the truth:", "", multistep_table(multistep, "test", "truth"), ""]
    if "limit" in set(multistep["method"]):
        horizons = tuple(h for h in sorted(set(multistep["horizon"])) if h >= 10)
        lines += [
            "`limit` is the simulator's own vehicle model started from the recorded state, with "
            "the actuators from the recorded commands through its own lags: the error of the true "
            "dynamics from the same noisy start (a method that estimates its start from the "
            "window, the gray-box's observer or a network, can end below it). Each method's "
            "position error against the truth, as a multiple of it:",
            "",
            limit_table(multistep, "test", horizons),
            "",
        ]
    return lines


def monitor_section(cfg: Monitor, metrics: dict) -> list[str]:
    """The report's Monitoring section: what was checked and its figures, or why nothing was."""
    lines = ["## Monitoring: online accuracy check and re-identification", ""]
    if "nothing_checked" in metrics:
        return [*lines, f"The monitor checked nothing: {metrics['nothing_checked']}.", ""]
    lines += [monitor_intro(cfg), "", monitor_table(metrics), ""]
    return [*lines, "![monitor](figures/monitor.png)", ""]


HPO_FILES = ("spread.csv", "summary.csv", "repeats.csv")  # what replay.py writes and this reads


def load_hpo(folder: str | Path) -> dict[str, pd.DataFrame] | None:
    """The replay's spread, summary and repeats (benchmarks/hpo/), or None without one of them."""
    paths = {name.removesuffix(".csv"): Path(folder) / name for name in HPO_FILES}
    if not all(path.exists() for path in paths.values()):
        return None
    return {name: pd.read_csv(path) for name, path in paths.items()}


def search_worth_section(hpo: dict[str, pd.DataFrame] | None, run: SearchRun) -> list[str]:
    """ "Is the search worth it?": this run's gain over the baseline, then the replay of the
    optimizers on the exhaustive table (benchmarks/hpo/), its seed spread, the ranks of this
    run's winner and baseline there (only where the run's data is the table's) and the
    bootstrapped differences. Without the replay's files, how to make them."""
    data = "the field log" if run.field else "the simulated AUV"
    lines = ["## Is the search worth it?", ""]
    if run.family == "lstm":
        lines += [
            f"In this run ({data}) the search's winner {run.winner} has "
            f"{f'a val MSE {change(run.gain)} than' if run.gain else 'the same val MSE as'} the "
            f"unoptimised baseline {run.baseline}'s "
            f"({fmt(run.baseline_mse)} to {fmt(run.search_mse)}).",
            "",
        ]
    else:
        lines += [
            f"In this run ({data}) the search was over the {run.family}'s grid "
            f"(`search.family: {run.family}`); its winner {run.winner} scores "
            f"{fmt(run.score)} on `search.objective: {run.objective}`. The gray-box's own "
            "replay is in its section; the LSTM's table below is the paper's family, and this "
            "run's configurations are not looked up in it.",
            "",
        ]
    if hpo is None:
        return lines + [
            f"The exhaustive table's replay is not there ({', '.join(HPO_FILES)} in "
            "benchmarks/hpo/): `dvc repro benchmarks/hpo/dvc.yaml`, then `python "
            'benchmarks/hpo/replay.py` (README, "Is the search worth it?").',
            "",
        ]
    spread = hpo["spread"].set_index(HPO_KEYS)
    where = "the simulated AUV's exhaustive table" if run.field else "the exhaustive table"
    lines += [f"### Optimizers replayed on {where}", ""]
    if run.field:
        lines += [
            "This part rests on other data than this run's: the table was built on the "
            "simulated AUV (`prepare.source: simulated`), so it compares the optimizers on that "
            "landscape, and this run's winner and baseline are not looked up in it.",
            "",
        ]
    lines += [
        f"The exhaustive table `benchmarks/hpo/table.csv`: {len(spread)} configurations x "
        f"{int(spread['count'].max())} seeds at the `train` settings "
        "(`dvc repro benchmarks/hpo/dvc.yaml`), and its replay (`python "
        "benchmarks/hpo/replay.py`): each optimizer sees one seed's val MSE per configuration, "
        "regret is on the seed mean, 0 for the best configuration and 1 for the grid's median.",
        "",
        markdown(hpo["summary"].round(3)),
        "",
        "![regret curves](../benchmarks/hpo/regret.png)",
        "",
        f"- Seed-to-seed spread of the val MSE (std / mean), median over configurations: "
        f"{(spread['std'] / spread['mean']).median():.1%}.",
    ]
    if run.in_table:
        lines += rank_lines(spread, run)
    differences = hpo_differences(hpo["repeats"], spread, run)
    lines += ["", differences_note(hpo["repeats"]), "", differences_table(differences), ""]
    return lines + [search_reading(spread, differences, run), ""]


def hpo_differences(repeats: pd.DataFrame, spread: pd.DataFrame, run: SearchRun) -> pd.DataFrame:
    """The improved agent's median regret minus random search's, TPE's and (where the run's
    data is the table's) the baseline configuration's regret, with bootstrap intervals."""
    missing = sorted({AGENT, *RIVALS.values()} - set(repeats["optimizer"]))
    if missing:
        raise AuvidError(
            f"benchmarks/hpo/repeats.csv: no rows of the optimizer {', '.join(missing)}; "
            "rerun `python benchmarks/hpo/replay.py`"
        )
    others: dict[str, str | float] = dict(RIVALS)
    if run.in_table and run.baseline in spread.index:
        regret = regrets(spread["mean"].to_numpy())[spread.index.get_loc(run.baseline)]
        others[f"the baseline {run.baseline}"] = float(regret)
    return median_differences(repeats, AGENT, others)
