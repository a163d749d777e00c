"""The online check: quiet on an unchanged vehicle, an alarm and a better model after a change,
and no decision at time t that depends on data after t."""

import numpy as np
import pandas as pd
import pytest
import torch
from helpers import params_dict

from auvid.data.cleaning import clean_log
from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import make_windows, split
from auvid.models.hybrid import HybridFamily
from auvid.models.network import LSTMConfig
from auvid.monitor.online import calibrate, replay
from auvid.monitor.receiver import Receiver
from auvid.monitor.scoring import change_point, score, unretrained_scores
from auvid.params import Params
from auvid.physics.simulation import add_sensor_noise, changed_vehicle, simulate_trial
from auvid.physics.vehicle import CONTROL_NAMES, STATE_NAMES, VehicleModel

PARAMS = Params.model_validate(params_dict())
CFG = PARAMS.monitor.model_copy(update={"window_s": 20.0, "min_data_s": 30.0})
CHANGE_AT = 60.0


def recorded(samples: int, seed: int, **change) -> pd.DataFrame:
    """A noisy log of the vehicle; with `change` (e.g. thrust=0.6), it changes at CHANGE_AT."""
    cfg = PARAMS.simulate
    changed = None
    if change:
        factors = cfg.change.model_copy(update={"thrust": 1.0} | change)
        changed = (round(CHANGE_AT / cfg.dt), changed_vehicle(factors))
    rng = np.random.default_rng(seed)
    truth = simulate_trial(VehicleModel(), cfg, samples, rng, "test", changed)
    return add_sensor_noise(truth, cfg.noise, rng)


@pytest.fixture(scope="module")
def model():
    """The structured ridge alone (the network's head is zero): a fair model of the vehicle,
    fitted in a second."""
    table, _ = clean_log(recorded(2500, 11), PARAMS.prepare)
    scaler = MinMaxScaler.fit(table, STATE_NAMES + CONTROL_NAMES)
    config = LSTMConfig(8, 8, 32, 10)
    train, val = split(make_windows(table, scaler, config.time_step), 2000)
    family = HybridFamily.fit(train, scaler, 0.1, config.time_step, 1, 1e-6)
    network = family.build(config)
    with torch.no_grad():
        network.head.weight.zero_()
        network.head.bias.zero_()
    original = family.training_arrays(train, config.time_step)
    return calibrate(network, family, val, table, CFG.drift_s), original


def run(model, log: pd.DataFrame):
    network, original = model
    return replay(log, network, original, CFG, PARAMS.prepare, 0)


@pytest.fixture(scope="module")
def thrust_loss(model):
    """A 40 % thrust loss at CHANGE_AT, and its replay (checks, events, final model)."""
    log = recorded(1500, 6, thrust=0.6)
    return log, run(model, log)


def test_an_unchanged_vehicle_raises_no_alarm(model):
    checks, events, final = run(model, recorded(1200, 5))
    assert len(checks) == 20 and not checks["alarm"].any()
    assert events == [] and final is model[0]
    assert checks["score"].max() < CFG.sigma


def test_a_thrust_loss_alarms_and_the_swapped_model_scores_better(model, thrust_loss):
    log, (checks, events, final) = thrust_loss
    before = checks[checks["t"] <= CHANGE_AT]
    assert not before["alarm"].any()
    alarms = checks[checks["alarm"]]
    assert CHANGE_AT < alarms["t"].iloc[0] <= CHANGE_AT + 20
    swaps = [e for e in events if e["event"] == "swap"]
    assert swaps and swaps[0]["score"] < swaps[0]["score_before"]
    # its data begins at the change point, after the change, not at the alarmed window's start
    since = next(e["since"] for e in events if e["event"] in ("swap", "keep"))
    assert alarms["t"].iloc[0] - CFG.window_s < CHANGE_AT - 1.0 <= since < alarms["t"].iloc[0]
    table, _ = clean_log(log, PARAMS.prepare)
    late = (swaps[-1]["t"], log["t"].max())
    assert (
        score(final, table, *late, CFG.drift_s)["score"]
        < score(model[0], table, *late, CFG.drift_s)["score"]
    )


def test_the_change_point_is_where_the_one_step_error_rose(model, thrust_loss):
    """Within a few seconds after the change, where the window's start is 8-12 s before it."""
    log = thrust_loss[0]
    table, _ = clean_log(log, PARAMS.prepare)
    t0 = log["t"].min()
    for before, after in [(12.0, 8.0), (8.0, 12.0)]:
        found = change_point(model[0], table, t0 + CHANGE_AT - before, t0 + CHANGE_AT + after)
        assert CHANGE_AT - 1.0 <= found - t0 <= CHANGE_AT + 5.0


def test_no_decision_reads_the_future(model, thrust_loss):
    log, (checks, events, _) = thrust_loss
    cut = 95.0
    corrupted = log.copy()
    future = corrupted["t"] > cut
    corrupted.loc[future, ["u", "v", "r"]] *= 1.5  # still valid readings, nonsense dynamics
    corrupted.loc[future, "n"] = 700.0
    checks_c, events_c, _ = run(model, corrupted)
    past = checks["t"] <= cut
    pd.testing.assert_frame_equal(checks[past], checks_c[past])

    def decisions(events):  # all but the wall-clock seconds
        return [{k: v for k, v in e.items() if k != "seconds"} for e in events if e["t"] <= cut]

    assert decisions(events) and decisions(events) == decisions(events_c)
    assert not checks[~past].equals(checks_c[~past])  # the corruption is seen once it arrives


def test_the_fixed_lag_cleaning_takes_the_whole_logs_decisions(model, thrust_loss):
    log, lagged = thrust_loss
    network, original = model
    whole = replay(log, network, original, CFG, PARAMS.prepare, 0, fixed_lag=False)
    assert lagged[0]["alarm"].any() and [e["event"] for e in lagged[1]].count("swap")
    pd.testing.assert_frame_equal(lagged[0], whole[0], rtol=1e-9)
    events = [pd.DataFrame(r[1]).drop(columns="seconds") for r in (lagged, whole)]  # wall clock
    pd.testing.assert_frame_equal(*events, rtol=1e-9)


def test_the_receiver_carries_the_headings_unwrapping_over():
    log = recorded(1200, 5)
    log["psi"] = np.angle(np.exp(1j * (log["psi"] + np.linspace(0, 40, len(log)))))  # wraps
    whole, _ = clean_log(log, PARAMS.prepare)
    receiver = Receiver(log, PARAMS.prepare, "the log")
    for t in np.arange(40.0, 115.0, 5.0):
        part = receiver.cleaned(t - 35.0, t)
        assert part["t"].iloc[0] > 1.0  # a part, not the whole
        same = whole.set_index("t").loc[part["t"]]
        np.testing.assert_allclose(part["psi"], same["psi"], atol=1e-9)
        np.testing.assert_array_equal(part["u"], same["u"])  # the same grid, bit for bit


def test_the_scores_of_all_checks_at_once_are_the_replays(model, thrust_loss):
    log, (checks, _, _) = thrust_loss
    network, _ = model
    at_once = unretrained_scores(network, log, CFG, PARAMS.prepare)
    np.testing.assert_allclose(at_once["t"], checks["t"])
    np.testing.assert_allclose(at_once["score"], checks["score_never_retrained"], rtol=1e-9)


def test_the_cusum_alarms_on_the_thrust_loss_and_restarts_after_a_swap(model):
    network, original = model
    cusum = CFG.model_copy(update={"test": "cusum", "cusum_reference": 2.0, "cusum_threshold": 2})
    checks, events, _ = replay(
        recorded(1500, 6, thrust=0.6), network, original, cusum, PARAMS.prepare, 0
    )
    assert not checks.loc[checks["t"] <= CHANGE_AT, "alarm"].any()
    assert CHANGE_AT < checks.loc[checks["alarm"], "t"].iloc[0] <= CHANGE_AT + 30
    assert (checks["alarm"] == (checks["statistic"] > 2)).all()
    s, by_hand = 0.0, []
    for value, version, previous in zip(
        checks["score"], checks["version"], checks["version"].shift(fill_value=0), strict=True
    ):
        s = 0.0 if version != previous else s
        by_hand.append(s := max(0.0, s + np.log(value / 2.0)))
    np.testing.assert_allclose(checks["statistic"], by_hand)
    assert [e["event"] for e in events].count("swap")


def reidentifications(checks: pd.DataFrame, events: list[dict]) -> list[tuple[float, bool]]:
    """(seconds of data, whether its check alarmed) of each re-identification."""
    alarmed = dict(zip(checks["t"], checks["alarm"], strict=True))
    runs = [e for e in events if e["event"] in ("swap", "keep")]
    return [(e["t"] - e["since"] - CFG.holdout_s, bool(alarmed[e["t"]])) for e in runs]


def test_after_a_swap_the_model_follows_the_change_as_its_data_doubles(model):
    log = recorded(2000, 6, thrust=0.6)
    network, original = model
    cfg = CFG.model_copy(update={"follow_s": 80.0, "max_data_s": 60.0})
    checks, events, _ = replay(log, network, original, cfg, PARAMS.prepare, 0)
    runs = reidentifications(checks, events)
    assert max(data for data, _ in runs) <= cfg.max_data_s + 1e-9  # the newest 60 s at most
    assert any(not alarmed for _, alarmed in runs)  # following: re-identified without an alarm
    # follow_s 0 is the monitor that re-identifies only while alarmed
    unfollowed = cfg.model_copy(update={"follow_s": 0.0})
    checks, events, _ = replay(log, network, original, unfollowed, PARAMS.prepare, 0)
    assert runs and all(alarmed for _, alarmed in reidentifications(checks, events))
