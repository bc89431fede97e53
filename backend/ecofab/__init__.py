"""ecofab: design tools that help people make things with less waste.

The package is a library first: each tool (``lca``, ``knit``, ``hacks``, ``scraps``) keeps its
method in plain Python modules, and the web application (:func:`ecofab.app.create_app`) and the
job queue (:mod:`ecofab.jobs`) are thin adapters over it.
"""

from typing import Any

TOOLS: tuple[str, ...] = ("lca", "knit", "hacks", "scraps")

__all__ = ["TOOLS", "__version__"]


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
