"""The cascaded PID of chapter 13 (the source's Table 4.1), on the nonlinear quadcopter.

:func:`pid_law` is the law, :func:`pid_closed_loop` the right-hand side of the
plant with its six integrators, :func:`simulate_pid` the closed-loop
simulation (same :class:`ClosedLoopResponse` as state feedback).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validation import DimensionError, as_finite_array, check_time_grid
from ..simulation import integrate_piecewise as _integrate
from .model import QuadParams, _check_params, _vector, hover_input, hover_state
from .response import ClosedLoopResponse
from .simulation import (
    _as_wind,
    _constant_between_breakpoints,
    _on_segment,
    _plant_params,
    _plant_rhs,
    _saturation,
    _time_function,
    _wind_samples,
)

__all__ = [
    "PIDGains",
    "pid_law",
    "pid_closed_loop",
    "simulate_pid",
]


@dataclass(frozen=True)
class PIDGains:
    """Gains of the cascaded PID (the source's Table 4.1); units as the loops read them.

    Attributes
    ----------
    kp_pos, ki_pos, kd_pos : float
        Position loop, position error -> desired acceleration: (m/s²)/m, (m/s²)/(m·s),
        (m/s²)/(m/s).
    kp_z, ki_z, kd_z : float
        Altitude loop, height error -> thrust: N/m, N/(m·s), N/(m/s).
    kp_att, ki_att, kd_att : float
        Attitude loops, angle error -> u2, u3 (N) and u4 (N·m): per rad, per rad·s, per
        rad/s.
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


def _pid(
    x: np.ndarray, xi: np.ndarray, p: QuadParams, k: PIDGains, ref: tuple, literal: bool
):
    # vectorised over the axes (it runs at every Runge-Kutta stage); element by element
    # the same
    # arithmetic as the loops of pid_law's docstring
    lead = np.broadcast_shapes(x.shape[:-1], xi.shape[:-1])
    psi_d = ref[3]
    e = np.empty(lead + (6,))  # errors of x, y, z, phi, theta, psi
    e[..., :3] = np.asarray(ref[:3], dtype=float) - x[..., 0:5:2]
    a_d = (
        k.kp_pos * e[..., :2] + k.ki_pos * xi[..., :2] - k.kd_pos * x[..., 1:4:2]
    )  # desired accelerations, m/s^2
    ax_d, ay_d = a_d[..., 0], a_d[..., 1]
    scale = 1.0 if literal else 1.0 / p.g  # m/u1 at hover
    s_psi, c_psi = np.sin(x[..., 10]), np.cos(x[..., 10])
    e[..., 3] = scale * (ax_d * s_psi - ay_d * c_psi) - x[..., 6]  # phi_d - phi
    e[..., 4] = scale * (ax_d * c_psi + ay_d * s_psi) - x[..., 8]  # theta_d - theta
    e[..., 5] = psi_d - x[..., 10]
    c = np.cos(x[..., 6:9:2])  # cos phi, cos theta
    u = np.empty(lead + (4,))
    u[..., 0] = (
        p.m * p.g + k.kp_z * e[..., 2] + k.ki_z * xi[..., 2] - k.kd_z * x[..., 5]
    ) / (c[..., 0] * c[..., 1])
    u[..., 1:] = (
        k.kp_att * e[..., 3:] + k.ki_att * xi[..., 3:] - k.kd_att * x[..., 7::2]
    )
    return u, e


def _check_ref(ref: object) -> tuple[float, float, float, float]:
    r = as_finite_array("ref", ref)
    if r.shape != (4,):
        raise DimensionError(
            "ref must be (x_d [m], y_d [m], z_d [m], psi_d [rad]), shape (4,); got"
            f" {r.shape}"
        )
    return tuple(float(v) for v in r)  # type: ignore[return-value]


def pid_law(
    x: object,
    xi: object,
    params: QuadParams,
    gains: PIDGains | None = None,
    ref: object = (0.0, 0.0, 0.0, 0.0),
    literal: bool = False,
) -> tuple[np.ndarray, np.ndarray]:
    """The cascaded PID of the PID chapter (the source's §4.1, with its errata
    repaired).

    Position loop -> desired accelerations ``(u_x, u_y)`` -> desired roll and pitch
    ``phi_d = (u_x sin psi - u_y cos psi)/g``, ``theta_d = (u_x cos psi + u_y sin
    psi)/g``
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
        ``(x_d, y_d, z_d, psi_d)`` in m and rad (default hover at the origin, heading
        0).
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
    return _pid(
        X, XI, p, PIDGains() if gains is None else gains, _check_ref(ref), bool(literal)
    )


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
    """Right-hand side ``f(t, s)`` of the PID closed loop, ``s = (x, xi)`` with 18
    entries.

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
    return _pid_loop(
        p,
        k,
        _check_ref(ref),
        bool(literal),
        actuator,
        _plant_params(plant_params, p),
        _time_function("w", w, (3,)),
    )


def _pid_loop(
    p: QuadParams,
    k: PIDGains,
    r: tuple,
    literal: bool,
    actuator: Callable[[np.ndarray], np.ndarray] | None,
    plant: Callable[[float], QuadParams],
    wind: Callable[[float], Any],
    clock: Callable[[float], float] | None = None,
) -> Callable[[float, np.ndarray], np.ndarray]:
    """The PID closed loop ``f(t, s)``; with a ``clock``, plant and wind are evaluated
    at ``clock(t)``."""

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
        As in :func:`simulate_state_feedback` (a list of plants gives one per batch
        member;
        jumps of the wind and of the plant listed as ``breakpoints`` are integrated
        exactly).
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
    pid_closed_loop(p, k, ref=r, actuator=actuator, plant_params=plant, w=wind)(
        tt[0], s0
    )  # checked once
    S = _integrate(
        lambda clock: _pid_loop(p, k, r, False, actuator, plant, wind, clock),
        s0,
        tt,
        {"w": w, "plant_params": plant},
    )
    X, XI = S[..., :12], S[..., 12:]
    U_cmd, _ = _pid(X, XI, p, k, r, False)
    U = U_cmd if actuator is None else actuator(U_cmd)
    U_eq = np.broadcast_to(hover_input(p), U.shape).copy()
    return ClosedLoopResponse(
        tt,
        X,
        U,
        U_cmd,
        U_eq,
        _wind_samples(w, tt, X.shape[1:-1]),
        xe,
        p,
        None if omega_max is None else float(omega_max),
        XI,
    )
