"""Fixed-grid ODE integrators written by hand: explicit Runge–Kutta and backward Euler.

The course asks that simulations use integrators written for the course rather
than a ready-made ODE solver, so the book carries its own. They are small on
purpose: an explicit Runge–Kutta method is a Butcher tableau plus its order,
and one generic step (:func:`explicit_rk`) serves every tableau in
:data:`METHODS`. :func:`euler` and :func:`rk4` are that step with the two
classical tableaus; :func:`implicit_euler` is backward Euler with Newton
iterations.

Conventions (shared by every function here)
-------------------------------------------
* ``f(t, x)`` returns dx/dt with the shape of ``x``.
* ``x0`` has shape ``(n,)``, or ``(m, n)`` for a *batch* of ``m`` initial
  conditions. ``f`` is then called with the whole batch (one call per stage, not
  one per trajectory) and must return the batch: write ``f`` with ``x[..., i]``
  indexing and it serves both.
* ``t`` is a 1-D, strictly increasing, possibly uneven grid. The result ``X``
  has shape ``(len(t),) + x0.shape`` with ``X[0] == x0`` and ``X[k]`` the state at
  ``t[k]``.
* A state that becomes NaN or inf raises :class:`NonFiniteStateError`, naming
  the step, instead of returning an array of NaN.

References
----------
E. Hairer, S. P. Nørsett and G. Wanner, *Solving Ordinary Differential
Equations I: Nonstiff Problems*, 2nd ed., Springer, 1993, §II.1.
E. Hairer and G. Wanner, *Solving Ordinary Differential Equations II: Stiff and
Differential-Algebraic Problems*, 2nd ed., Springer, 1996, §IV.3.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np

from ._validation import DimensionError, as_finite_array, check_time_grid

__all__ = [
    "ButcherTableau",
    "METHODS",
    "NonFiniteStateError",
    "ConvergenceError",
    "explicit_rk",
    "euler",
    "rk4",
    "implicit_euler",
    "richardson_error",
    "stability_limit",
    "stable_substeps",
]

RHS = Callable[[float, np.ndarray], np.ndarray]


class NonFiniteStateError(FloatingPointError):
    """The simulated state became NaN or inf; the message names the step."""


class ConvergenceError(ArithmeticError):
    """Newton's method in an implicit step did not converge; the message names the
    step."""


@dataclass(frozen=True)
class ButcherTableau:
    """An explicit Runge–Kutta method: ``c | A`` over ``b``, and its order.

    Parameters
    ----------
    name : str
        Short name, e.g. ``"rk4"``.
    A : ndarray, shape (s, s)
        Strictly lower-triangular stage coefficients.
    b : ndarray, shape (s,)
        Weights; they sum to one.
    c : ndarray, shape (s,)
        Nodes; ``c[i] == A[i].sum()``.
    order : int
        Classical order of accuracy.
    """

    name: str
    A: np.ndarray
    b: np.ndarray
    c: np.ndarray
    order: int

    def __post_init__(self) -> None:
        A = np.asarray(self.A, dtype=float)
        b = np.asarray(self.b, dtype=float)
        c = np.asarray(self.c, dtype=float)
        s = b.size
        if A.shape != (s, s) or c.shape != (s,) or b.ndim != 1:
            raise DimensionError(
                f"tableau {self.name!r}: A must be ({s}, {s}) and c ({s},); got"
                f" {A.shape}, {c.shape}"
            )
        if np.any(np.triu(A) != 0):
            raise ValueError(
                f"tableau {self.name!r}: A must be strictly lower triangular (explicit"
                " method)"
            )
        for name, arr in (("A", A), ("b", b), ("c", c)):
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @property
    def stages(self) -> int:
        """Number of stages ``s`` (right-hand-side evaluations per step)."""
        return self.b.size


_H = 0.5
METHODS: dict[str, ButcherTableau] = {
    "euler": ButcherTableau("euler", [[0.0]], [1.0], [0.0], 1),
    "midpoint": ButcherTableau("midpoint", [[0, 0], [_H, 0]], [0, 1], [0, _H], 2),
    "heun": ButcherTableau("heun", [[0, 0], [1, 0]], [_H, _H], [0, 1], 2),
    "rk3": ButcherTableau(  # Kutta's third-order method
        "rk3", [[0, 0, 0], [_H, 0, 0], [-1, 2, 0]], [1 / 6, 2 / 3, 1 / 6], [0, _H, 1], 3
    ),
    "rk4": ButcherTableau(
        "rk4",
        [[0, 0, 0, 0], [_H, 0, 0, 0], [0, _H, 0, 0], [0, 0, 1, 0]],
        [1 / 6, 1 / 3, 1 / 3, 1 / 6],
        [0, _H, _H, 1],
        4,
    ),
    "rk38": ButcherTableau(  # Kutta's 3/8 rule
        "rk38",
        [[0, 0, 0, 0], [1 / 3, 0, 0, 0], [-1 / 3, 1, 0, 0], [1, -1, 1, 0]],
        [1 / 8, 3 / 8, 3 / 8, 1 / 8],
        [0, 1 / 3, 2 / 3, 1],
        4,
    ),
}
"""Explicit methods by name. Each is a :class:`ButcherTableau`."""


def _check_x0(x0: object) -> np.ndarray:
    x = as_finite_array("x0", x0, dtype=None)
    if not np.issubdtype(x.dtype, np.number) or np.issubdtype(x.dtype, np.bool_):
        raise ValueError(f"x0 must be a numeric array; got dtype {x.dtype}")
    if x.ndim not in (1, 2) or x.shape[-1] == 0 or x.size == 0:
        raise DimensionError(
            f"x0 must have shape (n,) or a batch (m, n) with n, m >= 1; got {x.shape}"
        )
    return x.astype(np.result_type(x.dtype, float), copy=True)


def _call(f: RHS, t: float, x: np.ndarray, k: int) -> np.ndarray:
    dx = np.asarray(f(t, x))
    if (
        dx.dtype.kind in "biu"
    ):  # integer slopes: the in-place arithmetic of a step needs floats
        dx = dx.astype(float)
    if dx.shape != x.shape:
        raise DimensionError(
            f"f(t, x) must return an array with the shape of x {x.shape}; got"
            f" {dx.shape} at step {k} (t = {t:g})"
        )
    return dx


def _stability_radius(tab: ButcherTableau, theta: float) -> float:
    """Largest r with |R(r e^{i theta})| <= 1 on (0, r], R the method's stability
    function ``R(z) = 1 + z b^T (I - z A)^{-1} 1`` (sampled, to 0.1 %)."""
    s = tab.stages
    one = np.ones(s)
    r = np.linspace(1e-4, 8.0, 8001)
    z = r * np.exp(1j * theta)
    # explicit method: (I - zA)^{-1} 1 by forward substitution, vectorised over z
    y = np.empty((s, z.size), dtype=complex)
    for i in range(s):
        y[i] = one[i] + z * (tab.A[i, :i] @ y[:i] if i else 0.0)
    R = 1.0 + z * (tab.b @ y)
    bad = np.flatnonzero(np.abs(R) > 1.0 + 1e-12)
    return (
        float(r[bad[0] - 1]) if bad.size and bad[0] > 0 else (0.0 if bad.size else 8.0)
    )


def _tableau(method: str | ButcherTableau) -> ButcherTableau:
    """The tableau of ``method`` (a key of METHODS or a ButcherTableau)."""
    if isinstance(method, ButcherTableau):
        return method
    if not isinstance(method, str):
        raise ValueError(
            f"method must be a name or a ButcherTableau; got {type(method).__name__}"
        )
    try:
        return METHODS[method]
    except KeyError:
        raise ValueError(
            f"method must be one of {sorted(METHODS)} or a ButcherTableau; got"
            f" {method!r}"
        ) from None


def stability_limit(eigenvalues: object, method: str | ButcherTableau = "rk4") -> float:
    """Largest step h with h·λ in ``method``'s region of absolute stability for every
    decaying mode λ.

    For a linear (or linearised) model ``dx/dt = A x`` an explicit Runge–Kutta step
    multiplies a mode ``e^{λt}`` by ``R(hλ)``, the method's stability function; the
    numerical mode decays, as the exact one does, only while ``|R(hλ)| <= 1``. This
    returns the largest such h over the eigenvalues with a negative real part (the
    others grow or oscillate in the model itself, and no step makes them decay).

    Parameters
    ----------
    eigenvalues : array_like of complex
        Eigenvalues of the (linearised) model, 1/s.
    method : str or ButcherTableau, optional
        A key of :data:`METHODS` (default ``"rk4"``) or a tableau.

    Returns
    -------
    float
        The step limit, s (to 0.1 %); ``inf`` if no eigenvalue has a negative real
        part.

    Raises
    ------
    ValueError
        Non-finite eigenvalues, or an unknown method.

    Examples
    --------
    RK4 on the real axis is stable for ``h |λ| <= 2.785``, Euler for ``h |λ| <= 2``:

    >>> print(f"{stability_limit([-1.0]):.3f} {stability_limit([-10.0], 'euler'):.3f}")
    2.785 0.200
    >>> stability_limit([1.0, 0.0])
    inf
    """
    tab = _tableau(method)
    lam = np.asarray(eigenvalues, dtype=complex).reshape(-1)
    if not np.all(np.isfinite(lam)):
        raise ValueError("eigenvalues must be finite")
    limits = [
        _stability_radius(tab, float(np.angle(lv))) / abs(lv)
        for lv in lam
        if lv.real < 0
    ]
    return min(limits) if limits else float("inf")


def stable_substeps(
    h: float,
    eigenvalues: object,
    *,
    method: str | ButcherTableau = "rk4",
    fraction: float = 0.8,
) -> int:
    """Fewest equal steps per interval ``h`` that keep the step within ``fraction`` of
    :func:`stability_limit` for ``eigenvalues``.

    Use it with ``substeps=`` of :func:`helpers.simulation.integrate_piecewise` (or
    of :func:`helpers.quadcopter.simulate_state_feedback`) to keep the output grid
    ``h`` of a chapter while a stiffer design (faster poles) gets a smaller step.

    Parameters
    ----------
    h : float
        Interval of the output grid, s.
    eigenvalues : array_like of complex
        Poles of the (linearised) closed loop, 1/s.
    method : str or ButcherTableau, optional
        Default ``"rk4"``.
    fraction : float, optional
        Share of the stability limit the step may use, in (0, 1] (default 0.8: the
        poles of the nonlinear flight move away from those of the linearisation).

    Returns
    -------
    int
        ``max(1, ceil(h / (fraction * limit)))``; 1 when nothing limits the step.

    Raises
    ------
    ValueError
        ``h`` not positive, ``fraction`` outside (0, 1], bad eigenvalues or method.

    Examples
    --------
    >>> stable_substeps(0.01, [-94.0]), stable_substeps(0.01, [-390.0])
    (1, 2)
    """
    if not (np.isfinite(h) and h > 0):
        raise ValueError(f"h must be a positive step, s; got {h!r}")
    if not 0 < fraction <= 1:
        raise ValueError(f"fraction must lie in (0, 1]; got {fraction!r}")
    limit = stability_limit(eigenvalues, method)
    return max(1, int(np.ceil(h / (fraction * limit)))) if np.isfinite(limit) else 1


def _jacobian_eigenvalues(f: RHS, t: float, x: np.ndarray, row: int = 0) -> np.ndarray:
    """Eigenvalues of the finite-difference Jacobian of f at x; for a batch, of batch
    member ``row`` (f gets the whole batch, as in a step: only that row is moved)."""
    y = np.asarray(x, dtype=float)
    pick = (lambda a: a) if y.ndim == 1 else (lambda a: a[row])
    f0 = pick(np.asarray(f(t, y), dtype=float))
    n = f0.size
    J = np.empty((n, n))
    for j in range(n):
        d = 1e-7 * max(1.0, abs(pick(y)[j]))
        yp = y.copy()
        pick(yp)[j] += d
        J[:, j] = (pick(np.asarray(f(t, yp), dtype=float)) - f0) / d
    return np.linalg.eigvals(J)


def _step_advice(
    f: RHS | None,
    tab: ButcherTableau | None,
    t: float,
    h: float,
    x: np.ndarray,
    row: int = 0,
) -> str:
    """What to try, from the Jacobian of f at the last finite state (best effort)."""
    member = x if x is None or np.ndim(x) < 2 else x[row]
    size = float(np.nanmax(np.abs(member))) if np.size(member) else np.nan
    fallback = (
        "the solution blew up"
        + (
            f" (the state had grown to {size:.3g} one step before)"
            if size > 1e6
            else ""
        )
        + ": unstable dynamics, a finite escape, or a step too large for this problem;"
        " halve the step: if the blow-up time stays, the model itself blows up"
    )
    if f is None or tab is None:
        return fallback
    try:
        lam = _jacobian_eigenvalues(f, t, x, row)
    except Exception:  # noqa: BLE001 - advice only; the error itself is raised anyway
        return fallback
    if not np.all(np.isfinite(lam)):
        return fallback
    h_max = stability_limit(lam, tab)
    grow = float(lam.real.max())
    if h > h_max:
        fast = lam[np.argmax(np.abs(lam))]
        return (
            f"the step h = {h:.3g} is too large for this problem: at t = {t:g} the "
            f"Jacobian of f has eigenvalues up to |lambda| = {abs(fast):.3g}, and "
            f"{tab.name} is stable along them only for h <= {h_max:.3g}; try "
            f"h < {0.9 * h_max:.2g} (or an implicit method for a stiff problem)"
        )
    if grow > 0:
        within = f"h <= {h_max:.3g}" if np.isfinite(h_max) else "no eigenvalue limits h"
        return (
            f"the step h = {h:.3g} is within {tab.name}'s stability limit at t = {t:g} "
            f"({within}), but the dynamics there are unstable (an eigenvalue "
            f"with real part {grow:.3g} > 0): the model itself grows without bound "
            "(an unstable closed loop or a finite escape), so check the parameters "
            "(gains, limits) rather than the step"
        )
    return (
        f"the step h = {h:.3g} is within {tab.name}'s stability limit for the Jacobian "
        f"at t = {t:g} (h <= {h_max:.3g}); the solution grew through a nonlinearity: "
        "try a smaller step to tell a numerical from a physical blow-up"
    )


def _nonfinite(
    method: str,
    k: int,
    t: np.ndarray,
    x: np.ndarray,
    *,
    f: RHS | None = None,
    tab: ButcherTableau | None = None,
    last: np.ndarray | None = None,
    t_last: float | None = None,
) -> NonFiniteStateError:
    rows = np.unique(np.argwhere(~np.isfinite(x))[:, 0]) if x.ndim == 2 else None
    which = (
        f" in batch rows {rows[:5].tolist()}{'...' if rows.size > 5 else ''}"
        if rows is not None
        else ""
    )
    row = int(rows[0]) if rows is not None and rows.size else 0  # one that blew up
    advice = (
        _step_advice(f, tab, float(t[k - 1]), float(t[k] - t[k - 1]), last, row)
        if (last is not None)
        else _step_advice(None, None, 0.0, 0.0, x)
    )
    return NonFiniteStateError(
        f"{method}: the state became non-finite at step {k} (t = {t[k]:g}, from t ="
        f" {t[k - 1]:g}){which}; {advice}"
    )


def explicit_rk(
    f: RHS, x0: object, t: object, method: str | ButcherTableau = "rk4"
) -> np.ndarray:
    """Integrate ``dx/dt = f(t, x)`` on the grid ``t`` with an explicit Runge–Kutta
    method.

    Parameters
    ----------
    f : callable ``f(t, x) -> dx/dt``
        Right-hand side; returns an array of ``x``'s shape (the whole batch
        when ``x0`` is a batch).
    x0 : array_like, shape (n,) or (m, n)
        Initial state, or a batch of ``m`` initial states.
    t : array_like, shape (N,)
        Strictly increasing time grid, uneven allowed; ``t[0]`` is the initial time.
    method : str or ButcherTableau, optional
        A key of :data:`METHODS` (default ``"rk4"``) or a tableau.

    Returns
    -------
    X : ndarray, shape (N,) + x0.shape
        ``X[k]`` approximates x(t[k]); ``X[0] == x0``.

    Raises
    ------
    ValueError
        Bad ``t`` or ``x0``, an unknown method, or ``f`` returning the wrong shape.
    NonFiniteStateError
        The state became NaN or inf (the message names the step).

    References
    ----------
    Hairer, Nørsett & Wanner (1993), *Solving ODEs I*, §II.1, eq. (1.8).

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0.0, 1.0, 11)
    >>> X = explicit_rk(lambda t, x: -x, [1.0], t, "rk4")
    >>> bool(abs(X[-1, 0] - np.exp(-1.0)) < 1e-6)
    True
    """
    tab = _tableau(method)
    tt = check_time_grid(t)
    x = _check_x0(x0)
    X = np.empty((tt.size,) + x.shape, dtype=x.dtype)
    X[0] = x
    # Precompute the non-zero couplings of each stage once, and group the update
    # weights by value (RK4: b = (1/6, 1/3, 1/3, 1/6) -> (k1 + k4) h/6 + (k2 + k3) h/3),
    # so the loop does only the array work the method needs: for RK4, two
    # operations per stage and six for the update, on fresh temporaries updated in
    # place (a stage's input may be kept by f, so it is never overwritten).
    A, b, c, s = tab.A, tab.b, tab.c, tab.stages
    couplings = [[(j, A[i, j]) for j in range(i) if A[i, j] != 0.0] for i in range(s)]
    groups: dict[float, list[int]] = {}
    for i in range(s):
        if b[i] != 0.0:
            groups.setdefault(float(b[i]), []).append(i)
    weights = list(groups.items())
    k_stage: list[np.ndarray | None] = [None] * s
    for n in range(tt.size - 1):
        tn, h = tt[n], tt[n + 1] - tt[n]
        for i in range(s):
            if couplings[i]:
                xi = k_stage[couplings[i][0][0]] * (h * couplings[i][0][1])
                for j, a in couplings[i][1:]:
                    xi += (h * a) * k_stage[j]
                xi += x
            else:
                xi = x
            k_stage[i] = _call(f, tn + c[i] * h, xi, n)
        step = None
        for w, idx in weights:
            term = (
                k_stage[idx[0]] + k_stage[idx[1]]
                if len(idx) > 1
                else k_stage[idx[0]] * 1.0
            )
            for i in idx[2:]:
                term += k_stage[i]
            term *= h * w
            if step is None:
                step = term
            else:
                step += term
        x = x + step  # not in place: the state may be complex while f returns reals
        # One reduction instead of isfinite().all(); a sum that overflows is checked in
        # full.
        if not np.isfinite(x.sum()) and not np.isfinite(x).all():
            # diagnose at the last state that had not yet grown far beyond the start
            with np.errstate(all="ignore"):
                size = np.abs(X[: n + 1]).reshape(n + 1, -1).max(axis=1)
            calm = np.flatnonzero(size <= 1e3 * max(1.0, float(size[0])))
            j = int(calm[-1]) if calm.size else 0
            raise _nonfinite(
                tab.name, n + 1, tt, x, f=f, tab=tab, last=X[j], t_last=float(tt[j])
            )
        X[n + 1] = x
    return X


def euler(f: RHS, x0: object, t: object) -> np.ndarray:
    """Explicit (forward) Euler: ``x[k+1] = x[k] + h f(t[k], x[k])``. First order.

    Parameters and result as in :func:`explicit_rk`.

    References
    ----------
    Hairer, Nørsett & Wanner (1993), *Solving ODEs I*, §I.7.
    """
    return explicit_rk(f, x0, t, METHODS["euler"])


def rk4(f: RHS, x0: object, t: object) -> np.ndarray:
    """The classical fourth-order Runge–Kutta method.

    Parameters and result as in :func:`explicit_rk`.

    References
    ----------
    Hairer, Nørsett & Wanner (1993), *Solving ODEs I*, §II.1, Table 1.2 (left).
    """
    return explicit_rk(f, x0, t, METHODS["rk4"])


def _fd_jacobian(f: RHS, t: float, y: np.ndarray, fy: np.ndarray, k: int) -> np.ndarray:
    """Forward-difference Jacobian, shape y.shape + (n,); one batched call of f per
    column."""
    n = y.shape[-1]
    J = np.empty(y.shape + (n,), dtype=y.dtype)
    sqrt_eps = np.sqrt(np.finfo(float).eps)
    for j in range(n):
        step = sqrt_eps * np.maximum(1.0, np.abs(y[..., j]))
        yp = y.copy()
        yp[..., j] += step
        # The division uses the step actually representable in floating point.
        actual = yp[..., j] - y[..., j]
        J[..., j] = (_call(f, t, yp, k) - fy) / actual[..., None]
    return J


def implicit_euler(
    f: RHS,
    x0: object,
    t: object,
    jac: Callable[[float, np.ndarray], np.ndarray] | None = None,
    *,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    max_iter: int = 50,
    predictor: Literal["previous", "euler"] = "previous",
) -> np.ndarray:
    """Backward (implicit) Euler, ``x[k+1] = x[k] + h f(t[k+1], x[k+1])``, solved by
    Newton.

    Each step solves ``r(y) = y - x[k] - h f(t[k+1], y) = 0`` by Newton's method
    ``y <- y - (I - h J(y))^{-1} r(y)``. First order, A- and L-stable: the step
    is not limited by stiffness.

    Parameters
    ----------
    f : callable ``f(t, x) -> dx/dt``
        Right-hand side (batched as in :func:`explicit_rk`).
    x0 : array_like, shape (n,) or (m, n)
        Initial state or batch of initial states.
    t : array_like, shape (N,)
        Strictly increasing time grid, uneven allowed.
    jac : callable ``jac(t, x) -> df/dx``, optional
        Jacobian with shape ``x.shape + (n,)``: ``(n, n)`` for one state,
        ``(m, n, n)`` for a batch. When ``None`` a forward-difference Jacobian
        is used (``n`` extra calls of ``f`` per Newton iteration).
    rtol, atol : float, optional
        Newton stops when every component of the update satisfies
        ``|dy| <= atol + rtol |y|``, or the residual is exactly zero.
    max_iter : int, optional
        Newton iterations allowed per step before :class:`ConvergenceError`.
    predictor : {"previous", "euler"}, optional
        The Newton initial guess: the previous state (default) or an explicit
        Euler step. When the implicit equation has several roots (non-unique
        IVPs such as ``x' = x**(1/3)``) the guess decides which one is found.

    Returns
    -------
    X : ndarray, shape (N,) + x0.shape

    Raises
    ------
    ValueError
        Bad ``t``, ``x0`` or options; ``f`` or ``jac`` returning the wrong shape.
    ConvergenceError
        Newton did not converge, or met a singular matrix, at a step (named).
    NonFiniteStateError
        The state became NaN or inf (the step is named).

    References
    ----------
    Hairer & Wanner (1996), *Solving ODEs II*, §IV.3 and §IV.8 (Newton iterations).
    """
    if predictor not in ("previous", "euler"):
        raise ValueError(f"predictor must be 'previous' or 'euler'; got {predictor!r}")
    for name, val in (("rtol", rtol), ("atol", atol)):
        if not (np.isfinite(val) and val >= 0):
            raise ValueError(f"{name} must be a finite number >= 0; got {val!r}")
    if rtol == 0 and atol == 0:
        raise ValueError("rtol and atol cannot both be 0")
    if not (isinstance(max_iter, (int, np.integer)) and max_iter >= 1):
        raise ValueError(f"max_iter must be a positive integer; got {max_iter!r}")
    tt = check_time_grid(t)
    x = _check_x0(x0)
    n = x.shape[-1]
    eye = np.eye(n)
    X = np.empty((tt.size,) + x.shape, dtype=x.dtype)
    X[0] = x
    for k in range(tt.size - 1):
        h, t1 = tt[k + 1] - tt[k], tt[k + 1]
        y = x + h * _call(f, tt[k], x, k) if predictor == "euler" else x.copy()
        for it in range(max_iter):
            fy = _call(f, t1, y, k)
            r = y - x - h * fy
            if not np.any(r):
                break
            if jac is None:
                J = _fd_jacobian(f, t1, y, fy, k)
            else:
                J = np.asarray(jac(t1, y))
                if J.shape != y.shape + (n,):
                    raise DimensionError(
                        f"jac(t, x) must return shape {y.shape + (n,)} (x.shape +"
                        f" (n,)); got {J.shape} at step {k}"
                    )
            if not np.isfinite(J).all():
                raise ConvergenceError(
                    f"implicit_euler: non-finite Jacobian at step {k + 1} (t ="
                    f" {t1:g}), Newton iteration {it}"
                )
            try:
                dy = np.linalg.solve(eye - h * J, r[..., None])[..., 0]
            except np.linalg.LinAlgError:
                raise ConvergenceError(
                    f"implicit_euler: singular Newton matrix I - hJ at step {k + 1} (t"
                    f" = {t1:g}), iteration {it}"
                ) from None
            y = y - dy
            if not np.isfinite(y).all():
                raise _nonfinite("implicit_euler", k + 1, tt, y)
            if np.all(np.abs(dy) <= atol + rtol * np.abs(y)):
                break
        else:
            raise ConvergenceError(
                f"implicit_euler: Newton did not converge in {max_iter} iterations at"
                f" step {k + 1} (t = {t1:g}); "
                "reduce the step or supply an exact jac"
            )
        x = y
        if not np.isfinite(x).all():
            raise _nonfinite("implicit_euler", k + 1, tt, x)
        X[k + 1] = x
    return X


def richardson_error(
    fine: np.ndarray, coarse: np.ndarray, order: int = 4
) -> np.ndarray:
    """Estimate the global error of a run with step h from a run with step 2h
    (Richardson).

    With ``X_h = x + C h^p`` and ``X_2h = x + C (2h)^p`` the error of the fine
    run is ``(X_h − X_2h) / (2^p − 1)`` to leading order.

    Parameters
    ----------
    fine : ndarray, shape (2N - 1,) + s
        Result on a grid of step h (every other point is on the coarse grid).
    coarse : ndarray, shape (N,) + s
        Result of the same method on the grid ``t[::2]``.
    order : int
        Order p of the method (default 4, that of :func:`rk4`; 1 for Euler).

    Returns
    -------
    ndarray, shape (N,) + s
        Estimated ``|error|`` of ``fine`` at the coarse grid points.

    References
    ----------
    Hairer, Nørsett & Wanner (1993), *Solving ODEs I*, §II.4 (Richardson extrapolation).
    """
    fine, coarse = np.asarray(fine), np.asarray(coarse)
    if not (isinstance(order, (int, np.integer)) and order >= 1):
        raise ValueError(f"order must be a positive integer; got {order!r}")
    if fine[::2].shape != coarse.shape:
        raise DimensionError(
            f"coarse must have the shape of fine[::2] {fine[::2].shape} (a grid of"
            f" step 2h); got {coarse.shape}"
        )
    return np.abs(fine[::2] - coarse) / (2**order - 1)
