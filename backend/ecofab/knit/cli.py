"""``ecofab knit …``: generated fixtures, and the cross field of a mesh with a composition."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

__all__ = ["register"]


def cmd_fixture(args: argparse.Namespace) -> int:
    import trimesh

    from .fixtures import FIXTURES, fixture

    if args.name not in FIXTURES:
        raise SystemExit(f"ecofab knit: no fixture {args.name!r}; there are {', '.join(FIXTURES)}")
    V, F, rules = fixture(args.name)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    trimesh.Trimesh(V, F, process=False).export(out / f"{args.name}.obj")
    (out / f"{args.name}.rules.json").write_text(json.dumps(rules, indent=2) + "\n")
    print(f"wrote {out / (args.name + '.obj')} ({len(F)} faces, cm) and {out / (args.name + '.rules.json')}")
    return 0


def _run(args: argparse.Namespace, *steps):  # noqa: ANN002, ANN202
    """Load the mesh and rules named on the command line and apply each ``step(surface, rules)``; a problem
    with the files or the composition ends the command with its message."""
    from ..errors import ApiError
    from .surface import MeshError, load_surface

    path = Path(args.mesh)
    if not path.is_file():
        raise SystemExit(f"ecofab knit: {args.mesh}: no such file")
    try:
        surface = load_surface(path.read_bytes(), path.name, args.scale)
        rules = json.loads(Path(args.rules).read_text()) if args.rules else {"rules": []}
        return path, [step(surface, rules) for step in steps]
    except (MeshError, ApiError, json.JSONDecodeError, OSError) as exc:
        raise SystemExit(f"ecofab knit: {exc}") from None


def cmd_field(args: argparse.Namespace) -> int:
    from .services import build_field, build_grid_map

    t0 = time.perf_counter()
    path, (out, grid) = _run(args, build_field, lambda s, r: build_grid_map(s, r, args.grid)
                             if (args.grid or r.get("grid_cm")) else None)
    summary = {"euler_characteristic": out["euler_characteristic"], "genus": out["genus"],
               "boundaries": out["boundaries"], "singularities": [
                   {"index": s["index"], "position_cm": s["position_cm"]} for s in out["singularities"]],
               "exact": out["exact"], "libigl_agrees": out["libigl_agrees"], "faces": out["faces"],
               "seconds": round(time.perf_counter() - t0, 3)}
    if grid:
        summary["grid"] = {k: grid[k] for k in ("grid_cm", "seams", "seam_transitions", "flipped_triangles",
                                                "integer_error", "rounding", "stage_seconds")}
        summary["helices"] = [{k: h[k] for k in ("quads", "closed", "suggestion")} for h in grid["helices"]]
    if args.json:
        json.dump(summary, sys.stdout, indent=2)
        print()
    else:
        print(f"{path.name}: χ = {summary['euler_characteristic']}, {len(summary['singularities'])} singularities, "
              f"field {'has exactly those' if summary['exact'] else 'DOES NOT match them'}; "
              f"{summary['faces']} faces, {summary['seconds']:.2f} s")
        if grid:
            g = summary["grid"]
            print(f"  grid {g['grid_cm']:g} cm: {g['seams']} seam edges, transitions "
                  f"{[(t['quarter_turns'], *t['translation']) for t in g['seam_transitions']][:6]}, "
                  f"{g['flipped_triangles']} flipped triangles, {len(summary['helices'])} helices")
            for h in summary["helices"]:
                print(f"  helix: {h['suggestion']}")
    return 0 if out["exact"] else 1


def cmd_layout(args: argparse.Namespace) -> int:
    from .services import build_grid_map, layout_glb

    t0 = time.perf_counter()
    path, (out,) = _run(args, lambda s, r: build_grid_map(s, r, args.grid))
    qm = out["quad_mesh"]
    stem = Path(args.out) if args.out else path.with_suffix("")
    stem.parent.mkdir(parents=True, exist_ok=True)
    layout = {"euler_characteristic": qm["euler_characteristic"], "surface_euler_characteristic":
              out["euler_characteristic"], "grid_cm": out["grid_cm"],
              "singularities": [{"index": s["index"], "position_cm": s["position_cm"]} for s in out["singularities"]],
              "quads": len(qm["quads"]), "patches": len(out["coarse_mesh"]["patches"]),
              "irregular_vertices": qm["irregular"],
              "helices": [{k: h[k] for k in ("quads", "closed", "polyline_cm", "suggestion")} for h in out["helices"]],
              "flipped_triangles": out["flipped_triangles"], "seam_transitions": out["seam_transitions"],
              "warnings": out["warnings"],
              "stage_seconds": out["stage_seconds"], "seconds": round(time.perf_counter() - t0, 3),
              "quad_mesh": {"vertices": qm["vertices"], "quads": qm["quads"], "on_triangle": qm["on_triangle"]},
              "coarse_mesh": out["coarse_mesh"]}
    Path(f"{stem}.layout.json").write_text(json.dumps(layout) + "\n")
    lines = [f"v {x} {y} {z}" for x, y, z in qm["vertices"]] + \
        [f"f {a + 1} {b + 1} {c + 1} {d + 1}" for a, b, c, d in qm["quads"]]
    Path(f"{stem}.quads.obj").write_text("# ecofab knit layout: quads, cm\n" + "\n".join(lines) + "\n")
    Path(f"{stem}.layout.glb").write_bytes(layout_glb(qm, out["coarse_mesh"]))
    if args.json:
        json.dump({k: v for k, v in layout.items() if k not in ("quad_mesh", "coarse_mesh")}, sys.stdout, indent=2)
        print()
    else:
        print(f"{path.name}: {layout['quads']} quads in {layout['patches']} patches at {out['grid_cm']:g} cm, "
              f"χ {qm['euler_characteristic']} "
              f"(surface {out['euler_characteristic']}), {len(qm['irregular'])} irregular vertices, "
              f"{len(layout['helices'])} helices, {layout['seconds']:.2f} s; wrote {stem}.layout.json, "
              f"{stem}.quads.obj and {stem}.layout.glb")
        for w in out["warnings"]:
            print(f"  warning: {w}")
    return 0 if not layout["helices"] and qm["euler_characteristic"] == out["euler_characteristic"] else 1


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("knit", help="knit templates: fixtures, cross fields, quad layouts")
    s = p.add_subparsers(dest="knit_command", required=True)
    f = s.add_parser("fixture", help="write a generated fixture mesh (OBJ, cm) and its rule set")
    f.add_argument("name", help="tube, hat, capsule, pants or torus")
    f.add_argument("--out", required=True, help="directory to write NAME.obj and NAME.rules.json into")
    f.set_defaults(func=cmd_fixture)
    c = s.add_parser("field", help="check a composition on a mesh, build its cross field and integer-grid map")
    c.add_argument("mesh", help="an .obj, .ply, .stl or .off file")
    c.add_argument("--rules", help="a rules JSON file (as written by ecofab knit fixture)")
    c.add_argument("--scale", type=float, default=1.0, help="multiply coordinates by this to get centimetres")
    c.add_argument("--grid", type=float, help="quad size in cm (default: the rules file's grid_cm); adds the "
                                               "integer-grid map and the helix check")
    c.add_argument("--json", action="store_true")
    c.set_defaults(func=cmd_field)
    lay = s.add_parser("layout", help="mesh a surface into quads: field, integer-grid map, quads, helix check")
    lay.add_argument("mesh", help="an .obj, .ply, .stl or .off file")
    lay.add_argument("--rules", help="a rules JSON file")
    lay.add_argument("--grid", type=float, help="quad size in cm (default: the rules file's grid_cm)")
    lay.add_argument("--scale", type=float, default=1.0, help="multiply coordinates by this to get centimetres")
    lay.add_argument("--out", help="output path without extension (default: next to the mesh)")
    lay.add_argument("--json", action="store_true")
    lay.set_defaults(func=cmd_layout)
