"""``ecofab lca …``: the inventory of a design file, and the comparison of two."""

from __future__ import annotations

import argparse
import functools
import hashlib
import json
import os
import sys
import time
from pathlib import Path
from typing import Any

from ..console import native_stdout_silenced

__all__ = ["register"]

#: the largest --rules / --factors file read (a rules file of thousands of rules is a few hundred kB)
MAX_JSON_BYTES = 5_000_000


def _board(text: str | None) -> Any:
    if not text:
        return None
    from .model import Board

    try:
        w, h, layers = (text.lower().split("x") + ["2"])[:3]
        w_mm, h_mm, n = float(w), float(h), int(layers)
    except ValueError:
        raise SystemExit(f"ecofab lca: --board {text!r}: give WIDTHxHEIGHT[xLAYERS] in mm, e.g. 68.6x53.3x2") from None
    return Board(width_mm=w_mm, height_mm=h_mm, area_mm2=w_mm * h_mm, copper_layers=n)


def _tolerance(text: str | None) -> float:
    """The --tolerance value, or the core's default; a bad one is one line (exit 2)."""
    from .heuristics import MAX_TOLERANCE, TOLERANCE

    if text is None:
        return TOLERANCE
    try:
        value = float(text)
    except ValueError:
        raise SystemExit(f"ecofab lca: --tolerance {text}: give a number between 0 and {MAX_TOLERANCE:g}, e.g. "
                         f"{TOLERANCE:g}") from None
    if not 0 <= value <= MAX_TOLERANCE:
        raise SystemExit(f"ecofab lca: --tolerance {text}: give a number between 0 and {MAX_TOLERANCE:g} (a share: "
                         f"{TOLERANCE:g} is {TOLERANCE:.0%})")
    return value


def _json_file(path: str, option: str) -> Any:
    """A JSON file given to ``option``; each way it can fail is one line naming the file (exit 2)."""
    p = Path(path)
    if not p.is_file():
        raise SystemExit(f"ecofab lca: {option} {path}: no such file")
    if p.stat().st_size > MAX_JSON_BYTES:
        raise SystemExit(f"ecofab lca: {option} {path}: larger than {MAX_JSON_BYTES // 1_000_000} MB; is it the "
                         "right file?")
    try:
        return json.loads(p.read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        raise SystemExit(f"ecofab lca: {option} {path}: not UTF-8 text; save it as JSON") from None
    except json.JSONDecodeError as exc:
        raise SystemExit(f"ecofab lca: {option} {path}: not JSON: {exc.msg} at line {exc.lineno}, column "
                         f"{exc.colno}") from None


#: parsed designs kept in the data directory's cache (newest first); each is a few hundred kB of JSON at most
DESIGN_CACHE_ENTRIES = 200
_PARSER_MODULES = ("designs", "parse_kicad", "parse_eagle", "sexp", "classify", "model", "outline")


@functools.cache
def _parser_stamp() -> str:
    """A digest of the parsers' own source: a cached design is used only by the code that made it."""
    here = Path(__file__).parent
    h = hashlib.sha256()
    for name in _PARSER_MODULES:
        h.update((here / f"{name}.py").read_bytes())
    return h.hexdigest()[:16]


def _parse_cached(data: bytes, name: str, board: Any) -> Any:
    """``parse_design`` with the result kept by content hash under the data directory (``cache/lca-designs``):
    comparing a board again skips the parse (0.1–0.2 s for a KiCad board, most of a whole compare). The cache
    is only a speed-up: an unreadable or unwritable one is ignored."""
    from ..config import load_settings
    from .designs import parse_design
    from .model import Design

    key = hashlib.sha256(b"\0".join([data, name.encode(), repr(board).encode(), _parser_stamp().encode()]))
    folder = load_settings().data_dir / "cache" / "lca-designs"
    path = folder / f"{key.hexdigest()}.json"
    try:
        return Design.from_dict(json.loads(path.read_text()))
    except (OSError, ValueError, KeyError, TypeError):
        pass
    design = parse_design(data, name, board)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(json.dumps(design.to_dict()))
        tmp.replace(path)  # atomic: a concurrent reader sees the whole file or none
        entries = sorted(folder.glob("*.json"), key=lambda q: q.stat().st_mtime, reverse=True)
        for old in entries[DESIGN_CACHE_ENTRIES:]:
            old.unlink(missing_ok=True)
    except OSError:
        pass
    return design


def _load(path: str, board: str | None, overrides: str | None):  # noqa: ANN202
    from .factors import FactorError, load_factors
    from .inventory import enrich
    from .model import DesignFileError

    p = Path(path)
    if not p.is_file():
        raise SystemExit(f"ecofab lca: {path}: no such file")
    data = _json_file(overrides, "--factors") if overrides else None
    if data is not None and not isinstance(data, dict):
        raise SystemExit(f"ecofab lca: --factors {overrides}: give an object "
                         '{"factors": {"path.to.factor": value}, "known_ics": [...]}')
    try:
        fdb = load_factors(data)
    except FactorError as exc:
        raise SystemExit(f"ecofab lca: --factors {overrides}: {exc}") from None
    try:
        design = _parse_cached(p.read_bytes(), p.name, _board(board))
    except DesignFileError as exc:
        raise SystemExit(f"ecofab lca: {exc}") from None
    return enrich(design, fdb), fdb


def inventory_json(design, fdb) -> dict[str, Any]:  # noqa: ANN001
    from .inventory import footprint_estimate, partial_lci
    from .views import lci_part_doc

    b = design.board
    return {"name": design.name, "format": design.source_format,
            "board": {"width_mm": round(b.width_mm, 3), "height_mm": round(b.height_mm, 3),
                      "area_mm2": round(b.area_mm2, 3), "copper_layers": b.copper_layers,
                      "thickness_mm": b.thickness_mm},
            "components": [c.to_dict() for c in design.components], "counts_by_class": design.counts_by_class(),
            "lci": [lci_part_doc(p) for p in partial_lci(design, fdb).parts],
            "footprint": footprint_estimate(design, fdb), "warnings": design.warnings}


def cmd_inventory(args: argparse.Namespace) -> int:
    started = time.perf_counter()
    design, fdb = _load(args.board_file, args.board, args.factors)
    out = inventory_json(design, fdb)
    out["seconds"] = round(time.perf_counter() - started, 3)
    if args.json:
        json.dump(out, sys.stdout, indent=2)
        print()
        return 0
    b = out["board"]
    print(f"{design.name} ({design.source_format}): board {b['width_mm']:.2f} × {b['height_mm']:.2f} mm, "
          f"{b['area_mm2']:.0f} mm², {b['copper_layers']} copper layers")
    print("counts: " + ", ".join(f"{k} {v}" for k, v in out["counts_by_class"].items() if v))
    print(f"{'ref':<10} {'class':<18} {'package':<16} {'value / MPN':<28} attributes")
    for c in design.components:
        if c.excluded:
            continue
        attrs = ", ".join(f"{k}={v}{'*' if k in c.inferred else ''}" for k, v in c.attrs.items())
        print(f"{c.ref:<10} {c.cls:<18} {c.package_norm or c.package[:16]:<16} {(c.mpn or c.value)[:28]:<28} {attrs}")
    f = out["footprint"]
    lo, mid, hi = f["total_kg"]
    print(f"footprint estimate: {mid:.3f} kg CO2e ({lo:.3f}–{hi:.3f}); * = inferred")
    return 0


def cmd_compare(args: argparse.Namespace) -> int:
    from .compare import RuleError, compare
    from .inventory import partial_lci

    started = time.perf_counter()
    a, fdb = _load(args.a, args.board_a, args.factors)
    b, _ = _load(args.b, args.board_b, args.factors)
    parsed = time.perf_counter()
    tolerance = _tolerance(args.tolerance)
    rules = _json_file(args.rules, "--rules") if args.rules else []
    if not isinstance(rules, list):
        raise SystemExit(f"ecofab lca: --rules {args.rules}: give a list of rules "
                         '[{"a": [...], "b": [...], "op": ">="}]')
    try:
        with native_stdout_silenced():
            result = compare(partial_lci(a, fdb), partial_lci(b, fdb), rules, claim=args.claim, solver=args.solver,
                             tolerance=tolerance, db=fdb)
    except RuleError as exc:
        raise SystemExit(f"ecofab lca: {args.rules}: {exc}") from None
    out = result.to_dict()
    done = time.perf_counter()
    # reading both designs (parse, or the cache) and the comparison itself (heuristics and the two programs)
    out["seconds"] = {"parse": round(parsed - started, 3), "solve": round(done - parsed, 3),
                      "total": round(done - started, 3)}
    if args.json:
        json.dump(out, sys.stdout, indent=2)
        print()
        return 0
    print(f"A = {a.name}, B = {b.name}")
    print(out["sentence"])
    def share(value: float | None) -> str:
        return "not asked" if value is None else f"{value:.0%}"

    print(f"coverage of B (A > B): {share(out['coverage_b'])}; of A (B > A): {share(out['coverage_a'])}; "
          f"{out['seconds']['total']:.3f} s (reading {out['seconds']['parse']:.3f} s) with {out['solver']}")
    print(f"cancelled as identical: {len(out['cancelled'])}; heuristic edges: {len(out['edges'])}; "
          f"conflicts removed: {len(out['conflicts'])}; tolerance {out['tolerance']:g}")
    for side in ("a", "b"):
        print(out["counts"][side]["sentence"])
    for r in out["rules"]:
        print(f"rule {r['id']}: {r['status']}" + (f" — {r['reason']}" if r["reason"] else ""))
    for key, title in (("a_over_b", "A > B"), ("b_over_a", "B > A")):
        d = out[key]
        if d:
            print(f"{title}: unmatched {', '.join(d['unmatched_y']) or 'none'}")
            for e in out["explanations"][key]:
                print(f"  {e['part']} ({e['name']}): {'; '.join(e['why'])} → {'; '.join(e['what_would_settle_it'])}")
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("lca", help="DeltaLCA: inventories and comparisons of PCB designs")
    s = p.add_subparsers(dest="lca_command", required=True)
    inv = s.add_parser("inventory", help="parse a design file and print its inventory")
    inv.add_argument("board_file", metavar="BOARD", help=".brd, .kicad_pcb or BOM .csv")
    inv.add_argument("--board", help="for a BOM: the board as WIDTHxHEIGHT[xLAYERS] in mm")
    inv.add_argument("--factors", help="a JSON file of factor overrides")
    inv.add_argument("--json", action="store_true")
    inv.set_defaults(func=cmd_inventory)
    cmp_ = s.add_parser("compare", help="which of two designs has the larger carbon footprint")
    cmp_.add_argument("a", metavar="A")
    cmp_.add_argument("b", metavar="B")
    cmp_.add_argument("--rules", help="a JSON file: a list of rules {a: [...], b: [...], op: '>=|<=|='}")
    cmp_.add_argument("--claim", default="both", choices=["A>B", "B>A", "both"])
    cmp_.add_argument("--solver", default="auto", choices=["auto", "highs", "cbc"])
    from .heuristics import MAX_TOLERANCE, TOLERANCE  # (plain data: no solver is imported)

    cmp_.add_argument("--tolerance", default=None,
                      help="relative size difference below which two parts count as the same size "
                           f"(default {TOLERANCE:g}, at most {MAX_TOLERANCE:g})")
    cmp_.add_argument("--board-a", help="for a BOM A: WIDTHxHEIGHT[xLAYERS]")
    cmp_.add_argument("--board-b", help="for a BOM B: WIDTHxHEIGHT[xLAYERS]")
    cmp_.add_argument("--factors", help="a JSON file of factor overrides")
    cmp_.add_argument("--json", action="store_true")
    cmp_.set_defaults(func=cmd_compare)
