"""Run a notebook with a student's edit, as a reader would and as the strict tests do.

An edit is a small change to a chapter's cell tagged ``parameters`` (the one place
where a chapter's adjustable inputs are set), listed in ``tests/edits/NN-slug.json``::

    [{"what": "exercise 2: a cheaper LQR",
      "find": "theta_tol = 1.0", "replace": "theta_tol = 0.5",
      "falsifies": true}]

``find`` must occur exactly once in that cell. ``falsifies`` says whether the edit
makes at least one claim of the text false.

For each edit, :func:`run_edit` executes the edited notebook in a fresh kernel

* **interactively** (``CN_STRICT_CLAIMS`` unset): every cell must run without an
  error, and every figure cell must still draw; a falsifying edit must show at
  least one "does not hold for your parameters" note;
* **strictly** (``CN_STRICT_CLAIMS=1``, what ``make test`` runs), for a falsifying
  edit only: the run must fail with :class:`helpers.claims.ClaimFailed`.

Command line (from the repository root)::

    python tests/student_edits.py notebooks/02-inverted-pendulum.ipynb [edits.json]
"""

from __future__ import annotations

import copy
import json
import os
import sys
from dataclasses import dataclass
from pathlib import Path

import nbformat
from nbclient import NotebookClient
from nbclient.exceptions import CellExecutionError

ROOT = Path(__file__).resolve().parents[1]
EDITS = ROOT / "tests" / "edits"
NOTE = "does not hold for your parameters"

__all__ = ["Edit", "EditResult", "load_edits", "apply_edit", "run_edit", "execute"]


@dataclass(frozen=True)
class Edit:
    what: str
    find: str
    replace: str
    falsifies: bool


@dataclass(frozen=True)
class EditResult:
    edit: Edit
    interactive_error: str | None  # the error of the interactive run, if any
    notes: int  # claim notes shown in the interactive run
    figures: int  # image outputs of the interactive run
    figures_unedited: int  # image outputs expected (cells that draw)
    strict_failed: bool | None  # None when not run (edit does not falsify)
    strict_message: str

    @property
    def ok(self) -> bool:
        if self.interactive_error is not None:
            return False
        if self.figures < self.figures_unedited:
            return False
        if self.edit.falsifies:
            return self.notes > 0 and bool(self.strict_failed)
        return True


def edits_path(notebook: Path) -> Path:
    return EDITS / (Path(notebook).stem + ".json")


def load_edits(notebook: Path) -> list[Edit]:
    path = edits_path(notebook)
    if not path.exists():
        return []
    return [Edit(**e) for e in json.loads(path.read_text(encoding="utf-8"))]


def _parameter_cells(nb: nbformat.NotebookNode) -> list[int]:
    return [
        i
        for i, c in enumerate(nb.cells)
        if c.cell_type == "code"
        and "parameters" in c.get("metadata", {}).get("tags", [])
    ]


def apply_edit(nb: nbformat.NotebookNode, edit: Edit) -> nbformat.NotebookNode:
    """A copy of ``nb`` with ``edit`` applied to its cell(s) tagged ``parameters``."""
    new = copy.deepcopy(nb)
    cells = _parameter_cells(new)
    if not cells:
        raise ValueError("the notebook has no code cell tagged 'parameters'")
    hits = [i for i in cells if new.cells[i].source.count(edit.find) > 0]
    total = sum(new.cells[i].source.count(edit.find) for i in cells)
    if total != 1:
        raise ValueError(
            f"edit {edit.what!r}: {edit.find!r} occurs {total} times in the "
            "parameters cells; it must occur exactly once"
        )
    i = hits[0]
    new.cells[i].source = new.cells[i].source.replace(edit.find, edit.replace)
    return new


def _is_picture(output: dict) -> bool:
    """An image output, or a kernel-free player/explorer (HTML with embedded frames)."""
    data = output.get("data", {})
    if "image/png" in data or "image/svg+xml" in data:
        return True
    return "data:image/png;base64," in str(data.get("text/html", ""))


def _images(nb: nbformat.NotebookNode) -> int:
    return sum(
        1
        for c in nb.cells
        if c.cell_type == "code"
        for o in c.get("outputs", [])
        if _is_picture(o)
    )


def _notes(nb: nbformat.NotebookNode) -> int:
    return sum(
        1
        for c in nb.cells
        if c.cell_type == "code"
        for o in c.get("outputs", [])
        if NOTE in o.get("data", {}).get("text/html", "")
        or NOTE in o.get("data", {}).get("text/plain", "")
    )


def execute(
    nb: nbformat.NotebookNode, cwd: Path, strict: bool, timeout: int = 300
) -> tuple[nbformat.NotebookNode, str | None]:
    """Execute ``nb`` in a fresh kernel; return it and the error text (None if none)."""
    nb = copy.deepcopy(nb)
    saved = os.environ.get("CN_STRICT_CLAIMS")
    if strict:
        os.environ["CN_STRICT_CLAIMS"] = "1"
    else:
        os.environ.pop("CN_STRICT_CLAIMS", None)
    # a reader's kernel draws figures as image outputs, whatever the caller set
    saved_backend = os.environ.get("MPLBACKEND")
    os.environ["MPLBACKEND"] = "module://matplotlib_inline.backend_inline"
    try:
        client = NotebookClient(
            nb,
            timeout=timeout,
            kernel_name="python3",
            resources={"metadata": {"path": str(cwd)}},
        )
        client.execute()
        return nb, None
    except CellExecutionError as err:
        return nb, str(err)
    finally:
        if saved is None:
            os.environ.pop("CN_STRICT_CLAIMS", None)
        else:
            os.environ["CN_STRICT_CLAIMS"] = saved
        if saved_backend is None:
            os.environ.pop("MPLBACKEND", None)
        else:
            os.environ["MPLBACKEND"] = saved_backend


def run_edit(
    notebook: Path, edit: Edit, figures_unedited: int | None = None
) -> EditResult:
    """Run ``notebook`` with ``edit``: interactively, then (if it falsifies) strictly.

    ``figures_unedited`` is the number of images the unedited notebook draws; when
    None it is the number of code cells that call a plotting function, counted in
    the unedited notebook's source (``plt.show``, ``fig.`` ... are not counted:
    the edited run must produce at least as many images as the cells tagged
    ``figure`` or carrying figure metadata).
    """
    notebook = Path(notebook)
    nb = nbformat.read(notebook, as_version=4)
    edited = apply_edit(nb, edit)
    if figures_unedited is None:
        figures_unedited = sum(
            1
            for c in nb.cells
            if c.cell_type == "code"
            and "figure" in c.get("metadata", {}).get("mystnb", {})
        )
    ran, error = execute(edited, notebook.parent, strict=False)
    strict_failed, message = None, ""
    if edit.falsifies:
        _, strict_error = execute(edited, notebook.parent, strict=True)
        strict_failed = strict_error is not None and "ClaimFailed" in strict_error
        message = (strict_error or "")[-2000:]
    return EditResult(
        edit=edit,
        interactive_error=None if error is None else error[-4000:],
        notes=_notes(ran),
        figures=_images(ran),
        figures_unedited=figures_unedited,
        strict_failed=strict_failed,
        strict_message=message,
    )


def main(argv: list[str]) -> int:
    if not argv:
        print(__doc__)
        return 2
    notebook = Path(argv[0])
    edits = (
        [Edit(**e) for e in json.loads(Path(argv[1]).read_text(encoding="utf-8"))]
        if len(argv) > 1
        else load_edits(notebook)
    )
    if not edits:
        print(f"no edits for {notebook} (expected {edits_path(notebook)})")
        return 2
    status = 0
    for edit in edits:
        r = run_edit(notebook, edit)
        verdict = "ok" if r.ok else "FAILED"
        print(
            f"[{verdict}] {edit.what}: interactive "
            f"{'ran to the end' if r.interactive_error is None else 'raised'}, "
            f"{r.notes} claim notes, {r.figures} images "
            f"(>= {r.figures_unedited} expected)"
            + (
                ""
                if r.strict_failed is None
                else ", strict run "
                + ("failed on a claim" if r.strict_failed else "PASSED")
            )
        )
        if r.interactive_error:
            print(r.interactive_error)
        if r.strict_failed is False:
            print(r.strict_message)
        status |= not r.ok
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
