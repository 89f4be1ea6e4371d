"""A notebook downloaded from the book runs after the one documented install.

The README and every notebook page (book/_ext/download_note.py, ``INSTALL``) give one
command, to run in the folder of a clone or an unpacked archive of the repository::

    python3 -m pip install ".[lab]"

This test does it as a reader would, away from the repository: it copies the
repository's tracked files (what a clone or an archive holds) into a temporary
folder, creates a NEW virtual environment (no system site packages, nothing from
.venv/), puts it first on ``PATH`` as ``activate`` does, and runs exactly that command
through the shell in the copied folder. pip resolves every dependency itself, from the
package registry and pip's cache, as it would for the reader (the book's pins of
environment.txt are not imposed). Then a downloaded notebook, in another folder,
runs to its end under that environment's Jupyter (``jupyter nbconvert --execute``, in
the reader's environment: none of the test's MPLBACKEND or CN_STRICT_CLAIMS): every
cell runs without an error and draws its figures, as many as the book's page shows.

The notebook is chapter 4 (one of the fastest). It is the copy the book's download
button serves (``_sources/notebooks/...`` of the HTML build) when the book is built,
else the committed notebook, which has the same cells.

Cost (measured, warm pip cache, 2 cores): 76 s, nearly all of it the install.
"""

from __future__ import annotations

import importlib.util
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK = "04-non-uniqueness.ipynb"
TIMEOUT = 900  # s, the install on a loaded machine


def _documented_command() -> str:
    spec = importlib.util.spec_from_file_location(
        "download_note", ROOT / "book" / "_ext" / "download_note.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.INSTALL


def _tracked_files() -> list[str]:
    out = subprocess.run(
        ["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, text=True, check=True
    )
    return [f for f in out.stdout.split("\0") if f]


def test_the_readme_and_the_pages_give_the_same_command():
    command = _documented_command()
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert command in readme, f"README.md does not give {command!r}"
    assert "<URL" not in readme, "README.md still has a placeholder URL"
    installs = [ln for ln in readme.splitlines() if "pip install" in ln]
    assert installs and all(command in ln for ln in installs), (
        f"README.md gives other install commands than {command!r}: {installs}"
    )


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
    # a reader's shell: not the test's (make test-install sets MPLBACKEND=Agg, which
    # would draw no figure in the notebook, and CN_STRICT_CLAIMS)
    drop = ("PYTHONPATH", "VIRTUAL_ENV", "MPLBACKEND", "CN_STRICT_CLAIMS")
    env = {k: v for k, v in os.environ.items() if k not in drop}
    # what `source venv/bin/activate` does
    env["VIRTUAL_ENV"] = str(venv)
    env["PATH"] = f"{venv / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    install = subprocess.run(
        _documented_command(),
        shell=True,
        cwd=clone,
        env=env,
        capture_output=True,
        text=True,
        timeout=TIMEOUT,
    )
    assert install.returncode == 0, install.stderr[-3000:]

    python = venv / "bin" / "python"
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
        ["jupyter", "nbconvert", "--to", "notebook", "--execute",
         "--ExecutePreprocessor.timeout=300", "--output", "executed.ipynb", NOTEBOOK],
        cwd=work, env=env, capture_output=True, text=True, timeout=TIMEOUT,
    )  # fmt: skip
    assert run.returncode == 0, run.stderr[-3000:]
    assert shutil.which("jupyter", path=env["PATH"]) == str(venv / "bin" / "jupyter")
    executed = _code_cells(work / "executed.ipynb")
    assert all(c["execution_count"] for c in executed), "a code cell did not run"
    assert not [
        o for c in executed for o in c["outputs"] if o["output_type"] == "error"
    ]
    # the figures are drawn (the kernel's inline backend), as many as the book shows
    figures = _figures(executed)
    assert figures > 0, "the notebook drew no figure"
    served_figures = _figures(_code_cells(work / NOTEBOOK))
    if served_figures:  # the served copy is the book's executed notebook
        assert figures == served_figures, (figures, served_figures)


def _code_cells(path: Path) -> list[dict]:
    nb = json.loads(path.read_text(encoding="utf-8"))
    return [c for c in nb["cells"] if c["cell_type"] == "code"]


def _figures(cells: list[dict]) -> int:
    return sum("image/png" in o.get("data", {}) for c in cells for o in c["outputs"])
