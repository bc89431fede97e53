"""ecofab: design tools that help people make things with less waste.

The package is a library first: each tool (``lca``, ``knit``, ``hacks``, ``scraps``) keeps its
method in plain Python modules, and the web application (:func:`ecofab.app.create_app`) and the
job queue (:mod:`ecofab.jobs`) are thin adapters over it.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("ecofab")
except PackageNotFoundError:  # running from a source tree that was never installed
    __version__ = "0.0.0+source"

TOOLS: tuple[str, ...] = ("lca", "knit", "hacks", "scraps")

__all__ = ["TOOLS", "__version__"]
