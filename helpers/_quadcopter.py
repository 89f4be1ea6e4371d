"""Quadcopter in × configuration: Newton–Euler model, rotor mixer, hover and its linearization.

The model of the course report "Robust, Optimal, and LPV Control of a
Quad-Copter", eqs. (2.4)–(2.8), with its errors corrected (source errata
002-1 to 002-13). Re-exported by :mod:`helpers.models`.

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

Design pieces (second half of this file)
----------------------------------------
Shared by the LMI chapters (14-17) and the LPV chapter: the performance
channels (:func:`performance_channels`, Bryson's rule, one output for the
H-infinity, H2 and peak-to-peak designs), the gust scenarios
(:func:`gust_scenario`), rotor limits (:func:`rotor_speed_limit`,
:func:`saturate_rotors`), the closed-loop simulation of
``u = u_eq + K (x - x_eq)`` on this nonlinear model with :func:`helpers.rk4`
(:func:`simulate_state_feedback`; constant, callable or scheduled gains), the
cascaded PID of chapter 13 (:func:`pid_law`, :func:`pid_closed_loop`,
:func:`simulate_pid`), the figures of merit of a response
(:func:`response_metrics`) and closed-loop norms recomputed without an LMI
solver (:func:`closed_loop_norms`).

References
----------
S. Bouabdallah, P. Murrieri and R. Siegwart, "Design and control of an indoor
micro quadrotor", *Proc. IEEE ICRA*, 2004.
"""

from __future__ import annotations

import functools
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, fields
from typing import Any, Callable, NamedTuple, Protocol, Union, runtime_checkable

import numpy as np

from ._validation import DimensionError, as_finite_array, check_time_grid
from .integrators import rk4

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
    "rotor_inputs",
    "rotor_speeds_squared",
    "rotor_speeds",
    "hover_state",
    "hover_input",
    "HoverLinearization",
    "linearize_hover",
    # design pieces shared by the LMI and LPV chapters
    "PERFORMANCE_OUTPUTS",
    "PerformanceChannels",
    "performance_channels",
    "PID_INITIAL_STATE",
    "SCENARIOS",
    "GustScenario",
    "gust_scenario",
    "rotor_speed_limit",
    "saturate_rotors",
    "GainSchedule",
    "ClosedLoopResponse",
    "simulate_state_feedback",
    "PIDGains",
    "pid_law",
    "pid_closed_loop",
    "simulate_pid",
    "RESPONSE_METRIC_UNITS",
    "ResponseMetrics",
    "response_metrics",
    "ClosedLoopNorms",
    "closed_loop_norms",
]

STATE_NAMES: tuple[str, ...] = (
    "x", "xdot", "y", "ydot", "z", "zdot", "phi", "phidot", "theta", "thetadot", "psi", "psidot",
)
"""Names of the 12 states, in order (errata 002-4)."""
STATE_UNITS: tuple[str, ...] = ("m", "m/s", "m", "m/s", "m", "m/s", "rad", "rad/s", "rad", "rad/s", "rad", "rad/s")
"""Units of the 12 states."""
INPUT_NAMES: tuple[str, ...] = ("u1", "u2", "u3", "u4")
"""Names of the 4 inputs: thrust, roll and pitch differential thrusts, yaw torque."""
INPUT_UNITS: tuple[str, ...] = ("N", "N", "N", "N·m")
"""Units of the 4 inputs (u2, u3 are forces: their torques are l*u2, l*u3)."""

_SIGNS = np.array(  # rows u1..u4, columns rotors 1..4 (see the module docstring)
    [[1, 1, 1, 1],
     [1, 1, -1, -1],
     [-1, 1, 1, -1],
     [-1, 1, -1, 1]],
    dtype=float,
)
_SPIN = np.array([1.0, -1.0, 1.0, -1.0])  # +1: counter-clockwise seen from above (angular velocity +z_B)


class QuadInputError(ValueError):
    """A rotor-level quantity is infeasible (a negative squared rotor speed); the message names it."""


@dataclass(frozen=True)
class QuadParams:
    """Parameters of the quadcopter (the source's Table 3.1, units corrected: errata 002-11).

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
        Moment of inertia of one rotor about its axis, kg·m² (0 removes the gyroscopic term).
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
                raise ValueError(f"QuadParams.{f.name} must be a real number; got {v!r}") from None
            if f.name == "Jr":
                if not (np.isfinite(v) and v >= 0):
                    raise ValueError(f"QuadParams.Jr must be >= 0 and finite; got {v!r}")
            elif not (np.isfinite(v) and v > 0):
                raise ValueError(f"QuadParams.{f.name} must be positive and finite; got {v!r}")
            object.__setattr__(self, f.name, v)

    @property
    def inertia(self) -> np.ndarray:
        """``diag(Ixx, Iyy, Izz)``, kg·m², shape (3, 3)."""
        return np.diag([self.Ixx, self.Iyy, self.Izz])


def _check_params(params: object) -> QuadParams:
    if not isinstance(params, QuadParams):
        raise TypeError(f"params must be a QuadParams; got {type(params).__name__}")
    return params


def _vector(name: str, value: object, n: int, what: str, finite: bool = True) -> np.ndarray:
    if finite:
        arr = as_finite_array(name, value)
    else:  # numeric, any values: a blown-up state must reach the integrator, which names the step
        try:
            arr = np.asarray(value, dtype=float)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"{name} must be a numeric array; got {type(value).__name__}: {exc}") from None
    if arr.ndim not in (1, 2) or arr.shape[-1] != n:
        raise DimensionError(f"{name} must have shape ({n},) or (m, {n}) ({what}); got {arr.shape}")
    return arr


def rotation_matrix(phi: object, theta: object, psi: object) -> np.ndarray:
    """Body-to-inertial rotation ``R = R_z(psi) R_y(theta) R_x(phi)`` (Z-Y-X Euler angles).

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
    ph, th, ps = np.broadcast_arrays(*(as_finite_array(n, v) for n, v in
                                       (("phi", phi), ("theta", theta), ("psi", psi))))
    cf, sf, ct, st, cp, sp = np.cos(ph), np.sin(ph), np.cos(th), np.sin(th), np.cos(ps), np.sin(ps)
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
        ``b * [[1, 1, 1, 1], [1, 1, -1, -1], [-1, 1, 1, -1]]`` and ``d * [-1, 1, -1, 1]``.
    """
    p = _check_params(params)
    return _SIGNS * np.array([[p.b], [p.b], [p.b], [p.d]])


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
        raise QuadInputError(f"omega must be >= 0 (speed magnitudes; the spin direction is fixed); got {w}")
    return (w**2) @ mixer(params).T


def rotor_speeds_squared(u: object, params: QuadParams) -> np.ndarray:
    """Squared rotor speeds ``Omega² = M^{-1} u`` for commanded inputs (may be negative: infeasible).

    Parameters
    ----------
    u : array_like, shape (4,) or (m, 4)
        ``(u1 [N], u2 [N], u3 [N], u4 [N·m])``.
    params : QuadParams

    Returns
    -------
    ndarray, shape of u
        Omega_1² .. Omega_4², rad²/s². A negative entry is a command no rotor can produce.
    """
    return _speeds_squared(_vector("u", u, 4, "inputs u1..u4"), _check_params(params))


@functools.lru_cache(maxsize=64)
def _inverse_mixer_T(p: QuadParams) -> np.ndarray:
    """``M^{-1}'`` with ``Omega^2 = u @ M^{-1}'`` (the matrix form of :func:`_speeds_squared`, for the inner loops)."""
    return _SIGNS / (4.0 * np.array([p.b, p.b, p.b, p.d])[:, None])


def _speeds_squared(u: np.ndarray, p: QuadParams) -> np.ndarray:
    # M^{-1} in closed form: the sign matrix S has S'S = 4 I, so M^{-1} = S' diag(1/b, 1/b, 1/b, 1/d) / 4,
    # i.e. Omega^2 = (u / (b, b, b, d)) @ S / 4 for row vectors u.
    bd = p.bd if type(p) is _PlantBatch else np.array([p.b, p.b, p.b, p.d])
    return (u / bd) @ _SIGNS / 4.0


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
    >>> p = QuadParams()
    >>> rotor_speeds(hover_input(p), p).round(1)  # sqrt(m g / (4 b)) for each rotor
    array([319.4, 319.4, 319.4, 319.4])
    """
    W = rotor_speeds_squared(u, params)
    if np.any(W < 0):
        k = np.unravel_index(int(np.argmin(W)), W.shape)
        raise QuadInputError(
            f"u is infeasible: it needs Omega_{k[-1] + 1}^2 = {W[k]:.4g} rad^2/s^2 < 0 (at index {tuple(int(i) for i in k)})"
        )
    return np.sqrt(W)


def hover_input(params: QuadParams) -> np.ndarray:
    """Hover input ``u_eq = (m g, 0, 0, 0)`` (N, N, N, N·m), the source's (3.2). Shape (4,)."""
    p = _check_params(params)
    return np.array([p.m * p.g, 0.0, 0.0, 0.0])


def hover_state(position: object = (0.0, 0.0, 0.0), psi: float = 0.0) -> np.ndarray:
    """Hover state: at rest at ``position`` (m), level, heading ``psi`` (rad). Shape (12,).

    Every such state with :func:`hover_input` is an equilibrium (the source's (3.1) takes all zero).
    """
    pos = as_finite_array("position", position)
    if pos.shape != (3,):
        raise DimensionError(f"position must have shape (3,) (x, y, z in m); got {pos.shape}")
    ps = float(as_finite_array("psi", psi))
    x = np.zeros(12)
    x[[0, 2, 4]] = pos
    x[10] = ps
    return x


def quadcopter(t: float, x: object, u: object, params: QuadParams, w: object = None) -> np.ndarray:
    """Right-hand side of the 12-state quadcopter model (the corrected (2.8)), with wind.

    Parameters
    ----------
    t : float
        Time, s (unused: the plant is time-invariant).
    x : array_like, shape (12,) or (m, 12)
        State ``[x, xdot, y, ydot, z, zdot, phi, phidot, theta, thetadot, psi, psidot]`` (m, m/s, rad, rad/s).
    u : array_like, shape (4,) or (m, 4)
        ``(u1 [N], u2 [N], u3 [N], u4 [N·m])``; a single u is shared by a batch of states.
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


def _rhs(X: np.ndarray, U: np.ndarray, W: np.ndarray | None, p: Any, out: np.ndarray) -> np.ndarray:
    # Written for few numpy calls per evaluation (it runs at every Runge-Kutta stage of a simulation).
    # p is a QuadParams, or a _PlantBatch whose parameters are arrays of shape (m,) (one plant per member).
    batch_p = type(p) is _PlantBatch
    c, s = np.cos(X[..., 6::2]), np.sin(X[..., 6::2])      # of (phi, theta, psi)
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
    if (p.any_Jr if batch_p else p.Jr > 0):
        Om = np.sqrt(np.maximum(_speeds_squared(U, p) if batch_p else U @ _inverse_mixer_T(p), 0.0))
        gyro = -p.Jr * (Om @ _SPIN)  # J_r Omega_d, Omega_d = -Omega1 + Omega2 - Omega3 + Omega4
        out[..., 7] = ((p.Iyy - p.Izz) * dth * dps + gyro * dth + p.l * u2) / p.Ixx
        out[..., 9] = ((p.Izz - p.Ixx) * dph * dps - gyro * dph + p.l * u3) / p.Iyy
    else:
        out[..., 7] = ((p.Iyy - p.Izz) * dth * dps + p.l * u2) / p.Ixx
        out[..., 9] = ((p.Izz - p.Ixx) * dph * dps + p.l * u3) / p.Iyy
    out[..., 11] = ((p.Ixx - p.Iyy) * dph * dth + u4) / p.Izz
    return out


class HoverLinearization(NamedTuple):
    """``x' = A x + B1 u + B2 w`` about hover (deviations from :func:`hover_state`, :func:`hover_input`).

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
    A[1, 6], A[1, 8] = g * s, g * c      # xddot = g (sin psi phi + cos psi theta)
    A[3, 6], A[3, 8] = -g * c, g * s     # yddot = g (sin psi theta - cos psi phi)
    B1 = np.zeros((12, 4))
    B1[5, 0] = 1.0 / p.m
    B1[7, 1] = p.l / p.Ixx
    B1[9, 2] = p.l / p.Iyy
    B1[11, 3] = 1.0 / p.Izz
    B2 = np.zeros((12, 3))
    B2[1, 0] = B2[3, 1] = B2[5, 2] = 1.0 / p.m
    return HoverLinearization(A, B1, B2)


# ===========================================================================
# Design pieces shared by the LMI chapters (14-17) and the LPV chapter
# ===========================================================================
#
# Performance channels, gust scenarios, the cascaded PID of chapter 13, a
# closed-loop simulation of state feedback on the nonlinear model, the
# figures of merit of one response, and closed-loop norms recomputed without
# an LMI solver.

PERFORMANCE_OUTPUTS: tuple[str, ...] = ("x", "y", "z", "phi", "theta", "psi", "u1", "u2", "u3", "u4")
"""Names of the 10 entries of the performance output z (each a variable divided by its tolerance)."""

_Z_STATES = (0, 2, 4, 6, 8, 10)  # x, y, z, phi, theta, psi in the state vector


class PerformanceChannels(NamedTuple):
    """The performance outputs of the LMI designs, in the notation of the source's (4.7).

    ``z_inf = C1 x + D11 w + D12 u``, ``z_2 = C2 x + D22 u``, ``z_1 = C3 x + D31 w + D32 u``
    with x, u the deviations from hover and w the wind force (N, 3 entries).
    A NamedTuple: ``C1, D11, D12, C2, D22, C3, D31, D32 = performance_channels(p)``, and
    ``ch._asdict()`` gives keyword arguments.

    Attributes
    ----------
    C1 : ndarray, shape (10, 12)
    D11 : ndarray, shape (10, 3)
    D12 : ndarray, shape (10, 4)
    C2 : ndarray, shape (10, 12)
    D22 : ndarray, shape (10, 4)
    C3 : ndarray, shape (10, 12)
    D31 : ndarray, shape (10, 3)
    D32 : ndarray, shape (10, 4)
    """

    C1: np.ndarray
    D11: np.ndarray
    D12: np.ndarray
    C2: np.ndarray
    D22: np.ndarray
    C3: np.ndarray
    D31: np.ndarray
    D32: np.ndarray


def _positive(name: str, value: object, n: int) -> np.ndarray:
    arr = as_finite_array(name, value)
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr.shape != (n,):
        raise DimensionError(f"{name} must be a number or have shape ({n},); got {arr.shape}")
    if np.any(arr <= 0):
        raise ValueError(f"{name} must be positive (a tolerance); got {arr}")
    return arr


def performance_channels(
    params: QuadParams,
    *,
    position_tol: object = 0.1,
    angle_tol: object = 0.2,
    input_tol: object = (2.0, 1.0, 1.0, 0.05),
) -> PerformanceChannels:
    """Performance channels by Bryson's rule: each output is a variable over its tolerance.

    The source never states its channels (errata 002-14). Here the three
    designs share **one** performance output, so that H-infinity, H2 and
    peak-to-peak designs differ only in the norm they minimise::

        z = ( x/p_x, y/p_y, z/p_z,  phi/a_phi, theta/a_theta, psi/a_psi,
              u1~/r_1, u2/r_2, u3/r_3, u4/r_4 )                  (10 entries, dimensionless)

    (deviations from hover; ``u1~ = u1 - m g``). ``|z_i| = 1`` means "variable i
    at its tolerance". Hence C1 = C2 = C3 (positions and attitude), D12 = D22 =
    D32 (inputs), and D11 = D31 = 0: the wind enters z only through the motion.
    The velocities are not penalised; they are observable through the
    positions, so (A, C1) is detectable and every optimum is stabilising.

    Default tolerances and why:

    * positions 0.1 m: an indoor station-keeping tolerance of 10 cm;
    * roll, pitch, yaw 0.2 rad (11.5 deg): inside the range where the
      linearization is good (chapter 12), and above the 0.115 rad of tilt
      that holding against the 0.9 N gust of Scenario 2 requires
      (``w / (m g)``);
    * thrust deviation 2 N: a quarter of the hover thrust ``m g = 7.85 N``;
    * roll and pitch inputs 1 N (torque ``l * 1 N = 0.3 N·m``): each rotor's
      thrust moves by 0.25 N, 13 % of its hover thrust;
    * yaw torque 0.05 N·m: each squared rotor speed moves by ``0.05/(4 d)``,
      30 % of its hover value.

    With these defaults the channels do not depend on ``params`` (so for the
    mass polytope of the LPV chapter only B1 and B2 vary); ``params`` is
    checked and kept in the signature so that tolerances tied to the mass can
    be added without changing callers.

    Parameters
    ----------
    params : QuadParams
    position_tol : float or array_like, shape (3,), optional
        Tolerances on x, y, z, m (default 0.1).
    angle_tol : float or array_like, shape (3,), optional
        Tolerances on phi, theta, psi, rad (default 0.2).
    input_tol : array_like, shape (4,), optional
        Tolerances on ``u1 - m g`` [N], u2 [N], u3 [N], u4 [N·m]
        (default ``(2.0, 1.0, 1.0, 0.05)``).

    Returns
    -------
    PerformanceChannels
        ``C1 = C2 = C3`` of shape (10, 12), ``D12 = D22 = D32`` of shape (10, 4),
        ``D11 = D31 = 0`` of shape (10, 3); rows named by :data:`PERFORMANCE_OUTPUTS`.

    Raises
    ------
    ValueError
        A tolerance that is not positive and finite, or of the wrong shape.

    Examples
    --------
    >>> ch = performance_channels(QuadParams())
    >>> ch.C1.shape, ch.D12.shape, float(ch.C1[0, 0]), float(ch.D12[9, 3])
    ((10, 12), (10, 4), 10.0, 20.0)
    """
    _check_params(params)
    pos = _positive("position_tol", position_tol, 3)
    ang = _positive("angle_tol", angle_tol, 3)
    inp = _positive("input_tol", input_tol, 4)
    C = np.zeros((10, 12))
    C[np.arange(6), _Z_STATES] = 1.0 / np.concatenate([pos, ang])
    D = np.zeros((10, 4))
    D[6:, :] = np.diag(1.0 / inp)
    Dw = np.zeros((10, 3))
    return PerformanceChannels(C, Dw, D, C.copy(), D.copy(), C.copy(), Dw.copy(), D.copy())


# ---------------------------------------------------------------------------
# gust scenarios
# ---------------------------------------------------------------------------

PID_INITIAL_STATE: np.ndarray = np.array([0.2, 0.0, 0.3, 0.15, 0.2, 0.0, 0.1, 0.0, -0.1, 0.0, 0.0, 0.0])
"""Initial state of the PID chapter (the source's 10-entry x0 read as the first 10 states, psi = psidot = 0;
errata 002-12): 0.2 m ahead, 0.3 m left and moving left at 0.15 m/s, 0.2 m high, rolled 0.1 rad, pitched -0.1 rad."""
PID_INITIAL_STATE.setflags(write=False)

SCENARIOS: tuple[str, ...] = ("nominal", "scenario1", "scenario2")
"""Names accepted by :func:`gust_scenario`."""

_AXES = {"x": 0, "y": 1, "z": 2}


@dataclass(frozen=True)
class GustScenario:
    """A simulation scenario: initial state, horizon and a rectangular wind-force pulse.

    Calling the scenario gives the wind force: ``scn(t)`` is ``force`` for
    ``start <= t < start + duration`` and 0 otherwise (right-continuous),
    shape ``np.shape(t) + (3,)``, N, inertial frame. :func:`simulate_state_feedback`
    and :func:`simulate_pid` integrate piecewise between :attr:`breakpoints`,
    so the jumps are resolved exactly (no stage straddles one).

    Attributes
    ----------
    name : str
    force : ndarray, shape (3,)
        Force of the gust (w_x, w_y, w_z), N, inertial frame, on the centre of mass.
    start : float
        Start of the gust, s.
    duration : float
        Duration, s (0: no gust).
    x0 : ndarray, shape (12,)
        Initial state (absolute; the target is hover at the origin).
    t_end : float
        Simulation horizon, s.
    description : str
    """

    name: str
    force: np.ndarray
    start: float
    duration: float
    x0: np.ndarray
    t_end: float
    description: str = ""

    def __call__(self, t: object) -> np.ndarray:
        tt = np.asarray(t, dtype=float)
        on = (tt >= self.start) & (tt < self.start + self.duration)
        return on[..., None] * self.force

    @property
    def breakpoints(self) -> tuple[float, ...]:
        """Times where the force jumps, s (empty without a gust)."""
        if self.duration <= 0 or not np.any(self.force):
            return ()
        return (float(self.start), float(self.start + self.duration))

    def time_grid(self, h: float = 5e-3) -> np.ndarray:
        """Uniform grid ``0, h, ..., t_end`` (s) that contains the breakpoints.

        Raises
        ------
        ValueError
            If ``h`` is not positive, or ``t_end`` or a breakpoint is not a multiple of ``h``.
        """
        h = float(h)
        if not (np.isfinite(h) and h > 0):
            raise ValueError(f"h must be a positive step in s; got {h!r}")
        for name, v in (("t_end", self.t_end),) + tuple(("breakpoint", b) for b in self.breakpoints):
            k = v / h
            if abs(k - round(k)) > 1e-9 * max(1.0, k):
                raise ValueError(f"h = {h:g} s must divide the scenario's {name} {v:g} s")
        return np.linspace(0.0, self.t_end, int(round(self.t_end / h)) + 1)


def gust_scenario(name: str, *, axis: str = "x", magnitude: float | None = None,
                  t_end: float | None = None) -> GustScenario:
    """The three scenarios of the source's §4.2, with the details it leaves out (errata 002-13).

    ==============  =========================================  =====================================  ======
    name            initial state                              wind force                             t_end
    ==============  =========================================  =====================================  ======
    ``nominal``     :data:`PID_INITIAL_STATE` (PID chapter)    none                                   20 s
    ``scenario1``   hover at the origin                        0.4 N along x, 8 s <= t < 9 s (mild)   20 s
    ``scenario2``   hover at the origin                        0.9 N along x, 8 s <= t < 12 s         20 s
    ==============  =========================================  =====================================  ======

    Assumptions (the source gives magnitudes without units or axis): the gust
    is a **force** in newtons on the centre of mass, along the inertial x
    axis (the text implies x); Scenario 1 starts at 8 s, like Scenario 2,
    "after the system has reached a steady state" (it starts at hover).
    0.4 N and 0.9 N are 5 % and 11.5 % of the weight ``m g = 7.85 N``.

    Parameters
    ----------
    name : {"nominal", "scenario1", "scenario2"}
    axis : {"x", "y", "z"}, optional
        Inertial axis of the gust (default "x").
    magnitude : float, optional
        Gust force in N, replacing the scenario's (signed).
    t_end : float, optional
        Horizon in s, replacing the scenario's.

    Returns
    -------
    GustScenario

    Raises
    ------
    ValueError
        Unknown name or axis, or a non-finite magnitude or horizon.

    Examples
    --------
    >>> s2 = gust_scenario("scenario2")
    >>> s2(8.0), s2.breakpoints
    (array([0.9, 0. , 0. ]), (8.0, 12.0))
    """
    if name not in SCENARIOS:
        raise ValueError(f"name must be one of {SCENARIOS}; got {name!r}")
    if axis not in _AXES:
        raise ValueError(f"axis must be one of {tuple(_AXES)}; got {axis!r}")
    table = {
        "nominal": (0.0, 0.0, 0.0, PID_INITIAL_STATE, 20.0,
                    "no wind, from the PID chapter's initial condition"),
        "scenario1": (0.4, 8.0, 1.0, np.zeros(12), 20.0, "mild gust: {f:g} N along {a} for 1 s from t = 8 s, from hover"),
        "scenario2": (0.9, 8.0, 4.0, np.zeros(12), 20.0, "intense gust: {f:g} N along {a} for 4 s from t = 8 s, from hover"),
    }
    f, start, dur, x0, T, text = table[name]
    if magnitude is not None:
        f = float(as_finite_array("magnitude", magnitude))
    if t_end is not None:
        T = float(as_finite_array("t_end", t_end))
        if T <= 0:
            raise ValueError(f"t_end must be positive; got {T!r}")
    force = np.zeros(3)
    force[_AXES[axis]] = f
    force.setflags(write=False)
    x0 = np.array(x0, dtype=float)
    x0.setflags(write=False)
    return GustScenario(name, force, start, dur, x0, T, text.format(f=f, a=axis))


# ---------------------------------------------------------------------------
# actuators
# ---------------------------------------------------------------------------

def rotor_speed_limit(params: QuadParams, thrust_to_weight: float = 2.0) -> float:
    """Largest rotor speed, rad/s, for a given thrust-to-weight ratio: ``sqrt(TW m g / (4 b))``.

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
    """The input the rotors actually produce when each is clipped to ``0 <= Omega_i <= omega_max``.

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
        raise DimensionError(f"u must have shape (..., 4) (inputs u1..u4); got {U.shape}")
    return np.clip(_speeds_squared(U, p), 0.0, om**2) @ mixer(p).T


# ---------------------------------------------------------------------------
# closed-loop simulation
# ---------------------------------------------------------------------------

@runtime_checkable
class GainSchedule(Protocol):
    """Anything with a method ``gain(t, x)`` returning the gain to use, shape (4, 12) or (m, 4, 12).

    ``t`` is the time in s and ``x`` the absolute state, (12,) or a batch
    (m, 12). The method is called at every Runge–Kutta stage, so it must be a
    function of (t, x) only (no internal memory): a mass schedule m(t) that
    selects among precomputed gains qualifies. A schedule that switches at
    given times should list them in a ``breakpoints`` attribute (grid points):
    :func:`simulate_state_feedback` then restarts the integration there and
    the switch is integrated exactly (see its Notes).
    """

    def gain(self, t: float, x: np.ndarray) -> np.ndarray: ...


GainLike = Union[np.ndarray, Callable[[float, np.ndarray], np.ndarray], GainSchedule]


@dataclass(frozen=True)
class ClosedLoopResponse:
    """A simulated closed-loop response on the nonlinear model.

    Shapes use N = len(t) and, for a batch of m simulations, an extra axis m
    after the time axis (as :func:`helpers.rk4` returns them).

    Attributes
    ----------
    t : ndarray, shape (N,)
        Time, s.
    x : ndarray, shape (N, 12) or (N, m, 12)
        Absolute state (m, m/s, rad, rad/s).
    u : ndarray, shape (N, 4) or (N, m, 4)
        Input applied to the plant (after rotor saturation if any): N, N, N, N·m.
    u_cmd : ndarray, shape of u
        Input commanded by the controller (equal to u without saturation).
    u_eq : ndarray, shape of u
        The controller's feed-forward along t (the hover input, or a scheduled one).
    w : ndarray, shape (N, 3) or (N, m, 3)
        Wind force at the sample times, N (zeros without wind).
    x_eq : ndarray, shape (12,)
        Target state (hover point).
    params : QuadParams
        Parameters of the controller's model (used for l, b, d in :func:`response_metrics`).
    omega_max : float or None
        Rotor speed limit used, rad/s (None: ideal actuators).
    controller_state : ndarray or None
        Internal states of a dynamic controller (the PID's 6 integrators), shape (N, [m,] 6).
    """

    t: np.ndarray
    x: np.ndarray
    u: np.ndarray
    u_cmd: np.ndarray
    u_eq: np.ndarray
    w: np.ndarray
    x_eq: np.ndarray
    params: QuadParams
    omega_max: float | None = None
    controller_state: np.ndarray | None = None

    @property
    def batch(self) -> int | None:
        """Number of simulations in a batch, or None for a single one."""
        return None if self.x.ndim == 2 else int(self.x.shape[1])

    def member(self, i: int) -> "ClosedLoopResponse":
        """The i-th simulation of a batch, as a single response."""
        if self.batch is None:
            raise ValueError("member(i) needs a batch response; this one is a single simulation")
        if not -self.batch <= int(i) < self.batch:
            raise IndexError(f"i must be in [0, {self.batch}); got {i}")
        cs = None if self.controller_state is None else self.controller_state[:, i]
        return ClosedLoopResponse(self.t, self.x[:, i], self.u[:, i], self.u_cmd[:, i], self.u_eq[:, i],
                                  self.w[:, i], self.x_eq, self.params, self.omega_max, cs)


def _as_gain_function(K: object) -> tuple[Callable[[float, np.ndarray], np.ndarray], np.ndarray | None]:
    """A function (t, x) -> gain and, for a constant gain, the array itself."""
    if isinstance(K, GainSchedule) and not isinstance(K, np.ndarray):
        return K.gain, None
    if callable(K) and not isinstance(K, np.ndarray):
        return K, None
    Ka = as_finite_array("K", K)
    if Ka.shape[-2:] != (4, 12) or Ka.ndim not in (2, 3):
        raise DimensionError(f"K must have shape (4, 12) or a batch (m, 4, 12) (u = u_eq + K (x - x_eq)); got {Ka.shape}")
    return (lambda t, x: Ka), Ka


def _constant(value: Any) -> Callable[[float], Any]:
    """``t -> value``, marked as constant between (no) breakpoints."""
    def f(t: float) -> Any:
        return value
    f._piecewise_constant = True  # type: ignore[attr-defined]
    return f


def _constant_between_breakpoints(source: object) -> bool:
    """True if a time-dependent input is constant between consecutive entries of its ``breakpoints``.

    Such an input (a gust, a payload profile's plant or feed-forward, a gain schedule played back
    from samples, a constant) is evaluated once per integration segment instead of at every stage.
    Objects declare it with a true ``_piecewise_constant`` attribute (a gain schedule so marked
    must not depend on the state).
    """
    return source is None or type(source) is GustScenario or bool(getattr(source, "_piecewise_constant", False))


def _on_segment(fn: Callable, constant: bool, t_seg: float, *args: Any) -> Callable:
    """``fn`` on one integration segment: its value at ``t_seg`` if it is constant there, else ``fn`` itself."""
    if not constant:
        return fn
    value = fn(t_seg, *args)
    return lambda *a: value


def _apply_gain(Kt: np.ndarray, dx: np.ndarray) -> np.ndarray:
    Kt = np.asarray(Kt, dtype=float)
    if Kt.shape[-2:] != (4, 12):
        raise DimensionError(f"the gain must have shape (4, 12) or (m, 4, 12); got {Kt.shape}")
    if Kt.ndim == 2:
        return dx @ Kt.T
    return np.einsum("...ij,...j->...i", Kt, dx)


def _time_function(name: str, value: object, shape: tuple[int, ...]) -> Callable[[float], Any]:
    """A constant array or a callable of t, as a callable of t."""
    if value is None:
        return _constant(None)
    if callable(value):
        return value
    arr = as_finite_array(name, value)
    if arr.shape[-len(shape):] != shape:
        raise DimensionError(f"{name} must have shape {shape} or (m,) + {shape}, or be a callable of t; got {arr.shape}")
    return _constant(arr)


def _plant_params(plant_params: object, default: QuadParams, batch: int | None = None) -> Callable[[float], Any]:
    """``plant_params`` as a callable of t: a QuadParams, or a :class:`_PlantBatch` for a list (one per member)."""
    if plant_params is None:
        return _constant(default)
    if isinstance(plant_params, QuadParams):
        return _constant(plant_params)
    if isinstance(plant_params, (list, tuple)):
        if batch is None or len(plant_params) != batch:
            raise DimensionError(f"a list of plant_params needs one per batch member ({batch} simulations); "
                                 f"got {len(plant_params)}")
        return _StackedPlant(list(plant_params))
    if callable(plant_params):
        return plant_params
    raise TypeError(f"plant_params must be a QuadParams, a callable t -> QuadParams or a list of them; "
                    f"got {type(plant_params).__name__}")


class _PlantBatch:
    """The parameters of m plants as arrays of shape (m,), for :func:`_rhs` (one plant per batch member)."""

    def __init__(self, members: list[QuadParams]) -> None:
        self.members = members
        self.size = len(members)
        for f in fields(QuadParams):
            setattr(self, f.name, np.array([getattr(q, f.name) for q in members]))
        self.m_col = self.m[:, None]
        self.bd = np.stack([self.b, self.b, self.b, self.d], axis=-1)  # (m, 4)
        self.any_Jr = bool(np.any(self.Jr > 0))


class _StackedPlant:
    """One plant per batch member (QuadParams or callables t -> QuadParams): called with t, a :class:`_PlantBatch`.

    Each distinct source is called once per evaluation; the batch is cached on the parameter
    values (QuadParams is hashable), so a piecewise-constant plant builds it once per piece.
    """

    def __init__(self, plants: list) -> None:
        sources: list = []
        self.index: list[int] = []
        for i, q in enumerate(plants):
            if not (isinstance(q, QuadParams) or callable(q)):
                raise TypeError(f"plant_params[{i}] must be a QuadParams or a callable t -> QuadParams; "
                                f"got {type(q).__name__}")
            for j, src in enumerate(sources):
                if src is q:
                    break
            else:
                j = len(sources)
                sources.append(q)
            self.index.append(j)
        self.sources = sources
        self.breakpoints = tuple(sorted({b for q in sources for b in _breakpoints(q)}))
        self._piecewise_constant = all(isinstance(q, QuadParams) or _constant_between_breakpoints(q) for q in sources)
        self._cache: dict[tuple, _PlantBatch] = {}

    def __call__(self, t: float) -> _PlantBatch:
        values = tuple(q if isinstance(q, QuadParams) else q(t) for q in self.sources)
        batch = self._cache.get(values)
        if batch is None:
            for q in values:
                _check_params(q)
            if len(self._cache) > 64:
                self._cache.clear()
            batch = self._cache[values] = _PlantBatch([values[j] for j in self.index])
        return batch


def _breakpoints(source: object) -> tuple[float, ...]:
    """The ``breakpoints`` attribute of a time-dependent input (times in s where it jumps), or ()."""
    if source is None or isinstance(source, (np.ndarray, QuadParams)):
        return ()
    return tuple(float(b) for b in (getattr(source, "breakpoints", ()) or ()))


def _segments(t: np.ndarray, sources: Mapping[str, object]) -> list[tuple[int, int]]:
    """Index ranges [a, b] of t between the breakpoints of the inputs (which must be grid points).

    ``sources`` maps an argument's name (for the message) to the input; an input without
    a ``breakpoints`` attribute adds none.
    """
    cuts = {0, t.size - 1}
    for name, source in sources.items():
        for bp in _breakpoints(source):
            if not t[0] < bp < t[-1]:
                continue
            k = int(np.argmin(np.abs(t - bp)))
            if abs(t[k] - bp) > 1e-9 * max(1.0, abs(bp)):
                raise ValueError(f"{name}.breakpoints must lie on the time grid t (the jump at {bp:g} s falls between "
                                 f"t[{k}] = {t[k]:g} s and its neighbour); use scenario.time_grid(h)")
            cuts.add(k)
    cuts_sorted = sorted(cuts)
    return list(zip(cuts_sorted[:-1], cuts_sorted[1:]))


class _StackedWind:
    """One wind per batch member: called with a time it returns shape (m, 3); its breakpoints are the union.

    When every member is a :class:`GustScenario` or None (the usual case), the pulses are
    evaluated for the whole batch at once from arrays of their forces and on/off times,
    with the same comparisons as :meth:`GustScenario.__call__` (so the values are identical).
    """

    def __init__(self, winds: list) -> None:
        for i, w in enumerate(winds):
            if w is not None and not callable(w):
                raise TypeError(f"w[{i}] must be None, a GustScenario or a callable w(t); got {type(w).__name__}")
        self.winds = list(winds)
        self.breakpoints = tuple(sorted({float(b) for w in winds for b in (getattr(w, "breakpoints", ()) or ())}))
        self.vectorized = all(w is None or type(w) is GustScenario for w in winds)
        self._piecewise_constant = all(_constant_between_breakpoints(w) for w in winds)
        if self.vectorized:
            self._force = np.array([np.zeros(3) if w is None else w.force for w in winds], dtype=float)
            self._start = np.array([np.inf if w is None else w.start for w in winds], dtype=float)
            self._stop = np.array([np.inf if w is None else w.start + w.duration for w in winds], dtype=float)

    def __call__(self, t: object) -> np.ndarray:
        if self.vectorized:
            tt = np.asarray(t, dtype=float)[..., None]              # shape s + (1,)
            on = (tt >= self._start) & (tt < self._stop)           # s + (m,)
            return on[..., None] * self._force                     # s + (m, 3)
        shape = np.shape(t) + (3,)
        return np.stack([np.zeros(shape) if w is None else np.broadcast_to(w(t), shape) for w in self.winds], axis=-2)


def _as_wind(w: object, batch: int | None) -> object:
    if isinstance(w, (list, tuple)):
        if batch is None or len(w) != batch:
            raise DimensionError(f"a list of winds needs one per batch member ({batch} simulations); got {len(w)}")
        return _StackedWind(list(w))
    if w is not None and not callable(w):
        raise TypeError(f"w must be None, a GustScenario, a callable w(t) or a list of them; got {type(w).__name__}")
    return w


def _plant_rhs(X: np.ndarray, U: np.ndarray, W: object, p: object) -> np.ndarray:
    """:func:`quadcopter` for the simulation loops: the same right-hand side, checks only what can vary.

    ``X`` comes from the integrator and ``U`` from the control law (arrays); a wind, a plant or
    shapes outside the common case (one u and at most one w per state) go through
    :func:`quadcopter`, which checks them and names what is wrong. Overflow warnings are the
    caller's to silence (:func:`_integrate` does, for the whole integration).
    """
    if W is not None:
        W = np.asarray(W, dtype=float)
    lead = X.shape[:-1]
    batch_p = type(p) is _PlantBatch
    if (not (type(p) is QuadParams or (batch_p and lead == (p.size,)))
            or U.shape[:-1] != lead or U.shape[-1:] != (4,) or X.shape[-1:] != (12,)
            or (W is not None and (W.shape[-1:] != (3,) or W.shape[:-1] not in ((), lead) or not np.isfinite(W).all()))):
        if not batch_p:
            return quadcopter(0.0, X, U, p, w=W)
        # one plant per member: check the shapes with the first member's parameters (the message names
        # the argument), then require the full batch everywhere
        quadcopter(0.0, X, U, p.members[0], w=W)
        if lead != (p.size,) or U.shape[:-1] != lead or (W is not None and W.shape[:-1] not in ((), lead)):
            raise DimensionError(f"with one plant per batch member ({p.size}), x and u must be batches of {p.size}; "
                                 f"got x {X.shape}, u {U.shape}")
    return _rhs(X, U, W, p, np.empty(X.shape))  # the caller sets np.errstate (see _integrate)


def _saturation(p: QuadParams, omega_max: float | None) -> Callable[[np.ndarray], np.ndarray] | None:
    """``u -> saturate_rotors(u, p, omega_max)`` with the checks and the mixer done once (None: ideal)."""
    if omega_max is None:
        return None
    saturate_rotors(np.zeros(4), p, omega_max)  # validates omega_max
    w2max = float(as_finite_array("omega_max", omega_max)) ** 2
    M_T = mixer(p).T

    def actuate(u: np.ndarray) -> np.ndarray:  # the arithmetic of saturate_rotors
        return np.clip(_speeds_squared(u, p), 0.0, w2max) @ M_T

    return actuate


def _clipped_clock(lo: float, hi: float) -> Callable[[float], float]:
    """Stage time -> the same time moved into the open segment (lo, hi) by a relative 1e-9."""
    d = 1e-9 * (hi - lo)
    lo_d, hi_d = lo + d, hi - d
    return lambda tt: min(max(tt, lo_d), hi_d)


def _integrate(make_f: Callable[[Callable[[float], float]], Callable], s0: np.ndarray, t: np.ndarray,
               sources: Mapping[str, object]) -> np.ndarray:
    """rk4 on each segment between the breakpoints of the inputs.

    ``make_f(clock)`` builds the right-hand side of one segment; it must evaluate every
    time-dependent input (wind, plant, feed-forward, the time argument of a gain schedule)
    at ``clock(t)``, the stage time moved into the open segment. A piecewise-constant input
    whose jumps are breakpoints is then constant on each segment, and integrated exactly;
    a smooth input sees a time shifted by at most 1e-9 of the segment length.
    """
    S = np.empty((t.size,) + s0.shape)
    S[0] = s0
    # a state that blows up is reported by rk4's NonFiniteStateError (with its step), not by numpy warnings
    with np.errstate(over="ignore", invalid="ignore"):
        for a, b in _segments(t, sources):
            S[a:b + 1] = rk4(make_f(_clipped_clock(t[a], t[b])), S[a], t[a:b + 1])
    return S


def _wind_samples(w: object, t: np.ndarray, lead: tuple[int, ...]) -> np.ndarray:
    out = np.zeros((t.size,) + lead + (3,))
    if w is None:
        return out
    if isinstance(w, GustScenario):
        out[:] = w(t).reshape((t.size,) + (1,) * len(lead) + (3,))
        return out
    if isinstance(w, _StackedWind) and w.vectorized:
        out[:] = w(t)
        return out
    for k, tk in enumerate(t):
        out[k] = w(tk)
    return out


def simulate_state_feedback(
    params: QuadParams,
    K: GainLike,
    t: object,
    x0: object = None,
    *,
    w: object = None,
    x_eq: object = None,
    u_eq: object = None,
    omega_max: float | None = None,
    plant_params: object = None,
) -> ClosedLoopResponse:
    """Simulate ``u = u_eq + K (x - x_eq)`` on the nonlinear quadcopter with :func:`helpers.rk4`.

    Parameters
    ----------
    params : QuadParams
        The controller's model: its hover input is the default ``u_eq`` and it
        is the default plant.
    K : array_like, shape (4, 12) or (m, 4, 12); or callable ``K(t, x)``; or a :class:`GainSchedule`
        Constant gain (a batch of m gains simulates m closed loops at once),
        or a gain computed from the time (s) and the absolute state (12,) or
        (m, 12) at every stage, returning (4, 12) or (m, 4, 12).
    t : array_like, shape (N,)
        Time grid, s (e.g. ``scenario.time_grid(0.005)``). The step must
        resolve the fastest closed-loop pole: RK4 needs ``h |lambda| < 2.78``.
    x0 : array_like, shape (12,) or (m, 12), optional
        Initial absolute state (default ``x_eq``).
    w : callable ``w(t)``, :class:`GustScenario`, or a list of them, optional
        Wind force, N, shape (3,) or (m, 3); a list gives one wind per batch
        member (None for no wind).
    x_eq : array_like, shape (12,), optional
        Target state (default hover at the origin, :func:`hover_state`).
    u_eq : array_like, shape (4,) or (m, 4), or callable ``u_eq(t)``, optional
        Feed-forward (default :func:`hover_input` of ``params``, i.e. ``(m g, 0, 0, 0)``).
        A callable serves a scheduled feed-forward, e.g. ``m(t) g``.
    omega_max : float, optional
        Rotor speed limit, rad/s: the applied input is :func:`saturate_rotors`
        of the commanded one (rotor speeds clipped to ``[0, omega_max]``).
        Default: ideal actuators (any u, even a negative squared rotor speed).
    plant_params : QuadParams or callable ``t -> QuadParams``, or a list of them, optional
        The simulated plant, if it differs from the controller's model (model
        mismatch; a time-varying mass). Default ``params``. A list gives one
        plant per batch member (e.g. constant-mass and payload-drop flights in
        one run).

    Returns
    -------
    ClosedLoopResponse
        t, x, u (applied), u_cmd, u_eq, w along t; with a batch, shapes (N, m, ...).

    Raises
    ------
    DimensionError, ValueError
        Bad shapes, a bad grid, breakpoints off the grid.
    NonFiniteStateError
        The simulation blew up (the message names the step).

    Notes
    -----
    Jumps. If the wind, ``plant_params``, ``u_eq`` or the gain schedule ``K`` has a
    ``breakpoints`` attribute (times in s where it jumps; they must be grid points, e.g.
    :attr:`GustScenario.breakpoints`), the integration restarts at every one of them, and
    inside each segment all four are evaluated at the stage time moved into the open
    segment (by a relative 1e-9). A piecewise-constant input (a gust, a payload drop, a
    switched gain) is therefore constant within every RK4 step and the result keeps the
    method's fourth order; without declared breakpoints the last stage of the step that
    ends at a jump would see the new value, a local error of order h at each jump.
    A smooth input is evaluated at the stage times (to within the 1e-9 shift).

    Examples
    --------
    >>> p = QuadParams()
    >>> K = np.zeros((4, 12)); K[0, 4], K[0, 5] = -8.0, -4.0     # altitude PD only
    >>> x0 = hover_state((0.0, 0.0, 0.5))
    >>> r = simulate_state_feedback(p, K, np.linspace(0.0, 5.0, 501), x0)
    >>> bool(abs(r.x[-1, 4]) < 1e-3)
    True
    """
    p = _check_params(params)
    tt = check_time_grid(t)
    xe = hover_state() if x_eq is None else as_finite_array("x_eq", x_eq)
    if xe.shape != (12,):
        raise DimensionError(f"x_eq must have shape (12,); got {xe.shape}")
    gain, K_const = _as_gain_function(K)
    ueq = _time_function("u_eq", hover_input(p) if u_eq is None else u_eq, (4,))
    actuate = _saturation(p, omega_max)
    x_init = np.array(xe if x0 is None else as_finite_array("x0", x0), dtype=float)
    if x_init.shape[-1:] != (12,) or x_init.ndim > 2:
        raise DimensionError(f"x0 must have shape (12,) or (m, 12); got {x_init.shape}")
    if K_const is not None and K_const.ndim == 3 and x_init.ndim == 1:
        x_init = np.broadcast_to(x_init, (K_const.shape[0], 12)).copy()
    if K_const is not None and K_const.ndim == 3 and x_init.shape[0] != K_const.shape[0]:
        raise DimensionError(f"a batch of {K_const.shape[0]} gains needs x0 of shape (12,) or ({K_const.shape[0]}, 12); "
                             f"got {x_init.shape}")

    batch = None if x_init.ndim == 1 else x_init.shape[0]
    w = _as_wind(w, batch)
    wind = _time_function("w", w, (3,))
    plant = _plant_params(plant_params, p, batch)

    def command(tk: float, x: np.ndarray) -> np.ndarray:
        return ueq(tk) + _apply_gain(gain(tk, x), x - xe)

    # one stage through the checks first: wrong shapes of u_eq, w, the gain or the plants are named here
    u0 = np.asarray(command(tt[0], x_init), dtype=float)
    with np.errstate(over="ignore", invalid="ignore"):
        _plant_rhs(x_init, u0 if actuate is None else actuate(u0), wind(tt[0]), plant(tt[0]))

    const = {name: _constant_between_breakpoints(v) for name, v in (("w", wind), ("u_eq", ueq), ("plant", plant))}
    const["K"] = K_const is not None or _constant_between_breakpoints(K)

    def make_f(clock: Callable[[float], float]) -> Callable[[float, np.ndarray], np.ndarray]:
        # inputs constant on this segment are evaluated once, the others at every stage (at clock(t))
        t_seg = clock(-np.inf)
        wind_s, ueq_s, plant_s = (_on_segment(fn, const[n], t_seg) for n, fn in
                                  (("w", wind), ("u_eq", ueq), ("plant", plant)))
        gain_s = _on_segment(gain, const["K"], t_seg, x_init)

        def f(tk: float, x: np.ndarray) -> np.ndarray:
            tc = clock(tk)
            u = ueq_s(tc) + _apply_gain(gain_s(tc, x), x - xe)
            return _plant_rhs(x, u if actuate is None else actuate(u), wind_s(tc), plant_s(tc))
        return f

    sources = {"w": w, "plant_params": plant, "u_eq": u_eq, "K": K}
    X = _integrate(make_f, x_init, tt, sources)
    lead = X.shape[1:-1]
    if K_const is not None and not callable(u_eq):
        U_eq = np.broadcast_to(ueq(0.0), X.shape[:-1] + (4,)).copy()
        U_cmd = U_eq + _apply_gain(K_const if K_const.ndim == 2 else K_const[None], X - xe)
    elif const["K"] and const["u_eq"]:  # both constant between breakpoints: one evaluation per segment
        U_eq = np.empty(X.shape[:-1] + (4,))
        U_cmd = np.empty_like(U_eq)
        segs = _segments(tt, sources)
        for a, b in segs:
            rows = slice(a, b + 1 if b == tt.size - 1 else b)  # right-continuous: t[b] belongs to the next one
            Kt = np.asarray(gain(tt[a], X[a]), dtype=float)
            U_eq[rows] = ueq(tt[a])
            U_cmd[rows] = U_eq[rows] + _apply_gain(Kt if Kt.ndim == 2 else Kt[None], X[rows] - xe)
    else:
        U_eq = np.empty(X.shape[:-1] + (4,))
        U_cmd = np.empty_like(U_eq)
        for k, tk in enumerate(tt):
            U_eq[k] = ueq(tk)
            U_cmd[k] = U_eq[k] + _apply_gain(gain(tk, X[k]), X[k] - xe)
    U = U_cmd if actuate is None else actuate(U_cmd)
    return ClosedLoopResponse(tt, X, U, U_cmd, U_eq, _wind_samples(w, tt, lead), xe, p,
                              None if omega_max is None else float(omega_max))


# ---------------------------------------------------------------------------
# the cascaded PID of chapter 13
# ---------------------------------------------------------------------------

@dataclass(frozen=True)
class PIDGains:
    """Gains of the cascaded PID (the source's Table 4.1); units as the loops read them.

    Attributes
    ----------
    kp_pos, ki_pos, kd_pos : float
        Position loop, position error -> desired acceleration: (m/s²)/m, (m/s²)/(m·s), (m/s²)/(m/s).
    kp_z, ki_z, kd_z : float
        Altitude loop, height error -> thrust: N/m, N/(m·s), N/(m/s).
    kp_att, ki_att, kd_att : float
        Attitude loops, angle error -> u2, u3 (N) and u4 (N·m): per rad, per rad·s, per rad/s.
    """

    kp_pos: float = 2.0
    ki_pos: float = 0.3
    kd_pos: float = 4.0
    kp_z: float = 35.0
    ki_z: float = 14.5
    kd_z: float = 9.0
    kp_att: float = 13.0
    ki_att: float = 0.5
    kd_att: float = 1.5


def _pid(x: np.ndarray, xi: np.ndarray, p: QuadParams, k: PIDGains, ref: tuple, literal: bool):
    # vectorised over the axes (it runs at every Runge-Kutta stage); element by element the same
    # arithmetic as the loops of pid_law's docstring
    lead = np.broadcast_shapes(x.shape[:-1], xi.shape[:-1])
    psi_d = ref[3]
    e = np.empty(lead + (6,))  # errors of x, y, z, phi, theta, psi
    e[..., :3] = np.asarray(ref[:3], dtype=float) - x[..., 0:5:2]
    a_d = k.kp_pos * e[..., :2] + k.ki_pos * xi[..., :2] - k.kd_pos * x[..., 1:4:2]  # desired accelerations, m/s^2
    ax_d, ay_d = a_d[..., 0], a_d[..., 1]
    scale = 1.0 if literal else 1.0 / p.g                # m/u1 at hover
    s_psi, c_psi = np.sin(x[..., 10]), np.cos(x[..., 10])
    e[..., 3] = scale * (ax_d * s_psi - ay_d * c_psi) - x[..., 6]    # phi_d - phi
    e[..., 4] = scale * (ax_d * c_psi + ay_d * s_psi) - x[..., 8]    # theta_d - theta
    e[..., 5] = psi_d - x[..., 10]
    c = np.cos(x[..., 6:9:2])                                         # cos phi, cos theta
    u = np.empty(lead + (4,))
    u[..., 0] = (p.m * p.g + k.kp_z * e[..., 2] + k.ki_z * xi[..., 2] - k.kd_z * x[..., 5]) / (c[..., 0] * c[..., 1])
    u[..., 1:] = k.kp_att * e[..., 3:] + k.ki_att * xi[..., 3:] - k.kd_att * x[..., 7::2]
    return u, e


def _check_ref(ref: object) -> tuple[float, float, float, float]:
    r = as_finite_array("ref", ref)
    if r.shape != (4,):
        raise DimensionError(f"ref must be (x_d [m], y_d [m], z_d [m], psi_d [rad]), shape (4,); got {r.shape}")
    return tuple(float(v) for v in r)  # type: ignore[return-value]


def pid_law(x: object, xi: object, params: QuadParams, gains: PIDGains | None = None,
            ref: object = (0.0, 0.0, 0.0, 0.0), literal: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """The cascaded PID of the PID chapter (the source's §4.1, with its errata repaired).

    Position loop -> desired accelerations ``(u_x, u_y)`` -> desired roll and pitch
    ``phi_d = (u_x sin psi - u_y cos psi)/g``, ``theta_d = (u_x cos psi + u_y sin psi)/g``
    (the factor ``1/g`` that the source's (4.4)-(4.5) drop, errata 002-12);
    attitude loops -> u2, u3, u4; altitude loop plus hover feed-forward,
    divided by ``cos phi cos theta`` -> u1. Derivatives act on the measurement.

    Parameters
    ----------
    x : array_like, shape (12,) or (m, 12)
        Plant state.
    xi : array_like, shape (6,) or (m, 6)
        Integrals of the errors of (x, y, z, phi, theta, psi): m·s and rad·s.
    params : QuadParams
        The controller's model (m and g of the feed-forward).
    gains : PIDGains, optional
        Default: Table 4.1.
    ref : array_like, shape (4,), optional
        ``(x_d, y_d, z_d, psi_d)`` in m and rad (default hover at the origin, heading 0).
    literal : bool, optional
        Use (4.4)-(4.5) as printed, without ``1/g`` (unstable; for the erratum).

    Returns
    -------
    u : ndarray, shape (4,) or (m, 4)
        ``(u1 [N], u2 [N], u3 [N], u4 [N·m])``.
    e : ndarray, shape (6,) or (m, 6)
        The errors, i.e. the integrators' input ``xi' = e``.
    """
    p = _check_params(params)
    X = _vector("x", x, 12, "the 12 states", finite=False)
    XI = _vector("xi", xi, 6, "the 6 PID integrators", finite=False)
    return _pid(X, XI, p, PIDGains() if gains is None else gains, _check_ref(ref), bool(literal))


def pid_closed_loop(
    params: QuadParams,
    gains: PIDGains | None = None,
    *,
    ref: object = (0.0, 0.0, 0.0, 0.0),
    literal: bool = False,
    actuator: Callable[[np.ndarray], np.ndarray] | None = None,
    plant_params: object = None,
    w: Callable[[float], Any] | None = None,
) -> Callable[[float, np.ndarray], np.ndarray]:
    """Right-hand side ``f(t, s)`` of the PID closed loop, ``s = (x, xi)`` with 18 entries.

    Parameters
    ----------
    params : QuadParams
        The controller's model.
    gains, ref, literal
        As in :func:`pid_law`.
    actuator : callable ``u_cmd -> u_applied``, optional
        Maps the commanded input to the applied one (default ideal), e.g.
        ``lambda u: saturate_rotors(u, p, omega_max)``.
    plant_params : QuadParams or callable ``t -> QuadParams``, optional
        The simulated plant (default ``params``).
    w : callable ``w(t)``, optional
        Wind force, N, shape (3,) or (m, 3).

    Returns
    -------
    callable ``f(t, s)``, s of shape (18,) or (m, 18)
    """
    p = _check_params(params)
    k = PIDGains() if gains is None else gains
    return _pid_loop(p, k, _check_ref(ref), bool(literal), actuator, _plant_params(plant_params, p),
                     _time_function("w", w, (3,)))


def _pid_loop(p: QuadParams, k: PIDGains, r: tuple, literal: bool,
              actuator: Callable[[np.ndarray], np.ndarray] | None, plant: Callable[[float], QuadParams],
              wind: Callable[[float], Any], clock: Callable[[float], float] | None = None,
              ) -> Callable[[float, np.ndarray], np.ndarray]:
    """The PID closed loop ``f(t, s)``; with a ``clock``, plant and wind are evaluated at ``clock(t)``."""

    if clock is not None:  # inputs constant on this segment are evaluated once
        t_seg = clock(-np.inf)
        wind = _on_segment(wind, _constant_between_breakpoints(wind), t_seg)
        plant = _on_segment(plant, _constant_between_breakpoints(plant), t_seg)

    def f(t: float, s: np.ndarray) -> np.ndarray:
        tc = t if clock is None else clock(t)
        x, xi = s[..., :12], s[..., 12:]
        u, e = _pid(x, xi, p, k, r, literal)
        if actuator is not None:
            u = actuator(u)
        out = np.empty(s.shape)
        out[..., :12] = _plant_rhs(x, np.asarray(u, dtype=float), wind(tc), plant(tc))
        out[..., 12:] = e
        return out

    if clock is not None:  # inside _integrate, which silences overflow warnings
        return f

    def f_quiet(t: float, s: np.ndarray) -> np.ndarray:
        with np.errstate(over="ignore", invalid="ignore"):
            return f(t, s)

    return f_quiet


def simulate_pid(
    params: QuadParams,
    t: object,
    x0: object = None,
    *,
    gains: PIDGains | None = None,
    ref: object = (0.0, 0.0, 0.0, 0.0),
    w: object = None,
    omega_max: float | None = None,
    plant_params: object = None,
) -> ClosedLoopResponse:
    """Simulate the cascaded PID on the nonlinear model (integrators start at 0), like
    :func:`simulate_state_feedback`.

    Parameters
    ----------
    params, t, x0, w, omega_max, plant_params
        As in :func:`simulate_state_feedback` (a list of plants gives one per batch member;
        jumps of the wind and of the plant listed as ``breakpoints`` are integrated exactly).
    gains, ref
        As in :func:`pid_law`; the target state is hover at ``ref``.

    Returns
    -------
    ClosedLoopResponse
        ``controller_state`` holds the 6 integrators; ``u_eq`` is the hover input.
    """
    p = _check_params(params)
    tt = check_time_grid(t)
    r = _check_ref(ref)
    xe = hover_state(r[:3], r[3])
    x_init = np.array(xe if x0 is None else as_finite_array("x0", x0), dtype=float)
    if x_init.shape[-1:] != (12,) or x_init.ndim > 2:
        raise DimensionError(f"x0 must have shape (12,) or (m, 12); got {x_init.shape}")
    actuator = _saturation(p, omega_max)
    k = PIDGains() if gains is None else gains
    batch = None if x_init.ndim == 1 else x_init.shape[0]
    plant = _plant_params(plant_params, p, batch)
    w = _as_wind(w, batch)
    wind = _time_function("w", w, (3,))
    s0 = np.concatenate([x_init, np.zeros(x_init.shape[:-1] + (6,))], axis=-1)
    pid_closed_loop(p, k, ref=r, actuator=actuator, plant_params=plant, w=wind)(tt[0], s0)  # checked once
    S = _integrate(lambda clock: _pid_loop(p, k, r, False, actuator, plant, wind, clock), s0, tt,
                   {"w": w, "plant_params": plant})
    X, XI = S[..., :12], S[..., 12:]
    U_cmd, _ = _pid(X, XI, p, k, r, False)
    U = U_cmd if actuator is None else actuator(U_cmd)
    U_eq = np.broadcast_to(hover_input(p), U.shape).copy()
    return ClosedLoopResponse(tt, X, U, U_cmd, U_eq, _wind_samples(w, tt, X.shape[1:-1]), xe, p,
                              None if omega_max is None else float(omega_max), XI)


# ---------------------------------------------------------------------------
# figures of merit of one response
# ---------------------------------------------------------------------------

RESPONSE_METRIC_UNITS: dict[str, str] = {
    "peak_position_error": "m",
    "rms_position_error": "m",
    "peak_tilt": "rad",
    "control_energy": "N²·s",
    "peak_roll_torque": "N·m",
    "peak_pitch_torque": "N·m",
    "peak_yaw_torque": "N·m",
    "peak_rotor_speed": "rad/s",
    "min_rotor_speed_squared": "rad²/s²",
    "settling_time": "s",
    "input_rms_frequency": "Hz",
}
"""Unit of each field of :class:`ResponseMetrics`."""


@dataclass(frozen=True, eq=False)
class ResponseMetrics(Mapping[str, float]):
    """Figures of merit of one closed-loop response; also a read-only mapping (``dict(m)``).

    Attributes
    ----------
    peak_position_error : float
        ``max_t |p(t) - p_eq|``, m (p = (x, y, z), Euclidean norm).
    rms_position_error : float
        ``sqrt( (1/T) ∫ |p - p_eq|² dt )`` over the whole horizon T, m.
    peak_tilt : float
        Largest angle between the thrust axis z_B and the vertical,
        ``arccos(cos phi cos theta)``, rad.
    control_energy : float
        ``∫ |u - u_eq|² dt`` of the applied input, N²·s (u4 counted in N·m).
    peak_roll_torque, peak_pitch_torque, peak_yaw_torque : float
        ``max |l u2|``, ``max |l u3|``, ``max |u4|``, N·m.
    peak_rotor_speed : float
        Largest rotor speed the applied input needs, rad/s (from the inverse mixer).
    min_rotor_speed_squared : float
        Smallest squared rotor speed, rad²/s²: negative means the command is infeasible.
    settling_time : float
        Time from ``since`` until ``|p - p_eq| <= band`` for good, s; 0 if never
        outside after ``since``, nan if outside at the end.
    input_rms_frequency : float
        RMS (Rice) frequency of the input deviation, Hz:
        ``sqrt(∫|du/dt|² / ∫|u - u_eq|²) / (2 pi)``; a sinusoid of frequency f gives f.
        A number for "chattering": smooth inputs give a fraction of a hertz.
    """

    peak_position_error: float
    rms_position_error: float
    peak_tilt: float
    control_energy: float
    peak_roll_torque: float
    peak_pitch_torque: float
    peak_yaw_torque: float
    peak_rotor_speed: float
    min_rotor_speed_squared: float
    settling_time: float
    input_rms_frequency: float

    def __getitem__(self, key: str) -> float:
        if key not in RESPONSE_METRIC_UNITS:
            raise KeyError(key)
        return float(getattr(self, key))

    def __iter__(self) -> Iterator[str]:
        return iter(RESPONSE_METRIC_UNITS)

    def __len__(self) -> int:
        return len(RESPONSE_METRIC_UNITS)


def _trapz(y: np.ndarray, t: np.ndarray) -> float:
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(t)))


def response_metrics(response: ClosedLoopResponse, *, band: float = 0.01,
                     since: float | None = None) -> ResponseMetrics:
    """Figures of merit of one response (see :class:`ResponseMetrics`).

    Parameters
    ----------
    response : ClosedLoopResponse
        A single simulation (for a batch use ``response.member(i)``).
    band : float, optional
        Settling band on the position error, m (default 0.01).
    since : float, optional
        Start of the settling-time clock, s (default ``t[0]``; e.g. the end of a gust).

    Returns
    -------
    ResponseMetrics

    Raises
    ------
    ValueError
        A batch response, a non-positive band, or ``since`` outside the horizon.
    """
    r = response
    if not isinstance(r, ClosedLoopResponse):
        raise TypeError(f"response must be a ClosedLoopResponse; got {type(r).__name__}")
    if r.batch is not None:
        raise ValueError(f"response is a batch of {r.batch}; pass response.member(i)")
    b = float(as_finite_array("band", band))
    if not b > 0:
        raise ValueError(f"band must be positive (m); got {b!r}")
    t = r.t
    t0 = t[0] if since is None else float(as_finite_array("since", since))
    if not t[0] <= t0 < t[-1]:
        raise ValueError(f"since must be in [t[0], t[-1]) = [{t[0]:g}, {t[-1]:g}); got {t0!r}")
    p = r.params
    e = np.linalg.norm(r.x[:, [0, 2, 4]] - r.x_eq[[0, 2, 4]], axis=1)
    du = r.u - r.u_eq
    energy = _trapz(np.sum(du**2, axis=1), t)
    ddu = np.gradient(du, t, axis=0)
    slope = _trapz(np.sum(ddu**2, axis=1), t)
    f_rms = float(np.sqrt(slope / energy) / (2 * np.pi)) if energy > 0 else 0.0
    W = _speeds_squared(r.u, p)
    after = t >= t0
    out = np.flatnonzero(after & (e > b))
    if out.size == 0:
        ts = 0.0
    elif out[-1] == t.size - 1:
        ts = float("nan")
    else:
        ts = float(t[out[-1] + 1] - t0)
    tilt = np.arccos(np.clip(np.cos(r.x[:, 6]) * np.cos(r.x[:, 8]), -1.0, 1.0))
    return ResponseMetrics(
        peak_position_error=float(e.max()),
        rms_position_error=float(np.sqrt(_trapz(e**2, t) / (t[-1] - t[0]))),
        peak_tilt=float(tilt.max()),
        control_energy=energy,
        peak_roll_torque=float(p.l * np.abs(r.u[:, 1]).max()),
        peak_pitch_torque=float(p.l * np.abs(r.u[:, 2]).max()),
        peak_yaw_torque=float(np.abs(r.u[:, 3]).max()),
        peak_rotor_speed=float(np.sqrt(max(W.max(), 0.0))),
        min_rotor_speed_squared=float(W.min()),
        settling_time=ts,
        input_rms_frequency=f_rms,
    )


# ---------------------------------------------------------------------------
# closed-loop norms without an LMI solver
# ---------------------------------------------------------------------------

class ClosedLoopNorms(NamedTuple):
    """Norms of the closed loop ``x' = (A + B1 K) x + B2 w`` for the performance channels.

    Attributes
    ----------
    hinf : float
        ``||T_{w z_inf}||_inf`` (z_inf = (C1 + D12 K) x + D11 w), by the Hamiltonian test.
    hinf_frequency : float
        A frequency where it is attained, rad/s.
    h2 : float
        ``||T_{w z_2}||_2`` (z_2 = (C2 + D22 K) x), from the Lyapunov equation.
    spectral_abscissa : float
        ``max Re eig(A + B1 K)``, 1/s (norms are inf unless negative).
    """

    hinf: float
    hinf_frequency: float
    h2: float
    spectral_abscissa: float


def _sigma_max(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, w: object) -> np.ndarray:
    """Largest singular value of ``C (j w I - A)^{-1} B + D`` at each frequency of ``w`` (shape of w)."""
    ws = np.atleast_1d(np.asarray(w, dtype=float))
    M = 1j * ws[:, None, None] * np.eye(A.shape[0]) - A
    G = C @ np.linalg.solve(M, np.broadcast_to(B, (ws.size,) + B.shape)) + D
    return np.linalg.svd(G, compute_uv=False)[:, 0].reshape(np.shape(w))


def _peak(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, ws: object) -> tuple[float, float]:
    """The largest sigma_max over the frequencies ws, and a frequency where it is attained."""
    ws = np.asarray(ws, dtype=float)
    sig = _sigma_max(A, B, C, D, ws)
    k = int(np.argmax(sig))
    return float(sig[k]), float(ws[k])


def _hinf_norm(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, rtol: float = 1e-8) -> tuple[float, float]:
    """H-infinity norm of a stable (A, B, C, D) and a peak frequency (Bruinsma–Steinbuch iteration).

    gamma > ||G||_inf iff the Hamiltonian H(gamma) has no eigenvalue on the imaginary axis;
    each iteration evaluates sigma_max at the midpoints of the imaginary eigenvalues found,
    which raises the lower bound (quadratic convergence). The frequencies of one round are
    evaluated together (one batched solve).
    """
    ev = np.linalg.eigvals(A)
    cands = np.concatenate([[0.0], np.abs(ev.imag), np.abs(ev)])
    lb, w_pk = _peak(A, B, C, D, cands)
    sD = float(np.linalg.svd(D, compute_uv=False)[0]) if D.size else 0.0
    lb = max(lb, sD)
    for _ in range(100):
        g = (1.0 + 2.0 * rtol) * lb
        R = D.T @ D - g**2 * np.eye(D.shape[1])
        S = D @ D.T - g**2 * np.eye(D.shape[0])
        Ri = np.linalg.inv(R)
        H = np.block([[A - B @ Ri @ D.T @ C, -g * B @ Ri @ B.T],
                      [g * C.T @ np.linalg.inv(S) @ C, -A.T + C.T @ D @ Ri @ B.T]])
        lam = np.linalg.eigvals(H)
        scale = max(1.0, float(np.abs(lam).max()))
        imag = np.sort(np.abs(lam[np.abs(lam.real) < 1e-7 * scale].imag))
        if imag.size == 0:
            return float((1.0 + rtol) * lb), float(w_pk)
        mids = np.concatenate([[imag[0]], 0.5 * (imag[:-1] + imag[1:])]) if imag.size > 1 else imag
        new_lb, new_w = _peak(A, B, C, D, mids)
        if new_lb <= lb * (1.0 + 1e-12):  # no progress: the imaginary eigenvalues are a numerical artefact
            return float((1.0 + rtol) * lb), float(w_pk)
        lb, w_pk = new_lb, new_w
    raise ArithmeticError("H-infinity norm iteration did not converge in 100 steps")


def closed_loop_norms(K: object, params: QuadParams, channels: PerformanceChannels | None = None,
                      *, psi: float = 0.0) -> ClosedLoopNorms:
    """H-infinity and H2 norms of the closed loop with ``u = K x``, recomputed without an LMI solver.

    The independent check of an LMI certificate: the H-infinity norm by the
    Hamiltonian-matrix test (gamma exceeds the norm iff the Hamiltonian has no
    imaginary eigenvalue), the H2 norm from the controllability Gramian
    ``W`` solving ``A_cl W + W A_cl' + B2 B2' = 0``: ``||T||_2² = trace(C W C')``.

    Parameters
    ----------
    K : array_like, shape (4, 12)
        Gain on the deviations from hover, u - u_eq = K (x - x_eq).
    params : QuadParams
        The plant at which to evaluate (e.g. another mass).
    channels : PerformanceChannels, optional
        Default :func:`performance_channels` of ``params``.
    psi : float, optional
        Heading of the hover point, rad (default 0).

    Returns
    -------
    ClosedLoopNorms
        inf norms if ``A + B1 K`` is not Hurwitz.

    References
    ----------
    S. Boyd, V. Balakrishnan and P. Kabamba, "A bisection method for computing the H-infinity
    norm of a transfer matrix", *Math. Control Signals Systems* 2, 207–219, 1989;
    N. A. Bruinsma and M. Steinbuch, "A fast algorithm to compute the H-infinity norm of a
    transfer function matrix", *Systems & Control Letters* 14, 287–293, 1990.

    Examples
    --------
    >>> p = QuadParams()
    >>> K = np.zeros((4, 12))
    >>> closed_loop_norms(K, p).hinf    # open loop: not stable
    inf
    """
    from scipy.linalg import solve_continuous_lyapunov

    p = _check_params(params)
    Ka = as_finite_array("K", K)
    if Ka.shape != (4, 12):
        raise DimensionError(f"K must have shape (4, 12); got {Ka.shape}")
    ch = performance_channels(p) if channels is None else channels
    A, B1, B2 = linearize_hover(p, psi)
    Acl = A + B1 @ Ka
    alpha = float(np.linalg.eigvals(Acl).real.max())
    if not alpha < 0:
        return ClosedLoopNorms(float("inf"), float("nan"), float("inf"), alpha)
    hinf, w_pk = _hinf_norm(Acl, B2, ch.C1 + ch.D12 @ Ka, ch.D11)
    W = solve_continuous_lyapunov(Acl, -B2 @ B2.T)
    C2cl = ch.C2 + ch.D22 @ Ka
    h2 = float(np.sqrt(max(np.trace(C2cl @ W @ C2cl.T), 0.0)))
    return ClosedLoopNorms(hinf, w_pk, h2, alpha)
