"""The book's plot style.

Every notebook draws its figures inside ``with style():``.  The style gives
opaque white figure, axes and saved-image backgrounds with black text, so
the figures stay readable in a dark-mode notebook or book theme; a light
grid; the colour-blind-safe Okabe-Ito colour cycle (:data:`OKABE_ITO`);
constrained layout; and a figure :data:`FIGURE_WIDTH` = 6 in wide (600 px
at 100 dpi) with 12 pt labels and 11 pt tick labels and legends.

Sizes for a phone
-----------------
The book shows a figure at most as wide as its text column: about 720 px on
a laptop, 358 px on a 390 px phone, where a figure 600 px wide is shrunk to
0.6 of its size and an 11 pt tick label (15 px at 100 dpi) is still 9 px
high: legible. A figure 10 in wide (1000 px) shrinks to 0.36 there and its
labels to 5 px. So keep figures :data:`FIGURE_WIDTH` wide -- stack panels
in rows (:func:`figsize` gives the height for ``nrows`` of them) rather
than side by side -- and do not set font sizes below the style's.

Figures keep their background colours and layout once created, so a figure
made inside the block is still opaque when the notebook displays it after
the cell has run (the inline backend saves it with the figure's own
facecolor).
"""

from __future__ import annotations

import contextlib
import difflib
from collections.abc import Iterator
from types import MappingProxyType
from typing import Any, Final

import matplotlib as mpl
from matplotlib.rcsetup import cycler

__all__ = [
    "BOOK_RC",
    "FIGURE_WIDTH",
    "OKABE_ITO",
    "ROW_HEIGHT",
    "PlotStyleError",
    "figsize",
    "style",
]


class PlotStyleError(ValueError):
    """Invalid override passed to :func:`style` (the message names it)."""


#: The Okabe-Ito palette [1]_, in the order the colour cycle uses it: blue,
#: orange, bluish green, vermillion, reddish purple, sky blue, black, and
#: last yellow (low contrast on white, so only for the eighth line).
OKABE_ITO: Final[tuple[str, ...]] = (
    "#0072B2",  # blue
    "#E69F00",  # orange
    "#009E73",  # bluish green
    "#D55E00",  # vermillion
    "#CC79A7",  # reddish purple
    "#56B4E9",  # sky blue
    "#000000",  # black
    "#F0E442",  # yellow
)

#: Width of a figure in the book, inches (600 px at the style's 100 dpi): at
#: this width the style's fonts stay legible on a phone (see the module notes).
FIGURE_WIDTH: Final[float] = 6.0

#: Height of one row of panels, inches (a 1.6 : 1 panel at FIGURE_WIDTH).
ROW_HEIGHT: Final[float] = 3.75

#: The rcParams :func:`style` applies (read-only).
BOOK_RC: Final[MappingProxyType[str, Any]] = MappingProxyType(
    {
        # Opaque white everywhere, so a dark theme cannot show through.
        "figure.facecolor": "white",
        "figure.edgecolor": "white",
        "axes.facecolor": "white",
        "savefig.facecolor": "white",
        "savefig.edgecolor": "white",
        "savefig.transparent": False,
        "legend.facecolor": "white",
        # Black ink, whatever a theme may have set.
        "text.color": "black",
        "axes.labelcolor": "black",
        "axes.edgecolor": "black",
        "xtick.color": "black",
        "ytick.color": "black",
        # Grid, font, colours.
        "axes.grid": True,
        "grid.color": "#b0b0b0",
        "grid.linestyle": "-",
        "grid.linewidth": 0.6,
        "grid.alpha": 0.6,
        # Text sizes (points; at 100 dpi a point is 1.39 px): legible on a phone
        # for a figure FIGURE_WIDTH wide (see the module notes).
        "font.size": 12.0,
        "axes.titlesize": 12.0,
        "axes.labelsize": 12.0,
        "xtick.labelsize": 11.0,
        "ytick.labelsize": 11.0,
        "legend.fontsize": 11.0,
        "legend.title_fontsize": 11.0,
        "figure.titlesize": 13.0,
        "lines.linewidth": 2.0,
        "lines.markersize": 7.0,
        "axes.prop_cycle": cycler(color=list(OKABE_ITO)),
        # Size and layout.
        "figure.figsize": (FIGURE_WIDTH, ROW_HEIGHT),
        "figure.dpi": 100.0,
        "figure.constrained_layout.use": True,
    }
)


def figsize(nrows: int = 1, *, row_height: float = 2.75) -> tuple[float, float]:
    """Figure size for ``nrows`` rows of panels, :data:`FIGURE_WIDTH` wide.

    The first row is :data:`ROW_HEIGHT` high (its panel and the figure's
    margins: title, x label); each further row adds ``row_height``.

    Parameters
    ----------
    nrows : int, default 1
        Rows of panels, >= 1 (e.g. the first argument of ``plt.subplots``).
    row_height : float, default 2.75
        Inches each row after the first adds, > 0.

    Returns
    -------
    (width, height) : tuple of float
        Inches, for ``figsize=`` of :func:`matplotlib.pyplot.subplots`.

    Raises
    ------
    PlotStyleError
        (a ValueError) ``nrows`` is not a positive integer, or ``row_height``
        not a positive finite number.

    Examples
    --------
    >>> figsize(3)
    (6.0, 9.25)
    """
    if isinstance(nrows, bool) or not isinstance(nrows, int) or nrows < 1:
        raise PlotStyleError(f"nrows must be a positive integer; got {nrows!r}")
    if (
        isinstance(row_height, bool)
        or not isinstance(row_height, (int, float))
        or not 0.0 < row_height < float("inf")
    ):
        raise PlotStyleError(
            f"row_height must be a positive finite number; got {row_height!r}"
        )
    return (FIGURE_WIDTH, ROW_HEIGHT + (nrows - 1) * float(row_height))


@contextlib.contextmanager
def style(**overrides: Any) -> Iterator[None]:
    """Apply the book's plot style for the duration of a ``with`` block.

    A thin wrapper around :func:`matplotlib.rc_context` with the
    parameters of :data:`BOOK_RC`; every rcParam but ``interactive`` is
    restored on exit, also when the block raises (``interactive`` keeps the
    value the block gave it, so that Jupyter's inline backend, which turns
    it on at the first figure, goes on showing figures in later cells).
    Create (and draw) figures inside the block.

    Parameters
    ----------
    **overrides : Any
        rcParams to set on top of the book style.  Their names contain
        dots, so pass them as a dictionary:
        ``style(**{"font.size": 14, "figure.figsize": (7, 3)})``.

    Yields
    ------
    None

    Raises
    ------
    PlotStyleError
        (a ValueError) On entering the block, if an override is not a
        matplotlib rcParam or its value is invalid for that rcParam.

    References
    ----------
    .. [1] M. Okabe and K. Ito, "Color Universal Design (CUD): How to make
       figures and presentations that are friendly to colorblind people",
       2008, https://jfly.uni-koeln.de/color/
    .. [2] B. Wong, "Points of view: Color blindness", *Nature Methods*
       8, 441 (2011), doi:10.1038/nmeth.1618.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> with style():
    ...     fig, ax = plt.subplots()
    ...     _ = ax.plot([0, 1], [0, 1], label="y = t")
    >>> fig.get_facecolor()
    (1.0, 1.0, 1.0, 1.0)
    >>> plt.close(fig)
    """
    for key, value in overrides.items():
        _check_rc("overrides", key, value)
    # The inline backend of Jupyter switches interactive mode on when the first
    # figure is created -- inside this block. Restoring the old value on exit
    # would switch it off again and the inline backend would then stop showing
    # the figures of later cells. So the interactive flag is left as the block
    # set it; every other rcParam is restored.
    after: dict[str, Any] = {}
    try:
        with mpl.rc_context({**BOOK_RC, **overrides}):
            try:
                yield
            finally:
                after["interactive"] = mpl.rcParams["interactive"]
    finally:
        if "interactive" in after:
            mpl.interactive(after["interactive"])


def _check_rc(name: str, key: str, value: Any) -> None:
    """Raise PlotStyleError unless ``key=value`` is a valid rcParam."""
    if key not in mpl.rcParams:
        close = difflib.get_close_matches(key, list(mpl.rcParams), n=3)
        hint = f"; did you mean {', '.join(map(repr, close))}?" if close else ""
        raise PlotStyleError(
            f"{name} must name matplotlib rcParams; got unknown key {key!r}{hint}"
        )
    try:
        mpl.RcParams({key: value})  # validates without touching mpl.rcParams
    except (ValueError, TypeError) as exc:
        raise PlotStyleError(
            f"{name}: {key!r} must be a valid value for that rcParam; "
            f"got {value!r} ({exc})"
        ) from exc
