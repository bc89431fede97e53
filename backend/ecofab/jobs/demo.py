"""The built-in demo jobs (developer mode only): counts primes below a bound, reporting progress, cancellable; and
``hold``, a job that never reports, the way a long native solver does not.

They exist so the whole path (submit → queue → worker → progress → result, cancel, time limit, a job that starves
its process) can be exercised from the UI and the tests.
"""

from __future__ import annotations

import math
import time
from typing import Any

from marshmallow import Schema, fields, validate

from .errors import JobInputError
from .registry import JobKind, JobRegistry, Progress

__all__ = ["DemoParams", "HoldParams", "count_primes", "hold", "register"]

#: numbers tested between two progress reports inside a chunk
SUB_CHUNK = 20_000


class DemoParams(Schema):
    limit = fields.Integer(load_default=200_000, validate=validate.Range(min=2, max=50_000_000),
                           metadata={"description": "count the primes below this number"})
    steps = fields.Integer(load_default=20, validate=validate.Range(min=1, max=1000),
                           metadata={"description": "how many chunks (progress reports) to split the work in"})
    step_delay_s = fields.Float(load_default=0.0, validate=validate.Range(min=0, max=10),
                                metadata={"description": "extra pause per chunk, seconds (to watch progress)"})
    fail_at = fields.Float(load_default=None, allow_none=True, validate=validate.Range(min=0, max=1),
                           metadata={"description": "raise an error once this fraction is done (testing)"})


def count_primes(params: dict[str, Any], progress: Progress) -> dict[str, Any]:
    """Count primes below ``params["limit"]`` by trial division, in ``steps`` chunks."""
    limit, steps = int(params["limit"]), int(params["steps"])
    delay, fail_at = float(params.get("step_delay_s") or 0.0), params.get("fail_at")
    started = time.monotonic()
    bounds = [2 + (limit - 2) * i // steps for i in range(steps + 1)]
    count = 0
    progress(0.0, f"counting primes below {limit:,}")
    for i in range(steps):
        if fail_at is not None and i / steps >= fail_at:
            raise JobInputError(f"demo failure requested at {fail_at:.0%}")
        # a running job is cancelled at its next progress report: report within a chunk too (the reporter throttles
        # its writes), or a chunk of 2.5 million numbers kept a cancel waiting for a minute on a busy machine
        for lo in range(bounds[i], bounds[i + 1], SUB_CHUNK):
            if lo > bounds[i]:
                progress((i + (lo - bounds[i]) / (bounds[i + 1] - bounds[i])) / steps,
                         f"chunk {i + 1} of {steps}: {count:,} primes so far")
            count += sum(1 for n in range(lo, min(lo + SUB_CHUNK, bounds[i + 1])) if _is_prime(n))
        if delay:
            time.sleep(delay)
        progress((i + 1) / steps, f"chunk {i + 1} of {steps}: {count:,} primes so far")
    return {"limit": limit, "primes": count, "seconds": round(time.monotonic() - started, 3)}


class HoldParams(Schema):
    seconds = fields.Float(load_default=1.0, validate=validate.Range(min=0, max=600),
                           metadata={"description": "how long to hold"})
    how = fields.String(load_default="gil", validate=validate.OneOf(["gil", "spin", "stubborn"]), metadata={
        "description": "gil: one C call that keeps the GIL for the whole time (libc sleep through ctypes.PyDLL, "
                       "as a native solver that never releases it); spin: a pure-Python busy loop (CPU-bound); "
                       "stubborn: a busy loop that swallows every exception, the time-limit alarm too"})


def hold(params: dict[str, Any], progress: Progress) -> dict[str, Any]:
    """Hold the process for ``seconds`` without one progress report: what a long native call does to its process.
    Only the worker that supervises it from outside can beat for it, cancel it or stop it."""
    import ctypes
    import os

    seconds = float(params["seconds"])
    started = time.monotonic()
    if params["how"] == "gil":
        # PyDLL, unlike CDLL, does not release the GIL around the call: no other thread of this process runs
        libc = ctypes.PyDLL(None)
        whole = int(seconds)
        libc.sleep(whole)
        libc.usleep(int((seconds - whole) * 1e6))
    else:
        n = 0
        while time.monotonic() - started < seconds:
            try:
                while time.monotonic() - started < seconds:
                    n += 1
            except Exception:  # "stubborn": a broad except in a retry loop eats the time-limit alarm
                if params["how"] != "stubborn":
                    raise
    return {"seconds": round(time.monotonic() - started, 3), "pid": os.getpid()}


def _is_prime(n: int) -> bool:
    if n < 4:
        return n >= 2
    if n % 2 == 0:
        return False
    return all(n % d for d in range(3, math.isqrt(n) + 1, 2))


def register(registry: JobRegistry, tool: str) -> None:
    registry.register(JobKind(tool=tool, name="demo", run=count_primes, params_schema=DemoParams,
                              time_limit_s=120.0, max_attempts=2,
                              description="Count primes below a bound (a demonstration job with progress)."))
    registry.register(JobKind(tool=tool, name="hold", run=hold, params_schema=HoldParams, time_limit_s=600.0,
                              max_attempts=2, description="Hold the process without reporting (a native call)."))
