"""The committed notebooks are clean sources: no outputs, NN-slug names, in the book."""

import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))


def test_there_are_notebooks():
    assert NOTEBOOKS, "notebooks/ holds no .ipynb"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_no_outputs_or_execution_counts(path):
    nb = json.loads(path.read_text(encoding="utf-8"))
    dirty = [
        i
        for i, c in enumerate(nb["cells"])
        if c["cell_type"] == "code"
        and (c.get("outputs") or c.get("execution_count") is not None)
    ]
    assert not dirty, (
        f"{path.name}: code cells {dirty} carry outputs or execution counts; "
        "clear them before committing"
    )


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_name_title_and_kernel(path):
    assert re.fullmatch(r"\d{2}-[a-z0-9]+(-[a-z0-9]+)*\.ipynb", path.name), (
        f"{path.name} is not NN-short-slug.ipynb"
    )
    nb = json.loads(path.read_text(encoding="utf-8"))
    first = nb["cells"][0]
    assert first["cell_type"] == "markdown" and "".join(
        first["source"]
    ).lstrip().startswith("# "), (
        f"{path.name}: the first cell must be a markdown title '# ...'"
    )
    assert nb["metadata"].get("kernelspec", {}).get("name") == "python3", (
        f"{path.name}: kernelspec must be python3"
    )
    # The title is also shown in the navigation of every page, where TeX is not typeset
    # (a page without math of its own loads no MathJax): write it in Unicode.
    title = "".join(first["source"]).lstrip().split("\n")[0]
    assert "$" not in title and "\\" not in title, (
        f"{path.name}: no TeX in the title (use Unicode): {title!r}"
    )


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_listed_in_table_of_contents(path):
    toc = (ROOT / "book" / "_toc.yml").read_text(encoding="utf-8")
    assert f"notebooks/{path.stem}" in toc, (
        f"{path.name} is not in book/_toc.yml, so the book would not show it"
    )


def test_the_clean_check_can_fail(tmp_path):
    # guard against a vacuous check: a notebook with an output must be reported
    bad = {
        "cells": [
            {
                "cell_type": "code",
                "execution_count": 3,
                "outputs": [{"output_type": "stream"}],
                "source": "1",
                "metadata": {},
            }
        ],
        "metadata": {},
        "nbformat": 4,
        "nbformat_minor": 5,
    }
    p = tmp_path / "99-bad.ipynb"
    p.write_text(json.dumps(bad))
    with pytest.raises(AssertionError, match="carry outputs"):
        test_no_outputs_or_execution_counts(p)
