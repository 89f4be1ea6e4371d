"""Rotor speeds and rotor limits of the quadcopter: the mixer's inverse and saturation.

``u = M Omega²`` with the mixer M of :func:`helpers.quadcopter.model.mixer`
(rotor numbering in :mod:`helpers.quadcopter.model`). The source states no
motor limit; :func:`rotor_speed_limit` derives one from a thrust-to-weight
ratio and :func:`saturate_rotors` clips each rotor to it.
"""

from __future__ import annotations

import numpy as np

from .._validation import DimensionError, as_finite_array
from .model import (
    QuadInputError,
    QuadParams,
    _check_params,
    _speeds_squared,
    _vector,
    mixer,
)

__all__ = [
    "rotor_inputs",
    "rotor_speeds_squared",
    "rotor_speeds",
    "rotor_speed_limit",
    "saturate_rotors",
]


def rotor_inputs(omega: object, params: QuadParams) -> np.ndarray:
    """Inputs ``u = M Omega²`` from rotor speeds.

    Parameters
    ----------
    omega : array_like, shape (4,) or (m, 4)
        Rotor speeds (magnitudes) Omega_1..Omega_4, rad/s, >= 0.
    params : QuadParams

    Returns
    -------
    ndarray, shape of omega
        ``(u1 [N], u2 [N], u3 [N], u4 [N·m])``.
    """
    w = _vector("omega", omega, 4, "rotor speeds in rad/s")
    if np.any(w < 0):
        raise QuadInputError(
            "omega must be >= 0 (speed magnitudes; the spin direction is fixed); got"
            f" {w}"
        )
    return (w**2) @ mixer(params).T


def rotor_speeds_squared(u: object, params: QuadParams) -> np.ndarray:
    """Squared rotor speeds ``Omega² = M^{-1} u`` for commanded inputs (may be negative:
    infeasible).

    Parameters
    ----------
    u : array_like, shape (4,) or (m, 4)
        ``(u1 [N], u2 [N], u3 [N], u4 [N·m])``.
    params : QuadParams

    Returns
    -------
    ndarray, shape of u
        Omega_1² .. Omega_4², rad²/s². A negative entry is a command no rotor can
        produce.
    """
    return _speeds_squared(_vector("u", u, 4, "inputs u1..u4"), _check_params(params))


def rotor_speeds(u: object, params: QuadParams) -> np.ndarray:
    """Rotor speeds ``Omega = sqrt(M^{-1} u)`` that produce the inputs u.

    Parameters
    ----------
    u : array_like, shape (4,) or (m, 4)
        ``(u1 [N], u2 [N], u3 [N], u4 [N·m])``.
    params : QuadParams

    Returns
    -------
    ndarray, shape of u
        Omega_1..Omega_4, rad/s.

    Raises
    ------
    QuadInputError
        If a squared speed is negative (the command is infeasible); use
        :func:`rotor_speeds_squared` to inspect or clip it.

    Examples
    --------
    >>> from helpers.quadcopter.model import hover_input
    >>> p = QuadParams()
    >>> rotor_speeds(hover_input(p), p).round(1)  # sqrt(m g / (4 b)) for each rotor
    array([319.4, 319.4, 319.4, 319.4])
    """
    W = rotor_speeds_squared(u, params)
    if np.any(W < 0):
        k = np.unravel_index(int(np.argmin(W)), W.shape)
        raise QuadInputError(
            f"u is infeasible: it needs Omega_{k[-1] + 1}^2 = {W[k]:.4g} rad^2/s^2 < 0"
            f" (at index {tuple(int(i) for i in k)})"
        )
    return np.sqrt(W)


def rotor_speed_limit(params: QuadParams, thrust_to_weight: float = 2.0) -> float:
    """Largest rotor speed, rad/s, for a given thrust-to-weight ratio: ``sqrt(TW m g /
    (4 b))``.

    The source states no motor limit; the chapters assume a thrust-to-weight
    ratio of 2, i.e. ``Omega_max = sqrt(2) Omega_hover = 452 rad/s``.

    Raises
    ------
    ValueError
        If ``thrust_to_weight`` is not larger than 1 (the drone could not hover).
    """
    p = _check_params(params)
    tw = float(as_finite_array("thrust_to_weight", thrust_to_weight))
    if not tw > 1.0:
        raise ValueError(f"thrust_to_weight must be > 1 (else no hover); got {tw!r}")
    return float(np.sqrt(tw * p.m * p.g / (4.0 * p.b)))


def saturate_rotors(u: object, params: QuadParams, omega_max: float) -> np.ndarray:
    """The input the rotors actually produce when each is clipped to ``0 <= Omega_i <=
    omega_max``.

    ``u_applied = M clip(M^{-1} u, 0, omega_max^2)`` with the mixer M.

    Parameters
    ----------
    u : array_like, shape (4,) or (..., 4)
        Commanded ``(u1 [N], u2 [N], u3 [N], u4 [N·m])``.
    params : QuadParams
    omega_max : float
        Rotor speed limit, rad/s.

    Returns
    -------
    ndarray, shape of u
    """
    p = _check_params(params)
    om = float(as_finite_array("omega_max", omega_max))
    if not om > 0:
        raise ValueError(f"omega_max must be positive (rad/s); got {om!r}")
    U = np.asarray(u, dtype=float)
    if U.shape[-1:] != (4,):
        raise DimensionError(
            f"u must have shape (..., 4) (inputs u1..u4); got {U.shape}"
        )
    return np.clip(_speeds_squared(U, p), 0.0, om**2) @ mixer(p).T
