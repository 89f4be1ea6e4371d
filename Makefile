# Control Notebooks: the two commands a reader needs are `make book` and `make test`.
# Both create .venv/ from environment.txt on first use (and again when it changes).

PYTHON ?= $(shell command -v python3.11 2>/dev/null || command -v python3)
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
PIP    := $(BIN)/python -m pip --disable-pip-version-check
# Figures in the book come from the inline backend; tests draw off-screen.
# CN_STRICT_CLAIMS=1: a false claim of the text fails the run (helpers.claims); `make lab`
# leaves it unset, so a reader's edit shows a note instead and the notebook goes on.
# One BLAS/OpenMP thread per process: the runs below put two or three processes on the
# two cores, and the book's matrices are small (threads only fight over the cores).
THREADS  := OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
BOOK_ENV := MPLBACKEND=module://matplotlib_inline.backend_inline PYDEVD_DISABLE_FILE_VALIDATION=1 CN_STRICT_CLAIMS=1 $(THREADS)
TEST_ENV := MPLBACKEND=Agg PYDEVD_DISABLE_FILE_VALIDATION=1 CN_STRICT_CLAIMS=1 $(THREADS)
# Notebooks run at once (kernels in parallel); the machine has 2 cores.
JOBS ?= 2

# The book is built from executed copies of the notebooks (book/notebooks -> _build/executed).
# A copy is remade when it is missing or older than its notebook, helpers/ or the environment;
# `make test-notebooks` writes them as a side effect of nbval, so `make test` runs each notebook once.
NOTEBOOKS    := $(sort $(wildcard notebooks/[0-9][0-9]-*.ipynb))
EXECUTED_DIR := book/_build/executed
EXECUTED     := $(NOTEBOOKS:notebooks/%=$(EXECUTED_DIR)/%)
RUNNER       := book/_ext/executed_notebooks.py
HELPERS      := $(wildcard helpers/*.py helpers/*/*.py)

.PHONY: all book executed pdf lint test test-unit test-notebooks test-edits test-lmi-property test-browser test-lab test-pdf test-install test-print print-check book-and-browser unit-and-lab bench lab clean venv

all: test

venv: $(STAMP)

$(STAMP): environment.txt pyproject.toml
	@test -n "$(PYTHON)" || { echo "Python 3.11 not found (set PYTHON=...)"; exit 1; }
	@$(PYTHON) -c 'import sys; sys.exit(0 if sys.version_info[:2] >= (3, 11) else "Python >= 3.11 needed, found " + sys.version)'
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(PIP) install --quiet -r environment.txt
	$(PIP) install --quiet --no-deps --no-build-isolation -e .
	touch $@

# Executes the notebooks that changed (all of them on a fresh clone), then renders the HTML book.
book: $(STAMP)
	$(MAKE) --no-print-directory -j$(JOBS) executed
	$(BIN)/jupyter-book build --all --warningiserror --keep-going book
	@echo
	@echo "The book is at file://$(CURDIR)/book/_build/html/index.html"

# Every notebook under nbval (two at a time; the book re-uses these runs), then two streams
# side by side on the two cores: [render the book, open every page in headless Chromium,
# the PDF (printed again only if a source changed) and its test] and [the unit tests, then
# JupyterLab's Run All]. Two streams, not four jobs: with more
# processes than cores the browser parts slowed down more than the rest gained (warm run
# 6 min 40 s with four jobs at once, measured in the README). A failing part does not stop
# the other parts; each part's output is printed in one piece when it ends.
test: lint test-notebooks
	$(MAKE) --no-print-directory -j2 --output-sync=target book-and-browser unit-and-lab

book-and-browser: $(STAMP)
	$(MAKE) --no-print-directory book
	$(MAKE) --no-print-directory test-browser
	$(MAKE) --no-print-directory print-check

unit-and-lab: $(STAMP)
	@status=0; $(MAKE) --no-print-directory test-unit || status=$$?; \
	  $(MAKE) --no-print-directory test-lab || status=$$?; exit $$status

executed: $(EXECUTED)

$(EXECUTED_DIR)/%.ipynb: notebooks/%.ipynb $(HELPERS) $(RUNNER) $(STAMP)
	@$(BOOK_ENV) $(BIN)/python $(RUNNER) $< $@

test-unit: $(STAMP)
	$(TEST_ENV) $(BIN)/python -m pytest -m "not browser and not edits and not lmi_property and not install" --doctest-modules -n $(JOBS) tests helpers

# nbval runs every cell (a cell that raises fails); the plugin keeps the outputs for the book.
# Last chapter first: the later notebooks are the longer ones, so the two workers end together.
test-notebooks: $(STAMP)
	$(BOOK_ENV) CN_EXECUTED_DIR=$(EXECUTED_DIR) PYTHONPATH=book/_ext \
	  $(BIN)/python -m pytest -p executed_notebooks --nbval-lax -n $(JOBS) --dist loadfile \
	  $(shell printf '%s\n' $(NOTEBOOKS) | sort -r)

# One formatter and linter for everything, notebooks included (configuration: pyproject.toml).
lint: $(STAMP)
	$(BIN)/ruff format --check --quiet .
	$(BIN)/ruff check --quiet .

# Every chapter with each student edit of tests/edits/ (interactive run to the end, strict
# run fails on the claim it falsifies): two runs of a chapter per edit, several minutes.
test-edits: $(STAMP)
	$(TEST_ENV) $(BIN)/python -m pytest -m edits -n $(JOBS) -p no:cacheprovider tests/test_student_edits.py

# The LMI property test over random plants in random units (issue 16; minutes on 2 cores).
test-lmi-property: $(STAMP)
	$(TEST_ENV) $(BIN)/python -m pytest -m lmi_property -n $(JOBS) -p no:cacheprovider tests/test_lmi_property.py

# The built book in headless Chromium (every page, the explorers); `make test-lab` is the
# JupyterLab part (Run All of one notebook per part, and a student's edit).
test-browser: $(STAMP)
	$(THREADS) $(BIN)/python -m pytest -p no:cacheprovider -m "browser and not pdf" \
	  --ignore=tests/test_lab_browser.py tests

test-lab: $(STAMP)
	$(THREADS) $(BIN)/python -m pytest -p no:cacheprovider tests/test_lab_browser.py

# The whole book as one PDF (book/_ext/pdf_book.py): the single-page HTML build, printed
# by headless Chromium. Its own build directory, so it can run beside `make book`.
# Remade when a source changed: the notebooks, helpers/, the book's pages and extensions,
# the environment. (Not on the executed copies' dates: nbval rewrites them on every
# `make test`, from the same sources, and printing 535 pages takes Chromium about 100 s.)
PDF_DIR      := book/_build/pdf
PDF          := $(PDF_DIR)/control-notebooks.pdf
BOOK_SOURCES := $(NOTEBOOKS) $(HELPERS) $(RUNNER) \
  $(wildcard book/*.md book/*.yml book/*.bib book/_static/* book/_ext/*.py)
pdf: $(PDF)

$(PDF): $(BOOK_SOURCES) $(STAMP)
	$(MAKE) --no-print-directory -j$(JOBS) executed
	$(BIN)/jupyter-book build --builder singlehtml --warningiserror --keep-going \
	  --path-output $(PDF_DIR) book
	$(BIN)/python book/_ext/pdf_book.py $(PDF_DIR)/_build/singlehtml $@

# The PDF, made if a source changed, and its test; `make test` runs this when Chromium
# is there (as for the browser tests; without it, a note, or a failure under
# CN_REQUIRE_BROWSER=1).
print-check: $(STAMP)
	@if command -v chromium >/dev/null 2>&1 || test -x "$$CN_CHROMIUM"; then \
	  $(MAKE) --no-print-directory pdf && $(MAKE) --no-print-directory test-pdf; \
	elif [ "$$CN_REQUIRE_BROWSER" = 1 ]; then \
	  echo "print-check: Chromium not found, the PDF cannot be built (CN_REQUIRE_BROWSER=1)"; \
	  exit 1; \
	else \
	  echo "print-check: Chromium not found, the PDF is neither built nor checked"; \
	fi

# A downloaded notebook runs after the one documented install, in a fresh venv.
test-install: $(STAMP)
	$(TEST_ENV) $(BIN)/python -m pytest -p no:cacheprovider -m install tests/test_install.py

test-pdf: $(STAMP)
	$(BIN)/python -m pytest -p no:cacheprovider -m pdf tests

# What a reader of the print and of a downloaded notebook gets: the PDF built (if a source
# changed) and checked, and the documented install in a fresh venv. The install (pip,
# mostly waiting on files) runs beside the PDF build (Chromium, one core); then the PDF
# test. `make test` checks the PDF too; `.ci/run` runs `make test-install` after it.
test-print: $(STAMP)
	$(MAKE) --no-print-directory -j2 --output-sync=target pdf test-install
	$(MAKE) --no-print-directory test-pdf

# Benchmarks (not part of `make test`: timings are noisy). One table; BENCH_ARGS=--quick
# for a short run, --no-clone to skip the fresh-clone timings of make test/book/set-up,
# "--only lab" (or integrators, lmi, book; comma-separated) for some parts only.
bench: $(STAMP)
	$(BIN)/python bench/run.py $(BENCH_ARGS)

lab: $(STAMP)
	$(BIN)/jupyter lab --notebook-dir=notebooks

clean:
	rm -rf book/_build .pytest_cache
	find . -path ./$(VENV) -prune -o -name __pycache__ -type d -prune -exec rm -rf {} +
