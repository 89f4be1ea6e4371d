"""The PDF of ``make pdf`` (book/_build/pdf/control-notebooks.pdf) is the whole book.

Run after ``make pdf`` with ``pytest -m pdf tests`` (``make test-pdf``); the test builds
nothing. It reads the PDF with poppler (``pdftotext``, ``pdfimages``, ``pdftoppm``)
and compares it with the sources and with the single-page HTML build it was printed
from:

* every chapter's title (the notebooks' first heading, the appendices' titles) is in
  the text, and the table of contents gives each one a page on which it stands;
* no raw TeX (``$$``, ``\\begin{``) is in the text beyond what code cells contain;
* the number of images equals the HTML build's: its figures, plus for each animation
  the frames the PDF shows instead of the player (four, or all of them if fewer);
* the longest code lines of a few notebooks are in the text complete (wrapped, not
  cut at the margin);
* no page-high empty box: on no page is a tinted box left empty over a quarter of
  the page, and no page is blank;
* every page has its number ("n / N") and the licence in its footer.

Skipped when the PDF or poppler is missing, unless CN_REQUIRE_BROWSER=1 (as in
.ci/run): then it fails.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import tempfile
from functools import cache
from pathlib import Path

import numpy as np
import pytest

pytestmark = [pytest.mark.browser, pytest.mark.pdf]

ROOT = Path(__file__).resolve().parents[1]
BUILD = ROOT / "book" / "_build" / "pdf"
PDF = BUILD / "control-notebooks.pdf"
SINGLE = BUILD / "_build" / "singlehtml" / "intro.html"
REQUIRE = os.environ.get("CN_REQUIRE_BROWSER") == "1"
FRAMES_SHOWN = 4  # frames per animation in print (book/_ext/pdf_book.py says so too)
CODE_NOTEBOOKS = (
    "02-inverted-pendulum",
    "09-rov-depth-pitch",
    "14-quadcopter-lmi-synthesis",
)
LONGEST = 4  # longest code lines checked per notebook
APPENDIX_PAGES = (
    "lmi-practice.md",
    "source-notes.md",
    "references.md",
    "python-control.md",
)


def _unavailable(message: str) -> None:
    if REQUIRE:
        pytest.fail(message + " (CN_REQUIRE_BROWSER=1)")
    pytest.skip(message)


# Typeset prose has typographic quotes (MyST's smartquotes); the sources, ASCII ones.
_QUOTES = str.maketrans({"\u2019": "'", "\u2018": "'", "\u201c": '"', "\u201d": '"'})


def _squeeze(text: str) -> str:
    # pdftotext -layout keeps a hyphen where a line wraps (plain pdftotext drops it)
    return "".join(text.translate(_QUOTES).split())


@pytest.fixture(scope="module")
def pdf() -> Path:
    for tool in ("pdftotext", "pdfimages", "pdftoppm"):
        if shutil.which(tool) is None:
            _unavailable(f"{tool} not found (apt-get install poppler-utils)")
    if not PDF.is_file() or not SINGLE.is_file():
        _unavailable(f"{PDF} or its single-page HTML build is missing (run `make pdf`)")
    return PDF


@cache
def _pages_text(path: Path) -> list[str]:
    out = subprocess.run(
        ["pdftotext", "-layout", "-enc", "UTF-8", str(path), "-"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    return out.split("\f")[:-1] if out.endswith("\f") else out.split("\f")


def _titles() -> list[str]:
    titles = []
    for nb in sorted((ROOT / "notebooks").glob("[0-9][0-9]-*.ipynb")):
        first = json.loads(nb.read_text(encoding="utf-8"))["cells"][0]
        titles.append(
            "".join(first["source"]).lstrip().splitlines()[0].lstrip("# ").strip()
        )
    for name in APPENDIX_PAGES:
        page = ROOT / "book" / name
        if page.is_file():
            heading = next(
                ln
                for ln in page.read_text(encoding="utf-8").splitlines()
                if ln.startswith("# ")
            )
            titles.append(heading[2:].strip())
    return titles


def test_every_chapter_title_is_in_the_text(pdf):
    text = _squeeze("".join(_pages_text(pdf)))
    missing = [t for t in _titles() if _squeeze(t) not in text]
    assert not missing, f"chapter titles not in the PDF's text: {missing}"


def test_the_contents_give_each_chapter_its_page(pdf):
    pages = _pages_text(pdf)
    # The contents (pages 2 and 3 at most), spaces kept: squeezed, a page number
    # would run into the next entry's chapter number ("... Euler" 7, "2" -> "72").
    toc = " ".join((pages[1] + pages[2]).translate(_QUOTES).split())
    for title in _titles():
        words = r"\s*".join(re.escape(w) for w in title.translate(_QUOTES).split())
        m = re.search(words + r"\s*(\d+)\b", toc)
        assert m, f"{title!r}: not in the table of contents with a page number"
        page = int(m.group(1))
        assert 3 <= page <= len(pages), (title, page)
        assert _squeeze(title)[:40] in _squeeze(pages[page - 1]), (
            f"{title!r}: the contents say page {page}, which does not show the title"
        )


def test_no_raw_tex_in_the_text(pdf):
    # TeX that MathJax should have typeset; code cells may legitimately contain it, so
    # the PDF may not show more of it than the notebooks' code and outputs hold.
    text = "".join(_pages_text(pdf))
    sources = ""
    for nb in (ROOT / "notebooks").glob("[0-9][0-9]-*.ipynb"):
        for cell in json.loads(nb.read_text(encoding="utf-8"))["cells"]:
            if cell["cell_type"] == "code":
                sources += "".join(cell["source"])
    for token in ("$$", "\\begin{", "\\end{", "\\frac{", "\\mathcal{"):
        assert text.count(token) <= sources.count(token), (
            f"{text.count(token)} raw {token!r} in the PDF, "
            f"{sources.count(token)} in the code cells"
        )


def _html_images() -> tuple[int, list[int]]:
    """(<img> of the single-page HTML build minus the players, frames per animation)."""
    html = SINGLE.read_text(encoding="utf-8")
    # a player: <div class="animation" role="group" aria-label="..."> (the attributes
    # are helpers.animation's)
    player = re.compile(r'<div class="animation"[\s>]')
    players = len(player.findall(html))
    frames = []
    for block in player.split(html)[1:]:
        script = block.split("new Animation", 1)[0]
        frames.append(len(re.findall(r'frames\[\d+\] = "data:image', script)))
    return len(re.findall(r"<img\b", html)) - players, frames


def test_every_figure_is_in_the_pdf(pdf):
    figures, frames = _html_images()
    expected = figures + sum(min(FRAMES_SHOWN, n) for n in frames)
    listing = subprocess.run(
        ["pdfimages", "-list", str(pdf)], check=True, capture_output=True, text=True
    ).stdout.splitlines()[2:]
    images = [ln.split() for ln in listing if ln.split() and ln.split()[2] == "image"]
    assert frames and all(n > 1 for n in frames), "no animation found in the HTML build"
    assert len(images) == expected, (
        f"{len(images)} images in the PDF; the HTML build has {figures} figures and "
        f"{len(frames)} animations ({FRAMES_SHOWN} frames each in print): {expected}"
    )


def _longest_code_lines(name: str) -> list[str]:
    nb = json.loads((ROOT / "notebooks" / f"{name}.ipynb").read_text(encoding="utf-8"))
    lines = [
        ln
        for c in nb["cells"]
        if c["cell_type"] == "code"
        for ln in "".join(c["source"]).splitlines()
    ]
    return sorted(lines, key=len, reverse=True)[:LONGEST]


@pytest.mark.parametrize("name", CODE_NOTEBOOKS)
def test_long_code_lines_are_complete(pdf, name):
    text = _squeeze("".join(_pages_text(pdf)))
    for line in _longest_code_lines(name):
        assert _squeeze(line) in text, (
            f"{name}: code line cut or missing in the PDF: {line!r}"
        )


@cache
def _page_rows(path: Path) -> list[np.ndarray]:
    from PIL import Image

    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run(
            ["pdftoppm", "-r", "12", "-gray", "-png", str(path), f"{tmp}/p"], check=True
        )
        pages = []
        for png in sorted(Path(tmp).glob("p-*.png")):
            a = np.asarray(Image.open(png).convert("L"), dtype=float)
            h, w = a.shape
            # the text area (A4, 18 mm top and 20 mm bottom margins), without the side
            # strips where box borders run
            pages.append(
                a[int(h * 18 / 297) : int(h * 277 / 297), int(w * 0.12) : int(w * 0.88)]
            )
        return pages


def _longest_run(mask: np.ndarray) -> int:
    best = run = 0
    for m in mask:
        run = run + 1 if m else 0
        best = max(best, run)
    return best


def test_no_page_high_empty_boxes(pdf):
    rows = _page_rows(pdf)
    assert len(rows) == len(_pages_text(pdf))
    boxes, blank = [], []
    for k, body in enumerate(rows, start=1):
        uniform = body.std(axis=1) < 2.0
        tinted = uniform & (
            body.mean(axis=1) < 250
        )  # a box's background, nothing in it
        if _longest_run(tinted) > 0.25 * len(body):
            boxes.append(k)
        if uniform.all():
            blank.append(k)
    assert not boxes, f"pages with an empty box over a quarter of the page: {boxes}"
    assert not blank, f"pages with nothing on them: {blank}"


def test_every_page_has_its_number_and_the_licence(pdf):
    pages = _pages_text(pdf)
    n = len(pages)
    assert n > 100
    for k, text in enumerate(pages[1:], start=2):  # the title page has no footer
        assert re.search(rf"\b{k}\s*/\s*{n}\b", text), f"page {k}: no 'page {k} / {n}'"
        assert "CC BY 4.0" in text, f"page {k}: no licence in the footer"
