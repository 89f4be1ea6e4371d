"""The fallback ladder of :mod:`helpers.lmi` (one solve, its check: :mod:`._solve`)."""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import cvxpy as cp
import numpy as np

from . import _gain, _scaling
from ._base import (
    InfeasibleError,
    LMIError,
    Synthesis,
    VerificationError,
    _check_stabilizable,
)
from ._blocks import _sym
from ._solve import _certify, _Clock, _program, _run

_WHAT = {
    "hinf": "H-infinity synthesis",
    "h2": "H2 synthesis",
    "l1": "peak-to-peak synthesis",
    "mixed": "mixed H-infinity/H2 synthesis",
}


def _identity(x: float) -> float:
    return x


@dataclass(frozen=True)
class _Spec:
    """What one synthesis solves.

    Its kind, the vertices, the dimensions, the cvxpy builder
    ``build(X, Y, verts) -> (constraints, level, aux)``, the same LMIs in numpy
    ``numeric(v, X, Y, values)``, and the maps between the solver's level and
    the reported norm (e.g. trace Q and its square root).
    """

    kind: str
    verts: list[dict[str, np.ndarray]]
    dims: dict[str, int]
    build: Callable[..., tuple[list, Any, dict]]
    numeric: Callable[[dict, np.ndarray, np.ndarray, dict], list]
    level_to_norm: Callable[[float], float] = _identity
    norm_to_level: Callable[[float], float] = _identity
    #: "hinf", "h2" or "l1" when a gain's certificate has a closed form
    #: (:mod:`._gain`, one vertex); None for the designs with one X for several LMIs
    gain_kind: str | None = None
    #: the performance channel whose output may be scaled ("hinf", "h2", "l1";
    #: :class:`_scaling.Scale`), None when the LMIs do not map (one X, two channels)
    channel: str | None = None
    #: for a design with one X for several LMIs (one vertex): ``parts(K, known)``
    #: gives ``[(numeric_i, candidates_i)]``, one certificate of the gain per bound
    #: (each its own X), and ``combine(found, K)``, which returns ``(values,
    #: level, note)`` from the certified parts, or None when they do not make a
    #: design (a cap exceeded, a pole outside a region)
    parts: Callable[..., tuple[list, Callable]] | None = None
    #: the channel whose LQR gain is the ladder's last rung when ``gain_kind`` is
    #: None (one vertex; certified through ``parts``)
    last_gain: str | None = None


#: Tighter Clarabel tolerances for the second rung of the ladder.
_TIGHT = {
    "CLARABEL": {
        "tol_gap_abs": 1e-10,
        "tol_gap_rel": 1e-10,
        "tol_feas": 1e-10,
        "max_iter": 400,
    }
}
#: The relative margin a certificate built without a solver must reach (its
#: candidates come in order of increasing margin; the first with this much wins):
#: well above the rounding allowance of the check, so that the next candidate,
#: not one definite by a hair, is taken.
GAIN_MARGIN = 1e-11
#: How much lower (relative) a Riccati central gain's certified bound must be to
#: replace a certified H-infinity optimum of the solver (half the property test's
#: 1e-4: the book's designs, within it, keep the solver's gain).
CENTRAL_GAIN = 5e-5
#: How far above the solver's (uncertified) value the third rung fixes the bound.
_BOUND_STEPS = (1e-6, 1e-5, 1e-4, 1e-3, 1e-2)


def _reason(exc: LMIError) -> str:
    if isinstance(exc, VerificationError):
        w = exc.worst_lmi_eig
        return "its point fails the independent check" + (
            f" (an LMI violated by {w:.2g})" if w is not None else ""
        )
    if exc.status == "solver_error":
        return "the solver stopped without an answer"
    return f"the solver returned status {exc.status!r}"


def _synthesize(
    spec: _Spec,
    *,
    bound: float | None,
    backoff: float | None,
    margin: float,
    solver: str,
    solver_options: Mapping[str, Any],
    known: Mapping[str, Any] | None = None,
) -> Synthesis:
    """Solve, verify, and return the result with its timings; on failure, climb the
    ladder.

    The ladder (each step recorded in ``extra["steps"]``, and on the exception's
    ``steps``): (1) the problem as asked, on the plant as given, unless its data
    are badly scaled (:func:`_scaling.badly_scaled`), in which case on the
    balanced plant; (2) the same on the other one (balanced, or unscaled); (3)
    tighter solver tolerances, on both; (4) when the optimum was asked for, the
    bound fixed 1e-6, 1e-5, then 1e-4 (relative) above the solver's uncertified
    value, with small gains as the objective (this keeps X away from singular,
    where the infimum sits). Nothing after a certified rung runs. Every point is
    mapped back and certified on the original plant (:func:`_certify`). When a
    requested bound cannot be certified, the optimum is computed to tell whether
    the bound is below it (then :class:`InfeasibleError`). ``known`` holds values
    the numeric check needs that are not solver variables (a sweep's lambda).
    """
    kind, verts, dims, build, numeric = (
        spec.kind,
        spec.verts,
        spec.dims,
        spec.build,
        spec.numeric,
    )
    level_to_norm, norm_to_level = spec.level_to_norm, spec.norm_to_level
    clock = _Clock()
    what = _WHAT[kind]
    extra: dict[str, Any] = {"vertices": len(verts)}
    steps: list[str] = []
    tight = dict(_TIGHT.get(solver, {}), **solver_options)
    known = dict(known or {})  # values the numeric check needs besides the solver's

    bal = _first_scale(spec, known)
    up_front = bal.out != 1.0 or _scaling.badly_scaled(bal.tx, bal.tu)
    # the first solve: unscaled, unless the data are badly scaled; the other
    # scaling (if it differs) is a rung of the ladder
    first_scale = bal if up_front else None
    scales = [first_scale]
    if bal.out != 1.0 or not _scaling.trivial(bal.tx, bal.tu):
        scales.append(None if up_front else bal)
    used: dict[str, Any] = {}

    def attempt(cap, options, label, scale, widest=False):
        vs = verts if scale is None else scale.apply(verts)
        cap_s = cap if scale is None or cap is None else scale.level(cap)
        prog = _program(dims, build, vs, margin, cap_s, clock, widest)
        try:
            try:
                X, Y, level, vals, dt = _run(
                    prog, solver, options, what, clock, level_to_norm
                )
            except LMIError as exc:
                if scale is not None and exc.value is not None:  # the caller's units
                    exc.value = level_to_norm(
                        scale.level_back(norm_to_level(exc.value))
                    )
                raise
            vals = dict(known, **vals)
            if scale is not None:
                X, Y, vals, level = scale.unscale(X, Y, vals, level)
            X, K, worst, poles, rel = _certify(
                what, verts, numeric, X, Y, vals, margin, level_to_norm(level), clock
            )
        except InfeasibleError as exc:
            if exc.status == cp.INFEASIBLE_INACCURATE:
                steps.append(f"{label}: not certified, {_reason(exc)}")
            raise
        except LMIError as exc:
            if isinstance(exc, VerificationError):
                exc.status = prog.prob.status
            steps.append(f"{label}: not certified, {_reason(exc)}")
            raise
        steps.append(
            f"{label}: certified (solver status {prog.prob.status!r}, "
            f"relative margin {rel:.2g})"
        )
        used["scale"], used["relative"] = scale, rel
        return prog.prob.status, X, Y, K, level, vals, dt, worst, poles

    def analytic(point, cap, label, status):
        """The gain of a point that failed the check, with a certificate built
        without a solver (:mod:`._gain`, one vertex only): for each part of the
        claim (one, or each bound of a design with one X for several LMIs,
        ``spec.parts``), the least candidate that passes the independent check."""
        if len(verts) != 1 or (spec.gain_kind is None and spec.parts is None):
            return None
        try:
            K = np.linalg.solve(_sym(point[0]), np.asarray(point[1]).T).T
        except np.linalg.LinAlgError:
            return None
        if spec.parts is not None:
            parts, combine = spec.parts(K, known)
        else:
            parts = [(numeric, _gain.candidates(spec.gain_kind, verts, K, known))]
            combine = _first_part
        name = f"{label}: its gain alone, certificate without a solver"
        t0 = time.perf_counter()
        tried, found = 0, []
        for num, cands in parts:
            for X, vals, level in cands:
                if cap is not None and len(parts) == 1 and level > cap:
                    break
                tried += 1
                vals = dict(known, **vals)
                try:
                    X, K2, worst, poles, rel = _certify(
                        what, verts, num, X, K @ X, vals, margin,
                        level_to_norm(level), clock, gain=K,
                    )  # fmt: skip
                except VerificationError:
                    continue
                if rel < GAIN_MARGIN:  # definite, but hardly more than the rounding
                    continue
                found.append((X, vals, level, worst, poles, rel))
                break
            else:
                break  # no candidate of this part passes
        clock.add("verify", time.perf_counter() - t0)
        got = combine(found, K) if len(found) == len(parts) else None
        if got is not None and (cap is None or got[1] <= cap):
            vals, level, note = got
            X, _, _, _, poles, _ = found[0]
            worst = max(f[3] for f in found)
            rel = min(f[5] for f in found)
            steps.append(
                f"{name}: certified{note} ({tried} candidate(s), relative margin "
                f"{rel:.2g})"
            )
            used["scale"], used["relative"] = None, rel
            return status, X, K @ X, K, level, vals, 0.0, worst, poles
        if len(found) == len(parts):
            why = "its bounds do not meet the design's constraints or cap"
        elif tried:
            why = f"none of {tried} candidates passes the check"
        else:
            why = (
                "no candidate: the gain does not stabilise the plant, or its "
                "bound exceeds the cap"
            )
        steps.append(f"{name}: not certified, {why}")
        return None

    def by_gain(point, cap, label):
        """The gain of a point that failed the check, certified alone: the LMIs
        with ``Y = K X`` are an analysis problem in X, solved in the closed
        loop's own coordinates (:func:`_scaling.closed_loop_coordinates`), first
        for the least level, then with the level fixed a little above it and
        the margin maximised."""
        X0, Y0 = point
        try:
            K = np.linalg.solve(_sym(X0), Y0.T).T
        except np.linalg.LinAlgError:
            return None
        if not np.all(np.isfinite(K)):
            return None
        if any(np.linalg.eigvals(v["A"] + v["B1"] @ K).real.max() >= 0 for v in verts):
            return None
        try:
            T = _scaling.closed_loop_coordinates(verts, K, X0)
        except (np.linalg.LinAlgError, ValueError):
            return None
        vs = _scaling.transform(verts, T)
        KT = K @ T
        name = f"{label}: its gain alone, in closed-loop coordinates"
        found = None
        for widest in (False, True):
            if widest:
                if found is None:
                    return None
                cap_w = (1.0 + 1e-6) * found
                cap_w = cap_w if cap is None else min(cap, cap_w)
            prog = _program(
                dims, build, vs, margin, cap_w if widest else None, clock, widest, KT
            )
            goal = "the margin maximised" if widest else "the least bound"
            try:
                Xh, _, level, vals, dt = _run(
                    prog, solver, solver_options, what, clock, level_to_norm
                )
                found = level
                if cap is not None and level > cap:
                    raise VerificationError(
                        f"{what}: the gain reaches {level_to_norm(level):.6g} only",
                        status=prog.prob.status,
                        value=level_to_norm(level),
                    )
                vals = dict(known, **vals)
                X = T @ _sym(Xh) @ T.T
                X, K2, worst, poles, rel = _certify(
                    what, verts, numeric, X, K @ X, vals, margin,
                    level_to_norm(level), clock, gain=K,
                )  # fmt: skip
            except LMIError as exc:
                steps.append(f"{name}, {goal}: not certified, {_reason(exc)}")
                if exc.value is not None and found is None:
                    found = norm_to_level(exc.value)
                continue
            steps.append(
                f"{name}, {goal}: certified (solver status {prog.prob.status!r}, "
                f"relative margin {rel:.2g})"
            )
            used["scale"], used["relative"] = None, rel
            return prog.prob.status, X, K @ X, K2, level, vals, dt, worst, poles
        return None

    def named(label, scale):
        if scale is None:
            return label + (", unscaled" if up_front else "")
        return (
            label
            + (", balanced" if scale is first_scale else ", rescaled")
            + (f" ({_scaling.describe(scale)})")
        )

    def ladder(cap: float | None, first: str):
        rungs = [(first, solver_options, scales[0])]
        if len(scales) > 1:
            rungs.append(("the same", solver_options, scales[1]))
        if solver in _TIGHT and tight != dict(solver_options):
            rungs += [("tighter solver tolerances", tight, s) for s in scales]
        values: list[float] = []
        last: LMIError | None = None
        for label, options, scale in rungs:
            try:
                return attempt(cap, options, named(label, scale), scale)
            except InfeasibleError as exc:
                if exc.status != cp.INFEASIBLE_INACCURATE:
                    raise
                last = exc  # an inaccurate verdict: the next rung may solve it
            except LMIError as exc:
                last = exc
                if exc.value is not None and np.isfinite(exc.value) and exc.value > 0:
                    values.append(float(exc.value))
                if exc.point is not None:
                    got = analytic(exc.point, cap, named(label, scale), exc.status)
                    if got is not None and cap is None and spec.gain_kind == "h2":
                        # the failed point's gain certified alone: its bound carries
                        # the certificate's strictness terms; the LQR gain (the H2
                        # optimum of one plant) may be certified lower
                        K = _gain.riccati_gain("h2", verts, known)
                        if K is not None:
                            kept = dict(used)
                            alt = analytic(
                                (np.eye(K.shape[1]), K), got[4],
                                "the LQR gain, compared", "no solver",
                            )  # fmt: skip
                            if alt is not None and alt[4] < got[4]:
                                got = alt
                            else:
                                steps.pop()  # not lower
                                used.update(kept)
                    if got is None:
                        got = by_gain(exc.point, cap, named(label, scale))
                    if got is not None:
                        return got
        if values and spec.channel is not None:
            # the output scaled by the solver's own (uncertified) value, when the
            # estimate of the first scaling was off by more than 2^3
            out = float(np.exp2(-np.round(np.log2(max(values)))))
            if abs(np.log2(out / bal.out)) > 3:
                again = _first_scale(spec, known, out)
                scales.append(again)  # the bound-fixed rungs below use it too
                label = named("outputs rescaled by the solver's value", again)
                try:
                    return attempt(cap, solver_options, label, again)
                except InfeasibleError as exc:
                    if exc.status != cp.INFEASIBLE_INACCURATE:
                        raise
                except LMIError as exc:
                    last = exc
                    if exc.point is not None:
                        got = analytic(exc.point, cap, label, exc.status)
                        if got is not None:
                            return got
        if (
            cap is None
            and spec.gain_kind in ("hinf", "h2")
            and len(verts) == 1
            and (last is None or last.status != cp.USER_LIMIT)
        ):  # Riccati gains, before any bound is fixed above an unverified value
            if spec.gain_kind == "hinf":
                hint = max(values) if values else None
                gains = [(K, "the Riccati central gain") for K in
                         _gain.central_gains(verts, hint)]  # fmt: skip
            else:  # the LQR gain is the H2 optimum of one plant
                K = _gain.riccati_gain("h2", verts, known)
                gains = [] if K is None else [(K, "the LQR gain")]
            for K, name in gains:
                got = analytic((np.eye(K.shape[1]), K), None, name, "no solver")
                if got is not None:
                    return got
        if (
            cap is not None
            and spec.gain_kind == "hinf"
            and len(verts) == 1
            and (last is None or last.status != cp.USER_LIMIT)
        ):  # a bound asked for: the Riccati central gains just below it
            for K in _gain.central_gains_below(verts, level_to_norm(cap)):
                got = analytic(
                    (np.eye(K.shape[1]), K), cap,
                    "the Riccati central gain below the requested bound", "no solver",
                )  # fmt: skip
                if got is not None:
                    return got
        if cap is None and values:
            best = max(values)  # unverified values: some may be below the optimum
            for delta in _BOUND_STEPS:
                level = norm_to_level((1.0 + delta) * best)
                for widest, scale in [(True, s) for s in scales] + [
                    (False, s) for s in scales
                ]:
                    goal = "the margin maximised" if widest else "small gains"
                    label = named(
                        f"bound fixed {delta:g} above the solver's value, " + goal,
                        scale,
                    )
                    try:
                        return attempt(level, solver_options, label, scale, widest)
                    except InfeasibleError:
                        continue
                    except LMIError as exc:
                        last = exc
                        if exc.point is not None:  # its gain, if near the bound
                            got = analytic(
                                exc.point, level * (1 + 1e-3), label, exc.status
                            )
                            if got is not None:
                                return got
        lqr = spec.gain_kind or spec.last_gain
        if (
            cap is None
            and lqr is not None
            and len(verts) == 1
            and (last is None or last.status != cp.USER_LIMIT)  # the caller's limit
        ):
            K = _gain.riccati_gain(lqr, verts, known)
            if K is not None:
                n = K.shape[1]
                got = analytic((np.eye(n), K), None, "the LQR gain", "no solver")
                if got is not None:
                    return got
        assert last is not None
        raise last

    try:
        _check_stabilizable(verts, what)
        if backoff is not None:
            prog_opt, _, _, _, level_opt, _, dt0, _, _ = ladder(None, "the optimum")
            opt = level_to_norm(level_opt)
            extra["optimum"] = opt
            extra["solve_time_optimum"] = dt0
            cap = norm_to_level((1.0 + backoff) * opt)
        elif bound is not None:
            cap = norm_to_level(bound)
        else:
            cap = None
        label = "the optimum" if cap is None else "the requested bound"
        try:
            status, X, Y, K, level, vals, dt, worst, poles = ladder(cap, label)
        except InfeasibleError:
            raise
        except LMIError as exc:
            if cap is None:
                raise _no_design(what, None, exc, steps) from None
            # Is the bound below what can be reached at all? Solve for the optimum.
            try:
                _, _, _, _, lv, _, _, _, _ = ladder(None, "the optimum, to compare")
                reach: float | None = level_to_norm(lv)
            except LMIError as exc2:
                reach = exc2.value
            asked = level_to_norm(cap)
            if reach is not None and np.isfinite(reach) and asked < reach * (1 - 1e-6):
                raise InfeasibleError(
                    f"{what}: infeasible: the requested bound {asked:.6g} is below the "
                    "optimum "
                    f"{reach:.6g}, so no design meets it; ask for a bound of at least "
                    f"{reach * 1.01:.4g} (or pass backoff=0.01 instead of bound=)",
                    status="infeasible",
                    value=reach,
                ) from None
            raise _no_design(what, asked, exc, steps) from None
        if spec.gain_kind == "h2" and len(verts) == 1:
            # the solver's trace Q can exceed its gain's own H2 norm by the solver's
            # tolerance; the gain's certificate without a solver is then tighter
            kept = dict(used)
            got = analytic((X, Y), level, "tightened", status)
            if got is not None and got[4] < level:
                status, X, Y, K, level, vals, _, worst, poles = got
            else:
                steps.pop()  # nothing gained: the solver's certificate stands
                used.update(kept)
            if cap is None:
                # the solver's optimum carries its margins and tolerances (1e-4 above
                # the true one on small plants): the LQR gain (the H2 optimum of one
                # plant), certified without a solver, when its bound is lower
                Kr = _gain.riccati_gain("h2", verts, known)
                alt, kept = None, dict(used)
                if Kr is not None:
                    alt = analytic(
                        (np.eye(Kr.shape[1]), Kr), level,
                        "the LQR gain, compared with the solver's optimum",
                        "no solver",
                    )  # fmt: skip
                if alt is not None and alt[4] < level:
                    status, X, Y, K, level, vals, _, worst, poles = alt
                elif Kr is not None:
                    steps.pop()  # not lower: the solver's design stands
                    used.update(kept)
        if spec.gain_kind == "hinf" and len(verts) == 1 and cap is None:
            # the solver's optimum can sit above the Riccati infimum by its margins
            # and tolerances: the central gains (bounded ones first fail the cap),
            # certified without a solver, replace it only when clearly lower
            kept = dict(used)
            for Kc in _gain.central_gains(verts, level_to_norm(level)):
                alt = analytic(
                    (np.eye(Kc.shape[1]), Kc), level * (1 - CENTRAL_GAIN),
                    "the Riccati central gain, compared with the solver's optimum",
                    "no solver",
                )  # fmt: skip
                if alt is not None:
                    status, X, Y, K, level, vals, _, worst, poles = alt
                    break
                steps.pop()
                used.update(kept)
        extra["solve_time"] = dt
        extra.update(vals)
    except LMIError as exc:
        exc.timings = clock.timings()
        exc.steps = tuple(steps)
        raise
    if cap is not None:
        extra["level_cap"] = level_to_norm(cap)
    extra["steps"] = tuple(steps)
    extra["relative_margin"] = used["relative"]
    extra["scaling"] = _scaling.record(used["scale"], up_front)
    return Synthesis(
        K=K,
        norm=level_to_norm(level),
        X=X,
        Y=np.asarray(Y),
        kind=kind,
        status=status,
        solver=solver,
        margin=margin,
        worst_lmi_eig=worst,
        closed_loop_poles=poles,
        extra=extra,
        timings=clock.timings(),
    )


def _first_part(found: list, K: np.ndarray) -> tuple[dict, float, str]:
    """``combine`` of a one-part certificate: its values and level."""
    return found[0][1], found[0][2], ""


def _first_scale(
    spec: _Spec, known: Mapping[str, Any], out: float | None = None
) -> _scaling.Scale:
    """The scalings of the balanced plant: the performance output by ``out``,
    or by the power of two that brings its estimated bound near 1
    (:func:`_scaling.output_factor`, from the channel's LQR gain at the first
    vertex), then the states and inputs (:func:`_scaling.balance`)."""
    verts, channel = spec.verts, spec.channel
    if channel is None:
        out = 1.0
    elif out is None:
        out = 1.0
        if channel != "l1" or "lam" in known:
            gain = _gain.riccati_gain(channel, verts[:1], dict(known))
            out = _scaling.output_factor(channel, verts, gain)
    n, nu = spec.dims["n"], spec.dims["nu"]
    ov = _scaling.Scale(np.ones(n), np.ones(nu), out, channel).apply(verts)
    tx, tu = _scaling.balance(ov)
    return _scaling.Scale(tx, tu, out, channel)


def _no_design(
    what: str, asked: float | None, exc: LMIError, steps: list[str]
) -> LMIError:
    """The error a reader gets when no step of the ladder certified a design."""
    best = exc.value
    goal = "the optimum" if asked is None else f"the bound {asked:.6g}"
    reached = (
        f"; the solver's best value was {best:.6g} (not certified)" if best else ""
    )
    err = type(exc)(
        f"{what}: no certified design for {goal}{reached}: {_reason(exc)}. Tried: "
        + "; ".join(steps)
        + ". What to try: ask for a bound a little above the solver's value "
        "(bound=, or backoff=0.01 for 1 % above the optimum), or weight the "
        "performance outputs to similar magnitudes (the states and inputs are "
        "balanced here already), or another solver (solver='SCS' with "
        "solver_options={'eps': 1e-9}).",
        status=exc.status,
        value=exc.value,
        worst_lmi_eig=exc.worst_lmi_eig,
    )
    return err


def _sweep(
    spec: _Spec,
    parameter: cp.Parameter,
    values: Sequence[float],
    to_parameter: Callable[[float], float],
    name: str,
    *,
    margin: float,
    solver: str,
    solver_options: Mapping[str, Any],
) -> tuple[Synthesis, ...]:
    """One problem built with ``parameter``; for each value: set it, re-solve, verify.

    Point i's ``vals[name]`` is ``values[i]`` (the numeric check reads it). The
    construction time is booked on the first point, whose compile time also
    holds cvxpy's one-off parametrized canonicalisation; sum the timings for
    the cost of the sweep.
    """
    kind, verts, dims, numeric, level_to_norm = (
        spec.kind,
        spec.verts,
        spec.dims,
        spec.numeric,
        spec.level_to_norm,
    )
    what = _WHAT[kind]
    clock = _Clock()
    out = []
    try:
        _check_stabilizable(verts, what)
        tx, tu = _scaling.balance(verts)
        scale = _scaling.Scale(tx, tu) if _scaling.badly_scaled(tx, tu) else None
        vs = verts if scale is None else scale.apply(verts)
        prog = _program(dims, spec.build, vs, margin, None, clock)
        if not prog.prob.is_dpp():  # pragma: no cover - guards the builders below
            raise RuntimeError(f"{what}: the parametrized problem is not DPP")
        for value in values:
            parameter.value = to_parameter(value)
            try:
                X, Y, level, vals, dt = _run(
                    prog,
                    solver,
                    solver_options,
                    f"{what} at {name} = {value:g}",
                    clock,
                    level_to_norm,
                )
                vals[name] = value
                if scale is not None:
                    X, Y, vals, level = scale.unscale(X, Y, vals, level)
                X, K, worst, poles, rel = _certify(
                    f"{what} at {name} = {value:g}",
                    verts,
                    numeric,
                    X,
                    Y,
                    vals,
                    margin,
                    level_to_norm(level),
                    clock,
                )
            except InfeasibleError:
                raise
            except LMIError:
                # this point alone through the single-synthesis ladder (a new problem,
                # built with the parameter at this value)
                res = _synthesize(
                    spec,
                    bound=None,
                    backoff=None,
                    margin=margin,
                    solver=solver,
                    solver_options=solver_options,
                    known={name: value},
                )
                res.extra[name] = value
                out.append(res)
                clock = _Clock()
                continue
            out.append(
                Synthesis(
                    K=K,
                    norm=level_to_norm(level),
                    X=X,
                    Y=np.asarray(Y),
                    kind=kind,
                    status=prog.prob.status,
                    solver=solver,
                    margin=margin,
                    worst_lmi_eig=worst,
                    closed_loop_poles=poles,
                    extra={
                        "vertices": len(verts),
                        "solve_time": dt,
                        **vals,
                        "steps": (
                            f"one parametrized problem at {name} = {value:g}: "
                            "certified "
                            f"(solver status {prog.prob.status!r}, relative margin "
                            f"{rel:.2g})",
                        ),
                        "relative_margin": rel,
                        "scaling": _scaling.record(scale, scale is not None),
                    },
                    timings=clock.timings(),
                )
            )
            clock = _Clock()
    except LMIError as exc:
        exc.timings = clock.timings()
        raise
    return tuple(out)
