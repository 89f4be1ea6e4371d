"""Tests of helpers.lie: the defining identities of Lie derivatives and brackets."""

import numpy as np
import pytest
import sympy as sp

from helpers.integrators import richardson_error, rk4
from helpers.lie import jq_conditions, lie_bracket, lie_derivative

x, y = sp.symbols("x y", positive=True)
X = [x, y]
f0 = sp.Matrix([x * (1 - y), y * (x - 1)])
f1 = sp.Matrix([1, 0])


def test_bracket_identity_for_an_arbitrary_function():
    # L_[f,g] h = L_f L_g h - L_g L_f h fixes the sign convention
    h = sp.Function("h")(x, y)
    br = lie_bracket(f0, f1, X)
    lhs = lie_derivative(h, br, X)
    rhs = lie_derivative(lie_derivative(h, f1, X), f0, X) - lie_derivative(
        lie_derivative(h, f0, X), f1, X
    )
    assert sp.simplify(lhs - rhs) == 0


def test_lotka_volterra_values_and_antisymmetry():
    assert sp.simplify(lie_bracket(f0, f1, X) - sp.Matrix([y - 1, -y])) == sp.zeros(
        2, 1
    )
    assert sp.simplify(lie_bracket(f0, f1, X) + lie_bracket(f1, f0, X)) == sp.zeros(
        2, 1
    )
    V = x - sp.log(x) - 1 + y - sp.log(y) - 1
    assert lie_derivative(V, f0, X) == 0
    c = jq_conditions(V, f0, f1, X, 2)
    assert sp.simplify(c[0] - (x - 1) / x) == 0 and sp.simplify(c[1] - (1 - y) / x) == 0


def test_bad_input():
    with pytest.raises(ValueError, match="f must have 2 components"):
        lie_derivative(x, [1, 0, 0], X)
    with pytest.raises(ValueError, match="h must be a scalar"):
        lie_derivative(sp.Matrix([x, y]), [1, 0], X)
    with pytest.raises(ValueError, match="g must have 2 components"):
        lie_bracket(f0, [1], X)
    with pytest.raises(ValueError, match="n must be a positive integer"):
        jq_conditions(x, f0, f1, X, 0)


def test_richardson_error_estimates_the_true_error():
    t = np.linspace(0.0, 2.0, 41)
    fine = rk4(lambda t, x: -x, [1.0], t)
    coarse = rk4(lambda t, x: -x, [1.0], t[::2])
    est = richardson_error(fine, coarse, 4)[:, 0]
    true = np.abs(fine[::2, 0] - np.exp(-t[::2]))
    assert np.allclose(est[1:], true[1:], rtol=0.1)
    with pytest.raises(ValueError, match="coarse must have the shape of fine"):
        richardson_error(fine, coarse[:-1], 4)
    with pytest.raises(ValueError, match="order must be a positive integer"):
        richardson_error(fine, coarse, 0)
