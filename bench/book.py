"""What the book costs to run: every notebook, `make test`, `make book`, and the first
set-up.

* Each notebook executed alone in a fresh kernel (``bench/notebook_times.py``),
  one after the other, so no two compete for the cores.
* In a fresh clone of this repository (``git clone`` of the committed HEAD into
  a temporary directory): the cold set-up (``make venv``: a new ``.venv`` from
  ``environment.txt`` with pip's cache disabled, so every package comes from the
  registry), then ``make test`` with that warm ``.venv`` (what CI runs, without
  the set-up; it prints the PDF), ``make test`` again with nothing changed (the
  brief's "warm" run), then ``make book`` from an empty ``book/_build`` (every
  notebook executed and the book rendered), then ``make book`` again with nothing
  changed.

Run alone with ``.venv/bin/python bench/book.py [--no-clone]``.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from bench._report import HEADER, Row, markdown  # noqa: E402
from bench.notebook_times import run as run_notebook  # noqa: E402

NOTEBOOK_TARGET = 20.0  # s
MAKE_TARGET = 180.0  # s
WARM_TEST_TARGET = 300.0  # s, the brief's budget for a warm `make test` on 2 cores


def _timed(cmd: list[str], cwd: Path, env: dict[str, str] | None = None) -> float:
    t0 = time.perf_counter()
    res = subprocess.run(
        cmd,
        cwd=cwd,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    wall = time.perf_counter() - t0
    if res.returncode != 0:
        tail = "\n".join(res.stdout.splitlines()[-30:])
        raise RuntimeError(
            f"{' '.join(cmd)} failed in {cwd} (status {res.returncode}):\n{tail}"
        )
    return wall


def notebooks() -> tuple[list[Row], list[str]]:
    paths = sorted((ROOT / "notebooks").glob("[0-9][0-9]-*.ipynb"))
    results = [run_notebook(p) for p in paths]
    slowest = max(results, key=lambda r: r["wall"])
    total = sum(r["wall"] for r in results)
    ok = all(r["wall"] <= NOTEBOOK_TARGET for r in results)
    rows = [
        Row(
            "book",
            f"slowest notebook ({slowest['name']}), alone",
            f"{slowest['wall']:.1f} s",
            target=f"≤ {NOTEBOOK_TARGET:.0f} s each",
            met=ok,
        ),
        Row(
            "book",
            f"all {len(results)} notebooks, one after the other",
            f"{total:.0f} s",
        ),
    ]
    table = markdown(
        [
            [
                r["name"],
                f"{r['wall']:.1f}",
                f"{r['cpu']:.1f}",
                f"{r['slow_cell'][0]:.1f} (code cell {r['slow_cell'][1]})",
            ]
            for r in results
        ],
        ["notebook", "wall (s)", "kernel CPU (s)", "slowest cell (s)"],
    )
    return rows, [
        "Every notebook executed alone, in a fresh kernel (nbclient):\n\n" + table
    ]


def clone_timings() -> tuple[list[Row], list[str]]:
    tmp = Path(tempfile.mkdtemp(prefix="cn-bench-"))
    try:
        clone = tmp / "clone"
        subprocess.run(["git", "clone", "-q", str(ROOT), str(clone)], check=True)
        env = dict(os.environ, PIP_NO_CACHE_DIR="1")
        t_setup = _timed(["make", "venv"], clone, env)
        env = dict(
            os.environ, CN_REQUIRE_BROWSER=os.environ.get("CN_REQUIRE_BROWSER", "1")
        )
        t_test = _timed(["make", "test"], clone, env)
        t_warm = _timed(["make", "test"], clone, env)
        shutil.rmtree(clone / "book" / "_build")
        t_book = _timed(["make", "book"], clone, env)
        t_again = _timed(["make", "book"], clone, env)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    rows = [
        Row(
            "book",
            "`make test`, fresh clone, warm `.venv` (what CI runs after set-up)",
            f"{t_test:.0f} s",
            target=f"≤ {MAKE_TARGET:.0f} s",
            met=t_test <= MAKE_TARGET,
        ),
        Row(
            "book",
            "`make test` again, nothing changed (warm: the brief's budget)",
            f"{t_warm:.0f} s",
            target=f"≤ {WARM_TEST_TARGET:.0f} s",
            met=t_warm <= WARM_TEST_TARGET,
        ),
        Row(
            "book",
            "`make book`, empty `book/_build`, warm `.venv`",
            f"{t_book:.0f} s",
            target=f"≤ {MAKE_TARGET:.0f} s",
            met=t_book <= MAKE_TARGET,
        ),
        Row(
            "book",
            "`make book` again, nothing changed (render only)",
            f"{t_again:.0f} s",
        ),
        Row(
            "book",
            "cold set-up: new `.venv` from `environment.txt`, no pip cache",
            f"{t_setup:.0f} s",
        ),
    ]
    return rows, []


def run(clone: bool = True) -> tuple[list[Row], list[str]]:
    rows, detail = notebooks()
    if clone:
        r, d = clone_timings()
        rows, detail = rows + r, detail + d
    return rows, detail


if __name__ == "__main__":
    rows, detail = run(clone="--no-clone" not in sys.argv)
    print(markdown([r.cells() for r in rows], HEADER))
    for d in detail:
        print("\n" + d)
