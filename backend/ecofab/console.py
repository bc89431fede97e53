"""Terminal plumbing the tool CLIs share."""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["native_stdout_silenced"]


@contextmanager
def native_stdout_silenced() -> Iterator[None]:
    """Silence what native code writes to file descriptor 1 while a CLI works: HiGHS prints its banner there
    when a solver is made, whatever its options, and it must neither mix with ``--json`` output nor clutter the
    terminal. Python's own ``sys.stderr`` (errors, progress) is untouched; the CLI prints its answer after."""
    sys.stdout.flush()
    saved = os.dup(1)
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    os.close(devnull)
    try:
        yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)
