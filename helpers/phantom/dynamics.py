"""Euler–Lagrange dynamics of the PHANToM arm, ``D(q) q'' + C(q, q') q' + G(q) = tau``.

Closed forms generated with sympy (notebook ``10-phantom-arm-model``; frames,
parameters and the erratum on ``C`` in :mod:`helpers.phantom.kinematics`):
inertia, Coriolis, gravity, energies, inverse dynamics, ``D^{-1} r`` and the
right-hand side :func:`phantom` in the signature ``f(t, x, u, params)``.
"""

from __future__ import annotations

import math

import numpy as np

from .._validation import DimensionError
from .kinematics import PhantomParams, _check_params, _Coef, _vec

__all__ = [
    "phantom",
    "phantom_inertia",
    "phantom_coriolis",
    "phantom_gravity",
    "phantom_potential",
    "phantom_energy",
    "phantom_inverse_dynamics",
    "phantom_inertia_solve",
]


def _terms(c: _Coef, q2, q3, xp):
    """Entries of D, C and G that depend on q: (d11, d23, e2, e3, h, G2, G3).

    ``e2 = dD11/dq2``, ``e3 = dD11/dq3`` and ``h = ½ l1 K cos(q2 - q3)`` build C.
    ``q2, q3`` are floats (``xp = math``) or arrays (``xp = numpy``).
    """
    s2, c2, s3, c3 = xp.sin(q2), xp.cos(q2), xp.sin(q3), xp.cos(q3)
    d11 = (
        c.a0 + c.a2 * (c2 * c2 - s2 * s2) + c.a3 * (c3 * c3 - s3 * s3) + c.kc * c2 * s3
    )
    d23 = -c.b * (s2 * c3 - c2 * s3)  # -b sin(q2 - q3)
    e2 = -4 * c.a2 * s2 * c2 - c.kc * s2 * s3  # -2 a2 sin 2q2 - kc s2 s3
    e3 = -4 * c.a3 * s3 * c3 + c.kc * c2 * c3
    h = c.b * (c2 * c3 + s2 * s3)  # b cos(q2 - q3)
    return d11, d23, e2, e3, h, c.g2 * c2, c.g3 * s3


def _coriolis_times(e2, e3, h, w1, w2, w3, v1, v2, v3):
    """The three entries of ``C(q, w) v`` (C from the Christoffel symbols, see
    phantom_coriolis)."""
    return (
        0.5 * (e2 * w2 + e3 * w3) * v1 + 0.5 * e2 * w1 * v2 + 0.5 * e3 * w1 * v3,
        -0.5 * e2 * w1 * v1 + h * w3 * v3,
        -0.5 * e3 * w1 * v1 - h * w2 * v2,
    )


def _inertia_solve(c: _Coef, d11, d23, r1, r2, r3):
    """``D⁻¹ r`` by the block structure of D: a division for joint 1, a 2×2 inverse for
    joints 2–3."""
    det = c.d22 * c.d33 - d23 * d23
    return r1 / d11, (c.d33 * r2 - d23 * r3) / det, (c.d22 * r3 - d23 * r2) / det


def _split(name: str, arr: np.ndarray, n: int):
    """(components, batched?): floats for one vector, arrays (last axis split off) for a
    batch."""
    if arr.shape == (n,):
        return arr.tolist(), False
    if arr.ndim < 1 or arr.shape[-1] != n:
        raise DimensionError(
            f"{name} must have shape ({n},) or (..., {n}); got {arr.shape}"
        )
    return [arr[..., i] for i in range(n)], True


def _floats(z: object, n: int):
    """``z.tolist()`` when z is already one float vector of length n (the fast path),
    else None."""
    if type(z) is np.ndarray and z.shape == (n,) and z.dtype == np.float64:
        return z.tolist()
    return None


def _join(parts, batched: bool) -> np.ndarray:
    return (
        np.stack(np.broadcast_arrays(*parts), axis=-1)
        if batched
        else np.array(parts, dtype=float)
    )


def phantom_inertia(q: object, params: PhantomParams) -> np.ndarray:
    """Inertia matrix ``D(q)`` (symmetric positive definite; block diagonal, ``D12 = D13
    = 0``).

    ``D11 = a0 + a2 cos 2q2 + a3 cos 2q3 + l1 K cos q2 sin q3``, ``D22``, ``D33``
    constant,
    ``D23 = -½ l1 K sin(q2 - q3)``, with ``K = l2 m_a + l3 m_c`` and the constants
    a0, a2, a3 of Çavuşoğlu et al. (2002).

    Parameters
    ----------
    q : array_like, shape (3,) or (..., 3)
        Joint angles, rad.
    params : PhantomParams

    Returns
    -------
    ndarray, shape (..., 3, 3)
        kg·m².
    """
    c = _check_params(params)._c
    q = _vec("q", q)
    d11, d23, *_ = _terms(c, q[..., 1], q[..., 2], np)
    D = np.zeros(q.shape[:-1] + (3, 3))
    D[..., 0, 0] = d11
    D[..., 1, 1] = c.d22
    D[..., 2, 2] = c.d33
    D[..., 1, 2] = D[..., 2, 1] = d23
    return D


def phantom_coriolis(q: object, dq: object, params: PhantomParams) -> np.ndarray:
    """Coriolis/centrifugal matrix ``C(q, q')`` from the Christoffel symbols of D.

    ``C[k, j] = sum_i ½ (dD_kj/dq_i + dD_ki/dq_j - dD_ij/dq_k) q'_i``; with this
    choice ``D' - 2C`` is skew-symmetric. Non-zero entries, with
    ``e2 = dD11/dq2``, ``e3 = dD11/dq3`` and ``h = ½ l1 K cos(q2 - q3)``::

        C11 = ½ (e2 q'2 + e3 q'3)   C12 = ½ e2 q'1   C13 = ½ e3 q'1
        C21 = -½ e2 q'1             C23 = h q'3
        C31 = -½ e3 q'1             C32 = -h q'2      (not +h q'2: erratum PH-1)

    Parameters
    ----------
    q : array_like, shape (3,) or (..., 3)
        Joint angles, rad.
    dq : array_like, shape (3,) or (..., 3)
        Joint velocities, rad/s (broadcast against q).
    params : PhantomParams

    Returns
    -------
    ndarray, shape (..., 3, 3)
        kg·m²/s.
    """
    c = _check_params(params)._c
    q, dq = np.broadcast_arrays(_vec("q", q), _vec("dq", dq))
    _, _, e2, e3, h, _, _ = _terms(c, q[..., 1], q[..., 2], np)
    w1, w2, w3 = dq[..., 0], dq[..., 1], dq[..., 2]
    C = np.zeros(q.shape[:-1] + (3, 3))
    C[..., 0, 0] = 0.5 * (e2 * w2 + e3 * w3)
    C[..., 0, 1] = 0.5 * e2 * w1
    C[..., 0, 2] = 0.5 * e3 * w1
    C[..., 1, 0] = -0.5 * e2 * w1
    C[..., 1, 2] = h * w3
    C[..., 2, 0] = -0.5 * e3 * w1
    C[..., 2, 1] = -h * w2
    return C


def phantom_gravity(q: object, params: PhantomParams) -> np.ndarray:
    """Gravity torque ``G(q) = dU/dq = (0, g2 cos q2, g3 sin q3)``.

    Parameters
    ----------
    q : array_like, shape (3,) or (..., 3)
        Joint angles, rad.
    params : PhantomParams

    Returns
    -------
    ndarray, shape of q
        N·m.
    """
    c = _check_params(params)._c
    q = _vec("q", q)
    return np.stack(
        [np.zeros(q.shape[:-1]), c.g2 * np.cos(q[..., 1]), c.g3 * np.sin(q[..., 2])],
        axis=-1,
    )


def phantom_potential(q: object, params: PhantomParams) -> np.ndarray:
    """Potential energy ``U(q) = g2 sin q2 - g3 cos q3`` (zero at q2 = 0, q3 = π/2), J.

    Parameters
    ----------
    q : array_like, shape (3,) or (..., 3)
        Joint angles, rad.
    params : PhantomParams

    Returns
    -------
    ndarray, shape q.shape[:-1]
    """
    c = _check_params(params)._c
    q = _vec("q", q)
    return c.g2 * np.sin(q[..., 1]) - c.g3 * np.cos(q[..., 2])


def phantom_energy(x: object, params: PhantomParams) -> np.ndarray:
    """Total energy ``E = ½ q'ᵀ D(q) q' + U(q)`` of the state ``x = (q, q')``, J.

    Parameters
    ----------
    x : array_like, shape (6,) or (..., 6)
        State ``(q [rad], q' [rad/s])``.
    params : PhantomParams

    Returns
    -------
    ndarray, shape x.shape[:-1]
    """
    x = _vec("x", x, 6)
    q, dq = x[..., :3], x[..., 3:]
    D = phantom_inertia(q, params)
    return 0.5 * np.einsum("...i,...ij,...j->...", dq, D, dq) + phantom_potential(
        q, params
    )


def phantom_inverse_dynamics(
    q: object, dq: object, v: object, a: object, params: PhantomParams
) -> np.ndarray:
    """``D(q) a + C(q, q') v + G(q)``: the torque of the model-based laws (Slotine–Li's
    ``Y_r Θ``).

    With ``v = q'`` and ``a = q''`` it is the inverse dynamics of the arm;
    with ``v = q'_r`` and ``a = q''_r`` (reference velocity and acceleration)
    it is the feed-forward of the Slotine–Li law.

    Parameters
    ----------
    q : array_like, shape (3,) or (..., 3)
        Joint angles, rad.
    dq : array_like, shape (3,) or (..., 3)
        Joint velocities in ``C(q, q')``, rad/s.
    v : array_like, shape (3,) or (..., 3)
        Velocity multiplied by C, rad/s.
    a : array_like, shape (3,) or (..., 3)
        Acceleration multiplied by D, rad/s².
    params : PhantomParams

    Returns
    -------
    ndarray, shape (3,) or the broadcast batch shape + (3,)
        N·m. One configuration (all four of shape (3,)) is evaluated on floats.
    """
    c = _check_params(params)._c
    fast = [_floats(z, 3) for z in (q, dq, v, a)]
    if None not in fast:  # one configuration: floats and math
        (_, q2, q3), (w1, w2, w3), (v1, v2, v3), (a1, a2, a3) = fast
        batched = False
    else:
        q, dq, v, a = (np.asarray(z, dtype=float) for z in (q, dq, v, a))
        (_, q2, q3), _ = _split("q", q, 3)
        (w1, w2, w3), _ = _split("dq", dq, 3)
        (v1, v2, v3), _ = _split("v", v, 3)
        (a1, a2, a3), _ = _split("a", a, 3)
        batched = any(z.shape != (3,) for z in (q, dq, v, a))
    d11, d23, e2, e3, h, G2, G3 = _terms(c, q2, q3, np if batched else math)
    cv1, cv2, cv3 = _coriolis_times(e2, e3, h, w1, w2, w3, v1, v2, v3)
    return _join(
        (
            d11 * a1 + cv1,
            c.d22 * a2 + d23 * a3 + cv2 + G2,
            d23 * a2 + c.d33 * a3 + cv3 + G3,
        ),
        batched,
    )


def phantom_inertia_solve(q: object, r: object, params: PhantomParams) -> np.ndarray:
    """``D(q)⁻¹ r``, in closed form from the block structure of D.

    Parameters
    ----------
    q : array_like, shape (3,) or (..., 3)
        Joint angles, rad.
    r : array_like, shape (3,) or (..., 3)
        Right-hand side (a torque, N·m, gives an acceleration, rad/s²).
    params : PhantomParams

    Returns
    -------
    ndarray, shape (3,) or the broadcast batch shape + (3,)
    """
    c = _check_params(params)._c
    fq, fr = _floats(q, 3), _floats(r, 3)
    if fq is not None and fr is not None:  # one configuration: floats and math
        (_, q2, q3), (r1, r2, r3), batched = fq, fr, False
    else:
        q, r = np.asarray(q, dtype=float), np.asarray(r, dtype=float)
        batched = q.shape != (3,) or r.shape != (3,)
        (_, q2, q3), _ = _split("q", q, 3)
        (r1, r2, r3), _ = _split("r", r, 3)
    d11, d23, *_ = _terms(c, q2, q3, np if batched else math)
    return _join(_inertia_solve(c, d11, d23, r1, r2, r3), batched)


def phantom(t: float, x: object, u: object, params: PhantomParams) -> np.ndarray:
    """Plant ``x' = (q', D(q)⁻¹ [tau - C(q, q') q' - G(q) - b q'])`` with ``x = (q,
    q')``.

    Parameters
    ----------
    t : float
        Time, s (unused: the plant is time-invariant).
    x : array_like, shape (6,) or (m, 6)
        State ``(q [rad], q' [rad/s])``.
    u : array_like, shape (3,) or (m, 3)
        Joint torques tau, N·m (broadcast against the batch).
    params : PhantomParams

    Returns
    -------
    ndarray, shape of x
        ``(q', q'')``.

    Examples
    --------
    The arm at rest at q = 0 held by the gravity torque stays at rest:

    >>> import numpy as np
    >>> p = PhantomParams()
    >>> x0 = np.zeros(6)
    >>> bool(np.allclose(phantom(0.0, x0, phantom_gravity(x0[:3], p), p), 0.0))
    True
    """
    p = _check_params(params)
    c = p._c
    fx, fu = _floats(x, 6), _floats(u, 3)
    if fx is not None and fu is not None:  # one state: floats and math
        (_, q2, q3, w1, w2, w3), (u1, u2, u3), batched = fx, fu, False
    else:
        x = np.asarray(x, dtype=float)
        u = np.asarray(u, dtype=float)
        if x.ndim not in (1, 2) or x.shape[-1] != 6:
            raise DimensionError(f"x must have shape (6,) or (m, 6); got {x.shape}")
        if u.ndim not in (1, 2) or u.shape[-1] != 3:
            raise DimensionError(f"u must have shape (3,) or (m, 3); got {u.shape}")
        batched = x.ndim == 2 or u.ndim == 2
        (_, q2, q3, w1, w2, w3), _ = _split("x", x, 6)
        (u1, u2, u3), _ = _split("u", u, 3)
    d11, d23, e2, e3, h, G2, G3 = _terms(c, q2, q3, np if batched else math)
    cw1, cw2, cw3 = _coriolis_times(e2, e3, h, w1, w2, w3, w1, w2, w3)
    b = p.damping
    dd = _inertia_solve(
        c, d11, d23, u1 - cw1 - b * w1, u2 - cw2 - G2 - b * w2, u3 - cw3 - G3 - b * w3
    )
    return _join((w1, w2, w3) + dd, batched)
