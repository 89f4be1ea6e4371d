"""Two fixes to the HTML pages of the book, found by tests/test_book_browser.py.

1. Sphinx 7 writes an inline <script> that an extension adds after the builder
   started (sphinx-thebe's `const THEBE_JS_URL = ...`, sphinx-togglebutton's
   selector) twice into every page, so the browser reports "Identifier
   'THEBE_JS_URL' has already been declared". Fixed upstream in Sphinx 8.2
   (sphinx-doc/sphinx#13402), which Jupyter Book 1 cannot use (sphinx~=7.0);
   here the duplicates are dropped from each page's script list.
2. Sphinx adds MathJax only to pages whose body contains math, but the navigation
   sidebar shows every page title, some of which contain math: on a page without
   math (the references) those titles stayed raw TeX. The "always" asset policy
   loads the (local, offline) MathJax on every page.
"""


def _drop_duplicate_scripts(app, pagename, templatename, context, doctree):
    files = context.get("script_files")
    if not files:
        return
    seen, unique = set(), []
    for js in files:
        key = (
            getattr(js, "filename", js) or "",
            getattr(js, "priority", None),
            tuple(sorted(getattr(js, "attributes", {}).items())),
        )
        if key not in seen:
            seen.add(key)
            unique.append(js)
    files[:] = unique


def setup(app):
    app.set_html_assets_policy("always")
    app.connect("html-page-context", _drop_duplicate_scripts, priority=999)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
