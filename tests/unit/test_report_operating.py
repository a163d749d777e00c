"""The report's operating characteristic, from the detection benchmark's summary and choice."""

import json

import numpy as np
import pandas as pd
from helpers import params_dict

from auvid.params import Params
from auvid.report import operating
from auvid.report.figures import monitor_figure, operating_figure

SUMMARY = pd.DataFrame(
    {"threshold": [10.0, np.inf, 0.0, 0.1], "cusum 2": [5.0, 25.0, 0.0, 0.0]},
    index=pd.Index(
        [
            "thrust=0.8",
            "mass=1.1",
            *[f"false alarms per hour ({s})" for s in ("validation", "test")],
        ],
        name="change",
    ),
)
CHOICE = {
    "model": "hybrid",
    "rate_per_hour": 0.05,
    "test": "cusum",
    "cusum_reference": 2.0,
    "levels": {"threshold": 3.1, "cusum 2": 1.5},
    "hours": {"validation": 10.0, "test": 10.0},
    "change_at_s": 300.0,
    "seeds": {
        "validation": {"missions": [31], "changed": [1]},
        "test": {"missions": [11], "changed": [2022]},
    },
}


def test_the_section_tabulates_each_rule_at_its_level(tmp_path):
    SUMMARY.to_csv(tmp_path / "summary.csv")
    (tmp_path / "choice.json").write_text(json.dumps(CHOICE))
    lines = "\n".join(operating.section(operating.load(tmp_path)))
    assert "| threshold (sigma = 3.10) | cusum 2 (h = 1.50) |" in lines
    assert "| thrust x0.8 | 10 s | 5 s |" in lines and "| mass x1.1 | not seen | 25 s |" in lines
    assert "| false alarms per hour (test) | 0.10 | 0.00 |" in lines and "`cusum 2`" in lines
    operating_figure(tmp_path / "operating.png", operating.load(tmp_path)["summary"])
    assert (tmp_path / "operating.png").stat().st_size > 0


def test_without_the_benchmark_the_section_says_how_to_make_it(tmp_path):
    assert operating.load(tmp_path) is None
    assert "python benchmarks/monitor_detection.py" in "\n".join(operating.section(None))


def test_the_monitor_figure_draws_the_cusum_below_the_score(tmp_path):
    cfg = Params.model_validate(params_dict()).monitor.model_copy(update={"test": "cusum"})
    checks = pd.DataFrame({"t": [5.0, 10.0], "score": [1.0, 9.0], "statistic": [0.0, 1.1]})
    checks["score_never_retrained"] = checks["score"]
    events = pd.DataFrame({"t": [10.0], "event": ["swap"]})
    monitor_figure(tmp_path / "monitor.png", checks, events, cfg, change_at=7.0)
    assert (tmp_path / "monitor.png").stat().st_size > 0
