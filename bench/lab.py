"""JupyterLab Run All times (issue "Change it and see"): the notebooks of
``tests/test_lab_browser.py`` (one per part), opened in the Lab UI in headless
Chromium and run with Run ▸ Run All Cells, then chapter 4 with its first
falsifying student edit (see ``tests/lab_session.py``)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from bench._report import Row  # noqa: E402


def run() -> tuple[list[Row], list[str]]:
    from lab_session import ARGS, chromium_path, edit_parameters, lab_server, run_all
    from test_lab_browser import EDITED, NOTEBOOKS

    chromium = chromium_path()
    if chromium is None:
        return [Row("lab", "JupyterLab Run All", "skipped (no Chromium)")], []
    from playwright.sync_api import sync_playwright

    edit = next(
        e
        for e in json.loads(
            (ROOT / "tests" / "edits" / (Path(EDITED).stem + ".json")).read_text()
        )
        if e["falsifies"]
    )
    rows, lines = [], ["| notebook | Run All (s) | cells | images | claim notes |"]
    lines.append("|---|---:|---:|---:|---:|")
    with lab_server(NOTEBOOKS) as (base, token, _tmp), sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=chromium, headless=True, args=ARGS)
        page = browser.new_page(viewport={"width": 1280, "height": 900})
        runs = [run_all(page, base, token, name) for name in NOTEBOOKS]
        run_all(page, base, token, EDITED)
        edit_parameters(page, edit["find"], edit["replace"])
        edited = run_all(page, base, token, EDITED, reopen=False)
        browser.close()
    for r in runs + [edited]:
        name = r.notebook + (" (edited)" if r is edited else "")
        ok = not r.errors and r.last_cell_ran
        rows.append(
            Row(
                "lab",
                f"JupyterLab Run All, {name}",
                f"{r.seconds:.1f} s",
                met=ok or None,
            )
        )
        lines.append(
            f"| {name} | {r.seconds:.1f} | {r.executed}/{r.cells} | {r.images} | "
            f"{r.notes} |"
        )
    return rows, ["JupyterLab Run All, in headless Chromium:\n\n" + "\n".join(lines)]
