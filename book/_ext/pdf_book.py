"""Print the whole book as one PDF, offline: the single-page HTML build in Chromium.

Usage (what ``make pdf`` runs, after ``jupyter-book build --builder singlehtml``)::

    python book/_ext/pdf_book.py SINGLEHTML_DIR OUT.pdf [--toc book/_toc.yml]

The single-page build (every chapter of ``_toc.yml`` in one HTML page) is served on
127.0.0.1 and opened in headless Chromium through Playwright, with Debian's
``/usr/bin/chromium`` and every other host blocked, as in the browser test. Once
MathJax has typeset the page, a script reshapes it for paper:

* a title page, the table of contents (parts, numbered chapters, appendices) with
  page numbers, and a divider page per part; each chapter starts on a new page;
* every animation (matplotlib's JavaScript player) becomes ``FRAMES_SHOWN`` of its
  frames, the first and the last among them, with a note saying which; an explorer
  (a slider over precomputed frames) keeps the frame it opens with, with a note;
* solutions behind a toggle are shown open; buttons and navigation are removed;
* a display formula or a table still wider than the text is scaled down to fit;
* ``pdf_print.css`` wraps long code lines instead of cutting them, removes scroll
  boxes and fixed heights (no page-high empty boxes), and puts the licence and the
  page number ("n / N") in every footer (CSS page-margin boxes).

Chromium prints it with a tagged outline (PDF bookmarks). The page of each chapter
is read from that outline (pypdf) and written into the table of contents, and the
book is printed a second time; the number of pages and every chapter's page must be
the same in both passes (the numbers fill fixed-width slots), or it fails.

Next to ``OUT.pdf`` it writes ``OUT.json``: the pages, each chapter's title and page,
and what the script did (animations and the frames kept, formulas and tables
scaled, images in the printed page), which ``tests/test_pdf.py`` checks against the
PDF itself and against the HTML build.
"""

from __future__ import annotations

import argparse
import asyncio
import functools
import http.server
import io
import json
import os
import shutil
import sys
import threading
import time
from pathlib import Path
from urllib.parse import urlsplit

HERE = Path(__file__).resolve().parent
CSS = HERE / "pdf_print.css"
FRAMES_SHOWN = 4  # frames of each animation kept in print (first and last among them)
HOST = "127.0.0.1"
# A4 with the margins of pdf_print.css: 210 mm - 2 x 17 mm of text width, in CSS px.
TEXT_WIDTH_PX = round((210 - 2 * 17) / 25.4 * 96)
PAGE_PLACEHOLDER = "000"  # width reserved for a page number in the table of contents
TIMEOUT_MS = 600_000  # loading and typesetting one page of 300 printed pages is slow

TITLE = "Control Notebooks"
SUBTITLE = "Nonlinear, optimal, robust and LPV control in executable notebooks"


class PdfBuildError(RuntimeError):
    """The PDF could not be built as promised (the message says what failed)."""


def toc_parts(toc: Path) -> list[dict]:
    """The parts of ``_toc.yml``: caption, numbered or not, and their document names."""
    import yaml  # PyYAML, a dependency of jupyter-book

    data = yaml.safe_load(toc.read_text(encoding="utf-8"))
    parts = []
    for part in data.get("parts", []):
        docs = [str(ch["file"]).rsplit(".", 1)[0] for ch in part.get("chapters", [])]
        parts.append(
            {
                "caption": part.get("caption", ""),
                "numbered": bool(part.get("numbered", False)),
                "docs": docs,
            }
        )
    return parts


class _Quiet(http.server.SimpleHTTPRequestHandler):
    protocol_version = "HTTP/1.1"

    def do_GET(self):  # noqa: N802 - the base class's name
        if urlsplit(self.path).path == "/favicon.ico":
            self.send_response(204)
            self.end_headers()
            return
        super().do_GET()

    def log_message(self, format, *args):  # noqa: A002 - the base class's name
        pass


def _serve(directory: Path) -> tuple[http.server.ThreadingHTTPServer, int]:
    handler = functools.partial(_Quiet, directory=str(directory))
    httpd = http.server.ThreadingHTTPServer((HOST, 0), handler)
    httpd.daemon_threads = True
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    return httpd, httpd.server_address[1]


def chromium_path() -> str:
    for path in (
        os.environ.get("CN_CHROMIUM"),
        "/usr/bin/chromium",
        shutil.which("chromium"),
        shutil.which("chromium-browser"),
    ):
        if path and os.access(path, os.X_OK):
            return path
    raise PdfBuildError("Chromium not found (apt-get install chromium)")


BROWSER_ARGS = [
    # No request can leave the machine (as in tests/test_book_browser.py).
    f"--host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE {HOST}",
    "--proxy-server=http://127.0.0.1:9",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-extensions",
    "--disable-dev-shm-usage",
    "--disable-gpu",
    "--no-first-run",
    "--no-default-browser-check",
    "--no-pings",
    "--disable-quic",
]

# Runs in the page once MathJax is done; returns what it did (the manifest's
# "prepared").
PREPARE_JS = "\n".join(
    line
    for line in (HERE / "pdf_prepare.js").read_text(encoding="utf-8").splitlines()
    if not line.startswith("//")
)

FILL_TOC_JS = r"""
(pages) => {
  document.querySelectorAll(".cn-toc .cn-page").forEach((el) => {
    const page = pages[el.dataset.target];
    if (page === undefined) throw new Error("no page for " + el.dataset.target);
    el.textContent = String(page);
  });
}
"""


def outline_pages(pdf: bytes) -> tuple[int, dict[str, int]]:
    """(number of pages, title of each bookmark -> its 1-based page), via pypdf."""
    from pypdf import PdfReader

    reader = PdfReader(io.BytesIO(pdf))
    pages: dict[str, int] = {}

    def walk(items):
        for item in items:
            if isinstance(item, list):
                walk(item)
                continue
            title = " ".join(str(item.title).split())
            pages.setdefault(title, reader.get_destination_page_number(item) + 1)

    walk(reader.outline)
    return len(reader.pages), pages


def _squeeze(text: str) -> str:
    # Chromium drops or keeps the spaces where a heading wraps: compare without any
    return "".join(text.split())


def chapter_pages(chapters: list[dict], outline: dict[str, int]) -> dict[str, int]:
    """The page of each chapter, by its title in the bookmarks.

    A chapter's bookmark reads "Chapter N" and its title; the introduction's, its
    title. The first bookmark, in document order, that matches is the chapter's.
    """
    found = {}
    squeezed = [(_squeeze(t), p) for t, p in outline.items()]
    for ch in chapters:
        title = " ".join(ch["title"].split())
        want = _squeeze(
            (f"Chapter {ch['number']} " if ch.get("number") else "") + title
        )
        page = next((p for t, p in squeezed if t == want), None)
        if page is None:
            known = ", ".join(repr(t) for t in list(outline)[:12])
            raise PdfBuildError(
                f"no PDF bookmark for the chapter {title!r}; the first ones: {known}"
            )
        found[ch["id"]] = page
    return found


async def _print(html_dir: Path, out: Path, toc: Path, meta: list[str]) -> dict:
    from playwright.async_api import async_playwright

    httpd, port = _serve(html_dir)
    timings: dict[str, float] = {}
    t0 = time.perf_counter()
    try:
        async with async_playwright() as pw:
            browser = await pw.chromium.launch(
                executable_path=chromium_path(), headless=True, args=BROWSER_ARGS
            )
            try:
                page = await browser.new_page(
                    viewport={"width": TEXT_WIDTH_PX, "height": 1100}
                )
                page.set_default_timeout(TIMEOUT_MS)
                errors: list[str] = []
                page.on("pageerror", lambda exc: errors.append(str(exc)))
                url = f"http://{HOST}:{port}/intro.html"
                await page.goto(url, wait_until="load")
                await page.wait_for_function(
                    "() => window.MathJax && MathJax.startup && MathJax.startup.promise"
                )
                await page.evaluate("() => MathJax.startup.promise")
                await page.evaluate("() => document.fonts.ready.then(() => true)")
                timings["load and typeset"] = time.perf_counter() - t0
                merrors = await page.evaluate(
                    "() => document.querySelectorAll('mjx-merror').length"
                )
                if merrors:
                    raise PdfBuildError(f"{merrors} formulas did not typeset")
                await page.emulate_media(media="print")
                await page.add_style_tag(content=CSS.read_text(encoding="utf-8"))
                t = time.perf_counter()
                prepared = await page.evaluate(
                    PREPARE_JS,
                    {
                        "parts": toc_parts(toc),
                        "title": TITLE,
                        "subtitle": SUBTITLE,
                        "meta": meta,
                        "frames": FRAMES_SHOWN,
                        "width": TEXT_WIDTH_PX,
                        "placeholder": PAGE_PLACEHOLDER,
                    },
                )
                await page.evaluate(
                    "() => Promise.all([...document.images].map((i) => i.decode()))"
                )
                timings["prepare"] = time.perf_counter() - t
                if errors:
                    raise PdfBuildError("the page raised: " + "; ".join(errors))
                options = dict(
                    prefer_css_page_size=True,
                    print_background=True,
                    outline=True,
                    tagged=True,
                )
                passes = []
                pdf = b""
                for _ in range(3):
                    t = time.perf_counter()
                    pdf = await page.pdf(**options)
                    out.write_bytes(pdf)  # kept on failure, for a look
                    n_pages, outline = outline_pages(pdf)
                    pages = chapter_pages(prepared["chapters"], outline)
                    passes.append({"pages": n_pages, "chapter_pages": pages})
                    timings[f"print {len(passes)}"] = time.perf_counter() - t
                    if len(passes) > 1 and passes[-1] == passes[-2]:
                        break
                    await page.evaluate(FILL_TOC_JS, pages)
                else:
                    raise PdfBuildError(
                        "the table of contents did not settle in three passes: "
                        + json.dumps(passes)
                    )
            finally:
                await browser.close()
    finally:
        httpd.shutdown()
        httpd.server_close()
    out.write_bytes(pdf)
    for ch in prepared["chapters"]:
        ch["page"] = passes[-1]["chapter_pages"][ch["id"]]
    return {
        "pdf": out.name,
        "pages": passes[-1]["pages"],
        "frames_shown_per_animation": FRAMES_SHOWN,
        "prepared": prepared,
        "seconds": {k: round(v, 1) for k, v in timings.items()},
    }


def _meta_lines() -> list[str]:
    import datetime
    import subprocess

    try:
        commit = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"],
            capture_output=True,
            text=True,
            check=True,
            cwd=HERE,
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        commit = "unknown"
    date = datetime.date.today().isoformat()
    return [
        "Control Notebooks contributors",
        "Text and figures: CC BY 4.0. Code: MIT License (see LICENSE).",
        "Cite it with CITATION.cff.",
        f"Printed {date} from commit {commit} by make pdf.",
    ]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("html", type=Path, help="the single-page HTML build directory")
    parser.add_argument("out", type=Path, help="the PDF to write")
    parser.add_argument("--toc", type=Path, default=HERE.parent / "_toc.yml")
    args = parser.parse_args(argv)
    if not (args.html / "intro.html").is_file():
        print(f"pdf_book: {args.html}/intro.html not found", file=sys.stderr)
        return 2
    args.out.parent.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    try:
        manifest = asyncio.run(_print(args.html, args.out, args.toc, _meta_lines()))
    except PdfBuildError as exc:
        print(f"pdf_book: {exc}", file=sys.stderr)
        return 1
    manifest["seconds"]["total"] = round(time.perf_counter() - t0, 1)
    args.out.with_suffix(".json").write_text(
        json.dumps(manifest, indent=1, ensure_ascii=False), encoding="utf-8"
    )
    print(
        f"The PDF is at {args.out} ({manifest['pages']} pages, "
        f"{manifest['seconds']['total']} s)"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
