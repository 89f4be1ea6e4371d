"""The gust scenarios of the quadcopter chapters (source §4.2, errata 002-13).

:func:`gust_scenario` gives a :class:`GustScenario`: initial state, horizon
and a rectangular wind-force pulse whose jumps are declared as
``breakpoints``, so that the simulations restart the integration there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validation import as_finite_array

__all__ = [
    "PID_INITIAL_STATE",
    "SCENARIOS",
    "GustScenario",
    "gust_scenario",
]


PID_INITIAL_STATE: np.ndarray = np.array(
    [0.2, 0.0, 0.3, 0.15, 0.2, 0.0, 0.1, 0.0, -0.1, 0.0, 0.0, 0.0]
)
"""Initial state of the PID chapter (the source's 10-entry x0 read as the first 10
states, psi = psidot = 0; errata 002-12): 0.2 m ahead, 0.3 m left and moving left at
0.15 m/s, 0.2 m high, rolled 0.1 rad, pitched -0.1 rad."""
PID_INITIAL_STATE.setflags(write=False)


SCENARIOS: tuple[str, ...] = ("nominal", "scenario1", "scenario2")
"""Names accepted by :func:`gust_scenario`."""


_AXES = {"x": 0, "y": 1, "z": 2}


@dataclass(frozen=True)
class GustScenario:
    """A simulation scenario: initial state, horizon and a rectangular wind-force pulse.

    Calling the scenario gives the wind force: ``scn(t)`` is ``force`` for
    ``start <= t < start + duration`` and 0 otherwise (right-continuous),
    shape ``np.shape(t) + (3,)``, N, inertial frame. :func:`simulate_state_feedback`
    and :func:`simulate_pid` integrate piecewise between :attr:`breakpoints`,
    so the jumps are resolved exactly (no stage straddles one).

    Attributes
    ----------
    name : str
    force : ndarray, shape (3,)
        Force of the gust (w_x, w_y, w_z), N, inertial frame, on the centre of mass.
    start : float
        Start of the gust, s.
    duration : float
        Duration, s (0: no gust).
    x0 : ndarray, shape (12,)
        Initial state (absolute; the target is hover at the origin).
    t_end : float
        Simulation horizon, s.
    description : str
    """

    name: str
    force: np.ndarray
    start: float
    duration: float
    x0: np.ndarray
    t_end: float
    description: str = ""

    def __call__(self, t: object) -> np.ndarray:
        tt = np.asarray(t, dtype=float)
        on = (tt >= self.start) & (tt < self.start + self.duration)
        return on[..., None] * self.force

    @property
    def breakpoints(self) -> tuple[float, ...]:
        """Times where the force jumps, s (empty without a gust)."""
        if self.duration <= 0 or not np.any(self.force):
            return ()
        return (float(self.start), float(self.start + self.duration))

    def time_grid(self, h: float = 5e-3) -> np.ndarray:
        """Uniform grid ``0, h, ..., t_end`` (s) that contains the breakpoints.

        Raises
        ------
        ValueError
            If ``h`` is not positive, or ``t_end`` or a breakpoint is not a multiple of
            ``h``.
        """
        h = float(h)
        if not (np.isfinite(h) and h > 0):
            raise ValueError(f"h must be a positive step in s; got {h!r}")
        for name, v in (("t_end", self.t_end),) + tuple(
            ("breakpoint", b) for b in self.breakpoints
        ):
            k = v / h
            if abs(k - round(k)) > 1e-9 * max(1.0, k):
                raise ValueError(
                    f"h = {h:g} s must divide the scenario's {name} {v:g} s"
                )
        return np.linspace(0.0, self.t_end, int(round(self.t_end / h)) + 1)


def gust_scenario(
    name: str,
    *,
    axis: str = "x",
    magnitude: float | None = None,
    t_end: float | None = None,
) -> GustScenario:
    """The three scenarios of the source's §4.2, with the details it leaves out (errata
    002-13).

    =============  ======================  ==============================  =====
    name           initial state           wind force                      t_end
    =============  ======================  ==============================  =====
    ``nominal``    the PID chapter's x0    none                            20 s
    ``scenario1``  hover at the origin     0.4 N along x, 8 s <= t < 9 s   20 s
                                           (mild)
    ``scenario2``  hover at the origin     0.9 N along x, 8 s <= t < 12 s  20 s
    =============  ======================  ==============================  =====

    The PID chapter's x0 is :data:`PID_INITIAL_STATE`.

    Assumptions (the source gives magnitudes without units or axis): the gust
    is a **force** in newtons on the centre of mass, along the inertial x
    axis (the text implies x); Scenario 1 starts at 8 s, like Scenario 2,
    "after the system has reached a steady state" (it starts at hover).
    0.4 N and 0.9 N are 5 % and 11.5 % of the weight ``m g = 7.85 N``.

    Parameters
    ----------
    name : {"nominal", "scenario1", "scenario2"}
    axis : {"x", "y", "z"}, optional
        Inertial axis of the gust (default "x").
    magnitude : float, optional
        Gust force in N, replacing the scenario's (signed).
    t_end : float, optional
        Horizon in s, replacing the scenario's.

    Returns
    -------
    GustScenario

    Raises
    ------
    ValueError
        Unknown name or axis, or a non-finite magnitude or horizon.

    Examples
    --------
    >>> s2 = gust_scenario("scenario2")
    >>> s2(8.0), s2.breakpoints
    (array([0.9, 0. , 0. ]), (8.0, 12.0))
    """
    if name not in SCENARIOS:
        raise ValueError(f"name must be one of {SCENARIOS}; got {name!r}")
    if axis not in _AXES:
        raise ValueError(f"axis must be one of {tuple(_AXES)}; got {axis!r}")
    table = {
        "nominal": (
            0.0,
            0.0,
            0.0,
            PID_INITIAL_STATE,
            20.0,
            "no wind, from the PID chapter's initial condition",
        ),
        "scenario1": (
            0.4,
            8.0,
            1.0,
            np.zeros(12),
            20.0,
            "mild gust: {f:g} N along {a} for 1 s from t = 8 s, from hover",
        ),
        "scenario2": (
            0.9,
            8.0,
            4.0,
            np.zeros(12),
            20.0,
            "intense gust: {f:g} N along {a} for 4 s from t = 8 s, from hover",
        ),
    }
    f, start, dur, x0, T, text = table[name]
    if magnitude is not None:
        f = float(as_finite_array("magnitude", magnitude))
    if t_end is not None:
        T = float(as_finite_array("t_end", t_end))
        if T <= 0:
            raise ValueError(f"t_end must be positive; got {T!r}")
    force = np.zeros(3)
    force[_AXES[axis]] = f
    force.setflags(write=False)
    x0 = np.array(x0, dtype=float)
    x0.setflags(write=False)
    return GustScenario(name, force, start, dur, x0, T, text.format(f=f, a=axis))
