"""helpers.explorer: frames over a parameter grid, in a self-contained HTML block."""

from __future__ import annotations

import json
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from helpers.explorer import ExplorerBudgetError, ExplorerError, explorer  # noqa: E402

T = np.linspace(0, 5, 60)


def _make(values=(0.5, 1.0, 2.0), **kw):
    fig, ax = plt.subplots(figsize=(3, 2))
    (line,) = ax.plot(T, np.exp(-T))
    ax.set_ylim(0, 1)
    args = dict(
        label="decay rate k",
        unit="1/s",
        numbers=lambda k: {"time constant": f"{1 / k:.2f} s"},
        alt=lambda k: f"An exponential decay with rate {k:g} per second.",
        dpi=40,
    )
    args.update(kw)
    return explorer(fig, lambda k: line.set_ydata(np.exp(-k * T)), values, **args)


def test_one_distinct_frame_per_value_and_the_numbers_of_each() -> None:
    ex = _make(initial=1.0)
    assert len(ex.frames) == 3 and len(set(ex.frames)) == 3  # each value drew its own
    assert [n["time constant"] for n in ex.numbers] == ["2.00 s", "1.00 s", "0.50 s"]
    assert ex.initial == 1 and ex.value_text(1) == "1 1/s"
    page = ex.html()
    # the initial frame, alt text and numbers are in the static HTML (no script needed)
    img = re.search(r'<img id="[^"]+-img" src="([^"]+)" alt="([^"]+)"', page)
    assert img and img.group(2) == "An exponential decay with rate 1 per second."
    assert "<td>1.00 s</td>" in page
    data = json.loads(re.search(r'-data">(.*?)</script>', page, re.S).group(1))
    assert len(data["src"]) == 3 and data["numbers"][2] == [["time constant", "0.50 s"]]
    assert re.search(r'<label for="(cnx-\w+)-slider">decay rate k</label>', page)
    assert "http://" not in page and "https://" not in page


def test_budget_is_enforced_before_drawing_everything() -> None:
    calls = []
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(T, T)

    def update(v):
        calls.append(v)

    with pytest.raises(ExplorerBudgetError, match="exceed max_mb"):
        explorer(
            fig,
            update,
            np.linspace(1, 2, 50),
            label="p",
            alt=lambda v: "A straight line that does not depend on p at all.",
            dpi=100,
            max_mb=0.05,
        )
    assert len(calls) == 1  # refused after the first frame
    assert not plt.fignum_exists(fig.number)


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"values": [1.0, 1.0, 2.0]}, "strictly increasing or decreasing"),
        ({"values": [1.0]}, "2 to 200"),
        ({"initial": 3.0}, "not one of the values"),
        ({"alt": lambda k: "decay"}, "must be a sentence"),
        ({"label": " "}, "label must name"),
    ],
)
def test_bad_arguments(kw, match) -> None:
    with pytest.raises(ExplorerError, match=match):
        _make(**kw)
