"""``ecofab knit …`` run in the test's own process: ``ecofab.cli.main`` is what ``python -m ecofab.cli`` runs, so the
exit code, standard output and standard error are the command's, without a new interpreter importing the knit
libraries again for every call (about 2 CPU-seconds each on the CI machine; the knit tests made 15 such calls).
Whether the real command line starts, exits 2 with one line and leaves nothing running is tests/integration's."""

from __future__ import annotations

import contextlib
import io
import subprocess

from ecofab.cli import main


def knit_cli(*args: str) -> subprocess.CompletedProcess[str]:
    """``ecofab knit <args>``: its exit code and what it wrote, as ``subprocess.run(..., text=True)`` gives them. An
    exception the command does not turn into an exit code propagates (as a traceback would end the process)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(["knit", *args])
        except SystemExit as stop:  # argparse's usage errors: 2, as the process would exit
            code = stop.code if isinstance(stop.code, int) else 1
    return subprocess.CompletedProcess(["ecofab", "knit", *args], code, out.getvalue(), err.getvalue())
