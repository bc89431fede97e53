"""FabHaL as a plain Python library: the seed's syntax (appendix A.3) in real Python, so families of designs can
use loops, conditionals and functions. The calls build the same JSON form the text reader makes, and that form
is checked by the one reader (``program_from_dict``), so a program means the same in both.

    from ecofab.hacks.dsl import Assembly, DoubleHook, Environment, Frame, Mug, Rod
    a = Assembly()
    env = Environment({"rod": Rod({"length": 500, "radius": 2})})
    a.start_with(env.rod, Frame([0, 0, 200], [90, 0, 90]))
    hang_from = env.rod
    for i in range(3):
        hook = DoubleHook()
        a.connect(hook.hook2 if i == 0 else hook.hook1, hang_from)
        hang_from = hook.hook1 if i == 0 else hook.hook2
    ...
    result = a.solve()

Every library part is a constructor by its class name (``Hanger()``; ``ParamTurnbuckle({"extended_length":
25})``), every primitive kind too (``Rod({...})``); ``name=`` sets a part's id (default: class name and a number).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Any

from .fabhal import AssemblyProgram, Severity, program_from_dict, to_text
from .library import PARAMETRIC_PARTS, load_library
from .primitives import PRIMITIVE_TYPES

__all__ = ["Assembly", "Environment", "Frame", "Part", "PrimitiveRef"]

_PRIMITIVE_KINDS = {t + v for t in PRIMITIVE_TYPES for v in ("", "Ctl", "Flex")}
_counter = itertools.count(1)
#: every part made, by id, so that an assembly knows a part from the primitives it connects
_made: dict[str, Part] = {}
_environments: dict[str, Environment] = {}


@dataclass(frozen=True)
class Frame:
    """A position (mm) and XYZ Euler angles (degrees)."""

    pos: tuple[float, float, float] | list[float]
    rot: tuple[float, float, float] | list[float] = (0.0, 0.0, 0.0)

    def to_dict(self) -> dict[str, list[float]]:
        return {"pos": [float(v) for v in self.pos], "rot": [float(v) for v in self.rot]}


@dataclass(frozen=True)
class PrimitiveRef:
    """A primitive of a part or environment, as a FabHaL program names it."""

    ref: str  # how the JSON form names it: PART.hook1, ENV.rod


class Part:
    """A placed library part, parametric part or lone primitive; its primitives are attributes."""

    def __init__(self, kind: str, params: dict[str, Any] | None = None, name: str | None = None) -> None:
        self.kind, self.params = kind, dict(params or {})
        self.id = name or f"{kind.lower()}{next(_counter)}"
        self.is_primitive = kind in _PRIMITIVE_KINDS
        if not self.is_primitive and kind not in PARAMETRIC_PARTS:
            self._prims = set(load_library()[kind].primitives)
        elif kind in PARAMETRIC_PARTS:
            self._prims = {"hook1", "hook2"}
        else:
            self._prims = set()
        _made[self.id] = self

    def __getattr__(self, name: str) -> PrimitiveRef:
        if name.startswith("_") or name not in self.__dict__.get("_prims", set()):
            raise AttributeError(f"{self.kind} has no primitive {name!r}; it has {', '.join(sorted(self._prims))}")
        return PrimitiveRef(f"{self.id}.{name}")

    def to_dict(self) -> dict[str, Any]:
        if self.is_primitive:
            return {"id": self.id, "primitive": self.kind, "shape": self.params}
        entry: dict[str, Any] = {"id": self.id, "type": self.kind}
        if self.kind in PARAMETRIC_PARTS:
            entry["params"] = self.params
        return entry


class Environment:
    """Parts fixed in the world (or the target object), each under a name."""

    def __init__(self, members: dict[str, Part], name: str | None = None) -> None:
        if not members or not all(isinstance(p, Part) for p in members.values()):
            raise ValueError('Environment({"name": part or primitive, …}) takes one non-empty dict of parts')
        self.id = name or f"env{next(_counter)}"
        for key, part in members.items():
            if part.id.startswith(part.kind.lower()) and part.id[len(part.kind):].isdigit():
                _made.pop(part.id, None)
                part.id = key  # a part made for the environment is named by its key, as the text reader does
                _made[key] = part
        self.members = dict(members)
        _environments[self.id] = self

    def __getattr__(self, name: str) -> PrimitiveRef:
        members = self.__dict__.get("members", {})
        if name in members and members[name].is_primitive:
            return PrimitiveRef(f"{self.id}.{name}")
        for part in members.values():
            if name in part._prims:
                return PrimitiveRef(f"{self.id}.{name}")
        raise AttributeError(f"environment {self.__dict__.get('id')} has no primitive {name!r}")


class Assembly:
    """``start_with``, ``connect`` and ``end_with`` as in the seed; ``program()`` the checked JSON form,
    ``text()`` its FabHaL text, ``solve()`` the solution (``ecofab.hacks.solve.SolveResult``)."""

    def __init__(self, name: str = "assembly") -> None:
        self.name = name
        self._parts: dict[str, Part] = {}
        self._envs: list[Environment] = []
        self._starts: list[dict[str, Any]] = []
        self._connections: list[dict[str, Any]] = []
        self._end: dict[str, Any] | None = None

    def _use(self, thing: Part | Environment | PrimitiveRef) -> str:
        if isinstance(thing, Environment):
            if thing not in self._envs:
                self._envs.append(thing)
                for part in thing.members.values():
                    self._parts.setdefault(part.id, part)
            return thing.id
        if isinstance(thing, Part):
            self._parts.setdefault(thing.id, thing)
            return thing.id
        if isinstance(thing, PrimitiveRef):
            head = thing.ref.split(".")[0]
            if head in _environments:
                self._use(_environments[head])
            elif head in _made:
                self._parts.setdefault(head, _made[head])
            return thing.ref
        raise TypeError("start_with / connect / end_with take a part's primitive, a part or an environment")

    def start_with(self, thing: Part | Environment | PrimitiveRef, frame: Frame | None = None) -> None:
        self._starts.append({"ref": self._use(thing), "frame": frame.to_dict() if frame else None})

    def end_with(self, thing: Part | Environment | PrimitiveRef, frame: Frame | None = None) -> None:
        self._end = {"ref": self._use(thing), "frame": frame.to_dict() if frame else None}

    def connect(self, a: PrimitiveRef, b: PrimitiveRef, alignment: str = "default", is_fixed: bool = False) -> None:
        if not (isinstance(a, PrimitiveRef) and isinstance(b, PrimitiveRef)):
            raise TypeError("connect joins two primitives (part.primitive)")
        self._connections.append({"a": self._use(a), "b": self._use(b), "alignment": alignment,
                                  "is_fixed": bool(is_fixed)})

    def _json(self) -> dict[str, Any]:
        return {"assembly": self.name, "parts": [p.to_dict() for p in self._parts.values()],
                "environments": [{"id": e.id, "members": {k: p.id for k, p in e.members.items()}}
                                 for e in self._envs],
                "starts": self._starts, "connections": self._connections, "end": self._end}

    def program(self) -> AssemblyProgram:
        """The JSON form, read back through the FabHaL reader (pre-checks included in ``diagnostics``)."""
        return program_from_dict(self._json())

    def text(self) -> str:
        return to_text(self._json())

    def solve(self, **options: Any):  # noqa: ANN201 - SolveResult, imported lazily (scipy)
        """Check and solve (``starts``, ``seed``, ``relax`` as in ``ecofab.hacks.solve.solve``)."""
        from .kinematics import Kinematics
        from .solve import solve

        program = self.program()
        errors = [d for d in program.diagnostics if d.severity is Severity.ERROR]
        if errors:
            raise ValueError(errors[0].message)
        return solve(Kinematics(program), **options)


def _constructor(kind: str):  # noqa: ANN202
    if kind in _PRIMITIVE_KINDS:
        def make_primitive(shape: dict[str, Any], name: str | None = None) -> Part:
            return Part(kind, shape, name)
        return make_primitive
    if kind in PARAMETRIC_PARTS:
        def make_parametric(params: dict[str, Any] | None = None, name: str | None = None) -> Part:
            return Part(kind, params, name)
        return make_parametric

    def make_part(name: str | None = None) -> Part:
        return Part(kind, None, name)
    return make_part


def __getattr__(name: str):  # noqa: ANN202 - constructors by class name: Hanger(), Rod({...}), ParamTurnbuckle({})
    if name in _PRIMITIVE_KINDS or name in PARAMETRIC_PARTS or name in load_library():
        return _constructor(name)
    raise AttributeError(f"module ecofab.hacks.dsl has no attribute {name!r}")
