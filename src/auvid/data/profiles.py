"""The channels a vehicle's log has (`prepare.profile`, docs/definitions.md "Profiles").

The pipeline works on the 12 states and 3 commands of a 6-DOF craft. A log declares which of
them it records: `auv6` (all of them, the simulated Sailfish), `surface` (a ship in the
horizontal plane: x y psi, u v r, propeller and rudder), or a list of the channels. A channel
outside the declaration is not read: it is set to 0, the motion a craft that does not record it
is taken not to have (a surface ship's depth, pitch, roll, heave and their rates), so that every
model and the kinematics run unchanged; and it is never scored: every error over states (one-
step, per group, multi-step) is over the declared states only, and tables and figures leave the
others out.
"""

import numpy as np

from auvid.errors import AuvidError
from auvid.physics.vehicle import CONTROL_NAMES, STATE_GROUPS, STATE_NAMES

PROFILES = {
    "auv6": STATE_NAMES + CONTROL_NAMES,
    "surface": ("x", "y", "psi", "u", "v", "r", "n", "delta_r"),
}
REQUIRED = ("x", "y", "psi")  # the horizontal pose: the multi-step scores compare positions


def declared(profile: str | list[str]) -> tuple[str, ...]:
    """The states and commands of a profile (a name or a list), in the log format's order; an
    invalid `prepare.profile` raises AuvidError naming it and the fix."""
    try:
        names = PROFILES[profile] if isinstance(profile, str) else check(profile)
    except (KeyError, ValueError) as exc:
        hint = f"use {' or '.join(PROFILES)}, or a list" if isinstance(exc, KeyError) else exc
        raise AuvidError(f"params.yaml: prepare.profile = {profile!r}: {hint}") from None
    return tuple(c for c in STATE_NAMES + CONTROL_NAMES if c in names)


def check(profile: list[str]) -> list[str]:
    """A list of channels validated: known channels, each once, that hold the horizontal pose
    and a channel of every state group and of the commands."""
    known = STATE_NAMES + CONTROL_NAMES
    unknown = [c for c in profile if c not in known]
    if unknown:
        raise ValueError(f"{unknown[0]!r} is not a channel; channels are {' '.join(known)}")
    if len(set(profile)) != len(profile):
        raise ValueError("lists a channel twice; give each once")
    lacking = [c for c in REQUIRED if c not in profile]
    lacking += [
        f"one of {' '.join(names)}"
        for names in (*STATE_GROUPS.values(), CONTROL_NAMES)
        if not set(profile) & set(names)
    ]
    if lacking:
        raise ValueError(
            f"lacks {'; '.join(lacking)}: a profile holds {' '.join(REQUIRED)}, a velocity, a "
            "rate and a command"
        )
    return profile


def present_states(profile: str | list[str]) -> np.ndarray:
    """Which of the 12 states (STATE_NAMES order) the profile declares."""
    return np.isin(STATE_NAMES, declared(profile))
