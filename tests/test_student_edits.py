"""Every chapter survives the student edits of tests/edits/ (``make test-edits``).

Each edit runs twice in a fresh kernel (see :mod:`student_edits`): interactively,
where it must reach the last cell with no exception and every figure drawn (and, if
it falsifies a claim, show the claim's note); and strictly, where a falsifying edit
must fail on :class:`helpers.claims.ClaimFailed`. That is two runs of a chapter per
edit, so this suite is not part of ``make test`` (it takes several minutes);
``make test-edits`` runs it, and ``make test`` runs the edits named in
``IN_MAKE_TEST``, one per part of the book.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
from student_edits import Edit, run_edit

ROOT = Path(__file__).resolve().parents[1]
CASES = [
    pytest.param(nb, Edit(**e), id=f"{nb.stem[:2]}-{k}")
    for nb in sorted((ROOT / "notebooks").glob("[0-9][0-9]-*.ipynb"))
    if (ROOT / "tests" / "edits" / f"{nb.stem}.json").exists()
    for k, e in enumerate(
        json.loads((ROOT / "tests" / "edits" / f"{nb.stem}.json").read_text("utf-8"))
    )
]

pytestmark = pytest.mark.edits


@pytest.mark.parametrize(("notebook", "edit"), CASES)
def test_edit(notebook: Path, edit: Edit) -> None:
    if os.environ.get("CN_EDITS") and not any(
        f"{notebook.stem[:2]}-" in s for s in os.environ["CN_EDITS"].split(",")
    ):
        pytest.skip("not selected by CN_EDITS")
    r = run_edit(notebook, edit)
    assert r.interactive_error is None, (
        f"{notebook.name} with {edit.what!r} raised in an interactive kernel:\n"
        f"{r.interactive_error}"
    )
    assert r.figures >= r.figures_unedited, (
        f"{notebook.name} with {edit.what!r}: {r.figures} images, "
        f"expected at least {r.figures_unedited}"
    )
    if edit.falsifies:
        assert r.notes > 0, f"{edit.what!r} falsifies a claim but no note was shown"
        assert r.strict_failed, (
            f"{notebook.name} with {edit.what!r} passed the strict run:\n"
            f"{r.strict_message}"
        )
    else:
        assert r.notes == 0, (
            f"{edit.what!r} is listed as harmless but showed a claim note"
        )
