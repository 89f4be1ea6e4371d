"""Mixed H-infinity/H2 designs and LMI pole regions."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from typing import Any

import cvxpy as cp
import numpy as np

from .._validation import DimensionError, as_finite_array

__all__ = [
    "mixed_hinf_h2_state_feedback",
    "mixed_hinf_h2_sweep",
    "hinf_region_state_feedback",
    "region_decay",
    "region_disk",
    "region_cone",
    "region_contains",
]
from ._base import (
    Synthesis,
    VerificationError,
    _as_vertices,
    _check_dims,
    _check_options,
    _check_solver_options,
    _check_values,
    _positive,
)
from ._blocks import (
    _as_constraints,
    _blocks_h2,
    _blocks_hinf,
    _region_block,
    _sym,
)
from ._engine import (
    _Spec,
    _sweep,
    _synthesize,
)
from ._gain import candidates as _candidates

#: Relative distance of the poles from a region's boundary required when the
#: regions are certified by the eigenvalues of a gain's closed loop.
POLE_MARGIN = 1e-6


def _hinf_numeric(v, X, Y, vals):
    return _blocks_hinf(v, X, Y, vals["gamma"], np.block)


def _h2_numeric(v, X, Y, vals):
    return _blocks_h2(v, X, Y, _sym(vals["Q"]), np.block)


def _mixed_setup(A, B1, B2, C1, D11, D12, C2, D22, margin: float):
    """Vertices, dimensions, a builder for a given objective and the numeric LMIs of the
    common-(X, Y) design."""
    verts, _ = _as_vertices(
        dict(A=A, B1=B1, B2=B2, C1=C1, D11=D11, D12=D12, C2=C2, D22=D22)
    )
    spec = {
        "A": ("n", "n"),
        "B1": ("n", "nu"),
        "B2": ("n", "nw"),
        "C1": ("nz", "n"),
        "D11": ("nz", "nw"),
        "D12": ("nz", "nu"),
        "C2": ("nz2", "n"),
        "D22": ("nz2", "nu"),
    }
    dims = _check_dims(verts, spec)

    def both(v, X, Y, g, Q, bmat):
        return _blocks_hinf(v, X, Y, g, bmat) + _blocks_h2(v, X, Y, Q, bmat)

    def build_with(*, weights=None, eta_cap=None):
        """Scalarised ``(a gamma + b eta) / (a + b)`` or epsilon-constrained ``min
        gamma, eta <= eta_cap``."""

        def build(X, Y, verts=verts, margin=margin):
            g, eta = cp.Variable(nonneg=True), cp.Variable(nonneg=True)
            Q = cp.Variable((dims["nz2"], dims["nz2"]), symmetric=True)
            cons = [
                c
                for v in verts
                for c in _as_constraints(both(v, X, Y, g, Q, cp.bmat), margin)
            ]
            cons.append(cp.trace(Q) <= eta)
            if eta_cap is not None:
                cons.append(eta <= eta_cap)
                objective = g
            else:
                a, b = weights
                objective = (a * g + b * eta) / (a + b)
            return cons, objective, {"gamma": g, "eta": eta, "Q": Q}

        return build

    def numeric(v, X, Y, vals):
        return both(v, X, Y, vals["gamma"], _sym(vals["Q"]), np.block)

    def parts_with(*, weights=None, eta_cap=None):
        """A gain's certificate by two Lyapunov matrices, one per bound (one
        vertex): the H-infinity and H2 candidates of :mod:`._gain`."""

        def parts(K, known):
            cap = known["h2_bound"] ** 2 if "h2_bound" in known else eta_cap

            def combine(found, K):
                (_, hv, g, *_), (X2, qv, eta, *_) = found
                if cap is not None and eta > cap:
                    return None
                level = g if weights is None else (
                    (weights[0] * g + weights[1] * eta) / sum(weights)
                )  # fmt: skip
                vals = dict(gamma=hv["gamma"], eta=eta, Q=qv["Q"], X_h2=X2)
                vals["certificate"] = "two Lyapunov matrices (X, extra['X_h2'])"
                return vals, level, " by two Lyapunov matrices, one per bound"

            return [
                (_hinf_numeric, _candidates("hinf", verts, K, known)),
                (_h2_numeric, _candidates("h2", verts, K, known)),
            ], combine

        return parts

    return verts, dims, build_with, numeric, parts_with


def _mixed_result(res: Synthesis) -> Synthesis:
    """Check ``trace Q <= eta`` and report gamma as ``norm``, ``sqrt(eta)`` as
    ``extra["h2"]``."""
    Q = _sym(res.extra["Q"])
    if not np.trace(Q) <= res.extra["eta"] * (1 + 1e-7) + 1e-12:
        raise VerificationError(
            "mixed synthesis: trace Q exceeds its bound eta",
            status=res.status,
            value=float(res.extra["gamma"]),
            worst_lmi_eig=res.worst_lmi_eig,
        )
    extra = dict(res.extra, h2=float(np.sqrt(res.extra["eta"])))
    return dataclasses.replace(res, norm=float(res.extra["gamma"]), extra=extra)


def mixed_hinf_h2_state_feedback(
    A,
    B1,
    B2,
    C1,
    D11,
    D12,
    C2,
    D22,
    *,
    weights: tuple[float, float] | None = None,
    h2_bound: float | None = None,
    margin: float = 1e-7,
    solver: str = "CLARABEL",
    solver_options: Mapping[str, Any] | None = None,
) -> Synthesis:
    """Mixed H-infinity/H2 state feedback with one common Lyapunov matrix (X, Y shared).

    Two forms (give exactly one of ``weights`` and ``h2_bound``):

    * scalarised: minimise ``(a gamma + b eta) / (a + b)`` with ``trace Q <= eta``,
      ``weights = (a, b)``. ``eta`` bounds the *squared* H2 norm, which keeps the
      problem convex; the source's ``trace Q < nu^2`` is not (errata 002-18).
    * epsilon-constrained: minimise gamma subject to ``||T_2||_2 <= h2_bound``.
      For several bounds (a Pareto front), :func:`mixed_hinf_h2_sweep` builds
      the problem once.

    The constraints are those of :func:`hinf_state_feedback` and
    :func:`h2_state_feedback` with one (X, Y): conservative, since each norm
    alone could use its own Lyapunov matrix.

    What the result claims is the two bounds on the gain ``K``:
    ``||T_inf||_inf < norm`` and ``||T_2||_2 < extra["h2"]``. The common X is
    how the synthesis finds ``K``. When its point fails the independent check
    (one plant), the ladder certifies the point's gain, or the LQR gain of the
    H2 channel, with one Lyapunov matrix per bound: ``X`` for gamma,
    ``extra["X_h2"]`` for the H2 bound, and ``extra["certificate"]`` says so.

    Returns
    -------
    Synthesis
        ``kind="mixed"``, ``norm`` = gamma (H-infinity bound); ``extra["h2"]`` the H2
        bound
        ``sqrt(eta)``, ``extra["Q"]``.

    References
    ----------
    Scherer, Gahinet & Chilali (1997), §IV; Boyd et al. (1994), §7.
    """
    s = _check_options(margin, solver, None, None)
    opts = _check_solver_options(solver_options)
    if (weights is None) == (h2_bound is None):
        raise ValueError("give exactly one of weights=(a, b) and h2_bound")
    if weights is not None:
        try:
            a, b = (float(v) for v in weights)
        except (TypeError, ValueError):
            raise ValueError(
                f"weights must be a pair (a, b) of positive numbers; got {weights!r}"
            ) from None
        if not (np.isfinite(a) and np.isfinite(b) and a > 0 and b > 0):
            raise ValueError(
                f"weights must be a pair (a, b) of positive numbers; got {weights!r}"
            )
    if h2_bound is not None:
        h2_bound = _positive(h2_bound, "h2_bound")
    verts, dims, build_with, numeric, parts_with = _mixed_setup(
        A, B1, B2, C1, D11, D12, C2, D22, margin
    )
    form = dict(eta_cap=h2_bound**2) if h2_bound is not None else dict(weights=(a, b))
    res = _synthesize(
        _Spec(
            "mixed",
            verts,
            dims,
            build_with(**form),
            numeric,
            parts=parts_with(**form),
            last_gain="h2",
        ),
        bound=None,
        backoff=None,
        margin=margin,
        solver=s,
        solver_options=opts,
    )
    return _mixed_result(res)


def mixed_hinf_h2_sweep(
    A,
    B1,
    B2,
    C1,
    D11,
    D12,
    C2,
    D22,
    h2_bounds: Sequence[float],
    *,
    margin: float = 1e-7,
    solver: str = "CLARABEL",
    solver_options: Mapping[str, Any] | None = None,
) -> tuple[Synthesis, ...]:
    """The epsilon-constrained mixed design for each H2 bound: points of the Pareto
    front of the bounds.

    Result ``i`` is ``mixed_hinf_h2_state_feedback(..., h2_bound=h2_bounds[i])``
    (same LMIs, same checks, equal to solver tolerance), but the problem is
    built and canonicalised once, with the cap ``eta <= h2_bound**2`` a
    ``cvxpy.Parameter``; each further point only re-solves.

    Parameters
    ----------
    A, B1, B2, C1, D11, D12, C2, D22 : array_like or lists of vertex matrices
        As in :func:`mixed_hinf_h2_state_feedback`.
    h2_bounds : sequence of float, shape (m,)
        Caps on the H2 norm (not its square), each positive.
    margin, solver, solver_options
        As in :func:`hinf_state_feedback`.

    Returns
    -------
    tuple of Synthesis, length m
        ``norm`` = gamma, ``extra["h2"]`` = ``sqrt(eta)`` and ``extra["h2_bound"]``, for
        each cap.

    Raises
    ------
    ValueError
        Bad matrices or options; ``h2_bounds`` empty, not 1-D, or not positive and
        finite.
    InfeasibleError
        A cap below the H2 optimum (the message names it); LMIError and
        VerificationError as in :func:`mixed_hinf_h2_state_feedback`.

    References
    ----------
    Scherer, Gahinet & Chilali (1997), §IV; Boyd et al. (1994), §7.
    """
    s = _check_options(margin, solver, None, None)
    opts = _check_solver_options(solver_options)
    values = _check_values(h2_bounds, "h2_bounds", _positive)
    verts, dims, build_with, numeric, parts_with = _mixed_setup(
        A, B1, B2, C1, D11, D12, C2, D22, margin
    )
    eta_cap = cp.Parameter(nonneg=True, name="eta_cap")
    results = _sweep(
        _Spec(
            "mixed",
            verts,
            dims,
            build_with(eta_cap=eta_cap),
            numeric,
            parts=parts_with(eta_cap=None),
            last_gain="h2",
        ),
        eta_cap,
        values,
        lambda b: b**2,
        "h2_bound",
        margin=margin,
        solver=s,
        solver_options=opts,
    )
    return tuple(_mixed_result(r) for r in results)


def region_decay(alpha: float) -> tuple[np.ndarray, np.ndarray]:
    """LMI region Re(s) < -alpha as (L, M): ``f(s) = 2 alpha + s + conj(s) < 0``
    (Chilali & Gahinet 1996)."""
    if not np.isfinite(alpha):
        raise ValueError(f"alpha must be finite; got {alpha!r}")
    return np.array([[2.0 * alpha]]), np.array([[1.0]])


def region_disk(r: float, q: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """LMI region |s + q| < r (disk centred at -q) as (L, M), scaled by 1/r for the
    solver."""
    if not (np.isfinite(r) and r > 0 and np.isfinite(q)):
        raise ValueError(f"r must be positive and q finite; got r={r!r}, q={q!r}")
    return np.array([[-1.0, q / r], [q / r, -1.0]]), np.array(
        [[0.0, 1.0 / r], [0.0, 0.0]]
    )


def region_cone(theta: float) -> tuple[np.ndarray, np.ndarray]:
    """LMI region |Im s| < -Re(s) tan(theta) (damping ratio above cos theta) as (L,
    M)."""
    if not (np.isfinite(theta) and 0 < theta < np.pi / 2):
        raise ValueError(f"theta must be in (0, pi/2); got {theta!r}")
    sn, cs = np.sin(theta), np.cos(theta)
    return np.zeros((2, 2)), np.array([[sn, cs], [-cs, sn]])


def region_contains(
    region: tuple[np.ndarray, np.ndarray], eigenvalues: Any, margin: float = 0.0
) -> np.ndarray:
    """Which eigenvalues lie in the LMI region: ``f(s) = L + s M + conj(s) M' < 0``
    (numpy, no solver).

    With ``margin > 0``, ``f(s) < -margin (|L| + 2 |s| |M|)`` (spectral norms):
    inside by that fraction of the size of ``f``'s terms.
    """
    L, M = (np.asarray(m, dtype=float) for m in region)
    lam = np.atleast_1d(np.asarray(eigenvalues, dtype=complex))
    out = np.empty(lam.shape, dtype=bool)
    nL, nM = np.linalg.norm(L, 2), np.linalg.norm(M, 2)
    for i, z in enumerate(lam):
        F = L + z * M + np.conj(z) * M.T
        tol = margin * (nL + 2 * abs(z) * nM)
        out[i] = np.linalg.eigvalsh((F + F.conj().T) / 2).max() < -tol
    return out


def hinf_region_state_feedback(
    A,
    B1,
    B2,
    C1,
    D11,
    D12,
    *,
    regions: Sequence[tuple[np.ndarray, np.ndarray]],
    margin: float = 1e-7,
    solver: str = "CLARABEL",
    solver_options: Mapping[str, Any] | None = None,
) -> Synthesis:
    """H-infinity state feedback with the closed-loop poles confined to LMI regions.

    Each region is a pair (L, M) with ``L = L'``: the region is the set of s with
    ``L + s M + conj(s) M' < 0``; with ``N = A X + B1 Y`` it is imposed as
    ``[L_ij X + M_ij N + M_ji N']_ij < 0`` with the same X as the H-infinity LMI
    (Chilali & Gahinet 1996). What the result claims is gamma and the poles
    in the regions; when the common-X point fails the check (one plant), the
    gain is certified by gamma's own X and by its closed-loop eigenvalues, each
    inside every region by ``POLE_MARGIN`` (an eigenvalue lies in an LMI region
    iff the region's LMI holds with some X > 0, Theorem 2.2), and
    ``extra["certificate"]`` says so. Build regions with :func:`region_decay`,
    :func:`region_disk`, :func:`region_cone`. The returned poles are checked
    to lie in every region (``extra["in_regions"]``) without the solver.

    References
    ----------
    M. Chilali and P. Gahinet, IEEE TAC 41(3), 358–367, 1996, Theorem 2.2 and §IV.
    """
    s = _check_options(margin, solver, None, None)
    opts = _check_solver_options(solver_options)
    regs = []
    for i, reg in enumerate(regions):
        try:
            L, M = (as_finite_array(f"regions[{i}]", m) for m in reg)
        except (TypeError, ValueError) as exc:
            raise ValueError(
                f"regions[{i}] must be a pair (L, M) of square matrices: {exc}"
            ) from None
        if (
            L.ndim != 2
            or L.shape[0] != L.shape[1]
            or M.shape != L.shape
            or not np.allclose(L, L.T)
        ):
            raise DimensionError(
                f"regions[{i}]: L must be symmetric and M of its shape; got {L.shape}, "
                f"{M.shape}"
            )
        regs.append((L, M))
    if not regs:
        raise ValueError(
            "regions must name at least one region (else use hinf_state_feedback)"
        )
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

    def blocks(v, X, Y, g, bmat):
        N = v["A"] @ X + v["B1"] @ Y
        return _blocks_hinf(v, X, Y, g, bmat) + [
            (_region_block(L, M, X, N, bmat), -1) for L, M in regs
        ]

    def build(X, Y, verts=verts, margin=margin):
        g = cp.Variable(nonneg=True)
        cons = [
            c
            for v in verts
            for c in _as_constraints(blocks(v, X, Y, g, cp.bmat), margin)
        ]
        return cons, g, {"gamma": g}

    def numeric(v, X, Y, vals):
        return blocks(v, X, Y, vals["gamma"], np.block)

    def parts(K, known):
        """A gain's certificate (one vertex): gamma by its own X (the bounded-real
        lemma), the regions by the closed-loop eigenvalues (Chilali & Gahinet,
        Theorem 2.2: in the region iff a region LMI holds with some X > 0)."""

        def combine(found, K):
            (v,) = verts
            poles = np.linalg.eigvals(v["A"] + v["B1"] @ K)
            if not all(region_contains(r, poles, POLE_MARGIN).all() for r in regs):
                return None
            vals = dict(
                found[0][1], certificate="X for gamma; the regions by the poles"
            )
            return vals, found[0][2], ", the regions by the closed-loop poles"

        return [(_hinf_numeric, _candidates("hinf", verts, K, known))], combine

    res = _synthesize(
        _Spec("hinf", verts, dims, build, numeric, channel="hinf", parts=parts),
        bound=None,
        backoff=None,
        margin=margin,
        solver=s,
        solver_options=opts,
    )
    inside = [
        bool(region_contains(r, p).all()) for r in regs for p in res.closed_loop_poles
    ]
    if not all(inside):
        raise VerificationError(
            "H-infinity region synthesis: a closed-loop pole lies outside a region"
        )
    return dataclasses.replace(
        res, extra=dict(res.extra, in_regions=True, regions=len(regs))
    )
