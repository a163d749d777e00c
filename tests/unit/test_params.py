"""params.yaml validation: every bad value names its key."""

import pytest
import yaml
from helpers import REPO, params_dict

from auvid.errors import AuvidError
from auvid.params import load_params


def load_with(tmp_path, **changes):
    path = tmp_path / "params.yaml"
    path.write_text(yaml.safe_dump(params_dict(**changes)))
    return load_params(path)


def test_the_repository_params_are_valid():
    params = load_params(REPO / "params.yaml")
    assert max(params.search.space.lstm.time_step) == params.window.length == 20
    assert params.simulate.ident_samples - params.window.length == 4990


@pytest.mark.parametrize(
    ("changes", "expected"),
    [
        ({"simulate.dt": "fast"}, "simulate.dt: Input should be a valid number"),
        ({"simulate.substeps": 2.5}, "simulate.substeps: Input should be a valid integer"),
        ({"simulate.dt": -0.1}, "simulate.dt: Input should be greater than 0"),
        ({"window.n_train": 0}, "window.n_train: must be a number of windows (at least 1)"),
        ({"window.n_train": 1.5}, "window.n_train: must be a number of windows"),
        ({"window.n_train": "all"}, "window.n_train: must be a number of windows"),
        ({"prepare.angle_unit": "grad"}, "prepare.angle_unit: Input should be 'rad' or 'deg'"),
        ({"simulate.excitation.rpm": [1500, 600]}, "simulate.excitation.rpm: must be [low, high]"),
        ({"search.space.lstm.time_step": []}, "space.lstm.time_step: List should have at least 1"),
        ({"search.space.lstm.time_step": [5, 25]}, "time_step reaches 25, longer than the windows"),
        ({"train_baseline.config": [8, 8, 8, 30]}, "train_baseline.config has time step 30"),
        ({"search.space.graybox.fin_lag_s": [0.1, 0.1]}, "fin_lag_s: lists a value twice"),
        ({"search.family": "hybrid"}, "search.family: Input should be 'lstm' or 'graybox'"),
        ({"search.family": "graybox"}, "hybrid.config = search takes the search's LSTM"),
        ({"common.horizons": [10, 5]}, "common.horizons: must be distinct and increasing"),
        ({"train.epochs": True}, "train.epochs: Input should be a valid integer"),
        ({"prepare.spike_treshold": 3}, "prepare.spike_treshold: unknown key"),
        ({"monitor.check_every_s": 0.25}, "monitor.check_every_s = 0.25 is not a multiple"),
        ({"monitor.sigma": 0.5}, "monitor.sigma: Input should be greater than 1"),
        ({"monitor.drift_s": 30.0}, "monitor: drift_s = 30.0 must be shorter than window_s"),
        ({"monitor.holdout_s": 50.0}, "monitor: holdout_s = 50.0 must be shorter than min_data"),
        ({"monitor.max_data_s": 20.0}, "monitor: max_data_s = 20.0 must be at least min_data_s"),
        ({"monitor.model": "optimized"}, "monitor: epochs = 0 leaves the paper's LSTM"),
        ({"monitor.model": "graybox", "monitor.ridge_alpha": None}, "graybox is re-identified"),
        ({"monitor.source": "/tmp/log.csv"}, "monitor.source: /tmp/log.csv is outside data/ext"),
        ({"graybox.hull_m": [1.1, -1.1]}, "graybox.hull_m: must be [aft, fore]"),
        ({"graybox.library": "mmg"}, "graybox.terms: coriolis is not one of the mmg library's"),
        (
            {"graybox.library": "mmg", "graybox.terms": ["linear", "cubic"]},
            "graybox.refine_dofs: p is not one of the mmg library's (u, v, r)",
        ),
        ({"simulate.change.at_s": 900.0}, "change.at_s = 900.0 s is not inside the changed log"),
        ({"monitor.model": "ridge"}, "monitor.model = ridge: name a trained method:"),
        ({"evaluate.methods": {}}, "evaluate.methods: Dictionary should have at least 1 item"),
        ({"prepare.source": "runs"}, "prepare.runs: no run has the role ident, test"),
        (
            {"prepare.runs": [{"path": "data/external/a.csv", "role": "ident"}]},
            "prepare.runs is read with prepare.source: runs only",
        ),
        ({"prepare.runs": [{"path": "a.csv", "role": "ident"}]}, "a.csv is outside data/external"),
        ({"prepare.format": "dat"}, "prepare.format: Input should be 'csv' or 'hsva'"),
        (
            {"evaluate.methods.ridge.family": None},
            "evaluate.methods.ridge: give its checkpoint, or the family that evaluate fits",
        ),
        ({"evaluate.methods.hybrid.style": ["red"]}, "hybrid.style: List should have at least 2"),
    ],
)
def test_bad_values_name_the_key(tmp_path, changes, expected):
    with pytest.raises(AuvidError) as error:
        load_with(tmp_path, **changes)
    assert str(error.value).startswith(str(tmp_path / "params.yaml"))
    assert expected in str(error.value)


def test_a_missing_key_is_named(tmp_path):
    params = params_dict()
    del params["prepare"]["max_gap_s"]
    path = tmp_path / "params.yaml"
    path.write_text(yaml.safe_dump(params))
    with pytest.raises(AuvidError, match="prepare.max_gap_s: Field required"):
        load_params(path)


def test_invalid_yaml_is_reported(tmp_path):
    path = tmp_path / "params.yaml"
    path.write_text("seed: [1\n")
    with pytest.raises(AuvidError, match="not valid YAML"):
        load_params(path)
