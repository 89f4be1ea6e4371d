"""Helpers of the Control Notebooks course book.

A thin package, one module per plant and per concern; import a name from the
module that owns it (``from helpers.quadcopter import linearize_hover``).

==========================  ====================================================
module                      what it holds
==========================  ====================================================
:mod:`helpers.integrators`  hand-written Euler, RK4, explicit Runge–Kutta,
                            implicit Euler, Richardson error estimates
:mod:`helpers.simulation`   closed loops of any plant, RK4 restarted at the
                            breakpoints of discontinuous inputs
:mod:`helpers.norms`        H-infinity and H2 norms of (A, B, C, D)
:mod:`helpers.metrics`      step-response metrics, integrals and time above a
                            limit of a simulated signal
:mod:`helpers.lmi`          LMI state-feedback synthesis (loads cvxpy)
:mod:`helpers.scheduling`   the LPV chapter's mass schedule and gains
:mod:`helpers.pendulum`     the pendulum of chapters 1 and 2
:mod:`helpers.phantom`      the PHANToM arm of chapters 10 and 11
:mod:`helpers.quadcopter`   the quadcopter of chapters 12 to 19
:mod:`helpers.lie`          Lie derivatives and brackets
:mod:`helpers.phase`        phase-plane tools
:mod:`helpers.plotting`     the book's plot style
:mod:`helpers.animation`    kernel-free animations
:mod:`helpers.explorer`     kernel-free explorers: a parameter moved in the page
:mod:`helpers.claims`       the claim mechanism: every claim of the text checked
==========================  ====================================================

The top level keeps only the names every chapter uses: the integrators
:func:`euler`, :func:`rk4`, :func:`explicit_rk`, :func:`implicit_euler`, the
plot :func:`style`, :class:`DimensionError`, and the claim mechanism
:func:`claim` and :func:`claims_summary`. Submodules are loaded on first
use (``helpers.lmi`` imports cvxpy, which takes about two seconds).
"""

from importlib import import_module
from typing import Any

from ._validation import DimensionError
from .claims import claim, claims_summary
from .integrators import euler, explicit_rk, implicit_euler, rk4
from .plotting import style

__all__ = [
    "euler",
    "rk4",
    "explicit_rk",
    "implicit_euler",
    "style",
    "DimensionError",
    "claim",
    "claims_summary",
]

_SUBMODULES = frozenset(
    {
        "animation",
        "claims",
        "explorer",
        "integrators",
        "lie",
        "lmi",
        "metrics",
        "norms",
        "pendulum",
        "phantom",
        "phase",
        "plotting",
        "quadcopter",
        "scheduling",
        "simulation",
    }
)


def __getattr__(name: str) -> Any:
    if name in _SUBMODULES:
        return import_module("." + name, __name__)
    raise AttributeError(f"module 'helpers' has no attribute {name!r}")
