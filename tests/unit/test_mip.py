"""Every HiGHS solve in a process asks for the same thread count (ecofab.mip): HiGHS starts one scheduler per
process with the first solve's count and refuses a solve that asks for another ("Not Solved" in PuLP). A job worker
that compared two boards (DeltaLCA) before a strip search (ScrapPack) found no strip at all (CI, 2026-12-22)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

from tests.conftest import FIXTURES, REPO

ONE_PROCESS = f"""
import pulp
from pathlib import Path
from ecofab.lca.compare import _solver
from ecofab.scraps.inventory import parse_size_csv
from ecofab.scraps.session import PackingSession, SessionSettings

p = pulp.LpProblem("first", pulp.LpMinimize)
x = pulp.LpVariable("x", 0, 3, cat="Integer")
p += x
p += x >= 1
assert pulp.LpStatus[p.solve(_solver("highs"))] == "Optimal"  # DeltaLCA's solver starts HiGHS in this process
scraps = parse_size_csv(Path({str(FIXTURES / "scraps" / "etsy_bag_sizes.csv")!r}).read_text())
result = PackingSession(scraps, SessionSettings()).options(max_options=3, max_solves=20, time_budget_s=600)
print(len(result.options))
"""


def test_a_strip_search_after_a_board_comparison_in_one_process_finds_strips():
    run = subprocess.run([sys.executable, "-c", ONE_PROCESS], capture_output=True, text=True, timeout=300,
                         cwd=REPO)
    assert run.returncode == 0, run.stderr
    assert int(run.stdout.strip().splitlines()[-1]) == 3


def test_no_code_makes_its_own_highs_solver():
    # a HiGHS made elsewhere could ask for another thread count and break every other tool's solves
    backend = Path(REPO) / "backend" / "ecofab"
    offenders = [str(p.relative_to(backend)) for p in backend.rglob("*.py")
                 if p.name != "mip.py" and re.search(r"\bHiGHS\(", p.read_text())]
    assert offenders == []
