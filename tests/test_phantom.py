"""Tests of the PHANToM arm model (helpers._phantom, re-exported by helpers.models).

The closed-form D, C, G of the module are compared with a fresh sympy derivation from
the
kinetic and potential energies of the five bodies; the Euler–Lagrange properties (D = Dᵀ
> 0,
D' - 2C skew, energy conservation, passivity balance) are tested numerically; kinematics
against finite differences and a round trip. Each physical test is also run on the
published
transcription of C (erratum PH-1: C32 with the wrong sign) to show that it can fail.
"""

import numpy as np
import pytest
import sympy as sp

from helpers import DimensionError, rk4
from helpers.phantom import (
    MotionReference,
    PhantomParams,
    WorkspaceError,
    phantom,
    phantom_coriolis,
    phantom_energy,
    phantom_fk,
    phantom_gravity,
    phantom_ik,
    phantom_inertia,
    phantom_inertia_solve,
    phantom_inverse_dynamics,
    phantom_jacobian,
    phantom_jacobian_dot,
    phantom_joint_reference,
    phantom_potential,
    rose_trajectory,
)
from helpers.simulation import closed_loop

P = PhantomParams()
INERTIAS = [
    f"I_{b}{ax}" for b in ("a", "c", "be", "df") for ax in ("xx", "yy", "zz")
] + ["I_baseyy"]
LENGTHS_MASSES = ["l1", "l2", "l3", "l5", "l6", "m_a", "m_c", "m_be", "m_df", "g"]


def _random_states(rng, m):
    q = rng.uniform([-1.5, -1.0, -0.6], [1.5, 1.2, 1.6], size=(m, 3))
    dq = rng.normal(scale=2.0, size=(m, 3))
    return q, dq


def _transcribed_coriolis(q, dq, params):
    """C as printed in the public code transcriptions: C32 = +½ l1 K cos(q2 - q3) q'2
    (PH-1)."""
    C = phantom_coriolis(q, dq, params).copy()
    C[..., 2, 1] *= -1.0
    return C


# --------------------------------------------------------------------------------------
# An independent symbolic derivation (from the energies, not from the module's closed
# forms)
# --------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def symbolic_model():
    q = sp.Matrix(sp.symbols("q1:4", real=True))
    dq = sp.Matrix(sp.symbols("w1:4", real=True))
    s = {n: sp.Symbol(n, real=True) for n in INERTIAS + LENGTHS_MASSES}
    q1, q2, q3 = q
    w1 = dq[0]

    def speed2(
        r, h
    ):  # point at distance r from the base axis, height h, in the plane turning with q1
        rd = (sp.Matrix([r]).jacobian(q) * dq)[0]
        hd = (sp.Matrix([h]).jacobian(q) * dq)[0]
        return rd**2 + hd**2 + (r * w1) ** 2

    def spin(
        body, angle, rate
    ):  # principal inertias; xx is the joint axis, yy vertical at angle 0
        return (
            s[f"I_{body}xx"] * rate**2
            + (
                s[f"I_{body}yy"] * sp.cos(angle) ** 2
                + s[f"I_{body}zz"] * sp.sin(angle) ** 2
            )
            * w1**2
        )

    l1, l2, l3, l5, l6 = (s[k] for k in ("l1", "l2", "l3", "l5", "l6"))
    ra, ha = (
        l1 * sp.cos(q2) + l2 / 2 * sp.sin(q3),
        l1 * sp.sin(q2) - l2 / 2 * sp.cos(q3),
    )
    rc, hc = (
        l1 / 2 * sp.cos(q2) + l3 * sp.sin(q3),
        l1 / 2 * sp.sin(q2) - l3 * sp.cos(q3),
    )
    T = sp.Rational(1, 2) * (
        s["m_a"] * speed2(ra, ha)
        + s["m_c"] * speed2(rc, hc)
        + spin("a", q3, dq[2])
        + spin("c", q2, dq[1])
        + spin("be", q2, dq[1])
        + spin("df", q3, dq[2])
        + s["I_baseyy"] * w1**2
    )
    U = s["g"] * (
        s["m_a"] * ha
        + s["m_c"] * hc
        + s["m_be"] * l5 * sp.sin(q2)
        + s["m_df"] * l6 * sp.cos(q3)
    )
    D = sp.hessian(T, dq)
    G = sp.Matrix([U.diff(v) for v in q])
    C = sp.Matrix(
        3,
        3,
        lambda k, j: sum(
            sp.Rational(1, 2)
            * (D[k, j].diff(q[i]) + D[k, i].diff(q[j]) - D[i, j].diff(q[k]))
            * dq[i]
            for i in range(3)
        ),
    )
    args = (q, dq, [s[n] for n in INERTIAS + LENGTHS_MASSES])
    return {
        "D": sp.lambdify(args, D, "numpy"),
        "C": sp.lambdify(args, C, "numpy"),
        "G": sp.lambdify(args, G, "numpy"),
        "U": sp.lambdify(args, U, "numpy"),
    }


def _sym_eval(fn, q, dq, params):
    vals = [getattr(params, n) for n in INERTIAS + LENGTHS_MASSES]
    return np.array(fn(q, dq, vals), dtype=float)


@pytest.mark.parametrize(
    "params",
    [P, PhantomParams(l1=0.3, m_c=0.1, l5=0.02, I_ayy=3e-4, g=3.7)],
    ids=["cavusoglu2002", "perturbed"],
)
def test_closed_forms_match_a_fresh_sympy_derivation(symbolic_model, params, rng):
    q, dq = _random_states(rng, 25)
    for qk, wk in zip(q, dq):
        np.testing.assert_allclose(
            phantom_inertia(qk, params),
            _sym_eval(symbolic_model["D"], qk, wk, params),
            rtol=1e-12,
            atol=1e-15,
        )
        np.testing.assert_allclose(
            phantom_coriolis(qk, wk, params),
            _sym_eval(symbolic_model["C"], qk, wk, params),
            rtol=1e-12,
            atol=1e-14,
        )
        np.testing.assert_allclose(
            phantom_gravity(qk, params),
            _sym_eval(symbolic_model["G"], qk, wk, params).ravel(),
            rtol=1e-12,
            atol=1e-15,
        )
    # U agrees up to its (arbitrary) constant
    dU = [
        phantom_potential(qk, params)
        - float(_sym_eval(symbolic_model["U"], qk, wk, params))
        for qk, wk in zip(q, dq)
    ]
    assert np.ptp(dU) < 1e-13


def test_transcribed_coriolis_differs_from_christoffel_only_in_c32(symbolic_model, rng):
    q, dq = _random_states(rng, 10)
    for qk, wk in zip(q, dq):
        diff = _transcribed_coriolis(qk, wk, P) - _sym_eval(
            symbolic_model["C"], qk, wk, P
        )
        mask = np.ones((3, 3), bool)
        mask[2, 1] = False
        assert np.allclose(diff[mask], 0.0, atol=1e-14)
        # the (3, 2) entry differs by 2 h q'2 = l1 (l2 m_a + l3 m_c) cos(q2 - q3) q'2
        expected = P.l1 * (P.l2 * P.m_a + P.l3 * P.m_c) * np.cos(qk[1] - qk[2]) * wk[1]
        assert diff[2, 1] == pytest.approx(expected, rel=1e-12)


# --------------------------------------------------------------------------------------
# Euler–Lagrange properties
# --------------------------------------------------------------------------------------


def test_inertia_symmetric_positive_definite(rng):
    q = rng.uniform(
        -np.pi, np.pi, size=(2000, 3)
    )  # everywhere, not only in the workspace
    D = phantom_inertia(q, P)
    assert np.array_equal(D, np.swapaxes(D, -1, -2))
    lam = np.linalg.eigvalsh(D)
    # D11 >= I_baseyy (a sum of non-negative terms plus the base); the 2x2 block is
    # positive by
    # Cauchy–Schwarz (D23² <= (l1² m_a + l1² m_c/4)(l2² m_a/4 + l3² m_c) < D22 D33)
    assert np.all(D[:, 0, 0] >= P.I_baseyy)
    assert np.all(lam > 0)
    d22, d33 = D[0, 1, 1], D[0, 2, 2]
    assert np.all(D[:, 1, 2] ** 2 < d22 * d33)


def _ddot_finite_difference(q, dq, params, eps=1e-6):
    return (
        phantom_inertia(q + eps * dq, params) - phantom_inertia(q - eps * dq, params)
    ) / (2 * eps)


@pytest.mark.parametrize(
    "coriolis, skew",
    [(phantom_coriolis, True), (_transcribed_coriolis, False)],
    ids=["christoffel", "transcribed-PH1"],
)
def test_ddot_minus_2c_is_skew_only_for_the_christoffel_c(coriolis, skew, rng):
    q, dq = _random_states(rng, 200)
    N = _ddot_finite_difference(q, dq, P) - 2 * coriolis(q, dq, P)
    asym = np.abs(N + np.swapaxes(N, -1, -2)).max(axis=(-1, -2))
    scale = np.abs(N).max(axis=(-1, -2))
    if skew:
        assert np.all(asym <= 1e-7 * scale + 1e-13)
        # and the weaker property q'ᵀ (½ D' − C) q' = 0
        assert np.allclose(np.einsum("mi,mij,mj->m", dq, N, dq), 0.0, atol=1e-10)
    else:
        assert np.median(asym / scale) > 0.1


def _free_arm(coriolis=None, params=P):
    """The unforced arm; with ``coriolis`` given, q'' uses that C instead of the
    module's."""
    if coriolis is None:
        return closed_loop(phantom, lambda t, x: np.zeros(3), params)

    def f(t, x):
        q, dq = x[:3], x[3:]
        rhs = (
            -coriolis(q, dq, params) @ dq
            - phantom_gravity(q, params)
            - params.damping * dq
        )
        return np.concatenate([dq, np.linalg.solve(phantom_inertia(q, params), rhs)])

    return f


@pytest.mark.parametrize("g", [9.81, 0.0], ids=["gravity", "no-gravity"])
def test_free_frictionless_arm_conserves_energy_with_rk4(g):
    params = PhantomParams(g=g)
    x0 = np.array([0.3, 0.2, 0.4, 3.0, -2.0, 4.0])
    errs = []
    for n in (1000, 2000):
        X = rk4(_free_arm(params=params), x0, np.linspace(0.0, 2.0, n + 1))
        E = phantom_energy(X, params)
        errs.append(np.abs(E - E[0]).max())
    kinetic0 = 0.5 * x0[3:] @ phantom_inertia(x0[:3], params) @ x0[3:]
    assert errs[1] < 1e-8 * kinetic0
    # the drift is the RK4 truncation error, not a modelling error: it falls ~16x per
    # halving
    assert errs[0] / errs[1] > 8


def test_transcribed_coriolis_does_not_conserve_energy():
    params = PhantomParams(g=0.0)
    x0 = np.array([0.3, 0.2, 0.4, 3.0, -2.0, 4.0])
    X = rk4(_free_arm(_transcribed_coriolis, params), x0, np.linspace(0.0, 2.0, 2001))
    E = phantom_energy(X, params)
    assert (
        np.abs(E - E[0]).max() > 1e-3 * E[0]
    )  # far above the RK4 error of the test above


def test_energy_decreases_with_damping():
    params = PhantomParams(damping=5e-4)
    X = rk4(
        _free_arm(params=params),
        np.array([0.3, 0.2, 0.4, 3.0, -2.0, 4.0]),
        np.linspace(0.0, 2.0, 2001),
    )
    assert np.all(np.diff(phantom_energy(X, params)) < 1e-12)


def test_passivity_balance_energy_change_equals_supplied_work():
    """E(t) - E(0) = ∫ q'ᵀ tau dt, with the work integrated as a seventh state by the
    same RK4."""

    def tau(t):
        return np.array([0.02 * np.sin(3 * t), 0.03 * np.cos(2 * t), -0.02])

    def f(t, z):
        x, u = z[:6], tau(t)
        return np.concatenate([phantom(t, x, u, P), [x[3:] @ u]])

    Z = rk4(
        f, np.array([0.1, 0.2, 0.3, 0.0, 0.0, 0.0, 0.0]), np.linspace(0.0, 3.0, 3001)
    )
    dE = phantom_energy(Z[:, :6], P) - phantom_energy(Z[0, :6], P)
    assert np.abs(dE).max() > 1e-3  # the input really does work on the arm
    np.testing.assert_allclose(dE, Z[:, 6], atol=1e-9 * np.abs(dE).max())


# --------------------------------------------------------------------------------------
# Plant and model-based terms
# --------------------------------------------------------------------------------------


def test_plant_and_terms_agree_with_the_matrices(rng):
    params = PhantomParams(damping=5e-4)
    q, dq = _random_states(rng, 50)
    u = rng.normal(scale=0.1, size=(50, 3))
    D, C, G = (
        phantom_inertia(q, params),
        phantom_coriolis(q, dq, params),
        phantom_gravity(q, params),
    )
    rhs = u - np.einsum("mij,mj->mi", C, dq) - G - params.damping * dq
    ddq = np.linalg.solve(D, rhs[..., None])[..., 0]
    x = np.hstack([q, dq])
    batch = phantom(0.0, x, u, params)
    np.testing.assert_allclose(batch, np.hstack([dq, ddq]), rtol=1e-12, atol=1e-12)
    # one configuration at a time (the float fast path) gives the same numbers
    single = np.array([phantom(0.0, xk, uk, params) for xk, uk in zip(x, u)])
    np.testing.assert_allclose(single, batch, rtol=1e-13, atol=1e-13)
    v, a = rng.normal(size=(50, 3)), rng.normal(size=(50, 3))
    Y = np.einsum("mij,mj->mi", D, a) + np.einsum("mij,mj->mi", C, v) + G
    np.testing.assert_allclose(
        phantom_inverse_dynamics(q, dq, v, a, params), Y, rtol=1e-12, atol=1e-14
    )
    np.testing.assert_allclose(
        phantom_inverse_dynamics(q[3], dq[3], v[3], a[3], params), Y[3], rtol=1e-12
    )
    np.testing.assert_allclose(
        phantom_inertia_solve(q, v, params),
        np.linalg.solve(D, v[..., None])[..., 0],
        rtol=1e-12,
    )
    np.testing.assert_allclose(
        phantom_inertia_solve(q[0], v[0], params),
        np.linalg.solve(D[0], v[0]),
        rtol=1e-12,
    )
    # inverse dynamics with (v, a) = (q', q'') inverts the plant
    tau = phantom_inverse_dynamics(q, dq, dq, ddq, params) + params.damping * dq
    np.testing.assert_allclose(tau, u, atol=1e-12)


# --------------------------------------------------------------------------------------
# Kinematics
# --------------------------------------------------------------------------------------


def _workspace_configurations(rng, m):
    q = rng.uniform([-1.4, -0.9, -0.5], [1.4, 1.3, 1.5], size=(4 * m, 3))
    keep = (np.abs(q[:, 1] - q[:, 2]) < np.pi / 2 - 0.1) & (
        P.l1 * np.cos(q[:, 1]) + P.l2 * np.sin(q[:, 2]) > 0.02
    )
    return q[keep][:m]


def test_fk_ik_round_trip(rng):
    q = _workspace_configurations(rng, 500)
    assert len(q) == 500
    np.testing.assert_allclose(phantom_ik(phantom_fk(q, P), P), q, atol=1e-10)
    p = phantom_fk(q, P)
    np.testing.assert_allclose(phantom_fk(phantom_ik(p, P), P), p, atol=1e-12)
    np.testing.assert_allclose(
        phantom_fk(np.zeros(3), P), 0.0, atol=1e-15
    )  # origin = tip at q = 0
    assert np.allclose(np.linalg.norm(p - P.shoulder, axis=1) <= P.reach, True)


def test_jacobian_and_its_derivative_against_finite_differences(rng):
    q = _workspace_configurations(rng, 50)
    dq = rng.normal(size=q.shape)
    eps = 1e-6
    J = phantom_jacobian(q, P)
    for j in range(3):
        e = np.zeros(3)
        e[j] = eps
        col = (phantom_fk(q + e, P) - phantom_fk(q - e, P)) / (2 * eps)
        np.testing.assert_allclose(J[:, :, j], col, atol=1e-9)
    Jd = (phantom_jacobian(q + eps * dq, P) - phantom_jacobian(q - eps * dq, P)) / (
        2 * eps
    )
    np.testing.assert_allclose(phantom_jacobian_dot(q, dq, P), Jd, atol=1e-8)
    det = (
        P.l1
        * P.l2
        * (P.l1 * np.cos(q[:, 1]) + P.l2 * np.sin(q[:, 2]))
        * np.cos(q[:, 1] - q[:, 2])
    )
    np.testing.assert_allclose(np.linalg.det(J), det, rtol=1e-10)


def test_rose_and_joint_reference_are_consistent():
    t = np.linspace(0.0, 2.0, 4001)
    task = rose_trajectory(t, r=0.08, n=3, lam=1.3, center=(0.01, 0.0, 0.02))
    dt = t[1] - t[0]
    np.testing.assert_allclose(
        np.gradient(task.pos, dt, axis=0)[2:-2], task.vel[2:-2], atol=1e-5
    )
    np.testing.assert_allclose(
        np.gradient(task.vel, dt, axis=0)[2:-2], task.acc[2:-2], atol=1e-4
    )
    rho = np.hypot(task.pos[:, 0] - 0.01, task.pos[:, 1])  # |ρ| = |r cos 3φ|
    np.testing.assert_allclose(rho, 0.08 * np.abs(np.cos(3 * 1.3 * t)), atol=1e-15)
    joint = phantom_joint_reference(task, P)
    np.testing.assert_allclose(phantom_fk(joint.pos, P), task.pos, atol=1e-12)
    np.testing.assert_allclose(
        np.einsum("nij,nj->ni", phantom_jacobian(joint.pos, P), joint.vel),
        task.vel,
        atol=1e-12,
    )
    np.testing.assert_allclose(
        np.gradient(joint.pos, dt, axis=0)[2:-2], joint.vel[2:-2], atol=1e-4
    )
    np.testing.assert_allclose(
        np.gradient(joint.vel, dt, axis=0)[2:-2], joint.acc[2:-2], atol=2e-3
    )


# --------------------------------------------------------------------------------------
# Bad input
# --------------------------------------------------------------------------------------


def test_bad_input_is_reported_with_the_argument_name():
    with pytest.raises(
        DimensionError, match=r"x must have shape \(6,\) or \(m, 6\); got \(4,\)"
    ):
        phantom(0.0, np.zeros(4), np.zeros(3), P)
    with pytest.raises(
        DimensionError, match=r"u must have shape \(3,\) or \(m, 3\); got \(2,\)"
    ):
        phantom(0.0, np.zeros(6), np.zeros(2), P)
    with pytest.raises(
        DimensionError, match=r"q must have shape \(3,\) or \(\.\.\., 3\); got \(2, 2\)"
    ):
        phantom_inertia(np.zeros((2, 2)), P)
    with pytest.raises(DimensionError, match=r"dq must have shape"):
        phantom_coriolis(np.zeros(3), np.zeros(4), P)
    with pytest.raises(TypeError, match="params must be a PhantomParams"):
        phantom_gravity(np.zeros(3), {"l1": 0.2})
    for kw, msg in (
        (dict(l1=0.0), r"l1 must be positive"),
        (dict(m_a=-1.0), r"m_a must be positive"),
        (dict(I_cxx=-1e-4), r"I_cxx must be >= 0"),
        (dict(g=np.nan), r"g must be a finite number"),
        (dict(damping=-0.1), r"damping must be >= 0"),
    ):
        with pytest.raises(ValueError, match=msg):
            PhantomParams(**kw)


def test_inverse_kinematics_rejects_unreachable_points():
    far = P.shoulder + np.array([0.0, 0.0, 1.01 * P.reach])
    with pytest.raises(
        WorkspaceError,
        match=r"out of reach: its distance from the shoulder is 0\.3889 m",
    ):
        phantom_ik(far, P)
    with pytest.raises(WorkspaceError, match=r"p_tip\[1\] = .* out of reach"):
        phantom_ik(np.vstack([np.zeros(3), far]), P)
    with pytest.raises(WorkspaceError, match="base axis"):
        phantom_ik(P.shoulder + np.array([0.0, -0.2, 0.0]), P)
    with pytest.raises(ValueError, match="p_tip must be finite"):
        phantom_ik([np.nan, 0.0, 0.0], P)
    with pytest.raises(ValueError, match="r must be positive"):
        rose_trajectory([0.0, 1.0], r=-0.1)
    with pytest.raises(ValueError, match="n must be a positive integer"):
        rose_trajectory([0.0, 1.0], r=0.1, n=2.5)
    with pytest.raises(TypeError, match="task must be a MotionReference"):
        phantom_joint_reference((np.zeros((2, 3)),) * 3, P)
    assert isinstance(rose_trajectory([0.0], r=0.05), MotionReference)
