"""H-infinity, H2 and peak-to-peak state feedback; the Lyapunov test."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import cvxpy as cp
import numpy as np

__all__ = [
    "hinf_state_feedback",
    "h2_state_feedback",
    "l1_state_feedback",
    "l1_lambda_sweep",
    "lyapunov_stability",
]
from ._base import (
    LMIError,
    StabilityCertificate,
    Synthesis,
    VerificationError,
    _as_vertices,
    _check_dims,
    _check_options,
    _check_rate,
    _check_solver_options,
    _check_values,
)
from ._blocks import (
    _as_constraints,
    _blocks_h2,
    _blocks_hinf,
    _blocks_l1,
    _sym,
    _worst_eig,
)
from ._engine import (
    _identity,
    _Spec,
    _sweep,
    _synthesize,
)


def hinf_state_feedback(
    A,
    B1,
    B2,
    C1,
    D11,
    D12,
    *,
    bound: float | None = None,
    backoff: float | None = None,
    margin: float = 1e-7,
    solver: str = "CLARABEL",
    solver_options: Mapping[str, Any] | None = None,
) -> Synthesis:
    """H-infinity state feedback ``u = K x`` minimising the bound gamma on ``||T_{w
    z_inf}||_inf``.

    Parameters
    ----------
    A : array_like, shape (n, n), or a list of vertex matrices
    B1 : array_like, shape (n, nu), or a list
        Control input matrix.
    B2 : array_like, shape (n, nw), or a list
        Disturbance input matrix.
    C1 : array_like, shape (nz, n), or a list
    D11 : array_like, shape (nz, nw), or a list
    D12 : array_like, shape (nz, nu), or a list
        Performance output ``z_inf = C1 x + D11 w + D12 u``.
    bound : float, optional
        Design at this gamma instead of minimising it, keeping ``|K|`` small.
    backoff : float, optional
        Design at ``(1 + backoff)`` times the optimal gamma, keeping ``|K|`` small.
    margin : float, optional
        Margin for the strict inequalities (default 1e-7).
    solver : {"CLARABEL", "SCS"}, optional
    solver_options : mapping, optional
        Keyword arguments for ``problem.solve``, i.e. the solver's settings, e.g.
        ``{"eps_abs": 1e-9, "eps_rel": 1e-9, "time_limit_secs": 10}`` for SCS or
        ``{"time_limit": 10}`` for Clarabel. A name the solver does not know is a
        ValueError.

    Returns
    -------
    Synthesis
        ``K``, ``norm`` (gamma), ``X``, ``Y``, the verification data and
        ``timings`` (seconds in construction, compilation, solver and check).

    Raises
    ------
    ValueError
        Bad shapes, non-finite entries, mismatched vertex lists, bad options.
    InfeasibleError
        No stabilising gain achieves any (or the requested) bound.
    LMIError, VerificationError
        Any other solver status (e.g. ``"user_limit"`` when a time limit
        stops it), or a solution that fails the independent check. The
        exception carries ``status``, the unverified ``value``, ``worst_lmi_eig``
        and ``timings`` for diagnosis.

    References
    ----------
    Boyd et al. (1994), §7.5.1; Scherer, Gahinet & Chilali (1997), §IV.
    """
    s = _check_options(margin, solver, bound, backoff)
    opts = _check_solver_options(solver_options)
    verts, _ = _as_vertices(dict(A=A, B1=B1, B2=B2, C1=C1, D11=D11, D12=D12))
    spec = {
        "A": ("n", "n"),
        "B1": ("n", "nu"),
        "B2": ("n", "nw"),
        "C1": ("nz", "n"),
        "D11": ("nz", "nw"),
        "D12": ("nz", "nu"),
    }
    dims = _check_dims(verts, spec)

    def build(X, Y, verts=verts, margin=margin):
        g = cp.Variable(nonneg=True)
        cons = [
            c
            for v in verts
            for c in _as_constraints(_blocks_hinf(v, X, Y, g, cp.bmat), margin)
        ]
        return cons, g, {"gamma": g}

    def numeric(v, X, Y, vals):
        return _blocks_hinf(v, X, Y, vals["gamma"], np.block)

    return _synthesize(
        _Spec("hinf", verts, dims, build, numeric, gain_kind="hinf", channel="hinf"),
        bound=bound,
        backoff=backoff,
        margin=margin,
        solver=s,
        solver_options=opts,
    )


def h2_state_feedback(
    A,
    B1,
    B2,
    C2,
    D22,
    *,
    bound: float | None = None,
    backoff: float | None = None,
    margin: float = 1e-7,
    solver: str = "CLARABEL",
    solver_options: Mapping[str, Any] | None = None,
) -> Synthesis:
    """H2 state feedback ``u = K x`` minimising the bound on ``||T_{w z_2}||_2``.

    Parameters
    ----------
    A : array_like, shape (n, n), or a list of vertex matrices
    B1 : array_like, shape (n, nu), or a list
    B2 : array_like, shape (n, nw), or a list
    C2 : array_like, shape (nz, n), or a list
    D22 : array_like, shape (nz, nu), or a list
        Performance output ``z_2 = C2 x + D22 u`` (no feed-through from w).
    bound, backoff, margin, solver, solver_options
        As in :func:`hinf_state_feedback`; ``bound`` is on the H2 norm (not its square).

    Returns
    -------
    Synthesis
        ``norm`` is the H2 bound ``sqrt(trace Q)``; ``extra["Q"]`` holds Q.

    References
    ----------
    Boyd et al. (1994), §7.2 (H2 = output energy to impulses / LQG cost);
    Scherer, Gahinet & Chilali (1997), §III-B.
    """
    s = _check_options(margin, solver, bound, backoff)
    opts = _check_solver_options(solver_options)
    verts, _ = _as_vertices(dict(A=A, B1=B1, B2=B2, C2=C2, D22=D22))
    spec = {
        "A": ("n", "n"),
        "B1": ("n", "nu"),
        "B2": ("n", "nw"),
        "C2": ("nz", "n"),
        "D22": ("nz", "nu"),
    }
    dims = _check_dims(verts, spec)

    def build(X, Y, verts=verts, margin=margin):
        Q = cp.Variable((dims["nz"], dims["nz"]), symmetric=True)
        cons = [
            c
            for v in verts
            for c in _as_constraints(_blocks_h2(v, X, Y, Q, cp.bmat), margin)
        ]
        return cons, cp.trace(Q), {"Q": Q}

    def numeric(v, X, Y, vals):
        return _blocks_h2(v, X, Y, _sym(vals["Q"]), np.block)

    spec = _Spec(
        "h2",
        verts,
        dims,
        build,
        numeric,
        lambda lv: float(np.sqrt(max(lv, 0.0))),
        lambda nm: nm**2,
        gain_kind="h2",
        channel="h2",
    )
    return _synthesize(
        spec, bound=bound, backoff=backoff, margin=margin, solver=s, solver_options=opts
    )


def _l1_setup(A, B1, B2, C3, D31, D32, margin: float):
    """Vertices, dimensions, a builder for a given lam (float or cp.Parameter) and the
    numeric LMIs."""
    verts, _ = _as_vertices(dict(A=A, B1=B1, B2=B2, C3=C3, D31=D31, D32=D32))
    spec = {
        "A": ("n", "n"),
        "B1": ("n", "nu"),
        "B2": ("n", "nw"),
        "C3": ("nz", "n"),
        "D31": ("nz", "nw"),
        "D32": ("nz", "nu"),
    }
    dims = _check_dims(verts, spec)

    def build_with(lam):
        def build(X, Y, verts=verts, margin=margin):
            zeta = cp.Variable(nonneg=True)
            mu = cp.Variable(nonneg=True)
            cons = [mu >= margin]
            cons += [
                c
                for v in verts
                for c in _as_constraints(
                    _blocks_l1(v, X, Y, zeta, mu, lam, cp.bmat), margin
                )
            ]
            return cons, zeta, {"zeta": zeta, "mu": mu}

        return build

    def numeric(v, X, Y, vals):
        return _blocks_l1(v, X, Y, vals["zeta"], vals["mu"], vals["lam"], np.block)

    return verts, dims, build_with, numeric


def l1_state_feedback(
    A,
    B1,
    B2,
    C3,
    D31,
    D32,
    lam: float,
    *,
    bound: float | None = None,
    backoff: float | None = None,
    margin: float = 1e-7,
    solver: str = "CLARABEL",
    solver_options: Mapping[str, Any] | None = None,
) -> Synthesis:
    """Peak-to-peak (L1 / star-norm) state feedback for a fixed decay parameter ``lam``.

    Minimises zeta such that ``sup_t |z_1(t)|_2 <= zeta sup_t |w(t)|_2`` from
    ``x(0) = 0``, with ``z_1 = C3 x + D31 w + D32 u`` and Euclidean norms at each
    instant. The bound is conservative (it upper-bounds the true peak-to-peak
    gain) and depends on ``lam``: sweep it to tighten the bound, with
    :func:`l1_lambda_sweep`, which builds the problem once for all the values.

    Parameters
    ----------
    A, B1, B2 : array_like or lists of vertex matrices
    C3 : array_like, shape (nz, n), or a list
    D31 : array_like, shape (nz, nw), or a list
    D32 : array_like, shape (nz, nu), or a list
    lam : float
        Fixed decay rate lambda > 0 of the invariant-ellipsoid argument.
    bound, backoff, margin, solver, solver_options
        As in :func:`hinf_state_feedback`; ``bound`` is on zeta.

    Returns
    -------
    Synthesis
        ``norm`` is zeta; ``extra["mu"]`` and ``extra["lam"]`` the other scalars.

    References
    ----------
    Scherer, Gahinet & Chilali (1997), §III-C (generalised H2 / peak-to-peak);
    Boyd et al. (1994), §6.1.3 (invariant ellipsoids).
    """
    s = _check_options(margin, solver, bound, backoff)
    opts = _check_solver_options(solver_options)
    lam = _check_rate(lam, "lam")
    verts, dims, build_with, numeric = _l1_setup(A, B1, B2, C3, D31, D32, margin)
    spec = _Spec(
        "l1",
        verts,
        dims,
        build_with(lam),
        lambda v, X, Y, vals: numeric(v, X, Y, dict(vals, lam=lam)),
        gain_kind="l1",
        channel="l1",
    )
    res = _synthesize(
        spec,
        bound=bound,
        backoff=backoff,
        margin=margin,
        solver=s,
        solver_options=opts,
        known={"lam": lam},
    )
    res.extra["lam"] = lam
    return res


def l1_lambda_sweep(
    A,
    B1,
    B2,
    C3,
    D31,
    D32,
    lams: Sequence[float],
    *,
    margin: float = 1e-7,
    solver: str = "CLARABEL",
    solver_options: Mapping[str, Any] | None = None,
) -> tuple[Synthesis, ...]:
    """Peak-to-peak state feedback for each decay rate in ``lams``, from one
    parametrized problem.

    Result ``i`` is the design of ``l1_state_feedback(..., lams[i])``, with
    the same LMIs and the same independent check, equal to it to solver
    tolerance. The problem is built once with lambda a ``cvxpy.Parameter``:
    lambda multiplies the variable X, which cvxpy's disciplined parametrized
    programming (DPP) allows, so cvxpy canonicalises the problem once and each
    further point only updates the solver's data. The per-point cost is then
    the solve and the check (``Synthesis.timings``; the first point also
    carries the construction and the one-off canonicalisation).

    Parameters
    ----------
    A, B1, B2, C3, D31, D32 : array_like or lists of vertex matrices
        As in :func:`l1_state_feedback`.
    lams : sequence of float, shape (m,)
        Decay rates lambda > 0, in the order of the results.
    margin, solver, solver_options
        As in :func:`hinf_state_feedback`. (No ``bound``/``backoff``: the sweep
        minimises zeta at each lambda.)

    Returns
    -------
    tuple of Synthesis, length m
        ``norm`` is zeta at ``lams[i]``; ``extra["lam"]``, ``extra["mu"]`` as in
        :func:`l1_state_feedback`.

    Raises
    ------
    ValueError
        Bad matrices or options, or ``lams`` empty, not 1-D, or with an entry that is
        not positive and finite.
    InfeasibleError, LMIError, VerificationError
        As in :func:`l1_state_feedback`, at the first lambda that fails (the message
        names it).

    References
    ----------
    Scherer, Gahinet & Chilali (1997), §III-C; A. Agrawal, B. Amos, S. Barratt, S. Boyd,
    S. Diamond and J. Z. Kolter, "Differentiable convex optimization layers", *NeurIPS*
    2019, §4 (DPP).

    Examples
    --------
    >>> import numpy as np
    >>> A, B = np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [1.0]])
    >>> C, D = np.array([[1.0, 0.0], [0.0, 0.0]]), np.array([[0.0], [1.0]])
    >>> sweep = l1_lambda_sweep(A, B, B, C, np.zeros((2, 1)), D, [0.5, 1.0, 2.0])
    >>> [s.extra["lam"] for s in sweep]
    [0.5, 1.0, 2.0]
    >>> single = l1_state_feedback(A, B, B, C, np.zeros((2, 1)), D, 1.0)
    >>> bool(abs(sweep[1].norm - single.norm) < 1e-6)
    True
    """
    s = _check_options(margin, solver, None, None)
    opts = _check_solver_options(solver_options)
    values = _check_values(lams, "lams", _check_rate)
    verts, dims, build_with, numeric = _l1_setup(A, B1, B2, C3, D31, D32, margin)
    lam = cp.Parameter(nonneg=True, name="lam")
    results = _sweep(
        _Spec(
            "l1", verts, dims, build_with(lam), numeric, gain_kind="l1", channel="l1"
        ),
        lam,
        values,
        _identity,
        "lam",
        margin=margin,
        solver=s,
        solver_options=opts,
    )
    return results


def lyapunov_stability(
    A,
    *,
    margin: float = 1e-7,
    solver: str = "CLARABEL",
    solver_options: Mapping[str, Any] | None = None,
) -> StabilityCertificate:
    """Search for a (common) quadratic Lyapunov function: ``P > 0``, ``A_i' P + P A_i <
    0``.

    The inequalities are homogeneous in P, so they are imposed in the
    normalised form ``P >= I``, ``A_i' P + P A_i <= -I`` (any strict solution can
    be scaled to satisfy it). For one matrix a certificate exists iff A is
    Hurwitz; for a list it is the common-Lyapunov-function test of a switched
    or polytopic system (sufficient, not necessary, for stability).

    Parameters
    ----------
    A : array_like, shape (n, n), or a list of such matrices
    margin : float, optional
        Kept for symmetry with the syntheses; the normalisation already makes the
        inequalities strict.
    solver : {"CLARABEL", "SCS"}, optional
    solver_options : mapping, optional
        As in :func:`hinf_state_feedback`.

    Returns
    -------
    StabilityCertificate
        ``stable`` and ``P`` when found; otherwise ``stable=False``, ``P=None`` and a
        reason.

    Raises
    ------
    ValueError
        Bad shapes or non-finite entries.
    VerificationError
        The solver's answer contradicts the eigenvalues (single matrix) or fails the
        check.
    LMIError
        The solver stopped without a point to check. A point with status
        ``optimal_inaccurate`` is accepted when it passes the check (the reason says
        so).

    References
    ----------
    Boyd et al. (1994), §2.2 and §5.1.
    """
    s = _check_options(margin, solver, None, None)
    opts = _check_solver_options(solver_options)
    verts, L = _as_vertices(dict(A=A))
    dims = _check_dims(verts, {"A": ("n", "n")})
    n = dims["n"]
    max_re = max(float(np.linalg.eigvals(v["A"]).real.max()) for v in verts)
    P = cp.Variable((n, n), symmetric=True)
    I = np.eye(n)
    cons = [P >> I] + [_sym(v["A"].T @ P + P @ v["A"]) << -I for v in verts]
    prob = cp.Problem(cp.Minimize(cp.trace(P) / n), cons)
    try:
        prob.solve(solver=s, **opts)
    except TypeError as exc:
        raise ValueError(f"solver_options: {s} rejected an option ({exc})") from None
    except cp.error.SolverError as exc:
        raise LMIError(f"Lyapunov stability test: solver {s} failed ({exc})") from None
    if prob.status in (cp.INFEASIBLE, cp.INFEASIBLE_INACCURATE):
        if L == 1 and max_re < -1e-6:
            raise VerificationError(
                f"Lyapunov stability test: solver {s} reports infeasible (status "
                f"{prob.status!r}) but A is Hurwitz "
                f"(max Re eig = {max_re:.3g}); the problem is badly scaled"
            )
        reason = f"no P exists (solver status {prob.status!r}): " + (
            f"A has an eigenvalue with Re = {max_re:.3g} >= 0, and A'P + PA < 0 with P "
            "> 0 would force every "
            "Re(eig) < 0"
            if L == 1
            else "no common quadratic Lyapunov function for all the matrices"
        )
        return StabilityCertificate(False, None, prob.status, reason, max_re)
    inaccurate = prob.status == cp.OPTIMAL_INACCURATE
    if (prob.status != cp.OPTIMAL and not inaccurate) or P.value is None:
        raise LMIError(
            f"Lyapunov stability test: solver {s} returned status {prob.status!r} "
            "without a point to check; scale the matrices to similar sizes (the answer "
            "does not change with A -> c A, c > 0) or try solver='SCS'"
        )
    Pv = _sym(np.asarray(P.value))
    worst = _worst_eig([(Pv, +1)] + [(v["A"].T @ Pv + Pv @ v["A"], -1) for v in verts])
    if not worst < 0:
        raise VerificationError(
            f"Lyapunov stability test: the P returned (solver status {prob.status!r}) "
            f"fails the independent check (worst eigenvalue {worst:.3g}), so neither a "
            "common Lyapunov function nor its absence is established; scale the "
            "matrices to similar sizes (A -> c A, c > 0, does not change the answer) "
            "or try solver='SCS'"
        )
    how = " (the solver reported 'optimal_inaccurate')" if inaccurate else ""
    return StabilityCertificate(
        True,
        Pv,
        prob.status,
        f"P > 0 with A'P + PA < 0 found and verified{how}",
        max_re,
    )
