"""KiCad ``.kicad_pcb`` (S-expressions, KiCad 5–8) → :class:`~ecofab.lca.model.Design`.

:mod:`.sexp` reads the S-expressions (format-agnostic: one reader for every KiCad version, where KiCad-specific
object models such as kiutils target one file version and fail on others; it gives what sexpdata gives, ten times
faster).
Read: footprints (``module`` in KiCad 5, ``footprint`` later) with reference and value from ``fp_text`` or
``property``, MPN / manufacturer properties, ``attr`` flags (``dnp``, ``exclude_from_bom``,
``board_only``), pads, body size from the fab (else courtyard) layer; the Edge.Cuts outline with lines,
arcs (KiCad 5's centre + angle and KiCad 6+'s three points), circles, rectangles and polygons, including
outline pieces drawn inside footprints; copper layers from the layer table; the board thickness.
"""

from __future__ import annotations

import math
import re
from typing import Any

from .classify import CHIP_BODY_MM, classify, header_body, normalise_package, passive_size
from .model import Board, Component, Design, DesignFileError
from .outline import arc_from_center, arc_through, chain_loops, circle, loops_area
from .sexp import SexpError, Symbol, read_board

__all__ = ["parse_kicad"]

MPN_KEYS = ("MPN", "MANUFACTURER_PART_NUMBER", "MFR_PN", "MFG_PN", "MPN1", "PN", "PART_NUMBER", "MANUFACTURER PN",
            "MFR. PART #", "MF_PN")
MANUFACTURER_KEYS = ("MANUFACTURER", "MFR", "MF", "MFG", "MANUFACTURER_NAME")


def _head(node: Any) -> str:
    return str(node[0]) if isinstance(node, list) and node and isinstance(node[0], Symbol) else ""


def _kids(node: list, key: str) -> list[list]:
    return [n for n in node[1:] if _head(n) == key]


def _first(node: list, key: str) -> list | None:
    for n in node[1:]:
        if _head(n) == key:
            return n
    return None


def _s(x: Any) -> str:
    return str(x) if not isinstance(x, list) else ""


def _xy(node: list | None) -> tuple[float, float]:
    if node is None or len(node) < 3:
        return (0.0, 0.0)
    return (float(node[1]), float(node[2]))


def _layer(node: list) -> str:
    layer = _first(node, "layer")
    return _s(layer[1]) if layer is not None and len(layer) > 1 else ""


def _shape_points(node: list) -> list[tuple[float, float]] | None:
    """A graphic item (gr_* or fp_*) as a polyline, in its own coordinates."""
    kind = _head(node).split("_", 1)[-1]
    if kind == "line":
        return [_xy(_first(node, "start")), _xy(_first(node, "end"))]
    if kind == "rect":
        (x1, y1), (x2, y2) = _xy(_first(node, "start")), _xy(_first(node, "end"))
        return [(x1, y1), (x2, y1), (x2, y2), (x1, y2), (x1, y1)]
    if kind == "circle":
        c, e = _xy(_first(node, "center")), _xy(_first(node, "end"))
        return circle(c, math.hypot(e[0] - c[0], e[1] - c[1]))
    if kind == "arc":
        mid = _first(node, "mid")
        if mid is not None:
            return arc_through(_xy(_first(node, "start")), _xy(mid), _xy(_first(node, "end")))
        angle = _first(node, "angle")
        return arc_from_center(_xy(_first(node, "start")), _xy(_first(node, "end")),
                               float(angle[1]) if angle is not None else 0.0)
    if kind in ("poly", "polygon"):
        pts = _first(node, "pts")
        if pts is None:
            return None
        p = [_xy(xy) for xy in _kids(pts, "xy")]
        return p + p[:1] if len(p) >= 3 else None
    return None


def _transform(points: list[tuple[float, float]], at: tuple[float, float, float]) -> list[tuple[float, float]]:
    # KiCad's y axis points down and footprint angles turn counter-clockwise on screen
    x0, y0, deg = at
    t = math.radians(deg)
    c, s = math.cos(t), math.sin(t)
    return [(x0 + x * c + y * s, y0 - x * s + y * c) for x, y in points]


def _props(fp: list) -> dict[str, str]:
    out: dict[str, str] = {}
    for p in _kids(fp, "property"):
        if len(p) >= 3:
            out[_s(p[1]).upper()] = _s(p[2])
    for t in _kids(fp, "fp_text"):
        if len(t) >= 3 and _s(t[1]) in ("reference", "value"):
            out.setdefault(_s(t[1]).upper(), _s(t[2]))
    return out


def _body(fp: list, pads: list[list]) -> tuple[float, float] | None:
    for layers in (("F.Fab", "B.Fab"), ("F.CrtYd", "B.CrtYd")):
        pts = [p for g in fp[1:] if _head(g).startswith("fp_") and _layer(g) in layers
               for p in (_shape_points(g) or [])]
        if len(pts) >= 2:
            xs, ys = [p[0] for p in pts], [p[1] for p in pts]
            if max(xs) - min(xs) > 0.1 and max(ys) - min(ys) > 0.1:
                return (round(max(xs) - min(xs), 3), round(max(ys) - min(ys), 3))
    xs, ys = [], []
    for pad in pads:
        (px, py), size = _xy(_first(pad, "at")), _first(pad, "size")
        w, h = (float(size[1]) / 2, float(size[2]) / 2) if size is not None and len(size) >= 3 else (0.0, 0.0)
        xs += [px - w, px + w]
        ys += [py - h, py + h]
    if len(xs) >= 2 and max(xs) - min(xs) > 0.1:
        return (round(max(xs) - min(xs), 3), round(max(ys) - min(ys), 3))
    return None


#: top-level items of a board the inventory does not read: copper tracks, vias, zones, nets, texts and drawings
#: other than the outline (tracks and zones are most of a board's text)
_NOT_READ = frozenset({"segment", "via", "arc", "zone", "net", "net_class", "group", "gr_text", "gr_text_box",
                       "dimension", "target", "image", "embedded_fonts", "embedded_files", "generated", "title_block",
                       "setup", "property"})


def parse_kicad(data: bytes, filename: str = "board.kicad_pcb") -> Design:
    """Parse a KiCad board file (KiCad 5 to 8).

    Parameters
    ----------
    data : bytes
        The ``.kicad_pcb`` file.
    filename : str
        Its name, for messages and the design's name.

    Returns
    -------
    Design
        The board's outline (mm), area (mm²) and copper layers, and every footprint as a component.

    Raises
    ------
    DesignFileError
        Not a KiCad board, or what is wrong with it.
    """
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        raise DesignFileError(f"{filename}: not a text file; a .kicad_pcb is UTF-8 S-expressions",
                              file=filename) from None
    if not text.lstrip().startswith("(kicad_pcb"):
        raise DesignFileError(f"{filename}: does not start with (kicad_pcb …); is it a KiCad board (not a "
                              "schematic, footprint or project file)?", file=filename)
    try:
        root = read_board(text, _NOT_READ)
    except SexpError as exc:
        raise DesignFileError(f"{filename}: the S-expressions are broken ({exc}). Is the file complete (not "
                              "truncated)?", file=filename) from None
    if _head(root) != "kicad_pcb":
        raise DesignFileError(f"{filename}: not a KiCad board", file=filename)
    notes: list[str] = []
    version = _first(root, "version")
    layers_node = _first(root, "layers")
    copper = 0
    if layers_node is not None:
        copper = sum(1 for entry in layers_node[1:] if isinstance(entry, list) and len(entry) > 1
                     and _s(entry[1]).endswith(".Cu"))
    if not copper:
        notes.append("no copper layers in the layer table; assumed 2")
        copper = 2
    thickness = None
    general = _first(root, "general")
    if general is not None and _first(general, "thickness") is not None:
        thickness = float(_first(general, "thickness")[1])  # type: ignore[index]
    segments = [pts for g in root[1:] if _head(g).startswith("gr_") and _layer(g) == "Edge.Cuts"
                for pts in [_shape_points(g)] if pts]
    components = []
    for fp in root[1:]:
        if _head(fp) not in ("footprint", "module"):
            continue
        lib_name = _s(fp[1]) if len(fp) > 1 else ""
        at_node = _first(fp, "at")
        at = (*_xy(at_node), float(at_node[3]) if at_node is not None and len(at_node) > 3 else 0.0)
        for g in fp[1:]:
            if _head(g).startswith("fp_") and _layer(g) == "Edge.Cuts":
                pts = _shape_points(g)
                if pts:
                    segments.append(_transform(pts, at))
        props = _props(fp)
        pads = [p for p in _kids(fp, "pad") if len(p) > 2 and _s(p[2]) != "np_thru_hole"]
        attr = _first(fp, "attr")
        flags = {_s(a) for a in attr[1:]} if attr is not None else set()
        if "DNP" in props or _first(fp, "dnp") is not None:
            flags.add("dnp")
        package = lib_name.split(":", 1)[-1]
        mpn = next((props[k].strip() for k in MPN_KEYS if props.get(k, "").strip() not in ("", "~")), "")
        manufacturer = next((props[k].strip() for k in MANUFACTURER_KEYS if props.get(k, "").strip() not in ("", "~")),
                            "")
        c = Component(ref=props.get("REFERENCE", "?"), value=props.get("VALUE", "").strip(), package=package,
                      pad_count=len({_s(p[1]) for p in pads if _s(p[1])}) or len(pads), body_mm=_body(fp, pads),
                      mpn=mpn, manufacturer=manufacturer, layer="bottom" if _layer(fp) == "B.Cu" else "top",
                      x_mm=at[0], y_mm=-at[1], rotation_deg=at[2])
        if c.body_mm is None and passive_size(package) in CHIP_BODY_MM:
            c.body_mm = CHIP_BODY_MM[passive_size(package)]
        c.cls, c.excluded = classify(c, library=lib_name)
        grid_body = header_body(package) if c.cls == "connector" else None
        if grid_body:
            c.body_mm = grid_body
        if not c.excluded and "dnp" in flags:
            c.excluded = "marked DNP (do not populate)"
        elif not c.excluded and "board_only" in flags:
            c.excluded = "board only (not a part to buy)"
        elif not c.excluded and "exclude_from_bom" in flags and c.cls not in ("ic",):
            c.excluded = "excluded from the BOM in the design"
        c.package_norm = normalise_package(package, c.pad_count, c.body_mm)
        if c.body_mm:
            c.sources["body_mm"] = "pin header grid" if grid_body else "footprint geometry"
        components.append(c)
    loops, open_count = chain_loops(segments)
    if open_count:
        notes.append(f"{open_count} Edge.Cuts segment chain(s) do not close; left out of the area")
    if not loops:
        notes.append("no closed outline on Edge.Cuts: the board area is unknown")
    xs = [x for loop in loops for x, _ in loop]
    ys = [y for loop in loops for _, y in loop]
    board = Board(width_mm=(max(xs) - min(xs)) if xs else 0.0, height_mm=(max(ys) - min(ys)) if ys else 0.0,
                  area_mm2=loops_area(loops), copper_layers=copper, thickness_mm=thickness,
                  outline=[[(x, -y) for x, y in loop] for loop in loops], notes=notes)
    if version is not None:
        board.notes.append(f"KiCad file format {_s(version[1])}")
    name = re.sub(r"\.kicad_pcb$", "", filename, flags=re.I)
    return Design(name=name, source_format="kicad", board=board, components=components,
                  warnings=[n for n in notes if "unknown" in n or "do not close" in n])
