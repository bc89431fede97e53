"""Build the shipped display meshes from the published part meshes (a maintainer's command, run once):

    python -m ecofab.hacks.build_meshes ../shared/data/hacks/meshes

Each part's mesh (``<lower-case part name>.{obj,off,stl}``, millimetres, part frame; merlinyx/fabhacks, MIT,
© 2024 Yuxuan Mei) is decimated with fast-simplification (quadric error metrics, a maintained wrapper of
Fast-Quadric-Mesh-Simplification: writing a decimator by hand would be worse and slower) to at most
``FACE_BUDGET`` faces (``ENVIRONMENT_FACE_BUDGET`` for the rooms and car seats a hack hangs in), quantised to
0.01 mm, and written to ``data/display_meshes.npz`` as ``<part>.vertices`` (float32, (n, 3), mm) and
``<part>.faces`` (uint16/uint32, (m, 3)). The app reads that file only; it never needs the originals.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from .library import load_library

FACE_BUDGET = 3000
ENVIRONMENT_FACE_BUDGET = 12000
OUT = Path(__file__).with_name("data") / "display_meshes.npz"


def _source(folder: Path, name: str) -> Path | None:
    for ext in ("obj", "off", "stl"):
        for stem in (name.lower(), name):  # ringL.off keeps its capital
            p = folder / f"{stem}.{ext}"
            if p.is_file():
                return p
    ring = folder / f"ring{name[4:]}.off" if name.startswith("Ring") else None
    return ring if ring is not None and ring.is_file() else None


def build(folder: Path) -> dict[str, tuple[int, int]]:
    import fast_simplification
    import trimesh

    arrays: dict[str, np.ndarray] = {}
    report: dict[str, tuple[int, int]] = {}
    for name, spec in sorted(load_library().items()):
        src = _source(folder, name)
        if src is None:
            continue
        mesh: trimesh.Trimesh = trimesh.load(src, force="mesh", process=True)  # type: ignore[assignment]
        budget = ENVIRONMENT_FACE_BUDGET if spec.mass > 5e6 else FACE_BUDGET
        V, F = np.asarray(mesh.vertices, dtype=np.float64), np.asarray(mesh.faces, dtype=np.int64)
        if len(F) > budget:
            V, F = fast_simplification.simplify(V.astype(np.float32), F.astype(np.int32),
                                                target_reduction=1 - budget / len(F))
        V = np.round(np.asarray(V, dtype=np.float64), 2).astype(np.float32)
        F = np.asarray(F, dtype=np.uint16 if len(V) < 65536 else np.uint32)
        arrays[f"{name}.vertices"], arrays[f"{name}.faces"] = V, F
        report[name] = (len(mesh.faces), len(F))
    np.savez_compressed(OUT, **arrays)  # type: ignore[arg-type]
    return report


if __name__ == "__main__":
    if len(sys.argv) != 2 or not Path(sys.argv[1]).is_dir():
        print("usage: python -m ecofab.hacks.build_meshes FOLDER_OF_PART_MESHES", file=sys.stderr)
        sys.exit(2)
    for part, (before, after) in build(Path(sys.argv[1])).items():
        print(f"{part:28} {before:8} → {after:6} faces")
    print(f"wrote {OUT} ({OUT.stat().st_size / 1e6:.1f} MB)")
