"""The MIP solver every tool uses: HiGHS through PuLP, created here so that all solves in a process agree on HiGHS's
thread count.

HiGHS runs its solves on one scheduler per process, started by the first solve with that solve's thread count; a
later solve that asks for another count is refused (PuLP reports it as "Not Solved"). The browser's job worker runs
DeltaLCA comparisons and ScrapPack strip searches in one process: when the first asked for the default and the
second for one thread, every strip search found nothing. One thread for all: the models are small (a strip search's
second thread doubled its CPU for no gain in wall time: Etsy bag, automatic Log Cabin 9.3 → 4.9 CPU s).
"""

from __future__ import annotations

from typing import Any

__all__ = ["HIGHS_THREADS", "highs"]

HIGHS_THREADS = 1


def highs(**options: Any) -> Any:  # noqa: ANN401 - pulp has no type hints
    """A ``pulp.HiGHS`` solver with ``options`` (``msg``, ``timeLimit``, ``gapAbs``, HiGHS options such as
    ``presolve``) and the process-wide thread count; check ``.available()`` before use."""
    import pulp

    return pulp.HiGHS(threads=HIGHS_THREADS, **options)
