"""Knit-template benchmark.

Meshing: per fixture and for real meshes (team data folder ../shared/data/meshes, when present), the time of each
stage — clean-up and topology, composition check and singularity placement, cross field (trivial connection),
integer-grid map (with its rounding) — and the quality figures: singularities exactly as prescribed, fold-overs,
helices. Goal (issue 8): under 20 s for a 10k-face mesh; the paper's quad meshing took 1–6 minutes per model.

Labelling and machine programs (issues 16, 31), every fixture at full size: Z3 check / complete / edit latency and
the shaping "Complete for me" chose from the geometry; per fixture and gauge (22x30, 18x24, 8x10) the machine
programs of that completion — parts (runs), programs, passes and longest float (our check's), stitches, CPU time of
generation and of each check, and whether our stitch-graph check and the virtual machine (knitout-interpreter,
warnings as errors) passed; then the full matrix fixture × shaping (set on every patch) × texture (set on every
patch) × gauge, checked by our check (and the virtual machine with ``--vm-matrix``: hours), with how many of how
many pass and every failure in one line.

Threads: the product sets no BLAS / OpenMP / numba thread count (its only process-wide thread setting is HiGHS's,
``ecofab.mip.HIGHS_THREADS``, which the knit tool does not use), so neither does this bench: the figures are at the
libraries' defaults, as the product runs.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SHARED = REPO.parent / "shared" / "data" / "meshes"


def run(name: str, V, F, rules) -> None:  # noqa: ANN001
    """One mesh through the product's pipeline (services.build_grid_map: seams, refinement, field, map with its
    loops and stiffening, quads, helix check and repair, patches), with the stage times it reports."""
    from ecofab.knit.mesh.surface import surface_from_arrays
    from ecofab.knit.services import build_field, build_grid_map

    t0 = time.perf_counter()
    surface = surface_from_arrays(V, F, name)
    clean = time.perf_counter() - t0
    exact = build_field(surface, rules).exact
    out = build_grid_map(surface, rules).to_dict()
    st, qm = out["stage_seconds"], out["quad_mesh"]
    print(f"{name:<18} {len(surface.F):>6} {out['euler_characteristic']:>3} {len(out['singularities']):>4} "
          f"{'yes' if exact else 'NO':>5} {clean:>6.2f} {st['prepare']:>7.2f} {st['field']:>6.2f} "
          f"{st['grid_map']:>6.2f} {out['rounding']:>7} {out['flipped_triangles']:>5} {len(out['helices']):>7} "
          f"{st['quads']:>7.2f} {len(qm['quads']):>6} {qm['euler_characteristic']:>4} {len(qm['irregular']):>5} "
          f"{clean + out['seconds']:>7.2f}", flush=True)


GAUGES = ("22x30", "18x24", "8x10")
#: the matrix's shapings, each set on every patch (Z3 completes the rest): (name, shaping, lean)
SHAPINGS = (("none", "none", None), ("incdec even", "incdec", "even"), ("incdec right", "incdec", "right"),
            ("incdec left", "incdec", "left"), ("short-rows", "short-rows", None))


def _layouts() -> dict:
    """Every fixture's patch layout at full size, through the product's pipeline (``services.build_grid_map``)."""
    from ecofab.knit.layout.patch_grid import patch_layout
    from ecofab.knit.mesh.fixtures import FIXTURES, fixture
    from ecofab.knit.mesh.surface import surface_from_arrays
    from ecofab.knit.services import build_grid_map

    out = {}
    for name in FIXTURES:
        V, F, rules = fixture(name)
        grid = build_grid_map(surface_from_arrays(V, F, name), rules).to_dict()
        out[name] = patch_layout(grid["quad_mesh"], grid["coarse_mesh"])
    return out


def _shapings(done) -> str:  # noqa: ANN001
    """The shapings of a completed labelling, with how many patches have each: "short-rows×2 incdec×2"."""
    from collections import Counter

    counts = Counter(p["shaping"] if p["shaping"] != "incdec" or p["lean"] == "even" else f"incdec-{p['lean']}"
                     for p in done.to_dict()["labels"]["patches"])
    return " ".join(f"{k}×{n}" if n > 1 else k for k, n in counts.most_common())


def _knit(layout, done, gauge: str, vm: bool) -> dict:  # noqa: ANN001
    """The stitch graph and machine programs of a completed labelling at ``gauge``, checked by our stitch-graph check
    and (``vm``) the virtual machine, as ``tests/knit/test_machine_programs.py`` checks them: each program passes,
    makes exactly its stitches from the pattern's parents, floats within the machine's limit, nothing held at the
    end, the programs together make every stitch of the pattern once, and the virtual machine counts the same loops
    as our check. CPU seconds of generation (stitch graph + programs; for a piece of several runs this includes the
    writer's own run of our check) and of each check. ``error``: the first thing that failed, in words."""
    from ecofab.knit.pattern.knitout import MAX_FLOAT, knitout_programs, validate_knitout
    from ecofab.knit.pattern.machine_check import check_program
    from ecofab.knit.pattern.stitches import knit_pattern, parse_gauge

    out: dict = {"runs": 0, "programs": 0, "passes": 0, "float": 0, "stitches": 0, "generate": 0.0, "ours_s": 0.0,
                 "vm_s": 0.0, "ours": False, "vm": None, "error": None}
    t = time.process_time()
    try:
        kp = knit_pattern(layout, done, parse_gauge(gauge))
        out["runs"], out["stitches"] = len(kp.runs), kp.stitches
        programs = knitout_programs(kp, validate=False)
    except Exception as exc:  # noqa: BLE001 — a refusal (or a bug) of the generator is this combination's result
        out["generate"] = time.process_time() - t
        out["error"] = f"generation: {type(exc).__name__}: {exc}"
        return out
    out["generate"] = time.process_time() - t
    out["programs"] = len(programs)
    ours_ok, vm_ok, made = True, vm, []
    for prog in programs:
        t = time.process_time()
        c = check_program(prog.text, kp.parents, prog.stitches)
        out["ours_s"] += time.process_time() - t
        out["passes"] += c.passes
        out["float"] = max(out["float"], c.longest_float)
        made += prog.stitches
        if not c.ok:
            bad = c.errors[0] if c.errors else c.summary()
        elif not c.stitches_matched == c.stitches_expected == len(prog.stitches):
            bad = f"{c.stitches_matched} of {c.stitches_expected} stitches as the pattern says"
        elif c.longest_float > MAX_FLOAT:
            bad = f"a float of {c.longest_float} needles"
        else:
            bad = f"{c.held} loops held at the end" if c.held else None
        if bad and ours_ok:
            ours_ok = False
            out["error"] = out["error"] or f"our check, program of part {prog.run + 1}: {bad}"
        if vm:
            t = time.process_time()
            ok, error, loops, _ = validate_knitout(prog.text)
            out["vm_s"] += time.process_time() - t
            if ok and loops != c.loops:
                ok, error = False, f"the virtual machine made {loops} loops, our check {c.loops}"
            if not ok and vm_ok:
                vm_ok = False
                out["error"] = out["error"] or f"virtual machine, program of part {prog.run + 1}: {error}"
    if sorted(made) != list(range(kp.stitches)) and ours_ok:
        ours_ok = False
        out["error"] = out["error"] or (f"the programs make {len(made)} stitches ({len(set(made))} distinct), the "
                                        f"pattern has {kp.stitches}")
    out["ours"], out["vm"] = ours_ok, vm_ok
    return out


def _yes(ok: bool | None) -> str:
    return "-" if ok is None else "yes" if ok else "NO"


def vm_protocol_memo(layouts: dict, completed: dict, name: str = "pants", gauge: str = "22x30") -> None:  # noqa: ANN001
    """The virtual machine's check of one program as the product runs it (``validate_knitout`` memoises Python
    3.11's walk of a protocol's members, issue 38) and with the walk on every ``isinstance``, as before: CPU s of
    each (the best of 2) and whether the answers are the same."""
    import sys
    import typing

    from ecofab.knit.pattern import knitout
    from ecofab.knit.pattern.stitches import knit_pattern, parse_gauge

    if sys.version_info >= (3, 12) or name not in layouts:
        return
    kp = knit_pattern(layouts[name], completed[name], parse_gauge(gauge))
    text = max((p.text for p in knitout.knitout_programs(kp, validate=False)), key=len)

    def best(runs: int = 2) -> tuple[float, tuple]:
        times, answer = [], None
        for _ in range(runs):
            t = time.process_time()
            answer = knitout.validate_knitout(text)[:3]
            times.append(time.process_time() - t)
        return min(times), answer

    knitout._memoise_protocol_members()
    memo = typing._get_protocol_attrs
    fast, fast_answer = best()
    install = knitout._memoise_protocol_members
    typing._get_protocol_attrs = memo.__wrapped__  # type: ignore[attr-defined]
    knitout._memoise_protocol_members = lambda: False  # type: ignore[assignment]
    try:
        slow, slow_answer = best()
    finally:
        typing._get_protocol_attrs = memo
        knitout._memoise_protocol_members = install
    print(f"\nknit virtual machine check, {name} at {gauge} (its longest program, {text.count(chr(10))} lines): "
          f"{fast:.2f} CPU s as the product runs it (Python 3.11's protocol members memoised), {slow:.2f} CPU s with "
          f"the walk on every isinstance: {slow / fast:.1f}x; the same answer: "
          f"{'yes' if fast_answer == slow_answer else 'NO'}", flush=True)


def patterns(vm_matrix: bool = False) -> None:
    """Labelling per fixture (issue 16): Z3 validate and complete latency (median of 5), a re-check after one edit,
    the shaping "Complete for me" chose from the geometry; then the machine programs of those completions per fixture
    and gauge (issue 31), checked both ways; then the full matrix fixture × shaping × texture × gauge."""
    import statistics

    from ecofab.knit.layout.labelling import ORIENTATIONS, check_labelling, complete_labelling
    from ecofab.knit.pattern.textures import TEXTURES
    from ecofab.knit.pipeline import labelling_of

    def median(f) -> float:  # noqa: ANN001
        times = []
        for _ in range(5):
            t = time.process_time()
            f()
            times.append(time.process_time() - t)
        return statistics.median(times)

    layouts = _layouts()
    print("\nknit labelling (CPU s; median of 5): goal < 1 s per edit; the shaping is what 'Complete for me' "
          "chose from empty labels")
    print(f"{'fixture':<10} {'patches':>7} {'check':>6} {'complete':>8} {'edit':>6} {'seams':>5}  shaping (completed)")
    completed, notes = {}, {}
    for name, layout in layouts.items():
        empty = labelling_of({}, layout)
        check = median(lambda layout=layout, empty=empty: check_labelling(layout, empty))
        done = complete_labelling(layout, empty)
        complete = median(lambda layout=layout, empty=empty: complete_labelling(layout, empty))
        first = done.labelling.patches[0].orientation
        edited = labelling_of({"patches": [{"patch": 0, "orientation": ORIENTATIONS[(first + 1) % 4]}]}, layout)
        edit = median(lambda layout=layout, edited=edited: complete_labelling(layout, edited))
        completed[name], notes[name] = done, done.shaping_notes
        print(f"{name:<10} {len(layout.grids):>7} {check:>6.3f} {complete:>8.3f} {edit:>6.3f} {len(done.seams):>5}  "
              f"{_shapings(done)}", flush=True)
    for name, said in notes.items():
        for note in said:
            print(f"  {name}: {note}")

    print("\nknit machine programs of those completions (CPU s; ours = our stitch-graph check, VM = the virtual "
          "machine with its warnings as errors; both over every program)")
    print(f"{'fixture':<10} {'gauge':>5} {'parts':>5} {'progs':>5} {'passes':>6} {'float':>5} {'stitches':>8} "
          f"{'generate':>8} {'ours s':>6} {'VM s':>6} {'ours':>4} {'VM':>4}  shaping (completed)")
    failed = []
    for name, layout in layouts.items():
        for gauge in GAUGES:
            r = _knit(layout, completed[name], gauge, vm=True)
            print(f"{name:<10} {gauge:>5} {r['runs']:>5} {r['programs']:>5} {r['passes']:>6} {r['float']:>5} "
                  f"{r['stitches']:>8} {r['generate']:>8.2f} {r['ours_s']:>6.2f} {r['vm_s']:>6.1f} "
                  f"{_yes(r['ours']):>4} {_yes(r['vm']):>4}  {_shapings(completed[name])}", flush=True)
            if r["error"]:
                failed.append(f"{name} {gauge}: {r['error']}")
    for line in failed:
        print(f"  FAILED {line}")

    vm_protocol_memo(layouts, completed)

    checks = "our check and the virtual machine" if vm_matrix else "our check (the virtual machine: --vm-matrix)"
    print(f"\nknit machine matrix: every fixture × shaping (set on every patch, completed by Z3) × texture (set on "
          f"every patch) × gauge, checked by {checks}", flush=True)
    t0 = time.process_time()
    total = unknittable = ours_pass = vm_pass = 0
    failures: list[str] = []
    shown = 0
    per_shaping: dict[str, list[int]] = {s: [0, 0] for s, _, _ in SHAPINGS}
    for name, layout in layouts.items():
        t1, before = time.process_time(), [sum(v) for v in zip(*per_shaping.values(), strict=True)]
        for label, shaping, lean in SHAPINGS:
            for texture in TEXTURES:
                total += len(GAUGES)
                doc = {"patches": [{"patch": g.id, "shaping": shaping, "texture": texture,
                                    **({"lean": lean} if lean else {})} for g in layout.grids]}
                try:
                    done = complete_labelling(layout, labelling_of(doc, layout))
                except Exception as exc:  # noqa: BLE001 — a labelling the solver gives up on is a failure, said
                    failures += [f"{name}, {label}, {texture}, {g}: labelling: {type(exc).__name__}: {exc}"
                                 for g in GAUGES]
                    per_shaping[label][1] += len(GAUGES)
                    continue
                if not done.sat:
                    unknittable += len(GAUGES)
                    continue
                for gauge in GAUGES:
                    r = _knit(layout, done, gauge, vm=vm_matrix)
                    ok = r["ours"] and (r["vm"] or not vm_matrix)
                    ours_pass += r["ours"]
                    vm_pass += bool(r["vm"])
                    per_shaping[label][0] += ok
                    per_shaping[label][1] += 1
                    if not ok:
                        failures.append(f"{name}, {label}, {texture}, {gauge}: {r['error']}")
        now = [sum(v) for v in zip(*per_shaping.values(), strict=True)]
        print(f"  {name}: {now[0] - before[0]} of {now[1] - before[1]} pass ({time.process_time() - t1:.0f} CPU s)",
              flush=True)
        for line in failures[shown:]:  # each fixture's failures as soon as it is done (the VM matrix takes hours)
            print(f"    FAILED {line}", flush=True)
        shown = len(failures)
    knittable = total - unknittable
    print(f"{total} combinations ({len(layouts)} fixtures × {len(SHAPINGS)} shapings × {len(TEXTURES)} textures × "
          f"{len(GAUGES)} gauges); {unknittable} not knittable by Z3 (skipped); of the {knittable} knittable: "
          f"{ours_pass} of {knittable} pass our check"
          + (f", {vm_pass} of {knittable} pass the virtual machine" if vm_matrix else "")
          + f"; {time.process_time() - t0:.0f} CPU s")
    print("  per shaping (pass / knit): " + ", ".join(f"{s} {p}/{n}" for s, (p, n) in per_shaping.items())
          + (f"; the {len(failures)} failures are listed above, one a line" if failures else ""))


def main() -> int:
    import argparse

    import numpy as np
    import trimesh

    from ecofab.knit.mesh.fixtures import FIXTURES, fixture

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--vm-matrix", action="store_true",
                        help="run the virtual machine over the whole matrix too (hours; by default the matrix is "
                             "checked by our own check and the virtual machine runs on the per-fixture table)")
    args = parser.parse_args()

    print("knit meshing (s): clean = load + topology, prepare = rules, seams, refinement; grid = the last map's "
          "solve; quads = extraction, helix check and repair, patches")
    print(f"{'mesh':<18} {'faces':>6} {'χ':>3} {'sing':>4} {'exact':>5} {'clean':>6} {'prepare':>7} {'field':>6} "
          f"{'grid':>6} {'round':>7} {'flips':>5} {'helices':>7} {'quads s':>7} {'quads':>6} {'qχ':>4} {'irreg':>5} "
          f"{'total':>7}")
    for name in FIXTURES:
        V, F, rules = fixture(name)
        run(name, V, F, rules)
    # the rest of the vocabulary, one rule at a time: C1, C2 on the hat's crown, E2–E6 at the pants' crotch
    for name, rule in (("hat", {"rule": "C1", "at": [0, 0, 10], "spread_cm": 3}),
                       ("hat", {"rule": "C2", "at": [0, 0, 10], "spread_cm": 3}),
                       ("pants", {"rule": "E2", "at": [0, 0, -10], "spread_cm": 2, "axis": [0, 1, 0]}),
                       ("pants", {"rule": "E3", "at": [0, 0, -10], "spread_cm": 2, "axis": [0, 1, 0]}),
                       ("pants", {"rule": "E4", "at": [0, 0, -10], "spread_cm": 2}),
                       ("pants", {"rule": "E5", "at": [0, 0, -10], "spread_cm": 2, "axis": [0, 1, 0]}),
                       ("pants", {"rule": "E6", "at": [0, 0, -10], "spread_cm": 2})):
        V, F, _ = fixture(name)
        run(f"{name}-{rule['rule']}", V, F, {"grid_cm": 2.0, "rules": [rule]})
    big = trimesh.creation.capsule(height=10.0, radius=5.0, count=[72, 72])
    big.merge_vertices()
    run("capsule-10k", np.asarray(big.vertices), np.asarray(big.faces),
        {"grid_cm": 1.0, "rules": [{"rule": "C3", "at": [0, 0, 10], "spread_cm": 2.5},
                                   {"rule": "C3", "at": [0, 0, -10], "spread_cm": 2.5}]})
    spot = SHARED / "spot.obj"
    if spot.is_file():
        m = trimesh.load(spot, process=False, force="mesh")
        m.merge_vertices(merge_tex=True, merge_norm=True)
        cow = {"grid_cm": 0.05, "rules": [{"rule": "C3", "at": [0.0, -0.081, 1.049], "spread_cm": 0.1},
                                          {"rule": "C3", "at": [0.0, 0.301, -0.669], "spread_cm": 0.1}]}
        run("spot", np.asarray(m.vertices), np.asarray(m.faces), cow)
        # the body as a tube closed by a line seam at each end (C1), laid across
        seams = {"grid_cm": 0.05, "rules": [{**r, "rule": "C1", "axis": [1, 0, 0]} for r in cow["rules"]]}
        run("spot-C1", np.asarray(m.vertices), np.asarray(m.faces), seams)
        fine = m.subdivide()
        run("spot-23k", np.asarray(fine.vertices), np.asarray(fine.faces), cow)
    patterns(vm_matrix=args.vm_matrix)
    return 0


if __name__ == "__main__":
    sys.exit(main())
