"""Closed-loop simulation of state feedback on the nonlinear quadcopter.

:func:`simulate_state_feedback` integrates ``u = u_eq + K (x - x_eq)`` on
:func:`helpers.quadcopter.model.quadcopter` with :func:`helpers.rk4`; the gain
may be constant, a batch, a callable of (t, x) or a :class:`GainSchedule`; the
plant, the feed-forward and the wind may vary in time, one per batch member.
The plant-independent part (restarting RK4 at the breakpoints of the inputs)
is :func:`helpers.simulation.integrate_piecewise`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol, runtime_checkable

import numpy as np

from .._validation import DimensionError, as_finite_array, check_time_grid
from ..simulation import breakpoints_of as _breakpoints
from ..simulation import grid_segments as _segments
from ..simulation import integrate_piecewise as _integrate
from .model import (
    QuadParams,
    _check_params,
    _PlantBatch,
    _rhs,
    _speeds_squared,
    hover_input,
    hover_state,
    mixer,
    quadcopter,
)
from .response import ClosedLoopResponse
from .rotors import saturate_rotors
from .scenarios import GustScenario

__all__ = [
    "GainSchedule",
    "simulate_state_feedback",
]


@runtime_checkable
class GainSchedule(Protocol):
    """Anything with a method ``gain(t, x)`` returning the gain to use, shape (4, 12) or
    (m, 4, 12).

    ``t`` is the time in s and ``x`` the absolute state, (12,) or a batch
    (m, 12). The method is called at every Runge–Kutta stage, so it must be a
    function of (t, x) only (no internal memory): a mass schedule m(t) that
    selects among precomputed gains qualifies. A schedule that switches at
    given times should list them in a ``breakpoints`` attribute (grid points):
    :func:`simulate_state_feedback` then restarts the integration there and
    the switch is integrated exactly (see its Notes).
    """

    def gain(self, t: float, x: np.ndarray) -> np.ndarray: ...


GainLike = np.ndarray | Callable[[float, np.ndarray], np.ndarray] | GainSchedule


def _as_gain_function(
    K: object,
) -> tuple[Callable[[float, np.ndarray], np.ndarray], np.ndarray | None]:
    """A function (t, x) -> gain and, for a constant gain, the array itself."""
    if isinstance(K, GainSchedule) and not isinstance(K, np.ndarray):
        return K.gain, None
    if callable(K) and not isinstance(K, np.ndarray):
        return K, None
    Ka = as_finite_array("K", K)
    if Ka.shape[-2:] != (4, 12) or Ka.ndim not in (2, 3):
        raise DimensionError(
            "K must have shape (4, 12) or a batch (m, 4, 12) (u = u_eq + K (x -"
            f" x_eq)); got {Ka.shape}"
        )
    return (lambda t, x: Ka), Ka


def _constant(value: Any) -> Callable[[float], Any]:
    """``t -> value``, marked as constant between (no) breakpoints."""

    def f(t: float) -> Any:
        return value

    f._piecewise_constant = True  # type: ignore[attr-defined]
    return f


def _constant_between_breakpoints(source: object) -> bool:
    """True if a time-dependent input is constant between consecutive entries of its
    ``breakpoints``.

    Such an input (a gust, a payload profile's plant or feed-forward, a gain schedule
    played back
    from samples, a constant) is evaluated once per integration segment instead of at
    every stage.
    Objects declare it with a true ``_piecewise_constant`` attribute (a gain schedule so
    marked
    must not depend on the state).
    """
    return (
        source is None
        or type(source) is GustScenario
        or bool(getattr(source, "_piecewise_constant", False))
    )


def _on_segment(fn: Callable, constant: bool, t_seg: float, *args: Any) -> Callable:
    """``fn`` on one integration segment: its value at ``t_seg`` if it is constant
    there, else ``fn`` itself."""
    if not constant:
        return fn
    value = fn(t_seg, *args)
    return lambda *a: value


def _apply_gain(Kt: np.ndarray, dx: np.ndarray) -> np.ndarray:
    Kt = np.asarray(Kt, dtype=float)
    if Kt.shape[-2:] != (4, 12):
        raise DimensionError(
            f"the gain must have shape (4, 12) or (m, 4, 12); got {Kt.shape}"
        )
    if Kt.ndim == 2:
        return dx @ Kt.T
    return np.einsum("...ij,...j->...i", Kt, dx)


def _time_function(
    name: str, value: object, shape: tuple[int, ...]
) -> Callable[[float], Any]:
    """A constant array or a callable of t, as a callable of t."""
    if value is None:
        return _constant(None)
    if callable(value):
        return value
    arr = as_finite_array(name, value)
    if arr.shape[-len(shape) :] != shape:
        raise DimensionError(
            f"{name} must have shape {shape} or (m,) + {shape}, or be a callable of t;"
            f" got {arr.shape}"
        )
    return _constant(arr)


def _plant_params(
    plant_params: object, default: QuadParams, batch: int | None = None
) -> Callable[[float], Any]:
    """``plant_params`` as a callable of t: a QuadParams, or a :class:`_PlantBatch` for
    a list (one per member)."""
    if plant_params is None:
        return _constant(default)
    if isinstance(plant_params, QuadParams):
        return _constant(plant_params)
    if isinstance(plant_params, (list, tuple)):
        if batch is None or len(plant_params) != batch:
            raise DimensionError(
                f"a list of plant_params needs one per batch member ({batch}"
                " simulations); "
                f"got {len(plant_params)}"
            )
        return _StackedPlant(list(plant_params))
    if callable(plant_params):
        return plant_params
    raise TypeError(
        "plant_params must be a QuadParams, a callable t -> QuadParams or a list of"
        " them; "
        f"got {type(plant_params).__name__}"
    )


class _StackedPlant:
    """One plant per batch member (QuadParams or callables t -> QuadParams): called with
    t, a :class:`_PlantBatch`.

    Each distinct source is called once per evaluation; the batch is cached on the
    parameter
    values (QuadParams is hashable), so a piecewise-constant plant builds it once per
    piece.
    """

    def __init__(self, plants: list) -> None:
        sources: list = []
        self.index: list[int] = []
        for i, q in enumerate(plants):
            if not (isinstance(q, QuadParams) or callable(q)):
                raise TypeError(
                    f"plant_params[{i}] must be a QuadParams or a callable t ->"
                    " QuadParams; "
                    f"got {type(q).__name__}"
                )
            for j, src in enumerate(sources):  # noqa: B007 (j is used after the loop)
                if src is q:
                    break
            else:
                j = len(sources)
                sources.append(q)
            self.index.append(j)
        self.sources = sources
        self.breakpoints = tuple(sorted({b for q in sources for b in _breakpoints(q)}))
        self._piecewise_constant = all(
            isinstance(q, QuadParams) or _constant_between_breakpoints(q)
            for q in sources
        )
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


class _StackedWind:
    """One wind per batch member: called with a time it returns shape (m, 3); its
    breakpoints are the union.

    When every member is a :class:`GustScenario` or None (the usual case), the pulses
    are
    evaluated for the whole batch at once from arrays of their forces and on/off times,
    with the same comparisons as :meth:`GustScenario.__call__` (so the values are
    identical).
    """

    def __init__(self, winds: list) -> None:
        for i, w in enumerate(winds):
            if w is not None and not callable(w):
                raise TypeError(
                    f"w[{i}] must be None, a GustScenario or a callable w(t); got"
                    f" {type(w).__name__}"
                )
        self.winds = list(winds)
        self.breakpoints = tuple(
            sorted(
                {float(b) for w in winds for b in (getattr(w, "breakpoints", ()) or ())}
            )
        )
        self.vectorized = all(w is None or type(w) is GustScenario for w in winds)
        self._piecewise_constant = all(_constant_between_breakpoints(w) for w in winds)
        if self.vectorized:
            self._force = np.array(
                [np.zeros(3) if w is None else w.force for w in winds], dtype=float
            )
            self._start = np.array(
                [np.inf if w is None else w.start for w in winds], dtype=float
            )
            self._stop = np.array(
                [np.inf if w is None else w.start + w.duration for w in winds],
                dtype=float,
            )

    def __call__(self, t: object) -> np.ndarray:
        if self.vectorized:
            tt = np.asarray(t, dtype=float)[..., None]  # shape s + (1,)
            on = (tt >= self._start) & (tt < self._stop)  # s + (m,)
            return on[..., None] * self._force  # s + (m, 3)
        shape = np.shape(t) + (3,)
        return np.stack(
            [
                np.zeros(shape) if w is None else np.broadcast_to(w(t), shape)
                for w in self.winds
            ],
            axis=-2,
        )


def _as_wind(w: object, batch: int | None) -> object:
    if isinstance(w, (list, tuple)):
        if batch is None or len(w) != batch:
            raise DimensionError(
                f"a list of winds needs one per batch member ({batch} simulations);"
                f" got {len(w)}"
            )
        return _StackedWind(list(w))
    if w is not None and not callable(w):
        raise TypeError(
            "w must be None, a GustScenario, a callable w(t) or a list of them; got"
            f" {type(w).__name__}"
        )
    return w


def _plant_rhs(X: np.ndarray, U: np.ndarray, W: object, p: object) -> np.ndarray:
    """:func:`quadcopter` for the simulation loops: the same right-hand side, checks
    only what can vary.

    ``X`` comes from the integrator and ``U`` from the control law (arrays); a wind, a
    plant or
    shapes outside the common case (one u and at most one w per state) go through
    :func:`quadcopter`, which checks them and names what is wrong. Overflow warnings are
    the
    caller's to silence (:func:`_integrate` does, for the whole integration).
    """
    if W is not None:
        W = np.asarray(W, dtype=float)
    lead = X.shape[:-1]
    batch_p = type(p) is _PlantBatch
    if (
        not (type(p) is QuadParams or (batch_p and lead == (p.size,)))
        or U.shape[:-1] != lead
        or U.shape[-1:] != (4,)
        or X.shape[-1:] != (12,)
        or (
            W is not None
            and (
                W.shape[-1:] != (3,)
                or W.shape[:-1] not in ((), lead)
                or not np.isfinite(W).all()
            )
        )
    ):
        if not batch_p:
            return quadcopter(0.0, X, U, p, w=W)
        # one plant per member: check the shapes with the first member's parameters (the
        # message names
        # the argument), then require the full batch everywhere
        quadcopter(0.0, X, U, p.members[0], w=W)
        if (
            lead != (p.size,)
            or U.shape[:-1] != lead
            or (W is not None and W.shape[:-1] not in ((), lead))
        ):
            raise DimensionError(
                f"with one plant per batch member ({p.size}), x and u must be batches"
                f" of {p.size}; "
                f"got x {X.shape}, u {U.shape}"
            )
    return _rhs(
        X, U, W, p, np.empty(X.shape)
    )  # the caller sets np.errstate (see _integrate)


def _saturation(
    p: QuadParams, omega_max: float | None
) -> Callable[[np.ndarray], np.ndarray] | None:
    """``u -> saturate_rotors(u, p, omega_max)`` with the checks and the mixer done once
    (None: ideal)."""
    if omega_max is None:
        return None
    saturate_rotors(np.zeros(4), p, omega_max)  # validates omega_max
    w2max = float(as_finite_array("omega_max", omega_max)) ** 2
    M_T = mixer(p).T

    def actuate(u: np.ndarray) -> np.ndarray:  # the arithmetic of saturate_rotors
        return np.clip(_speeds_squared(u, p), 0.0, w2max) @ M_T

    return actuate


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
    substeps: int = 1,
) -> ClosedLoopResponse:
    """Simulate ``u = u_eq + K (x - x_eq)`` on the nonlinear quadcopter with
    :func:`helpers.rk4`.

    Parameters
    ----------
    params : QuadParams
        The controller's model: its hover input is the default ``u_eq`` and it
        is the default plant.
    K : array_like (4, 12) or (m, 4, 12), callable ``K(t, x)``, or :class:`GainSchedule`
        Constant gain (a batch of m gains simulates m closed loops at once),
        or a gain computed from the time (s) and the absolute state (12,) or
        (m, 12) at every stage, returning (4, 12) or (m, 4, 12).
    t : array_like, shape (N,)
        Time grid, s (e.g. ``scenario.time_grid(0.005)``): the result is given at
        these times. The RK4 step (the grid's step divided by ``substeps``) must
        resolve the fastest closed-loop pole: on the real axis RK4 needs
        ``h |lambda| < 2.78`` (:func:`helpers.integrators.stability_limit` gives the
        limit for complex poles).
    x0 : array_like, shape (12,) or (m, 12), optional
        Initial absolute state (default ``x_eq``).
    w : callable ``w(t)``, :class:`GustScenario`, or a list of them, optional
        Wind force, N, shape (3,) or (m, 3); a list gives one wind per batch
        member (None for no wind).
    x_eq : array_like, shape (12,), optional
        Target state (default hover at the origin, :func:`hover_state`).
    u_eq : array_like, shape (4,) or (m, 4), or callable ``u_eq(t)``, optional
        Feed-forward (default :func:`hover_input` of ``params``, i.e. ``(m g, 0, 0,
        0)``).
        A callable serves a scheduled feed-forward, e.g. ``m(t) g``.
    omega_max : float, optional
        Rotor speed limit, rad/s: the applied input is :func:`saturate_rotors`
        of the commanded one (rotor speeds clipped to ``[0, omega_max]``).
        Default: ideal actuators (any u, even a negative squared rotor speed).
    plant_params : QuadParams, callable ``t -> QuadParams``, or a list of them, optional
        The simulated plant, if it differs from the controller's model (model
        mismatch; a time-varying mass). Default ``params``. A list gives one
        plant per batch member (e.g. constant-mass and payload-drop flights in
        one run).
    substeps : int, optional
        RK4 steps per interval of ``t`` (default 1), for a closed loop faster than
        the output grid: the state is still returned on ``t``.

    Returns
    -------
    ClosedLoopResponse
        t, x, u (applied), u_cmd, u_eq, w along t; with a batch, shapes (N, m, ...).

    Raises
    ------
    DimensionError, ValueError
        Bad shapes, a bad grid, breakpoints off the grid, substeps not a positive
        integer.
    NonFiniteStateError
        The simulation blew up (the message names the step).

    Notes
    -----
    Jumps. If the wind, ``plant_params``, ``u_eq`` or the gain schedule ``K`` has a
    ``breakpoints`` attribute (times in s where it jumps; they must be grid points, e.g.
    :attr:`GustScenario.breakpoints`), the integration restarts at every one of them,
    and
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
    if (
        K_const is not None
        and K_const.ndim == 3
        and x_init.shape[0] != K_const.shape[0]
    ):
        raise DimensionError(
            f"a batch of {K_const.shape[0]} gains needs x0 of shape (12,) or"
            f" ({K_const.shape[0]}, 12); "
            f"got {x_init.shape}"
        )

    batch = None if x_init.ndim == 1 else x_init.shape[0]
    w = _as_wind(w, batch)
    wind = _time_function("w", w, (3,))
    plant = _plant_params(plant_params, p, batch)

    def command(tk: float, x: np.ndarray) -> np.ndarray:
        return ueq(tk) + _apply_gain(gain(tk, x), x - xe)

    # one stage through the checks first: wrong shapes of u_eq, w, the gain or the
    # plants are named here
    u0 = np.asarray(command(tt[0], x_init), dtype=float)
    with np.errstate(over="ignore", invalid="ignore"):
        _plant_rhs(
            x_init, u0 if actuate is None else actuate(u0), wind(tt[0]), plant(tt[0])
        )

    const = {
        name: _constant_between_breakpoints(v)
        for name, v in (("w", wind), ("u_eq", ueq), ("plant", plant))
    }
    const["K"] = K_const is not None or _constant_between_breakpoints(K)

    def make_f(
        clock: Callable[[float], float],
    ) -> Callable[[float, np.ndarray], np.ndarray]:
        # inputs constant on this segment are evaluated once, the others at every stage
        # (at clock(t))
        t_seg = clock(-np.inf)
        wind_s, ueq_s, plant_s = (
            _on_segment(fn, const[n], t_seg)
            for n, fn in (("w", wind), ("u_eq", ueq), ("plant", plant))
        )
        gain_s = _on_segment(gain, const["K"], t_seg, x_init)

        def f(tk: float, x: np.ndarray) -> np.ndarray:
            tc = clock(tk)
            u = ueq_s(tc) + _apply_gain(gain_s(tc, x), x - xe)
            return _plant_rhs(
                x, u if actuate is None else actuate(u), wind_s(tc), plant_s(tc)
            )

        return f

    sources = {"w": w, "plant_params": plant, "u_eq": u_eq, "K": K}
    X = _integrate(make_f, x_init, tt, sources, substeps)
    lead = X.shape[1:-1]
    if K_const is not None and not callable(u_eq):
        U_eq = np.broadcast_to(ueq(0.0), X.shape[:-1] + (4,)).copy()
        U_cmd = U_eq + _apply_gain(
            K_const if K_const.ndim == 2 else K_const[None], X - xe
        )
    elif (
        const["K"] and const["u_eq"]
    ):  # both constant between breakpoints: one evaluation per segment
        U_eq = np.empty(X.shape[:-1] + (4,))
        U_cmd = np.empty_like(U_eq)
        segs = _segments(tt, sources)
        for a, b in segs:
            rows = slice(
                a, b + 1 if b == tt.size - 1 else b
            )  # right-continuous: t[b] belongs to the next one
            Kt = np.asarray(gain(tt[a], X[a]), dtype=float)
            U_eq[rows] = ueq(tt[a])
            U_cmd[rows] = U_eq[rows] + _apply_gain(
                Kt if Kt.ndim == 2 else Kt[None], X[rows] - xe
            )
    else:
        U_eq = np.empty(X.shape[:-1] + (4,))
        U_cmd = np.empty_like(U_eq)
        for k, tk in enumerate(tt):
            U_eq[k] = ueq(tk)
            U_cmd[k] = U_eq[k] + _apply_gain(gain(tk, X[k]), X[k] - xe)
    U = U_cmd if actuate is None else actuate(U_cmd)
    return ClosedLoopResponse(
        tt,
        X,
        U,
        U_cmd,
        U_eq,
        _wind_samples(w, tt, lead),
        xe,
        p,
        None if omega_max is None else float(omega_max),
    )
