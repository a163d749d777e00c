"""The KVLCC2 tank trials the project carries, and the reader of their format."""

import hashlib

import numpy as np
import pytest
from helpers import REPO

from auvid.data.hsva import COLUMNS, read_hsva
from auvid.errors import AuvidError

TRIALS = REPO / "data/external/kvlcc2_hsva"


def test_the_project_copy_is_the_published_data():
    sums = dict(reversed(line.split()) for line in (TRIALS / "SHA256SUMS").read_text().splitlines())
    assert len(sums) == 9
    for name, digest in sums.items():
        assert hashlib.sha256((TRIALS / name).read_bytes()).hexdigest() == digest, name


@pytest.mark.parametrize("path", sorted(TRIALS.glob("*.dat")), ids=lambda p: p.stem)
def test_a_trial_reads_in_si_units_with_consistent_kinematics(path):
    trial = read_hsva(path)
    assert list(trial.columns) == COLUMNS and not trial.isna().any().any()
    assert np.allclose(np.diff(trial["t"]), 0.05)
    heading_rate = np.gradient(np.unwrap(trial["psi"]), trial["t"])
    assert np.abs(heading_rate - trial["r"]).mean() < 1e-3  # rad/s: the yaw rate, in radians
    psi = trial["psi"]
    north = np.cos(psi) * trial["u"] - np.sin(psi) * trial["v"]  # body velocities rotated back
    assert np.abs(np.gradient(trial["x"], trial["t"]) - north).mean() < 1e-3
    assert trial["u"].iloc[0] == pytest.approx(1.18, abs=0.01)  # m/s, the approach speed
    assert trial["n"].mean() == pytest.approx(10.23, abs=0.01)  # rev/s, held constant
    assert np.abs(trial["delta_r"]).max() < np.radians(36)


def test_a_malformed_trial_names_the_file_and_line(tmp_path):
    lines = (TRIALS / "HSVA_CPMC_KVLCC2_Z_20_05.dat").read_bytes().splitlines()
    bad = tmp_path / "bad.dat"
    bad.write_bytes(b"\n".join(lines[:6] + [lines[6].replace(b"10.229500000", b"n/a")]))
    with pytest.raises(AuvidError, match=r"bad.dat, line 7: n is not a number"):
        read_hsva(bad)
    short = tmp_path / "short.dat"
    short.write_bytes(b"\n".join(lines[:4] + [b"0.0 1.0 2.0"]))
    with pytest.raises(AuvidError, match="3 columns where an HSVA trial has 12"):
        read_hsva(short)
