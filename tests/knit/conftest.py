"""The knit tests' one piece of shared set-up: a faster ``isinstance`` against the virtual knitting machine's
protocols on Python 3.11.

Every machine program a test makes is run on the virtual knitting machine (knitout-interpreter), and that run was
most of the knit suite's CPU: 72 % of it (10.5 of 14.4 s for the pants at 22x30 under cProfile) went to
``isinstance(x, <a runtime_checkable Protocol>)``, because Python 3.11 walks the protocol's whole MRO on every
check (``typing._get_protocol_attrs``) where Python 3.12 computes the members once, when the class is made. The
members of a protocol class never change after it is defined, so the walk is memoised here, per class, as 3.12
does: the same answers (a test's verdicts, loop counts and errors are unchanged), 3.2x faster machine runs
(2.28 → 0.72 s CPU for that program)."""

from __future__ import annotations

import functools
import sys
import typing

if sys.version_info < (3, 12) and hasattr(typing, "_get_protocol_attrs") \
        and not hasattr(typing._get_protocol_attrs, "cache_info"):
    typing._get_protocol_attrs = functools.cache(typing._get_protocol_attrs)  # type: ignore[attr-defined]
