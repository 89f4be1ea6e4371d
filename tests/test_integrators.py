"""Tests of helpers.integrators: order, stability, batching, grids, errors."""

import numpy as np
import pytest
from problems import ODE_PROBLEMS, OSCILLATOR, STIFF

from helpers.integrators import (
    METHODS,
    ButcherTableau,
    ConvergenceError,
    NonFiniteStateError,
    euler,
    explicit_rk,
    implicit_euler,
    rk4,
)

SOLVERS = {
    "euler": (euler, 1),
    "rk4": (rk4, 4),
    "implicit_euler": (implicit_euler, 1),
}


def _final_error(solver, prob, n_steps):
    t = np.linspace(0.0, prob.t_end, n_steps + 1)
    X = solver(prob.f, prob.x0, t)
    return np.max(np.abs(X[-1] - prob.exact(t[-1:])[0]))


def _order(solver, prob, steps):
    h = prob.t_end / np.asarray(steps, float)
    err = np.array([_final_error(solver, prob, n) for n in steps])
    return np.polyfit(np.log(h), np.log(err), 1)[0]


@pytest.mark.parametrize("prob", ODE_PROBLEMS, ids=lambda p: p.name)
@pytest.mark.parametrize("name", list(SOLVERS), ids=str)
def test_empirical_order(name, prob):
    solver, order = SOLVERS[name]
    steps = [40, 80, 160, 320] if order == 4 else [200, 400, 800, 1600]
    p = _order(solver, prob, steps)
    assert abs(p - order) < 0.15, (
        f"{name} on {prob.name}: empirical order {p:.3f}, expected {order}"
    )


@pytest.mark.parametrize("tab", list(METHODS.values()), ids=lambda m: m.name)
def test_tableau_invariants_and_order(tab):
    assert np.isclose(tab.b.sum(), 1.0)
    assert np.allclose(tab.A.sum(axis=1), tab.c)
    steps = [40, 80, 160, 320] if tab.order >= 3 else [200, 400, 800, 1600]
    p = _order(lambda f, x0, t: explicit_rk(f, x0, t, tab), OSCILLATOR, steps)
    assert abs(p - tab.order) < 0.15, (
        f"{tab.name}: empirical order {p:.3f}, expected {tab.order}"
    )


def test_rk4_matches_one_hand_step():
    # One RK4 step for x' = t x, x(0) = 1, h = 0.1, written out from the formulas.
    h, f = 0.1, (lambda t, x: t * x)
    k1 = f(0, 1.0)
    k2 = f(h / 2, 1 + h / 2 * k1)
    k3 = f(h / 2, 1 + h / 2 * k2)
    k4 = f(h, 1 + h * k3)
    expected = 1 + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    assert rk4(f, [1.0], [0.0, h])[1, 0] == pytest.approx(expected, rel=1e-15)


def test_implicit_euler_stable_where_explicit_diverges():
    # h = 0.01 is 5x the explicit stability limit 2/1000 for the fast mode.
    t = np.linspace(0.0, STIFF.t_end, 101)
    with pytest.raises(NonFiniteStateError, match=r"step \d+"):
        with np.errstate(over="ignore", invalid="ignore"):
            euler(STIFF.f, STIFF.x0, np.linspace(0.0, 10.0, 1001))
    Xe = euler(STIFF.f, STIFF.x0, t)
    assert (
        np.abs(Xe[-1, 1]) > 1e10
    )  # the fast mode is amplified by |1 - 10| = 9 per step
    for jac in (STIFF.jac, None):
        Xi = implicit_euler(STIFF.f, STIFF.x0, t, jac=jac)
        # fast mode: (1 + 1000 h)^-k, decays monotonically; slow mode: within first-
        # order error
        assert np.all(np.diff(Xi[:, 1]) <= 0) and Xi[-1, 1] < 1e-10
        assert abs(Xi[-1, 0] - np.exp(-1.0)) < 0.01
        assert Xi[-1, 0] == pytest.approx(
            (1 / 1.01) ** 100, rel=1e-9
        )  # the scheme's own exact value


@pytest.mark.parametrize("name", list(SOLVERS), ids=str)
def test_batch_equals_individual_runs(name, rng):
    solver = SOLVERS[name][0]
    x0 = rng.normal(size=(5, 2))
    t = np.linspace(0.0, 2.0, 51)
    X = solver(OSCILLATOR.f, x0, t)
    assert X.shape == (51, 5, 2)
    assert np.array_equal(X[0], x0)
    for i in range(5):
        np.testing.assert_allclose(
            X[:, i], solver(OSCILLATOR.f, x0[i], t), rtol=1e-12, atol=1e-14
        )


def test_batch_calls_f_once_per_stage():
    calls = []

    def f(t, x):
        calls.append(x.shape)
        return -x

    rk4(f, np.ones((7, 3)), np.linspace(0, 1, 11))
    assert calls == [(7, 3)] * 40


@pytest.mark.parametrize("name", list(SOLVERS), ids=str)
def test_uneven_grid(name, rng):
    solver, order = SOLVERS[name]
    # a random uneven grid and its refinement by bisection: error drops by ~2^order
    base = np.sort(
        np.concatenate([[0.0, OSCILLATOR.t_end], rng.uniform(0, OSCILLATOR.t_end, 60)])
    )
    fine = np.sort(np.concatenate([base, (base[1:] + base[:-1]) / 2]))
    errs = []
    for grid in (base, fine):
        X = solver(OSCILLATOR.f, OSCILLATOR.x0, grid)
        assert X.shape == (grid.size, 2)
        errs.append(np.max(np.abs(X - OSCILLATOR.exact(grid))))
    assert errs[1] < errs[0] / 2 ** (order - 0.5)


def test_x0_is_first_row_and_not_aliased():
    x0 = np.array([1.0, 2.0])
    X = rk4(lambda t, x: -x, x0, [0.0, 0.5, 1.0])
    assert np.array_equal(X[0], [1.0, 2.0])
    X[0, 0] = 99.0
    assert x0[0] == 1.0


BAD_GRIDS = {
    "2-D": (np.zeros((3, 2)), r"t must be a 1-D time grid; got shape \(3, 2\)"),
    "one point": ([0.0], "at least 2 points"),
    "not increasing": ([0.0, 1.0, 1.0, 2.0], r"strictly increasing; t\[2\]"),
    "decreasing": ([1.0, 0.0], "strictly increasing"),
    "nan": ([0.0, np.nan, 1.0], r"t must be finite; t\[1\]"),
    "inf": ([0.0, 1.0, np.inf], "t must be finite"),
}


@pytest.mark.parametrize(
    "solver", [euler, rk4, implicit_euler], ids=lambda s: s.__name__
)
@pytest.mark.parametrize("case", list(BAD_GRIDS), ids=str)
def test_bad_time_grid(solver, case):
    t, msg = BAD_GRIDS[case]
    with pytest.raises(ValueError, match=msg):
        solver(lambda t, x: -x, [1.0], t)


@pytest.mark.parametrize(
    "solver", [euler, rk4, implicit_euler], ids=lambda s: s.__name__
)
def test_bad_x0(solver):
    t = [0.0, 1.0]
    with pytest.raises(ValueError, match="x0 must be finite"):
        solver(lambda t, x: -x, [1.0, np.nan], t)
    with pytest.raises(
        ValueError, match=r"x0 must have shape \(n,\) or a batch \(m, n\)"
    ):
        solver(lambda t, x: -x, np.ones((2, 2, 2)), t)
    with pytest.raises(ValueError, match=r"x0 must have shape"):
        solver(lambda t, x: -x, 1.0, t)
    with pytest.raises(ValueError, match="x0 must be a numeric array"):
        solver(lambda t, x: -x, ["a", "b"], t)


@pytest.mark.parametrize(
    "solver", [euler, rk4, implicit_euler], ids=lambda s: s.__name__
)
def test_f_wrong_shape(solver):
    with pytest.raises(
        ValueError,
        match=r"f\(t, x\) must return an array with the shape of x \(2,\); got \(3,\)",
    ):
        solver(lambda t, x: np.zeros(3), [1.0, 2.0], [0.0, 1.0])
    # a right-hand side that drops the batch dimension
    with pytest.raises(ValueError, match=r"shape of x \(4, 2\); got \(2,\)"):
        solver(lambda t, x: np.array([x[0, 1], -x[0, 0]]), np.ones((4, 2)), [0.0, 1.0])


def test_blow_up_names_the_step():
    # x' = x^2, x(0) = 1 blows up at t = 1.
    t = np.linspace(0.0, 2.0, 201)
    with np.errstate(over="ignore", invalid="ignore"):
        for solver in (euler, rk4):
            with pytest.raises(
                NonFiniteStateError, match=r"non-finite at step \d+ \(t = "
            ):
                solver(lambda t, x: x**2, [1.0], t)


def test_f_returning_nan_is_caught():
    with pytest.raises(NonFiniteStateError, match=r"step 1 "):
        rk4(lambda t, x: np.full_like(x, np.nan), [1.0], [0.0, 0.1, 0.2])


def test_batch_blow_up_names_the_rows():
    x0 = np.array([[0.5], [1.0], [2.0]])
    with np.errstate(over="ignore", invalid="ignore"):
        with pytest.raises(
            NonFiniteStateError, match=r"batch rows \[1, 2\]|batch rows \[2\]"
        ):
            rk4(lambda t, x: x**2, x0, np.linspace(0, 1.2, 400))


def test_unknown_method_and_bad_tableau():
    with pytest.raises(ValueError, match="method must be one of"):
        explicit_rk(lambda t, x: -x, [1.0], [0, 1], "rk5")
    with pytest.raises(ValueError, match="strictly lower triangular"):
        ButcherTableau("bad", [[1.0]], [1.0], [1.0], 1)


def test_implicit_euler_jacobian_shape_checked():
    with pytest.raises(ValueError, match=r"jac\(t, x\) must return shape \(2, 2\)"):
        implicit_euler(lambda t, x: -x, [1.0, 1.0], [0, 1], jac=lambda t, x: np.eye(3))


def test_implicit_euler_options_checked():
    f, t = (lambda t, x: -x), [0.0, 1.0]
    with pytest.raises(ValueError, match="predictor must be"):
        implicit_euler(f, [1.0], t, predictor="rk4")
    with pytest.raises(ValueError, match="rtol must be"):
        implicit_euler(f, [1.0], t, rtol=-1.0)
    with pytest.raises(ValueError, match="max_iter must be"):
        implicit_euler(f, [1.0], t, max_iter=0)


def test_implicit_euler_newton_failure_is_reported():
    # x' = -x^3 with a huge step: Newton from x0 oscillates without converging in 2
    # iterations.
    with pytest.raises(
        ConvergenceError, match=r"did not converge in 2 iterations at step 1"
    ):
        implicit_euler(lambda t, x: -(x**3), [10.0], [0.0, 100.0], max_iter=2)


def test_implicit_euler_cube_root_branch_depends_on_guess():
    # x' = cbrt(x), x(0) = 0: the implicit step x1 = h cbrt(x1) has roots 0 and
    # +-h^(3/2).
    # From x0 = 0 Newton's residual is already 0: the scheme stays on the zero branch.
    h = 0.1
    t = np.arange(0.0, 1.0 + h / 2, h)
    X = implicit_euler(lambda t, x: np.cbrt(x), [0.0], t)
    assert np.all(X == 0.0)
    # From a tiny start Newton leaves the zero branch, but d/dx cbrt is huge near 0 and
    # the
    # first Newton step overshoots: which non-trivial root it lands on is the solver's
    # choice.
    for x0, sign in ((1e-6, None), (0.05, 1.0), (-0.05, -1.0)):
        X = implicit_euler(lambda t, x: np.cbrt(x), [x0], t)
        res = X[1:, 0] - X[:-1, 0] - h * np.cbrt(X[1:, 0])
        assert np.max(np.abs(res)) < 1e-12  # every step solves the implicit equation
        assert abs(X[-1, 0]) > 0.5  # a non-trivial branch, not the zero solution
        if sign is not None:
            assert np.sign(X[-1, 0]) == sign


def test_deterministic():
    t = np.linspace(0, 1, 21)
    a = implicit_euler(lambda t, x: np.sin(x) - x**3, [[0.3, 0.2], [1.0, -1.0]], t)
    b = implicit_euler(lambda t, x: np.sin(x) - x**3, [[0.3, 0.2], [1.0, -1.0]], t)
    assert np.array_equal(a, b)


def test_substeps_return_the_finer_solution_on_the_output_grid():
    # integrate_piecewise(substeps=k): k RK4 steps per output interval. Against the
    # exact solution (expm): the error at the output points falls like k^-4, and the
    # values are those of rk4 on the refined grid, at the output points.
    from helpers.integrators import stability_limit
    from helpers.simulation import integrate_piecewise, refine

    prob = OSCILLATOR
    t = np.linspace(0.0, prob.t_end, 11)  # h = 0.3 s
    ref = prob.exact(t)

    def make_f(clock):
        return prob.f

    errs = [
        np.abs(integrate_piecewise(make_f, prob.x0, t, {}, substeps=k) - ref).max()
        for k in (1, 4)
    ]
    assert 100 < errs[0] / errs[1] < 400, errs  # 4^4 = 256
    X4 = integrate_piecewise(make_f, prob.x0, t, {}, substeps=4)
    assert np.array_equal(X4, rk4(prob.f, prob.x0, refine(t, 4))[::4])
    # a mode faster than the output grid: blows up at substeps 1, not with the
    # substeps that bring the step within stability_limit
    A = np.array([[-1000.0, 0.0], [0.0, -1.0]])
    t = np.linspace(0.0, 2.0, 201)  # h = 0.01 s, h * 1000 = 10 > 2.785
    with np.errstate(all="ignore"), pytest.raises(NonFiniteStateError):
        integrate_piecewise(lambda c: lambda tt, x: A @ x, np.ones(2), t, {})
    k = int(np.ceil(0.01 / stability_limit(np.diag(A))))
    X = integrate_piecewise(lambda c: lambda tt, x: A @ x, np.ones(2), t, {}, k)
    assert k == 4 and abs(X[-1, 1] - np.exp(-2.0)) < 1e-6 and abs(X[-1, 0]) < 1e-6
    for bad in (0, 1.5, True):
        with pytest.raises(ValueError, match="substeps"):
            integrate_piecewise(make_f, prob.x0, t, {}, substeps=bad)
