"""The one-page PDF report of a comparison (reportlab): verdict, the two designs, footprints, rules, and the
parts left unmatched with their reasons."""

from __future__ import annotations

import io
from typing import Any

from reportlab.lib import colors
from reportlab.lib.pagesizes import A4
from reportlab.lib.styles import getSampleStyleSheet
from reportlab.lib.units import mm
from reportlab.platypus import Paragraph, SimpleDocTemplate, Spacer, Table, TableStyle

__all__ = ["comparison_pdf"]

MAX_UNMATCHED_ROWS = 12  # one page: the rest is counted, the JSON export has them all


def _kg(v: list[float]) -> str:
    return f"{v[1]:.3f} kg ({v[0]:.3f}–{v[2]:.3f})"


def comparison_pdf(export: dict[str, Any]) -> bytes:
    """``export`` is what ``services.export_comparison`` returns."""
    styles = getSampleStyleSheet()
    small = styles["BodyText"].clone("small", fontSize=8, leading=10)
    a, b, res = export["design_a"], export["design_b"], export["comparison"]["result"] or {}
    story = [Paragraph(f"DeltaLCA comparison: {a['name']} (A) vs {b['name']} (B)", styles["Heading2"]),
             Paragraph(res.get("sentence", "Not run yet."), styles["BodyText"]), Spacer(1, 4)]
    if export["comparison"].get("stale"):
        story.append(Paragraph("Note: the designs, rules or factors changed after this result; run it again.", small))
    rows = [["", "A", "B"]]
    for label, key in (("file", "source_format"),):
        rows.append([label, a[key], b[key]])
    rows.append(["board", f"{a['board']['area_mm2']:.0f} mm², {a['board']['copper_layers']} layers",
                 f"{b['board']['area_mm2']:.0f} mm², {b['board']['copper_layers']} layers"])
    rows.append(["parts in the inventory", str(sum(1 for c in a["components"] if not c["excluded"])),
                 str(sum(1 for c in b["components"] if not c["excluded"]))])
    rows.append(["footprint estimate", _kg(a["footprint"]["total_kg"]), _kg(b["footprint"]["total_kg"])])
    for cat in ("board", "ics", "passives", "other"):
        fa, fb = a["footprint"]["by_category_kg"][cat], b["footprint"]["by_category_kg"][cat]
        rows.append([f"  {cat}", _kg(fa), _kg(fb)])
    if res:
        rows.append(["coverage", f"{res['coverage_a']:.0%} of A (B > A)", f"{res['coverage_b']:.0%} of B (A > B)"])
    t = Table(rows, colWidths=[45 * mm, 65 * mm, 65 * mm])
    t.setStyle(TableStyle([("FONTSIZE", (0, 0), (-1, -1), 8), ("GRID", (0, 0), (-1, -1), 0.25, colors.grey),
                           ("BACKGROUND", (0, 0), (-1, 0), colors.whitesmoke)]))
    story += [t, Spacer(1, 6), Paragraph("Rules", styles["Heading4"])]
    rules = export["comparison"]["rules"]
    if rules:
        for r in rules:
            a_side = " + ".join(e.get("part") or f"{e.get('quantity', 1)} × {e.get('name')}" for e in r["a"])
            b_side = " + ".join(e.get("part") or f"{e.get('quantity', 1)} × {e.get('name')}" for e in r["b"])
            note = f" — {r['note']}" if r.get("note") else ""
            story.append(Paragraph(f"{r['id']}: {a_side} {r['op']} {b_side}{note}", small))
    else:
        story.append(Paragraph("none", small))
    if res:
        key = "a_over_b" if res["verdict"] != "B>A" else "b_over_a"
        unmatched = res["explanations"].get(key, [])
        story += [Spacer(1, 4), Paragraph(f"Unmatched parts ({len(unmatched)})", styles["Heading4"])]
        for e in unmatched[:MAX_UNMATCHED_ROWS]:
            story.append(Paragraph(f"<b>{e['part']}</b> ({e['name']}, {e['cls']}): {'; '.join(e['why'])[:220]} "
                                   f"→ {'; '.join(e['what_would_settle_it'])[:160]}", small))
        if len(unmatched) > MAX_UNMATCHED_ROWS:
            story.append(Paragraph(f"… and {len(unmatched) - MAX_UNMATCHED_ROWS} more (see the JSON export)", small))
        story.append(Spacer(1, 4))
        story.append(Paragraph(f"{len(res['cancelled'])} identical parts cancelled, {len(res['edges'])} heuristic "
                               f"edges, {len(res['conflicts'])} conflicts removed; solved in {res['seconds']:.3f} s "
                               f"({res['solver']}). Factors {export['factors_version']}.", small))
    buf = io.BytesIO()
    SimpleDocTemplate(buf, pagesize=A4, title="DeltaLCA comparison", author="ecofab DeltaLCA",
                      leftMargin=15 * mm, rightMargin=15 * mm, topMargin=12 * mm, bottomMargin=12 * mm).build(story)
    return buf.getvalue()
