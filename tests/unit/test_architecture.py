"""Wiring rules checked on the source. The layering itself (pure cores, no storage in views, no import circle)
is import-linter's contracts in .importlinter, run by `make lint`."""

from pathlib import Path

import ecofab

PACKAGE = Path(ecofab.__file__).parent


def test_blueprints_are_registered_only_in_the_factory():
    users = [p.relative_to(PACKAGE).as_posix() for p in PACKAGE.rglob("*.py")
             if "register_blueprint(" in p.read_text()]
    assert users == ["app.py"]
