"""Explorers move in headless Chromium: mouse and keyboard, offline, no console error.

Two parts. A page made here from :func:`helpers.explorer.explorer` (so the widget
itself is tested whether or not the book is built), and every explorer of the
BUILT book (``make book``): on each page that has one, the slider is moved with
the keyboard (arrow keys, End, Home) and with the mouse (a click on the track),
and each move must change the image and the numbers shown; no request may leave
127.0.0.1 and no console error may occur. The book must have explorers in at
least ``MIN_CHAPTERS`` chapters, each page's explorers at most 1.5 MB.

Skipped when Chromium or Playwright is missing, unless CN_REQUIRE_BROWSER=1.
"""

from __future__ import annotations

import functools
import http.server
import os
import re
import shutil
import threading
from pathlib import Path

import pytest
from lab_session import ARGS  # Chromium kept off the network, as in the Lab test

pytestmark = pytest.mark.browser

ROOT = Path(__file__).resolve().parents[1]
HTML = ROOT / "book" / "_build" / "html"
REQUIRE = os.environ.get("CN_REQUIRE_BROWSER") == "1"
MIN_CHAPTERS = 8
MAX_PAGE_MB = 1.5


def _unavailable(msg: str) -> None:
    if REQUIRE:
        pytest.fail(msg)
    pytest.skip(msg)


@pytest.fixture(scope="module")
def browser():
    path = (
        os.environ.get("CN_CHROMIUM") or shutil.which("chromium") or "/usr/bin/chromium"
    )
    if not os.access(path, os.X_OK):
        _unavailable("Chromium not found")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        _unavailable("playwright is not installed")
    with sync_playwright() as pw:
        b = pw.chromium.launch(executable_path=path, headless=True, args=ARGS)
        yield b
        b.close()


class _Quiet(http.server.SimpleHTTPRequestHandler):
    def do_GET(self):
        if self.path == "/favicon.ico":  # Chromium asks by itself; the book has none
            self.send_response(204)
            self.end_headers()
            return
        super().do_GET()

    def log_message(self, *args):
        pass


def _serve(directory: Path):
    handler = functools.partial(_Quiet, directory=str(directory))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    return httpd, f"http://127.0.0.1:{httpd.server_address[1]}"


def _state(page, root_id: str) -> tuple[str, str, str]:
    return page.evaluate(
        """id => {
        const r = document.getElementById(id);
        return [r.querySelector('img').src.slice(-200), r.querySelector('output')
          .textContent, r.querySelector('table').innerText];
      }""",
        root_id,
    )


def _exercise(page, root_id: str) -> list[str]:
    """Move one explorer by keyboard and mouse; return what went wrong."""
    problems = []
    n = int(page.get_attribute(f"#{root_id}-slider", "max")) + 1
    slider = page.locator(f"#{root_id}-slider")
    slider.scroll_into_view_if_needed()
    slider.focus()
    page.keyboard.press("Home")
    first = _state(page, root_id)
    page.keyboard.press("ArrowRight")
    second = _state(page, root_id)
    if second[0] == first[0] or second[1] == first[1]:
        problems.append(f"{root_id}: ArrowRight did not change the image and the value")
    if n > 2 and second[2] == first[2]:
        problems.append(f"{root_id}: ArrowRight did not change the numbers")
    page.keyboard.press("End")
    last = _state(page, root_id)
    if last[1] == second[1]:
        problems.append(f"{root_id}: End did not move the value")
    box = slider.bounding_box()
    page.mouse.click(
        box["x"] + 4, box["y"] + box["height"] / 2
    )  # left end of the track
    clicked = _state(page, root_id)
    if clicked[0] == last[0] or clicked[1] == last[1]:
        problems.append(f"{root_id}: a click on the track did not move the explorer")
    alt = page.get_attribute(f"#{root_id}-img", "alt") or ""
    if len(alt.split()) < 6:
        problems.append(f"{root_id}: alt text {alt!r} is not a sentence")
    label = page.evaluate(
        "id => document.querySelector(`label[for='${id}-slider']`)?.textContent",
        root_id,
    )
    if not label:
        problems.append(f"{root_id}: the slider has no label")
    return problems


def _open(browser, url: str):
    page = browser.new_page()
    errors, offsite = [], []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on(
        "request",
        lambda r: (
            offsite.append(r.url)
            if not r.url.startswith(("http://127.0.0.1", "data:"))
            else None
        ),
    )
    page.goto(url, wait_until="load")
    return page, errors, offsite


def test_a_fresh_explorer_moves(browser, tmp_path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from helpers.explorer import explorer

    t = np.linspace(0, 5, 60)
    fig, ax = plt.subplots(figsize=(3, 2))
    (line,) = ax.plot(t, np.exp(-t))
    ex = explorer(
        fig,
        lambda k: line.set_ydata(np.exp(-k * t)),
        [0.5, 1.0, 2.0, 4.0],
        label="decay rate k",
        unit="1/s",
        numbers=lambda k: {"time constant": f"{1 / k:.2f} s"},
        alt=lambda k: f"An exponential decay with rate {k:g} per second.",
        dpi=40,
    )
    (tmp_path / "index.html").write_text(
        "<!doctype html><html lang='en'><title>x</title>"
        f"<body>{ex.html()}</body></html>"
    )
    httpd, base = _serve(tmp_path)
    try:
        page, errors, offsite = _open(browser, base + "/index.html")
        assert _exercise(page, ex.uid) == []
        page.keyboard.press("Home")
        assert "time constant\t2.00 s" in _state(page, ex.uid)[2]
        assert not errors and not offsite, (errors, offsite)
    finally:
        httpd.shutdown()


def test_every_explorer_of_the_book_moves(browser) -> None:
    if not (HTML / "index.html").is_file():
        _unavailable("the book is not built (make book)")
    pages = sorted(HTML.glob("notebooks/*.html"))
    found: dict[str, list[str]] = {}
    for p in pages:
        ids = re.findall(
            r'<figure class="cn-explorer" id="(cnx-\w+)"', p.read_text("utf-8")
        )
        if ids:
            found[p.stem] = ids
    assert len(found) >= MIN_CHAPTERS, (
        f"explorers in {len(found)} chapters ({sorted(found)}), at least "
        f"{MIN_CHAPTERS} expected"
    )
    httpd, base = _serve(HTML)
    problems = []
    try:
        for stem, ids in found.items():
            text = (HTML / "notebooks" / f"{stem}.html").read_text("utf-8")
            weight = sum(
                len(m)
                for uid in ids
                for m in re.findall(
                    rf'<figure class="cn-explorer" id="{uid}".*?</figure>', text, re.S
                )
            )
            if weight > MAX_PAGE_MB * 1e6:
                problems.append(f"{stem}: explorers weigh {weight / 1e6:.2f} MB")
            page, errors, offsite = _open(browser, f"{base}/notebooks/{stem}.html")
            for uid in ids:
                problems += [f"{stem}: {p}" for p in _exercise(page, uid)]
            problems += [f"{stem}: console error {e}" for e in errors]
            problems += [f"{stem}: request left the machine: {u}" for u in offsite]
            page.close()
    finally:
        httpd.shutdown()
    assert not problems, "\n".join(problems)
