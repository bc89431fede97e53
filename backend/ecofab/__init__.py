"""ecofab: design tools that help people make things with less waste.

The package is a library first: each tool (``lca``, ``knit``, ``hacks``, ``scraps``) keeps its
method in plain Python modules, and the web application (:func:`ecofab.app.create_app`) and the
job queue (:mod:`ecofab.jobs`) are thin adapters over it.
"""

import os
from typing import Any

#: threads of the numeric libraries (OpenBLAS, OpenMP, MKL), set once for every entry point — the command line, the
#: server, the job workers and the benchmarks — before numpy is first imported: our matrices are small (tens of
#: rows), and on a busy 2-core machine OpenBLAS's spinning threads cost 3–11× the CPU of one thread with no gain in
#: wall time (the reading nook 13.0 → 3.2 CPU s). A user's own setting of these variables is kept.
NUMERIC_THREADS = "1"
for _variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_variable, NUMERIC_THREADS)

TOOLS: tuple[str, ...] = ("lca", "knit", "hacks", "scraps")

__all__ = ["NUMERIC_THREADS", "TOOLS", "__version__"]


def __getattr__(name: str) -> Any:
    # the version is read from the installed metadata only when asked: importlib.metadata costs ~50 ms, a tenth of
    # a whole `ecofab lca compare`
    if name == "__version__":
        from importlib.metadata import PackageNotFoundError, version

        try:
            value = version("ecofab")
        except PackageNotFoundError:  # running from a source tree that was never installed
            value = "0.0.0+source"
        globals()["__version__"] = value
        return value
    raise AttributeError(f"module 'ecofab' has no attribute {name!r}")
