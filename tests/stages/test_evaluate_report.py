"""evaluate, compare and report on tiny inputs: every output, the tables in the paper's format
with percentages that follow from the table, every figure, and Table 6 for a field log."""

import itertools
import json
import re

import numpy as np
import pandas as pd
import pytest
import stage_scripts
from helpers import snapshot, write_params
from stage_scripts import STAGE_ARGS, compare, monitor, prepare, report, window

from auvid.errors import AuvidError, run_stage
from auvid.hpo.hpobench import median_differences
from auvid.params import load_params
from auvid.report import reading as rp
from auvid.report import sections, splits
from auvid.report.figures import STATE_FIGURES
from auvid.report.reading import reduction

FIGURES = {
    "fig07_baseline_loss.png",
    "fig08_stage_losses.png",
    "fig09_stage_errors.png",
    "fig10_position.png",
    "fig11_linear_velocity.png",
    "fig12_angular_velocity.png",
    "fig13_attitude.png",
    "multistep.png",
    "open_loop.png",
    "whole_run.png",
    "monitor.png",
}


def table_after(text: str, heading: str) -> pd.DataFrame:
    """The Markdown table that follows a heading, as strings."""
    rows = []
    for line in text.split(heading, 1)[1].splitlines()[1:]:
        if line.startswith("|"):
            rows.append(line)
        elif rows:
            break
    cells = [[c.strip() for c in row.strip("|").split("|")] for row in rows]
    return pd.DataFrame(cells[2:], columns=cells[0])


def test_evaluate_and_compare_score_the_same_targets(reported):
    metrics = json.loads((reported / "reports/evaluate/metrics.json").read_text())
    methods = {"unoptimized", "optimized", "hybrid", "graybox", "ridge", "ridge_structured"}
    assert set(metrics) == methods
    assert set(metrics["optimized"]) == {
        "val_mse_x1e6",
        "test_mse_x1e6",
        "test_position_error_m_h20",
    }
    baseline = json.loads((reported / "reports/train_baseline/details.json").read_text())
    unoptimized = metrics["unoptimized"]["val_mse_x1e6"] / 1e6
    assert unoptimized == pytest.approx(baseline["val_mse"], rel=1e-5)
    multi = pd.concat(
        [pd.read_csv(reported / f"reports/{s}/multistep.csv") for s in ("evaluate", "compare")]
    )
    assert set(multi["method"]) == methods | {"dr", "limit"}  # the limit: a simulated log
    assert set(multi["target"]) == {"recorded", "truth"}
    assert multi.groupby(["split"])["starts"].nunique().eq(1).all()  # same start points
    details = json.loads((reported / "reports/evaluate/details.json").read_text())
    assert {"test_truth_mse", "test_truth_mse_position"} <= set(details["hybrid"])
    paths = pd.read_csv(reported / "reports/evaluate/trajectories.csv")
    assert {"truth", "optimized", "hybrid", "limit"} <= set(paths["method"])
    series = pd.read_csv(reported / "reports/evaluate/series.csv")
    assert {"x_true", "x_unoptimized", "r_optimized"} <= set(series.columns)
    dr = pd.read_csv(reported / "reports/compare/series.csv")
    assert list(dr["t"]) == list(series["t"])


def test_a_field_log_with_a_reference_is_scored_against_it_without_the_limit(reported):
    """prepare.test_truth gives a field log's test states a reference: the scores are also
    taken against it; the simulator's own model is no limit of another vehicle's log."""
    field = {"prepare.source": "data/raw/ident_faulty.csv"}
    field |= {"prepare.test_source": "data/raw/test_recorded.csv"}
    write_params(
        reported / "params.yaml", **field, **{"prepare.test_truth": "data/raw/test_truth.csv"}
    )
    for name in ("prepare", "window", "evaluate"):
        assert run_stage(getattr(stage_scripts, name).main, *STAGE_ARGS[name]) == 0, name
    multi = pd.read_csv(reported / "reports/evaluate/multistep.csv")
    assert set(multi["target"]) == {"recorded", "truth"} and "limit" not in set(multi["method"])
    details = json.loads((reported / "reports/evaluate/details.json").read_text())
    assert "test_truth_mse" in details["graybox"] and "val_truth_mse" not in details["graybox"]


def test_report_renders_the_paper_tables_and_every_figure(reported):
    text = (reported / "reports/REPORT.md").read_text()
    assert {p.name for p in (reported / "reports/figures").glob("*.png")} == FIGURES
    assert len(STATE_FIGURES) == 4
    for name in FIGURES:
        assert f"figures/{name}" in text

    t4 = table_after(text, "## Table 4.")
    assert list(t4.columns[:5]) == [
        "Episode",
        "Hyperparameter Combination",
        "Mean Absolute Error",
        "Mean Squared Error",
        "Root Mean Square Error",
    ]
    assert len(t4) == 5 and t4["Paper: Combination"].iloc[0] == "(50, 50, 8, 10)"
    assert t4["Episode"].iloc[0] == "1"

    t5 = table_after(text, "## Table 5. Error comparison of different methods: validation")
    assert list(t5["Method"][:3]) == ["DR", "Unoptimized", "Optimized method"]  # baseline first
    assert "Hybrid (physics-structured)" in list(t5["Method"]) and "MSE / noise floor" in t5
    assert "Against the truth:" in text
    assert list(t5.columns[1:4]) == ["MAE", "MSE", "RMSE"] and "Paper: MSE" in t5.columns
    values = t5.set_index("Method")[["MAE", "MSE", "RMSE"]].astype(float)
    sentence = text.split("## Table 5. Error comparison of different methods: validation", 1)[1]
    found = re.search(
        r"MAE \((.+?)%, (.+?)%\), MSE \((.+?)%, (.+?)%\), and RMSE \((.+?)%, (.+?)%\)", sentence
    )
    for k, metric in enumerate(["MAE", "MSE", "RMSE"]):
        for j, other in enumerate(["Unoptimized", "DR"]):
            expected = reduction(values.loc["Optimized method", metric], values.loc[other, metric])
            assert float(found.group(2 * k + j + 1)) == pytest.approx(expected, abs=0.01)
    assert "## Table 6" not in text and "independent test trajectory" in text
    assert "## Multi-step error (test trajectory)" in text and "held-out" not in text
    assert "seed 2022" in text


def run_after_window() -> None:
    after = list(STAGE_ARGS)[list(STAGE_ARGS).index("window") + 1 :]
    for name in after:
        assert run_stage(getattr(stage_scripts, name).main, *STAGE_ARGS[name]) == 0, name


def test_a_field_log_gets_table_6_labelled_synthetic(built, mlflow_store):
    write_params(built / "params.yaml", **{"prepare.source": "data/raw/ident_faulty.csv"})
    assert run_stage(prepare.main, "data/raw", "data/prepared", "reports/prepare/metrics.json") == 0
    assert run_stage(window.main, "data/prepared", "data/windows") == 0
    hpo = built / "benchmarks/hpo"  # a replay of the simulated AUV's table, beside the field log
    hpo.mkdir(parents=True)
    for name, frame in hpo_outputs(0.0).items():
        frame.reset_index().to_csv(hpo / f"{name}.csv", index=False)
    run_after_window()
    text = (built / "reports/REPORT.md").read_text()
    t6 = table_after(text, "## Table 6.")
    assert list(t6["Method"]) == ["Proposed method", "DR", "Hybrid (physics-structured)"]
    assert "Paper: MSE" in t6.columns and "synthetic, not a sea trial" in text
    assert "Against the truth:" not in text  # a field log has none

    # the test split is the log's tail, not an independent trajectory
    assert "independent" not in text and "(test trajectory)" not in text
    assert "## Table 5. Error comparison of different methods: last 20% of the " in text
    assert "## Multi-step error (held-out tail of the log)" in text
    # the table is another vehicle's data: headed so, and this run's configurations not looked up
    worth = text.split("## Is the search worth it?", 1)[1].split("\n## ", 1)[0]
    mine, table = worth.split("### Optimizers replayed on the simulated AUV's exhaustive table")
    assert "In this run (the field log)" in mine and "rests on other data" in table
    assert "rank" not in worth and "the baseline (16, 16" not in table
    assert "on the simulated AUV's table it does not hold against random search" in worth
    # the simulated changed log is another vehicle's: the monitor says so and checks nothing
    details = json.loads((built / "reports/monitor/details.json").read_text())
    assert details["checks"] == 0 and "another vehicle's" in details["nothing_checked"]
    assert pd.read_csv(built / "reports/monitor/checks.csv").empty
    assert "The monitor checked nothing: the model is of data/raw/ident_faulty.csv" in text


def test_a_horizon_longer_than_the_test_log_is_a_clear_error(reported, capsys):
    write_params(reported / "params.yaml", **{"common.horizons": [1, 500]})
    args = ("data/windows", "data/prepared", "reports/compare")
    assert run_stage(compare.main, *args) == 1
    assert "common.horizons" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("stage", "change", "key"),
    [
        ("compare", {"common.horizons": [10, 10]}, "common.horizons"),
        ("report", {"report.stretch_s": [500.0, 600.0]}, "report.stretch_s"),
    ],
)
def test_bad_evaluate_and_report_params_are_clear_errors(reported, capsys, stage, change, key):
    write_params(reported / "params.yaml", **change)
    main, args = {
        "compare": (compare.main, ("data/windows", "data/prepared", "reports/compare")),
        "report": (report.main, STAGE_ARGS["report"]),
    }[stage]
    assert run_stage(main, *args) == 1
    assert key in capsys.readouterr().err


def test_monitor_writes_its_checks_and_a_nested_run_per_reidentification(reported):
    from mlflow import MlflowClient

    from auvid.tracking import experiment_id, tracking_uri

    metrics = json.loads((reported / "reports/monitor/details.json").read_text())
    checks = pd.read_csv(reported / "reports/monitor/checks.csv")
    assert metrics["checks"] == len(checks) > 0 and metrics["change_at_s"] == 45.0
    assert {"false_alarms", "detection_delay_s", "alarms"} <= set(metrics)
    assert (reported / "models/reidentified.pt").is_file()
    client = MlflowClient(tracking_uri())
    runs = client.search_runs([experiment_id()], "tags.stage = 'monitor'")
    (parent,) = runs
    children = client.search_runs(
        [experiment_id()], f"tags.mlflow.parentRunId = '{parent.info.run_id}'"
    )
    assert len(children) == metrics["reidentifications"]
    assert "## Monitoring" in (reported / "reports/REPORT.md").read_text()


def test_the_monitor_checks_and_refits_the_graybox(reported):
    from auvid.models.checkpoint import load_checkpoint

    write_params(reported / "params.yaml", **{"monitor.model": "graybox", "monitor.sigma": 1.1})
    assert run_stage(monitor.main, *STAGE_ARGS["monitor"]) == 0
    metrics = json.loads((reported / "reports/monitor/details.json").read_text())
    assert metrics["checks"] > 0 and metrics["reidentifications"] > 0
    network, family = load_checkpoint(reported / "models/reidentified.pt", "graybox")
    _, identified = load_checkpoint(reported / "models/graybox.pt", "graybox")
    assert network is None
    assert metrics["swaps"] == 0 or not np.array_equal(family.coefficients, identified.coefficients)


def test_a_bad_monitor_log_is_the_error_prepare_gives(reported, capsys):
    bad = reported / "data/external/bad.csv"
    bad.parent.mkdir(parents=True, exist_ok=True)
    raw = pd.read_csv(reported / "data/raw/changed_recorded.csv").drop(columns="psi")
    raw.to_csv(bad, index=False)
    write_params(reported / "params.yaml", **{"prepare.source": "data/external/bad.csv"})
    assert run_stage(prepare.main, *STAGE_ARGS["prepare"]) == 1
    expected = capsys.readouterr().err
    write_params(reported / "params.yaml", **{"monitor.source": "data/external/bad.csv"})
    before = snapshot(reported / "reports/monitor", reported / "models")
    assert run_stage(monitor.main, *STAGE_ARGS["monitor"]) == 1
    assert capsys.readouterr().err == expected and "psi" in expected
    assert snapshot(reported / "reports/monitor", reported / "models") == before


def test_a_monitor_window_longer_than_the_log_is_a_clear_error(reported, capsys):
    write_params(reported / "params.yaml", **{"monitor.window_s": 500.0})
    assert run_stage(monitor.main, *STAGE_ARGS["monitor"]) == 1
    assert "monitor.window_s = 500.0 s" in capsys.readouterr().err


# -- "Is the search worth it?" on synthetic replays, and the names of the test split ---------
SPACE = {"n_n1": [8, 16], "n_n2": [8, 16], "batch_size": [32, 64], "time_step": [5, 10]}
WINNER, BASELINE = (8, 8, 32, 5), (16, 16, 32, 10)  # the tiny params' baseline


def hpo_outputs(agent_shift: float, baseline_best: bool = False) -> dict[str, pd.DataFrame]:
    """What replay.py writes, made up: random search and TPE of 100 repeats whose regrets share
    each repeat's luck, the improved agent's shifted by `agent_shift`; the winner is the best
    configuration (or, `baseline_best`, the baseline)."""
    configs = list(itertools.product(*SPACE.values()))
    mean = 1e-5 * (1 + np.arange(len(configs)) / len(configs))
    if baseline_best:  # swap the best and the baseline, whose regret becomes 0
        at = configs.index(BASELINE)
        mean[[0, at]] = mean[[at, 0]]
    spread = pd.DataFrame(configs, columns=list(SPACE)).assign(mean=mean, std=0.05 * mean)
    spread = spread.assign(min=0.9 * mean, max=1.1 * mean, count=3, rank=0)
    spread["rank"] = spread["mean"].rank(method="min").astype(int)
    rng = np.random.default_rng(0)
    luck, rows = rng.random(100) * 0.5, []
    for name, shift in [(rp.AGENT, agent_shift), ("random search", 0), ("TPE (Optuna)", 0)]:
        for t in (10, 25):
            regret = np.clip(luck + rng.normal(0, 0.02, 100) + shift, 0, None)
            rows += [(name, r, t, v) for r, v in enumerate(regret)]
    repeats = pd.DataFrame(rows, columns=["optimizer", "repeat", "trainings", "regret"])
    summary = repeats.pivot_table(index="optimizer", columns="trainings", values="regret")
    summary.columns = [f"median regret @{t}" for t in summary.columns]
    return {"spread": spread, "summary": summary, "repeats": repeats}


def worth(hpo: dict, search_mse: float, field: bool = False) -> str:
    hpo = {name: frame.reset_index() for name, frame in hpo.items()}
    run = rp.SearchRun(WINNER, BASELINE, 1e-5, search_mse, field)
    return "\n".join(sections.search_worth_section(hpo, run))


def test_the_reading_says_when_the_search_loses_to_the_baseline():
    text = worth(hpo_outputs(0.0, baseline_best=True), search_mse=1.2e-5)
    assert "has a val MSE 20.0% higher than the unoptimised baseline (16, 16, 32, 10)'s" in text
    assert (
        "claim that its Q-learning finds better hyperparameters does not hold against the "
        "unoptimised baseline (val MSE 20.0% higher in this run, " in text
    )
    assert "higher on the table's seed means)" in text
    assert (
        "Against the baseline (16, 16, 32, 10), the improved Q-learning agent's median "
        "regret is higher at every budget shown" in text
    )  # the baseline is the grid's best
    assert "- The baseline (16, 16, 32, 10): rank 1 of 16" in text
    assert "holds against" not in text


def test_the_reading_says_within_the_noise_where_the_agent_ties_random_search():
    text = worth(hpo_outputs(0.0), search_mse=0.9e-5)
    table = table_after(text, '"within the noise" where the interval covers zero.')
    rivals = table[table["Q-learning minus"].isin(["random search", "TPE"])]
    assert len(rivals) == 4 and set(rivals["reading"]) == {"within the noise"}
    for interval in rivals["95 % interval"]:
        low, high = (float(v) for v in interval.strip("[]").split(","))
        assert low <= 0 <= high
    assert "holds against the unoptimised baseline (val MSE 10.0% lower in this run" in text
    assert (
        "on the table it does not hold against random search or TPE (within the noise at "
        "every budget shown)" in text
    )
    assert (
        "Against random search and TPE, the improved Q-learning agent's median regret is "
        "within the noise at every budget shown." in text
    )


def test_the_reading_says_by_how_much_the_agent_wins():
    hpo = hpo_outputs(-0.2)
    text = worth(hpo, search_mse=0.9e-5)
    assert "on the table it holds against random search and TPE." in text
    others = {"random search": "random search", "TPE": "TPE (Optuna)"}
    differences = median_differences(hpo["repeats"], rp.AGENT, others)
    for versus, rows in differences.groupby("versus"):
        assert (rows["high"] < 0).all()
        size = rows["difference"].abs()
        assert (
            f"Against {versus}, the improved Q-learning agent's median regret is lower at every "
            f"budget shown, by {size.min():.3f} to {size.max():.3f}." in text
        )
    assert "within the noise" not in text.split("Reading:")[1]


def test_without_the_replay_the_section_says_how_to_make_it():
    run = rp.SearchRun(WINNER, BASELINE, 1e-5, 0.9e-5, False)
    text = "\n".join(sections.search_worth_section(None, run))
    assert "python benchmarks/hpo/replay.py" in text and "10.0% lower" in text


@pytest.mark.parametrize(
    ("changes", "metrics", "kind", "words"),
    [
        ({}, {}, "independent", "independent test trajectory"),
        ({}, {"test_split": "independent"}, "independent", "independent test trajectory"),
        (
            {"prepare.source": "data/external/a.csv", "prepare.test_source": "data/external/b.csv"},
            {},
            "second_log",
            "second log `data/external/b.csv`",
        ),
        ({"prepare.source": "data/external/a.csv"}, {}, "tail", "last 20% of the identification"),
        ({}, {"test_split": "tail"}, "tail", "last 20% of the identification"),  # the key wins
    ],
)
def test_the_test_split_is_named_as_prepare_made_it(tmp_path, changes, metrics, kind, words):
    params = load_params(write_params(tmp_path / "params.yaml", **changes))
    name = splits.split_name(params, metrics, "reports/prepare/metrics.json")
    assert name.kind == kind and words in name.title


def test_an_unknown_test_split_is_a_clear_error(tmp_path):
    params = load_params(write_params(tmp_path / "params.yaml"))
    with pytest.raises(AuvidError, match=r"reports/prepare/metrics.json: test_split 'future'"):
        splits.split_name(params, {"test_split": "future"}, "reports/prepare/metrics.json")
