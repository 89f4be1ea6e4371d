"""Check, at build time, the figure cells of the book's notebooks.

A notebook gives a figure its words through myst-nb cell metadata on the code
cell that draws it (the caption is MyST text, the name a book-wide label used by
``{numref}``, the alt plain text)::

    "mystnb": {"figure": {"caption": "...", "name": "fig-..."},
               "image": {"alt": "..."}}

myst-nb wraps *every* display output of such a cell (each ``display_data`` or
``execute_result``) in its own ``<figure>`` with the same caption, name and
alt, and says nothing when the alt is missing. So, for each executed notebook
Sphinx reads, this extension warns (an error under ``--warningiserror``, as
``make book`` builds), naming the notebook and the cell, when a cell with
``mystnb.figure``

* has no caption or no name;
* has not exactly one display output, or that output is neither an image nor
  an animation player (``helpers.animation.to_html``);
* shows an image without ``mystnb.image.alt``, or an animation whose player
  image has no ``alt`` (``to_html(..., alt=...)``), or an alt text that is not
  a sentence (:func:`is_sentence`).

Cells without ``mystnb.figure`` are not checked here; the browser test
(``tests/test_book_browser.py``) checks that every image of every page is in
a captioned figure and has alt text.
"""

from __future__ import annotations

import html as _html
import json
import re
from pathlib import Path
from typing import Any

__all__ = ["figure_problems", "is_sentence", "setup"]

_PLAYER_IMG = re.compile(r"<img id=\"_anim_img[0-9a-f]+\"(?P<attrs>[^>]*)>")
_ALT = re.compile(r"\balt=\"(?P<alt>[^\"]*)\"")
_PATHLIKE = re.compile(r"(^|[\s/\\])[\w.-]+\.(png|jpe?g|svg|gif|webp)\b", re.IGNORECASE)


def is_sentence(text: Any) -> bool:
    """Whether ``text`` reads as at least a sentence: four or more words, a final
    full stop (or ``!``, ``?``), and no image file name in it."""
    if not isinstance(text, str):
        return False
    words = re.findall(r"[^\W\d_]{2,}", text)
    return (
        len(words) >= 4
        and text.rstrip().endswith((".", "!", "?"))
        and not _PATHLIKE.search(text)
    )


def _source(cell: dict) -> str:
    src = cell.get("source", "")
    return "".join(src) if isinstance(src, list) else str(src)


def figure_problems(nb: dict) -> list[str]:
    """What is wrong with the figure cells of the notebook ``nb`` (its JSON)."""
    problems: list[str] = []
    code_cells = [c for c in nb.get("cells", []) if c.get("cell_type") == "code"]
    for k, cell in enumerate(code_cells, start=1):
        meta = cell.get("metadata", {}).get("mystnb") or {}
        figure = meta.get("figure")
        if figure is None:
            continue
        first = _source(cell).strip().splitlines()[:1]
        where = f"code cell {k} ({first[0][:60]!r})" if first else f"code cell {k}"
        if not isinstance(figure, dict):
            problems.append(f"{where}: mystnb.figure must be a mapping")
            continue
        if not str(figure.get("caption", "")).strip():
            problems.append(f"{where}: mystnb.figure has no caption")
        if not str(figure.get("name", "")).strip():
            problems.append(f"{where}: mystnb.figure has no name (a label, fig-NN-...)")
        shown = [
            o
            for o in cell.get("outputs", [])
            if o.get("output_type") in ("display_data", "execute_result")
        ]
        if len(shown) != 1:
            kinds = [sorted(o.get("data", {})) for o in shown]
            problems.append(
                f"{where}: a figure cell must display exactly one image or animation, "
                f"it displays {len(shown)} outputs {kinds} (each would get the same "
                "caption and alt): draw one figure, split the cell, or end it with "
                "plt.show() / a ';'"
            )
            continue
        data = shown[0].get("data", {})
        html = data.get("text/html", "")
        html = "".join(html) if isinstance(html, list) else str(html)
        if any(m.startswith("image/") for m in data):
            alt = (meta.get("image") or {}).get("alt")
            if alt is None:
                problems.append(
                    f"{where}: the image has no alt text (mystnb.image.alt)"
                )
            elif not is_sentence(alt):
                problems.append(
                    f"{where}: the alt text {alt!r} is not a sentence (four or more "
                    "words ending with a full stop, no file name)"
                )
        elif 'class="animation"' in html:
            player = _PLAYER_IMG.search(html)
            alt = _ALT.search(player.group("attrs")) if player else None
            if alt is None:
                problems.append(
                    f"{where}: the animation player's image has no alt text (pass "
                    "alt=... to helpers.animation.to_html)"
                )
            elif not is_sentence(_html.unescape(alt.group("alt"))):
                text = _html.unescape(alt.group("alt"))
                problems.append(
                    f"{where}: the animation's alt text {text!r} is not a "
                    "sentence (four or more words ending with a full stop)"
                )
        else:
            problems.append(
                f"{where}: mystnb.figure is on a cell whose output is not an image "
                f"or an animation ({sorted(data)})"
            )
    return problems


def _check(app: Any, env: Any, docnames: list[str]) -> None:
    from sphinx.util import logging  # imported here: the tests import this module

    logger = logging.getLogger(__name__)
    for docname in docnames:
        path = Path(env.doc2path(docname))
        if path.suffix != ".ipynb" or not path.is_file():
            continue
        try:
            nb = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError) as exc:
            logger.warning(
                f"cannot read {path} to check its figures: {exc}", location=docname
            )
            continue
        for problem in figure_problems(nb):
            logger.warning(problem, location=docname, type="cn", subtype="figure")


def setup(app: Any) -> dict[str, Any]:
    app.connect("env-before-read-docs", _check)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
