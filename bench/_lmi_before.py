# ruff: noqa: E501, B904, F401, UP
"""The LMI routines of helpers.lmi before issue 16 (commit b3b537c), kept for `make
bench` only: the before-and-after success rates. Not part of the book; do not import
elsewhere.

Notation of the quadcopter report::

    x' = A x + B1 u + B2 w,          u = K x
    z_inf = C1 x + D11 w + D12 u      (H-infinity channel)
    z_2   = C2 x + D22 u              (H2 channel, no feed-through from w)
    z_1   = C3 x + D31 w + D32 u      (peak-to-peak channel)

Each synthesis uses the change of variables ``X = P^{-1} > 0``, ``Y = K X``,
which makes the closed-loop matrix inequalities linear in ``(X, Y)``, and
returns ``K = Y X^{-1}``. Writing ``He(M) = M + M'`` and ``M = A X + B1 Y``:

* **H-infinity** (bounded-real lemma): minimise gamma subject to ::

      [ He(M)         B2     (C1 X + D12 Y)' ]
      [ B2'        -gamma I       D11'       ]  < 0,   X > 0.
      [ C1 X+D12 Y    D11      -gamma I      ]

  Then ``||T_{w z_inf}||_inf < gamma``.
* **H2**: minimise trace Q subject to ::

      [ He(M)  B2 ]              [ Q              C2 X + D22 Y ]
      [ B2'    -I ] < 0,         [ (C2 X+D22 Y)'  X            ] > 0.

  Then ``||T_{w z_2}||_2^2 < trace Q``; the result's ``norm`` is ``sqrt(trace Q)``.
  (The report prints the second inequality with ``< 0``, which is infeasible
  since its (2,2) block is X > 0: source errata 002-16.)
* **Peak-to-peak (L1 / star norm)**, for a fixed decay rate lam > 0: minimise
  zeta over (X, Y, mu > 0) subject to ::

      [ He(M) + lam X   B2   ]         [ lam X        0           (C3 X + D32 Y)' ]
      [ B2'           -mu I  ] < 0,    [ 0        (zeta - mu) I        D31'       ] > 0.
                                       [ C3 X+D32 Y   D31             zeta I      ]

  With ``V = x' X^{-1} x`` the first gives ``V' + lam V < mu |w|^2``, so
  ``V <= (mu/lam) sup|w|^2`` from x(0) = 0; the second gives
  ``|z|^2 <= zeta (lam V + (zeta - mu)|w|^2) <= zeta^2 sup|w|^2``. Hence
  ``sup_t |z(t)|_2 <= zeta sup_t |w(t)|_2`` (Euclidean norm at each instant).
  (The report prints the second inequality with ``< 0``: errata 002-17.)

Robust (polytopic) design: every matrix argument may be a list of vertex
matrices; a single matrix is shared by all vertices. One common ``(X, Y)`` and
one bound serve all vertices, so ``K`` is quadratically stabilising and the
bound holds at every vertex and, by convexity, on the whole polytope.

Strict inequalities: cvxpy has none, so ``M < 0`` is imposed as
``M <= -margin I`` (and ``X >= margin I``), with ``margin`` a documented
keyword (default ``1e-7``; all the problems here are scaled to O(1)).
Every result is gated on the solver status, then checked without the solver:
the LMI matrices rebuilt in numpy from the returned values must be definite
with the right sign, and ``A + B1 K`` must be Hurwitz at every vertex. A
failed check raises; a gain is never returned unverified.

Near-optimal gains: the infimum of gamma is often approached only as X tends
to a singular matrix, so ``K = Y X^{-1}`` grows without bound (closed-loop
poles at -1e3 and beyond). Pass ``backoff=0.05`` to design 5 % above the
optimum (two solves), or ``bound=`` a level of your choice (one solve): the
level is then a constraint and the objective minimises ``kappa`` with
``|Y|_2 <= sqrt(kappa)`` and ``X >= I / kappa``, so that
``|K|_2 <= |Y|_2 |X^{-1}|_2 <= kappa^{3/2}`` stays small.

Cost: every result carries ``timings`` (construction of the cvxpy problem,
cvxpy's compilation, the solver's own time, the numpy check, total). For a
12-state plant the solver's interior-point iterations dominate; cvxpy's
compilation is a fixed cost per problem, which the sweeps
:func:`l1_lambda_sweep` (over lambda) and :func:`mixed_hinf_h2_sweep` (over
the H2 cap) pay once: they build one problem with the swept value as a
``cvxpy.Parameter`` and re-solve it. ``bench/lmi.py`` measures all of this.

References
----------
S. Boyd, L. El Ghaoui, E. Feron and V. Balakrishnan, *Linear Matrix
Inequalities in System and Control Theory*, SIAM, 1994, §5.2, §7.2 and §7.5.
C. Scherer, P. Gahinet and M. Chilali, "Multiobjective output-feedback control
via LMI optimization", *IEEE TAC* 42(7), 896–911, 1997.
M. Chilali and P. Gahinet, "H-infinity design with pole placement constraints:
an LMI approach", *IEEE TAC* 41(3), 358–367, 1996.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import cvxpy as cp
import numpy as np

from helpers._lmi_names import LMI_NAMES
from helpers._validation import DimensionError, as_finite_array

__all__ = list(
    LMI_NAMES
)  # listed in _lmi_names.py, which helpers/__init__ reads without cvxpy

SOLVERS = ("CLARABEL", "SCS")


class LMIError(RuntimeError):
    """The LMI problem could not be solved; the message names the solver status.

    Attributes
    ----------
    status : str or None
        cvxpy status of the failed solve, when the solver returned one.
    value : float or None
        The norm the solver returned, **unverified** (None if it returned
        none): for diagnostics and benchmarks only, never a certified bound.
    worst_lmi_eig : float or None
        For a :class:`VerificationError`, the largest eigenvalue of the
        sign-normalised LMI blocks (``>= 0`` is why the check failed).
    timings : Timings or None
        Seconds spent until the failure, by stage.
    """

    def __init__(
        self,
        message: str,
        *,
        status: str | None = None,
        value: float | None = None,
        worst_lmi_eig: float | None = None,
    ) -> None:
        super().__init__(message)
        self.status = status
        self.value = value
        self.worst_lmi_eig = worst_lmi_eig
        self.timings: Timings | None = None


class InfeasibleError(LMIError):
    """The solver reports the LMIs infeasible (e.g. an unstabilisable plant)."""


class VerificationError(LMIError):
    """The solver returned a solution that fails the independent check."""


@dataclass(frozen=True)
class Timings:
    """Seconds spent in one synthesis, by stage (wall clock).

    Attributes
    ----------
    construction : float
        Building the cvxpy expressions and the ``cp.Problem`` (Python only).
    compile : float
        cvxpy's canonicalisation to the solver's conic form
        (``problem.compilation_time``); small when a parametrized problem is re-solved.
    solve : float
        Time reported by the solver itself (``problem.solver_stats.solve_time``).
    verify : float
        The independent numpy check: LMI blocks rebuilt and their eigenvalues,
        ``K = Y X^{-1}``, the closed-loop poles.
    total : float
        The whole synthesis, from the stabilisability test to the returned
        result; ``other = total - (construction + compile + solve + verify)``
        is the solver interface (data hand-over, unpacking) and the input tests.

    Timings add up (``a + b``), e.g. over the two solves of a back-off or the
    points of a sweep.
    """

    construction: float = 0.0
    compile: float = 0.0
    solve: float = 0.0
    verify: float = 0.0
    total: float = 0.0

    @property
    def other(self) -> float:
        """``total`` minus the four stages: interface and input tests."""
        return self.total - (
            self.construction + self.compile + self.solve + self.verify
        )

    def __add__(self, other: Timings) -> Timings:
        if not isinstance(other, Timings):
            return NotImplemented
        return Timings(
            *(
                a + b
                for a, b in zip(dataclasses.astuple(self), dataclasses.astuple(other))
            )
        )


@dataclass(frozen=True)
class Synthesis:
    """Result of a state-feedback synthesis.

    Attributes
    ----------
    K : ndarray, shape (nu, n)
        State-feedback gain, ``u = K x``.
    norm : float
        Certified bound on the closed-loop norm (gamma, the H2 norm, or zeta),
        valid at every vertex.
    X, Y : ndarray
        The LMI variables, ``K = Y X^{-1}``; ``P = X^{-1}`` is the Lyapunov matrix.
    kind : str
        ``"hinf"``, ``"h2"`` or ``"l1"``.
    status : str
        cvxpy status of the last solve (always ``"optimal"`` when returned).
    solver : str
        Solver used.
    margin : float
        Margin used for the strict inequalities.
    worst_lmi_eig : float
        Largest eigenvalue of ``-M`` over all LMI blocks ``M > 0`` (after
        sign normalisation): negative means every block verified strictly.
    closed_loop_poles : tuple of ndarray
        Eigenvalues of ``A_i + B1_i K`` for each vertex i.
    extra : Mapping
        Method-specific values: ``Q`` (H2), ``mu`` and ``lam`` (L1), the
        optimum found before a back-off, solve times.
    timings : Timings or None
        Seconds spent in each stage (construction, compile, solve, verify, total).
    """

    K: np.ndarray
    norm: float
    X: np.ndarray
    Y: np.ndarray
    kind: str
    status: str
    solver: str
    margin: float
    worst_lmi_eig: float
    closed_loop_poles: tuple[np.ndarray, ...]
    extra: Mapping[str, Any] = field(default_factory=dict)
    timings: Timings | None = None


@dataclass(frozen=True)
class StabilityCertificate:
    """Result of :func:`lyapunov_stability`.

    Attributes
    ----------
    stable : bool
        True when a certificate P was found (and verified).
    P : ndarray or None
        ``P = P' > 0`` with ``A_i' P + P A_i < 0`` for every vertex; None if none
        exists.
    status : str
        cvxpy status.
    reason : str
        Plain-language explanation.
    max_real_eig : float
        Largest real part of the eigenvalues over the vertices (independent of the LMI).
    """

    stable: bool
    P: np.ndarray | None
    status: str
    reason: str
    max_real_eig: float

    def __bool__(self) -> bool:
        return self.stable


# ---------------------------------------------------------------------------
# input handling
# ---------------------------------------------------------------------------


def _as_vertices(args: Mapping[str, Any]) -> tuple[list[dict[str, np.ndarray]], int]:
    """Turn matrices or vertex lists into a list of per-vertex dicts (common length).

    A list or tuple whose first element is 2-D is a vertex list; anything else
    is one matrix shared by every vertex.
    """
    lists: dict[str, list[np.ndarray]] = {}
    first_list: tuple[str, int] | None = None
    for name, val in args.items():
        if isinstance(val, (list, tuple)) and len(val) == 0:
            raise ValueError(f"{name} is an empty vertex list")
        if isinstance(val, (list, tuple)) and np.ndim(val[0]) == 2:
            lists[name] = [
                as_finite_array(f"{name}[{i}]", v) for i, v in enumerate(val)
            ]
            if first_list is None:
                first_list = (name, len(val))
            elif len(val) != first_list[1]:
                raise ValueError(
                    f"vertex lists must have one length; {name} has {len(val)} "
                    f"vertices, "
                    f"{first_list[0]} has {first_list[1]}"
                )
        else:
            lists[name] = [as_finite_array(name, val)]
    L = 1 if first_list is None else first_list[1]
    verts = [
        {k: (v[i] if len(v) > 1 else v[0]) for k, v in lists.items()} for i in range(L)
    ]
    return verts, L


def _check_dims(
    verts: list[dict[str, np.ndarray]], spec: Mapping[str, tuple[str, str]]
) -> dict[str, int]:
    """Check every matrix against symbolic dimensions; A fixes n, the others fix the
    rest."""
    dims: dict[str, int] = {}
    origin: dict[str, str] = {}
    L = len(verts)
    for i, v in enumerate(verts):
        tag = f"[{i}]" if L > 1 else ""
        for name, (r, c) in spec.items():
            M = v[name]
            if M.ndim != 2:
                raise DimensionError(
                    f"{name}{tag} must be a 2-D matrix; got shape {M.shape}"
                )
            if name == "A" and M.shape[0] != M.shape[1]:
                raise DimensionError(f"A{tag} must be square; got {M.shape}")
            for sym, size in ((r, M.shape[0]), (c, M.shape[1])):
                if sym not in dims:
                    dims[sym], origin[sym] = size, f"{name}{tag}"
                elif dims[sym] != size:
                    raise DimensionError(
                        f"{name}{tag} must have shape ({dims.get(r, r)}, "
                        f"{dims.get(c, c)}) "
                        f"({sym} = {dims[sym]} from {origin[sym]}); got {M.shape}"
                    )
    for sym, size in dims.items():
        if size == 0:
            raise DimensionError(f"dimension {sym} is zero (from {origin[sym]})")
    return dims


def _check_options(
    margin: float, solver: str, bound: float | None, backoff: float | None
) -> str:
    if not (np.isfinite(margin) and margin > 0):
        raise ValueError(f"margin must be a positive finite number; got {margin!r}")
    s = str(solver).upper()
    if s not in SOLVERS:
        raise ValueError(f"solver must be one of {SOLVERS}; got {solver!r}")
    if bound is not None and backoff is not None:
        raise ValueError("give bound or backoff, not both")
    if bound is not None and not (np.isfinite(bound) and bound > 0):
        raise ValueError(f"bound must be a positive finite number; got {bound!r}")
    if backoff is not None and not (np.isfinite(backoff) and backoff > 0):
        raise ValueError(
            f"backoff must be a positive finite fraction (e.g. 0.05); got {backoff!r}"
        )
    return s


# ---------------------------------------------------------------------------
# the LMIs, written once for cvxpy expressions and for numpy arrays
# ---------------------------------------------------------------------------
# Each builder returns a list of (matrix, sign): sign -1 means "matrix < 0",
# +1 means "matrix > 0". With cvxpy variables it gives the constraints; with
# the numerical solution it gives the matrices the verification checks.


def _eye(k: int) -> np.ndarray:
    return np.eye(k)


def _blocks_hinf(v, X, Y, gamma, bmat):
    M = v["A"] @ X + v["B1"] @ Y
    Z = v["C1"] @ X + v["D12"] @ Y
    nw, nz = v["B2"].shape[1], v["C1"].shape[0]
    big = bmat(
        [
            [M + M.T, v["B2"], Z.T],
            [v["B2"].T, -gamma * _eye(nw), v["D11"].T],
            [Z, v["D11"], -gamma * _eye(nz)],
        ]
    )
    return [(big, -1)]


def _blocks_h2(v, X, Y, Q, bmat):
    M = v["A"] @ X + v["B1"] @ Y
    Z = v["C2"] @ X + v["D22"] @ Y
    nw = v["B2"].shape[1]
    return [
        (bmat([[M + M.T, v["B2"]], [v["B2"].T, -_eye(nw)]]), -1),
        (bmat([[Q, Z], [Z.T, X]]), +1),
    ]


def _blocks_l1(v, X, Y, zeta, mu, lam, bmat):
    M = v["A"] @ X + v["B1"] @ Y
    Z = v["C3"] @ X + v["D32"] @ Y
    n, nw, nz = X.shape[0], v["B2"].shape[1], v["C3"].shape[0]
    return [
        (bmat([[M + M.T + lam * X, v["B2"]], [v["B2"].T, -mu * _eye(nw)]]), -1),
        (
            bmat(
                [
                    [lam * X, np.zeros((n, nw)), Z.T],
                    [np.zeros((nw, n)), (zeta - mu) * _eye(nw), v["D31"].T],
                    [Z, v["D31"], zeta * _eye(nz)],
                ]
            ),
            +1,
        ),
    ]


def _sym(M):
    return (M + M.T) / 2


def _as_constraints(blocks, margin):
    cons = []
    for M, sign in blocks:
        k = M.shape[0]
        S = _sym(M)
        cons.append(S << -margin * np.eye(k) if sign < 0 else S >> margin * np.eye(k))
    return cons


def _worst_eig(blocks) -> float:
    """Largest of max eig(sign * -M) over blocks: < 0 iff every block is strictly
    definite as required."""
    worst = -np.inf
    for M, sign in blocks:
        ev = np.linalg.eigvalsh(_sym(np.asarray(M, float)))
        worst = max(worst, float(ev.max()) if sign < 0 else float(-ev.min()))
    return worst


def _check_solver_options(solver_options: Mapping[str, Any] | None) -> dict[str, Any]:
    """Options handed to ``problem.solve``; the solver itself rejects unknown names (see
    :func:`_solve`)."""
    if solver_options is None:
        return {}
    if not isinstance(solver_options, Mapping):
        raise ValueError(
            f"solver_options must be a mapping of option names to values; got "
            f"{solver_options!r}"
        )
    opts = dict(solver_options)
    for key in opts:
        if not isinstance(key, str):
            raise ValueError(
                f"solver_options keys must be option names (str); got {key!r}"
            )
    if "solver" in opts:
        raise ValueError(
            "solver_options must not contain 'solver'; pass solver= instead"
        )
    return opts


def _solve(
    prob: cp.Problem, solver: str, options: Mapping[str, Any], what: str
) -> float:
    """Solve, gate on the status, return the wall time of ``prob.solve``."""
    t0 = time.perf_counter()
    try:
        prob.solve(solver=solver, **options)
    except TypeError as exc:  # an option the solver does not know
        raise ValueError(
            f"solver_options: {solver} rejected an option ({exc})"
        ) from None
    except cp.error.SolverError as exc:
        raise LMIError(
            f"{what}: solver {solver} failed without a status ({exc}); the problem may "
            f"be "
            "badly scaled or infeasible"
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
    if prob.status != cp.OPTIMAL:
        raise LMIError(
            f"{what}: solver {solver} returned status {prob.status!r}, not 'optimal'",
            status=prob.status,
        )
    return dt


def _check_stabilizable(verts: list[dict[str, np.ndarray]], what: str) -> None:
    """PBH test: raise InfeasibleError if some vertex has an uncontrollable mode with Re
    >= 0.

    No state feedback can move such a mode, so every synthesis LMI is
    infeasible; checking first gives a precise message (interior-point
    solvers may stall on this kind of infeasibility instead of certifying it).
    """
    for i, v in enumerate(verts):
        A, B = v["A"], v["B1"]
        n = A.shape[0]
        scale = max(1.0, np.linalg.norm(A, 2), np.linalg.norm(B, 2))
        for lam in np.linalg.eigvals(A):
            if lam.real < -1e-9 * scale:
                continue
            smin = np.linalg.svd(np.hstack([A - lam * np.eye(n), B]), compute_uv=False)[
                -1
            ]
            if smin < 1e-9 * scale:
                tag = f" at vertex {i}" if len(verts) > 1 else ""
                raise InfeasibleError(
                    f"{what}: (A, B1) is not stabilisable{tag}: the mode with "
                    f"eigenvalue {lam:.4g} is "
                    f"uncontrollable (PBH test, status 'infeasible' without calling "
                    f"the solver)"
                )


_WHAT = {
    "hinf": "H-infinity synthesis",
    "h2": "H2 synthesis",
    "l1": "peak-to-peak synthesis",
    "mixed": "mixed H-infinity/H2 synthesis",
}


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


def _identity(x: float) -> float:
    return x


@dataclass(frozen=True)
class _Spec:
    """What one synthesis solves: its kind, the vertices, the dimensions, the cvxpy
    builder
    ``build(X, Y) -> (constraints, level, aux)``, the same LMIs in numpy ``numeric(v, X,
    Y, values)``,
    and the maps between the solver's level and the reported norm (e.g. trace Q and
    sqrt)."""

    kind: str
    verts: list[dict[str, np.ndarray]]
    dims: dict[str, int]
    build: Callable[..., tuple[list, Any, dict]]
    numeric: Callable[[dict, np.ndarray, np.ndarray, dict], list]
    level_to_norm: Callable[[float], float] = _identity
    norm_to_level: Callable[[float], float] = _identity


def _program(
    dims: dict[str, int],
    build: Callable[..., tuple[list, Any, dict]],
    margin: float,
    level_cap: float | None,
    clock: _Clock,
) -> _Program:
    """Build the problem: the method's LMIs, ``X >= margin I``, and the objective.

    Without ``level_cap`` the objective is the level (gamma, trace Q, zeta). With
    it, the level is capped and the objective is kappa with ``|Y|^2 <= kappa``,
    ``X >= I / kappa`` (small gains).
    """
    t0 = time.perf_counter()
    n, nu = dims["n"], dims["nu"]
    X = cp.Variable((n, n), symmetric=True)
    Y = cp.Variable((nu, n))
    cons, level, aux = build(X, Y)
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
            exc.status is not None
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
) -> tuple[np.ndarray, np.ndarray, float, tuple[np.ndarray, ...]]:
    """The independent check (numpy only): strict LMIs, K = Y X^{-1}, Hurwitz at every
    vertex."""
    t0 = time.perf_counter()
    try:
        X = _sym(X)
        blocks = [b for v in verts for b in numeric(v, X, Y, vals)]
        blocks.append((X, +1))
        worst = _worst_eig(blocks)
        if not worst < 0:
            raise VerificationError(
                f"{what}: the returned (X, Y) do not satisfy the LMIs strictly (worst "
                f"eigenvalue {worst:.3g} >= 0; "
                f"margin {margin:g}); rescale the problem or raise margin",
                status=cp.OPTIMAL,
                value=value,
                worst_lmi_eig=worst,
            )
        try:
            K = np.linalg.solve(X, Y.T).T  # Y X^{-1}, X symmetric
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
    return X, K, worst, poles


def _synthesize(
    spec: _Spec,
    *,
    bound: float | None,
    backoff: float | None,
    margin: float,
    solver: str,
    solver_options: Mapping[str, Any],
) -> Synthesis:
    """Solve once (twice with a back-off), verify, and return the result with its
    timings."""
    kind, verts, dims, build, numeric = (
        spec.kind,
        spec.verts,
        spec.dims,
        spec.build,
        spec.numeric,
    )
    level_to_norm, norm_to_level = spec.level_to_norm, spec.norm_to_level
    clock = _Clock()
    what = _WHAT[kind]
    extra: dict[str, Any] = {"vertices": len(verts)}
    try:
        _check_stabilizable(verts, what)
        if backoff is not None:
            prog = _program(dims, build, margin, None, clock)
            _, _, level_opt, _, dt0 = _run(
                prog, solver, solver_options, what, clock, level_to_norm
            )
            extra["optimum"] = level_to_norm(level_opt)
            extra["solve_time_optimum"] = dt0
            cap = norm_to_level((1.0 + backoff) * level_to_norm(level_opt))
        elif bound is not None:
            cap = norm_to_level(bound)
        else:
            cap = None
        prog = _program(dims, build, margin, cap, clock)
        X, Y, level, vals, dt = _run(
            prog, solver, solver_options, what, clock, level_to_norm
        )
        extra["solve_time"] = dt
        extra.update(vals)
        X, K, worst, poles = _certify(
            what, verts, numeric, X, Y, vals, margin, level_to_norm(level), clock
        )
    except LMIError as exc:
        exc.timings = clock.timings()
        raise
    if cap is not None:
        extra["level_cap"] = level_to_norm(cap)
    return Synthesis(
        K=K,
        norm=level_to_norm(level),
        X=X,
        Y=np.asarray(Y),
        kind=kind,
        status=prog.prob.status,
        solver=solver,
        margin=margin,
        worst_lmi_eig=worst,
        closed_loop_poles=poles,
        extra=extra,
        timings=clock.timings(),
    )


def _sweep(
    spec: _Spec,
    parameter: cp.Parameter,
    values: Sequence[float],
    to_parameter: Callable[[float], float],
    name: str,
    *,
    margin: float,
    solver: str,
    solver_options: Mapping[str, Any],
) -> tuple[Synthesis, ...]:
    """One problem built with ``parameter``; for each value: set it, re-solve, verify.

    Point i's ``vals[name]`` is ``values[i]`` (the numeric check reads it). The
    construction time is booked on the first point, whose compile time also
    holds cvxpy's one-off parametrized canonicalisation; sum the timings for
    the cost of the sweep.
    """
    kind, verts, dims, numeric, level_to_norm = (
        spec.kind,
        spec.verts,
        spec.dims,
        spec.numeric,
        spec.level_to_norm,
    )
    what = _WHAT[kind]
    clock = _Clock()
    out = []
    try:
        _check_stabilizable(verts, what)
        prog = _program(dims, spec.build, margin, None, clock)
        if not prog.prob.is_dpp():  # pragma: no cover - guards the builders below
            raise RuntimeError(f"{what}: the parametrized problem is not DPP")
        for value in values:
            parameter.value = to_parameter(value)
            X, Y, level, vals, dt = _run(
                prog,
                solver,
                solver_options,
                f"{what} at {name} = {value:g}",
                clock,
                level_to_norm,
            )
            vals[name] = value
            X, K, worst, poles = _certify(
                f"{what} at {name} = {value:g}",
                verts,
                numeric,
                X,
                Y,
                vals,
                margin,
                level_to_norm(level),
                clock,
            )
            out.append(
                Synthesis(
                    K=K,
                    norm=level_to_norm(level),
                    X=X,
                    Y=np.asarray(Y),
                    kind=kind,
                    status=prog.prob.status,
                    solver=solver,
                    margin=margin,
                    worst_lmi_eig=worst,
                    closed_loop_poles=poles,
                    extra={"vertices": len(verts), "solve_time": dt, **vals},
                    timings=clock.timings(),
                )
            )
            clock = _Clock()
    except LMIError as exc:
        exc.timings = clock.timings()
        raise
    return tuple(out)


# ---------------------------------------------------------------------------
# public API
# ---------------------------------------------------------------------------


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

    def build(X, Y):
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
        _Spec("hinf", verts, dims, build, numeric),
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

    def build(X, Y):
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
    )
    return _synthesize(
        spec, bound=bound, backoff=backoff, margin=margin, solver=s, solver_options=opts
    )


def _positive(value: Any, name: str, note: str = "") -> float:
    """``float(value)``, which must be positive and finite; the error names the
    argument."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a positive number; got {value!r}") from None
    if not (np.isfinite(v) and v > 0):
        raise ValueError(
            f"{name} must be a positive finite number{note}; got {value!r}"
        )
    return v


def _check_rate(lam: Any, name: str) -> float:
    return _positive(lam, name, " (the decay rate)")


def _check_values(
    values: Any, name: str, check: Callable[[Any, str], float]
) -> list[float]:
    """A non-empty 1-D sequence of sweep values, each checked by ``check(value,
    name[i])``."""
    if isinstance(values, (str, bytes)) or np.ndim(values) != 1 or len(values) == 0:
        raise ValueError(
            f"{name} must be a non-empty 1-D sequence of numbers; got {values!r}"
        )
    return [check(v, f"{name}[{i}]") for i, v in enumerate(values)]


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
        def build(X, Y):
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
    )
    res = _synthesize(
        spec, bound=bound, backoff=backoff, margin=margin, solver=s, solver_options=opts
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
    >>> bool(abs(sweep[1].norm - l1_state_feedback(A, B, B, C, np.zeros((2, 1)), D,
    1.0).norm) < 1e-6)
    True
    """
    s = _check_options(margin, solver, None, None)
    opts = _check_solver_options(solver_options)
    values = _check_values(lams, "lams", _check_rate)
    verts, dims, build_with, numeric = _l1_setup(A, B1, B2, C3, D31, D32, margin)
    lam = cp.Parameter(nonneg=True, name="lam")
    results = _sweep(
        _Spec("l1", verts, dims, build_with(lam), numeric),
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
            f"> 0 would force every "
            "Re(eig) < 0"
            if L == 1
            else "no common quadratic Lyapunov function for all the matrices"
        )
        return StabilityCertificate(False, None, prob.status, reason, max_re)
    if prob.status != cp.OPTIMAL:
        raise LMIError(
            f"Lyapunov stability test: solver {s} returned status {prob.status!r}"
        )
    Pv = _sym(np.asarray(P.value))
    worst = _worst_eig([(Pv, +1)] + [(v["A"].T @ Pv + Pv @ v["A"], -1) for v in verts])
    if not worst < 0:
        raise VerificationError(
            f"Lyapunov stability test: returned P fails the check (worst eigenvalue "
            f"{worst:.3g})"
        )
    return StabilityCertificate(
        True, Pv, prob.status, "P > 0 with A'P + PA < 0 found and verified", max_re
    )


# ---------------------------------------------------------------------------
# multi-objective and LMI regions
# ---------------------------------------------------------------------------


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

        def build(X, Y):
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

    return verts, dims, build_with, numeric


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
    verts, dims, build_with, numeric = _mixed_setup(
        A, B1, B2, C1, D11, D12, C2, D22, margin
    )
    build = (
        build_with(eta_cap=h2_bound**2)
        if h2_bound is not None
        else build_with(weights=(a, b))
    )
    res = _synthesize(
        _Spec("mixed", verts, dims, build, numeric),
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
    verts, dims, build_with, numeric = _mixed_setup(
        A, B1, B2, C1, D11, D12, C2, D22, margin
    )
    eta_cap = cp.Parameter(nonneg=True, name="eta_cap")
    results = _sweep(
        _Spec("mixed", verts, dims, build_with(eta_cap=eta_cap), numeric),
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
    region: tuple[np.ndarray, np.ndarray], eigenvalues: Any
) -> np.ndarray:
    """Which eigenvalues lie in the LMI region: ``f(s) = L + s M + conj(s) M' < 0``
    (numpy, no solver)."""
    L, M = (np.asarray(m, dtype=float) for m in region)
    lam = np.atleast_1d(np.asarray(eigenvalues, dtype=complex))
    out = np.empty(lam.shape, dtype=bool)
    for i, z in enumerate(lam):
        F = L + z * M + np.conj(z) * M.T
        out[i] = np.linalg.eigvalsh((F + F.conj().T) / 2).max() < 0
    return out


def _region_block(L: np.ndarray, M: np.ndarray, X, N, bmat):
    k = L.shape[0]
    return bmat(
        [
            [L[i, j] * X + M[i, j] * N + M[j, i] * N.T for j in range(k)]
            for i in range(k)
        ]
    )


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
    (Chilali & Gahinet 1996). Build regions with :func:`region_decay`,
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

    def build(X, Y):
        g = cp.Variable(nonneg=True)
        cons = [
            c
            for v in verts
            for c in _as_constraints(blocks(v, X, Y, g, cp.bmat), margin)
        ]
        return cons, g, {"gamma": g}

    def numeric(v, X, Y, vals):
        return blocks(v, X, Y, vals["gamma"], np.block)

    res = _synthesize(
        _Spec("hinf", verts, dims, build, numeric),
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
