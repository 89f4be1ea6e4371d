"""Tests of helpers.scheduling: the mass polytope, scaled robust designs, the scheduler,
mass profiles.

Each test checks a defining property: the polytope is exact in 1/m; the H2
optimum in scaled coordinates is the Riccati (LQR) gain in physical ones; a
robust bound is met by norms recomputed without the LMI solver at the vertices
and between them; the state machine's state always lies in its active mass
range; a measured-mass feed-forward keeps hover an equilibrium across mass
drops while a fixed one leaves the altitude offset the DC gain predicts.
"""

import dataclasses

import numpy as np
import pytest
import scipy.linalg as sla

from helpers import DimensionError
from helpers.quadcopter import (
    GainSchedule,
    QuadParams,
    closed_loop_norms,
    gust_scenario,
    hover_input,
    linearize_hover,
    performance_channels,
    simulate_state_feedback,
)
from helpers.scheduling import (
    MASS_RANGE,
    PAYLOAD_PROFILE,
    SCHEDULE_INTERVALS,
    SCHEDULE_THRESHOLDS,
    GainScheduler,
    MassProfile,
    ScheduledGain,
    SchedulingError,
    mass_polytope,
    robust_design,
    scaled_design,
)

P = QuadParams()
CH = performance_channels(P)


def _lqr(m):
    """H2-optimal gain at mass m from the Riccati equation (Q = C'C, R = D'D, C'D =
    0)."""
    A, B1, _ = linearize_hover(dataclasses.replace(P, m=m))
    Q, R = CH.C2.T @ CH.C2, CH.D22.T @ CH.D22
    X = sla.solve_continuous_are(A, B1, Q, R)
    return -np.linalg.solve(R, B1.T @ X)


# ---------------------------------------------------------------------------
# polytope
# ---------------------------------------------------------------------------


def test_polytope_is_exact_in_inverse_mass():
    (A0, A1), (B0, B1), (W0, W1) = mass_polytope(P, MASS_RANGE)
    assert np.array_equal(A0, A1)
    lo, hi = MASS_RANGE
    for m in np.linspace(lo, hi, 7):
        a = (1 / lo - 1 / m) / (1 / lo - 1 / hi)
        assert 0.0 <= a <= 1.0
        L = linearize_hover(dataclasses.replace(P, m=m))
        np.testing.assert_allclose(L.B1, (1 - a) * B0 + a * B1, atol=1e-14)
        np.testing.assert_allclose(L.B2, (1 - a) * W0 + a * W1, atol=1e-14)
    # the weight linear in m would not reproduce the model in between
    m = 0.85
    a_lin = (m - lo) / (hi - lo)
    assert not np.allclose(
        linearize_hover(dataclasses.replace(P, m=m)).B1, (1 - a_lin) * B0 + a_lin * B1
    )


def test_polytope_rejects_bad_masses():
    with pytest.raises(SchedulingError, match="masses must be positive"):
        mass_polytope(P, (0.7, -1.0))
    with pytest.raises(TypeError, match="QuadParams"):
        mass_polytope("p", (0.7,))


# ---------------------------------------------------------------------------
# scaled robust designs
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("m", [0.7, 1.0])
def test_nominal_h2_design_is_the_riccati_gain(m):
    # The H2 optimum is the LQR gain on the modes the wind excites, so the scaled design
    # must undo
    # its scaling exactly there. The wind does not reach the yaw loop (B2 has no yaw
    # row): its two
    # gains K[3, 10:] do not enter the norm and are only required to stabilize.
    d = robust_design("h2", P, (m,))
    K = _lqr(m)
    np.testing.assert_allclose(d.K[:3], K[:3], rtol=2e-3, atol=2e-3)
    np.testing.assert_allclose(d.K[3, :10], 0.0, atol=1e-6)
    A, B1, _ = linearize_hover(dataclasses.replace(P, m=m))
    assert np.linalg.eigvals(A + B1 @ d.K).real.max() < 0
    assert d.norm == pytest.approx(
        closed_loop_norms(_lqr(m), dataclasses.replace(P, m=m)).h2, rel=1e-3
    )


def test_scaling_does_not_change_the_h2_optimum():
    A, B1, B2 = mass_polytope(P, (0.8,))
    plain = scaled_design(
        "h2", A[0], B1[0], B2[0], CH, scaling=(np.ones(12), np.ones(4))
    )
    scaled = scaled_design("h2", A[0], B1[0], B2[0], CH)
    assert plain.norm == pytest.approx(scaled.norm, rel=1e-4)
    np.testing.assert_allclose(
        plain.K[:3], scaled.K[:3], rtol=2e-3, atol=2e-3
    )  # yaw row: see above


@pytest.fixture(scope="module")
def robust_hinf():
    return robust_design("hinf", P, MASS_RANGE)


@pytest.fixture(scope="module")
def robust_h2():
    return robust_design("h2", P, MASS_RANGE)


def test_robust_bounds_hold_on_a_mass_grid(robust_hinf, robust_h2):
    for m in np.linspace(*MASS_RANGE, 7):
        pm = dataclasses.replace(P, m=m)
        n_inf = closed_loop_norms(robust_hinf.K, pm)
        n_2 = closed_loop_norms(robust_h2.K, pm)
        assert n_inf.spectral_abscissa < 0 and n_2.spectral_abscissa < 0
        assert n_inf.hinf <= robust_hinf.norm * (1 + 1e-6)
        assert n_2.h2 <= robust_h2.norm * (1 + 1e-6)


def test_robust_design_certificate_in_physical_coordinates(robust_hinf):
    # P = X^-1 is a common Lyapunov matrix of the closed loops at both vertices
    A, B1, _ = mass_polytope(P, MASS_RANGE)
    Pm = robust_hinf.P
    assert np.linalg.eigvalsh(Pm).min() > 0
    for Ai, Bi in zip(A, B1):
        Acl = Ai + Bi @ robust_hinf.K
        assert np.linalg.eigvalsh(Acl.T @ Pm + Pm @ Acl).max() < 0
    # the back-off: 5 % above the infimum, which no gain beats at the lightest vertex
    assert robust_hinf.norm == pytest.approx(1.05 * robust_hinf.optimum, rel=1e-6)
    assert closed_loop_norms(
        robust_hinf.K, dataclasses.replace(P, m=MASS_RANGE[0])
    ).hinf >= robust_hinf.optimum * (1 - 1e-3)


def test_robust_bound_is_no_better_than_a_vertex_optimum(robust_h2):
    for m in MASS_RANGE:
        assert robust_h2.norm >= closed_loop_norms(
            _lqr(m), dataclasses.replace(P, m=m)
        ).h2 * (1 - 1e-6)


def test_repeated_vertex_masses_are_dropped():
    d = robust_design("l1", P, (0.7, 0.7))
    assert d.masses == (0.7,) and d.options == {"lam": 0.5}


def test_design_option_errors():
    with pytest.raises(SchedulingError, match="kind must be one of"):
        robust_design("h3", P, (0.8,))
    with pytest.raises(SchedulingError, match="unknown options"):
        robust_design("h2", P, (0.8,), gamma=2.0)
    with pytest.raises(SchedulingError, match="takes none"):
        robust_design("h2", P, (0.8,), lam=0.5)
    A, B1, B2 = mass_polytope(P, (0.8,))
    with pytest.raises(SchedulingError, match="needs the decay rate"):
        scaled_design("l1", A[0], B1[0], B2[0], CH)
    with pytest.raises(SchedulingError, match="scaling must be positive"):
        scaled_design("h2", A[0], B1[0], B2[0], CH, scaling=(np.ones(11), np.ones(4)))
    with pytest.raises(TypeError, match="PerformanceChannels"):
        scaled_design("h2", A[0], B1[0], B2[0], CH._asdict())


# ---------------------------------------------------------------------------
# the state machine
# ---------------------------------------------------------------------------


def test_scheduler_visits_the_four_gains_on_the_payload_profile():
    t = np.linspace(0.0, 20.0, 2001)
    modes = GainScheduler().run(PAYLOAD_PROFILE(t))
    assert list(np.unique(modes)) == [0, 1, 2, 3]
    # mode k is active on the k-th constant piece
    for m, q in zip(PAYLOAD_PROFILE.masses, (0, 1, 2, 3)):
        assert np.all(modes[PAYLOAD_PROFILE(t) == m] == q)
    # and every mode's design interval contains the mass where it is used
    for q in range(4):
        lo, hi = SCHEDULE_INTERVALS[q]
        used = PAYLOAD_PROFILE(t)[modes == q]
        assert np.all((used >= lo - 1e-12) & (used <= hi + 1e-12))


def test_without_hysteresis_the_machine_is_memoryless(rng):
    s = GainScheduler(hysteresis=0.0)
    m = rng.uniform(0.65, 1.05, 500)
    np.testing.assert_array_equal(s.run(m), [s.select(mk) for mk in m])


def test_state_stays_in_its_active_range(rng):
    # State i is only used for masses in (s_i, s_{i-1} + h]
    s = GainScheduler(hysteresis=0.01)
    th = (np.inf,) + tuple(s.thresholds) + (-np.inf,)
    m = np.clip(
        np.cumsum(rng.normal(0, 0.01, 3000)) * 0.05
        + 0.85
        + 0.12 * np.sin(np.arange(3000) / 200),
        0.6,
        1.1,
    )
    q = s.run(m)
    hi = np.array([th[i] + (s.hysteresis if i > 0 else 0.0) for i in q])
    lo = np.array([th[i + 1] for i in q])
    assert np.all((m > lo) & (m <= hi))


def test_hysteresis_prevents_chattering(rng):
    m = 0.8 + rng.normal(
        0.0, 0.002, 1000
    )  # a noisy measurement at a threshold (2 g rms)
    plain = GainScheduler(hysteresis=0.0).run(m)
    hyst = GainScheduler(hysteresis=0.01).run(m)
    assert np.count_nonzero(np.diff(plain)) > 100
    assert np.count_nonzero(np.diff(hyst)) <= 1


def test_one_sample_can_cross_several_thresholds():
    s = GainScheduler()
    assert s.step(0, 0.65) == 3 and s.step(3, 1.0) == 0 and s.step(1, 0.85) == 1


def test_scheduler_errors():
    with pytest.raises(SchedulingError, match="strictly decreasing"):
        GainScheduler((0.8, 0.9))
    with pytest.raises(SchedulingError, match="smaller than the gap"):
        GainScheduler(SCHEDULE_THRESHOLDS, hysteresis=0.2)
    with pytest.raises(SchedulingError, match="hysteresis must be >= 0"):
        GainScheduler(hysteresis=-0.01)
    with pytest.raises(SchedulingError, match="state must be in"):
        GainScheduler().step(4, 0.8)


# ---------------------------------------------------------------------------
# scheduled gain and mass profiles
# ---------------------------------------------------------------------------


def test_scheduled_gain_plays_back_modes_right_continuously():
    G = np.arange(3 * 4 * 12, dtype=float).reshape(3, 4, 12)
    t = np.linspace(0.0, 1.0, 11)
    modes = np.array([0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2])
    sg = ScheduledGain(G, t, modes)
    assert isinstance(sg, GainSchedule)
    assert sg.switch_times == pytest.approx((0.3, 0.7))
    assert (
        sg.breakpoints == sg.switch_times
    )  # read by simulate_state_feedback: the integration restarts there
    assert np.array_equal(sg.gain(0.29, None), G[0]) and np.array_equal(
        sg.gain(t[3], None), G[1]
    )
    assert np.array_equal(sg.gain(2.0, None), G[2]) and np.array_equal(
        sg.gain(-1.0, None), G[0]
    )
    with pytest.raises(SchedulingError, match="modes must lie in"):
        ScheduledGain(G, t, modes + 1)
    with pytest.raises(DimensionError, match="gains must have shape"):
        ScheduledGain(G[:, :3], t, modes)


def test_mass_profile_values_and_validation():
    prof = MassProfile((1.0, 0.8), (2.0,))
    assert prof(1.999) == 1.0 and prof(2.0) == 0.8
    np.testing.assert_array_equal(prof(np.array([0.0, 3.0])), [1.0, 0.8])
    assert prof.plant(P)(2.5).m == 0.8 and prof.plant(P)(1.999).m == 1.0
    np.testing.assert_allclose(
        prof.feedforward(P)(0.0), hover_input(dataclasses.replace(P, m=1.0))
    )
    np.testing.assert_allclose(
        prof.feedforward(P)(2.0), hover_input(dataclasses.replace(P, m=0.8))
    )
    assert prof.plant(P).breakpoints == prof.feedforward(P).breakpoints == prof.drops
    s1 = gust_scenario("scenario1")
    w = prof.wind(s1, extra_breakpoints=(5.0,))
    assert w.breakpoints == (2.0, 5.0, 8.0, 9.0)
    np.testing.assert_allclose(w(8.5), s1(8.5))
    assert prof.wind([s1, None])(8.5).shape == (2, 3)
    with pytest.raises(SchedulingError, match="one entry fewer"):
        MassProfile((1.0, 0.8), ())
    with pytest.raises(SchedulingError, match="strictly increasing"):
        MassProfile((1.0, 0.9, 0.8), (3.0, 2.0))


def test_feedforward_keeps_hover_and_fixed_thrust_leaves_the_dc_offset():
    # Two closed loops with the same gain on the payload profile: measured-mass
    # feed-forward
    # (hover stays an equilibrium) and the nominal 0.8 kg feed-forward, whose altitude
    # offset after the last drop is (m - m0) g / K[0, 4] (DC gain of the altitude loop).
    K = _lqr(0.8)
    t = np.linspace(0.0, 25.0, 2501)
    prof = MassProfile((1.0, 0.7), (5.0,))
    ff = prof.feedforward(P)
    measured = np.array([True, False])
    r = simulate_state_feedback(
        P,
        np.stack([K, K]),
        t,
        w=prof.wind(None),
        plant_params=prof.plant(P),
        u_eq=lambda tk: np.where(measured[:, None], ff(tk), hover_input(P)),
    )
    assert np.abs(r.x[:, 0]).max() < 1e-9
    z_ss = (0.7 - 0.8) * P.g / K[0, 4]
    assert r.x[-1, 1, 4] == pytest.approx(z_ss, rel=1e-3)
    before = r.t < 5.0
    assert r.x[before, 1, 4][-1] == pytest.approx((1.0 - 0.8) * P.g / K[0, 4], rel=1e-3)


def test_the_drops_are_exact_without_the_profile_wind():
    # The plant and the feed-forward carry the drops as breakpoints, so a flight without
    # MassProfile.wind restarts at the drops too; each piece then equals a constant-mass
    # flight.
    K = _lqr(0.8)
    t = np.linspace(0.0, 4.0, 401)
    prof = MassProfile((1.0, 0.7), (2.0,))
    x0 = np.zeros(12)
    x0[[0, 4, 8]] = 0.2, -0.1, 0.05
    kw = dict(plant_params=prof.plant(P), u_eq=prof.feedforward(P))
    bare = simulate_state_feedback(P, K, t, x0, **kw)
    k2 = int(np.flatnonzero(np.isclose(t, 2.0))[0])
    heavy, light = dataclasses.replace(P, m=1.0), dataclasses.replace(P, m=0.7)
    first = simulate_state_feedback(
        P, K, t[: k2 + 1], x0, plant_params=heavy, u_eq=hover_input(heavy)
    )
    second = simulate_state_feedback(
        P, K, t[k2:], first.x[-1], plant_params=light, u_eq=hover_input(light)
    )
    np.testing.assert_allclose(bare.x[: k2 + 1], first.x, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(bare.x[k2:], second.x, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(
        simulate_state_feedback(P, K, t, x0, w=prof.wind(None), **kw).x,
        bare.x,
        rtol=1e-12,
        atol=1e-15,
    )
    # the inputs along t: evaluated once per piece for these piecewise-constant inputs,
    # sample by sample
    # for a plain function of t; the same numbers (the sample at the drop has the new
    # mass)
    ff = prof.feedforward(P)
    plain = simulate_state_feedback(
        P, K, t, x0, plant_params=prof.plant(P), u_eq=lambda tk: ff(tk)
    )
    np.testing.assert_array_equal(bare.u_eq, plain.u_eq)
    np.testing.assert_allclose(bare.u, plain.u, rtol=1e-12, atol=1e-12)
    assert bare.u_eq[k2, 0] == pytest.approx(0.7 * P.g) and bare.u_eq[
        k2 - 1, 0
    ] == pytest.approx(1.0 * P.g)


def test_feedforward_per_member():
    prof = MassProfile((1.0, 0.7), (2.0,))
    ff = prof.feedforward(P, measured=np.array([True, False, True]))
    for tk, m in ((0.0, 1.0), (2.0, 0.7)):
        u = ff(tk)
        assert u.shape == (3, 4)
        np.testing.assert_allclose(
            u[[0, 2]], np.tile(hover_input(dataclasses.replace(P, m=m)), (2, 1))
        )
        np.testing.assert_allclose(
            u[1], hover_input(P)
        )  # mass-blind: the model's own hover thrust
    assert ff.breakpoints == (2.0,)
    with pytest.raises(
        DimensionError, match="measured must be a 1-D array of booleans"
    ):
        prof.feedforward(P, measured=[1, 0])
