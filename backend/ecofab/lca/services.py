"""DeltaLCA use cases over storage: designs, part edits, factor overrides, comparisons and their rules.

The REST adapter (``api.py``), the job adapter (``tasks.py``) and the CLI call these. They raise
``ecofab.errors`` exceptions whose messages say what to do.
"""

from __future__ import annotations

import math
import uuid
from typing import Any

from ..errors import Conflict, FileRejected, NotFound, ValidationFailed
from ..store.database import Database, iso_utc
from ..store.document_repository import StaleDocument, lca_comparisons, lca_designs, lca_factor_overrides
from .compare import RuleError, compare, normalise_rules
from .designs import parse_design
from .factors import FactorError, load_factors
from .heuristics import cancel_identical
from .inventory import enrich, footprint_estimate, partial_lci
from .model import Board, Design, DesignFileError

__all__ = ["add_rule", "create_comparison", "create_design", "delete_design", "delete_rule", "design_view",
           "edit_part", "get_comparison", "get_design", "get_factors", "list_designs", "run_comparison",
           "set_overrides", "update_rule"]

EDITABLE = {"die_area_mm2": (0.0, 10_000.0), "node_nm": (1.0, 10_000.0), "mass_g": (0.0, 100_000.0),
            "carbon_kg": (0.0, 10_000.0)}
OVERRIDES_ID = "default"


# --- factors ------------------------------------------------------------------------------------------

def _overrides(db: Database) -> tuple[dict[str, Any], int | None]:
    with db.session() as s:
        rec = lca_factor_overrides(s).get(OVERRIDES_ID)
    return (rec.data, rec.version) if rec else ({}, None)


def factor_db(db: Database) -> dict[str, Any]:
    return load_factors(_overrides(db)[0])


def get_factors(db: Database) -> dict[str, Any]:
    return factor_db(db)


def set_overrides(db: Database, overrides: dict[str, Any]) -> dict[str, Any]:
    """Replace the user's overrides (validated against the shipped database) and mark comparisons stale."""
    try:
        load_factors(overrides)
    except FactorError as exc:
        raise ValidationFailed(str(exc), errors={"overrides": [str(exc)]}) from None
    _, version = _overrides(db)
    with db.session() as s:
        repo = lca_factor_overrides(s)
        if version is None:
            from ..store.models import LcaFactorOverridesRecord

            s.add(LcaFactorOverridesRecord(id=OVERRIDES_ID, data=overrides, version=1))
        else:
            repo.save(OVERRIDES_ID, version, overrides)
    _mark_stale(db)
    return factor_db(db)


# --- designs ------------------------------------------------------------------------------------------

def design_view(design_id: str, version: int, design: Design, fdb: dict[str, Any]) -> dict[str, Any]:
    lci = partial_lci(design, fdb)
    d = design.to_dict()
    return {"id": design_id, "version": version, **d, "lci": [p.to_dict() for p in lci.parts],
            "footprint": footprint_estimate(design, fdb)}


def create_design(db: Database, data: bytes, filename: str, board: dict[str, Any] | None = None) -> dict[str, Any]:
    b = None
    if board:
        w, h, layers = board["width_mm"], board["height_mm"], board.get("layers", 2)
        b = Board(width_mm=w, height_mm=h, area_mm2=w * h, copper_layers=layers,
                  notes=["board size given with the BOM (a rectangle)"])
    try:
        design = parse_design(data, filename, b)
    except DesignFileError as exc:
        raise FileRejected(str(exc), file=filename, line=exc.line) from None
    fdb = factor_db(db)
    enrich(design, fdb)
    with db.session() as s:
        rec = lca_designs(s).add(design.to_dict(), name=design.name[:200])
        return design_view(rec.id, rec.version, design, fdb)


def _load(db: Database, design_id: str) -> tuple[Design, int]:
    with db.session() as s:
        rec = lca_designs(s).get(design_id)
    if rec is None:
        raise NotFound(f"there is no design with id {design_id!r}")
    return Design.from_dict(rec.data), rec.version


def get_design(db: Database, design_id: str) -> dict[str, Any]:
    """A design as the current factors see it (inferred and table values follow overrides)."""
    design, version = _load(db, design_id)
    fdb = factor_db(db)
    return design_view(design_id, version, enrich(design, fdb), fdb)


def list_designs(db: Database) -> list[dict[str, Any]]:
    with db.session() as s:
        recs = lca_designs(s).list()
    return [{"id": r.id, "name": r.name, "format": r.data["source_format"],
             "parts": sum(1 for c in r.data["components"] if not c["excluded"]), "updated_at": iso_utc(r.updated_at)}
            for r in recs]


def delete_design(db: Database, design_id: str) -> None:
    with db.session() as s:
        if not lca_designs(s).delete(design_id):
            raise NotFound(f"there is no design with id {design_id!r}")


def edit_part(db: Database, design_id: str, ref: str, changes: dict[str, Any]) -> dict[str, Any]:
    """Set or clear LCA attributes of one component (``None`` clears); the user's values are never inferred over.
    Comparisons using the design become stale."""
    design, version = _load(db, design_id)
    try:
        comp = design.get(ref)
    except KeyError:
        raise NotFound(f"design {design.name} has no part {ref!r}") from None
    for key, value in changes.items():
        if key == "core":
            if value in (None, ""):
                comp.attrs.pop("core", None)
                comp.sources.pop("core", None)
            else:
                comp.attrs["core"] = str(value)[:120]
                comp.sources["core"] = "user"
            comp.inferred.discard("core")
            continue
        if key == "cls":
            comp.cls = str(value)
            continue
        lo, hi = EDITABLE[key]
        if value is None:
            comp.attrs.pop(key, None)
            comp.sources.pop(key, None)
        else:
            v = float(value)
            if not math.isfinite(v) or not lo <= v <= hi:
                raise ValidationFailed(f"{key} must be between {lo:g} and {hi:g}", errors={key: ["out of range"]})
            comp.attrs[key] = v
            comp.sources[key] = "user"
        comp.inferred.discard(key)
    fdb = factor_db(db)
    enrich(design, fdb)  # re-infers what the user cleared
    try:
        with db.session() as s:
            version = lca_designs(s).save(design_id, version, design.to_dict())
    except StaleDocument:
        raise Conflict("the design was changed elsewhere meanwhile; reload it and try again") from None
    _mark_stale(db, design_id)
    return design_view(design_id, version, design, fdb)


# --- comparisons --------------------------------------------------------------------------------------

def _mark_stale(db: Database, design_id: str | None = None) -> None:
    with db.session() as s:
        repo = lca_comparisons(s)
        for rec in repo.list(limit=10_000):
            if design_id is None or design_id in (rec.design_a_id, rec.design_b_id):
                if not rec.data.get("stale"):
                    repo.save(rec.id, rec.version, {**rec.data, "stale": True})


def comparison_view(rec_id: str, version: int, a_id: str, b_id: str, data: dict[str, Any]) -> dict[str, Any]:
    return {"id": rec_id, "version": version, "design_a": a_id, "design_b": b_id, **data}


def list_comparisons(db: Database) -> list[dict[str, Any]]:
    """Comparisons, most recently changed first (another browser opens the newest)."""
    with db.session() as s:
        recs = lca_comparisons(s).list()
        return [{"id": r.id, "design_a": r.design_a_id, "design_b": r.design_b_id, "claim": r.data["claim"],
                 "verdict": (r.data.get("result") or {}).get("verdict"), "stale": r.data.get("stale", True),
                 "updated_at": iso_utc(r.updated_at)} for r in recs]


def create_comparison(db: Database, a_id: str, b_id: str, claim: str = "both") -> dict[str, Any]:
    _load(db, a_id)
    _load(db, b_id)
    data = {"claim": claim, "rules": [], "result": None, "stale": True, "last_job": None}
    with db.session() as s:
        rec = lca_comparisons(s).add(data, design_a_id=a_id, design_b_id=b_id)
        return comparison_view(rec.id, rec.version, a_id, b_id, data)


def _load_comparison(db: Database, cid: str):  # noqa: ANN202
    with db.session() as s:
        rec = lca_comparisons(s).get(cid)
        if rec is None:
            raise NotFound(f"there is no comparison with id {cid!r}")
        return rec.id, rec.version, rec.design_a_id, rec.design_b_id, dict(rec.data)


def get_comparison(db: Database, cid: str) -> dict[str, Any]:
    return comparison_view(*_load_comparison(db, cid))


def _save_comparison(db: Database, cid: str, version: int, data: dict[str, Any]) -> int:
    try:
        with db.session() as s:
            return lca_comparisons(s).save(cid, version, data)
    except StaleDocument:
        raise Conflict("the comparison was changed elsewhere meanwhile; reload it and try again") from None


def _lcis(db: Database, a_id: str, b_id: str):  # noqa: ANN202
    fdb = factor_db(db)
    da, _ = _load(db, a_id)
    dbb, _ = _load(db, b_id)
    enrich(da, fdb)
    enrich(dbb, fdb)
    return partial_lci(da, fdb), partial_lci(dbb, fdb)


def _check_rule(db: Database, a_id: str, b_id: str, rules: list[dict[str, Any]]) -> None:
    la, lb = _lcis(db, a_id, b_id)
    left_a, left_b, cancelled = cancel_identical(la.parts, lb.parts)
    try:
        normalise_rules(rules, left_a, left_b, cancelled)
    except RuleError as exc:
        raise ValidationFailed(str(exc), errors={"rule": [str(exc)]}) from None


def add_rule(db: Database, cid: str, rule: dict[str, Any]) -> dict[str, Any]:
    rid_, version, a_id, b_id, data = _load_comparison(db, cid)
    rule = {**rule, "id": rule.get("id") or f"r{uuid.uuid4().hex[:6]}"}
    if any(r["id"] == rule["id"] for r in data["rules"]):
        raise Conflict(f"the comparison already has a rule {rule['id']!r}")
    rules = data["rules"] + [rule]
    _check_rule(db, a_id, b_id, rules)
    data.update(rules=rules, stale=True)
    return comparison_view(cid, _save_comparison(db, cid, version, data), a_id, b_id, data)


def update_rule(db: Database, cid: str, rule_id: str, rule: dict[str, Any]) -> dict[str, Any]:
    _, version, a_id, b_id, data = _load_comparison(db, cid)
    if not any(r["id"] == rule_id for r in data["rules"]):
        raise NotFound(f"the comparison has no rule {rule_id!r}")
    rules = [{**rule, "id": rule_id} if r["id"] == rule_id else r for r in data["rules"]]
    _check_rule(db, a_id, b_id, rules)
    data.update(rules=rules, stale=True)
    return comparison_view(cid, _save_comparison(db, cid, version, data), a_id, b_id, data)


def delete_rule(db: Database, cid: str, rule_id: str) -> dict[str, Any]:
    _, version, a_id, b_id, data = _load_comparison(db, cid)
    if not any(r["id"] == rule_id for r in data["rules"]):
        raise NotFound(f"the comparison has no rule {rule_id!r}")
    data.update(rules=[r for r in data["rules"] if r["id"] != rule_id], stale=True)
    return comparison_view(cid, _save_comparison(db, cid, version, data), a_id, b_id, data)


def set_claim(db: Database, cid: str, claim: str) -> dict[str, Any]:
    _, version, a_id, b_id, data = _load_comparison(db, cid)
    data.update(claim=claim, stale=True)
    return comparison_view(cid, _save_comparison(db, cid, version, data), a_id, b_id, data)


def run_comparison(db: Database, cid: str, progress, job_id: str | None = None) -> dict[str, Any]:  # noqa: ANN001
    """The ``compare`` job: rebuild both inventories with the current factors, compare, store the result."""
    progress(0.05, "building the inventories")
    _, _, a_id, b_id, data = _load_comparison(db, cid)
    la, lb = _lcis(db, a_id, b_id)
    progress(0.4, f"comparing {len(la.parts)} parts of A with {len(lb.parts)} of B")
    try:
        result = compare(la, lb, data["rules"], claim=data["claim"])
    except RuleError as exc:
        from ..jobs.errors import JobInputError

        raise JobInputError(f"a rule no longer fits the designs: {exc}") from None
    progress(0.95, "saving the result")
    for _ in range(5):  # a rule edit meanwhile bumps the version: keep its rules, store this result as stale
        _, version, _, _, fresh = _load_comparison(db, cid)
        stale = fresh["rules"] != data["rules"] or fresh["claim"] != data["claim"]
        fresh.update(result=result.to_dict(), stale=stale, last_job=job_id)
        try:
            _save_comparison(db, cid, version, fresh)
            break
        except Conflict:
            continue
    return {"comparison_id": cid, **result.to_dict()}


def export_comparison(db: Database, cid: str) -> dict[str, Any]:
    """Everything of a comparison in one JSON document: both designs (inventories, LCI, footprints), the rules,
    the last result and the factor database version."""
    comp = get_comparison(db, cid)
    fdb = factor_db(db)
    return {"comparison": comp, "design_a": get_design(db, comp["design_a"]),
            "design_b": get_design(db, comp["design_b"]), "factors_version": fdb["factors"]["version"],
            "overrides": fdb["overrides"]}
