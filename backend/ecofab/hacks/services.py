"""FabHacks use cases: the part library, checking a program, solving one (the ``solve`` job)."""

from __future__ import annotations

import itertools
import time
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import Conflict, FileRejected, NotFound, ValidationFailed
from .documents import VariantDoc
from .fabhal import Diagnostic, FabHalError, Severity, parse_program
from .kinematics import Kinematics, KinematicsError
from .library import LibraryError, PartSpec, load_library
from .limits import DEFAULT_STARTS
from .quick_reject import quick_reject
from .solve import loop_feasibility, solve
from .views import GalleryView, ObjectMeshView, PartView, ProgramCheckView, SearchView, SolveView

__all__ = ["MAX_VARIANTS", "NoAnswer", "ProgramRefused", "build_sheet_pdf", "check_program", "library_view",
           "object_mesh", "part_glb", "part_view", "search_programs", "solve_program", "solve_scene_glb",
           "solve_sheet_pdf", "user_library", "validate_search"]


def library_view() -> list[PartView]:
    """Every part with its primitives (type, shape, base frame, connection DoFs), mass and centre of mass."""
    from .display_mesh import has_shipped_mesh

    return [PartView.of(spec, has_shipped_mesh(spec.name)) for spec in load_library().values()]


#: the gallery programs (also the repository's examples/hacks) and the search family's suggested values (from
#: its README: the turnbuckle extensions and ring sizes of seed Figure 4.24)
GALLERY = Path(__file__).with_name("gallery")
SEARCH_SUGGESTIONS: dict[str, dict[str, list[Any]]] = {
    "clip_lights": {"N": [3, 4], "EXT": [4.57, 25.135], "RING": ["RingXS", "RingL"]}}


def connectable_pairs() -> list[list[str]]:
    from .connectivity import CONNECTABLE

    return [list(pair) for pair in sorted(CONNECTABLE)]


def gallery_view() -> list[GalleryView]:
    """The fourteen gallery programs, then the program families for search."""
    def entry(path: Path, parameters: dict[str, list[Any]]) -> GalleryView:
        text = path.read_text(encoding="utf-8")
        first = text.splitlines()[0].lstrip("# ").strip() if text.startswith("#") else path.stem
        title, _, rest = first.partition(" (")
        description = rest.partition("): ")[2] or first
        return GalleryView(name=path.stem, title=title.strip(), description=description.strip(), program=text,
                           parameters=parameters)

    plain = sorted(GALLERY.glob("*.fabhal"), key=lambda p: (p.stem != "demo", p.stem))
    return [entry(p, {}) for p in plain] + [entry(GALLERY / "search" / f"{name}.fabhal", values)
                                            for name, values in SEARCH_SUGGESTIONS.items()]


def user_parts_view(parts: list[dict[str, Any]]) -> list[PartView]:
    """The user's own parts as library entries (group "my objects"), validated: a bad one is a 422 naming it."""
    lib = user_library(parts)
    return [PartView.of(lib[p["name"]], lib[p["name"]].own_mesh is not None) for p in parts]


def object_mesh(data: bytes, filename: str, mm_per_unit: float) -> ObjectMeshView:
    """A mesh file of the user's own object, simplified to a display mesh its part description can carry."""
    from .display_mesh import ObjectMeshError, simplified_object_mesh

    ext = filename.rsplit(".", 1)[-1].lower()
    try:
        v, f, read = simplified_object_mesh(data, ext, mm_per_unit)
    except ObjectMeshError as exc:
        raise FileRejected(f"{filename}: {exc}", file=filename) from None
    return ObjectMeshView(vertices=v.tolist(), faces=f.tolist(), faces_read=read,
                          size_mm=[round(float(x), 1) for x in (v.max(axis=0) - v.min(axis=0))])


def user_library(parts: list[dict[str, Any]] | None) -> dict[str, PartSpec]:
    """The library with the request's own parts added; a bad part description is a 422 naming it."""
    try:
        return load_library(parts)
    except LibraryError as exc:
        raise ValidationFailed(str(exc), errors={"parts": [str(exc)]}) from None


def check_program(text: str, closure: bool = True, parts: list[dict[str, Any]] | None = None,
                  bindings: dict[str, float | str] | None = None) -> ProgramCheckView:
    """Parse and pre-check a FabHaL program: the JSON form with diagnostics (never raises for a bad
    connection; a program that is not FabHaL is a 422 with line and column). ``parts``: user-defined parts;
    ``bindings``: values of a program family's free names (one variant of a search)."""
    lib = user_library(parts)
    try:
        program = parse_program(text, lib, bindings=bindings or None)
    except FabHalError as exc:
        where = {k: v for k, v in (("line", exc.line), ("column", exc.col)) if v is not None}
        raise ValidationFailed(str(exc), errors={"program": [str(exc)]}, **where) from None
    view = ProgramCheckView.of(program)
    if program.ok:
        try:
            k = Kinematics(program, lib)
            view.dofs = len(k.dofs)
            view.loops = sum(1 for e in k.edges if e.loop)
            # the quick reject first (milliseconds); the closure check only when it passes (a solve per loop set)
            # the quick reject is a necessary condition (no side of a loop longer than the rest): it refuses;
            # the closure attempt from a few starts is not (the solve tries many more, and target-guided ones,
            # and closed a loop this check left 2.8 mm open), so what it finds is a warning
            found = [(Severity.ERROR, m) for m in quick_reject(k)]
            if not found and closure:
                found = [(Severity.WARNING, m + "; the solve tries more starts") for m in loop_feasibility(k)]
            for severity, message in found:
                line = int(message.split(":", 1)[0].removeprefix("line ")) if message.startswith("line ") else None
                if line is not None:  # the line is its own field: the message says it once
                    message = message.split(":", 1)[1].strip()
                view.ok = view.ok and severity is not Severity.ERROR
                view.diagnostics.append(Diagnostic(severity, message, line))
        except KinematicsError as exc:
            view.ok = False
            view.diagnostics.append(Diagnostic(Severity.ERROR, str(exc)))
    return view


class ProgramRefused(ValidationFailed):
    """A program the pre-check refuses (its first error, with the line), before any solving."""


def solve_program(text: str, starts: int = DEFAULT_STARTS, relax: bool = True, progress=None,  # noqa: ANN001
                  parts: list[dict[str, Any]] | None = None, seed: int = 0,
                  load_g: float | None = None, bindings: dict[str, float | str] | None = None) -> SolveView:
    """The ``solve`` job: check, build the kinematics, solve; the result has the verdict, per-part world frames
    and weights, and the force on every connection. ``load_g`` (grams) overrides the target object's weight.
    A refused program raises :class:`ProgramRefused` (the job turns it into a JobInputError)."""
    progress = progress or (lambda f, m: None)
    progress(0.02, "reading the program")
    # the solve closes the loops itself and says so if it cannot
    view = check_program(text, closure=False, parts=parts, bindings=bindings)
    first = view.first_error()
    if first is not None:
        where = {"line": first.line} if first.line else {}
        prefix = f"line {first.line}: " if first.line else ""
        raise ProgramRefused(prefix + first.message, errors={"program": [first.message]}, **where)
    lib = user_library(parts)
    k = Kinematics(parse_program(text, lib, bindings=bindings or None), lib)
    if load_g is not None:
        k.set_load(load_g)
    result = solve(k, starts=starts, seed=seed, relax=relax, progress=lambda f, m: progress(0.05 + 0.9 * f, m))
    return SolveView(dofs=len(k.dofs), loops=view.loops or 0, result=result, history=result.history)


#: a search solves every combination of its parameter values; more than this is refused (ask for fewer values)
MAX_VARIANTS = 200


def owned_shortfall(k: Kinematics, owned: dict[str, int]) -> str | None:
    """What a program needs beyond the parts the user owns ("needs 3 × RingL; you own 2"), or None. Parts are
    counted by class (a parametric turnbuckle of any length is a ParamTurnbuckle); classes not in ``owned`` are
    not limited."""
    from collections import Counter

    used = Counter(n.spec.name.split("(")[0] for n in k.nodes.values() if n.spec is not None)
    short = [f"{n} × {name}" for name, n in sorted(used.items()) if name in owned and n > owned[name]]
    if not short:
        return None
    have = ", ".join(f"{owned[name]} × {name}" for name, n in sorted(used.items()) if name in owned and n > owned[name])
    return f"needs {', '.join(short)}; you own {have}"


def search_programs(text: str, parameters: dict[str, list[float | str]], starts: int,
                    progress, owned: dict[str, int] | None = None) -> SearchView:  # noqa: ANN001
    """The ``search`` job (seed 4.2.6): solve one program for every combination of ``parameters`` (names the
    program uses but does not define: numbers such as a turnbuckle extension, or part class names such as a
    ring size) and rank the variants — solved ones first, by designed target error (mm + degrees), then by
    how far gravity moves the target from there (mm). A variant that needs more of a part than ``owned`` says
    so and is not solved."""
    names, combos = validate_search(text, parameters)
    variants: list[VariantDoc] = []
    t0 = time.perf_counter()
    for i, combo in enumerate(combos):
        bindings = dict(zip(names, combo, strict=True))
        progress(0.02 + 0.96 * i / len(combos), f"variant {i + 1} of {len(combos)}: "
                 + ", ".join(f"{k}={v}" for k, v in bindings.items()))
        entry: VariantDoc = {"parameters": bindings, "success": False, "message": ""}
        try:
            program = parse_program(text, bindings=bindings)
        except FabHalError as exc:
            entry.update({"success": False, "message": str(exc)})
            variants.append(entry)
            continue
        problems = [d.message for d in program.diagnostics if d.severity is Severity.ERROR]
        k = None
        if not problems:
            try:
                k = Kinematics(program)
                short = owned_shortfall(k, owned or {})
                problems = [short] if short else quick_reject(k)
            except KinematicsError as exc:
                problems = [str(exc)]
        if problems or k is None:
            entry.update({"success": False, "message": problems[0]})
            variants.append(entry)
            continue
        # a search screens variants: each gets its ``starts`` and no escalation to ESCALATED_STARTS (a variant
        # that misses would cost 65 starts, 20–35 s, where its ranking is settled by the first few); the variant
        # a person picks is solved in full when they open it
        r = solve(k, starts=starts, escalate_to=starts, screening=True)
        entry.update({"success": r.success, "verdict": r.verdict, "message": r.message,
                      "designed_error_mm": r.designed_error_mm, "designed_error_deg": r.designed_error_deg,
                      "target_error_mm": r.target_error_mm, "target_error_deg": r.target_error_deg,
                      "max_residual_mm": r.max_residual_mm, "fell_off": r.fell_off, "parts": len(k.nodes),
                      "dofs": len(k.dofs), "seconds": round(r.seconds, 3)})
        variants.append(entry)
    # solved first; then the target error at rest, where it hangs (to 0.01, so ties are ties); then the designed one
    variants.sort(key=lambda v: (not v["success"],
                                 round(v.get("target_error_mm", np.inf) + v.get("target_error_deg", np.inf), 2),
                                 v.get("designed_error_mm", np.inf) + v.get("designed_error_deg", np.inf)))
    return SearchView(variants=variants, count=len(variants), solved=sum(v["success"] for v in variants),
                      seconds=round(time.perf_counter() - t0, 3))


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


def part_view(name: str) -> PartView:
    """One library part (as in the listing) with its display mesh as JSON arrays."""
    from .display_mesh import display_mesh, has_shipped_mesh, mesh_arrays  # trimesh: only when a mesh is asked for

    spec = _shipped_part(name)
    return PartView.of(spec, has_shipped_mesh(name), mesh=mesh_arrays(display_mesh(name, spec.primitives)))


def part_glb(name: str) -> bytes:
    from .display_mesh import display_mesh, scene_glb

    spec = _shipped_part(name)
    return scene_glb([(name, display_mesh(name, spec.primitives), np.eye(4))])


def _shipped_part(name: str) -> PartSpec:
    lib = load_library()
    if name not in lib:
        raise NotFound(f"the library has no part {name!r}; GET /api/hacks/parts lists them")
    return lib[name]


def _finished_solve(rt, job_id: str, owner):  # noqa: ANN001, ANN202 — the runtime, a job record and its owner
    """A succeeded FabHacks solve job of ``owner`` (404 when there is none by that id, 409 while it has no result)."""
    from ..jobs import service as jobs

    job = jobs.get_job(rt, job_id, owner=owner)
    if job.tool != "hacks" or job.kind != "solve":
        raise NotFound(f"job {job_id} is not a FabHacks solve")
    if job.status != "succeeded" or not job.result:
        raise Conflict(f"job {job_id} has no solved assembly yet: it is {job.status}", job_status=job.status)
    return job


def solve_scene_glb(rt, job_id: str, owner) -> bytes:  # noqa: ANN001
    """The glTF scene of a succeeded solve job: each part's display mesh at its solved world frame."""
    from .display_mesh import display_mesh, scene_glb

    job = _finished_solve(rt, job_id, owner)
    lib = user_library(job.params.get("parts") or [])
    k = Kinematics(parse_program(job.params["program"], lib, bindings=job.params.get("bindings") or None), lib)
    placed = []
    for pid, frame_ in job.result["parts"].items():
        node = k.nodes.get(pid)
        if node is None:
            continue
        placed.append((pid, display_mesh(node.spec.name if node.spec else None, node.prims,
                                         node.spec.own_mesh if node.spec else None),
                       np.array(frame_["matrix"], dtype=float)))
    return scene_glb(placed)


class NoAnswer(Conflict):
    """A solve that found nothing to build (short, falls apart, cannot close): it has no build sheet."""


def build_sheet_pdf(text: str, result: dict[str, Any], parts: list[dict[str, Any]] | None = None,
                    bindings: dict[str, float | str] | None = None, load_g: float | None = None) -> bytes:
    """The build sheet (PDF) of a solve's answer: ``result`` is the solve job's result (``SolveView.to_dict()``)
    for program ``text``; its rest pose (``parameters``) is what the steps' pictures show. A result that is no
    answer raises :class:`NoAnswer`."""
    from .build_sheet import build_sheet, has_answer
    from .sheet_pdf import sheet_pdf
    from .sheet_render import render_step_pictures

    if not has_answer(result):
        raise NoAnswer(f"there is nothing to build: the solve's verdict is {result.get('verdict')!r} "
                       f"({result.get('message', '')})", verdict=result.get("verdict"))
    lib = user_library(parts)
    try:
        program = parse_program(text, lib, bindings=bindings or None)
        k = Kinematics(program, lib)
    except (FabHalError, KinematicsError) as exc:  # solved once, it no longer reads (the library changed since)
        raise Conflict(f"the solved program no longer reads: {exc}; solve it again") from None
    x = np.asarray(result.get("parameters") or [], dtype=float)
    if x.shape != (len(k.dofs),):
        raise Conflict(f"the solve's answer has {x.size} connection parameters where the program has "
                       f"{len(k.dofs)}: solve it again")
    def pair(a: str, b: str) -> tuple[float, float] | None:
        return (float(result[a]), float(result[b])) if result.get(a) is not None and result.get(b) is not None \
            else None

    # the result's own message names parts by their program ids; the sheet says the rest error in words
    sheet = build_sheet(program, k, x, verdict=str(result.get("verdict", "")), message=str(result.get("message", "")),
                        fix=result.get("fix") or [], text=text, load_g=load_g,
                        rest_error=pair("target_error_mm", "target_error_deg"),
                        tolerance=pair("tolerance_mm", "tolerance_deg"))
    poses, _ = k.poses(x)
    return sheet_pdf(sheet, render_step_pictures(sheet, k, poses))


def solve_sheet_pdf(rt, job_id: str, owner) -> bytes:  # noqa: ANN001
    """The build sheet of a succeeded solve job (404: no such solve; 409: not finished, or nothing to build)."""
    job = _finished_solve(rt, job_id, owner)
    return build_sheet_pdf(job.params["program"], job.result, job.params.get("parts") or [],
                           job.params.get("bindings") or None, job.params.get("load_g"))
