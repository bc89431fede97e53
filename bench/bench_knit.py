"""Knit-template meshing benchmark: per fixture and for real meshes (team data folder ../shared/data/meshes, when
present), the time of each stage so far — clean-up and topology, composition check and singularity placement,
cross field (trivial connection), integer-grid map (with its rounding) — and the quality figures: singularities
exactly as prescribed, fold-overs, helices. Goal (issue 8): under 20 s for a 10k-face mesh; the paper's quad
meshing took 1–6 minutes per model."""

from __future__ import annotations

import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SHARED = REPO.parent / "shared" / "data" / "meshes"


def run(name: str, V, F, rules) -> None:  # noqa: ANN001
    """One mesh through the product's pipeline (services.build_grid_map: seams, refinement, field, map with its
    loops and stiffening, quads, helix check and repair, patches), with the stage times it reports."""
    from ecofab.knit.services import build_field, build_grid_map
    from ecofab.knit.surface import surface_from_arrays

    t0 = time.perf_counter()
    surface = surface_from_arrays(V, F, name)
    clean = time.perf_counter() - t0
    exact = build_field(surface, rules)["exact"]
    out = build_grid_map(surface, rules)
    st, qm = out["stage_seconds"], out["quad_mesh"]
    print(f"{name:<18} {len(surface.F):>6} {out['euler_characteristic']:>3} {len(out['singularities']):>4} "
          f"{'yes' if exact else 'NO':>5} {clean:>6.2f} {st['prepare']:>7.2f} {st['field']:>6.2f} "
          f"{st['grid_map']:>6.2f} {out['rounding']:>7} {out['flipped_triangles']:>5} {len(out['helices']):>7} "
          f"{st['quads']:>7.2f} {len(qm['quads']):>6} {qm['euler_characteristic']:>4} {len(qm['irregular']):>5} "
          f"{clean + out['seconds']:>7.2f}", flush=True)


def main() -> int:
    import numpy as np
    import trimesh

    from ecofab.knit.fixtures import FIXTURES, fixture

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
    return 0


if __name__ == "__main__":
    sys.exit(main())
