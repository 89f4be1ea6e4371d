"""The book's numbers against python-control, the field's Python library.

The book computes with its own code (``helpers``, and scipy where a chapter says
so); python-control (pinned in environment.txt, with slycot for its synthesis
routines) is the outside reference. Each test below builds a plant of the book,
computes a number the book's way and python-control's way, and asserts that the
two agree to a stated tolerance. The appendix ``book/python-control.md`` quotes
the results; the last tests check every number it quotes against the
computation here, so the page cannot drift from what was checked.

Plants
------
* Chapter 2, the inverted pendulum: ``helpers.pendulum`` with the chapter's
  parameters, linearized here by central differences (not copied from the
  chapter).
* Chapter 9, the ROV: its model lives only in the notebook, so it is rebuilt here
  from the parameters the notebook states (masses, damping, weight, buoyancy,
  centre of gravity, PID gains, derivative filter N = 100 rad/s, the steps to
  0.8 m and 10 degrees at t = 0.1 s, RK4 with h = 5 ms).
* Chapter 14, the hovering quadcopter: ``helpers.linearize_hover`` and
  ``helpers.performance_channels`` with the default ``QuadParams``, as the
  chapter uses them, and the chapter's designs from ``helpers``.

python-control's ``h2syn`` and ``hinfsyn`` solve the *output*-feedback problem
(slycot's SB10HD and SB10AD), which needs a measurement noise and a disturbance
that reaches every state (full-rank D21, and no loss of rank of
``[A - jwI, B1; C2, D21]``). The book's problems are state feedback. The plant
given to python-control therefore measures ``y = x + eps v`` and has a process
noise ``eps d`` on every state; as ``eps -> 0`` its optimum tends to the
state-feedback optimum from above, and the tests assert both the side and the
distance.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import control
import numpy as np
import pytest
from scipy.linalg import solve_continuous_are
from scipy.signal import place_poles

from helpers import rk4
from helpers.lmi import h2_state_feedback, hinf_state_feedback
from helpers.metrics import step_metrics
from helpers.pendulum import PendulumParams, pendulum
from helpers.quadcopter import (
    QuadParams,
    closed_loop_norms,
    linearize_hover,
    performance_channels,
)

APPENDIX = Path(__file__).resolve().parents[1] / "book" / "python-control.md"


# ----------------------------------------------------------------- chapter 2


@cache
def pendulum_model() -> tuple[np.ndarray, np.ndarray]:
    """A, B of helpers.pendulum at upright (chapter 2), by central differences."""
    p = PendulumParams(m=0.5, l=0.5, b=0.05, g=9.81)  # kg, m, N·m·s/rad, m/s²
    eps = 1e-6
    x0 = np.zeros(2)
    cols = [
        (pendulum(0.0, x0 + dx, 0.0, p) - pendulum(0.0, x0 - dx, 0.0, p)) / (2 * eps)
        for dx in eps * np.eye(2)
    ]
    A = np.column_stack(cols)
    B = ((pendulum(0.0, x0, eps, p) - pendulum(0.0, x0, -eps, p)) / (2 * eps))[:, None]
    return A, B


# Chapter 2's designs: poles at omega_n = 6 rad/s, zeta = 0.8; LQR by Bryson's rule
# (0.2 rad, 2 rad/s, 1.5 N·m).
OMEGA_N, ZETA = 6.0, 0.8
POLES_PP = OMEGA_N * np.array(
    [-ZETA + 1j * np.sqrt(1 - ZETA**2), -ZETA - 1j * np.sqrt(1 - ZETA**2)]
)
Q_PEND = np.diag([1 / 0.2**2, 1 / 2.0**2])
R_PEND = np.array([[1 / 1.5**2]])


def book_pendulum_gains() -> dict[str, np.ndarray]:
    """The gains as chapter 2 computes them (scipy), in the book's u = K x."""
    A, B = pendulum_model()
    K_pp = -place_poles(A, B, POLES_PP).gain_matrix
    P = solve_continuous_are(A, B, Q_PEND, R_PEND)
    K_lqr = -np.linalg.solve(R_PEND, B.T @ P)
    return {"place": K_pp, "lqr": K_lqr, "P": P}


def test_pendulum_linearization_and_ctrb():
    A, B = pendulum_model()
    m, l, b, g = 0.5, 0.5, 0.05, 9.81
    assert np.allclose(A, [[0, 1], [g / l, -b / (m * l**2)]], atol=1e-6)
    assert np.allclose(B, [[0], [1 / (m * l**2)]], atol=1e-6)
    Wc = control.ctrb(A, B)
    assert np.allclose(Wc, np.hstack([B, A @ B]))
    assert np.linalg.matrix_rank(Wc) == 2
    # obsv of the angle measurement: observable, as the chapter's state feedback assumes
    assert np.linalg.matrix_rank(control.obsv(A, np.array([[1.0, 0.0]]))) == 2


def test_pole_placement_gain_of_chapter_2():
    A, B = pendulum_model()
    K_book = book_pendulum_gains()["place"]
    # python-control returns the gain of u = -K x: the book's is its negative.
    K_place = -control.place(A, B, POLES_PP)
    K_acker = -np.atleast_2d(control.acker(A, B, POLES_PP))
    assert np.allclose(K_book, K_place, rtol=1e-9, atol=1e-9), (K_book, K_place)
    assert np.allclose(K_book, K_acker, rtol=1e-9, atol=1e-9), (K_book, K_acker)
    # and the closed form of the chapter, k = (-m l² (w² + g/l), b - 2 zeta w m l²)
    inertia = 0.5 * 0.5**2
    closed_form = [
        -inertia * (OMEGA_N**2 + 9.81 / 0.5),
        0.05 - 2 * ZETA * OMEGA_N * inertia,
    ]
    assert np.allclose(K_place, [closed_form], atol=1e-9)


def test_lqr_gain_of_chapter_2():
    A, B = pendulum_model()
    book = book_pendulum_gains()
    K, S, E = control.lqr(A, B, Q_PEND, R_PEND)
    assert np.allclose(book["lqr"], -K, rtol=1e-9), (book["lqr"], -K)
    assert np.allclose(book["P"], S, rtol=1e-9)
    lam = np.linalg.eigvals(A + B @ book["lqr"])
    assert np.allclose(np.sort_complex(lam), np.sort_complex(E), atol=1e-9)


# ----------------------------------------------------------------- chapter 9

# The ROV of chapter 9, from the parameters the notebook states (SI units).
M_ROV = np.array([10.0, 1.0])  # kg, kg·m²: M_z*, M_theta* (with added mass)
D_ROV = np.array([5.0, 0.5])  # N·s/m, N·m·s/rad
W_ROV, B_ROV = 3.0, 2.5  # N, weight and buoyancy
R_GZ = 0.05  # m, centre of gravity below the centre of buoyancy
N_FILTER = 100.0  # rad/s, derivative filter of the PID
T_STEP, T_END, H_ROV = 0.1, 20.0, 0.005  # s
REFS = (0.8, np.deg2rad(10.0))  # m, rad
AXES = ("depth", "pitch")
# name: (feedback linearization?, depth gains, pitch gains), gains as (Kp, Ki, Kd)
ROV_DESIGNS = {
    "PID": (False, (50.0, 10.0, 5.0), (20.0, 2.0, 1.0)),
    "PID + FL": (True, (50.0, 10.0, 5.0), (20.0, 2.0, 1.0)),
    "PID + FL, retuned": (True, (6.0, 1.0, 5.0), (4.2, 1.0, 3.7)),
}
ROV_CASES = [(name, axis) for name in ROV_DESIGNS for axis in AXES]


def rov_time_grid() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    t_pre = np.linspace(0.0, T_STEP, round(T_STEP / H_ROV) + 1)
    t_post = np.linspace(T_STEP, T_END, round((T_END - T_STEP) / H_ROV) + 1)
    return t_pre, t_post, np.concatenate([t_pre, t_post[1:]])


@cache
def rov_book_responses() -> dict[tuple[str, str], np.ndarray]:
    """The chapter's simulation: y(t) of the six loops (one batched RK4 call per piece).

    Each row is one axis of one design, with the state (q, q', sigma, xi): the axis,
    its rate, the PID's integral and derivative-filter states. The reference steps at
    T_STEP, so the run is integrated in two pieces, as in the chapter.
    """
    axis = np.array([AXES.index(a) for _, a in ROV_CASES])
    fl = np.array([ROV_DESIGNS[n][0] for n, _ in ROV_CASES])
    kp, ki, kd = np.array(
        [ROV_DESIGNS[n][1 + i] for (n, _), i in zip(ROV_CASES, axis)]
    ).T
    m, d = M_ROV[axis], D_ROV[axis]
    refs = np.array(REFS)[axis]

    def restoring(q):
        # g(q): the net weight in depth (z down), the righting moment in pitch
        return np.where(axis == 0, -(W_ROV - B_ROV), W_ROV * R_GZ * np.sin(q))

    def rhs(ref):
        def f(t, x):
            q, qd, sigma, xi = x[:, 0], x[:, 1], x[:, 2], x[:, 3]
            e = ref - q
            v = kp * e + ki * sigma + kd * N_FILTER * (e - xi)
            tau = np.where(fl, m * v + d * qd + restoring(q), v)
            qdd = (tau - d * qd - restoring(q)) / m
            return np.stack([qd, qdd, e, N_FILTER * (e - xi)], axis=-1)

        return f

    t_pre, t_post, _ = rov_time_grid()
    X_pre = rk4(rhs(0.0 * refs), np.zeros((len(ROV_CASES), 4)), t_pre)
    X_post = rk4(rhs(refs), X_pre[-1], t_post)
    y = np.concatenate([X_pre[:, :, 0], X_post[1:, :, 0]])
    return {case: y[:, i] for i, case in enumerate(ROV_CASES)}


def rov_book_response(name: str, ax_name: str) -> tuple[np.ndarray, np.ndarray]:
    """(t, y) of one axis of one design, as the chapter simulates it."""
    return rov_time_grid()[2], rov_book_responses()[(name, ax_name)]


def rov_loops(name: str, ax_name: str):
    """python-control transfer functions: reference -> y and force disturbance -> y."""
    fl, *gains = ROV_DESIGNS[name]
    axis = AXES.index(ax_name)
    kp, ki, kd = gains[axis]
    s = control.tf("s")
    C = kp + ki / s + kd * N_FILTER * s / (s + N_FILTER)
    if fl:
        P = 1 / s**2
    else:  # sin(theta) ~ theta in pitch: stiffness W r_gz
        k = 0.0 if axis == 0 else W_ROV * R_GZ
        P = 1 / (M_ROV[axis] * s**2 + D_ROV[axis] * s + k)
    return control.feedback(C * P, 1), control.feedback(P, C)


def rov_net_force(name: str, ax_name: str) -> float:
    # the constant net weight W - B acts on the depth axis unless the linearizing law
    # cancels it (N, pushing down, z down)
    fl = ROV_DESIGNS[name][0]
    return (W_ROV - B_ROV) if (ax_name == "depth" and not fl) else 0.0


@cache
def rov_control_response(name: str, ax_name: str) -> np.ndarray:
    """python-control's response on the chapter's grid: step at T_STEP + net force."""
    t = rov_time_grid()[2]
    T_r, T_d = rov_loops(name, ax_name)
    ref = REFS[AXES.index(ax_name)]
    after = t >= T_STEP - 1e-12
    y = np.zeros_like(t)
    y[after] = ref * control.step_response(T_r, T=t[after] - T_STEP).outputs
    force = rov_net_force(name, ax_name)
    if force:
        y += force * control.step_response(T_d, T=t).outputs
    return y


@dataclass(frozen=True)
class StepComparison:
    book: dict[str, float]  # helpers.metrics.step_metrics on the book's simulation
    pc: dict[str, float]  # control.step_info, python-control's response and conventions


@cache
def rov_step_comparison(name: str, ax_name: str) -> StepComparison:
    t, y = rov_book_response(name, ax_name)
    ref = REFS[AXES.index(ax_name)]
    book = dict(step_metrics(t, y, ref, T_STEP, band=0.02))
    if rov_net_force(name, ax_name):
        # not a pure step response: step_info on python-control's response data,
        # from the step on, final value = the reference
        after = t >= T_STEP - 1e-12
        info = control.step_info(
            rov_control_response(name, ax_name)[after], T=t[after] - T_STEP, yfinal=ref
        )
    else:
        # a pure step response: python-control computes it on the chapter's 5 ms grid
        T_grid = np.arange(0.0, T_END - T_STEP + H_ROV / 2, H_ROV)
        info = control.step_info(rov_loops(name, ax_name)[0], T=T_grid)
    return StepComparison(book=book, pc=info)


@pytest.mark.parametrize(
    ("name", "ax_name"), ROV_CASES, ids=[f"{n}-{a}" for n, a in ROV_CASES]
)
def test_rov_response_matches_python_control(name, ax_name):
    # The chapter's RK4 run equals python-control's exact linear response: to 5e-5 of
    # the step where the loop is linear, to 1e-3 for the raw pitch loop (sin theta).
    t, y = rov_book_response(name, ax_name)
    ref = REFS[AXES.index(ax_name)]
    dev = np.abs(y - rov_control_response(name, ax_name)).max() / ref
    tol = 1e-3 if (name, ax_name) == ("PID", "pitch") else 5e-5
    assert dev < tol, (name, ax_name, dev)


@pytest.mark.parametrize(
    ("name", "ax_name"), ROV_CASES, ids=[f"{n}-{a}" for n, a in ROV_CASES]
)
def test_rov_step_metrics_match_step_info(name, ax_name):
    # Conventions: step_info picks the first SAMPLE past a threshold, step_metrics
    # interpolates between samples, so times agree within one 5 ms sample; both take
    # the overshoot at the largest sample, against the same final value here (the
    # reference, the DC gain of a loop with integral action).
    c = rov_step_comparison(name, ax_name)
    assert abs(c.book["rise_time"] - c.pc["RiseTime"]) <= H_ROV + 1e-9, c
    assert abs(c.book["settling_time"] - c.pc["SettlingTime"]) <= H_ROV + 1e-9, c
    # step_info's settling time is a sample at or after the interpolated crossing
    assert c.pc["SettlingTime"] >= c.book["settling_time"] - 1e-9, c
    tol = 0.05 if (name, ax_name) == ("PID", "pitch") else 0.02  # points of percent
    assert abs(c.book["overshoot"] - c.pc["Overshoot"]) < tol, c
    assert c.pc["SteadyStateValue"] == pytest.approx(
        1.0 if not rov_net_force(name, ax_name) else REFS[0]
    )


def test_step_info_time_origin_is_the_first_sample():
    # Where the conventions differ: step_info measures from the first sample of the
    # data, step_metrics from t_step. Fed the whole record (t from 0, step at 0.1 s),
    # step_info's settling time is 0.1 s later than the book's.
    t, y = rov_book_response("PID + FL", "depth")
    whole = control.step_info(y, T=t, yfinal=REFS[0])
    book = step_metrics(t, y, REFS[0], T_STEP)
    assert abs(whole["SettlingTime"] - (book["settling_time"] + T_STEP)) <= H_ROV + 1e-9
    # and without yfinal, step_info takes the last sample as the final value
    assert control.step_info(y, T=t)["SteadyStateValue"] == pytest.approx(y[-1])


def test_rov_buoyancy_is_not_a_convention():
    # The raw depth loop carries the net weight W - B from t = 0: python-control's
    # plain step_info of the loop transfer function (no force) does NOT give the
    # chapter's numbers; the force has to be simulated, as above.
    T_r, _ = rov_loops("PID", "depth")
    plain = control.step_info(T_r, T=np.arange(0.0, T_END - T_STEP + H_ROV / 2, H_ROV))
    c = rov_step_comparison("PID", "depth")
    assert abs(plain["Overshoot"] - c.book["overshoot"]) > 1.0
    assert abs(c.pc["Overshoot"] - c.book["overshoot"]) < 0.02


# ---------------------------------------------------------------- chapter 14

EPS_HINF = 1e-3  # noise level of the regularized plant given to hinfsyn
EPS_H2 = 1e-4  # ... and to h2syn


@cache
def quad():
    p = QuadParams()
    A, B1, B2 = linearize_hover(p)
    return p, A, B1, B2, performance_channels(p)


@cache
def quad_designs() -> dict[str, object]:
    """Chapter 14's designs, from helpers: the H-inf optimum, the practical H-inf
    design at 1.05 gamma*, and the H2 optimum."""
    p, A, B1, B2, ch = quad()
    opt = hinf_state_feedback(A, B1, B2, ch.C1, ch.D11, ch.D12)
    practical = hinf_state_feedback(
        A, B1, B2, ch.C1, ch.D11, ch.D12, bound=1.05 * opt.norm
    )
    h2 = h2_state_feedback(A, B1, B2, ch.C2, ch.D22)
    return {"hinf optimum": opt, "hinf 1.05": practical, "h2": h2}


def regularized_plant(eps: float) -> control.StateSpace:
    """Inputs (w, eps d, eps v, u), outputs (z, y = x + eps v); see the module text."""
    p, A, B1, B2, ch = quad()
    n, nu, nw, nz = A.shape[0], B1.shape[1], B2.shape[1], ch.C1.shape[0]
    B = np.hstack([B2, eps * np.eye(n), np.zeros((n, n)), B1])
    C = np.vstack([ch.C1, np.eye(n)])
    D = np.block(
        [
            [np.zeros((nz, nw + 2 * n)), ch.D12],
            [np.zeros((n, nw + n)), eps * np.eye(n), np.zeros((n, nu))],
        ]
    )
    return control.ss(A, B, C, D)


def closed_loop(K: np.ndarray, h2: bool = False) -> control.StateSpace:
    p, A, B1, B2, ch = quad()
    C, D = (ch.C2, ch.D22) if h2 else (ch.C1, ch.D12)
    return control.ss(A + B1 @ K, B2, C + D @ K, np.zeros((C.shape[0], B2.shape[1])))


@cache
def hinfsyn_gamma() -> float:
    P = regularized_plant(EPS_HINF)
    n, nu = 12, 4
    _, CL, gam, _ = control.hinfsyn(P, n, nu)
    # hinfsyn's closed loop is stable, and from the wind alone no output feedback
    # can beat the state-feedback optimum of the chapter
    assert np.linalg.eigvals(CL.A).real.max() < 0
    from_wind = control.norm(CL[:, :3], "inf")
    assert from_wind >= quad_designs()["hinf optimum"].norm * (1 - 1e-6), from_wind
    return float(gam)


@cache
def h2syn_norm() -> float:
    P = regularized_plant(EPS_H2)
    p, A, B1, B2, ch = quad()
    n, nu, nw, nz = 12, 4, B2.shape[1], ch.C2.shape[0]
    K = control.h2syn(P, n, nu)
    CL = P.lft(K, nu=nu, ny=n)
    assert np.linalg.eigvals(CL.A).real.max() < 0
    return float(control.norm(CL[:nz, :nw], 2))  # from the wind only


def test_h2_optimum_of_chapter_14_vs_lqr_and_h2syn():
    p, A, B1, B2, ch = quad()
    book = quad_designs()["h2"].norm
    # state feedback: control.lqr's Riccati solution gives the optimum exactly
    _, S, _ = control.lqr(A, B1, ch.C2.T @ ch.C2, ch.D22.T @ ch.D22)
    lqr_opt = float(np.sqrt(np.trace(B2.T @ S @ B2)))
    assert lqr_opt <= book <= lqr_opt * (1 + 1e-4), (book, lqr_opt)
    # output feedback with eps = 1e-4 of noise: above the optimum, within 2e-4 of it
    h2s = h2syn_norm()
    assert lqr_opt <= h2s <= lqr_opt * (1 + 2e-4), (h2s, lqr_opt)


def test_gamma_star_of_chapter_14_vs_hinfsyn():
    book = quad_designs()["hinf optimum"].norm
    gam = hinfsyn_gamma()
    # hinfsyn's optimum, with eps = 1e-3 of noise, is above the state-feedback
    # optimum and within 0.3 % of it
    assert book <= gam <= book * 1.003, (book, gam)


@pytest.mark.parametrize("design", ["hinf 1.05", "h2"])
def test_closed_loop_norms_of_chapter_14_vs_control_norm(design):
    p, *_ = quad()
    K = quad_designs()[design].K
    ours = closed_loop_norms(K, p)  # Hamiltonian bisection and Lyapunov equation
    hinf_pc = control.norm(closed_loop(K), "inf")
    h2_pc = control.norm(closed_loop(K, h2=True), 2)
    assert hinf_pc == pytest.approx(ours.hinf, rel=1e-5), (hinf_pc, ours.hinf)
    assert h2_pc == pytest.approx(ours.h2, rel=1e-6), (h2_pc, ours.h2)
    # and each design's certificate holds in python-control's norm
    certified = quad_designs()[design].norm
    assert (hinf_pc if design.startswith("hinf") else h2_pc) < certified


# ------------------------------------------------------ the numbers the appendix quotes


def _appendix_rows() -> dict[str, list[str]]:
    """The rows of the appendix's tables: first cell -> the other cells (stripped)."""
    rows = {}
    for line in APPENDIX.read_text(encoding="utf-8").splitlines():
        if line.startswith("|") and not re.fullmatch(r"[|\-: ]+", line):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            rows[cells[0]] = cells[1:]
    return rows


def quoted_numbers() -> dict[str, list[str]]:
    """What the appendix must show, computed here, formatted as it shows it."""
    book = book_pendulum_gains()
    A, B = pendulum_model()
    K_place = -control.place(A, B, POLES_PP)
    K_lqr = -control.lqr(A, B, Q_PEND, R_PEND)[0]

    def gains(K):
        return f"({K[0, 0]:.3f}, {K[0, 1]:.3f})"

    out = {
        "chapter 2, pole placement K": [gains(book["place"]), gains(K_place)],
        "chapter 2, LQR K": [gains(book["lqr"]), gains(K_lqr)],
    }
    for name, ax_name in ROV_CASES:
        c = rov_step_comparison(name, ax_name)
        out[f"{name}, {ax_name}"] = [
            f"{c.book['rise_time']:.3f}",
            f"{c.pc['RiseTime']:.3f}",
            f"{c.book['settling_time']:.3f}",
            f"{c.pc['SettlingTime']:.3f}",
            f"{c.book['overshoot']:.2f}",
            f"{c.pc['Overshoot']:.2f}",
        ]
    d = quad_designs()
    p, A, B1, B2, ch = quad()
    _, S, _ = control.lqr(A, B1, ch.C2.T @ ch.C2, ch.D22.T @ ch.D22)
    out["chapter 14, γ*"] = [f"{d['hinf optimum'].norm:.5f}", f"{hinfsyn_gamma():.5f}"]
    out["chapter 14, H₂ optimum"] = [
        f"{d['h2'].norm:.5f}",
        f"{np.sqrt(np.trace(B2.T @ S @ B2)):.5f} (lqr), {h2syn_norm():.5f} (h2syn)",
    ]
    for key, design in (("H∞ design", "hinf 1.05"), ("H₂ design", "h2")):
        K = d[design].K
        ours = closed_loop_norms(K, p)
        out[f"chapter 14, {key}: ‖T‖∞"] = [
            f"{ours.hinf:.5f}",
            f"{control.norm(closed_loop(K), 'inf'):.5f}",
        ]
        # The H-infinity design fixes only its H-infinity norm; its H2 norm depends on
        # the solver's point (7.89302 on an Intel Xeon, 7.89306 on an AMD EPYC), so the
        # appendix quotes it to 4 digits. Both columns use the same gain.
        digits = 3 if key == "H∞ design" else 5
        out[f"chapter 14, {key}: ‖T‖₂"] = [
            f"{ours.h2:.{digits}f}",
            f"{control.norm(closed_loop(K, h2=True), 2):.{digits}f}",
        ]
    return out


def test_appendix_quotes_the_checked_numbers():
    rows = _appendix_rows()
    expected = quoted_numbers()
    for label, cells in expected.items():
        assert label in rows, f"book/python-control.md has no table row {label!r}"
        assert rows[label][: len(cells)] == cells, (label, rows[label], cells)


def test_appendix_names_every_bridged_function():
    text = APPENDIX.read_text(encoding="utf-8")
    for name in (
        "lqr",
        "place",
        "ctrb",
        "obsv",
        "step",
        "stepinfo",
        "step_info",
        "hinfsyn",
        "h2syn",
        "norm",
        "msfsyn",
        "lmireg",
        "hinf_state_feedback",
        "h2_state_feedback",
        "step_metrics",
        "closed_loop_norms",
    ):
        assert re.search(rf"`[^`]*\b{name}\b[^`]*`", text), (
            f"the appendix does not mention `{name}` as code"
        )
