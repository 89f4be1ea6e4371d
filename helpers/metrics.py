"""Time-domain metrics of a simulated signal, for any plant.

:func:`step_metrics` computes the four classic figures of merit of a sampled
step response (rise time, settling time, overshoot, steady-state error) and
returns them as a read-only mapping, :class:`StepMetrics`. :func:`trapezoid`
integrates a sampled signal and :func:`cumulative_trapezoid` gives its running
integral; :func:`time_above` measures how long it exceeds a limit between
samples (crossings located on the linear interpolant, not counted in whole
steps). Bad input raises :class:`StepMetricsError`, a
:class:`ValueError` whose message names the offending argument.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "StepMetrics",
    "StepMetricsError",
    "step_metrics",
    "trapezoid",
    "cumulative_trapezoid",
    "time_above",
]


class StepMetricsError(ValueError):
    """Invalid argument to :func:`step_metrics` (the message names it)."""


@dataclass(frozen=True, slots=True, eq=False)
class StepMetrics(Mapping[str, float]):
    """Figures of merit of a step response; also a read-only mapping.

    ``m.rise_time`` and ``m["rise_time"]`` are the same number;
    ``dict(m)`` gives a plain dictionary with the four keys below, and
    equality is that of mappings (``m == dict(m)``; nan is never equal).

    Attributes
    ----------
    rise_time : float
        Seconds from the 10 % to the 90 % crossing of the step (nan if
        90 % is never reached).
    settling_time : float
        Seconds from ``t_step`` until the response stays within the band
        around the reference (nan if it is outside at the last sample).
    overshoot : float
        Percent of the step size beyond the reference (0 if none).
    steady_state_error : float
        ``reference - y[-1]`` in percent of the step size (signed).
    """

    rise_time: float
    settling_time: float
    overshoot: float
    steady_state_error: float

    def __getitem__(self, key: str) -> float:
        if key not in _KEYS:
            raise KeyError(key)
        value: float = getattr(self, key)
        return value

    def __iter__(self) -> Iterator[str]:
        return iter(_KEYS)

    def __len__(self) -> int:
        return len(_KEYS)


_KEYS: tuple[str, ...] = tuple(f.name for f in fields(StepMetrics))


def step_metrics(
    t: ArrayLike,
    y: ArrayLike,
    reference: float,
    t_step: float = 0.0,
    *,
    band: float = 0.02,
) -> StepMetrics:
    r"""Rise time, settling time, overshoot and steady-state error of a step.

    The step starts at ``t_step`` from the value :math:`y_0 = y(t_{step})`
    (interpolated linearly when ``t_step`` falls between samples) and
    aims at ``reference``; the step size is :math:`\Delta = r - y_0`,
    which may be negative.  Only ``t_step`` and the samples after it
    count.  Between samples the response is taken as linear, so
    crossing times are interpolated linearly.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times in seconds, finite and strictly increasing, n >= 2.
    y : array_like, shape (n,)
        Response samples, finite.
    reference : float
        Final value the step aims at, finite and different from
        ``y(t_step)``.
    t_step : float, default 0.0
        Time of the step, in ``[t[0], t[-1])``.
    band : float, default 0.02
        Half-width of the settling band as a fraction of
        :math:`|\Delta|`, in (0, 1).

    Returns
    -------
    StepMetrics
        Read-only mapping with keys

        ``rise_time``
            Seconds from the first crossing of :math:`y_0 + 0.1\Delta`
            to the first crossing of :math:`y_0 + 0.9\Delta` after it;
            nan if 90 % is never reached.
        ``settling_time``
            Seconds from ``t_step`` until :math:`|y - r| \le
            \text{band}\,|\Delta|` for good: the crossing out of the last
            sample outside the band, interpolated linearly; nan if the
            last sample is outside the band.  (The time 0, "always
            inside", cannot occur: :math:`y(t_{step}) = y_0` is a whole
            step away from the reference.)
        ``overshoot``
            :math:`100 \max_t (y - r)/\Delta` in percent, 0 if the
            response never goes beyond the reference (for a negative
            step, beyond means below).
        ``steady_state_error``
            :math:`100\,(r - y_{n-1})/\Delta` in percent, signed:
            positive when the last sample falls short of the reference.

    Raises
    ------
    StepMetricsError
        (a ValueError) If ``t`` is not 1-D, has fewer than 2 points, is
        not strictly increasing or not finite; ``y`` does not have the
        shape of ``t`` or is not finite; ``reference``, ``t_step`` or
        ``band`` is not a finite real number; ``t_step`` is outside
        ``[t[0], t[-1])``; ``band`` is outside (0, 1); or the step size
        is zero.

    References
    ----------
    .. [1] K. Ogata, *Modern Control Engineering*, 5th ed., Prentice
       Hall, 2010, sec. 5-3 (transient-response specifications).
    .. [2] G. F. Franklin, J. D. Powell, A. Emami-Naeini, *Feedback
       Control of Dynamic Systems*, 8th ed., Pearson, 2019, sec. 3.4.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0.0, 10.0, 10001)
    >>> m = step_metrics(t, 1.0 - np.exp(-t), reference=1.0)
    >>> round(m["rise_time"], 4), round(m["settling_time"], 4)  # ln 9, ln 50
    (2.1972, 3.912)
    """
    t_arr = _real_array("t", t)
    if t_arr.ndim != 1 or t_arr.size < 2:
        raise StepMetricsError(
            f"t must be 1-D with at least 2 points; got shape {t_arr.shape}"
        )
    if not np.all(np.isfinite(t_arr)):
        raise StepMetricsError(
            f"t must be finite; got {_count_nonfinite(t_arr)} non-finite value(s)"
        )
    dt = np.diff(t_arr)
    if not np.all(dt > 0):
        k = int(np.flatnonzero(dt <= 0)[0])
        raise StepMetricsError(
            "t must be strictly increasing; got "
            f"t[{k}] = {t_arr[k]!r} followed by t[{k + 1}] = {t_arr[k + 1]!r}"
        )
    y_arr = _real_array("y", y)
    if y_arr.shape != t_arr.shape:
        raise StepMetricsError(
            f"y must have the shape of t, {t_arr.shape}; got shape {y_arr.shape}"
        )
    if not np.all(np.isfinite(y_arr)):
        raise StepMetricsError(
            f"y must be finite; got {_count_nonfinite(y_arr)} non-finite value(s)"
        )
    r = _finite_scalar("reference", reference)
    ts = _finite_scalar("t_step", t_step)
    if not t_arr[0] <= ts < t_arr[-1]:
        raise StepMetricsError(
            f"t_step must be in [t[0], t[-1]) = [{t_arr[0]!r}, {t_arr[-1]!r}); "
            f"got {ts!r}"
        )
    b = _finite_scalar("band", band)
    if not 0.0 < b < 1.0:
        raise StepMetricsError(f"band must be in (0, 1); got {b!r}")

    y0 = float(np.interp(ts, t_arr, y_arr))
    step = r - y0
    if step == 0.0:
        raise StepMetricsError(
            "reference must differ from y(t_step) (zero step size); "
            f"got reference = {r!r} and y(t_step) = {y0!r}"
        )

    # The response from t_step on, normalised so that it goes from 0 to 1.
    after = t_arr > ts
    tt = np.concatenate(([ts], t_arr[after]))
    e = np.concatenate(([0.0], (y_arr[after] - y0) / step))

    t10 = _first_upcrossing(tt, e, 0.1)
    t90 = _first_upcrossing(tt, e, 0.9)
    rise_time = t90 - t10  # nan if either crossing is missing

    dev = np.abs(e - 1.0)
    outside = np.flatnonzero(dev > b)  # never empty: dev[0] = 1 > b
    k = int(outside[-1])
    if k == e.size - 1:
        settling_time = math.nan
    else:
        level = 1.0 + b if e[k] > 1.0 else 1.0 - b
        settling_time = _crossing(tt, e, k, level) - ts

    overshoot = 100.0 * max(0.0, float(np.max(e)) - 1.0)
    steady_state_error = 100.0 * (1.0 - float(e[-1]))
    return StepMetrics(
        rise_time=float(rise_time),
        settling_time=float(settling_time),
        overshoot=overshoot,
        steady_state_error=steady_state_error,
    )


def _real_array(name: str, value: ArrayLike) -> NDArray[np.float64]:
    """``value`` as a float array, or a StepMetricsError naming ``name``."""
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError) as exc:  # ragged nested sequences
        raise StepMetricsError(
            f"{name} must be an array of real numbers; got {type(value).__name__}"
        ) from exc
    if arr.dtype.kind not in "iuf":
        raise StepMetricsError(
            f"{name} must be an array of real numbers; got dtype {arr.dtype}"
        )
    return arr.astype(np.float64, copy=False)


def _finite_scalar(name: str, value: Any) -> float:
    """``value`` as a finite float, or a StepMetricsError naming ``name``."""
    arr = np.asarray(value)
    if arr.ndim != 0 or arr.dtype.kind not in "iuf":
        raise StepMetricsError(f"{name} must be a finite real number; got {value!r}")
    x = float(arr)
    if not math.isfinite(x):
        raise StepMetricsError(f"{name} must be a finite real number; got {x!r}")
    return x


def _count_nonfinite(arr: NDArray[np.float64]) -> int:
    return int(np.count_nonzero(~np.isfinite(arr)))


def _first_upcrossing(
    t: NDArray[np.float64], e: NDArray[np.float64], level: float
) -> float:
    """First time the linear interpolant of ``e`` (with ``e[0] < level``)
    reaches ``level``; nan if it never does."""
    hits = np.flatnonzero(e >= level)
    if hits.size == 0:
        return math.nan
    return _crossing(t, e, int(hits[0]) - 1, level)


def _crossing(
    t: NDArray[np.float64], e: NDArray[np.float64], k: int, level: float
) -> float:
    """Time in ``[t[k], t[k+1]]`` where the linear interpolant of ``e``
    equals ``level``; ``level`` lies between ``e[k]`` and ``e[k+1]``,
    which differ."""
    frac = (level - e[k]) / (e[k + 1] - e[k])
    return float(t[k] + frac * (t[k + 1] - t[k]))


def trapezoid(y: ArrayLike, t: ArrayLike) -> float:
    """Trapezoid sum ``sum (y[k] + y[k+1]) / 2 (t[k+1] - t[k])`` of samples y(t).

    Accurate only if y is smooth on the grid; for a fast transient integrate
    the signal as an extra state of the simulation instead.

    Examples
    --------
    >>> trapezoid([0.0, 1.0, 2.0], [0.0, 1.0, 2.0])
    2.0
    """
    yy = _real_array("y", y)
    tt = _real_array("t", t)
    if yy.ndim != 1 or tt.shape != yy.shape:
        raise StepMetricsError(
            f"y and t must be 1-D of one length; got {yy.shape} and {tt.shape}"
        )
    return float(np.sum(0.5 * (yy[1:] + yy[:-1]) * np.diff(tt)))


def cumulative_trapezoid(y: ArrayLike, t: ArrayLike) -> NDArray[np.float64]:
    """Running trapezoid integral of samples y(t) along the first axis, from 0.

    ``out[0] = 0`` and ``out[k] = out[k-1] + (y[k-1] + y[k]) / 2 (t[k] - t[k-1])``:
    :func:`scipy.integrate.cumulative_trapezoid` with ``initial=0``, so
    ``out[-1]`` is :func:`trapezoid` of a 1-D signal.

    Parameters
    ----------
    y : array_like, shape (N,) or (N, ...)
        Samples; each column is integrated on its own.
    t : array_like, shape (N,)
        Increasing sample times.

    Returns
    -------
    ndarray, shape of y
        The integral from ``t[0]`` to each ``t[k]``, in the units of y times t.

    Examples
    --------
    >>> cumulative_trapezoid([0.0, 1.0, 2.0], [0.0, 1.0, 2.0])
    array([0. , 0.5, 2. ])
    >>> cumulative_trapezoid([[1.0, 0.0], [1.0, 2.0]], [0.0, 0.5])
    array([[0. , 0. ],
           [0.5, 0.5]])
    """
    yy = _real_array("y", y)
    tt = _real_array("t", t)
    if tt.ndim != 1 or yy.ndim == 0 or yy.shape[0] != tt.size:
        raise StepMetricsError(
            f"t must have shape (N,) and y (N,) or (N, ...); got {tt.shape} and "
            f"{yy.shape}"
        )
    dt = np.diff(tt).reshape((-1,) + (1,) * (yy.ndim - 1))
    steps = 0.5 * (yy[1:] + yy[:-1]) * dt
    return np.concatenate([np.zeros((1,) + yy.shape[1:]), np.cumsum(steps, axis=0)])


def time_above(t: ArrayLike, y: ArrayLike, level: ArrayLike) -> float:
    """Total time during which some channel of y exceeds its level.

    Between samples y is the linear interpolant; each crossing is located
    inside its step, and the intervals of the channels are joined (a time
    counts once when several channels exceed together).

    Parameters
    ----------
    t : array_like, shape (N,)
        Increasing sample times, s.
    y : array_like, shape (N,) or (N, k)
        Samples (e.g. ``abs(tau)``).
    level : float or array_like, shape (k,)
        Limit of each channel.

    Returns
    -------
    float
        Time in the units of t.

    Examples
    --------
    >>> time_above([0.0, 1.0, 2.0], [0.0, 2.0, 0.0], 1.0)  # from 0.5 to 1.5
    1.0
    >>> time_above([0.0, 1.0], [[2.0, 0.0], [0.0, 2.0]], [1.0, 1.0])
    1.0
    """
    tt = _real_array("t", t)
    yy = _real_array("y", y)
    if yy.ndim == 1:
        yy = yy[:, None]
    if tt.ndim != 1 or yy.ndim != 2 or yy.shape[0] != tt.size or tt.size < 2:
        raise StepMetricsError(
            f"t must have shape (N,), N >= 2, and y (N,) or (N, k); got {tt.shape}"
            f" and {np.shape(y)}"
        )
    if np.any(np.diff(tt) <= 0):
        raise StepMetricsError("t must be strictly increasing")
    lv = np.broadcast_to(_real_array("level", level), yy.shape[1:])
    e = yy - lv  # > 0: above
    total = 0.0
    for k in np.flatnonzero(np.any((e[:-1] > 0) | (e[1:] > 0), axis=1)):
        pieces = []
        for a, b in zip(e[k], e[k + 1]):
            if a > 0 and b > 0:
                pieces.append((0.0, 1.0))
            elif a > 0:
                pieces.append((0.0, a / (a - b)))
            elif b > 0:
                pieces.append((a / (a - b), 1.0))
        pieces.sort()
        covered, end = 0.0, 0.0
        for lo, hi in pieces:
            lo = max(lo, end)
            if hi > lo:
                covered += hi - lo
                end = hi
        total += covered * (tt[k + 1] - tt[k])
    return float(total)
