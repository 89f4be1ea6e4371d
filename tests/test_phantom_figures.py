"""Unit tests of helpers.phantom.figures: runs, summaries, figures, animation."""

from __future__ import annotations

from types import SimpleNamespace

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from helpers.phantom import PhantomParams, SampledReference, phantom_fk  # noqa: E402
from helpers.phantom.figures import (  # noqa: E402
    TrackingRun,
    arm_animation,
    plot_dynamic_error,
    plot_paths,
    plot_tip_errors,
    plot_torques,
    summarise_run,
    summary_table,
)

P = PhantomParams()
GAINS = SimpleNamespace(alpha=2.0 * np.eye(3))
LIMIT = np.array([1.0, 1.0, 1.0])  # N m


@pytest.fixture(scope="module")
def ref() -> SampledReference:
    return SampledReference.rose(1.0, 1e-3, P, r=0.05)


def constant_law(value: float):
    # torque (value, 0, 0) N m whatever the state
    def law(t, x, gains, ref):
        tau = np.zeros(np.shape(x)[:-1] + (3,))
        tau[..., 0] = value
        return tau

    return law


def make_run(ref, *, offset=0.0, t_end=1.0, tau=0.5, name="run"):
    # the reference states shifted by `offset` rad in every joint, on [0, t_end]
    k = ref.t <= t_end + 1e-12
    t = ref.t[k]
    X = np.hstack([ref.q[k] + offset, ref.dq[k]])
    cost = t.copy()  # cost rate 1 N^2 m^2
    return TrackingRun(name, constant_law(tau), GAINS, t, X, cost, ref, P)


def test_run_on_the_reference_has_no_error(ref):
    r = make_run(ref)
    assert r.tip_err.max() < 1e-12
    assert np.abs(r.s).max() < 1e-12
    assert np.abs(r.int_s).max() < 1e-12
    np.testing.assert_allclose(r.tau[:, 0], 0.5)


def test_run_offset_gives_s_alpha_times_offset(ref):
    r = make_run(ref, offset=0.01)
    np.testing.assert_allclose(r.s, 0.02, atol=1e-12)  # alpha = 2 1/s
    np.testing.assert_allclose(r.int_s[-1], 0.02 * r.t[-1], rtol=1e-9)
    p = phantom_fk(r.X[:, :3], P)
    np.testing.assert_allclose(r.tip_err, np.linalg.norm(p - ref.p, axis=1))
    assert r.tip_err.min() > 1e-4


def test_summary_of_a_constant_torque(ref):
    run = make_run(ref, offset=0.01, tau=2.0)  # twice the limit, all the time
    fine = make_run(ref, offset=0.01, tau=2.0, t_end=0.1)
    s = summarise_run(run, fine, LIMIT, before=(0.2, 0.5), after=(0.5, 1.0))
    assert s.tau_peak == pytest.approx(2.0)
    assert s.tau_over_limit == pytest.approx(2.0)
    assert s.ms_above_limit == pytest.approx(100.0)  # all of the fine run, 0.1 s
    assert s.cost == pytest.approx(1.0)  # 0.1 from fine + 0.9 from run
    assert s.cost_late == pytest.approx(0.0 + run.cost[-1] - 1.0)
    w = (run.t >= 0.2) & (run.t < 0.5)
    err = 1e3 * run.tip_err[w]
    assert s.rms_before == pytest.approx(np.sqrt(np.mean(err**2)))
    assert s.peak_before == pytest.approx(err.max())
    assert s.err_end == pytest.approx(1e3 * run.tip_err[-1])
    assert s.tau_late == pytest.approx(2.0)
    table = summary_table({"a": s, "b": s})
    lines = table.splitlines()
    assert lines[0] == "| | a | b |"
    assert len(lines) == 2 + len(s.labels())
    assert "| RMS err 0.2–0.5 s (mm) |" in table
    assert "| time above peak limit (ms) | 100 | 100 |" in table


def test_summary_below_the_limit_and_bad_fine_run(ref):
    run = make_run(ref, tau=0.5)
    fine = make_run(ref, tau=0.5, t_end=0.1)
    s = summarise_run(run, fine, LIMIT, before=(0.2, 0.5), after=(0.5, 1.0))
    assert s.ms_above_limit == 0.0
    late = TrackingRun(
        "late", run.law, GAINS, run.t[10:], run.X[10:], run.cost[10:], ref, P
    )
    with pytest.raises(ValueError, match="fine"):
        summarise_run(run, late, LIMIT, before=(0.2, 0.5), after=(0.5, 1.0))
    with pytest.raises(ValueError):
        summary_table({})


def test_figures_draw_every_run(ref):
    runs = {"a": make_run(ref, offset=0.01, name="a"), "b": make_run(ref, name="b")}
    colors = {"a": "C0", "b": "C1"}
    fig = plot_paths(runs, ref, P, colors)
    assert len(fig.axes) == 3
    assert [ax.get_title() for ax in fig.axes[:2]] == ["a", "b"]
    fig = plot_tip_errors(runs, colors, pulse=(0.5, 0.6))
    assert [ln.get_label() for ln in fig.axes[0].get_lines()] == ["a", "b"]
    fig = plot_dynamic_error(runs, pulse=(0.5, 0.6))
    assert len(fig.axes) == 4
    assert all(len(ax.get_lines()) == 3 for ax in fig.axes)
    fig = plot_torques(runs, colors, LIMIT, 0.5 * LIMIT, t_split=0.05)
    assert len(fig.axes) == 6
    # two runs, and the two limits drawn at plus and minus
    assert len(fig.axes[0].get_lines()) == 2 + 4
    plt.close("all")


def test_animation_draws_the_runs(ref):
    runs = {"a": make_run(ref, offset=0.02, name="a"), "b": make_run(ref, name="b")}
    anim = arm_animation(
        runs,
        ref,
        P,
        {"a": "C0", "b": "C1"},
        t_end=0.5,
        n_frames=4,
        limits=(((-0.3, 0.3), (-0.3, 0.3)), ((-0.3, 0.3), (-0.3, 0.3))),
        alt="Two arms follow a small rose.",
    )
    assert anim.player.data.count("data:image/png;base64,") == 4
    assert anim.figure_closed
    assert anim.frozen_is_full_redraw
    np.testing.assert_allclose(anim.times, [0.0, 1 / 6, 1 / 3, 0.5], atol=1e-3)
    assert anim.drawn_gap(runs, ref, P, 2) <= 1e-12
    assert anim.link_error(P) <= 1e-12
    assert anim.clipped() == 0
    assert anim.drawn(2)["text"].startswith(f"t = {anim.times[2]:.2f} s")
    # the first run's error is printed in every frame; the second is zero
    np.testing.assert_allclose(anim.errors["b"], 0.0, atol=1e-12)
    assert np.all(anim.errors["a"] > 1e-3)
    # a run whose grid misses the frame times is refused
    coarse = TrackingRun(
        "c",
        runs["b"].law,
        GAINS,
        runs["b"].t[::7],
        runs["b"].X[::7],
        runs["b"].cost[::7],
        ref,
        P,
    )
    with pytest.raises(ValueError, match="no sample"):
        arm_animation(
            {"a": runs["a"], "c": coarse},
            ref,
            P,
            {"a": "C0", "c": "C1"},
            t_end=0.5,
            n_frames=4,
        )
    plt.close("all")
