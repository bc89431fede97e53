"""REST resource of DeltaLCA, under ``/api/lca/``: designs, part edits, factors, comparisons and rules.

Thin: each view validates with a schema, calls ``services`` and shapes the answer.
"""

from __future__ import annotations

import io
from typing import TYPE_CHECKING

from flask import jsonify, request, send_file, url_for

from ..api.accounts import require_admin
from ..api.context import caller, request_uow, runtime
from ..api.jobs import job_accepted
from ..api.problems import documents_problems
from ..api.schemas import JobSchema, any_present, json_body_one_of
from ..api.tool_routes import make_tool_blueprint
from ..api.uploads import KNOWN_TYPES, accepted_upload
from ..errors import ValidationFailed
from ..jobs import service as jobs
from ..lazy import lazy_module
from .schemas import (
    ComparisonCreate,
    ComparisonEdit,
    ComparisonSchema,
    ComparisonSummary,
    DesignEdit,
    DesignSchema,
    DesignSummary,
    FactorsSchema,
    OverridesSchema,
    PartEdit,
    RuleEdit,
    RuleSchema,
)

if TYPE_CHECKING:
    from . import services
else:  # loaded by the first request or job that needs it (issue 18: the app builds without the tool cores)
    services = lazy_module(f"{__package__}.services")

__all__ = ["bp"]

bp = make_tool_blueprint("lca", __name__, description="DeltaLCA: compare the carbon footprint of two PCB designs")

DESIGN_TYPES = {k: KNOWN_TYPES[k] for k in (".brd", ".kicad_pcb", ".csv")}
_MULTIPART_DESIGN = {"required": True, "content": {"multipart/form-data": {"schema": {
    "type": "object", "required": ["file"],
    "properties": {"file": {"type": "string", "format": "binary"},
                   "board_width_mm": {"type": "number", "minimum": 1, "maximum": 2000},
                   "board_height_mm": {"type": "number", "minimum": 1, "maximum": 2000},
                   "layers": {"type": "integer", "minimum": 1, "maximum": 64}}}}}}


def _problems(*codes: int):
    return documents_problems(bp, *codes)


# --- designs ------------------------------------------------------------------------------------------

@bp.route("/designs", methods=["GET"])
@bp.response(200, DesignSummary(many=True))
def list_designs():
    """Uploaded designs, most recent first."""
    return services.list_designs(request_uow())


def _board_fields() -> dict | None:
    form = request.form
    if not any(form.get(k) for k in ("board_width_mm", "board_height_mm", "layers")):
        return None
    try:
        w, h = float(form["board_width_mm"]), float(form["board_height_mm"])
        layers = int(form.get("layers") or 2)
        if not (1 <= w <= 2000 and 1 <= h <= 2000 and 1 <= layers <= 64):
            raise ValueError
    except (KeyError, ValueError):
        raise ValidationFailed("give the board as board_width_mm and board_height_mm (1–2000) and layers (1–64)",
                               errors={"board_width_mm": ["required with a board"]}) from None
    return {"width_mm": w, "height_mm": h, "layers": layers}


@bp.route("/designs", methods=["POST"])
@bp.doc(requestBody=_MULTIPART_DESIGN)
@bp.response(201, DesignSchema)
@_problems(413, 415, 422)
def upload_design():
    """Upload an EAGLE .brd, a KiCad .kicad_pcb or a BOM .csv (with the board size as form fields); returns the
    parsed inventory with classifications, the partial LCI and the absolute footprint estimate."""
    upload, name, _ = accepted_upload(request.files, allowed=DESIGN_TYPES)
    return services.create_design(request_uow(), upload.read(), name, _board_fields())


@bp.route("/designs/<string:design_id>")
@bp.response(200, DesignSchema)
@_problems(404)
def get_design(design_id):
    """A design with its inventory, partial LCI and footprint estimate."""
    return services.get_design(request_uow(), design_id)


@bp.route("/designs/<string:design_id>", methods=["DELETE"])
@bp.response(204)
@_problems(404)
def delete_design(design_id):
    """Delete a design (and the comparisons that use it)."""
    services.delete_design(request_uow(), design_id)
    return ""


@bp.route("/designs/<string:design_id>", methods=["PATCH"])
@bp.arguments(DesignEdit)
# the size comes as width and height together (layers optional), or layers alone
@bp.doc(requestBody=json_body_one_of(DesignEdit, {"required": ["board_width_mm", "board_height_mm"]},
                                     {"required": ["layers"], "not": any_present("board_width_mm", "board_height_mm")}))
@bp.response(200, DesignSchema)
@_problems(404, 409, 422)
def edit_design(body, design_id):
    """Set a BOM's board size (board_width_mm, board_height_mm) or any design's copper layers; comparisons using
    it become stale."""
    return services.edit_board(request_uow(), design_id, body)


@bp.route("/designs/<string:design_id>/parts/<string:ref>", methods=["PATCH"])
@bp.arguments(PartEdit)
@bp.response(200, DesignSchema)
@_problems(404, 409, 422)
def edit_part(body, design_id, ref):
    """Set (or, with null, clear) a part's LCA attributes; comparisons using the design become stale."""
    return services.edit_part(request_uow(), design_id, ref, body)


# --- factors ------------------------------------------------------------------------------------------

@bp.route("/factors", methods=["GET"])
@bp.response(200, FactorsSchema)
def get_factors():
    """The emission-factor database and known-IC table (versioned, sourced) with the overrides applied."""
    return services.get_factors(request_uow())


@bp.route("/factors", methods=["PUT"])
@bp.arguments(OverridesSchema)
@bp.response(200, FactorsSchema)
@_problems(403, 422)
def put_overrides(body):
    """Replace the overrides of the shared factor database (in accounts mode: admins only); every comparison
    becomes stale."""
    require_admin()
    return services.set_overrides(request_uow(), body)


# --- comparisons --------------------------------------------------------------------------------------



@bp.route("/comparisons", methods=["GET"])
@bp.response(200, ComparisonSummary(many=True))
def list_comparisons():
    """Comparisons, most recent first."""
    return services.list_comparisons(request_uow())


@bp.route("/comparisons", methods=["POST"])
@bp.arguments(ComparisonCreate)
@bp.response(201, ComparisonSchema)
@_problems(404, 422)
def create_comparison(body):
    """Compare two designs: stores the comparison (with any rules) and starts its job (see ``job``)."""
    comp = services.create_comparison(request_uow(), body["design_a"], body["design_b"], body["claim"],
                                      body["rules"], start=jobs.JobOrder(runtime(), "lca", "compare", caller()),
                                      tolerance=body["tolerance"])
    return comp, 201, {"Location": url_for("lca.get_comparison", cid=comp.id)}


@bp.route("/comparisons/<string:cid>")
@bp.response(200, ComparisonSchema)
@_problems(404)
def get_comparison(cid):
    """A comparison: claim, rules, the last result (verdict, coverage, matched / unmatched, edges), stale flag."""
    return services.get_comparison(request_uow(), cid)


@bp.route("/comparisons/<string:cid>", methods=["PATCH"])
@bp.arguments(ComparisonEdit)
@bp.doc(requestBody=json_body_one_of(ComparisonEdit, {"required": ["claim"]}, {"required": ["tolerance"]}))
@bp.response(200, ComparisonSchema)
@_problems(404, 409, 422)
def edit_comparison(body, cid):
    """Change the claim to test (A>B, B>A, or both = decide) and/or the size tolerance; with ``version``, a stale
    edit is a 409."""
    return services.edit_comparison(request_uow(), cid, body)


@bp.route("/comparisons/<string:cid>/run", methods=["POST"])
@bp.response(202, JobSchema)
@_problems(404)
def run_comparison(cid):
    """Re-run the comparison with the current designs, factors and rules, as a job."""
    services.get_comparison(request_uow(), cid)
    return job_accepted(jobs.submit_job(runtime(), "lca", "compare", {"comparison_id": cid}, owner=caller()))


@bp.route("/comparisons/<string:cid>/rules", methods=["GET"])
@bp.response(200, RuleSchema(many=True))
@_problems(404)
def list_rules(cid):
    """The comparison's user rules."""
    return services.get_comparison(request_uow(), cid).rules


@bp.route("/comparisons/<string:cid>/rules", methods=["POST"])
@bp.arguments(RuleEdit)
@bp.response(201, ComparisonSchema)
@_problems(404, 409, 422)
def add_rule(body, cid):
    """Add a rule: parts of A (with quantities) ≥, ≤ or = parts of B; checked against the designs."""
    return services.add_rule(request_uow(), cid, body)


@bp.route("/comparisons/<string:cid>/rules/<string:rule_id>", methods=["PUT"])
@bp.arguments(RuleEdit)
@bp.response(200, ComparisonSchema)
@_problems(404, 409, 422)
def update_rule(body, cid, rule_id):
    """Replace a rule; with ``version`` (the comparison's, as the tab saw it) a stale edit is a 409."""
    return services.update_rule(request_uow(), cid, rule_id, body)


@bp.route("/comparisons/<string:cid>/rules/<string:rule_id>", methods=["DELETE"])
@bp.response(200, ComparisonSchema)
@_problems(404, 409)
def delete_rule(cid, rule_id):
    """Delete a rule."""
    return services.delete_rule(request_uow(), cid, rule_id)


@bp.route("/comparisons/<string:cid>/export.json")
@bp.response(200, content_type="application/json")
@_problems(404)
def export_json(cid):
    """The comparison with both inventories, rules, edges and verdict, as one JSON file."""
    body = services.export_comparison(request_uow(), cid)
    resp = jsonify(body)
    resp.headers["Content-Disposition"] = f'attachment; filename="deltalca-{cid}.json"'
    return resp


@bp.route("/comparisons/<string:cid>/report.pdf")
@bp.response(200, content_type="application/pdf")
@_problems(404)
def report_pdf(cid):
    """A PDF report for any claim and verdict: both boards, the verdict, the proof's pairs, the rules (used or
    why not), what would settle an undecided result, where to cut, the per-part table and the sources."""
    from .report import comparison_pdf

    pdf = comparison_pdf(services.export_comparison(request_uow(), cid))
    return send_file(io.BytesIO(pdf), mimetype="application/pdf", download_name=f"deltalca-{cid}.pdf")
