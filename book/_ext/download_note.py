"""A note under the title of every notebook page: how to run the downloaded notebook.

A downloaded ``.ipynb`` imports ``helpers``, the book's package. The note is a
``<details>`` element placed right after the chapter's title: closed, it is one line
("Run this notebook on your machine"), so that on a phone the title and the opening
text stay on the first screen; open, it gives the one command that installs
``helpers`` with JupyterLab, from the folder of a clone or an unpacked archive of the
repository. That command (``INSTALL``) is the one the README gives and the one
``tests/test_install.py`` runs in a fresh virtual environment.
"""

import re
from html import escape

# Run in the repository's folder (a clone, or the unpacked archive). The repository
# has no public address, so no command of the form pip install git+<URL> is given.
INSTALL = 'python3 -m pip install ".[lab]"'

NOTE = (
    '<details class="cn-download-note">'
    "<summary>Run this notebook on your machine</summary>"
    "<p>The download button at the top of the page gives this notebook as "
    "<code>.ipynb</code>. It imports the book's package <code>helpers</code>: in the "
    "folder of a clone or an unpacked archive of the book's repository, one command "
    "installs it with JupyterLab:</p>"
    f"<pre>{escape(INSTALL)}</pre>"
    "<p>Then open the notebook with <code>jupyter lab</code>.</p></details>"
)

# The chapter's title: the first <h1> of the page body (with its "#" link).
_TITLE = re.compile(r"<h1\b.*?</h1>", re.DOTALL)


def with_note(body: str) -> str:
    """``body`` with the note after its first ``<h1>`` (before everything if none)."""
    m = _TITLE.search(body)
    if m is None:
        return NOTE + body
    return body[: m.end()] + NOTE + body[m.end() :]


def _add_note(app, pagename, templatename, context, doctree):
    if pagename.startswith("notebooks/") and "body" in context:
        context["body"] = with_note(context["body"])


def setup(app):
    app.connect("html-page-context", _add_note)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
