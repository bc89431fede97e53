"""FabHacks use cases: the part library, checking a program, solving one (the ``solve`` job)."""

from __future__ import annotations

import itertools
import time
from typing import Any

import numpy as np

from ..errors import Conflict, NotFound, ValidationFailed
from .fabhal import FabHalError, parse_program
from .kinematics import Kinematics, KinematicsError
from .library import LibraryError, PartSpec, load_library
from .limits import DEFAULT_STARTS
from .quick_reject import quick_reject
from .solve import loop_feasibility, solve

__all__ = ["MAX_VARIANTS", "ProgramRefused", "check_program", "library_view", "part_glb", "part_view",
           "solve_scene_glb", "search_programs", "solve_program", "user_library",
           "validate_search"]


def library_view() -> list[dict[str, Any]]:
    """Every part with its primitives (type, shape, base frame, connection DoFs), mass and centre of mass."""
    out = []
    for spec in load_library().values():
        out.append({"name": spec.name, "mass_mm3": spec.mass, "mass_g": spec.mass_g, "mass_basis": spec.mass_basis,
                    "com_mm": list(spec.com),
                    "attach_length_mm": spec.attach_length,
                    "primitives": [p.to_dict() for p in spec.primitives.values()]})
    return out


def user_library(parts: list[dict[str, Any]] | None) -> dict[str, PartSpec]:
    """The library with the request's own parts added; a bad part description is a 422 naming it."""
    try:
        return load_library(parts)
    except LibraryError as exc:
        raise ValidationFailed(str(exc), errors={"parts": [str(exc)]}) from None


def check_program(text: str, closure: bool = True, parts: list[dict[str, Any]] | None = None) -> dict[str, Any]:
    """Parse and pre-check a FabHaL program: the JSON form with diagnostics (never raises for a bad
    connection; a program that is not FabHaL is a 422 with line and column). ``parts``: user-defined parts."""
    lib = user_library(parts)
    try:
        program = parse_program(text, lib)
    except FabHalError as exc:
        where = {k: v for k, v in (("line", exc.line), ("column", exc.col)) if v is not None}
        raise ValidationFailed(str(exc), errors={"program": [str(exc)]}, **where) from None
    view = program.to_dict()
    view["ok"] = program.ok
    if program.ok:
        try:
            k = Kinematics(program, lib)
            view["dofs"] = len(k.dofs)
            view["loops"] = sum(1 for e in k.edges if e.loop)
            # the quick reject first (milliseconds); the closure check only when it passes (a solve per loop set)
            # the quick reject is a necessary condition (no side of a loop longer than the rest): it refuses;
            # the closure attempt from a few starts is not (the solve tries many more, and target-guided ones,
            # and closed a loop this check left 2.8 mm open), so what it finds is a warning
            found = [("error", m) for m in quick_reject(k)]
            if not found and closure:
                found = [("warning", m + "; the solve tries more starts") for m in loop_feasibility(k)]
            for severity, message in found:
                line = int(message.split(":", 1)[0].removeprefix("line ")) if message.startswith("line ") else None
                if line is not None:  # the line is its own field: the message says it once
                    message = message.split(":", 1)[1].strip()
                view["ok"] = view["ok"] and severity != "error"
                view["diagnostics"].append({"severity": severity, "message": message, "line": line, "col": None})
        except KinematicsError as exc:
            view["ok"] = False
            view["diagnostics"].append({"severity": "error", "message": str(exc), "line": None, "col": None})
    return view


class ProgramRefused(ValidationFailed):
    """A program the pre-check refuses (its first error, with the line), before any solving."""


def solve_program(text: str, starts: int = DEFAULT_STARTS, relax: bool = True, progress=None,  # noqa: ANN001
                  parts: list[dict[str, Any]] | None = None, seed: int = 0,
                  load_g: float | None = None) -> dict[str, Any]:
    """The ``solve`` job: check, build the kinematics, solve; the result has the verdict, per-part world frames
    and weights, and the force on every connection. ``load_g`` (grams) overrides the target object's weight.
    A refused program raises :class:`ProgramRefused` (the job turns it into a JobInputError)."""
    progress = progress or (lambda f, m: None)
    progress(0.02, "reading the program")
    view = check_program(text, closure=False, parts=parts)  # the solve closes the loops itself and says so if it cannot
    if not view["ok"]:
        first = next(d for d in view["diagnostics"] if d["severity"] == "error")
        where = {"line": first["line"]} if first.get("line") else {}
        prefix = f"line {first['line']}: " if first.get("line") else ""
        raise ProgramRefused(prefix + first["message"], errors={"program": [first["message"]]}, **where)
    lib = user_library(parts)
    k = Kinematics(parse_program(text, lib), lib)
    if load_g is not None:
        k.set_load(load_g)
    result = solve(k, starts=starts, seed=seed, relax=relax, progress=lambda f, m: progress(0.05 + 0.9 * f, m))
    return {"dofs": len(k.dofs), "loops": view["loops"], **result.to_dict(), "history": result.history}


#: a search solves every combination of its parameter values; more than this is refused (ask for fewer values)
MAX_VARIANTS = 200


def search_programs(text: str, parameters: dict[str, list[float | str]], starts: int, progress) -> dict[str, Any]:  # noqa: ANN001
    """The ``search`` job (seed 4.2.6): solve one program for every combination of ``parameters`` (names the
    program uses but does not define: numbers such as a turnbuckle extension, or part class names such as a
    ring size) and rank the variants — solved ones first, by designed target error (mm + degrees), then by
    how far gravity moves the target from there (mm)."""
    names, combos = validate_search(text, parameters)
    variants = []
    t0 = time.perf_counter()
    for i, combo in enumerate(combos):
        bindings = dict(zip(names, combo, strict=True))
        progress(0.02 + 0.96 * i / len(combos), f"variant {i + 1} of {len(combos)}: "
                 + ", ".join(f"{k}={v}" for k, v in bindings.items()))
        entry: dict[str, Any] = {"parameters": bindings}
        try:
            program = parse_program(text, bindings=bindings)
        except FabHalError as exc:
            entry.update(success=False, message=str(exc))
            variants.append(entry)
            continue
        problems = [d["message"] for d in program.diagnostics if d["severity"] == "error"]
        k = None
        if not problems:
            try:
                k = Kinematics(program)
                problems = quick_reject(k)
            except KinematicsError as exc:
                problems = [str(exc)]
        if problems or k is None:
            entry.update(success=False, message=problems[0])
            variants.append(entry)
            continue
        r = solve(k, starts=starts)
        entry.update(success=r.success, message=r.message, designed_error_mm=r.designed_error_mm,
                     designed_error_deg=r.designed_error_deg, target_error_mm=r.target_error_mm,
                     max_residual_mm=r.max_residual_mm, fell_off=r.fell_off, parts=len(k.nodes), dofs=len(k.dofs),
                     seconds=round(r.seconds, 3))
        variants.append(entry)
    # solved first; then the designed target error (to 0.01, so ties are ties); then how far gravity moves it
    variants.sort(key=lambda v: (not v["success"],
                                 round(v.get("designed_error_mm", np.inf) + v.get("designed_error_deg", np.inf), 2),
                                 v.get("target_error_mm", np.inf)))
    return {"variants": variants, "count": len(variants), "solved": sum(v["success"] for v in variants),
            "seconds": round(time.perf_counter() - t0, 3)}


def validate_search(text: str, parameters: dict[str, list[Any]]) -> tuple[list[str], list[tuple[Any, ...]]]:
    """The parameter names and every combination of their values; a 422 when there are too many, when a value
    is neither a number nor a part class, or when the first variant is not FabHaL."""
    names = list(parameters)
    count = int(np.prod([len(parameters[n]) for n in names])) if names else 0
    if not count or count > MAX_VARIANTS:
        raise ValidationFailed(f"a search solves every combination: {count} here, 1–{MAX_VARIANTS} allowed; "
                               "give fewer values", errors={"parameters": ["too many or no combinations"]})
    lib = load_library()
    for n in names:
        for v in parameters[n]:
            ok = (isinstance(v, (int, float)) and not isinstance(v, bool)) or (isinstance(v, str) and v in lib)
            if not ok:
                raise ValidationFailed(f"search parameter {n}: {v!r} is neither a number nor a part of the library",
                                       errors={"parameters": [f"{n}: {v!r}"]})
    combos = list(itertools.product(*(parameters[n] for n in names)))
    try:
        parse_program(text, bindings=dict(zip(names, combos[0], strict=True)))
    except FabHalError as exc:
        where = {k: v for k, v in (("line", exc.line), ("column", exc.col)) if v is not None}
        raise ValidationFailed(f"first variant: {exc}", errors={"program": [str(exc)]}, **where) from None
    return names, combos


def part_view(name: str) -> dict[str, Any]:
    """One library part (as in the listing) with its display mesh as JSON arrays."""
    from .display_mesh import mesh_arrays, part_mesh  # trimesh: only when a mesh is asked for

    spec = _shipped_part(name)
    view = next(v for v in library_view() if v["name"] == name)
    return {**view, "mesh": mesh_arrays(part_mesh(spec.primitives))}


def part_glb(name: str) -> bytes:
    from .display_mesh import part_mesh, scene_glb

    spec = _shipped_part(name)
    return scene_glb([(name, part_mesh(spec.primitives), np.eye(4))])


def _shipped_part(name: str) -> PartSpec:
    lib = load_library()
    if name not in lib:
        raise NotFound(f"the library has no part {name!r}; GET /api/hacks/parts lists them")
    return lib[name]


def solve_scene_glb(rt, job_id: str) -> bytes:  # noqa: ANN001
    from .display_mesh import part_mesh, scene_glb
    """The glTF scene of a succeeded solve job: each part's display mesh at its solved world frame."""
    from ..jobs import service as jobs

    job = jobs.get_job(rt, job_id)
    if job.tool != "hacks" or job.kind != "solve":
        raise NotFound(f"job {job_id} is not a FabHacks solve")
    if job.status != "succeeded" or not job.result:
        raise Conflict(f"job {job_id} has no solved assembly yet: it is {job.status}", job_status=job.status)
    lib = user_library(job.params.get("parts") or [])
    k = Kinematics(parse_program(job.params["program"], lib), lib)
    placed = []
    for pid, frame_ in job.result["parts"].items():
        node = k.nodes.get(pid)
        if node is None:
            continue
        placed.append((pid, part_mesh(node.prims), np.array(frame_["matrix"], dtype=float)))
    return scene_glb(placed)
