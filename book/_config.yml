# Jupyter Book 1.x configuration of "Control Notebooks".
# Built by `make book` (= jupyter-book build --warningiserror --keep-going book):
# any Sphinx warning, a missing citation key or a cell that raises fails the build.
# The book must build and be read fully OFFLINE: nothing below may load from a CDN.

title: Control Notebooks
# Licence and authorship (LICENSE, LICENSE-text, CITATION.cff): on every page's footer.
author: Control Notebooks contributors
copyright: "2026 Control Notebooks contributors"
logo: ""

# The notebooks live in ../notebooks (outside this source dir), committed without
# outputs, so that `make lab` and nbval see them at the top of the repository. The
# book shows EXECUTED copies of them: book/notebooks is a committed relative symlink
# to _build/executed/, which `make book` fills (book/_ext/executed_notebooks.py runs
# each notebook whose copy is missing or older than the notebook, helpers/ or the
# environment; `make test` has nbval write the copies as it runs every cell, so each
# notebook runs once). Sphinx walks the symlink (followlinks=True) and the pages come
# out as _build/html/notebooks/<name>.html. (Sphinx only accepts documents inside its
# source dir: a `file: ../notebooks/...` entry in _toc.yml fails.) Build the book
# with `make book`: a bare `jupyter-book build book` finds no executed notebooks.
# Only the files listed in _toc.yml are built (no stray drafts, no
# "document isn't included in any toctree" warnings).
only_build_toc_files: true
exclude_patterns: [_build, Thumbs.db, .DS_Store, "**.ipynb_checkpoints", "**/__pycache__"]

execute:
  # Not here: the notebooks are executed before Sphinx starts (see above), and a cell
  # that raises stops `make book` / `make test` with its traceback, so a page never
  # shows an error. Sphinx renders the stored outputs.
  execute_notebooks: "off"
  stderr_output: show

parse:
  myst_enable_extensions:
    - amsmath
    - colon_fence
    - dollarmath
    - deflist
    - substitution
  myst_dmath_double_inline: true

bibtex_bibfiles:
  - references.bib

html:
  use_edit_page_button: false
  use_repository_button: false
  use_issues_button: false
  use_multitoc_numbering: true
  home_page_in_navbar: true
  extra_footer: >-
    <p class="cn-licence">Text and figures: <a href="https://creativecommons.org/licenses/by/4.0/">CC BY 4.0</a>.
    Code: MIT License. Cite with CITATION.cff. Print: <code>make pdf</code>.</p>
  analytics:
    google_analytics_id: ""
    plausible_analytics_domain: ""
  comments:
    hypothesis: false
    utterances: false

# No Binder / JupyterHub / Colab / Deepnote / Thebe: they all need the internet.
# The page's download button (.ipynb / .md) stays on (it is a local file).
launch_buttons:
  notebook_interface: jupyterlab
  binderhub_url: ""
  jupyterhub_url: ""
  colab_url: ""
  deepnote_url: ""
  thebe: false

latex:
  latex_engine: xelatex

sphinx:
  # book/_ext/html_fixes.py: no duplicated inline scripts (a Sphinx 7 bug that makes
  # the browser log errors) and the local MathJax on every page.
  # book/_ext/figures.py: a cell with a figure caption (mystnb.figure) must show
  # exactly one image or animation, with alt text that is a sentence.
  # book/_ext/screen.py: accessibility fixes to the theme's HTML (axe-core); with
  # book/_static/cn-screen.{css,js}: phone navigation, code that fits, wide
  # equations, search excerpts (see those files).
  local_extensions:
    html_fixes: _ext
    figures: _ext
    screen: _ext
    # a note next to each notebook's download button: how to run it outside the book
    download_note: _ext
  extra_extensions:
    # Copies MathJax 3.2.2 into _build/html/_static/mathjax (at build-finished)
    # and points mathjax_path at it, instead of the default CDN copy.
    - sphinx-mathjax-offline
  config:
    # Markdown printed by a cell (IPython.display.Markdown) is parsed as MyST, so its
    # tables render as tables (commonmark, the default, has none).
    nb_render_markdown_format: myst
    # The theme logs "invalid theme mode" on a first visit unless a default is set.
    html_context:
      default_mode: auto
    # The extension already sets this; it is repeated here so that the choice is
    # visible and survives any later config merge. Relative to _static/.
    # tests/test_book_browser.py checks that every page loads this local copy.
    mathjax_path: mathjax/tex-chtml.js
    # myst-nb would add require.js and the ipywidgets manager from CDNs to any
    # page with widget output; the book has no widgets, so never add them.
    nb_ipywidgets_js: {}
    # {cite}`key` renders as [Author, year]; a missing key is a warning, hence an error.
    bibtex_reference_style: author_year
    bibtex_default_style: plain
