"""Norms of a stable state-space system (A, B, C, D), computed without an LMI solver.

The independent check of an LMI certificate, for any plant: the H-infinity
norm by the Hamiltonian-matrix test (gamma exceeds the norm iff the
Hamiltonian has no imaginary eigenvalue; Bruinsma–Steinbuch iteration,
:func:`hinf_norm`), the H2 norm from the controllability Gramian
(:func:`h2_norm`), the largest singular value of the frequency response
(:func:`sigma_max`). The quadcopter's :func:`helpers.quadcopter.closed_loop_norms`
applies them to its performance channels.

References
----------
S. Boyd, V. Balakrishnan and P. Kabamba, "A bisection method for computing the
H-infinity norm of a transfer matrix", *Math. Control Signals Systems* 2,
207–219, 1989; N. A. Bruinsma and M. Steinbuch, "A fast algorithm to compute
the H-infinity norm of a transfer function matrix", *Systems & Control
Letters* 14, 287–293, 1990.
"""

from __future__ import annotations

import numpy as np

__all__ = ["sigma_max", "hinf_norm", "h2_norm"]


def sigma_max(
    A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, w: object
) -> np.ndarray:
    """Largest singular value of ``C (j w I - A)^{-1} B + D`` at each frequency of w.

    Parameters
    ----------
    A, B, C, D : ndarray
        The system, shapes (n, n), (n, m), (p, n), (p, m).
    w : float or array_like
        Frequencies, rad/s.

    Returns
    -------
    ndarray, shape of w

    Examples
    --------
    >>> A, B, C, D = -np.eye(1), np.eye(1), np.eye(1), np.zeros((1, 1))
    >>> sigma_max(A, B, C, D, [0.0, 1.0]).round(4)   # 1 / |j w + 1|
    array([1.    , 0.7071])
    """
    ws = np.atleast_1d(np.asarray(w, dtype=float))
    M = 1j * ws[:, None, None] * np.eye(A.shape[0]) - A
    G = C @ np.linalg.solve(M, np.broadcast_to(B, (ws.size,) + B.shape)) + D
    return np.linalg.svd(G, compute_uv=False)[:, 0].reshape(np.shape(w))


def _peak(
    A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, ws: object
) -> tuple[float, float]:
    """The largest sigma_max over the frequencies ws, and a frequency where it is."""
    ws = np.asarray(ws, dtype=float)
    sig = sigma_max(A, B, C, D, ws)
    k = int(np.argmax(sig))
    return float(sig[k]), float(ws[k])


def hinf_norm(
    A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, rtol: float = 1e-8
) -> tuple[float, float]:
    """H-infinity norm of a stable (A, B, C, D) and a peak frequency (rad/s).

    gamma > ||G||_inf iff the Hamiltonian H(gamma) has no eigenvalue on the
    imaginary axis; each iteration evaluates sigma_max at the midpoints of the
    imaginary eigenvalues found, which raises the lower bound (quadratic
    convergence, Bruinsma–Steinbuch). The frequencies of one round are
    evaluated together (one batched solve). The result is an upper bound
    within ``rtol`` of the norm.

    Raises
    ------
    ArithmeticError
        No convergence in 100 iterations.

    Examples
    --------
    >>> A, B, C, D = -np.eye(1), np.eye(1), np.eye(1), np.zeros((1, 1))
    >>> round(hinf_norm(A, B, C, D)[0], 6)
    1.0
    """
    ev = np.linalg.eigvals(A)
    cands = np.concatenate([[0.0], np.abs(ev.imag), np.abs(ev)])
    lb, w_pk = _peak(A, B, C, D, cands)
    sD = float(np.linalg.svd(D, compute_uv=False)[0]) if D.size else 0.0
    lb = max(lb, sD)
    for _ in range(100):
        g = (1.0 + 2.0 * rtol) * lb
        R = D.T @ D - g**2 * np.eye(D.shape[1])
        S = D @ D.T - g**2 * np.eye(D.shape[0])
        Ri = np.linalg.inv(R)
        H = np.block(
            [
                [A - B @ Ri @ D.T @ C, -g * B @ Ri @ B.T],
                [g * C.T @ np.linalg.inv(S) @ C, -A.T + C.T @ D @ Ri @ B.T],
            ]
        )
        lam = np.linalg.eigvals(H)
        scale = max(1.0, float(np.abs(lam).max()))
        imag = np.sort(np.abs(lam[np.abs(lam.real) < 1e-7 * scale].imag))
        if imag.size == 0:
            return float((1.0 + rtol) * lb), float(w_pk)
        if imag.size > 1:
            mids = np.concatenate([[imag[0]], 0.5 * (imag[:-1] + imag[1:])])
        else:
            mids = imag
        new_lb, new_w = _peak(A, B, C, D, mids)
        # no progress: the imaginary eigenvalues are a numerical artefact
        if new_lb <= lb * (1.0 + 1e-12):
            return float((1.0 + rtol) * lb), float(w_pk)
        lb, w_pk = new_lb, new_w
    raise ArithmeticError("H-infinity norm iteration did not converge in 100 steps")


def h2_norm(A: np.ndarray, B: np.ndarray, C: np.ndarray) -> float:
    """H2 norm of a stable strictly proper (A, B, C): ``sqrt(trace(C W C'))``.

    ``W`` is the controllability Gramian, ``A W + W A' + B B' = 0``.

    Examples
    --------
    >>> round(h2_norm(-np.eye(1), np.eye(1), np.eye(1)) ** 2, 12)  # 1 / (2 a)
    0.5
    """
    from scipy.linalg import solve_continuous_lyapunov

    W = solve_continuous_lyapunov(A, -B @ B.T)
    return float(np.sqrt(max(np.trace(C @ W @ C.T), 0.0)))
