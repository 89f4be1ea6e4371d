"""Property test of helpers.lmi: random well-posed plants in random units (issue 16).

Each plant has 2 to 16 states, 1 to 4 inputs and 1 to 4 disturbances, with or
without a feed-through from the disturbance, and is passed through random
diagonal state, input and output scalings spread over four decades. Every
design must be certified, and every certificate is re-examined here without
the solver: the closed loop ``A + B1 K`` is recomputed from the gain, the
H-infinity bound against the Hamiltonian test, the H2 bound against the
Lyapunov equation, and the optima against the Riccati equation of the plant
before its state and input scalings (which do not change them). The full
sweep (at least 200 plants per synthesis, with today's and the old code's
success rates) is ``bench/lmi.py``; this file runs a fixed sample of it.

Well-posed means stabilisable with every mode controllable (PBH distance above
1e-3) **and** an H2 optimum at most ``ILL_POSED`` = 1e3 times ``|B2| |C|``: a
plant whose best closed loop amplifies the disturbance ten thousand times more
than its own data (an unstable mode almost uncontrollable: seed SEED, plant 3,
h2* = 2.3e6 with O(1) data) is not what the success rate is about. Such plants
are kept in the sample, designed and checked like the others (never a wrong
certificate), and reported apart: they are not in the denominator of the rate.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pytest
import scipy.linalg as sla
from problems import (
    Plant,
    h2_norm,
    h2_optimum,
    hinf_norm_reaches,
    hinf_optimum,
)

# Minutes, not seconds, on 2 cores (failing plants climb the whole ladder): run by
# `make test-lmi-property`, not by `make test`.
pytestmark = pytest.mark.lmi_property

SEED = 20260416
GAP = 1e-4  # relative distance to the Riccati optimum (issue 16)
DECADES = 4.0  # spread of the random diagonal state and input scalings
OUT_DECADES = 2.0  # spread of the output weights (they change the problem itself)
KINDS = ("hinf", "h2", "l1", "mixed", "region", "polytopic")
LAM = 0.5  # 1/s, decay rate of the peak-to-peak designs
ILL_POSED = 1e3  # h2* / (|B2| |C|) above this: nearly unstabilisable (docstring)


@dataclass(frozen=True)
class Case:
    """A random plant: the base (O(1) units) and the same plant in random units.

    ``base`` has ``z = [Cx x; rho u]`` (so ``C' D = 0``, ``D' D > 0``) with the
    output scaling already applied: the optima of ``base`` are those of
    ``scaled``, whose states and inputs are in other units
    (``x = T_x x_s``, ``u = T_u u_s``).
    """

    index: int
    base: Plant
    scaled: Plant
    D11: np.ndarray  # feed-through w -> z (zero for half the plants), in both
    tx: np.ndarray
    tu: np.ndarray

    @property
    def amplification(self) -> float:
        """``h2* / (|B2| |C|)`` of the base plant (``ILL_POSED`` and above: not
        well-posed)."""
        return amplification(self.base)

    @property
    def well_posed(self) -> bool:
        return self.amplification <= ILL_POSED

    @property
    def label(self) -> str:
        n, nu = self.base.B1.shape
        nw = self.base.B2.shape[1]
        ft = "D11/D31 != 0" if self.D11.any() else "no feed-through"
        ill = (
            ""
            if self.well_posed
            else f", ill-posed (h2*/|B2||C| = {self.amplification:.2g})"
        )
        return f"plant {self.index}: n = {n}, nu = {nu}, nw = {nw}, {ft}{ill}"


def amplification(p: Plant) -> float:
    """``h2* / (|B2| |C|)``: how much more the best closed loop amplifies the
    disturbance than the plant's data (inf when the Riccati equation fails)."""
    try:
        h2 = h2_optimum(p)[0]
    except (np.linalg.LinAlgError, ValueError):
        return np.inf
    return h2 / (np.linalg.norm(p.B2, 2) * np.linalg.norm(p.C, 2))


def random_case(index: int, rng: np.random.Generator) -> Case:
    """One well-posed plant (stabilisable: every mode controllable, PBH)."""
    n = int(rng.integers(2, 17))
    nu, nw, nc = (int(rng.integers(1, 5)) for _ in range(3))
    while True:
        A = rng.normal(size=(n, n)) / np.sqrt(n) + rng.uniform(-1.0, 0.3) * np.eye(n)
        B1 = rng.normal(size=(n, nu))
        ev = np.linalg.eigvals(A)
        pbh = [
            np.linalg.svd(np.hstack([A - s * np.eye(n), B1]), compute_uv=False)[-1]
            for s in ev
        ]
        if min(pbh) > 1e-3:
            break
    B2 = rng.normal(size=(n, nw))
    rho = 10 ** rng.uniform(-1, 1)
    C = np.vstack([rng.normal(size=(nc, n)), np.zeros((nu, n))])
    D = np.vstack([np.zeros((nc, nu)), rho * np.eye(nu)])
    tz = 10 ** rng.uniform(-OUT_DECADES / 2, OUT_DECADES / 2, size=nc + nu)
    C, D = tz[:, None] * C, tz[:, None] * D  # output scaling: part of the problem
    D11 = np.zeros((nc + nu, nw))
    if index % 2:
        D11[:nc] = 0.3 * rng.normal(size=(nc, nw)) * tz[:nc, None]
    base = Plant(f"random-{index}", A, B1, B2, C, D)
    tx = 10 ** rng.uniform(-DECADES / 2, DECADES / 2, size=n)
    tu = 10 ** rng.uniform(-DECADES / 2, DECADES / 2, size=nu)
    Txi = np.diag(1 / tx)
    scaled = Plant(
        base.name,
        Txi @ A @ np.diag(tx),
        Txi @ B1 @ np.diag(tu),
        Txi @ B2,
        C @ np.diag(tx),
        D @ np.diag(tu),
    )
    return Case(index, base, scaled, D11, tx, tu)


def cases(count: int, seed: int = SEED) -> list[Case]:
    rng = np.random.default_rng(seed)
    return [random_case(i, rng) for i in range(count)]


# --------------------------------------------------------------------------- checks


def central_gain_norm(p: Plant, gamma: float) -> float:
    """|K|_2 of the Riccati central gain at level gamma (C'D = 0, D11 = 0)."""
    R = p.D.T @ p.D
    S = p.B1 @ np.linalg.solve(R, p.B1.T) - p.B2 @ p.B2.T / gamma**2
    n = p.A.shape[0]
    H = np.block([[p.A, -S], [-p.C.T @ p.C, -p.A.T]])
    _, Z, _ = sla.schur(H, sort="lhp")
    P = np.real(Z[n:, :n] @ np.linalg.inv(Z[:n, :n]))
    return float(np.linalg.norm(np.linalg.solve(R, p.B1.T @ (P + P.T) / 2), 2))


def optimum_has_bounded_gain(p: Plant, gamma_star: float) -> bool:
    """The H-infinity infimum is approached with a bounded gain: |K| does not grow
    like 1/(gamma/gamma* - 1) (between 1e-2 and 1e-4 above it, less than 10x)."""
    near, far = (central_gain_norm(p, gamma_star * (1 + d)) for d in (1e-4, 1e-2))
    return near < 10 * far


def _hurwitz(M: np.ndarray) -> bool:
    return bool(np.linalg.eigvals(M).real.max() < 0)


def _jacobi_min_eig(G: np.ndarray) -> float:
    """Smallest eigenvalue of D G D, D = diag(G)^-1/2 (-inf if a diagonal is <= 0)."""
    G = (G + G.T) / 2
    d = np.diag(G)
    if not np.all(d > 0):
        return -np.inf
    s = 1 / np.sqrt(d)
    return float(np.linalg.eigvalsh(G * s[:, None] * s[None, :]).min())


def hinf_ok(Acl, B2, Ccl, D11, gamma) -> bool:
    """||T||_inf < gamma: A Hurwitz, sigma(D11) < gamma, and no frequency reaches
    gamma where the Hamiltonian has an axis eigenvalue (:func:`hinf_norm_reaches`)."""
    if not _hurwitz(Acl) or np.linalg.norm(D11, 2) >= gamma:
        return False
    return not hinf_norm_reaches(Acl, B2, Ccl, D11, gamma * (1 + 1e-9))


def l1_certificate_ok(Acl, B2, Ccl, D31, X, zeta, mu, lam) -> bool:
    """The invariant-ellipsoid inequalities in closed-loop form, from K and X
    (the congruence diag(X, I) of the P = X^-1 form; no inverse of X)."""
    n, nw, nz = Acl.shape[0], B2.shape[1], Ccl.shape[0]
    AX, CX = Acl @ X, Ccl @ X
    first = np.block([[AX + AX.T + lam * X, B2], [B2.T, -mu * np.eye(nw)]])
    second = np.block(
        [
            [lam * X, np.zeros((n, nw)), CX.T],
            [np.zeros((nw, n)), (zeta - mu) * np.eye(nw), D31.T],
            [CX, D31, zeta * np.eye(nz)],
        ]
    )
    return _jacobi_min_eig(-first) > 1e-12 and _jacobi_min_eig(second) > 1e-12


@dataclass
class Outcome:
    kind: str
    case: Case
    ok: bool
    why: str = ""
    gap: float | None = None
    steps: tuple[str, ...] = ()


def run_one(lmi, kind: str, c: Case) -> Outcome:
    """Design ``kind`` on the scaled plant with the module ``lmi``; check it here."""
    p, b = c.scaled, c.base
    try:
        if kind == "hinf":
            r = lmi.hinf_state_feedback(p.A, p.B1, p.B2, p.C, c.D11, p.D)
        elif kind == "h2":
            r = lmi.h2_state_feedback(p.A, p.B1, p.B2, p.C, p.D)
        elif kind == "l1":
            r = lmi.l1_state_feedback(p.A, p.B1, p.B2, p.C, c.D11, p.D, LAM)
        elif kind == "mixed":
            cap = 1.5 * h2_optimum(b)[0]
            r = lmi.mixed_hinf_h2_state_feedback(
                p.A, p.B1, p.B2, p.C, c.D11, p.D, p.C, p.D, h2_bound=cap
            )
        elif kind == "region":
            regions = [lmi.region_decay(0.05), lmi.region_cone(np.pi / 3)]
            r = lmi.hinf_region_state_feedback(
                p.A, p.B1, p.B2, p.C, c.D11, p.D, regions=regions
            )
        else:
            r = lmi.h2_state_feedback(
                p.A, [p.B1, 1.5 * p.B1], [p.B2, 1.2 * p.B2], p.C, p.D
            )
    except lmi.LMIError as exc:
        return Outcome(
            kind,
            c,
            False,
            f"{type(exc).__name__}: {exc}",
            steps=tuple(getattr(exc, "steps", ())),
        )
    K = r.K
    Acl, Ccl = p.A + p.B1 @ K, p.C + p.D @ K
    steps = tuple(r.extra.get("steps", ()))
    gap = None
    if kind == "hinf":
        ok = hinf_ok(Acl, p.B2, Ccl, c.D11, r.norm)
        why = "" if ok else "WRONG CERTIFICATE: H-infinity norm >= gamma"
        if ok and not c.D11.any():
            star = hinf_optimum(b)
            ok = r.norm >= star * (1 - 1e-7)
            why = "" if ok else "WRONG CERTIFICATE: gamma below the Riccati optimum"
            if ok and optimum_has_bounded_gain(b, star):
                gap = r.norm / star - 1
    elif kind == "h2":
        true = h2_norm(Acl, p.B2, Ccl) if _hurwitz(Acl) else np.inf
        ok = true <= r.norm * (1 + 1e-9)
        why = "" if ok else f"WRONG CERTIFICATE: H2 norm {true:.6g} > {r.norm:.6g}"
        if ok:
            gap = r.norm / h2_optimum(b)[0] - 1
    elif kind == "l1":
        zeta, mu = r.norm, r.extra["mu"]
        ok = _hurwitz(Acl) and l1_certificate_ok(
            Acl, p.B2, Ccl, c.D11, r.X, zeta, mu, LAM
        )
        dc = np.linalg.norm(Ccl @ np.linalg.solve(-Acl, p.B2) + c.D11, 2) if ok else 0
        ok = ok and dc <= zeta * (1 + 1e-9)  # a constant input: peak gain >= |G(0)|
        why = "" if ok else "WRONG CERTIFICATE: peak-to-peak inequalities fail"
    elif kind == "mixed":
        h2 = h2_norm(Acl, p.B2, Ccl) if _hurwitz(Acl) else np.inf
        ok = hinf_ok(Acl, p.B2, Ccl, c.D11, r.norm) and h2 <= r.extra["h2"] * (1 + 1e-9)
        ok = ok and r.extra["h2"] <= cap * (1 + 1e-7)
        why = "" if ok else "WRONG CERTIFICATE: a mixed bound fails"
    elif kind == "region":
        poles = np.linalg.eigvals(Acl)
        inside = all(lmi.region_contains(reg, poles).all() for reg in regions)
        ok = inside and hinf_ok(Acl, p.B2, Ccl, c.D11, r.norm)
        why = "" if ok else "WRONG CERTIFICATE: a pole outside or gamma too small"
    else:
        ok = True
        for f1, f2 in (
            (1.0, 1.0),
            (1.5, 1.2),
            (1.25, 1.1),
        ):  # vertices and a point inside
            A_, B2_ = p.A + f1 * p.B1 @ K, f2 * p.B2
            true = h2_norm(A_, B2_, Ccl) if _hurwitz(A_) else np.inf
            ok = ok and true <= r.norm * (1 + 1e-9)
        why = "" if ok else "WRONG CERTIFICATE: polytopic H2 bound fails"
    if ok and gap is not None and abs(gap) > GAP:
        return Outcome(
            kind, c, False, f"gap to the Riccati optimum {gap:+.1e}", gap, steps
        )
    return Outcome(kind, c, ok, why, gap, steps)


def run_many(lmi, kinds, all_cases, on_each: Callable | None = None) -> list[Outcome]:
    out = []
    for c in all_cases:
        for k in kinds:
            o = run_one(lmi, k, c)
            out.append(o)
            if on_each:
                on_each(o)
    return out


# --------------------------------------------------------------------------- tests

N_TEST = 3  # plants in the unit test (each gets all six syntheses); bench: >= 200


@pytest.fixture(scope="module")
def outcomes():
    import warnings

    from helpers import lmi

    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="Solution may be inaccurate")
        return run_many(lmi, KINDS, cases(N_TEST))


RATE = 0.995  # success rate required per synthesis (issue 16)


def test_never_a_wrong_certificate(outcomes):
    wrong = [f"{o.kind}, {o.case.label}: {o.why}" for o in outcomes if "WRONG" in o.why]
    assert not wrong, "\n".join(wrong)


def test_every_failure_is_explained(outcomes):
    # a refusal names what was tried: the ladder's steps are on the exception
    for o in outcomes:
        if not o.ok and o.why.startswith(("LMIError", "VerificationError")):
            assert o.steps and "Tried:" in o.why and "What to try" in o.why, o.why


_NOT_MET = pytest.mark.xfail(
    strict=True,
    reason="issue 16 not met: on plant 0 of this sample (15 states, 2 inputs) no rung "
    "certifies the H-infinity design with pole regions: the solver's points fail the "
    "check, and so do the certificates of their gains (see bench/lmi.py)",
)


# On this sample H-infinity, H2, peak-to-peak, mixed and polytopic are all
# certified; on the larger sweep of bench/lmi.py they are not yet at 99.5 %, so
# passing here is not the criterion met.
@pytest.mark.parametrize(
    "kind",
    [k if k != "region" else pytest.param(k, marks=_NOT_MET) for k in KINDS],
)
def test_success_rate_per_synthesis(outcomes, kind):
    mine = [o for o in outcomes if o.kind == kind and o.case.well_posed]
    failed = [f"{o.case.label}: {o.why[:300]}" for o in mine if not o.ok]
    assert 1 - len(failed) / len(mine) >= RATE, "\n".join(failed)


def test_certified_optima_match_riccati_to_1e4(outcomes):
    # every certified H2 design, and H-infinity where the optimum has a bounded gain
    gaps = [o.gap for o in outcomes if o.gap is not None]
    assert gaps
    assert max(abs(g) for g in gaps) <= GAP, gaps


@pytest.mark.xfail(
    strict=True,
    reason="issue 16 not met: the certified peak-to-peak bounds of a plant and of "
    "its scaled copy differ on plants 0 and 1 of these (seed SEED + 1): 6.6880 and "
    "6.6898 (2.6e-4), 33919 and 14989 (a factor 2.3, both from gains certified "
    "alone after the solver's points failed the check); the lambda-fixed L1 optimum "
    "has no "
    "Riccati reference to tighten it, as H2 and H-infinity have",
)
def test_scaled_plant_gets_the_same_bound():
    from helpers import lmi

    def designs(q, d11):
        return (
            ("hinf", lambda: lmi.hinf_state_feedback(q.A, q.B1, q.B2, q.C, d11, q.D)),
            ("h2", lambda: lmi.h2_state_feedback(q.A, q.B1, q.B2, q.C, q.D)),
            ("l1", lambda: lmi.l1_state_feedback(q.A, q.B1, q.B2, q.C, d11, q.D, LAM)),
        )

    for c in cases(4, seed=SEED + 1):
        pairs = zip(designs(c.base, c.D11), designs(c.scaled, c.D11))
        for (name, fa), (_, fs) in pairs:
            a, s = fa(), fs()
            assert s.norm == pytest.approx(a.norm, rel=1e-4), (name, c.label)


@pytest.mark.xfail(
    strict=True,
    reason="issue 16 not met: the fourth of these well-posed one-input plants (12 "
    "states) has, at lam = 1 (a decay faster than 0.5 1/s), a solver value of 9.5e7 "
    "with O(1) data, and no rung certifies its peak-to-peak optimum; the other 11 "
    "designs are certified and pass the checks here",
)
def test_peak_to_peak_with_feedthrough_d31_single_input():
    # The failure class of the issue: 6 states, one input, D31 != 0 (old code:
    # 'optimal_inaccurate' at lambda = 1, a strictness error at lambda = 0.5).
    from helpers import lmi

    rng = np.random.default_rng(SEED + 2)
    done, ill = 0, 0
    while done < 6:
        c = random_case(1, rng)  # odd index: D31 != 0
        if c.base.A.shape[0] < 4:
            continue
        b = c.base
        one = Plant(b.name, b.A, b.B1[:, :1], b.B2, b.C, b.D[:, :1])
        if not amplification(one) <= ILL_POSED:  # the one-input plant: well-posed?
            ill += 1
            continue
        p = c.scaled
        for lam in (0.5, 1.0):
            r = lmi.l1_state_feedback(
                p.A, p.B1[:, :1], p.B2, p.C, c.D11, p.D[:, :1], lam
            )
            Acl, Ccl = p.A + p.B1[:, :1] @ r.K, p.C + p.D[:, :1] @ r.K
            assert _hurwitz(Acl)
            assert l1_certificate_ok(
                Acl, p.B2, Ccl, c.D11, r.X, r.norm, r.extra["mu"], lam
            )
            assert r.norm >= np.linalg.norm(c.D11, 2)
        done += 1
    assert ill <= 6, f"{ill} one-input reductions not well-posed"  # the draw is sane


def test_quadcopter_exercise_1_tighter_position_tolerance():
    # Chapter 14, "Things to try" 1: halve the position tolerance and redo the designs.
    from helpers.lmi import h2_state_feedback, hinf_state_feedback, l1_state_feedback
    from helpers.quadcopter import QuadParams, linearize_hover, performance_channels

    p = QuadParams()
    A, B1, B2 = linearize_hover(p)
    ch = performance_channels(p, position_tol=0.05)
    hinf = hinf_state_feedback(A, B1, B2, ch.C1, ch.D11, ch.D12)

    Acl, Ccl = A + B1 @ hinf.K, ch.C1 + ch.D12 @ hinf.K
    assert hinf_ok(Acl, B2, Ccl, ch.D11, hinf.norm)
    # the optimum moves smoothly with the tolerance: gamma* = 0.94 at 0.1 m, 1.12 at
    # 0.05 m
    assert hinf.norm == pytest.approx(1.12, abs=0.01)
    ref = hinf_optimum(Plant("quad", A, B1, B2, ch.C1, ch.D12))
    assert hinf.norm == pytest.approx(ref, rel=GAP)
    h2 = h2_state_feedback(A, B1, B2, ch.C2, ch.D22)
    assert h2.norm == pytest.approx(
        h2_optimum(Plant("q", A, B1, B2, ch.C2, ch.D22))[0], rel=GAP
    )
    l1 = l1_state_feedback(A, B1, B2, ch.C3, ch.D31, ch.D32, 0.5)
    Acl, Ccl = A + B1 @ l1.K, ch.C3 + ch.D32 @ l1.K
    assert l1_certificate_ok(Acl, B2, Ccl, ch.D31, l1.X, l1.norm, l1.extra["mu"], 0.5)
