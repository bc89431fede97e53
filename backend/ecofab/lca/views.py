"""What DeltaLCA's use cases return: typed views, one per resource (``schemas.py`` serialises them; the nested
inventories and results are the core's JSON documents, typed in ``documents.py`` and described field by field in
``schemas.py``).

Units: lengths mm, areas mm², carbon footprints kg CO2e as [low, central, high].
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ..views import View
from .documents import BoardDoc, ComparisonDoc, ComponentDoc, FootprintDoc, JobDoc, LciPartDoc, ResultDoc, StoredRuleDoc
from .inventory import LciPart

__all__ = ["ComparisonSummaryView", "ComparisonView", "DesignSummaryView", "DesignView", "lci_part_doc"]


def lci_part_doc(p: LciPart) -> LciPartDoc:
    """An inventory part as the API and the command line show it: attributes, footprint interval (kg CO2e
    [low, central, high], None: unknown) and how it was derived."""
    return {"id": p.id, "kind": p.kind, "name": p.name, "cls": p.cls, "attrs": p.attrs, "inferred": p.inferred,
            "cf_kg": list(p.cf) if p.cf else None, "derivation": p.derivation, "package_norm": p.package_norm,
            "body_area_mm2": p.body_area_mm2, "passives": p.passives, "missing": p.missing, "pads": p.pads,
            "estimate": p.estimate, "quantity": p.quantity}


@dataclass(frozen=True)
class DesignView(View):
    id: str
    version: int
    name: str
    source_format: str
    board: BoardDoc
    components: list[ComponentDoc]
    warnings: list[str]
    counts_by_class: dict[str, int]
    #: the comparison's parts: Board, NonICs, the rest
    lci: list[LciPartDoc]
    #: the absolute estimate
    footprint: FootprintDoc


@dataclass(frozen=True)
class DesignSummaryView(View):
    id: str
    name: str
    format: str
    parts: int
    updated_at: str | None


@dataclass(frozen=True)
class ComparisonView(View):
    id: str
    version: int
    design_a: str
    design_b: str
    claim: str
    #: the comparison's size tolerance (heuristics.TOLERANCE unless set)
    tolerance: float
    rules: list[StoredRuleDoc]
    result: ResultDoc | None
    stale: bool
    last_job: str | None
    #: the job started for it (on create)
    job: JobDoc | None = field(default=None)

    @classmethod
    def of(cls, rec_id: str, version: int, design_a: str, design_b: str, data: ComparisonDoc) -> ComparisonView:
        from .heuristics import TOLERANCE

        return cls(id=rec_id, version=version, design_a=design_a, design_b=design_b, claim=data["claim"],
                   tolerance=float(data.get("tolerance", TOLERANCE)), rules=data["rules"],
                   result=data.get("result"), stale=bool(data.get("stale", True)),
                   last_job=data.get("last_job"))

    def to_dict(self) -> dict[str, Any]:
        out = super().to_dict()
        if out["job"] is None:
            del out["job"]
        return out


@dataclass(frozen=True)
class ComparisonSummaryView(View):
    id: str
    design_a: str
    design_b: str
    claim: str
    verdict: str | None
    stale: bool
    updated_at: str | None
