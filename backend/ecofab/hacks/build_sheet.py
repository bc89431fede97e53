"""The build sheet of a solved hack: what to buy, the order to put it together in, where to set each part and
which connections to fix — in words a maker follows with the parts in hand.

Plain Python on a :class:`~ecofab.hacks.kinematics.Kinematics` and a parameter vector (the rest pose a solve
answered). The steps follow the program's own connection order, which starts at the fixed environment and goes
outward (every part hangs from one already placed, the Kinematics tree's rule). "Left", "right", "top", "front"
are as seen from the sheet's camera (:class:`View`), the one its pictures are drawn from. Millimetres, grams.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .fabhal import AssemblyProgram
from .kinematics import Kinematics
from .tolerances import ENV_SIDE_EPS_MM, HORIZONTAL_EPS_MM

__all__ = ["BuildSheet", "FixNote", "PartLine", "Position", "Step", "View", "build_sheet", "choose_view",
           "connection_point", "has_answer", "part_labels", "verdict_words"]

#: the camera turns this far about the vertical from the fixture's thinnest side, and looks down this much, so
#: that a flat fixture still shows its depth (a view straight along an axis hides hooks behind one another)
VIEW_AZIMUTH_DEG, VIEW_ELEVATION_DEG = 30.0, 18.0
#: an axis more vertical than this (|cos| to the world's up) has a top and a bottom end rather than left/right
VERTICAL_COS = 0.8
#: verdicts that are no answer: nothing to build (solve.VERDICTS and issue 32's words; a result whose ``success``
#: is true, or that names connections to fix, is an answer whatever its verdict is called)
NO_ANSWER_VERDICTS = frozenset({"short", "falls", "open", "cannot close", "falls apart", "cannot_close",
                                "falls_apart"})


@dataclass(frozen=True)
class View:
    """An orthographic camera: unit vectors in world coordinates (z up). Screen x = p·right, screen y = p·up,
    depth = p·forward (larger is farther from the eye)."""

    right: tuple[float, float, float]
    up: tuple[float, float, float]
    forward: tuple[float, float, float]

    def axes(self) -> np.ndarray:
        """(3, 3): rows right, up, forward."""
        return np.array([self.right, self.up, self.forward], dtype=float)


@dataclass(frozen=True)
class PartLine:
    """One line of the parts list: a kind of object, how many, what they weigh (grams)."""

    name: str  # in words: "double hook", "turnbuckle opened to 25.1 mm"
    library_name: str  # the library's class name (DoubleHook), as the program calls it
    quantity: int
    mass_each_g: float
    mass_g: float
    part_ids: tuple[str, ...]  # the program's names for them, in the program's order
    labels: tuple[str, ...]  # what the steps call each ("double hook 1")


@dataclass(frozen=True)
class Position:
    """A position a maker sets: where one primitive sits along (or on) another."""

    text: str  # "the hanger's hook 1 at 150 mm from the left end of the rod"
    mm: tuple[float, ...]  # the distance(s) in the sentence, unrounded: one along a line, two on a surface
    ends: tuple[str, ...]  # which end (edge) each is measured from: "left", "top", "front", …
    length_mm: tuple[float, ...]  # the full length (width) of the host along each measured axis
    owner: tuple[str, str]  # (part id, primitive) the distance is measured along
    other: tuple[str, str]  # (part id, primitive) that sits there
    parameter: int  # index into the parameter vector (the first, for a surface)


@dataclass(frozen=True)
class FixNote:
    """A connection to glue, tape or clip so that it cannot turn or slide."""

    text: str
    a: tuple[str, str]
    b: tuple[str, str]
    line: int | None
    step: int  # the number of the step that makes the connection
    because: str  # "the program fixes it" | "the solve needs it fixed"


@dataclass(frozen=True)
class Step:
    """One assembly step: what is done, which part it brings in (None when it closes a loop), what is present
    after it (part ids, environment included), the positions to set and the connections to fix in it."""

    number: int
    text: str
    kind: str  # "attach" (a part of the fixture) | "load" (the object it holds) | "close" (closes a loop)
    adds: str | None
    present: tuple[str, ...]
    line: int | None
    positions: tuple[Position, ...] = ()
    fixes: tuple[FixNote, ...] = ()
    #: where the connection is, world mm (the pictures mark it)
    at_mm: tuple[float, float, float] = (0.0, 0.0, 0.0)
    #: the part the step moves (the one it adds; for a loop, the one brought to the other): the pictures
    #: highlight it
    highlight: str | None = None
    #: the part it is connected to (already in place)
    host: str | None = None


@dataclass(frozen=True)
class BuildSheet:
    """A solved hack's build sheet: its verdict, the parts to buy, the steps in order, the positions to set and the
    connections to fix.
    """

    title: str
    verdict: str
    message: str
    parts: tuple[PartLine, ...]
    total_mass_g: float
    #: the object the fixture holds and its weight (grams), or None
    load: tuple[str, float] | None
    #: the fixed surroundings it is connected to, in words ("the rod", "the closet rods")
    environment: tuple[str, ...]
    steps: tuple[Step, ...]
    view: View
    labels: dict[str, str] = field(default_factory=dict)
    #: the environment's part ids (drawn lighter) and the held object's
    environment_ids: tuple[str, ...] = ()
    load_id: str | None = None
    #: fixed surroundings nothing connects to (a wall behind the fixture), in words; drawn in the pictures
    scenery: tuple[str, ...] = ()

    @property
    def positions(self) -> list[Position]:
        return [p for s in self.steps for p in s.positions]

    @property
    def fixes(self) -> list[FixNote]:
        return [f for s in self.steps for f in s.fixes]


def has_answer(result: dict[str, Any]) -> bool:
    """Whether a solve result is something to build: it succeeded, or it holds once the connections it names are fixed.

    Parameters
    ----------
    result : dict
        ``SolveResult.to_dict()``.

    Returns
    -------
    bool
    """
    if result.get("success") or result.get("fix"):
        return True
    return str(result.get("verdict", "")).strip().lower() not in NO_ANSWER_VERDICTS and bool(result.get("verdict"))


#: the verdicts in the words the sheet prints (solve.VERDICTS' codes; an unknown code is printed as it reads)
VERDICT_WORDS = {"reached": "Reached", "held_if_fixed": "Held only if fixed", "stands": "Stands",
                 "short": "Short", "falls": "Falls apart", "open": "Cannot close"}


def verdict_words(verdict: str) -> str:
    """A verdict as the build sheet says it.

    Parameters
    ----------
    verdict : str
        A solve verdict ("reached", "held_if_fixed", …).

    Returns
    -------
    str
        "Reached", "Held only if fixed", …; an unknown verdict in words.
    """
    return VERDICT_WORDS.get(verdict) or verdict.replace("_", " ").capitalize()


# --- names ------------------------------------------------------------------------------------------

def _words(name: str) -> str:
    """CamelCase or snake_case as lower-case words: DoubleHook → double hook, hook1 → hook 1."""
    spaced = re.sub(r"(?<=[a-z])(?=[A-Z])|(?<=[A-Za-z])(?=[0-9])|_", " ", name)
    return re.sub(r"\s+", " ", spaced).strip().lower()


#: library parts whose class names do not read as words (the rest are split: DoubleHook → double hook); the
#: bracket is the parts list's, the steps call the part without it ("ring 2")
KIND_WORDS = {"HookEyeLeft": "eye hook (opening left)", "HookEyeLeftS": "eye hook (small, opening left)",
              "HookEyeRight": "eye hook (opening right)", "HookEyeConnector": "eye hook connector",
              "RingXS": "ring (XS)", "RingS": "ring (S)", "RingM": "ring (M)", "RingL": "ring (L)",
              "ObstacleRingL": "obstacle ring (L)", "ObstacleRingM": "obstacle ring (M)",
              "DoubleHookMedium": "double hook (medium)", "TowelHangingEnv": "shelf",
              "BirdFeederEnv": "bird feeder pole", "SmallBirdFeederEnv": "bird feeder pole (small)"}


def _kind_words(spec_name: str, params: dict[str, Any] | None) -> str:
    """The parts list's name of a kind of part."""
    if spec_name == "ParamTurnbuckle":
        return f"turnbuckle opened to {_extension_mm(params)} mm"
    return KIND_WORDS.get(spec_name) or _words(spec_name)


def _extension_mm(params: dict[str, Any] | None) -> str:
    """A parametric turnbuckle's opening as a maker sets it: to 0.1 mm (library.param_turnbuckle's default 40)."""
    return f"{round(float((params or {}).get('extended_length', 40.0)), 1):g}"


def _label_words(spec_name: str) -> str:
    """What a step calls a part of this kind (before numbering)."""
    if spec_name == "ParamTurnbuckle":
        return "turnbuckle"
    return _kind_words(spec_name, None).partition(" (")[0]


def part_labels(program: AssemblyProgram, k: Kinematics) -> dict[str, str]:
    """What the sheet calls each part.

    The kind in words, numbered when there are several of one kind ("double hook 2", counted in the order the
    steps bring them in); environment parts by their name in the environment ("rod", "wall"), the held object by its
    kind ("curtain ring").

    Parameters
    ----------
    program : AssemblyProgram
    k : Kinematics

    Returns
    -------
    dict of str to str
        Part id to label.
    """
    env_key = {pid: key for members in k.env_members.values() for key, pid in members.items()}
    kinds: dict[str, str] = {}
    for p in program.parts:
        pid = p["id"]
        node = k.nodes.get(pid)
        if node is None:
            continue
        if "type" in p and node.spec is not None:
            kinds[pid] = _label_words(node.spec.name)
        else:
            kinds[pid] = _words(next(iter(node.prims.values())).type)
    labels: dict[str, str] = {}
    for pid, kind in kinds.items():
        node = k.nodes[pid]
        if pid in env_key and node.fixed:
            key = env_key[pid]
            # the environment's own name reads best ("door", "pole"), unless it is a placeholder ("env")
            if node.spec is None or (len(key) > 3 and key.lower() not in ("env", "start", "environment")):
                labels[pid] = _words(key)
            else:
                labels[pid] = kind
            continue
        labels[pid] = kind
    counts: dict[str, int] = {}
    for pid in kinds:
        if pid not in env_key:
            counts[labels[pid]] = counts.get(labels[pid], 0) + 1
    seen: dict[str, int] = {}
    attach = {e.second[0]: i for i, e in reversed(list(enumerate(k.edges))) if not e.loop}
    for pid in sorted(kinds, key=lambda p: attach.get(p, len(k.edges))):
        if pid not in env_key and counts[labels[pid]] > 1:
            seen[labels[pid]] = seen.get(labels[pid], 0) + 1
            labels[pid] = f"{labels[pid]} {seen[labels[pid]]}"
    return labels


def _the(label: str) -> str:
    """"the hanger", but "double hook 2" (a numbered part is named, not described)."""
    return label if label[-1:].isdigit() else f"the {label}"


def _prim_phrase(k: Kinematics, labels: dict[str, str], end: tuple[str, str]) -> str:
    """"the rod" for a one-primitive part, "the hanger's hook 1" otherwise."""
    pid, pname = end
    if len(k.nodes[pid].prims) == 1:
        return _the(labels[pid])
    return f"{_the(labels[pid])}'s {_words(pname)}"


# --- the camera ---------------------------------------------------------------------------------------

def _world_points(k: Kinematics, poses: dict[str, np.ndarray], ids: list[str]) -> np.ndarray:
    pts = []
    for pid in ids:
        node = k.nodes[pid]
        pts.append(poses[pid][:3, 3])
        pts += [(poses[pid] @ prim.base)[:3, 3] for prim in node.prims.values()]
    return np.array(pts, dtype=float).reshape(-1, 3)


def choose_view(k: Kinematics, poses: dict[str, np.ndarray]) -> View:
    """The camera the sheet is drawn from.

    Looking at the fixture's broadest side (across its thinnest horizontal direction), from the side away from the
    fixed environment's bulk (a wall is behind the fixture, not between it and the eye), turned
    :data:`VIEW_AZIMUTH_DEG` and looking down :data:`VIEW_ELEVATION_DEG`.

    Parameters
    ----------
    k : Kinematics
    poses : dict of str to (4, 4) float ndarray
        Each part's world frame, mm.

    Returns
    -------
    View
    """
    fixture = [pid for pid, n in k.nodes.items() if not n.fixed]
    env = [pid for pid, n in k.nodes.items() if n.fixed]
    pts = _world_points(k, poses, fixture or env)
    horizontal = pts[:, :2] - pts[:, :2].mean(axis=0)
    if len(pts) > 1 and np.abs(horizontal).max() > HORIZONTAL_EPS_MM:
        _, vecs = np.linalg.eigh(horizontal.T @ horizontal)
        look = vecs[:, 0]  # the thinnest horizontal direction (smallest eigenvalue)
    else:
        look = np.array([0.0, 1.0])
    if env:
        env_pts = _world_points(k, poses, env)
        # the environment's primitives (where the fixture hangs from, a wall) lie beyond the fixture
        offset = (env_pts[:, :2].mean(axis=0) - pts[:, :2].mean(axis=0)) @ look
        if offset < -ENV_SIDE_EPS_MM:
            look = -look
    elif look[1] < 0:
        look = -look
    a, el = np.radians(VIEW_AZIMUTH_DEG), np.radians(VIEW_ELEVATION_DEG)
    turned = np.array([look[0] * np.cos(a) - look[1] * np.sin(a), look[0] * np.sin(a) + look[1] * np.cos(a)])
    forward = np.array([turned[0] * np.cos(el), turned[1] * np.cos(el), -np.sin(el)])
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    r, u, f = (tuple(float(c) for c in v) for v in (right, up, forward))
    return View(r, u, f)  # type: ignore[arg-type]


def _end_name(direction: np.ndarray, view: View) -> tuple[str, float]:
    """Which end of an axis pointing along ``direction`` (world, unit) a distance is measured from, and the sign
    s such that that end lies at s·(−half length) along ``direction`` — i.e. s = +1 when the named end is the
    axis's negative end. Vertical axes are measured from the top, across the picture from the left, in depth
    from the front (nearest the eye)."""
    r, _, f = view.axes()
    if abs(direction[2]) >= VERTICAL_COS:
        return "top", (1.0 if direction[2] < 0 else -1.0)
    if abs(direction @ r) >= abs(direction @ f):
        return "left", (1.0 if direction @ r > 0 else -1.0)
    return "front", (1.0 if direction @ f > 0 else -1.0)


#: per primitive type, its position parameters: (parameter name, local axis, shape key of the length, the
#: offset from the middle along the axis is (t − ½)·L, or (½ − t)·L when reversed) — the connector formulas of
#: primitives.Primitive.chain_connector
_ALONG: dict[str, list[tuple[str, int, str, bool]]] = {
    "Rod": [("t", 2, "length", False)],
    "Tube": [("t", 2, "length", False)],
    "Edge": [("t", 0, "length", False)],
    "Surface": [("t2", 0, "length", False), ("t1", 1, "width", True)],
}


def _has_position(k: Kinematics, end: tuple[str, str]) -> bool:
    prim = k.nodes[end[0]].prims[end[1]]
    return prim.variant != "Ctl" and prim.type in _ALONG


def _positions(k: Kinematics, labels: dict[str, str], poses: dict[str, np.ndarray], x: np.ndarray, view: View,
               edge_index: int, host: tuple[str, str]) -> list[Position]:
    """Where the connection sits along the host's rod, tube, edge or surface; along the moving part's when the
    host has no length (a broom rod through a hook: where on the broom rod). When both have one (a roll on a
    rod, a bottle on a shelf) the host's is the one a maker sets."""
    e = k.edges[edge_index]
    sides = [(e.first, e.second, e.sl_first), (e.second, e.first, e.sl_second)]
    sides.sort(key=lambda side: side[0] != host)
    out: list[Position] = []
    for owner, other, sl in sides:
        prim = k.nodes[owner[0]].prims[owner[1]]
        if out or not _has_position(k, owner):
            continue
        names = [d.name for d in prim.dofs()]
        world = poses[owner[0]] @ prim.base
        mm, ends, lengths, clauses = [], [], [], []
        for pname, axis, key, reverse in _ALONG[prim.type]:
            t = float(x[sl.start + names.index(pname)])
            length = float(prim.shape[key])
            offset = ((0.5 - t) if reverse else (t - 0.5)) * length
            direction = world[:3, axis] / np.linalg.norm(world[:3, axis])
            end, sign = _end_name(direction, view)
            # distance from the named end: from the −L/2 end it is offset + L/2, from the +L/2 end L/2 − offset
            d = length / 2 + sign * offset
            mm.append(d)
            ends.append(end)
            lengths.append(length)
            clauses.append(f"{d:.0f} mm from the {end} {'edge' if prim.type == 'Surface' else 'end'}")
        where = " and ".join(clauses)
        size = " × ".join(f"{v:g}" for v in lengths) + (" mm" if len(lengths) > 1 else " mm long")
        text = f"{_prim_phrase(k, labels, other)} at {where} of {_prim_phrase(k, labels, owner)} ({size})"
        out.append(Position(text, tuple(mm), tuple(ends), tuple(lengths), owner, other, sl.start))
    return out


def _ring_position(k: Kinematics, labels: dict[str, str], poses: dict[str, np.ndarray], x: np.ndarray,
                   edge_index: int, placed: list[int]) -> list[Position]:
    """Where a connection fixed on a ring sits round it: the distance along the ring (mm, the way a tape laid on
    it measures) from the nearest connection already on that ring, and — when a third is on it — which way, as
    the way that passes it or not. A ring has no ends to measure from, so the reference is another connection;
    none before it, nothing is said (the picture shows the place)."""
    from .rest import maker_set

    e = k.edges[edge_index]
    held = maker_set(k)
    for owner, other, sl in ((e.first, e.second, e.sl_first), (e.second, e.first, e.sl_second)):
        prim = k.nodes[owner[0]].prims[owner[1]]
        if prim.type != "Ring" or prim.variant == "Ctl" or not held[sl.start]:
            continue
        on_ring = [j for j in placed if owner in (k.edges[j].first, k.edges[j].second)]
        if not on_ring:
            continue
        frame = poses[owner[0]] @ prim.base
        centre, axis = frame[:3, 3], frame[:3, 0] / np.linalg.norm(frame[:3, 0])  # a ring's axis is its x

        def angle(j: int, centre: np.ndarray = centre, axis: np.ndarray = axis, frame: np.ndarray = frame) -> float:
            v = connection_point(k, poses, x, j) - centre
            return float(np.arctan2(axis @ np.cross(frame[:3, 1], v), frame[:3, 1] @ v))

        def far(j: int, owner: tuple[str, str] = owner) -> str:
            end = k.edges[j]
            return _prim_phrase(k, labels, end.second if end.first == owner else end.first)

        here = angle(edge_index)
        radius = float(np.linalg.norm(connection_point(k, poses, x, edge_index) - centre))
        turn = {j: float(np.angle(np.exp(1j * (here - angle(j))))) for j in on_ring}  # signed, shorter way
        ref = min(on_ring, key=lambda j: (abs(turn[j]), j))
        arc = radius * abs(turn[ref])
        way = ""
        for j in on_ring:
            if j == ref:
                continue
            # does the shorter way from ref to here pass j?
            to_j = float(np.angle(np.exp(1j * (angle(j) - angle(ref)))))
            passes = np.sign(to_j) == np.sign(turn[ref]) and abs(to_j) < abs(turn[ref])
            way = f", {'past' if passes else 'away from'} {far(j)}"
            break
        round_mm = 2 * np.pi * radius
        text = (f"{_prim_phrase(k, labels, other)} at {arc:.0f} mm round {_prim_phrase(k, labels, owner)} "
                f"from {far(ref)}{way} ({round_mm:.0f} mm round)")
        return [Position(text, (arc,), (f"from {far(ref)}",), (round_mm,), owner, other, sl.start)]
    return []


def connection_point(k: Kinematics, poses: dict[str, np.ndarray], x: np.ndarray, edge_index: int) -> np.ndarray:
    """Where a connection is: its first primitive's connector frame at ``x``.

    Parameters
    ----------
    k : Kinematics
    poses : dict of str to (4, 4) float ndarray
        Each part's world frame at ``x``, mm.
    x : (n,) float ndarray
        The connection parameters.
    edge_index : int
        The connection, an index of ``k.edges``.

    Returns
    -------
    (3,) float ndarray
        World position, mm.
    """
    e = k.edges[edge_index]
    prim = k.nodes[e.first[0]].prims[e.first[1]]
    connector, _ = prim.connector(x[e.sl_first])
    return (poses[e.first[0]] @ prim.base @ connector)[:3, 3]


# --- steps --------------------------------------------------------------------------------------------

def _verb(k: Kinematics, labels: dict[str, str], mover: tuple[str, str], host: tuple[str, str]) -> str:
    """The sentence for bringing ``mover``'s primitive onto ``host``'s, by the kinds of the two primitives."""
    m = k.nodes[mover[0]].prims[mover[1]].type
    h = k.nodes[host[0]].prims[host[1]].type
    a, b = _prim_phrase(k, labels, mover), _prim_phrase(k, labels, host)
    if m == "Hook":
        return f"Hang {a} on {b}" if h != "Ring" else f"Hook {a} into {b}"
    if m == "Ring" and h in ("Rod", "Tube"):
        return f"Slide {a} onto {b}"
    if m == "Ring":
        return f"Hang {a} on {b}"
    if m == "Clip":
        return f"Clip {a} onto {b}"
    if m in ("Tube", "Rod") and h == "Hook":
        return f"Lay {a} in {b}"
    if m == "Tube" and h in ("Rod", "Tube"):
        return f"Slide {a} onto {b}"
    if m in ("Rod", "Tube") and h in ("Ring", "Tube"):
        return f"Pass {a} through {b}"
    if m == "Rod" and h == "Clip":
        return f"Push {a} into {b}"
    if m == "Rod":
        return f"Rest {a} on {b}"
    if m == "Hemisphere":
        return f"Press {a} onto {b}"
    if m == "Surface":
        return f"Stand {a} on {b}"
    return f"Connect {a} to {b}"


def _fix_refs(fix: list[dict[str, Any]]) -> tuple[set[int], set[frozenset[str]]]:
    lines = {int(f["line"]) for f in fix if f.get("line") is not None}
    pairs = {frozenset((str(f.get("a")), str(f.get("b")))) for f in fix}
    return lines, pairs


def _grams(k: Kinematics, pid: str) -> float:
    """A part's library weight (a lone primitive, such as a rod the program defines, has none: 0)."""
    spec = k.nodes[pid].spec
    return float(spec.mass_g) if spec is not None else 0.0


def _title(program: AssemblyProgram, text: str | None) -> str:
    if text and text.startswith("#"):
        first = text.splitlines()[0].lstrip("# ").strip()
        title = first.partition(" (")[0].partition(":")[0].strip()
        if title:
            return title
    name = program.assembly.removeprefix("ASSEMBLY_")
    return _words(name).capitalize() or "Hack"


def build_sheet(program: AssemblyProgram, k: Kinematics, x: np.ndarray, verdict: str = "reached",
                message: str = "", fix: list[dict[str, Any]] | None = None, text: str | None = None,
                load_g: float | None = None, rest_error: tuple[float, float] | None = None,
                tolerance: tuple[float, float] | None = None) -> BuildSheet:
    """The build sheet of an answer.

    Parameters
    ----------
    program : the parsed program (its parts, for the parts list and parametric parts' settings)
    k : its kinematics (built from ``program``)
    x : (n,) the connection parameters of the pose to build (a solve's rest pose, ``SolveResult.x``)
    verdict, message : the solve's verdict and its message, printed at the top
    rest_error, tolerance : (mm, degrees) how far the target object rests from its target, and the program's
        tolerance; given, the sheet says it in words instead of ``message``
    fix : connections the solve says must be fixed, ``[{"a": "part.prim", "b": "part.prim", "line": int}]``;
        connections the program fixes itself (``is_fixed=True``) are always on the sheet
    text : the program text (its first comment line is the sheet's title)
    load_g : the held object's weight when it is not the library's (grams)
    """
    x = np.asarray(x, dtype=float)
    if x.shape != (len(k.dofs),):
        raise ValueError(f"the assembly has {len(k.dofs)} connection parameters; got an array of shape {x.shape}")
    poses, _ = k.poses(x)
    labels = part_labels(program, k)
    view = choose_view(k, poses)
    env_ids = [pid for members in k.env_members.values() for pid in members.values()]
    fixed_env = [pid for pid in env_ids if k.nodes[pid].fixed]
    load_id = k.end[0] if k.end is not None and k.end[0] in env_ids and not k.nodes[k.end[0]].fixed else None
    entries = {p["id"]: p for p in program.parts}

    # the parts list: one line per kind (a parametric part per setting), in the order the program brings them in
    lines: dict[tuple[str, str], list[str]] = {}
    for pid, node in k.nodes.items():
        if pid in env_ids:
            continue
        p = entries.get(pid, {})
        if node.spec is not None:
            key = (node.spec.name, _kind_words(node.spec.name, p.get("params")))
        else:
            prim = next(iter(node.prims.values()))
            dims = ", ".join(f"{_words(kk)} {v:g} mm" for kk, v in prim.shape.items())
            key = (prim.type, f"{_words(prim.type)} ({dims})")
        lines.setdefault(key, []).append(pid)
    order = {pid: i for i, pid in enumerate(e.second[0] for e in k.edges if not e.loop)}
    parts = []
    for (lib_name, words), ids in sorted(lines.items(), key=lambda kv: min(order.get(p, 1 << 30) for p in kv[1])):
        ids.sort(key=lambda p: order.get(p, 1 << 30))
        each = _grams(k, ids[0])
        parts.append(PartLine(words, lib_name, len(ids), each, each * len(ids), tuple(ids),
                              tuple(labels[p] for p in ids)))
    total = float(sum(p.mass_g for p in parts))

    fix_lines, fix_pairs = _fix_refs(list(fix or []))
    present = list(fixed_env)
    steps: list[Step] = []
    placed: list[int] = []  # the connections of the steps so far, in order
    for i, e in enumerate(k.edges):
        number = len(steps) + 1
        if e.loop:
            kind, adds = "close", None
            # a loop edge keeps the program's order: connect(a, b) brings a to b
            mover, host = e.first, e.second
            sentence = f"{_verb(k, labels, mover, host)}: this closes a loop (lift the parts into place as needed)"
        else:
            adds = e.second[0]
            mover, host = e.second, e.first
            kind = "load" if adds == load_id or adds in env_ids else "attach"
            sentence = _verb(k, labels, mover, host)
            p = entries.get(adds, {})
            if p.get("type") == "ParamTurnbuckle":
                sentence = f"Open {_the(labels[adds])} to {_extension_mm(p.get('params'))} mm, then " \
                           + sentence[0].lower() + sentence[1:]
            present.append(adds)
        positions = _positions(k, labels, poses, x, view, i, host) or _ring_position(k, labels, poses, x, i, placed)
        placed.append(i)
        refs = {f"{e.first[0]}.{e.first[1]}", f"{e.second[0]}.{e.second[1]}"}
        fixes = []
        solver_says = (e.line is not None and e.line in fix_lines) or frozenset(refs) in fix_pairs
        if e.fixed_joint or solver_says:
            because = "the program fixes it" if e.fixed_joint else "the solve needs it fixed"
            fixes.append(FixNote(f"Fix {_prim_phrase(k, labels, mover)} to {_prim_phrase(k, labels, host)} "
                                 "(glue, tape or a cable tie) at the angle the picture shows, so that it cannot "
                                 f"turn or slide: {because}", e.first, e.second, e.line, number, because))
        at = tuple(float(v) for v in connection_point(k, poses, x, i))
        steps.append(Step(number, sentence + ".", kind, adds, tuple(present), e.line, tuple(positions),
                          tuple(fixes), at, mover[0], host[0]))  # type: ignore[arg-type]

    connected = {end[0] for e in k.edges for end in (e.first, e.second)}
    load = None
    if load_id is not None:
        grams = float(load_g) if load_g is not None else _grams(k, load_id)
        load = (labels[load_id], grams)
    if rest_error is not None and k.end is not None:
        what = _the(labels[k.end[0]]) if k.end[0] in labels else "the target"
        message = f"At rest {what} is {rest_error[0]:.1f} mm and {rest_error[1]:.1f}° from where the program puts it"
        if tolerance is not None:
            message += f" (it asks for {tolerance[0]:g} mm and {tolerance[1]:g}°)"
        message += "; with the connections below fixed." if verdict == "held_if_fixed" else "."
    return BuildSheet(title=_title(program, text), verdict=verdict, message=message, parts=tuple(parts),
                      total_mass_g=total, load=load,
                      environment=tuple(_the(labels[p]) for p in fixed_env if p in connected),
                      scenery=tuple(_the(labels[p]) for p in fixed_env if p not in connected),
                      steps=tuple(steps), view=view, labels=labels, environment_ids=tuple(env_ids), load_id=load_id)
