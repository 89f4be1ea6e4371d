"""Errors, results and input checks of :mod:`helpers.lmi`."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._validation import DimensionError, as_finite_array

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
        self.steps: tuple[str, ...] = ()  # the ladder steps tried (see _synthesize)
        # the solver's (X, Y), mapped to the caller's plant, when it returned one
        # that failed the check: the ladder certifies its gain alone
        self.point: tuple[np.ndarray, np.ndarray] | None = None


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
                    "vertices, "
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


def _check_solver_options(solver_options: Mapping[str, Any] | None) -> dict[str, Any]:
    """Options handed to ``problem.solve``; the solver itself rejects unknown names (see
    :func:`_solve`)."""
    if solver_options is None:
        return {}
    if not isinstance(solver_options, Mapping):
        raise ValueError(
            "solver_options must be a mapping of option names to values; got "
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
                    "uncontrollable (PBH test, status 'infeasible' without calling "
                    "the solver)"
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
