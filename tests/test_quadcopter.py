"""Tests of the quadcopter model (helpers/_quadcopter.py, re-exported by
helpers.models).

Each test checks a defining property computed independently of the code under
test: rotation-matrix axioms, equilibrium, Jacobians by central differences,
the mixer rebuilt from rotor positions and spin directions, the gyroscopic
torque from a cross product, and an exact solution of the nonlinear model.
"""

import dataclasses

import numpy as np
import pytest

from helpers import DimensionError, rk4
from helpers.integrators import NonFiniteStateError
from helpers.quadcopter import (
    INPUT_NAMES,
    STATE_NAMES,
    QuadInputError,
    QuadParams,
    hover_input,
    hover_state,
    linearize_hover,
    mixer,
    quadcopter,
    rotation_matrix,
    rotor_inputs,
    rotor_speeds,
    rotor_speeds_squared,
)

P = QuadParams()


def _rx(a):
    return np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])


def _ry(a):
    return np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])


def _rz(a):
    return np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])


def _jacobian(fun, z0, eps=1e-6):
    """Central-difference Jacobian of fun at z0."""
    cols = [
        (fun(z0 + eps * e) - fun(z0 - eps * e)) / (2 * eps) for e in np.eye(z0.size)
    ]
    return np.column_stack(cols)


# ---------------------------------------------------------------------------
# rotation matrix
# ---------------------------------------------------------------------------


def test_rotation_matrix_is_a_rotation_and_the_zyx_product(rng):
    ang = rng.uniform(-np.pi, np.pi, size=(50, 3))
    R = rotation_matrix(ang[:, 0], ang[:, 1], ang[:, 2])
    assert R.shape == (50, 3, 3)
    np.testing.assert_allclose(
        np.swapaxes(R, -1, -2) @ R, np.broadcast_to(np.eye(3), R.shape), atol=1e-12
    )
    np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=1e-12)
    for (ph, th, ps), Rk in zip(ang, R):
        np.testing.assert_allclose(Rk, _rz(ps) @ _ry(th) @ _rx(ph), atol=1e-12)


def test_source_rotation_matrix_is_not_orthogonal(rng):
    # errata 002-1: the source's (2.1) differs in entries (1,2) and (2,3); that matrix
    # is not a rotation
    ph, th, ps = rng.uniform(-1, 1, 3)
    R_src = rotation_matrix(ph, th, ps).copy()
    R_src[0, 1] = np.sin(ph) * np.sin(th) * np.cos(ps) - np.cos(ps) * np.sin(ph)
    R_src[1, 2] = np.cos(ph) * np.sin(th) * np.sin(ps) - np.sin(ph) * np.sin(ps)
    assert np.abs(R_src.T @ R_src - np.eye(3)).max() > 1e-2


def test_translational_dynamics_is_thrust_along_body_z_plus_gravity_plus_wind(rng):
    x = rng.normal(size=(20, 12))
    u = np.column_stack([rng.uniform(0, 15, 20), rng.normal(size=(20, 3))])
    w = rng.normal(size=(20, 3))
    dx = quadcopter(0.0, x, u, P, w=w)
    R = rotation_matrix(x[:, 6], x[:, 8], x[:, 10])
    acc = u[:, :1] / P.m * R[:, :, 2] - np.array([0, 0, P.g]) + w / P.m
    np.testing.assert_allclose(dx[:, [1, 3, 5]], acc, atol=1e-12)
    np.testing.assert_allclose(dx[:, [0, 2, 4, 6, 8, 10]], x[:, [1, 3, 5, 7, 9, 11]])


# ---------------------------------------------------------------------------
# hover and linearization
# ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "pos,psi",
    [((0, 0, 0), 0.0), ((1.0, -2.0, 3.0), 0.7), ((0, 0, 5), -2.5)],
    ids=["origin", "offset-yawed", "high-yawed"],
)
@pytest.mark.parametrize("m", [0.7, 0.8, 1.0], ids=lambda m: f"m={m}")
def test_hover_is_an_equilibrium(pos, psi, m):
    p = dataclasses.replace(P, m=m)
    assert (
        np.abs(quadcopter(0.0, hover_state(pos, psi), hover_input(p), p)).max() < 1e-12
    )


@pytest.mark.parametrize(
    "m,psi",
    [(0.8, 0.0), (0.7, 0.0), (1.0, 0.0), (0.8, 0.9)],
    ids=["nominal", "m=0.7", "m=1.0", "psi=0.9"],
)
def test_linearization_matches_central_differences(m, psi):
    p = dataclasses.replace(P, m=m)
    x0, u0 = hover_state((0.3, -0.2, 1.0), psi), hover_input(p)
    A, B1, B2 = linearize_hover(p, psi=psi)
    tol = dict(rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(
        A, _jacobian(lambda x: quadcopter(0, x, u0, p), x0), **tol
    )
    np.testing.assert_allclose(
        B1, _jacobian(lambda u: quadcopter(0, x0, u, p), u0), **tol
    )
    np.testing.assert_allclose(
        B2, _jacobian(lambda w: quadcopter(0, x0, u0, p, w=w), np.zeros(3)), **tol
    )
    assert A.shape == (12, 12) and B1.shape == (12, 4) and B2.shape == (12, 3)


def test_b_entries_are_the_formulas_and_the_source_numbers():
    A, B1, B2 = linearize_hover(P)
    assert B1[5, 0] == pytest.approx(1 / P.m) and B1[7, 1] == pytest.approx(P.l / P.Ixx)
    assert B1[9, 2] == pytest.approx(P.l / P.Iyy) and B1[11, 3] == pytest.approx(
        1 / P.Izz
    )
    # the source's (3.5) prints these rounded to 3 decimals (errata 002-7)
    np.testing.assert_allclose(
        [B1[5, 0], B1[7, 1], B1[9, 2], B1[11, 3]],
        [1.25, 19.145, 19.145, 35.286],
        atol=5e-4,
    )
    np.testing.assert_allclose(B2[[1, 3, 5], [0, 1, 2]], 1 / P.m)
    assert np.count_nonzero(B1) == 4 and np.count_nonzero(B2) == 3
    # (3.4): eight non-zeros, g in (2, 9) and -g in (4, 7) (1-based)
    assert np.count_nonzero(A) == 8 and A[1, 8] == P.g and A[3, 6] == -P.g


def test_a_does_not_depend_on_mass_and_is_nilpotent():
    A1 = linearize_hover(dataclasses.replace(P, m=0.7)).A
    A2 = linearize_hover(dataclasses.replace(P, m=1.0)).A
    np.testing.assert_array_equal(A1, A2)
    A3 = np.linalg.matrix_power(A1, 3)
    assert np.abs(A3).max() > 0 and np.abs(np.linalg.matrix_power(A1, 4)).max() == 0


# ---------------------------------------------------------------------------
# mixer and rotor speeds
# ---------------------------------------------------------------------------


def test_mixer_rows_follow_from_rotor_positions_and_spin_directions():
    # rotors 1..4: front-left, rear-left, rear-right, front-right, at (+-l, +-l); 1 and
    # 3 counter-clockwise
    pos = P.l * np.array([[1, 1, 0], [-1, 1, 0], [-1, -1, 0], [1, -1, 0]], dtype=float)
    ccw = np.array([True, False, True, False])
    M = mixer(P)
    for i in range(4):
        W = np.zeros(4)
        W[i] = 1.0  # unit squared speed on rotor i alone
        F = P.b * W[i]
        torque = np.cross(pos[i], [0, 0, F])
        torque[2] += (
            (-1.0 if ccw[i] else 1.0) * P.d * W[i]
        )  # reaction torque opposes the spin
        u = M @ W
        np.testing.assert_allclose(
            u, [F, torque[0] / P.l, torque[1] / P.l, torque[2]], atol=1e-15
        )
    # the text's pairings: roll 1&2 vs 3&4, pitch 1&4 vs 2&3, yaw 1&3 vs 2&4
    s = np.sign(M)
    assert s[1, 0] == s[1, 1] == -s[1, 2] == -s[1, 3]
    assert s[2, 0] == s[2, 3] == -s[2, 1] == -s[2, 2]
    assert s[3, 0] == s[3, 2] == -s[3, 1] == -s[3, 3]


def test_mixer_inverse_round_trip(rng):
    M = mixer(P)
    np.testing.assert_allclose(
        M @ (np.linalg.inv(M) @ np.eye(4)), np.eye(4), atol=1e-12
    )
    omega = rng.uniform(100, 500, size=(30, 4))
    u = rotor_inputs(omega, P)
    np.testing.assert_allclose(u, (omega**2) @ M.T)
    np.testing.assert_allclose(rotor_speeds(u, P), omega, rtol=1e-12)
    np.testing.assert_allclose(
        rotor_speeds_squared(u[0], P), np.linalg.solve(M, u[0]), rtol=1e-10
    )
    hover = rotor_speeds(hover_input(P), P)
    np.testing.assert_allclose(hover, np.sqrt(P.m * P.g / (4 * P.b)))


def test_gyroscopic_torque_is_minus_rate_cross_rotor_momentum(rng):
    omega = np.array(
        [300.0, 340.0, 310.0, 330.0]
    )  # rad/s, Omega_d = -300 + 340 - 310 + 330 = 60
    u = rotor_inputs(omega, P)
    x = np.zeros(12)
    x[[7, 9, 11]] = rng.normal(size=3)  # phidot, thetadot, psidot
    spin = np.array(
        [1, -1, 1, -1]
    )  # +1: angular velocity along +z_B (counter-clockwise from above)
    h = np.array([0, 0, P.Jr * spin @ omega])
    expected = -np.cross(x[[7, 9, 11]], h) / np.array([P.Ixx, P.Iyy, P.Izz])
    without = quadcopter(0, x, u, dataclasses.replace(P, Jr=0.0))
    delta = quadcopter(0, x, u, P) - without
    np.testing.assert_allclose(delta[[7, 9, 11]], expected, rtol=1e-10)
    assert abs(delta[7]) > 0  # the term is present


def test_constant_tilt_free_flight_matches_the_exact_solution():
    # level thrust m g, roll phi0, no torques: phi stays phi0, ydd = -g sin(phi0), zdd =
    # g (cos(phi0) - 1)
    phi0 = 0.1
    x0 = np.zeros(12)
    x0[6] = phi0
    t = np.linspace(0.0, 2.0, 201)
    X = rk4(lambda t, x: quadcopter(t, x, hover_input(P), P), x0, t)
    np.testing.assert_allclose(X[:, 2], -P.g * np.sin(phi0) * t**2 / 2, atol=1e-12)
    np.testing.assert_allclose(X[:, 4], P.g * (np.cos(phi0) - 1) * t**2 / 2, atol=1e-12)
    np.testing.assert_allclose(X[:, 6], phi0)


def test_batch_rows_equal_single_calls(rng):
    x = rng.normal(size=(5, 12))
    u = hover_input(P) + rng.normal(size=(5, 4)) * [1, 0.1, 0.1, 0.01]
    w = rng.normal(size=(5, 3))
    out = quadcopter(0, x, u, P, w=w)
    for k in range(5):
        np.testing.assert_allclose(out[k], quadcopter(0, x[k], u[k], P, w=w[k]))
    np.testing.assert_allclose(
        quadcopter(0, x, u[0], P)[2], quadcopter(0, x[2], u[0], P)
    )
    assert len(STATE_NAMES) == 12 and len(INPUT_NAMES) == 4


# ---------------------------------------------------------------------------
# bad input
# ---------------------------------------------------------------------------


def test_bad_input_is_reported_by_name():
    x, u = hover_state(), hover_input(P)
    with pytest.raises(DimensionError, match=r"x must have shape \(12,\) or \(m, 12\)"):
        quadcopter(0, np.zeros(11), u, P)
    with pytest.raises(DimensionError, match=r"u must have shape \(4,\)"):
        quadcopter(0, x, np.zeros(3), P)
    with pytest.raises(DimensionError, match=r"w must have shape \(3,\)"):
        quadcopter(0, x, u, P, w=np.zeros(2))
    with pytest.raises(DimensionError, match="batch sizes of x, u and w must agree"):
        quadcopter(0, np.zeros((3, 12)), np.zeros((2, 4)), P)
    with pytest.raises(ValueError, match="w must be finite"):
        quadcopter(0, x, u, P, w=[0.0, np.inf, 0.0])
    with pytest.raises(ValueError, match="x must be a numeric array"):
        quadcopter(0, ["a"] * 12, u, P)
    with pytest.raises(TypeError, match="params must be a QuadParams"):
        quadcopter(0, x, u, {"m": 0.8})
    with pytest.raises(
        QuadInputError, match=r"u is infeasible: it needs Omega_\d\^2 .* < 0"
    ):
        rotor_speeds([P.m * P.g, 10.0, 0.0, 0.0], P)  # needs W3 + W4 < 0
    with pytest.raises(QuadInputError, match="omega must be >= 0"):
        rotor_inputs([300.0, -300.0, 300.0, 300.0], P)
    with pytest.raises(DimensionError, match="position must have shape"):
        hover_state((0.0, 0.0))


@pytest.mark.parametrize(
    "field,value,msg",
    [
        ("m", 0.0, "m must be positive"),
        ("l", -0.3, "l must be positive"),
        ("Ixx", np.inf, "Ixx must be positive"),
        ("Jr", -1e-5, "Jr must be >= 0"),
        ("g", "9.81x", "g must be a real number"),
    ],
    ids=["m=0", "l<0", "Ixx=inf", "Jr<0", "g-str"],
)
def test_bad_parameters(field, value, msg):
    with pytest.raises(ValueError, match=msg):
        QuadParams(**{field: value})


def test_a_blow_up_is_reported_by_the_integrator_not_the_model():
    # a non-finite state passes through the model, so that rk4 can name the step
    assert np.isnan(quadcopter(0, np.full(12, np.nan), hover_input(P), P)).all()
    x0 = np.zeros(12)
    x0[7] = 1.0  # phidot = 1 rad/s, and a destabilizing "controller" u2 = +1e6 phidot
    f = lambda t, x: quadcopter(
        t,
        x,
        np.stack(
            [
                np.full(x.shape[:-1], P.m * P.g),
                1e6 * x[..., 7],
                0 * x[..., 7],
                0 * x[..., 7],
            ],
            axis=-1,
        ),
        P,
    )
    with pytest.raises(NonFiniteStateError, match="step"):
        rk4(f, x0, np.linspace(0.0, 10.0, 1001))
