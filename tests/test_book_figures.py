"""book/_ext/figures.py: the build-time check of figure cells, and the route of a
figure's caption and alt text (myst-nb cell metadata) through both runners of
book/_ext/executed_notebooks.py into the executed copy that the book renders."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest
from nbformat.v4 import (
    new_code_cell,
    new_markdown_cell,
    new_notebook,
    new_output,
)

ROOT = Path(__file__).resolve().parents[1]
EXT = ROOT / "book" / "_ext"
sys.path.insert(0, str(EXT))

from figures import figure_problems, is_sentence  # noqa: E402

ALT = "A straight line rises from the origin to the point one, one."
WORDS = {
    "figure": {"caption": "The line $y = t$ rises.", "name": "fig-00-line"},
    "image": {"alt": ALT},
}
PNG = {"image/png": "iVBORw0KGgo=", "text/plain": "<Figure size 700x400 with 1 Axes>"}


def _cell(outputs, mystnb=WORDS, source="plt.show()"):
    cell = new_code_cell(source, metadata={"mystnb": mystnb} if mystnb else {})
    cell.outputs = outputs
    return cell


def _image():
    return new_output("display_data", data=PNG)


def _problems(*cells) -> list[str]:
    return figure_problems(new_notebook(cells=[new_markdown_cell("# t"), *cells]))


@pytest.mark.parametrize(
    ("text", "ok"),
    [
        (ALT, True),
        ("Two lines cross at one point!", True),
        ("Is the error bounded by one?", True),
        ("Two lines.", False),  # too short
        ("The two state trajectories converge", False),  # no full stop
        ("../_images/a2657e22.png", False),
        ("Figure a2657e22.png shows the two lines.", False),
        ("", False),
        (None, False),
    ],
)
def test_is_sentence(text, ok):
    assert is_sentence(text) is ok


def test_a_good_figure_cell_and_a_cell_without_words_pass():
    assert _problems(_cell([_image()])) == []
    # an un-annotated cell is the browser test's business, not the build's
    assert _problems(_cell([_image(), _image()], mystnb=None)) == []
    # print() output (a stream) is not wrapped as a figure, so it is allowed
    stream = new_output("stream", name="stdout", text="max error 0.1\n")
    assert _problems(_cell([stream, _image()])) == []


@pytest.mark.parametrize(
    ("cell", "message"),
    [
        (_cell([_image(), _image()]), "displays 2 outputs"),
        (_cell([]), "displays 0 outputs"),
        (
            _cell([_image(), new_output("execute_result", data={"text/plain": "3"})]),
            "displays 2 outputs",
        ),
        (
            _cell([new_output("display_data", data={"text/markdown": "| a |"})]),
            "not an image or an animation",
        ),
        (_cell([_image()], mystnb={"figure": WORDS["figure"]}), "no alt text"),
        (
            _cell([_image()], mystnb={**WORDS, "image": {"alt": "A line."}}),
            "is not a sentence",
        ),
        (
            _cell([_image()], mystnb={**WORDS, "figure": {"name": "fig-00-x"}}),
            "no caption",
        ),
        (
            _cell([_image()], mystnb={**WORDS, "figure": {"caption": "A line."}}),
            "no name",
        ),
    ],
)
def test_bad_figure_cells_are_named(cell, message):
    problems = _problems(_cell([_image()]), cell)
    assert len(problems) == 1 and message in problems[0], problems
    assert problems[0].startswith("code cell 2 ('plt.show()')")


def _player(alt: str | None) -> dict:
    attr = f' alt="{alt}"' if alt is not None else ""
    html = f'<div class="animation"><img id="_anim_img0a1b"{attr}></div>'
    return new_output("display_data", data={"text/html": html, "text/plain": "HTML"})


def test_animation_cells_need_the_players_alt():
    only_figure = {"figure": WORDS["figure"]}
    assert _problems(_cell([_player(ALT)], mystnb=only_figure)) == []
    (problem,) = _problems(_cell([_player(None)], mystnb=only_figure))
    assert "pass alt=... to helpers.animation.to_html" in problem
    (problem,) = _problems(_cell([_player("Dots.")], mystnb=only_figure))
    assert "is not a sentence" in problem


# ------------------------------------------------ the metadata survives execution


def _source_notebook(path: Path) -> Path:
    nb = new_notebook(
        cells=[
            new_markdown_cell("# t"),
            new_code_cell(
                "import matplotlib.pyplot as plt\n"
                "fig, ax = plt.subplots()\n"
                "ax.plot([0, 1], [0, 1])\n"
                "plt.show()",
                metadata={"mystnb": WORDS, "tags": ["hide-input"]},
            ),
        ]
    )
    nb.metadata["kernelspec"] = {
        "name": "python3",
        "display_name": "Python 3",
        "language": "python",
    }
    nbformat.write(nb, path)
    return path


def _check_executed(path: Path) -> None:
    nb = nbformat.read(path, as_version=4)
    (cell,) = [c for c in nb.cells if c.cell_type == "code"]
    assert cell.metadata["mystnb"] == WORDS
    assert cell.metadata["tags"] == ["hide-input"]
    assert [o.output_type for o in cell.outputs] == ["display_data"]
    assert "image/png" in cell.outputs[0].data
    assert figure_problems(nb) == []


@pytest.mark.slow
def test_both_runners_keep_the_figure_metadata(tmp_path: Path) -> None:
    src = _source_notebook(tmp_path / "fig.ipynb")
    out = tmp_path / "out"
    # the inline backend, as the book's runs use it: it is what emits display_data
    env = dict(
        os.environ,
        CN_EXECUTED_DIR=str(out),
        PYTHONPATH=str(EXT),
        MPLBACKEND="module://matplotlib_inline.backend_inline",
    )
    plugin = [sys.executable, "-m", "pytest", "-p", "executed_notebooks"]
    run = subprocess.run(
        [*plugin, "--nbval-lax", "-q", "-p", "no:cacheprovider", str(src)],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    _check_executed(out / "fig.ipynb")
    script = tmp_path / "script.ipynb"
    run = subprocess.run(
        [sys.executable, str(EXT / "executed_notebooks.py"), str(src), str(script)],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    _check_executed(script)
