"""Helpers of the Control Notebooks course book.

A thin package: hand-written integrators (:mod:`helpers.integrators`), LMI
state-feedback synthesis (:mod:`helpers.lmi`), plant models shared by several
notebooks (:mod:`helpers.models`), step-response metrics
(:mod:`helpers.metrics`), Lie derivatives and brackets (:mod:`helpers.lie`),
phase-plane tools (:mod:`helpers.phase`) and the
book's plot style (:mod:`helpers.plotting`) and kernel-free animations
(:mod:`helpers.animation`).
Everything public is re-exported here: ``from helpers import rk4, style``.

:mod:`helpers.lmi` imports cvxpy, which takes about two seconds; it is loaded
on first use of one of its names, so notebooks without LMIs start quickly.
"""

from importlib import import_module
from typing import Any

from . import animation, integrators, lie, metrics, models, phase, plotting
from ._lmi_names import LMI_NAMES
from ._validation import DimensionError
from .animation import *  # noqa: F401,F403
from .integrators import *  # noqa: F401,F403
from .lie import *  # noqa: F401,F403
from .metrics import *  # noqa: F401,F403
from .models import *  # noqa: F401,F403
from .phase import *  # noqa: F401,F403
from .plotting import *  # noqa: F401,F403

# helpers.lmi's names, resolved on first use (see __getattr__); the list lives in _lmi_names.
_LAZY = dict.fromkeys(LMI_NAMES, "lmi")

__all__ = (
    ["DimensionError"]
    + animation.__all__
    + integrators.__all__
    + list(_LAZY)
    + lie.__all__
    + metrics.__all__
    + models.__all__
    + phase.__all__
    + plotting.__all__
)


def __getattr__(name: str) -> Any:
    if name == "lmi":
        return import_module(".lmi", __name__)
    if name in _LAZY:
        return getattr(import_module("." + _LAZY[name], __name__), name)
    raise AttributeError(f"module 'helpers' has no attribute {name!r}")
