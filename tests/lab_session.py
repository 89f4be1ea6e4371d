"""Drive JupyterLab in headless Chromium as a student does: open, Run All, edit, re-run.

:func:`lab_server` starts JupyterLab from the running interpreter's environment
(``.venv``) on a temporary copy of ``notebooks/``, on 127.0.0.1, with the
environment of ``make lab`` (``CN_STRICT_CLAIMS`` unset: a false claim is a note).
:func:`run_all` opens one notebook in the Lab UI, runs the command behind the menu
item Run ▸ Run All Cells, waits until the kernel is idle and every cell has run,
and reports what a student would see: error outputs, images, claim notes, whether
the last cell ran, and the time Run All took. :func:`edit_parameters` changes the
source of the cell tagged ``parameters`` in the open notebook, as a student
typing in it would.

Used by ``tests/test_lab_browser.py`` and by ``make bench`` (Run All times).
"""

from __future__ import annotations

import contextlib
import os
import secrets
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
# Headless Chromium for every browser test (the book, the explorers, JupyterLab): no
# request can leave the machine: names do not resolve, and anything that is not the
# loopback address goes to a proxy that does not exist. (book/_ext/pdf_book.py, build
# code, keeps its own copy: the build does not import the tests.)
ARGS = [
    "--host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE 127.0.0.1",
    "--proxy-server=http://127.0.0.1:9",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-extensions",
    "--disable-dev-shm-usage",
    "--disable-gpu",
    "--no-first-run",
    "--no-default-browser-check",
    "--no-pings",
    "--disable-quic",
]

__all__ = ["LabRun", "lab_server", "chromium_path", "run_all", "edit_parameters"]


@dataclass(frozen=True)
class LabRun:
    notebook: str
    seconds: float  # Run All, from the command to the kernel idle with every cell run
    cells: int  # code cells
    executed: int  # code cells with an execution count
    errors: list[str]  # error outputs (ename: evalue)
    images: int  # image outputs shown
    notes: int  # claim notes shown ("does not hold for your parameters")
    last_cell_ran: bool


def chromium_path() -> str | None:
    for p in (
        os.environ.get("CN_CHROMIUM"),
        "/usr/bin/chromium",
        shutil.which("chromium"),
    ):
        if p and os.access(p, os.X_OK):
            return p
    return None


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@contextlib.contextmanager
def lab_server(notebooks: list[str]) -> Iterator[tuple[str, str, Path]]:
    """JupyterLab on a temporary copy of ``notebooks``: yields (base, token, dir)."""
    tmp = Path(tempfile.mkdtemp(prefix="cn-lab-"))
    for name in notebooks:
        shutil.copy(ROOT / "notebooks" / name, tmp / name)
    port, token = _free_port(), secrets.token_hex(16)
    env = {k: v for k, v in os.environ.items() if k != "CN_STRICT_CLAIMS"}
    env.pop("MPLBACKEND", None)  # the kernel's inline backend, as in `make lab`
    env["JUPYTER_RUNTIME_DIR"] = str(tmp / ".runtime")
    env["JUPYTER_CONFIG_DIR"] = str(tmp / ".config")
    env["JUPYTERLAB_WORKSPACES_DIR"] = str(tmp / ".workspaces")
    cmd = [
        sys.executable, "-m", "jupyterlab",
        "--no-browser", f"--port={port}", "--ip=127.0.0.1", "--allow-root",
        f"--ServerApp.token={token}", f"--notebook-dir={tmp}",
        "--LabApp.expose_app_in_browser=True",
        "--ServerApp.disable_check_xsrf=False",
        "--LabApp.news_url=", "--LabApp.check_for_updates_class="
        "jupyterlab.NeverCheckForUpdate",
    ]  # fmt: skip
    log = open(tmp / "lab.log", "wb")  # noqa: SIM115 - closed below
    proc = subprocess.Popen(cmd, cwd=tmp, env=env, stdout=log, stderr=subprocess.STDOUT)
    base = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 90
        while True:
            try:
                urllib.request.urlopen(f"{base}/api/status?token={token}", timeout=2)
                break
            except OSError:
                if proc.poll() is not None or time.monotonic() > deadline:
                    raise RuntimeError(
                        "JupyterLab did not start:\n"
                        + (tmp / "lab.log").read_text(errors="replace")[-3000:]
                    ) from None
                time.sleep(0.3)
        yield base, token, tmp
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            proc.kill()
        log.close()
        shutil.rmtree(tmp, ignore_errors=True)


_STATE = """() => {
  const app = window.jupyterapp;
  const w = app.shell.currentWidget;
  if (!w || !w.content || !w.sessionContext) return null;
  const kernel = w.sessionContext.session && w.sessionContext.session.kernel;
  const cells = [];
  for (const cell of w.content.widgets) {
    if (cell.model.type !== 'code') continue;
    const outs = cell.model.outputs.toJSON();
    cells.push({
      count: cell.model.executionCount,
      errors: outs.filter(o => o.output_type === 'error')
                  .map(o => o.ename + ': ' + o.evalue),
      images: outs.filter(o => o.data && (o.data['image/png'] ||
                  String(o.data['text/html'] || '').includes('data:image/png;base64,')))
                  .length,
      notes: outs.filter(o => o.data && String(o.data['text/html'] || '')
                  .includes('does not hold for your parameters')).length,
    });
  }
  return {status: kernel ? kernel.status : 'none',
          busy: document.querySelectorAll('.jp-InputPrompt').length &&
                Array.from(document.querySelectorAll('.jp-InputPrompt'))
                  .some(p => p.textContent.includes('*')),
          cells};
}"""


def _open(page, base: str, token: str, name: str, timeout: float) -> None:
    page.goto(f"{base}/lab/tree/{name}?token={token}", wait_until="load")
    page.wait_for_function(
        """name => window.jupyterapp && window.jupyterapp.shell.currentWidget &&
           window.jupyterapp.shell.currentWidget.context &&
           window.jupyterapp.shell.currentWidget.context.path.endsWith(name) &&
           window.jupyterapp.shell.currentWidget.sessionContext.session &&
           window.jupyterapp.shell.currentWidget.sessionContext.session.kernel &&
           window.jupyterapp.shell.currentWidget.sessionContext.session.kernel
             .status === 'idle'""",
        arg=name,
        timeout=timeout * 1000,
    )


def run_all(
    page, base: str, token: str, name: str, timeout: float = 240.0, reopen: bool = True
) -> LabRun:
    """Open ``name`` (unless already open) and Run All Cells; wait; report."""
    if reopen:
        _open(page, base, token, name, timeout)
    t0 = time.perf_counter()
    page.evaluate("() => window.jupyterapp.commands.execute('notebook:run-all-cells')")
    page.wait_for_function(
        f"""() => {{ const s = ({_STATE})();
            return s && s.status === 'idle' && !s.busy && s.cells.length &&
                   s.cells.every(c => c.count !== null); }}""",
        timeout=timeout * 1000,
        polling=250,
    )
    seconds = time.perf_counter() - t0
    state = page.evaluate(_STATE)
    cells = state["cells"]
    return LabRun(
        notebook=name,
        seconds=seconds,
        cells=len(cells),
        executed=sum(c["count"] is not None for c in cells),
        errors=[e for c in cells for e in c["errors"]],
        images=sum(c["images"] for c in cells),
        notes=sum(c["notes"] for c in cells),
        last_cell_ran=cells[-1]["count"] is not None and not cells[-1]["errors"],
    )


def edit_parameters(page, find: str, replace: str) -> None:
    """Replace ``find`` by ``replace`` in the open notebook's cell tagged parameters,
    clear every output, and restart the kernel (Kernel ▸ Restart, as a student
    would before Run All)."""
    done = page.evaluate(
        """([find, replace]) => {
        const w = window.jupyterapp.shell.currentWidget;
        for (const cell of w.content.widgets) {
          const tags = cell.model.getMetadata('tags') || [];
          if (cell.model.type === 'code' && tags.includes('parameters')) {
            const src = cell.model.sharedModel.getSource();
            if (src.includes(find)) {
              cell.model.sharedModel.setSource(src.replace(find, replace));
              return true;
            }
          }
        }
        return false;
      }""",
        [find, replace],
    )
    if not done:
        raise ValueError(f"{find!r} not found in the cell tagged 'parameters'")
    page.evaluate(
        """async () => {
        const w = window.jupyterapp.shell.currentWidget;
        for (const cell of w.content.widgets)
          if (cell.model.type === 'code') { cell.model.outputs.clear();
                                            cell.model.executionCount = null; }
        await w.sessionContext.session.kernel.restart();
      }"""
    )
    page.wait_for_function(
        """() => window.jupyterapp.shell.currentWidget.sessionContext.session.kernel
             .status === 'idle'""",
        timeout=60_000,
    )
