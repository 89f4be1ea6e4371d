"""A note at the top of every notebook page, under its download button: how to run it.

A downloaded ``.ipynb`` imports ``helpers``, the book's package; the note gives the one
command that installs it (with JupyterLab) outside the repository, the command that
``tests/test_install.py`` runs in a fresh virtual environment.
"""

from html import escape

# Two lines (a shell continuation), so the command fits the note's box on any screen.
INSTALL = (
    "python3 -m pip install \\\n"
    '    "control-notebooks-helpers[lab] @ git+<URL of this repository>"'
)
LOCAL = 'python3 -m pip install "./control-notebooks[lab]"'

NOTE = (
    '<div class="admonition note cn-download-note">'
    '<p class="admonition-title">Run this notebook on your machine</p>'
    "<p>The download button at the top of the page gives this notebook as "
    "<code>.ipynb</code>. It needs the book's package <code>helpers</code>; one "
    "command installs it with JupyterLab:</p>"
    f"<pre>{escape(INSTALL)}</pre>"
    f"<p>or, from a clone of the repository: <code>{escape(LOCAL)}</code>. "
    "Then open the notebook with <code>jupyter lab</code>.</p></div>"
)


def _add_note(app, pagename, templatename, context, doctree):
    if pagename.startswith("notebooks/") and "body" in context:
        context["body"] = NOTE + context["body"]


def setup(app):
    app.connect("html-page-context", _add_note)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
