"""``ecofab knit …``: generated fixtures, the cross field and quad layout of a mesh, its labels, its pattern."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from .defaults import DEFAULT_GAUGE, DEFAULT_METRES_PER_100G

__all__ = ["register"]

NO_REPAIR_HELP = ("refuse a mesh with defects (non-manifold edges or vertices, mixed winding, small holes) instead of "
                  "repairing it")


def cmd_fixture(args: argparse.Namespace) -> int:
    import trimesh

    from .mesh.fixtures import FIXTURES, fixture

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
    path = Path(args.mesh)
    if not path.is_file():
        raise SystemExit(f"ecofab knit: {args.mesh}: no such file")
    data = path.read_bytes()  # the input is read before the meshing libraries are imported (start-up, issue 18)
    from ..errors import ApiError
    from .mesh.surface import MeshError, load_surface

    try:
        surface = load_surface(data, path.name, args.scale, repair=not args.no_repair)
        rules = json.loads(Path(args.rules).read_text()) if args.rules else {"rules": []}
        views = [step(surface, rules) for step in steps]
    except (MeshError, ApiError, json.JSONDecodeError, OSError) as exc:
        raise SystemExit(f"ecofab knit: {exc}") from None
    # what the clean-up and the repair changed, on stderr: the mesh laid out is not the file as it was
    for note in surface.notes:
        print(f"{path.name}: {note}", file=sys.stderr)
    return path, [None if v is None else v.to_dict() for v in views]


def _services():  # noqa: ANN202 — imported once _run has read the input
    from . import services

    return services


def cmd_field(args: argparse.Namespace) -> int:
    t0 = time.perf_counter()
    path, (out, grid) = _run(args, lambda s, r: _services().build_field(s, r),
                             lambda s, r: _services().build_grid_map(s, r, args.grid)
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
    t0 = time.perf_counter()
    path, (out,) = _run(args, lambda s, r: _services().build_grid_map(s, r, args.grid))
    layout_glb = _services().layout_glb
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


def _json_file(path: str, what: str) -> dict:
    from ..errors import FileRejected

    p = Path(path)
    if not p.is_file():
        raise FileRejected(f"{path}: no such file ({what})", file=path)
    if p.stat().st_size > 64 * 2**20:
        raise FileRejected(f"{path}: larger than 64 MB; is it a {what}?", file=path)
    try:
        doc = json.loads(p.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise FileRejected(f"{path}: not JSON ({exc})", file=path) from None
    if not isinstance(doc, dict):
        raise FileRejected(f"{path}: a {what} is a JSON object", file=path)
    return doc


def cmd_label(args: argparse.Namespace) -> int:
    layout = _json_file(args.layout, "layout (written by ecofab knit layout)")
    labels = _json_file(args.labels, "labels file") if args.labels else {}
    from .pattern_services import design_view  # after reading the input (start-up, issue 18)

    view = design_view(layout, labels, complete=args.complete).to_dict()
    r = view["result"]
    if args.json:
        json.dump(view, sys.stdout, indent=2)
        print()
    elif r["knittable"]:
        print(f"{args.layout}: knittable; {len(r['pieces'])} piece(s), seams on sides {r['seams'] or 'none'} "
              f"({r['seconds']:.2f} s)")
        for p in r["labels"]["patches"]:
            print(f"  patch {p['patch']}: rows towards {p['orientation']}, {p['shaping']}"
                  f"{' leaning ' + p['lean'] if p['lean'] != 'even' else ''}, {p['texture']}")
        for note in r.get("shaping_notes") or []:  # what the shaping does to the shape, in words
            print(f"  {note}")
    else:
        print(f"{args.layout}: not knittable:")
        for line in r["explanation"]:
            print(f"  {line}")
    return 0 if r["knittable"] else 1


def _sizes(text: str) -> list[float]:
    """``--sizes 50,54,58``: each size's largest circumference in cm (checked as the API checks them)."""
    from ..errors import ValidationFailed
    from .pattern.grading_limits import MAX_SIZES, MIN_SIZES, SIZE_CM

    try:
        sizes = [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise ValidationFailed(f"--sizes {text!r}: give each size's measurement in cm, e.g. 50,54,58",
                               errors={"sizes": ["not numbers"]}) from None
    lo, hi = SIZE_CM
    if not MIN_SIZES <= len(sizes) <= MAX_SIZES or not all(lo <= x <= hi for x in sizes) \
            or len(set(sizes)) != len(sizes):
        raise ValidationFailed(f"--sizes {text!r}: give {MIN_SIZES}–{MAX_SIZES} different sizes, each "
                               f"{lo:g}–{hi:g} cm", errors={"sizes": ["out of bounds"]})
    return sizes


def cmd_pattern(args: argparse.Namespace) -> int:
    from ..errors import FileRejected

    design = _json_file(args.design, "design: {\"layout\": LAYOUT.json or a layout, \"labels\": {…}}")
    layout = design.get("layout")
    if isinstance(layout, str):
        layout = _json_file(str(Path(args.design).parent / layout), "layout")
    if not isinstance(layout, dict):
        raise FileRejected(f"{args.design}: \"layout\" must name a .layout.json or hold a layout", file=args.design)
    labels = design.get("labels") or {}
    sizes = _sizes(args.sizes) if args.sizes else None
    from .pattern_services import pattern_view  # after reading the input (start-up, issue 18)

    files: dict[str, tuple[bytes, str]] = {}  # the PDF and the charts, made with the pattern (once)
    view = pattern_view(layout, labels, args.gauge, args.metres_per_100g, validate=not args.no_validate,
                        files=files, sizes=sizes).to_dict()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "pattern.txt").write_text(view["hand"]["text"])
    (out / "pattern.pdf").write_bytes(files["instructions.pdf"][0])
    for prog in view["knitout"]:  # one program per piece, named by its first part
        (out / f"part-{prog['run'] + 1}.k").write_text(prog["text"])
    for run in view["runs"]:
        (out / f"part-{run['id'] + 1}.chart.svg").write_bytes(files[f"chart-{run['id']}.svg"][0])
    report = {k: v for k, v in view.items() if k not in ("hand",)}
    report["knitout"] = [{k: v for k, v in p.items() if k != "text"} for p in view["knitout"]]
    (out / "report.json").write_text(json.dumps(report, indent=2) + "\n")
    if args.json:
        json.dump(report, sys.stdout, indent=2)
        print()
    else:
        y = view["yarn"]
        vm = ("passed the virtual machine" if view["validated"] else
              "not run on the virtual machine" if args.no_validate else "REFUSED by the virtual machine")
        ours = "passed our stitch-graph check" if view["checked"] else "REFUSED by our stitch-graph check"
        sized = "".join(f"; size {s['name']}: {s['yarn']['grams']:g} g" for s in view.get("sizes") or [])
        print(f"{args.design}: {view['stitches']} stitches in {len(view['runs'])} part(s) at {args.gauge}; "
              f"about {y['metres']:.0f} m / {y['grams']:g} g of yarn{sized}; {len(view['knitout'])} knitout program(s) "
              f"{vm} and {ours}; wrote pattern.txt, pattern.pdf, the .k and chart .svg files and report.json to {out}")
        for p in view["knitout"]:
            parts = ", ".join(str(r + 1) for r in p["runs"])
            if p["error"]:
                print(f"  parts {parts}: {' '.join(p['error'].split())[:300]}")
            if not p["machine_check"]["ok"]:
                print(f"  parts {parts}: {p['machine_check']['summary']}")
            for note in p["notes"]:
                print(f"  {note}")
    return 0 if view["checked"] and (view["validated"] or args.no_validate) else 1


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
    c.add_argument("--no-repair", action="store_true", help=NO_REPAIR_HELP)
    c.add_argument("--json", action="store_true")
    c.set_defaults(func=cmd_field)
    lay = s.add_parser("layout", help="mesh a surface into quads: field, integer-grid map, quads, helix check")
    lay.add_argument("mesh", help="an .obj, .ply, .stl or .off file")
    lay.add_argument("--rules", help="a rules JSON file")
    lay.add_argument("--grid", type=float, help="quad size in cm (default: the rules file's grid_cm)")
    lay.add_argument("--scale", type=float, default=1.0, help="multiply coordinates by this to get centimetres")
    lay.add_argument("--out", help="output path without extension (default: next to the mesh)")
    lay.add_argument("--no-repair", action="store_true", help=NO_REPAIR_HELP)
    lay.add_argument("--json", action="store_true")
    lay.set_defaults(func=cmd_layout)
    lab = s.add_parser("label", help="check or complete the knitting labels of a layout (Z3)")
    lab.add_argument("layout", help="a .layout.json written by ecofab knit layout")
    lab.add_argument("--labels", help="a labels JSON file (patches, seams, equal_counts, textures)")
    lab.add_argument("--complete", action="store_true", help="finish the labelling with the fewest seams")
    lab.add_argument("--json", action="store_true")
    lab.set_defaults(func=cmd_label)
    pat = s.add_parser("pattern", help="stitches, hand instructions (text, PDF), knitout checked on the virtual "
                                       "knitting machine, yarn estimate")
    pat.add_argument("design", help='a JSON file {"layout": "NAME.layout.json", "labels": {…}}')
    pat.add_argument("--gauge", default=DEFAULT_GAUGE, help=f"stitches x rows per 10 cm (default {DEFAULT_GAUGE})")
    pat.add_argument("--metres-per-100g", type=float, default=DEFAULT_METRES_PER_100G,
                     help=f"the yarn's length per 100 g (default {DEFAULT_METRES_PER_100G:g})")
    pat.add_argument("--out", required=True, help="directory for pattern.txt, pattern.pdf, part-N.k, report.json")
    pat.add_argument("--sizes", help="graded sizes: each size's largest circumference in cm, e.g. 50,54,58 "
                                     "(2–5 sizes); pattern.txt and pattern.pdf give every number for every size")
    pat.add_argument("--no-validate", action="store_true", help="skip the virtual machine")
    pat.add_argument("--json", action="store_true")
    pat.set_defaults(func=cmd_pattern)
