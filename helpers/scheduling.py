"""Gain scheduling of the quadcopter on its mass: polytope, robust designs, scheduler,
mass profiles.

The pieces shared by the LPV chapter (notebook 18) and the conclusions
(notebook 19), on top of :mod:`helpers.lmi` and the quadcopter design pieces
of :mod:`helpers.models`:

* :func:`mass_polytope` -- the vertex lists ``A_i, B1_i, B2_i`` at given masses.
  ``A`` does not depend on the mass; ``B1`` and ``B2`` are affine in ``1/m``, so the
  two end points of a mass interval span exactly the set of models on it.
* :func:`robust_design` / :func:`scaled_design` -- H-infinity, H2 and peak-to-peak
  (L1) state feedback over a polytope, solved in scaled coordinates
  (:data:`DESIGN_SCALING`) and returned in physical units as a :class:`RobustDesign`.
* :class:`GainScheduler` -- the switching logic (the report's Stateflow chart): a
  finite state machine whose state is the active gain and whose input is the
  measured mass, with hysteresis.
* :class:`ScheduledGain` -- a :class:`helpers.models.GainSchedule` (``gain(t, x)``)
  that plays back the scheduler's modes along a time grid.
* :class:`MassProfile` -- a piecewise-constant mass ``m(t)`` (payload drops), with the
  plant, the feed-forward (per batch member: measured or not) and a wind, each carrying
  the jump times as breakpoints, so that :func:`helpers.models.simulate_state_feedback`
  integrates the drops exactly.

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
in System and Control Theory*, SIAM, 1994, §5.1 (quadratic stability of polytopic
systems), §7.2 and §7.5 (robust state feedback).
D. Liberzon, *Switching in Systems and Control*, Birkhäuser, 2003, ch. 2 and 3
(common Lyapunov functions, dwell time).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ._validation import DimensionError, as_finite_array, check_time_grid
from .quadcopter.channels import PerformanceChannels, performance_channels
from .quadcopter.model import QuadParams, hover_input, linearize_hover
from .quadcopter.simulation import _StackedWind

__all__ = [
    "SchedulingError",
    "MASS_RANGE",
    "SCHEDULE_INTERVALS",
    "SCHEDULE_THRESHOLDS",
    "DESIGN_SCALING",
    "DESIGN_OPTIONS",
    "mass_polytope",
    "RobustDesign",
    "scaled_design",
    "robust_design",
    "GainScheduler",
    "ScheduledGain",
    "MassProfile",
    "PAYLOAD_PROFILE",
]


class SchedulingError(ValueError):
    """A bad argument of a scheduling helper (the message names it)."""


MASS_RANGE: tuple[float, float] = (0.7, 1.0)
"""Mass range of the report's chapter 6, kg: ``m_min = 0.7``, ``m_max = 1``."""

SCHEDULE_INTERVALS: tuple[tuple[float, float], ...] = (
    (0.9, 1.0),
    (0.8, 0.9),
    (0.7, 0.8),
    (0.7, 0.7),
)
"""Design intervals of the scheduled gains K1..K4 (kg, low to high), as in the report's
§6.1.
K4 is a nominal design at the lightest mass (a degenerate interval)."""

SCHEDULE_THRESHOLDS: tuple[float, ...] = (0.9, 0.8, 0.7)
"""Switching masses of :class:`GainScheduler` for the four gains, kg (decreasing)."""

DESIGN_SCALING: tuple[tuple[float, ...], tuple[float, ...]] = (
    (0.1, 1.0, 0.1, 1.0, 0.1, 1.0, 0.2, 0.3, 0.2, 0.3, 0.2, 0.3),
    (2.0, 1.0, 1.0, 0.05),
)
"""Typical magnitudes ``(T_x, T_u)`` of the 12 states (m, m/s, rad, rad/s) and 4 inputs
(N, N, N, N·m):
positions 0.1 m, velocities 1 m/s, angles 0.2 rad, angular rates 0.3 rad/s, and the
input tolerances of
:func:`helpers.models.performance_channels`."""

DESIGN_OPTIONS: dict[str, dict[str, float]] = {
    "hinf": {"backoff": 0.05},
    "h2": {},
    "l1": {"lam": 0.5},
}
"""Default options per norm: H-infinity 5 % above its infimum (as chapter 14) (which is
approached only as |K| grows
without bound), H2 at its optimum, peak-to-peak at the report's decay rate lambda = 0.5
1/s."""

_KINDS = ("hinf", "h2", "l1")


# ---------------------------------------------------------------------------
# polytope and robust designs
# ---------------------------------------------------------------------------


def _check_params(params: object) -> QuadParams:
    if not isinstance(params, QuadParams):
        raise TypeError(f"params must be a QuadParams; got {type(params).__name__}")
    return params


def _masses(name: str, masses: object) -> tuple[float, ...]:
    arr = np.atleast_1d(as_finite_array(name, masses))
    if arr.ndim != 1 or arr.size == 0:
        raise DimensionError(
            f"{name} must be a non-empty sequence of masses in kg; got shape "
            f"{arr.shape}"
        )
    if np.any(arr <= 0):
        raise SchedulingError(f"{name} must be positive masses in kg; got {arr}")
    return tuple(float(m) for m in arr)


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
        ``linearize_hover(dataclasses.replace(params, m=m_i))`` for each vertex, ready
        for the
        vertex lists of :mod:`helpers.lmi`.

    Notes
    -----
    ``A`` is the same at every vertex; ``B1`` and ``B2`` are affine in ``theta = 1/m``.
    On
    ``[m_lo, m_hi]``, ``B(m) = (1 - a) B(m_lo) + a B(m_hi)`` with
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
        Certified bound on the closed-loop norm at every vertex (gamma, the H2 bound or
        zeta).
    optimum : float
        The infimum found before a back-off (H-infinity); equal to ``norm`` without
        back-off.
    X : ndarray, shape (12, 12)
        The LMI variable in physical coordinates; ``P = X^{-1}`` is the common Lyapunov
        matrix:
        ``(A_i + B1_i K)' P + P (A_i + B1_i K) < 0`` at every vertex.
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
    from . import lmi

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


# ---------------------------------------------------------------------------
# the switching logic
# ---------------------------------------------------------------------------


class GainScheduler:
    """The switching logic as a finite state machine driven by the measured mass.

    States are the gain indices ``0 .. k`` (K1 .. K_{k+1}), ordered from heavy to light.
    With thresholds ``s_0 > s_1 > ... > s_{k-1}`` and hysteresis ``h`` (kg), the
    transitions from state ``i`` on a measured mass ``m`` are::

        i -> i + 1   if i < k  and m <= s_i          (lighter: the mass fell to the next
        threshold)
        i -> i - 1   if i > 0  and m >  s_{i-1} + h  (heavier: it rose clearly above the
        last one)

    applied repeatedly, so one sample can cross several thresholds. Without
    hysteresis the state is a memoryless function of m (:meth:`select`); with it,
    a noisy measurement near a threshold does not make the gain chatter. State i
    is used for masses in ``(s_i, s_{i-1} + h]``: up to h above its design interval.

    Parameters
    ----------
    thresholds : sequence of float, optional
        Decreasing switching masses, kg (default :data:`SCHEDULE_THRESHOLDS`).
    hysteresis : float, optional
        Band h >= 0, kg (default 0.005).
    """

    def __init__(
        self,
        thresholds: Sequence[float] = SCHEDULE_THRESHOLDS,
        hysteresis: float = 0.005,
    ) -> None:
        s = _masses("thresholds", thresholds)
        if np.any(np.diff(s) >= 0):
            raise SchedulingError(
                f"thresholds must be strictly decreasing masses; got {s}"
            )
        h = float(as_finite_array("hysteresis", hysteresis))
        if h < 0:
            raise SchedulingError(f"hysteresis must be >= 0 kg; got {h}")
        if len(s) > 1 and h >= min(-np.diff(s)):
            raise SchedulingError(
                f"hysteresis {h} kg must be smaller than the gap between thresholds"
            )
        self.thresholds = s
        self.hysteresis = h

    @property
    def n_modes(self) -> int:
        """Number of states (gains)."""
        return len(self.thresholds) + 1

    def select(self, m: float) -> int:
        """Memoryless choice: the number of thresholds at or above m (the state without
        hysteresis)."""
        return int(sum(float(m) <= s for s in self.thresholds))

    def step(self, state: int, m: float) -> int:
        """One transition of the machine: the next state from ``state`` on the measured
        mass ``m`` (kg)."""
        if not 0 <= int(state) < self.n_modes:
            raise SchedulingError(f"state must be in [0, {self.n_modes}); got {state}")
        i, m, s, h = int(state), float(m), self.thresholds, self.hysteresis
        while i < len(s) and m <= s[i]:
            i += 1
        while i > 0 and m > s[i - 1] + h:
            i -= 1
        return i

    def run(self, m: object, state: int | None = None) -> np.ndarray:
        """States along a sampled mass signal.

        Parameters
        ----------
        m : array_like, shape (N,)
            Measured mass at the sample times, kg.
        state : int, optional
            Initial state (default :meth:`select` of the first sample).

        Returns
        -------
        ndarray of int, shape (N,)
            The state after each sample.
        """
        ms = np.atleast_1d(as_finite_array("m", m))
        if ms.ndim != 1:
            raise DimensionError(f"m must be a 1-D signal; got shape {ms.shape}")
        q = self.select(ms[0]) if state is None else int(state)
        out = np.empty(ms.size, dtype=int)
        for k, mk in enumerate(ms):
            q = self.step(q, mk)
            out[k] = q
        return out


class ScheduledGain:
    """A gain schedule ``gain(t, x) = gains[mode(t)]`` that plays back precomputed
    modes.

    The scheduler's input is the measured mass, which does not depend on the
    state, so its modes along the time grid can be computed before the
    simulation (:meth:`GainScheduler.run`). ``mode(t)`` is the mode of the last
    sample at or before t (right-continuous), so the object is memoryless, as
    :func:`helpers.models.simulate_state_feedback` requires.

    Parameters
    ----------
    gains : array_like, shape (k, 4, 12) or (k, m, 4, 12)
        Gain of each mode; with a batch axis m, one gain per simulation (a static
        controller in a batch repeats its gain in every mode).
    t : array_like, shape (N,)
        Sample times of the modes, s.
    modes : array_like of int, shape (N,)
        Mode at each sample.
    """

    # read by the simulation: the gain is constant between breakpoints, x is unused
    _piecewise_constant = True

    def __init__(self, gains: object, t: object, modes: object) -> None:
        G = as_finite_array("gains", gains)
        if G.ndim not in (3, 4) or G.shape[-2:] != (4, 12):
            raise DimensionError(
                f"gains must have shape (k, 4, 12) or (k, m, 4, 12); got {G.shape}"
            )
        tt = check_time_grid(t)
        q = np.asarray(modes)
        if q.shape != tt.shape or not np.issubdtype(q.dtype, np.integer):
            raise DimensionError(
                f"modes must be integers of the shape of t {tt.shape}; got {q.shape}, "
                f"{q.dtype}"
            )
        if q.min() < 0 or q.max() >= G.shape[0]:
            raise SchedulingError(
                f"modes must lie in [0, {G.shape[0]}) (one gain each); got "
                f"{q.min()}..{q.max()}"
            )
        self.gains, self.t, self.modes = G, tt, q

    @property
    def switch_times(self) -> tuple[float, ...]:
        """Times where the mode changes, s (sample times: use them as breakpoints)."""
        k = np.flatnonzero(np.diff(self.modes)) + 1
        return tuple(float(v) for v in self.t[k])

    @property
    def breakpoints(self) -> tuple[float, ...]:
        """The :attr:`switch_times`, under the name
        :func:`helpers.models.simulate_state_feedback` reads:
        the integration restarts there, so a switch is integrated exactly."""
        return self.switch_times

    def mode(self, t: float) -> int:
        """Mode at time t (that of the last sample at or before t; the first one before
        t[0])."""
        k = int(np.searchsorted(self.t, float(t), side="right")) - 1
        return int(self.modes[max(k, 0)])

    def gain(self, t: float, x: np.ndarray) -> np.ndarray:
        """Gain at time t, shape (4, 12) or (m, 4, 12); x is not used."""
        return self.gains[self.mode(t)]


# ---------------------------------------------------------------------------
# mass profiles
# ---------------------------------------------------------------------------


class _ProfileWind:
    """A wind force with the profile's jump times added to its breakpoints.

    A batch of winds is evaluated by the simulation's own stacked wind (one call for all
    members when they are gust scenarios, as
    :func:`helpers.models.simulate_state_feedback`
    does with a list).
    """

    def __init__(
        self, winds: list, breakpoints: tuple[float, ...], batch: bool
    ) -> None:
        self.winds = winds
        self.batch = batch
        self.breakpoints = breakpoints
        stacked = _StackedWind(winds)
        self._stacked = stacked if batch else None
        # constant between breakpoints if every wind is (gust scenarios and None are)
        self._piecewise_constant = stacked._piecewise_constant

    def __call__(self, t: float) -> np.ndarray:
        if self._stacked is not None:
            return self._stacked(t)
        w = self.winds[0]
        return (
            np.zeros(np.shape(t) + (3,)) if w is None else np.asarray(w(t), dtype=float)
        )


class _PiecewiseConstant:
    """``t -> values[i]`` on the i-th interval between ``breakpoints``
    (right-continuous), with those breakpoints."""

    _piecewise_constant = (
        True  # read by the simulations: evaluated once between two breakpoints
    )

    def __init__(self, values: list, breakpoints: tuple[float, ...]) -> None:
        self.values = values
        self.breakpoints = tuple(breakpoints)
        self._d = np.asarray(self.breakpoints, dtype=float)

    def __call__(self, t: float) -> Any:
        return self.values[int(np.searchsorted(self._d, t, side="right"))]


@dataclass(frozen=True)
class MassProfile:
    """A piecewise-constant mass ``m(t)``: ``masses[0]`` before ``drops[0]``,
    ``masses[i]`` from ``drops[i-1]``.

    Right-continuous: at a drop time the new mass applies.

    Attributes
    ----------
    masses : tuple of float
        Successive masses, kg.
    drops : tuple of float
        Times of the changes, s (increasing; one fewer than masses).
    description : str
    """

    masses: tuple[float, ...]
    drops: tuple[float, ...]
    description: str = ""

    def __post_init__(self) -> None:
        ms = _masses("masses", self.masses)
        ds = (
            tuple(float(d) for d in np.atleast_1d(as_finite_array("drops", self.drops)))
            if len(self.drops)
            else ()
        )
        if len(ds) != len(ms) - 1:
            raise SchedulingError(
                f"drops must have one entry fewer than masses ({len(ms) - 1}); got "
                f"{len(ds)}"
            )
        if len(ds) and (ds[0] <= 0 or np.any(np.diff(ds) <= 0)):
            raise SchedulingError(
                f"drops must be positive and strictly increasing times in s; got {ds}"
            )
        object.__setattr__(self, "masses", ms)
        object.__setattr__(self, "drops", ds)

    def __call__(self, t: object) -> Any:
        """Mass at time(s) t, kg (float for a scalar t, array otherwise)."""
        tt = np.asarray(t, dtype=float)
        m = np.asarray(self.masses)[
            np.searchsorted(np.asarray(self.drops), tt, side="right")
        ]
        return float(m) if m.ndim == 0 else m

    @property
    def breakpoints(self) -> tuple[float, ...]:
        """Times where the mass jumps, s."""
        return self.drops

    def plant(self, params: QuadParams) -> Callable[[float], QuadParams]:
        """The plant along the profile: a callable ``t -> QuadParams`` (objects built
        once).

        It carries the drops as ``breakpoints``, so
        :func:`helpers.models.simulate_state_feedback`
        and :func:`helpers.models.simulate_pid` restart the integration there (exact
        jumps).
        """
        p = _check_params(params)
        return _PiecewiseConstant(
            [dataclasses.replace(p, m=m) for m in self.masses], self.drops
        )

    def feedforward(
        self, params: QuadParams, measured: object = None
    ) -> Callable[[float], np.ndarray]:
        """Hover input of the current mass, ``t -> (m(t) g, 0, 0, 0)`` (N, N, N, N·m): a
        measured-mass feed-forward.

        Like :meth:`plant`, it carries the drops as ``breakpoints``.

        Parameters
        ----------
        params : QuadParams
            All parameters but the mass.
        measured : array_like of bool, shape (m,), optional
            For a batch of m simulations: which members measure the mass. The others
            keep
            the hover input of ``params`` (a mass-blind feed-forward). Default: a single
            feed-forward that measures it.

        Returns
        -------
        callable ``t -> ndarray``, shape (4,), or (m, 4) with ``measured``
        """
        p = _check_params(params)
        table = [hover_input(dataclasses.replace(p, m=m)) for m in self.masses]
        if measured is not None:
            mask = np.asarray(measured)
            if mask.ndim != 1 or mask.dtype != bool:
                raise DimensionError(
                    f"measured must be a 1-D array of booleans (one per member); got "
                    f"{mask.dtype} "
                    f"of shape {mask.shape}"
                )
            table = [np.where(mask[:, None], u, hover_input(p)) for u in table]
        return _PiecewiseConstant(table, self.drops)

    def wind(
        self, w: object = None, extra_breakpoints: Sequence[float] = ()
    ) -> _ProfileWind:
        """A wind for :func:`helpers.models.simulate_state_feedback` whose breakpoints
        include the drops.

        Parameters
        ----------
        w : None, callable ``w(t) -> (3,)`` (e.g. a GustScenario), or a list of them
        (one per batch member)
        extra_breakpoints : sequence of float, optional
            More jump times, s (e.g. :attr:`ScheduledGain.switch_times`).

        Returns
        -------
        callable ``t -> (3,)`` or ``(m, 3)`` with a ``breakpoints`` attribute
            The integration then restarts at every jump of the wind, the mass and the
            gain.

        Notes
        -----
        :func:`helpers.models.simulate_state_feedback` evaluates the wind,
        ``plant_params``,
        ``u_eq`` and the gain schedule inside each segment between breakpoints, so with
        the
        drops among the breakpoints every stage of a step sees the mass of that step,
        and a
        drop is integrated exactly (fourth order; a stage at the drop time seeing the
        new
        mass would make it an error of order ``h``). :meth:`plant` and
        :meth:`feedforward`
        carry the drops too; this wind is needed when the feed-forward is a function of
        your own that wraps them.
        """
        batch = isinstance(w, (list, tuple))
        winds = list(w) if batch else [w]
        for i, wi in enumerate(winds):
            if wi is not None and not callable(wi):
                raise TypeError(
                    f"w[{i}] must be None or a callable w(t) (e.g. a GustScenario); "
                    f"got {type(wi).__name__}"
                )
        bps = set(self.drops) | {float(b) for b in extra_breakpoints}
        for wi in winds:
            bps |= {float(b) for b in (getattr(wi, "breakpoints", ()) or ())}
        return _ProfileWind(winds, tuple(sorted(bps)), batch)


PAYLOAD_PROFILE = MassProfile(
    masses=(1.0, 0.85, 0.75, 0.70),
    drops=(4.0, 10.0, 15.0),
    description=(
        "take-off weight 1.0 kg; a 0.15 kg parcel released at 4 s, a 0.10 kg parcel at "
        "10 s "
        "(during the Scenario 2 gust), a 0.05 kg pod at 15 s: the empty 0.70 kg drone"
    ),
)
"""The mass profile of the LPV chapter (an assumption: the report's Fig. 6.1 is not in
its text).
It visits all four scheduling states: K1 (1.0 kg), K2 (0.85), K3 (0.75), K4 (0.70)."""
