"""Knit-tool use cases of meshes and layouts: storing an uploaded mesh, checking a composition on it, its cross
field, meshing it into a layout (``pipeline.layout``) and storing and reading layouts. The work is the pipeline's;
these load, translate its refusals into 422s and serialise."""

from __future__ import annotations

import io
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from ..errors import FileRejected, NotFound, ValidationFailed
from . import pipeline
from .mesh.cross_field import FieldError, field_index, field_singularities
from .mesh.grid_map import GridMapError
from .mesh.rules import RuleError
from .mesh.seams import SeamError
from .mesh.surface import MeshError, Surface, load_surface, surface_from_arrays
from .pipeline import Layout
from .refusals import translated
from .views import (
    CoarseMeshView,
    CoarsePatchView,
    FieldView,
    FixtureEntryView,
    FixtureMeshView,
    FoundSingularityView,
    GridMapView,
    HelixView,
    IrregularVertexView,
    LayoutMadeView,
    LayoutView,
    MeshGeometryView,
    MeshView,
    PatchSideView,
    QuadMeshView,
    RuleEntryView,
    RulesCheckView,
    RulesDocument,
    SeamTransitionView,
    SingularityView,
    StageSecondsView,
    TemplateIrregularView,
    TemplateLayoutView,
    VocabularyView,
)

if TYPE_CHECKING:  # a type only: the command line's layout touches no database (the ORM costs 0.5 s to import)
    from ..store.unit_of_work import UnitOfWork
    from .pipeline import AnnotationsInput

#: how a stored mesh's or layout's arrays are kept in the blob store: NumPy's .npz
MESH_ARRAYS_TYPE = "application/x-npz"

__all__ = ["build_field", "build_grid_map", "check_rules", "create_fixture_mesh", "create_mesh", "get_layout",
           "get_mesh", "grid_map_view", "layout_glb", "load_layout", "make_layout", "mesh_geometry", "mesh_surface",
           "mesh_surfaces", "require_composition", "store_layout", "stored_layout", "template_layout_view",
           "check_template", "translated", "vocabulary_view"]


def create_mesh(uow: UnitOfWork, data: bytes, filename: str, scale: float = 1.0) -> MeshView:
    """Read, clean and store an upload; its summary (χ, genus, boundaries, bounding box) with an id."""
    try:
        surface = load_surface(data, filename, scale)
    except MeshError as exc:
        raise FileRejected(str(exc), file=filename, where_cm=exc.where) from None
    return _store_surface(uow, surface, filename, scale)


def _store_surface(uow: UnitOfWork, surface: Surface, filename: str, scale: float) -> MeshView:
    buf = io.BytesIO()
    np.savez_compressed(buf, V=surface.V.round(6), F=surface.F)
    with uow:
        # the arrays go to the blob store (a 200 000-face mesh is megabytes of JSON in a row that every read of
        # the row would parse); the row keeps the name, the scale, the summary and the blob's id
        arrays = uow.blobs.put(buf.getvalue(), filename=f"{filename}.npz", media_type=MESH_ARRAYS_TYPE)
        rec = uow.knit_meshes.add({"name": filename, "scale": scale, "arrays": arrays.id,
                                   "summary": surface.summary()}, name=filename[:200])
        view = MeshView.of(rec.id, filename, rec.data["summary"])
        uow.commit()
    return view


def create_fixture_mesh(uow: UnitOfWork, name: str) -> FixtureMeshView:
    """Store a generated fixture (``fixtures.FIXTURES``) as a mesh; with it, the composition it is meant for."""
    from .mesh.fixtures import FIXTURES, fixture

    if name not in FIXTURES:
        raise NotFound(f"there is no fixture {name!r}; there are {', '.join(FIXTURES)}")
    V, F, rules = fixture(name)
    view = _store_surface(uow, surface_from_arrays(V, F, f"{name}.obj"), f"{name}.obj", 1.0)
    return FixtureMeshView(mesh=view, annotations=cast(RulesDocument, rules))


def mesh_geometry(uow: UnitOfWork, mesh_id: str) -> MeshGeometryView:
    """A stored mesh's vertices (cm) and triangles, for drawing and for placing rules by clicking on it."""
    surface = mesh_surface(uow, mesh_id)
    return MeshGeometryView(id=mesh_id, vertices=np.round(surface.V, 4).tolist(), triangles=surface.F.tolist())


def vocabulary_view() -> VocabularyView:
    """The composition rules with their knitter's names and singularities, the texture library, the fixtures."""
    from .mesh.fixtures import FIXTURE_TITLES
    from .mesh.rules import RULE_TITLES, RULES
    from .pattern.textures import TEXTURES

    rules = [RuleEntryView(code=code, title=RULE_TITLES[code], makes=makes,
                           kind="contraction" if code.startswith("C") else "expansion",
                           singularities=[str(i) for i in indices], index_sum=str(sum(indices)))
             for code, (indices, makes) in RULES.items()]
    return VocabularyView(rules=rules, textures={k: list(v) for k, v in TEXTURES.items()},
                          fixtures=[FixtureEntryView(name=k, title=v) for k, v in FIXTURE_TITLES.items()])


def _mesh(uow: UnitOfWork, mesh_id: str) -> Any:
    rec = uow.knit_meshes.get(mesh_id)
    if rec is None:
        raise NotFound(f"there is no mesh with id {mesh_id!r}; upload it with POST /api/knit/meshes")
    return rec


def get_mesh(uow: UnitOfWork, mesh_id: str) -> MeshView:
    with uow:
        rec = _mesh(uow, mesh_id)
        return MeshView.of(rec.id, rec.data["name"], rec.data["summary"])


def mesh_surfaces(uow: UnitOfWork, mesh_ids: list[str]) -> list[Surface]:
    """Stored meshes as surfaces (V in cm, F), read in one unit of work."""
    with uow:
        out = []
        for m in mesh_ids:
            d = _mesh(uow, m).data
            if "arrays" in d:
                with np.load(io.BytesIO(uow.blobs.read(uow.blobs.get(d["arrays"])))) as z:
                    V, F = z["V"].astype(float), z["F"].astype(int)
            else:  # stored before the arrays moved to the blob store
                V, F = np.array(d["V"], float), np.array(d["F"], int)
            out.append(surface_from_arrays(V, F, d["name"]))
    return out


def mesh_surface(uow: UnitOfWork, mesh_id: str) -> Surface:
    return mesh_surfaces(uow, [mesh_id])[0]


def check_rules(surface: Surface, rules: AnnotationsInput) -> RulesCheckView:
    """The composition's problems (index sum against χ, placement) in knitter's terms; 422 for a bad file."""
    with translated():
        comp = pipeline.composition(surface, rules)
    return RulesCheckView(ok=not comp.problems, problems=comp.problems, grid_cm=comp.grid_cm,
                          euler_characteristic=surface.euler_characteristic,
                          singularities=[SingularityView.of(s, comp.surface.V) for s in comp.singularities])


def build_field(surface: Surface, rules: AnnotationsInput) -> FieldView:
    """Stage 1 of the pipeline: the cross field with the composition's singularities, verified, and its course
    and wale directions per face (for drawing). A composition that does not add up is a 422 saying what to add."""
    t0 = time.perf_counter()
    with translated():
        made = pipeline.cross_field(surface, rules)
    surface, singular, field = made.surface, made.singularities, made.field
    found = field_index(surface, field)
    libigl = field_singularities(surface, field)
    wanted = {s.vertex: s.index for s in singular}
    course, wale = field.field_vectors()
    return FieldView(
        euler_characteristic=surface.euler_characteristic, genus=surface.genus,
        boundaries=len(surface.boundary_loops), singularities=[SingularityView.of(s, surface.V) for s in singular],
        exact=found == wanted, libigl_agrees=libigl == {v: i for v, i in wanted.items() if i.denominator > 1},
        found=[FoundSingularityView(vertex=v, index=float(i), position_cm=surface.V[v].round(4).tolist())
               for v, i in sorted(found.items())],
        residual=field.residual, faces=len(surface.F), vertices=surface.V.round(4).tolist(),
        triangles=surface.F.tolist(), course=course.round(5).tolist(), wale=wale.round(5).tolist(),
        seconds=round(time.perf_counter() - t0, 4))


def make_layout(surface: Surface, rules: AnnotationsInput, grid_cm: float | None = None,
                progress: Callable[[float, str], None] | None = None) -> Layout:
    """:func:`pipeline.layout`, its refusals as 422s."""
    with translated():
        return pipeline.layout(surface, rules, grid_cm, progress)


def grid_map_view(lay: Layout) -> GridMapView:
    """A layout as the grid endpoints and GET /layouts/<id> serve it."""
    qm, cm = lay.quad_mesh(), lay.coarse_mesh()
    quad_mesh = QuadMeshView(
        vertices=qm["vertices"], quads=qm["quads"], euler_characteristic=qm["euler_characteristic"],
        irregular=[IrregularVertexView(**x) for x in qm["irregular"]], boundary_vertices=qm["boundary_vertices"],
        notes=qm["notes"], on_triangle=qm["on_triangle"])
    coarse_mesh = CoarseMeshView(
        patches=[CoarsePatchView(id=int(p["id"]), quads=list(p["quads"]),
                                 sides=[PatchSideView(vertices=list(x["vertices"]), quads_along=int(x["quads_along"]),
                                                      kind=str(x["kind"]), closed=bool(x["closed"]))
                                        for x in p["sides"]],
                                 directions=p["directions"], area_cm2=float(p["area_cm2"])) for p in cm["patches"]],
        separatrices=cm["separatrices"], patch_graph=[list(e) for e in cm["patch_graph"]],
        singularities=[SingularityView.read(x) for x in cm["singularities"]],
        euler_characteristic=int(cm["euler_characteristic"]))
    return GridMapView(
        euler_characteristic=lay.euler_characteristic, grid_cm=lay.grid_cm, warnings=lay.warnings,
        singularities=[SingularityView.read(x) for x in lay.singularities], seams=lay.seams,
        seam_transitions=[SeamTransitionView(quarter_turns=int(x["quarter_turns"]),
                                             translation=[int(t) for t in x["translation"]])
                          for x in lay.seam_transitions],
        flipped_triangles=lay.flipped_triangles, integer_error=lay.integer_error, rounding=lay.rounding,
        fold_overs_cm=lay.fold_overs_cm.tolist(), solves=lay.solves, map_notes=lay.map_notes,
        helices=[HelixView(quads=int(h["quads"]), closed=bool(h["closed"]), polyline_cm=h["polyline_cm"],
                           suggestion=str(h["suggestion"])) for h in lay.helices],
        uv=lay.uv.tolist(), cut_faces=lay.cut_faces.tolist(), cut_to_vertex=lay.cut_to_vertex.tolist(),
        vertices=lay.vertices.tolist(), triangles=lay.triangles.tolist(), quad_mesh=quad_mesh,
        coarse_mesh=coarse_mesh, stage_seconds=StageSecondsView(**{k: float(lay.stage_seconds.get(k, 0.0)) for k in
                                                                   ("prepare", "field", "grid_map", "quads")}),
        seconds=lay.seconds)


def build_grid_map(surface: Surface, rules: AnnotationsInput, grid_cm: float | None = None,
                   progress: Callable[[float, str], None] | None = None) -> GridMapView:
    """Stages 1–3 and the helix check (:func:`pipeline.layout`): the field, the seamless integer-grid map at
    ``grid_cm`` (or the rules file's ``grid_cm``) with its seams, fold-overs and helices, and the quad mesh and
    patches. ``progress(fraction, message)`` per stage."""
    return grid_map_view(make_layout(surface, rules, grid_cm, progress))


# --- layouts as stored resources ----------------------------------------------------------------------------

def store_layout(uow: UnitOfWork, mesh_id: str, annotations: RulesDocument, lay: Layout,
                 layout_id: str | None = None) -> LayoutMadeView:
    """Store a layout (its arrays as a ``.npz`` blob, the row with the mesh, annotations and summary), in one
    unit of work. With ``layout_id`` (a layout job's id) it is stored once: a job run again after a lost worker
    finds the one it stored and adds none."""
    with uow:
        if layout_id is not None and (rec := uow.knit_layouts.get(layout_id)) is not None:
            return LayoutMadeView.of(rec.id, rec.data["summary"])
        name = f"layout at {lay.grid_cm:g} cm"
        arrays = uow.blobs.put(pipeline.layout_to_npz(lay), filename=f"{name}.npz", media_type=MESH_ARRAYS_TYPE)
        rec = uow.knit_layouts.add({"mesh_id": mesh_id, "grid_cm": lay.grid_cm, "annotations": annotations,
                                    "arrays": arrays.id, "summary": lay.summary()}, doc_id=layout_id, name=name)
        view = LayoutMadeView.of(rec.id, rec.data["summary"])
        uow.commit()
    return view


def stored_layout(uow: UnitOfWork, layout_id: str) -> LayoutMadeView | None:
    """The layout stored under ``layout_id``, if there is one (a layout job's earlier attempt may have)."""
    with uow:
        rec = uow.knit_layouts.get(layout_id)
        return None if rec is None else LayoutMadeView.of(rec.id, rec.data["summary"])


def load_layout(uow: UnitOfWork, layout_id: str) -> Layout:
    """A stored layout (404 when there is none)."""
    return _load_layout(uow, layout_id)[1]


def _load_layout(uow: UnitOfWork, layout_id: str) -> tuple[Any, Layout]:
    with uow:
        rec = uow.knit_layouts.get(layout_id)
        if rec is None:
            raise NotFound(f"there is no layout with id {layout_id!r}; make one with POST /api/knit/layouts")
        data = rec.data
        raw = uow.blobs.read(uow.blobs.get(data["arrays"])) if "arrays" in data else None
    with translated():
        if raw is not None:
            return rec, pipeline.layout_from_npz(raw)
        # copied from a layout job's result by migration 0013 (a migration writes no blobs): read as it was served
        return rec, pipeline.layout_from_document(data["document"])


def get_layout(uow: UnitOfWork, layout_id: str) -> LayoutView:
    """A stored layout as the grid map served it: quads, patches, the map, helices, warnings."""
    rec, lay = _load_layout(uow, layout_id)
    return LayoutView(**vars(grid_map_view(lay)), id=rec.id, mesh_id=rec.data.get("mesh_id"))


def require_composition(uow: UnitOfWork, mesh_id: str, rules: AnnotationsInput) -> None:
    """What a field or layout request can be refused for at once (before its job): an unknown mesh (404), a
    composition whose indices cannot work on it (422, saying what to add)."""
    check = check_rules(mesh_surface(uow, mesh_id), rules)
    if not check.ok:
        raise ValidationFailed(check.problems[0], errors={"rules": check.problems})


def check_template(uow: UnitOfWork, mesh_ids: list[str], rules: AnnotationsInput) -> None:
    """What a template request can be refused for at once (before its job): an unknown mesh (404), variations
    without the same triangles, a composition that cannot work on the first (422)."""
    from .layout.templates import TemplateError, check_variations

    shapes = mesh_surfaces(uow, mesh_ids)
    try:
        check_variations(shapes)
    except TemplateError as exc:
        raise ValidationFailed(str(exc), errors={"mesh_ids": [str(exc)]}) from None
    check = check_rules(shapes[0], rules)
    if not check.ok:
        raise ValidationFailed(check.problems[0], errors={"rules": check.problems})


def template_layout_view(uow: UnitOfWork, mesh_ids: list[str], rules: AnnotationsInput,
                         grid_cm: float) -> TemplateLayoutView:
    """A parametric template (stored meshes with the same triangles) meshed with one quad layout: the shared
    quads and irregular vertices, and each variation's quad vertex positions."""
    from .layout.templates import TemplateError, template_layout

    t0 = time.perf_counter()
    shapes = mesh_surfaces(uow, mesh_ids)
    with translated():
        mirrored = pipeline.mirrored(shapes[0], rules)
    try:
        layout = template_layout(shapes, mirrored, grid_cm)
    except RuleError as exc:
        raise ValidationFailed(str(exc), errors={"rules": [str(exc)]}, rule=exc.rule) from None
    except SeamError as exc:
        raise ValidationFailed(str(exc), errors={"seams": [str(exc)]}) from None
    except (TemplateError, FieldError, GridMapError) as exc:
        raise ValidationFailed(str(exc), errors={"mesh_ids": [str(exc)]}) from None
    qm = layout.quads
    return TemplateLayoutView(
        variations=len(shapes), grid_cm=grid_cm, quads=qm.quads.tolist(), euler_characteristic=qm.euler_characteristic,
        irregular=[TemplateIrregularView(vertex=int(v), valence=int(qm.valence[v])) for v in qm.irregular],
        positions_cm=[p.round(4).tolist() for p in layout.positions], helices=layout.helices,
        seconds=round(time.perf_counter() - t0, 4))


#: patch colours for viewing (glTF): a qualitative palette, cycled
_PATCH_RGBA = [(228, 26, 28), (55, 126, 184), (77, 175, 74), (152, 78, 163), (255, 127, 0), (166, 86, 40),
               (247, 129, 191), (153, 153, 153)]


def layout_glb(quad_mesh: dict[str, Any], coarse_mesh: dict[str, Any]) -> bytes:
    """A binary glTF of the layout for viewing: each patch's quads (two triangles each) in its own colour, in
    metres with y up (glTF's convention; our frames are cm, z up)."""
    import trimesh

    V = np.array(quad_mesh["vertices"], float)
    Q = np.array(quad_mesh["quads"], int).reshape(-1, 4)
    scene = trimesh.Scene()
    to_gltf = np.diag([1e-2, 1e-2, 1e-2, 1.0]) @ trimesh.transformations.rotation_matrix(-np.pi / 2, [1, 0, 0])
    for k, patch in enumerate(coarse_mesh["patches"] or [{"quads": list(range(len(Q)))}]):
        quads = Q[patch["quads"]]
        if not len(quads):
            continue
        tris = np.vstack([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
        mesh = trimesh.Trimesh(V, tris, process=False)
        mesh.remove_unreferenced_vertices()
        mesh.visual.face_colors = [*_PATCH_RGBA[k % len(_PATCH_RGBA)], 255]  # type: ignore[union-attr]
        scene.add_geometry(mesh, node_name=f"patch{k}", geom_name=f"patch{k}", transform=to_gltf)
    return scene.export(file_type="glb")
