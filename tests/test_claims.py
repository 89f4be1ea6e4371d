"""helpers.claims: a false claim fails in strict mode, is a visible note otherwise."""

from __future__ import annotations

import numpy as np
import pytest

from helpers import claims
from helpers.claims import ClaimFailed, claim, claims_summary, strict_claims


@pytest.fixture(autouse=True)
def _fresh():
    claims.reset_claims()
    yield
    claims.reset_claims()


@pytest.mark.parametrize(
    ("measured", "kw", "held"),
    [
        (0.2251, {"close_to": 0.225, "rtol": 0.01}, True),
        (0.214, {"close_to": 0.225, "rtol": 0.01}, False),
        (0.214, {"close_to": 0.225, "atol": 0.02}, True),
        ([-1.0, -0.1], {"below": 0.0}, True),
        ([-1.0, 0.0], {"below": 0.0}, False),
        ([-1.0, 0.0], {"at_most": 0.0}, True),
        (3.0, {"above": 2.0, "below": 4.0}, True),
        (4.0, {"above": 2.0, "below": 4.0}, False),
        (5, {"between": (5, 6)}, True),
        (6.01, {"between": (5, 6)}, False),
        (2.0, {"at_least": 2.0}, True),
        ("saddle", {"equals": "saddle"}, True),
        ("node", {"equals": "saddle"}, False),
        (["saddle", "node"], {"equals": ["saddle", "node"]}, True),
        (np.array(["saddle", "focus"]), {"equals": ["saddle", "node"]}, False),
        (True, {}, True),
        (False, {}, False),
        (np.array([True, False]), {}, False),
    ],
    ids=lambda v: repr(v)[:20],
)
def test_verdicts(measured, kw, held) -> None:
    with strict_claims(False):
        with pytest.warns(UserWarning) if not held else _nothing():
            assert claim("a claim", measured, **kw) is held
    assert claims.claims_so_far()[-1].held is held


class _nothing:
    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False


def test_strict_failure_names_claim_measured_and_expected() -> None:
    with strict_claims(True), pytest.raises(ClaimFailed) as err:
        claim(
            "Euler's step limit is 225 ms", 0.214, close_to=0.225, rtol=0.01, unit="s"
        )
    msg = str(err.value)
    assert "Euler's step limit is 225 ms" in msg
    assert "measured 0.214 s" in msg and "expected ≈ 0.225 s (± 1 %)" in msg
    assert isinstance(
        err.value, AssertionError
    )  # nbval and pytest treat it as an assert


def test_environment_variable_sets_strictness(monkeypatch) -> None:
    monkeypatch.setenv(claims.STRICT_ENV, "1")
    assert claims.is_strict()
    with pytest.raises(ClaimFailed):
        claim("x is positive", -1.0, above=0.0)
    monkeypatch.delenv(claims.STRICT_ENV)
    assert not claims.is_strict()
    with pytest.warns(
        UserWarning, match="does not hold for your parameters: x is positive"
    ):
        assert claim("x is positive", -1.0, above=0.0) is False


def test_array_failure_shows_the_worst_element() -> None:
    with (
        strict_claims(True),
        pytest.raises(
            ClaimFailed, match=r"1 of 3 values fail, e\.g\. 0\.5 at index \(1,\)"
        ),
    ):
        claim("all poles in the left half-plane", [-1.0, 0.5, -2.0], below=0.0)


def test_malformed_claims_raise_in_every_mode() -> None:
    for strict in (True, False):
        with strict_claims(strict):
            with pytest.raises(ValueError, match="needs a tolerance"):
                claim("x is 1", 1.0, close_to=1.0)
            with pytest.raises(ValueError, match="empty range"):
                claim("x in range", 1.0, between=(2, 1))
            with pytest.raises(ValueError, match="only apply to close_to"):
                claim("x small", 1.0, below=2, rtol=0.1)
            with pytest.raises(ValueError, match="text must be"):
                claim("  ", True)


def test_summary_lists_every_claim_and_is_strict() -> None:
    with strict_claims(False):
        claim("first holds", 1.0, below=2.0)
        with pytest.warns(UserWarning):
            claim("second does not", 3.0, below=2.0)
        s = claims_summary()
        text, page = repr(s), s._repr_html_()
    assert text.startswith("1 of 2 claims of this chapter hold.")
    assert "[held] first holds" in text and "[DOES NOT HOLD] second does not" in text
    assert page.count("<tr>") == 3 and "does not hold" in page
    with strict_claims(True), pytest.raises(ClaimFailed, match="second does not"):
        claims_summary()


def test_rerun_replaces_the_verdict() -> None:
    with strict_claims(False):
        with pytest.warns(UserWarning):
            claim("c", False)
        claim("c", True)
    assert [r.held for r in claims.claims_so_far()] == [True]


def test_interactive_note_in_ipython(monkeypatch) -> None:
    shown = []
    import IPython
    import IPython.display

    monkeypatch.setattr(IPython, "get_ipython", lambda: object())
    monkeypatch.setattr(IPython.display, "display", lambda obj: shown.append(obj))
    with strict_claims(False):
        assert claim("gain margin above 6 dB", 4.2, above=6.0, unit="dB") is False
    (note,) = shown
    page = note._repr_html_()
    assert (
        "does not hold for your parameters" in page and "gain margin above 6 dB" in page
    )
    assert (
        "measured <code>4.2 dB</code>" in page
        and "expected <code>&gt; 6 dB</code>" in page
    )


def test_a_claim_about_an_empty_selection_does_not_hold() -> None:
    # "the two poles beyond -1e6 are at -2.3e6": after an edit there may be none; the
    # claim is then false (not a malformed call), in both modes
    poles = np.array([-3.0, -40.0])
    with strict_claims(True), pytest.raises(ClaimFailed, match="nothing"):
        claim("the poles beyond -1e6", poles[poles < -1e6], close_to=-2.3e6, atol=1e5)
    with strict_claims(False), pytest.warns(UserWarning, match="nothing"):
        assert not claim("the poles beyond -1e6", poles[poles < -1e6], below=-1e6)
    with strict_claims(False), pytest.raises(ValueError, match="needs a tolerance"):
        claim("still malformed", [], close_to=1.0)
