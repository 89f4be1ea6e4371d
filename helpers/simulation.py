"""Closed-loop simulation with the book's RK4, for any plant ``f(t, x, u, params)``.

Two pieces every simulation chapter needs, whatever the plant:

* :func:`closed_loop` turns a plant and a control law into the ``f(t, x)``
  an integrator expects;
* :func:`integrate_piecewise` runs :func:`helpers.rk4` on a time grid and
  **restarts it at the breakpoints** of the inputs (the times where a gust, a
  disturbance pulse, a payload drop or a switched gain jumps). RK4 assumes a
  smooth right-hand side within a step; restarting at the jumps keeps its
  fourth order (:func:`grid_segments` finds the pieces,
  :func:`breakpoints_of` reads an input's jumps).

An input declares its jumps in a ``breakpoints`` attribute (times in s, which
must be grid points), e.g. :attr:`helpers.quadcopter.GustScenario.breakpoints`
or a function with the attribute set. The quadcopter's
:func:`helpers.quadcopter.simulate_state_feedback` is built on these.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np

from .integrators import rk4

__all__ = [
    "closed_loop",
    "breakpoints_of",
    "grid_segments",
    "integrate_piecewise",
    "refine",
]


def closed_loop(
    plant: Callable[..., np.ndarray],
    law: Callable[[float, np.ndarray], np.ndarray | float],
    params: object,
) -> Callable[[float, np.ndarray], np.ndarray]:
    """``f(t, x) = plant(t, x, law(t, x), params)``: a closed loop for the
    integrators."""

    def f(t: float, x: np.ndarray) -> np.ndarray:
        return plant(t, x, law(t, x), params)

    return f


def breakpoints_of(source: object) -> tuple[float, ...]:
    """The ``breakpoints`` attribute of a time-dependent input (s, where it jumps), or
    ().

    Examples
    --------
    >>> def pulse(t):
    ...     return 1.0 if 1.0 <= t < 2.0 else 0.0
    >>> pulse.breakpoints = (1.0, 2.0)
    >>> breakpoints_of(pulse), breakpoints_of(None), breakpoints_of(np.zeros(3))
    ((1.0, 2.0), (), ())
    """
    if source is None or isinstance(source, np.ndarray):
        return ()
    return tuple(float(b) for b in (getattr(source, "breakpoints", ()) or ()))


def grid_segments(
    t: np.ndarray, sources: Mapping[str, object]
) -> list[tuple[int, int]]:
    """Index ranges [a, b] of t between the breakpoints of the inputs (grid points).

    ``sources`` maps an argument's name (for the message) to the input; an
    input without a ``breakpoints`` attribute adds none.

    Raises
    ------
    ValueError
        A breakpoint inside the horizon that is not a point of the grid.

    Examples
    --------
    >>> def pulse(t):
    ...     return 0.0
    >>> pulse.breakpoints = (0.5, 2.0)
    >>> grid_segments(np.linspace(0.0, 1.0, 11), {"pulse": pulse})
    [(0, 5), (5, 10)]
    """
    cuts = {0, t.size - 1}
    for name, source in sources.items():
        for bp in breakpoints_of(source):
            if not t[0] < bp < t[-1]:
                continue
            k = int(np.argmin(np.abs(t - bp)))
            if abs(t[k] - bp) > 1e-9 * max(1.0, abs(bp)):
                raise ValueError(
                    f"{name}.breakpoints must lie on the time grid t (the jump at"
                    f" {bp:g} s falls between t[{k}] = {t[k]:g} s and its"
                    " neighbour); use scenario.time_grid(h)"
                )
            cuts.add(k)
    cuts_sorted = sorted(cuts)
    return list(zip(cuts_sorted[:-1], cuts_sorted[1:]))


def _clipped_clock(lo: float, hi: float) -> Callable[[float], float]:
    """Stage time -> the same time moved into the open segment (lo, hi) by 1e-9 rel."""
    d = 1e-9 * (hi - lo)
    lo_d, hi_d = lo + d, hi - d
    return lambda tt: min(max(tt, lo_d), hi_d)


def integrate_piecewise(
    make_f: Callable[[Callable[[float], float]], Callable],
    s0: np.ndarray,
    t: np.ndarray,
    sources: Mapping[str, object],
    substeps: int = 1,
) -> np.ndarray:
    """:func:`helpers.rk4` on each segment of ``t`` between the inputs' breakpoints.

    Parameters
    ----------
    make_f : callable ``make_f(clock) -> f(t, x)``
        Builds the right-hand side of one segment. It must evaluate every
        time-dependent input at ``clock(t)``, the stage time moved into the
        open segment (by a relative 1e-9); ``clock(-inf)`` is a time inside the
        segment, where a piecewise-constant input can be read once. A
        piecewise-constant input whose jumps are breakpoints is then constant
        on each segment, and integrated exactly; a smooth input sees a time
        shifted by at most 1e-9 of the segment length.
    s0 : ndarray, shape (n,) or (m, n)
        Initial state (a batch as for :func:`helpers.rk4`).
    t : ndarray, shape (N,)
        Time grid, s; it must contain every breakpoint inside the horizon.
    sources : mapping
        Name (for error messages) -> input; see :func:`grid_segments`.
    substeps : int, optional
        RK4 steps per interval of ``t`` (default 1): each interval is split into
        ``substeps`` equal steps and the state is returned at the points of ``t``
        only. A closed loop whose fastest mode needs a smaller step than the output
        grid (see :func:`helpers.integrators.stability_limit`) is integrated with
        this, on the same output grid.

    Returns
    -------
    ndarray, shape (N,) + s0.shape

    Raises
    ------
    ValueError
        A breakpoint off the grid; ``substeps`` not a positive integer.
    NonFiniteStateError
        The state blew up (numpy's overflow warnings are silenced meanwhile).

    Examples
    --------
    >>> def push(t):
    ...     return 1.0 if t < 0.5 else 0.0
    >>> push.breakpoints = (0.5,)
    >>> def make_f(clock):
    ...     return lambda t, x: np.array([push(clock(t))])
    >>> X = integrate_piecewise(make_f, np.zeros(1), np.linspace(0.0, 1.0, 3), {})
    >>> float(X[-1, 0])  # without the restart the step over the jump is inexact
    0.41666666666666663
    >>> X = integrate_piecewise(make_f, np.zeros(1), np.linspace(0.0, 1.0, 3),
    ...                         {"push": push})
    >>> float(X[-1, 0])
    0.5
    """
    n_sub = _check_substeps(substeps)
    S = np.empty((t.size,) + s0.shape)
    S[0] = s0
    # a state that blows up is reported by rk4's NonFiniteStateError (with its
    # step), not by numpy warnings
    with np.errstate(over="ignore", invalid="ignore"):
        for a, b in grid_segments(t, sources):
            f = make_f(_clipped_clock(t[a], t[b]))
            S[a : b + 1] = rk4(f, S[a], refine(t[a : b + 1], n_sub))[::n_sub]
    return S


def _check_substeps(substeps: object) -> int:
    """``substeps`` as a positive int, or a ValueError that says what it must be."""
    if isinstance(substeps, bool) or not isinstance(substeps, (int, np.integer)):
        raise ValueError(
            f"substeps must be a positive integer (RK4 steps per grid interval); got "
            f"{substeps!r}"
        )
    if substeps < 1:
        raise ValueError(f"substeps must be at least 1; got {substeps}")
    return int(substeps)


def refine(t: np.ndarray, substeps: int) -> np.ndarray:
    """The grid ``t`` with every interval split into ``substeps`` equal steps
    (``refine(t, k)[::k]`` is ``t``).

    Examples
    --------
    >>> refine(np.array([0.0, 1.0, 3.0]), 2)
    array([0. , 0.5, 1. , 2. , 3. ])
    """
    if substeps == 1:
        return t
    frac = np.arange(substeps) / substeps
    inner = (t[:-1, None] + np.diff(t)[:, None] * frac).reshape(-1)
    return np.append(inner, t[-1])
