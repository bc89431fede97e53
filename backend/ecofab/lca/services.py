"""DeltaLCA use cases over storage: designs, part edits, factor overrides, comparisons and their rules.

The REST adapter (``api.py``), the job adapter (``tasks.py``) and the CLI call these. Each use case runs in one
unit of work (``with uow: …; uow.commit()``): what it refuses leaves nothing behind. They raise
``ecofab.errors`` exceptions whose messages say what to do.
"""

from __future__ import annotations

import math
import uuid
from collections.abc import Callable
from dataclasses import replace
from typing import Any, Protocol, cast

from ..errors import Conflict, FileRejected, NotFound, ServiceUnavailable, ValidationFailed
from ..store.database import iso_utc
from ..store.document_repository import StaleDocument
from ..store.unit_of_work import UnitOfWork, retry_on_conflict
from .compare import MAX_RULES, RuleError, compare, normalise_rules
from .designs import parse_design
from .documents import ComparisonDoc, JobDoc
from .factors import FactorError, load_factors
from .heuristics import TOLERANCE, cancel_identical
from .inventory import PartialLci, enrich, footprint_estimate, partial_lci
from .model import Board, Design, DesignFileError
from .views import ComparisonSummaryView, ComparisonView, DesignSummaryView, DesignView, lci_part_doc

__all__ = ["add_rule", "create_comparison", "create_design", "delete_design", "delete_rule", "design_view",
           "edit_board", "edit_comparison", "edit_part", "export_comparison", "get_comparison", "get_design",
           "get_factors", "list_comparisons", "list_designs", "run_comparison", "set_claim", "set_overrides",
           "update_rule"]

EDITABLE = {"die_area_mm2": (0.0, 10_000.0), "node_nm": (1.0, 10_000.0), "mass_g": (0.0, 100_000.0),
            "carbon_kg": (0.0, 10_000.0)}
OVERRIDES_ID = "default"
#: tries of a version-less comparison edit before it is a 409 (ten concurrent adds of rules need up to ten)
EDIT_ATTEMPTS = 40


# --- factors (helpers run inside an open unit of work) ------------------------------------------------------

def _factors(uow: UnitOfWork) -> dict[str, Any]:
    rec = uow.lca_factor_overrides.get(OVERRIDES_ID)
    return load_factors(rec.data if rec else {})


def get_factors(uow: UnitOfWork) -> dict[str, Any]:
    with uow:
        return _factors(uow)


def set_overrides(uow: UnitOfWork, overrides: dict[str, Any]) -> dict[str, Any]:
    """Replace the user's overrides (validated against the shipped database) and mark every comparison stale."""
    try:
        load_factors(overrides)
    except FactorError as exc:
        raise ValidationFailed(str(exc), errors={"overrides": [str(exc)]}) from None

    def use_case() -> dict[str, Any]:
        with uow:
            repo = uow.lca_factor_overrides
            rec = repo.get(OVERRIDES_ID)
            if rec is None:
                repo.add(overrides, doc_id=OVERRIDES_ID)
            else:
                repo.save(OVERRIDES_ID, rec.version, overrides)
            _mark_stale(uow)
            view = _factors(uow)
            uow.commit()
            return view

    return retry_on_conflict(use_case, "the factor overrides")


# --- designs ------------------------------------------------------------------------------------------

def design_view(design_id: str, version: int, design: Design, fdb: dict[str, Any]) -> DesignView:
    lci = partial_lci(design, fdb)
    return DesignView(id=design_id, version=version, **design.to_dict(), lci=[lci_part_doc(p) for p in lci.parts],
                      footprint=footprint_estimate(design, fdb))


def create_design(uow: UnitOfWork, data: bytes, filename: str, board: dict[str, Any] | None = None) -> DesignView:
    b = None
    if board:
        w, h, layers = board["width_mm"], board["height_mm"], board.get("layers", 2)
        b = Board(width_mm=w, height_mm=h, area_mm2=w * h, copper_layers=layers,
                  notes=["board size given with the BOM (a rectangle)"])
    try:
        design = parse_design(data, filename, b)
    except DesignFileError as exc:
        raise FileRejected(str(exc), file=filename, line=exc.line) from None
    with uow:
        fdb = _factors(uow)
        enrich(design, fdb)
        rec = uow.lca_designs.add(design.to_dict(), **_design_columns(design))
        view = design_view(rec.id, rec.version, design, fdb)
        uow.commit()
    return view


def _load(uow: UnitOfWork, design_id: str) -> tuple[Design, int]:
    rec = uow.lca_designs.get(design_id)
    if rec is None:
        raise NotFound(f"there is no design with id {design_id!r}")
    return Design.from_dict(rec.data), rec.version


def get_design(uow: UnitOfWork, design_id: str) -> DesignView:
    """A design as the current factors see it (inferred and table values follow overrides)."""
    with uow:
        return _design(uow, design_id)


def _design(uow: UnitOfWork, design_id: str) -> DesignView:
    design, version = _load(uow, design_id)
    fdb = _factors(uow)
    return design_view(design_id, version, enrich(design, fdb), fdb)


def list_designs(uow: UnitOfWork) -> list[DesignSummaryView]:
    with uow:
        return [DesignSummaryView(id=r.id, name=r.name, format=r.source_format, parts=r.parts,
                                  updated_at=iso_utc(r.updated_at)) for r in uow.lca_designs.summaries()]


def _design_columns(design: Design) -> dict[str, Any]:
    """What the list of designs shows, stored beside the document."""
    return {"name": design.name[:200], "parts": sum(1 for c in design.components if not c.excluded),
            "source_format": design.source_format[:20]}


def delete_design(uow: UnitOfWork, design_id: str) -> None:
    with uow:
        if not uow.lca_designs.delete(design_id):
            raise NotFound(f"there is no design with id {design_id!r}")
        uow.commit()


def _check_version(name: str, version: int, expected: int | None) -> None:
    """A stale tab's edit (made for a version another tab has changed since) is a 409 naming the current one."""
    if expected is not None and expected != version:
        raise Conflict(f"design {name} is at version {version}, not {expected}: it was changed in another tab or "
                       "window meanwhile; reload it and make the change again", current_version=version)


def edit_part(uow: UnitOfWork, design_id: str, ref: str, changes: dict[str, Any]) -> DesignView:
    """Set or clear LCA attributes of one component (``None`` clears); the user's values are never inferred over.
    Comparisons using the design become stale — in the same transaction as the edit."""

    changes = dict(changes)
    expected = changes.pop("version", None)

    def use_case() -> DesignView:
        with uow:
            design, version = _load(uow, design_id)
            _check_version(design.name, version, expected)
            _apply_edit(design, ref, changes)
            fdb = _factors(uow)
            enrich(design, fdb)  # re-infers what the user cleared
            version = uow.lca_designs.save(design_id, version, design.to_dict(), **_design_columns(design))
            _mark_stale(uow, design_id)
            view = design_view(design_id, version, design, fdb)
            uow.commit()
            return view

    # the edit sets or clears values, so applying it again to a fresher design is what the user asked for (unless
    # it named the version it was made for: then the fresher design is a conflict, raised above)
    return retry_on_conflict(use_case, "the design")


def edit_board(uow: UnitOfWork, design_id: str, changes: dict[str, Any]) -> DesignView:
    """Set a design's copper layers, and a BOM's board size (a rectangle: a board file's outline is its own);
    comparisons using the design become stale — in the same transaction."""
    changes = dict(changes)
    expected = changes.pop("version", None)

    def use_case() -> DesignView:
        with uow:
            design, version = _load(uow, design_id)
            _check_version(design.name, version, expected)
            b = design.board
            if "board_width_mm" in changes:
                if design.source_format != "bom":
                    raise ValidationFailed(f"design {design.name} is a {design.source_format} board: its size is its "
                                           "outline's; only a BOM's board size can be set",
                                           errors={"board_width_mm": ["not a BOM"]})
                w, h = float(changes["board_width_mm"]), float(changes["board_height_mm"])
                b.width_mm, b.height_mm, b.area_mm2 = w, h, w * h
                b.outline = [[(0.0, 0.0), (w, 0.0), (w, h), (0.0, h)]]
                b.notes = [n for n in b.notes if "given" not in n] + ["board size given by the user (a rectangle)"]
            if "layers" in changes:
                b.copper_layers = int(changes["layers"])
            fdb = _factors(uow)
            enrich(design, fdb)
            version = uow.lca_designs.save(design_id, version, design.to_dict(), **_design_columns(design))
            _mark_stale(uow, design_id)
            view = design_view(design_id, version, design, fdb)
            uow.commit()
            return view

    return retry_on_conflict(use_case, "the design")


def _apply_edit(design: Design, ref: str, changes: dict[str, Any]) -> None:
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
            # the user's class is kept like their other values; "mechanical" is how they leave a part out
            comp.cls = str(value)
            comp.sources["cls"] = "user"
            if comp.cls == "mechanical":
                comp.excluded = "left out by the user (not a part)"
            elif comp.excluded.startswith("left out by the user"):
                comp.excluded = ""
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


# --- comparisons --------------------------------------------------------------------------------------

def _mark_stale(uow: UnitOfWork, design_id: str | None = None) -> None:
    uow.lca_comparisons.mark_stale(design_id)


def _save_comparison(uow: UnitOfWork, cid: str, version: int, data: dict[str, Any]) -> int:
    """Store a comparison's document; its ``stale`` flag goes to its column."""
    document = {k: v for k, v in data.items() if k != "stale"}
    return uow.lca_comparisons.save(cid, version, document, stale=bool(data.get("stale", True)))


def comparison_view(rec_id: str, version: int, a_id: str, b_id: str, data: dict[str, Any]) -> ComparisonView:
    # the stored document (JSON read back) is what _save_comparison wrote: a ComparisonDoc
    return ComparisonView.of(rec_id, version, a_id, b_id, cast(ComparisonDoc, data))


def list_comparisons(uow: UnitOfWork) -> list[ComparisonSummaryView]:
    """Comparisons, most recently changed first (another browser opens the newest)."""
    with uow:
        return [ComparisonSummaryView(id=r.id, design_a=r.design_a_id, design_b=r.design_b_id, claim=r.data["claim"],
                                      verdict=(r.data.get("result") or {}).get("verdict"), stale=r.stale,
                                      updated_at=iso_utc(r.updated_at)) for r in uow.lca_comparisons.list()]


class JobStart(Protocol):
    """How a use case starts its job (``jobs.service.JobOrder``): recorded in the use case's own unit of work,
    sent to the queue once that has committed."""

    def record(self, uow: UnitOfWork, params: dict[str, Any]) -> str: ...

    def send_view(self, job_id: str) -> JobDoc: ...


def create_comparison(uow: UnitOfWork, a_id: str, b_id: str, claim: str = "both",
                      rules: list[dict[str, Any]] | None = None, start: JobStart | None = None,
                      tolerance: float = TOLERANCE) -> ComparisonView:
    """A comparison of two stored designs with its claim and rules, stored only if every rule fits them.

    With ``start``, the comparison and its ``compare`` job are stored in one transaction, and the job is sent to
    the queue after that commits: a worker always finds the comparison its job names, and neither is stored
    without the other. The queue down (503): both stay — the job failed as not queued — and the comparison is run
    again with ``run`` once the queue is back."""
    job_id = None
    with uow:
        _load(uow, a_id)
        _load(uow, b_id)
        named = _with_ids(rules or [])
        if named:
            _check_rules(uow, a_id, b_id, named, tolerance)
        data = {"claim": claim, "tolerance": tolerance, "rules": named, "result": None, "last_job": None}
        rec = uow.lca_comparisons.add(data, design_a_id=a_id, design_b_id=b_id, stale=True)
        view = comparison_view(rec.id, rec.version, a_id, b_id, {**data, "stale": True})
        if start is not None:
            job_id = start.record(uow, {"comparison_id": rec.id})
        uow.commit()
    if start is None or job_id is None:
        return view
    try:
        job = start.send_view(job_id)
    except ServiceUnavailable as exc:
        raise ServiceUnavailable(f"{exc.detail} The comparison is stored (id {view.id}): run it with POST "
                                 f"/api/lca/comparisons/{view.id}/run once the queue is back.",
                                 comparison_id=view.id) from exc
    return replace(view, job=job)


def _with_ids(rules: list[dict[str, Any]]) -> list[dict[str, Any]]:
    if len(rules) > MAX_RULES:
        raise ValidationFailed(f"a comparison may have at most {MAX_RULES} rules; this one would have {len(rules)}",
                               errors={"rules": [f"at most {MAX_RULES}"]})
    named = [{**r, "id": r.get("id") or f"r{uuid.uuid4().hex[:6]}"} for r in rules]
    seen: set[str] = set()
    for r in named:
        if r["id"] in seen:
            raise Conflict(f"the comparison already has a rule {r['id']!r}")
        seen.add(r["id"])
    return named


def _load_comparison(uow: UnitOfWork, cid: str) -> tuple[str, int, str, str, dict[str, Any]]:
    rec = uow.lca_comparisons.get(cid)
    if rec is None:
        raise NotFound(f"there is no comparison with id {cid!r}")
    # (documents stored before the column may still carry a "stale" key: the column decides)
    return rec.id, rec.version, rec.design_a_id, rec.design_b_id, {**rec.data, "stale": rec.stale}


def get_comparison(uow: UnitOfWork, cid: str) -> ComparisonView:
    with uow:
        return comparison_view(*_load_comparison(uow, cid))


def _lcis(uow: UnitOfWork, a_id: str, b_id: str) -> tuple[PartialLci, PartialLci]:
    fdb = _factors(uow)
    da, _ = _load(uow, a_id)
    dbb, _ = _load(uow, b_id)
    enrich(da, fdb)
    enrich(dbb, fdb)
    return partial_lci(da, fdb), partial_lci(dbb, fdb)


def _tolerance(data: dict[str, Any]) -> float:
    """The comparison's tolerance (comparisons stored before it was a setting have the default)."""
    return float(data.get("tolerance", TOLERANCE))


def _check_rules(uow: UnitOfWork, a_id: str, b_id: str, rules: list[dict[str, Any]],
                 tolerance: float = TOLERANCE, cache: dict[str, Any] | None = None) -> None:
    """Raise ValidationFailed unless ``rules`` fit the designs. ``cache`` keeps the two inventories across the
    retries of one edit (building them is most of the check's time, and they do not change with the comparison)."""
    if cache is not None and cache.get("ids") == (a_id, b_id):
        la, lb = cache["lcis"]
    else:
        la, lb = _lcis(uow, a_id, b_id)
        if cache is not None:
            cache.update(ids=(a_id, b_id), lcis=(la, lb))
    # cancellation depends on the tolerance: a rule must name parts this comparison leaves
    left_a, left_b, cancelled = cancel_identical(la.parts, lb.parts, tolerance)
    try:
        normalise_rules(rules, left_a, left_b, cancelled)
    except RuleError as exc:
        raise ValidationFailed(str(exc), errors={"rule": [str(exc)]}) from None


def _edit_comparison(uow: UnitOfWork, cid: str, change: Callable[[dict[str, Any]], list[dict[str, Any]] | None],
                     expected: int | None = None) -> ComparisonView:
    """One edit of a comparison in one unit of work: ``change(data)`` alters data in place and returns the rules
    to check against the designs (None: nothing to check); the comparison becomes stale.

    ``expected``: the version the edit was made for — a stale tab's edit is a 409 naming the current version.
    Without it the edit applies to the newest version, retried while another edit wins the race (ten tabs adding
    different rules at once all land)."""

    cache: dict[str, Any] = {}

    def use_case() -> ComparisonView:
        with uow:
            _, version, a_id, b_id, data = _load_comparison(uow, cid)
            if expected is not None and expected != version:
                raise Conflict(f"the comparison is at version {version}, not {expected}: it was changed in another "
                               "tab or window meanwhile; reload it and make the change again",
                               current_version=version)
            to_check = change(data)
            if to_check:
                _check_rules(uow, a_id, b_id, to_check, _tolerance(data), cache)
            data["stale"] = True
            try:
                version = _save_comparison(uow, cid, version, data)
            except StaleDocument:
                if expected is not None:
                    raise Conflict("the comparison was changed elsewhere meanwhile; reload it and try again",
                                   current_version=version) from None
                raise
            view = comparison_view(cid, version, a_id, b_id, data)
            uow.commit()
        return view

    # each attempt after the first is a read, a check against the kept inventories and a write (milliseconds), so
    # many racers (tabs or scripts adding rules at once) can all be given their turn
    return retry_on_conflict(use_case, "the comparison", attempts=EDIT_ATTEMPTS)


def add_rule(uow: UnitOfWork, cid: str, rule: dict[str, Any]) -> ComparisonView:
    rule = dict(rule)
    expected = rule.pop("version", None)

    def change(data: dict[str, Any]) -> list[dict[str, Any]]:
        data["rules"] = _with_ids(data["rules"] + [rule])
        return data["rules"]

    return _edit_comparison(uow, cid, change, expected)


def _has_rule(data: dict[str, Any], rule_id: str) -> None:
    if not any(r["id"] == rule_id for r in data["rules"]):
        raise NotFound(f"the comparison has no rule {rule_id!r}")


def update_rule(uow: UnitOfWork, cid: str, rule_id: str, rule: dict[str, Any]) -> ComparisonView:
    """Replace a rule; ``rule["version"]`` (the comparison's version the tab saw) makes a stale edit a 409."""
    rule = dict(rule)
    expected = rule.pop("version", None)

    def change(data: dict[str, Any]) -> list[dict[str, Any]]:
        _has_rule(data, rule_id)
        data["rules"] = [{**rule, "id": rule_id} if r["id"] == rule_id else r for r in data["rules"]]
        return data["rules"]

    return _edit_comparison(uow, cid, change, expected)


def delete_rule(uow: UnitOfWork, cid: str, rule_id: str, expected: int | None = None) -> ComparisonView:
    def change(data: dict[str, Any]) -> None:
        _has_rule(data, rule_id)
        data["rules"] = [r for r in data["rules"] if r["id"] != rule_id]

    return _edit_comparison(uow, cid, change, expected)


def set_claim(uow: UnitOfWork, cid: str, claim: str) -> ComparisonView:
    return edit_comparison(uow, cid, {"claim": claim})


def edit_comparison(uow: UnitOfWork, cid: str, changes: dict[str, Any]) -> ComparisonView:
    """Change the claim and/or the tolerance (the rules are checked again: cancellation depends on it)."""
    changes = dict(changes)
    expected = changes.pop("version", None)

    def change(data: dict[str, Any]) -> list[dict[str, Any]] | None:
        if "claim" in changes:
            data["claim"] = changes["claim"]
        if "tolerance" in changes:
            data["tolerance"] = float(changes["tolerance"])
            return data["rules"] or None
        return None

    return _edit_comparison(uow, cid, change, expected)


def run_comparison(uow: UnitOfWork, cid: str, progress: Callable[[float, str], None],
                   job_id: str | None = None) -> dict[str, Any]:
    """The ``compare`` job: rebuild both inventories with the current factors, compare, store the result.

    Two units of work: the read, then (after the solve, which may take seconds) the write of the result onto the
    freshest version — retried while a rule edit races it, and a :class:`Conflict` (the job fails and is retried)
    after that, never a result dropped while the job reports success."""
    progress(0.05, "building the inventories")
    with uow:
        _, _, a_id, b_id, data = _load_comparison(uow, cid)
        la, lb = _lcis(uow, a_id, b_id)
        fdb = _factors(uow)
    progress(0.4, f"comparing {len(la.parts)} parts of A with {len(lb.parts)} of B")
    try:
        result = compare(la, lb, data["rules"], claim=data["claim"], tolerance=_tolerance(data), db=fdb)
    except RuleError as exc:
        from ..jobs.errors import JobInputError

        raise JobInputError(f"a rule no longer fits the designs: {exc}") from None
    progress(0.95, "saving the result")

    def store() -> None:
        with uow:
            _, version, _, _, fresh = _load_comparison(uow, cid)
            # a rule or claim edited meanwhile: keep the edit, and the result is stale for it
            stale = (fresh["rules"] != data["rules"] or fresh["claim"] != data["claim"]
                     or _tolerance(fresh) != _tolerance(data))
            fresh.update(result=result.to_dict(), stale=stale, last_job=job_id)
            _save_comparison(uow, cid, version, fresh)
            uow.commit()

    retry_on_conflict(store, "the comparison")
    return {"comparison_id": cid, **result.to_dict()}


def export_comparison(uow: UnitOfWork, cid: str) -> dict[str, Any]:
    """Everything of a comparison in one JSON document: both designs (inventories, LCI, footprints), the rules,
    the last result and the factor database version."""
    with uow:
        comp = comparison_view(*_load_comparison(uow, cid))
        fdb = _factors(uow)
        return {"comparison": comp.to_dict(), "design_a": _design(uow, comp.design_a).to_dict(),
                "design_b": _design(uow, comp.design_b).to_dict(), "factors_version": fdb["factors"]["version"],
                "overrides": fdb["overrides"], "sources": _sources(fdb)}


def _sources(fdb: dict[str, Any]) -> dict[str, str]:
    """Every source the factor database and the package bounds cite, by key."""
    out = dict(fdb["factors"].get("sources", {}))
    out.update(fdb.get("packages", {}).get("sources", {}))
    return out
