"""Fixtures shared by every test folder."""

from pathlib import Path

import pytest
from helpers import write_params


@pytest.fixture
def tiny_params(tmp_path: Path) -> Path:
    """A params.yaml small enough that every stage runs in a second or two."""
    return write_params(tmp_path / "params.yaml")
