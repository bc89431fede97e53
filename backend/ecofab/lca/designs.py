"""Reading a design file of any supported kind: EAGLE ``.brd``, KiCad ``.kicad_pcb``, or a BOM CSV.

BOM CSV (for designs without layout files): a header with ``reference`` (or ``designator``/``refdes``;
several references may share a row, separated by commas or spaces), ``footprint`` (or ``package``),
optional ``value``, ``mpn``, ``manufacturer``, ``quantity``. A BOM has no board outline: the board size and
layer count are given separately (CLI ``--board 68.6x53.3x2``, API form fields).
"""

from __future__ import annotations

import csv
import io
import re

from .classify import CHIP_BODY_MM, classify, normalise_package, passive_size
from .model import Board, Component, Design, DesignFileError
from .parse_eagle import parse_eagle
from .parse_kicad import parse_kicad

__all__ = ["MAX_DESIGN_BYTES", "MAX_PARTS", "parse_bom", "parse_design"]

MAX_DESIGN_BYTES = 25 * 1024 * 1024
#: parts a design may have (a dense server board has about 10 000): a BOM line's quantity is expanded into parts,
#: so a 47-byte BOM with a quantity of 10⁸ once grew a web worker to 5.6 GB
MAX_PARTS = 20_000
_REF = ("reference", "references", "designator", "designators", "refdes", "ref")
_FOOT = ("footprint", "package", "case", "pcb footprint")
_QTY = ("quantity", "qty", "count")


def _col(header: list[str], names: tuple[str, ...]) -> int | None:
    for k, h in enumerate(header):
        if h.strip().lower() in names:
            return k
    return None


def parse_bom(data: bytes, filename: str = "bom.csv", board: Board | None = None) -> Design:
    """A bill of materials as a design.

    Parameters
    ----------
    data : bytes
        The CSV file.
    filename : str
        Its name, for messages.
    board : Board or None
        The board (its size and layers); unknown unless given.

    Returns
    -------
    Design

    Raises
    ------
    DesignFileError
        What is wrong with the file, and where.
    """
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise DesignFileError(f"{filename}: not UTF-8 text; save the BOM as CSV (UTF-8)", file=filename) from None
    reader = csv.reader(io.StringIO(text))
    try:
        rows = list(reader)
    except csv.Error as exc:  # a stray carriage return, an unclosed quote
        raise DesignFileError(f"{filename}, line {reader.line_num}: not CSV the way it is written ({exc}); save the "
                              "BOM again as CSV", file=filename, line=reader.line_num) from None
    if not rows:
        raise DesignFileError(f"{filename}: the file is empty", file=filename)
    header = rows[0]
    ref_col, foot_col = _col(header, _REF), _col(header, _FOOT)
    if ref_col is None or foot_col is None:
        raise DesignFileError(f"{filename}, line 1: the header needs a 'reference' and a 'footprint' (or 'package') "
                              f"column; it has: {', '.join(h.strip() for h in header)}", file=filename, line=1)
    val_col, mpn_col = _col(header, ("value", "val", "comment")), _col(header, ("mpn", "part number", "mfr pn"))
    man_col, qty_col = _col(header, ("manufacturer", "mfr", "mfg")), _col(header, _QTY)
    comps: list[Component] = []
    for line, row in enumerate(rows[1:], start=2):
        if not any(cell.strip() for cell in row):
            continue
        if len(row) <= max(ref_col, foot_col):
            raise DesignFileError(f"{filename}, line {line}: {len(row)} columns, the header has {len(header)}",
                                  file=filename, line=line)
        refs = [r for r in re.split(r"[,\s;]+", row[ref_col].strip()) if r]

        def cell(col: int | None, row: list[str] = row) -> str:  # a short row leaves its last columns empty
            return row[col].strip() if col is not None and col < len(row) else ""

        qty = 1
        if cell(qty_col):
            try:
                q = float(cell(qty_col))
            except ValueError:
                raise DesignFileError(f"{filename}, line {line}: quantity {cell(qty_col)!r} is not a number",
                                      file=filename, line=line) from None
            if not (q >= 1 and q.is_integer() and q <= MAX_PARTS):
                raise DesignFileError(f"{filename}, line {line}: quantity {cell(qty_col)!r} must be a whole "
                                      f"number from 1 to {MAX_PARTS} (the most parts a design may have)",
                                      file=filename, line=line)
            qty = int(q)
        if len(comps) + max(qty, len(refs)) > MAX_PARTS:
            raise DesignFileError(f"{filename}, line {line}: more than {MAX_PARTS} parts; a design may have at most "
                                  f"{MAX_PARTS}", file=filename, line=line)
        if len(refs) == 1 and qty > 1:
            refs = [f"{refs[0]}.{k + 1}" for k in range(qty)]
        if not refs:
            raise DesignFileError(f"{filename}, line {line}: no reference designator", file=filename, line=line)
        for ref in refs:
            pkg = row[foot_col].strip().split(":")[-1]
            c = Component(ref=ref, value=cell(val_col), package=pkg, mpn=cell(mpn_col), manufacturer=cell(man_col))
            size = passive_size(pkg)
            if size in CHIP_BODY_MM:
                c.body_mm = CHIP_BODY_MM[size]
                c.sources["body_mm"] = f"standard {size} chip size"
            c.cls, c.excluded = classify(c, layout=False)
            c.package_norm = normalise_package(pkg, 0, c.body_mm)
            comps.append(c)
    if not comps:
        raise DesignFileError(f"{filename}: the BOM has a header but no parts", file=filename)
    design = Design(name=re.sub(r"\.csv$", "", filename, flags=re.I), source_format="bom",
                    board=board or Board(notes=["a BOM has no board outline: give the board size"]), components=comps)
    if board is None:
        design.warnings.append("no board outline in a BOM: the Board part has no area until you give one")
    return design


def parse_design(data: bytes, filename: str, board: Board | None = None) -> Design:
    """A design file of any supported kind, by its name: ``.brd``, ``.kicad_pcb`` or ``.csv``.

    Parameters
    ----------
    data : bytes
        The file.
    filename : str
        Its name (the extension picks the reader).
    board : Board or None
        A BOM's board (its size and layers).

    Returns
    -------
    Design
        Board outline and areas in mm, mm².

    Raises
    ------
    DesignFileError
        An unknown kind of file, or what is wrong with it.
    """
    if len(data) > MAX_DESIGN_BYTES:
        raise DesignFileError(f"{filename}: {len(data) / 1e6:.1f} MB is larger than the {MAX_DESIGN_BYTES // 2**20} MB "
                              "a design file may be", file=filename)
    if not data.strip():
        raise DesignFileError(f"{filename}: the file is empty", file=filename)
    lower = filename.lower()
    if lower.endswith((".brd", ".kicad_pcb")):
        design = parse_eagle(data, filename) if lower.endswith(".brd") else parse_kicad(data, filename)
        if len(design.components) > MAX_PARTS:
            raise DesignFileError(f"{filename}: {len(design.components)} parts; a design may have at most "
                                  f"{MAX_PARTS}", file=filename)
        return design
    if lower.endswith(".csv"):
        return parse_bom(data, filename, board)
    raise DesignFileError(f"{filename}: unknown kind of design file; upload an EAGLE .brd, a KiCad .kicad_pcb or a "
                          "BOM .csv", file=filename)
