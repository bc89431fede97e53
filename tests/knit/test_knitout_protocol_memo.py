"""The virtual machine's check runs with Python 3.11's protocol ``isinstance`` memoised (``knitout.validate_knitout``
installs it, issue 38): the memo answers exactly what the walk it replaces answers, for the virtual machine's own
protocols and for a protocol made here, and it keeps no class alive. That the memoised machine still refuses what
it must is checked where the refusals are (test_patterns' broken program, test_machine_check's long float)."""

from __future__ import annotations

import gc
import importlib
import inspect
import pkgutil
import sys
import typing
import weakref

import pytest

from ecofab.knit.pattern.knitout import _memoise_protocol_members, validate_knitout

pytestmark = pytest.mark.skipif(sys.version_info >= (3, 12), reason="3.12 computes protocol members once itself")

HEAD = ";!knitout-2\n;;Machine: SWG091N2\n;;Gauge: 15\n;;Carriers: 1 2 3 4 5 6 7 8 9 10\n;;Position: Center\n"


def _vm_protocols() -> list[type]:
    """Every runtime-checkable Protocol class the virtual machine's packages define."""
    out = []
    for top in ("virtual_knitting_machine", "knitout_interpreter"):
        pkg = importlib.import_module(top)
        for info in pkgutil.walk_packages(pkg.__path__, top + "."):
            try:
                mod = importlib.import_module(info.name)
            except Exception:  # noqa: BLE001, S112 — a module that needs an optional extra is not one the run uses
                continue
            for _, obj in inspect.getmembers(mod, inspect.isclass):
                if getattr(obj, "_is_protocol", False) and getattr(obj, "_is_runtime_protocol", False):
                    out.append(obj)
    return list(dict.fromkeys(out))


def test_validation_installs_the_memo_and_it_answers_as_the_walk_does():
    ok, error, loops, _ = validate_knitout(HEAD + "inhook 3\ntuck - f9 3\ntuck - f7 3\nreleasehook 3\nouthook 3\n")
    assert ok, error
    assert loops == 2
    memo = typing._get_protocol_attrs
    walk = getattr(memo, "__wrapped__", None)
    assert walk is not None and walk is not memo, "validate_knitout left Python 3.11's walk unmemoised"
    assert _memoise_protocol_members() is True  # idempotent: installing again keeps the one memo
    assert typing._get_protocol_attrs is memo
    protocols = _vm_protocols()
    assert protocols, "the virtual machine's packages define no runtime-checkable protocol (did they change?)"
    for cls in protocols:
        assert set(memo(cls)) == set(walk(cls)), cls
        assert set(memo(cls)) == set(walk(cls)), cls  # the second answer, from the memo, is the same


def test_the_memo_keeps_isinstance_right_and_no_class_alive():
    _memoise_protocol_members()

    @typing.runtime_checkable
    class Sized2(typing.Protocol):
        def width(self) -> int: ...
        def height(self) -> int: ...

    class Both:
        def width(self) -> int:
            return 1

        def height(self) -> int:
            return 2

    class One:
        def width(self) -> int:
            return 1

    for _ in range(2):  # the first answer walks, the second comes from the memo
        assert isinstance(Both(), Sized2)
        assert not isinstance(One(), Sized2)
        assert not isinstance(3, Sized2)
    gone = weakref.ref(Sized2)
    del Sized2
    gc.collect()
    assert gone() is None, "the memo kept a protocol class alive"


def test_the_memoised_machine_still_refuses_a_broken_program():
    _memoise_protocol_members()
    cast = "inhook 3\ntuck - f9 3\ntuck - f7 3\nreleasehook 3\n"
    ok, error, _, _ = validate_knitout(HEAD + cast + "knit - f5 3\nouthook 3\n")  # a knit on an empty needle
    assert not ok and "Empty" in error and "line 9" in error
    ok, error, _, _ = validate_knitout(HEAD + cast + "rack 5\n")  # the machine racks at most 4
    assert not ok and "rack" in error.lower()
