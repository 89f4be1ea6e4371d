"""The switching logic of the scheduled controller and its playback as a gain.

* :class:`GainScheduler` -- the switching logic (the report's Stateflow chart):
  a finite state machine whose state is the active gain and whose input is the
  measured mass, with hysteresis.
* :class:`ScheduledGain` -- a :class:`helpers.quadcopter.GainSchedule`
  (``gain(t, x)``) that plays back the scheduler's modes along a time grid.

References
----------
D. Liberzon, *Switching in Systems and Control*, Birkhäuser, 2003, ch. 2 and 3
(common Lyapunov functions, dwell time).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .._validation import DimensionError, as_finite_array, check_time_grid
from ._checks import SchedulingError, _masses

__all__ = ["SCHEDULE_THRESHOLDS", "GainScheduler", "ScheduledGain"]


SCHEDULE_THRESHOLDS: tuple[float, ...] = (0.9, 0.8, 0.7)
"""Switching masses of :class:`GainScheduler` for the four gains, kg
(decreasing)."""


class GainScheduler:
    """The switching logic as a finite state machine driven by the measured mass.

    States are the gain indices ``0 .. k`` (K1 .. K_{k+1}), ordered from heavy to
    light. With thresholds ``s_0 > s_1 > ... > s_{k-1}`` and hysteresis ``h`` (kg),
    the transitions from state ``i`` on a measured mass ``m`` are::

        i -> i + 1   if i < k  and m <= s_i          (lighter: the mass fell to
                                                      the next threshold)
        i -> i - 1   if i > 0  and m >  s_{i-1} + h  (heavier: it rose clearly
                                                      above the last one)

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
        """Memoryless choice: the number of thresholds at or above m (the state
        without hysteresis)."""
        return int(sum(float(m) <= s for s in self.thresholds))

    def step(self, state: int, m: float) -> int:
        """One transition of the machine: the next state from ``state`` on the
        measured mass ``m`` (kg)."""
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
    """A gain schedule ``gain(t, x) = gains[mode(t)]`` that plays back
    precomputed modes.

    The scheduler's input is the measured mass, which does not depend on the
    state, so its modes along the time grid can be computed before the
    simulation (:meth:`GainScheduler.run`). ``mode(t)`` is the mode of the last
    sample at or before t (right-continuous), so the object is memoryless, as
    :func:`helpers.quadcopter.simulate_state_feedback` requires.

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
        :func:`helpers.quadcopter.simulate_state_feedback` reads: the integration
        restarts there, so a switch is integrated exactly."""
        return self.switch_times

    def mode(self, t: float) -> int:
        """Mode at time t (that of the last sample at or before t; the first one
        before t[0])."""
        k = int(np.searchsorted(self.t, float(t), side="right")) - 1
        return int(self.modes[max(k, 0)])

    def gain(self, t: float, x: np.ndarray) -> np.ndarray:
        """Gain at time t, shape (4, 12) or (m, 4, 12); x is not used."""
        return self.gains[self.mode(t)]
