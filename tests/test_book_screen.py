"""book/_ext/screen.py: the accessibility fixes to the theme's and Sphinx's HTML."""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "book" / "_ext"))

from screen import fix_body, fix_page  # noqa: E402

SEARCH = (
    '<button class="btn search-button-field search-button__button pst-js-only" '
    'title="Search" aria-label="Search" data-bs-placement="bottom">'
    '<span class="search-button__default-text">Search</span></button>'
)
SIDEBAR = '<div id="pst-primary-sidebar" class="bd-sidebar-primary bd-sidebar">'
ICONS = (
    '<i class="theme-switch fa-solid fa-sun fa-lg" data-mode="light" title="Light"></i>'
    '<i class="theme-switch fa-solid fa-moon fa-lg" data-mode="dark"  title="Dark"></i>'
)
PAGE = f"<html><body>{SEARCH}{SIDEBAR}<nav></nav></div>{ICONS}</body></html>"


def test_theme_parts_of_a_page_are_fixed_once():
    fixed, missing = fix_page(PAGE)
    assert missing == []
    assert 'aria-label="Search"' not in fixed  # named by its text, "Search"
    assert 'aria-keyshortcuts="Control+K"' in fixed
    assert 'role="region" aria-label="Book navigation"' in fixed
    assert (
        "title=" in fixed
        and 'title="Light"' not in fixed
        and 'title="Dark"' not in fixed
    )
    assert fixed.count('aria-hidden="true"') == 2
    # a second pass (a page Sphinx did not rewrite) changes nothing, misses nothing
    assert fix_page(fixed) == (fixed, [])


def test_a_theme_that_changed_is_reported():
    _, missing = fix_page("<html><body>no theme here</body></html>")
    assert len(missing) == 3
    _, missing = fix_page(PAGE.replace(SIDEBAR, '<div id="pst-primary-sidebar">'))
    assert missing == [SIDEBAR]


def test_bibliography_entries_become_list_items():
    body = (
        '<div role="list" class="citation-list">'
        '<div class="citation" id="id1" role="doc-biblioentry"><p>A. B.</p></div></div>'
    )
    fixed = fix_body(body)
    assert 'role="doc-biblioentry"' not in fixed
    assert '<div class="citation" id="id1" role="listitem">' in fixed


def test_only_empty_header_cells_become_data_cells():
    body = (
        '<table><thead><tr><th class="head"><p></p></th><th class="head"><p>k</p></th>'
        '<th colspan="1" style="x"> </th><th>gain</th></tr></thead></table>'
    )
    fixed = fix_body(body)
    assert fixed == (
        '<table><thead><tr><td class="head"><p></p></td><th class="head"><p>k</p></th>'
        '<td colspan="1" style="x"> </td><th>gain</th></tr></thead></table>'
    )
