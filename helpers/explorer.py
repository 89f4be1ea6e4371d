"""Explorers: move a design parameter in the rendered page, with no kernel.

A static page cannot re-run a simulation, but it can show the ones the notebook
already ran. :func:`explorer` takes a figure, a function that redraws it for one
value of a parameter, and a grid of values; it draws the figure once per value
(at build time, with the chapter's own code) and returns a small HTML block: the
frames as embedded PNG images, a labelled slider, the current value in numbers
and a table of the quantities that matter at that value. Moving the slider (mouse,
touch, or the arrow keys, Home and End) swaps the image and the numbers. It needs
no kernel, no network and no library in the page: a few lines of JavaScript swap
precomputed frames, as the book's animation player does (:mod:`helpers.animation`).

The same block works in the static HTML book and in JupyterLab (a trusted
output). A reader who has the kernel can of course re-run the cell with another
grid.

Budget
------
Each frame is a PNG embedded as base64 text, about 30-60 kB for a 6 x 3.5 in
figure at 80 dpi. :func:`explorer` refuses (:class:`ExplorerBudgetError`) an
explorer whose frames exceed ``max_mb`` (1.5 MB by default) once embedded.

Examples
--------
>>> import matplotlib.pyplot as plt
>>> import numpy as np
>>> t = np.linspace(0, 5, 50)
>>> fig, ax = plt.subplots(figsize=(3, 2))
>>> (line,) = ax.plot(t, np.exp(-t))
>>> ex = explorer(
...     fig,
...     lambda k: line.set_ydata(np.exp(-k * t)),
...     [0.5, 1.0, 2.0],
...     label="decay rate k",
...     unit="1/s",
...     numbers=lambda k: {"time constant": f"{1 / k:.2f} s"},
...     alt=lambda k: f"An exponential decay with rate {k} per second.",
...     dpi=40,
... )
>>> len(ex.frames), ex.numbers[1]["time constant"], plt.fignum_exists(fig.number)
(3, '1.00 s', False)
"""

from __future__ import annotations

import base64
import html
import io
import json
import math
import uuid
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = ["Explorer", "ExplorerError", "ExplorerBudgetError", "explorer"]


class ExplorerError(ValueError):
    """Invalid argument to :func:`explorer` (the message names it)."""


class ExplorerBudgetError(ExplorerError):
    """The frames would weigh more than the page budget allows."""


@dataclass(frozen=True)
class Explorer:
    """A kernel-free explorer: precomputed frames over a parameter grid.

    Attributes
    ----------
    values : tuple of float
        The parameter grid, in the slider's order.
    label, unit : str
        What the slider moves, and its unit.
    frames : tuple of bytes
        One PNG image per value.
    numbers : tuple of dict
        Per value, the quantities shown under the figure (label -> text).
    alts : tuple of str
        Per value, the alt text of the frame.
    initial : int
        Index of the value shown first (the chapter's nominal value).
    caption : str
        What the explorer shows, displayed above the slider.
    """

    values: tuple[float, ...]
    label: str
    unit: str
    frames: tuple[bytes, ...]
    numbers: tuple[dict[str, str], ...]
    alts: tuple[str, ...]
    initial: int
    caption: str
    fmt: str = "{:.3g}"
    uid: str = field(default_factory=lambda: "cnx-" + uuid.uuid4().hex[:10])

    @property
    def nbytes(self) -> int:
        """Size of the embedded frames (base64 text), bytes."""
        return sum(4 * math.ceil(len(f) / 3) for f in self.frames)

    def value_text(self, k: int) -> str:
        """The value at index ``k`` as the page shows it (with its unit)."""
        v = self.fmt.format(self.values[k])
        return f"{v} {self.unit}".strip()

    def html(self) -> str:
        """The explorer as one self-contained HTML block (no off-site resource)."""
        e = html.escape
        uid = self.uid
        k0 = self.initial
        srcs = [
            "data:image/png;base64," + base64.b64encode(f).decode("ascii")
            for f in self.frames
        ]
        rows = "".join(
            f"<tr><th scope='row'>{e(name)}</th><td>{e(val)}</td></tr>"
            for name, val in self.numbers[k0].items()
        )
        data = {
            "src": srcs,
            "alt": list(self.alts),
            "value": [self.value_text(k) for k in range(len(self.values))],
            "numbers": [list(map(list, n.items())) for n in self.numbers],
        }
        payload = json.dumps(data).replace("</", "<\\/")
        return f"""<figure class="cn-explorer" id="{uid}" role="group"
 aria-labelledby="{uid}-cap">
<figcaption id="{uid}-cap">{e(self.caption)}</figcaption>
<div class="cn-explorer-control">
<label for="{uid}-slider">{e(self.label)}</label>
<input type="range" id="{uid}-slider" min="0" max="{len(self.values) - 1}" step="1"
 value="{k0}" aria-valuetext="{e(self.label)} = {e(self.value_text(k0))}">
<output id="{uid}-value" for="{uid}-slider" aria-live="polite">{e(self.label)} =
 {e(self.value_text(k0))}</output>
</div>
<img id="{uid}-img" src="{srcs[k0]}" alt="{e(self.alts[k0])}"
 style="max-width: 100%; height: auto;">
<table class="cn-explorer-numbers" id="{uid}-table"><caption>At {e(self.label)}
 = <span id="{uid}-at">{e(self.value_text(k0))}</span></caption><tbody>{rows}</tbody>
</table>
<script type="application/json" id="{uid}-data">{payload}</script>
<script>
(function () {{
  var root = document.getElementById("{uid}");
  if (!root || root.dataset.ready) return;
  root.dataset.ready = "1";
  var d = JSON.parse(document.getElementById("{uid}-data").textContent);
  var s = document.getElementById("{uid}-slider");
  var img = document.getElementById("{uid}-img");
  var out = document.getElementById("{uid}-value");
  var at = document.getElementById("{uid}-at");
  var body = document.getElementById("{uid}-table").tBodies[0];
  var label = {json.dumps(self.label)};
  function show(k) {{
    img.src = d.src[k];
    img.alt = d.alt[k];
    out.textContent = label + " = " + d.value[k];
    at.textContent = d.value[k];
    s.setAttribute("aria-valuetext", label + " = " + d.value[k]);
    while (body.rows.length) body.deleteRow(0);
    d.numbers[k].forEach(function (nv) {{
      var r = body.insertRow(), h = document.createElement("th");
      h.scope = "row"; h.textContent = nv[0]; r.appendChild(h);
      r.insertCell().textContent = nv[1];
    }});
  }}
  s.addEventListener("input", function () {{ show(+s.value); }});
}})();
</script>
</figure>"""

    def _repr_html_(self) -> str:
        return self.html()

    def __repr__(self) -> str:
        return (
            f"Explorer({self.label!r}: {len(self.values)} values from "
            f"{self.value_text(0)} to {self.value_text(len(self.values) - 1)}, "
            f"{self.nbytes / 1e6:.2f} MB)"
        )


def explorer(
    fig: Any,
    update: Callable[[float], Any],
    values: Sequence[float] | np.ndarray,
    *,
    label: str,
    alt: Callable[[float], str],
    numbers: Callable[[float], Mapping[str, str]] | None = None,
    unit: str = "",
    fmt: str = "{:.3g}",
    initial: float | None = None,
    caption: str | None = None,
    dpi: float = 80.0,
    max_mb: float = 1.5,
) -> Explorer:
    """Draw ``fig`` once per value of a parameter; return the kernel-free explorer.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure to redraw; it is closed afterwards (the explorer shows it).
    update : callable
        ``update(value)`` redraws ``fig`` for one parameter value (set line data,
        titles, markers). It must not create a new figure.
    values : sequence of float, length 2 to 200
        The parameter grid, strictly increasing or strictly decreasing.
    label : str
        What the slider moves, as the reader reads it ("damping gain κ").
    alt : callable
        ``alt(value)`` -> the frame's alt text: what the figure shows at that value
        (at least a sentence).
    numbers : callable, optional
        ``numbers(value)`` -> {quantity: text} shown under the figure.
    unit : str, optional
        The parameter's unit.
    fmt : str, default "{:.3g}"
        Format of the parameter value.
    initial : float, optional
        The value shown first (default: the first); must be one of ``values``.
    caption : str, optional
        Shown above the slider; default "Move the slider to change <label>."
    dpi : float, default 80
        Resolution of the frames.
    max_mb : float, default 1.5
        Largest size of the embedded frames, MB.

    Returns
    -------
    Explorer
        Display it (last expression of the cell). Its ``values``, ``numbers`` and
        ``frames`` are there for the notebook's checks.

    Raises
    ------
    ExplorerError
        Bad arguments (a grid that is not monotone, an ``initial`` not on it, an
        alt text that is not a sentence, a ``fig`` that is not a figure).
    ExplorerBudgetError
        The frames exceed ``max_mb`` (checked after the first frame, before the
        others are drawn, and again at the end).
    """
    import matplotlib.pyplot as plt
    from matplotlib.figure import Figure

    if not isinstance(fig, Figure):
        raise ExplorerError(
            f"fig must be a matplotlib Figure; got {type(fig).__name__}"
        )
    try:
        grid = np.asarray(values, dtype=float)
        if grid.ndim != 1 or not 2 <= grid.size <= 200:
            raise ExplorerError(
                f"values must be a 1-D grid of 2 to 200 values; got shape {grid.shape}"
            )
        if not np.all(np.isfinite(grid)):
            raise ExplorerError("values must be finite")
        steps = np.diff(grid)
        if not (np.all(steps > 0) or np.all(steps < 0)):
            raise ExplorerError("values must be strictly increasing or decreasing")
        if not isinstance(label, str) or not label.strip():
            raise ExplorerError("label must name the parameter the slider moves")
        if initial is None:
            k0 = 0
        else:
            hit = np.flatnonzero(np.isclose(grid, initial, rtol=1e-9, atol=0.0))
            if hit.size != 1:
                raise ExplorerError(
                    f"initial = {initial!r} is not one of the values {grid.tolist()}"
                )
            k0 = int(hit[0])
        if not (0 < max_mb) or not (0 < dpi):
            raise ExplorerError("dpi and max_mb must be positive")

        frames: list[bytes] = []
        texts: list[dict[str, str]] = []
        alts: list[str] = []
        budget = max_mb * 1e6
        for k, v in enumerate(grid):
            update(float(v))
            buf = io.BytesIO()
            fig.savefig(buf, format="png", dpi=dpi)
            frames.append(buf.getvalue())
            a = alt(float(v))
            if not isinstance(a, str) or len(a.split()) < 6:
                raise ExplorerError(
                    f"alt({v:g}) must be a sentence saying what the figure shows; "
                    f"got {a!r}"
                )
            alts.append(a)
            texts.append(
                {
                    str(q): str(t)
                    for q, t in (numbers(float(v)) if numbers else {}).items()
                }
            )
            size = sum(4 * math.ceil(len(f) / 3) for f in frames)
            if k == 0 and size * grid.size > 1.2 * budget or size > budget:
                raise ExplorerBudgetError(
                    f"{grid.size} frames of about {size / (k + 1) / 1e3:.0f} kB exceed "
                    f"max_mb = {max_mb:g} MB; use fewer values, a smaller figure or a "
                    "lower dpi"
                )
    finally:
        plt.close(fig)
    return Explorer(
        values=tuple(float(v) for v in grid),
        label=label.strip(),
        unit=unit,
        frames=tuple(frames),
        numbers=tuple(texts),
        alts=tuple(alts),
        initial=k0,
        caption=caption or f"Move the slider to change {label.strip()}.",
        fmt=fmt,
    )
