"""The LMIs, written once for cvxpy expressions and for numpy arrays."""

from __future__ import annotations

import numpy as np

# Each builder returns a list of (matrix, sign): sign -1 means "matrix < 0",
# +1 means "matrix > 0". With cvxpy variables it gives the constraints; with
# the numerical solution it gives the matrices the verification checks.


def _eye(k: int) -> np.ndarray:
    return np.eye(k)


def _blocks_hinf(v, X, Y, gamma, bmat):
    M = v["A"] @ X + v["B1"] @ Y
    Z = v["C1"] @ X + v["D12"] @ Y
    nw, nz = v["B2"].shape[1], v["C1"].shape[0]
    big = bmat(
        [
            [M + M.T, v["B2"], Z.T],
            [v["B2"].T, -gamma * _eye(nw), v["D11"].T],
            [Z, v["D11"], -gamma * _eye(nz)],
        ]
    )
    return [(big, -1)]


def _blocks_h2(v, X, Y, Q, bmat):
    M = v["A"] @ X + v["B1"] @ Y
    Z = v["C2"] @ X + v["D22"] @ Y
    nw = v["B2"].shape[1]
    return [
        (bmat([[M + M.T, v["B2"]], [v["B2"].T, -_eye(nw)]]), -1),
        (bmat([[Q, Z], [Z.T, X]]), +1),
    ]


def _blocks_l1(v, X, Y, zeta, mu, lam, bmat):
    M = v["A"] @ X + v["B1"] @ Y
    Z = v["C3"] @ X + v["D32"] @ Y
    n, nw, nz = X.shape[0], v["B2"].shape[1], v["C3"].shape[0]
    return [
        (bmat([[M + M.T + lam * X, v["B2"]], [v["B2"].T, -mu * _eye(nw)]]), -1),
        (
            bmat(
                [
                    [lam * X, np.zeros((n, nw)), Z.T],
                    [np.zeros((nw, n)), (zeta - mu) * _eye(nw), v["D31"].T],
                    [Z, v["D31"], zeta * _eye(nz)],
                ]
            ),
            +1,
        ),
    ]


def _sym(M):
    return (M + M.T) / 2


def _as_constraints(blocks, margin):
    cons = []
    for M, sign in blocks:
        k = M.shape[0]
        S = _sym(M)
        cons.append(S << -margin * np.eye(k) if sign < 0 else S >> margin * np.eye(k))
    return cons


def _worst_eig(blocks) -> float:
    """Largest of max eig(sign * -M) over blocks: < 0 iff every block is strictly
    definite as required."""
    worst = -np.inf
    for M, sign in blocks:
        ev = np.linalg.eigvalsh(_sym(np.asarray(M, float)))
        worst = max(worst, float(ev.max()) if sign < 0 else float(-ev.min()))
    return worst


def _region_block(L: np.ndarray, M: np.ndarray, X, N, bmat):
    k = L.shape[0]
    return bmat(
        [
            [L[i, j] * X + M[i, j] * N + M[j, i] * N.T for j in range(k)]
            for i in range(k)
        ]
    )


#: The rounding allowance of the independent check, in units of ``k eps`` for a
#: ``k x k`` block scaled to a unit diagonal: rebuilding a block in numpy and
#: computing its eigenvalues perturbs them by a few ``k eps`` relative to the
#: entries (backward stability of the symmetric eigensolver), so a smaller
#: margin proves nothing.
ROUNDING = 64.0


def _check_blocks(blocks) -> tuple[float, float, bool]:
    """The definiteness of every block, absolute and relative to its own data.

    Returns ``(worst, relative, ok)``. ``worst`` is the largest eigenvalue of
    the sign-normalised blocks (``-M`` for ``M > 0``, ``M`` for ``M < 0``), so
    ``worst < 0`` means every rebuilt matrix is definite with the right sign.
    ``relative`` is the margin each block achieves measured against its own
    data: the smallest eigenvalue of ``D S D`` with ``S`` the sign-normalised
    block (``-M`` or ``M``, to be positive definite) and ``D = diag(S)^{-1/2}``,
    a congruence, which changes no sign of an eigenvalue but makes the
    diagonal 1 whatever the units. ``ok`` requires, for every block, a positive
    diagonal, ``worst < 0`` and ``relative > ROUNDING k eps``: definite, and by
    more than the rounding errors of the check itself. It never accepts a
    block that is not definite.
    """
    worst, relative, ok = -np.inf, np.inf, True
    for M, sign in blocks:
        S = _sym(np.asarray(M, float)) * (-1.0 if sign < 0 else 1.0)  # want S > 0
        ev = np.linalg.eigvalsh(S)
        worst = max(worst, float(-ev.min()))
        d = np.diag(S)
        if not np.all(d > 0):
            ok, relative = False, min(relative, float(ev.min()))
            continue
        s = 1.0 / np.sqrt(d)
        rel = float(np.linalg.eigvalsh(S * s[:, None] * s[None, :]).min())
        relative = min(relative, rel)
        ok = ok and rel > ROUNDING * S.shape[0] * np.finfo(float).eps
    return worst, relative, ok and worst < 0
