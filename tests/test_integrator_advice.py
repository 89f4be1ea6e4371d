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
    stability_limit,
    stable_substeps,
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


def test_stability_limit_against_the_stability_function() -> None:
    # Independent: |R(h lambda)| of RK4's polynomial 1 + z + z^2/2 + z^3/6 + z^4/24,
    # just inside the returned limit <= 1 for every mode, just outside > 1 for one.
    lam = np.array([-3.0, -1.0 + 20.0j, -1.0 - 20.0j, -50.0, 2.0, 0.0])
    h = stability_limit(lam)

    def R(z):
        return 1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24

    decaying = lam[lam.real < 0]
    assert np.all(np.abs(R(0.999 * h * decaying)) <= 1.0)
    assert np.any(np.abs(R(1.002 * h * decaying)) > 1.0)
    assert stability_limit([-10.0], "euler") == pytest.approx(0.2, rel=2e-3)
    assert stability_limit([0.5, 3j]) == np.inf  # nothing decays: no limit
    with pytest.raises(ValueError, match="method must be one of"):
        stability_limit([-1.0], "no-such-method")
    with pytest.raises(ValueError, match="finite"):
        stability_limit([np.nan])


def test_advice_for_a_batch_whose_members_have_their_own_parameters() -> None:
    # f accepts only the whole batch (one gain per member, as a batch of closed loops
    # with their own gains is simulated): the Jacobian of the member that blew up is
    # still found, and the advice names the step limit of that member.
    rates = np.array([1.0, 2000.0, 2.0])

    def f(t, x):
        if x.shape != (3, 1):
            raise ValueError("one rate per batch member")
        return -rates[:, None] * x

    with np.errstate(all="ignore"), pytest.raises(NonFiniteStateError) as err:
        rk4(f, np.ones((3, 1)), np.arange(0.0, 2.0, 0.01))
    text = str(err.value)
    assert "batch rows [1]" in text, text
    limit = float(re.search(r"only for h <= ([0-9.e+-]+)", text).group(1))
    assert limit == pytest.approx(2.785 / 2000.0, rel=2e-3), text


@pytest.mark.parametrize("rate", [50.0, 390.0, 2000.0, 1e5])
def test_stable_substeps_is_the_fewest_within_the_fraction(rate) -> None:
    lam = [-rate, -1.0 + 3.0j, -1.0 - 3.0j]
    h, frac = 0.01, 0.8
    k = stable_substeps(h, lam, fraction=frac)
    limit = 2.7853 / rate  # RK4 on the negative real axis (the pole that limits)
    assert h / k <= frac * limit * (1 + 2e-3)
    assert k == 1 or h / (k - 1) > frac * limit * (1 - 2e-3)
    assert stable_substeps(h, [0.5]) == 1  # nothing decays: nothing limits the step
    for bad in ({"fraction": 0.0}, {"fraction": 1.5}):
        with pytest.raises(ValueError, match="fraction"):
            stable_substeps(h, lam, **bad)
    with pytest.raises(ValueError, match="positive step"):
        stable_substeps(-h, lam)
