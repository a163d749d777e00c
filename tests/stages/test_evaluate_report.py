"""evaluate, compare and report on tiny inputs: every output, the tables in the paper's format
with percentages that follow from the table, every figure, and Table 6 for a field log."""

import json
import re

import pandas as pd
import pytest
import stage_scripts
from helpers import snapshot, write_params
from stage_scripts import STAGE_ARGS, compare, monitor, prepare, report, window

from auvid.errors import run_stage
from auvid.reporting import STATE_FIGURES, reduction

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
    "monitor.png",
}


def run_after_window(folder) -> None:
    after = list(STAGE_ARGS)[list(STAGE_ARGS).index("window") + 1 :]
    steps = [(getattr(stage_scripts, name).main, *STAGE_ARGS[name]) for name in after]
    for main, *args in steps:
        assert run_stage(main, *args) == 0, main.__module__


@pytest.fixture
def reported(built, mlflow_store):
    run_after_window(built)
    return built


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
    assert set(metrics) == {"unoptimized", "optimized", "hybrid", "ridge", "ridge_structured"}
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
    assert set(multi["method"]) == {
        "unoptimized",
        "optimized",
        "hybrid",
        "ridge",
        "ridge_structured",
        "dr",
    }
    assert set(multi["target"]) == {"recorded", "truth"}
    assert multi.groupby(["split"])["starts"].nunique().eq(1).all()  # same start points
    details = json.loads((reported / "reports/evaluate/details.json").read_text())
    assert {"test_truth_mse", "test_truth_mse_position"} <= set(details["hybrid"])
    paths = pd.read_csv(reported / "reports/evaluate/trajectories.csv")
    assert {"truth", "optimized", "hybrid"} <= set(paths["method"])
    series = pd.read_csv(reported / "reports/evaluate/series.csv")
    assert {"x_true", "x_unoptimized", "r_optimized"} <= set(series.columns)
    dr = pd.read_csv(reported / "reports/compare/series.csv")
    assert list(dr["t"]) == list(series["t"])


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
    assert list(t5["Method"][:3]) == ["Unoptimized", "DR", "Optimized method"]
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
    assert "seed 2022" in text


def test_a_field_log_gets_table_6_labelled_synthetic(built, mlflow_store):
    write_params(built / "params.yaml", **{"prepare.source": "data/raw/ident_faulty.csv"})
    assert run_stage(prepare.main, "data/raw", "data/prepared", "reports/prepare/metrics.json") == 0
    assert run_stage(window.main, "data/prepared", "data/windows") == 0
    run_after_window(built)
    text = (built / "reports/REPORT.md").read_text()
    t6 = table_after(text, "## Table 6.")
    assert list(t6["Method"]) == ["Proposed method", "DR", "Hybrid (physics-structured)"]
    assert "Paper: MSE" in t6.columns and "synthetic, not a sea trial" in text
    assert "Against the truth:" not in text  # a field log has none


def test_a_horizon_longer_than_the_test_log_is_a_clear_error(reported, capsys):
    write_params(reported / "params.yaml", **{"evaluate.horizons": [1, 500]})
    args = ("data/windows", "data/prepared", "reports/compare")
    assert run_stage(compare.main, *args) == 1
    assert "evaluate.horizons" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("stage", "change", "key"),
    [
        ("compare", {"evaluate.horizons": [10, 10]}, "evaluate.horizons"),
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
