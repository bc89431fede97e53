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
    from ecofab.knit.cross_field import field_index, trivial_connection_field
    from ecofab.knit.grid_map import integer_grid_map
    from ecofab.knit.quad_extraction import extract_quads
    from ecofab.knit.rules import check_composition, fine_fan_vertices, parse_rules, place_singularities
    from ecofab.knit.seams import apply_seams
    from ecofab.knit.strips import quad_helices
    from ecofab.knit.surface import split_faces_around, surface_from_arrays

    t0 = time.perf_counter()
    surface = apply_seams(surface_from_arrays(V, F, name), rules)
    t1 = time.perf_counter()
    placements, grid = parse_rules(rules)
    assert not check_composition(surface, placements), check_composition(surface, placements)
    singular = place_singularities(surface, placements)
    surface = split_faces_around(surface, fine_fan_vertices(singular))
    t2 = time.perf_counter()
    field = trivial_connection_field(surface, singular)
    t3 = time.perf_counter()
    exact = field_index(surface, field) == {s.vertex: s.index for s in singular}
    gm = integer_grid_map(surface, field, singular, grid or 2.0)
    t4 = time.perf_counter()
    qm = extract_quads(surface, gm)
    helices = quad_helices(qm.vertices, qm.quads)
    t5 = time.perf_counter()
    print(f"{name:<14} {len(surface.F):>6} {surface.euler_characteristic:>3} {len(singular):>4} "
          f"{'yes' if exact else 'NO':>5} {t1 - t0:>7.2f} {t2 - t1:>7.2f} {t3 - t2:>7.2f} {t4 - t3:>7.2f} "
          f"{gm.rounding:>7} {gm.flipped:>5} {len(helices):>7} {t5 - t4:>7.2f} {len(qm.quads):>6} "
          f"{qm.euler_characteristic:>5} {len(qm.irregular):>5} {t5 - t0:>7.2f}", flush=True)


def main() -> int:
    import numpy as np
    import trimesh

    from ecofab.knit.fixtures import FIXTURES, fixture

    print("knit meshing, stages so far (s): clean = load + topology, rules = check + place, field, grid map, quads")
    print(f"{'mesh':<14} {'faces':>6} {'χ':>3} {'sing':>4} {'exact':>5} {'clean':>7} {'rules':>7} {'field':>7} "
          f"{'grid':>7} {'round':>7} {'flips':>5} {'helices':>7} {'quads s':>7} {'quads':>6} {'qχ':>5} {'irreg':>5} "
          f"{'total':>7}")
    for name in FIXTURES:
        V, F, rules = fixture(name)
        run(name, V, F, rules)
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
        fine = m.subdivide()
        run("spot-23k", np.asarray(fine.vertices), np.asarray(fine.faces), cow)
    return 0


if __name__ == "__main__":
    sys.exit(main())
