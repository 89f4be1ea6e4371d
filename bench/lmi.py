"""LMI synthesis benchmark: Clarabel against SCS through cvxpy (issue 11, part 2).

Times what the book runs, the :mod:`helpers.lmi` syntheses, on the 12-state
quadcopter of chapter 14 (H-infinity, H2, peak-to-peak) and on random
stabilisable plants of 4 to 48 states, and compares every optimum with the
Riccati answer of ``tests/problems.py``. Each synthesis is split into the
stages of :class:`helpers.lmi.Timings`: building the cvxpy problem, cvxpy's
compilation, the solver's own time, the numpy verification, and the rest
(solver set-up and interface). Then: the growth exponent of the time in n,
the lambda and epsilon sweeps built once with a ``cvxpy.Parameter`` against
rebuilt problems, and the targets of the issue. Prints Markdown, no plots::

    .venv/bin/python bench/lmi.py [--quick] [--cap SECONDS] [--repeats R]

Timings are wall clock on a shared machine: the median of a few repeats, and
no test asserts them. Solver settings ("each at its best"):

* Clarabel: its defaults (tolerances 1e-8). Looser tolerances, one thread, no
  chordal decomposition or no equilibration were tried on the quadcopter and
  were no faster, or failed the check.
* SCS: defaults except the tolerances, which set the accuracy. ``eps 1e-6`` is
  the loosest that brings the quadcopter H-infinity optimum within 1e-4 of the
  Riccati value; ``eps 1e-9`` is the loosest whose point also passes the
  book's strict check (LMI eigenvalues below -1e-7, the margin). Scale,
  relaxation and acceleration variants were no faster. The random plants run
  SCS at eps 1e-6 only (equal accuracy of the optimum, the issue's criterion).

Both solvers get a time limit ``--cap`` per solve (Clarabel checks it between
iterations, so a slow iteration overshoots); a run that hits it is reported
as "> cap", and the larger sizes of that solver and LMI are skipped, as is a
size whose solver time, extrapolated from the last one like n^4 (the local
growth is faster), exceeds twice the cap.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(
    0, str(ROOT / "tests")
)  # tests/problems.py: reference plants and Riccati optima
sys.path.insert(0, str(ROOT))

import cvxpy as cp  # noqa: E402
from problems import RNG_SEED, Plant, h2_optimum, hinf_optimum  # noqa: E402

from bench._report import HEADER, fit_exponent, markdown  # noqa: E402
from bench._report import Row as SummaryRow  # noqa: E402
from helpers import lmi  # noqa: E402
from helpers.quadcopter import (  # noqa: E402
    QuadParams,
    linearize_hover,
    performance_channels,
)

SEED = RNG_SEED  # random plants: the seed of the test suite
LAM = 0.5  # 1/s, the peak-to-peak decay rate of chapter 14 (the report's)
TARGET_TIME = 0.5  # s, per 12-state synthesis (issue 11)
TARGET_GAP = 1e-4  # relative distance to the Riccati optimum
TARGET_RATIO = 10.0  # Clarabel at least this much faster than SCS at equal accuracy
GROWTH = 4.0  # a size is skipped when (last solver time) * (n / n_last)^GROWTH > 2 cap


@dataclass(frozen=True)
class Config:
    label: str
    solver: str
    options: Callable[[float], dict[str, Any]]  # cap (s) -> solver_options


CLARABEL = Config("Clarabel", "CLARABEL", lambda cap: {"time_limit": cap})


def _scs(eps: float) -> Config:
    return Config(
        f"SCS eps {eps:.0e}",
        "SCS",
        lambda cap: {
            "eps_abs": eps,
            "eps_rel": eps,
            "max_iters": 10**8,
            "time_limit_secs": cap,
        },
    )


SCS_LOOSE, SCS_TIGHT = _scs(1e-6), _scs(1e-9)
RANDOM_CONFIGS = (
    CLARABEL,
    SCS_LOOSE,
)  # random plants: SCS at the accuracy of the optimum only


@dataclass
class Row:
    problem: str
    n: int
    config: Config
    timings: lmi.Timings | None
    value: float | None
    reference: float | None
    status: str

    @property
    def gap(self) -> float | None:
        if self.value is None or self.reference is None:
            return None
        return self.value / self.reference - 1.0

    reference_note: str = ""

    @property
    def ok(self) -> bool:
        return self.status == "optimal, verified"

    @property
    def finished(self) -> bool:
        """The solver reached 'optimal' in time (verified or not): its time counts for
        the growth fit."""
        return self.ok or self.status.startswith("check fails")


# --------------------------------------------------------------------------- problems


def quadcopter() -> Plant:
    """The hover linearisation with the Bryson outputs of chapter 14: one output for the
    three norms."""
    p = QuadParams()
    A, B1, B2 = linearize_hover(p)
    ch = performance_channels(p)
    same = (
        np.array_equal(ch.C1, ch.C2)
        and np.array_equal(ch.C1, ch.C3)
        and np.array_equal(ch.D12, ch.D22)
        and np.array_equal(ch.D12, ch.D32)
        and not ch.D11.any()
        and not ch.D31.any()
    )
    assert same and not (ch.C1.T @ ch.D12).any(), (
        "the quadcopter channels are no longer one LQR-form output"
    )
    return Plant("quadcopter", A, B1, B2, ch.C1, ch.D12)


def random_plant(n: int, rng: np.random.Generator) -> Plant:
    """n states, 2 inputs, 2 disturbances, z = (2 random state combinations, u), scaled
    to O(1).

    ``A = N(0, 1)/sqrt(n) - 0.5 I`` has its spectrum in a disk of radius about 1
    centred at -0.5, so a few modes are unstable; the columns of B1, B2 and
    the rows of C have norm about 1, so the optima are of order one, as the
    book's LMI practice asks (margin 1e-7 against the solver's 1e-8).
    Random B1 makes (A, B1) controllable (PBH test, asserted).
    """
    nu, nw, nc = 2, 2, 2
    A = rng.normal(size=(n, n)) / np.sqrt(n) - 0.5 * np.eye(n)
    B1, B2 = (
        rng.normal(size=(n, nu)) / np.sqrt(n),
        rng.normal(size=(n, nw)) / np.sqrt(n),
    )
    C = np.vstack([rng.normal(size=(nc, n)) / np.sqrt(n), np.zeros((nu, n))])
    D = np.vstack([np.zeros((nc, nu)), np.eye(nu)])
    for lam in np.linalg.eigvals(A):  # PBH: every mode controllable
        assert (
            np.linalg.svd(np.hstack([A - lam * np.eye(n), B1]), compute_uv=False)[-1]
            > 1e-6
        )
    return Plant(f"random-{n}", A, B1, B2, C, D)


def references(p: Plant) -> dict[str, float | None]:
    """Riccati optima (no LMI solver): bisection for H-infinity, the LQR equation for
    H2; none for L1."""
    return {"H∞": hinf_optimum(p), "H2": h2_optimum(p)[0], "L1": None}


def synthesize(
    kind: str, p: Plant, solver: str, options: dict[str, Any]
) -> lmi.Synthesis:
    d11 = np.zeros((p.C.shape[0], p.B2.shape[1]))
    if kind == "H∞":
        return lmi.hinf_state_feedback(
            p.A, p.B1, p.B2, p.C, d11, p.D, solver=solver, solver_options=options
        )
    if kind == "H2":
        return lmi.h2_state_feedback(
            p.A, p.B1, p.B2, p.C, p.D, solver=solver, solver_options=options
        )
    return lmi.l1_state_feedback(
        p.A, p.B1, p.B2, p.C, d11, p.D, LAM, solver=solver, solver_options=options
    )


def _median_timings(ts: list[lmi.Timings]) -> lmi.Timings:
    """The repeat with the median total (its stages then add up to its total)."""
    return sorted(ts, key=lambda t: t.total)[(len(ts) - 1) // 2]


def measure(
    kind: str, p: Plant, ref: float | None, cfg: Config, cap: float, repeats: int
) -> Row:
    """Median timings of ``repeats`` syntheses (one if the first takes over 2 s)."""
    runs: list[lmi.Timings] = []
    value, status = None, ""
    for _ in range(repeats):
        try:
            res = synthesize(kind, p, cfg.solver, cfg.options(cap))
            runs.append(res.timings)
            value, status = res.norm, "optimal, verified"
        except lmi.LMIError as exc:
            t = exc.timings
            value = exc.value
            if t is not None and (exc.status == cp.USER_LIMIT or t.solve >= 0.95 * cap):
                status = f"> cap ({cap:g} s)"
            elif (
                isinstance(exc, lmi.VerificationError) and exc.worst_lmi_eig is not None
            ):
                status = f"check fails (LMI eig {exc.worst_lmi_eig:+.1e})"
            else:
                status = exc.status or type(exc).__name__
            runs.append(t)
            break
        if runs[-1].total > 2.0:
            break
    return Row(p.name, p.A.shape[0], cfg, _median_timings(runs), value, ref, status)


# --------------------------------------------------------------------------- sweeps


def sweep_rows(q: Plant) -> list[tuple[str, str, lmi.Timings, int, float]]:
    """The lambda sweep of chapter 14 and the epsilon-constrained front of chapter 16:
    rebuilt vs parametrized."""
    d11 = np.zeros((q.C.shape[0], q.B2.shape[1]))
    lams = np.geomspace(0.05, 12.0, 20)  # 1/s
    caps = np.array(
        [4.5, 5.0, 5.5, 6.0, 7.0, 8.0, 10.0, 12.0, 15.0]
    )  # H2 caps of chapter 16
    rows = []
    cases = [
        (
            f"L1 λ sweep, {lams.size} points",
            lambda: [
                lmi.l1_state_feedback(q.A, q.B1, q.B2, q.C, d11, q.D, lam)
                for lam in lams
            ],
            lambda: lmi.l1_lambda_sweep(q.A, q.B1, q.B2, q.C, d11, q.D, lams),
        ),
        (
            f"ε-constrained H∞/H2 front, {caps.size} points",
            lambda: [
                lmi.mixed_hinf_h2_state_feedback(
                    q.A, q.B1, q.B2, q.C, d11, q.D, q.C, q.D, h2_bound=c
                )
                for c in caps
            ],
            lambda: lmi.mixed_hinf_h2_sweep(
                q.A, q.B1, q.B2, q.C, d11, q.D, q.C, q.D, caps
            ),
        ),
    ]
    for name, rebuilt, parametrized in cases:
        a, b = rebuilt(), parametrized()
        diff = max(abs(x.norm / y.norm - 1.0) for x, y in zip(a, b))
        for label, res in (("rebuilt each point", a), ("parametrized, built once", b)):
            total = sum((r.timings for r in res), lmi.Timings())
            rows.append((name, label, total, len(res), diff))
    return rows


# --------------------------------------------------------------------------- output


def _s(x: float | None, digits: int = 3) -> str:
    return "—" if x is None or not np.isfinite(x) else f"{x:.{digits}f}"


def _table(rows: list[Row]) -> list[str]:
    out = [
        "| problem | n | LMI | solver | construction s | compile s | solver s | verify "
        "s | other s | total s "
        "| optimum from LMI | Riccati optimum | relative gap | status |",
        "|---|---:|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|",
    ]
    for r, kind in rows:
        t = r.timings
        cells = (
            [
                _s(t.construction, 4),
                _s(t.compile),
                _s(t.solve),
                _s(t.verify, 4),
                _s(t.other),
                _s(t.total),
            ]
            if t is not None
            else ["—"] * 6
        )
        ref = (
            f"{r.reference:.7g}{r.reference_note}" if r.reference is not None else "n/a"
        )
        gap = f"{r.gap:+.1e}" if r.gap is not None else "—"
        val = f"{r.value:.7g}" if r.value is not None else "—"
        out.append(
            f"| {r.problem} | {r.n} | {kind} | {r.config.label} | "
            + " | ".join(cells)
            + f" | {val} | {ref} | {gap} | {r.status} |"
        )
    return out


def _fit(ns: list[int], ts: list[float]) -> float | None:
    """The fitted exponent of time in n, or None with fewer than two sizes."""
    return fit_exponent(ns, ts) if len(ns) >= 2 else None


PROPERTY_PLANTS = 200  # issue 16: at least 200 random plants per synthesis
BEFORE = "b3b537c"  # the commit before issue 16's changes to helpers.lmi


def _module_from_git(path: str, name: str):
    """The file ``path`` as it was at commit ``BEFORE``, loaded as the module
    ``name`` (in the package ``helpers``, so that its relative imports resolve)."""
    import subprocess
    import types

    if name in sys.modules:
        return sys.modules[name]
    src = subprocess.run(
        ["git", "show", f"{BEFORE}:{path}"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    mod = types.ModuleType(name)
    mod.__package__ = "helpers"
    mod.__file__ = f"<git {BEFORE}:{path}>"
    sys.modules[name] = mod  # dataclasses look their module up while being built
    exec(compile(src, mod.__file__, "exec"), mod.__dict__)
    return mod


def lmi_before():
    """``helpers/lmi.py`` as it was at commit ``BEFORE``, loaded from git history as
    the module ``helpers._lmi_before``, with the module of public names it read then
    (``helpers/_lmi_names.py``, removed since)."""
    _module_from_git("helpers/_lmi_names.py", "helpers._lmi_names")
    return _module_from_git("helpers/lmi.py", "helpers._lmi_before")


def property_sweep(count: int) -> tuple[list[SummaryRow], list[str]]:
    """Issue 16's property sweep: every synthesis of tests/test_lmi_property.py on
    ``count`` random plants in random units, with the code before issue 16
    (helpers/lmi.py at commit b3b537c, read from git) and today's; success rate per
    synthesis and every failure with its reason."""
    import test_lmi_property as prop

    _lmi_before = lmi_before()

    plants = prop.cases(count)
    ill = [c.index for c in plants if not c.well_posed]
    rows, lines = (
        [],
        [
            f"\n## Property sweep (issue 16): {count} random plants\n",
            f"Not well-posed (h2*/(|B2| |C|) > {prop.ILL_POSED:g}; designed and "
            f"checked, not in the rates): plants {ill or 'none'}\n",
        ],
    )
    for kind in prop.KINDS:
        rate = {}
        for label, mod in (("before", _lmi_before), ("after", lmi)):
            out = [prop.run_one(mod, kind, c) for c in plants]
            wp = [o for o in out if o.case.well_posed]
            ok = sum(o.ok for o in wp)
            rate[label] = ok / len(wp)
            lines += [
                f"- {kind}, {label}: {o.case.label}: {o.why[:240]}"
                for o in out
                if not o.ok
            ]
            wrong = sum("WRONG" in o.why for o in out)
            lines.append(
                f"- **{kind}, {label}: {ok}/{len(wp)} well-posed plants certified; "
                f"{wrong} wrong certificates (all {len(out)} plants)**"
            )
        rows.append(
            SummaryRow(
                "LMI",
                f"{kind}: certified on the well-posed of {count} plants in "
                "random units (vs before issue 16)",
                f"{rate['after']:.1%}",
                f"{rate['before']:.1%}",
                "",
                "≥ 99.5 %",
                bool(rate["after"] >= 0.995),
            )
        )
    return rows, ["\n".join(lines)]


def run(
    quick: bool = False,
    cap: float | None = None,
    repeats: int | None = None,
    plants: int | None = None,
) -> tuple[list[SummaryRow], list[str]]:
    """Measure; return the rows of ``make bench``'s table and the detail tables
    (Markdown)."""
    repeats = repeats or (1 if quick else 3)
    n_property = (20 if quick else PROPERTY_PLANTS) if plants is None else plants
    cap = cap or (3.0 if quick else 6.0)
    sizes = (4, 8, 12, 16) if quick else (4, 8, 12, 16, 24, 32, 48)
    out: list[str] = []
    summary: list[SummaryRow] = []

    def say(text: str = "") -> None:
        out.append(text)

    warnings.filterwarnings("ignore", message="Solution may be inaccurate")
    t_start = time.perf_counter()
    import clarabel
    import scs

    say("# LMI synthesis benchmark (helpers.lmi through cvxpy)\n")
    say(
        f"cvxpy {cp.__version__}, Clarabel {clarabel.__version__}, SCS "
        f"{scs.__version__}; "
        f"{os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f} at the start; "
        f"median of {repeats} repeat(s); time limit {cap:g} s per solve; wall-clock "
        f"seconds.\n"
    )

    # ---- the quadcopter
    q = quadcopter()
    ref_q = references(q)
    quad_rows = []
    for kind in ("H∞", "H2", "L1"):
        for cfg in (CLARABEL, SCS_LOOSE, SCS_TIGHT):
            quad_rows.append((measure(kind, q, ref_q[kind], cfg, cap, repeats), kind))
    # L1 has no Riccati formula: SCS is compared with Clarabel's verified optimum
    clar_l1 = next(r for r, k in quad_rows if k == "L1" and r.config is CLARABEL)
    for r, k in quad_rows:
        if k == "L1" and r.config is not CLARABEL and clar_l1.ok:
            r.reference, r.reference_note = clar_l1.value, " †"

    # ---- random plants
    rng = np.random.default_rng(SEED)
    plants = {n: random_plant(n, rng) for n in sizes}
    rand_rows = []
    dead: dict[tuple[str, str], int] = {}  # (kind, solver) -> n at which it hit the cap
    last: dict[tuple[str, str], Row] = {}  # (kind, solver) -> the largest finished size
    for n, p in plants.items():
        ref = references(p)
        for kind in ("H∞", "H2", "L1"):
            for cfg in RANDOM_CONFIGS:
                key = (kind, cfg.label)
                skip = f"skipped (> cap at n = {dead[key]})" if key in dead else None
                if (
                    skip is None and key in last
                ):  # solver time grows like n^4 or faster (table below)
                    guess = last[key].timings.solve * (n / last[key].n) ** GROWTH
                    if guess > 2 * cap:
                        n0 = last[key].n
                        skip = (
                            f"skipped (predicted ≈ {guess:.0f} s from n = {n0}, > cap)"
                        )
                if skip:
                    rand_rows.append(
                        (Row(p.name, n, cfg, None, None, ref[kind], skip), kind)
                    )
                    continue
                row = measure(kind, p, ref[kind], cfg, cap, repeats)
                if row.status.startswith("> cap"):
                    dead[key] = n
                elif row.finished:
                    last[key] = row
                rand_rows.append((row, kind))
        for r, k in rand_rows:  # L1 again against Clarabel
            if r.n == n and k == "L1" and r.config is not CLARABEL:
                c = next(
                    x
                    for x, kk in rand_rows
                    if x.n == n and kk == "L1" and x.config is CLARABEL
                )
                if c.ok:
                    r.reference, r.reference_note = c.value, " †"

    say("## 12-state quadcopter (chapter 14), λ = 0.5 1/s for L1\n")
    say("\n".join(_table(quad_rows)))
    say(
        f"\n## Random stabilisable plants (seed {SEED}; 2 inputs, 2 disturbances, 4 "
        f"outputs)\n"
    )
    say("\n".join(_table(rand_rows)))
    say(
        "\n† L1 (peak-to-peak) has no Riccati formula: SCS is compared with Clarabel's "
        "verified optimum. "
        "'other' is the solver's set-up and the cvxpy interface. 'check fails': the "
        "solver reported 'optimal' "
        "but its point does not pass the strict check of helpers.lmi (an LMI "
        "eigenvalue above -margin), so "
        "the helper raises VerificationError; at the H∞ optimum X is nearly singular "
        "(the gain blows up, "
        "chapter 14), which is why the book designs 5 % above it.\n"
    )

    # ---- growth exponents
    say(
        "## Growth of the time with n (log-log least squares over the sizes where the "
        "solver finished)\n"
    )
    say(
        "| LMI | solver | exponent of total time | exponent of solver time | local "
        "exponent of solver time "
        "at the largest sizes | sizes finished | total at the largest |"
    )
    say("|---|---|---:|---:|---:|---|---:|")
    for kind in ("H∞", "H2", "L1"):
        for cfg in RANDOM_CONFIGS:
            mine = [r for r, k in rand_rows if k == kind and r.config is cfg]
            done = [r for r in mine if r.finished]
            ns = [r.n for r in done]
            e_tot = _fit(ns, [r.timings.total for r in done])
            e_sol = _fit(ns, [r.timings.solve for r in done])
            # local slope between the two largest sizes; a lower bound when the next
            # size hit the cap
            capped = [r for r in mine if r.status.startswith("> cap")]
            local = "—"
            if done and capped:
                a, b = done[-1], capped[0]
                slope = math.log(b.timings.solve / a.timings.solve) / math.log(
                    b.n / a.n
                )
                local = f"> {slope:.1f} (n = {a.n} → {b.n})"
            elif len(done) >= 2:
                a, b = done[-2], done[-1]
                slope = math.log(b.timings.solve / a.timings.solve) / math.log(
                    b.n / a.n
                )
                local = f"{slope:.1f} (n = {a.n} → {b.n})"
            largest = f"{done[-1].timings.total:.2f} s (n = {ns[-1]})" if done else "—"
            say(
                f"| {kind} | {cfg.label} | {_s(e_tot, 2)} | {_s(e_sol, 2)} | {local} | "
                f"{', '.join(map(str, ns)) or 'none'} | {largest} |"
            )
    say(
        "\nAt small n the total is mostly cvxpy's fixed compilation cost, so the "
        "exponent of the total "
        "understates the growth; the solver's interior-point iterations factorise a "
        "KKT matrix with one dense "
        "block per LMI, of side about k(k+1)/2 for a k x k LMI (k ≈ n + 6 here), hence "
        "up to n^6 per "
        "iteration at large n."
    )

    # ---- sweeps
    say(
        "\n## Sweeps on the quadcopter, Clarabel: problems rebuilt at each point vs "
        "one parametrized problem\n"
    )
    say(
        "| sweep | problem | construction s | compile s | solver s | verify s | other "
        "s | total s | per point s "
        "| max relative difference of the optima |"
    )
    say("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    sweeps = sweep_rows(q)
    for name, label, t, m, diff in sweeps:
        say(
            f"| {name} | {label} | {t.construction:.3f} | {t.compile:.3f} | "
            f"{t.solve:.3f} | {t.verify:.3f} | "
            f"{t.other:.3f} | {t.total:.3f} | {t.total / m:.3f} | {diff:.1e} |"
        )

    # ---- targets -> the rows of make bench's table
    clar = [(r, k) for r, k in quad_rows if r.config is CLARABEL]
    for r_c, kind in clar:
        ref = (
            "gap to the Riccati optimum"
            if r_c.gap is not None
            else "no Riccati formula"
        )
        summary.append(
            SummaryRow(
                "LMI",
                f"12-state quadcopter {kind}, Clarabel: total time ({ref})",
                f"{r_c.timings.total:.3f} s ({r_c.gap:+.1e})"
                if r_c.gap is not None
                else f"{r_c.timings.total:.3f} s",
                target=f"< {TARGET_TIME} s"
                + (f", gap ≤ {TARGET_GAP:g}" if r_c.gap is not None else ""),
                met=bool(
                    r_c.ok
                    and r_c.timings.total < TARGET_TIME
                    and (r_c.gap is None or abs(r_c.gap) <= TARGET_GAP)
                ),
            )
        )
        for cfg in (SCS_LOOSE, SCS_TIGHT):
            r_s = next(r for r, k in quad_rows if k == kind and r.config is cfg)
            capped = r_s.status.startswith("> cap")
            ratio = r_s.timings.total / r_c.timings.total
            acc = "verified" if r_s.ok else r_s.status
            summary.append(
                SummaryRow(
                    "LMI",
                    f"… vs {cfg.label} ({acc}"
                    + (f", gap {r_s.gap:+.0e}" if r_s.gap is not None else "")
                    + ")",
                    f"{r_c.timings.total:.3f} s",
                    f"{'> ' if capped else ''}{r_s.timings.total:.2f} s",
                    f"{'> ' if capped else ''}{ratio:.0f}×",
                    f"≥ {TARGET_RATIO:g}×",
                    bool(ratio >= TARGET_RATIO),
                )
            )
    by_name: dict[str, dict[str, Any]] = {}
    for name, label, t, _m, _diff in sweeps:
        by_name.setdefault(name, {})[
            "parametrized" if label.startswith("parametrized") else "rebuilt"
        ] = t
    for name, t in by_name.items():
        summary.append(
            SummaryRow(
                "LMI",
                f"{name}: one parametrized problem vs rebuilt at each point",
                f"{t['parametrized'].total:.2f} s",
                f"{t['rebuilt'].total:.2f} s",
                f"{t['rebuilt'].total / t['parametrized'].total:.2f}×",
            )
        )
    if n_property:
        prop_rows, prop_detail = property_sweep(n_property)
        summary += prop_rows
        out += prop_detail
    say(f"The LMI benchmark took {time.perf_counter() - t_start:.0f} s.")
    return summary, ["\n".join(out)]


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--quick", action="store_true", help="1 repeat, n up to 16, time limit 3 s"
    )
    ap.add_argument(
        "--cap",
        type=float,
        default=None,
        help="time limit per solve, s (default 6, quick 3)",
    )
    ap.add_argument(
        "--repeats",
        type=int,
        default=None,
        help="repeats per synthesis (default 3, quick 1)",
    )
    ap.add_argument(
        "--plants",
        type=int,
        default=None,
        help="plants of the property sweep (default 200, quick 20; 0: none)",
    )
    args = ap.parse_args(argv)
    rows, detail = run(args.quick, args.cap, args.repeats, args.plants)
    print(markdown([r.cells() for r in rows], HEADER))
    for d in detail:
        print("\n" + d)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
