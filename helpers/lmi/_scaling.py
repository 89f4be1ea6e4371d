"""Diagonal balancing of a plant before its LMIs are built.

With ``x = T_x x_hat`` and ``u = T_u u_hat`` (``T_x = diag(t_x)``,
``T_u = diag(t_u)``) the plant becomes ``A_hat = T_x^{-1} A T_x``,
``B1_hat = T_x^{-1} B1 T_u``, ``B2_hat = T_x^{-1} B2``, ``C_hat = C T_x``,
``D_hat = D T_u`` for the input feed-throughs (``D11`` and ``D31`` do not
change). Every closed-loop norm is unchanged, and so is every LMI of
:mod:`helpers.lmi` after the congruence ``diag(T_x^{-1}, I)``: a solution
``(X_hat, Y_hat)`` of the balanced problem gives ``X = T_x X_hat T_x``,
``Y = T_u Y_hat T_x`` for the original one, with the same bound and the
same scalars (gamma, Q, mu, zeta), and ``K = T_u K_hat T_x^{-1}``. The
scalings are powers of two, so applying them and mapping back adds no
rounding error. The certificate is always checked on the original plant.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

Vertex = dict[str, np.ndarray]

ROW_STATE = ("A", "B1", "B2")  # rows multiplied by T_x^{-1}
COL_STATE = ("A", "C1", "C2", "C3")  # columns multiplied by T_x
COL_INPUT = ("B1", "D12", "D22", "D32")  # columns multiplied by T_u

#: A plant is balanced before its first solve only when the balancing
#: scalings span more than this factor (three decades, as a power of two).
BADLY_SCALED = 2.0**10


def _pow2(t: np.ndarray) -> np.ndarray:
    return np.exp2(np.round(np.log2(t)))


#: The matrices of each performance channel (output-scaled by ``c``).
CHANNELS = {
    "hinf": ("C1", "D11", "D12"),
    "h2": ("C2", "D22"),
    "l1": ("C3", "D31", "D32"),
}
#: How X (and Y) and each solver value of a channel scale back: ``X = c^p X_hat``,
#: ``value = value_hat / c^q`` for each (name, q), and the level ``/ c^q``.
_BACK = {
    "hinf": (1, {"gamma": 1}, 1),
    "h2": (0, {"Q": 2}, 2),
    "l1": (1, {"zeta": 1, "mu": 1}, 1),
}
#: The output is scaled before the first solve only when the estimated bound is
#: outside [1/32, 32] (the book's plants are inside: their path does not change).
OUTPUT_RANGE = 2.0**5


@dataclass(frozen=True)
class Scale:
    """The scalings of one solve: states ``tx``, inputs ``tu`` (after the
    output of ``channel`` is multiplied by ``out``)."""

    tx: np.ndarray
    tu: np.ndarray
    out: float = 1.0
    channel: str | None = None

    def apply(self, verts: list[Vertex]) -> list[Vertex]:
        """The scaled vertices (new dicts)."""
        if self.out != 1.0:
            names = CHANNELS[self.channel]
            verts = [
                {k: (M * self.out if k in names else M) for k, M in v.items()}
                for v in verts
            ]
        return apply(verts, self.tx, self.tu)

    def level(self, level: float) -> float:
        """A level (gamma, trace Q, zeta) of the original problem, in the scaled one."""
        if self.out == 1.0:
            return level
        return level * self.out ** _BACK[self.channel][2]

    def level_back(self, level: float) -> float:
        """A level of the scaled problem, in the original one."""
        if self.out == 1.0:
            return level
        return level / self.out ** _BACK[self.channel][2]

    def unscale(
        self, X: np.ndarray, Y: np.ndarray, vals: dict, level: float
    ) -> tuple[np.ndarray, np.ndarray, dict, float]:
        """The original problem's X, Y, solver values and level."""
        X, Y = unscale(X, Y, self.tx, self.tu)
        if self.out == 1.0:
            return X, Y, vals, level
        p, names, _ = _BACK[self.channel]
        f = self.out**p
        vals = {
            k: (v / self.out ** names[k] if k in names else v) for k, v in vals.items()
        }
        return X * f, Y * f, vals, self.level_back(level)


def output_factor(
    channel: str | None, verts: list[Vertex], gain: np.ndarray | None
) -> float:
    """The power of two ``c`` that brings the channel's bound near 1, or 1.

    The bound is estimated from a stabilising ``gain`` (the LQR gain of the
    channel, :func:`helpers.lmi._gain.riccati_gain`): the largest over the
    vertices of the closed loop's H2 norm plus the norm of the feed-through
    from ``w``; 1 when the estimate is within ``OUTPUT_RANGE`` of 1, or when
    there is no estimate.
    """
    import scipy.linalg as sla

    if channel is None or gain is None:
        return 1.0
    C, *D = CHANNELS[channel]
    est = 0.0
    try:
        for v in verts:
            Acl = v["A"] + v["B1"] @ gain
            if not np.linalg.eigvals(Acl).real.max() < 0:
                return 1.0
            Ccl = v[C] + v[D[-1]] @ gain
            W = sla.solve_continuous_lyapunov(Acl, -v["B2"] @ v["B2"].T)
            h2 = float(np.sqrt(max(np.trace(Ccl @ W @ Ccl.T), 0.0)))
            ff = float(np.linalg.norm(v[D[0]], 2)) if len(D) == 2 else 0.0
            est = max(est, h2 + ff)
    except (np.linalg.LinAlgError, ValueError):
        return 1.0
    if not (np.isfinite(est) and est > 0) or 1 / OUTPUT_RANGE <= est <= OUTPUT_RANGE:
        return 1.0
    return float(np.exp2(-np.round(np.log2(est))))


def apply(verts: list[Vertex], tx: np.ndarray, tu: np.ndarray) -> list[Vertex]:
    """The balanced vertices (new dicts; the originals are not changed)."""
    out = []
    for v in verts:
        w = dict(v)
        for name, M in v.items():
            if name in ROW_STATE:
                M = M / tx[:, None]
            if name in COL_STATE:
                M = M * tx[None, :]
            if name in COL_INPUT:
                M = M * tu[None, :]
            w[name] = M
        out.append(w)
    return out


def unscale(
    X: np.ndarray, Y: np.ndarray, tx: np.ndarray, tu: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """``X = T_x X_hat T_x``, ``Y = T_u Y_hat T_x``: the original LMIs' variables."""
    return X * tx[:, None] * tx[None, :], Y * tu[:, None] * tx[None, :]


def balance(verts: list[Vertex], sweeps: int = 6) -> tuple[np.ndarray, np.ndarray]:
    """State and input scalings that balance the plant (powers of two).

    Osborne's iteration on the states: ``t_x[i]`` equalises the norm of row
    ``i`` of ``[A B1 B2]`` (without the diagonal of A) with that of column
    ``i`` of ``[A; C]``, over all vertices. Each input is then scaled so that
    its column of ``[B1; D]`` has the size of the balanced A (the RMS of its
    entries, or 1 when A = 0).
    """
    n = verts[0]["A"].shape[0]
    nu = verts[0]["B1"].shape[1]
    tx, tu = np.ones(n), np.ones(nu)
    for _ in range(sweeps):
        bal = apply(verts, tx, tu)
        row = np.zeros(n)
        col = np.zeros(n)
        for v in bal:
            A0 = v["A"] - np.diag(np.diag(v["A"]))
            for name in ROW_STATE:
                row += np.sum((A0 if name == "A" else v[name]) ** 2, axis=1)
            for name in COL_STATE:
                if name in v:
                    col += np.sum((A0 if name == "A" else v[name]) ** 2, axis=0)
        good = (row > 0) & (col > 0)
        step = np.ones(n)
        step[good] = (row[good] / col[good]) ** 0.25
        tx = tx * step
        bal = apply(verts, tx, tu)
        size = np.sqrt(np.mean([np.mean(v["A"] ** 2) for v in bal]))
        if not size > 0:
            size = 1.0
        ucol = np.zeros(nu)
        for v in bal:
            for name in COL_INPUT:
                if name in v:
                    ucol += np.sum(v[name] ** 2, axis=0)
        ucol = np.sqrt(ucol / len(bal))
        ok = ucol > 0
        tu[ok] = tu[ok] * size / ucol[ok]
        if np.all(np.abs(np.log2(step)) < 0.25):
            break
    return _pow2(tx), _pow2(tu)


def spread(t: np.ndarray) -> float:
    """``max(t) / min(t)``: how many times the largest scaling exceeds the least."""
    return float(np.max(t) / np.min(t))


def badly_scaled(tx: np.ndarray, tu: np.ndarray) -> bool:
    """The cheap up-front test: do the balancing scalings span > ``BADLY_SCALED``?

    Equivalently, the row and column norms of the plant's data are more than
    three decades apart in some state or input. The book's own plants are not
    (``tests/test_lmi.py`` checks it), so they take the unscaled path.
    """
    return spread(tx) > BADLY_SCALED or spread(tu) > BADLY_SCALED


def trivial(tx: np.ndarray, tu: np.ndarray) -> bool:
    """Every scaling is 1: balancing would solve the same problem again."""
    return bool(np.all(tx == 1.0) and np.all(tu == 1.0))


def describe(scale: Scale) -> str:
    """The scalings in a few words, for the ladder's steps."""

    def span(t: np.ndarray) -> str:
        lo, hi = (int(np.log2(v)) for v in (t.min(), t.max()))
        return f"2^{lo}" if lo == hi else f"2^{lo} to 2^{hi}"

    out = f", outputs x 2^{int(np.log2(scale.out))}" if scale.out != 1.0 else ""
    return f"states x {span(scale.tx)}, inputs x {span(scale.tu)}{out}"


def record(scale: Scale | None, up_front: bool) -> dict:
    """What ``Synthesis.extra["scaling"]`` holds: the scalings of the certified
    solve (None when it was unscaled; ``output`` the factor of the performance
    output), and whether the plant was scaled before its first solve."""
    if scale is None:
        return {"state": None, "input": None, "output": 1.0, "up_front": up_front}
    return {
        "state": scale.tx.copy(),
        "input": scale.tu.copy(),
        "output": scale.out,
        "up_front": up_front,
    }


def transform(verts: list[Vertex], T: np.ndarray) -> list[Vertex]:
    """The vertices in the state coordinates ``x = T x_hat`` (any invertible T).

    ``A_hat = T^{-1} A T``, ``B_hat = T^{-1} B``, ``C_hat = C T``; the inputs
    keep their units. With a fixed gain ``K`` (``K_hat = K T``) every LMI of
    :mod:`helpers.lmi` is the same after the congruence ``diag(T^{-1}, I)``,
    and ``X = T X_hat T'`` maps a solution back.
    """
    Ti = np.linalg.inv(T)
    out = []
    for v in verts:
        w = dict(v)
        for name, M in v.items():
            if name in ROW_STATE:
                M = Ti @ M
            if name in COL_STATE:
                M = M @ T
            w[name] = M
        out.append(w)
    return out


def closed_loop_coordinates(
    verts: list[Vertex], K: np.ndarray, X0: np.ndarray
) -> np.ndarray:
    """T with ``T T'`` the closed loop's disturbance Gramian, sized like ``X0``.

    ``W = sum_i W_i``, ``(A_i + B1_i K) W_i + W_i (A_i + B1_i K)' + B2_i B2_i'
    + eps I = 0`` (eps = 1e-9 of ``|B2_i|^2``, so that W is definite), scaled
    to the trace of the solver's X0; the certificate of a gain is near
    ``T T'`` in every LMI of the package, so in these coordinates it is near
    the identity.
    """
    import scipy.linalg as sla

    n = K.shape[1]
    W = np.zeros((n, n))
    for v in verts:
        Acl = v["A"] + v["B1"] @ K
        BB = v["B2"] @ v["B2"].T
        eps = 1e-9 * max(float(np.linalg.norm(BB, 2)), np.finfo(float).tiny)
        Wi = sla.solve_continuous_lyapunov(Acl, -(BB + eps * np.eye(n)))
        W += (Wi + Wi.T) / 2
    t0 = float(np.trace(X0))
    if np.isfinite(t0) and t0 > 0:
        W *= t0 / float(np.trace(W))
    return np.linalg.cholesky(W)
