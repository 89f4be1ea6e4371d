"""book/_ext/executed_notebooks.py: the book only shows notebooks whose every cell ran.

Two tiny notebooks, one good and one whose second cell raises, go through both paths
that write executed copies: nbval with the plugin (what ``make test-notebooks`` runs)
and the script (what ``make book`` runs for a stale copy).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

ROOT = Path(__file__).resolve().parents[1]
EXT = ROOT / "book" / "_ext"
RUNNER = EXT / "executed_notebooks.py"

pytestmark = pytest.mark.slow


def _notebook(path: Path, *sources: str) -> Path:
    nb = new_notebook(
        cells=[new_markdown_cell("# t")] + [new_code_cell(s) for s in sources]
    )
    nb.metadata["kernelspec"] = {
        "name": "python3",
        "display_name": "Python 3",
        "language": "python",
    }
    nbformat.write(nb, path)
    return path


@pytest.fixture()
def notebooks(tmp_path: Path) -> tuple[Path, Path, Path]:
    src = tmp_path / "src"
    src.mkdir()
    good = _notebook(src / "good.ipynb", "x = 6 * 7\nprint('x is', x)", "x + 1")
    bad = _notebook(
        src / "bad.ipynb",
        "print('first')",
        "raise RuntimeError('second cell fails')",
        "print('third')",
    )
    return good, bad, tmp_path / "out"


def _env(out: Path) -> dict[str, str]:
    env = dict(
        os.environ, CN_EXECUTED_DIR=str(out), PYTHONPATH=str(EXT), MPLBACKEND="Agg"
    )
    return env


def _outputs(path: Path) -> list[list[dict]]:
    nb = nbformat.read(path, as_version=4)
    nbformat.validate(nb)
    return [c.outputs for c in nb.cells if c.cell_type == "code"]


def test_nbval_plugin_keeps_outputs_of_passing_notebooks_only(notebooks) -> None:
    good, bad, out = notebooks
    out.mkdir()
    (out / "bad.ipynb").write_text("stale copy from an earlier run")
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "pytest",
            "-p",
            "executed_notebooks",
            "--nbval-lax",
            "-q",
            "-p",
            "no:cacheprovider",
            str(good),
            str(bad),
        ],
        cwd=good.parent,
        env=_env(out),
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 1, run.stdout + run.stderr  # bad.ipynb's second cell fails
    assert "1 failed" in run.stdout, run.stdout
    assert not (out / "bad.ipynb").exists(), (
        "a failing notebook must leave no executed copy"
    )
    first, second = _outputs(out / "good.ipynb")
    assert first[0]["output_type"] == "stream" and first[0]["text"] == "x is 42\n"
    assert (
        second[0]["output_type"] == "execute_result"
        and second[0]["data"]["text/plain"] == "43"
    )


def test_plain_nbval_writes_nothing(monkeypatch, tmp_path: Path) -> None:
    # Without CN_EXECUTED_DIR (a reader's own `pytest --nbval-lax`) no cell has a
    # target, so none of the hooks writes or deletes anything.
    sys.path.insert(0, str(EXT))
    try:
        import executed_notebooks as plugin
    finally:
        sys.path.remove(str(EXT))

    class Parent:
        nb = new_notebook()
        fspath = tmp_path / "x.ipynb"

    class Cell:
        cell_num, parent = 0, Parent()

    monkeypatch.setenv("CN_EXECUTED_DIR", str(tmp_path / "out"))
    assert (
        plugin._target(Cell()) == tmp_path / "out" / "x.ipynb"
    )  # the check below can fail
    monkeypatch.delenv("CN_EXECUTED_DIR")
    assert plugin._target(Cell()) is None
    assert plugin._target(object()) is None  # not an nbval cell


def test_script_writes_executed_copy_or_fails(notebooks) -> None:
    good, bad, out = notebooks
    ok = subprocess.run(
        [sys.executable, str(RUNNER), str(good), str(out / "good.ipynb")],
        env=_env(out),
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert ok.returncode == 0, ok.stderr
    assert _outputs(out / "good.ipynb")[1][0]["data"]["text/plain"] == "43"
    fail = subprocess.run(
        [sys.executable, str(RUNNER), str(bad), str(out / "bad.ipynb")],
        env=_env(out),
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert fail.returncode == 1
    assert "second cell fails" in fail.stderr
    assert not (out / "bad.ipynb").exists()


# A false claim made through helpers.claims (no bare assert) fails both strict paths,
# and in an interactive kernel (CN_STRICT_CLAIMS unset) the notebook runs to its end.
FALSE_CLAIM = (
    "from helpers.claims import claim, claims_summary\n"
    "claim('the step limit is 225 ms', 0.214, close_to=0.225, rtol=0.01, unit='s')"
)
AFTER = "print('the last cell ran')"


@pytest.fixture()
def false_claim(tmp_path: Path) -> tuple[Path, Path]:
    src = tmp_path / "src"
    src.mkdir()
    nb = _notebook(src / "claim.ipynb", FALSE_CLAIM, AFTER, "claims_summary()")
    return nb, tmp_path / "out"


def _strict(out: Path, strict: bool) -> dict[str, str]:
    env = _env(out)
    env.pop("CN_STRICT_CLAIMS", None)
    if strict:
        env["CN_STRICT_CLAIMS"] = "1"
    return env


def test_false_claim_fails_nbval_and_the_book_script(false_claim) -> None:
    nb, out = false_claim
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "pytest",
            "-p",
            "executed_notebooks",
            "--nbval-lax",
            "-q",
            "-p",
            "no:cacheprovider",
            str(nb),
        ],
        cwd=nb.parent,
        env=_strict(out, True),
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 1, run.stdout + run.stderr
    assert "ClaimFailed" in run.stdout and "the step limit is 225 ms" in run.stdout
    assert not (out / "claim.ipynb").exists()
    book = subprocess.run(
        [sys.executable, str(RUNNER), str(nb), str(out / "claim.ipynb")],
        env=_strict(out, True),
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert book.returncode == 1
    assert "measured 0.214 s, expected ≈ 0.225 s (± 1 %)" in book.stderr
    assert not (out / "claim.ipynb").exists()


def test_false_claim_is_a_note_in_an_interactive_kernel(false_claim) -> None:
    nb, out = false_claim
    run = subprocess.run(
        [sys.executable, str(RUNNER), str(nb), str(out / "claim.ipynb")],
        env=_strict(out, False),
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr
    claim_out, after, summary = _outputs(out / "claim.ipynb")
    (note,) = [o for o in claim_out if o["output_type"] == "display_data"]
    assert "does not hold for your parameters" in note["data"]["text/html"]
    assert after[0]["text"] == "the last cell ran\n"
    assert summary[0]["data"]["text/plain"].startswith("0 of 1 claims of this chapter")
    assert (
        "[DOES NOT HOLD] the step limit is 225 ms" in summary[0]["data"]["text/plain"]
    )
