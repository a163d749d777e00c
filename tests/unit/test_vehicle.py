"""The vehicle model against every row of the validation table of docs/vehicle.md, and the
kinematics."""

import math

import numpy as np
import pytest

from auvid.physics.kinematics import body_to_ned, euler_rate_matrix, pose_step
from auvid.physics.planar import in_plane, plane_step
from auvid.physics.simulation import Excitation, random_commands, simulate
from auvid.physics.vehicle import VehicleModel

DT, SUBSTEPS = 0.1, 5
MODEL = VehicleModel()


def run(command, seconds, u0=0.0, n0=0.0, substeps=SUBSTEPS, commands=None, initial=None):
    state = np.zeros(15) if initial is None else np.array(initial, dtype=float)
    if initial is None:
        state[[2, 6, 12]] = 50.0, u0, n0
    if commands is None:
        commands = np.tile(command, (round(seconds / DT), 1))
    states, _ = simulate(MODEL, state, commands, DT, substeps)
    return states


@pytest.mark.parametrize(
    ("rpm", "speed"), [(300, 0.48), (600, 0.99), (900, 1.50), (1200, 2.00), (1500, 2.50)]
)
def test_steady_surge_speed(rpm, speed):
    u = run([rpm, 0, 0], 150)[-1, 6]
    print(f"steady surge at {rpm} rpm: {u:.3f} m/s (target {speed})")
    assert u == pytest.approx(speed, abs=0.02)


def test_rise_time_from_rest():
    u = run([1500, 0, 0], 20)[:, 6]
    rise = np.argmax(u >= 0.9 * 2.50) * DT
    print(f"90% rise time at 1500 rpm: {rise:.1f} s (target about 4)")
    assert 3.5 <= rise <= 5.0


@pytest.mark.parametrize(
    ("rudder_deg", "rate_deg", "diameter"), [(5, 2.75, 104), (10, 4.51, 63), (15, 5.95, 47)]
)
def test_turning_rate_and_circle(rudder_deg, rate_deg, diameter):
    final = run([1500, math.radians(rudder_deg), 0], 120, u0=2.5, n0=1500)[-1]
    r = final[11]
    circle = 2 * math.hypot(final[6], final[7]) / r
    print(f"turn at {rudder_deg} deg: r {math.degrees(r):.2f} deg/s, circle {circle:.1f} m")
    assert math.degrees(r) == pytest.approx(rate_deg, rel=0.05)
    assert circle == pytest.approx(diameter, rel=0.05)


@pytest.mark.parametrize(("stern_deg", "pitch_deg", "dive"), [(5, -22, 0.90), (10, -48, 1.78)])
def test_stern_plane_step(stern_deg, pitch_deg, dive):
    states = run([1500, 0, math.radians(stern_deg)], 120, u0=2.5, n0=1500)
    pitch = math.degrees(states[-1, 4])
    rate = (states[-1, 2] - states[-11, 2]) / (10 * DT)
    print(f"stern planes {stern_deg} deg: pitch {pitch:.1f} deg, dive {rate:.2f} m/s")
    assert pitch == pytest.approx(pitch_deg, abs=1.5)
    assert rate == pytest.approx(dive, abs=0.05)


def test_at_rest_nothing_moves():
    states = run([0, 0, 0], 100)
    assert np.abs(states - states[0]).max() < 1e-12


def test_rudder_mirror_symmetry():
    rng = np.random.default_rng(0)
    exc = Excitation((800, 1500), (-0.25, 0.25), (0.0, 0.0), (2, 8))
    commands = random_commands(exc, 600, DT, rng)
    mirrored = commands * [1, -1, 1]
    a = run(None, 0, u0=1.5, n0=900, commands=commands)
    b = run(None, 0, u0=1.5, n0=900, commands=mirrored)
    flip = np.array([1, -1, 1, -1, 1, -1, 1, -1, 1, -1, 1, -1, 1, -1, 1])  # y phi psi v p r dr
    assert np.abs(a[:, 1]).max() > 10  # the runs really turn
    np.testing.assert_allclose(b, a * flip, atol=1e-9)


def test_kinetic_energy_never_rises_without_thrust():
    initial = np.zeros(15)
    initial[2:12] = [50, 0.2, 0.1, 0, 2.0, 0.3, -0.2, 0.1, 0.05, 0.1]
    states = run(None, 0, commands=np.zeros((1000, 3)), initial=initial)
    kinetic = MODEL.kinetic_energy(states[:, 6:12])
    assert kinetic[-1] < 0.01 * kinetic[0]
    assert np.diff(kinetic).max() <= 1e-9


def test_step_halving_converges():
    rng = np.random.default_rng(1)
    exc = Excitation((600, 1500), (-0.26, 0.26), (-0.17, 0.17), (2, 10))
    commands = random_commands(exc, 5000, DT, rng)
    coarse = run(None, 0, u0=1.5, n0=900, commands=commands, substeps=SUBSTEPS)
    fine = run(None, 0, u0=1.5, n0=900, commands=commands, substeps=2 * SUBSTEPS)
    position = np.linalg.norm(coarse[:, :3] - fine[:, :3], axis=1).max()
    attitude = np.degrees(np.abs(coarse[:, 3:6] - fine[:, 3:6]).max())
    print(f"step halving over 500 s: {position:.2e} m, {attitude:.2e} deg")
    assert position < 0.5
    assert attitude < 1.0


def test_rotation_is_orthonormal():
    angles = np.random.default_rng(2).uniform(-1.4, 1.4, (100, 3)) * [2, 1, 2]
    rot = body_to_ned(*angles.T)
    identity = np.tile(np.eye(3), (len(angles), 1, 1))
    np.testing.assert_allclose(rot @ rot.transpose(0, 2, 1), identity, atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(rot), 1.0, atol=1e-12)


def test_euler_rate_matrix_matches_finite_differences():
    def euler(t):  # a smooth attitude history
        return np.array([0.3 * np.sin(t), 0.4 * np.sin(0.7 * t + 1), 2.0 * t])

    h = 1e-6
    for t in np.linspace(0, 5, 11):
        phi, theta, psi = euler(t)
        rot = body_to_ned(phi, theta, psi)
        rot_dot = (body_to_ned(*euler(t + h)) - body_to_ned(*euler(t - h))) / (2 * h)
        omega = rot.T @ rot_dot  # skew matrix of the body rates
        rates = np.array([omega[2, 1], omega[0, 2], omega[1, 0]])
        euler_dot = (euler(t + h) - euler(t - h)) / (2 * h)
        np.testing.assert_allclose(euler_rate_matrix(phi, theta) @ rates, euler_dot, atol=1e-6)


def test_the_batched_equations_of_motion_equal_the_simulators_row_by_row():
    from auvid.physics.batch import derivatives

    model = VehicleModel()
    rng = np.random.default_rng(0)
    states = rng.normal(0, 0.3, (50, 15))
    states[:, 6] += 1.5  # cruising
    states[:, 12] = rng.uniform(-100, 1500, 50)  # rpm, some stopped
    states[:3, 12] = 0.0
    states[:2, 6:9] = 0.0  # at rest: no hull lift
    commands = model.saturate(rng.uniform([0, -0.3, -0.3], [1500, 0.3, 0.3], (50, 3)))
    expected = np.array([model.derivatives(s, c) for s, c in zip(states, commands, strict=True)])
    np.testing.assert_allclose(
        derivatives(model, states, commands), expected, rtol=1e-12, atol=1e-12
    )


@pytest.mark.parametrize("dt", [0.05, 1.0])
def test_the_planar_pose_step_is_the_rigid_body_step_of_a_craft_in_the_plane(dt):
    rng = np.random.default_rng(0)
    attitude, velocity, rates = np.zeros((200, 3)), np.zeros((200, 3)), np.zeros((200, 3))
    attitude[:, 2], velocity[:, :2] = rng.uniform(-7, 7, 200), rng.normal(size=(200, 2))
    rates[:, 2] = rng.normal(size=200) * np.where(np.arange(200) < 100, 1e-6, 0.5)  # tiny too
    assert in_plane(attitude, velocity, rates)
    for planar, exact in zip(
        plane_step(attitude, velocity, rates, dt),
        pose_step(attitude, velocity, rates, dt),
        strict=True,
    ):
        np.testing.assert_allclose(planar, exact, atol=1e-12)
    rates[0, 1] = 1e-3  # a pitch rate: not in the plane
    assert not in_plane(attitude, velocity, rates)
