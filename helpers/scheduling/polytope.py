"""The quadcopter's mass polytope and robust state-feedback designs over it.

* :func:`mass_polytope` -- the vertex lists ``A_i, B1_i, B2_i`` at given masses.
  ``A`` does not depend on the mass; ``B1`` and ``B2`` are affine in ``1/m``, so
  the two end points of a mass interval span exactly the set of models on it.
* :func:`robust_design` / :func:`scaled_design` -- H-infinity, H2 and
  peak-to-peak (L1) state feedback over a polytope, solved in scaled coordinates
  (:data:`DESIGN_SCALING`) and returned in physical units as a
  :class:`RobustDesign`.

Why the scaling: the quadcopter's robust LMIs are badly conditioned in physical
units (positions weighted by 10, a yaw torque tolerance of 0.05 N·m, eigenvalues
from -0.1 to -60 1/s), and Clarabel stops them at ``optimal_inaccurate``. The
diagonal change of variables ``x = T_x x_hat``, ``u = T_u u_hat`` with typical
magnitudes (the book's "LMI practice" appendix) leaves every closed-loop norm
unchanged and lets the solver finish. The certificate returned by
:mod:`helpers.lmi` is verified in the scaled coordinates; :class:`RobustDesign`
converts it back (``X = T_x X_hat T_x``, ``K = T_u K_hat T_x^{-1}``).

References
----------
S. Boyd, L. El Ghaoui, E. Feron and V. Balakrishnan, *Linear Matrix Inequalities
in System and Control Theory*, SIAM, 1994, §5.1 (quadratic stability of
polytopic systems), §7.2 and §7.5 (robust state feedback).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._validation import as_finite_array
from ..quadcopter.channels import PerformanceChannels, performance_channels
from ..quadcopter.model import QuadParams, linearize_hover
from ._checks import SchedulingError, _check_params, _masses

__all__ = [
    "MASS_RANGE",
    "SCHEDULE_INTERVALS",
    "DESIGN_SCALING",
    "DESIGN_OPTIONS",
    "mass_polytope",
    "RobustDesign",
    "scaled_design",
    "robust_design",
]


MASS_RANGE: tuple[float, float] = (0.7, 1.0)
"""Mass range of the report's chapter 6, kg: ``m_min = 0.7``, ``m_max = 1``."""

SCHEDULE_INTERVALS: tuple[tuple[float, float], ...] = (
    (0.9, 1.0),
    (0.8, 0.9),
    (0.7, 0.8),
    (0.7, 0.7),
)
"""Design intervals of the scheduled gains K1..K4 (kg, low to high), as in the
report's §6.1. K4 is a nominal design at the lightest mass (a degenerate
interval)."""

DESIGN_SCALING: tuple[tuple[float, ...], tuple[float, ...]] = (
    (0.1, 1.0, 0.1, 1.0, 0.1, 1.0, 0.2, 0.3, 0.2, 0.3, 0.2, 0.3),
    (2.0, 1.0, 1.0, 0.05),
)
"""Typical magnitudes ``(T_x, T_u)`` of the 12 states (m, m/s, rad, rad/s) and
4 inputs (N, N, N, N·m): positions 0.1 m, velocities 1 m/s, angles 0.2 rad,
angular rates 0.3 rad/s, and the input tolerances of
:func:`helpers.quadcopter.performance_channels`."""

DESIGN_OPTIONS: dict[str, dict[str, float]] = {
    "hinf": {"backoff": 0.05},
    "h2": {},
    "l1": {"lam": 0.5},
}
"""Default options per norm: H-infinity 5 % above its infimum, as in chapter 14
(the infimum is approached only as |K| grows without bound), H2 at its optimum,
peak-to-peak at the report's decay rate lambda = 0.5 1/s."""

_KINDS = ("hinf", "h2", "l1")


def mass_polytope(
    params: QuadParams, masses: object
) -> tuple[list[np.ndarray], list[np.ndarray], list[np.ndarray]]:
    """Vertex lists of the hover linearization at the given masses.

    Parameters
    ----------
    params : QuadParams
        All parameters but the mass.
    masses : array_like, shape (k,)
        Vertex masses, kg (e.g. ``(0.7, 1.0)``).

    Returns
    -------
    A, B1, B2 : lists of k arrays, shapes (12, 12), (12, 4), (12, 3)
        ``linearize_hover(dataclasses.replace(params, m=m_i))`` for each vertex,
        ready for the vertex lists of :mod:`helpers.lmi`.

    Notes
    -----
    ``A`` is the same at every vertex; ``B1`` and ``B2`` are affine in
    ``theta = 1/m``. On ``[m_lo, m_hi]``, ``B(m) = (1 - a) B(m_lo) + a B(m_hi)`` with
    ``a = (1/m_lo - 1/m) / (1/m_lo - 1/m_hi)`` in ``[0, 1]``: the two end points span
    exactly the models on the interval (not with the weight linear in m).
    """
    p = _check_params(params)
    lins = [
        linearize_hover(dataclasses.replace(p, m=m)) for m in _masses("masses", masses)
    ]
    return [L.A for L in lins], [L.B1 for L in lins], [L.B2 for L in lins]


@dataclass(frozen=True)
class RobustDesign:
    """A state-feedback gain designed over a polytope, in physical units.

    Attributes
    ----------
    kind : str
        ``"hinf"``, ``"h2"`` or ``"l1"``.
    K : ndarray, shape (4, 12)
        Gain on the deviations from hover, ``u - u_eq = K (x - x_eq)``.
    norm : float
        Certified bound on the closed-loop norm at every vertex (gamma, the H2 bound
        or zeta).
    optimum : float
        The infimum found before a back-off (H-infinity); equal to ``norm`` without
        back-off.
    X : ndarray, shape (12, 12)
        The LMI variable in physical coordinates; ``P = X^{-1}`` is the common
        Lyapunov matrix: ``(A_i + B1_i K)' P + P (A_i + B1_i K) < 0`` at every vertex.
    masses : tuple of float
        Vertex masses, kg (empty if the vertices were not given as masses).
    options : dict
        The options passed to :mod:`helpers.lmi` (backoff, bound, lam).
    synthesis : helpers.lmi.Synthesis
        The raw result, in the scaled coordinates.
    """

    kind: str
    K: np.ndarray
    norm: float
    optimum: float
    X: np.ndarray
    masses: tuple[float, ...]
    options: dict = field(default_factory=dict)
    synthesis: Any = None

    @property
    def P(self) -> np.ndarray:
        """Lyapunov matrix ``P = X^{-1}``, shape (12, 12)."""
        return np.linalg.inv(self.X)


def _vertex_list(name: str, value: object) -> list[np.ndarray]:
    if isinstance(value, (list, tuple)) and len(value) > 0 and np.ndim(value[0]) == 2:
        return [as_finite_array(f"{name}[{i}]", v) for i, v in enumerate(value)]
    return [as_finite_array(name, value)]


def scaled_design(
    kind: str,
    A: object,
    B1: object,
    B2: object,
    channels: PerformanceChannels | Sequence[PerformanceChannels],
    *,
    scaling: tuple[Sequence[float], Sequence[float]] = DESIGN_SCALING,
    lam: float | None = None,
    backoff: float | None = None,
    bound: float | None = None,
    masses: Sequence[float] = (),
) -> RobustDesign:
    """Polytopic state-feedback synthesis with :mod:`helpers.lmi`, in scaled
    coordinates.

    Parameters
    ----------
    kind : {"hinf", "h2", "l1"}
    A, B1, B2 : array_like, shapes (12, 12), (12, 4), (12, 3), or lists of vertex
    matrices
    channels : PerformanceChannels or list of them (one per vertex)
        The performance outputs (C1, D11, D12 for H-infinity; C2, D22 for H2; C3, D31,
        D32 for L1).
    scaling : (T_x, T_u), optional
        Typical magnitudes of the 12 states and 4 inputs (default
        :data:`DESIGN_SCALING`).
    lam : float, optional
        Decay rate of the peak-to-peak synthesis, 1/s (required for ``kind="l1"``).
    backoff, bound : float, optional
        As in :mod:`helpers.lmi` (design above the optimum, or at a given level).
    masses : sequence of float, optional
        Vertex masses, kg, recorded in the result.

    Returns
    -------
    RobustDesign
        K and X in physical units; the bound is the same number in both coordinates.

    Raises
    ------
    SchedulingError
        Unknown kind, a missing ``lam``, a bad scaling.
    helpers.lmi.LMIError
        The synthesis failed (solver status or verification).
    """
    from .. import lmi

    if kind not in _KINDS:
        raise SchedulingError(f"kind must be one of {_KINDS}; got {kind!r}")
    tx = as_finite_array("scaling[0]", scaling[0])
    tu = as_finite_array("scaling[1]", scaling[1])
    if tx.shape != (12,) or tu.shape != (4,) or np.any(tx <= 0) or np.any(tu <= 0):
        raise SchedulingError(
            f"scaling must be positive magnitudes of shapes (12,) and (4,); got "
            f"{tx.shape}, {tu.shape}"
        )
    if kind == "l1" and lam is None:
        raise SchedulingError("kind 'l1' needs the decay rate lam (1/s)")
    if kind != "l1" and lam is not None:
        raise SchedulingError(
            f"lam is the decay rate of the 'l1' synthesis; kind {kind!r} takes none"
        )
    As, B1s, B2s = _vertex_list("A", A), _vertex_list("B1", B1), _vertex_list("B2", B2)
    chs = (
        list(channels)
        if isinstance(channels, (list, tuple))
        and not isinstance(channels, PerformanceChannels)
        else [channels]
    )
    for c in chs:
        if not isinstance(c, PerformanceChannels):
            raise TypeError(
                f"channels must be PerformanceChannels (or a list of them); got "
                f"{type(c).__name__}"
            )
    Tx, Tu, Txi = np.diag(tx), np.diag(tu), np.diag(1.0 / tx)

    def pack(mats, f):
        out = [f(M) for M in mats]
        return out if len(out) > 1 else out[0]

    a = pack(As, lambda M: Txi @ M @ Tx)
    b1 = pack(B1s, lambda M: Txi @ M @ Tu)
    b2 = pack(B2s, lambda M: Txi @ M)
    opts = {k: v for k, v in (("backoff", backoff), ("bound", bound)) if v is not None}
    if kind == "hinf":
        res = lmi.hinf_state_feedback(
            a,
            b1,
            b2,
            pack(chs, lambda c: c.C1 @ Tx),
            pack(chs, lambda c: c.D11),
            pack(chs, lambda c: c.D12 @ Tu),
            **opts,
        )
    elif kind == "h2":
        res = lmi.h2_state_feedback(
            a,
            b1,
            b2,
            pack(chs, lambda c: c.C2 @ Tx),
            pack(chs, lambda c: c.D22 @ Tu),
            **opts,
        )
    else:
        res = lmi.l1_state_feedback(
            a,
            b1,
            b2,
            pack(chs, lambda c: c.C3 @ Tx),
            pack(chs, lambda c: c.D31),
            pack(chs, lambda c: c.D32 @ Tu),
            lam,
            **opts,
        )
        opts["lam"] = float(lam)
    K = Tu @ res.K @ Txi
    X = Tx @ res.X @ Tx
    return RobustDesign(
        kind,
        K,
        float(res.norm),
        float(res.extra.get("optimum", res.norm)),
        (X + X.T) / 2,
        tuple(float(m) for m in masses),
        opts,
        res,
    )


def robust_design(
    kind: str,
    params: QuadParams,
    masses: object,
    *,
    channels: PerformanceChannels | None = None,
    **options: float,
) -> RobustDesign:
    """Robust state feedback over the mass polytope with vertices ``masses`` (one mass:
    nominal design).

    Parameters
    ----------
    kind : {"hinf", "h2", "l1"}
    params : QuadParams
    masses : array_like, shape (k,)
        Vertex masses, kg: ``(0.7, 1.0)`` for the whole range, ``(0.8,)`` (or ``(0.8,
        0.8)``) for the
        nominal design; repeated masses are dropped.
    channels : PerformanceChannels, optional
        Default ``performance_channels(params)`` (mass-independent with its default
        tolerances).
    **options
        ``backoff``, ``bound``, ``lam``, ``scaling``; defaults :data:`DESIGN_OPTIONS`
        for the kind
        (explicit ``backoff=None`` designs at the infimum).

    Returns
    -------
    RobustDesign

    Examples
    --------
    >>> d = robust_design("h2", QuadParams(), (0.7, 1.0))   # one gain for 0.7-1 kg
    >>> d.K.shape, d.masses, d.options
    ((4, 12), (0.7, 1.0), {})
    """
    if kind not in _KINDS:
        raise SchedulingError(f"kind must be one of {_KINDS}; got {kind!r}")
    p = _check_params(params)
    ms = tuple(
        dict.fromkeys(_masses("masses", masses))
    )  # a repeated vertex adds nothing (and degrades the solve)
    A, B1, B2 = mass_polytope(p, ms)
    opts = {**DESIGN_OPTIONS[kind], **options}
    unknown = set(opts) - {"backoff", "bound", "lam", "scaling"}
    if unknown:
        raise SchedulingError(
            f"unknown options {sorted(unknown)}; use backoff, bound, lam, scaling"
        )
    ch = performance_channels(p) if channels is None else channels
    return scaled_design(kind, A, B1, B2, ch, masses=ms, **opts)
