"""The embedded emission-factor database and the known-IC table, with user overrides.

Both ship as JSON beside this module (``data/factors.json``, ``data/known_ics.json``), versioned, every
number with its source. Overrides are a dict ``{"factors": {"dotted.path": value}, "known_ics": [entry]}``;
they are applied on top of the shipped data and reported, never written into it.
"""

from __future__ import annotations

import copy
import json
import math
import re
from functools import lru_cache
from pathlib import Path
from typing import Any

__all__ = ["FactorError", "Interval", "apply_overrides", "board_cf", "die_bounds", "die_ratio", "ic_cf", "ic_estimate",
           "ic_per_mm2", "known_ic", "load_factors", "other_cf", "package_body_range", "passive_cf"]

DATA = Path(__file__).with_name("data")


class FactorError(ValueError):
    """An override that names no factor, or gives a value of the wrong kind."""


Interval = tuple[float, float, float]  # (low, central, high), kg CO2e


@lru_cache(maxsize=1)
def _shipped() -> tuple[dict[str, Any], dict[str, Any], dict[str, Any]]:
    return (json.loads((DATA / "factors.json").read_text()), json.loads((DATA / "known_ics.json").read_text()),
            json.loads((DATA / "packages.json").read_text()))


def load_factors(overrides: dict[str, Any] | None = None) -> dict[str, Any]:
    """The factor database with the user's overrides applied.

    The package bounds are not overridable: they are bounds, not factors.

    Parameters
    ----------
    overrides : dict or None
        ``{"factors": {dotted path: value}, "known_ics": [...]}``.

    Returns
    -------
    dict
        ``{"factors": …, "known_ics": …, "packages": …, "overrides": …}``.

    Raises
    ------
    FactorError
        An override naming no factor, or not a finite, non-negative number where the factor is one.
    """
    factors, known = copy.deepcopy(_shipped()[0]), copy.deepcopy(_shipped()[1])
    db = apply_overrides({"factors": factors, "known_ics": known, "overrides": {}}, overrides or {})
    db["packages"] = _shipped()[2]
    return db


def apply_overrides(db: dict[str, Any], overrides: dict[str, Any]) -> dict[str, Any]:
    """Apply the user's overrides to the database, in place (user known-IC entries go first, so they win).

    Parameters
    ----------
    db : dict
        The factor database (:func:`load_factors`).
    overrides : dict
        ``{"factors": {dotted path: value}, "known_ics": [...]}``.

    Returns
    -------
    dict
        The same database, with ``overrides`` recorded.

    Raises
    ------
    FactorError
        An override naming no factor, not a finite, non-negative number where the factor is one, or a known-IC
        entry without a ``match``.
    """
    for path, value in (overrides.get("factors") or {}).items():
        node = db["factors"]
        keys = path.split(".")
        for k in keys[:-1]:
            if not isinstance(node, dict) or k not in node:
                raise FactorError(f"no factor {path!r}: {k!r} is not in the database")
            node = node[k]
        if not isinstance(node, dict) or keys[-1] not in node:
            raise FactorError(f"no factor {path!r}")
        old = node[keys[-1]]
        if isinstance(old, (int, float)) and not isinstance(value, (int, float)):
            raise FactorError(f"factor {path!r} is a number; got {value!r}")
        if isinstance(value, (int, float)) and (not math.isfinite(value) or value < 0):
            raise FactorError(f"factor {path!r} must be a finite, non-negative number")
        node[keys[-1]] = value
    extra = list(overrides.get("known_ics") or [])
    for entry in extra:
        if not isinstance(entry, dict) or not str(entry.get("match", "")).strip():
            raise FactorError("a known-IC entry needs a non-empty 'match' (an MPN or value prefix)")
    # user entries come first so they win over the shipped ones
    db["known_ics"]["parts"] = extra + db["known_ics"]["parts"]
    db["overrides"] = {"factors": dict(overrides.get("factors") or {}), "known_ics": extra}
    return db


def known_ic(db: dict[str, Any], *names: str) -> dict[str, Any] | None:
    """The first known-IC entry whose ``match`` prefixes one of ``names``, case-insensitive.

    Parameters
    ----------
    db : dict
        The factor database (:func:`load_factors`).
    *names : str
        The part's MPN, value, ….

    Returns
    -------
    dict or None
        The entry (die area mm², node nm, its source), or None.
    """
    keys = [re.sub(r"\s+", "", n).upper() for n in names if n]
    for entry in db["known_ics"]["parts"]:
        m = re.sub(r"\s+", "", str(entry["match"])).upper()
        if any(k.startswith(m) for k in keys):
            return entry
    return None


def die_ratio(db: dict[str, Any], package_norm: str) -> tuple[float, str]:
    """The linear die-to-package ratio of a package family.

    Parameters
    ----------
    db : dict
        The factor database (:func:`load_factors`).
    package_norm : str
        A normalised package name ("QFN-48").

    Returns
    -------
    ratio : float
        Die side over package side.
    family : str
        The family it was taken from.
    """
    table = db["factors"]["die_ratio"]
    family = re.split(r"[-\s]", package_norm.upper(), maxsplit=1)[0] if package_norm else ""
    return float(table["r"].get(family, table["default_r"])), family or "unknown family"


def _node_values(ic: dict[str, Any], node_nm: float) -> tuple[dict[str, float], float, str]:
    """ACT's per-node values at the nearest tabulated node ≤ 28 nm; legacy nodes use 28 nm and a scale."""
    nodes = sorted(int(n) for n in ic["epa_kwh_per_cm2"])
    if node_nm > max(nodes):
        return {k: ic[k][str(max(nodes))] for k in ("epa_kwh_per_cm2", "gpa95_g_per_cm2", "gpa99_g_per_cm2")}, 1.0, \
            f"{node_nm:g} nm is older than ACT's data: bounded by its 28 nm values"
    nearest = min(nodes, key=lambda n: abs(n - node_nm))
    return {k: ic[k][str(nearest)] for k in ("epa_kwh_per_cm2", "gpa95_g_per_cm2", "gpa99_g_per_cm2")}, 0.0, \
        f"ACT values at {nearest} nm"


def ic_cf(db: dict[str, Any], die_area_mm2: float, node_nm: float | None) -> tuple[Interval, str]:
    """The carbon footprint of one packaged IC.

    An unknown node takes the whole legacy range (28 nm high end, half of it low): a bound, not a guess.

    Parameters
    ----------
    db : dict
        The factor database (:func:`load_factors`).
    die_area_mm2 : float
        mm².
    node_nm : float or None
        The process node, nm (None: unknown).

    Returns
    -------
    cf : (low, central, high)
        kg CO2e.
    derivation : str
        How, in words.
    """
    ic = db["factors"]["ic"]
    cm2 = die_area_mm2 / 100.0
    if node_nm is None:
        values, legacy, where = _node_values(ic, 1000.0)
        where = "node unknown: the legacy-node range"
    else:
        values, legacy, where = _node_values(ic, float(node_nm))
    scale = ic["legacy_scale"] if legacy else {"low": 1.0, "central": 1.0, "high": 1.0}
    out = []
    for level, gpa in (("low", values["gpa99_g_per_cm2"]),
                       ("central", (values["gpa95_g_per_cm2"] + values["gpa99_g_per_cm2"]) / 2),
                       ("high", values["gpa95_g_per_cm2"])):
        per_cm2 = (ic["ci_fab_g_per_kwh"][level] * values["epa_kwh_per_cm2"] + gpa + ic["mpa_g_per_cm2"]) \
            / ic["yield"][level]
        out.append(per_cm2 * cm2 * scale[level] / 1000.0 + ic["package_kg"][level])
    derivation = (f"ACT logic model: {die_area_mm2:.2f} mm² die × (CI_fab × EPA + GPA + MPA) / yield ({where})"
                  f" + {ic['package_kg']['central'] * 1000:g} g package")
    return (out[0], out[1], out[2]), derivation


def ic_per_mm2(db: dict[str, Any], node_nm: float | None) -> Interval:
    """An IC's die footprint per mm², no package.

    An unknown node spans every node: its low end the legacy range's (the oldest chips), its high end the most
    advanced node's in ACT's table.

    Parameters
    ----------
    db : dict
        The factor database (:func:`load_factors`).
    node_nm : float or None
        nm (None: unknown).

    Returns
    -------
    (low, central, high)
        kg CO2e per mm².
    """
    ic = db["factors"]["ic"]

    def level(values: dict[str, float], legacy: float, name: str, gpa: float) -> float:
        scale = ic["legacy_scale"][name] if legacy else 1.0
        return ((ic["ci_fab_g_per_kwh"][name] * values["epa_kwh_per_cm2"] + gpa + ic["mpa_g_per_cm2"])
                / ic["yield"][name] * scale / 100.0 / 1000.0)

    def at(node: float, name: str) -> float:
        values, legacy, _ = _node_values(ic, node)
        gpa = {"low": values["gpa99_g_per_cm2"], "high": values["gpa95_g_per_cm2"],
               "central": (values["gpa95_g_per_cm2"] + values["gpa99_g_per_cm2"]) / 2}[name]
        return level(values, legacy, name, gpa)

    if node_nm is None:
        newest = float(min(int(n) for n in ic["epa_kwh_per_cm2"]))
        return at(1000.0, "low"), at(1000.0, "central"), at(newest, "high")
    return at(float(node_nm), "low"), at(float(node_nm), "central"), at(float(node_nm), "high")


def package_body_range(db: dict[str, Any], package_norm: str) -> tuple[float, float, str] | None:
    """The smallest and largest body area of a package named only by its family and pins.

    From the family's pitches and edges (data/packages.json).

    Parameters
    ----------
    db : dict
        The factor database (:func:`load_factors`).
    package_norm : str
        "QFN-48", "SOIC-8", ….

    Returns
    -------
    (float, float, str) or None
        (smallest, largest) body area, mm², and how; None when the name says too little.
    """
    named = db["packages"].get("named", {}).get("bodies_mm", {}).get(package_norm.strip().upper())
    if named:
        area = float(named[0]) * float(named[1])
        return area, area, f"{package_norm}: at most {named[0]:g} × {named[1]:g} mm (JEDEC-MO)"
    m = re.match(r"^([A-Z]+)-(\d+)$", package_norm.strip().upper())
    if not m:
        return None
    fam = db["packages"]["families"].get(m.group(1))
    pins = int(m.group(2))
    if fam is None or pins < 3 or (m.group(1) == "SOT"):
        return None  # (SOT-23, SOT-223: the number is a name, not pins)
    (p_lo, p_hi), (e_lo, e_hi) = fam["pitch_mm"], fam["edge_mm"]
    if fam.get("grid"):
        side = math.sqrt(pins)
        lo, hi = (side * p_lo + 2 * e_lo) ** 2, (side * p_hi + 2 * e_hi) ** 2
    elif fam["sides"] == 4:
        lo, hi = ((pins / 4 + 1) * p_lo + 2 * e_lo) ** 2, ((pins / 4 + 1) * p_hi + 2 * e_hi) ** 2
    else:
        w_lo, w_hi = fam["width_mm"]
        lo, hi = ((pins / 2 + 1) * p_lo + 2 * e_lo) * w_lo, ((pins / 2 + 1) * p_hi + 2 * e_hi) * w_hi
    return lo, hi, f"{package_norm}: {lo:.1f}–{hi:.1f} mm² from the family's pitches ({fam['source']})"


def die_bounds(db: dict[str, Any], pins: int, body_mm2: float | None) -> tuple[float, float | None]:
    """The smallest and largest die area an IC can have.

    No smaller than the bond pads its pins need along the die's edge, no larger than its package body.

    Parameters
    ----------
    db : dict
        The factor database (:func:`load_factors`).
    pins : int
    body_mm2 : float or None
        The package body's area, mm² (None: unknown).

    Returns
    -------
    (float, float or None)
        mm²; the largest None when the body is not known.
    """
    pk = db["packages"]
    side = max(pins, 0) * pk["pads_per_pin_min"] * pk["bond_pad_pitch_min_mm"] / 4
    lo = side * side
    return (min(lo, body_mm2) if body_mm2 else lo), body_mm2


def ic_estimate(db: dict[str, Any], die_lo: float, die_hi: float, die_mid: float, node_nm: float | None
                ) -> tuple[Interval, str]:
    """A wide footprint interval for an IC whose die or node is not known.

    The die between its bounds, an unknown node over every node, the package over its range.

    Parameters
    ----------
    db : dict
        The factor database (:func:`load_factors`).
    die_lo, die_hi, die_mid : float
        Die area bounds and the central value, mm².
    node_nm : float or None
        nm (None: unknown).

    Returns
    -------
    cf : (low, central, high)
        kg CO2e.
    derivation : str
    """
    per = ic_per_mm2(db, node_nm)
    pkg = db["factors"]["ic"]["package_kg"]
    iv = (die_lo * per[0] + pkg["low"], die_mid * per[1] + pkg["central"], die_hi * per[2] + pkg["high"])
    node = "node unknown: any node" if node_nm is None else f"{node_nm:g} nm"
    return iv, (f"estimate: die {die_lo:.2f}–{die_hi:.2f} mm² (package bound), {node}, "
                f"{pkg['low'] * 1000:g}–{pkg['high'] * 1000:g} g package")


def _passive_grams(table: dict[str, float], size: str, body_mm: tuple[float, float] | None) -> tuple[float, str]:
    from .classify import CHIP_BODY_MM

    if size in table:
        return table[size], f"{size} factor"
    area = (CHIP_BODY_MM[size][0] * CHIP_BODY_MM[size][1]) if size in CHIP_BODY_MM else (
        body_mm[0] * body_mm[1] if body_mm else None)
    if area is None:
        return table["0805"], "size unknown: the 0805 factor"
    ref = min(table, key=lambda s: abs(CHIP_BODY_MM[s][0] * CHIP_BODY_MM[s][1] - area))
    ref_area = CHIP_BODY_MM[ref][0] * CHIP_BODY_MM[ref][1]
    return table[ref] * area / ref_area, f"scaled from the {ref} factor by body area ({area:.2f} mm²)"


def passive_cf(db: dict[str, Any], cls: str, size: str,
               body_mm: tuple[float, float] | None = None) -> tuple[Interval, str]:
    """The footprint of one resistor, capacitor, inductor or ferrite.

    Parameters
    ----------
    db : dict
        The factor database (:func:`load_factors`).
    cls : str
        "resistor", "capacitor", "inductor" or "ferrite".
    size : str
        The package size ("0402", …).
    body_mm : (w, h) or None
        The body, mm, for a size the table lacks.

    Returns
    -------
    cf : (low, central, high)
        kg CO2e.
    derivation : str
    """
    p = db["factors"]["passive_g_per_piece"]
    grams, how = _passive_grams(p[cls], size, body_mm)
    kg = grams / 1000.0
    return (kg * p["range"]["low"], kg, kg * p["range"]["high"]), f"{cls} {how}"


def board_cf(db: dict[str, Any], area_mm2: float, layers: int) -> tuple[Interval, str]:
    """The footprint of the bare board.

    ACT's per-m² table (low), DeltaLCA's per-layer factor (high), their geometric mean (central).

    Parameters
    ----------
    db : dict
        The factor database (:func:`load_factors`).
    area_mm2 : float
        mm².
    layers : int
        Copper layers.

    Returns
    -------
    cf : (low, central, high)
        kg CO2e.
    derivation : str
    """
    b = db["factors"]["board"]
    m2 = area_mm2 / 1e6
    table = {int(k): v for k, v in b["low_kg_per_m2"].items()}
    if layers in table:
        low = table[layers]
    elif layers > max(table):
        low = table[max(table)] + b["low_per_extra_layer_kg_per_m2"] * (layers - max(table))
    else:
        low = table[min((k for k in table if k >= layers), default=max(table))]
    high = b["high_kg_per_m2_per_layer"] * layers
    return (low * m2, math.sqrt(low * high) * m2, high * m2), \
        f"{area_mm2:.0f} mm², {layers} copper layers: {low:g}–{high:g} kg/m² (ACT table to DeltaLCA factor)"


def other_cf(db: dict[str, Any], cls: str) -> tuple[Interval, str]:
    """The footprint of a discrete, crystal, connector or electromechanical part (absolute estimate only).

    Parameters
    ----------
    db : dict
        The factor database (:func:`load_factors`).
    cls : str
        Its class.

    Returns
    -------
    cf : (low, central, high)
        kg CO2e per piece.
    derivation : str
    """
    table = db["factors"]["other_kg_per_piece"]
    v = table.get(cls, table["unknown"])
    return (v["low"], v["central"], v["high"]), f"{cls}: a wide per-piece range (assumption)"
