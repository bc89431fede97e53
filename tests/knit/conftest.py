"""The knit tests' one piece of shared set-up: the product's faster ``isinstance`` against the virtual knitting
machine's protocols on Python 3.11 (``knitout._memoise_protocol_members``), installed before any test runs.

``knitout.validate_knitout`` installs it itself on its first run, so the tests that check programs through it get
it anyway; this is for the few that run the virtual machine directly (test_textures' raw ``run_knitout``), which
would otherwise pay Python 3.11's MRO walk on every protocol check (72 % of a run's CPU, issue 38). The memo gives
the same answers as the walk (tests/knit/test_knitout_protocol_memo.py checks it), so no verdict changes."""

from __future__ import annotations

from ecofab.knit.pattern.knitout import _memoise_protocol_members

_memoise_protocol_members()
