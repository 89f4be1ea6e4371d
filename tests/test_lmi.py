"""Tests of helpers.lmi against Riccati optima and norms recomputed without cvxpy."""

import re

import numpy as np
import pytest
import scipy.linalg as sla
from problems import (
    h2_norm,
    h2_optimum,
    hamiltonian_has_axis_eig,
    hinf_optimum,
    hinf_sweep,
    make_plants,
)

from helpers.lmi import (
    InfeasibleError,
    h2_state_feedback,
    hinf_state_feedback,
    l1_state_feedback,
    lyapunov_stability,
)

PLANTS = make_plants()
IDS = [p.name for p in PLANTS]


def _d11(p):
    return np.zeros((p.C.shape[0], p.B2.shape[1]))


def _hurwitz(M):
    return np.linalg.eigvals(M).real.max() < 0


@pytest.mark.parametrize("p", PLANTS, ids=IDS)
def test_h2_matches_riccati_and_lyapunov(p):
    res = h2_state_feedback(p.A, p.B1, p.B2, p.C, p.D)
    opt, K_are = h2_optimum(p)
    assert res.norm == pytest.approx(opt, rel=1e-3)
    assert res.norm >= opt * (1 - 1e-9)  # a bound can't beat the optimum
    Acl = p.A + p.B1 @ res.K
    assert _hurwitz(Acl)
    true = h2_norm(Acl, p.B2, p.C + p.D @ res.K)  # Lyapunov equation, no cvxpy
    assert true <= res.norm * (1 + 1e-9)
    assert true == pytest.approx(opt, rel=1e-3)
    np.testing.assert_allclose(res.K, K_are, rtol=1e-2, atol=1e-2 * np.abs(K_are).max())


@pytest.mark.parametrize("p", PLANTS, ids=IDS)
def test_hinf_matches_riccati_bisection(p):
    res = hinf_state_feedback(p.A, p.B1, p.B2, p.C, _d11(p), p.D)
    opt = hinf_optimum(p)
    assert res.norm == pytest.approx(opt, rel=1e-3)
    assert res.norm >= opt * (1 - 1e-6)


@pytest.mark.parametrize("p", PLANTS, ids=IDS)
def test_hinf_backoff_gain_meets_bound_independently(p):
    res = hinf_state_feedback(p.A, p.B1, p.B2, p.C, _d11(p), p.D, backoff=0.05)
    opt = hinf_optimum(p)
    assert res.norm <= 1.05 * opt * (1 + 1e-6)
    Acl, Ccl = p.A + p.B1 @ res.K, p.C + p.D @ res.K
    assert _hurwitz(Acl)
    # Hamiltonian test: no imaginary-axis eigenvalue at the bound <=> ||T||_inf < bound
    assert not hamiltonian_has_axis_eig(Acl, p.B2, Ccl, _d11(p), res.norm * (1 + 1e-6))
    # ... and the bound is not vacuous: the frequency sweep comes close to it
    assert hinf_sweep(Acl, p.B2, Ccl, _d11(p)) >= 0.9 * res.norm


def test_near_optimal_gain_blows_up_and_backoff_tames_it():
    # Double integrator: the H-inf infimum (gamma = 1) is approached only with unbounded
    # gains.
    p = PLANTS[0]
    opt = hinf_state_feedback(p.A, p.B1, p.B2, p.C, _d11(p), p.D)
    soft = hinf_state_feedback(p.A, p.B1, p.B2, p.C, _d11(p), p.D, backoff=0.05)
    assert np.linalg.norm(opt.K, 2) > 1e3
    assert np.linalg.norm(soft.K, 2) < 50
    assert np.abs(np.linalg.eigvals(p.A + p.B1 @ opt.K)).max() > 1e3  # a pole far out
    assert soft.norm <= 1.05 * opt.norm * (1 + 1e-6)


def test_design_at_a_chosen_bound():
    p = PLANTS[1]
    opt = hinf_optimum(p)
    res = hinf_state_feedback(p.A, p.B1, p.B2, p.C, _d11(p), p.D, bound=1.5 * opt)
    assert res.norm <= 1.5 * opt * (1 + 1e-7)
    Acl = p.A + p.B1 @ res.K
    assert not hamiltonian_has_axis_eig(
        Acl, p.B2, p.C + p.D @ res.K, _d11(p), 1.5 * opt * (1 + 1e-6)
    )
    with pytest.raises(InfeasibleError, match="infeasible") as info:
        hinf_state_feedback(p.A, p.B1, p.B2, p.C, _d11(p), p.D, bound=0.9 * opt)
    # in the reader's terms: the bound asked for, and the optimum it is below
    msg = str(info.value)
    if (
        "below the optimum" in msg
    ):  # (a solver that reports infeasibility itself says so)
        asked, reach = map(
            float, re.findall(r"bound ([0-9.]+) is below the optimum ([0-9.]+)", msg)[0]
        )
        assert asked == pytest.approx(0.9 * opt, rel=1e-5) and reach == pytest.approx(
            opt, rel=1e-4
        )
    h2opt, _ = h2_optimum(p)
    r2 = h2_state_feedback(p.A, p.B1, p.B2, p.C, p.D, bound=1.2 * h2opt)
    assert h2_norm(p.A + p.B1 @ r2.K, p.B2, p.C + p.D @ r2.K) <= 1.2 * h2opt * (
        1 + 1e-7
    )


def _impulse_l1(Acl, B, C, T=40.0, N=40001):
    """Per-output L1 norms of the impulse response C e^{A t} B (single input),
    trapezoid rule."""
    t = np.linspace(0.0, T, N)
    E = sla.expm(Acl * (t[1] - t[0]))
    x = B[:, 0].copy()
    h = np.empty((N, C.shape[0]))
    for k in range(N):
        h[k] = C @ x
        x = E @ x
    assert np.abs(h[-1]).max() < 1e-8 * np.abs(h).max()  # the tail is negligible
    return np.trapezoid(np.abs(h), t, axis=0)


@pytest.mark.parametrize("lam", [0.2, 1.0], ids=["lam0.2", "lam1"])
@pytest.mark.parametrize("p", PLANTS[:2], ids=IDS[:2])
def test_l1_bound_holds_for_worst_case_inputs(p, lam):
    res = l1_state_feedback(p.A, p.B1, p.B2, p.C, _d11(p), p.D, lam)
    Acl, Ccl = p.A + p.B1 @ res.K, p.C + p.D @ res.K
    assert _hurwitz(Acl)
    # With one disturbance, sup |z_i| for |w| <= 1 equals the L1 norm of the impulse
    # response h_i
    # (input w = sign h_i(T - t)); the Euclidean peak of z is at least that.
    l1 = _impulse_l1(Acl, p.B2, Ccl)
    assert l1.max() <= res.norm
    assert res.extra["mu"] > 0 and res.extra["lam"] == lam


def test_l1_rejects_bad_lambda():
    p = PLANTS[0]
    for lam in (-0.5, 0.0, np.nan, np.inf):
        with pytest.raises(ValueError, match="lam must be a positive finite number"):
            l1_state_feedback(p.A, p.B1, p.B2, p.C, _d11(p), p.D, lam)
    with pytest.raises(ValueError, match="lam must be a positive number"):
        l1_state_feedback(p.A, p.B1, p.B2, p.C, _d11(p), p.D, "fast")


def _mass_vertices(masses):
    A = np.array([[0.0, 1.0], [0.0, -0.1]])
    B = [np.array([[0.0], [1.0 / m]]) for m in masses]
    return A, B


def test_polytopic_design_stabilizes_and_bounds_every_vertex_and_the_segment():
    A, B = _mass_vertices([0.7, 1.0])
    C = np.array([[1.0, 0.0], [0.0, 0.0]])
    D = np.array([[0.0], [0.5]])
    D11 = np.zeros((2, 1))
    rob = hinf_state_feedback(A, B, B, C, D11, D, backoff=0.02)
    assert len(rob.closed_loop_poles) == 2
    for m in np.linspace(
        0.7, 1.0, 7
    ):  # vertices and inside: the polytope is exact in 1/m
        Bm = np.array([[0.0], [1.0 / m]])
        Acl = A + Bm @ rob.K
        assert _hurwitz(Acl)
        assert not hamiltonian_has_axis_eig(
            Acl, Bm, C + D @ rob.K, D11, rob.norm * (1 + 1e-6)
        )
    # the price of robustness: the common bound is at least each vertex's own optimum
    for Bv in B:
        nominal = hinf_state_feedback(A, Bv, Bv, C, D11, D)
        assert rob.norm >= nominal.norm * (1 - 1e-6)
    r2 = h2_state_feedback(A, B, B, C, D)
    r1 = l1_state_feedback(A, B, B, C, D11, D, 0.5)
    for Bv in B:
        assert h2_norm(A + Bv @ r2.K, Bv, C + D @ r2.K) <= r2.norm * (1 + 1e-9)
        assert _hurwitz(A + Bv @ r1.K)


UNSTAB = dict(A=np.diag([1.0, -1.0]), B1=np.array([[0.0], [1.0]]), B2=np.eye(2))


@pytest.mark.parametrize("kind", ["hinf", "h2", "l1"])
def test_unstabilizable_plant_raises(kind):
    A, B1, B2 = UNSTAB["A"], UNSTAB["B1"], UNSTAB["B2"]
    C, D = np.vstack([np.eye(2), np.zeros((1, 2))]), np.array([[0.0], [0.0], [1.0]])
    with pytest.raises(InfeasibleError, match=r"status .infeasible"):
        if kind == "hinf":
            hinf_state_feedback(A, B1, B2, C, np.zeros((3, 2)), D)
        elif kind == "h2":
            h2_state_feedback(A, B1, B2, C, D)
        else:
            l1_state_feedback(A, B1, B2, C, np.zeros((3, 2)), D, 0.5)


def test_lyapunov_certificate(rng):
    A = rng.normal(size=(6, 6))
    A -= (np.linalg.eigvals(A).real.max() + 0.5) * np.eye(6)  # Hurwitz with margin 0.5
    cert = lyapunov_stability(A)
    assert cert.stable and bool(cert)
    assert np.linalg.eigvalsh(cert.P).min() > 0
    assert np.linalg.eigvalsh(A.T @ cert.P + cert.P @ A).max() < 0


def test_lyapunov_no_certificate_for_axis_or_unstable_eigenvalues():
    for A in (
        np.array([[0.0, 1.0], [0.0, 0.0]]),
        np.diag([-1.0, 0.2]),
        np.array([[0.0, 1.0], [-1.0, 0.0]]),
    ):
        cert = lyapunov_stability(A)
        assert not cert.stable and cert.P is None
        assert "no P exists" in cert.reason


def test_common_lyapunov_function_for_switched_systems():
    # Each matrix is Hurwitz (eigenvalues -0.1 +- i), but their average has eigenvalue
    # +0.65:
    # a common quadratic Lyapunov function would make every convex combination stable,
    # so none exists.
    A1 = np.array([[-0.1, 2.0], [-0.5, -0.1]])
    A2 = np.array([[-0.1, -0.5], [2.0, -0.1]])
    assert _hurwitz(A1) and _hurwitz(A2) and not _hurwitz((A1 + A2) / 2)
    assert lyapunov_stability(A1).stable and lyapunov_stability(A2).stable
    assert not lyapunov_stability([A1, A2]).stable
    # two matrices sharing P = I (both with negative definite symmetric part) do have
    # one
    B1, B2 = np.array([[-1.0, 1.0], [-1.0, -1.0]]), np.array([[-2.0, 0.0], [0.5, -1.0]])
    cert = lyapunov_stability([B1, B2])
    assert cert.stable
    for M in (B1, B2):
        assert np.linalg.eigvalsh(M.T @ cert.P + cert.P @ M).max() < 0


def test_deterministic():
    p = PLANTS[2]
    a = h2_state_feedback(p.A, p.B1, p.B2, p.C, p.D)
    b = h2_state_feedback(p.A, p.B1, p.B2, p.C, p.D)
    assert np.array_equal(a.K, b.K) and a.norm == b.norm


# --------------------------------------------------------------------------- bad input
P0 = PLANTS[1]  # n = 3, nu = 2, nw = 1, nz = 5
GOOD = dict(A=P0.A, B1=P0.B1, B2=P0.B2, C1=P0.C, D11=np.zeros((5, 1)), D12=P0.D)

BAD = {
    "A not square": (dict(A=np.ones((3, 2))), r"A must be square; got \(3, 2\)"),
    "A 1-D": (dict(A=np.ones(3)), r"A must be a 2-D matrix"),
    "B1 rows": (
        dict(B1=np.ones((4, 2))),
        r"B1 must have shape \(3, nu\) \(n = 3 from A\); got \(4, 2\)",
    ),
    "C1 columns": (dict(C1=np.ones((5, 4))), r"C1 must have shape .*got \(5, 4\)"),
    "D12 cols": (dict(D12=np.ones((5, 3))), r"D12 must have shape \(5, 2\)"),
    "D11 rows": (dict(D11=np.ones((4, 1))), r"D11 must have shape"),
    "NaN in A": (dict(A=np.where(np.eye(3) > 0, np.nan, 0.0)), r"A must be finite"),
    "inf in B2": (dict(B2=np.array([[np.inf], [0.0], [0.0]])), r"B2 must be finite"),
    "NaN in a vertex": (
        dict(B1=[P0.B1, np.full((3, 2), np.nan)]),
        r"B1\[1\] must be finite",
    ),
    "vertex lengths": (
        dict(A=[P0.A, P0.A], B1=[P0.B1, P0.B1, P0.B1]),
        r"vertex lists must have one length; B1 has 3",
    ),
    "vertex shape": (dict(A=[P0.A, np.eye(2)]), r"A\[1\] must have shape \(3, 3\)"),
    "empty list": (dict(B1=[]), r"B1 is an empty vertex list"),
    "strings": (dict(A="abc"), r"A must be a numeric array"),
}


@pytest.mark.parametrize("case", list(BAD), ids=str)
def test_bad_matrices(case):
    change, msg = BAD[case]
    with pytest.raises(ValueError, match=msg):
        hinf_state_feedback(**{**GOOD, **change})


def test_bad_matrices_h2_and_l1_name_their_own_arguments():
    with pytest.raises(ValueError, match=r"C2 must have shape"):
        h2_state_feedback(P0.A, P0.B1, P0.B2, np.ones((5, 4)), P0.D)
    with pytest.raises(ValueError, match=r"D22 must have shape \(5, 2\)"):
        h2_state_feedback(P0.A, P0.B1, P0.B2, P0.C, np.ones((5, 1)))
    with pytest.raises(ValueError, match=r"D31 must have shape \(5, 1\)"):
        l1_state_feedback(P0.A, P0.B1, P0.B2, P0.C, np.ones((5, 2)), P0.D, 0.5)
    with pytest.raises(ValueError, match=r"A must be square"):
        lyapunov_stability(np.ones((2, 3)))
    with pytest.raises(ValueError, match=r"A\[1\] must be finite"):
        lyapunov_stability([np.eye(2), np.full((2, 2), np.inf)])


@pytest.mark.parametrize(
    "opts, msg",
    [
        (dict(solver="mosek"), "solver must be one of"),
        (dict(margin=-1.0), "margin must be a positive"),
        (dict(margin=np.nan), "margin must be a positive"),
        (dict(bound=1.0, backoff=0.1), "give bound or backoff, not both"),
        (dict(bound=-1.0), "bound must be a positive"),
        (dict(backoff=0.0), "backoff must be a positive"),
    ],
    ids=["solver", "margin<0", "margin-nan", "both", "bound<0", "backoff=0"],
)
def test_bad_options(opts, msg):
    with pytest.raises(ValueError, match=msg):
        hinf_state_feedback(**GOOD, **opts)


# --------------------------------------------------------------------------- mixed and
# regions
from helpers.lmi import (  # noqa: E402
    hinf_region_state_feedback,
    mixed_hinf_h2_state_feedback,
    region_cone,
    region_contains,
    region_decay,
    region_disk,
)


def test_region_membership_by_geometry():
    z = np.array([-1 + 0.5j, -1 + 2j, -0.3, -5.0, -25.0, 0.1 + 0j])
    assert region_contains(region_decay(0.5), z).tolist() == list(z.real < -0.5)
    assert region_contains(region_disk(20.0), z).tolist() == list(np.abs(z) < 20)
    assert region_contains(region_disk(2.0, q=3.0), z).tolist() == list(
        np.abs(z + 3) < 2
    )
    assert region_contains(region_cone(np.pi / 4), z).tolist() == list(
        np.abs(z.imag) < -z.real
    )


def test_hinf_with_regions_places_every_pole_and_pays_for_it():
    p = PLANTS[1]
    free = hinf_state_feedback(p.A, p.B1, p.B2, p.C, _d11(p), p.D)
    regions = [region_decay(0.5), region_disk(20.0), region_cone(np.pi / 4)]
    res = hinf_region_state_feedback(
        p.A, p.B1, p.B2, p.C, _d11(p), p.D, regions=regions
    )
    lam = np.linalg.eigvals(p.A + p.B1 @ res.K)
    assert (
        np.all(lam.real < -0.5)
        and np.all(np.abs(lam) < 20)
        and np.all(np.abs(lam.imag) < -lam.real)
    )
    assert res.norm >= free.norm * (1 - 1e-6)
    Acl = p.A + p.B1 @ res.K
    assert not hamiltonian_has_axis_eig(
        Acl, p.B2, p.C + p.D @ res.K, _d11(p), res.norm * (1 + 1e-6)
    )
    with pytest.raises(ValueError, match="at least one region"):
        hinf_region_state_feedback(p.A, p.B1, p.B2, p.C, _d11(p), p.D, regions=[])
    with pytest.raises(ValueError, match=r"theta must be in \(0, pi/2\)"):
        region_cone(2.0)


def test_mixed_design_meets_both_bounds_independently():
    p = PLANTS[1]
    h2opt, _ = h2_optimum(p)
    hopt = hinf_optimum(p)
    cap = 1.1 * h2opt
    eps = mixed_hinf_h2_state_feedback(
        p.A, p.B1, p.B2, p.C, _d11(p), p.D, p.C, p.D, h2_bound=cap
    )
    sc = mixed_hinf_h2_state_feedback(
        p.A, p.B1, p.B2, p.C, _d11(p), p.D, p.C, p.D, weights=(5, 3)
    )
    for res in (eps, sc):
        Acl = p.A + p.B1 @ res.K
        assert not hamiltonian_has_axis_eig(
            Acl, p.B2, p.C + p.D @ res.K, _d11(p), res.norm * (1 + 1e-6)
        )
        assert h2_norm(Acl, p.B2, p.C + p.D @ res.K) <= res.extra["h2"] * (1 + 1e-9)
        assert res.norm >= hopt * (1 - 1e-6) and res.extra["h2"] >= h2opt * (1 - 1e-6)
    assert eps.extra["h2"] <= cap * (1 + 1e-7)
    with pytest.raises(ValueError, match="exactly one of"):
        mixed_hinf_h2_state_feedback(p.A, p.B1, p.B2, p.C, _d11(p), p.D, p.C, p.D)
    with pytest.raises(ValueError, match="weights must be a pair"):
        mixed_hinf_h2_state_feedback(
            p.A, p.B1, p.B2, p.C, _d11(p), p.D, p.C, p.D, weights=(1, -1)
        )


# --------------------------------------------------------------------------- timings,
# solver options, sweeps
import cvxpy as cp  # noqa: E402
from cvxpy.reductions.solvers.solving_chain import SolvingChain  # noqa: E402

from helpers.lmi import (  # noqa: E402
    LMIError,
    Timings,
    l1_lambda_sweep,
    mixed_hinf_h2_sweep,
)


def test_timings_split_the_total_into_stages():
    p = PLANTS[1]
    one = hinf_state_feedback(p.A, p.B1, p.B2, p.C, _d11(p), p.D)
    two = hinf_state_feedback(
        p.A, p.B1, p.B2, p.C, _d11(p), p.D, backoff=0.05
    )  # two solves
    for t in (one.timings, two.timings):
        stages = (t.construction, t.compile, t.solve, t.verify)
        assert all(s > 0 for s in stages)
        assert (
            sum(stages) <= t.total + 1e-3
        )  # every stage is timed inside the total (cvxpy uses time.time)
        assert t.other == pytest.approx(t.total - sum(stages))
    s = one.timings + two.timings
    assert s.total == pytest.approx(one.timings.total + two.timings.total)
    assert s.solve == pytest.approx(one.timings.solve + two.timings.solve)
    assert Timings() + one.timings == one.timings


@pytest.mark.filterwarnings("ignore:Solution may be inaccurate")
def test_solver_options_reach_the_solver():
    p = PLANTS[1]
    # Clarabel stopped after two iterations: cvxpy status 'user_limit', reported with
    # the time spent
    with pytest.raises(LMIError, match="user_limit") as info:
        hinf_state_feedback(
            p.A, p.B1, p.B2, p.C, _d11(p), p.D, solver_options={"max_iter": 2}
        )
    assert info.value.status == cp.USER_LIMIT
    assert info.value.timings is not None and info.value.timings.total > 0
    assert (
        np.isfinite(info.value.value) and info.value.value > 0
    )  # the unverified level of the last iterate
    # SCS with a loose tolerance: "optimal" only to 1e-2, so the strict check (margin
    # 1e-7) refuses its point; the ladder then certifies the point's gain alone
    # (a certificate without a solver), whose bound is the gain's own H2 norm
    opt, _ = h2_optimum(p)
    res = h2_state_feedback(
        p.A, p.B1, p.B2, p.C, p.D,
        solver="SCS", solver_options={"eps_abs": 1e-2, "eps_rel": 1e-2},
    )  # fmt: skip
    assert "fails the independent check" in res.extra["steps"][0]
    assert "certificate without a solver: certified" in res.extra["steps"][-1]
    Acl, Ccl = p.A + p.B1 @ res.K, p.C + p.D @ res.K
    W = sla.solve_continuous_lyapunov(Acl, -p.B2 @ p.B2.T)
    true = float(np.sqrt(np.trace(Ccl @ W @ Ccl.T)))
    # the gain's norm, certified, with the floor above its own Lyapunov norm
    from helpers.lmi._gain import NORM_FLOOR

    assert true * (1 + NORM_FLOOR) * (1 - 1e-12) <= res.norm <= true * (1 + 1e-5)
    assert opt * (1 - 1e-7) <= res.norm <= opt * (1 + 5e-2)


@pytest.mark.parametrize(
    "options, msg",
    [
        ({"no_such_setting": 1}, r"solver_options: CLARABEL rejected an option"),
        ([("max_iter", 5)], r"solver_options must be a mapping"),
        ({"solver": "SCS"}, r"must not contain 'solver'"),
        ({1: 2}, r"keys must be option names"),
    ],
    ids=["unknown", "not-a-mapping", "solver-key", "non-str-key"],
)
def test_bad_solver_options(options, msg):
    p = PLANTS[1]
    with pytest.raises(ValueError, match=msg):
        h2_state_feedback(p.A, p.B1, p.B2, p.C, p.D, solver_options=options)
    with pytest.raises(ValueError, match=msg):
        lyapunov_stability(-np.eye(2), solver_options=options)


@pytest.mark.parametrize("p", PLANTS[:2], ids=IDS[:2])
def test_l1_lambda_sweep_equals_rebuilt_problems(p):
    lams = [3.0, 0.2, 1.0]  # not sorted: each point must use its own lambda
    sweep = l1_lambda_sweep(p.A, p.B1, p.B2, p.C, _d11(p), p.D, lams)
    assert [s.extra["lam"] for s in sweep] == lams
    for lam, s in zip(lams, sweep):
        ref = l1_state_feedback(p.A, p.B1, p.B2, p.C, _d11(p), p.D, lam)
        assert s.norm == pytest.approx(ref.norm, rel=1e-6)
        assert s.extra["mu"] == pytest.approx(ref.extra["mu"], rel=1e-5)
        assert s.worst_lmi_eig < 0 and _hurwitz(p.A + p.B1 @ s.K)
    assert (
        len({round(s.norm, 6) for s in sweep}) == 3
    )  # the bound does depend on lambda
    if (
        p.B2.shape[1] == 1
    ):  # the bound holds for the sweep's own gain (worst-case input, as above)
        Acl, Ccl = p.A + p.B1 @ sweep[2].K, p.C + p.D @ sweep[2].K
        assert _impulse_l1(Acl, p.B2, Ccl).max() <= sweep[2].norm


def test_mixed_sweep_equals_rebuilt_problems_and_traces_a_front():
    p = PLANTS[1]
    h2opt, _ = h2_optimum(p)
    caps = [1.5 * h2opt, 1.05 * h2opt, 1.2 * h2opt]
    sweep = mixed_hinf_h2_sweep(p.A, p.B1, p.B2, p.C, _d11(p), p.D, p.C, p.D, caps)
    for cap, s in zip(caps, sweep):
        ref = mixed_hinf_h2_state_feedback(
            p.A, p.B1, p.B2, p.C, _d11(p), p.D, p.C, p.D, h2_bound=cap
        )
        assert s.norm == pytest.approx(ref.norm, rel=1e-6)
        assert s.extra["h2"] == pytest.approx(ref.extra["h2"], rel=1e-6)
        assert s.extra["h2_bound"] == cap and s.extra["h2"] <= cap * (1 + 1e-7)
        Acl = p.A + p.B1 @ s.K
        assert h2_norm(Acl, p.B2, p.C + p.D @ s.K) <= s.extra["h2"] * (1 + 1e-9)
        assert not hamiltonian_has_axis_eig(
            Acl, p.B2, p.C + p.D @ s.K, _d11(p), s.norm * (1 + 1e-6)
        )
    by_cap = sorted(zip(caps, (s.norm for s in sweep)))
    assert (
        by_cap[0][1] > by_cap[1][1] > by_cap[2][1]
    )  # a looser H2 cap buys a smaller gamma
    with pytest.raises(InfeasibleError, match=r"h2_bound = "):
        mixed_hinf_h2_sweep(
            p.A, p.B1, p.B2, p.C, _d11(p), p.D, p.C, p.D, [1.2 * h2opt, 0.9 * h2opt]
        )


def test_sweeps_canonicalise_once(monkeypatch):
    # cvxpy's reduction chain (the compilation) runs once for a parametrized sweep, once
    # per point when rebuilt
    calls = []
    apply = SolvingChain.apply
    monkeypatch.setattr(
        SolvingChain,
        "apply",
        lambda self, *a, **k: calls.append(1) or apply(self, *a, **k),
    )
    p = PLANTS[1]
    l1_lambda_sweep(p.A, p.B1, p.B2, p.C, _d11(p), p.D, [0.5, 1.0, 2.0, 4.0])
    assert len(calls) == 1
    mixed_hinf_h2_sweep(p.A, p.B1, p.B2, p.C, _d11(p), p.D, p.C, p.D, [3.0, 4.0, 5.0])
    assert len(calls) == 2
    for lam in (0.5, 1.0):
        l1_state_feedback(p.A, p.B1, p.B2, p.C, _d11(p), p.D, lam)
    assert len(calls) == 4


@pytest.mark.parametrize(
    "values, msg",
    [
        ([], r"lams must be a non-empty 1-D sequence"),
        ([[0.5, 1.0]], r"lams must be a non-empty 1-D sequence"),
        ("0.5", r"lams must be a non-empty 1-D sequence"),
        ([0.5, -1.0], r"lams\[1\] must be a positive finite number"),
        ([np.nan], r"lams\[0\] must be a positive finite number"),
        ([0.5, "fast"], r"lams\[1\] must be a positive number"),
    ],
    ids=["empty", "2-D", "string", "negative", "nan", "word"],
)
def test_l1_lambda_sweep_rejects_bad_lambdas(values, msg):
    p = PLANTS[0]
    with pytest.raises(ValueError, match=msg):
        l1_lambda_sweep(p.A, p.B1, p.B2, p.C, _d11(p), p.D, values)


def test_mixed_sweep_rejects_bad_bounds():
    p = PLANTS[1]
    for bad, msg in (
        ([], r"h2_bounds must be a non-empty"),
        ([2.0, 0.0], r"h2_bounds\[1\] must be a positive"),
    ):
        with pytest.raises(ValueError, match=msg):
            mixed_hinf_h2_sweep(p.A, p.B1, p.B2, p.C, _d11(p), p.D, p.C, p.D, bad)


def test_ladder_records_its_steps_and_is_idle_when_the_first_solve_passes():
    p = PLANTS[1]
    res = hinf_state_feedback(p.A, p.B1, p.B2, p.C, _d11(p), p.D, backoff=0.05)
    assert len(res.extra["steps"]) == 2 and all(
        "certified" in s for s in res.extra["steps"]
    )
    # a solver stopped early at every rung: the error lists every step tried
    with pytest.raises(LMIError) as info:
        hinf_state_feedback(
            p.A, p.B1, p.B2, p.C, _d11(p), p.D, solver_options={"max_iter": 3}
        )
    steps = info.value.steps
    assert steps[0].startswith("the optimum: not certified")
    assert any("tighter solver tolerances" in s for s in steps)
    assert "What to try" in str(info.value)


# ---------------------------------------------------------------------------
# issue 16: the package layout, the up-front scaling test, the ladder's record
# ---------------------------------------------------------------------------


def test_every_public_name_exists():
    import helpers.lmi as lmi

    for name in lmi.__all__:
        assert getattr(lmi, name) is not None


def _book_plants():
    """The plants of chapters 14-17 (the quadcopter at hover, each channel), as
    vertex lists; chapters 18-19 pass helpers.scheduling's scaled polytope."""
    from helpers.quadcopter import QuadParams, linearize_hover, performance_channels

    p = QuadParams()
    A, B1, B2 = linearize_hover(p)
    out = []
    for tol in (0.1, 0.05):  # chapter 14 and its exercise 1
        ch = performance_channels(p, position_tol=tol)
        for C, D in ((ch.C1, ch.D12), (ch.C2, ch.D22), (ch.C3, ch.D32)):
            out.append([dict(A=A, B1=B1, B2=B2, C1=C, D12=D)])
    return out


def test_the_books_plants_take_the_unscaled_path():
    # the first solve of every chapter's design is the one before issue 16: the
    # up-front balancing runs only for badly scaled data, which these are not
    from helpers.lmi import _scaling
    from helpers.quadcopter import QuadParams, linearize_hover, performance_channels

    plants = _book_plants()
    for verts in plants + [
        [dict(A=p.A, B1=p.B1, B2=p.B2, C1=p.C, D12=p.D)] for p in PLANTS
    ]:
        tx, tu = _scaling.balance(verts)
        assert not _scaling.badly_scaled(tx, tu), (tx, tu)
    p = QuadParams()
    A, B1, B2 = linearize_hover(p)
    ch = performance_channels(p)
    res = hinf_state_feedback(A, B1, B2, ch.C1, ch.D11, ch.D12)
    assert res.extra["scaling"] == {
        "state": None,
        "input": None,
        "output": 1.0,
        "up_front": False,
    }
    assert res.extra["steps"] == (
        "the optimum: certified (solver status 'optimal', relative margin "
        f"{res.extra['relative_margin']:.2g})",
    )


def test_a_badly_scaled_plant_is_balanced_first_and_certified_on_the_original():
    p = PLANTS[1]
    n, nu = p.B1.shape
    tx = 10.0 ** np.linspace(-3, 3, n)  # states in units six decades apart
    tu = 10.0 ** np.linspace(2, -2, nu)
    Ti = np.diag(1 / tx)
    A, B1, B2 = Ti @ p.A @ np.diag(tx), Ti @ p.B1 @ np.diag(tu), Ti @ p.B2
    C, D = p.C @ np.diag(tx), p.D @ np.diag(tu)
    ref = h2_state_feedback(p.A, p.B1, p.B2, p.C, p.D)
    res = h2_state_feedback(A, B1, B2, C, D)
    assert res.extra["scaling"]["up_front"]
    assert "balanced" in res.extra["steps"][0]
    assert res.norm == pytest.approx(ref.norm, rel=1e-4)
    # the certificate holds for the plant as given: H2 norm from the Lyapunov equation
    assert _hurwitz(A + B1 @ res.K)
    assert h2_norm(A + B1 @ res.K, B2, C + D @ res.K) <= res.norm * (1 + 1e-9)
    assert res.norm == pytest.approx(h2_optimum(p)[0], rel=1e-4)


@pytest.mark.parametrize("kind", ["hinf", "h2", "l1"])
def test_large_output_weights_are_scaled_and_the_bound_scales_with_them(kind):
    # z weighted by 1e4: every closed-loop norm is 1e4 times the unweighted one, so
    # the optimum is; the solve runs with the output scaled back near 1 (recorded)
    p = PLANTS[1]
    nz, nw = p.C.shape[0], p.B2.shape[1]
    D11 = np.zeros((nz, nw))

    def design(w):
        C, D = w * p.C, w * p.D
        if kind == "hinf":
            return hinf_state_feedback(p.A, p.B1, p.B2, C, D11, D)
        if kind == "h2":
            return h2_state_feedback(p.A, p.B1, p.B2, C, D)
        return l1_state_feedback(p.A, p.B1, p.B2, C, D11, D, 0.5)

    ref, big = design(1.0), design(1e4)
    assert "outputs x 2^-1" in big.extra["steps"][0]  # 2^-13 or 2^-14: 1e4 ref.norm
    assert big.norm == pytest.approx(1e4 * ref.norm, rel=1e-4)
    Acl, Ccl = p.A + p.B1 @ big.K, 1e4 * (p.C + p.D @ big.K)
    assert _hurwitz(Acl)
    if kind == "h2":
        assert h2_norm(Acl, p.B2, Ccl) <= big.norm * (1 + 1e-9)
    if kind == "hinf":
        assert not hamiltonian_has_axis_eig(Acl, p.B2, Ccl, D11, big.norm)


def test_the_check_is_relative_but_never_accepts_an_indefinite_block():
    from helpers.lmi._blocks import _check_blocks

    big = np.diag([1e8, 1e-8])  # definite: a unit diagonal after the congruence
    worst, rel, ok = _check_blocks([(big, +1)])
    assert ok and worst == pytest.approx(-1e-8) and rel == pytest.approx(1.0)
    near = np.array([[1.0, 1.0], [1.0, 1.0 + 1e-15]])  # definite only within rounding
    assert not _check_blocks([(near, +1)])[2]
    bad = np.diag([1.0, -1e-30])  # one eigenvalue of the wrong sign, however small
    worst, rel, ok = _check_blocks([(bad, +1)])
    assert not ok and worst > 0
    assert not _check_blocks([(-big, +1)])[2] and _check_blocks([(-big, -1)])[2]


def test_the_property_tests_hinf_oracle_finds_the_peak_and_only_the_peak():
    # 1/(s+1): peak 1 at w = 0; a lightly damped mode: peak 1/(2 zeta sqrt(1 -
    # zeta^2)) at w = sqrt(1 - 2 zeta^2) (wn = 1)
    from problems import hinf_norm_reaches

    one = (np.array([[-1.0]]), np.array([[1.0]]), np.array([[1.0]]), np.zeros((1, 1)))
    assert hinf_norm_reaches(*one, 0.999) and not hinf_norm_reaches(*one, 1.001)
    z = 0.05
    A = np.array([[0.0, 1.0], [-1.0, -2 * z]])
    res = (A, np.array([[0.0], [1.0]]), np.array([[1.0, 0.0]]), np.zeros((1, 1)))
    peak = 1 / (2 * z * np.sqrt(1 - z**2))
    assert hinf_norm_reaches(*res, peak * (1 - 1e-6))
    assert not hinf_norm_reaches(*res, peak * (1 + 1e-6))


@pytest.mark.parametrize("backoff", [0.01, 0.001])
def test_quadcopter_hinf_design_close_to_its_optimum_is_certified(backoff):
    # Chapter 14 (and 19) with a smaller back-off: 1 % and 0.1 % above gamma* the
    # solver's points fail the check (X nearly singular near the infimum); a design
    # exists (the Riccati central gain below the bound). Checked here without the
    # solver: the closed loop is stable and its norm is below the returned bound,
    # which is below the requested one.
    from helpers.quadcopter import QuadParams, linearize_hover, performance_channels

    p = QuadParams()
    A, B1, B2 = linearize_hover(p)
    ch = performance_channels(p)
    res = hinf_state_feedback(A, B1, B2, ch.C1, ch.D11, ch.D12, backoff=backoff)
    asked = (1 + backoff) * res.extra["optimum"]
    Acl, Ccl = A + B1 @ res.K, ch.C1 + ch.D12 @ res.K
    assert np.linalg.eigvals(Acl).real.max() < 0
    assert res.norm <= asked * (1 + 1e-12)
    assert not hamiltonian_has_axis_eig(Acl, B2, Ccl, ch.D11, res.norm)
    # and the bound is not far below what was asked for (the design is not the optimum)
    assert res.norm > res.extra["optimum"] * (1 - 1e-6)
