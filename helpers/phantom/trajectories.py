"""Reference motions for the PHANToM arm: the rose of Ordaz-Oliver et al. and its
joint-space image."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validation import DimensionError, as_finite_array
from .kinematics import (
    PhantomParams,
    WorkspaceError,
    _vec,
    phantom_ik,
    phantom_jacobian,
    phantom_jacobian_dot,
)

__all__ = [
    "MotionReference",
    "phantom_joint_reference",
    "rose_trajectory",
]


@dataclass(frozen=True)
class MotionReference:
    """A sampled reference motion: position, velocity and acceleration.

    Attributes
    ----------
    pos, vel, acc : ndarray, shape (N, 3)
        In task space (m, m/s, m/s²) or joint space (rad, rad/s, rad/s²).
    """

    pos: np.ndarray
    vel: np.ndarray
    acc: np.ndarray


def rose_trajectory(
    t: object, r: float, n: int = 3, lam: float = 1.0, center: object = (0.0, 0.0, 0.0)
) -> MotionReference:
    """The rose curve ``x = ρ cos φ + h``, ``y = ρ sin φ + y0``, ``z = z0``, ``ρ = r cos
    nφ``, ``φ = λ t``.

    The curve of Ordaz-Oliver et al. (2008), eqs. (34)–(37), in the x–y plane of
    the base frame (for odd n: n petals traced every π/λ seconds), with its
    exact time derivatives.

    Parameters
    ----------
    t : array_like, shape (N,)
        Times, s.
    r : float
        Petal length, m (> 0).
    n : int, optional
        Petal number parameter (positive integer).
    lam : float, optional
        Angular rate λ of φ, rad/s.
    center : array_like, shape (3,), optional
        ``(h, y0, z0)``, m.

    Returns
    -------
    MotionReference
        ``pos``, ``vel``, ``acc`` of shape (N, 3).
    """
    t = np.atleast_1d(as_finite_array("t", t))
    if t.ndim != 1:
        raise DimensionError(f"t must be a 1-D array of times; got shape {t.shape}")
    if not (np.isfinite(r) and r > 0):
        raise ValueError(f"r must be positive and finite; got {r!r}")
    if not (isinstance(n, (int, np.integer)) and n >= 1):
        raise ValueError(f"n must be a positive integer; got {n!r}")
    if not np.isfinite(lam):
        raise ValueError(f"lam must be finite; got {lam!r}")
    c0 = _vec("center", as_finite_array("center", center))
    if c0.shape != (3,):
        raise DimensionError(f"center must have shape (3,); got {c0.shape}")
    phi = lam * t
    rho, drho, ddrho = (
        r * np.cos(n * phi),
        -n * r * lam * np.sin(n * phi),
        -(n**2) * r * lam**2 * np.cos(n * phi),
    )
    cp, sp = np.cos(phi), np.sin(phi)
    zero = np.zeros_like(t)
    pos = np.stack([rho * cp, rho * sp, zero], axis=-1) + c0
    vel = np.stack(
        [drho * cp - rho * lam * sp, drho * sp + rho * lam * cp, zero], axis=-1
    )
    acc = np.stack(
        [
            ddrho * cp - 2 * drho * lam * sp - rho * lam**2 * cp,
            ddrho * sp + 2 * drho * lam * cp - rho * lam**2 * sp,
            zero,
        ],
        axis=-1,
    )
    return MotionReference(pos, vel, acc)


def phantom_joint_reference(
    task: MotionReference, params: PhantomParams
) -> MotionReference:
    """Map a task-space reference to joint space: ``q = IK(p)``, ``q' = J⁻¹ p'``, ``q''
    = J⁻¹ (p'' - J' q')``.

    Parameters
    ----------
    task : MotionReference
        Task-space position, velocity, acceleration, shape (N, 3) each (m, m/s, m/s²).
    params : PhantomParams

    Returns
    -------
    MotionReference
        Joint angles, rates and accelerations, shape (N, 3) each.

    Raises
    ------
    WorkspaceError
        A point is out of reach (from :func:`phantom_ik`) or J is numerically singular
        there.
    """
    if not isinstance(task, MotionReference):
        raise TypeError(f"task must be a MotionReference; got {type(task).__name__}")
    q = phantom_ik(task.pos, params)
    J = phantom_jacobian(q, params)
    cond = np.linalg.cond(J)
    if np.any(cond > 1e8):
        k = int(np.argmax(cond))
        raise WorkspaceError(
            f"the Jacobian is singular at task.pos[{k}] (condition number"
            f" {cond.flat[k]:.3g})"
        )
    dq = np.linalg.solve(J, _vec("task.vel", task.vel)[..., None])[..., 0]
    Jd = phantom_jacobian_dot(q, dq, params)
    rhs = _vec("task.acc", task.acc) - np.einsum("...ij,...j->...i", Jd, dq)
    ddq = np.linalg.solve(J, rhs[..., None])[..., 0]
    return MotionReference(q, dq, ddq)
