"""Execute each notebook once: for the tests and for the book.

The notebooks in ``notebooks/`` are committed without outputs. The book shows
the outputs of ``book/_build/executed/NN-slug.ipynb`` (``book/notebooks`` is a
symlink to that directory, and the book's ``_config.yml`` has
``execute_notebooks: "off"``), and this module is what writes them, in one of
two ways:

* as a **pytest plugin** (``pytest -p executed_notebooks --nbval-lax notebooks``
  with ``book/_ext`` on ``PYTHONPATH``, as ``make test-notebooks`` runs it):
  nbval executes every cell and checks it raises nothing; the plugin keeps the
  outputs nbval collected and, when *every* code cell of a notebook has
  passed, writes the executed notebook to ``$CN_EXECUTED_DIR``. A notebook
  with a failing cell gets no executed copy (a stale one is deleted when its
  first cell starts), so it can never reach the book;
* as a **script** (``python executed_notebooks.py SRC DST``, which
  ``make book`` runs for each notebook whose executed copy is missing or older
  than the notebook, ``helpers/`` or the environment): executes SRC in a fresh
  ``python3`` kernel with nbclient, in SRC's directory, and writes DST. A cell
  that raises stops it with the cell's traceback and exit status 1, and DST is
  not written.

So ``make test`` runs every notebook exactly once (under nbval) and the book
build that follows re-uses those runs, while ``make book`` alone still executes
whatever changed. Either way a page is only built from a notebook whose every
cell ran without an error, in the current code.
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import nbformat

__all__ = ["execute", "write_atomic"]

#: Seconds a single cell may run before the execution is stopped.
CELL_TIMEOUT = 300


def write_atomic(nb: nbformat.NotebookNode, path: Path) -> None:
    """Write ``nb`` to ``path`` through a temporary file in the same directory.

    A reader (``make``, Sphinx) never sees a half-written notebook, and an
    interrupted run leaves the previous file or none.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(
        dir=path.parent, prefix=f".{path.stem}.", suffix=".ipynb"
    )
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            nbformat.write(nb, fh)
        os.chmod(tmp, 0o644)  # mkstemp makes it private; the book's files are readable
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def execute(src: Path, dst: Path) -> float:
    """Execute the notebook ``src`` and write it, with its outputs, to ``dst``.

    Returns the wall time in seconds. Raises
    :class:`nbclient.exceptions.CellExecutionError` (``dst`` untouched) if a
    cell raises.
    """
    from nbclient import NotebookClient  # only the script needs nbclient

    src, dst = Path(src).resolve(), Path(dst)
    nb = nbformat.read(src, as_version=4)
    client = NotebookClient(
        nb,
        timeout=CELL_TIMEOUT,
        kernel_name="python3",
        allow_errors=False,
        resources={"metadata": {"path": str(src.parent)}},
    )
    t0 = time.perf_counter()
    client.execute()
    wall = time.perf_counter() - t0
    write_atomic(nb, dst)
    return wall


# --- pytest plugin: keep nbval's outputs ------------------------------------------


def _target(item: Any) -> Path | None:
    """Where the executed copy of ``item``'s notebook goes, or None (not an nbval cell,
    or CN_EXECUTED_DIR unset: a plain ``pytest --nbval-lax`` writes nothing)."""
    out = os.environ.get("CN_EXECUTED_DIR")
    if not out or not hasattr(item, "cell_num") or not hasattr(item.parent, "nb"):
        return None
    return Path(out) / Path(str(item.parent.fspath)).name


def pytest_runtest_setup(item: Any) -> None:
    target = _target(item)
    if target is not None and item.cell_num == 0:
        target.unlink(missing_ok=True)  # a stale copy must not outlive a failing run
        item.parent._cn_passed = set()


def pytest_runtest_makereport(item: Any, call: Any) -> None:
    target = _target(item)
    if target is None or call.when != "call":
        return
    passed = getattr(item.parent, "_cn_passed", None)
    if call.excinfo is None and passed is not None and item.test_outputs is not None:
        item.cell.outputs = list(item.test_outputs)
        item.cell.execution_count = item.cell_num + 1
        passed.add(item.cell_num)


def pytest_runtest_teardown(item: Any, nextitem: Any) -> None:
    target = _target(item)
    if target is None or (nextitem is not None and nextitem.parent is item.parent):
        return
    nb = item.parent.nb
    n_code = sum(cell.cell_type == "code" for cell in nb.cells)
    if getattr(item.parent, "_cn_passed", set()) == set(range(n_code)):
        write_atomic(nb, target)


def main(argv: list[str]) -> int:
    if len(argv) != 2:
        print(
            "usage: python executed_notebooks.py SRC.ipynb DST.ipynb", file=sys.stderr
        )
        return 2
    from nbclient.exceptions import CellExecutionError

    src, dst = Path(argv[0]), Path(argv[1])
    try:
        wall = execute(src, dst)
    except CellExecutionError as exc:
        print(
            f"{src}: a cell raised, so the book is not built from it:\n{exc}",
            file=sys.stderr,
        )
        return 1
    print(f"executed {src.name} in {wall:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
