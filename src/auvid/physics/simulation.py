"""Fixed-step RK4 simulation of the vehicle under piecewise-constant random excitation.

Commands are held over each data interval dt; the integrator takes `substeps` RK4 steps inside it
(docs/vehicle.md: never integrate at h = dt). A weak depth/pitch-hold loop is added to the random
stern-plane command so that long runs stay in the envelope; the sum is what the log records.
"""

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd
from tqdm import tqdm

from auvid.errors import AuvidError
from auvid.params import Change as ChangeParams
from auvid.params import Noise as NoiseParams
from auvid.params import Simulate as SimulateParams
from auvid.physics.vehicle import CONTROL_NAMES, STATE_GROUPS, STATE_NAMES, Sailfish, VehicleModel

CHANGED_STREAM = (
    3  # a seed's random stream of its changed-vehicle trial (after ident, test, faults)
)


class EnvelopeError(AuvidError):
    """The simulated vehicle left its operating envelope (steep pitch, surfacing, or blow-up)."""


@dataclass(frozen=True)
class Excitation:
    rpm: tuple[float, float]
    rudder_rad: tuple[float, float]
    stern_rad: tuple[float, float]
    hold_s: tuple[float, float]


@dataclass(frozen=True)
class DepthHold:
    """delta_s += -depth_gain * (z - z_ref) + pitch_gain * theta (rad/m, rad/rad)."""

    z_ref: float
    depth_gain: float
    pitch_gain: float

    def stern_correction(self, state: np.ndarray) -> float:
        return -self.depth_gain * (state[2] - self.z_ref) + self.pitch_gain * state[4]


@dataclass(frozen=True)
class Envelope:
    max_pitch_rad: float
    min_depth_m: float


def rk4_step(f: Callable, state: np.ndarray, command: np.ndarray, h: float) -> np.ndarray:
    k1 = f(state, command)
    k2 = f(state + 0.5 * h * k1, command)
    k3 = f(state + 0.5 * h * k2, command)
    k4 = f(state + h * k3, command)
    return state + (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)


def random_commands(exc: Excitation, n_samples: int, dt: float, rng: np.random.Generator):
    """(n_samples, 3) piecewise-constant commands; each channel holds for its own random time,
    rounded to a whole number of samples."""
    lo_hold = max(1, round(exc.hold_s[0] / dt))
    hi_hold = max(lo_hold, round(exc.hold_s[1] / dt))
    out = np.empty((n_samples, 3))
    for j, (lo, hi) in enumerate([exc.rpm, exc.rudder_rad, exc.stern_rad]):
        k = 0
        while k < n_samples:
            hold = int(rng.integers(lo_hold, hi_hold + 1))
            out[k : k + hold, j] = rng.uniform(lo, hi)
            k += hold
    return out


def simulate(
    model: VehicleModel,
    initial: np.ndarray,
    commands: np.ndarray,
    dt: float,
    substeps: int,
    depth_hold: DepthHold | None = None,
    envelope: Envelope | None = None,
    progress: str | None = None,
    changed: tuple[int, VehicleModel] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Integrate from `initial` (15 numbers) under `commands` (N, 3), one row held per sample;
    with `changed` (k, other model), the vehicle is the other model from sample k on.

    Returns the states at the N sample times (N, 15) and the commands actually applied (N, 3),
    which include the depth-hold correction and are clipped to the actuator limits.
    """
    states = np.empty((len(commands), 15))
    applied = np.empty_like(commands, dtype=float)
    state = np.asarray(initial, dtype=float).copy()
    h = dt / substeps
    for k in tqdm(range(len(commands)), desc=progress, disable=progress is None, mininterval=1):
        if changed is not None and k == changed[0]:
            model = changed[1]
        _check_envelope(state, k * dt, envelope)
        states[k] = state
        command = np.array(commands[k], dtype=float)
        if depth_hold is not None:
            command[2] += depth_hold.stern_correction(state)
        command = model.saturate(command)
        applied[k] = command
        for _ in range(substeps):
            state = rk4_step(model.derivatives, state, command, h)
    return states, applied


def _check_envelope(state: np.ndarray, t: float, envelope: Envelope | None) -> None:
    if not np.all(np.isfinite(state)):
        raise EnvelopeError(f"simulation blew up at t = {t:.1f} s (non-finite state)")
    if envelope is None:
        return
    if abs(state[4]) > envelope.max_pitch_rad:
        raise EnvelopeError(
            f"pitch reached {np.degrees(state[4]):.1f} deg at t = {t:.1f} s, beyond "
            f"simulate.envelope.max_pitch_deg = {np.degrees(envelope.max_pitch_rad):.0f}; narrow "
            "simulate.excitation.stern_deg or raise simulate.depth_hold.pitch_gain"
        )
    if state[2] < envelope.min_depth_m:
        raise EnvelopeError(
            f"depth reached {state[2]:.1f} m at t = {t:.1f} s, above "
            f"simulate.envelope.min_depth_m = {envelope.min_depth_m}; raise "
            "simulate.depth_hold.depth_gain or simulate.depth_hold.z_ref"
        )


def to_log(states: np.ndarray, commands: np.ndarray, dt: float) -> pd.DataFrame:
    """A trajectory as a table in the log format (t, 12 states, 3 commands; SI units)."""
    table = pd.DataFrame(states[:, :12], columns=list(STATE_NAMES))
    table.insert(0, "t", np.arange(len(states)) * dt)
    for j, name in enumerate(CONTROL_NAMES):
        table[name] = commands[:, j]
    return table


def simulate_trial(
    model: VehicleModel,
    cfg: SimulateParams,
    n_samples: int,
    rng: np.random.Generator,
    name: str,
    changed: tuple[int, VehicleModel] | None = None,
) -> pd.DataFrame:
    """One random-excitation trial from the `simulate` params: the noise-free truth log (the
    vehicle becomes `changed[1]` at sample `changed[0]`, if given)."""
    exc = cfg.excitation
    excitation = Excitation(
        rpm=tuple(exc.rpm),
        rudder_rad=tuple(np.radians(exc.rudder_deg)),
        stern_rad=tuple(np.radians(exc.stern_deg)),
        hold_s=tuple(exc.hold_s),
    )
    commands = random_commands(excitation, n_samples, cfg.dt, rng)
    initial = np.zeros(15)
    initial[[2, 6, 12]] = cfg.initial.z, cfg.initial.u, cfg.initial.n
    hold = cfg.depth_hold
    envelope = Envelope(np.radians(cfg.envelope.max_pitch_deg), cfg.envelope.min_depth_m)
    try:
        states, applied = simulate(
            model,
            initial,
            commands,
            cfg.dt,
            cfg.substeps,
            DepthHold(hold.z_ref, hold.depth_gain, hold.pitch_gain),
            envelope,
            progress=f"simulate {name}",
            changed=changed,
        )
    except EnvelopeError as exc:
        raise EnvelopeError(f"{name} trajectory: {exc}") from None
    return to_log(states, applied, cfg.dt)


def changed_trial(
    cfg: SimulateParams, change: ChangeParams, seed: int
) -> tuple[pd.DataFrame, pd.DataFrame, int]:
    """The changed-vehicle trial of `seed` (its own random stream, CHANGED_STREAM): the truth,
    the recorded log and the sample at which the vehicle becomes `changed_vehicle(change)`."""
    rng = np.random.default_rng([seed, CHANGED_STREAM])
    at = round(change.at_s / cfg.dt)
    changed = (at, changed_vehicle(change))
    truth = simulate_trial(VehicleModel(), cfg, change.samples, rng, "changed", changed)
    return truth, add_sensor_noise(truth, cfg.noise, rng), at


def add_sensor_noise(truth: pd.DataFrame, noise: NoiseParams, rng: np.random.Generator):
    """The recorded log: truth plus white noise per sensor group; commands are recorded exactly."""
    recorded = truth.copy()
    for group, names in STATE_GROUPS.items():
        sigma = getattr(noise, group)
        recorded[list(names)] += rng.normal(0.0, sigma, (len(truth), len(names)))
    return recorded


def changed_vehicle(change: ChangeParams) -> VehicleModel:
    """The vehicle after `simulate.change`: propeller thrust (K_T) and rudder lift (CL_delta)
    scaled, and a payload that scales the rigid-body mass and inertia while the hull's
    hydrodynamics (added mass, damping) and its righting moment stay as they were."""
    base = Sailfish()
    hull = VehicleModel(base)
    scale = change.mass
    vehicle = VehicleModel(
        replace(
            base,
            k_t=tuple(change.thrust * k for k in base.k_t),
            cl_delta_rudder=change.rudder * base.cl_delta_rudder,
            mass_kg=scale * base.mass_kg,
            inertia_cg_kgm2=tuple(scale * i for i in base.inertia_cg_kgm2),
        )
    )
    vehicle.added_mass, vehicle.linear_damping = hull.added_mass, hull.linear_damping
    vehicle.righting_nm = hull.righting_nm
    vehicle.mass = vehicle.m_rb + np.diag(hull.added_mass)
    vehicle.mass_inv = np.linalg.inv(vehicle.mass)
    return vehicle
