"""Accessibility fixes to the HTML that Sphinx and the book theme write.

Found by axe-core in tests/test_book_browser.py (sphinx-book-theme 1.3.0 on
pydata-sphinx-theme 0.17.1, docutils' HTML5 writer, Sphinx 7.4):

* the search button in the header shows "Search Ctrl+K" but is named
  ``aria-label="Search"`` (axe ``label-content-name-mismatch``): the label is
  dropped, so the button is named by what it shows;
* the colour-mode button, named "Color mode", shows the titles of its icons
  ("Light", "Dark", "System Settings") as text (``label-content-name-mismatch``):
  the icons become decorative (the button keeps its name and tooltip);
* the navigation sidebar holds the book's title outside any landmark (axe
  ``region``): the sidebar becomes a named region;
* the bibliography is ``<div role="list">`` of entries with the deprecated role
  ``doc-biblioentry`` (axe ``aria-required-children``, critical, and
  ``aria-deprecated-role``): the entries become list items;
* a table header cell with nothing in it (the corner of a table whose first
  column names the rows) is a ``<th>`` without text (axe
  ``empty-table-header``): it becomes a ``<td>``.

The page bodies are fixed at ``html-page-context``; the theme's parts of each
page (header, sidebar) after the pages are written. A fix whose target is not
found in a page where the theme always writes it is a warning (an error in
``make book``): the theme changed, and the fix must be looked at again.

The screen-side styles and scripts are ``book/_static/cn-screen.css`` and
``cn-screen.js`` (Jupyter Book adds every file of ``book/_static`` to every
page).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

__all__ = ["fix_body", "fix_page", "setup"]

_EMPTY_TH = re.compile(
    r"<th(?P<attrs>(?:\s[^>]*)?)>(?P<inner>\s*(?:<p>\s*</p>)?\s*)</th>"
)

# (what the theme writes, what it becomes, where it must be found)
_PAGE_FIXES: tuple[tuple[str, str, str], ...] = (
    (
        '<button class="btn search-button-field search-button__button pst-js-only" '
        'title="Search" aria-label="Search" ',
        '<button class="btn search-button-field search-button__button pst-js-only" '
        'title="Search" aria-keyshortcuts="Control+K" ',
        "every page",
    ),
    (
        '<div id="pst-primary-sidebar" class="bd-sidebar-primary bd-sidebar">',
        '<div id="pst-primary-sidebar" class="bd-sidebar-primary bd-sidebar" '
        'role="region" aria-label="Book navigation">',
        "every page",
    ),
)


def fix_body(body: str) -> str:
    """The fixes to a page's body (the document's own HTML)."""
    body = body.replace('role="doc-biblioentry"', 'role="listitem"')
    # myst-nb's toggles of folded cells ("Show code cell source") carry the label
    # "Toggle hidden content", which is not their visible text (axe
    # label-content-name-mismatch): the visible text names them instead.
    body = body.replace('<summary aria-label="Toggle hidden content">', "<summary>")
    return _EMPTY_TH.sub(lambda m: f"<td{m['attrs']}>{m['inner']}</td>", body)


# The colour-mode button's three icons carry a title ("Light", "Dark", "System
# Settings"), which Font Awesome's script turns into SVG titles: visible text
# of a button named "Color mode". The icons become decorative.
_MODE_ICON = re.compile(
    r'(<i class="theme-switch [^"]*" data-mode="\w+")\s+title="[^"]*"></i>'
)
_MODE_ICON_FIXED = re.compile(
    r'<i class="theme-switch [^"]*" data-mode="\w+"\s+aria-hidden'
)


def fix_page(html: str) -> tuple[str, list[str]]:
    """The fixes to a whole written page: the fixed page and the fixes whose
    target was not found in it."""
    missing = []
    for old, new, _ in _PAGE_FIXES:
        if old in html:
            html = html.replace(old, new)
        elif new not in html:
            missing.append(old)
    html, n = _MODE_ICON.subn(r'\1 aria-hidden="true"></i>', html)
    if n == 0 and not _MODE_ICON_FIXED.search(html):
        missing.append('<i class="theme-switch ..." title="...">')
    return html, missing


def _on_page(app: Any, pagename: str, templatename: str, context: dict, doctree: Any):
    if isinstance(context.get("body"), str):
        context["body"] = fix_body(context["body"])


def _on_finished(app: Any, exception: Exception | None) -> None:
    if exception is not None or app.builder.format != "html":
        return
    from sphinx.util import logging

    logger = logging.getLogger(__name__)
    out = Path(app.outdir)
    docs = {out / f"{d}.html": d for d in app.env.found_docs}
    for path in sorted(out.rglob("*.html")):
        if path.relative_to(out).parts[0] in ("_static", "_sources", "_images"):
            continue
        html, missing = fix_page(path.read_text(encoding="utf-8"))
        path.write_text(html, encoding="utf-8")
        if path in docs:
            for old in missing:
                logger.warning(
                    f"book/_ext/screen.py: the theme no longer writes {old[:70]!r}...: "
                    "look at this fix again",
                    location=docs[path],
                )


def setup(app: Any) -> dict[str, Any]:
    app.connect("html-page-context", _on_page)
    app.connect("build-finished", _on_finished)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
