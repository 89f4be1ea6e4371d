"""The book's plot style.

Every notebook draws its figures inside ``with style():``.  The style gives
opaque white figure, axes and saved-image backgrounds with black text, so
the figures stay readable in a dark-mode notebook or book theme; a light
grid; an 11 pt font; the colour-blind-safe Okabe-Ito colour cycle
(:data:`OKABE_ITO`); constrained layout; and a 7 x 4 in figure at 100 dpi.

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

__all__ = ["BOOK_RC", "OKABE_ITO", "PlotStyleError", "style"]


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
        "font.size": 11.0,
        "lines.linewidth": 1.8,
        "axes.prop_cycle": cycler(color=list(OKABE_ITO)),
        # Size and layout.
        "figure.figsize": (7.0, 4.0),
        "figure.dpi": 100.0,
        "figure.constrained_layout.use": True,
    }
)


@contextlib.contextmanager
def style(**overrides: Any) -> Iterator[None]:
    """Apply the book's plot style for the duration of a ``with`` block.

    A thin wrapper around :func:`matplotlib.rc_context` with the
    parameters of :data:`BOOK_RC`; every rcParam but ``interactive`` is
    restored on exit, also when the block raises (``interactive`` keeps the
    value the block gave it, so that Jupyter's inline backend, which turns
    it on at the first figure, goes on showing figures in later cells).  Create (and draw) figures inside the
    block.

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
