"""Tests of the quadcopter design pieces (helpers/_quadcopter.py, second half).

Performance channels, gust scenarios, rotor limits, the closed-loop
simulation on the nonlinear model, the cascaded PID, the response metrics
and the closed-loop norms. Each test checks a defining property against an
independent computation: exact solutions of the nonlinear model, the matrix
exponential of the linearization, the Riccati solution of the LQR problem,
a dense frequency sweep, and signals whose metrics are known in closed form.
"""

import dataclasses

import numpy as np
import pytest
import scipy.linalg as sla

from helpers import DimensionError, rk4
from helpers.norms import hinf_norm as _hinf_norm
from helpers.quadcopter import (
    PERFORMANCE_OUTPUTS,
    PID_INITIAL_STATE,
    SCENARIOS,
    ClosedLoopResponse,
    GainSchedule,
    GustScenario,
    PIDGains,
    QuadParams,
    ResponseMetrics,
    closed_loop_norms,
    gust_scenario,
    hover_input,
    hover_state,
    linearize_hover,
    performance_channels,
    pid_closed_loop,
    pid_law,
    quadcopter,
    response_metrics,
    rotor_inputs,
    rotor_speed_limit,
    rotor_speeds_squared,
    saturate_rotors,
    simulate_pid,
    simulate_state_feedback,
)

P = QuadParams()
A, B1, B2 = linearize_hover(P)
CH = performance_channels(P)


def _lqr():
    """LQR gain and Riccati matrix for the channels' weights (Q = C'C, R = D'D; C'D =
    0)."""
    Q, R = CH.C2.T @ CH.C2, CH.D22.T @ CH.D22
    X = sla.solve_continuous_are(A, B1, Q, R)
    return -np.linalg.solve(R, B1.T @ X), X


K_LQR, X_LQR = _lqr()


# ---------------------------------------------------------------------------
# performance channels
# ---------------------------------------------------------------------------


def test_channels_are_variables_over_their_tolerances():
    tol_pos, tol_ang, tol_u = (
        np.array([0.1, 0.2, 0.3]),
        np.array([0.05, 0.1, 0.4]),
        np.array([2.0, 1.0, 0.5, 0.05]),
    )
    ch = performance_channels(
        P, position_tol=tol_pos, angle_tol=tol_ang, input_tol=tol_u
    )
    assert len(PERFORMANCE_OUTPUTS) == ch.C1.shape[0] == 10
    # a state deviation equal to its tolerance gives a unit entry in the row of that
    # name, nothing else
    names = ("x", "y", "z", "phi", "theta", "psi")
    state_index = {"x": 0, "y": 2, "z": 4, "phi": 6, "theta": 8, "psi": 10}
    for name, tol in zip(names, np.concatenate([tol_pos, tol_ang])):
        x = np.zeros(12)
        x[state_index[name]] = tol
        np.testing.assert_allclose(
            ch.C1 @ x, np.eye(10)[PERFORMANCE_OUTPUTS.index(name)], atol=1e-15
        )
    for j, tol in enumerate(tol_u):
        u = np.zeros(4)
        u[j] = tol
        np.testing.assert_allclose(ch.D12 @ u, np.eye(10)[6 + j], atol=1e-15)
    # velocities are not penalised; the wind has no feed-through; one output for all
    # three norms
    assert not ch.C1[:, [1, 3, 5, 7, 9, 11]].any()
    assert not ch.D11.any() and not ch.D31.any()
    for a, b in ((ch.C1, ch.C2), (ch.C1, ch.C3), (ch.D12, ch.D22), (ch.D12, ch.D32)):
        np.testing.assert_array_equal(a, b)
    # inputs and states are penalised separately (C'D = 0): the LQR reading of H2 holds
    assert not (ch.C2.T @ ch.D22).any()


def test_channels_give_a_regular_detectable_problem():
    # D12 full column rank (every input costs) and (A, C1) observable: the optima are
    # stabilising
    assert np.linalg.matrix_rank(CH.D12) == 4
    O = np.vstack([CH.C1 @ np.linalg.matrix_power(A, k) for k in range(12)])
    assert np.linalg.matrix_rank(O) == 12


def test_channels_do_not_depend_on_the_mass():
    ch_heavy = performance_channels(dataclasses.replace(P, m=1.0))
    for a, b in zip(CH, ch_heavy):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize(
    "kwargs, exc, match",
    [
        (dict(position_tol=-0.1), ValueError, "position_tol must be positive"),
        (
            dict(angle_tol=(0.1, 0.2)),
            DimensionError,
            r"angle_tol must be a number or have shape \(3,\)",
        ),
        (
            dict(input_tol=(1.0, np.nan, 1.0, 1.0)),
            ValueError,
            "input_tol must be finite",
        ),
    ],
    ids=["negative", "shape", "nan"],
)
def test_channels_reject_bad_tolerances(kwargs, exc, match):
    with pytest.raises(exc, match=match):
        performance_channels(P, **kwargs)


def test_channels_need_quad_params():
    with pytest.raises(TypeError, match="params must be a QuadParams"):
        performance_channels({"m": 0.8})


# ---------------------------------------------------------------------------
# gust scenarios
# ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "name, force, start, stop",
    [("scenario1", 0.4, 8.0, 9.0), ("scenario2", 0.9, 8.0, 12.0)],
    ids=["mild", "intense"],
)
def test_gust_is_a_rectangular_force_pulse_on_x(name, force, start, stop):
    s = gust_scenario(name)
    t = np.linspace(0.0, s.t_end, 200001)
    w = s(t)
    assert w.shape == (t.size, 3) and not w[:, 1:].any()
    on = (t >= start) & (t < stop)
    np.testing.assert_array_equal(w[on, 0], force)
    np.testing.assert_array_equal(w[~on, 0], 0.0)
    # its impulse (N s) is force x duration
    impulse = np.sum(0.5 * (w[1:, 0] + w[:-1, 0]) * np.diff(t))
    assert impulse == pytest.approx(force * (stop - start), rel=1e-4)
    assert s.breakpoints == (start, stop)
    np.testing.assert_array_equal(s.x0, np.zeros(12))


def test_nominal_scenario_is_the_pid_initial_condition_without_wind():
    s = gust_scenario("nominal")
    np.testing.assert_array_equal(s.x0, PID_INITIAL_STATE)
    assert s.breakpoints == () and not s(np.linspace(0, s.t_end, 101)).any()
    assert PID_INITIAL_STATE.shape == (12,) and PID_INITIAL_STATE[
        [10, 11]
    ].tolist() == [0.0, 0.0]
    assert set(SCENARIOS) == {"nominal", "scenario1", "scenario2"}


def test_gust_axis_magnitude_and_grid():
    s = gust_scenario("scenario2", axis="y", magnitude=-0.5, t_end=15.0)
    np.testing.assert_array_equal(s(9.0), [0.0, -0.5, 0.0])
    t = s.time_grid(0.01)
    assert t[0] == 0.0 and t[-1] == 15.0 and np.allclose(np.diff(t), 0.01)
    for b in s.breakpoints:
        assert np.min(np.abs(t - b)) < 1e-12
    with pytest.raises(ValueError, match="must divide the scenario's breakpoint"):
        gust_scenario("scenario1", t_end=18.0).time_grid(
            0.6
        )  # 18 = 30 h, but 9 s is not a multiple
    with pytest.raises(ValueError, match="name must be one of"):
        gust_scenario("scenario3")
    with pytest.raises(ValueError, match="axis must be one of"):
        gust_scenario("scenario1", axis="w")


# ---------------------------------------------------------------------------
# rotor limits
# ---------------------------------------------------------------------------


def test_rotor_speed_limit_gives_the_thrust_to_weight_ratio():
    for tw in (1.5, 2.0, 3.0):
        om = rotor_speed_limit(P, tw)
        assert rotor_inputs(np.full(4, om), P)[0] == pytest.approx(
            tw * P.m * P.g, rel=1e-12
        )
    with pytest.raises(ValueError, match="thrust_to_weight must be > 1"):
        rotor_speed_limit(P, 0.9)


def test_saturate_rotors_is_a_projection_onto_feasible_inputs(rng):
    om = rotor_speed_limit(P)
    u = hover_input(P) + rng.normal(scale=[4.0, 3.0, 3.0, 0.1], size=(500, 4))
    ua = saturate_rotors(u, P, om)
    W = rotor_speeds_squared(ua, P)
    assert W.min() >= -1e-6 and W.max() <= om**2 * (1 + 1e-12)
    np.testing.assert_allclose(
        saturate_rotors(ua, P, om), ua, rtol=1e-12, atol=1e-12
    )  # idempotent
    feasible = (rotor_speeds_squared(u, P) >= 0).all(axis=1) & (
        rotor_speeds_squared(u, P) <= om**2
    ).all(axis=1)
    assert feasible.any() and (~feasible).any()
    np.testing.assert_allclose(
        ua[feasible], u[feasible], rtol=1e-12
    )  # feasible commands pass unchanged
    assert np.abs(ua[~feasible] - u[~feasible]).max(axis=1).min() > 0


# ---------------------------------------------------------------------------
# closed-loop simulation of state feedback
# ---------------------------------------------------------------------------


def test_hover_is_an_equilibrium_of_the_closed_loop():
    x_eq = hover_state((1.0, -2.0, 3.0), psi=0.0)
    r = simulate_state_feedback(P, K_LQR, np.linspace(0, 2, 201), x_eq, x_eq=x_eq)
    np.testing.assert_allclose(r.x, np.broadcast_to(x_eq, r.x.shape), atol=1e-12)
    np.testing.assert_allclose(
        r.u, np.broadcast_to(hover_input(P), r.u.shape), atol=1e-12
    )


def test_small_deviations_follow_the_linear_closed_loop_to_second_order(rng):
    v = rng.normal(size=12)
    v /= np.linalg.norm(v)
    t = np.linspace(0.0, 3.0, 601)
    Acl = A + B1 @ K_LQR
    exact = np.stack([sla.expm(Acl * tk) @ v for tk in t])
    gaps = []
    for eps in (0.02, 0.01):
        r = simulate_state_feedback(P, K_LQR, t, eps * v)
        gaps.append(np.abs(r.x - eps * exact).max())
    # nonlinear minus linear is O(eps^2): halving eps divides the gap by about 4
    assert 3.5 < gaps[0] / gaps[1] < 4.5
    assert gaps[1] < 0.01 * 0.01  # and small in absolute terms


def test_batches_callables_and_schedules_agree_with_single_runs(rng):
    t = np.linspace(0.0, 2.0, 201)
    x0 = hover_state() + 0.05 * rng.normal(size=(3, 12))
    Ks = np.stack([K_LQR, 0.7 * K_LQR, 1.3 * K_LQR])
    batch = simulate_state_feedback(P, Ks, t, x0)
    assert (
        batch.batch == 3
        and batch.x.shape == (201, 3, 12)
        and batch.u.shape == (201, 3, 4)
    )
    for i in range(3):
        single = simulate_state_feedback(P, Ks[i], t, x0[i])
        np.testing.assert_allclose(batch.member(i).x, single.x, rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(batch.member(i).u, single.u, rtol=1e-12, atol=1e-14)

    class Switch:  # a memoryless schedule: one gain before t = 1 s, another after
        def gain(self, t, x):
            return K_LQR if t < 1.0 else 0.7 * K_LQR

    assert isinstance(Switch(), GainSchedule)
    sw = simulate_state_feedback(P, Switch(), t, x0[0])
    k1 = int(np.flatnonzero(t == 1.0)[0])
    first = simulate_state_feedback(P, K_LQR, t[: k1 + 1], x0[0])
    second = simulate_state_feedback(P, 0.7 * K_LQR, t[k1:], first.x[-1])
    np.testing.assert_allclose(sw.x[:k1], first.x[:k1], rtol=1e-13, atol=1e-15)
    # the switch falls on a grid point: stages at t = 1 s of the step ending there use
    # the second gain
    assert np.abs(sw.x[k1:] - second.x).max() < 1e-4

    class DeclaredSwitch(
        Switch
    ):  # the same schedule, telling the simulation where it jumps
        breakpoints = (1.0,)

    exact = simulate_state_feedback(P, DeclaredSwitch(), t, x0[0])
    np.testing.assert_allclose(exact.x[: k1 + 1], first.x, rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(exact.x[k1:], second.x, rtol=1e-12, atol=1e-14)
    fn = simulate_state_feedback(P, lambda t_, x_: K_LQR, t, x0[0])
    np.testing.assert_allclose(
        fn.x, simulate_state_feedback(P, K_LQR, t, x0[0]).x, rtol=1e-13, atol=1e-15
    )


def test_piecewise_wind_is_integrated_exactly():
    # open loop at hover thrust (K = 0): the gust gives xddot = F/m on [8, 12), a
    # parabola; RK4 is exact
    s = gust_scenario("scenario2")
    t = s.time_grid(0.01)
    r = simulate_state_feedback(P, np.zeros((4, 12)), t, s.x0, w=s)
    F, t0, t1 = 0.9, 8.0, 12.0
    tau = np.clip(t, t0, t1) - t0
    v = F / P.m * tau
    x = F / P.m * tau**2 / 2 + F / P.m * (t1 - t0) * np.maximum(t - t1, 0.0)
    np.testing.assert_allclose(r.x[:, 1], v, atol=1e-12)
    np.testing.assert_allclose(r.x[:, 0], x, atol=1e-11)
    np.testing.assert_array_equal(r.w, s(t))
    # the same force as a plain function (no breakpoints) is only first-order accurate
    # at the jumps
    plain = simulate_state_feedback(P, np.zeros((4, 12)), t, s.x0, w=lambda tk: s(tk))
    assert np.abs(plain.x[:, 0] - x).max() > 1e-6


def test_constant_wind_gives_the_linear_static_offset():
    F = np.array([0.05, -0.03, 0.02])  # N
    t = np.linspace(0.0, 15.0, 1501)
    r = simulate_state_feedback(P, K_LQR, t, w=lambda tk: F)
    x_ss = -np.linalg.solve(A + B1 @ K_LQR, B2 @ F)
    # to first order in F: the nonlinear offset differs by a relative O(|F| / m g) =
    # O(1e-2)
    np.testing.assert_allclose(r.x[-1], x_ss, atol=1e-2 * np.abs(x_ss).max())


def test_one_wind_per_batch_member():
    s1, s2 = gust_scenario("scenario1"), gust_scenario("scenario2")
    t = s2.time_grid(0.02)
    both = simulate_state_feedback(P, np.stack([K_LQR, K_LQR]), t, w=[s1, s2])
    for i, s in enumerate((s1, s2)):
        alone = simulate_state_feedback(P, K_LQR, t, w=s)
        np.testing.assert_allclose(both.member(i).x, alone.x, rtol=1e-12, atol=1e-15)
        np.testing.assert_array_equal(both.member(i).w, s(t))
    with pytest.raises(DimensionError, match="one per batch member"):
        simulate_state_feedback(P, np.stack([K_LQR, K_LQR]), t, w=[s1])
    # gust scenarios and None are evaluated for the whole batch at once; a plain
    # callable member
    # takes the general path: both give each member its own wind
    const = lambda tk: np.array([0.0, 0.1, 0.0])  # noqa: E731
    for winds in ([s1, None, s2], [s1, const, None]):
        mixed = simulate_state_feedback(P, np.stack([K_LQR] * 3), t, w=winds)
        for i, wi in enumerate(winds):
            alone = simulate_state_feedback(P, K_LQR, t, w=wi)
            np.testing.assert_allclose(
                mixed.member(i).x, alone.x, rtol=1e-12, atol=1e-15
            )
            np.testing.assert_array_equal(mixed.member(i).w, alone.w)


def test_time_varying_mass_and_scheduled_feed_forward():
    t = np.linspace(0.0, 2.0, 201)
    heavy = dataclasses.replace(P, m=1.0)
    # the plant is heavier than the feed-forward assumes: free fall at (m0/m1 - 1) g,
    # exactly
    r = simulate_state_feedback(P, np.zeros((4, 12)), t, plant_params=heavy)
    np.testing.assert_allclose(
        r.x[:, 4], (P.m / heavy.m - 1.0) * P.g * t**2 / 2, atol=1e-12
    )
    # mass changing at t = 1 s with a feed-forward that follows it: hover is kept
    # exactly
    mass = lambda tk: P if tk < 1.0 else heavy  # noqa: E731
    r2 = simulate_state_feedback(
        P,
        np.zeros((4, 12)),
        t,
        plant_params=mass,
        u_eq=lambda tk: hover_input(mass(tk)),
    )
    assert np.abs(r2.x).max() < 1e-12
    np.testing.assert_allclose(r2.u_eq[-1], hover_input(heavy))


HEAVY = dataclasses.replace(P, m=1.0)


class _Jump:
    """``before`` for t < 1 s and ``after`` from 1 s on (right-continuous), declaring
    the jump as a breakpoint."""

    breakpoints = (1.0,)

    def __init__(self, before, after):
        self.before, self.after = before, after

    def __call__(self, t):
        return self.before if t < 1.0 else self.after

    def gain(self, t, x):  # as a GainSchedule
        return self(t)


# which input jumps at t = 1 s: the simulate_state_feedback keyword, and the two
# constant values
_JUMPS = {
    "mass": ("plant_params", P, HEAVY),
    "feed-forward": (
        "u_eq",
        hover_input(P),
        hover_input(P) + np.array([0.5, 0.02, -0.02, 0.001]),
    ),
    "gain": ("K", K_LQR, 0.7 * K_LQR),
}


def _run(kind, t, x0, value):
    key, _, _ = _JUMPS[kind]
    kwargs = {"K": K_LQR, key: value}
    return simulate_state_feedback(P, kwargs.pop("K"), t, x0, **kwargs)


@pytest.mark.parametrize("kind", list(_JUMPS), ids=list(_JUMPS))
def test_a_jump_on_the_grid_keeps_the_fourth_order(kind):
    # Reference: the same closed loop in two pieces, each with a constant input (no jump
    # inside), on a
    # grid 16 times finer. With the jump declared as a breakpoint every Runge-Kutta
    # stage of a step sees
    # the value of that step, and the error at t = 2 s falls like h^4 (a stage at t = 1
    # s seeing the new
    # value would make it O(h): slope 1).
    _, before, after = _JUMPS[kind]
    x0 = np.array(PID_INITIAL_STATE)
    fine = np.linspace(0.0, 1.0, 1601)
    x1 = _run(kind, fine, x0, before).x[-1]
    ref = _run(kind, fine + 1.0, x1, after).x[-1]
    hs = np.array([0.04, 0.02, 0.01])
    errs = [
        np.abs(
            _run(
                kind,
                np.linspace(0.0, 2.0, round(2.0 / h) + 1),
                x0,
                _Jump(before, after),
            ).x[-1]
            - ref
        ).max()
        for h in hs
    ]
    order = np.polyfit(np.log(hs), np.log(errs), 1)[0]
    assert 3.6 < order < 4.4, (order, errs)


def test_one_plant_per_batch_member():
    t = gust_scenario("scenario1").time_grid(0.02)
    plants = [P, HEAVY, _Jump(P, HEAVY)]
    x0 = np.stack([PID_INITIAL_STATE, hover_state(), 0.5 * PID_INITIAL_STATE])
    s1 = gust_scenario("scenario1")
    both = simulate_state_feedback(
        P, np.stack([K_LQR, 0.8 * K_LQR, K_LQR]), t, x0, w=s1, plant_params=plants
    )
    pid = simulate_pid(P, t, x0, w=s1, plant_params=plants)
    for i, (q, Ki) in enumerate(zip(plants, (K_LQR, 0.8 * K_LQR, K_LQR))):
        alone = simulate_state_feedback(P, Ki, t, x0[i], w=s1, plant_params=q)
        np.testing.assert_allclose(both.member(i).x, alone.x, rtol=1e-12, atol=1e-14)
        alone_pid = simulate_pid(P, t, x0[i], w=s1, plant_params=q)
        np.testing.assert_allclose(pid.member(i).x, alone_pid.x, rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(
            pid.member(i).controller_state,
            alone_pid.controller_state,
            rtol=1e-12,
            atol=1e-14,
        )
    # the heavy plant sinks under the 0.8 kg feed-forward; the others only start from
    # their own states
    assert both.member(1).x[-1, 4] < -0.05
    with pytest.raises(DimensionError, match="one per batch member"):
        simulate_state_feedback(P, np.stack([K_LQR, K_LQR]), t, plant_params=plants)
    with pytest.raises(TypeError, match=r"plant_params\[1\] must be a QuadParams"):
        simulate_pid(P, t, x0, plant_params=[P, "heavy", P])


def test_rotor_limits_keep_the_applied_input_feasible():
    om = rotor_speed_limit(P)
    s = gust_scenario("nominal")
    t = np.linspace(0.0, 1.0, 201)
    r = simulate_state_feedback(P, 5.0 * K_LQR, t, s.x0, omega_max=om)
    W_cmd, W = rotor_speeds_squared(r.u_cmd, P), rotor_speeds_squared(r.u, P)
    assert (W_cmd.min() < 0) or (
        W_cmd.max() > om**2
    )  # the command does violate the limits
    assert W.min() >= -1e-6 and W.max() <= om**2 * (1 + 1e-12)
    assert r.omega_max == om


@pytest.mark.parametrize(
    "kwargs, exc, match",
    [
        (dict(K=np.zeros((4, 11))), DimensionError, r"K must have shape \(4, 12\)"),
        (dict(x0=np.zeros(11)), DimensionError, r"x0 must have shape \(12,\)"),
        (dict(x_eq=np.zeros(3)), DimensionError, r"x_eq must have shape \(12,\)"),
        (dict(omega_max=-1.0), ValueError, "omega_max must be positive"),
        (
            dict(w=gust_scenario("scenario1"), t=np.linspace(0, 10, 7)),
            ValueError,
            "breakpoints must lie on the time grid",
        ),
        (dict(plant_params="heavy"), TypeError, "plant_params must be a QuadParams"),
        (
            dict(plant_params=_Jump(P, HEAVY), t=np.linspace(0, 10, 7)),
            ValueError,
            "plant_params.breakpoints must lie on the time grid",
        ),
    ],
    ids=[
        "K",
        "x0",
        "x_eq",
        "omega_max",
        "breakpoints",
        "plant_params",
        "plant-breakpoints",
    ],
)
def test_simulation_rejects_bad_arguments(kwargs, exc, match):
    args = dict(K=K_LQR, t=np.linspace(0, 10, 101))
    args.update(kwargs)
    K, t = args.pop("K"), args.pop("t")
    with pytest.raises(exc, match=match):
        simulate_state_feedback(P, K, t, **args)


# ---------------------------------------------------------------------------
# the cascaded PID
# ---------------------------------------------------------------------------


def _fd_jacobian(f, s0, eps=1e-6):
    return np.column_stack(
        [
            (f(0.0, s0 + eps * e) - f(0.0, s0 - eps * e)) / (2 * eps)
            for e in np.eye(s0.size)
        ]
    )


def test_pid_holds_hover_and_is_the_closed_loop_it_claims(rng):
    u, e = pid_law(hover_state(), np.zeros(6), P)
    np.testing.assert_allclose(u, hover_input(P), atol=1e-15)
    np.testing.assert_array_equal(e, np.zeros(6))
    f = pid_closed_loop(P)
    s = np.concatenate([hover_state(), np.zeros(6)]) + 0.1 * rng.normal(size=18)
    u, e = pid_law(s[:12], s[12:], P)
    np.testing.assert_allclose(
        f(0.0, s), np.concatenate([quadcopter(0.0, s[:12], u, P), e]), rtol=1e-14
    )


@pytest.mark.parametrize("literal", [False, True], ids=["with-1/g", "literal"])
def test_pid_law_is_the_cascade_of_its_docstring(rng, literal):
    # the law written out one scalar at a time, as in pid_law's docstring, for a batch
    # of random states
    k = PIDGains(
        kp_pos=1.5,
        ki_pos=0.2,
        kd_pos=3.0,
        kp_z=30.0,
        ki_z=10.0,
        kd_z=8.0,
        kp_att=12.0,
        ki_att=0.4,
        kd_att=1.2,
    )
    ref = (0.3, -0.2, 1.0, 0.4)
    x, xi = 0.3 * rng.normal(size=(5, 12)), rng.normal(size=(5, 6))
    u, e = pid_law(x, xi, P, k, ref, literal=literal)
    scale = 1.0 if literal else 1.0 / P.g
    for i in range(5):
        s, z = x[i], xi[i]
        ex, ey, ez = ref[0] - s[0], ref[1] - s[2], ref[2] - s[4]
        ux = k.kp_pos * ex + k.ki_pos * z[0] - k.kd_pos * s[1]
        uy = k.kp_pos * ey + k.ki_pos * z[1] - k.kd_pos * s[3]
        phi_d = scale * (ux * np.sin(s[10]) - uy * np.cos(s[10]))
        theta_d = scale * (ux * np.cos(s[10]) + uy * np.sin(s[10]))
        e_att = (phi_d - s[6], theta_d - s[8], ref[3] - s[10])
        u1 = (P.m * P.g + k.kp_z * ez + k.ki_z * z[2] - k.kd_z * s[5]) / (
            np.cos(s[6]) * np.cos(s[8])
        )
        u_att = [
            k.kp_att * e_att[j] + k.ki_att * z[3 + j] - k.kd_att * s[7 + 2 * j]
            for j in range(3)
        ]
        np.testing.assert_allclose(u[i], [u1, *u_att], rtol=1e-13, atol=1e-13)
        np.testing.assert_allclose(e[i], [ex, ey, ez, *e_att], rtol=1e-13, atol=1e-13)
        u_one, e_one = pid_law(s, z, P, k, ref, literal=literal)
        np.testing.assert_array_equal(u_one, u[i])
        np.testing.assert_array_equal(e_one, e[i])


def test_pid_is_locally_stable_and_unstable_without_the_factor_one_over_g():
    s_eq = np.zeros(18)
    eig = np.linalg.eigvals(_fd_jacobian(pid_closed_loop(P), s_eq))
    eig_lit = np.linalg.eigvals(_fd_jacobian(pid_closed_loop(P, literal=True), s_eq))
    assert eig.real.max() < 0 < eig_lit.real.max()


def test_simulate_pid_is_rk4_on_the_pid_closed_loop_with_wind():
    s = gust_scenario("scenario1")
    t = s.time_grid(0.02)
    r = simulate_pid(P, t, s.x0, w=s)
    # reference: the same equations integrated in two pieces around each jump, by hand
    s0 = np.zeros(18)
    pieces = [
        (0.0, 8.0, np.zeros(3)),
        (8.0, 9.0, np.array([0.4, 0, 0])),
        (9.0, 20.0, np.zeros(3)),
    ]
    ref = [s0[None]]
    for a, b, F in pieces:
        tt = t[(t >= a - 1e-12) & (t <= b + 1e-12)]
        S = rk4(pid_closed_loop(P, w=lambda tk, F=F: F), ref[-1][-1], tt)
        ref.append(S[1:])
    S_ref = np.concatenate(ref)
    np.testing.assert_allclose(r.x, S_ref[:, :12], rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(
        r.controller_state, S_ref[:, 12:], rtol=1e-12, atol=1e-14
    )
    # the integrators remove the static error of the gust: back near the origin at the
    # end
    assert abs(r.x[-1, 0]) < 0.2 * np.abs(r.x[:, 0]).max()
    assert isinstance(PIDGains().kp_pos, float)


# ---------------------------------------------------------------------------
# response metrics
# ---------------------------------------------------------------------------


def _response(t, x, u):
    return ClosedLoopResponse(
        t=t,
        x=x,
        u=u,
        u_cmd=u,
        u_eq=np.broadcast_to(hover_input(P), u.shape),
        w=np.zeros((t.size, 3)),
        x_eq=hover_state(),
        params=P,
    )


def test_metrics_of_signals_known_in_closed_form():
    T, f = 10.0, 1.5  # s, Hz
    t = np.linspace(0.0, T, 100001)
    a, phi0, th0 = 0.2, 0.1, -0.2
    x = np.zeros((t.size, 12))
    x[:, 0] = a * np.cos(2 * np.pi * f * t)
    x[:, 6], x[:, 8] = phi0, th0
    du = np.zeros((t.size, 4))
    du[:, 1] = 0.5 * np.cos(2 * np.pi * f * t)  # u2, N
    du[:, 3] = 0.02 * np.sin(2 * np.pi * f * t)  # u4, N m
    m = response_metrics(_response(t, x, hover_input(P) + du))
    assert isinstance(m, ResponseMetrics) and set(dict(m)) == set(
        m.__dataclass_fields__
    )
    assert m.peak_position_error == pytest.approx(a, rel=1e-6)
    assert m.rms_position_error == pytest.approx(a / np.sqrt(2), rel=1e-4)
    assert m.peak_tilt == pytest.approx(
        np.arccos(np.cos(phi0) * np.cos(th0)), rel=1e-12
    )
    assert m.control_energy == pytest.approx((0.5**2 + 0.02**2) * T / 2, rel=1e-4)
    assert m.input_rms_frequency == pytest.approx(f, rel=1e-3)
    assert m.peak_roll_torque == pytest.approx(P.l * 0.5, rel=1e-9)
    assert m.peak_pitch_torque == 0.0 and m.peak_yaw_torque == pytest.approx(
        0.02, rel=1e-6
    )
    W = rotor_speeds_squared(hover_input(P) + du, P)
    assert m.peak_rotor_speed == pytest.approx(np.sqrt(W.max()), rel=1e-12)
    assert m.min_rotor_speed_squared == pytest.approx(W.min(), rel=1e-12)
    assert np.isnan(m.settling_time)  # still oscillating at the end


def test_settling_time_of_an_exponential_decay():
    t = np.linspace(0.0, 10.0, 100001)
    x = np.zeros((t.size, 12))
    x[:, 2] = 0.1 * np.exp(-t)
    u = np.broadcast_to(hover_input(P), (t.size, 4)).copy()
    m = response_metrics(_response(t, x, u), band=0.01)
    assert m.settling_time == pytest.approx(np.log(10.0), abs=2e-4)
    assert (
        response_metrics(_response(t, x, u), band=0.01, since=5.0).settling_time == 0.0
    )
    assert m.control_energy == 0.0 and m.input_rms_frequency == 0.0


def test_metrics_want_a_single_response():
    r = simulate_state_feedback(P, np.stack([K_LQR, K_LQR]), np.linspace(0, 1, 11))
    with pytest.raises(ValueError, match=r"member\(i\)"):
        response_metrics(r)
    with pytest.raises(ValueError, match="band must be positive"):
        response_metrics(r.member(0), band=0.0)
    with pytest.raises(IndexError, match="i must be in"):
        r.member(2)


# ---------------------------------------------------------------------------
# closed-loop norms
# ---------------------------------------------------------------------------


def test_h2_norm_of_the_lqr_gain_is_the_riccati_value():
    n = closed_loop_norms(K_LQR, P)
    assert n.h2 == pytest.approx(np.sqrt(np.trace(B2.T @ X_LQR @ B2)), rel=1e-9)
    assert n.spectral_abscissa < 0


def test_hinf_norm_matches_a_dense_frequency_sweep_and_the_hamiltonian_test():
    n = closed_loop_norms(K_LQR, P)
    Acl, Ccl = A + B1 @ K_LQR, CH.C1 + CH.D12 @ K_LQR
    ws = np.concatenate([[0.0], np.logspace(-3, 3, 4000)])
    sig = [
        np.linalg.svd(
            Ccl @ np.linalg.solve(1j * w * np.eye(12) - Acl, B2), compute_uv=False
        )[0]
        for w in ws
    ]
    assert max(sig) <= n.hinf * (1 + 1e-6)
    assert max(sig) >= n.hinf * (1 - 1e-3)

    def imaginary_eigs(g):
        H = np.block([[Acl, B2 @ B2.T / g], [-Ccl.T @ Ccl / g, -Acl.T]])
        lam = np.linalg.eigvals(H)
        return np.sum(np.abs(lam.real) < 1e-8 * np.abs(lam).max())

    assert imaginary_eigs(1.001 * n.hinf) == 0 and imaginary_eigs(0.999 * n.hinf) > 0


@pytest.mark.parametrize(
    "a, c, d, expect",
    [(2.0, 1.0, 0.0, 0.5), (0.5, 2.5, 1.0, 6.0), (4.0, -3.5, 1.0, 1.0)],
    ids=["1/(s+2)", "(s+3)/(s+0.5)", "(s+0.5)/(s+4)"],
)
def test_hinf_norm_of_first_order_systems(a, c, d, expect):
    # G(s) = d + c/(s + a): |G| is monotone in the frequency, so the peak is |G(0)| or
    # |G(inf)| = |d|
    G, _ = _hinf_norm(
        np.array([[-a]]), np.array([[1.0]]), np.array([[c]]), np.array([[d]])
    )
    assert G == pytest.approx(expect, rel=1e-6)


def test_norms_of_an_unstable_loop_are_infinite():
    n = closed_loop_norms(np.zeros((4, 12)), P)
    assert n.hinf == np.inf and n.h2 == np.inf and n.spectral_abscissa >= 0
    with pytest.raises(DimensionError, match=r"K must have shape \(4, 12\)"):
        closed_loop_norms(np.zeros((12, 4)), P)


def test_gust_scenario_is_frozen():
    s = gust_scenario("scenario1")
    assert isinstance(s, GustScenario)
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.start = 3.0  # type: ignore[misc]
    with pytest.raises(ValueError):
        s.force[0] = 1.0
