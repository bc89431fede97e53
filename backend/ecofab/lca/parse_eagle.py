"""EAGLE ``.brd`` (XML) → :class:`~ecofab.lca.model.Design`.

XML is parsed with defusedxml (entity expansion and external references refused, so an XML bomb is a
clear error). What is read: elements with their package from the board's embedded libraries (pads,
body size from the documentation / placement layers), value, MPN and manufacturer attributes, mirror
(bottom side); the outline from the Dimension layer (20) including arcs; copper layers from the
design rules' ``layerSetup`` (EAGLE lists all 16 copper layers even on a 2-layer board).
"""

from __future__ import annotations

import re
from xml.etree.ElementTree import Element

import defusedxml.ElementTree as SafeET
from defusedxml import DefusedXmlException

from .classify import CHIP_BODY_MM, classify, header_body, normalise_package, passive_size
from .model import Board, Component, Design, DesignFileError
from .outline import arc_with_angle, chain_loops, circle, loops_area

__all__ = ["parse_eagle"]

DIMENSION_LAYER = "20"
BODY_LAYERS = ("51", "52", "21", "22")  # tDocu, bDocu, tPlace, bPlace, in order of preference
MPN_KEYS = ("MPN", "MANUFACTURER-PN", "MANUFACTURER_PART_NUMBER", "MANUFACTURER_PN", "MFR_PN", "MF_PN", "PN",
            "PART_NUMBER", "PROD_ID", "MPN1")
MANUFACTURER_KEYS = ("MANUFACTURER", "MF", "MFR", "MANUFACTURER_NAME", "VENDOR")


def _f(el: Element, key: str, default: float = 0.0) -> float:
    try:
        return float(el.get(key, default))
    except (TypeError, ValueError):
        return default


def _bbox(xs: list[float], ys: list[float]) -> tuple[float, float] | None:
    if len(xs) < 2 or max(xs) - min(xs) <= 0.1 or max(ys) - min(ys) <= 0.1:
        return None
    return (round(max(xs) - min(xs), 3), round(max(ys) - min(ys), 3))


def _package_geometry(pkg: Element) -> tuple[int, tuple[float, float] | None]:
    """(pad count, body width × height in mm) of a library package.

    The body is the larger of the drawing on the documentation / placement layers and the pads' extent:
    some libraries draw only a marker on tDocu, and the pads alone miss a connector's overhang.
    """
    pads = len(pkg.findall("smd")) + len(pkg.findall("pad"))
    drawn = None
    for layer in BODY_LAYERS:
        xs, ys = [], []
        for w in pkg.findall(f"wire[@layer='{layer}']"):
            xs += [_f(w, "x1"), _f(w, "x2")]
            ys += [_f(w, "y1"), _f(w, "y2")]
        for r in pkg.findall(f"rectangle[@layer='{layer}']"):
            xs += [_f(r, "x1"), _f(r, "x2")]
            ys += [_f(r, "y1"), _f(r, "y2")]
        for c in pkg.findall(f"circle[@layer='{layer}']"):
            rad = _f(c, "radius")
            xs += [_f(c, "x") - rad, _f(c, "x") + rad]
            ys += [_f(c, "y") - rad, _f(c, "y") + rad]
        drawn = _bbox(xs, ys)
        if drawn:
            break
    xs, ys = [], []
    for s in pkg.findall("smd"):
        dx, dy = _f(s, "dx") / 2, _f(s, "dy") / 2
        xs += [_f(s, "x") - dx, _f(s, "x") + dx]
        ys += [_f(s, "y") - dy, _f(s, "y") + dy]
    for p in pkg.findall("pad"):
        d = _f(p, "diameter", _f(p, "drill") * 1.6) / 2
        xs += [_f(p, "x") - d, _f(p, "x") + d]
        ys += [_f(p, "y") - d, _f(p, "y") + d]
    padded = _bbox(xs, ys)
    options = [b for b in (drawn, padded) if b]
    return pads, max(options, key=lambda b: b[0] * b[1]) if options else None


def _copper_layers(root: Element, notes: list[str]) -> int:
    for param in root.iter("param"):
        if param.get("name") == "layerSetup":
            setup = param.get("value", "")
            layers = {int(n) for n in re.findall(r"\d+", setup) if 1 <= int(n) <= 16}
            if layers:
                return len(layers)
    notes.append("no layerSetup in the design rules: counted the copper layers that carry wires")
    used = {w.get("layer") for w in root.iter("wire")} | {p.get("layer") for p in root.iter("polygon")}
    return max(1, sum(1 for n in range(1, 17) if str(n) in used))


def _outline(plain: Element | None, notes: list[str]) -> tuple[list[list[tuple[float, float]]], float]:
    if plain is None:
        return [], 0.0
    segments: list[list[tuple[float, float]]] = []
    for w in plain.findall(f"wire[@layer='{DIMENSION_LAYER}']"):
        p1, p2 = (_f(w, "x1"), _f(w, "y1")), (_f(w, "x2"), _f(w, "y2"))
        curve = _f(w, "curve")
        segments.append(arc_with_angle(p1, p2, curve) if curve else [p1, p2])
    for c in plain.findall(f"circle[@layer='{DIMENSION_LAYER}']"):
        segments.append(circle((_f(c, "x"), _f(c, "y")), _f(c, "radius")))
    for r in plain.findall(f"rectangle[@layer='{DIMENSION_LAYER}']"):
        x1, y1, x2, y2 = _f(r, "x1"), _f(r, "y1"), _f(r, "x2"), _f(r, "y2")
        segments.append([(x1, y1), (x2, y1), (x2, y2), (x1, y2), (x1, y1)])
    for poly in plain.findall(f"polygon[@layer='{DIMENSION_LAYER}']"):
        pts = [(_f(v, "x"), _f(v, "y")) for v in poly.findall("vertex")]
        if len(pts) >= 3:
            segments.append(pts + [pts[0]])
    loops, open_count = chain_loops(segments)
    if open_count:
        notes.append(f"{open_count} outline segment chain(s) on the Dimension layer do not close; left out of the area")
    return loops, loops_area(loops)


def parse_eagle(data: bytes, filename: str = "board.brd") -> Design:
    """Parse an EAGLE board file (version 6 or later, XML).

    Parameters
    ----------
    data : bytes
        The ``.brd`` file.
    filename : str
        Its name, for messages and the design's name.

    Returns
    -------
    Design
        The board's outline (mm), area (mm²) and copper layers, and every placed element as a component.

    Raises
    ------
    DesignFileError
        Not an EAGLE XML board, or what is wrong with it.
    """
    if not data.lstrip().startswith(b"<"):
        raise DesignFileError(f"{filename}: not an EAGLE XML board (EAGLE 6 or later saves XML; binary files from "
                              "EAGLE 5 must be opened and saved again in a newer EAGLE)", file=filename)
    try:
        root = SafeET.fromstring(data, forbid_dtd=False, forbid_entities=True, forbid_external=True)
    except DefusedXmlException as exc:
        raise DesignFileError(f"{filename}: refused unsafe XML ({type(exc).__name__}); a board file has no entity "
                              "declarations", file=filename) from None
    except SafeET.ParseError as exc:
        line = exc.position[0] if getattr(exc, "position", None) else None
        raise DesignFileError(f"{filename}: the XML is broken at line {line}: {exc}. Is the file complete "
                              "(not truncated)?", file=filename, line=line) from None
    if root.tag != "eagle":
        raise DesignFileError(f"{filename}: an XML file, but not an EAGLE board (root element <{root.tag}>)",
                              file=filename)
    board_el = root.find("drawing/board")
    if board_el is None:
        raise DesignFileError(f"{filename}: an EAGLE file without a board (a schematic or library?); upload the "
                              ".brd file", file=filename)
    notes: list[str] = []
    packages: dict[tuple[str, str], Element] = {}
    for lib in board_el.findall("libraries/library"):
        for pkg in lib.findall("packages/package"):
            packages[(lib.get("name", ""), pkg.get("name", ""))] = pkg
            if lib.get("urn"):
                packages[(lib.get("urn", ""), pkg.get("name", ""))] = pkg
    loops, area = _outline(board_el.find("plain"), notes)
    xs = [x for loop in loops for x, _ in loop]
    ys = [y for loop in loops for _, y in loop]
    if not loops:
        notes.append("no closed outline on the Dimension layer (20): the board area is unknown")
    board = Board(width_mm=(max(xs) - min(xs)) if xs else 0.0, height_mm=(max(ys) - min(ys)) if ys else 0.0,
                  area_mm2=area, copper_layers=_copper_layers(board_el, notes), outline=loops, notes=notes)
    components = []
    for el in board_el.findall("elements/element"):
        lib_name, pkg_name = el.get("library", ""), el.get("package", "")
        pkg = packages.get((el.get("library_urn", ""), pkg_name)) or packages.get((lib_name, pkg_name))
        pads, body = _package_geometry(pkg) if pkg is not None else (0, None)
        attrs = {a.get("name", "").upper(): a.get("value", "") for a in el.findall("attribute")}
        mpn = next((attrs[k].strip() for k in MPN_KEYS if attrs.get(k, "").strip()), "")
        manufacturer = next((attrs[k].strip() for k in MANUFACTURER_KEYS if attrs.get(k, "").strip()), "")
        rot = el.get("rot", "")
        c = Component(ref=el.get("name", ""), value=el.get("value", "").strip(), package=pkg_name, pad_count=pads,
                      body_mm=body, mpn="" if mpn.upper() == "DNP" else mpn,
                      manufacturer="" if manufacturer.upper() == "DNP" else manufacturer,
                      layer="bottom" if rot.startswith("M") else "top", x_mm=_f(el, "x"), y_mm=_f(el, "y"),
                      rotation_deg=float(re.sub(r"[^\d.]", "", rot) or 0))
        if c.body_mm is None and passive_size(pkg_name) in CHIP_BODY_MM:
            c.body_mm = CHIP_BODY_MM[passive_size(pkg_name)]
        c.cls, c.excluded = classify(c, library=lib_name)
        grid_body = header_body(pkg_name) if c.cls == "connector" else None
        if grid_body:
            c.body_mm = grid_body
        c.package_norm = normalise_package(pkg_name, pads, c.body_mm)
        if c.body_mm:
            c.sources["body_mm"] = "pin header grid" if grid_body else "footprint geometry"
        components.append(c)
    if not components:
        notes.append("the board has no elements")
    name = re.sub(r"\.brd$", "", filename, flags=re.I)
    return Design(name=name, source_format="eagle", board=board, components=components,
                  warnings=[n for n in notes if "unknown" in n or "do not close" in n])
