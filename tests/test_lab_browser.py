"""JupyterLab, as a student uses it: Run All works, and an edit that breaks a claim
shows the claim's note while the run still reaches the last cell.

JupyterLab is started from ``.venv`` on a temporary copy of the notebooks below (one
per part of the book) with the environment of ``make lab`` (``CN_STRICT_CLAIMS``
unset), and driven in headless Chromium (see :mod:`lab_session`). For each notebook:
Run All, wait for the kernel to go idle with every cell run, and require no error
output and the notebook's figures drawn. Then, in ``EDITED``, apply the first
falsifying edit of its ``tests/edits`` list to the cell tagged ``parameters``,
restart, Run All again, and require a claim note, no error, and the last cell run.

The Run All times are written to ``book/_build/lab-times.json`` (``make bench``
reports them). Skipped when Chromium or Playwright is missing, unless
CN_REQUIRE_BROWSER=1 (``.ci/run``), which makes it fail instead.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
from lab_session import ARGS, chromium_path, edit_parameters, lab_server, run_all

pytestmark = pytest.mark.browser

ROOT = Path(__file__).resolve().parents[1]
REQUIRE = os.environ.get("CN_REQUIRE_BROWSER") == "1"
# One notebook per part of the book (book/_toc.yml), the quickest of each part.
NOTEBOOKS = [
    "04-non-uniqueness.ipynb",
    "07-lotka-volterra-control.ipynb",
    "09-rov-depth-pitch.ipynb",
    "10-phantom-arm-model.ipynb",
    "12-quadcopter-model.ipynb",
    "19-conclusions.ipynb",
]
EDITED = "04-non-uniqueness.ipynb"
TIMES = ROOT / "book" / "_build" / "lab-times.json"


def _figure_cells(name: str) -> int:
    nb = json.loads((ROOT / "notebooks" / name).read_text(encoding="utf-8"))
    return sum(
        1
        for c in nb["cells"]
        if c["cell_type"] == "code"
        and "figure" in c.get("metadata", {}).get("mystnb", {})
    )


def test_run_all_and_a_student_edit_in_jupyterlab() -> None:
    chromium = chromium_path()
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        chromium = None
    if chromium is None:
        msg = "Chromium or Playwright not available"
        if REQUIRE:
            pytest.fail(msg)
        pytest.skip(msg)
    edits = json.loads(
        (ROOT / "tests" / "edits" / (Path(EDITED).stem + ".json")).read_text("utf-8")
    )
    edit = next(e for e in edits if e["falsifies"])
    problems, times = [], {}
    with lab_server(NOTEBOOKS) as (base, token, _tmp), sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=chromium, headless=True, args=ARGS)
        page = browser.new_page(viewport={"width": 1280, "height": 900})
        offsite = []
        page.on(
            "request",
            lambda r: (
                offsite.append(r.url)
                if not r.url.startswith(
                    ("http://127.0.0.1", "data:", "blob:", "ws://127")
                )
                else None
            ),
        )
        for name in NOTEBOOKS:
            r = run_all(page, base, token, name)
            times[name] = round(r.seconds, 1)
            if r.errors:
                problems.append(f"{name}: error outputs {r.errors}")
            if r.executed != r.cells or not r.last_cell_ran:
                problems.append(f"{name}: {r.executed} of {r.cells} cells ran")
            if r.images < _figure_cells(name):
                problems.append(
                    f"{name}: {r.images} images, {_figure_cells(name)} figures"
                )
            if r.notes:
                problems.append(
                    f"{name}: {r.notes} claim notes in the unedited notebook"
                )
        run = run_all(page, base, token, EDITED)  # re-open the edited one
        edit_parameters(page, edit["find"], edit["replace"])
        r = run_all(page, base, token, EDITED, reopen=False)
        times[f"{EDITED} edited"] = round(r.seconds, 1)
        if r.errors:
            problems.append(f"edited {EDITED}: error outputs {r.errors}")
        if not r.notes:
            problems.append(f"edited {EDITED} ({edit['what']}): no claim note shown")
        if not r.last_cell_ran or r.executed != r.cells:
            problems.append(f"edited {EDITED}: stopped before the last cell")
        if offsite:
            problems.append(f"requests left the machine: {offsite[:5]}")
        browser.close()
    del run
    TIMES.parent.mkdir(parents=True, exist_ok=True)
    TIMES.write_text(json.dumps(times, indent=1), encoding="utf-8")
    assert not problems, "\n".join(problems)
