"""A notebook downloaded from the book runs after the one documented install.

The README and every notebook page (book/_ext/download_note.py) give one command::

    python3 -m pip install "./control-notebooks[lab]"     # or ... @ git+<URL>

This test does it as a reader would, away from the repository: it copies the
repository's tracked files (a clone's content) into a temporary folder, creates a NEW
virtual environment there (no system site packages, nothing from .venv/), runs that
command in it, and executes a downloaded notebook in another folder with that
environment's Jupyter. pip resolves every dependency itself, from the package registry
and pip's own cache (nothing is copied from .venv/); ``--constraint environment.txt``
only pins the versions to the book's, so that the run is the book's run.

The notebook is chapter 4 (one of the fastest). It is the copy the book's download
button serves (``_sources/notebooks/...`` of the HTML build) when the book is built,
else the committed notebook, which has the same cells.

Cost: a fresh environment with numpy, scipy, cvxpy, sympy, matplotlib and JupyterLab,
from pip's cache: about a minute; the notebook: a few seconds.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK = "04-non-uniqueness.ipynb"
TIMEOUT = 900  # s, the install on a loaded machine


def _tracked_files() -> list[str]:
    out = subprocess.run(
        ["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, text=True, check=True
    )
    return [f for f in out.stdout.split("\0") if f]


@pytest.mark.slow
@pytest.mark.install
def test_a_downloaded_notebook_runs_after_the_documented_install(tmp_path):
    if shutil.which("git") is None:
        pytest.fail("git is needed to list the repository's files")
    clone = tmp_path / "control-notebooks"
    for name in _tracked_files():
        src = ROOT / name
        if src.is_symlink() or not src.is_file():
            continue  # book/notebooks, the link to the build
        dst = clone / name
        dst.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, dst)

    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    python = venv / "bin" / "python"
    env = {
        k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")
    }
    env["MPLBACKEND"] = "Agg"
    install = subprocess.run(
        [str(python), "-m", "pip", "install", "--quiet", "--disable-pip-version-check",
         "--constraint", str(clone / "environment.txt"), "./control-notebooks[lab]"],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=TIMEOUT,
    )  # fmt: skip
    assert install.returncode == 0, install.stderr[-3000:]

    work = tmp_path / "downloads"
    work.mkdir()
    served = ROOT / "book" / "_build" / "html" / "_sources" / "notebooks" / NOTEBOOK
    shutil.copy(served if served.is_file() else ROOT / "notebooks" / NOTEBOOK, work)
    where = subprocess.run(
        [str(python), "-c", "import helpers; print(helpers.__file__)"],
        cwd=work, env=env, capture_output=True, text=True, check=True,
    ).stdout.strip()  # fmt: skip
    assert Path(where).is_relative_to(venv), f"helpers imported from {where}"
    run = subprocess.run(
        [str(python), "-m", "jupyter", "nbconvert", "--to", "notebook", "--execute",
         "--ExecutePreprocessor.timeout=300", "--output", "executed.ipynb", NOTEBOOK],
        cwd=work, env=env, capture_output=True, text=True, timeout=TIMEOUT,
    )  # fmt: skip
    assert run.returncode == 0, run.stderr[-3000:]
    assert (work / "executed.ipynb").stat().st_size > (work / NOTEBOOK).stat().st_size
