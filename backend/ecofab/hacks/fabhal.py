"""FabHaL, the language of FabHacks programs (seed 4.2.3, appendix A.3), read without executing Python.

A program is parsed with ``ast`` and interpreted over an explicit whitelist: assignments to names,
constructor calls with literal arguments (part classes, primitives, ``Frame``, ``Environment``,
``Assembly``), the three assembly calls ``start_with``, ``connect``, ``end_with``, ``for … in range(…)``,
and arithmetic on numbers. Anything else is a :class:`FabHalError` with line and column. The result is
an :class:`AssemblyProgram` — the JSON form of the assembly — which :func:`to_text` writes back as FabHaL.
Every ``connect`` is pre-checked (connectivity, closed primitives, single-connection primitives, remaining
length) with a message that names the parts and primitives.
"""

from __future__ import annotations

import ast
import math
import operator
from dataclasses import asdict, dataclass, field
from enum import StrEnum
from typing import Any

from .connectivity import check_connection
from .library import PARAMETRIC_PARTS, LibraryError, PartSpec, load_library, resolve_part
from .primitives import PRIMITIVE_TYPES, Primitive, PrimitiveError, make_primitive

__all__ = ["END_OPTIONS", "MAX_PROGRAM_CHARS", "AssemblyProgram", "Diagnostic", "FabHalError", "Severity",
           "parse_program", "program_from_dict", "to_text"]

#: the longest program text accepted (the largest gallery program is about 3 000 characters)
MAX_PROGRAM_CHARS = 60_000

#: end_with(…, tolerance_mm=…, tolerance_deg=…, load_g=…): how close the target must be reached, and what the
#: target object weighs when it is not the library part's own weight (a full mug, a bag of pegs)
END_OPTIONS = {"tolerance_mm": (0.0, 1000.0, "how far from the target position counts as reached (mm)"),
               "tolerance_deg": (0.0, 180.0, "how far from the target orientation counts as reached (degrees)"),
               "load_g": (0.0, 100_000.0, "the target object's weight in grams")}

MAX_STATEMENTS = 10_000  # loops unrolled; a program is a few dozen statements
#: numbers are lengths (mm), angles (degrees), weights (g) and counts: floats, at most this large in size — a
#: kilometre of rod is no hack, and `10**10**10` must fail at once instead of computing a 10-billion-digit integer
MAX_MAGNITUDE = 1e9
#: how deeply expressions may nest (a gallery program nests three or four deep)
MAX_EXPRESSION_DEPTH = 100
_PRIMITIVE_KINDS = {t + v for t in PRIMITIVE_TYPES for v in ("", "Ctl", "Flex")}
_ARITH = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv,
          ast.FloorDiv: operator.floordiv, ast.Mod: operator.mod, ast.Pow: operator.pow}


class FabHalError(ValueError):
    """A program that cannot be read or whose connections cannot be made; ``line``/``col`` point at it."""

    def __init__(self, message: str, line: int | None = None, col: int | None = None) -> None:
        where = f"line {line}, column {col}: " if line is not None else ""
        super().__init__(where + message)
        self.message, self.line, self.col = message, line, col


@dataclass
class _Part:
    id: str
    kind: str  # a library part name, or "primitive:<Kind>" for a lone primitive
    spec: PartSpec | None = None
    primitive: Primitive | None = None
    params: dict[str, Any] = field(default_factory=dict)


@dataclass
class _Env:
    id: str
    members: dict[str, _Part]


@dataclass
class _PrimRef:
    part: _Part
    name: str
    prim: Primitive
    ref: str  # how the program names it: PART.hook1, ENV_start.surface, surface


@dataclass
class _Frame:
    pos: list[float]
    rot: list[float]


@dataclass
class _Assembly:
    id: str


class Severity(StrEnum):
    """How bad a diagnostic is: an error stops the program, a warning is worth a look."""

    ERROR = "error"
    WARNING = "warning"


@dataclass(frozen=True)
class Diagnostic:
    """A finding of the program check: its severity, what is wrong in words, and where (1-based line and column;
    None: the program as a whole)."""

    severity: Severity
    message: str
    line: int | None = None
    col: int | None = None


@dataclass
class AssemblyProgram:
    """The JSON form of an assembly: parts, environments, the start, the connections and the target."""

    parts: list[dict[str, Any]] = field(default_factory=list)
    environments: list[dict[str, Any]] = field(default_factory=list)
    starts: list[dict[str, Any]] = field(default_factory=list)  # fixed environments (several are allowed)
    connections: list[dict[str, Any]] = field(default_factory=list)
    end: dict[str, Any] | None = None
    assembly: str = "assembly"
    diagnostics: list[Diagnostic] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        return {"assembly": self.assembly, "parts": self.parts, "environments": self.environments,
                "starts": self.starts, "connections": self.connections, "end": self.end,
                "diagnostics": [asdict(d) for d in self.diagnostics]}

    @property
    def ok(self) -> bool:
        return not any(d.severity is Severity.ERROR for d in self.diagnostics)


class _Interpreter:
    def __init__(self, library: dict[str, PartSpec]) -> None:
        self.lib = library
        self.depth = 0
        self.env: dict[str, Any] = {}
        self.program = AssemblyProgram()
        self.parts: dict[str, _Part] = {}
        self.used: dict[str, list[Primitive]] = {}
        self.placed: set[str] = set()
        self.statements = 0
        self.anon = 0

    # --- statements ----------------------------------------------------------------------------------

    def run(self, tree: ast.Module) -> AssemblyProgram:
        for stmt in tree.body:
            self.stmt(stmt)
        if not self.program.starts:
            self.program.diagnostics.append(Diagnostic(Severity.ERROR, "the program never calls start_with: say where "
                                                       "the hack hangs from (the environment and its frame)"))
        return self.program

    def stmt(self, node: ast.stmt) -> None:
        self.statements += 1
        if self.statements > MAX_STATEMENTS:
            raise FabHalError(f"more than {MAX_STATEMENTS} statements after unrolling loops", node.lineno,
                              node.col_offset + 1)
        if isinstance(node, ast.Assign):
            if len(node.targets) != 1 or not isinstance(node.targets[0], ast.Name):
                raise self.err(node, "assign to one plain name (a = …)")
            name = node.targets[0].id
            value = self.expr(node.value, name_hint=name)
            self.env[name] = value
            return
        if isinstance(node, ast.Expr) and isinstance(node.value, ast.Call):
            self.expr(node.value)
            return
        if isinstance(node, ast.For):
            self.loop(node)
            return
        if isinstance(node, ast.Pass):
            return
        raise self.err(node, f"{type(node).__name__} statements are not part of FabHaL; use assignments, "
                             "constructor calls, start_with / connect / end_with and for … in range(…)")

    def loop(self, node: ast.For) -> None:
        if not isinstance(node.target, ast.Name) or node.orelse:
            raise self.err(node, "loops are for NAME in range(…) without else")
        it = node.iter
        if not (isinstance(it, ast.Call) and isinstance(it.func, ast.Name) and it.func.id == "range" and not it.keywords
                and 1 <= len(it.args) <= 3):
            raise self.err(it, "a loop runs over range(…) only")
        bounds = [self.number(a) for a in it.args]
        if not all(float(b).is_integer() for b in bounds):
            raise self.err(it, "range(…) takes whole numbers")
        for k in range(*(int(b) for b in bounds)):
            self.env[node.target.id] = k
            for stmt in node.body:
                self.stmt(stmt)

    # --- expressions ---------------------------------------------------------------------------------

    def err(self, node: ast.AST, message: str) -> FabHalError:
        return FabHalError(message, getattr(node, "lineno", None), getattr(node, "col_offset", -1) + 1)

    def number(self, node: ast.expr) -> float:
        v = self.expr(node)
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise self.err(node, "a number is expected here")
        return v

    def literal(self, node: ast.expr) -> Any:
        """Numbers, strings, booleans, lists and dicts (with string keys) — possibly with arithmetic."""
        v = self.expr(node)
        if isinstance(v, (_Part, _Env, _PrimRef, _Assembly)):
            raise self.err(node, "a literal value (number, text, list or dict) is expected here")
        return v

    def _bounded(self, node: ast.AST, v: Any) -> Any:
        """Numbers as floats within ±MAX_MAGNITUDE (arithmetic on floats cannot grow without bound)."""
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            return v
        try:
            f = float(v)
        except OverflowError:
            raise self.err(node, f"a number larger than {MAX_MAGNITUDE:g}; FabHaL numbers are mm, degrees and "
                                 "grams") from None
        if not math.isfinite(f) or abs(f) > MAX_MAGNITUDE:
            raise self.err(node, f"a number larger than {MAX_MAGNITUDE:g} ({f:.3g}); FabHaL numbers are mm, "
                                 "degrees and grams")
        return f

    def expr(self, node: ast.expr, name_hint: str = "") -> Any:
        self.depth += 1
        try:
            if self.depth > MAX_EXPRESSION_DEPTH:
                raise self.err(node, f"an expression nested more than {MAX_EXPRESSION_DEPTH} deep")
            return self._expr(node, name_hint)
        finally:
            self.depth -= 1

    def _expr(self, node: ast.expr, name_hint: str = "") -> Any:
        if isinstance(node, ast.Constant):
            if isinstance(node.value, (int, float)) and not isinstance(node.value, bool):
                return self._bounded(node, node.value)
            if isinstance(node.value, (str, bool)) or node.value is None:
                return node.value
            raise self.err(node, "only numbers, text, True/False and None are literal values")
        if isinstance(node, (ast.List, ast.Tuple)):
            return [self.literal(e) for e in node.elts]
        if isinstance(node, ast.Dict):
            out = {}
            for k, v in zip(node.keys, node.values, strict=True):
                if not (isinstance(k, ast.Constant) and isinstance(k.value, str)):
                    raise self.err(node, "dictionary keys are quoted names")
                out[k.value] = self.expr(v)
            return out
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            v = self.number(node.operand)  # type: ignore[assignment]
            return -v if isinstance(node.op, ast.USub) else v  # type: ignore[operator]
        if isinstance(node, ast.BinOp) and type(node.op) in _ARITH:
            a, b = self.number(node.left), self.number(node.right)
            try:
                value = _ARITH[type(node.op)](float(a), float(b))
            except ZeroDivisionError:
                raise self.err(node, "arithmetic error: division by zero") from None
            except OverflowError:
                raise self.err(node, f"arithmetic error: the result is larger than {MAX_MAGNITUDE:g}; FabHaL numbers "
                                     "are mm, degrees and grams") from None
            if isinstance(value, complex):  # a negative number to a fractional power
                raise self.err(node, "arithmetic error: the result is not a real number")
            return self._bounded(node, value)
        if isinstance(node, ast.Name):
            if node.id not in self.env:
                raise self.err(node, f"{node.id!r} is not defined here")
            return self.env[node.id]
        if isinstance(node, ast.Attribute):
            return self.attribute(node)
        if isinstance(node, ast.Call):
            return self.call(node, name_hint)
        raise self.err(node, f"{type(node).__name__} expressions are not part of FabHaL")

    def attribute(self, node: ast.Attribute) -> _PrimRef:
        obj = self.expr(node.value)
        name = node.attr
        if isinstance(obj, _Part) and obj.spec is not None:
            if name not in obj.spec.primitives:
                raise self.err(node, f"{obj.spec.name} has no primitive {name!r}; it has "
                                     f"{', '.join(obj.spec.primitives)}")
            return _PrimRef(obj, name, obj.spec.primitives[name], f"{obj.id}.{name}")
        if isinstance(obj, _Env):
            if name in obj.members and obj.members[name].primitive is not None:
                part = obj.members[name]
                return _PrimRef(part, name, part.primitive, f"{obj.id}.{name}")  # type: ignore[arg-type]
            parts = [p for p in obj.members.values() if p.spec is not None]
            if len(obj.members) == 1 and parts and name in parts[0].spec.primitives:  # type: ignore[union-attr]
                prim = parts[0].spec.primitives[name]  # type: ignore[union-attr]
                return _PrimRef(parts[0], name, prim, f"{obj.id}.{name}")
            names = [n for p in obj.members.values() for n in (p.spec.primitives if p.spec else [p.id])]
            raise self.err(node, f"environment {obj.id} has no primitive {name!r}; it has {', '.join(names)}")
        raise self.err(node, f"{name!r}: only parts and environments have primitives")

    def call(self, node: ast.Call, hint: str) -> Any:
        func = node.func
        if isinstance(func, ast.Attribute):
            target = self.expr(func.value)
            if not isinstance(target, _Assembly):
                raise self.err(node, f".{func.attr}(…) is only called on an Assembly")
            return self.assembly_call(node, func.attr)
        if not isinstance(func, ast.Name):
            raise self.err(node, "call a constructor by its name")
        fname = func.id
        bound = self.env.get(fname)
        if isinstance(bound, str) and (bound in self.lib or bound in PARAMETRIC_PARTS):
            fname = bound  # a search parameter naming a part class: RING() with RING = "RingS"
        args = [self.expr(a) for a in node.args]
        kwargs = {k.arg: self.expr(k.value) for k in node.keywords if k.arg}
        if fname == "Assembly":
            self.program.assembly = hint or "assembly"
            return _Assembly(hint or "assembly")
        if fname == "Frame":
            pos = args[0] if args else kwargs.get("pos", [0, 0, 0])
            rot = args[1] if len(args) > 1 else kwargs.get("rot", [0, 0, 0])
            if not (_vec3(pos) and _vec3(rot)):
                raise self.err(node, "Frame(position, rotation) takes two lists of three numbers (mm, degrees)")
            return _Frame([float(v) for v in pos], [float(v) for v in rot])
        if fname == "Environment":
            if len(args) != 1 or not isinstance(args[0], dict) or not args[0]:
                raise self.err(node, 'Environment({"name": part or primitive, …}) takes one non-empty dict')
            members = {}
            for key, value in args[0].items():
                if not isinstance(value, _Part):
                    raise self.err(node, f"environment member {key!r} must be a part or a primitive")
                if value.id.startswith("part") and value.id not in self.env.values() and key not in self.parts:
                    # a part made inside Environment({...}) is named by its key, as the program reads
                    entry = next(p for p in self.program.parts if p["id"] == value.id)
                    del self.parts[value.id]
                    value.id = entry["id"] = key
                    self.parts[key] = value
                members[key] = value
            env = _Env(hint or f"env{len(self.program.environments) + 1}", members)
            self.program.environments.append({"id": env.id, "members": {k: v.id for k, v in members.items()}})
            return env
        if fname in _PRIMITIVE_KINDS:
            if len(args) != 1 or not isinstance(args[0], dict):
                raise self.err(node, f'{fname}({{"…": number, …}}) takes one dict of shape parameters (mm)')
            shape = dict(args[0])
            flags = {k: shape.pop(k) for k in ("is_open", "is_open_for_connect") if k in shape}
            try:
                prim = make_primitive(fname, {k: v for k, v in shape.items() if isinstance(v, (int, float))},
                                      name=hint, **flags)
            except PrimitiveError as exc:
                raise self.err(node, str(exc)) from None
            part = _Part(self.new_id(hint), f"primitive:{fname}", primitive=prim, params=args[0])
            self.parts[part.id] = part
            self.program.parts.append({"id": part.id, "primitive": fname, "shape": args[0]})
            return part
        if fname in PARAMETRIC_PARTS:
            if kwargs or len(args) > 1 or (args and not isinstance(args[0], dict)):
                example = _fmt(PARAMETRIC_PARTS[fname][1])
                raise self.err(node, f"{fname}({example}) takes one dict of its parameters (mm)")
            params = dict(args[0]) if args else {}
            try:
                spec = resolve_part(self.lib, fname, params)
            except LibraryError as exc:
                raise self.err(node, str(exc)) from None
            part = _Part(self.new_id(hint), fname, spec=spec, params=params)
            self.parts[part.id] = part
            self.program.parts.append({"id": part.id, "type": fname, "params": params})
            return part
        if fname in self.lib:
            if args or kwargs:
                raise self.err(node, f"{fname}() takes no arguments")
            part = _Part(self.new_id(hint), fname, spec=self.lib[fname])
            self.parts[part.id] = part
            self.program.parts.append({"id": part.id, "type": fname})
            return part
        raise self.err(node, f"{fname!r} is not a FabHaL constructor or a part of the library "
                             f"({len(self.lib)} parts: see /api/hacks/parts)")

    def new_id(self, hint: str) -> str:
        base = hint or "part"
        if base not in self.parts:
            return base
        self.anon += 1
        while f"{base}_{self.anon}" in self.parts:
            self.anon += 1
        return f"{base}_{self.anon}"

    # --- the three assembly calls ----------------------------------------------------------------------

    def _where(self, node: ast.AST) -> dict[str, Any]:
        return {"line": node.lineno, "col": node.col_offset + 1}  # type: ignore[attr-defined]

    def _ref(self, node: ast.expr, what: str) -> tuple[str, _PrimRef | None]:
        v = self.expr(node)
        if isinstance(v, _PrimRef):
            return v.ref, v
        if isinstance(v, _Env):
            return v.id, None
        if isinstance(v, _Part):
            if v.primitive is not None:  # a lone primitive named by its variable
                return v.id, _PrimRef(v, v.id, v.primitive, v.id)
            return v.id, None
        raise self.err(node, f"{what} takes a part's primitive (part.name) or an environment")

    def assembly_call(self, node: ast.Call, method: str) -> None:
        kw = {k.arg: k.value for k in node.keywords if k.arg}
        if method in ("start_with", "end_with"):
            if not node.args:
                raise self.err(node, f"{method}(part or primitive, frame)")
            ref, _ = self._ref(node.args[0], method)
            fr = self.expr(node.args[1]) if len(node.args) > 1 else self.expr(kw["frame"]) if "frame" in kw else None
            if fr is not None and not isinstance(fr, _Frame):
                raise self.err(node, f"{method}: the second argument is a Frame(…)")
            entry = {"ref": ref, "frame": {"pos": fr.pos, "rot": fr.rot} if fr else None, **self._where(node)}
            allowed = {"frame"} | (set(END_OPTIONS) if method == "end_with" else set())
            unknown = set(kw) - allowed
            if unknown:
                raise self.err(node, f"{method} has no option {', '.join(sorted(unknown))}"
                               + (f" (it takes {', '.join(END_OPTIONS)})" if method == "end_with" else ""))
            for name, (lo, hi, what) in END_OPTIONS.items():
                if name in kw:
                    v = self.expr(kw[name])
                    if isinstance(v, bool) or not isinstance(v, (int, float)) or not lo <= v <= hi:
                        raise self.err(kw[name], f"{name} is {what}: a number from {lo:g} to {hi:g}")
                    entry[name] = float(v)
            if method == "start_with":
                self.program.starts.append(entry)
                self.placed.add(ref.split(".")[0])
                for env in self.program.environments:
                    if env["id"] == ref.split(".")[0]:
                        self.placed.update(env["members"].values())
            else:
                self.program.end = entry
            return
        if method == "solve":  # the seed's programs end with it; here solving is asked of the service or CLI
            if node.args or node.keywords:
                raise self.err(node, "solve() takes no arguments here: give starts / relax to the solve request")
            return
        if method != "connect":
            raise self.err(node, f"an Assembly has start_with, connect, end_with and solve, not {method}")
        if len(node.args) != 2:
            raise self.err(node, "connect(part1.primitive, part2.primitive, alignment=…, is_fixed=…)")
        (ra, pa), (rb, pb) = self._ref(node.args[0], "connect"), self._ref(node.args[1], "connect")
        if pa is None or pb is None:
            raise self.err(node, "connect joins two primitives (part.primitive), not whole parts")
        alignment = self.literal(kw["alignment"]) if "alignment" in kw else "default"
        if alignment not in ("default", "flip"):
            raise self.err(kw["alignment"], 'alignment is "default" or "flip"')
        fixed = self.literal(kw["is_fixed"]) if "is_fixed" in kw else False
        if not isinstance(fixed, bool):
            raise self.err(kw["is_fixed"], "is_fixed is True or False")
        unknown = set(kw) - {"alignment", "is_fixed"}
        if unknown:
            raise self.err(node, f"connect has no option {', '.join(sorted(unknown))}")
        if pa.part.id == pb.part.id:
            raise self.err(node, f"{ra} and {rb} are on the same part")
        closes_cycle = self.part_key(pa) in self.placed and self.part_key(pb) in self.placed
        verdict = check_connection(pa.prim, pb.prim, self.part_label(pa), self.part_label(pb),
                                   self.used.get(ra, []), self.used.get(rb, []))
        conn = {"a": ra, "b": rb, "alignment": alignment, "is_fixed": fixed, "closes_cycle": closes_cycle,
                **self._where(node)}
        self.program.connections.append(conn)
        if not verdict.ok:
            self.program.diagnostics.append(Diagnostic(Severity.ERROR, verdict.reason, **self._where(node)))
        self.used.setdefault(ra, []).append(pb.prim)
        self.used.setdefault(rb, []).append(pa.prim)
        self.placed.update({self.part_key(pa), self.part_key(pb)})

    def part_key(self, r: _PrimRef) -> str:
        return r.part.id

    def part_label(self, r: _PrimRef) -> str:
        if r.part.kind.startswith("primitive:"):  # a lone primitive: its name is the part's
            return r.part.id
        return f"{r.part.id} ({r.part.kind.split(':')[-1]})"


def _vec3(v: Any) -> bool:
    return isinstance(v, list) and len(v) == 3 and all(isinstance(x, (int, float)) and not isinstance(x, bool)
                                                       for x in v)


def parse_program(text: str, library: dict[str, PartSpec] | None = None,
                  bindings: dict[str, float | str] | None = None) -> AssemblyProgram:
    """Read a FabHaL program.

    Parameters
    ----------
    text : str
        The program.
    library : dict of str to PartSpec or None
        The parts it may call (None: the shipped library).
    bindings : dict of str to float or str, or None
        Names pre-defined for program search (numbers, or part class names to call): one text, many variants.

    Returns
    -------
    AssemblyProgram
        Its JSON form, with connection problems (pre-checks) in ``diagnostics``.

    Raises
    ------
    FabHalError
        For what is not FabHaL, with the line and column.
    """
    if len(text) > MAX_PROGRAM_CHARS:
        raise FabHalError(f"the program is longer than {MAX_PROGRAM_CHARS} characters")
    try:
        tree = ast.parse(text, mode="exec")
    except (RecursionError, MemoryError):
        raise FabHalError(f"the program nests too deeply to read (expressions at most {MAX_EXPRESSION_DEPTH} "
                          "deep)") from None
    except SyntaxError as exc:
        raise FabHalError(f"syntax error: {exc.msg}", exc.lineno, exc.offset) from None
    except ValueError as exc:  # e.g. a NUL character in the text
        raise FabHalError(f"the program text cannot be read: {exc}") from None
    interpreter = _Interpreter(library or load_library())
    for name, value in (bindings or {}).items():
        if not name.isidentifier() or isinstance(value, bool) or not isinstance(value, (int, float, str)):
            raise FabHalError(f"search parameter {name!r}: a name bound to a number or a part class name")
        interpreter.env[name] = value
    return interpreter.run(tree)


def _fmt(v: Any) -> str:
    if isinstance(v, float) and v.is_integer():
        return str(int(v))
    if isinstance(v, dict):
        return "{" + ", ".join(f'"{k}": {_fmt(x)}' for k, x in v.items()) + "}"
    if isinstance(v, list):
        return "[" + ", ".join(_fmt(x) for x in v) + "]"
    if isinstance(v, bool):
        return "True" if v else "False"
    if isinstance(v, str):
        return f'"{v}"'
    return repr(v)


def to_text(program: AssemblyProgram | dict[str, Any]) -> str:
    """The FabHaL text of an assembly's JSON form (parsing it gives the same JSON form back).

    Parameters
    ----------
    program : AssemblyProgram or dict

    Returns
    -------
    str
    """
    p = program.to_dict() if isinstance(program, AssemblyProgram) else program
    a = p.get("assembly") or "assembly"
    lines = [f"{a} = Assembly()"]
    lines += [_part_line(part) for part in p["parts"]]  # in program order, so ids and order survive
    for env in p["environments"]:
        members = ", ".join(f'"{k}": {v}' for k, v in env["members"].items())
        lines.append(f"{env['id']} = Environment({{{members}}})")
    for key in ("starts", "connections", "end"):
        items = p[key] if key != "end" else [p[key]] if p[key] else []
        for item in items:
            if key == "connections":
                opts = (', alignment="flip"' if item["alignment"] == "flip" else "") + (
                    ", is_fixed=True" if item["is_fixed"] else "")
                lines.append(f"{a}.connect({item['a']}, {item['b']}{opts})")
            else:
                fr = item["frame"]
                frame = f", Frame({_fmt(fr['pos'])}, {_fmt(fr['rot'])})" if fr else ""
                verb = "start_with" if key == "starts" else "end_with"
                opts = "".join(f", {name}={_fmt(item[name])}" for name in END_OPTIONS if item.get(name) is not None)
                lines.append(f"{a}.{verb}({item['ref']}{frame}{opts})")
    return "\n".join(lines) + "\n"


def _part_line(part: dict[str, Any]) -> str:
    if "primitive" in part:
        return f"{part['id']} = {part['primitive']}({_fmt(part['shape'])})"
    args = _fmt(part["params"]) if part.get("params") else ""
    return f"{part['id']} = {part['type']}({args})"


def program_from_dict(data: dict[str, Any], library: dict[str, PartSpec] | None = None) -> AssemblyProgram:
    """An assembly from its JSON form, checked by writing it as FabHaL and reading it again.

    One validator for both forms.

    Parameters
    ----------
    data : dict
        The JSON form (:meth:`AssemblyProgram.to_dict`).
    library : dict of str to PartSpec or None
        The parts it may call (None: the shipped library).

    Returns
    -------
    AssemblyProgram

    Raises
    ------
    FabHalError
        A key missing, or what is not FabHaL.
    """
    try:
        return parse_program(to_text(data), library)
    except (KeyError, TypeError) as exc:
        raise FabHalError(f"the assembly JSON is missing {exc}") from None
