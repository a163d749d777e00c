"""Every model family, by name: importing this module loads (and so registers) each one."""

from auvid.models import graybox, hybrid, lstm  # noqa: F401  (each registers its family on import)
from auvid.models.base import Family, registered


def family_class(kind: str) -> type[Family]:
    """The family class named `kind` (`lstm`, `hybrid`, ...)."""
    return registered(kind)
