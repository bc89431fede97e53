"""Component classes and normalised package names, from the reference, value, footprint and pads.

The published parser took the first letter of the reference designator and concatenated every digit of
the package name (seed ch. 3; ../shared/reference/deltalca.md §1): test points became transistors, logos
inductors, and "0402-1005X55N" the size "04021005". Here the order is: what is not a part at all
(mechanical, do-not-populate) → footprint and value evidence → the reference prefix.
"""

from __future__ import annotations

import re

from .model import Component

__all__ = ["classify", "header_body", "header_grid", "normalise_package", "passive_size"]

# imperial chip codes and the metric (mm) codes IPC names use for them
_IMPERIAL = ("01005", "0201", "0402", "0603", "0805", "1206", "1210", "1812", "2010", "2512")
_METRIC_TO_IMPERIAL = {"0402": "01005", "0603": "0201", "1005": "0402", "1608": "0603", "2012": "0805",
                       "2013": "0805", "3216": "1206", "3225": "1210", "4532": "1812", "5025": "2010",
                       "6332": "2512"}
#: body size (mm) of each chip code, for parts whose footprint geometry is missing
CHIP_BODY_MM = {"01005": (0.4, 0.2), "0201": (0.6, 0.3), "0402": (1.0, 0.5), "0603": (1.6, 0.8),
                "0805": (2.0, 1.25), "1206": (3.2, 1.6), "1210": (3.2, 2.5), "1812": (4.5, 3.2),
                "2010": (5.0, 2.5), "2512": (6.3, 3.2)}

_MECHANICAL_REF = re.compile(r"^(TP|FD|FID|FIDUCIAL|FRAME|LOGO|MH|HOLE|MTG|MOUNT|REF\*\*|GRAPH)\d*$", re.I)
_MECHANICAL_PKG = re.compile(r"(FIDUCIAL|JUMPER|^SJ(_|$|\d)|SOLDER_?JUMPER|\bFD-|TEST[-_ ]?POINT|\bTP[-_]|^TP\d|"
                             r"MOUNTING|MOUNTHOLE|\bMH_|(^|[-_])HOLE($|[-_\d])|"
                             r"LOGO|FRAME|^BLANK$|CREATIVE_COMMONS|ORDERING|OSHW|SFE_|QWIIC_\dMM|PAD\.\d)", re.I)


#: castellated edges and bare solder pads are copper of the board (the board's own footprint), not components
_BOARD_PADS = re.compile(r"CASTELLATED|SOLDER[-_ ]?PADS", re.I)
#: "NA(10k)", "N/A", "NA": a value some designers give a footprint left empty
_NOT_ASSEMBLED = re.compile(r"^(NA|N/A)(\(|\s|$)", re.I)
#: a varistor (a ceramic chip that clamps surges, the job of a TVS diode); Bourns ChipGuard MLC parts are one
_VARISTOR = re.compile(r"VARISTOR|\bMOV\b|\bCG\d{4}MLC|^(RV|VR|VDR)\d", re.I)


#: a pin header or socket: KiCad's "PinSocket_1x08_P2.54mm", Eagle's "1X18", "2X03", "1X04_2MM"
_HEADER_KICAD = re.compile(r"PIN_?(?:HEADER|SOCKET)[-_](\d{1,2})X(\d{1,2})[-_]P(\d+(?:\.\d+)?)MM", re.I)
_HEADER_EAGLE = re.compile(r"^([12])X(\d{1,2})(?:[-_]?(\d+(?:\.\d+)?)MM)?(?:[-_].*|_)?$", re.I)


def header_grid(package: str) -> tuple[int, int, float] | None:
    """The grid of a pin header or socket footprint.

    Eagle's pin-head library names a 0.1-inch (2.54 mm) header "1X18" or "2X03" and other pitches with a suffix
    ("1X04_2MM"); KiCad's names carry both ("PinHeader_2x03_P2.54mm"). Such a header is a strip of identical pin
    positions, so its size — and, being cut from one strip, its material — grows with its pins.

    Parameters
    ----------
    package : str
        The footprint's name.

    Returns
    -------
    (int, int, float) or None
        (rows, pins per row, pitch in mm); None for anything else.
    """
    m = _HEADER_KICAD.search(package)
    if m:
        a, b, pitch = int(m.group(1)), int(m.group(2)), float(m.group(3))
        return (min(a, b), max(a, b), pitch) if a and b else None
    m = _HEADER_EAGLE.match(package.strip())
    if m:
        rows, pins = int(m.group(1)), int(m.group(2))
        return (rows, pins, float(m.group(3)) if m.group(3) else 2.54) if pins else None
    return None


def header_body(package: str) -> tuple[float, float] | None:
    """The housing of a pin header or socket: pins × pitch by rows × pitch.

    The footprint's own geometry of such parts is often only the pads' extent (Eagle's 1X18: 46.1 × 1.4 mm, for a
    45.7 × 2.5 mm strip), which would make one header look a third the size of the same header drawn in another
    library.

    Parameters
    ----------
    package : str
        The footprint's name.

    Returns
    -------
    (float, float) or None
        Length and width, mm; None for anything but a header.
    """
    grid = header_grid(package)
    return None if grid is None else (round(grid[1] * grid[2], 3), round(grid[0] * grid[2], 3))


def passive_size(package: str) -> str:
    """The imperial chip code in a package name.

    Parameters
    ----------
    package : str
        "0402-1005X55N", "RESC1608X55", "C_0805_2012Metric", ….

    Returns
    -------
    str
        "0402", "0603", "0805", …, or "" when the name has none.
    """
    name = package.upper()
    m = re.search(r"(?:RESC|CAPC|INDC|LEDC|RES|CAP|IND|DIOC)(\d{4})", name)
    if m and m.group(1) in _METRIC_TO_IMPERIAL:
        return _METRIC_TO_IMPERIAL[m.group(1)]
    m = re.search(r"(\d{4})METRIC", name)
    if m and m.group(1) in _METRIC_TO_IMPERIAL:
        return _METRIC_TO_IMPERIAL[m.group(1)]
    for code in sorted(_IMPERIAL, key=len, reverse=True):
        if re.search(rf"(?<!\d){code}(?!\d)", name):
            return code
    return ""


_FAMILIES = ("WLCSP", "LFCSP", "TQFP", "LQFP", "VQFN", "WQFN", "UQFN", "QFN", "DFN", "SON", "QFP", "TSSOP",
             "MSOP", "VSSOP", "SSOP", "TSOP", "SOIC", "SOT", "SOD", "SOP", "SO", "SC70", "BGA", "LGA", "DIP", "DIL",
             "PLCC", "MLF", "CSP")


def normalise_package(package: str, pad_count: int = 0, body_mm: tuple[float, float] | None = None) -> str:
    """A normalised package name: "0402", "SOT-23", "SOT-23-5", "QFN-48 7x7", "TQFP-44 10x10", or "".

    Parameters
    ----------
    package : str
        The footprint's name as the file gives it.
    pad_count : int
        Its pads (pins).
    body_mm : (w, h) or None
        Its body, mm.

    Returns
    -------
    str
    """
    name = package.upper().replace("_", "-")
    grid = header_grid(package)
    if grid:
        return f"header {grid[0]}x{grid[1]} P{grid[2]:g}"
    size = passive_size(package)
    if size and not re.search(r"SOT|QFN|QFP|SOIC|SSOP|BGA", name):
        return size
    # IPC-7351 names: QFN50P700X700X90-49N, SON50P300X200X60-9N, SOT190P230X110-4N
    m = re.match(r"^(QFN|SON|DFN|SOT|SOTFL|SODFL|SOIC|SOP|QFP|BGA)(\d+)P(\d+)X(\d+)X\d+-(\d+)", name)
    if m:
        fam = {"SON": "DFN", "SOTFL": "SOT", "SODFL": "SOD"}.get(m.group(1), m.group(1))
        w, h = int(m.group(3)) / 100, int(m.group(4)) / 100
        return f"{fam}-{m.group(5)} {w:g}x{h:g}"
    m = re.match(r"^(SODFL|SOD)(\d{4})", name)
    if m:
        return f"SOD {int(m.group(2)[:2]) / 10:g}x{int(m.group(2)[2:]) / 10:g}"
    for fam in _FAMILIES:
        m = re.search(rf"(?<![A-Z]){fam}[-]?(\d+)?(?:[-]?(\d+))?", name)
        if not m:
            continue
        fam_out = "QFN" if fam in ("VQFN", "WQFN", "UQFN", "MLF") else fam
        pins = m.group(1)
        if fam == "SOT" and pins:
            # SOT-23, SOT-23-5, SOT-223, SOT-363, SOT-89 are names, not pin counts
            tail = f"-{m.group(2)}" if m.group(2) else ""
            return f"SOT-{pins}{tail}"
        if fam in ("SOD", "SC70") and pins:
            return f"{fam}-{pins}"
        pins = pins or (str(pad_count) if pad_count else "")
        out = f"{fam_out}-{pins}" if pins else fam_out
        if body_mm and fam_out in ("QFN", "DFN", "TQFP", "LQFP", "QFP", "BGA", "LGA", "WLCSP"):
            out += f" {round(body_mm[0], 1):g}x{round(body_mm[1], 1):g}"
        return out
    return size


def _has(text: str, *words: str) -> bool:
    return any(w in text for w in words)


def classify(c: Component, *, library: str = "", layout: bool = True) -> tuple[str, str]:
    """A component's class and, for one left out of the inventory, why.

    Parameters
    ----------
    c : Component
    library : str
        The library it comes from (a board file's).
    layout : bool
        The component comes from a layout file, so a footprint without pads is not a part.

    Returns
    -------
    cls : str
        "ic", "resistor", "capacitor", …, "unknown".
    excluded : str
        Why it is not a part (fiducial, test point, mounting hole, …); "" for parts that stay.
    """
    ref, value = c.ref.strip(), c.value.strip()
    pkg, lib, val = c.package.upper(), library.upper(), value.upper()
    text = f"{pkg} {lib} {val}"
    if ref.startswith("U$") or (layout and c.pad_count == 0):
        return "mechanical", "no pads: a label, logo, frame or drawing, not a part"
    if _MECHANICAL_REF.match(ref) or (_MECHANICAL_PKG.search(pkg) and "LED" not in pkg):
        return "mechanical", "not a part: test point, fiducial, solder jumper, frame, logo or mounting hole"
    if _BOARD_PADS.search(pkg) or _BOARD_PADS.search(val):
        return "mechanical", "pads on the board itself (castellated edge or solder pads), not a part"
    if val in ("DNP", "NC", "N/C", "NOPOP", "DNI") or "DO NOT POPULATE" in val:
        return _evidence_class(ref, text, pkg, val, c.pad_count), "marked DNP (do not populate)"
    if _NOT_ASSEMBLED.match(val):
        return _evidence_class(ref, text, pkg, val, c.pad_count), f"marked not assembled ({value[:40]})"
    return _evidence_class(ref, text, pkg, val, c.pad_count), ""


def _prefix_class(ref: str, text: str) -> str:
    m = re.match(r"^([A-Z]+)", ref.upper())
    p = m.group(1) if m else ""
    table = {"R": "resistor", "RN": "resistor", "RA": "resistor", "C": "capacitor", "L": "inductor",
             "FB": "ferrite", "D": "diode", "DL": "led", "LED": "led", "Q": "transistor", "T": "transistor",
             "U": "ic", "IC": "ic", "M": "ic", "Y": "crystal", "XTAL": "crystal", "J": "connector", "P": "connector",
             "CN": "connector", "CON": "connector", "JP": "connector", "USB": "connector", "X": "connector",
             "SW": "electromechanical", "S": "electromechanical", "PB": "electromechanical", "K": "electromechanical",
             "F": "electromechanical", "BT": "electromechanical", "BZ": "electromechanical", "LS": "electromechanical",
             "RESET": "electromechanical", "BOOT": "electromechanical", "ON": "led", "TX": "led", "RX": "led",
             "PC": "capacitor", "Z": "diode", "TVS": "diode", "FET": "transistor", "BUT": "electromechanical",
             "BTN": "electromechanical", "RST": "electromechanical", "KEY": "electromechanical", "ZU": "ic",
             "EXT": "connector",
             "UEXT": "connector", "BAT": "connector"}
    if p in table:
        return table[p]
    for k in sorted(table, key=len, reverse=True):
        if p.startswith(k) and len(k) > 1:
            return table[k]
    return "unknown"


def _evidence_class(ref: str, text: str, pkg: str, val: str, pads: int) -> str:
    if ref.upper().startswith("ICSP"):  # the in-circuit programming header, not an IC
        return "connector"
    if _VARISTOR.search(text) or _VARISTOR.search(ref):
        # a surge clamp: counted with the diodes it replaces (its "5pF@1MHz" value once read as a crystal's)
        return "diode"
    p = _prefix_class(ref, text)
    if p == "ferrite" or _has(text, "FERRITE", "BLM18", "BLM15", "BEAD"):
        return "ferrite"
    colour = _has(val, "YELLOW", "GREEN", "RED", "BLUE", "ORANGE", "WHITE", "AMBER")
    if _has(pkg, "LED") or _has(val, "LED", "RGB") or (p in ("diode", "led", "inductor", "unknown") and colour):
        return "led"
    # the reference prefix is the designer's own statement for these classes
    if p in ("resistor", "capacitor", "inductor", "transistor", "ic", "diode"):
        return p
    if _has(text, "CRYSTAL", "XTAL", "OSC", "RESONATOR") or (
            p in ("crystal", "connector", "unknown") and re.search(r"\d+(\.\d+)?\s*[KM]?HZ\b", val)):
        return "crystal"
    if _has(text, "USB", "HEADER", "PINHEAD", "PINHD", "CONN", "JST", "U.FL", "UFL", "SMA-", "1X0", "1X1", "2X0",
            "2X1", "SCREW", "TERMINAL", "POWERSUPPLY", "DC-21", "BARREL", "JACK", "SOCKET", "PINSOCKET") \
            or re.search(r"(?:^|[-_ ])[12]X\d{1,2}(?:$|[-_ P])", pkg):  # a 1- or 2-row header: 2X18, 1x08_P2.54
        return "connector"
    if ((p == "electromechanical" and ref.upper().startswith("F")) or _has(text, "FUSE", "PTC", "POLYSWITCH")) \
            and pads == 2 and passive_size(pkg):
        # a chip fuse or resettable (PTC) fuse is a passive chip like a resistor of its size, not a switch
        return "fuse"
    # push buttons are named many ways (a reference "B1" or "K2", a value "PUSH" or a tact-switch series); the same
    # button read "unknown" on one board and a switch on another
    if _has(text, "SWITCH", "TACTILE", "PUSH", "BUTTON", "TACT", "TS42", "PTS8",
            "SKQG", "EVQ", "B3U", "KMR2", "RELAY", "FUSE", "PTC", "BUZZER", "BATTERY", "HOLDER"):
        return "electromechanical"
    if p == "unknown":
        if passive_size(pkg) and pads == 2:
            return "unknown"
        if pads >= 5:
            return "ic"
    return p
