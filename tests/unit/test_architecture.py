"""The layering rules of the brief, checked on the source: pure cores, one place for wiring."""

import ast
from pathlib import Path

import ecofab

PACKAGE = Path(ecofab.__file__).parent
ADAPTERS = {"api.py", "tasks.py", "cli.py", "app.py"}
WEB_OR_QUEUE = {"flask", "flask_smorest", "huey", "werkzeug"}


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module.split(".")[0])
    return names


def test_tool_cores_and_job_logic_import_no_web_framework():
    offenders = []
    for sub in ("lca", "knit", "hacks", "scraps", "jobs", "store"):
        for path in (PACKAGE / sub).rglob("*.py"):
            if path.name in ADAPTERS or "migrations" in path.parts:
                continue
            bad = _imports(path) & (WEB_OR_QUEUE - ({"huey"} if path.name in {"queue.py", "worker.py"} else set()))
            if bad:
                offenders.append(f"{path.relative_to(PACKAGE)} imports {sorted(bad)}")
    assert offenders == []


def test_blueprints_are_registered_only_in_the_factory():
    users = [p.relative_to(PACKAGE).as_posix() for p in PACKAGE.rglob("*.py")
             if "register_blueprint(" in p.read_text()]
    assert users == ["app.py"]
