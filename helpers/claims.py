"""The book's one claim mechanism: every claim of the text is checked by a call here.

A claim carries three things: the sentence the reader reads, the value that was
measured, and what was expected of it (a number with its tolerance, a range, an
inequality, or plain truth). :func:`claim` compares them and records the verdict.

What happens to a false claim depends on where the notebook runs:

* **strict** (``make test``, ``make book``, CI: the environment variable
  ``CN_STRICT_CLAIMS=1``, which the Makefile sets): :func:`claim` raises
  :class:`ClaimFailed`, an :class:`AssertionError`, so the cell fails and the run
  is red, exactly as a bare ``assert`` would;
* **interactive** (JupyterLab, a plain kernel, a downloaded notebook: the variable
  is unset): it shows a clearly styled note in the cell's output — "this claim of
  the text does not hold for your parameters: …; measured …, expected …" — and
  returns ``False``; the notebook goes on, so later cells, figures and the
  remaining checks all run.

:func:`claims_summary` lists every claim checked so far in the kernel with
*held* or *does not hold*; each chapter ends with it.

Examples
--------
>>> from helpers.claims import claim, strict_claims
>>> with strict_claims(True):
...     claim("the closed loop is Hurwitz: largest real part", -0.5, below=0.0)
True
>>> with strict_claims(True):
...     claim("Euler's step limit is 225 ms", 0.214, close_to=0.225, rtol=0.01)
Traceback (most recent call last):
...
helpers.claims.ClaimFailed: this claim of the text does not hold: Euler's step limit \
is 225 ms; measured 0.214, expected ≈ 0.225 (± 1 %)
"""

from __future__ import annotations

import html
import os
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = [
    "ClaimFailed",
    "ClaimRecord",
    "claim",
    "claims_summary",
    "claims_so_far",
    "is_strict",
    "reset_claims",
    "strict_claims",
]

#: The environment variable that makes false claims raise (set by the Makefile).
STRICT_ENV = "CN_STRICT_CLAIMS"

_EXPECTATIONS = (
    "close_to",
    "equals",
    "below",
    "at_most",
    "above",
    "at_least",
    "between",
)


class ClaimFailed(AssertionError):
    """A claim of the text is false (raised in strict mode only)."""


@dataclass(frozen=True)
class ClaimRecord:
    """One checked claim: its text, what was measured and expected, the verdict."""

    text: str
    measured: str
    expected: str
    held: bool


_RECORDS: dict[str, ClaimRecord] = {}
_FORCED: list[bool] = []  # stack of strict_claims() overrides


def is_strict() -> bool:
    """True where false claims must fail the run (``CN_STRICT_CLAIMS=1``, or forced)."""
    if _FORCED:
        return _FORCED[-1]
    return os.environ.get(STRICT_ENV, "").strip().lower() in {"1", "true", "yes", "on"}


@contextmanager
def strict_claims(strict: bool = True) -> Iterator[None]:
    """Force strict (or interactive) behaviour inside a ``with`` block (for tests)."""
    _FORCED.append(bool(strict))
    try:
        yield
    finally:
        _FORCED.pop()


def reset_claims() -> None:
    """Forget the claims recorded so far in this kernel."""
    _RECORDS.clear()


def claims_so_far() -> list[ClaimRecord]:
    """The claims checked so far in this kernel, in the order they were first made."""
    return list(_RECORDS.values())


def _fmt_number(x: Any) -> str:
    if isinstance(x, (bool, np.bool_)):
        return str(bool(x))
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    x = complex(x) if np.iscomplexobj(x) else float(x)
    if isinstance(x, complex):
        return f"{x.real:.4g}{x.imag:+.4g}i"
    if x == 0:
        return "0"
    if 1e-3 <= abs(x) < 1e5:
        return f"{x:.4g}"
    return f"{x:.3e}"


def _fmt(x: Any, unit: str = "") -> str:
    suffix = f" {unit}" if unit else ""
    if isinstance(x, str):
        return x
    try:
        arr = np.asarray(x)
    except ValueError:  # ragged sequences
        return repr(x)
    if arr.dtype.kind in "OUSV":  # objects, strings, bytes: shown as written
        return repr(x) if not isinstance(x, np.ndarray) else repr(x.tolist())
    if arr.ndim == 0:
        return _fmt_number(arr.item()) + suffix
    if arr.size <= 6:
        return "[" + ", ".join(_fmt_number(v) for v in arr.ravel()) + "]" + suffix
    return (
        f"{arr.size} values from {_fmt_number(arr.min())} to "
        f"{_fmt_number(arr.max())}{suffix}"
    )


def _real_array(name: str, value: Any) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(
            f"claim: {name} must be a number or an array of numbers; got {value!r}"
        ) from None
    if arr.size == 0:
        raise ValueError(f"claim: {name} is empty, so there is nothing to compare")
    return arr


def _evaluate(
    measured: Any,
    spec: dict[str, Any],
    rtol: float | None,
    atol: float | None,
    unit: str,
) -> tuple[bool, str, str]:
    """Return (held, measured as text, expected as text)."""
    if not spec:  # a plain statement: the measured value itself must be true
        if isinstance(measured, (bool, np.bool_)) or np.ndim(measured) == 0:
            held = bool(measured)
            return held, _fmt(measured, unit), "True"
        arr = np.asarray(measured)
        held = bool(arr.all())
        return held, f"{int(arr.sum())} of {arr.size} true", f"all {arr.size} true"
    if "equals" in spec:
        if len(spec) > 1:
            raise ValueError(
                "claim: equals= cannot be combined with another expectation"
            )
        want = spec["equals"]
        got = measured
        held = bool(np.all(np.asarray(got == want)))
        return held, _fmt(got, unit), f"= {_fmt(want, unit)}"

    if np.size(measured) == 0 and not isinstance(measured, str):
        # nothing was measured (a selection that an edit left empty, e.g. "the poles
        # beyond -1e6"): a claim about its values does not hold
        _, _, want = _evaluate(np.nan, spec, rtol, atol, unit)
        return False, "nothing (an empty selection)", want
    x = _real_array("the measured value", measured)
    parts: list[str] = []
    ok = np.ones(x.shape, dtype=bool)
    worst = None  # the element that decides the verdict, shown to the reader
    if "close_to" in spec:
        target = _real_array("close_to", spec["close_to"])
        r = 0.0 if rtol is None else float(rtol)
        a = 0.0 if atol is None else float(atol)
        if r == 0.0 and a == 0.0:
            raise ValueError("claim: close_to= needs a tolerance, rtol= or atol=")
        if r < 0 or a < 0:
            raise ValueError("claim: rtol and atol must be >= 0")
        dev = np.abs(x - target)
        tol = a + r * np.abs(target)
        ok &= dev <= tol
        worst = np.unravel_index(np.argmax(dev - tol), np.broadcast(x, target).shape)
        tol_text = []
        if r:
            tol_text.append(f"{100 * r:.3g} %")
        if a:
            tol_text.append(_fmt(a, unit))
        parts.append(f"≈ {_fmt(spec['close_to'], unit)} (± {' + '.join(tol_text)})")
    elif rtol is not None or atol is not None:
        raise ValueError("claim: rtol=/atol= only apply to close_to=")
    for key, op, sym in (
        ("below", np.less, "<"),
        ("at_most", np.less_equal, "≤"),
        ("above", np.greater, ">"),
        ("at_least", np.greater_equal, "≥"),
    ):
        if key in spec:
            bound = _real_array(key, spec[key])
            ok &= op(x, bound)
            parts.append(f"{sym} {_fmt(spec[key], unit)}")
    if "between" in spec:
        try:
            lo, hi = spec["between"]
        except (TypeError, ValueError):
            raise ValueError("claim: between= takes a pair (low, high)") from None
        if not lo <= hi:
            raise ValueError(f"claim: between=({lo}, {hi}) is an empty range")
        ok &= (x >= lo) & (x <= hi)
        parts.append(f"in [{_fmt(lo)}, {_fmt(hi)}]{' ' + unit if unit else ''}")
    held = bool(np.all(ok))
    if x.ndim == 0 or x.size == 1:
        shown = _fmt(x.reshape(()) if x.size == 1 else x, unit)
    elif held:
        shown = _fmt(x, unit)
    else:
        bad = np.flatnonzero(~np.broadcast_to(ok, ok.shape).ravel())
        idx = worst if worst is not None else np.unravel_index(bad[0], ok.shape)
        shown = (
            f"{bad.size} of {ok.size} values fail, e.g. "
            f"{_fmt(np.broadcast_to(x, ok.shape)[idx], unit)} at index "
            f"{tuple(int(i) for i in idx)}"
        )
    return held, shown, " and ".join(parts)


class _Note:
    """A false claim, shown in an interactive session (HTML, and text for consoles)."""

    def __init__(self, record: ClaimRecord) -> None:
        self.record = record

    def __repr__(self) -> str:
        r = self.record
        return (
            f"⚠ This claim of the text does not hold for your parameters: {r.text}; "
            f"measured {r.measured}, expected {r.expected}."
        )

    def _repr_html_(self) -> str:
        r = self.record
        e = html.escape
        return (
            '<div class="cn-claim-note" role="note" style="border-left: 0.35em solid '
            "#d55e00; background: #fff4e5; color: #1a1a1a; padding: 0.5em 0.8em; "
            'margin: 0.3em 0;"><strong>⚠ This claim of the text does not hold for your '
            f"parameters:</strong> {e(r.text)}<br>"
            f"measured <code>{e(r.measured)}</code>, "
            f"expected <code>{e(r.expected)}</code>. The notebook goes on; the Checks "
            "summary at the end lists every claim.</div>"
        )


def _display(obj: Any) -> None:
    try:
        from IPython import get_ipython
        from IPython.display import display
    except ImportError:  # pragma: no cover - IPython ships with the book's kernel
        get_ipython = None
    if get_ipython is not None and get_ipython() is not None:
        display(obj)
    else:
        import warnings

        warnings.warn(repr(obj), stacklevel=3)


def claim(
    text: str,
    measured: Any,
    *,
    close_to: Any = None,
    rtol: float | None = None,
    atol: float | None = None,
    equals: Any = None,
    below: Any = None,
    at_most: Any = None,
    above: Any = None,
    at_least: Any = None,
    between: tuple[float, float] | None = None,
    unit: str = "",
) -> bool:
    """Check one claim of the text and record the verdict.

    Parameters
    ----------
    text : str
        The claim as the reader reads it in the text ("the closed loop is Hurwitz").
    measured : bool, number or array_like
        What the notebook computed. With no expectation keyword, the claim is that
        ``measured`` is true (every element, for an array).
    close_to : number or array_like, optional
        Expected value; needs ``rtol`` (relative) and/or ``atol`` (absolute):
        ``|measured - close_to| <= atol + rtol |close_to|``, elementwise.
    equals : object, optional
        Exact equality (integers, strings, booleans, symbolic results).
    below, at_most, above, at_least : number or array_like, optional
        Strict (<, >) or non-strict (≤, ≥) bounds, elementwise. They combine with each
        other and with ``close_to`` (all must hold).
    between : (low, high), optional
        ``low <= measured <= high``, elementwise.
    unit : str, optional
        Unit shown after the numbers ("s", "rad", "N·m").

    Returns
    -------
    bool
        Whether the claim held. In strict mode a false claim raises instead.

    Raises
    ------
    ClaimFailed
        In strict mode (``CN_STRICT_CLAIMS=1``), when the claim is false.
    ValueError, TypeError
        For a malformed claim (no tolerance for ``close_to``, an empty range, a
        non-numeric value compared with a bound): these are errors in the notebook,
        and raise in every mode.
    """
    __tracebackhide__ = True  # pytest and IPython show the notebook's line, not ours
    if not isinstance(text, str) or not text.strip():
        raise ValueError("claim: text must be the claim as the reader reads it")
    given = {
        k: v
        for k, v in (
            ("close_to", close_to),
            ("equals", equals),
            ("below", below),
            ("at_most", at_most),
            ("above", above),
            ("at_least", at_least),
            ("between", between),
        )
        if v is not None
    }
    held, shown, expected = _evaluate(measured, given, rtol, atol, unit)
    record = ClaimRecord(
        text=text.strip(), measured=shown, expected=expected, held=held
    )
    _RECORDS.pop(record.text, None)  # a re-run replaces the verdict, and moves it last
    _RECORDS[record.text] = record
    if held:
        return True
    if is_strict():
        raise ClaimFailed(
            f"this claim of the text does not hold: {record.text}; "
            f"measured {record.measured}, expected {record.expected}"
        )
    _display(_Note(record))
    return False


class _Summary:
    """The table of every claim checked so far (HTML in notebooks, text elsewhere)."""

    def __init__(self, records: list[ClaimRecord]) -> None:
        self.records = records
        self.failed = [r for r in records if not r.held]

    def __repr__(self) -> str:
        n, f = len(self.records), len(self.failed)
        lines = [f"{n - f} of {n} claims of this chapter hold."]
        for r in self.records:
            verdict = "held" if r.held else "DOES NOT HOLD"
            lines.append(
                f"- [{verdict}] {r.text} (measured {r.measured}; expected {r.expected})"
            )
        return "\n".join(lines)

    def _repr_html_(self) -> str:
        e = html.escape
        n, f = len(self.records), len(self.failed)
        rows = []
        for r in self.records:
            verdict = (
                "held"
                if r.held
                else '<strong style="color: #b34700;">does not hold</strong>'
            )
            rows.append(
                f"<tr><td>{e(r.text)}</td><td>{e(r.measured)}</td>"
                f"<td>{e(r.expected)}</td><td>{verdict}</td></tr>"
            )
        head = (
            f"<p><strong>{n - f} of {n} claims of this chapter hold.</strong>"
            + (f" {f} do not hold for the current parameters." if f else "")
            + "</p>"
        )
        return (
            head + '<table class="cn-claims"><caption>Every claim checked in this '
            "chapter, with what was measured and what the text expects</caption>"
            "<thead><tr><th>claim</th><th>measured</th><th>expected</th>"
            "<th>verdict</th></tr></thead><tbody>" + "".join(rows) + "</tbody></table>"
        )


def claims_summary() -> _Summary:
    """Every claim checked so far in this kernel, each with held / does not hold.

    Display the result (make it a cell's last expression). In strict mode it also
    raises :class:`ClaimFailed` if any recorded claim does not hold, so a claim
    whose failure was caught by the notebook still fails the run.
    """
    __tracebackhide__ = True
    summary = _Summary(claims_so_far())
    if summary.failed and is_strict():
        raise ClaimFailed(
            f"{len(summary.failed)} claims do not hold: "
            + "; ".join(r.text for r in summary.failed)
        )
    return summary
