"""Open every page of the BUILT book in headless Chromium; check that it reads offline.

Run after `make book` (which writes book/_build/html), with ``pytest -m browser tests``;
this test builds nothing itself.

The pages are the documents of the built search index (``searchindex.js``: the
front page, every notebook page, the appendices, the references), checked against
``_toc.yml``. The built HTML is served by a Python HTTP server on 127.0.0.1 (a free
port, a background thread) and every page is opened in headless Chromium, driven
through the DevTools protocol by Playwright (the Python package, with the system's
/usr/bin/chromium: Playwright never downloads a browser here). For each page:

* **math** -- every formula Sphinx marked for MathJax (``span.math`` / ``div.math``)
  has become an ``mjx-container``; no formula is a MathJax error (``mjx-merror``) or
  an undefined macro (shown in red); no TeX (``$$``, ``\\(``, ``\\begin{``, ...) is
  left in the visible text (code blocks and MathJax's hidden MathML are not searched);
  MathJax itself is the book's own copy (``_static/mathjax/tex-chtml.js``);
* **images** -- every ``<img>`` has decoded (``naturalWidth > 0``);
* **animations** -- every matplotlib player (``<div class="animation">``, jshtml) has
  its player object, all its frames are embedded images that decode, the "next
  frame" button shows the next frame and the "play" button advances it;
* **links** -- every ``<a href>`` to this site points to a file that exists, and its
  ``#anchor`` to an ``id`` in that file;
* **network** -- no request leaves 127.0.0.1 (all requests are recorded), and no
  local request fails (a missing image, script or style sheet);
* **console** -- no console message of level error, no uncaught exception;
* **code that fits** -- at a 1280 px window no code block (cell input or code in the
  text; not a cell's printed output) scrolls sideways, and 88 columns of code fit the
  code block's width;
* **figures with words** -- every image of the article (figures, animation players)
  has alt text that is a sentence (four or more words, a full stop, no file name) and
  sits in a ``<figure>`` with a caption;
* **axe-core** -- no critical or serious violation: every rule axe runs by default
  (and label-content-name-mismatch) in the light colour mode, the colour rules also in
  the dark mode (see _AXE_JS for how contrast is sampled);
* **desktop toggle** -- the navigation button collapses the sidebar (the article gets
  wider) and brings it back;
* **phone** -- the same page resized to 390 px (PHONE): nothing makes the page wider
  than the window, a display equation wider than the column scrolls in its own box
  with a hint; the page-contents button opens the page's sections and choosing one
  goes there and closes the list; at 800 px (TABLET_PAGES) both buttons open their
  list and Escape closes it; at 390 px the navigation button opens the book's
  contents and choosing the next chapter there opens that chapter (the last check,
  since it leaves the page).

One more test opens the search page and checks that its excerpts show no TeX.

Chromium runs with every host name mapped to "not found" and a dead proxy for
everything but the loopback address, so a page that relied on a CDN fails here in the
same way whether or not the machine is online, and no request can leave the machine.

The first screen of each page at 1280 px is saved as
``book/_build/screenshots/<page>.png`` (the whole page with ``CN_FULL_SCREENSHOTS=1``:
a PNG of a 20 000-pixel page costs seconds per page), and the first screen at 390 px as
``book/_build/screenshots/phone/<page>.png`` (``<page>`` is the document name, e.g.
``notebooks/01-numerical-integration``): look at them. ``screenshots/report.json``
lists, per page, the time spent and what was counted (formulas, images, animation
frames, links, requests).

The test is skipped when Chromium, Playwright or the built book is missing, unless
CN_REQUIRE_BROWSER=1 is set (as .ci/run does): then it fails instead. Environment:
CN_BOOK=<dir> checks the book source directory <dir> (and its <dir>/_build/html)
instead of book/; CN_CHROMIUM=<path> another Chromium binary; CN_BROWSER_JOBS=<n>
the number of pages open at once (default 4); CN_BROWSER_PAGES=<a,b,...> checks only
those pages (document names), while working on the test.
"""

from __future__ import annotations

import asyncio
import base64
import functools
import http.server
import json
import os
import re
import shutil
import threading
import time
from dataclasses import dataclass, field
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest

pytestmark = pytest.mark.browser

ROOT = Path(__file__).resolve().parents[1]
BOOK = Path(os.environ.get("CN_BOOK", ROOT / "book")).resolve()
HTML = BOOK / "_build" / "html"
SHOTS = BOOK / "_build" / "screenshots"
NOTEBOOKS = (
    ROOT / "notebooks"
)  # the sources (book/notebooks holds their executed copies)
MATHJAX = "_static/mathjax/tex-chtml.js"
REQUIRE = os.environ.get("CN_REQUIRE_BROWSER") == "1"
HOST = "127.0.0.1"
# Pages open at once. The work is CPU-bound (style, layout, MathJax): about 1 s of CPU
# for a short page and 2-4 s for a long notebook page, 15-20 s for the whole book.
CONCURRENCY = int(os.environ.get("CN_BROWSER_JOBS", "4"))
FULL_SHOTS = os.environ.get("CN_FULL_SCREENSHOTS") == "1"  # else the first screen
# Seconds for one page, all checks included: generous, for a loaded machine (8 sessions
# on 2 cores made a long chapter take 185 s).
PAGE_TIMEOUT = 480.0
VIEWPORT = {"width": 1280, "height": 1000}  # a laptop: code must fit at this width
PHONE = {"width": 390, "height": 844}  # a phone (CSS pixels)
# Pages also checked at 800 px (a tablet, a narrow window): the front page, a chapter
# with sections, an appendix.
TABLET_PAGES = ("intro", "notebooks/05-lyapunov-level-sets", "source-notes")

# Text inside these is not what a reader sees as prose: scripts and styles, MathJax's
# output (its hidden MathML copy included) and code, which may legitimately contain
# "$" or "\\begin{".
NOT_PROSE = (
    "script, style, noscript, template, textarea, pre, code, kbd, samp, mjx-container"
)
# TeX that MathJax should have consumed. \( \) \[ \] are what Sphinx/myst-nb emit
# around math; $$ and $...$ are what a Markdown cell contains if dollarmath did not
# parse it; \begin{...} is an environment left over.
RAW_TEX = [
    ("$$", re.compile(r"\$\$")),
    ("\\(", re.compile(r"\\\(")),
    ("\\)", re.compile(r"\\\)")),
    ("\\[", re.compile(r"\\\[")),
    ("\\]", re.compile(r"\\\]")),
    ("\\begin{", re.compile(r"\\begin\{")),
    ("\\end{", re.compile(r"\\end\{")),
    ("$...$ with TeX", re.compile(r"\$[^$\n]*(?:\\[A-Za-z]+|[_^])[^$\n]*\$")),
]


def _unavailable(message: str) -> None:
    if REQUIRE:
        pytest.fail(message + " (CN_REQUIRE_BROWSER=1)")
    pytest.skip(message)


# ------------------------------------------------------------------ the pages


def _toc_docnames(toc: Path) -> list[str]:
    """Document names listed in _toc.yml (root first), without extensions."""
    if not toc.is_file():
        return []
    import yaml  # PyYAML, a dependency of jupyter-book

    found: list[str] = []

    def walk(node):
        if isinstance(node, dict):
            for key in ("root", "file"):
                if isinstance(node.get(key), str):
                    found.append(re.sub(r"\.(md|ipynb|rst)$", "", node[key].strip()))
            for value in node.values():
                walk(value)
        elif isinstance(node, list):
            for item in node:
                walk(item)

    walk(yaml.safe_load(toc.read_text(encoding="utf-8")))
    return list(dict.fromkeys(found))


def _index_docnames(html: Path) -> list[str] | None:
    """Document names of the built search index (every page Sphinx wrote), or None."""
    index = html / "searchindex.js"
    if not index.is_file():
        return None
    text = index.read_text(encoding="utf-8")
    start, end = text.find("("), text.rfind(")")
    return list(json.loads(text[start + 1 : end])["docnames"])


def _pages() -> list[str]:
    """Document names to check (collected at import time): the built ones, then the
    toc's."""
    names = (_index_docnames(HTML) or []) + _toc_docnames(BOOK / "_toc.yml")
    return list(dict.fromkeys(names)) or ["intro"]


PAGES = _pages()
if os.environ.get("CN_BROWSER_PAGES"):  # a few pages only, while working on the test
    PAGES = [p for p in os.environ["CN_BROWSER_PAGES"].split(",") if p]


# ----------------------------------------------------------- static HTML facts


class _Static(HTMLParser):
    """What the checks need from one built HTML file."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.ids: set[str] = set()
        self.assets: list[tuple[str, str]] = []  # (tag, url) the page loads
        self.scripts: list[str] = []
        self.math = 0  # span.math / div.math (MathJax input)
        self.animations = 0  # div.animation (matplotlib jshtml players)
        self.refresh: str | None = None

    def handle_starttag(self, tag, attrs):
        a = {k: (v or "") for k, v in attrs}
        classes = a.get("class", "").split()
        for key in ("id", "name") if tag == "a" else ("id",):
            if a.get(key):
                self.ids.add(a[key])
        if tag == "script" and a.get("src"):
            self.scripts.append(a["src"])
            self.assets.append((tag, a["src"]))
        elif tag == "link" and a.get("href"):
            rel = a.get("rel", "").lower()
            if any(
                r in rel
                for r in (
                    "stylesheet",
                    "preload",
                    "icon",
                    "modulepreload",
                    "prefetch",
                    "manifest",
                )
            ):
                self.assets.append((f"link rel={rel}", a["href"]))
        elif tag in ("img", "iframe", "audio", "video", "source", "embed", "object"):
            for key in ("src", "data"):
                if a.get(key):
                    self.assets.append((tag, a[key]))
        elif tag == "meta" and a.get("http-equiv", "").lower() == "refresh":
            self.refresh = a.get("content")
        if tag in ("span", "div") and "math" in classes:
            self.math += 1
        if tag == "div" and "animation" in classes:
            self.animations += 1


@functools.cache
def _static(path: Path) -> _Static:
    parser = _Static()
    parser.feed(path.read_text(encoding="utf-8", errors="replace"))
    parser.close()
    return parser


def _offsite(url: str | None) -> bool:
    return bool(url) and url.strip().lower().startswith(
        ("http:", "https:", "//", "ftp:", "ws:", "wss:")
    )


# ------------------------------------------------------- what the browser sees

# Run in the page once it has loaded: waits for MathJax, then reports everything.
_REPORT_JS = r"""
async ({notProse, frameWait}) => {
  const withTimeout = (p, ms) => Promise.race([p, new Promise(r => setTimeout(r, ms))]);
  const sleep = ms => new Promise(r => setTimeout(r, ms));
  const out = {};

  // ---- MathJax: wait until the startup typesetting has finished
  out.mathjax = typeof window.MathJax === "object" && !!(window.MathJax.startup);
  if (out.mathjax && window.MathJax.startup.promise) {
    try { await withTimeout(window.MathJax.startup.promise, 30000); }
    catch (e) { out.mathjaxError = String(e); }
  }
  if (document.fonts && document.fonts.ready) {
    await withTimeout(document.fonts.ready, 10000);
  }
  // The TeX source of each typeset formula, to name it in messages.
  const texOf = new Map();
  try {
    for (const item of window.MathJax.startup.document.math) {
      if (item.typesetRoot) texOf.set(item.typesetRoot, String(item.math));
    }
  } catch (e) {}
  const tex = el => {
    const c = el.closest("mjx-container");
    return (texOf.get(c) || (c && c.getAttribute("aria-label")) || "?").slice(0, 100);
  };
  const math = [...document.querySelectorAll("span.math, div.math")];
  out.math = math.length;
  out.mathUntypeset = math.filter(m => !m.querySelector("mjx-container"))
    .map(m => m.textContent.slice(0, 100));
  out.mjx = document.querySelectorAll("mjx-container").length;
  out.mjxErrors = [...new Set(
    [...document.querySelectorAll("mjx-merror, [data-mjx-error]")]
    .map(e => tex(e) + " -> "
      + (e.getAttribute("data-mjx-error") || e.getAttribute("title") || "error")))];
  // An undefined macro is not an error for MathJax (its noundefined extension): it is
  // shown as red text.
  out.mjxUndefined = [...new Set([...document.querySelectorAll(
    "mjx-container [style*='color: red'], mjx-container [style*='color:red']")]
    .map(tex))];
  const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
  const prose = [];
  for (let n = walker.nextNode(); n; n = walker.nextNode()) {
    const p = n.parentElement;
    if (p && !p.closest(notProse)) prose.push(n.nodeValue);
  }
  out.prose = prose.join("");

  // ---- images (lazy ones are made eager so that they load now)
  out.images = [];
  for (const img of document.images) {
    if (img.loading === "lazy") img.loading = "eager";
  }
  for (const img of document.images) {
    if (img.closest("div.animation")) continue;  // checked with the players below
    try { await withTimeout(img.decode(), 15000); } catch (e) {}
    out.images.push({src: (img.currentSrc || img.src || "").slice(0, 200), alt: img.alt,
                     width: img.naturalWidth, complete: img.complete});
  }

  // ---- matplotlib jshtml players
  out.animations = [];
  for (const div of document.querySelectorAll("div.animation")) {
    const r = {id: null, frames: 0, embedded: 0, badFrames: [], error: null,
               stepped: false, played: false};
    out.animations.push(r);
    const img = div.querySelector("img[id^='_anim_img']");
    if (!img) { r.error = "no <img id='_anim_img...'> in the player"; continue; }
    r.id = img.id.slice("_anim_img".length);
    const anim = window["anim" + r.id];
    if (!anim || !anim.frames) {
      r.error = "the player object anim" + r.id
        + " was not created (its script did not run)";
      continue;
    }
    r.frames = anim.frames.length;
    for (let i = 0; i < anim.frames.length; i++) {
      const f = anim.frames[i];
      if ((f.src || "").startsWith("data:image/")) r.embedded += 1;
      try { await withTimeout(f.decode(), 15000); } catch (e) {}
      if (!(f.naturalWidth > 0)) r.badFrames.push(i);
    }
    const click = pattern => {
      const b = [...div.querySelectorAll("button")]
        .find(b => (b.getAttribute("onclick") || "").includes(pattern));
      if (b) b.click();
      return !!b;
    };
    try {
      click("pause_animation");
      anim.set_frame(0);
      if (r.frames > 1) {
        if (!click("next_frame")) { r.error = "no 'next frame' button"; continue; }
        try { await withTimeout(img.decode(), 5000); } catch (e) {}
        r.stepped = anim.current_frame === 1 && img.src === anim.frames[1].src
          && img.naturalWidth > 0;
        if (!click("play_animation")) { r.error = "no 'play' button"; continue; }
        const t0 = Date.now();
        while (anim.current_frame <= 1 && Date.now() - t0 < frameWait) await sleep(50);
        r.played = anim.current_frame !== 1;
        click("pause_animation");
        anim.set_frame(0);  // the screenshot shows the first frame
      } else {
        r.stepped = r.played = img.naturalWidth > 0;
      }
    } catch (e) { r.error = String(e); }
  }

  // ---- links and anchors
  out.links = [...document.querySelectorAll("a[href]")]
    .map(a => ({href: a.getAttribute("href"), url: a.href}));
  out.ids = [...document.querySelectorAll("[id]")].map(e => e.id)
    .concat([...document.querySelectorAll("a[name]")].map(e => e.getAttribute("name")));
  out.height = Math.max(document.documentElement.scrollHeight,
                        document.body ? document.body.scrollHeight : 0);
  return out;
}
"""


# Run after _REPORT_JS, at the 1280 px window: what the reader sees of code and figures.
_LAYOUT_JS = r"""
() => {
  const out = {code: [], images: [], codeBlocks: 0};
  // code: cell inputs and code blocks of the text (not the outputs a cell printed)
  for (const pre of document.querySelectorAll(".bd-article pre")) {
    if (pre.closest(".cell_output, .output")) continue;
    out.codeBlocks += 1;
    if (pre.scrollWidth > pre.clientWidth + 1) {
      const lines = pre.textContent.split("\n");
      out.code.push({first: lines[0].slice(0, 70),
                     longest: Math.max(...lines.map(l => l.length)),
                     scrollWidth: pre.scrollWidth, clientWidth: pre.clientWidth});
    }
  }
  const pre = document.querySelector(
    ".bd-article .cell_input pre, .bd-article div.highlight pre");
  if (pre) {  // the width of 88 characters of code, against the width the block offers
    const probe = document.createElement("span");
    probe.textContent = "x".repeat(88);
    pre.appendChild(probe);
    const style = getComputedStyle(pre);
    out.columns88 = probe.getBoundingClientRect().width;
    out.codeWidth = pre.clientWidth - parseFloat(style.paddingLeft)
      - parseFloat(style.paddingRight);
    out.codeFont = style.fontSize;
    probe.remove();
  }
  // every image of the article: its alt text and the caption of its figure
  for (const img of document.querySelectorAll(".bd-article img")) {
    const figure = img.closest("figure");
    const caption = figure && figure.querySelector("figcaption");
    out.images.push({src: (img.getAttribute("src") || "").slice(0, 80),
                     alt: img.getAttribute("alt"),
                     animation: !!img.closest("div.animation"),
                     caption: caption
                       ? caption.textContent.replace(/\s+/g, " ").trim() : null});
  }
  return out;
}
"""

# axe-core in the page (its script injected first), in one colour mode ("light" or
# "dark", as the theme's switch sets it). With all=true: every rule axe runs by
# default, plus label-content-name-mismatch (tagged experimental in axe 4.12, so off
# by default; the issue found it on the theme's search buttons); otherwise only the
# colour rules (color-contrast, link-in-text-block), the rules whose outcome depends
# on the colour mode. Checking the contrast of every text node of a long notebook
# page takes axe about 20 s, so the colour rules check one element per distinct
# combination of what decides the contrast: text colour, font size and weight,
# opacity, text shadow, whether it is a link, and the background (colour and image)
# of the nearest ancestor that paints one; elements that share all of these have the
# same contrast. (Each axe.run costs a walk of the whole page, so one run per mode.)
_AXE_JS = r"""
async ({mode, all}) => {
  const root = document.documentElement;
  // the colours of the mode itself, not of a transition into it: the theme animates
  // some colours (the search button's, 0.3 s), and on a fast machine axe would read
  // them half-way
  const still = document.createElement("style");
  still.textContent = "*, *::before, *::after { transition: none !important;"
    + " animation: none !important; }";
  document.head.append(still);
  root.dataset.theme = mode;
  root.dataset.mode = mode;
  await new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
  for (const e of document.querySelectorAll("[data-cn-contrast], [data-cn-link]")) {
    delete e.dataset.cnContrast;
    delete e.dataset.cnLink;
  }
  const seen = new Map();
  const background = (el) => {
    const chain = [];
    let key = "none";
    for (let e = el; e && e.nodeType === 1; e = e.parentElement) {
      if (seen.has(e)) { key = seen.get(e); break; }
      const s = getComputedStyle(e);
      const c = s.backgroundColor;
      const clear = c === "transparent" || /,\s*0\)$/.test(c);
      if (s.backgroundImage !== "none" || !clear) {
        key = c + " " + s.backgroundImage.slice(0, 80);
        seen.set(e, key);
        break;
      }
      chain.push(e);
    }
    chain.forEach(e => seen.set(e, key));
    return key;
  };
  const reps = new Set();
  const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
  let texts = 0;
  for (let n = walker.nextNode(); n; n = walker.nextNode()) {
    const el = n.parentElement;
    if (!n.nodeValue.trim() || !el) continue;
    if (el.closest("script, style, noscript, template")) continue;
    texts += 1;
    const s = getComputedStyle(el);
    const link = el.closest("a[href]");
    const key = [s.color, s.fontSize, s.fontWeight, s.opacity, s.textShadow,
                 link ? "link" : "", background(el)].join("|");
    if (reps.has(key)) continue;
    reps.add(key);
    el.dataset.cnContrast = "";
    if (link) link.dataset.cnLink = "";
  }
  axe.configure({rules: [{id: "color-contrast", selector: "[data-cn-contrast]"},
                         {id: "link-in-text-block", selector: "a[data-cn-link]"}]});
  const options = {
    resultTypes: ["violations"],
    // no CSSOM preload: axe would fetch the style sheets again itself, and it
    // resolves their @import URLs against the page (a 404 for /basic.css); the one
    // rule that needs it (css-orientation-lock) has nothing to find in the book
    preload: false,
  };
  if (all) options.rules = {"label-content-name-mismatch": {enabled: true}};
  else {
    options.runOnly = {type: "rule", values: ["color-contrast", "link-in-text-block"]};
  }
  const r = await axe.run(document, options);
  still.remove();
  return {mode, all, texts, checked: reps.size, version: axe.version,
          violations: r.violations.map(v => ({id: v.id, impact: v.impact, help: v.help,
            nodes: v.nodes.map(n => n.target.join(" ") + " :: "
              + ((n.any[0] || {}).message || n.html.slice(0, 120)))}))};
}
"""

# The desktop toggle of the navigation: it collapses the sidebar and brings it back.
_DESKTOP_TOGGLE_JS = r"""
async () => {
  const sleep = ms => new Promise(r => setTimeout(r, ms));
  const sidebar = document.getElementById("pst-primary-sidebar");
  const article = document.querySelector(".bd-article-container");
  const shown = () => getComputedStyle(sidebar).visibility !== "hidden"
    && sidebar.getBoundingClientRect().right > 1;
  const button = [...document.querySelectorAll(".primary-toggle")]
    .find(b => b.getBoundingClientRect().width > 0
      && getComputedStyle(b).visibility !== "hidden");
  const out = {button: !!button, before: shown(),
               width: article.getBoundingClientRect().width};
  if (!button || !out.before) return out;
  // the theme animates the sidebar out and in (0.3 s): wait for the end, up to 10 s
  const until = async (done) => {
    const t0 = Date.now();
    while (!done() && Date.now() - t0 < 10000) await sleep(50);
    await sleep(100);
  };
  button.click();
  await until(() => !shown() && article.getBoundingClientRect().width > out.width + 50);
  out.collapsed = !shown();
  out.wider = article.getBoundingClientRect().width > out.width + 50;
  out.expandedAfterCollapse = button.getAttribute("aria-expanded");
  button.click();
  await until(shown);
  out.restored = shown();
  out.expandedAfterRestore = button.getAttribute("aria-expanded");
  return out;
}
"""

# At a phone's width: the page does not scroll sideways, and a display equation that is
# wider than the column scrolls in its own box, marked for the hint and focusable.
_PHONE_LAYOUT_JS = r"""
async () => {
  if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
    await Promise.race([MathJax.startup.promise,
                        new Promise(r => setTimeout(r, 30000))]);
  }
  await new Promise(r => setTimeout(r, 100));
  const doc = document.documentElement;
  const out = {pageWidth: doc.scrollWidth, viewport: doc.clientWidth,
               wide: [], unmarked: []};
  for (const box of document.querySelectorAll(".bd-article div.math")) {
    const scroller = box.querySelector("mjx-container") || box;  // what scrolls
    if (scroller.scrollWidth <= scroller.clientWidth + 1) continue;
    const tex = scroller.getAttribute("aria-label") || box.textContent.slice(0, 60);
    out.wide.push(tex);
    const hint = getComputedStyle(box, "::after").content;
    if (!box.classList.contains("cn-scrolls") || scroller.tabIndex !== 0
        || !/scroll/.test(hint)) out.unmarked.push(tex);
  }
  // what sticks out of the page to the right (for the message)
  const edge = doc.clientWidth + 1;
  const all = [...document.querySelectorAll(".bd-article *")];
  out.overflowing = doc.scrollWidth <= edge ? [] : all
    .filter(e => e.getBoundingClientRect().right > doc.clientWidth + 1)
    .filter(e => !e.parentElement
      || e.parentElement.getBoundingClientRect().right <= edge)
    .slice(0, 5)
    .map(e => e.tagName.toLowerCase() + "." + [...e.classList].join("."));
  return out;
}
"""

# Open a sidebar's dialog with its (visible) toggle button, at the current width.
_OPEN_DIALOG_JS = r"""
async (which) => {
  const sleep = ms => new Promise(r => setTimeout(r, ms));
  const visible = b => b.getBoundingClientRect().width > 0
    && getComputedStyle(b).visibility !== "hidden";
  const button = [...document.querySelectorAll("." + which + "-toggle")].find(visible);
  const dialog = document.getElementById("pst-" + which + "-sidebar-modal");
  if (!button) return {button: false};
  button.click();
  await sleep(200);
  const links = !dialog ? [] : [...dialog.querySelectorAll("a[href]")]
    .filter(a => a.getBoundingClientRect().height > 0);
  return {button: true, open: !!(dialog && dialog.open),
          expanded: button.getAttribute("aria-expanded"),
          links: links.map(a => ({href: a.getAttribute("href"), url: a.href,
                                  text: a.textContent.trim()}))};
}
"""


@dataclass
class Visit:
    """What one page did in the browser."""

    page: str
    url: str
    status: int | None = None
    error: str | None = None  # the page could not be opened or checked at all
    report: dict = field(default_factory=dict)
    requests: list[str] = field(default_factory=list)
    failed: list[str] = field(
        default_factory=list
    )  # local requests that failed (status or network error)
    console: list[str] = field(
        default_factory=list
    )  # console errors and uncaught exceptions
    screenshot: Path | None = None
    layout: dict = field(default_factory=dict)  # code blocks and images (_LAYOUT_JS)
    axe: dict = field(default_factory=dict)  # axe-core, light and dark (_AXE_JS)
    toggle: dict = field(default_factory=dict)  # the desktop sidebar toggle
    phone: dict = field(default_factory=dict)  # the page at 390 px and 800 px
    seconds: float = 0.0
    phases: dict = field(
        default_factory=dict
    )  # seconds spent loading, checking, screenshotting


def _is_local(url: str, port: int) -> bool:
    parts = urlsplit(url)
    if parts.scheme in ("data", "blob", "about", "chrome-error"):
        return True
    return (
        parts.scheme in ("http", "https")
        and parts.hostname == HOST
        and parts.port == port
    )


async def _screenshot(context, page, path: Path, height: int) -> None:
    """A PNG of the whole page. Through the DevTools protocol directly: its fast PNG
    encoder (optimizeForSpeed) takes a fraction of the time of Playwright's
    full-page screenshot on 20 000-pixel pages."""
    try:
        cdp = await context.new_cdp_session(page)
        clip = {
            "x": 0,
            "y": 0,
            "width": VIEWPORT["width"],
            "height": max(height, VIEWPORT["height"]),
            "scale": 1,
        }
        shot = await cdp.send(
            "Page.captureScreenshot",
            {
                "format": "png",
                "captureBeyondViewport": True,
                "optimizeForSpeed": True,
                "clip": clip,
            },
        )
        await cdp.detach()
        path.write_bytes(base64.b64decode(shot["data"]))
    except Exception:  # noqa: BLE001 - an older browser: the portable way
        await page.screenshot(path=str(path), full_page=True)


async def _visit(
    browser, base: str, port: int, page_name: str, target: str | None, semaphore
) -> Visit:
    visit = Visit(page_name, f"{base}/{page_name}.html")
    async with semaphore:
        t0 = time.perf_counter()
        context = await browser.new_context(viewport=VIEWPORT, service_workers="block")
        context.set_default_timeout(PAGE_TIMEOUT * 1000)
        context.set_default_navigation_timeout(PAGE_TIMEOUT * 1000)
        try:
            page = await context.new_page()
            context.on("request", lambda r: visit.requests.append(r.url))
            context.on(
                "requestfailed",
                lambda r: (
                    visit.failed.append(f"{r.url} ({r.failure})")
                    if _is_local(r.url, port)
                    else None
                ),
            )
            context.on(
                "response",
                lambda r: (
                    visit.failed.append(f"{r.url} (HTTP {r.status})")
                    if r.status >= 400 and _is_local(r.url, port)
                    else None
                ),
            )
            page.on(
                "console",
                lambda m: (
                    visit.console.append(f"console.{m.type}: {m.text} @ {m.location}")
                    if m.type == "error"
                    else None
                ),
            )
            page.on(
                "pageerror", lambda e: visit.console.append(f"uncaught exception: {e}")
            )

            async def run():
                t = time.perf_counter()
                response = await page.goto(visit.url, wait_until="load")
                visit.status = response.status if response else None
                visit.phases["load"] = time.perf_counter() - t
                t = time.perf_counter()
                visit.report = await page.evaluate(
                    _REPORT_JS, {"notProse": NOT_PROSE, "frameWait": 3000}
                )
                visit.phases["check"] = time.perf_counter() - t
                t = time.perf_counter()
                shot = SHOTS / f"{page_name}.png"
                shot.parent.mkdir(parents=True, exist_ok=True)
                await page.evaluate("window.scrollTo(0, 0)")
                height = visit.report["height"] if FULL_SHOTS else VIEWPORT["height"]
                await _screenshot(context, page, shot, height)
                visit.screenshot = shot
                visit.phases["screenshot"] = time.perf_counter() - t
                t = time.perf_counter()
                visit.layout = await page.evaluate(_LAYOUT_JS)
                await page.evaluate(_axe_source())
                opened_in = await page.evaluate(
                    "[document.documentElement.dataset.theme,"
                    " document.documentElement.dataset.mode]"
                )
                visit.axe = {
                    "light": await page.evaluate(
                        _AXE_JS, {"mode": "light", "all": True}
                    ),
                    "dark": await page.evaluate(
                        _AXE_JS, {"mode": "dark", "all": False}
                    ),
                }
                await page.evaluate(  # back to the mode the page opened in
                    "([t, m]) => Object.assign(document.documentElement.dataset,"
                    " {theme: t, mode: m})",
                    opened_in,
                )
                visit.phases["axe"] = time.perf_counter() - t
                t = time.perf_counter()
                visit.toggle = await page.evaluate(_DESKTOP_TOGGLE_JS)
                visit.phases["toggle"] = time.perf_counter() - t
                t = time.perf_counter()
                try:
                    await _phone(page, visit, target)
                except Exception as exc:  # noqa: BLE001 - reported by the phone tests
                    visit.phone["error"] = f"{type(exc).__name__}: {exc}"
                visit.phases["phone"] = time.perf_counter() - t

            await asyncio.wait_for(run(), PAGE_TIMEOUT)
        except Exception as exc:  # noqa: BLE001 - reported by every test of this page
            visit.error = f"{type(exc).__name__}: {exc}"
        finally:
            await context.close()
        visit.seconds = time.perf_counter() - t0
    return visit


def _css_string(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


async def _phone(page, visit: Visit, target: str | None) -> None:
    """The same page in a phone-sized window (PHONE; the window is resized, the page
    not reloaded), then at 800 px: the layout, the page-contents and navigation
    dialogs, and last a chapter chosen in the navigation (which leaves the page)."""
    phone = visit.phone
    await page.set_viewport_size(PHONE)
    await page.evaluate("window.scrollTo(0, 0)")
    await page.wait_for_timeout(300)  # the resize handlers (wide equations)
    phone["layout"] = await page.evaluate(_PHONE_LAYOUT_JS)
    shot = SHOTS / "phone" / f"{visit.page}.png"
    shot.parent.mkdir(parents=True, exist_ok=True)
    await page.screenshot(path=str(shot))
    phone["screenshot"] = shot
    # the page's contents at 390 px: open, choose a section, land there
    phone["contents"] = contents = await page.evaluate(_OPEN_DIALOG_JS, "secondary")
    sections = [a for a in contents.get("links", []) if a["href"].startswith("#")]
    if contents.get("open") and sections:
        choice = sections[len(sections) // 2]
        dialog = "#pst-secondary-sidebar-modal"
        await page.locator(
            f"{dialog} a[href={_css_string(choice['href'])}]"
        ).first.click()
        await page.wait_for_timeout(300)
        contents["chosen"] = choice["href"]
        contents["hash"] = await page.evaluate("location.hash")
        contents["closed"] = not await page.evaluate(
            f"document.querySelector('{dialog}').open"
        )
    # at 800 px: both buttons open their dialog, Escape closes it (on a few pages:
    # the buttons and their script are the same on every page, and each resize of a
    # long page costs a layout of all of it)
    phone["800"] = {}
    if visit.page in TABLET_PAGES:
        await page.set_viewport_size({"width": 800, "height": PHONE["height"]})
    for which in ("primary", "secondary") if visit.page in TABLET_PAGES else ():
        opened = await page.evaluate(_OPEN_DIALOG_JS, which)
        if opened.get("open"):
            await page.keyboard.press("Escape")
            await page.wait_for_timeout(200)
            opened["closed"] = not await page.evaluate(
                f"document.getElementById('pst-{which}-sidebar-modal').open"
            )
        phone["800"][which] = opened
    # back at 390 px: open the navigation, choose the next chapter, land there
    if visit.page in TABLET_PAGES:
        await page.set_viewport_size(PHONE)
    phone["nav"] = nav = await page.evaluate(_OPEN_DIALOG_JS, "primary")
    wanted = f"/{target}.html" if target else None
    choice = next(
        (a for a in nav.get("links", []) if urlsplit(a["url"]).path == wanted), None
    )
    nav["target"] = target
    if nav.get("open") and choice is not None:
        dialog = "#pst-primary-sidebar-modal"
        link = page.locator(f"{dialog} a[href={_css_string(choice['href'])}]").first
        # landed: the chapter's address and its title (not the rest of its loading)
        async with page.expect_navigation(wait_until="commit"):
            await link.click()
        nav["landed"] = urlsplit(page.url).path
        heading = page.locator(".bd-article h1").first
        await heading.wait_for(state="attached")
        nav["title"] = await heading.text_content()


def _next_page(pages: list[str], page: str) -> str | None:
    """The page the phone test navigates to from ``page``: the next one (cyclic)."""
    others = [p for p in pages if p != page]
    if not others:
        return None
    later = pages[pages.index(page) + 1 :] if page in pages else []
    return (later or others)[0]


@functools.cache
def _axe_source() -> str:
    """axe-core's script, as the pinned axe-playwright-python package ships it."""
    from importlib.resources import files

    return (files("axe_playwright_python") / "axe.min.js").read_text(encoding="utf-8")


async def _visit_all(
    chromium: str, base: str, port: int, pages: list[str]
) -> dict[str, Visit]:
    from lab_session import ARGS as args  # the one list of Chromium's arguments
    from playwright.async_api import async_playwright

    assert HOST in args[0]  # the loopback address this test serves the book on
    async with async_playwright() as pw:
        browser = await pw.chromium.launch(
            executable_path=chromium, headless=True, args=args
        )
        try:
            semaphore = asyncio.Semaphore(CONCURRENCY)
            visits = await asyncio.gather(
                *(
                    _visit(browser, base, port, p, _next_page(pages, p), semaphore)
                    for p in pages
                )
            )
        finally:
            await browser.close()
    return {v.page: v for v in visits}


# --------------------------------------------------------------------- fixtures


class _Quiet(http.server.SimpleHTTPRequestHandler):
    """The built HTML, without a log line per request."""

    protocol_version = "HTTP/1.1"  # keep-alive: one connection serves a page's assets

    def do_GET(self):
        # Chromium asks every site for /favicon.ico by itself (not the page: Playwright
        # does not see that request). The book has none; answer "no content" rather than
        # a 404 that the browser would report as a console error of the page.
        if (
            urlsplit(self.path).path == "/favicon.ico"
            and not Path(self.translate_path(self.path)).is_file()
        ):
            self.send_response(204)
            self.end_headers()
            return
        super().do_GET()

    def log_message(self, format, *args):  # noqa: A002 - the base class's name
        pass


@pytest.fixture(scope="session")
def built() -> Path:
    if not (HTML / "index.html").is_file() or _index_docnames(HTML) is None:
        _unavailable(
            f"the book is not built ({HTML / 'index.html'} or searchindex.js "
            "missing; run `make book`)"
        )
    return HTML


@pytest.fixture(scope="session")
def chromium() -> str:
    candidates = [
        os.environ.get("CN_CHROMIUM"),
        "/usr/bin/chromium",
        shutil.which("chromium"),
        shutil.which("chromium-browser"),
    ]
    for path in candidates:
        if path and os.access(path, os.X_OK):
            return path
    _unavailable("Chromium not found (apt-get install chromium)")


@pytest.fixture(scope="session")
def playwright_available() -> None:
    try:
        import playwright.async_api  # noqa: F401
    except ImportError:
        _unavailable(
            "the playwright package is not installed (it is in environment.txt; "
            "`make venv`)"
        )


@pytest.fixture(scope="session")
def server(built):
    """The built HTML on http://127.0.0.1:<free port>, served from a background
    thread."""
    handler = functools.partial(_Quiet, directory=str(built))
    httpd = http.server.ThreadingHTTPServer((HOST, 0), handler)
    httpd.daemon_threads = True
    thread = threading.Thread(
        target=httpd.serve_forever, name="book-server", daemon=True
    )
    thread.start()
    try:
        yield f"http://{HOST}:{httpd.server_address[1]}", httpd.server_address[1]
    finally:
        httpd.shutdown()
        httpd.server_close()
        thread.join(timeout=10)


@pytest.fixture(scope="session")
def visits(built, chromium, playwright_available, server) -> dict[str, Visit]:
    """Every page opened in headless Chromium (CONCURRENCY at a time), with what it
    did."""
    base, port = server
    pages = [p for p in PAGES if (built / f"{p}.html").is_file()]
    if SHOTS.is_dir():
        shutil.rmtree(SHOTS)
    t0 = time.perf_counter()
    result = asyncio.run(_visit_all(chromium, base, port, pages))
    summary = {
        "seconds": round(time.perf_counter() - t0, 2),
        "pages": {
            v.page: {
                "seconds": round(v.seconds, 2),
                "phases": {k: round(x, 2) for k, x in v.phases.items()},
                "error": v.error,
                "formulas": v.report.get("mjx"),
                "images": len(v.report.get("images", [])),
                "animations": [p["frames"] for p in v.report.get("animations", [])],
                "links": len(v.report.get("links", [])),
                "requests": len(v.requests),
                "console_errors": len(v.console),
                "height_px": v.report.get("height"),
            }
            for v in result.values()
        },
    }
    SHOTS.mkdir(parents=True, exist_ok=True)
    (SHOTS / "report.json").write_text(json.dumps(summary, indent=1), encoding="utf-8")
    return result


def _visit_of(visits: dict[str, Visit], page: str) -> Visit:
    if page not in visits:
        pytest.fail(
            f"{page}.html was not built (listed in _toc.yml or the search index)"
        )
    visit = visits[page]
    assert visit.error is None, (
        f"{page}: the browser could not open or check the page: {visit.error}"
    )
    assert visit.status == 200, f"{page}: HTTP status {visit.status} for {visit.url}"
    return visit


# ------------------------------------------------------------------------ tests


def test_every_toc_entry_and_every_notebook_has_a_page(built):
    """A notebook missing from book/_toc.yml would silently be left out of the book."""
    toc = _toc_docnames(BOOK / "_toc.yml")
    index = _index_docnames(built) or []
    assert toc and toc[0] == "intro", (
        f"the root of _toc.yml should be the front page intro; got {toc[:1]}"
    )
    assert (built / "intro.html").is_file()
    front = _static(built / "index.html")
    if front.refresh:  # Jupyter Book writes index.html as a redirect to the root page
        assert "intro.html" in front.refresh, front.refresh
    unbuilt = [d for d in toc if not (built / f"{d}.html").is_file() or d not in index]
    assert not unbuilt, (
        "_toc.yml entries without a built page (stale build? run `make book`): "
        f"{unbuilt}"
    )
    stray = [d for d in index if d not in toc]
    assert not stray, f"built pages that _toc.yml does not list (stale build?): {stray}"
    missing = [
        nb.name
        for nb in sorted(NOTEBOOKS.glob("*.ipynb"))
        if f"notebooks/{nb.stem}" not in toc
    ]
    assert not missing, (
        f"notebooks without a page in the book (add them to book/_toc.yml): {missing}"
    )


@pytest.mark.parametrize("page", PAGES)
def test_built_html_loads_only_local_assets(built, page):
    path = built / f"{page}.html"
    if not path.is_file():
        pytest.fail(f"{page}.html was not built")
    html = _static(path)
    offsite = [(tag, url) for tag, url in html.assets if _offsite(url)]
    assert not offsite, f"{page} loads assets from the internet: {offsite}"
    mathjax = [s for s in html.scripts if "mathjax" in s.lower()]
    if html.math:  # Sphinx adds MathJax only to pages that contain math
        assert mathjax, f"{page} has math but no MathJax <script>"
    for src in mathjax:
        target = (path.parent / unquote(src.split("?")[0])).resolve()
        assert target.is_file(), (
            f"{page}: MathJax script {src} -> {target} does not exist"
        )
        assert target.as_posix().endswith(MATHJAX), (
            f"{page}: unexpected MathJax script {src}"
        )


@pytest.mark.parametrize("page", PAGES)
def test_math_is_typeset(built, visits, page):
    visit = _visit_of(visits, page)
    r = visit.report
    source = _static(built / f"{page}.html")
    if page == "intro":
        assert source.math >= 2, (
            "the front page should contain inline and display math (the notation)"
        )
    problems = []
    if source.math and not r["mathjax"]:
        problems.append(f"{source.math} formulas but MathJax did not start")
    if source.math and not any(
        urlsplit(u).path.endswith(MATHJAX) for u in visit.requests
    ):
        problems.append(f"MathJax was not loaded from the book's own {MATHJAX}")
    if "mathjaxError" in r:
        problems.append(f"MathJax failed: {r['mathjaxError']}")
    if r["mathUntypeset"]:
        problems.append(
            f"{len(r['mathUntypeset'])} of {r['math']} formulas not typeset: "
            f"{r['mathUntypeset'][:5]}"
        )
    if r["mjxErrors"]:
        problems.append(f"formulas that are TeX errors: {r['mjxErrors'][:5]}")
    if r["mjxUndefined"]:
        problems.append(
            "formulas with undefined TeX macros (shown in red): "
            f"{r['mjxUndefined'][:5]}"
        )
    prose = r["prose"]
    problems += [
        f"raw TeX {label} in the visible text: "
        f"...{prose[max(0, m.start() - 40) : m.end() + 40]!r}..."
        for label, pattern in RAW_TEX
        for m in pattern.finditer(prose)
    ][:10]
    if r["mjx"] < source.math:
        problems.append(f"{source.math} formulas in the HTML, only {r['mjx']} typeset")
    assert not problems, f"{page}: math not typeset:\n" + "\n".join(problems)


@pytest.mark.parametrize("page", PAGES)
def test_images_and_animations_load(built, visits, page):
    visit = _visit_of(visits, page)
    r = visit.report
    broken = [
        f"{i['src']!r} (alt {i['alt']!r})" for i in r["images"] if not i["width"] > 0
    ]
    assert not broken, f"{page}: images that did not load: {broken}"
    players = r["animations"]
    expected = _static(built / f"{page}.html").animations
    assert len(players) == expected, (
        f"{page}: {expected} animations in the HTML, {len(players)} in the page"
    )
    for p in players:
        name = f"{page}: animation {p['id']}"
        assert p["error"] is None, f"{name}: {p['error']}"
        assert p["frames"] > 0, f"{name} has no frames"
        assert p["embedded"] == p["frames"], (
            f"{name}: {p['frames'] - p['embedded']} of {p['frames']} frames are not "
            "embedded images"
        )
        assert not p["badFrames"], (
            f"{name}: frames that do not decode: {p['badFrames'][:10]}"
        )
        assert p["stepped"], f"{name}: the 'next frame' button did not show frame 1"
        assert p["played"], f"{name}: 'play' did not advance the animation"


@pytest.mark.parametrize("page", PAGES)
def test_internal_links_resolve(built, visits, page):
    visit = _visit_of(visits, page)
    base = urlsplit(visit.url)
    own_ids = set(visit.report["ids"])
    broken = []
    for link in visit.report["links"]:
        href, url = link["href"].strip(), link["url"]
        parts = urlsplit(url)
        if parts.scheme in ("mailto", "javascript", "tel", "data") or href in ("", "#"):
            continue
        if parts.scheme == "file":
            broken.append(f"{href!r}: a file:// link does not work on the web")
            continue
        if (parts.hostname, parts.port) != (base.hostname, base.port):
            continue  # an external link: not followed (a reader's click, not a request)
        target = built / unquote(parts.path).lstrip("/")
        if target.is_dir():
            target = target / "index.html"
        if not target.is_file():
            shown = (
                target.relative_to(built) if target.is_relative_to(built) else target
            )
            broken.append(f"{href!r}: {shown} does not exist")
            continue
        anchor = unquote(parts.fragment)
        if not anchor:
            continue
        ids = (
            own_ids
            if parts.path == base.path
            else (_static(target).ids if target.suffix == ".html" else set())
        )
        if anchor not in ids:
            broken.append(f"{href!r}: no id {anchor!r} in {target.relative_to(built)}")
    assert not broken, f"{page}: broken internal links:\n" + "\n".join(
        sorted(set(broken))[:20]
    )


@pytest.mark.parametrize("page", PAGES)
def test_no_request_leaves_the_machine(built, visits, page):
    visit = _visit_of(visits, page)
    port = urlsplit(visit.url).port
    offsite = sorted({u for u in visit.requests if not _is_local(u, port)})
    assert not offsite, f"{page}: requests that leave {HOST}: {offsite[:20]}"
    assert not visit.failed, (
        f"{page}: local requests that failed: {sorted(set(visit.failed))[:20]}"
    )


@pytest.mark.parametrize("page", PAGES)
def test_no_console_error(built, visits, page):
    visit = _visit_of(visits, page)
    assert not visit.console, f"{page}: console errors:\n" + "\n".join(
        visit.console[:20]
    )


@pytest.mark.parametrize("page", PAGES)
def test_screenshot_saved(built, visits, page):
    visit = _visit_of(visits, page)
    shot = visit.screenshot
    assert shot is not None and shot.is_file(), f"{page}: no screenshot"
    with shot.open("rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", f"{shot} is not a PNG"
    width, height = (
        int.from_bytes(head[16:20], "big"),
        int.from_bytes(head[20:24], "big"),
    )
    assert width >= VIEWPORT["width"] and height >= min(
        VIEWPORT["height"], visit.report["height"]
    ), (
        f"{shot} is {width}x{height}, the page "
        f"{VIEWPORT['width']}x{visit.report['height']}"
    )


# ------------------------------------------------- screens and readers (issue 17)

_WORD = re.compile(r"[^\W\d_]{2,}")
_IMAGE_FILE = re.compile(r"[\w.-]+\.(png|jpe?g|svg|gif|webp)\b", re.IGNORECASE)


def _is_sentence(text: str | None) -> bool:
    """Alt text that says something: four or more words, a full stop (or ! ?) at
    the end, and no image file name (a path is what myst-nb writes by default)."""
    return (
        isinstance(text, str)
        and len(_WORD.findall(text)) >= 4
        and text.rstrip().endswith((".", "!", "?"))
        and not _IMAGE_FILE.search(text)
    )


@pytest.mark.parametrize("page", PAGES)
def test_code_fits_at_1280_px(built, visits, page):
    """No code block needs sideways scrolling in a 1280 px window (88 columns fit)."""
    layout = _visit_of(visits, page).layout
    if layout.get("columns88") is not None:
        assert layout["columns88"] <= layout["codeWidth"], (
            f"{page}: 88 columns of code take {layout['columns88']:.0f} px, the code "
            f"blocks offer {layout['codeWidth']:.0f} px (font {layout['codeFont']})"
        )
    wide = layout["code"]
    assert not wide, (
        f"{page}: {len(wide)} of {layout['codeBlocks']} code blocks scroll sideways at "
        f"{VIEWPORT['width']} px (longest line, first line):\n"
        + "\n".join(f"  {w['longest']} columns: {w['first']!r}" for w in wide[:10])
    )


@pytest.mark.parametrize("page", PAGES)
def test_every_image_has_alt_text_and_a_caption(built, visits, page):
    """Every image of the article (figures and animation players) has alt text that
    is a sentence, not a file path, and sits in a figure with a caption."""
    images = _visit_of(visits, page).layout["images"]
    no_alt = [i for i in images if not _is_sentence(i["alt"])]
    assert not no_alt, (
        f"{page}: {len(no_alt)} of {len(images)} images without alt text that is a "
        "sentence (set mystnb.image.alt on the figure cell; to_html(alt=...) for "
        "an animation):\n"
        + "\n".join(f"  {i['src']!r}: alt {i['alt']!r}" for i in no_alt[:10])
    )
    uncaptioned = [i for i in images if not i["caption"]]
    assert not uncaptioned, (
        f"{page}: {len(uncaptioned)} of {len(images)} images not in a captioned "
        "figure (set mystnb.figure.caption on the figure cell):\n"
        + "\n".join(f"  {i['src']!r}" for i in uncaptioned[:10])
    )


SERIOUS = ("critical", "serious")


@pytest.mark.parametrize("page", PAGES)
def test_axe_finds_no_serious_violation(built, visits, page):
    """axe-core (the version axe-playwright-python bundles): no critical or serious
    violation, with every rule axe runs by default in the light colour mode, and its
    colour rules in the dark mode too."""
    axe = _visit_of(visits, page).axe
    assert set(axe) == {"light", "dark"}, f"{page}: axe-core did not run: {axe}"
    assert all(r["checked"] > 0 for r in axe.values()), f"{page}: no text checked"
    serious = [
        (mode, v)
        for mode, r in axe.items()
        for v in r["violations"]
        if v["impact"] in SERIOUS
    ]
    assert not serious, f"{page}: axe-core {axe['light']['version']} finds:\n" + (
        "\n".join(
            f"  {v['impact']} {v['id']} ({mode} mode): {v['help']}; "
            f"{len(v['nodes'])} element(s), e.g. {v['nodes'][0][:200]}"
            for mode, v in serious
        )
    )


@pytest.mark.parametrize("page", PAGES)
def test_desktop_toggle_collapses_the_navigation(built, visits, page):
    t = _visit_of(visits, page).toggle
    assert t.get("button") and t.get("before"), (
        f"{page}: no visible navigation toggle, or no navigation shown at "
        f"{VIEWPORT['width']} px: {t}"
    )
    assert t["collapsed"] and t["wider"], f"{page}: the toggle did not collapse it: {t}"
    assert t["expandedAfterCollapse"] == "false", t
    assert t["restored"] and t["expandedAfterRestore"] == "true", (
        f"{page}: a second click did not bring the navigation back: {t}"
    )


def _phone_of(visits, page) -> dict:
    phone = _visit_of(visits, page).phone
    assert not phone.get("error"), (
        f"{page}: the phone-width visit failed: {phone['error']}"
    )
    return phone


@pytest.mark.parametrize("page", PAGES)
def test_phone_navigation_opens_and_navigates(built, visits, page):
    """At 390 px the navigation button opens the book's contents; choosing the next
    chapter there opens it. The page-contents button opens the page's sections, and
    choosing one scrolls there and closes the list. At 800 px both buttons open
    their list, and Escape closes it."""
    phone = _phone_of(visits, page)
    nav = phone["nav"]
    assert nav.get("button"), f"{page}: no visible navigation button at 390 px"
    assert nav["open"] and nav["expanded"] == "true", f"{page}: ☰ did not open: {nav}"
    assert len(nav["links"]) >= 10, f"{page}: the navigation lists {len(nav['links'])}"
    if nav["target"] is not None:
        assert nav.get("landed") == f"/{nav['target']}.html", (
            f"{page}: choosing {nav['target']} in the navigation did not open it: {nav}"
        )
        assert nav["title"].strip(), f"{page}: the chapter opened without a title"
    contents = phone["contents"]
    if contents.get("button"):
        assert contents["open"] and contents["links"], f"{page}: contents: {contents}"
        assert contents["hash"] == contents["chosen"] and contents["closed"], (
            f"{page}: choosing a section did not go there and close the list: "
            f"{contents}"
        )
    assert bool(phone["800"]) == (page in TABLET_PAGES), phone["800"]
    for which, opened in phone["800"].items():
        if which == "secondary" and not opened.get("button"):
            continue  # a page without sections has no page-contents button
        assert opened.get("button") and opened["open"] and opened["links"], (
            f"{page}: at 800 px the {which} button did not open its list: {opened}"
        )
        assert opened["closed"], f"{page}: at 800 px Escape did not close it"


@pytest.mark.parametrize("page", PAGES)
def test_phone_page_does_not_scroll_sideways(built, visits, page):
    """At 390 px nothing makes the page wider than the window; an equation wider
    than the column scrolls in its own box, which shows the hint and takes focus."""
    layout = _phone_of(visits, page)["layout"]
    assert layout["pageWidth"] <= layout["viewport"] + 1, (
        f"{page}: at 390 px the page is {layout['pageWidth']} px wide; sticking out: "
        f"{layout['overflowing']}"
    )
    assert not layout["unmarked"], (
        f"{page}: wide equations without the scroll hint: {layout['unmarked'][:5]}"
    )


def test_search_excerpts_show_no_tex(built, chromium, playwright_available, server):
    """The search page's excerpts are cut from the pages' HTML, where formulas are
    TeX; the book's script turns them into text."""
    base, _ = server

    async def search() -> list[str]:
        from playwright.async_api import async_playwright

        async with async_playwright() as pw:
            browser = await pw.chromium.launch(
                executable_path=chromium,
                headless=True,
                args=["--proxy-server=http://127.0.0.1:9"],
            )
            try:
                page = await browser.new_page()
                await page.goto(f"{base}/search.html?q=Lyapunov", wait_until="load")
                await page.wait_for_function(
                    "document.querySelectorAll('#search-results li p.context').length"
                    " >= 3 && document.querySelector('#search-results').textContent"
                    ".includes('Search finished')",
                    timeout=60000,
                )
                await page.wait_for_timeout(500)  # the last excerpts
                return await page.eval_on_selector_all(
                    "#search-results li p.context", "ps => ps.map(p => p.textContent)"
                )
            finally:
                await browser.close()

    excerpts = asyncio.run(search())
    assert excerpts
    tex = [e for e in excerpts if re.search(r"\\[()\[\]]|\\[A-Za-z]{2,}|\$", e)]
    assert not tex, f"{len(tex)} of {len(excerpts)} excerpts show TeX: {tex[:3]}"
