"""Animations that play in the rendered book, without a kernel.

A matplotlib :class:`~matplotlib.animation.FuncAnimation` shows nothing in a
static HTML page: it needs a running kernel to draw its frames.
:func:`to_html` renders every frame once, at build time, into a JavaScript
player with a slider and play/pause buttons (matplotlib's "jshtml" format,
the same as :meth:`~matplotlib.animation.Animation.to_jshtml`) and returns it
as an :class:`IPython.display.HTML` object, so the page plays it offline.
:func:`frames_for` picks, from a simulation's time grid, the samples to draw.

The book must read offline (see ``tests/test_book_browser.py``), so
:func:`to_html` removes the one off-site resource matplotlib's player asks
for (a Font Awesome style sheet from a CDN, used only for the button icons)
and puts plain Unicode symbols on the buttons instead.

Budget
------
Each frame is a PNG image embedded in the page as base64 text, so an
animation costs roughly ``frames x (20 to 60 kB)`` of page weight.
:func:`to_html` therefore refuses, with :class:`AnimationBudgetError`, an
animation of more than ``max_frames`` frames (checked before anything is
drawn) or one whose embedded frames exceed ``max_mb`` megabytes (matplotlib's
``animation.embed_limit``; matplotlib itself would only log a warning and
silently drop the remaining frames). A page with 100 frames of a 5 x 4 in
figure at 72 dpi weighs about 2 MB.

Typical use, in a notebook cell::

    with style():
        fig, ax = plt.subplots()
        line, = ax.plot([], [])
        k = frames_for(t, 100)                      # 100 samples of t
        anim = FuncAnimation(fig, update, frames=k)  # update(k) draws t[k]
        to_html(anim, fps=10)                        # last line: displayed
"""

from __future__ import annotations

import html as _html
import itertools
import json
import logging
import math
import re
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib import animation as _mpl_animation
from matplotlib import rc_context

if TYPE_CHECKING:  # IPython is imported only when to_html runs
    from IPython.display import HTML

__all__ = [
    "AnimationBudgetError",
    "AnimationError",
    "MODES",
    "frames_for",
    "freeze_background",
    "to_html",
]

#: What the player does at the last frame: stop, start again, or play backwards.
MODES: tuple[str, ...] = ("once", "loop", "reflect")

# The off-site style sheet matplotlib's HTML player links to, and the Font
# Awesome 4 icons it expects from it, replaced by Unicode symbols (each
# button also has a title and an aria-label, which stay as they are).
_CDN_LINK = re.compile(
    r"<link[^>]*href=\"https?://[^\"]*font-awesome[^\"]*\"[^>]*>\s*", re.IGNORECASE
)
_ICON = re.compile(r"<i class=\"fa ([a-z\- ]+)\"></i>")
_GLYPHS = {
    "fa-minus": "\u2212",  # − decrease speed
    "fa-fast-backward": "|\u25c0",  # |◀ first frame
    "fa-step-backward": "\u25c0|",  # ◀| previous frame
    "fa-play fa-flip-horizontal": "\u25c0",  # ◀ play backwards
    "fa-pause": "||",  # pause
    "fa-play": "\u25b6",  # ▶ play
    "fa-step-forward": "|\u25b6",  # |▶ next frame
    "fa-fast-forward": "\u25b6|",  # ▶| last frame
    "fa-plus": "+",  # increase speed
}
_NFRAMES = re.compile(r"var frames = new Array\((\d+)\);")
_PLAYER_ID = re.compile(r'<img id="_anim_img([0-9a-f]+)">')
# Keeps the image's alt and the slider's value text in step with the frame shown
# (wraps the player's set_frame, through which every button and the slider go).
_WORDS_JS = """
<script>
(function() {{
  var uid = {uid}, n = {n}, texts = {texts}, label = {label}, tries = 0;
  function describe(player) {{
    var k = player.current_frame;
    var img = document.getElementById("_anim_img" + uid);
    var slider = document.getElementById("_anim_slider" + uid);
    if (img && texts) img.alt = texts[k];
    var where = label + " " + (k + 1) + " of " + n;
    if (slider) slider.setAttribute("aria-valuetext", where);
  }}
  function hook() {{
    var player = window["anim" + uid];
    if (!player) {{ if (tries++ < 500) setTimeout(hook, 10); return; }}
    var setFrame = player.set_frame;
    player.set_frame = function(frame) {{
      setFrame.call(this, frame);
      describe(this);
    }};
    describe(player);
  }}
  setTimeout(hook, 0);
}})();
</script>
"""


class AnimationError(ValueError):
    """Invalid argument to :func:`to_html` or :func:`frames_for` (the message
    names it)."""


class AnimationBudgetError(AnimationError):
    """The animation has more frames, or more megabytes, than the budget allows."""


def _positive(name: str, value: Any, *, upper: float = math.inf) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise AnimationError(
            f"{name} must be a positive number; got {value!r}"
        ) from None
    if not (0.0 < x <= upper) or isinstance(value, bool):
        bound = f" and at most {upper:g}" if math.isfinite(upper) else ""
        raise AnimationError(
            f"{name} must be a positive finite number{bound}; got {value!r}"
        )
    return x


def _count(name: str, value: Any, minimum: int) -> int:
    if (
        isinstance(value, (bool, np.bool_))
        or not isinstance(value, (int, np.integer))
        or value < minimum
    ):
        raise AnimationError(f"{name} must be an integer >= {minimum}; got {value!r}")
    return int(value)


class _DroppedFrames(logging.Filter):
    """Swallows (and remembers) matplotlib's "embed limit reached" warning."""

    def __init__(self) -> None:
        super().__init__()
        self.hit = False

    def filter(self, record: logging.LogRecord) -> bool:
        if "embed_limit" in record.getMessage():
            self.hit = True
            return False
        return True


def frames_for(t: Any, n: int) -> np.ndarray:
    """Indices of ``n`` samples of the grid ``t`` at (nearly) equal time steps.

    The frame times are ``linspace(t[0], t[-1], n)``; each is replaced by the
    nearest sample of ``t``. The first index is 0 and the last ``len(t) - 1``,
    so the animation shows the whole run; on a uniform grid the indices are
    ``round(k (len(t) - 1) / (n - 1))``. To animate a part of a run, pass the
    part: ``frames_for(t[t <= 60.0], 100)`` (its indices are indices of ``t``).

    Parameters
    ----------
    t : array_like, shape (N,)
        Strictly increasing, finite time grid (uneven allowed), N >= 2.
    n : int
        Number of frames, ``2 <= n <= N``.

    Returns
    -------
    idx : ndarray of int, shape (n,)
        Strictly increasing indices into ``t``. For a frame function
        ``update(k)`` that draws sample ``k``, pass ``frames=idx`` to
        :class:`~matplotlib.animation.FuncAnimation`. To play in real time,
        use ``fps = (n - 1) / (t[-1] - t[0])`` (times a speed-up factor).

    Raises
    ------
    AnimationError
        (a ValueError) ``t`` is not a finite, strictly increasing 1-D grid
        with at least 2 points; ``n`` is not an integer in ``[2, N]``; or the
        grid is so uneven that two frame times share their nearest sample.

    Examples
    --------
    >>> frames_for([0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6], 4).tolist()
    [0, 2, 4, 6]
    """
    try:
        tt = np.asarray(t, dtype=float)
    except (TypeError, ValueError):
        raise AnimationError(
            f"t must be a 1-D array of times; got {type(t).__name__}"
        ) from None
    if tt.ndim != 1 or tt.size < 2:
        raise AnimationError(
            f"t must be a 1-D grid with at least 2 points; got shape {tt.shape}"
        )
    if not np.all(np.isfinite(tt)) or np.any(np.diff(tt) <= 0):
        raise AnimationError("t must be finite and strictly increasing")
    n = _count("n", n, 2)
    if n > tt.size:
        raise AnimationError(
            f"n must be at most len(t) = {tt.size} (one frame per sample at most); "
            f"got {n}"
        )
    target = np.linspace(tt[0], tt[-1], n)
    right = np.clip(np.searchsorted(tt, target), 1, tt.size - 1)
    left = right - 1
    idx = np.where(target - tt[left] <= tt[right] - target, left, right)
    if np.any(np.diff(idx) <= 0):
        k = int(np.flatnonzero(np.diff(idx) <= 0)[0])
        raise AnimationError(
            f"t is too coarse near t = {target[k]:g} for n = {n} frames: two frame "
            "times share the sample "
            f"t[{idx[k]}] = {tt[idx[k]]:g}; use fewer frames or a finer grid there"
        )
    return idx.astype(int)


def freeze_background(fig: Any, moving: Any = ()) -> np.ndarray:
    """Draw the still parts of ``fig`` once and keep them as its background image.

    Most of the time of drawing a frame goes into what never moves: axes,
    ticks, labels, legends, static curves (text is the costliest). This draws
    the figure once without the ``moving`` artists, puts that picture behind
    everything as a figure image, and hides every other artist, so that each
    later draw of the figure (each frame of :func:`to_html`) renders only the
    image and the moving artists, like blitting on screen. Call it after the
    figure is complete and before making the animation.

    The layout is frozen too (the figure's layout engine is switched off after
    one draw), and the frames must be drawn at the figure's own dpi (to_html's
    ``dpi=None`` or ``fig.dpi``), since the image is placed pixel for pixel. A
    frame is then the full redraw, pixel for pixel, provided no still artist
    is drawn *over* a moving one (the moving ones now come on top of all).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    moving : iterable of matplotlib.artist.Artist
        The artists the animation updates (lines, texts, patches, ... of
        ``fig``); they stay visible, everything else of the figure is hidden.

    Returns
    -------
    ndarray, shape (height, width, 4)
        The background picture, RGBA, as drawn.

    Raises
    ------
    AnimationError
        ``fig`` is not a figure, or an artist of ``moving`` is not in it.
    """
    from matplotlib.figure import Figure

    if not isinstance(fig, Figure):
        raise AnimationError(
            f"fig must be a matplotlib Figure; got {type(fig).__name__}"
        )
    moving = list(moving)
    stray = [a for a in moving if getattr(a, "figure", None) is not fig]
    if stray:
        raise AnimationError(
            f"moving holds {len(stray)} artist(s) not in fig, e.g. {stray[0]!r}"
        )
    for a in moving:
        a.set_visible(False)
    fig.canvas.draw()  # lays the figure out with its engine ...
    fig.set_layout_engine("none")  # ... and keeps that layout from now on
    fig.canvas.draw()
    background = np.asarray(fig.canvas.buffer_rgba()).copy()
    keep = set(map(id, moving))
    still = (
        [c for ax in fig.axes for c in ax.get_children()]
        + list(fig.legends)
        + list(fig.texts)
    )
    for a in still:
        if id(a) not in keep:
            a.set_visible(False)
    for a in moving:
        a.set_visible(True)
    fig.figimage(background, zorder=-1)
    return background


def to_html(
    anim: _mpl_animation.Animation,
    *,
    max_frames: int = 200,
    fps: float | None = None,
    max_mb: float = 8.0,
    dpi: float | None = None,
    mode: str = "loop",
    alt: str | None = None,
    frame_alt: Sequence[str] | Callable[[int], str] | None = None,
    name: str | None = None,
    slider_label: str = "Frame",
) -> HTML:
    """Render an animation into a player that runs in a static HTML page.

    Every frame is drawn now and embedded as a PNG image in a JavaScript
    player (matplotlib's jshtml, as :meth:`Animation.to_jshtml
    <matplotlib.animation.Animation.to_jshtml>` makes it) with no off-site
    resource. The animation's figure is closed, whether rendering succeeds or
    fails, so the notebook shows the player and not also a static copy of the
    figure. Make ``to_html(...)`` the last expression of the cell (or pass the
    result to :func:`IPython.display.display`).

    Parameters
    ----------
    anim : matplotlib.animation.Animation
        Usually a :class:`~matplotlib.animation.FuncAnimation` whose
        ``frames`` is an int, a sequence (e.g. :func:`frames_for`) or a
        generator function. A one-shot iterator with ``repeat=False`` is
        consumed by the frame count and is rejected.
    max_frames : int, default 200
        Largest number of frames accepted, >= 1. Counted before anything is
        drawn; an animation with more (or endless) frames raises.
    fps : float, optional
        Playback rate, frames per second, in (0, 1000]. Default: the
        animation's own ``interval`` (1000 / interval).
    max_mb : float, default 8.0
        Largest size of the embedded frames, in MB (base64 text; used as
        matplotlib's ``animation.embed_limit`` while rendering).
    dpi : float, optional
        Resolution of the frames; default: the figure's own dpi. Lower it
        (e.g. 72) to make the page lighter.
    mode : {"loop", "once", "reflect"}, default "loop"
        What the player does at the last frame (the reader can change it).
    alt : str, optional
        Text alternative of the animation, for a reader who cannot see it:
        what it shows (the quantities, the motion, the finding), one or two
        sentences. It becomes the ``alt`` of the player's image. The book
        needs it (its browser test fails on an image without alt text); a
        player made without it has an image without ``alt``.
    frame_alt : sequence of str, or callable, optional
        What each frame adds to ``alt`` (e.g. ``"t = 1.5 s."``): one string
        per frame, in playing order, or a function of the frame position
        ``0 .. n-1`` returning one. As the player moves, the image's ``alt``
        is ``alt`` followed by the current frame's text.
    name : str, optional
        Accessible name of the player (a ``role="group"`` around image and
        controls). Default: ``"Animation, <n> frames"``.
    slider_label : str, default "Frame"
        Label of the frame slider (``aria-label``); the slider also tells
        its position as ``"<slider_label> k of n"`` (``aria-valuetext``).

    Returns
    -------
    IPython.display.HTML
        The player; ``.data`` is the HTML text.

    Raises
    ------
    TypeError
        ``anim`` is not a matplotlib Animation.
    AnimationError
        (a ValueError) A bad ``max_frames``, ``fps``, ``max_mb``, ``dpi``,
        ``mode``, ``alt``, ``name`` or ``slider_label`` (not a non-blank
        string), a ``frame_alt`` that does not give one string per frame; or
        ``anim`` has no frames to draw.
    AnimationBudgetError
        (an AnimationError) More than ``max_frames`` frames, or embedded
        frames larger than ``max_mb``.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from matplotlib.animation import FuncAnimation
    >>> fig, ax = plt.subplots(figsize=(2, 2))
    >>> (dot,) = ax.plot([0.0], [0.0], "o")
    >>> anim = FuncAnimation(fig, lambda k: dot.set_data([k], [k]), frames=3)
    >>> player = to_html(anim, fps=2, dpi=30, alt="A dot moves up the diagonal.")
    >>> player.data.count("data:image/png;base64,"), plt.fignum_exists(fig.number)
    (3, False)
    >>> 'alt="A dot moves up the diagonal."' in player.data
    True
    """
    if not isinstance(anim, _mpl_animation.Animation):
        raise TypeError(
            f"anim must be a matplotlib.animation.Animation; got {type(anim).__name__}"
        )
    import matplotlib.pyplot as plt

    fig = anim._fig  # matplotlib has no public accessor for the animation's figure
    try:
        max_frames = _count("max_frames", max_frames, 1)
        max_mb = _positive("max_mb", max_mb)
        rate = (
            _positive("fps", fps, upper=1000.0)
            if fps is not None
            else 1000.0 / getattr(anim, "_interval", 200)
        )
        dots = _positive("dpi", dpi) if dpi is not None else fig.dpi
        if mode not in MODES:
            raise AnimationError(f"mode must be one of {MODES}; got {mode!r}")
        alt = _text("alt", alt) if alt is not None else None
        name = _text("name", name) if name is not None else None
        slider_label = _text("slider_label", slider_label)

        # Count the frames without drawing them (bounded, so endless frames stop here).
        n = sum(1 for _ in itertools.islice(anim.new_saved_frame_seq(), max_frames + 1))
        if n > max_frames:
            raise AnimationBudgetError(
                f"anim has more than max_frames = {max_frames} frames; pass fewer "
                "frames "
                "(e.g. frames=frames_for(t, n)) or raise max_frames"
            )
        if n == 0:
            raise AnimationError("anim has no frames to draw")
        frame_texts = _frame_texts(frame_alt, n)

        # Speed: a frame costs one full draw of the figure (about 0.1 s). Lay the
        # figure out once and freeze that layout (animated artists do not move
        # the axes), and skip the extra screen draw matplotlib makes after each
        # frame update: the PNG export draws the figure anyway. The figure is
        # closed below, so neither change outlives this call.
        # (layout=None with these two rcParams off removes the engine, and keeps
        # it removed when savefig restores the figure's engine after a frame.)
        def no_layout() -> Any:
            return rc_context(
                {"figure.autolayout": False, "figure.constrained_layout.use": False}
            )

        if fig.get_layout_engine() is not None:
            fig.canvas.draw()
            with no_layout():
                fig.set_layout_engine(None)
        fig.canvas.draw_idle = lambda *args, **kwargs: None

        dropped = _DroppedFrames()
        log = logging.getLogger(_mpl_animation.__name__)
        log.addFilter(dropped)
        try:
            with tempfile.TemporaryDirectory() as tmp, no_layout():
                path = Path(tmp, "player.html")
                writer = _mpl_animation.HTMLWriter(
                    fps=rate, embed_frames=True, default_mode=mode, embed_limit=max_mb
                )
                anim.save(str(path), writer=writer, dpi=dots)
                html = path.read_text(encoding="utf-8")
        finally:
            log.removeFilter(dropped)
        found = _NFRAMES.search(html)
        embedded = int(found.group(1)) if found else -1
        if dropped.hit:
            raise AnimationBudgetError(
                f"the {n} frames exceed max_mb = {max_mb:g} MB once embedded "
                f"(only {max(embedded, 0)} fit); "
                "use fewer frames, a smaller figure or a lower dpi, or raise max_mb"
            )
        if embedded != n:
            raise AnimationError(
                f"anim drew {embedded} frames but listed {n} when counted: its frames "
                "are a one-shot "
                "iterator; pass a sequence, an int or a generator function as frames"
            )
    finally:
        plt.close(fig)

    html = _CDN_LINK.sub("", html)
    html = _ICON.sub(lambda m: _GLYPHS.get(m.group(1), "\u2022"), html)
    html = _with_words(
        html, n, alt, frame_texts, name or f"Animation, {n} frames", slider_label
    )
    from IPython.display import HTML

    return HTML(html)


def _text(name: str, value: Any) -> str:
    if not isinstance(value, str) or not value.strip():
        raise AnimationError(f"{name} must be a non-blank string; got {value!r}")
    return " ".join(value.split())


def _frame_texts(frame_alt: Any, n: int) -> list[str] | None:
    """One text per frame from ``frame_alt`` (a sequence or a function), or None."""
    if frame_alt is None:
        return None
    if callable(frame_alt):
        texts = [frame_alt(k) for k in range(n)]
    elif isinstance(frame_alt, str) or not isinstance(frame_alt, Sequence):
        raise AnimationError(
            "frame_alt must be a sequence of strings (one per frame) or a function of "
            f"the frame position; got {type(frame_alt).__name__}"
        )
    else:
        texts = list(frame_alt)
        if len(texts) != n:
            raise AnimationError(
                f"frame_alt must give one string per frame: {n} frames, "
                f"got {len(texts)} strings"
            )
    return [_text(f"frame_alt[{k}]", t) for k, t in enumerate(texts)]


def _with_words(
    html: str,
    n: int,
    alt: str | None,
    frame_texts: list[str] | None,
    name: str,
    slider_label: str,
) -> str:
    """The player ``html`` with its accessible names (see :func:`to_html`).

    The player is named (a ``role="group"``), its image gets ``alt``, its
    slider a label and a value text; a small script keeps the image's alt
    and the slider's value text in step with the frame shown.
    """
    found = _PLAYER_ID.search(html)
    if found is None or html.count('<div class="animation">') != 1:
        raise AnimationError("matplotlib's player HTML has an unexpected layout")
    uid = found.group(1)

    def words(k: int) -> str:
        return " ".join(filter(None, (alt, frame_texts[k] if frame_texts else None)))

    def attr(text: str) -> str:
        return _html.escape(text, quote=True)

    html = html.replace(
        '<div class="animation">',
        f'<div class="animation" role="group" aria-label="{attr(name)}">',
    )
    if words(0):
        html = html.replace(
            f'<img id="_anim_img{uid}">',
            f'<img id="_anim_img{uid}" alt="{attr(words(0))}">',
        )
    html = html.replace(
        f'<input id="_anim_slider{uid}" ',
        f'<input id="_anim_slider{uid}" aria-label="{attr(slider_label)}" '
        f'aria-valuetext="{attr(f"{slider_label} 1 of {n}")}" ',
    )

    def js(value: Any) -> str:  # a JavaScript literal that cannot end the <script>
        return json.dumps(value).replace("</", "<\\/")

    texts = [words(k) for k in range(n)] if words(0) else None
    return html + _WORDS_JS.format(
        uid=js(uid), n=n, texts=js(texts), label=js(slider_label)
    )
