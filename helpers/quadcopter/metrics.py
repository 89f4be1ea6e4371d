"""Figures of merit of a simulated quadcopter response (:class:`ResponseMetrics`).

Position errors, tilt, control energy, torques and rotor speeds of one
:class:`helpers.quadcopter.simulation.ClosedLoopResponse`. The integrals are
trapezoid sums on the simulation grid (:func:`helpers.metrics.trapezoid`).
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass

import numpy as np

from .._validation import as_finite_array
from ..metrics import trapezoid as _trapz
from .model import _speeds_squared
from .response import ClosedLoopResponse

__all__ = [
    "RESPONSE_METRIC_UNITS",
    "ResponseMetrics",
    "response_metrics",
]


RESPONSE_METRIC_UNITS: dict[str, str] = {
    "peak_position_error": "m",
    "rms_position_error": "m",
    "peak_tilt": "rad",
    "control_energy": "N²·s",
    "peak_roll_torque": "N·m",
    "peak_pitch_torque": "N·m",
    "peak_yaw_torque": "N·m",
    "peak_rotor_speed": "rad/s",
    "min_rotor_speed_squared": "rad²/s²",
    "settling_time": "s",
    "input_rms_frequency": "Hz",
}
"""Unit of each field of :class:`ResponseMetrics`."""


@dataclass(frozen=True, eq=False)
class ResponseMetrics(Mapping[str, float]):
    """Figures of merit of one closed-loop response; also a read-only mapping
    (``dict(m)``).

    Attributes
    ----------
    peak_position_error : float
        ``max_t |p(t) - p_eq|``, m (p = (x, y, z), Euclidean norm).
    rms_position_error : float
        ``sqrt( (1/T) ∫ |p - p_eq|² dt )`` over the whole horizon T, m.
    peak_tilt : float
        Largest angle between the thrust axis z_B and the vertical,
        ``arccos(cos phi cos theta)``, rad.
    control_energy : float
        ``∫ |u - u_eq|² dt`` of the applied input, N²·s (u4 counted in N·m).
    peak_roll_torque, peak_pitch_torque, peak_yaw_torque : float
        ``max |l u2|``, ``max |l u3|``, ``max |u4|``, N·m.
    peak_rotor_speed : float
        Largest rotor speed the applied input needs, rad/s (from the inverse mixer).
    min_rotor_speed_squared : float
        Smallest squared rotor speed, rad²/s²: negative means the command is infeasible.
    settling_time : float
        Time from ``since`` until ``|p - p_eq| <= band`` for good, s; 0 if never
        outside after ``since``, nan if outside at the end.
    input_rms_frequency : float
        RMS (Rice) frequency of the input deviation, Hz:
        ``sqrt(∫|du/dt|² / ∫|u - u_eq|²) / (2 pi)``; a sinusoid of frequency f gives f.
        A number for "chattering": smooth inputs give a fraction of a hertz.
    """

    peak_position_error: float
    rms_position_error: float
    peak_tilt: float
    control_energy: float
    peak_roll_torque: float
    peak_pitch_torque: float
    peak_yaw_torque: float
    peak_rotor_speed: float
    min_rotor_speed_squared: float
    settling_time: float
    input_rms_frequency: float

    def __getitem__(self, key: str) -> float:
        if key not in RESPONSE_METRIC_UNITS:
            raise KeyError(key)
        return float(getattr(self, key))

    def __iter__(self) -> Iterator[str]:
        return iter(RESPONSE_METRIC_UNITS)

    def __len__(self) -> int:
        return len(RESPONSE_METRIC_UNITS)


def response_metrics(
    response: ClosedLoopResponse, *, band: float = 0.01, since: float | None = None
) -> ResponseMetrics:
    """Figures of merit of one response (see :class:`ResponseMetrics`).

    Parameters
    ----------
    response : ClosedLoopResponse
        A single simulation (for a batch use ``response.member(i)``).
    band : float, optional
        Settling band on the position error, m (default 0.01).
    since : float, optional
        Start of the settling-time clock, s (default ``t[0]``; e.g. the end of a gust).

    Returns
    -------
    ResponseMetrics

    Raises
    ------
    ValueError
        A batch response, a non-positive band, or ``since`` outside the horizon.
    """
    r = response
    if not isinstance(r, ClosedLoopResponse):
        raise TypeError(
            f"response must be a ClosedLoopResponse; got {type(r).__name__}"
        )
    if r.batch is not None:
        raise ValueError(f"response is a batch of {r.batch}; pass response.member(i)")
    b = float(as_finite_array("band", band))
    if not b > 0:
        raise ValueError(f"band must be positive (m); got {b!r}")
    t = r.t
    t0 = t[0] if since is None else float(as_finite_array("since", since))
    if not t[0] <= t0 < t[-1]:
        raise ValueError(
            f"since must be in [t[0], t[-1]) = [{t[0]:g}, {t[-1]:g}); got {t0!r}"
        )
    p = r.params
    e = np.linalg.norm(r.x[:, [0, 2, 4]] - r.x_eq[[0, 2, 4]], axis=1)
    du = r.u - r.u_eq
    energy = _trapz(np.sum(du**2, axis=1), t)
    ddu = np.gradient(du, t, axis=0)
    slope = _trapz(np.sum(ddu**2, axis=1), t)
    f_rms = float(np.sqrt(slope / energy) / (2 * np.pi)) if energy > 0 else 0.0
    W = _speeds_squared(r.u, p)
    after = t >= t0
    out = np.flatnonzero(after & (e > b))
    if out.size == 0:
        ts = 0.0
    elif out[-1] == t.size - 1:
        ts = float("nan")
    else:
        ts = float(t[out[-1] + 1] - t0)
    tilt = np.arccos(np.clip(np.cos(r.x[:, 6]) * np.cos(r.x[:, 8]), -1.0, 1.0))
    return ResponseMetrics(
        peak_position_error=float(e.max()),
        rms_position_error=float(np.sqrt(_trapz(e**2, t) / (t[-1] - t[0]))),
        peak_tilt=float(tilt.max()),
        control_energy=energy,
        peak_roll_torque=float(p.l * np.abs(r.u[:, 1]).max()),
        peak_pitch_torque=float(p.l * np.abs(r.u[:, 2]).max()),
        peak_yaw_torque=float(np.abs(r.u[:, 3]).max()),
        peak_rotor_speed=float(np.sqrt(max(W.max(), 0.0))),
        min_rotor_speed_squared=float(W.min()),
        settling_time=ts,
        input_rms_frequency=f_rms,
    )
