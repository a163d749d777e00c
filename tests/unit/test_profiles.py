"""Declared channels (`prepare.profile`): a log records only some of the 12 states and 3
commands; the others are read as 0, and nothing is scored or trained on them."""

import numpy as np
import pandas as pd
import pytest
import torch
import yaml
from helpers import params_dict

from auvid.data.logformat import read_log
from auvid.data.profiles import PROFILES, declared, present_states
from auvid.errors import AuvidError
from auvid.evaluation.metrics import error_metrics, summarize
from auvid.models.network import IdentificationLSTM, LSTMConfig
from auvid.models.training import silence_unrecorded, train_epoch
from auvid.params import load_params
from auvid.physics.vehicle import STATE_NAMES

SURFACE = ["t", "x", "y", "psi", "u", "v", "r", "n", "delta_r"]


def surface_log(rows: int = 60) -> pd.DataFrame:
    t = 0.1 * np.arange(rows)
    psi = 0.02 * t
    u = np.full(rows, 1.2)
    return pd.DataFrame(
        {"t": t, "x": np.cumsum(u * np.cos(psi)) * 0.1, "y": np.cumsum(u * np.sin(psi)) * 0.1}
        | {"psi": psi, "u": u, "v": 0.0, "r": 0.02, "n": 600.0, "delta_r": 0.1}
    )


def test_a_surface_log_reads_its_channels_and_zeros_the_others(tmp_path):
    path = tmp_path / "ship.csv"
    surface_log().assign(z=5.0)[SURFACE + ["z"]].to_csv(path, index=False)
    table = read_log(path, channels=declared("surface"))
    assert list(table.columns[1:]) == list(PROFILES["auv6"])
    absent = [c for c in PROFILES["auv6"] if c not in PROFILES["surface"]]
    assert (table[absent] == 0).all().all()  # z is in the file but not declared: not read
    assert np.allclose(table["u"], 1.2)


def test_a_declared_channel_that_is_missing_names_it_and_the_profile(tmp_path):
    path = tmp_path / "ship.csv"
    surface_log().drop(columns="r").to_csv(path, index=False)
    with pytest.raises(AuvidError, match=r"column 'r' is missing.*prepare.profile"):
        read_log(path, channels=declared("surface"))
    with pytest.raises(AuvidError, match=r"column 'z' is missing.*prepare.profile \(surface"):
        read_log(path)  # every channel, the AUV's


@pytest.mark.parametrize(
    "profile, message",
    [
        ("boat", "'boat': use auv6 or surface"),
        (["x", "y", "psi", "u", "r", "rudder"], "'rudder' is not a channel"),
        (["x", "y", "psi", "u", "n"], "lacks one of p q r"),
        (["x", "psi", "u", "r", "n"], "lacks y"),
        (["x", "y", "psi", "u", "r", "n", "n"], "lists a channel twice"),
    ],
)
def test_a_bad_profile_is_refused_naming_the_key(tmp_path, profile, message):
    path = tmp_path / "params.yaml"
    path.write_text(yaml.safe_dump(params_dict(**{"prepare.profile": profile})))
    with pytest.raises(AuvidError, match=rf"prepare.profile = .*{message}"):
        declared(load_params(path).prepare.profile)


def test_an_explicit_list_is_read_in_the_log_formats_order():
    assert declared(["r", "x", "psi", "y", "u", "delta_r"]) == (
        "x",
        "y",
        "psi",
        "u",
        "r",
        "delta_r",
    )
    assert present_states("auv6").all() and present_states("surface").sum() == 6


def test_metrics_score_only_the_recorded_states():
    rng = np.random.default_rng(0)
    target, pred = rng.normal(size=(50, 12)), rng.normal(size=(50, 12))
    present = present_states("surface")
    out = summarize("val", pred, target, np.ones(12), present)
    kept = np.flatnonzero(present)
    assert out["val_mse"] == pytest.approx(np.mean((pred - target)[:, kept] ** 2))
    assert "val_rmse_z" not in out and "val_rmse_x" in out
    assert out["val_mse_position"] == pytest.approx(np.mean((pred - target)[:, :2] ** 2))
    assert out["val_mse_attitude"] == pytest.approx(np.mean((pred - target)[:, 5] ** 2))
    everything = summarize("val", pred, target, np.ones(12))
    assert everything["val_mse"] == error_metrics(pred, target)["mse"]
    assert {f"val_rmse_{s}" for s in STATE_NAMES} <= set(everything)


def test_an_unrecorded_state_is_predicted_as_exactly_zero_and_costs_no_training():
    rng = np.random.default_rng(1)
    x = torch.as_tensor(rng.normal(size=(64, 5, 12)), dtype=torch.float32)
    y = torch.as_tensor(rng.normal(size=(64, 12)), dtype=torch.float32)
    y[:, ~present_states("surface")] = 0.0
    torch.manual_seed(0)
    model = IdentificationLSTM(LSTMConfig(8, 8, 16, 5))
    silence_unrecorded(model, y.numpy())
    optimiser = torch.optim.Adam(model.parameters(), lr=0.01)
    before = model(x).detach()
    for _ in range(3):
        train_epoch(model, optimiser, x, y, 16, torch.Generator().manual_seed(0))
    out = model(x).detach()
    assert (out[:, ~present_states("surface")] == 0).all()
    assert not torch.allclose(
        out[:, present_states("surface")], before[:, present_states("surface")]
    )
