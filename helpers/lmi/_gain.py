"""Certificates of a given gain, built without a solver.

For a fixed gain ``K`` every LMI of :mod:`helpers.lmi` is an analysis
problem in ``X`` (``Y = K X``), and for one plant (one vertex) its least
solution is known in closed form:

* H-infinity: with ``gamma`` a little above the closed loop's norm, the
  stabilising solution of the bounded-real Riccati equation of the dual closed
  loop (the Schur complement of the LMI), plus ``eps I`` on its right-hand side
  so that the LMI holds strictly;
* H2: the controllability Gramian of ``(A + B1 K, [B2, sqrt(eps) I])``, and
  ``Q = C X C' + eps`` on its diagonal;
* peak-to-peak: ``X = W / mu`` with ``W`` the Gramian of
  ``(A + B1 K + lam/2 I, B2)``, the least zeta for each ``mu`` by bisection,
  and ``mu`` by a golden-section search (the least zeta is convex in ``mu``).

Each candidate is only a proposal: the engine certifies it with the same
independent check as a solver's point (:func:`helpers.lmi._engine._certify`).
The candidates are computed in balanced coordinates (:mod:`._scaling`), so
``eps I`` is relative to the data whatever the units, and mapped back.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import scipy.linalg as sla

from . import _scaling

Vertex = dict[str, np.ndarray]

#: Relative steps above the gain's own norm, and the strictness terms, tried in
#: this order (the first certified candidate wins, so the bound is the least).
DELTAS = (1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2)
EPSILONS = (1e-10, 1e-8, 1e-6, 1e-4, 1e-2)


def _hurwitz(M: np.ndarray) -> bool:
    return bool(np.linalg.eigvals(M).real.max() < 0)


def _hinf_norm(A, B, C, D) -> float:
    from ..norms import hinf_norm

    return hinf_norm(A, B, C, D, rtol=1e-10)[0]


def _hinf(v: Vertex, K: np.ndarray) -> Iterator[tuple[np.ndarray, dict, float]]:
    """(X, values, bound) for the H-infinity LMI of ``K``."""
    Acl, Bw = v["A"] + v["B1"] @ K, v["B2"]
    Ccl, D = v["C1"] + v["D12"] @ K, v["D11"]
    nw, nz = D.shape[1], D.shape[0]
    g0 = _hinf_norm(Acl, Bw, Ccl, D)
    n = Acl.shape[0]
    for delta in DELTAS:
        g = g0 * (1.0 + delta)
        R = np.block([[-g * np.eye(nw), D.T], [D, -g * np.eye(nz)]])
        S = -np.linalg.inv(R)
        S = (S + S.T) / 2
        S11, S12, S22 = S[:nw, :nw], S[:nw, nw:], S[nw:, nw:]
        At = Acl + Bw @ S12 @ Ccl
        q0 = Bw @ S11 @ Bw.T
        scale = max(float(np.linalg.norm(q0, 2)), np.finfo(float).tiny)
        for eps in EPSILONS:
            q = q0 + eps * scale * np.eye(n)
            try:
                X = sla.solve_continuous_are(
                    At.T, Ccl.T, (q + q.T) / 2, -np.linalg.inv(S22)
                )
            except (np.linalg.LinAlgError, ValueError):
                continue
            X = (X + X.T) / 2
            if np.all(np.isfinite(X)):
                yield X, {"gamma": g}, g


def _h2(v: Vertex, K: np.ndarray) -> Iterator[tuple[np.ndarray, dict, float]]:
    """(X, values, trace Q) for the H2 LMIs of ``K``, least trace Q first."""
    Acl, Bw = v["A"] + v["B1"] @ K, v["B2"]
    Ccl = v["C2"] + v["D22"] @ K
    n = Acl.shape[0]
    BB = Bw @ Bw.T
    scale = max(float(np.linalg.norm(BB, 2)), np.finfo(float).tiny)
    out = []
    for eps in EPSILONS:
        X = sla.solve_continuous_lyapunov(Acl, -(BB + eps * scale * np.eye(n)))
        X = (X + X.T) / 2
        CXC = Ccl @ X @ Ccl.T
        CXC = (CXC + CXC.T) / 2
        d = np.diag(CXC)
        floor = max(float(d.max()), np.finfo(float).tiny)
        for rel in EPSILONS:
            Q = CXC + rel * np.diag(np.maximum(d, 1e-3 * floor))
            out.append((X, {"Q": Q}, float(np.trace(Q))))
    yield from sorted(out, key=lambda c: c[2])


def _least_zeta(X, Ccl, D, mu, lam, hi) -> float:
    """The least zeta with the second peak-to-peak LMI definite (bisection)."""
    n, nw, nz = X.shape[0], D.shape[1], D.shape[0]
    CX = Ccl @ X

    def ok(z: float) -> bool:
        M = np.block(
            [
                [lam * X, np.zeros((n, nw)), CX.T],
                [np.zeros((nw, n)), (z - mu) * np.eye(nw), D.T],
                [CX, D, z * np.eye(nz)],
            ]
        )
        d = np.sqrt(np.abs(np.diag(M))) + np.finfo(float).tiny
        try:
            np.linalg.cholesky(M / d[:, None] / d[None, :])
        except np.linalg.LinAlgError:
            return False
        return True

    lo = mu
    if not ok(hi):
        return np.inf
    for _ in range(60):
        mid = np.sqrt(lo * hi) if lo > 0 else hi / 2
        if ok(mid):
            hi = mid
        else:
            lo = mid
        if hi <= lo * (1 + 1e-10):
            break
    return hi


def _l1(
    v: Vertex, K: np.ndarray, lam: float
) -> Iterator[tuple[np.ndarray, dict, float]]:
    """(X, values, zeta) for the peak-to-peak LMIs of ``K`` at ``lam``."""
    Acl, Bw = v["A"] + v["B1"] @ K, v["B2"]
    Ccl, D = v["C3"] + v["D32"] @ K, v["D31"]
    n = Acl.shape[0]
    As = Acl + 0.5 * lam * np.eye(n)
    if not _hurwitz(As):
        return
    BB = Bw @ Bw.T
    scale = max(float(np.linalg.norm(BB, 2)), np.finfo(float).tiny)
    for eps in EPSILONS:
        W = sla.solve_continuous_lyapunov(As, -(BB + eps * scale * np.eye(n)))
        W = (W + W.T) / 2
        # zeta(mu) >= mu; an upper bound: the static gain plus the peak of C W C'
        big = 1e3 * (
            1.0
            + float(np.linalg.norm(D, 2))
            + float(np.linalg.norm(Ccl @ W @ Ccl.T, 2)) / lam
        )

        def f(log_mu: float, W=W, big=big) -> float:
            mu = float(np.exp(log_mu))
            return _least_zeta(W / mu, Ccl, D, mu, lam, max(big, 4 * mu))

        a, b = np.log(big) - 60.0, np.log(big)
        r = (np.sqrt(5.0) - 1) / 2
        c, d = b - r * (b - a), a + r * (b - a)
        fc, fd = f(c), f(d)
        for _ in range(80):
            if fc <= fd:
                b, d, fd = d, c, fc
                c = b - r * (b - a)
                fc = f(c)
            else:
                a, c, fc = c, d, fd
                d = a + r * (b - a)
                fd = f(d)
            if b - a < 1e-7:
                break
        log_mu = c if fc <= fd else d
        mu, zeta = float(np.exp(log_mu)), min(fc, fd)
        if not np.isfinite(zeta):
            continue
        for delta in DELTAS:
            z = zeta * (1.0 + delta)
            yield W / mu, {"zeta": z, "mu": mu}, z


def candidates(
    kind: str,
    verts: list[Vertex],
    K: np.ndarray,
    known: dict,
) -> Iterator[tuple[np.ndarray, dict, float]]:
    """Candidate certificates ``(X, values, level)`` of the gain ``K``, least first.

    ``verts`` must hold one vertex; ``kind`` is ``"hinf"``, ``"h2"`` or
    ``"l1"`` (``known["lam"]`` for the last). ``X`` is in the caller's
    coordinates; ``Y = K X``. Nothing is yielded for a gain that does not
    stabilise the plant (or, for ``"l1"``, not faster than ``lam / 2``).
    """
    (v,) = verts
    if not np.all(np.isfinite(K)) or not _hurwitz(v["A"] + v["B1"] @ K):
        return
    tx, tu = _scaling.balance(verts)
    (w,) = _scaling.apply(verts, tx, tu)
    Kh = K / tu[:, None] * tx[None, :]  # u_hat = T_u^-1 K T_x x_hat
    if kind == "hinf":
        gen = _hinf(w, Kh)
    elif kind == "h2":
        gen = _h2(w, Kh)
    elif kind == "l1":
        gen = _l1(w, Kh, float(known["lam"]))
    else:  # pragma: no cover - the engine asks only for these kinds
        raise ValueError(f"kind must be 'hinf', 'h2' or 'l1'; got {kind!r}")
    try:
        floor = _norm_floor(kind, v, K)
        for Xh, vals, level in gen:
            if level < floor:  # below the closed loop's own norm, by rounding
                continue
            yield Xh * tx[:, None] * tx[None, :], vals, level
    except (np.linalg.LinAlgError, ValueError, ArithmeticError):
        return


#: How far above the closed loop's own norm, computed in the caller's
#: coordinates, a candidate's bound must be (relative, on the norm).
NORM_FLOOR = 2e-6


def _norm_floor(kind: str, v: Vertex, K: np.ndarray) -> float:
    """The least level a candidate may claim: the closed loop's H-infinity norm
    (Hamiltonian bisection), or its H2 norm squared (Lyapunov), computed on the
    plant as given, times ``1 + NORM_FLOOR``. The candidates are computed in
    balanced coordinates; with a large gain the two computations differ by
    more than the candidates' steps above the norm, and a bound must hold in
    both. Zero for ``"l1"`` (no closed form of the norm)."""
    Acl = v["A"] + v["B1"] @ K
    if kind == "hinf":
        C, D = v["C1"] + v["D12"] @ K, v["D11"]
        return _hinf_norm(Acl, v["B2"], C, D) * (1.0 + NORM_FLOOR)
    if kind == "h2":
        C = v["C2"] + v["D22"] @ K
        W = sla.solve_continuous_lyapunov(Acl, -v["B2"] @ v["B2"].T)
        return float(np.trace(C @ W @ C.T)) * (1.0 + NORM_FLOOR) ** 2
    return 0.0


_CHANNEL = {"hinf": ("C1", "D12"), "h2": ("C2", "D22"), "l1": ("C3", "D32")}


def riccati_gain(kind: str, verts: list[Vertex], known: dict) -> np.ndarray | None:
    """The LQR gain of the performance channel: a stabilising gain without a solver.

    ``u = K x`` minimising the energy of ``C x + D u`` (with ``D'D`` regularised
    by ``1e-9`` of its norm), for ``A + sigma I`` with ``sigma`` a little above
    ``lam / 2`` for ``"l1"`` (so the closed loop decays faster than ``lam/2``),
    0 otherwise; computed in balanced coordinates. For ``"h2"`` it is the H2
    optimal gain. None when the Riccati equation has no stabilising solution.
    """
    (v,) = verts
    tx, tu = _scaling.balance(verts)
    (w,) = _scaling.apply(verts, tx, tu)
    Cn, Dn = _CHANNEL[kind]
    A, B, C, D = w["A"], w["B1"], w[Cn], w[Dn]
    n, nu = B.shape
    sigma = 0.5 * float(known["lam"]) * (1.0 + 1e-3) if kind == "l1" else 0.0
    Q, R, S = C.T @ C, D.T @ D, C.T @ D
    R = R + 1e-9 * max(float(np.linalg.norm(R, 2)), 1.0) * np.eye(nu)
    Q = Q + 1e-9 * max(float(np.linalg.norm(Q, 2)), 1.0) * np.eye(n)
    try:
        P = sla.solve_continuous_are(A + sigma * np.eye(n), B, Q, R, s=S)
        Kh = -np.linalg.solve(R, B.T @ P + S.T)
    except (np.linalg.LinAlgError, ValueError):
        return None
    K = Kh * tu[:, None] / tx[None, :]  # K = T_u K_hat T_x^-1
    return K if np.all(np.isfinite(K)) else None


#: How far above the Riccati infimum of gamma the central gains are formed.
CENTRAL_DELTAS = (1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1)
#: Relative distances below a requested bound of the central gains tried there.
BELOW_DELTAS = (1e-3, 1e-4, 1e-5, 1e-6)


def _full_information(w: Vertex, gamma: float) -> np.ndarray | None:
    """The full-information Riccati solution P >= 0 at ``gamma``, or None.

    ``B = [B2, B1]``, ``D = [D11, D12]``, ``R = D'D - diag(gamma^2 I, 0)``:
    ``A'P + PA + C1'C1 - (PB + C1'D) R^-1 (B'P + D'C1) = 0``, stabilising.
    """
    A, C = w["A"], w["C1"]
    B = np.hstack([w["B2"], w["B1"]])
    D = np.hstack([w["D11"], w["D12"]])
    nw = w["B2"].shape[1]
    R = D.T @ D
    R[:nw, :nw] -= gamma**2 * np.eye(nw)
    try:
        P = sla.solve_continuous_are(A, B, C.T @ C, R, s=C.T @ D)
    except (np.linalg.LinAlgError, ValueError):
        return None
    P = (P + P.T) / 2
    if not np.all(np.isfinite(P)) or np.linalg.eigvalsh(P).min() < -1e-9 * max(
        1.0, float(np.abs(P).max())
    ):
        return None
    return P


def central_gains(verts: list[Vertex], hint: float | None) -> Iterator[np.ndarray]:
    """H-infinity central gains a little above the Riccati infimum of gamma.

    The infimum is located by bisection on the existence of the stabilising
    full-information solution ``P >= 0`` (balanced coordinates); then, for
    each ``delta`` of :data:`CENTRAL_DELTAS`, the gain ``u = F_u x`` of the
    full-information law at ``(1 + delta)`` times it. These are proposals for
    the single-plant H-infinity problem when the solver's points fail the
    check (near an infimum reached only with unbounded gains, the first
    deltas give huge gains, the later ones bounded ones): each is certified
    by :func:`candidates` and the engine's independent check, never trusted.
    """
    (v,) = verts
    tx, tu = _scaling.balance(verts)
    (w,) = _scaling.apply(verts, tx, tu)
    lo = float(np.linalg.norm(w["D11"], 2)) * (1 + 1e-9) + 1e-300
    hi = hint if hint is not None and np.isfinite(hint) and hint > lo else 1.0
    for _ in range(200):  # an upper level where the Riccati solution exists
        if _full_information(w, hi) is not None:
            break
        hi *= 2.0
    else:
        return
    if hint is not None and hint > lo:
        lo = max(lo, hint / 4.0)
        while lo > 1e-300 and _full_information(w, lo) is not None:
            lo /= 2.0
    for _ in range(60):
        mid = np.sqrt(lo * hi) if lo > 0 else hi / 2
        if _full_information(w, mid) is not None:
            hi = mid
        else:
            lo = mid
        if hi / max(lo, 1e-300) < 1 + 1e-9:
            break
    for delta in CENTRAL_DELTAS:
        K = _central_gain(w, tx, tu, hi * (1.0 + delta))
        if K is not None:
            yield K


def _central_gain(
    w: Vertex, tx: np.ndarray, tu: np.ndarray, gamma: float
) -> np.ndarray | None:
    """The full-information central gain at level ``gamma`` of the balanced plant
    ``w``, mapped back to the caller's units (None where the Riccati solution does not
    exist: ``gamma`` at or below the infimum)."""
    P = _full_information(w, gamma)
    if P is None:
        return None
    nw = w["B2"].shape[1]
    D = np.hstack([w["D11"], w["D12"]])
    B = np.hstack([w["B2"], w["B1"]])
    R = D.T @ D
    R[:nw, :nw] -= gamma**2 * np.eye(nw)
    try:
        F = -np.linalg.solve(R, B.T @ P + D.T @ w["C1"])
    except np.linalg.LinAlgError:
        return None
    K = F[nw:] * tu[:, None] / tx[None, :]
    return K if np.all(np.isfinite(K)) else None


def central_gains_below(verts: list[Vertex], gamma: float) -> Iterator[np.ndarray]:
    """Central gains at levels just below a requested H-infinity bound ``gamma``.

    The closed loop of the full-information central gain at level ``g`` has a norm
    below ``g``, so each of these (at ``g = gamma (1 - d)``, ``d`` of
    :data:`BELOW_DELTAS`, largest first) is a proposal for a design at the bound
    ``gamma`` when the solver's points fail the check; each is certified by
    :func:`candidates` and the engine's independent check, never trusted.
    """
    tx, tu = _scaling.balance(verts)
    (w,) = _scaling.apply(verts, tx, tu)
    for d in BELOW_DELTAS:
        K = _central_gain(w, tx, tu, gamma * (1.0 - d))
        if K is not None:
            yield K
