"""Every chapter is built to survive a reader's edit (issue "Change it and see").

Read from the committed sources (and, for figures, from the executed copies that
``make test-notebooks`` writes before the unit tests run):

* every claim goes through ``helpers.claims.claim``: no bare ``assert``, no
  notebook-local ``check()``; the last code cell is ``claims_summary()``;
* the adjustable inputs are set in a code cell tagged ``parameters``;
* each "Solution to N" is code (a cell tagged ``solution``, folded with
  ``hide-cell``) that does not rebind a name the chapter defined before it, so the
  checks after it still see the chapter's own values;
* each figure has a caption and alt text that say what it shows;
* each notebook has a list of student edits, ``tests/edits/NN-slug.json``.
"""

from __future__ import annotations

import ast
import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("[0-9][0-9]-*.ipynb"))
EXECUTED = ROOT / "book" / "_build" / "executed"
ids = [p.stem for p in NOTEBOOKS]


def _cells(path: Path) -> list[dict]:
    return json.loads(path.read_text(encoding="utf-8"))["cells"]


def _src(cell: dict) -> str:
    s = cell["source"]
    return s if isinstance(s, str) else "".join(s)


def _tags(cell: dict) -> list[str]:
    return cell.get("metadata", {}).get("tags", [])


def _code(path: Path) -> list[tuple[int, dict, ast.Module]]:
    out = []
    for i, c in enumerate(_cells(path)):
        if c["cell_type"] != "code":
            continue
        text = "\n".join(
            "pass" if ln.lstrip().startswith(("%", "!")) else ln
            for ln in _src(c).splitlines()
        )
        out.append((i, c, ast.parse(text)))
    return out


def _bound_names(tree: ast.Module) -> set[str]:
    """Names a cell binds at its top level (assignments, loops, defs, imports)."""
    names: set[str] = set()

    def targets(node: ast.AST) -> None:
        if isinstance(node, ast.Name):
            names.add(node.id)
        elif isinstance(node, (ast.Tuple, ast.List)):
            for elt in node.elts:
                targets(elt)
        elif isinstance(node, ast.Starred):
            targets(node.value)

    for node in tree.body:
        if isinstance(node, ast.Assign):
            for t in node.targets:
                targets(t)
        elif isinstance(node, (ast.AugAssign, ast.AnnAssign)):
            targets(node.target)
        elif isinstance(node, (ast.For, ast.AsyncFor)):
            targets(node.target)
        elif isinstance(node, (ast.With, ast.AsyncWith)):
            for item in node.items:
                if item.optional_vars is not None:
                    targets(item.optional_vars)
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            for a in node.names:
                names.add((a.asname or a.name).split(".")[0])
    return names


@pytest.mark.parametrize("path", NOTEBOOKS, ids=ids)
def test_claims_go_through_helpers_claims(path: Path) -> None:
    asserts, local_check, calls = [], [], 0
    for i, _c, tree in _code(path):
        for node in ast.walk(tree):
            if isinstance(node, ast.Assert):
                asserts.append((i, node.lineno))
            if isinstance(node, ast.FunctionDef) and node.name == "check":
                local_check.append(i)
            if (
                isinstance(node, ast.Call)
                and isinstance(node.func, ast.Name)
                and node.func.id == "claim"
            ):
                calls += 1
    assert not asserts, (
        f"{path.name}: bare assert at (cell, line) {asserts}; use claim()"
    )
    assert not local_check, f"{path.name}: cells {local_check} define their own check()"
    assert calls >= 5, f"{path.name}: only {calls} claim() calls"
    last = _code(path)[-1][1]
    assert _src(last).strip() == "claims_summary()", (
        f"{path.name}: the last code cell must be claims_summary(); "
        f"it is {_src(last)!r}"
    )


@pytest.mark.parametrize("path", NOTEBOOKS, ids=ids)
def test_parameters_cell(path: Path) -> None:
    params = [i for i, c, _t in _code(path) if "parameters" in _tags(c)]
    assert params, f"{path.name}: no code cell tagged 'parameters'"
    for i, _c, tree in _code(path):
        if i in params:
            assert _bound_names(tree), f"{path.name}: parameters cell {i} sets nothing"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=ids)
def test_solutions_are_code_that_keeps_the_chapter_names(path: Path) -> None:
    cells = _cells(path)
    for i, c in enumerate(cells):
        if c["cell_type"] == "markdown" and re.search(
            r"^#+\s*Solution to", _src(c), flags=re.M
        ):
            nxt = cells[i + 1] if i + 1 < len(cells) else None
            assert nxt is not None and nxt["cell_type"] == "code", (
                f"{path.name}: markdown cell {i} ({_src(c).splitlines()[0]!r}) is not "
                "followed by its solution code"
            )
            assert {"solution", "hide-cell"} <= set(_tags(nxt)), (
                f"{path.name}: cell {i + 1} must be tagged solution and hide-cell"
            )
    defined: set[str] = set()
    for i, c, tree in _code(path):
        bound = _bound_names(tree)
        if "solution" in _tags(c):
            clash = sorted(bound & defined)
            assert not clash, (
                f"{path.name}: solution cell {i} rebinds {clash}, which the chapter "
                "defined before; use fresh names so the checks after it are unchanged"
            )
        else:
            defined |= bound


def test_rebinding_check_can_fail(tmp_path: Path) -> None:
    nb = {
        "cells": [
            {"cell_type": "code", "metadata": {}, "source": "U_MAX = 1.5"},
            {"cell_type": "markdown", "metadata": {}, "source": "### Solution to 1"},
            {
                "cell_type": "code",
                "metadata": {"tags": ["solution", "hide-cell"]},
                "source": "U_MAX = 3.0",
            },
        ],
        "metadata": {},
        "nbformat": 4,
        "nbformat_minor": 5,
    }
    p = tmp_path / "99-x.ipynb"
    p.write_text(json.dumps(nb))
    with pytest.raises(AssertionError, match=r"rebinds \['U_MAX'\]"):
        test_solutions_are_code_that_keeps_the_chapter_names(p)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=ids)
def test_student_edits_listed(path: Path) -> None:
    edits = ROOT / "tests" / "edits" / f"{path.stem}.json"
    assert edits.exists(), f"{path.name}: no {edits.relative_to(ROOT)}"
    items = json.loads(edits.read_text(encoding="utf-8"))
    assert len(items) >= 3, f"{edits.name}: at least three edits a student would make"
    assert any(e["falsifies"] for e in items), (
        f"{edits.name}: no edit falsifies a claim"
    )
    for e in items:
        assert set(e) == {"what", "find", "replace", "falsifies"}, e


def _words(text: str) -> int:
    return len(re.findall(r"[A-Za-zÀ-ÿ]{2,}", text))


@pytest.mark.parametrize("path", NOTEBOOKS, ids=ids)
def test_figures_have_captions_and_alt_text(path: Path) -> None:
    executed = EXECUTED / path.name
    if not executed.exists():
        pytest.skip("no executed copy: run make test-notebooks first (make test does)")
    missing = []
    for i, c in enumerate(_cells(executed)):
        if c["cell_type"] != "code":
            continue
        images = [o for o in c.get("outputs", []) if "image/png" in o.get("data", {})]
        if not images:
            continue
        meta = c.get("metadata", {}).get("mystnb", {})
        caption = meta.get("figure", {}).get("caption", "")
        alt = meta.get("image", {}).get("alt", "")
        if _words(caption) < 5 or _words(alt) < 8 or "/" in alt.split()[0]:
            missing.append(i)
    assert not missing, (
        f"{path.name}: figure cells {missing} lack a caption (5+ words) or alt text "
        "(8+ words saying what the figure shows)"
    )
