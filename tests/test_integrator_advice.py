"""A blow-up names its cause and what to try, and the advice is right."""

from __future__ import annotations

import re

import numpy as np
import pytest

from helpers.integrators import (
    METHODS,
    NonFiniteStateError,
    _stability_radius,
    euler,
    rk4,
)


@pytest.mark.parametrize(
    ("name", "theta", "expected"),
    [
        ("euler", np.pi, 2.0),  # |1 + z| <= 1 on the negative real axis: z >= -2
        ("rk4", np.pi, 2.7853),  # the classical RK4 real stability interval
        ("rk4", np.pi / 2, 2 * np.sqrt(2)),  # RK4 on the imaginary axis
    ],
)
def test_stability_radius(name, theta, expected) -> None:
    assert _stability_radius(METHODS[name], theta) == pytest.approx(expected, abs=2e-3)


@pytest.mark.parametrize("method", [euler, rk4], ids=["euler", "rk4"])
def test_too_large_step_is_named_and_the_suggested_step_works(method) -> None:
    A = np.array([[-2000.0, 0.0], [0.0, -1.0]])
    f = lambda t, x: x @ A.T  # noqa: E731
    # (the overflow warnings of the blow-up itself are silenced: pyproject makes a
    # RuntimeWarning from helpers an error, and the blow-up is what is tested)
    with np.errstate(all="ignore"), pytest.raises(NonFiniteStateError) as err:
        method(f, [1.0, 1.0], np.arange(0, 5, 0.01))
    assert "too large for this problem" in str(err.value), str(err.value)
    h_try = float(re.search(r"try h < ([0-9.e+-]+)", str(err.value)).group(1))
    X = method(f, [1.0, 1.0], np.arange(0, 1, h_try))
    assert np.isfinite(X).all() and abs(X[-1, 0]) < 1e-6  # stable and decaying


def test_unstable_model_is_not_blamed_on_the_step() -> None:
    f = lambda t, x: 40.0 * x  # noqa: E731 - grows like e^{40 t}
    with (
        np.errstate(all="ignore"),
        pytest.raises(NonFiniteStateError, match="dynamics there are unstable"),
    ):
        rk4(f, [1.0], np.arange(0, 30, 0.001))


def test_finite_escape_is_the_model_not_the_step() -> None:
    with (
        np.errstate(all="ignore"),
        pytest.raises(
            NonFiniteStateError, match=r"no eigenvalue limits h.*finite escape"
        ),
    ):
        rk4(lambda t, x: x**2, [1.0], np.arange(0, 2, 0.001))
