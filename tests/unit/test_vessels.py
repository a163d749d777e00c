"""A ship's runs: its log read as the HSVA trial, its params, the gray-box's fit, the zigzag
marks, the yaw balances."""

import numpy as np
import pandas as pd
import pytest
import yaml
from helpers import REPO

from auvid.data.hsva import check_angle, read_hsva
from auvid.data.logformat import read_log
from auvid.data.profiles import declared
from auvid.data.runs import Trial, trial_scaler, trial_windows
from auvid.errors import AuvidError
from auvid.evaluation.trialfolds import fit_graybox
from auvid.evaluation.yawbalance import balanced_scores, predicted, yaw_balance, yaw_shifted
from auvid.evaluation.zigzag import (
    UNIT,
    Helm,
    Trained,
    ZigzagRule,
    replay,
    reversals,
    trial_scores,
    zigzag_marks,
)
from auvid.models.checkpoint import load_checkpoint, save_checkpoint
from auvid.models.graybox import GrayboxFamily
from auvid.models.hybrid import HybridFamily
from auvid.models.mmg import GROUPS, MMG
from auvid.models.network import LSTMConfig
from auvid.models.training import TrainSettings, train_model
from auvid.params import load_params
from auvid.schema import LIBRARY_GROUPS

DT = 0.05
RATES = [0, 1, 5]  # u, v, r among the gray-box's degrees of freedom
TRIAL = REPO / "data/external/kvlcc2_hsva/HSVA_CPMC_KVLCC2_Z_20_05.dat"


def zigzag_trial(seconds: float = 120.0, dt: float = 0.05) -> pd.DataFrame:
    """A measured-looking rudder: switched every 15 s, ramped over 1 s, to angles of 8-30 deg
    (so that every rudder term is excited on its own); constant n."""
    t = np.arange(0, seconds, dt)
    amplitude = np.radians([20, 12, 28, 16, 8, 24, 10, 30])[(t // 15).astype(int) % 8]
    square = np.where((t // 15) % 2 == 0, -1.0, 1.0) * amplitude * (t > 1)
    delta = np.clip(pd.Series(square).rolling(20, min_periods=1).mean(), -1, 1).to_numpy()
    zeros = np.zeros_like(t)
    return pd.DataFrame(
        {"t": t, "x": zeros, "y": zeros, "psi": zeros, "u": zeros + 1.1, "v": zeros, "r": zeros}
        | {"phi": zeros, "delta_r": delta, "n": zeros + 10.0}
    )


def ship_graybox(groups: list[str], rates: np.ndarray) -> Trained:
    """The gray-box family with the ship's library whose rates of u, v, r are `rates` (terms, 3)
    per unit of each term, no intercept (no network)."""
    coefficients = np.zeros((len(rates), 6))
    coefficients[:, RATES] = rates * DT
    zeros = np.zeros(6)
    return None, GrayboxFamily(
        UNIT, DT, groups, [0.0] * 3, coefficients, zeros, coefficients * 0, library="mmg"
    )


@pytest.mark.parametrize("sum_steps", [1, 5])
def test_the_graybox_recovers_a_model_inside_its_library_from_noise_free_trials(sum_steps):
    groups = list(GROUPS)
    rng = np.random.default_rng(0)
    n_terms = sum(len(GROUPS[g]) for g in groups)
    rates = rng.normal(0, 1e-3, (n_terms, 3))
    rates[:3] = np.diag([-0.05, -0.4, -0.3])  # damped surge, sway and yaw
    rates[3] = [-0.01, 0.03, -0.02]  # the rudder's force
    truth = ship_graybox(groups, rates)
    trials = []
    for seconds in (90.0, 120.0):
        table = zigzag_trial(seconds)
        simulated = replay(truth, Trial("z", "ident", table))
        trials.append(Trial("z", "ident", table.assign(**{c: simulated[c] for c in simulated})))
    fitted = fit_graybox(trials, "mmg", groups, 0.0, False, sum_steps)
    stored = GrayboxFamily.from_dict(fitted.to_dict(), UNIT)
    assert fitted.sum_steps == stored.sum_steps == [sum_steps] * 6 and stored.library == "mmg"
    # each coefficient times its term's spread: the cubic terms of small v, r are tiny, so their
    # coefficients are only as well determined as the rates they add
    inputs = fitted.inputs(trial_windows(trials, UNIT, 1)["inputs"])[:, -1]
    spread = MMG.terms(groups, inputs[:, :8], inputs[:, 8:]).std(axis=0)[:, None]
    # per second, as the truth's were given; to the windows' float32 precision
    rates = fitted.coefficients * spread / DT
    np.testing.assert_allclose(rates, truth[1].coefficients * spread / DT, atol=1e-7)
    np.testing.assert_allclose(fitted.intercept / DT, truth[1].intercept / DT, atol=1e-7)


def test_a_trial_scored_against_itself_has_no_error_and_the_measured_marks():
    table = read_hsva(TRIAL)
    scores = trial_scores(table, table[["t", "x", "y", "psi", "u", "v", "r"]])
    assert scores["heading_rmse_deg"] == 0 and scores["track_rmse_m"] == 0
    for i in (1, 2):
        assert scores[f"predicted_overshoot_{i}_deg"] == scores[f"measured_overshoot_{i}_deg"]
    assert 5 < scores["measured_overshoot_1_deg"] < 10  # a 20/5 zigzag of a tanker


def test_overshoots_and_switch_times_of_a_known_heading_trace():
    t = np.arange(0, 30, 0.5)
    ramps = [0, 1, 1.5, 5, 6, 15, 16]  # the rudder starts to move at 1 (execute), 5 and 15 s
    delta = np.radians(np.interp(t, ramps, [0, 0, -10, -10, 10, 10, -10]))
    heading = np.interp(t, [0, 1, 5, 8, 15, 18, 30], [0, 0, 5, 8, -5, -9, 0])
    assert list(t[reversals(delta)]) == [1.0, 5.0, 15.0]
    marks = zigzag_marks(t, np.radians(heading), delta, np.radians(heading))
    assert marks["overshoot_1_deg"] == pytest.approx(3.0)
    assert marks["overshoot_2_deg"] == pytest.approx(4.0)
    assert marks["switch_1_s"] == 5.0 and marks["switch_2_s"] == 15.0


def test_a_csv_log_in_other_names_and_units_reads_as_the_hsva_trial(tmp_path):
    trial = read_hsva(TRIAL)
    cos, sin = np.cos(trial["psi"]), np.sin(trial["psi"])
    logger = pd.DataFrame(
        {
            "time": trial["t"],
            "north": trial["x"],
            "east": trial["y"],
            "heading": np.degrees(trial["psi"]),
            "vn": (cos * trial["u"] - sin * trial["v"]) / 0.514444,  # earth-fixed, in knots
            "ve": (sin * trial["u"] + cos * trial["v"]) / 0.514444,
            "yaw_rate": np.degrees(trial["r"]),
            "rudder": np.degrees(trial["delta_r"]),
            "rpm": trial["n"] * 60,
        }
    )
    logger.to_csv(tmp_path / "log.csv", sep=";", index=False)
    columns = {"time": "t", "north": "x", "east": "y", "heading": "psi", "vn": "x_dot"}
    columns |= {"ve": "y_dot", "yaw_rate": "r", "rudder": "delta_r", "rpm": "n"}
    surface = declared("surface")
    units = {"angle_unit": "deg", "speed_unit": "kn"}
    got = read_log(tmp_path / "log.csv", columns, channels=surface, **units)
    expected = read_log(TRIAL, propeller_unit="rps", channels=surface, log_format="hsva")
    np.testing.assert_allclose(got.to_numpy(), expected.to_numpy(), atol=1e-9)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"runs": "drop test"}, "no run has the role test"),
        ({"runs": "twice"}, "a run is listed twice"),
        ({"runs": "outside"}, "outside data/external/"),
        ({"search": {"max_trainings": 0}}, "search.max_trainings"),
        ({"train": {"epochs": 0}}, "train.epochs"),
        ({"graybox": {"terms": ["quartic"]}}, "graybox.terms.0"),
        ({"graybox": {"terms": ["thrust"]}}, "thrust is not one of the mmg library's"),
        ({"colour": "red"}, "colour: unknown key"),
    ],
)
def test_an_invalid_vessel_params_file_names_the_key(tmp_path, change, message):
    raw = yaml.safe_load((REPO / "vessels/kvlcc2/params.yaml").read_text())
    raw["extends"] = str(REPO / "params.yaml")
    ((key, value),) = change.items()
    if key == "runs":
        runs = raw["prepare"]["runs"]
        raw["prepare"]["runs"] = {
            "drop test": [r for r in runs if r["role"] != "test"],
            "twice": [*runs, runs[0]],
            "outside": [*runs[1:], runs[0] | {"path": "/tmp/trial.dat"}],
        }[value]
    elif isinstance(value, dict):
        raw[key] = raw.get(key, {}) | value
    else:
        raw[key] = value
    (tmp_path / "ship.yaml").write_text(yaml.safe_dump(raw))
    with pytest.raises(AuvidError, match=message):
        load_params(tmp_path / "ship.yaml")


def test_the_kvlcc2_params_are_valid_and_name_every_role():
    params = load_params(REPO / "vessels/kvlcc2/params.yaml")
    assert {r.role for r in params.prepare.runs} == {"ident", "val", "test"}
    assert params.graybox.library == "mmg" and params.evaluate.zigzag
    assert set(LIBRARY_GROUPS["mmg"]) == set(GROUPS)  # every term group can be asked for
    # what it does not give is the project's
    assert params.search.alpha == load_params(REPO / "params.yaml").search.alpha


def test_the_zigzag_rule_read_from_a_trial_reverses_the_rudder_at_the_switching_angle():
    rule = ZigzagRule.of(read_hsva(TRIAL))  # a 20/5 zigzag
    assert np.degrees(rule.angle) == pytest.approx(20.0, abs=0.2)
    assert np.degrees(rule.switch) == pytest.approx(5.0, abs=0.5)
    assert 5 < np.degrees(rule.rate) < 30  # deg/s, a model's rudder machine
    first, turning = rule.side, rule.response * rule.side  # the heading goes this way first
    delta, angles = 0.0, []
    for row in range(rule.execute + 1, rule.execute + 200):  # the heading turns 0.1 deg a step
        psi = rule.psi0 + turning * np.radians(0.1) * (row - rule.execute)
        delta = rule(row, psi, delta)
        angles.append(delta)
    held = np.isclose(angles, first * rule.angle)
    reached = np.flatnonzero(held)[0]
    back = reached + np.flatnonzero(~held[reached:])[0]  # the first step back
    # it starts back in the step after the heading passed the switching angle
    assert 0.1 * back == pytest.approx(np.degrees(rule.switch), abs=0.15)
    assert np.sign(angles[-1]) == -first


def test_the_hybrid_learns_what_a_ships_graybox_misses_and_reads_back(tmp_path):
    """The pipeline's hybrid family on a gray-box with the ship's library, trained on a trial's
    windows: its replay beats the gray-box's (half off), and its checkpoint replays the same."""
    coefficients = np.array([[-0.05, 0, 0], [0, -0.4, 0], [0, 0, -0.3], [-0.01, 0.03, -0.02]])
    truth, base = ship_graybox(["linear"], coefficients), ship_graybox(["linear"], coefficients / 2)
    table = zigzag_trial(30.0)
    simulated = replay(truth, Trial("z", "ident", table))
    trial = Trial("z", "ident", table.assign(**{c: simulated[c] for c in simulated}))
    scaler, config = trial_scaler([trial]), LSTMConfig(n_n1=8, n_n2=8, batch_size=32, time_step=3)
    windows = trial_windows([trial], scaler, config.time_step)
    family = HybridFamily.fit(windows, scaler, DT, config.time_step, graybox=base[1])
    settings = TrainSettings(epochs=5, learning_rate=3e-3, patience=5, seed=1, device="cpu")
    network = train_model(family, config, windows, windows, settings).model
    save_checkpoint(tmp_path / "hybrid.pt", network, family)
    hybrid = load_checkpoint(tmp_path / "hybrid.pt", "hybrid")
    errors = [trial_scores(trial.table, replay(m, trial))["track_rmse_m"] for m in (base, hybrid)]
    assert errors[1] < errors[0]
    pd.testing.assert_frame_equal(replay(hybrid, trial), replay((network, family), trial))


def shifted_zigzag(shift: float, rule: ZigzagRule | None = None) -> tuple[Trained, Trial]:
    """A linear-and-second-order model, and a 60 s trial made by it with its yaw acceleration
    shifted by `shift`, under `rule` or the measured-looking rudder of `zigzag_trial`."""
    groups = ["linear", "second"]
    n_terms = sum(len(GROUPS[g]) for g in groups)
    rates = np.zeros((n_terms, 3))
    rates[:4] = [[-0.05, 0, 0], [0, -0.4, -0.1], [0, -0.2, -0.3], [0, 0.03, -0.02]]
    model = ship_graybox(groups, rates)
    table = zigzag_trial(60.0)
    made = replay(yaw_shifted(model, shift), Trial("z", "test", table), rule)
    return model, Trial("z", "test", table.assign(**{c: made[c] for c in made}))


def test_a_trials_own_yaw_balance_is_the_shift_that_made_its_heading():
    """A trial made by a model whose yaw acceleration is shifted: the shift is found from the
    heading, and with it the replay follows the heading exactly."""
    model, trial = shifted_zigzag(1.5e-4)
    assert yaw_balance(model, trial, "own") == pytest.approx(1.5e-4, rel=1e-4)
    _, scores = balanced_scores(model, trial, "own")
    assert (
        scores["heading_rmse_deg"]
        < 1e-4
        < trial_scores(trial.table, replay(model, trial))["heading_rmse_deg"]
    )


def test_a_zigzags_yaw_balance_is_found_from_its_rudders_reversals_alone():
    """A zigzag made under the rule by a shifted model: the shift that puts the replay at the
    switching angle at each reversal is the one that made it. The trial's heading is read only
    up to the execute and at the reversals (the switching angle is their median)."""
    rule = ZigzagRule(20, 1.0, np.radians(15), np.radians(5), np.radians(15), 0.05, 0.0, -1.0)
    model, trial = shifted_zigzag(-2e-4, rule)
    rows = reversals(trial.table["delta_r"].to_numpy())
    assert len(rows) > 3 and rows[0] == 20
    table = trial.table
    seen = (table.index <= rows[0]) | table.index.isin(rows)
    blind = Trial("z", "test", table.assign(psi=table["psi"].where(seen, np.nan)))
    assert yaw_balance(model, blind, "reversals") == pytest.approx(-2e-4, rel=0.01)
    _, scores = balanced_scores(model, trial, "reversals")
    unbalanced = trial_scores(table, replay(model, trial))["heading_rmse_deg"]
    assert scores["heading_rmse_deg"] < 0.01 * unbalanced


def test_a_prediction_reads_the_trials_inputs_and_its_approach_nothing_later():
    """A zigzag made under the rule (check angle 5 deg, reversed 2 rows after the heading got
    there), predicted under the measured rudder and the nominal rule with either yaw balance:
    its states after the first execute changed beyond recognition, the predictions do not
    change; the rule with the helm's lag reverses where the trial did."""
    rule = ZigzagRule(20, 1.0, np.radians(15), np.radians(5), np.radians(15), 0.05, 0.0, -1.0, 2)
    model, trial = shifted_zigzag(-2e-4, rule)
    trial = Trial("z", "test", trial.table, check=np.radians(5))
    helm = Helm.of([trial])
    assert helm == Helm(-1.0, 2)
    later = trial.table.index > 20
    garbled = trial.table.copy()
    garbled.loc[later, ["x", "y", "psi", "u", "v", "r"]] = 1e3
    for balance in ("fitted", "approach"):
        cases = predicted(model, trial, helm, balance)
        blind = predicted(model, Trial("z", "test", garbled, check=trial.check), helm, balance)
        for rudder, (path, _) in cases.items():
            assert np.isfinite(path.to_numpy()).all()
            pd.testing.assert_frame_equal(path, blind[rudder][0])
    ruled = cases["zigzag rule"][0]
    made = reversals(trial.table["delta_r"].to_numpy())
    np.testing.assert_array_equal(reversals(ruled["delta_r"].to_numpy())[:4], made[:4])


def test_a_zigzag_rule_without_a_check_angle_says_where_to_give_it():
    model, trial = shifted_zigzag(0.0)  # no check angle: not from a header, not in the params
    with pytest.raises(AuvidError, match="check_deg in prepare.runs"):
        predicted(model, trial, Helm(-1.0, 2))


def test_the_nominal_check_angle_comes_from_an_hsva_trials_header(tmp_path):
    assert check_angle(TRIAL) == 5.0  # Z20/5
    other = tmp_path / "other.dat"
    other.write_text("HSVA\nKVLCC2\nturning circle\nmotions\n0 1 2\n", encoding="cp1252")
    assert check_angle(other) is None
