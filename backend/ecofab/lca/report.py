"""The PDF report of a comparison (reportlab): both boards, the verdict, the proof's pairs, the rules (used or why
not), what would settle an undecided result, where to cut, a per-part table per board and the sources.

It works from ``services.export_comparison``'s document for every claim (A>B, B>A, both) and verdict, and for a
comparison not run yet or run before a field existed: every value is read with a default. Text goes into
wrapping paragraphs, table cells included, so no label is cut; reportlab's standard fonts have no ≥, → or Σ, so
those are written out.
"""

from __future__ import annotations

import io
from typing import Any
from xml.sax.saxutils import escape

from reportlab.lib import colors
from reportlab.lib.pagesizes import A4
from reportlab.lib.styles import getSampleStyleSheet
from reportlab.lib.units import mm
from reportlab.platypus import KeepTogether, Paragraph, SimpleDocTemplate, Spacer, Table, TableStyle

__all__ = ["VERDICT_WORDS", "comparison_pdf"]

#: the verdict as the report's heading says it
VERDICT_WORDS = {"A>B": "A > B: A has the larger footprint", "B>A": "B > A: B has the larger footprint",
                 "equal": "equal: neither is shown larger than the other (each covers the other)",
                 "undecided": "undecided: neither direction is proved"}
_PLAIN = str.maketrans({"≥": ">=", "≤": "<=", "→": "->", "Σ": "sum ", "≈": "~", "−": "-", "…": "...", "✓": "yes",
                        "·": "-"})
_WIDTH = 180 * mm


def _t(text: Any) -> str:
    """Text for a paragraph: the standard fonts' characters only, markup escaped."""
    return escape(str(text).translate(_PLAIN))


def _kg(v: list[float] | None) -> str:
    if not v:
        return "none"
    return f"{v[1]:.4g} kg ({v[0]:.4g}–{v[2]:.4g})"


def _share(value: float | None) -> str:
    return "not asked" if value is None else f"{value:.0%}"


class _Doc:
    def __init__(self) -> None:
        styles = getSampleStyleSheet()
        self.h1, self.h2, self.h3 = styles["Heading2"], styles["Heading3"], styles["Heading4"]
        self.body = styles["BodyText"].clone("body", fontSize=9, leading=11.5)
        self.small = styles["BodyText"].clone("small", fontSize=7.5, leading=9)
        self.cell = styles["BodyText"].clone("cell", fontSize=7, leading=8.5)
        self.head = styles["BodyText"].clone("head", fontSize=7, leading=8.5, fontName="Helvetica-Bold")
        self.story: list[Any] = []

    def p(self, text: str, style: Any = None, raw: bool = False) -> None:
        self.story.append(Paragraph(text if raw else _t(text), style or self.body))

    def heading(self, text: str, level: int = 2) -> None:
        self.story.append(Paragraph(_t(text), {1: self.h1, 2: self.h2, 3: self.h3}[level]))

    def table(self, header: list[str], rows: list[list[Any]], widths: list[float]) -> None:
        """A table whose every cell wraps (a Paragraph), the header repeated on each page."""
        data = [[Paragraph(_t(h), self.head) for h in header]]
        data += [[Paragraph(_t(c), self.cell) for c in row] for row in rows]
        scale = _WIDTH / sum(widths)
        t = Table(data, colWidths=[w * scale for w in widths], repeatRows=1)
        t.setStyle(TableStyle([("GRID", (0, 0), (-1, -1), 0.25, colors.grey),
                               ("BACKGROUND", (0, 0), (-1, 0), colors.whitesmoke),
                               ("VALIGN", (0, 0), (-1, -1), "TOP"),
                               ("LEFTPADDING", (0, 0), (-1, -1), 2), ("RIGHTPADDING", (0, 0), (-1, -1), 2)]))
        self.story += [t, Spacer(1, 4)]


def _rule_text(r: dict[str, Any]) -> str:
    def side(entries: list[Any]) -> str:
        return " + ".join(e if isinstance(e, str) else (e.get("part") or f"{e.get('quantity', 1)} × {e.get('name')}")
                          for e in entries)

    return f"{side(r.get('a', []))} {r.get('op', '>=')} {side(r.get('b', []))}"


def _proof(doc: _Doc, res: dict[str, Any], key: str, title: str) -> None:
    d = res.get(key)
    if not d:
        return
    x, y = d.get("x", "A"), "B" if d.get("x", "A") == "A" else "A"
    state = "proved" if d.get("proven") else f"not proved ({len(d.get('unmatched_y', []))} of {y}'s parts uncovered)"
    doc.heading(f"{title}: {state}", 3)
    rows = [[link.get("label", ""), ", ".join(link.get("x", [])), ", ".join(link.get("y", [])),
             link.get("reason", ""), f"{link.get('balance_kg', 0) * 1000:+.3g} g" if link.get("balance_kg") else ""]
            for link in d.get("chosen_edges", [])]
    if rows:
        doc.table(["pair by", f"{x}'s parts", f"{y}'s parts", "why", "to the sum"], rows, [22, 16, 16, 70, 12])
    sums = d.get("cf_sums_kg") or [0.0, 0.0]
    if d.get("cf_x") or d.get("cf_y") or any(link.get("balance_kg") for link in d.get("chosen_edges", [])):
        doc.p(f"Footprint sum (eq. 3.4): {x}'s {', '.join(d.get('cf_x', [])) or 'no parts'} at their low ends plus "
              f"the links' balances, {sums[0]:.4g} kg, >= {y}'s {', '.join(d.get('cf_y', [])) or 'no parts'} at "
              f"their high ends, {sums[1]:.4g} kg.", doc.small)


def comparison_pdf(export: dict[str, Any]) -> bytes:
    """The PDF report of a comparison.

    Both boards, the verdict, the proof's pairs, the rules (used or why not), what would settle an undecided
    result, where to cut, a per-part table per board and the sources.

    Parameters
    ----------
    export : dict
        What ``services.export_comparison`` returns: the comparison, both designs, the factors' version, the
        overrides and the sources cited.

    Returns
    -------
    bytes
        The PDF file.
    """
    doc = _Doc()
    a, b = export["design_a"], export["design_b"]
    comp = export["comparison"]
    res = comp.get("result") or {}
    doc.heading(f"DeltaLCA comparison: {a['name']} (A) vs {b['name']} (B)", 1)
    verdict = res.get("verdict")
    if verdict:
        doc.p(f"<b>Verdict: {_t(VERDICT_WORDS.get(verdict, verdict))}</b>", raw=True)
        doc.p(res.get("sentence", ""))
    else:
        doc.p("<b>Verdict: not run yet</b> — run the comparison, then download the report again.", raw=True)
    claim = {"A>B": "A > B only", "B>A": "B > A only", "both": "both directions (decide)"}.get(comp.get("claim"), "")
    doc.p(f"Asked: {claim}; size tolerance {comp.get('tolerance', res.get('tolerance', 0.1)):.0%}"
          + (f"; solved in {res['seconds']:.3f} s ({res.get('solver', '')})" if res.get("seconds") is not None
             else "") + f"; factors {export.get('factors_version', '')}.", doc.small)
    if comp.get("stale"):
        doc.p("Note: the designs, rules, tolerance or factors changed after this result; run it again.", doc.small)

    # --- the two boards -------------------------------------------------------------------------------------
    counts = res.get("counts") or {}
    rows = [["file", a.get("source_format", ""), b.get("source_format", "")],
            ["board", f"{a['board']['area_mm2']:.0f} mm², {a['board']['copper_layers']} layers "
                      f"({a['board']['width_mm']:.1f} × {a['board']['height_mm']:.1f} mm)",
             f"{b['board']['area_mm2']:.0f} mm², {b['board']['copper_layers']} layers "
             f"({b['board']['width_mm']:.1f} × {b['board']['height_mm']:.1f} mm)"],
            ["parts", counts.get("a", {}).get("sentence") or str(sum(1 for c in a["components"] if not c["excluded"])),
             counts.get("b", {}).get("sentence") or str(sum(1 for c in b["components"] if not c["excluded"]))],
            ["footprint estimate", _kg(a["footprint"]["total_kg"]), _kg(b["footprint"]["total_kg"])]]
    for cat in ("board", "ics", "passives", "other"):
        rows.append([f"  {cat}", _kg(a["footprint"]["by_category_kg"][cat]),
                     _kg(b["footprint"]["by_category_kg"][cat])])
    if res:
        rows.append(["coverage", f"{_share(res.get('coverage_a'))} of A covered (B > A)",
                     f"{_share(res.get('coverage_b'))} of B covered (A > B)"])
    doc.table(["", f"A: {a['name']}", f"B: {b['name']}"], rows, [22, 50, 50])

    if res:
        # --- the proof -----------------------------------------------------------------------------------------
        doc.heading("The proof's pairs")
        keys = {"A>B": ["a_over_b"], "B>A": ["b_over_a"]}.get(verdict or "", ["a_over_b", "b_over_a"])
        for key in keys:
            _proof(doc, res, key, "A > B" if key == "a_over_b" else "B > A")
        cancelled = res.get("cancelled", [])
        if cancelled:
            doc.heading(f"Cancelled as identical ({len(cancelled)})", 3)
            doc.table(["A", "B", "heuristic", "why"],
                      [[c["a"], c["b"], c["heuristic"], c["reason"]] for c in cancelled], [14, 14, 24, 80])

        # --- rules ---------------------------------------------------------------------------------------------
        doc.heading("Rules")
        rules = res.get("rules") or []
        notes = {r["id"]: r.get("note", "") for r in comp.get("rules", [])}
        if rules:
            doc.table(["rule", "parts", "used", "why not / note"],
                      [[r["id"], _rule_text(r), r.get("status", "used" if r.get("used") else ""),
                        r.get("reason") or notes.get(r["id"]) or r.get("note", "")] for r in rules], [14, 40, 18, 60])
        elif comp.get("rules"):
            doc.table(["rule", "parts", "note"], [[r["id"], _rule_text(r), r.get("note", "")] for r in comp["rules"]],
                      [14, 50, 68])
        else:
            doc.p("No rules: the result rests on the heuristics alone.", doc.small)

        # --- what would settle it ------------------------------------------------------------------------------
        unmatched = [(key, e) for key in ("a_over_b", "b_over_a") for e in res.get("explanations", {}).get(key, [])
                     if key in keys or verdict == "undecided"]
        if verdict in ("A>B", "B>A", "equal"):
            unmatched = []
        if unmatched:
            doc.heading("What would settle it")
            doc.table(["direction", "part", "why it is not covered", "what would settle it"],
                      [["A > B" if key == "a_over_b" else "B > A",
                        f"{e['part']} ({e.get('name', '')}, {e.get('cls', '')})",
                        " ".join(e.get("why", [])), " ".join(e.get("what_would_settle_it", []))]
                       for key, e in unmatched], [12, 24, 52, 44])

        # --- where to cut --------------------------------------------------------------------------------------
        cut = res.get("where_to_cut")
        if cut:
            doc.heading("Where to cut")
            for side, name in (("a", a["name"]), ("b", b["name"])):
                doc.p(f"Top parts of {side.upper()} ({name}), of {_kg(cut['totals_kg'][side])}:", doc.small)
                doc.table(["part", "class", "qty", "footprint", "share"],
                          [[d["part"] + (" (estimate)" if d.get("estimate") else ""), d["cls"], d["quantity"],
                            _kg(d["cf_kg"]), f"{d['share']:.0%}"] for d in cut["dominant"][side]], [30, 20, 8, 50, 12])
            if cut["swaps"]:
                doc.p(f"Swaps on {cut['larger']}, the larger (central gap {cut['gap_kg']:.4g} kg):", doc.small)
                doc.table(["swap", "saves", "so far", "closes the gap"],
                          [[s["what"], _kg(s["saving_kg"]), f"{s['cumulative_kg']:.4g} kg",
                            "yes" if s["closes_gap"] else "no"] for s in cut["swaps"]], [60, 40, 16, 16])
            else:
                doc.p(f"No swap listed for {cut['larger']}.", doc.small)
            doc.p(cut.get("note", ""), doc.small)

        # --- the per-part tables -------------------------------------------------------------------------------
        parts = res.get("parts") or {}
        for side, name in (("a", a["name"]), ("b", b["name"])):
            rows = [[r["part"] + (f" ({r['name']})" if r.get("name") and r["name"] != r["part"] else ""), r["cls"],
                     r["quantity"], (_kg(r["cf_kg"]) + (" estimate" if r.get("estimate") else "")) if r.get("cf_kg")
                     else "none", r.get("source", ""), r.get("status", "") + (f": {r['by']}" if r.get("by") else "")]
                    for r in parts.get(side, [])]
            if rows:
                doc.heading(f"Parts of {side.upper()}: {name}")
                doc.table(["part", "class", "qty", "footprint (kg CO2e)", "source", "in the proof"], rows,
                          [24, 13, 6, 26, 46, 30])

        heur = res.get("heuristics") or []
        if heur:
            doc.heading("Heuristics used")
            doc.table(["heuristic", "source"], [[h["name"], h["source"]] for h in heur], [30, 100])

    # --- sources -------------------------------------------------------------------------------------------------
    sources = export.get("sources") or {}
    doc.heading("Sources")
    story_before = len(doc.story)
    for key, text in sorted(sources.items()):
        doc.p(f"<b>{_t(key)}</b>: {_t(text)}", doc.small, raw=True)
    doc.p("Known ICs: the known-IC table (data/known_ics.json) names each entry's source; a part's source column "
          "above says which entry or estimate it took.", doc.small)
    if export.get("overrides", {}).get("factors") or export.get("overrides", {}).get("known_ics"):
        doc.p(f"Overrides applied: {export['overrides']}", doc.small)
    doc.story[story_before:] = [KeepTogether(doc.story[story_before:])]
    buf = io.BytesIO()
    SimpleDocTemplate(buf, pagesize=A4, title=f"DeltaLCA: {a['name']} vs {b['name']}", author="ecofab DeltaLCA",
                      leftMargin=15 * mm, rightMargin=15 * mm, topMargin=12 * mm, bottomMargin=12 * mm
                      ).build(doc.story)
    return buf.getvalue()
