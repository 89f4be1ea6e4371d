"""``make bench``: every benchmark of issue 11, printed as one table (then the details).

    .venv/bin/python bench/run.py [--quick] [--no-clone]

``--quick`` repeats each timing once and uses fewer sizes; ``--no-clone`` skips
the fresh-clone timings of ``make test``, ``make book`` and the set-up (about
ten minutes). Timings are wall-clock medians on this machine; they are noisy, so
``make test`` asserts none of them. The README's Performance section is this
output.
"""

from __future__ import annotations

import os
import platform
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from bench import book, integrators, lab, lmi  # noqa: E402
from bench._report import HEADER, markdown  # noqa: E402


def machine() -> str:
    cpu = "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    commit = (
        subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"],
            cwd=ROOT,
            capture_output=True,
            text=True,
        ).stdout.strip()
        or "?"
    )
    return (
        f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, commit {commit},"
        f" {os.cpu_count()} cores "
        f"({cpu}), Python {platform.python_version()}, load average before the run "
        f"{os.getloadavg()[0]:.2f}"
    )


def main(argv: list[str]) -> int:
    quick, clone = "--quick" in argv, "--no-clone" not in argv
    # --only NAME[,NAME]: just these parts (integrators, lmi, book, lab)
    only = argv[argv.index("--only") + 1].split(",") if "--only" in argv else None
    header = machine()
    rows, detail = [], []
    for name, part in (
        ("integrators", lambda: integrators.run(quick)),
        ("lmi", lambda: lmi.run(quick)),
        ("book", lambda: book.run(clone)),
        ("lab", lab.run),
    ):
        if only is not None and name not in only:
            continue
        r, d = part()
        rows += r
        detail += d
    print(f"Benchmarks of Control Notebooks: {header}\n")
    print(markdown([r.cells() for r in rows], HEADER))
    missed = [r for r in rows if r.met is False]
    print(
        f"\n{sum(r.met is True for r in rows)} targets met, {len(missed)} missed"
        + (": " + "; ".join(r.what for r in missed) if missed else "")
        + "."
    )
    print("\n## Details")
    for d in detail:
        print("\n" + d)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
