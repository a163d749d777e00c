"""The limit: the simulator's own vehicle model, from the noise-free truth, reproduces it."""

import numpy as np
from helpers import params_dict

from auvid.data.scaling import MinMaxScaler
from auvid.evaluation.limit import limit_rollout
from auvid.params import Params
from auvid.physics.simulation import simulate_trial
from auvid.physics.vehicle import CONTROL_NAMES, STATE_NAMES, VehicleModel

PARAMS = Params.model_validate(params_dict())


def test_the_true_model_from_the_true_state_follows_the_truth():
    cfg = PARAMS.simulate
    truth = simulate_trial(VehicleModel(), cfg, 600, np.random.default_rng(3), "ident")
    truth["segment"] = 0
    scaler = MinMaxScaler.fit(truth, STATE_NAMES + CONTROL_NAMES)
    starts = np.arange(300, 500, 25)  # 30 s in: the actuators' unknown start has decayed
    states, changes = limit_rollout(truth, scaler, starts, 50, cfg.dt, cfg.substeps)
    expected = truth[list(STATE_NAMES)].to_numpy()[starts[:, None] + np.arange(51)]
    np.testing.assert_allclose(states, expected, atol=1e-6)
    assert changes.shape == (len(starts), 50, 12)
