"""What chapter 11 draws and tabulates about a tracking run of the PHANToM arm.

A *run* is a :class:`TrackingRun`: a simulation's times, states and cost,
with the law's torque, the tip error, the dynamic error ``s`` and its integral
computed from them. The functions here do not know the control laws; they draw
and summarise what a simulation gave.

* :class:`TrackingRun`: a run and what is measured on it;
* :func:`summarise_run`, :class:`RunSummary`, :func:`summary_table`: the
  error, torque and cost figures of a run, and their Markdown table;
* :func:`plot_paths`, :func:`plot_tip_errors`, :func:`plot_dynamic_error`,
  :func:`plot_torques`, :func:`plot_prediction`: one figure each;
* :func:`arm_animation`, :class:`ArmAnimation`: the two arms in motion, front
  and side view, as a kernel-free player, with what it drew kept for checks.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import FuncAnimation

from ..animation import frames_for, freeze_background, to_html
from ..metrics import cumulative_trapezoid, time_above
from .kinematics import PhantomParams, phantom_fk
from .tracking import SampledReference, arm_points, tip_error

__all__ = [
    "TrackingRun",
    "RunSummary",
    "summarise_run",
    "summary_table",
    "plot_eigenvalues",
    "plot_paths",
    "plot_tip_errors",
    "plot_dynamic_error",
    "plot_torques",
    "plot_prediction",
    "ArmAnimation",
    "arm_animation",
]

_PULSE = "#CC79A7"  # colour of the disturbance window


@dataclass
class TrackingRun:
    """A simulated run of a tracking law and what is measured on it.

    The simulation gives ``t`` (N,) s, ``X`` (N, 6) rad and rad/s, and ``cost``
    (N,), ``int_0^t tau^T R tau dt`` in N² m² s; ``law(t, x, gains, ref)`` is
    the torque (batched), ``gains.alpha`` (3, 3) 1/s. ``__post_init__`` adds
    ``qd``, ``dqd`` (the reference at t), ``tau`` (N, 3) N m (the law's, without
    any disturbance), ``tip_err`` (N,) m, ``s = dq~ + alpha dq`` (N, 3) rad/s
    and its trapezoid integral ``int_s`` (N, 3) rad.
    """

    name: str
    law: Callable[..., np.ndarray]
    gains: Any
    t: np.ndarray
    X: np.ndarray
    cost: np.ndarray
    ref: SampledReference
    params: PhantomParams
    qd: np.ndarray = field(init=False, repr=False)
    dqd: np.ndarray = field(init=False, repr=False)
    tau: np.ndarray = field(init=False, repr=False)
    tip_err: np.ndarray = field(init=False, repr=False)
    s: np.ndarray = field(init=False, repr=False)
    int_s: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.qd, self.dqd, _ = self.ref(self.t)
        self.tau = self.law(self.t, self.X, self.gains, self.ref)
        p_d = self.ref.p[self.ref.index(self.t)]
        self.tip_err = tip_error(self.X[:, :3], p_d, self.params)
        dq = self.X[:, :3] - self.qd
        self.s = self.X[:, 3:] - self.dqd + dq @ np.asarray(self.gains.alpha).T
        self.int_s = cumulative_trapezoid(self.s, self.t)


def _window(t: np.ndarray, a: float, b: float) -> np.ndarray:
    return (t >= a) & (t < b)


def _rms(v: np.ndarray) -> float:
    return float(np.sqrt(np.mean(v**2))) if v.size else float("nan")


def _max(v: np.ndarray) -> float:
    return float(v.max()) if v.size else float("nan")


def _index_at(t: np.ndarray, t0: float) -> int:
    return int(np.argmin(np.abs(t - t0)))


@dataclass(frozen=True)
class RunSummary:
    """The figures of merit of one run (errors in mm, torques in N m, ms, N² m² s).

    ``before`` and ``after`` are the two error windows (s) of
    :func:`summarise_run`; :meth:`labels` gives the table's row names.
    """

    before: tuple[float, float]
    after: tuple[float, float]
    rms_before: float
    peak_before: float
    rms_after: float
    peak_after: float
    err_end: float
    tau_peak: float
    tau_over_limit: float
    ms_above_limit: float
    tau_late: float
    cost: float
    cost_late: float

    def labels(self) -> dict[str, str]:
        """Row names of the table, by field."""
        (a, b), (c, d) = self.before, self.after
        return {
            "rms_before": f"RMS err {a:g}–{b:g} s (mm)",
            "peak_before": f"peak err {a:g}–{b:g} s (mm)",
            "rms_after": f"RMS err {c:g}–{d:g} s (mm)",
            "peak_after": f"peak err {c:g}–{d:g} s (mm)",
            "err_end": "err at the end (mm)",
            "tau_peak": "peak abs(τ) (N m)",
            "tau_over_limit": "peak abs(τ) / peak limit",
            "ms_above_limit": "time above peak limit (ms)",
            "tau_late": "peak abs(τ) after 0.5 s (N m)",
            "cost": "∫τᵀRτ dt, whole run (N² m² s)",
            "cost_late": "∫τᵀRτ dt, from 1 s (N² m² s)",
        }


def summarise_run(
    run: TrackingRun,
    fine: TrackingRun,
    tau_limit: object,
    *,
    before: tuple[float, float],
    after: tuple[float, float],
) -> RunSummary:
    """Errors, torques and cost of ``run``; the transient taken from ``fine``.

    ``fine`` is the first part of the same run with a smaller step, from
    ``t = 0`` to ``fine.t[-1]``: the time above ``tau_limit`` is measured on it
    (crossings located between samples, :func:`helpers.metrics.time_above`),
    and the whole-run cost is its cost plus that of ``run`` after ``fine.t[-1]``.
    The error windows are ``[a, b)``; ``after`` includes its end if it is the
    end of the run.

    Raises
    ------
    ValueError
        If ``fine`` does not start at ``run``'s start or ends after it.
    """
    t = run.t
    if abs(fine.t[0] - t[0]) > 1e-12 or fine.t[-1] > t[-1]:
        raise ValueError(
            f"fine must cover the start of run: got [{fine.t[0]}, {fine.t[-1]}] s"
            f" for a run on [{t[0]}, {t[-1]}] s"
        )
    limit = np.asarray(tau_limit, dtype=float)
    w1 = _window(t, *before)
    w2 = _window(t, after[0], after[1] + (1e-9 if after[1] >= t[-1] else 0.0))
    err = 1e3 * run.tip_err
    k_fine, k1 = _index_at(t, fine.t[-1]), _index_at(t, 1.0)
    tau = np.abs(run.tau)
    return RunSummary(
        before=before,
        after=after,
        rms_before=_rms(err[w1]),
        peak_before=_max(err[w1]),
        rms_after=_rms(err[w2]),
        peak_after=_max(err[w2]),
        err_end=float(err[-1]),
        tau_peak=float(tau.max()),
        tau_over_limit=float((tau / limit).max()),
        ms_above_limit=1e3 * time_above(fine.t, np.abs(fine.tau), limit),
        tau_late=_max(tau[t >= 0.5]),
        cost=float(fine.cost[-1] + run.cost[-1] - run.cost[k_fine]),
        cost_late=float(run.cost[-1] - run.cost[k1]),
    )


def summary_table(summaries: Mapping[str, RunSummary]) -> str:
    """A Markdown table: one column per run, one row per figure of merit (3 digits)."""
    if not summaries:
        raise ValueError("summaries must hold at least one run")
    first = next(iter(summaries.values()))
    lines = [
        "| | " + " | ".join(summaries) + " |",
        "|---|" + "---|" * len(summaries),
    ]
    for key, label in first.labels().items():
        cells = " | ".join(f"{getattr(s, key):.3g}" for s in summaries.values())
        lines.append(f"| {label} | {cells} |")
    return "\n".join(lines)


def _plot_idx(t: np.ndarray, n_max: int = 4000, head: float = 0.1) -> np.ndarray:
    """Indices to plot: every sample before ``head`` s, then at most ``n_max``."""
    first = np.flatnonzero(t < head)
    tail = np.flatnonzero(t >= head)
    if tail.size == 0:
        return first
    return np.concatenate([first, tail[:: max(1, len(tail) // n_max)], tail[-1:]])


def _pulse(ax: Any, pulse: tuple[float, float] | None, label: str | None) -> None:
    if pulse is not None:
        ax.axvspan(*pulse, color=_PULSE, alpha=0.3, label=label)


def plot_eigenvalues(
    t: np.ndarray, curves: Mapping[str, np.ndarray], colors: Sequence[str]
) -> Any:
    """Eigenvalue curves (kg m²) against t on a log scale; ``|value| + 1e-22``."""
    fig, ax = plt.subplots()
    for (label, values), color in zip(curves.items(), colors):
        ax.semilogy(t, np.abs(values) + 1e-22, color=color, label=label)
    ax.set(xlabel="t (s)", ylabel="eigenvalue (kg m²)")
    ax.legend(loc="center right")
    return fig


def plot_paths(
    runs: Mapping[str, TrackingRun],
    ref: SampledReference,
    params: PhantomParams,
    colors: Mapping[str, str],
    *,
    t_z: float = 3.0,
) -> Any:
    """The tip paths in the rose's plane (one panel per run) and z over 0..t_z s."""
    fig, axes = plt.subplots(2, 2, height_ratios=[1.4, 1])
    gs = axes[1, 0].get_gridspec()
    for ax in axes[1]:
        ax.remove()
    ax_z = fig.add_subplot(gs[1, :])
    for ax, (name, r) in zip(axes[0], runs.items()):
        p = phantom_fk(r.X[:, :3], params)
        ax.plot(*ref.p[:, :2].T, color="k", lw=3, alpha=0.25, label="reference")
        ax.plot(p[:, 0], p[:, 1], color=colors[name], lw=1.2, label=name)
        ax.plot(*p[0, :2], "ko", ms=4)
        ax.annotate("start", p[0, :2], textcoords="offset points", xytext=(5, 5))
        ax.set(aspect="equal", xlabel="x (m)", title=name)
        ax.xaxis.set_major_locator(plt.MultipleLocator(0.05))
    axes[0, 0].set_ylabel("y (m)")
    ax_z.plot([], [], color="k", lw=3, alpha=0.25, label="reference (top)")
    for name, r in runs.items():
        m = r.t <= t_z
        z = phantom_fk(r.X[m, :3], params)[:, 2]
        ax_z.plot(r.t[m], 1e3 * z, color=colors[name], label=name)
    ax_z.axhline(0.0, color="k", lw=1, ls=":", label="reference z = 0")
    ax_z.set(xlim=(0.0, t_z), xlabel="t (s)", ylabel="z (mm)")
    ax_z.legend(loc="lower right")
    return fig


def plot_tip_errors(
    runs: Mapping[str, TrackingRun],
    colors: Mapping[str, str],
    *,
    pulse: tuple[float, float] | None = None,
    pulse_label: str = "disturbance",
) -> Any:
    """The tip error of each run, in mm, on a logarithmic scale."""
    fig, ax = plt.subplots()
    for name, r in runs.items():
        i = _plot_idx(r.t)
        ax.semilogy(r.t[i], 1e3 * r.tip_err[i] + 1e-12, color=colors[name], label=name)
    _pulse(ax, pulse, pulse_label)
    ax.set(ylim=(1e-9, 1e3), xlabel="t (s)", ylabel=r"tip error $|p - p_d|$ (mm)")
    ax.legend(loc="lower left")
    return fig


def plot_dynamic_error(
    runs: Mapping[str, TrackingRun], *, pulse: tuple[float, float] | None = None
) -> Any:
    """s and its integral for each run: two rows per run (symlog s, then ∫ s dt)."""
    n = len(runs)
    fig, axes = plt.subplots(2 * n, 1, figsize=(6.0, 3.75 + 2.75 * (2 * n - 1)))
    for row, (name, r) in enumerate(runs.items()):
        k = _plot_idx(r.t)
        ax_s, ax_i = axes[2 * row], axes[2 * row + 1]
        for i in range(3):
            ax_s.plot(r.t[k], r.s[k, i], label=f"$s_{i + 1}$")
            ax_i.plot(r.t[k], r.int_s[k, i], label=rf"$\int s_{i + 1}\,dt$")
        ax_s.set_yscale("symlog", linthresh=1e-3)
        ax_s.set(title=f"{name}: dynamic error s", ylabel="s (rad/s)")
        ax_i.set(title=f"{name}: integral of s", ylabel=r"$\int s\,dt$ (rad)")
        for ax in (ax_s, ax_i):
            _pulse(ax, pulse, None)
            ax.legend(ncol=3, loc="upper right")
    axes[-1].set_xlabel("t (s)")
    return fig


def plot_torques(
    runs: Mapping[str, TrackingRun],
    colors: Mapping[str, str],
    tau_peak: Sequence[float],
    tau_cont: Sequence[float],
    *,
    t_split: float = 0.05,
    y_lims: tuple[float, float] = (2.2, 0.45),
) -> Any:
    """Each joint's torque: the first ``t_split`` s, then the rest, with the limits."""
    fig, axes = plt.subplots(3, 2, figsize=(6.0, 8.0), width_ratios=[1, 1.6])
    t_end = max(float(r.t[-1]) for r in runs.values())
    spans = ((0.0, t_split, y_lims[0]), (t_split, t_end, y_lims[1]))
    for i in range(3):
        for col, (t_lo, t_hi, y_lim) in enumerate(spans):
            ax = axes[i, col]
            for name, r in runs.items():
                k = _plot_idx(r.t)
                k = k[(r.t[k] >= t_lo) & (r.t[k] <= t_hi)]
                ax.plot(r.t[k], r.tau[k, i], color=colors[name], lw=1.2, label=name)
            for lim, ls, lab in (
                (tau_peak[i], "--", "peak limit"),
                (tau_cont[i], ":", "continuous limit"),
            ):
                ax.axhline(lim, color="k", ls=ls, lw=1, label=lab)
                ax.axhline(-lim, color="k", ls=ls, lw=1)
            ax.set(xlim=(t_lo, t_hi), ylim=(-y_lim, y_lim))
        for m, (nm, r) in enumerate(runs.items()):  # peaks off the scale, in words
            peak = np.abs(r.tau[:, i]).max()
            if peak > y_lims[0]:
                xy = (0.3, 0.06 + 0.12 * m)
                ax = axes[i, 0]
                ax.annotate(
                    f"peak {peak:.1f}", xy, xycoords="axes fraction", color=colors[nm]
                )
        axes[i, 0].set_ylabel(rf"$\tau_{i + 1}$ (N m)")
    axes[0, 0].set_title(f"first {1e3 * t_split:g} ms")
    axes[0, 1].set_title("afterwards")
    fig.legend(
        *axes[0, 1].get_legend_handles_labels(), loc="outside lower center", ncol=2
    )
    for ax in axes[2]:
        ax.set_xlabel("t (s)")
    return fig


def plot_prediction(
    t: np.ndarray,
    simulated: np.ndarray,
    predicted: np.ndarray,
    *,
    color: str,
    pulse: tuple[float, float] | None = None,
    t_from: float = 1.5,
) -> Any:
    """Simulated and predicted tip error norms (m, drawn in mm) from ``t_from``."""
    fig, ax = plt.subplots()
    m = t >= t_from
    ax.plot(t[m], 1e3 * simulated[m], color=color, lw=2.5, label="simulation, (28)")
    ax.plot(t[m], 1e3 * predicted[m], color="k", ls="--", lw=1.2, label="prediction")
    _pulse(ax, pulse, "disturbance")
    ax.set(xlabel="t (s)", ylabel=r"$|p - p_d|$ (mm)")
    ax.legend(loc="upper left")
    return fig


# the two views of the animation: title, horizontal and vertical coordinate
VIEWS = (("front view", 0, 1), ("side view", 2, 1))


@dataclass
class ArmAnimation:
    """The player (``player``, kernel-free HTML) and what it drew, for checks.

    ``times`` (F,) are the frame times (s); per run, ``index`` the sample drawn
    in each frame, ``arms`` (F, 3, 3) shoulder, elbow and tip (m), ``errors``
    (F,) the printed tip error (m); ``limits`` the views' axis limits;
    ``frozen_is_full_redraw``: a frame over the frozen background equals a full
    redraw pixel for pixel; ``figure_closed``: pyplot no longer holds the figure.
    """

    player: Any
    times: np.ndarray
    index: dict[str, np.ndarray]
    arms: dict[str, np.ndarray]
    errors: dict[str, np.ndarray]
    limits: list[tuple[tuple[float, float], tuple[float, float]]]
    frozen_is_full_redraw: bool
    figure_closed: bool
    _draw: Any = None
    _artists: Any = None

    def drawn_gap(
        self,
        runs: Mapping[str, TrackingRun],
        ref: SampledReference,
        params: PhantomParams,
        n: int,
    ) -> float:
        """Largest gap (m, or s) between frame n as drawn and the runs themselves.

        Frame n is drawn again; each arm's drawn tip is compared with
        :func:`phantom_fk` of the run's state at the sample nearest the frame
        time (their time difference counts too), the drawn reference marker
        with ``ref.p`` there, in both views.
        """
        seen = self.drawn(n)
        t_n = self.times[n]
        gap = 0.0
        for v, (_, i, j) in enumerate(VIEWS):
            for nm, r in runs.items():
                k = _index_at(r.t, t_n)
                gap = max(gap, abs(float(r.t[k]) - t_n))
                tip = phantom_fk(r.X[k, :3], params)[[i, j]]
                gap = max(
                    gap, float(np.abs(np.subtract(seen["tips"][nm, v], tip)).max())
                )
            p_d = ref.p[ref.index(t_n)][[i, j]]
            gap = max(gap, float(np.abs(np.subtract(seen["ref"][v], p_d)).max()))
        return gap

    def link_error(self, params: PhantomParams) -> float:
        """Largest deviation (m) of a drawn link from the lengths l1, l2, any frame."""
        pts = np.concatenate(list(self.arms.values()))
        l1 = np.linalg.norm(pts[:, 1] - pts[:, 0], axis=-1)
        l2 = np.linalg.norm(pts[:, 2] - pts[:, 1], axis=-1)
        return float(max(np.abs(l1 - params.l1).max(), np.abs(l2 - params.l2).max()))

    def clipped(self) -> int:
        """How many drawn joints (over all frames, arms, views) lie outside the view."""
        pts = np.concatenate(list(self.arms.values()))
        out = 0
        for ((x0, x1), (y0, y1)), (_, i, j) in zip(self.limits, VIEWS):
            u, w = pts[..., i], pts[..., j]
            out += int(np.sum(~((x0 < u) & (u < x1) & (y0 < w) & (w < y1))))
        return out

    def drawn(self, n: int) -> dict[str, Any]:
        """Draw frame n again and read what the artists hold.

        Returns ``{"text": stamp, "tips": {(run, view): (u, v)}, "ref": {view:
        (u, v)}}`` with the drawn tip of each arm and the reference marker.
        """
        self._draw(n)
        drawn, stamp = self._artists
        tips, refs = {}, {}
        for v, (arm_lines, ref_dot) in enumerate(drawn):
            for name, line in arm_lines.items():
                u, w = line.get_data()
                tips[name, v] = (float(u[-1]), float(w[-1]))
            refs[v] = tuple(float(c) for c in np.ravel(ref_dot.get_data()))
        return {"text": stamp.get_text(), "tips": tips, "ref": refs}


def arm_animation(
    runs: Mapping[str, TrackingRun],
    ref: SampledReference,
    params: PhantomParams,
    colors: Mapping[str, str],
    *,
    t_end: float,
    n_frames: int,
    pulse: tuple[float, float] | None = None,
    pulse_text: str = "disturbance",
    limits: Sequence[tuple[tuple[float, float], tuple[float, float]]] = (
        ((-0.07, 0.13), (-0.13, 0.27)),
        ((-0.24, 0.035), (-0.13, 0.27)),
    ),
    alt: str | None = None,
    name: str | None = None,
    sample_frame: int = 0,
) -> ArmAnimation:
    """The runs' arms in a front and a side view, ``n_frames`` frames over 0..t_end.

    The frames are taken on the first run's grid (:func:`frames_for`), the
    other runs at the same times (their grids must contain them). The first
    run is drawn thick with the path of its tip, the others thin on top. The
    player plays in real time once; ``alt`` and ``name`` are its words (the
    frame times are added to ``alt`` frame by frame).

    Raises
    ------
    ValueError
        If another run has no sample at a frame time.
    """
    names = list(runs)
    t0 = runs[names[0]].t
    k0 = frames_for(t0[t0 <= t_end + 1e-9], n_frames)
    times = t0[k0]
    index = {names[0]: k0}
    for nm in names[1:]:
        k = np.searchsorted(runs[nm].t, times - 1e-9)
        if np.any(k >= runs[nm].t.size) or np.any(
            np.abs(runs[nm].t[np.minimum(k, runs[nm].t.size - 1)] - times) > 1e-9
        ):
            raise ValueError(f"run {nm!r} has no sample at some frame times")
        index[nm] = k
    arms = {nm: arm_points(runs[nm].X[index[nm], :3], params) for nm in names}
    errors = {nm: runs[nm].tip_err[index[nm]] for nm in names}
    p_d = ref.p[ref.index(times)]
    widths = [b - a for (a, b), _ in limits]
    with plt.rc_context({"figure.dpi": 72, "axes.grid": False}):
        fig, axes = plt.subplots(
            1, 2, figsize=(7.2, 4.8), sharey=True, layout="none", width_ratios=widths
        )
    fig.subplots_adjust(left=0.11, right=0.72, bottom=0.1, top=0.82, wspace=0.1)
    drawn = []
    for ax, (title, i, j), (xl, yl) in zip(axes, VIEWS, limits):
        ax.plot(ref.p[:, i], ref.p[:, j], color="0.75", lw=1.5, label="reference rose")
        ax.plot(*params.shoulder[[i, j]], "ks", ms=6)
        lines = {}
        for m, nm in enumerate(names):
            lw, ms = (4.5, 7) if m == 0 else (2.0, 4)
            (lines[nm],) = ax.plot(
                [], [], "-o", color=colors[nm], lw=lw, ms=ms, label=nm
            )
        (ref_dot,) = ax.plot([], [], "kx", ms=8, mew=2, label="reference $p_d(t)$")
        drawn.append((lines, ref_dot))
        ax.set(aspect="equal", title=title, xlim=xl, ylim=yl)
        ax.xaxis.set_major_locator(plt.MultipleLocator(0.1))
        ax.yaxis.set_major_locator(plt.MultipleLocator(0.1))
    (trace,) = axes[0].plot([], [], color=colors[names[0]], lw=1)
    axes[0].set(xlabel="x (m)", ylabel="y (m)")
    axes[1].set_xlabel("z (m)")
    handles = axes[0].get_legend_handles_labels()
    fig.legend(*handles, loc="center right", fontsize=9, frameon=False)
    stamp = fig.text(0.11, 0.975, "", fontsize=11, va="top", linespacing=1.4)

    def mm(e: float) -> str:
        return f"{1e3 * e:.3g} mm" if e >= 1e-5 else f"{1e3 * e:.1e} mm"

    def draw(n: int) -> None:
        for (lines, ref_dot), (_, i, j) in zip(drawn, VIEWS):
            for nm, line in lines.items():
                line.set_data(arms[nm][n, :, i], arms[nm][n, :, j])
            ref_dot.set_data([p_d[n, i]], [p_d[n, j]])
        trace.set_data(arms[names[0]][: n + 1, 2, 0], arms[names[0]][: n + 1, 2, 1])
        on = pulse is not None and pulse[0] <= times[n] < pulse[1]
        errs = ", ".join(f"{nm} {mm(errors[nm][n])}" for nm in names)
        stamp.set_text(
            f"t = {times[n]:.2f} s{f'  ({pulse_text})' if on else ''}\n"
            f"tip error: {errs}"
        )

    moving = [stamp, trace]
    for lines, ref_dot in drawn:
        moving += [*lines.values(), ref_dot]
    draw(sample_frame)
    fig.canvas.draw()
    full = np.asarray(fig.canvas.buffer_rgba()).copy()
    freeze_background(fig, moving)
    fig.canvas.draw()
    frozen = np.asarray(fig.canvas.buffer_rgba()).copy()
    fps = (times.size - 1) / (times[-1] - times[0])  # real time
    anim = FuncAnimation(fig, draw, frames=times.size)
    player = to_html(
        anim,
        fps=fps,
        mode="once",
        max_frames=60,
        max_mb=2.0,
        alt=alt,
        frame_alt=[f"t = {tt:.2f} s." for tt in times] if alt else None,
        name=name,
    )
    # (not fignum_exists: pyplot reuses the number of a closed figure)
    closed = all(plt.figure(num) is not fig for num in plt.get_fignums())
    return ArmAnimation(
        player=player,
        times=times,
        index=index,
        arms=arms,
        errors=errors,
        limits=[(ax.get_xlim(), ax.get_ylim()) for ax in axes],
        frozen_is_full_redraw=bool(np.array_equal(full, frozen)),
        figure_closed=closed,
        _draw=draw,
        _artists=(drawn, stamp),
    )
