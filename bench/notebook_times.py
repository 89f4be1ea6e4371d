"""Execution time of every notebook, one at a time, in a fresh kernel each.

Prints one row per notebook: wall time, the kernel's CPU time, and the time of
the slowest cell. Used by ``make bench``; can be run alone::

    .venv/bin/python bench/notebook_times.py [notebooks/NN-*.ipynb ...]
"""

from __future__ import annotations

import os
import resource
import sys
import time
from datetime import datetime
from pathlib import Path

import nbformat
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parents[1]


def run(path: Path) -> dict:
    """Execute one notebook in a fresh kernel; its wall time, kernel CPU time and
    slowest cell."""
    # The kernel inherits this: figures are drawn as in the book (inline PNG).
    os.environ.setdefault("MPLBACKEND", "module://matplotlib_inline.backend_inline")
    nb = nbformat.read(path, as_version=4)
    client = NotebookClient(
        nb,
        timeout=600,
        kernel_name="python3",
        resources={"metadata": {"path": str(path.parent)}},
    )
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    client.execute()
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    # (seconds, index among the code cells), from nbclient's execution timestamps
    cells = []
    code = [c for c in nb.cells if c.cell_type == "code"]
    for i, cell in enumerate(code):
        ex = cell.get("metadata", {}).get("execution", {})
        if "iopub.execute_input" in ex and "shell.execute_reply" in ex:
            a = datetime.fromisoformat(ex["iopub.execute_input"].replace("Z", "+00:00"))
            b = datetime.fromisoformat(ex["shell.execute_reply"].replace("Z", "+00:00"))
            cells.append(((b - a).total_seconds(), i))
    slow = max(cells) if cells else (float("nan"), -1)
    return {"name": path.stem, "wall": wall, "cpu": cpu, "slow_cell": slow}


def main(argv: list[str]) -> int:
    paths = [Path(a) for a in argv] or sorted(
        (ROOT / "notebooks").glob("[0-9][0-9]-*.ipynb")
    )
    rows = [run(p.resolve()) for p in paths]
    print("| notebook | wall (s) | kernel CPU (s) | slowest cell (s) |")
    print("|---|---:|---:|---:|")
    for r in rows:
        s, i = r["slow_cell"]
        print(
            f"| {r['name']} | {r['wall']:.1f} | {r['cpu']:.1f} | {s:.1f} (code cell"
            f" {i}) |"
        )
    print(
        f"| **total** | {sum(r['wall'] for r in rows):.1f} |"
        f" {sum(r['cpu'] for r in rows):.1f} | |"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
