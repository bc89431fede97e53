"""The eight connector primitives of FabHacks (seed 4.2.2, appendix table A.4) and their variants.

A primitive sits on its part at a base frame B; connecting it creates connection parameters q (its
degrees of freedom), and its connector frame in the part frame is B·C(q). ``connector(q)`` returns C(q)
and dC/dq (analytic, by the product rule through elementary factors), so solvers get exact derivatives
of the kinematic chain. Formulas follow shared/reference/fabhacks.md §4. Lengths mm, angles degrees.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from .transforms import DEG, Chain

__all__ = ["BATCHED_KINDS", "PRIMITIVE_TYPES", "Dof", "DofKind", "Primitive", "PrimitiveError", "arc_connectors",
           "batched_connectors", "batched_kind", "make_primitive", "rod_connectors", "shape_arrays"]

DofKind = Literal["unbounded", "clamped", "open"]
PRIMITIVE_TYPES = ("Rod", "Hook", "Ring", "Clip", "Tube", "Edge", "Surface", "Hemisphere")
_VARIANTS = {"Rod": ("", "Ctl"), "Hook": ("", "Flex"), "Ring": ("", "Flex", "Ctl"), "Tube": ("", "Ctl"),
             "Clip": ("",), "Edge": ("",), "Surface": ("",), "Hemisphere": ("",)}
_SHAPE = {"Rod": ("length", "radius"), "Hook": ("arc_radius", "arc_angle", "thickness"),
          "Ring": ("arc_radius", "thickness"), "Clip": ("width", "height", "thickness", "dist", "open_gap"),
          "Tube": ("inner_radius", "thickness", "length"), "Edge": ("width", "length", "height"),
          "Surface": ("width", "length"), "Hemisphere": ("radius",)}


class PrimitiveError(ValueError):
    """A primitive with missing or impossible shape parameters."""


@dataclass(frozen=True)
class Dof:
    """One connection degree of freedom: its range, default and what its bounds mean.

    ``kind``: "unbounded" (a periodic angle), "clamped" (a physical stop the part may rest against) or
    "open" (leaving the range means falling off). ``spacing``: a position along the primitive, used to keep
    several connections on one host apart.
    """

    name: str
    lo: float
    hi: float
    default: float
    kind: DofKind
    spacing: bool = False


@dataclass
class Primitive:
    """A connector primitive of a part: type, variant ("", "Ctl" centreline, "Flex" with a tilt), shape
    parameters (mm / degrees), open flags, and its base frame B in the part frame (4×4)."""

    type: str
    shape: dict[str, float]
    variant: str = ""
    is_open: bool = True
    is_open_for_connect: bool = True
    base: np.ndarray = field(default_factory=lambda: np.eye(4))
    name: str = ""
    ranges: tuple[float, float] | None = None  # hook θ range
    phi_ranges: tuple[float, float] | None = None  # flex hook φ range

    def __post_init__(self) -> None:
        if self.type not in PRIMITIVE_TYPES:
            raise PrimitiveError(f"unknown primitive type {self.type!r}; the types are {', '.join(PRIMITIVE_TYPES)}")
        if self.variant not in _VARIANTS[self.type]:
            raise PrimitiveError(f"{self.type} has no {self.variant!r} variant")
        missing = [k for k in _SHAPE[self.type] if k not in self.shape]
        if missing:
            who = f"{self.type} {self.name}".strip()
            raise PrimitiveError(f"{who} needs {', '.join(missing)} (mm)")
        for k, v in self.shape.items():
            if not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
                raise PrimitiveError(f"{self.type} {self.name}: {k} must be a non-negative number, not {v!r}")

    # --- classification ------------------------------------------------------------------------------

    @property
    def kind_name(self) -> str:
        return self.type + self.variant

    @property
    def single_connection(self) -> bool:
        """Clips and hemispheres take part in one connection only."""
        return self.type in ("Clip", "Hemisphere")

    @property
    def closed(self) -> bool:
        return not self.is_open

    def _bounded(self) -> DofKind:
        # a bounded parameter of a closed hook / rod / tube / surface rests on its stop; otherwise it can fall off
        if self.type in ("Hook", "Rod", "Tube", "Surface") and not self.is_open:
            return "clamped"
        return "open"

    # --- degrees of freedom --------------------------------------------------------------------------

    def dofs(self) -> list[Dof]:
        s, t = self.shape, self.type
        b = self._bounded()
        if t == "Rod":
            out = [Dof("t", 0.0, 1.0, 0.5, b, spacing=True)]
            return out if self.variant == "Ctl" else out + [Dof("phi", 45.0, 135.0, 90.0, b)]
        if t == "Hook":
            lo, hi = self.ranges or (0.0, s["arc_angle"])
            kind: DofKind = "unbounded" if s["arc_angle"] >= 360 else b
            out = [Dof("theta", lo, hi, (lo + hi) / 2, kind)]
            if self.variant == "Flex":
                # the tilt ends on the wire, it does not slide off: a stop (the published code marks it OPEN and
                # reports "fell off" for a tilt limit, reference §8 item 10)
                plo, phi = self.phi_ranges or (45.0, 135.0)
                out.append(Dof("phi", plo, phi, (plo + phi) / 2, "clamped"))
            return out
        if t == "Ring":
            if self.variant == "Ctl":
                return [Dof("a", 0.0, 360.0, 0.0, "unbounded"), Dof("b", 0.0, 360.0, 180.0, "unbounded")]
            out = [Dof("theta", 0.0, 360.0, 180.0, "unbounded")]
            return out + [Dof("phi", 30.0, 150.0, 90.0, "clamped")] if self.variant == "Flex" else out  # a stop
        if t == "Clip":
            return [Dof("t", 0.0, 1.0, 0.5, "open")]
        if t == "Tube":
            return [Dof("t", 0.0, 1.0, 0.5, b, spacing=True), Dof("theta", 0.0, 360.0, 180.0, "unbounded")]
        if t == "Edge":
            return [Dof("t", 0.0, 1.0, 0.5, "open", spacing=True)]
        if t == "Surface":
            return [Dof("t1", 0.0, 1.0, 0.5, b, spacing=True), Dof("t2", 0.0, 1.0, 0.5, b, spacing=True),
                    Dof("spin", 0.0, 360.0, 0.0, "unbounded")]
        return [Dof("theta", 90.0, 270.0, 180.0, "open"), Dof("phi", 90.0, 270.0, 180.0, "open"),
                Dof("spin", 0.0, 360.0, 0.0, "unbounded")]

    @property
    def n_dofs(self) -> int:
        n = self.__dict__.get("_n_dofs")
        if n is None:  # the connector frame asks on every evaluation
            n = self.__dict__["_n_dofs"] = len(self.dofs())
        return n

    def default_params(self) -> np.ndarray:
        return np.array([d.default for d in self.dofs()])

    # --- dimensions ----------------------------------------------------------------------------------

    @property
    def critical_dim(self) -> float | None:
        """How much of the host a connection may use up (mm): rod / tube / edge length; None if unlimited."""
        if self.type in ("Rod", "Tube", "Edge"):
            return float(self.shape["length"])
        return None

    @property
    def connector_dim(self) -> float:
        """How much of a host this primitive takes when it connects (mm)."""
        s = self.shape
        return {"Rod": 2 * s.get("radius", 0.0), "Hook": 2 * s.get("thickness", 0.0),
                "Ring": 2 * s.get("thickness", 0.0), "Clip": s.get("width", 0.0),
                "Tube": s.get("length", 0.0), "Edge": 0.0, "Surface": 0.0,
                "Hemisphere": 2 * s.get("radius", 0.0)}[self.type]

    # --- the connector frame -------------------------------------------------------------------------

    def connector(self, q: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(C(q), dC/dq) in the primitive's base frame: a 4×4 and an (n, 4, 4) array."""
        q = self.default_params() if q is None else np.asarray(q, dtype=float)
        n = self.n_dofs
        if len(q) != n:
            raise PrimitiveError(f"{self.kind_name} has {n} connection parameters, got {len(q)}")
        if self.type in ("Hook", "Ring", "Rod") and self.variant != "Ctl":
            return self._arc_or_rod_connector(q)
        return self._other_connector(q)

    def chain_connector(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(C(q), dC/dq) by the product rule over elementary factors: every primitive (the reference form)."""
        s, t, c = self.shape, self.type, Chain(self.n_dofs)
        if t == "Rod":
            L, r = s["length"], s["radius"]
            if self.variant == "Ctl":
                return c.trans((0, 0, (q[0] - 0.5) * L), {0: (0, 0, L)}).rot(0, -90).m, c.d
            c.trans((0, r, (q[0] - 0.5) * L), {0: (0, 0, L)}).rot(0, q[1] - 180.0, {1: 1.0})
            return c.m, c.d
        if t in ("Hook", "Ring") and self.variant != "Ctl":
            rho = s["arc_radius"] - s["thickness"]
            th = q[0] * DEG
            c.trans((0, -rho * math.sin(th), -rho * math.cos(th)),
                    {0: (0, -rho * math.cos(th) * DEG, rho * math.sin(th) * DEG)})
            c.rot(0, -q[0], {0: -1.0})
            if self.variant == "Flex":
                c.rot(2, q[1] - 90.0, {1: 1.0})
            return c.m, c.d
        if t == "Ring":  # centreline: a rotation about the ring centre
            return c.rot(2, 0.0).rot(1, q[1], {1: 1.0}).rot(0, q[0], {0: 1.0}).m, c.d
        if t == "Clip":
            h = s["height"]
            return c.trans((0, 0, (q[0] - 0.5) * h), {0: (0, 0, h)}).m, c.d
        if t == "Tube":
            L = s["length"]
            rho = s["inner_radius"] + (0.0 if self.variant == "Ctl" else s["thickness"])
            th = q[1] * DEG
            c.trans((0, 0, (q[0] - 0.5) * L), {0: (0, 0, L)}).rot(0, -90)
            c.trans((-rho * math.sin(th), 0, -rho * math.cos(th)),
                    {1: (-rho * math.cos(th) * DEG, 0, rho * math.sin(th) * DEG)})
            return c.rot(1, q[1], {1: 1.0}).m, c.d
        if t == "Edge":
            L = s["length"]
            return c.trans(((q[0] - 0.5) * L, s["width"] / 2, 0), {0: (L, 0, 0)}).m, c.d
        if t == "Surface":
            w, L = s["width"], s["length"]
            c.trans(((q[1] - 0.5) * L, (0.5 - q[0]) * w, 0.05), {0: (0, -w, 0), 1: (L, 0, 0)})
            return c.rot(2, q[2], {2: 1.0}).m, c.d
        R = s["radius"]
        th, ph = q[0] * DEG, q[1] * DEG
        pos = (R * math.sin(ph), R * math.cos(ph) * math.sin(th), -R * math.cos(ph) * math.cos(th))
        dpos = {0: (0, R * math.cos(ph) * math.cos(th) * DEG, R * math.cos(ph) * math.sin(th) * DEG),
                1: (R * math.cos(ph) * DEG, -R * math.sin(ph) * math.sin(th) * DEG,
                    R * math.sin(ph) * math.cos(th) * DEG)}
        c.trans(pos, dpos).rot(2, 0.0).rot(1, q[1], {1: 1.0}).rot(0, -q[0], {0: -1.0})  # type: ignore[arg-type]
        return c.rot(2, q[2], {2: 1.0}).m, c.d

    def _arc_or_rod_connector(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Hook, ring and rod: the batched closed forms (:func:`arc_connectors`, :func:`rod_connectors`) for one."""
        s = self.shape
        if self.type == "Rod":
            c, d_t, d_phi = rod_connectors(np.array([s["length"]]), np.array([s["radius"]]), q[:1], q[1:2])
            return c[0], np.stack([d_t[0], d_phi[0]])
        flex = self.variant == "Flex"
        c, d_theta, d_phi = arc_connectors(np.array([s["arc_radius"] - s["thickness"]]), q[:1],
                                           q[1:2] if flex else np.array([90.0]))
        return c[0], (np.stack([d_theta[0], d_phi[0]]) if flex else d_theta[:1])

    def _other_connector(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The other connectors: the batched closed forms of :func:`batched_connectors` for one, else the chain
        (the generic chain cost 0.3 ms a call and was most of a toothbrush-holder solve)."""
        kind = batched_kind(self)
        if kind is None:
            return self.chain_connector(q)
        c, d = batched_connectors(kind, shape_arrays(kind, [self]), np.asarray(q, dtype=float)[None, :])
        return c[0], d[0]


def arc_connectors(rho: np.ndarray, theta: np.ndarray, phi: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Connector frames of k hooks / rings at once: T(0, −ρ·sinθ, −ρ·cosθ)·Rx(−θ)·Rz(φ − 90) (φ = 90 for a
    hook that does not flex), and their derivatives by θ and by φ (per degree).

    Parameters
    ----------
    rho : (k,) arc radius minus wire thickness, mm
    theta, phi : (k,) degrees

    Returns
    -------
    (k, 4, 4) frames C, dC/dθ, dC/dφ
    """
    th, ph = theta * DEG, (phi - 90.0) * DEG
    ct, st, cp, sp = np.cos(th), np.sin(th), np.cos(ph), np.sin(ph)
    k = len(th)
    rot, drot, rz, drz = (np.zeros((k, 3, 3)) for _ in range(4))
    rot[:, 0, 0] = 1.0
    rot[:, 1, 1], rot[:, 1, 2], rot[:, 2, 1], rot[:, 2, 2] = ct, st, -st, ct  # Rx(−θ)
    drot[:, 1, 1], drot[:, 1, 2], drot[:, 2, 1], drot[:, 2, 2] = -st * DEG, ct * DEG, -ct * DEG, -st * DEG
    rz[:, 0, 0], rz[:, 0, 1], rz[:, 1, 0], rz[:, 1, 1], rz[:, 2, 2] = cp, -sp, sp, cp, 1.0
    drz[:, 0, 0], drz[:, 0, 1], drz[:, 1, 0], drz[:, 1, 1] = -sp * DEG, -cp * DEG, cp * DEG, -sp * DEG
    c, d_theta, d_phi = (np.zeros((k, 4, 4)) for _ in range(3))
    c[:, 3, 3] = 1.0
    c[:, :3, :3] = rot @ rz
    c[:, 1, 3], c[:, 2, 3] = -rho * st, -rho * ct
    d_theta[:, :3, :3] = drot @ rz
    d_theta[:, 1, 3], d_theta[:, 2, 3] = -rho * ct * DEG, rho * st * DEG
    d_phi[:, :3, :3] = rot @ drz
    return c, d_theta, d_phi


def rod_connectors(length: np.ndarray, radius: np.ndarray, t: np.ndarray,
                   phi: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Connector frames of k rods at once, T(0, r, (t − ½)·L)·Rx(φ − 180), and their derivatives.

    Parameters
    ----------
    length, radius : (k,) float ndarray
        The rods' length and radius, mm.
    t : (k,) float ndarray
        Position along each rod, 0..1 of its length.
    phi : (k,) float ndarray
        Angle about each rod's axis, degrees.

    Returns
    -------
    frames, d_dt, d_dphi : (k, 4, 4) float ndarray
        The connector frames in the rods' base frames, and their derivatives by t (per unit of t) and by φ (per
        degree).
    """
    a = (phi - 180.0) * DEG
    ca, sa = np.cos(a), np.sin(a)
    k = len(a)
    c, d_t, d_phi = (np.zeros((k, 4, 4)) for _ in range(3))
    c[:, 0, 0], c[:, 3, 3] = 1.0, 1.0
    c[:, 1, 1], c[:, 1, 2], c[:, 2, 1], c[:, 2, 2] = ca, -sa, sa, ca
    c[:, 1, 3], c[:, 2, 3] = radius, (t - 0.5) * length
    d_t[:, 2, 3] = length
    d_phi[:, 1, 1], d_phi[:, 1, 2], d_phi[:, 2, 1], d_phi[:, 2, 2] = -sa * DEG, -ca * DEG, ca * DEG, -sa * DEG
    return c, d_t, d_phi


# the connector kinds evaluated in one vectorised pass besides hooks, rings and rods, with the shape numbers each needs
BATCHED_KINDS = ("Surface", "Hemisphere", "Clip", "Edge", "Tube")


def batched_kind(prim: Primitive) -> str | None:
    """The kind :func:`batched_connectors` evaluates for a primitive.

    Parameters
    ----------
    prim : Primitive
        Any primitive.

    Returns
    -------
    str or None
        Its type (one of ``BATCHED_KINDS``), or None for a centreline rod or ring, which go through the chain.
    """
    return prim.type if prim.type in BATCHED_KINDS else None


def shape_arrays(kind: str, prims: list[Primitive]) -> dict[str, np.ndarray]:
    """The shape numbers of primitives of one kind that :func:`batched_connectors` reads.

    Parameters
    ----------
    kind : str
        One of ``BATCHED_KINDS``.
    prims : list of k Primitive
        All of that kind.

    Returns
    -------
    dict of str to (k,) float ndarray
        Each shape parameter the kind's connector uses (length, width, radius, …), mm.
    """
    if kind == "Tube":
        return {"length": np.array([p.shape["length"] for p in prims]),
                "rho": np.array([p.shape["inner_radius"] + (0.0 if p.variant == "Ctl" else p.shape["thickness"])
                                 for p in prims])}
    names = {"Surface": ("width", "length"), "Hemisphere": ("radius",), "Clip": ("height",),
             "Edge": ("length", "width")}[kind]
    return {n: np.array([p.shape[n] for p in prims]) for n in names}


def batched_connectors(kind: str, shape: dict[str, np.ndarray], q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Connector frames of k primitives of one kind at once (the products of :meth:`Primitive.chain_connector`,
    tested against it) and their derivatives by each connection parameter.

    Parameters
    ----------
    kind : one of BATCHED_KINDS
    shape : (k,) arrays from :func:`shape_arrays`, mm
    q : (k, n) connection parameters (fractions of a length, degrees)

    Returns
    -------
    C : (k, 4, 4) frames in the primitives' base frames
    dC : (k, n, 4, 4), dC/dq_j per unit of q_j
    """
    k, n = q.shape
    c = np.zeros((k, 4, 4))
    c[:, 0, 0] = c[:, 1, 1] = c[:, 2, 2] = c[:, 3, 3] = 1.0
    d = np.zeros((k, n, 4, 4))
    if kind == "Clip":  # T(0, 0, (t − ½)·h)
        c[:, 2, 3] = (q[:, 0] - 0.5) * shape["height"]
        d[:, 0, 2, 3] = shape["height"]
    elif kind == "Edge":  # T((t − ½)·L, w/2, 0)
        c[:, 0, 3] = (q[:, 0] - 0.5) * shape["length"]
        c[:, 1, 3] = shape["width"] / 2
        d[:, 0, 0, 3] = shape["length"]
    elif kind == "Surface":  # T((t2 − ½)·L, (½ − t1)·w, 0.05)·Rz(spin)
        c[:, 0, 3] = (q[:, 1] - 0.5) * shape["length"]
        c[:, 1, 3] = (0.5 - q[:, 0]) * shape["width"]
        c[:, 2, 3] = 0.05
        c[:, :3, :3] = _rz_batch(q[:, 2])
        d[:, 0, 1, 3] = -shape["width"]
        d[:, 1, 0, 3] = shape["length"]
        d[:, 2, :3, :3] = _rz_batch(q[:, 2], True)
    elif kind == "Tube":  # T(0, 0, (t − ½)·L)·Rx(−90)·T(−ρ·sinθ, 0, −ρ·cosθ)·Ry(θ)
        rho, th = shape["rho"], q[:, 1] * DEG
        ra = _rx(-90.0)
        b = np.stack([-rho * np.sin(th), np.zeros(k), -rho * np.cos(th)], axis=1)
        db = np.stack([-rho * np.cos(th), np.zeros(k), rho * np.sin(th)], axis=1) * DEG
        c[:, :3, :3] = ra @ _ry_batch(q[:, 1])
        c[:, :3, 3] = b @ ra.T
        c[:, 2, 3] += (q[:, 0] - 0.5) * shape["length"]
        d[:, 0, 2, 3] = shape["length"]
        d[:, 1, :3, :3] = ra @ _ry_batch(q[:, 1], True)
        d[:, 1, :3, 3] = db @ ra.T
    elif kind == "Hemisphere":  # T(p(θ, φ))·Ry(φ)·Rx(−θ)·Rz(spin)
        r = shape["radius"]
        th, ph = q[:, 0] * DEG, q[:, 1] * DEG
        st, ct, sp, cp = np.sin(th), np.cos(th), np.sin(ph), np.cos(ph)
        c[:, 0, 3], c[:, 1, 3], c[:, 2, 3] = r * sp, r * cp * st, -r * cp * ct
        d[:, 0, 1, 3], d[:, 0, 2, 3] = r * cp * ct * DEG, r * cp * st * DEG
        d[:, 1, 0, 3], d[:, 1, 1, 3], d[:, 1, 2, 3] = r * cp * DEG, -r * sp * st * DEG, r * sp * ct * DEG
        ry, rx, rz = _ry_batch(q[:, 1]), _rx_batch(-q[:, 0]), _rz_batch(q[:, 2])
        rxz = rx @ rz
        c[:, :3, :3] = ry @ rxz
        d[:, 0, :3, :3] = -(ry @ _rx_batch(-q[:, 0], True) @ rz)
        d[:, 1, :3, :3] = _ry_batch(q[:, 1], True) @ rxz
        d[:, 2, :3, :3] = ry @ rx @ _rz_batch(q[:, 2], True)
    else:
        raise PrimitiveError(f"no batched connector for {kind!r}")
    return c, d


def _rot_batch(deg: np.ndarray, axis: int, derivative: bool) -> np.ndarray:
    """(k, 3, 3) rotations about ``axis`` by ``deg`` degrees, or their derivatives per degree."""
    a = deg * DEG
    c, s = np.cos(a), np.sin(a)
    out = np.zeros((len(a), 3, 3))
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    if derivative:
        c, s = -s * DEG, c * DEG  # d cos = −sin, d sin = cos
    else:
        out[:, axis, axis] = 1.0
    out[:, i, i], out[:, i, j], out[:, j, i], out[:, j, j] = c, -s, s, c
    return out


def _rx_batch(deg: np.ndarray, derivative: bool = False) -> np.ndarray:
    return _rot_batch(deg, 0, derivative)


def _ry_batch(deg: np.ndarray, derivative: bool = False) -> np.ndarray:
    return _rot_batch(deg, 1, derivative)


def _rz_batch(deg: np.ndarray, derivative: bool = False) -> np.ndarray:
    return _rot_batch(deg, 2, derivative)


def _rx(deg: float) -> np.ndarray:
    c, s = math.cos(deg * DEG), math.sin(deg * DEG)
    return np.array(((1.0, 0.0, 0.0), (0.0, c, -s), (0.0, s, c)))


def make_primitive(kind: str, shape: dict[str, float] | str, *, name: str = "", base: np.ndarray | None = None,
                   is_open: bool | None = None, is_open_for_connect: bool | None = None,
                   ranges: tuple[float, float] | None = None,
                   phi_ranges: tuple[float, float] | None = None) -> Primitive:
    """A primitive from a kind name and its shape parameters.

    Surfaces are closed unless said otherwise; everything else is open; "open for connect" follows "open".

    Parameters
    ----------
    kind : str
        "Rod", "Hook", …, or a variant such as "RodCtl" or "HookFlex".
    shape : dict of str to float, or str
        Shape parameters, mm (length, radius, arc_radius, arc_angle, thickness, …), or that object as JSON.
    name : str
        Its name within its part.
    base : (4, 4) float ndarray or None
        Its base frame in the part frame (None: the identity).
    is_open, is_open_for_connect : bool or None
        Whether a connector can slide off its ends, and whether it can be connected at an open end (None: the
        kind's default).
    ranges, phi_ranges : (2,) float or None
        The usable arc of a hook or ring and a flexing hook's tilt, degrees [from, to].

    Returns
    -------
    Primitive

    Raises
    ------
    PrimitiveError
        For an unknown kind or shape parameters it does not take.
    """
    if isinstance(shape, str):
        shape = json.loads(shape)
    base_type = next((t for t in PRIMITIVE_TYPES if kind.startswith(t)), None)
    if base_type is None:
        raise PrimitiveError(f"unknown primitive type {kind!r}; the types are {', '.join(PRIMITIVE_TYPES)}")
    variant = kind[len(base_type):]
    open_ = (base_type != "Surface") if is_open is None else bool(is_open)
    return Primitive(base_type, {k: float(v) for k, v in shape.items()}, variant=variant, is_open=open_,  # type: ignore[union-attr]
                     is_open_for_connect=open_ if is_open_for_connect is None else bool(is_open_for_connect),
                     base=np.eye(4) if base is None else base, name=name,
                     ranges=tuple(ranges) if ranges else None, phi_ranges=tuple(phi_ranges) if phi_ranges else None)  # type: ignore[arg-type]
