"""FabHacks use cases: the part library, checking a program, solving one (the ``solve`` job)."""

from __future__ import annotations

from typing import Any

from ..errors import ValidationFailed
from .fabhal import FabHalError, parse_program
from .kinematics import Kinematics, KinematicsError
from .library import load_library
from .quick_reject import quick_reject
from .solve import loop_feasibility, solve

__all__ = ["check_program", "library_view", "solve_program"]


def library_view() -> list[dict[str, Any]]:
    """Every part with its primitives (type, shape, base frame, connection DoFs), mass and centre of mass."""
    out = []
    for spec in load_library().values():
        out.append({"name": spec.name, "mass_mm3": spec.mass, "com_mm": list(spec.com),
                    "attach_length_mm": spec.attach_length,
                    "primitives": [p.to_dict() for p in spec.primitives.values()]})
    return out


def check_program(text: str, closure: bool = True) -> dict[str, Any]:
    """Parse and pre-check a FabHaL program: the JSON form with diagnostics (never raises for a bad
    connection; a program that is not FabHaL is a 422 with line and column)."""
    try:
        program = parse_program(text)
    except FabHalError as exc:
        where = {k: v for k, v in (("line", exc.line), ("column", exc.col)) if v is not None}
        raise ValidationFailed(str(exc), errors={"program": [str(exc)]}, **where) from None
    view = program.to_dict()
    view["ok"] = program.ok
    if program.ok:
        try:
            k = Kinematics(program)
            view["dofs"] = len(k.dofs)
            view["loops"] = sum(1 for e in k.edges if e.loop)
            # the quick reject first (milliseconds); the closure check only when it passes (a solve per loop set)
            messages = quick_reject(k)
            if not messages and closure:
                messages = loop_feasibility(k)
            for message in messages:
                line = int(message.split(":", 1)[0].removeprefix("line ")) if message.startswith("line ") else None
                view["ok"] = False
                view["diagnostics"].append({"severity": "error", "message": message, "line": line, "col": None})
        except KinematicsError as exc:
            view["ok"] = False
            view["diagnostics"].append({"severity": "error", "message": str(exc), "line": None, "col": None})
    return view


def solve_program(text: str, starts: int, relax: bool, progress) -> dict[str, Any]:  # noqa: ANN001
    """The ``solve`` job: check, build the kinematics, solve; the result has per-part world frames."""
    progress(0.02, "reading the program")
    view = check_program(text, closure=False)  # the solve closes the loops itself and says so if it cannot
    if not view["ok"]:
        from ..jobs.errors import JobInputError

        first = next(d for d in view["diagnostics"] if d["severity"] == "error")
        where = f"line {first['line']}: " if first.get("line") else ""
        raise JobInputError(f"{where}{first['message']}")
    k = Kinematics(parse_program(text))
    result = solve(k, starts=starts, relax=relax, progress=lambda f, m: progress(0.05 + 0.9 * f, m))
    return {"dofs": len(k.dofs), "loops": view["loops"], **result.to_dict(), "history": result.history}
