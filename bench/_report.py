"""The one table ``make bench`` prints, and small timing utilities the benchmarks
share."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass

__all__ = ["Row", "best_of", "markdown", "fit_exponent"]


@dataclass
class Row:
    """One measured comparison: ``ours`` against ``theirs`` (a ratio), or one value
    against a target."""

    area: str
    what: str
    value: str
    compared_with: str = ""
    ratio: str = ""
    target: str = ""
    met: bool | None = None

    def cells(self) -> list[str]:
        ok = {True: "yes", False: "**no**", None: ""}[self.met]
        return [
            self.area,
            self.what,
            self.value,
            self.compared_with,
            self.ratio,
            self.target,
            ok,
        ]


HEADER = ["area", "measurement", "measured", "compared with", "ratio", "target", "met"]


def markdown(rows: list[list[str]], header: list[str]) -> str:
    """A Markdown table (GitHub style) of string cells."""
    lines = [
        "| " + " | ".join(header) + " |",
        "|" + "|".join("---" for _ in header) + "|",
    ]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def best_of(fn: Callable[[], object], repeat: int = 3) -> float:
    """Median wall time of ``repeat`` calls of ``fn`` (s); the first call also warms
    caches."""
    times = []
    for _ in range(max(1, repeat)):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def fit_exponent(sizes: list[float], times: list[float]) -> float:
    """Least-squares slope of log(time) against log(size): time ~ size**p."""
    import numpy as np

    p, _ = np.polyfit(np.log(sizes), np.log(times), 1)
    return float(p)
