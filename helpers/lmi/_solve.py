"""One solve and its independent check: the stages of a synthesis.

:func:`_program` builds the cvxpy problem, :func:`_run` solves it (gated on
the status, :func:`_solve`) and reads the point, :func:`_certify` checks it
in numpy on the plant as the caller gave it. The ladder that combines them is
:mod:`helpers.lmi._engine`.
"""

from __future__ import annotations

import contextlib
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import cvxpy as cp
import numpy as np

from ._base import InfeasibleError, LMIError, Timings, VerificationError
from ._blocks import _check_blocks, _sym


@contextlib.contextmanager
def _clarabel_points(active: bool):
    """Clarabel's ``NumericalError`` with a point read as 'optimal_inaccurate'.

    cvxpy maps it to a solver error and drops the point; with
    ``accept_unknown`` the point is kept (as for ``InsufficientProgress``) and
    the independent check decides, or the gain-alone rungs certify its gain.
    The map is cvxpy's class attribute, restored on exit.
    """
    if not active:
        yield
        return
    from cvxpy.reductions.solvers.conic_solvers.clarabel_conif import CLARABEL

    saved = CLARABEL.STATUS_MAP
    CLARABEL.STATUS_MAP = dict(saved, NumericalError=cp.OPTIMAL_INACCURATE)
    try:
        yield
    finally:
        CLARABEL.STATUS_MAP = saved


def _solve(
    prob: cp.Problem, solver: str, options: Mapping[str, Any], what: str
) -> float:
    """Solve, gate on the status, return the wall time of ``prob.solve``."""
    if solver == "CLARABEL" and "accept_unknown" not in options:
        # Clarabel's "insufficient progress" with a point: 'optimal_inaccurate',
        # and the independent check decides (it never accepts an uncertified point)
        options = dict(options, accept_unknown=True)
    t0 = time.perf_counter()
    try:
        with _clarabel_points(solver == "CLARABEL" and options.get("accept_unknown")):
            prob.solve(solver=solver, **options)
    except TypeError as exc:  # an option the solver does not know
        raise ValueError(
            f"solver_options: {solver} rejected an option ({exc})"
        ) from None
    except cp.error.SolverError as exc:
        raise LMIError(
            f"{what}: solver {solver} failed without a status ({exc}); the problem may "
            "be "
            "badly scaled or infeasible",
            status="solver_error",
        ) from None
    dt = time.perf_counter() - t0
    if prob.status in (cp.INFEASIBLE, cp.INFEASIBLE_INACCURATE):
        raise InfeasibleError(
            f"{what}: the LMIs are infeasible (solver {solver} status "
            f"{prob.status!r}); "
            "is (A, B1) stabilisable at every vertex, and is the requested bound "
            "achievable?",
            status=prob.status,
        )
    if prob.status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE):
        raise LMIError(
            f"{what}: solver {solver} returned status {prob.status!r}, not 'optimal'",
            status=prob.status,
        )
    # 'optimal_inaccurate' goes on to the independent check, which decides; the
    # result reports the status either way.
    return dt


class _Clock:
    """Accumulates the stage times of one synthesis (see :class:`Timings`)."""

    def __init__(self) -> None:
        self.start = time.perf_counter()
        self.stages = dict(construction=0.0, compile=0.0, solve=0.0, verify=0.0)

    def add(self, stage: str, seconds: float) -> None:
        self.stages[stage] += float(seconds)

    def timings(self) -> Timings:
        return Timings(**self.stages, total=time.perf_counter() - self.start)


@dataclass
class _Program:
    """One cvxpy problem of a synthesis, with the handles needed to read its
    solution."""

    prob: cp.Problem
    X: Any
    Y: Any
    level: Any
    aux: dict[str, Any]


def _program(
    dims: dict[str, int],
    build: Callable[..., tuple[list, Any, dict]],
    verts: list[dict[str, np.ndarray]],
    margin: float,
    level_cap: float | None,
    clock: _Clock,
    widest: bool = False,
    gain: np.ndarray | None = None,
) -> _Program:
    """Build the problem: the method's LMIs, ``X >= margin I``, and the objective.

    Without ``level_cap`` the objective is the level (gamma, trace Q, zeta). With
    it, the level is capped and the objective is kappa with ``|Y|^2 <= kappa``,
    ``X >= I / kappa`` (small gains).
    """
    t0 = time.perf_counter()
    n, nu = dims["n"], dims["nu"]
    X = cp.Variable((n, n), symmetric=True)
    # with a fixed gain K the LMIs are an analysis problem in X alone (Y = K X)
    Y = cp.Variable((nu, n)) if gain is None else gain @ X
    if widest:  # the bound fixed; the margin s of every strict LMI maximised
        s = cp.Variable()
        cons, level, aux = build(X, Y, verts, s)
        cons += [X >> s * np.eye(n), s <= 1.0, level <= level_cap]
        prog = _Program(cp.Problem(cp.Maximize(s), cons), X, Y, level, aux)
        clock.add("construction", time.perf_counter() - t0)
        return prog
    cons, level, aux = build(X, Y, verts, margin)
    cons.append(X >> margin * np.eye(n))
    if level_cap is None:
        objective = cp.Minimize(level)
    else:
        kappa = cp.Variable(nonneg=True)
        cons += [
            level <= level_cap,
            cp.bmat([[kappa * np.eye(nu), Y], [Y.T, np.eye(n)]]) >> 0,  # |Y|^2 <= kappa
            cp.bmat([[X, np.eye(n)], [np.eye(n), kappa * np.eye(n)]])
            >> 0,  # X >= I / kappa
        ]
        objective = cp.Minimize(kappa)
        aux = dict(aux, kappa=kappa)
    prog = _Program(cp.Problem(objective, cons), X, Y, level, aux)
    clock.add("construction", time.perf_counter() - t0)
    return prog


def _run(
    prog: _Program,
    solver: str,
    options: Mapping[str, Any],
    what: str,
    clock: _Clock,
    level_to_norm: Callable[[float], float],
) -> tuple[np.ndarray, np.ndarray, float, dict[str, Any], float]:
    """Solve ``prog`` (status-gated) and read X, Y, the level and the auxiliary
    values."""
    prob = prog.prob
    stats_before = (
        prob.solver_stats
    )  # a re-solved problem keeps the previous stats until the solver returns
    try:
        wall = _solve(prob, solver, options, what)
    except LMIError as exc:
        lv = prog.level.value  # current only when the solver returned a status
        if (
            exc.status not in (None, "solver_error")
            and exc.value is None
            and lv is not None
            and np.isfinite(lv)
        ):
            exc.value = level_to_norm(float(lv))
        raise
    finally:
        if prob.compilation_time is not None:
            clock.add("compile", prob.compilation_time)
        stats = prob.solver_stats
        if (
            stats is not None
            and stats is not stats_before
            and stats.solve_time is not None
        ):
            clock.add("solve", stats.solve_time)
    vals = {
        k: (np.asarray(a.value) if not np.isscalar(a.value) else float(a.value))
        for k, a in prog.aux.items()
    }
    return (
        np.asarray(prog.X.value),
        np.asarray(prog.Y.value),
        float(prog.level.value),
        vals,
        wall,
    )


#: The input feed-through of each performance channel (its rows get ``D K``).
_FEEDTHROUGH = (("C1", "D12"), ("C2", "D22"), ("C3", "D32"))


def _closed_loop(v: dict[str, np.ndarray], K: np.ndarray) -> dict[str, np.ndarray]:
    """The vertex with the loop closed: ``A + B1 K``, ``C + D K``, ``B1 = 0``, ``D =
    0`` (so that the LMIs built with ``Y = 0`` are those of the closed loop)."""
    w = dict(v, A=v["A"] + v["B1"] @ K, B1=np.zeros_like(v["B1"]))
    for c, d in _FEEDTHROUGH:
        if c in v and d in v:
            w[c], w[d] = v[c] + v[d] @ K, np.zeros_like(v[d])
    return w


def _certify(
    what: str,
    verts: list[dict[str, np.ndarray]],
    numeric: Callable,
    X: np.ndarray,
    Y: np.ndarray,
    vals: dict[str, Any],
    margin: float,
    value: float,
    clock: _Clock,
    gain: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, float, tuple[np.ndarray, ...], float]:
    """The independent check (numpy only), on the plant as the caller gave it.

    Every LMI block rebuilt from ``(X, Y)`` and the scalars must be definite
    with the right sign, by more than the rounding errors of the check relative
    to the block's own data (:func:`_check_blocks`), and so must the same
    blocks in closed-loop form (``A + B1 K``, ``C + D K``); ``K = Y X^{-1}``,
    or ``gain`` when the gain is given (a gain certified alone: the check is
    then on that gain, not on ``Y X^{-1}`` recomputed through an
    ill-conditioned X); every ``A_i + B1_i K`` Hurwitz. Returns X, K, the worst
    eigenvalue, the poles and the relative margin achieved.
    """
    t0 = time.perf_counter()
    try:
        X = _sym(X)
        blocks = [b for v in verts for b in numeric(v, X, Y, vals)]
        blocks.append((X, +1))
        worst, relative, ok = _check_blocks(blocks)
        if ok:
            # the same LMIs in closed-loop form, from K = Y X^-1 (A + B1 K, C + D K):
            # equal in exact arithmetic; both must pass, so that a huge gain whose
            # K X cancels to a small Y is not certified by the rounding of one form
            try:
                K = np.linalg.solve(X, np.asarray(Y).T).T if gain is None else gain
                cl = [_closed_loop(v, K) for v in verts]
                Z = np.zeros_like(np.asarray(Y))
                blocks = [b for v in cl for b in numeric(v, X, Z, vals)]
                w2, r2, ok = _check_blocks(blocks + [(X, +1)])
                worst, relative = max(worst, w2), min(relative, r2)
            except np.linalg.LinAlgError:
                ok = False
        if not ok:
            why = (
                f"worst eigenvalue {worst:.3g} >= 0"
                if not worst < 0
                else f"definite by {relative:.2g} of its own diagonal only, "
                "within rounding"
            )
            exc = VerificationError(
                f"{what}: the returned (X, Y) do not satisfy the LMIs strictly ({why}; "
                f"margin {margin:g})",
                status=cp.OPTIMAL,
                value=value,
                worst_lmi_eig=worst,
            )
            exc.point = (X, np.asarray(Y))
            raise exc
        try:
            K = np.linalg.solve(X, Y.T).T if gain is None else gain  # Y X^{-1}
        except np.linalg.LinAlgError:
            raise VerificationError(
                f"{what}: X is singular, no gain can be formed",
                status=cp.OPTIMAL,
                value=value,
                worst_lmi_eig=worst,
            ) from None
        poles = tuple(np.linalg.eigvals(v["A"] + v["B1"] @ K) for v in verts)
        worst_re = max(float(p.real.max()) for p in poles)
        if not worst_re < 0:
            raise VerificationError(
                f"{what}: A + B1 K is not Hurwitz at every vertex (max Re = "
                f"{worst_re:.3g})",
                status=cp.OPTIMAL,
                value=value,
                worst_lmi_eig=worst,
            )
    finally:
        clock.add("verify", time.perf_counter() - t0)
    return X, K, worst, poles, relative
