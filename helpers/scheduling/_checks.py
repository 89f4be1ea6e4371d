"""The error class and the argument checks shared by the scheduling modules."""

from __future__ import annotations

import numpy as np

from .._validation import DimensionError, as_finite_array
from ..quadcopter.model import QuadParams

__all__ = ["SchedulingError"]


class SchedulingError(ValueError):
    """A bad argument of a scheduling helper (the message names it)."""


def _check_params(params: object) -> QuadParams:
    if not isinstance(params, QuadParams):
        raise TypeError(f"params must be a QuadParams; got {type(params).__name__}")
    return params


def _masses(name: str, masses: object) -> tuple[float, ...]:
    arr = np.atleast_1d(as_finite_array(name, masses))
    if arr.ndim != 1 or arr.size == 0:
        raise DimensionError(
            f"{name} must be a non-empty sequence of masses in kg; got shape "
            f"{arr.shape}"
        )
    if np.any(arr <= 0):
        raise SchedulingError(f"{name} must be positive masses in kg; got {arr}")
    return tuple(float(m) for m in arr)
