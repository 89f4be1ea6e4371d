"""Benchmark of the book's RK4 on the pendulum region-of-attraction sweep.

The problem is chapter 2's: the pendulum under LQR state feedback with the 1.5 N·m
torque limit, 1,000 initial conditions on a 40 x 25 grid of (θ, θ'), 10 s at
h = 0.01 s (1,000 steps). Measured against:

* ``scipy.integrate.solve_ivp`` (RK45) looped over the trajectories, with the
  loosest tolerance whose error is no larger than RK4's (both errors measured
  against DOP853 at rtol = atol = 1e-11, on the grid);
* an RK4 written as a per-trajectory Python loop (what a student writes first).

The two alternatives are timed on 50 of the 1,000 trajectories (every 20th) and
scaled by 20: the trajectories are independent, so their cost adds up exactly.

Also: the integrator's overhead over the right-hand side it calls (time per
step / time of four right-hand-side calls on the same batch), and how the cost
grows with the batch size and the number of steps. Run alone with
``.venv/bin/python bench/integrators.py [--quick]``.
"""

from __future__ import annotations

import sys
import timeit
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import solve_continuous_are

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from bench._report import HEADER, Row, best_of, fit_exponent, markdown  # noqa: E402
from helpers import rk4  # noqa: E402
from helpers.pendulum import PendulumParams, pendulum  # noqa: E402
from helpers.simulation import closed_loop  # noqa: E402

U_MAX = 1.5  # N·m, the motor's torque limit (chapter 2)
H = 0.01  # s
T_END = 10.0  # s
SUBSET = 20  # every 20th trajectory for the slow alternatives


def problem() -> tuple:
    """The closed loop f(t, x) (batch or single state) and the 1,000 initial states."""
    p = PendulumParams(m=0.5, l=0.5, b=0.05, g=9.81)
    A = np.array([[0.0, 1.0], [p.g / p.l, -p.b / p.inertia]])
    B = np.array([[0.0], [1.0 / p.inertia]])
    Q = np.diag([1 / 0.2**2, 1 / 2.0**2])  # Bryson: 0.2 rad, 2 rad/s (chapter 2)
    R = np.array([[1 / U_MAX**2]])
    k = -(np.linalg.solve(R, B.T @ solve_continuous_are(A, B, Q, R))).ravel()

    def law(t: float, x: np.ndarray) -> np.ndarray:
        return np.clip(x @ k, -U_MAX, U_MAX)

    th, om = np.meshgrid(np.linspace(-np.pi, np.pi, 40), np.linspace(-6.0, 6.0, 25))
    x0 = np.column_stack([th.ravel(), om.ravel()])  # (1000, 2): rad, rad/s
    return closed_loop(pendulum, law, p), x0


def rk4_python_loop(f, x0: np.ndarray, t: np.ndarray) -> np.ndarray:
    """RK4 as a student writes it first: one trajectory, one Python loop."""
    X = np.empty((t.size, x0.size))
    X[0] = x = x0
    for n in range(t.size - 1):
        h = t[n + 1] - t[n]
        k1 = f(t[n], x)
        k2 = f(t[n] + h / 2, x + h / 2 * k1)
        k3 = f(t[n] + h / 2, x + h / 2 * k2)
        k4 = f(t[n] + h, x + h * k3)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        X[n + 1] = x
    return X


def _solve_ivp_all(f, x0s: np.ndarray, t: np.ndarray, **kw) -> np.ndarray:
    out = np.empty((t.size,) + x0s.shape)
    for i, x0 in enumerate(x0s):
        sol = solve_ivp(f, (t[0], t[-1]), x0, t_eval=t, **kw)
        if not sol.success:
            raise RuntimeError(f"solve_ivp failed on trajectory {i}: {sol.message}")
        out[:, i] = sol.y.T
    return out


def run(quick: bool = False) -> tuple[list[Row], list[str]]:
    """Measure; return the summary rows and detail tables (Markdown)."""
    repeat = 1 if quick else 3
    f, x0 = problem()
    t = np.arange(0.0, T_END + H / 2, H)
    steps = t.size - 1
    sub = x0[::SUBSET]
    scale = x0.shape[0] / sub.shape[0]

    X = rk4(f, x0, t)
    t_rk4 = best_of(lambda: rk4(f, x0, t), repeat)

    ref = _solve_ivp_all(f, sub, t, method="DOP853", rtol=1e-11, atol=1e-11)
    err_rk4 = float(np.abs(X[:, ::SUBSET] - ref).max())

    # The loosest RK45 tolerance whose error on the grid is not above RK4's.
    chosen = None
    for rtol in (1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10):
        Y = _solve_ivp_all(f, sub, t, method="RK45", rtol=rtol, atol=rtol * 1e-2)
        err = float(np.abs(Y - ref).max())
        if err <= err_rk4:
            chosen = (rtol, err)
            break
    if chosen is None:
        raise RuntimeError("RK45 did not reach RK4's accuracy down to rtol = 1e-10")
    rtol, err_ivp = chosen
    t_ivp = scale * best_of(
        lambda: _solve_ivp_all(f, sub, t, method="RK45", rtol=rtol, atol=rtol * 1e-2),
        1 if quick else 2,
    )

    Y_loop = np.stack([rk4_python_loop(f, s, t) for s in sub], axis=1)
    assert np.allclose(Y_loop, X[:, ::SUBSET], rtol=0, atol=1e-9), (
        "the loop RK4 is not the same method"
    )
    t_loop = scale * best_of(lambda: [rk4_python_loop(f, s, t) for s in sub], 1)

    # Overhead against the floor: four right-hand-side calls on the same batch per step.
    n_calls = 400
    t_rhs = min(timeit.repeat(lambda: f(0.0, x0), number=n_calls, repeat=5)) / n_calls
    overhead = (t_rk4 / steps) / (4 * t_rhs)

    rows = [
        Row(
            "integrators",
            "`helpers.rk4`, 1,000 pendulum states, 10 s at h = 0.01 s",
            f"{t_rk4:.3f} s (max error {err_rk4:.1e} rad)",
        ),
        Row(
            "integrators",
            f"vs `solve_ivp` RK45 looped (rtol {rtol:.0e}, error {err_ivp:.1e})",
            f"{t_rk4:.3f} s",
            f"{t_ivp:.1f} s",
            f"{t_ivp / t_rk4:.0f}×",
            "≥ 100×",
            t_ivp / t_rk4 >= 100,
        ),
        Row(
            "integrators",
            "vs per-trajectory Python-loop RK4",
            f"{t_rk4:.3f} s",
            f"{t_loop:.1f} s",
            f"{t_loop / t_rk4:.0f}×",
            "≥ 100×",
            t_loop / t_rk4 >= 100,
        ),
        Row(
            "integrators",
            "time per RK4 step / four right-hand-side calls (batch 1,000)",
            f"{1e6 * t_rk4 / steps:.0f} µs",
            f"{4e6 * t_rhs:.0f} µs",
            f"{overhead:.2f}",
            "≤ 1.4",
            overhead <= 1.4,
        ),
    ]

    # Growth with the batch size (1,000 steps) and with the number of steps (batch
    # 1,000).
    rng = np.random.default_rng(20261214)
    batches = [1, 10, 100, 1000] if quick else [1, 10, 100, 1000, 10000]
    t_batch = []
    for m in batches:
        xb = np.column_stack([rng.uniform(-np.pi, np.pi, m), rng.uniform(-6, 6, m)])
        t_batch.append(best_of(lambda xb=xb: rk4(f, xb, t), repeat))
    n_steps = [100, 1000, 10000] if not quick else [100, 1000]
    t_steps = [
        best_of(lambda n=n: rk4(f, x0, np.arange(n + 1) * H), repeat) for n in n_steps
    ]
    detail = [
        "Cost of `helpers.rk4` against the batch size (1,000 steps of 0.01 s):\n\n"
        + markdown(
            [
                [f"{m:,}", f"{tb:.3f}", f"{1e9 * tb / (m * steps):.0f}"]
                for m, tb in zip(batches, t_batch)
            ],
            ["batch", "time (s)", "ns per state-step"],
        )
        + "\n\nFitted exponent from batch 100 up: time ∝"
        f" batch^{fit_exponent(batches[2:], t_batch[2:]):.2f}"
        " (1 is linear; below 100 states the Python per-step overhead dominates).",
        "Cost against the number of steps (batch 1,000):\n\n"
        + markdown(
            [
                [f"{n:,}", f"{ts:.3f}", f"{1e6 * ts / n:.0f}"]
                for n, ts in zip(n_steps, t_steps)
            ],
            ["steps", "time (s)", "µs per step"],
        )
        + f"\n\nFitted exponent: time ∝ steps^{fit_exponent(n_steps, t_steps):.2f}.",
    ]
    rows.append(
        Row(
            "integrators",
            "growth with batch 100 → " + f"{batches[-1]:,}",
            f"∝ batch^{fit_exponent(batches[2:], t_batch[2:]):.2f}",
        )
    )
    return rows, detail


if __name__ == "__main__":
    rows, detail = run("--quick" in sys.argv)
    print(markdown([r.cells() for r in rows], HEADER))
    for d in detail:
        print("\n" + d)
