"""PHANToM Premium 1.5 haptic arm: parameters and kinematics.

The three-joint model of Çavuşoğlu, Feygin & Tendick (2002), with their
numerical parameters, in their frame: the origin is the tip position at
``q = 0``, ``x`` is lateral, ``y`` points up and ``z`` towards the user; the
shoulder (where joint axes 1 and 2 meet) is at ``(0, l2, -l1)``.

* ``q1`` turns the base about the vertical axis;
* ``q2`` is the elevation of the proximal link (length ``l1``) above the horizontal;
* ``q3`` is the *absolute* angle of the distal link (length ``l2``), measured from
  the downward vertical (the parallelogram drive makes it absolute).

The dynamics ``D(q) q'' + C(q, q') q' + G(q) = tau`` are written out in closed
form. They were generated with sympy from the kinetic and potential energies of
the five bodies (notebook ``10-phantom-arm-model`` shows the derivation), with
``C`` built from the Christoffel symbols of ``D``; ``tests/test_phantom.py``
re-derives everything symbolically and compares. Do not replace ``C`` by the
one printed in the public code transcriptions of the model: their ``C[2, 1]``
has the wrong sign (erratum PH-1), which breaks the skew symmetry of
``D' - 2C`` and makes the free arm gain energy.

Every function accepts one configuration (last axis of length 3, or 6 for a
state) or any batch of them (leading axes), as the batched integrators of
:mod:`helpers.integrators` need.

References
----------
M. C. Çavuşoğlu, D. Feygin and F. Tendick, "A critical study of the mechanical
and electrical properties of the PHANToM haptic interface and improvements for
high performance control", *Presence* 11(6), 555–568, 2002.
M. W. Spong, S. Hutchinson and M. Vidyasagar, *Robot Modeling and Control*,
Wiley, 2006, §7.3 (Christoffel symbols) and §7.5 (skew symmetry).
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import NamedTuple

import numpy as np

from .._validation import DimensionError, as_finite_array

__all__ = [
    "PhantomParams",
    "WorkspaceError",
    "phantom_fk",
    "phantom_jacobian",
    "phantom_jacobian_dot",
    "phantom_ik",
]


class WorkspaceError(ValueError):
    """A task-space point is out of the arm's reach or on a kinematic singularity."""


@dataclass(frozen=True)
class PhantomParams:
    """Kinematic and inertial parameters of the PHANToM Premium 1.5.

    Defaults are the values of Çavuşoğlu, Feygin & Tendick (2002), as
    transcribed in the public ``mahilab/Phantom`` code (``matlab/cavusoglu.m``).
    Bodies: ``a`` is the distal link (centre of mass at ``l2/2``), ``c`` the
    parallelogram link parallel to the proximal link (centre of mass at
    ``l1/2``, offset ``l3`` along the distal direction), ``be`` the body driven
    by ``q2`` (centre of mass at ``l5`` along the proximal link, negative: on
    the counterweight side), ``df`` the body driven by ``q3`` (centre of mass at
    ``-l6`` along the distal direction). The inertias of ``a`` and ``c`` are
    about their centres of mass; those of ``be``, ``df`` and the base are
    about the shoulder, the point they turn about. Axes of an inertia: ``xx``
    is the joint axis (horizontal), ``yy`` the body axis that is vertical at
    zero angle, ``zz`` the third.

    Attributes
    ----------
    l1, l2 : float
        Proximal and distal link lengths, m.
    l3, l5, l6 : float
        Offsets of the centres of mass of ``c``, ``be`` and ``df``, m.
    m_a, m_c, m_be, m_df : float
        Masses, kg.
    I_axx, I_ayy, I_azz, I_cxx, I_cyy, I_czz, I_bexx, I_beyy, I_bezz,
    I_dfxx, I_dfyy, I_dfzz, I_baseyy : float
        Principal moments of inertia, kg·m².
    g : float
        Gravitational acceleration (acting along −y), m/s². 0 switches gravity off.
    damping : float
        Viscous friction at each joint, N·m·s/rad (0 in the published model).
    """

    l1: float = 0.215
    l2: float = 0.170
    l3: float = 0.0325
    l5: float = -0.0368
    l6: float = 0.0527
    m_a: float = 0.0202
    m_c: float = 0.0249
    m_be: float = 0.2359
    m_df: float = 0.1906
    I_axx: float = 0.4864e-4
    I_ayy: float = 0.001843e-4
    I_azz: float = 0.4864e-4
    I_cxx: float = 0.959e-4
    I_cyy: float = 0.959e-4
    I_czz: float = 0.0051e-4
    I_bexx: float = 11.09e-4
    I_beyy: float = 10.06e-4
    I_bezz: float = 0.591e-4
    I_dfxx: float = 7.11e-4
    I_dfyy: float = 0.629e-4
    I_dfzz: float = 6.246e-4
    I_baseyy: float = 11.87e-4
    g: float = 9.81
    damping: float = 0.0

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if not (
                isinstance(v, (int, float, np.floating, np.integer)) and np.isfinite(v)
            ):
                raise ValueError(
                    f"PhantomParams.{f.name} must be a finite number; got {v!r}"
                )
            if f.name in ("l1", "l2") or f.name.startswith("m_"):
                if not v > 0:
                    raise ValueError(
                        f"PhantomParams.{f.name} must be positive; got {v!r}"
                    )
            elif f.name.startswith("I_") or f.name in ("g", "damping"):
                if v < 0:
                    raise ValueError(f"PhantomParams.{f.name} must be >= 0; got {v!r}")

        object.__setattr__(self, "_c", _coef(self))

    @property
    def reach(self) -> float:
        """Largest shoulder-to-tip distance ``l1 + l2``, m."""
        return self.l1 + self.l2

    @property
    def shoulder(self) -> np.ndarray:
        """Shoulder position ``(0, l2, -l1)`` in the base frame, m, shape (3,)."""
        return np.array([0.0, self.l2, -self.l1])


class _Coef(NamedTuple):
    a0: float  # D11 = a0 + a2 cos 2q2 + a3 cos 2q3 + kc cos q2 sin q3   [kg m²]
    a2: float
    a3: float
    kc: float
    b: float  # D23 = -b sin(q2 - q3)                                      [kg m²]
    d22: float
    d33: float
    g2: float  # U = g2 sin q2 - g3 cos q3                                  [N m]
    g3: float


def _coef(p: PhantomParams) -> _Coef:
    """The lumped constants of D, C, G and U (closed form from the sympy derivation)."""
    K = p.l2 * p.m_a + p.l3 * p.m_c
    a0 = (
        4 * p.I_ayy
        + 4 * p.I_azz
        + 8 * p.I_baseyy
        + 4 * p.I_beyy
        + 4 * p.I_bezz
        + 4 * p.I_cyy
        + 4 * p.I_czz
        + 4 * p.I_dfyy
        + 4 * p.I_dfzz
        + 4 * p.l1**2 * p.m_a
        + p.l2**2 * p.m_a
        + p.l1**2 * p.m_c
        + 4 * p.l3**2 * p.m_c
    ) / 8
    a2 = (
        4 * p.I_beyy
        - 4 * p.I_bezz
        + 4 * p.I_cyy
        - 4 * p.I_czz
        + p.l1**2 * (4 * p.m_a + p.m_c)
    ) / 8
    a3 = (
        4 * p.I_ayy
        - 4 * p.I_azz
        + 4 * p.I_dfyy
        - 4 * p.I_dfzz
        - p.l2**2 * p.m_a
        - 4 * p.l3**2 * p.m_c
    ) / 8
    return _Coef(
        a0=a0,
        a2=a2,
        a3=a3,
        kc=p.l1 * K,
        b=0.5 * p.l1 * K,
        d22=p.I_bexx + p.I_cxx + p.l1**2 * p.m_a + 0.25 * p.l1**2 * p.m_c,
        d33=p.I_axx + p.I_dfxx + 0.25 * p.l2**2 * p.m_a + p.l3**2 * p.m_c,
        g2=p.g * (p.l1 * p.m_a + p.l5 * p.m_be + 0.5 * p.l1 * p.m_c),
        g3=p.g * (0.5 * p.l2 * p.m_a + p.l3 * p.m_c - p.l6 * p.m_df),
    )


def _check_params(params: object) -> PhantomParams:
    if not isinstance(params, PhantomParams):
        raise TypeError(f"params must be a PhantomParams; got {type(params).__name__}")
    return params


def _vec(name: str, value: object, n: int = 3) -> np.ndarray:
    """A float array whose last axis has length n (one vector or any batch of them)."""
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0 or arr.shape[-1] != n:
        raise DimensionError(
            f"{name} must have shape ({n},) or (..., {n}); got {arr.shape}"
        )
    return arr


def phantom_fk(q: object, params: PhantomParams) -> np.ndarray:
    """Tip position ``p(q)`` in the base frame (origin at the tip for q = 0, y up).

    ``x = s1 (l1 c2 + l2 s3)``, ``y = l2 - l2 c3 + l1 s2``, ``z = -l1 + c1 (l1 c2 + l2
    s3)``.

    Parameters
    ----------
    q : array_like, shape (3,) or (..., 3)
        Joint angles, rad.
    params : PhantomParams

    Returns
    -------
    ndarray, shape of q
        Tip position, m.
    """
    p = _check_params(params)
    q = _vec("q", q)
    s1, c1 = np.sin(q[..., 0]), np.cos(q[..., 0])
    R = p.l1 * np.cos(q[..., 1]) + p.l2 * np.sin(q[..., 2])
    y = p.l2 - p.l2 * np.cos(q[..., 2]) + p.l1 * np.sin(q[..., 1])
    return np.stack([s1 * R, y, -p.l1 + c1 * R], axis=-1)


def phantom_jacobian(q: object, params: PhantomParams) -> np.ndarray:
    """Geometric (translational) Jacobian ``J = dp/dq``.

    ``det J = l1 l2 (l1 cos q2 + l2 sin q3) cos(q2 - q3)``: singular on the
    base axis and with the arm fully stretched or folded (``q2 - q3 = ±π/2``).

    Parameters
    ----------
    q : array_like, shape (3,) or (..., 3)
        Joint angles, rad.
    params : PhantomParams

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``J[..., i, j] = dp_i/dq_j``, m/rad.
    """
    p = _check_params(params)
    q = _vec("q", q)
    s1, c1 = np.sin(q[..., 0]), np.cos(q[..., 0])
    s2, c2 = np.sin(q[..., 1]), np.cos(q[..., 1])
    s3, c3 = np.sin(q[..., 2]), np.cos(q[..., 2])
    R = p.l1 * c2 + p.l2 * s3
    J = np.empty(q.shape[:-1] + (3, 3))
    J[..., 0, 0] = c1 * R
    J[..., 0, 1] = -p.l1 * s1 * s2
    J[..., 0, 2] = p.l2 * s1 * c3
    J[..., 1, 0] = 0.0
    J[..., 1, 1] = p.l1 * c2
    J[..., 1, 2] = p.l2 * s3
    J[..., 2, 0] = -s1 * R
    J[..., 2, 1] = -p.l1 * c1 * s2
    J[..., 2, 2] = p.l2 * c1 * c3
    return J


def phantom_jacobian_dot(q: object, dq: object, params: PhantomParams) -> np.ndarray:
    """Time derivative of the Jacobian along a motion, ``J' = sum_i (dJ/dq_i) q'_i``.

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
        m/(rad·s).
    """
    p = _check_params(params)
    q, dq = np.broadcast_arrays(_vec("q", q), _vec("dq", dq))
    s1, c1 = np.sin(q[..., 0]), np.cos(q[..., 0])
    s2, c2 = np.sin(q[..., 1]), np.cos(q[..., 1])
    s3, c3 = np.sin(q[..., 2]), np.cos(q[..., 2])
    w1, w2, w3 = dq[..., 0], dq[..., 1], dq[..., 2]
    R = p.l1 * c2 + p.l2 * s3
    dR = -p.l1 * s2 * w2 + p.l2 * c3 * w3
    Jd = np.empty(q.shape[:-1] + (3, 3))
    Jd[..., 0, 0] = -s1 * w1 * R + c1 * dR
    Jd[..., 0, 1] = -p.l1 * (c1 * s2 * w1 + s1 * c2 * w2)
    Jd[..., 0, 2] = p.l2 * (c1 * c3 * w1 - s1 * s3 * w3)
    Jd[..., 1, 0] = 0.0
    Jd[..., 1, 1] = -p.l1 * s2 * w2
    Jd[..., 1, 2] = p.l2 * c3 * w3
    Jd[..., 2, 0] = -c1 * w1 * R - s1 * dR
    Jd[..., 2, 1] = p.l1 * (s1 * s2 * w1 - c1 * c2 * w2)
    Jd[..., 2, 2] = -p.l2 * (s1 * c3 * w1 + c1 * s3 * w3)
    return Jd


def phantom_ik(
    p_tip: object, params: PhantomParams, *, margin: float = 1e-9
) -> np.ndarray:
    """Inverse kinematics: the joint angles that put the tip at ``p_tip``.

    Closed form, with the elbow above the shoulder–tip line (the only branch
    the parallelogram allows, ``|q2 - q3| < π/2``) and the tip in front of
    the base axis (``l1 cos q2 + l2 sin q3 > 0``)::

        q1 = atan2(x, z + l1)
        r  = |p - shoulder|
        q2 = acos((l1² + r² - l2²) / (2 l1 r)) + atan2(y - l2, sqrt(x² + (z + l1)²))
        q3 = q2 + acos((l1² + l2² - r²) / (2 l1 l2)) - π/2

    Parameters
    ----------
    p_tip : array_like, shape (3,) or (..., 3)
        Tip position in the base frame, m.
    params : PhantomParams
    margin : float, optional
        Points closer than ``margin`` (m) to the workspace boundary or to the
        base axis are rejected.

    Returns
    -------
    ndarray, shape of p_tip
        Joint angles, rad.

    Raises
    ------
    WorkspaceError
        (a ValueError) A point is out of reach (``r > l1 + l2`` or
        ``r < |l1 - l2|``) or on the base axis; the message gives the first one.
    """
    p = _check_params(params)
    P = as_finite_array("p_tip", p_tip)
    P = _vec("p_tip", P)
    x, y, z = P[..., 0], P[..., 1] - p.l2, P[..., 2] + p.l1
    Rh = np.hypot(x, z)
    r = np.sqrt(Rh**2 + y**2)
    bad = (r > p.reach - margin) | (r < abs(p.l1 - p.l2) + margin)
    if np.any(bad):
        k = (
            tuple(int(i) for i in np.argwhere(np.atleast_1d(bad))[0])
            if P.ndim > 1
            else ()
        )
        raise WorkspaceError(
            f"p_tip{list(k) if k else ''} = {np.round(P[k], 4).tolist()} m is out of"
            " reach: its distance from the "
            f"shoulder is {float(r[k]):.4f} m, the workspace is {abs(p.l1 - p.l2):.4f}"
            f" m < r < l1 + l2 = {p.reach:.4f} m"
        )
    on_axis = Rh < margin
    if np.any(on_axis):
        k = (
            tuple(int(i) for i in np.argwhere(np.atleast_1d(on_axis))[0])
            if P.ndim > 1
            else ()
        )
        raise WorkspaceError(
            f"p_tip{list(k) if k else ''} = {np.round(P[k], 4).tolist()} m lies on the"
            " base axis "
            "(x = 0, z = -l1): q1 is undefined there (a singularity of J)"
        )
    q1 = np.arctan2(x, z)
    q2 = np.arccos((p.l1**2 + r**2 - p.l2**2) / (2 * p.l1 * r)) + np.arctan2(y, Rh)
    q3 = q2 + np.arccos((p.l1**2 + p.l2**2 - r**2) / (2 * p.l1 * p.l2)) - np.pi / 2
    return np.stack([q1, q2, q3], axis=-1)
