"""The gray-box family: its actuator lags, its closed-form fit, its checkpoint."""

import typing
from types import SimpleNamespace

import numpy as np
import pytest
import torch
from helpers import SCALER

from auvid.data.windowing import FEATURE_NAMES
from auvid.models.base import current_states
from auvid.models.checkpoint import load_checkpoint, save_checkpoint
from auvid.models.fossen import FOSSEN, GROUPS, crossflow, rigid_body_coriolis
from auvid.models.graybox import LIBRARIES, VELOCITIES, GrayboxFamily
from auvid.models.hybrid import HybridFamily
from auvid.models.library import DOFS, advanced, lagged
from auvid.models.network import LSTMConfig
from auvid.models.refine import refine
from auvid.models.ridge import standardised_ridge
from auvid.models.sums import lagged_sums
from auvid.models.training import predict_windows
from auvid.physics.implied import implied_coefficients
from auvid.physics.vehicle import STATE_NAMES, VehicleModel
from auvid.schema import LIBRARY_DOFS, LIBRARY_GROUPS, TermGroup

DT = 0.1
HULL = (-1.1, 1.1)  # the stations of the cross-flow integral, m


def test_the_params_name_every_term_group_and_degree_of_freedom_of_each_library():
    assert set(typing.get_args(TermGroup)) == {g for lib in LIBRARIES.values() for g in lib.groups}
    for name, library in LIBRARIES.items():
        assert LIBRARY_GROUPS[name] == tuple(library.groups)
        assert LIBRARY_DOFS[name] == library.dofs


def test_a_lag_follows_a_step_command_as_a_first_order_system():
    commands = np.zeros((1, 11, 3))
    commands[:, 1:] = 1.0  # a unit step after the first sample
    tau = np.array([1.0, 0.1])
    position = lagged(commands, DT, np.append(tau, 0.0))
    # at the last row the lag has followed 9 steps of the command; over the next step it moves
    # on towards it, and its mean over that step is what acts
    at_last_row = 1 - np.exp(-9 * DT / tau)
    mean_next_step = 1 - (1 - at_last_row) * tau / DT * (1 - np.exp(-DT / tau))
    np.testing.assert_allclose(position[0, :2], mean_next_step)
    assert position[0, 2] == 1.0  # no lag: the command itself


def windows(n: int, rng: np.random.Generator, length: int = 8) -> dict[str, np.ndarray]:
    inputs = rng.uniform(0.1, 0.9, size=(n, length, len(FEATURE_NAMES))).astype(np.float32)
    t = DT * np.arange(n) + 5 * DT * (np.arange(n) >= n // 2)  # a gap: sums never span it
    return {"inputs": inputs, "targets": np.zeros((n, 12), dtype=np.float32), "t": t}


def smooth(inputs: np.ndarray, span: int = 5) -> np.ndarray:
    """Each window's readings averaged with those of the `span` windows before it."""
    kernel = np.ones(span) / span
    rolled = np.apply_along_axis(lambda c: np.convolve(c, kernel)[: len(c)], 0, inputs)
    return rolled.astype(np.float32)


def library(family: GrayboxFamily, train: dict, ends: bool = False) -> np.ndarray:
    """The terms at each window's last row; `ends`: with the next window's states (its last row
    is the row after) and this window's actuators, the terms at the end of the step."""
    inputs = family.inputs(train["inputs"])[:, -1]
    states = np.roll(inputs[:, :8], -1, axis=0) if ends else inputs[:, :8]
    return family.terms(states, inputs[:, 8:])


@pytest.mark.parametrize("sum_steps", [1, 5])
@pytest.mark.parametrize("integration", ["euler", "trapezoidal"])
@pytest.mark.parametrize("instruments", [0, 2])
def test_the_fit_recovers_coefficients_that_generated_the_changes(
    sum_steps, integration, instruments
):
    rng = np.random.default_rng(0)
    train, groups = windows(3000, rng), ["linear", "crossflow", "thrust", "fins", "restoring"]
    if instruments:  # slowly varying readings: earlier windows are instruments of the later
        train["inputs"] = smooth(train["inputs"])
    family = GrayboxFamily(SCALER, DT, groups, [0.5, 0.1, 0.1], hull_m=HULL)
    x = library(family, train)
    if integration == "trapezoidal":  # the rows before the gap and the last: dropped
        x = 0.5 * (x + library(family, train, ends=True))
    theta = rng.normal(size=(x.shape[1], 6)) * 1e-3
    span = SCALER.select(STATE_NAMES).span
    train["targets"][:, VELOCITIES] = (x @ theta + 2e-3) / span[VELOCITIES]
    fitted = GrayboxFamily.fit(
        train, SCALER, DT, 8, groups, (0.5, 0.1), 0.0, sum_steps, integration, instruments, HULL
    )
    np.testing.assert_allclose(fitted.coefficients, theta, atol=1e-6)
    np.testing.assert_allclose(fitted.intercept, 2e-3, atol=1e-6)
    assert len(fitted.coefficient_table()) == 6 * (len(FOSSEN.names(groups)) + 1)
    assert (fitted.standard_errors < 1e-6).all()  # noise-free data: nothing left unexplained


def test_instrumental_variables_undo_the_shrinkage_that_noisy_terms_give_least_squares():
    rng = np.random.default_rng(1)
    smooth = np.convolve(rng.normal(size=20_050), np.ones(50) / 50, mode="valid")[:20_000]
    signal = smooth / smooth.std()
    noisy = (signal + rng.normal(scale=0.7, size=len(signal)))[:, None]
    y = 2.0 * signal[1:, None]
    least_squares = standardised_ridge(noisy[1:], y, 0.0)[0][0, 0]
    instrumental = standardised_ridge(noisy[1:], y, 0.0, instruments=noisy[:-1])[0][0, 0]
    assert least_squares < 1.5  # 2 / (1 + 0.7^2): attenuated
    assert abs(instrumental - 2.0) < 0.05


def test_lagged_sums_pair_each_run_with_the_run_lag_windows_before_it_never_across_a_gap():
    t = DT * np.r_[np.arange(10), np.arange(20, 30)]
    x = np.arange(20.0)[:, None]
    sums, changes, instruments, _ = lagged_sums(x, 2 * x, t, DT, steps=3, lag=2)
    assert len(sums) == 2 * 6  # per stretch of 10 windows, 8 runs of 3, 6 with a run 2 before
    np.testing.assert_allclose(sums - instruments, 3 * 2)  # every window 2 further on
    np.testing.assert_allclose(changes, 2 * sums)


def test_the_trapezoidal_step_solves_its_own_equation_in_numpy_and_torch():
    rng = np.random.default_rng(3)
    train, groups = windows(200, rng), list(GROUPS)
    train["targets"] = rng.normal(scale=1e-3, size=(200, 12)).astype(np.float32)
    family = GrayboxFamily.fit(train, SCALER, DT, 8, groups, integration="trapezoidal", hull_m=HULL)
    inputs = family.inputs(train["inputs"])[:, -1]
    states, actuators = inputs[:, :8], inputs[:, 8:]
    change = family.step(states, actuators)
    end = FOSSEN.terms(groups, advanced(states, change, DT), actuators, hull_m=HULL)
    first = FOSSEN.terms(groups, states, actuators, hull_m=HULL)
    implied = 0.5 * (first + end) @ family.coefficients + family.intercept
    start = first @ family.coefficients + family.intercept
    # the fixed point's iterations leave a small part of the step from its explicit start
    assert np.abs(change - implied).max() < 0.02 * np.abs(change - start).max()
    in_torch = family.step(torch.from_numpy(states), torch.from_numpy(actuators)).numpy()
    np.testing.assert_allclose(in_torch, change, rtol=1e-9)  # summation orders differ


GROUPS_REFIT = ["linear", "thrust"]


def propeller_loss() -> tuple[dict, dict, np.ndarray, np.ndarray]:
    """Noise-free training windows of a gray-box with coefficients theta, and windows of the
    same vehicle after a fouled propeller (30 % less thrust, the drag u|u| as it was): lost."""
    rng = np.random.default_rng(1)
    train, changed = windows(3000, rng), windows(600, rng)
    family = GrayboxFamily(SCALER, DT, GROUPS_REFIT, [0.5, 0.1, 0.1])
    theta = rng.normal(size=(len(FOSSEN.names(GROUPS_REFIT)), 6)) * 1e-3
    lost = theta.copy()
    lost[[FOSSEN.names(GROUPS_REFIT).index(name) for name in ("n|n|", "n*u")]] *= 0.7
    span = SCALER.select(STATE_NAMES).span[VELOCITIES]
    for data, truth in [(train, theta), (changed, lost)]:
        data["targets"][:, VELOCITIES] = library(family, data) @ truth / span
    return train, changed, theta, lost


def test_the_refit_scales_the_terms_a_change_acts_through():
    train, changed, theta, lost = propeller_loss()
    fitted = GrayboxFamily.fit(train, SCALER, DT, 8, GROUPS_REFIT, (0.5, 0.1), 0.0)
    refitted = fitted.refit(None, changed, 8, 0.0)
    np.testing.assert_allclose(refitted.coefficients, lost, atol=1e-6)
    np.testing.assert_allclose(fitted.coefficients, theta, atol=1e-6)  # a copy; the old unmoved
    shrunk = fitted.refit(None, changed, 8, 1e3).coefficients  # a strong penalty: a small move
    assert np.abs(shrunk - theta).max() < 0.5 * np.abs(refitted.coefficients - theta).max()


def test_the_refit_follows_a_payload_through_the_mass_matrix_and_the_rigid_body():
    """A payload: every velocity change of the changed vehicle a mix of the old model's (the
    inverse of a heavier mass matrix times the old one), plus more of the rigid-body Coriolis
    force (which shares its products with the added mass's), with its own balance: recovered."""
    groups = ["linear", "coriolis", "thrust"]
    rng = np.random.default_rng(2)
    train, changed = windows(3000, rng), windows(600, rng)
    family = GrayboxFamily(SCALER, DT, groups, [0.5, 0.1, 0.1])
    theta = rng.normal(size=(len(FOSSEN.names(groups)), 6)) * 1e-3
    mix = np.eye(6) * 0.7 + rng.normal(size=(6, 6)) * 0.05
    rigid = np.column_stack([w @ rng.normal(size=w.shape[1]) for w in rigid_body_coriolis(groups)])
    payload = theta @ mix + 1e-3 * rigid
    balance = rng.normal(size=6) * 1e-4
    span = SCALER.select(STATE_NAMES).span[VELOCITIES]
    train["targets"][:, VELOCITIES] = library(family, train) @ theta / span
    changed["targets"][:, VELOCITIES] = (library(family, changed) @ payload + balance) / span
    fitted = GrayboxFamily.fit(train, SCALER, DT, 8, groups, (0.5, 0.1), 0.0)
    refitted = fitted.refit(None, changed, 8, 0.0)
    names = FOSSEN.names(groups)  # u goes only ahead: u*u is u|u|, which keeps the coefficient
    payload[names.index("u|u|")] += payload[names.index("u*u")]
    payload[names.index("u*u")] = 0.0
    np.testing.assert_allclose(refitted.coefficients, payload, atol=1e-6)
    np.testing.assert_allclose(refitted.intercept, balance, atol=1e-7)
    assert np.abs(rigid).sum(axis=0).min() > 0  # every degree of freedom's part moved


def test_a_hybrid_on_the_graybox_refits_the_graybox_first():
    train, changed, theta, lost = propeller_loss()
    graybox = GrayboxFamily.fit(train, SCALER, DT, 8, GROUPS_REFIT, (0.5, 0.1), 0.0)
    hybrid = HybridFamily.fit(train, SCALER, DT, 8, graybox=graybox)
    model = hybrid.build(LSTMConfig(4, 4, 8, 8))
    with torch.no_grad():  # the network adds nothing: the gray-box is the model
        model.head.weight.zero_()
        model.head.bias.zero_()
    refitted = hybrid.refit(model, changed, 8, 0.0)
    np.testing.assert_allclose(refitted.graybox.coefficients, lost, atol=1e-6)
    np.testing.assert_allclose(hybrid.graybox.coefficients, theta, atol=1e-6)  # unmoved
    predicted = predict_windows(model, refitted, changed)[:, VELOCITIES]
    np.testing.assert_allclose(predicted, changed["targets"][:, VELOCITIES], atol=1e-5)


def test_every_term_group_gives_its_named_terms():
    rng = np.random.default_rng(1)
    states, actuators = rng.normal(size=(5, 8)), rng.normal(size=(5, 3))
    for group in GROUPS:
        block = FOSSEN.terms([group], states, actuators, hull_m=HULL)
        assert block.shape == (5, len(GROUPS[group]))


def test_the_crossflow_terms_integrate_the_local_flow_along_the_hull():
    nu = np.array([[1.0, 0.3, 0.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0, 0.5, 0.2]])
    (aft, fore), integrals = HULL, crossflow(nu, HULL)
    length = fore - aft
    # a pure sway 0.3: |v|v over the hull, no moment about the mid-length origin
    np.testing.assert_allclose(integrals[0], [length * 0.09, 0.0, 0.0, 0.0], atol=1e-12)
    # a pure yaw 0.2 and pitch 0.5: int x |x r| (x r) dx = 2 r|r| (L/2)^4 / 4, no net force
    quartic = 2 * (length / 2) ** 4 / 4
    np.testing.assert_allclose(integrals[1, [0, 2]], 0.0, atol=1e-12)
    np.testing.assert_allclose(integrals[1, [1, 3]], [0.04 * quartic, -0.25 * quartic], rtol=2e-3)
    torch_integrals = crossflow(torch.as_tensor(nu), HULL).numpy()
    np.testing.assert_allclose(torch_integrals, integrals, atol=1e-12)


def test_a_graybox_checkpoint_has_no_network_and_predicts_the_same(tmp_path):
    rng = np.random.default_rng(2)
    train = windows(500, rng)
    train["targets"] = rng.normal(scale=1e-3, size=(500, 12)).astype(np.float32)
    family = GrayboxFamily.fit(train, SCALER, DT, 8, hull_m=HULL)
    save_checkpoint(tmp_path / "g.pt", None, family)
    model, loaded = load_checkpoint(tmp_path / "g.pt", "graybox")
    assert model is None and loaded.label == family.label
    np.testing.assert_array_equal(
        predict_windows(None, loaded, train), predict_windows(None, family, train)
    )
    with pytest.raises(Exception, match="'graybox' checkpoint where a 'lstm' one"):
        load_checkpoint(tmp_path / "g.pt", "lstm")


def test_the_implied_coefficients_are_the_simulators_own_equations_of_motion():
    """Each implied value times its term is the velocity change the simulator's equations give
    (a first-order difference of `derivatives` in that term alone)."""
    model, dt, u, n = VehicleModel(), 0.1, 1.5, 15.0  # n in rev/s
    implied = {(r["term"], r["dof"]): r["implied"] for r in implied_coefficients(model, dt)}

    def change(speed=u, eta=(0, 0, 0, 0, 0, 0), actuators=(60 * n, 0, 0)):
        state = np.concatenate([eta, [speed, 0, 0, 0, 0, 0], actuators])
        return dt * model.derivatives(state, np.asarray(actuators, dtype=float))[6:12]

    eps = 1e-4
    cases = {  # term: (the velocity change a small amount of it causes, that amount)
        "u^2*delta_r": (change(actuators=(60 * n, eps, 0)) - change(), u * u * eps),
        "u^2*delta_s": (change(actuators=(60 * n, 0, eps)) - change(), u * u * eps),
        "sin(theta)": (change(eta=(0, 0, 0, 0, eps, 0)) - change(), np.sin(eps)),
        "cos(theta)sin(phi)": (change(eta=(0, 0, 0, eps, 0, 0)) - change(), np.sin(eps)),
        "n|n|": (change(speed=0.0) - change(speed=0.0, actuators=(0, 0, 0)), n * n),  # J = 0
    }
    for term, (caused, amount) in cases.items():
        expected = np.array([implied.get((term, dof), 0.0) for dof in DOFS]) * amount
        # a degree of freedom under 1 % of the largest is left out of the implied rows
        np.testing.assert_allclose(caused, expected, rtol=1e-3, atol=0.011 * abs(caused).max())


def test_the_hybrid_on_the_graybox_starts_from_the_graybox_and_survives_its_checkpoint(tmp_path):
    """A hybrid whose network adds nothing predicts what the gray-box predicts, whether its
    base is evaluated in numpy (rollouts) or in torch (training), and keeps it on disk."""
    rng = np.random.default_rng(3)
    train = windows(500, rng)
    train["targets"] = rng.normal(scale=1e-3, size=(500, 12)).astype(np.float32)
    graybox = GrayboxFamily.fit(train, SCALER, DT, 8, ["linear", "thrust", "fins"], (0.5, 0.1))
    hybrid = HybridFamily.fit(train, SCALER, DT, 8, graybox=graybox)
    states = current_states(train["inputs"], SCALER)
    nothing = hybrid.predictor(lambda inputs: np.zeros((len(inputs), 6)))
    expected = graybox.predictor(graybox.regress)(train["inputs"].astype(float), states)
    np.testing.assert_allclose(nothing(train["inputs"].astype(float), states), expected, atol=1e-6)
    inputs = hybrid.inputs(train["inputs"])
    in_torch = hybrid.graybox_outputs(torch.from_numpy(inputs).double()).numpy()
    np.testing.assert_allclose(in_torch, hybrid.graybox_outputs(inputs.astype(float)), atol=1e-9)

    model = hybrid.build(LSTMConfig(4, 4, 8, 8))
    save_checkpoint(tmp_path / "h.pt", model, hybrid)
    _, loaded = load_checkpoint(tmp_path / "h.pt", "hybrid")
    assert loaded.settings() == hybrid.settings() and loaded.graybox.label == graybox.label
    with pytest.raises(Exception, match="hybrid.residual: graybox"):
        HybridFamily.options(SimpleNamespace(hybrid=SimpleNamespace(residual="graybox")))


def test_a_hybrid_on_the_graybox_reads_the_whole_window_and_its_network_the_last_rows():
    """The gray-box's lags run over the whole window (its history); the hybrid's network reads
    its own time step of it, so the hybrid's one-step prediction is the gray-box's plus a
    network's that only the last rows move."""
    rng = np.random.default_rng(4)
    train = windows(300, rng, length=24)
    train["targets"] = rng.normal(scale=1e-3, size=(300, 12)).astype(np.float32)
    graybox = GrayboxFamily.fit(train, SCALER, DT, 24, ["linear", "thrust", "fins"], (1.0, 0.1))
    hybrid = HybridFamily.fit(train, SCALER, DT, 8, graybox=graybox)
    assert graybox.rows(8, 24) == hybrid.rows(8, 24) == 24
    assert HybridFamily.fit(train, SCALER, DT, 8).rows(8, 24) == 8  # no gray-box: its time step
    model = hybrid.build(LSTMConfig(4, 4, 8, 8))
    changed = {**train, "inputs": train["inputs"].copy()}
    changed["inputs"][:, :16, 9] = 0.9  # an earlier propeller command: only the lag sees it
    inputs = torch.from_numpy(hybrid.inputs(train["inputs"]))
    with torch.no_grad():
        np.testing.assert_allclose(model(inputs), model(inputs[:, -8:]), atol=1e-6)
    assert not np.allclose(
        predict_windows(model, hybrid, changed), predict_windows(model, hybrid, train)
    )


def test_refining_on_rollouts_moves_only_the_chosen_dofs_keeps_the_best_and_repeats():
    rng = np.random.default_rng(4)
    train = windows(120, rng)
    train["targets"] = rng.normal(scale=1e-3, size=(120, 12)).astype(np.float32)
    splits = {"train": train, "val": train}  # the same: what lowers one lowers the other
    groups = ["linear", "restoring", "thrust", "fins"]
    graybox = GrayboxFamily.fit(splits["train"], SCALER, DT, 8, groups, (0.5, 0.1))
    assert refine(graybox, splits, SCALER, [], 5, 3, 0) == (graybox, [])
    refined, history = refine(graybox, splits, SCALER, ["p"], 5, 3, 0)
    p = DOFS.index("p")
    others = [d for d in range(len(DOFS)) if d != p]
    np.testing.assert_array_equal(refined.coefficients[:, others], graybox.coefficients[:, others])
    assert not np.array_equal(refined.coefficients[:, p], graybox.coefficients[:, p])
    assert graybox.coefficients is not refined.coefficients  # the closed-form fit is untouched
    assert [h["epoch"] for h in history] == list(range(len(history)))
    assert min(h["val_loss"] for h in history[1:]) < history[0]["val_loss"]
    again, _ = refine(graybox, splits, SCALER, ["p"], 5, 3, 0)
    np.testing.assert_array_equal(again.coefficients, refined.coefficients)
