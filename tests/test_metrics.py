"""Tests of helpers.metrics: step_metrics against hand-computed responses, the
trapezoid sums against scipy.integrate.

Expected values come from the defining formulas (closed forms, or scipy
root-finding on the exact analytic response), never from running the code
under test.  The responses are sampled on fine grids; ``step_metrics``
interpolates linearly between samples, so a crossing time is off by at most
about h**2 * max|y''| / (8 |y'|) (h the grid step) and a sampled maximum by
at most max|y''| * h**2 / 8.  The tolerances below are stated next to each
test and sit well above those bounds.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid as scipy_cumulative_trapezoid
from scipy.integrate import trapezoid as scipy_trapezoid
from scipy.optimize import brentq

from helpers.metrics import (
    StepMetrics,
    StepMetricsError,
    cumulative_trapezoid,
    step_metrics,
    trapezoid,
)

KEYS = ("rise_time", "settling_time", "overshoot", "steady_state_error")


# --------------------------------------------------------------------------
# Analytic responses and their metrics.
# --------------------------------------------------------------------------


def first_order(t: np.ndarray, tau: float) -> np.ndarray:
    """Unit step response of 1/(tau s + 1): 1 - exp(-t/tau)."""
    return 1.0 - np.exp(-t / tau)


def second_order(t: np.ndarray | float, zeta: float, wn: float) -> np.ndarray:
    """Unit step response of wn^2/(s^2 + 2 zeta wn s + wn^2), 0 < zeta < 1."""
    sigma = zeta * wn
    wd = wn * math.sqrt(1.0 - zeta**2)
    return 1.0 - np.exp(-sigma * t) * (np.cos(wd * t) + sigma / wd * np.sin(wd * t))


def second_order_expected(
    zeta: float, wn: float, t_end: float, band: float = 0.02
) -> dict[str, float]:
    """Metrics of `second_order` found independently of `step_metrics`.

    Rise time: s' > 0 on (0, pi/wd), so s is increasing there and goes
    from 0 to 1 + overshoot; the 10 % and 90 % times are the unique roots
    of s(t) = 0.1 and s(t) = 0.9 on that interval (brentq).

    Settling time: the error 1 - s(t) = exp(-sigma t)/sqrt(1-zeta^2)
    * sin(wd t + phi), phi = arccos(zeta), has its extrema where s' = 0,
    at t_k = k pi/wd, with |1 - s(t_k)| = exp(-k zeta pi/sqrt(1-zeta^2)).
    With k* the last k whose extremum is outside the band, the error is
    monotone from t_k* to its next zero ((k*+1) pi - phi)/wd and never
    leaves the band afterwards, so the settling time is the unique root
    of |1 - s(t)| = band there (brentq).
    """
    s = math.sqrt(1.0 - zeta**2)
    wd = wn * s
    phi = math.acos(zeta)

    def f(t: float) -> float:
        return float(second_order(t, zeta, wn))

    t_peak = math.pi / wd
    t10 = brentq(lambda t: f(t) - 0.1, 0.0, t_peak, xtol=1e-14)
    t90 = brentq(lambda t: f(t) - 0.9, 0.0, t_peak, xtol=1e-14)

    decrement = zeta * math.pi / s  # log of the ratio of successive extrema
    k_star = math.ceil(math.log(1.0 / band) / decrement) - 1
    # Stay clear of the degenerate case of an extremum on the band edge.
    assert math.exp(-k_star * decrement) > band * 1.01
    assert math.exp(-(k_star + 1) * decrement) < band * 0.99
    t_lo = k_star * math.pi / wd
    t_hi = ((k_star + 1) * math.pi - phi) / wd
    t_settle = brentq(lambda t: abs(1.0 - f(t)) - band, t_lo, t_hi, xtol=1e-14)

    return {
        "rise_time": t90 - t10,
        "settling_time": t_settle,
        "overshoot": 100.0 * math.exp(-decrement),
        "steady_state_error": 100.0 * (1.0 - f(t_end)),
    }


def first_order_expected(tau: float, t_end: float) -> dict[str, float]:
    """10 %: tau ln(10/9), 90 %: tau ln 10, so rise time tau ln 9;
    |1 - y| = exp(-t/tau) = 0.02 at tau ln 50; y < 1: no overshoot."""
    return {
        "rise_time": tau * math.log(9.0),
        "settling_time": tau * math.log(50.0),
        "overshoot": 0.0,
        "steady_state_error": 100.0 * math.exp(-t_end / tau),
    }


# Second-order cases: (zeta, wn).  The horizon is 10/(zeta wn), the grid
# 200 001 points, so h = 5e-5/(zeta wn): for the worst case (zeta = 0.1,
# wn = 1) h = 5e-4, crossing errors ~1e-7 s, sampled peak ~3e-6 %.
SECOND_ORDER_CASES = [
    pytest.param(0.1, 1.0, id="zeta=0.1,wn=1"),
    pytest.param(0.3, 2.0, id="zeta=0.3,wn=2"),
    pytest.param(0.5, 1.0, id="zeta=0.5,wn=1"),
    pytest.param(0.7, 5.0, id="zeta=0.7,wn=5"),
]


def second_order_grid(zeta: float, wn: float) -> np.ndarray:
    return np.linspace(0.0, 10.0 / (zeta * wn), 200_001)


def assert_metrics(
    m: StepMetrics, expected: dict[str, float], *, time_tol: float, pct_tol: float
) -> None:
    for key in KEYS:
        tol = time_tol if key.endswith("_time") else pct_tol
        want = expected[key]
        if math.isnan(want):
            assert math.isnan(m[key]), f"{key}: expected nan, got {m[key]!r}"
        else:
            assert m[key] == pytest.approx(want, rel=0.0, abs=tol), key


# --------------------------------------------------------------------------
# Responses with known metrics.
# --------------------------------------------------------------------------


@pytest.mark.parametrize("tau", [0.2, 1.0, 3.0], ids=lambda v: f"tau={v}")
def test_first_order(tau: float) -> None:
    # h = 10 tau / 1e5 = 1e-4 tau; crossing error <= h^2/(8 tau) ~ 1e-9 tau.
    t = np.linspace(0.0, 10.0 * tau, 100_001)
    m = step_metrics(t, first_order(t, tau), reference=1.0)
    assert_metrics(
        m, first_order_expected(tau, t[-1]), time_tol=1e-7 * tau, pct_tol=1e-9
    )


@pytest.mark.parametrize("band", [0.01, 0.02, 0.05], ids=lambda v: f"band={v}")
def test_first_order_band(band: float) -> None:
    # exp(-t/tau) = band  =>  settling time tau ln(1/band).
    tau = 0.5
    t = np.linspace(0.0, 10.0 * tau, 100_001)
    m = step_metrics(t, first_order(t, tau), 1.0, band=band)
    assert m["settling_time"] == pytest.approx(tau * math.log(1.0 / band), abs=1e-7)


@pytest.mark.parametrize(("zeta", "wn"), SECOND_ORDER_CASES)
def test_second_order_underdamped(zeta: float, wn: float) -> None:
    t = second_order_grid(zeta, wn)
    m = step_metrics(t, second_order(t, zeta, wn), reference=1.0)
    assert_metrics(
        m, second_order_expected(zeta, wn, t[-1]), time_tol=1e-6, pct_tol=1e-5
    )


# y = y0 + (r - y0) s(t): the same normalised shape for any start and
# target, up or down ("2 -> 1" is the mirror image of "0 -> 1" about 1.5).
STEPS = [
    pytest.param(0.0, 1.0, id="up 0->1"),
    pytest.param(2.0, 1.0, id="down 2->1"),
    pytest.param(-1.0, 3.0, id="up -1->3"),
    pytest.param(5.0, -3.0, id="down 5->-3"),
]


@pytest.mark.parametrize(("y0", "ref"), STEPS)
def test_scaled_and_negative_steps_first_order(y0: float, ref: float) -> None:
    tau = 0.5
    t = np.linspace(0.0, 10.0 * tau, 100_001)
    y = y0 + (ref - y0) * first_order(t, tau)
    m = step_metrics(t, y, ref)
    assert_metrics(m, first_order_expected(tau, t[-1]), time_tol=1e-7, pct_tol=1e-9)


@pytest.mark.parametrize(("y0", "ref"), STEPS)
def test_scaled_and_negative_steps_second_order(y0: float, ref: float) -> None:
    # For a step down, the overshoot is how far y goes *below* the reference.
    zeta, wn = 0.3, 2.0
    t = second_order_grid(zeta, wn)
    y = y0 + (ref - y0) * second_order(t, zeta, wn)
    m = step_metrics(t, y, ref)
    assert_metrics(
        m, second_order_expected(zeta, wn, t[-1]), time_tol=1e-6, pct_tol=1e-5
    )


@pytest.mark.parametrize("before", ["constant", "ignored junk"])
@pytest.mark.parametrize(
    ("y0", "ref"), [pytest.param(0.0, 1.0, id="up"), pytest.param(2.0, 1.0, id="down")]
)
def test_delayed_step(before: str, y0: float, ref: float) -> None:
    """Step at t_step = 2.5 on a grid point; the response is shifted by
    t_step, so the metrics are those of the unshifted response (times are
    measured from t_step).  Samples before t_step must not count: the
    "ignored junk" case puts values there that would cross 10 %/90 % and
    overshoot if they were used."""
    zeta, wn, t_step = 0.5, 1.0, 2.5
    s_grid = second_order_grid(zeta, wn)
    t_pre = np.linspace(0.0, t_step, 1_001)[:-1]
    t = np.concatenate((t_pre, t_step + s_grid))
    if before == "constant":
        y_pre = np.full_like(t_pre, y0)
    else:
        y_pre = y0 + (ref - y0) * 3.0 * np.sin(5.0 * t_pre)
    y = np.concatenate((y_pre, y0 + (ref - y0) * second_order(s_grid, zeta, wn)))
    m = step_metrics(t, y, ref, t_step)
    assert_metrics(
        m, second_order_expected(zeta, wn, s_grid[-1]), time_tol=1e-6, pct_tol=1e-5
    )


# Piecewise-linear response, everything by hand:
#   t = 0   1   2    3   4   5
#   y = 0   0   0.5  1   1   1,   reference 1, band 2 %.
# t_step = 0.5 (between samples): y(0.5) = 0, step 1.  On [1, 2] y = (t-1)/2,
#   on [2, 3] y = 1/2 + (t-2)/2.  y = 0.1 at 1.2, y = 0.9 at 2.8 -> rise 1.6;
#   y = 0.98 at 2.96 -> settling 2.96 - 0.5 = 2.46.
# t_step = 1.5 (between samples): y(1.5) = 0.25, step 0.75.  10 %: y = 0.325
#   at 1.65; 90 %: y = 0.925 at 2.85 -> rise 1.2; band 0.015: y = 0.985 at
#   2.97 -> settling 2.97 - 1.5 = 1.47.
# t_step = 2 (a sample): y(2) = 0.5, step 0.5.  Only [2, 3] counts:
#   y = 0.55 at 2.1, y = 0.95 at 2.9 -> rise 0.8; band 0.01: y = 0.99 at
#   2.98 -> settling 0.98.
@pytest.mark.parametrize(
    ("t_step", "rise", "settle"),
    [
        pytest.param(0.5, 1.6, 2.46, id="t_step=0.5"),
        pytest.param(1.5, 1.2, 1.47, id="t_step=1.5 (y(t_step) interpolated)"),
        pytest.param(2.0, 0.8, 0.98, id="t_step=2 (on a sample)"),
    ],
)
def test_piecewise_linear_by_hand(t_step: float, rise: float, settle: float) -> None:
    t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]
    y = [0.0, 0.0, 0.5, 1.0, 1.0, 1.0]
    m = step_metrics(t, y, 1.0, t_step)
    assert m["rise_time"] == pytest.approx(rise, abs=1e-12)
    assert m["settling_time"] == pytest.approx(settle, abs=1e-12)
    assert m["overshoot"] == 0.0
    assert m["steady_state_error"] == pytest.approx(0.0, abs=1e-12)


# y = c (1 - exp(-t/tau)) aiming at reference 1, converging to c instead:
#   rise: c (1 - e) = 0.1, 0.9  =>  tau ln((c - 0.1)/(c - 0.9)), nan if c <= 0.9
#   settling: |y - 1| = 0.02 at c exp(-t/tau) = c - 0.98 (both for c < 1 and
#     c > 1)  =>  tau ln(c/(c - 0.98)) if |c - 1| < 0.02, else nan
#   steady-state error: 100 (1 - y(T)), overshoot max(0, 100 (y(T) - 1)).
@pytest.mark.parametrize("c", [0.9, 0.99, 1.01, 1.1], ids=lambda v: f"final={v}")
def test_steady_state_error(c: float) -> None:
    tau = 1.0
    t = np.linspace(0.0, 20.0 * tau, 200_001)
    y = c * first_order(t, tau)
    y_end = c * (1.0 - math.exp(-t[-1] / tau))
    expected = {
        "rise_time": tau * math.log((c - 0.1) / (c - 0.9)) if c > 0.9 else math.nan,
        "settling_time": (
            tau * math.log(c / (c - 0.98)) if abs(c - 1.0) < 0.02 else math.nan
        ),
        "overshoot": max(0.0, 100.0 * (y_end - 1.0)),
        "steady_state_error": 100.0 * (1.0 - y_end),
    }
    m = step_metrics(t, y, 1.0)
    assert_metrics(m, expected, time_tol=1e-6, pct_tol=1e-9)
    if c == 0.9:
        assert m["steady_state_error"] == pytest.approx(10.0, abs=1e-6)


# Responses still outside the 2 % band at the last sample: settling is nan.
NEVER_SETTLES: list = [
    pytest.param(lambda t: 1.0 - np.cos(2.0 * t), id="undamped oscillation"),
    pytest.param(
        lambda t: 1.0 - np.exp(0.05 * t) * np.cos(2.0 * t), id="growing oscillation"
    ),
    pytest.param(
        lambda t: first_order(t, 1.0) + 1e-3 * t**2, id="settles then drifts out"
    ),
]


@pytest.mark.parametrize("response", NEVER_SETTLES)
def test_never_settles(response: Callable[[np.ndarray], np.ndarray]) -> None:
    t = np.linspace(0.0, 20.0, 20_001)
    m = step_metrics(t, response(t), 1.0)
    assert math.isnan(m["settling_time"])


def test_undamped_oscillation_other_metrics() -> None:
    # y = 1 - cos(w t): 10 % at arccos(0.9)/w, 90 % at arccos(0.1)/w;
    # peak y = 2, i.e. 100 % overshoot.
    w = 2.0
    t = np.linspace(0.0, 20.0, 200_001)
    m = step_metrics(t, 1.0 - np.cos(w * t), 1.0)
    assert m["rise_time"] == pytest.approx(
        (math.acos(0.1) - math.acos(0.9)) / w, abs=1e-7
    )
    assert m["overshoot"] == pytest.approx(100.0, abs=1e-5)


# --------------------------------------------------------------------------
# The result type.
# --------------------------------------------------------------------------


def test_result_is_read_only_mapping() -> None:
    t = np.linspace(0.0, 5.0, 501)
    m = step_metrics(t.tolist(), first_order(t, 1.0).tolist(), 1)  # lists, int
    assert isinstance(m, StepMetrics)
    assert tuple(m) == KEYS and len(m) == 4
    assert m["rise_time"] == m.rise_time
    assert dict(m) == {k: getattr(m, k) for k in KEYS}
    with pytest.raises(KeyError):
        m["peak_time"]
    with pytest.raises(AttributeError):
        m.rise_time = 0.0  # type: ignore[misc]


def test_unknown_option_is_an_error() -> None:
    t = np.linspace(0.0, 5.0, 51)
    with pytest.raises(TypeError, match="tolerance"):
        # an unknown keyword (type checkers would flag it too)
        step_metrics(t, first_order(t, 1.0), 1.0, tolerance=0.05)  # type: ignore


# --------------------------------------------------------------------------
# Bad input.
# --------------------------------------------------------------------------

T_OK = np.linspace(0.0, 5.0, 51)
Y_OK = first_order(T_OK, 1.0)


def _with_nan(a: np.ndarray, value: float = math.nan) -> np.ndarray:
    a = a.copy()
    a[7] = value
    return a


BAD_INPUTS = [
    # t
    pytest.param(
        {"t": T_OK.reshape(51, 1), "y": Y_OK.reshape(51, 1)},
        r"^t must be 1-D.*got shape \(51, 1\)",
        id="t 2-D",
    ),
    pytest.param(
        {"t": [0.0], "y": [0.0]}, r"^t must be 1-D with at least 2", id="t one point"
    ),
    pytest.param({"t": [], "y": []}, r"^t must be 1-D with at least 2", id="t empty"),
    pytest.param({"t": 3.0, "y": 1.0}, r"^t must be 1-D", id="t scalar"),
    pytest.param(
        {"t": np.r_[T_OK[:10], T_OK[9:50]]},
        r"^t must be strictly increasing",
        id="t repeated sample",
    ),
    pytest.param(
        {"t": T_OK[::-1]}, r"^t must be strictly increasing", id="t decreasing"
    ),
    pytest.param({"t": _with_nan(T_OK)}, r"^t must be finite", id="t nan"),
    pytest.param({"t": _with_nan(T_OK, math.inf)}, r"^t must be finite", id="t inf"),
    pytest.param(
        {"t": ["a"] * 51}, r"^t must be an array of real numbers", id="t strings"
    ),
    pytest.param(
        {"t": [[0.0, 1.0], [2.0]]}, r"^t must be an array of real", id="t ragged"
    ),
    # y
    pytest.param(
        {"y": Y_OK[:-1]},
        r"^y must have the shape of t, \(51,\); got shape \(50,\)",
        id="y too short",
    ),
    pytest.param(
        {"y": Y_OK.reshape(51, 1)}, r"^y must have the shape of t", id="y 2-D"
    ),
    pytest.param({"y": 1.0}, r"^y must have the shape of t", id="y scalar"),
    pytest.param({"y": _with_nan(Y_OK)}, r"^y must be finite", id="y nan"),
    pytest.param({"y": _with_nan(Y_OK, -math.inf)}, r"^y must be finite", id="y -inf"),
    pytest.param(
        {"y": Y_OK + 1j},
        r"^y must be an array of real numbers.*complex",
        id="y complex",
    ),
    # reference
    pytest.param(
        {"reference": math.nan}, r"^reference must be a finite real", id="reference nan"
    ),
    pytest.param(
        {"reference": math.inf}, r"^reference must be a finite real", id="reference inf"
    ),
    pytest.param(
        {"reference": [1.0, 2.0]},
        r"^reference must be a finite real",
        id="reference array",
    ),
    pytest.param(
        {"reference": "1"}, r"^reference must be a finite real", id="reference str"
    ),
    pytest.param(
        {"reference": None}, r"^reference must be a finite real", id="reference None"
    ),
    pytest.param(
        {"reference": 0.0}, r"^reference must differ from y\(t_step\)", id="zero step"
    ),
    # t_step
    pytest.param(
        {"t_step": -0.1},
        r"^t_step must be in \[t\[0\], t\[-1\]\)",
        id="t_step before t[0]",
    ),
    pytest.param(
        {"t_step": 5.0},
        r"^t_step must be in \[t\[0\], t\[-1\]\).*got 5\.0",
        id="t_step == t[-1]",
    ),
    pytest.param({"t_step": 7.0}, r"^t_step must be in", id="t_step after t[-1]"),
    pytest.param(
        {"t_step": math.nan}, r"^t_step must be a finite real", id="t_step nan"
    ),
    # band
    pytest.param({"band": 0.0}, r"^band must be in \(0, 1\); got 0\.0", id="band 0"),
    pytest.param({"band": 1.0}, r"^band must be in \(0, 1\)", id="band 1"),
    pytest.param({"band": -0.02}, r"^band must be in \(0, 1\)", id="band negative"),
    pytest.param({"band": math.nan}, r"^band must be a finite real", id="band nan"),
]


@pytest.mark.parametrize(("changes", "match"), BAD_INPUTS)
def test_bad_input(changes: dict, match: str) -> None:
    kwargs = {"t": T_OK, "y": Y_OK, "reference": 1.0, "t_step": 0.0} | changes
    with pytest.raises(StepMetricsError, match=match) as info:
        step_metrics(**kwargs)
    assert isinstance(info.value, ValueError)


def test_zero_step_uses_interpolated_start() -> None:
    # y(0.5) = 1 by linear interpolation between (0, 0) and (1, 2).
    with pytest.raises(ValueError, match=r"^reference must differ.*y\(t_step\) = 1\.0"):
        step_metrics([0.0, 1.0, 2.0], [0.0, 2.0, 2.0], 1.0, t_step=0.5)


# ---------------------------------------------------------------------------
# trapezoid sums: scipy.integrate is the independent reference
# ---------------------------------------------------------------------------

_RNG = np.random.default_rng(21)
_T_UNEVEN = np.sort(np.concatenate([[0.0, 3.0], _RNG.uniform(0.0, 3.0, 40)]))


@pytest.mark.parametrize(
    "y",
    [
        np.sin(_T_UNEVEN),
        np.column_stack([np.sin(_T_UNEVEN), _T_UNEVEN**2, np.ones_like(_T_UNEVEN)]),
        _RNG.normal(size=(_T_UNEVEN.size, 2, 3)),
    ],
    ids=["1-D", "(N, 3)", "(N, 2, 3)"],
)
def test_cumulative_trapezoid_is_scipys_with_initial_zero(y: np.ndarray) -> None:
    out = cumulative_trapezoid(y, _T_UNEVEN)
    ref = scipy_cumulative_trapezoid(y, _T_UNEVEN, axis=0, initial=0)
    assert out.shape == y.shape
    assert np.all(out[0] == 0.0)
    np.testing.assert_allclose(out, ref, rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(
        out[-1], scipy_trapezoid(y, _T_UNEVEN, axis=0), rtol=1e-13, atol=1e-13
    )


def test_cumulative_trapezoid_is_exact_for_a_linear_signal() -> None:
    # the trapezoid rule integrates a + b t exactly: a t + b t^2 / 2
    out = cumulative_trapezoid(2.0 - 0.5 * _T_UNEVEN, _T_UNEVEN)
    exact = 2.0 * _T_UNEVEN - 0.25 * _T_UNEVEN**2
    np.testing.assert_allclose(out, exact, rtol=0.0, atol=1e-13)


def test_trapezoid_is_the_last_running_value_and_scipys() -> None:
    y = np.exp(-_T_UNEVEN)
    assert trapezoid(y, _T_UNEVEN) == pytest.approx(
        cumulative_trapezoid(y, _T_UNEVEN)[-1], rel=1e-14
    )
    assert trapezoid(y, _T_UNEVEN) == pytest.approx(
        scipy_trapezoid(y, _T_UNEVEN), rel=1e-14
    )


@pytest.mark.parametrize(
    ("y", "t"),
    [
        (np.zeros(3), np.zeros(4)),
        (np.float64(1.0), np.zeros(1)),
        (np.zeros(3), np.zeros((3, 1))),
    ],
    ids=["length mismatch", "scalar y", "2-D t"],
)
def test_cumulative_trapezoid_rejects_bad_shapes(y: np.ndarray, t: np.ndarray) -> None:
    with pytest.raises(StepMetricsError, match=r"^t must have shape \(N,\) and y"):
        cumulative_trapezoid(y, t)
