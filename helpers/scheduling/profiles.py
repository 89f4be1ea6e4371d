"""Piecewise-constant mass profiles (payload drops) and what a simulation needs
along them.

:class:`MassProfile` is a piecewise-constant mass ``m(t)``, with the plant, the
feed-forward (per batch member: measured or not) and a wind, each carrying the
jump times as breakpoints, so that
:func:`helpers.quadcopter.simulate_state_feedback` integrates the drops exactly.
:data:`PAYLOAD_PROFILE` is the profile of the LPV chapter.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validation import DimensionError, as_finite_array
from ..quadcopter.model import QuadParams, hover_input
from ..quadcopter.simulation import _StackedWind
from ._checks import SchedulingError, _check_params, _masses

__all__ = ["MassProfile", "PAYLOAD_PROFILE"]


class _ProfileWind:
    """A wind force with the profile's jump times added to its breakpoints.

    A batch of winds is evaluated by the simulation's own stacked wind (one call for
    all members when they are gust scenarios, as
    :func:`helpers.quadcopter.simulate_state_feedback` does with a list).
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

    # read by the simulations: evaluated once between two breakpoints
    _piecewise_constant = True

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
        """The plant along the profile: a callable ``t -> QuadParams`` (objects
        built once).

        It carries the drops as ``breakpoints``, so
        :func:`helpers.quadcopter.simulate_state_feedback` and
        :func:`helpers.quadcopter.simulate_pid` restart the integration there
        (exact jumps).
        """
        p = _check_params(params)
        return _PiecewiseConstant(
            [dataclasses.replace(p, m=m) for m in self.masses], self.drops
        )

    def feedforward(
        self, params: QuadParams, measured: object = None
    ) -> Callable[[float], np.ndarray]:
        """Hover input of the current mass, ``t -> (m(t) g, 0, 0, 0)``
        (N, N, N, N·m): a measured-mass feed-forward.

        Like :meth:`plant`, it carries the drops as ``breakpoints``.

        Parameters
        ----------
        params : QuadParams
            All parameters but the mass.
        measured : array_like of bool, shape (m,), optional
            For a batch of m simulations: which members measure the mass. The
            others keep the hover input of ``params`` (a mass-blind feed-forward).
            Default: a single feed-forward that measures it.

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
                    f"{mask.dtype} of shape {mask.shape}"
                )
            table = [np.where(mask[:, None], u, hover_input(p)) for u in table]
        return _PiecewiseConstant(table, self.drops)

    def wind(
        self, w: object = None, extra_breakpoints: Sequence[float] = ()
    ) -> _ProfileWind:
        """A wind for :func:`helpers.quadcopter.simulate_state_feedback` whose
        breakpoints include the drops.

        Parameters
        ----------
        w : None, callable ``w(t) -> (3,)`` (e.g. a GustScenario), or a list of them
            One per batch member.
        extra_breakpoints : sequence of float, optional
            More jump times, s (e.g. :attr:`ScheduledGain.switch_times`).

        Returns
        -------
        callable ``t -> (3,)`` or ``(m, 3)`` with a ``breakpoints`` attribute
            The integration then restarts at every jump of the wind, the mass and
            the gain.

        Notes
        -----
        :func:`helpers.quadcopter.simulate_state_feedback` evaluates the wind,
        ``plant_params``, ``u_eq`` and the gain schedule inside each segment between
        breakpoints, so with the drops among the breakpoints every stage of a step
        sees the mass of that step, and a drop is integrated exactly (fourth order; a
        stage at the drop time seeing the new mass would make it an error of order
        ``h``). :meth:`plant` and :meth:`feedforward` carry the drops too; this wind
        is needed when the feed-forward is a function of your own that wraps them.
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
        "10 s (during the Scenario 2 gust), a 0.05 kg pod at 15 s: the empty 0.70 kg "
        "drone"
    ),
)
"""The mass profile of the LPV chapter (an assumption: the report's Fig. 6.1 is not
in its text). It visits all four scheduling states: K1 (1.0 kg), K2 (0.85),
K3 (0.75), K4 (0.70)."""
