"""The built-in demo job: counts primes below a bound, reporting progress, cancellable.

It exists so the whole path (submit → queue → worker → progress → result, cancel, time limit)
can be exercised from the UI and the tests before a tool's real solvers land.
"""

from __future__ import annotations

import math
import time
from typing import Any

from marshmallow import Schema, fields, validate

from .errors import JobInputError
from .registry import JobKind, JobRegistry, Progress

__all__ = ["DemoParams", "count_primes", "register"]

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
