"""Tests of helpers.phase: grid evaluation, equilibrium classification, errors."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from helpers.phase import (  # noqa: E402
    classify_equilibrium,
    plot_vector_field,
    vector_field,
)


def lin(A):
    A = np.asarray(A, float)
    return lambda t, x: x @ A.T


def test_vector_field_values_and_orientation():
    A = np.array([[1.0, 2.0], [3.0, 4.0]])
    vf = vector_field(lin(A), (-1, 1), (0, 2), n=(5, 3))
    assert vf.x1.shape == (3, 5)
    i, j = 2, 4  # x1 = 1, x2 = 2
    assert (vf.x1[i, j], vf.x2[i, j]) == (1.0, 2.0)
    assert (vf.f1[i, j], vf.f2[i, j]) == (1 + 4, 3 + 8)
    np.testing.assert_allclose(vf.speed, np.hypot(vf.f1, vf.f2))


def test_vector_field_calls_f_once_with_the_batch():
    calls = []

    def f(t, x):
        calls.append(x.shape)
        return -x

    vector_field(f, (0, 1), (0, 1), n=7)
    assert calls == [(49, 2)]


def test_singularities_become_nan():
    vf = vector_field(
        lambda t, x: np.stack([1 / x[:, 0], x[:, 1]], axis=1), (-1, 1), (-1, 1), n=3
    )
    assert np.isnan(vf.f1[1, 1]) and np.isfinite(vf.f1[0, 0])


@pytest.mark.parametrize(
    "J, kind",
    [
        ([[-1, 0], [0, -2]], "stable node"),
        ([[1, 0], [0, 2]], "unstable node"),
        ([[1, 0], [0, -2]], "saddle"),
        ([[-0.1, 1], [-1, -0.1]], "stable focus"),
        ([[0.1, 1], [-1, 0.1]], "unstable focus"),
        ([[0, 1], [-1, 0]], "center (linearization)"),
        ([[0, 1], [0, 0]], "non-hyperbolic"),
        ([[0, 0], [0, -1]], "non-hyperbolic"),
    ],
    ids=lambda v: v if isinstance(v, str) else None,
)
def test_classify_equilibrium(J, kind):
    assert classify_equilibrium(J) == kind


def test_plot_vector_field_draws(tmp_path):
    fig, ax = plt.subplots()
    for kind in ("stream", "quiver"):
        plot_vector_field(
            ax, lin([[0, 1], [-1, -0.2]]), (-2, 2), (-2, 2), kind=kind, n=9
        )
    assert ax.get_xlim() == (-2.0, 2.0)
    assert len(ax.collections) >= 2
    plt.close(fig)


def test_bad_input():
    f = lin(np.eye(2))
    with pytest.raises(ValueError, match=r"xlim must be \(low, high\) with low < high"):
        vector_field(f, (1, 0), (0, 1))
    with pytest.raises(ValueError, match="ylim must be finite"):
        vector_field(f, (0, 1), (0, np.nan))
    with pytest.raises(ValueError, match="n must be an integer >= 2"):
        vector_field(f, (0, 1), (0, 1), n=1)
    with pytest.raises(ValueError, match=r"f\(t, x\) must return shape \(4, 2\)"):
        vector_field(lambda t, x: x[:, 0], (0, 1), (0, 1), n=2)
    with pytest.raises(ValueError, match=r"J must have shape \(2, 2\)"):
        classify_equilibrium(np.eye(3))
    with pytest.raises(ValueError, match="J must be finite"):
        classify_equilibrium([[np.nan, 0], [0, 1]])
    fig, ax = plt.subplots()
    with pytest.raises(ValueError, match="kind must be 'stream' or 'quiver'"):
        plot_vector_field(ax, f, (0, 1), (0, 1), kind="arrows")
    plt.close(fig)


def test_lambdify_field_matches_the_expression_and_batches():
    import sympy as sp

    from helpers.phase import lambdify_field

    a, b = sp.symbols("a b")
    f = lambdify_field(sp.Matrix([a * (1 - b), 2]), [a, b])
    X = np.array([[1.0, 2.0], [3.0, 0.5]])
    np.testing.assert_allclose(f(0.0, X), [[-1.0, 2.0], [1.5, 2.0]])
    np.testing.assert_allclose(f(0.0, X[1]), [1.5, 2.0])
    with pytest.raises(ValueError, match="one component per symbol"):
        lambdify_field([a], [a, b])
    with pytest.raises(ValueError, match=r"x must have shape \(2,\) or \(m, 2\)"):
        f(0.0, np.zeros(3))
