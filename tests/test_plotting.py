"""Tests of helpers.plotting.style: opaque white figures, restored rcParams,
unknown or invalid overrides rejected."""

from __future__ import annotations

import io
from collections.abc import Iterator

import matplotlib

matplotlib.use("Agg")

import matplotlib as mpl  # noqa: E402
import matplotlib.colors as mcolors  # noqa: E402
import matplotlib.image as mimage  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from helpers.plotting import (  # noqa: E402
    BOOK_RC,
    OKABE_ITO,
    PlotStyleError,
    figsize,
    style,
)

WHITE = (1.0, 1.0, 1.0, 1.0)

# What a dark-mode / transparent notebook setup may have in force before
# style() is entered: style() must override all of it.
HOSTILE_RC = {
    "figure.facecolor": (0.0, 0.0, 0.0, 0.0),
    "axes.facecolor": "none",
    "savefig.facecolor": "none",
    "savefig.transparent": True,
    "text.color": "white",
    "axes.labelcolor": "white",
    "xtick.color": "white",
    "axes.grid": False,
    "figure.constrained_layout.use": False,
}


@pytest.fixture(autouse=True)
def _close_figures() -> Iterator[None]:
    yield
    plt.close("all")


@pytest.fixture(params=[False, True], ids=["default rc", "hostile rc"])
def baseline(request: pytest.FixtureRequest) -> Iterator[None]:
    """Run the test under matplotlib's defaults and under HOSTILE_RC."""
    with mpl.rc_context(HOSTILE_RC if request.param else {}):
        yield


def _png_corner(save: object) -> np.ndarray:
    """RGBA of the top-left pixel of the PNG written by ``save(buf)``."""
    buf = io.BytesIO()
    save(buf)  # type: ignore[operator]
    buf.seek(0)
    img = mimage.imread(buf, format="png")
    assert img.ndim == 3 and img.shape[2] == 4, img.shape
    return img[0, 0]


def _plot() -> plt.Figure:
    fig, ax = plt.subplots()
    ax.plot([0.0, 1.0], [0.0, 1.0], label="y = t")
    ax.set_xlabel("t [s]")
    ax.set_title("step")
    ax.legend()
    return fig


@pytest.mark.usefixtures("baseline")
def test_figure_and_axes_are_opaque_white() -> None:
    with style():
        fig = _plot()
        ax = fig.axes[0]
        assert mcolors.to_rgba(fig.get_facecolor()) == WHITE
        assert mcolors.to_rgba(ax.get_facecolor()) == WHITE
        ink = [ax.xaxis.label, ax.title, *ax.get_xticklabels()]
        for text in ink:
            assert mcolors.to_rgba(text.get_color()) == (0.0, 0.0, 0.0, 1.0), text


@pytest.mark.usefixtures("baseline")
def test_saved_png_is_opaque_white() -> None:
    with style():
        fig = _plot()
        corner = _png_corner(lambda buf: fig.savefig(buf, format="png"))
    np.testing.assert_array_equal(corner, WHITE)


@pytest.mark.usefixtures("baseline")
def test_inline_display_after_the_block_is_opaque_white() -> None:
    # Jupyter's inline backend renders the figure after the cell, i.e.
    # outside the block, with the figure's own facecolor (IPython's
    # print_figure); the figure made inside must still come out opaque.
    with style():
        fig = _plot()
    corner = _png_corner(
        lambda buf: fig.canvas.print_figure(
            buf,
            format="png",
            facecolor=fig.get_facecolor(),
            edgecolor=fig.get_edgecolor(),
            bbox_inches="tight",
        )
    )
    np.testing.assert_array_equal(corner, WHITE)


def test_style_settings() -> None:
    with style():
        rc = mpl.rcParams
        assert rc["axes.grid"] is True
        assert rc["savefig.transparent"] is False
        assert rc["figure.constrained_layout.use"] is True
        assert rc["figure.dpi"] == 100.0
        assert tuple(rc["figure.figsize"]) == (6.0, 3.75)
        assert rc["font.size"] >= 10.0
        assert rc["axes.prop_cycle"].by_key()["color"] == list(OKABE_ITO)
        fig = plt.figure()
        assert fig.get_layout_engine() is not None


def test_okabe_ito_palette() -> None:
    # The eight colours of Okabe & Ito (2008), in any order.
    assert {c.upper() for c in OKABE_ITO} == {
        "#000000",
        "#E69F00",
        "#56B4E9",
        "#009E73",
        "#F0E442",
        "#0072B2",
        "#D55E00",
        "#CC79A7",
    }
    assert len(OKABE_ITO) == 8


@pytest.mark.usefixtures("baseline")
def test_rcparams_restored_after_the_block() -> None:
    keys = [*BOOK_RC, "lines.markersize"]
    before = {k: mpl.rcParams[k] for k in keys}
    with style(**{"lines.markersize": 13.0}):
        assert mpl.rcParams["lines.markersize"] == 13.0
        assert mpl.rcParams["axes.grid"] is True
    assert {k: mpl.rcParams[k] for k in keys} == before


def test_rcparams_restored_when_the_block_raises() -> None:
    before = mpl.rcParams["font.size"]
    with pytest.raises(RuntimeError, match="boom"):
        with style(**{"font.size": 23.0}):
            raise RuntimeError("boom")
    assert mpl.rcParams["font.size"] == before


def test_override_wins_over_book_style() -> None:
    with style(**{"font.size": 14.0, "axes.grid": False}):
        assert mpl.rcParams["font.size"] == 14.0
        assert mpl.rcParams["axes.grid"] is False


@pytest.mark.parametrize(
    ("overrides", "match"),
    [
        pytest.param(
            {"foo.bar": 1}, r"^overrides .*unknown key 'foo\.bar'", id="unknown key"
        ),
        pytest.param(
            {"font.sze": 12},
            r"unknown key 'font\.sze'.*did you mean 'font\.size'",
            id="misspelt key",
        ),
        pytest.param(
            {"font.size": "huge-ish"},
            r"^overrides: 'font\.size' must be a valid",
            id="invalid value",
        ),
        pytest.param(
            {"figure.figsize": (7, 4, 1)},
            r"'figure\.figsize' must be a valid",
            id="invalid figsize",
        ),
    ],
)
def test_bad_override(overrides: dict, match: str) -> None:
    before = mpl.rcParams["font.size"]
    with pytest.raises(PlotStyleError, match=match) as info:
        with style(**overrides):
            pytest.fail("the block must not run")
    assert isinstance(info.value, ValueError)
    assert mpl.rcParams["font.size"] == before


def test_interactive_mode_switched_on_inside_the_block_survives_it():
    # Jupyter's inline backend turns interactive mode on at the first figure; if style()
    # restored it to False, figures of later cells would silently not be shown.
    was = mpl.is_interactive()
    try:
        mpl.interactive(False)
        with style():
            mpl.interactive(True)
        assert mpl.is_interactive()
        with style():
            pass
        assert mpl.is_interactive()
    finally:
        mpl.interactive(was)


# A 390 px phone shows the book's text column 358 px wide (16 px margins); a figure
# is scaled down to that width. Text of a cap height below 6 px (about a 9 px font)
# is not legible there.
PHONE_COLUMN_PX = 358
MIN_PHONE_CAP_PX = 6.0


def _smallest_text_on_a_phone(fig) -> tuple[float, str]:
    """Cap height, in phone pixels, of the smallest text of ``fig`` (drawn at its
    dpi), measured on the rendered glyphs of each text ("E" of the same font)."""
    fig.canvas.draw()
    width_px = fig.get_figwidth() * fig.dpi
    scale = min(1.0, PHONE_COLUMN_PX / width_px)
    renderer = fig.canvas.get_renderer()
    texts = [
        t for t in fig.findobj(matplotlib.text.Text) if t.get_visible() and t.get_text()
    ]
    sizes = []
    for t in texts:
        probe = matplotlib.text.Text(0, 0, "E", fontproperties=t.get_fontproperties())
        probe.set_figure(fig)
        _, height, _ = renderer.get_text_width_height_descent(
            "E", probe.get_fontproperties(), ismath=False
        )
        sizes.append((height * scale, t.get_text()))
    return min(sizes)


def test_default_figure_text_is_legible_on_a_phone() -> None:
    """Every text of a figure in the default size (a title, axis labels, ticks, a
    legend) keeps a cap height of >= 6 px when shown 358 px wide; at 10 in wide,
    the width notebooks used before, the tick labels would not."""
    with style():
        fig, ax = plt.subplots()
        ax.plot([0, 1, 2], [0, 1, 4], label="x squared")
        ax.set(title="A title", xlabel="time t [s]", ylabel="x [m]")
        ax.legend()
        smallest, which = _smallest_text_on_a_phone(fig)
        assert smallest >= MIN_PHONE_CAP_PX, (smallest, which)
        fig.set_size_inches(10.0, 4.0)
        too_small, _ = _smallest_text_on_a_phone(fig)
        assert too_small < MIN_PHONE_CAP_PX  # the criterion can fail


def test_figsize_for_rows_of_panels() -> None:
    assert figsize() == (6.0, 3.75)
    assert figsize(2) == (6.0, 6.5)
    assert figsize(3, row_height=2.0) == (6.0, 7.75)
    with style():
        fig, axes = plt.subplots(3, 1, figsize=figsize(3), sharex=True)
        for ax in axes:
            ax.set_ylabel("y")
        smallest, which = _smallest_text_on_a_phone(fig)
        assert smallest >= MIN_PHONE_CAP_PX, (smallest, which)


@pytest.mark.parametrize(
    ("args", "kwargs", "match"),
    [
        ((0,), {}, "nrows must be a positive integer"),
        ((1.5,), {}, "nrows must be a positive integer"),
        ((True,), {}, "nrows must be a positive integer"),
        ((2,), {"row_height": 0}, "row_height must be a positive finite number"),
        ((2,), {"row_height": float("inf")}, "row_height must be a positive finite"),
        ((2,), {"row_height": "2"}, "row_height must be a positive finite number"),
    ],
)
def test_figsize_rejects_bad_arguments(args, kwargs, match) -> None:
    with pytest.raises(PlotStyleError, match=match):
        figsize(*args, **kwargs)
