"""Quadcopter in × configuration: Newton–Euler model, rotor mixer, hover and its
linearization.

The model of the course report "Robust, Optimal, and LPV Control of a
Quad-Copter", eqs. (2.4)–(2.8), with its errors corrected (source errata
002-1 to 002-13). Part of :mod:`helpers.quadcopter`, which re-exports
its public names.

Frames and conventions
----------------------
* Inertial frame with z **up**; body frame x forward, y left, z up (along the
  thrust). Gravity is ``-g`` along the inertial z axis.
* Attitude by Z-Y-X Euler angles: ``R = R_z(psi) R_y(theta) R_x(phi)`` maps body
  coordinates to inertial ones (:func:`rotation_matrix`).
* State, 12 entries (errata 002-4)::

      x = [x, xdot, y, ydot, z, zdot, phi, phidot, theta, thetadot, psi, psidot]
           m  m/s   m  m/s   m  m/s   rad  rad/s   rad    rad/s     rad  rad/s

* Input ``u = (u1, u2, u3, u4)``: total thrust u1 [N]; roll and pitch inputs
  u2, u3 [N], **differential thrusts** whose torques are ``l*u2`` and ``l*u3``
  [N·m], as in the source's (2.6) and B matrix (3.5); yaw torque u4 [N·m].
* Disturbance ``w = (w_x, w_y, w_z)``: a force [N] in the inertial frame on the
  centre of mass (wind), entering the accelerations through ``1/m``. This is the
  reading of errata 002-13 (the source adds d to the accelerations in one place
  and maps it through 1/m in B2 in another); B2 is 12 x 3.

Rotor numbering (errata 002-3; one numbering, from which everything follows)
---------------------------------------------------------------------------
Seen from above, counter-clockwise around the body: rotor 1 front-left,
2 rear-left, 3 rear-right, 4 front-right, each at distance ``l`` from the body
x and y axes (so ``l`` is the *moment arm* of the source's Table 3.1, "lateral
moment arm"; the distance from the centre is ``sqrt(2) l``). Rotors 1 and 3
spin counter-clockwise seen from above (angular velocity along +z_B), 2 and 4
clockwise. Then, with thrust ``b Omega_i^2`` and reaction drag torque
``d Omega_i^2``::

      u1 = b ( W1 + W2 + W3 + W4)        W_i = Omega_i^2
      u2 = b ( W1 + W2 - W3 - W4)        roll:  left (1, 2) against right (3, 4)
      u3 = b (-W1 + W2 + W3 - W4)        pitch: rear (2, 3) against front (1, 4)
      u4 = d (-W1 + W2 - W3 + W4)        yaw:   CW (2, 4) against CCW (1, 3)

which pairs the rotors exactly as the source's text says (roll 1&2 / 3&4,
pitch 1&4 / 2&3, yaw 1&3 / 2&4). The rotors' angular momentum (body frame) is
``h = J_r (Omega1 - Omega2 + Omega3 - Omega4) e_z = -J_r Omega_d e_z`` with the
source's ``Omega_d = -Omega1 + Omega2 - Omega3 + Omega4``.

Rotational dynamics
-------------------
As in the source (2.5)–(2.6) (and Bouabdallah's model), Euler's equation is
written with the Euler-angle rates ``eta_dot = (phidot, thetadot, psidot)`` in
place of the body rates (exact to first order about hover)::

      I eta_ddot = -eta_dot x (I eta_dot) - eta_dot x h + (l u2, l u3, u4)

The gyroscopic term ``-eta_dot x h = J_r Omega_d (thetadot, -phidot, 0)``. Its
sign is the *opposite* of the source's (2.5) for the spin directions its text
states; it vanishes at hover (Omega_d = 0) and does not enter A.

References
----------
S. Bouabdallah, P. Murrieri and R. Siegwart, "Design and control of an indoor
micro quadrotor", *Proc. IEEE ICRA*, 2004.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, fields
from typing import Any, NamedTuple

import numpy as np

from .._validation import DimensionError, as_finite_array

__all__ = [
    "QuadParams",
    "QuadInputError",
    "STATE_NAMES",
    "STATE_UNITS",
    "INPUT_NAMES",
    "INPUT_UNITS",
    "rotation_matrix",
    "quadcopter",
    "mixer",
    "hover_state",
    "hover_input",
    "HoverLinearization",
    "linearize_hover",
]


STATE_NAMES: tuple[str, ...] = (
    "x",
    "xdot",
    "y",
    "ydot",
    "z",
    "zdot",
    "phi",
    "phidot",
    "theta",
    "thetadot",
    "psi",
    "psidot",
)
"""Names of the 12 states, in order (errata 002-4)."""


STATE_UNITS: tuple[str, ...] = (
    "m",
    "m/s",
    "m",
    "m/s",
    "m",
    "m/s",
    "rad",
    "rad/s",
    "rad",
    "rad/s",
    "rad",
    "rad/s",
)
"""Units of the 12 states."""


INPUT_NAMES: tuple[str, ...] = ("u1", "u2", "u3", "u4")
"""Names of the 4 inputs: thrust, roll and pitch differential thrusts, yaw torque."""


INPUT_UNITS: tuple[str, ...] = ("N", "N", "N", "N·m")
"""Units of the 4 inputs (u2, u3 are forces: their torques are l*u2, l*u3)."""


_SIGNS = np.array(  # rows u1..u4, columns rotors 1..4 (see the module docstring)
    [[1, 1, 1, 1], [1, 1, -1, -1], [-1, 1, 1, -1], [-1, 1, -1, 1]],
    dtype=float,
)


_SPIN = np.array(
    [1.0, -1.0, 1.0, -1.0]
)  # +1: counter-clockwise seen from above (angular velocity +z_B)


class QuadInputError(ValueError):
    """A rotor-level quantity is infeasible (a negative squared rotor speed); the
    message names it."""


@dataclass(frozen=True)
class QuadParams:
    """Parameters of the quadcopter (the source's Table 3.1, units corrected: errata
    002-11).

    The mass is a parameter like the others so that a chapter can vary it
    (``dataclasses.replace(p, m=0.7)``).

    Attributes
    ----------
    m : float
        Mass, kg.
    l : float
        Moment arm of each rotor's thrust about the body x and y axes, m
        (for the × frame, the arm length divided by sqrt(2)).
    b : float
        Thrust coefficient, N·s² (thrust ``b Omega²`` with Omega in rad/s).
    d : float
        Drag (reaction torque) coefficient, N·m·s².
    Ixx, Iyy, Izz : float
        Principal moments of inertia of the body, kg·m².
    g : float
        Gravitational acceleration, m/s².
    Jr : float
        Moment of inertia of one rotor about its axis, kg·m² (0 removes the gyroscopic
        term).
    """

    m: float = 0.8
    l: float = 0.3
    b: float = 1.9232e-5
    d: float = 4.003e-7
    Ixx: float = 0.01567
    Iyy: float = 0.01567
    Izz: float = 0.02834
    g: float = 9.81
    Jr: float = 6.01e-5

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            try:
                v = float(v)
            except (TypeError, ValueError):
                raise ValueError(
                    f"QuadParams.{f.name} must be a real number; got {v!r}"
                ) from None
            if f.name == "Jr":
                if not (np.isfinite(v) and v >= 0):
                    raise ValueError(
                        f"QuadParams.Jr must be >= 0 and finite; got {v!r}"
                    )
            elif not (np.isfinite(v) and v > 0):
                raise ValueError(
                    f"QuadParams.{f.name} must be positive and finite; got {v!r}"
                )
            object.__setattr__(self, f.name, v)

    @property
    def inertia(self) -> np.ndarray:
        """``diag(Ixx, Iyy, Izz)``, kg·m², shape (3, 3)."""
        return np.diag([self.Ixx, self.Iyy, self.Izz])


class _PlantBatch:
    """The parameters of m plants as arrays of shape (m,), for :func:`_rhs` (one plant
    per batch member)."""

    def __init__(self, members: list[QuadParams]) -> None:
        self.members = members
        self.size = len(members)
        for f in fields(QuadParams):
            setattr(self, f.name, np.array([getattr(q, f.name) for q in members]))
        self.m_col = self.m[:, None]
        self.bd = np.stack([self.b, self.b, self.b, self.d], axis=-1)  # (m, 4)
        self.any_Jr = bool(np.any(self.Jr > 0))


def _check_params(params: object) -> QuadParams:
    if not isinstance(params, QuadParams):
        raise TypeError(f"params must be a QuadParams; got {type(params).__name__}")
    return params


def _vector(
    name: str, value: object, n: int, what: str, finite: bool = True
) -> np.ndarray:
    if finite:
        arr = as_finite_array(name, value)
    # numeric, any values: a blown-up state must reach the integrator, which names the
    # step
    else:
        try:
            arr = np.asarray(value, dtype=float)
        except (TypeError, ValueError) as exc:
            raise ValueError(
                f"{name} must be a numeric array; got {type(value).__name__}: {exc}"
            ) from None
    if arr.ndim not in (1, 2) or arr.shape[-1] != n:
        raise DimensionError(
            f"{name} must have shape ({n},) or (m, {n}) ({what}); got {arr.shape}"
        )
    return arr


def rotation_matrix(phi: object, theta: object, psi: object) -> np.ndarray:
    """Body-to-inertial rotation ``R = R_z(psi) R_y(theta) R_x(phi)`` (Z-Y-X Euler
    angles).

    The source's (2.1) has two wrong entries (errata 002-1); this is the
    correct product, a proper rotation (``R'R = I``, ``det R = 1``).

    Parameters
    ----------
    phi, theta, psi : float or array_like, broadcastable shapes ``s``
        Roll, pitch and yaw, rad.

    Returns
    -------
    ndarray, shape s + (3, 3)

    Examples
    --------
    >>> import numpy as np
    >>> R = rotation_matrix(0.3, -0.2, 1.1)
    >>> bool(np.allclose(R.T @ R, np.eye(3))), round(float(np.linalg.det(R)), 12)
    (True, 1.0)
    """
    ph, th, ps = np.broadcast_arrays(
        *(
            as_finite_array(n, v)
            for n, v in (("phi", phi), ("theta", theta), ("psi", psi))
        )
    )
    cf, sf, ct, st, cp, sp = (
        np.cos(ph),
        np.sin(ph),
        np.cos(th),
        np.sin(th),
        np.cos(ps),
        np.sin(ps),
    )
    R = np.empty(ph.shape + (3, 3))
    R[..., 0, 0] = ct * cp
    R[..., 0, 1] = sf * st * cp - cf * sp
    R[..., 0, 2] = cf * st * cp + sf * sp
    R[..., 1, 0] = ct * sp
    R[..., 1, 1] = sf * st * sp + cf * cp
    R[..., 1, 2] = cf * st * sp - sf * cp
    R[..., 2, 0] = -st
    R[..., 2, 1] = sf * ct
    R[..., 2, 2] = cf * ct
    return R


def mixer(params: QuadParams) -> np.ndarray:
    """The mixer matrix M with ``u = M @ Omega**2`` (the corrected (2.7), errata 002-3).

    Parameters
    ----------
    params : QuadParams

    Returns
    -------
    ndarray, shape (4, 4)
        Rows u1..u4, columns rotors 1..4 (numbering in the module docstring):
        ``b * [[1, 1, 1, 1], [1, 1, -1, -1], [-1, 1, 1, -1]]`` and ``d * [-1, 1, -1,
        1]``.
    """
    p = _check_params(params)
    return _SIGNS * np.array([[p.b], [p.b], [p.b], [p.d]])


@functools.lru_cache(maxsize=64)
def _inverse_mixer_T(p: QuadParams) -> np.ndarray:
    """``M^{-1}'`` with ``Omega^2 = u @ M^{-1}'`` (the matrix form of
    :func:`_speeds_squared`, for the inner loops)."""
    return _SIGNS / (4.0 * np.array([p.b, p.b, p.b, p.d])[:, None])


def _speeds_squared(u: np.ndarray, p: QuadParams) -> np.ndarray:
    # M^{-1} in closed form: the sign matrix S has S'S = 4 I, so M^{-1} = S' diag(1/b,
    # 1/b, 1/b, 1/d) / 4,
    # i.e. Omega^2 = (u / (b, b, b, d)) @ S / 4 for row vectors u.
    bd = p.bd if type(p) is _PlantBatch else np.array([p.b, p.b, p.b, p.d])
    return (u / bd) @ _SIGNS / 4.0


def hover_input(params: QuadParams) -> np.ndarray:
    """Hover input ``u_eq = (m g, 0, 0, 0)`` (N, N, N, N·m), the source's (3.2). Shape
    (4,)."""
    p = _check_params(params)
    return np.array([p.m * p.g, 0.0, 0.0, 0.0])


def hover_state(position: object = (0.0, 0.0, 0.0), psi: float = 0.0) -> np.ndarray:
    """Hover state: at rest at ``position`` (m), level, heading ``psi`` (rad). Shape
    (12,).

    Every such state with :func:`hover_input` is an equilibrium (the source's (3.1)
    takes all zero).
    """
    pos = as_finite_array("position", position)
    if pos.shape != (3,):
        raise DimensionError(
            f"position must have shape (3,) (x, y, z in m); got {pos.shape}"
        )
    ps = float(as_finite_array("psi", psi))
    x = np.zeros(12)
    x[[0, 2, 4]] = pos
    x[10] = ps
    return x


def quadcopter(
    t: float, x: object, u: object, params: QuadParams, w: object = None
) -> np.ndarray:
    """Right-hand side of the 12-state quadcopter model (the corrected (2.8)), with
    wind.

    Parameters
    ----------
    t : float
        Time, s (unused: the plant is time-invariant).
    x : array_like, shape (12,) or (m, 12)
        State ``[x, xdot, y, ydot, z, zdot, phi, phidot, theta, thetadot, psi, psidot]``
        (m, m/s, rad, rad/s).
    u : array_like, shape (4,) or (m, 4)
        ``(u1 [N], u2 [N], u3 [N], u4 [N·m])``; a single u is shared by a batch of
        states.
        Used as given (no saturation); for the gyroscopic term the rotor speeds
        are recovered with the inverse mixer, negative squared speeds clipped at 0.
    params : QuadParams
    w : array_like, shape (3,) or (m, 3), optional
        Wind force on the centre of mass in the inertial frame, N (default none).

    Returns
    -------
    ndarray, shape (12,) or (m, 12)
        ``dx/dt``; a batch if x, u or w is one.

    Raises
    ------
    DimensionError
        Wrong shapes, or batch sizes that disagree.
    ValueError
        Non-numeric input, or a non-finite ``w``. A non-finite ``x`` or ``u`` is
        passed through (the result is then non-finite), so that a simulation that
        blows up is reported by the integrator's NonFiniteStateError with its step.

    Examples
    --------
    >>> import numpy as np
    >>> p = QuadParams()
    >>> bool(np.allclose(quadcopter(0.0, hover_state(), hover_input(p), p), 0.0))
    True
    """
    p = _check_params(params)
    X = _vector("x", x, 12, "the 12 states", finite=False)
    U = _vector("u", u, 4, "inputs u1..u4", finite=False)
    lead = [X.shape[:-1], U.shape[:-1]]
    if w is not None:
        W = _vector("w", w, 3, "wind force in N")
        lead.append(W.shape[:-1])
    batch = [s[0] for s in lead if s]
    if len(set(batch)) > 1:
        raise DimensionError(f"batch sizes of x, u and w must agree; got {batch}")
    out = np.empty(max(lead, key=len) + (12,))

    with np.errstate(over="ignore", invalid="ignore"):
        return _rhs(X, U, W if w is not None else None, p, out)


def _rhs(
    X: np.ndarray, U: np.ndarray, W: np.ndarray | None, p: Any, out: np.ndarray
) -> np.ndarray:
    # Written for few numpy calls per evaluation (it runs at every Runge-Kutta stage of
    # a simulation).
    # p is a QuadParams, or a _PlantBatch whose parameters are arrays of shape (m,) (one
    # plant per member).
    batch_p = type(p) is _PlantBatch
    c, s = np.cos(X[..., 6::2]), np.sin(X[..., 6::2])  # of (phi, theta, psi)
    cf, ct, cp = c[..., 0], c[..., 1], c[..., 2]
    sf, st, sp = s[..., 0], s[..., 1], s[..., 2]
    dph, dth, dps = X[..., 7], X[..., 9], X[..., 11]
    u1, u2, u3, u4 = U[..., 0], U[..., 1], U[..., 2], U[..., 3]

    out[..., 0::2] = X[..., 1::2]  # x, y, z, phi, theta, psi -> their rates
    a = u1 / p.m  # thrust acceleration along the body z axis (third column of R)
    cfst = cf * st
    out[..., 1] = a * (cfst * cp + sf * sp)
    out[..., 3] = a * (cfst * sp - sf * cp)
    out[..., 5] = a * (cf * ct) - p.g
    if W is not None:
        out[..., 1:6:2] += W / (p.m_col if batch_p else p.m)

    # gyroscopic torque -eta_dot x h, h = J_r sum(spin_i Omega_i) e_z = -J_r Omega_d e_z
    if p.any_Jr if batch_p else p.Jr > 0:
        Om = np.sqrt(
            np.maximum(
                _speeds_squared(U, p) if batch_p else U @ _inverse_mixer_T(p), 0.0
            )
        )
        gyro = -p.Jr * (
            Om @ _SPIN
        )  # J_r Omega_d, Omega_d = -Omega1 + Omega2 - Omega3 + Omega4
        out[..., 7] = ((p.Iyy - p.Izz) * dth * dps + gyro * dth + p.l * u2) / p.Ixx
        out[..., 9] = ((p.Izz - p.Ixx) * dph * dps - gyro * dph + p.l * u3) / p.Iyy
    else:
        out[..., 7] = ((p.Iyy - p.Izz) * dth * dps + p.l * u2) / p.Ixx
        out[..., 9] = ((p.Izz - p.Ixx) * dph * dps + p.l * u3) / p.Iyy
    out[..., 11] = ((p.Ixx - p.Iyy) * dph * dth + u4) / p.Izz
    return out


class HoverLinearization(NamedTuple):
    """``x' = A x + B1 u + B2 w`` about hover (deviations from :func:`hover_state`,
    :func:`hover_input`).

    A NamedTuple, so ``A, B1, B2 = linearize_hover(p)`` works.

    Attributes
    ----------
    A : ndarray, shape (12, 12)
    B1 : ndarray, shape (12, 4)
        Input matrix for ``u - u_eq``.
    B2 : ndarray, shape (12, 3)
        Wind-force input matrix (``1/m`` on xddot, yddot, zddot).
    """

    A: np.ndarray
    B1: np.ndarray
    B2: np.ndarray


def linearize_hover(params: QuadParams, psi: float = 0.0) -> HoverLinearization:
    """Jacobians of :func:`quadcopter` at hover with heading ``psi``, in closed form.

    At ``psi = 0`` these are the source's (3.4)–(3.5) (with errata 002-5/6) and
    a 12 x 3 B2 (errata 002-13). A does not depend on the mass; B1 and B2 do,
    through ``1/m`` only. The gyroscopic entries vanish because all rotors turn
    at the same speed at hover (Omega_d = 0).

    Parameters
    ----------
    params : QuadParams
    psi : float, optional
        Heading of the hover point, rad (default 0, the source's choice).

    Returns
    -------
    HoverLinearization
        ``(A, B1, B2)``.
    """
    p = _check_params(params)
    ps = float(as_finite_array("psi", psi))
    g, c, s = p.g, np.cos(ps), np.sin(ps)
    A = np.zeros((12, 12))
    for i in (0, 2, 4, 6, 8, 10):  # position -> velocity chains
        A[i, i + 1] = 1.0
    A[1, 6], A[1, 8] = g * s, g * c  # xddot = g (sin psi phi + cos psi theta)
    A[3, 6], A[3, 8] = -g * c, g * s  # yddot = g (sin psi theta - cos psi phi)
    B1 = np.zeros((12, 4))
    B1[5, 0] = 1.0 / p.m
    B1[7, 1] = p.l / p.Ixx
    B1[9, 2] = p.l / p.Iyy
    B1[11, 3] = 1.0 / p.Izz
    B2 = np.zeros((12, 3))
    B2[1, 0] = B2[3, 1] = B2[5, 2] = 1.0 / p.m
    return HoverLinearization(A, B1, B2)
