"""Test problems with exact solutions or known optima (shared by the test modules).

Every reference value here comes from an independent formula: ``expm`` for linear
ODEs, a closed-form solution for the nonlinear ones, and a Riccati equation
(scipy.linalg) for the optimal state-feedback norms. Nothing is copied from
running the code under test.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

RNG_SEED = 20261214


@dataclass(frozen=True)
class ODEProblem:
    name: str
    f: Callable[[float, np.ndarray], np.ndarray]
    x0: np.ndarray
    t_end: float
    exact: Callable[[np.ndarray], np.ndarray]  # t (N,) -> X (N, n)
    jac: Callable[[float, np.ndarray], np.ndarray] | None = None


def linear_problem(
    A: np.ndarray, x0: np.ndarray, t_end: float, name: str
) -> ODEProblem:
    A = np.asarray(A, float)

    def f(t, x):
        return x @ A.T  # works for (n,) and (m, n)

    def jac(t, x):
        return np.broadcast_to(A, x.shape + (A.shape[0],)).copy()

    def exact(t):
        return np.stack([sla.expm(A * ti) @ x0 for ti in np.atleast_1d(t)])

    return ODEProblem(name, f, np.asarray(x0, float), t_end, exact, jac)


# A lightly damped oscillator: smooth, non-stiff, exact solution by expm.
OSCILLATOR = linear_problem(
    [[0.0, 1.0], [-4.0, -0.4]], np.array([1.0, 0.0]), 3.0, "oscillator"
)


def _logistic_f(t, x):
    return x * (1.0 - x)


def _logistic_exact(t):
    x0 = 0.1
    return (x0 * np.exp(t) / (1.0 - x0 + x0 * np.exp(t)))[:, None]


def _logistic_jac(t, x):
    return (1.0 - 2.0 * x)[..., None]


# A nonlinear scalar problem with a closed-form solution.
LOGISTIC = ODEProblem(
    "logistic", _logistic_f, np.array([0.1]), 4.0, _logistic_exact, _logistic_jac
)


def _tdep_f(t, x):
    return np.cos(t) * x


def _tdep_exact(t):
    return (np.exp(np.sin(t)))[:, None]


# A time-dependent right-hand side: catches stage times c_i h placed wrongly.
TIME_DEPENDENT = ODEProblem(
    "time-dependent",
    _tdep_f,
    np.array([1.0]),
    3.0,
    _tdep_exact,
    lambda t, x: np.cos(t) * np.ones(x.shape + (1,)),
)

# Stiff linear problem: eigenvalues -1 and -1000.
STIFF = linear_problem(
    [[-1.0, 0.0], [0.0, -1000.0]], np.array([1.0, 1.0]), 1.0, "stiff"
)

ODE_PROBLEMS = [OSCILLATOR, LOGISTIC, TIME_DEPENDENT]


# ---------------------------------------------------------------------------
# State-feedback plants with a Riccati reference
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Plant:
    name: str
    A: np.ndarray
    B1: np.ndarray  # control
    B2: np.ndarray  # disturbance
    C: np.ndarray  # performance output, state part (z = [C x; D u])
    D: np.ndarray  # performance output, input part, with C.T @ D == 0 and D.T @ D > 0


def _perf(Cx: np.ndarray, rho: float, nu: int) -> tuple[np.ndarray, np.ndarray]:
    nz_x, n = Cx.shape
    C = np.vstack([Cx, np.zeros((nu, n))])
    D = np.vstack([np.zeros((nz_x, nu)), rho * np.eye(nu)])
    return C, D


def make_plants() -> list[Plant]:
    rng = np.random.default_rng(RNG_SEED)
    plants = []
    # 1. Double integrator (force input, force disturbance): unstable open loop,
    # eigenvalues on the axis.
    A = np.array([[0.0, 1.0], [0.0, 0.0]])
    B = np.array([[0.0], [1.0]])
    C, D = _perf(np.eye(2), 1.0, 1)
    plants.append(Plant("double-integrator", A, B, B.copy(), C, D))
    # 2. Unstable 3-state plant with two inputs.
    A = np.array([[0.5, 1.0, 0.0], [0.0, -1.0, 1.0], [1.0, 0.0, 0.2]])
    B1 = np.array([[0.0, 1.0], [1.0, 0.0], [0.0, 1.0]])
    B2 = np.array([[1.0], [0.0], [0.5]])
    C, D = _perf(np.eye(3), 0.5, 2)
    plants.append(Plant("unstable-3", A, B1, B2, C, D))
    # 3. A random 5-state plant (fixed seed), 2 inputs, 2 disturbances.
    A = rng.normal(size=(5, 5))
    B1 = rng.normal(size=(5, 2))
    B2 = rng.normal(size=(5, 2))
    C, D = _perf(rng.normal(size=(3, 5)), 1.0, 2)
    plants.append(Plant("random-5", A, B1, B2, C, D))
    return plants


def h2_optimum(p: Plant) -> tuple[float, np.ndarray]:
    """Optimal H2 norm and gain by the control Riccati equation (C'D = 0, D'D = R >
    0)."""
    Q = p.C.T @ p.C
    R = p.D.T @ p.D
    P = sla.solve_continuous_are(p.A, p.B1, Q, R)
    K = -np.linalg.solve(R, p.B1.T @ P)
    return float(np.sqrt(np.trace(p.B2.T @ P @ p.B2))), K


def hinf_riccati_feasible(p: Plant, gamma: float) -> bool:
    """State-feedback H-infinity test at level gamma (D11 = 0, C'D = 0, D'D = R > 0).

    gamma is feasible iff the Riccati equation
    A'P + PA + C'C - P (B1 R^-1 B1' - B2 B2'/gamma^2) P = 0
    has a stabilizing solution P >= 0: the Hamiltonian has no imaginary-axis
    eigenvalues and its stable invariant subspace gives P = P' >= 0.
    """
    R = p.D.T @ p.D
    S = p.B1 @ np.linalg.solve(R, p.B1.T) - p.B2 @ p.B2.T / gamma**2
    Q = p.C.T @ p.C
    n = p.A.shape[0]
    H = np.block([[p.A, -S], [-Q, -p.A.T]])
    ev = np.linalg.eigvals(H)
    if np.min(np.abs(ev.real)) < 1e-9 * max(1.0, np.abs(ev).max()):
        return False
    T, Z, sdim = sla.schur(H, sort="lhp")
    if sdim != n:
        return False
    U1, U2 = Z[:n, :n], Z[n:, :n]
    if np.linalg.cond(U1) > 1e12:
        return False
    P = np.real(U2 @ np.linalg.inv(U1))
    P = (P + P.T) / 2
    return bool(np.linalg.eigvalsh(P).min() > -1e-9 * max(1.0, np.abs(P).max()))


def hinf_optimum(
    p: Plant, lo: float = 1e-6, hi: float = 1e4, rtol: float = 1e-7
) -> float:
    """Optimal state-feedback H-infinity level by bisection on the Riccati test."""
    if not hinf_riccati_feasible(p, hi):
        raise ValueError("upper bracket infeasible")
    while hi - lo > rtol * hi:
        mid = np.sqrt(lo * hi) if lo > 0 else hi / 2
        if hinf_riccati_feasible(p, mid):
            hi = mid
        else:
            lo = mid
    return hi


def h2_norm(A, B, C) -> float:
    """H2 norm of (A, B, C, 0) from the controllability Gramian (Lyapunov equation)."""
    W = sla.solve_continuous_lyapunov(A, -B @ B.T)
    return float(np.sqrt(np.trace(C @ W @ C.T)))


def hamiltonian_axis_frequencies(A, B, C, D, gamma: float) -> np.ndarray:
    """The frequencies ``|Im s|`` of the H-infinity Hamiltonian's eigenvalues ``s``
    at level gamma that lie on the imaginary axis, to within ``1e-8`` of the
    largest eigenvalue's modulus (see :func:`hamiltonian_has_axis_eig`)."""
    R = gamma**2 * np.eye(D.shape[1]) - D.T @ D
    Ri = np.linalg.inv(R)
    Ah = A + B @ Ri @ D.T @ C
    H = np.block(
        [[Ah, B @ Ri @ B.T], [-C.T @ (np.eye(C.shape[0]) + D @ Ri @ D.T) @ C, -Ah.T]]
    )
    ev = np.linalg.eigvals(H)
    on_axis = np.abs(ev.real) < 1e-8 * max(1.0, np.abs(ev).max())
    return np.abs(ev[on_axis].imag)


def hamiltonian_has_axis_eig(A, B, C, D, gamma: float) -> bool:
    """True iff the H-infinity Hamiltonian at level gamma has an imaginary-axis
    eigenvalue.

    For A Hurwitz and gamma > sigma_max(D): ||C (sI - A)^-1 B + D||_inf < gamma
    iff the Hamiltonian has no eigenvalue on the imaginary axis
    (Boyd, Balakrishnan & Kabamba 1989).
    """
    return bool(hamiltonian_axis_frequencies(A, B, C, D, gamma).size)


def sigma_max_at(A, B, C, D, w: float) -> float:
    """Largest singular value of ``C (jw I - A)^-1 B + D``: a lower bound of the
    H-infinity norm."""
    n = A.shape[0]
    G = C @ np.linalg.solve(1j * w * np.eye(n) - A, B) + D
    return float(np.linalg.svd(G, compute_uv=False)[0])


def hinf_norm_reaches(A, B, C, D, gamma: float) -> bool:
    """True iff the frequency response reaches gamma (so ||G||_inf >= gamma).

    Where the Hamiltonian test flags an eigenvalue on the axis, the largest
    singular value is maximised near its frequency (and at 0): a frequency with
    ``sigma_max >= gamma`` proves the norm reaches gamma. A flag that no
    frequency confirms comes from the axis test's tolerance, relative to the
    largest eigenvalue: a closed-loop pole at -1e5 makes the slow eigenvalues
    of the Hamiltonian look imaginary.
    """
    import scipy.optimize as so

    freqs = hamiltonian_axis_frequencies(A, B, C, D, gamma)
    if not freqs.size:
        return False
    best = sigma_max_at(A, B, C, D, 0.0)
    for w in freqs:
        best = max(best, sigma_max_at(A, B, C, D, w))
        if w > 0:
            r = so.minimize_scalar(
                lambda lw: -sigma_max_at(A, B, C, D, float(np.exp(lw))),
                bounds=(np.log(w) - 1.0, np.log(w) + 1.0),
                method="bounded",
                options={"xatol": 1e-10},
            )
            best = max(best, -float(r.fun))
    return best >= gamma


def hinf_sweep(A, B, C, D, w=None) -> float:
    """Largest singular value of the frequency response on a grid: a lower bound of the
    H-inf norm."""
    if w is None:
        w = np.concatenate([[0.0], np.logspace(-3, 4, 3000)])
    n = A.shape[0]
    return max(
        np.linalg.svd(
            C @ np.linalg.solve(1j * wi * np.eye(n) - A, B) + D, compute_uv=False
        )[0]
        for wi in w
    )
