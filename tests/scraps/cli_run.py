"""``ecofab …`` run in the test's own process, as tests/knit/cli_run.py does for the knit commands: ``ecofab.cli.main``
is what ``python -m ecofab.cli`` runs, so the exit code, standard output and standard error are the command's,
without a new interpreter importing the scraps libraries again for every call (colour-science, SciPy, OpenCV,
numba's knapsack: about 2 CPU-seconds a call before any work; the scraps tests made 12 such calls). The command
sees the environment a subprocess would get (no ECOFAB_* variables unless given) and runs in ``cwd`` when given.
Output written below Python (a C library printing to file descriptor 1) is not caught here: the one test that
checks stdout holds nothing but the JSON object runs the real command line (test_cli's ``ecofab_process``)."""

from __future__ import annotations

import contextlib
import io
import os
import subprocess
from collections.abc import Iterator
from pathlib import Path

from ecofab.cli import main


@contextlib.contextmanager
def _environment(env: dict[str, str], cwd: str | Path | None) -> Iterator[None]:
    saved, here = dict(os.environ), os.getcwd()
    for key in [k for k in os.environ if k.startswith("ECOFAB_")]:
        del os.environ[key]
    os.environ.update(env)
    try:
        if cwd is not None:
            os.chdir(cwd)
        yield
    finally:
        os.chdir(here)
        os.environ.clear()
        os.environ.update(saved)


def ecofab(*args: str, cwd: str | Path | None = None, env: dict[str, str] | None = None
           ) -> subprocess.CompletedProcess[str]:
    """``ecofab <args>``: its exit code and what it wrote, as ``subprocess.run(..., text=True)`` gives them. An
    exception the command does not turn into an exit code propagates (as a traceback would end the process)."""
    out, err = io.StringIO(), io.StringIO()
    with _environment(env or {}, cwd), contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(list(args))
        except SystemExit as stop:  # argparse's usage errors: 2, as the process would exit
            code = stop.code if isinstance(stop.code, int) else 1
    return subprocess.CompletedProcess(["ecofab", *args], code, out.getvalue(), err.getvalue())
