"""Input checks shared by the helpers modules (private).

Every public function checks its arguments here, at the boundary, so that a
wrong shape or a NaN is reported with the argument's name, the expected and
the found value, instead of surfacing later as a cryptic numpy error.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["DimensionError", "as_finite_array", "check_shape", "check_time_grid"]


class DimensionError(ValueError):
    """An array argument has the wrong number of dimensions or the wrong shape."""


def as_finite_array(name: str, value: Any, *, dtype: Any = float) -> np.ndarray:
    """Convert ``value`` to an array and check every entry is finite.

    Parameters
    ----------
    name : str
        Argument name used in error messages.
    value : array_like
        The value to convert.
    dtype : data-type, optional
        Target dtype (default float). ``None`` keeps numpy's choice.

    Returns
    -------
    numpy.ndarray

    Raises
    ------
    ValueError
        If the value cannot be converted or holds NaN or inf.
    """
    try:
        arr = np.asarray(value, dtype=dtype)
    except (TypeError, ValueError) as exc:
        raise ValueError(
            f"{name} must be a numeric array; got {type(value).__name__}: {exc}"
        ) from None
    if not (np.issubdtype(arr.dtype, np.number) or np.issubdtype(arr.dtype, np.bool_)):
        raise ValueError(f"{name} must be a numeric array; got dtype {arr.dtype}")
    if not np.all(np.isfinite(arr)):
        bad = np.argwhere(~np.isfinite(arr))
        where = tuple(int(i) for i in bad[0]) if bad.size else ()
        raise ValueError(
            f"{name} must be finite; found {arr[where] if where else arr} at index"
            f" {where}"
        )
    return arr


def check_shape(
    name: str, arr: np.ndarray, shape: tuple[int | None, ...], hint: str = ""
) -> None:
    """Raise :class:`DimensionError` unless ``arr.shape`` matches ``shape``.

    ``None`` in ``shape`` matches any length. ``hint`` says where the expected
    size comes from, e.g. ``"(A is 12x12)"``.
    """
    ok = arr.ndim == len(shape) and all(
        s is None or s == a for s, a in zip(shape, arr.shape)
    )
    if not ok:
        want = (
            "("
            + ", ".join("any" if s is None else str(s) for s in shape)
            + ("," if len(shape) == 1 else "")
            + ")"
        )
        extra = f" {hint}" if hint else ""
        raise DimensionError(f"{name} must have shape {want}{extra}; got {arr.shape}")


def check_time_grid(t: Any, name: str = "t") -> np.ndarray:
    """Check a time grid: 1-D, at least 2 points, finite, strictly increasing.

    Returns
    -------
    numpy.ndarray, shape (N,)
        The grid as a float array.
    """
    arr = (
        np.asarray(t, dtype=float)
        if not isinstance(t, np.ndarray) or t.dtype != float
        else t
    )
    if arr.ndim != 1:
        raise DimensionError(f"{name} must be a 1-D time grid; got shape {arr.shape}")
    if arr.size < 2:
        raise ValueError(f"{name} must have at least 2 points; got {arr.size}")
    if not np.all(np.isfinite(arr)):
        k = int(np.argmax(~np.isfinite(arr)))
        raise ValueError(f"{name} must be finite; {name}[{k}] = {arr[k]}")
    steps = np.diff(arr)
    if np.any(steps <= 0):
        k = int(np.argmax(steps <= 0))
        raise ValueError(
            f"{name} must be strictly increasing; {name}[{k + 1}] = {arr[k + 1]!r} <="
            f" {name}[{k}] = {arr[k]!r}"
        )
    return arr
