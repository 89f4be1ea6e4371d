"""Tests of helpers.animation: the player embeds every frame as drawn, offline,
closes its figure, and keeps to its frame and size budget; frames_for picks
equally spaced samples."""

from __future__ import annotations

import base64
import gc
import io
import json
import logging
import re
from collections.abc import Callable, Iterator
from html.parser import HTMLParser

import matplotlib

matplotlib.use("Agg")

import matplotlib.image as mimage  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from IPython.display import HTML  # noqa: E402
from matplotlib.animation import FuncAnimation  # noqa: E402
from matplotlib.layout_engine import ConstrainedLayoutEngine  # noqa: E402

from helpers.animation import (  # noqa: E402
    MODES,
    AnimationBudgetError,
    AnimationError,
    frames_for,
    freeze_background,
    to_html,
)
from helpers.plotting import style  # noqa: E402

# Animations that a failing to_html never draws make matplotlib warn when they are
# garbage-collected; that is expected here.
pytestmark = pytest.mark.filterwarnings(
    "ignore:Animation was deleted without rendering anything:UserWarning"
)

FRAME = re.compile(r'frames\[(\d+)\] = "data:image/png;base64,(.*?)"', re.DOTALL)


@pytest.fixture(autouse=True)
def _close_figures() -> Iterator[None]:
    yield
    plt.close("all")
    gc.collect()  # collect undrawn animations now, while the warning filter applies


def moving_dot(
    n: int = 4, *, constrained: bool = False
) -> tuple[plt.Figure, FuncAnimation, Callable]:
    """A dot moving along the diagonal; frame k (= update(k)) draws it at x = y = k."""
    fig, ax = plt.subplots(
        figsize=(1.5, 1.5), dpi=40, layout="constrained" if constrained else None
    )
    ax.set(xlim=(-1, n), ylim=(-1, n))
    (dot,) = ax.plot([], [], "o", color="k", markersize=8)

    def update(k: int) -> tuple:
        dot.set_data([float(k)], [float(k)])
        return (dot,)

    return fig, FuncAnimation(fig, update, frames=range(n)), update


def embedded_frames(html: str) -> list[np.ndarray]:
    """The PNG frames of a player, decoded, in the order of their index."""
    found = sorted((int(k), data) for k, data in FRAME.findall(html))
    assert [k for k, _ in found] == list(range(len(found)))
    return [
        mimage.imread(
            io.BytesIO(base64.b64decode(data.replace("\\\n", ""))), format="png"
        )
        for _, data in found
    ]


# ------------------------------------------------------------------ to_html


@pytest.mark.parametrize(
    "constrained", [False, True], ids=["no-layout", "constrained-layout"]
)
def test_every_frame_is_the_figure_as_drawn_for_that_frame(constrained):
    n = 4
    fig, anim, _ = moving_dot(n, constrained=constrained)
    player = to_html(anim, fps=5)
    assert isinstance(player, HTML)
    frames = embedded_frames(player.data)
    assert len(frames) == n
    # Draw the same figure by hand for each frame: the pictures must be equal.
    fig2, _, update2 = moving_dot(n, constrained=constrained)
    if constrained:  # to_html lays the figure out once, on the initial artists
        fig2.canvas.draw()
        fig2.set_layout_engine("none")
    for k in range(n):
        update2(k)
        buf = io.BytesIO()
        fig2.savefig(buf, format="png", dpi=fig2.dpi)
        expected = mimage.imread(io.BytesIO(buf.getvalue()), format="png")
        assert frames[k].shape == expected.shape
        assert np.array_equal(frames[k], expected), (
            f"frame {k} differs from the figure drawn for frame {k}"
        )
    # and the dot does move: consecutive frames differ
    assert all(not np.array_equal(a, b) for a, b in zip(frames, frames[1:]))


def test_figure_is_closed_so_no_static_copy_is_shown():
    fig, anim, _ = moving_dot()
    to_html(anim, fps=5)
    assert not plt.fignum_exists(fig.number)


@pytest.mark.parametrize(
    "kwargs, match",
    [({"max_frames": 3}, "max_frames"), ({"max_mb": 1e-4}, "max_mb")],
    ids=["too-many-frames", "too-many-megabytes"],
)
def test_budget_errors_also_close_the_figure(kwargs, match, caplog):
    fig, anim, _ = moving_dot(4)
    with (
        caplog.at_level(logging.WARNING),
        pytest.raises(AnimationBudgetError, match=match),
    ):
        to_html(anim, fps=5, **kwargs)
    assert not plt.fignum_exists(fig.number)
    # matplotlib's own "frames will be dropped" warning is replaced by the error
    assert not [r for r in caplog.records if "embed_limit" in r.getMessage()]


def test_frame_budget_is_checked_before_drawing_and_stops_endless_frames():
    fig, ax = plt.subplots(figsize=(1, 1), dpi=20)
    calls = []
    anim = FuncAnimation(
        fig, lambda k: calls.append(k), frames=None, cache_frame_data=False
    )
    calls.clear()  # FuncAnimation draws frame 0 when it is created
    with pytest.raises(AnimationBudgetError, match="max_frames = 10"):
        to_html(anim, max_frames=10, fps=5)
    assert calls == []


def test_exactly_max_frames_is_allowed():
    _, anim, _ = moving_dot(3)
    assert len(embedded_frames(to_html(anim, max_frames=3, fps=5).data)) == 3


def test_player_is_offline_with_text_buttons():
    _, anim, _ = moving_dot()
    html = to_html(anim, fps=5).data
    assert not re.search(r"(https?:)?//[a-z0-9.-]+\.[a-z]{2,}/", html, re.IGNORECASE), (
        "off-site URL in the player"
    )
    assert "font-awesome" not in html and 'class="fa' not in html
    buttons = re.findall(r"<button[^>]*>\s*([^<]*?)\s*</button>", html)
    assert len(buttons) == 9 and all(buttons), buttons


@pytest.mark.parametrize("fps", [2, 10, 25.0])
def test_fps_sets_the_players_frame_interval(fps):
    _, anim, _ = moving_dot(2)
    html = to_html(anim, fps=fps).data
    (interval,) = re.findall(
        r"new Animation\(frames, img_id, slider_id, ([0-9.]+),", html
    )
    assert float(interval) == 1000 // fps  # milliseconds between frames


def test_default_fps_is_the_animations_interval():
    fig, ax = plt.subplots(figsize=(1, 1), dpi=20)
    anim = FuncAnimation(fig, lambda k: None, frames=2, interval=250)
    (interval,) = re.findall(
        r"new Animation\(frames, img_id, slider_id, ([0-9.]+),", to_html(anim).data
    )
    assert float(interval) == 250


def test_dpi_sets_the_frame_size():
    _, anim, _ = moving_dot(2)  # 1.5 in x 1.5 in
    (frame, _) = embedded_frames(to_html(anim, fps=5, dpi=60).data)
    assert frame.shape[:2] == (90, 90)


@pytest.mark.parametrize("mode", MODES)
def test_mode_is_the_checked_repetition_button(mode):
    _, anim, _ = moving_dot(2)
    html = to_html(anim, fps=5, mode=mode).data
    assert re.search(rf'value="{mode}" id="[^"]+"\s+checked', html)


def test_works_inside_the_book_style():
    with style():
        fig, anim, _ = moving_dot(2)
        assert len(embedded_frames(to_html(anim, fps=5).data)) == 2


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"max_frames": 0}, "max_frames"),
        ({"max_frames": 2.5}, "max_frames"),
        ({"max_frames": True}, "max_frames"),
        ({"fps": 0}, "fps"),
        ({"fps": -3.0}, "fps"),
        ({"fps": 5000}, "fps"),
        ({"fps": float("nan")}, "fps"),
        ({"max_mb": 0}, "max_mb"),
        ({"max_mb": "big"}, "max_mb"),
        ({"dpi": -1}, "dpi"),
        ({"mode": "bounce"}, "mode"),
    ],
    ids=lambda v: str(v),
)
def test_bad_arguments_are_named(kwargs, match):
    fig, anim, _ = moving_dot(2)
    with pytest.raises(AnimationError, match=match):
        to_html(anim, **({"fps": 5} | kwargs))
    assert not plt.fignum_exists(fig.number)


def test_not_an_animation_is_a_type_error():
    with pytest.raises(
        TypeError, match="anim must be a matplotlib.animation.Animation"
    ):
        to_html("not an animation")


@pytest.mark.filterwarnings("ignore:Can not start iterating the frames:UserWarning")
def test_one_shot_iterator_is_rejected_not_silently_empty():
    fig, ax = plt.subplots(figsize=(1, 1), dpi=20)
    anim = FuncAnimation(
        fig, lambda k: None, frames=iter([0, 1, 2]), repeat=False, save_count=3
    )
    with pytest.raises(AnimationError, match="one-shot iterator"):
        to_html(anim, fps=5)


# ---------------------------------------------------------------- frames_for


@pytest.mark.parametrize("N, n", [(11, 2), (11, 6), (11, 11), (1001, 50), (7, 4)])
def test_frames_for_uniform_grid_is_rounded_linspace(N, n):
    t = np.linspace(2.0, 5.0, N)
    idx = frames_for(t, n)
    assert idx.dtype.kind == "i" and idx.shape == (n,)
    assert idx[0] == 0 and idx[-1] == N - 1
    assert np.all(np.diff(idx) > 0)
    # each frame is the grid sample nearest to its target time
    target = np.linspace(t[0], t[-1], n)
    assert np.all(np.abs(t[idx] - target) <= 0.5 * (t[1] - t[0]) + 1e-12)


def test_frames_for_uneven_grid_picks_nearest_samples(rng):
    t = np.cumsum(rng.uniform(0.5, 1.5, size=400))
    n = 40
    idx = frames_for(t, n)
    target = np.linspace(t[0], t[-1], n)
    nearest = np.abs(t[None, :] - target[:, None]).argmin(axis=1)
    assert np.array_equal(idx, nearest)


def test_frames_for_prefix_gives_indices_of_the_whole_grid():
    t = np.linspace(0.0, 100.0, 1001)
    idx = frames_for(t[t <= 60.0], 7)
    assert np.allclose(t[idx], np.linspace(0.0, 60.0, 7))


@pytest.mark.parametrize(
    "t, n, match",
    [
        (np.linspace(0, 1, 5), 6, "at most len"),
        (np.linspace(0, 1, 5), 1, "n must be an integer >= 2"),
        (np.linspace(0, 1, 5), 2.0, "n must be an integer"),
        ([0.0], 2, "at least 2 points"),
        ([[0.0, 1.0]], 2, "1-D"),
        ([0.0, 2.0, 1.0], 2, "strictly increasing"),
        ([0.0, np.nan, 2.0], 2, "finite"),
        (np.r_[np.linspace(0, 1, 50), 100.0], 30, "too coarse"),
    ],
    ids=["n>N", "n<2", "n-float", "short", "2-D", "decreasing", "nan", "gap"],
)
def test_frames_for_bad_input(t, n, match):
    with pytest.raises(AnimationError, match=match):
        frames_for(t, n)


# --- freeze_background ------------------------------------------------------------


def _pixels(fig) -> np.ndarray:
    fig.canvas.draw()
    return np.asarray(fig.canvas.buffer_rgba()).copy()


def _scene(x_dot: float):
    """A figure with ticks, labels, a legend, a still curve and one moving marker."""
    with style():
        fig, ax = plt.subplots(figsize=(4.0, 3.0), dpi=72)
        t = np.linspace(0.0, 1.0, 50)
        ax.plot(t, t**2, label="still curve")
        ax.set(
            xlabel="x (m)", ylabel="y (m)", title="a title", xlim=(0, 1), ylim=(0, 1)
        )
        ax.legend(loc="upper left")
        (dot,) = ax.plot([x_dot], [0.2], "o", ms=12, color="C3", zorder=5)
        stamp = fig.text(0.7, 0.02, f"x = {x_dot:.2f}")
    return fig, dot, stamp


def test_frozen_frames_equal_full_redraws_after_the_moving_artists_change():
    fig, dot, stamp = _scene(0.5)
    full = _pixels(fig)
    background = freeze_background(fig, [dot, stamp])
    assert background.shape == full.shape
    assert np.array_equal(_pixels(fig), full), (
        "the first frozen frame is not the full drawing"
    )
    # a later frame: the moving artists change, the picture is that of a fresh figure
    dot.set_data([0.8], [0.3])
    stamp.set_text("x = 0.80")
    fresh, fresh_dot, fresh_stamp = _scene(0.8)
    fresh_dot.set_data([0.8], [0.3])
    assert np.array_equal(_pixels(fig), _pixels(fresh))
    plt.close(fig)
    plt.close(fresh)


def test_only_the_moving_artists_and_the_background_are_drawn_after_freezing():
    fig, dot, stamp = _scene(0.5)
    freeze_background(fig, [dot, stamp])
    (ax,) = fig.axes
    visible = [a for a in ax.get_children() if a.get_visible()]
    assert visible == [dot]
    assert [t for t in fig.texts if t.get_visible()] == [stamp]
    assert len(fig.images) == 1
    # the layout is frozen: the style's constrained layout no longer moves the axes
    assert not isinstance(fig.get_layout_engine(), ConstrainedLayoutEngine)
    plt.close(fig)


def test_freeze_background_rejects_bad_input():
    fig, dot, _ = _scene(0.5)
    other, other_dot, _ = _scene(0.5)
    with pytest.raises(AnimationError, match="fig must be a matplotlib Figure"):
        freeze_background(dot, [dot])
    with pytest.raises(AnimationError, match="not in fig"):
        freeze_background(fig, [dot, other_dot])
    plt.close(fig)
    plt.close(other)


# ---------------------------------------------------------------- words for readers


class _Tags(HTMLParser):
    """The attributes of every start tag, by tag name."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.tags: dict[str, list[dict[str, str]]] = {}

    def handle_starttag(self, tag, attrs):
        self.tags.setdefault(tag, []).append({k: v or "" for k, v in attrs})


def _tags(html: str) -> dict[str, list[dict[str, str]]]:
    parser = _Tags()
    parser.feed(html)
    parser.close()
    return parser.tags


def _words_script(html: str) -> str:
    (script,) = [
        s for s in re.findall(r"<script>(.*?)</script>", html, re.S) if "uid" in s
    ]
    return script


def test_the_player_has_its_alt_text_a_name_and_a_labelled_slider():
    _, anim, _ = moving_dot(3)
    alt = 'A dot moves up the "diagonal" <fast> & stops.'
    html = to_html(anim, fps=5, alt=alt, name="Moving dot player").data
    tags = _tags(html)
    (img,) = [i for i in tags["img"] if i.get("id", "").startswith("_anim_img")]
    assert img["alt"] == alt  # escaped in the HTML, the same text once parsed
    (group,) = [d for d in tags["div"] if d.get("class") == "animation"]
    assert (group["role"], group["aria-label"]) == ("group", "Moving dot player")
    (slider,) = [i for i in tags["input"] if i.get("type") == "range"]
    assert slider["aria-label"] == "Frame"
    assert slider["aria-valuetext"] == "Frame 1 of 3"
    # every control of the player has a name: buttons their aria-label, radios a label
    assert all(b.get("aria-label") for b in tags["button"])
    radios = [i["id"] for i in tags["input"] if i.get("type") == "radio"]
    assert sorted(radios) == sorted(lab["for"] for lab in tags["label"])
    # the script that keeps alt in step knows the text of every frame
    assert json.dumps([alt] * 3) in _words_script(html)


def test_frame_alt_is_appended_to_alt_frame_by_frame():
    _, anim, _ = moving_dot(3)
    html = to_html(
        anim,
        fps=5,
        alt="A dot moves.",
        frame_alt=lambda k: f"Step {k}.",
        slider_label="Time step",
    ).data
    (img,) = [i for i in _tags(html)["img"] if i.get("id", "").startswith("_anim_img")]
    assert img["alt"] == "A dot moves. Step 0."
    script = _words_script(html)
    assert json.dumps([f"A dot moves. Step {k}." for k in range(3)]) in script
    (slider,) = [i for i in _tags(html)["input"] if i.get("type") == "range"]
    assert (slider["aria-label"], slider["aria-valuetext"]) == (
        "Time step",
        "Time step 1 of 3",
    )
    _, anim, _ = moving_dot(2)
    html = to_html(anim, fps=5, alt="A dot moves.", frame_alt=["At 0.", "At 1."]).data
    assert json.dumps(["A dot moves. At 0.", "A dot moves. At 1."]) in _words_script(
        html
    )


def test_a_player_without_alt_has_no_alt_and_a_default_name():
    _, anim, _ = moving_dot(2)
    html = to_html(anim, fps=5).data
    (img,) = [i for i in _tags(html)["img"] if i.get("id", "").startswith("_anim_img")]
    assert "alt" not in img  # no made-up text: the book's browser test flags it
    (group,) = [d for d in _tags(html)["div"] if d.get("class") == "animation"]
    assert group["aria-label"] == "Animation, 2 frames"


def test_a_frame_text_cannot_end_the_script():
    _, anim, _ = moving_dot(2)
    html = to_html(anim, fps=5, alt="Ends </script> here.").data
    assert "</script> here" not in html
    (img,) = [i for i in _tags(html)["img"] if i.get("id", "").startswith("_anim_img")]
    assert img["alt"] == "Ends </script> here."


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"alt": "  "}, "alt must be a non-blank string"),
        ({"alt": 3}, "alt must be a non-blank string"),
        ({"name": ""}, "name must be a non-blank string"),
        ({"slider_label": None}, "slider_label must be a non-blank string"),
        ({"frame_alt": ["one."]}, "one string per frame: 3 frames, got 1"),
        ({"frame_alt": "one."}, "frame_alt must be a sequence of strings"),
        ({"frame_alt": [1, 2, 3]}, r"frame_alt\[0\] must be a non-blank string"),
        ({"frame_alt": lambda k: None}, r"frame_alt\[0\] must be a non-blank string"),
    ],
)
def test_bad_words_are_rejected_before_drawing(kwargs, match):
    fig, anim, _ = moving_dot(3)
    with pytest.raises(AnimationError, match=match):
        to_html(anim, fps=5, **kwargs)
    assert not plt.fignum_exists(fig.number)
