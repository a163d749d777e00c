"""A family defined in this file only, named in evaluate.methods, is scored by the evaluate stage
and shown in the report's tables and figures: a new family needs its module and its entry in
params.yaml, and no other module names it."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from helpers import params_dict, write_params
from stage_scripts import STAGE_ARGS, evaluate, report

from auvid.data.windowing import TARGET_NAMES
from auvid.errors import run_stage
from auvid.models.base import Family
from auvid.models.deadreckoning import dr_change
from auvid.report import figures


class ConstantVelocity(Family):
    """Body velocities and rates held, the pose advanced by them: dead reckoning as a family."""

    name = "constant_velocity"
    n_features = 0  # nothing to train
    n_targets = 12

    @classmethod
    def fit(cls, train, scaler, dt, time_step) -> "ConstantVelocity":
        return cls(scaler, dt)

    def inputs(self, windows: np.ndarray) -> np.ndarray:
        return windows[:, -1:]

    def targets(self, windows: dict[str, np.ndarray]) -> np.ndarray:
        return windows["targets"]

    def regress(self, inputs: np.ndarray) -> np.ndarray:
        return np.zeros((len(inputs), self.n_targets))

    def changes(self, outputs: np.ndarray, states: np.ndarray) -> np.ndarray:
        return self.scaler.select(TARGET_NAMES).scale_change(dr_change(states, self.dt))


TOY = {"family": "constant_velocity", "checkpoint": None, "title": "Constant velocity"}
TOY["style"] = ["tab:pink", "-."]


def test_a_family_named_in_params_is_evaluated_and_reported(reported, monkeypatch):
    methods = params_dict()["evaluate"]["methods"] | {"constant_velocity": TOY}
    write_params(reported / "params.yaml", **{"evaluate.methods": methods})
    drawn: dict[str, set[str]] = {}  # figure -> the labels of its lines
    save = figures.save_figure

    def recording(path: Path, draw, size=(7.0, 4.0)) -> None:
        def draw_and_record(fig) -> None:
            draw(fig)
            drawn[Path(path).name] = {line.get_label() for a in fig.axes for line in a.lines}

        save(path, draw_and_record, size)

    monkeypatch.setattr(figures, "save_figure", recording)
    assert run_stage(evaluate.main, *STAGE_ARGS["evaluate"]) == 0
    assert run_stage(report.main, *STAGE_ARGS["report"]) == 0

    multistep = pd.read_csv(reported / "reports/evaluate/multistep.csv")
    dr = pd.read_csv(reported / "reports/compare/multistep.csv")
    toy = multistep[multistep["method"] == "constant_velocity"]
    # the toy is dead reckoning: scored from the same start points, it scores the same
    assert toy["m_h"].to_numpy() == pytest.approx(dr["m_h"].to_numpy(), rel=1e-9)
    text = (reported / "reports/REPORT.md").read_text()
    rows = [line for line in text.splitlines() if line.startswith("| Constant velocity |")]
    assert len(rows) >= 4  # Table 5 on val and test, the group tables (recorded, truth)
    assert " constant_velocity |" in text  # a column of the multi-step tables
    for figure in ("fig10_position.png", "multistep.png", "open_loop.png"):
        assert "constant_velocity" in drawn[figure], figure


def test_an_unknown_family_is_named_with_its_method(reported, capsys):
    bad = TOY | {"family": "constant_speed"}
    methods = params_dict()["evaluate"]["methods"] | {"toy": bad}
    write_params(reported / "params.yaml", **{"evaluate.methods": methods})
    assert run_stage(evaluate.main, *STAGE_ARGS["evaluate"]) != 0
    message = capsys.readouterr().err
    assert "evaluate.methods.toy" in message and "constant_speed" in message
