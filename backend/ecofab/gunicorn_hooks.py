"""gunicorn settings ``ecofab serve`` adds to its command line (``-c python:ecofab.gunicorn_hooks``).

The app is imported once in gunicorn's master and forked into the web processes (``preload_app``): that is safe
because no tool core is imported to build it (ecofab.lazy) and every database engine drops its parent's
connections in a forked child (ecofab.store.database). Once a web process answers, it loads the tool cores in the
background, so a person's first request to a tool does not wait for SciPy or trimesh to import.
"""

from __future__ import annotations

import os
from typing import Any

preload_app = True


def post_worker_init(worker: Any) -> None:
    from .lazy import warm_in_background

    warm_in_background(f"web process {os.getpid()}")
