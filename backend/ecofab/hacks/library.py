"""The annotated part library: each part's primitives at their base frames, mass and centre of mass.

Shipped as ``data/parts.json`` (see data/README.md for its source). User-defined parts use the same JSON shape.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any

from .primitives import Primitive, PrimitiveError, make_primitive
from .transforms import frame

__all__ = ["LibraryError", "PartSpec", "load_library", "part_from_dict"]

DATA = Path(__file__).with_name("data") / "parts.json"


class LibraryError(ValueError):
    """A part description that cannot be used (missing fields, unknown primitive types)."""


@dataclass(frozen=True)
class PartSpec:
    """A kind of part: its primitives (by name, base frame set), mass (mm³ of volume × density 1) and COM (mm)."""

    name: str
    primitives: dict[str, Primitive]
    mass: float
    com: tuple[float, float, float]
    attach_length: float
    pairwise_ranges: dict[tuple[str, str], tuple[float, float]] = field(default_factory=dict)

    def primitive(self, name: str) -> Primitive:
        if name not in self.primitives:
            raise KeyError(f"{self.name} has no primitive {name!r}; it has {', '.join(self.primitives)}")
        return self.primitives[name]


def part_from_dict(d: dict[str, Any]) -> PartSpec:
    """A part from its JSON description (the library's own shape)."""
    try:
        name = str(d["name"])
        prims = {}
        for p in d["prims"]:
            prims[p["var"]] = make_primitive(p["type"], p["params"], name=p["var"], base=frame(p["pos"], p["rot"]),
                                             is_open=p.get("is_open"), is_open_for_connect=p.get("is_open_for_connect"),
                                             ranges=p.get("ranges"), phi_ranges=p.get("phi_ranges"))
    except (KeyError, TypeError) as exc:
        raise LibraryError(f"part description is missing {exc}") from None
    except PrimitiveError as exc:
        raise LibraryError(f"part {d.get('name', '?')}: {exc}") from None
    names = list(prims)
    ranges: dict[tuple[str, str], tuple[float, float]] = {}
    # the published tables key pairs by global primitive ids; within a part they come in declaration order
    pairs = [(names[i], names[j]) for i in range(len(names)) for j in range(i + 1, len(names))]
    for (a, b), value in zip(pairs, (d.get("pairwise_ranges") or {}).values(), strict=False):
        ranges[(a, b)] = (float(value[0]), float(value[1]))
    com = tuple(float(v) for v in d.get("com", (0.0, 0.0, 0.0)))
    return PartSpec(name, prims, float(d.get("mass_mm3", 0.0)), com,  # type: ignore[arg-type]
                    float(d.get("attach_length", 0.0)), ranges)


@lru_cache(maxsize=1)
def _raw() -> list[dict[str, Any]]:
    return json.loads(DATA.read_text())


def load_library() -> dict[str, PartSpec]:
    """Every shipped part by class name (Hanger, DoubleHook, …)."""
    return {d["name"]: part_from_dict(d) for d in _raw()}
