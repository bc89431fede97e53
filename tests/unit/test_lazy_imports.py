"""Building the app and the job registry imports no tool core (issue 18): the web and worker processes are ready
in a fraction of a second, and each tool's libraries are imported by the first request or job that needs them."""

from __future__ import annotations

import json
import subprocess
import sys

HEAVY = ("scipy", "trimesh", "cv2", "igl", "z3", "reportlab")

PROBE = """
import json, sys
from ecofab.app import create_app
from ecofab.job_kinds import build_registry
app = create_app()
registry = build_registry(debug=True)
heavy = {heavy!r}
print(json.dumps({{"after_build": [m for m in heavy if m in sys.modules],
                   "kinds": len(registry.all_kinds())}}))
from ecofab.lazy import warm
warm()
print(json.dumps({{"after_warm": [m for m in heavy if m in sys.modules]}}))
"""


def test_building_the_app_imports_no_tool_core_and_warming_loads_them(tmp_path):
    proc = subprocess.run([sys.executable, "-c", PROBE.format(heavy=HEAVY)], capture_output=True, text=True,
                          env={"ECOFAB_DATA_DIR": str(tmp_path), "PATH": "/usr/bin:/bin"}, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    built, warmed = (json.loads(line) for line in proc.stdout.strip().splitlines()[-2:])
    assert built["after_build"] == [], f"building the app imported {built['after_build']}"
    assert built["kinds"] >= 10  # the registry is whole: every kind is named, only its code is not loaded
    # the lazily named services really are the tool cores: loading them brings in every heavy library
    assert sorted(warmed["after_warm"]) == sorted(HEAVY)


COMMAND_PROBE = """
import json, sys
from ecofab.cli import main
codes = [main(["knit", "fixture", "tube", "--out", {out!r}]),
         main(["knit", "layout", {out!r} + "/tube.obj", "--rules", {out!r} + "/tube.rules.json", "--json"])]
print(json.dumps({{"codes": codes, "loaded": [m for m in ("sqlalchemy", "flask", "alembic") if m in sys.modules]}}))
"""


def test_a_command_that_touches_no_database_imports_no_orm_or_web_framework(tmp_path):
    # issue 38: `ecofab knit layout` paid 0.5–0.8 CPU s for sqlalchemy.orm through the use cases' type of the unit
    # of work, though it never opens the database
    proc = subprocess.run([sys.executable, "-c", COMMAND_PROBE.format(out=str(tmp_path))], capture_output=True,
                          text=True, env={"ECOFAB_DATA_DIR": str(tmp_path), "PATH": "/usr/bin:/bin"}, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    result = json.loads(proc.stdout.strip().splitlines()[-1])
    assert result["codes"] == [0, 0]
    assert result["loaded"] == [], f"the knit commands imported {result['loaded']}"
