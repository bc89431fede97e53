"""The knitter's labels on a patch layout and the knittability model that checks and completes them (seed 4.1.4:
"a patch-level knittability solver built on top of Z3 that not only validates the user's design but also assists
in the design process by automatically finishing partial designs with knittable completions", Fig. 4.4).

Labels, per patch: an orientation (the side of the patch's own grid its rows progress towards, see
``patch_grid``), a shaping (``none``, ``incdec``: increases and decreases, ``short-rows``), a lean for increases
and decreases (``even``: spread along the row, ``left``/``right``: stacked at one end, an apparent seam) and a
texture; per interior side: seam (enforced, forbidden, or free); and equal-count pairs of sides (symmetry).

Knittability, each rule a tracked assertion so an unsatisfiable labelling is explained by the rules in its unsat
core (the patches and sides they name):

* **sides** — where two patches meet without a seam, either one continues the other (its first row is worked
  into the other's last: the one is knit after the other), or both are worked side by side in the same rows, with
  their rows progressing the same way and lining up along the side. Anything else (two first rows, two last
  rows, a row end against a row) needs a seam: there is no way to make those loops from one yarn path.
* **order** — every patch has a start row ``t`` (in rows of quads), and a patch that continues another starts
  after the other's last row: the stitch dependency graph is acyclic exactly when such starts exist, so a loop
  of patches each continuing the next (a helix across patches) is unsatisfiable unless a seam cuts it.
* **tubes** — a patch whose grid wraps round (a tube) is worked in rounds: its rows go round it; rows along its
  length would come back to the first row.
* **short rows** — short rows turn inside the patch's rows; patches worked side by side with it share those rows,
  so they are short-rowed too (or the side between them is a seam).
* **equal counts** — two sides with equal stitch counts (or row counts) must both run along rows (or both along
  the row ends) so that the count means the same thing on both.
* **lean** — a lean places increases and decreases, so it needs ``incdec`` shaping.

The completion chooses each undecided shaping from the geometry (``shaping.py``): short rows where one side of the
patch is longer than the other along its wales (a bend, a heel), increases and decreases where its rows change
length, none where neither does — after the fewest seams, and never against a label the user set. The results say,
per patch, what the shaping does to the shape, and where the shape is lost, why (``LabelResult.shaping_notes``).

Where stitch counts must agree across a shared side after shaping is handled by generation (``stitches.py``),
which counts a shared side once for both patches; the 2-loops-per-stitch machine limit is checked there too.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from enum import IntEnum

import z3

from ..pattern.textures import TEXTURES, TextureError, parse_chart
from .patch_grid import ORIENTATIONS, Orientation, PatchLayout, Side
from .shaping import ShapingNeed, describe_shaping, shaping_need

__all__ = ["LABEL_RLIMIT", "LEANS", "ORIENTATIONS", "SHAPINGS", "LabelError", "LabelResult", "Labelling",
           "LabelsRequest", "LabellingTooComplex", "Lean", "Orientation", "PatchLabel", "PatchLabelRequest",
           "SeamRequest", "Shaping", "check_labelling", "complete_labelling", "parse_labelling", "side_role"]



class Shaping(IntEnum):
    """How a patch is shaped: not at all, by increases and decreases, or by short rows (Z3 sees the integer)."""

    NONE = 0
    INCDEC = 1
    SHORT_ROWS = 2

    @property
    def label(self) -> str:
        """As the labels document says it: ``none``, ``incdec``, ``short-rows``."""
        return SHAPINGS[self]


class Lean(IntEnum):
    """Where a patch's increases and decreases go: spread along the row, or stacked at its left or right end."""

    EVEN = 0
    LEFT = 1
    RIGHT = 2

    @property
    def label(self) -> str:
        """As the labels document says it: ``even``, ``left``, ``right``."""
        return LEANS[self]


#: the shapings' and leans' names in the labels document (index = the enum's value)
SHAPINGS = ("none", "incdec", "short-rows")
LEANS = ("even", "left", "right")
_SHORT = Shaping.SHORT_ROWS
_INCDEC = Shaping.INCDEC
_NONE = Shaping.NONE
#: most labels a request may carry (patches, sides, equal-count pairs): a layout has tens of patches
MAX_LABELS = 2000
#: Z3's work budget for one check or completion (its deterministic resource count, ``rlimit``, not seconds: the
#: answer does not depend on how fast or busy the machine is). The fixtures' completions take 2 000–140 000 (the
#: capsule's six patches the most, about 0.1 s of CPU); a labelling past it is refused as too complex rather than
#: holding a web thread for as long as Z3 likes.
LABEL_RLIMIT = 5_000_000


class LabelError(ValueError):
    """A labels document that does not fit the layout (an unknown patch or side, a bad value); ``where`` is the
    entry's path in the document (``("patches", 0, "patch")``), empty when no one entry is to blame."""

    def __init__(self, message: str, where: tuple[str | int, ...] = ()) -> None:
        super().__init__(message)
        self.where = where


class LabellingTooComplex(ValueError):
    """Z3 ran out of its work budget (``LABEL_RLIMIT``) before it could answer."""


@dataclass
class PatchLabel:
    """One patch's labels; None is "not decided"."""

    orientation: Orientation | None = None
    shaping: Shaping | None = None
    lean: Lean | None = None
    texture: str | None = None


@dataclass(frozen=True)
class PatchLabelRequest:
    """The labels a labels document gives one patch (by id), its shape checked by the schema
    (``knit.schemas.LabelsSchema``), its fit to a layout by :func:`parse_labelling`."""

    patch: int
    orientation: Orientation | None = None
    shaping: Shaping | None = None
    lean: Lean | None = None
    texture: str | None = None


@dataclass(frozen=True)
class SeamRequest:
    """A seam the labels document enforces (``seam``) or forbids on an interior side (either of its pair)."""

    side: int
    seam: bool


@dataclass(frozen=True)
class LabelsRequest:
    """A labels document, typed: what :func:`parse_labelling` checks against a layout."""

    patches: tuple[PatchLabelRequest, ...] = ()
    seams: tuple[SeamRequest, ...] = ()
    #: pairs of side ids with equal stitch (or row) counts
    equal_counts: tuple[tuple[int, int], ...] = ()
    #: the user's own textures, name → chart rows
    textures: dict[str, tuple[str, ...]] = field(default_factory=dict)


@dataclass
class Labelling:
    """Labels on a layout's patches and sides; None is "not decided" (the completion chooses)."""

    patches: dict[int, PatchLabel]
    #: interior side id (either of the pair) → seam enforced (True) or forbidden (False)
    seams: dict[int, bool] = field(default_factory=dict)
    #: pairs of side ids with equal stitch (or row) counts
    equal_counts: list[tuple[int, int]] = field(default_factory=list)
    #: the user's own textures, name → chart
    textures: dict[str, tuple[str, ...]] = field(default_factory=dict)


def parse_labelling(doc: LabelsRequest | None, layout: PatchLayout) -> Labelling:
    """A labels document checked against a layout: every patch and side it names must be there, every texture it
    uses known (the library's or its own, whose charts are read here).

    Parameters
    ----------
    doc : LabelsRequest or None
        The labels document, typed (None: no labels).
    layout : PatchLayout
        The layout the labels are for.

    Returns
    -------
    Labelling
        A label (maybe undecided) for every patch; the seams keyed by the lower side id of each interior pair.

    Raises
    ------
    LabelError
        Naming the entry (``where``: its path in the document, e.g. ``("patches", 0, "patch")``).
    """
    doc = doc or LabelsRequest()
    n_labels = len(doc.patches) + len(doc.seams) + len(doc.equal_counts)
    if n_labels > MAX_LABELS:
        raise LabelError(f"{n_labels} labels; at most {MAX_LABELS}")
    textures: dict[str, tuple[str, ...]] = {}
    for name, rows in doc.textures.items():
        try:
            textures[name[:40]] = parse_chart(list(rows), f"texture {name}")
        except TextureError as exc:
            raise LabelError(str(exc), ("textures", name)) from None
    n_patches = len(layout.grids)
    patches = {g.id: PatchLabel() for g in layout.grids}
    for k, item in enumerate(doc.patches):
        where = f"patches[{k}]"
        if not 0 <= item.patch < n_patches:
            raise LabelError(f"{where}: patch must be a patch id 0–{n_patches - 1}", ("patches", k, "patch"))
        if item.texture is not None and item.texture not in TEXTURES and item.texture not in textures:
            raise LabelError(f"{where}: no texture {item.texture!r}; there are "
                             f"{', '.join(sorted({*TEXTURES, *textures}))}", ("patches", k, "texture"))
        patches[item.patch] = PatchLabel(item.orientation, item.shaping, item.lean, item.texture)
    seams: dict[int, bool] = {}
    for k, s in enumerate(doc.seams):
        twin = layout.sides[s.side].twin if 0 <= s.side < len(layout.sides) else None
        if twin is None:
            raise LabelError(f"seams[{k}]: side must be the id of a side between two patches", ("seams", k, "side"))
        seams[min(s.side, twin)] = s.seam
    pairs = []
    for k, pair in enumerate(doc.equal_counts):
        if not all(0 <= s < len(layout.sides) for s in pair):
            raise LabelError(f"equal_counts[{k}]: give two side ids", ("equal_counts", k))
        pairs.append((pair[0], pair[1]))
    return Labelling(patches, seams, pairs, textures)


def side_role(label: int, orientation: int) -> str:
    """What a side facing ``label`` is for a patch whose rows progress towards ``orientation``: its first row
    (``bottom``), its last (``top``), or a row end (``wale``)."""
    if label == orientation:
        return "top"
    if label == (orientation + 2) % 4:
        return "bottom"
    return "wale"


def _progress_sign(label: int, orientation: int) -> int:
    """+1 when rows progress the way the patch's boundary runs (counter-clockwise) along a row-end side."""
    along = (label + 1) % 4  # the counter-clockwise direction of an edge facing `label`
    return 1 if along == orientation else -1


@dataclass
class LabelResult:
    """Whether a labelling is knittable; when it is, a complete knittable labelling (the completion) with the seams,
    pieces and each patch's start row; when not, the rules that contradict each other, in words."""

    sat: bool
    labelling: Labelling | None
    seams: list[int]
    pieces: list[list[int]]
    start_rows: dict[int, int]
    explanation: list[str]
    patches_named: list[int]
    seconds: float
    #: per patch, what its shaping does to its shape (a bend becoming short rows, rounds that shrink), and where the
    #: shape is lost, why (a check: of the shapings the user set; a completion: of every patch); empty when not
    #: knittable
    shaping_notes: list[str] = field(default_factory=list)

    def orientations(self) -> dict[int, int]:
        """Each patch's orientation in a complete labelling."""
        assert self.labelling is not None
        out: dict[int, int] = {}
        for p, lab in self.labelling.patches.items():
            if lab.orientation is None:
                raise ValueError(f"patch {p} has no orientation: complete the labelling first")
            out[p] = lab.orientation
        return out


class _Model:
    """The Z3 encoding of one layout (see the module docstring): variables, tracked rules, the user's labels."""

    def __init__(self, layout: PatchLayout, labels: Labelling, ctx: z3.Context) -> None:
        self.layout, self.labels, self.ctx = layout, labels, ctx
        self.o = {g.id: z3.Int(f"o{g.id}", ctx) for g in layout.grids}
        self.t = {g.id: z3.Int(f"t{g.id}", ctx) for g in layout.grids}
        self.sh = {g.id: z3.Int(f"sh{g.id}", ctx) for g in layout.grids}
        self.lean = {g.id: z3.Int(f"lean{g.id}", ctx) for g in layout.grids}
        self.pairs = layout.interior_pairs()
        self.seam = {a.id: z3.Bool(f"seam{a.id}", ctx) for a, _ in self.pairs}
        self.rules: dict[str, z3.BoolRef] = {}  # name → rule
        self.said: dict[str, str] = {}  # name → what it says, for explanations
        self.named: dict[str, list[int]] = {}
        self._build()

    def _rule(self, name: str, expr: z3.BoolRef, said: str, patches: list[int]) -> None:
        self.rules[name] = expr
        self.said[name] = said
        self.named[name] = patches

    def _allowed(self, pid: int) -> list[int]:
        g = self.layout.grids[pid]
        return [o for o in range(4) if not g.wraps_along_wale(o)]

    def _build(self) -> None:
        L = self.layout
        self.domain = []
        for g in L.grids:
            p = g.id
            allowed = self._allowed(p)
            self.domain += [z3.Or([self.o[p] == o for o in range(4)]), self.t[p] >= 0,
                            z3.And(self.sh[p] >= 0, self.sh[p] < len(SHAPINGS)),
                            z3.And(self.lean[p] >= 0, self.lean[p] < len(LEANS))]
            if len(allowed) < 4:
                self._rule(f"tube:{p}", z3.Or([self.o[p] == o for o in allowed]),
                           f"patch {p} is a tube: its rows must go round it (rows along its length would come back "
                           "to the first row)", [p])
            self._rule(f"lean:{p}", z3.Implies(self.lean[p] != 0, self.sh[p] == _INCDEC),
                       f"a lean on patch {p} places increases and decreases: it needs increase/decrease shaping", [p])
        for a, b in self.pairs:
            self._side_rules(a, b)
        for k, (s1, s2) in enumerate(self.labels.equal_counts):
            x, y = L.sides[s1], L.sides[s2]
            along = [z3.Or([self.o[side.patch] == o for o in range(4) if (side.label - o) % 2 == 0])
                     for side in (x, y)]
            self._rule(f"equal:{k}", along[0] == along[1],
                       f"sides {s1} and {s2} have equal counts: both must run along rows, or both along row ends",
                       sorted({x.patch, y.patch}))
        # the user's labels, tracked one by one so a contradiction names them
        self.user: dict[str, z3.BoolRef] = {}
        for p, lab in self.labels.patches.items():
            if lab.orientation is not None:
                self.user[f"orientation:{p}"] = self.o[p] == lab.orientation
                self.said[f"orientation:{p}"] = f"you set patch {p} to progress towards {ORIENTATIONS[lab.orientation]}"
                self.named[f"orientation:{p}"] = [p]
            if lab.shaping is not None:
                self.user[f"shaping:{p}"] = self.sh[p] == lab.shaping
                self.said[f"shaping:{p}"] = f"you set patch {p}'s shaping to {SHAPINGS[lab.shaping]}"
                self.named[f"shaping:{p}"] = [p]
            if lab.lean is not None:
                self.user[f"leanset:{p}"] = self.lean[p] == lab.lean
                self.said[f"leanset:{p}"] = f"you set patch {p}'s decreases to lean {LEANS[lab.lean]}"
                self.named[f"leanset:{p}"] = [p]
        for sid, seam in self.labels.seams.items():
            self.user[f"seam:{sid}"] = self.seam[sid] if seam else z3.Not(self.seam[sid])
            side = L.sides[sid]
            self.said[f"seam:{sid}"] = (f"you {'enforced' if seam else 'forbade'} a seam on side {sid} "
                                        f"(patches {side.patch}–{side.other})")
            self.named[f"seam:{sid}"] = sorted({side.patch, side.other or side.patch})

    def _side_rules(self, a: Side, b: Side) -> None:
        L = self.layout
        A, B = a.patch, b.patch
        ga, gb = L.grids[A], L.grids[B]
        ka = {int(q): k for k, q in enumerate(ga.quads)}
        kb = {int(q): k for k, q in enumerate(gb.quads)}
        cases, side_by_side = [], []
        for oa in self._allowed(A):
            for ob in (self._allowed(B) if A != B else [oa]):
                ra, rb = side_role(a.label, oa), side_role(b.label, ob)
                cond = z3.And(self.o[A] == oa, self.o[B] == ob) if A != B else self.o[A] == oa
                if ra == "top" and rb == "bottom":
                    ok = self.t[B] >= self.t[A] + ga.height(oa)
                elif ra == "bottom" and rb == "top":
                    ok = self.t[A] >= self.t[B] + gb.height(ob)
                elif ra == rb == "wale" and _progress_sign(a.label, oa) == -_progress_sign(b.label, ob):
                    rows_a, rows_b = ga.rows(oa), gb.rows(ob)
                    offsets = {int(rows_a[ka[q]]) - int(rows_b[kb[q2]]) for q, _, q2, _ in a.edges}
                    if len(offsets) == 1:
                        d = offsets.pop()
                        ok = self.t[B] - self.t[A] == d if A != B else z3.BoolVal(d == 0, self.ctx)
                        side_by_side.append(cond)
                    else:
                        ok = z3.BoolVal(False, self.ctx)
                else:
                    ok = z3.BoolVal(False, self.ctx)
                cases.append(z3.Implies(cond, ok))
        not_seamed = z3.Not(self.seam[a.id])
        self._rule(f"side:{a.id}", z3.Implies(not_seamed, z3.And(cases)),
                   f"patches {A} and {B} meet along side {a.id}: unless it is a seam, one must continue the "
                   "other's last row (and start after it), or both be worked side by side with their rows lined up",
                   sorted({A, B}))
        if side_by_side and A != B:
            self._rule(f"short:{a.id}", z3.Implies(z3.And(not_seamed, z3.Or(side_by_side)),
                                                   (self.sh[A] == _SHORT) == (self.sh[B] == _SHORT)),
                       f"patches {A} and {B} are worked side by side across side {a.id}: short rows in one need "
                       "short rows in the other (or a seam between them)", [A, B])

    def seam_cost(self) -> z3.ArithRef:
        return z3.Sum([z3.If(self.seam[a.id], len(a.edges), 0) for a, _ in self.pairs] or [z3.IntVal(0, self.ctx)])

    def result(self, m: z3.ModelRef, seconds: float) -> LabelResult:
        L = self.layout
        seams = sorted(a.id for a, _ in self.pairs if z3.is_true(m.eval(self.seam[a.id], model_completion=True)))
        patches = {}
        for g in L.grids:
            given = self.labels.patches.get(g.id) or PatchLabel()
            patches[g.id] = PatchLabel(Orientation(m.eval(self.o[g.id], model_completion=True).as_long()),
                                       Shaping(m.eval(self.sh[g.id], model_completion=True).as_long()),
                                       Lean(m.eval(self.lean[g.id], model_completion=True).as_long()),
                                       given.texture or "stockinette")
        # pieces: patches joined by sides that are not seams
        parent = {g.id: g.id for g in L.grids}

        def root(x: int) -> int:
            while parent[x] != x:
                parent[x] = parent[parent[x]]
                x = parent[x]
            return x

        for a, b in self.pairs:
            if a.id not in seams:
                parent[root(a.patch)] = root(b.patch)
        groups: dict[int, list[int]] = {}
        for g in L.grids:
            groups.setdefault(root(g.id), []).append(g.id)
        pieces = sorted(sorted(v) for v in groups.values())
        starts = {g.id: m.eval(self.t[g.id], model_completion=True).as_long() for g in L.grids}
        for piece in pieces:  # each piece's first row is row 0
            low = min(starts[p] for p in piece)
            for p in piece:
                starts[p] -= low
        done = Labelling(patches, {s: True for s in seams} | {a.id: False for a, _ in self.pairs if a.id not in seams},
                         list(self.labels.equal_counts), dict(self.labels.textures))
        return LabelResult(True, done, seams, pieces, starts, [], [], seconds)

    def unsat(self, core: list[str], seconds: float) -> LabelResult:
        names = sorted(core, key=lambda n: (n.split(":")[0] not in ("orientation", "seam", "shaping", "leanset"), n))
        patches = sorted({p for n in names for p in self.named.get(n, [])})
        return LabelResult(False, None, [], [], {}, [self.said[n] for n in names], patches, seconds)


def _too_complex(reason: str, rlimit: int) -> LabellingTooComplex:
    return LabellingTooComplex(f"the labelling is too complex to check within the solver's work budget ({rlimit:,} "
                               f"steps; Z3: {reason}): add seams or labels that decide more, or mesh with larger "
                               "patches")


def check_labelling(layout: PatchLayout, labels: Labelling, rlimit: int | None = None) -> LabelResult:
    """Whether ``labels`` can be completed to a knittable labelling: sat with one completion (not the fewest
    seams: see :func:`complete_labelling`), or unsat with the contradicting rules and labels (an unsat core).
    Raises :class:`LabellingTooComplex` when Z3 needs more than ``rlimit`` (default ``LABEL_RLIMIT``) to tell."""
    # a context of its own per call: Z3 is safe across threads only with one context each (the global one, shared,
    # failed with "not a valid ast" under two web threads), so checks run side by side without a process-wide lock
    return _check(layout, labels, z3.Context(), rlimit or LABEL_RLIMIT)


def _check(layout: PatchLayout, labels: Labelling, ctx: z3.Context, rlimit: int, notes: bool = True) -> LabelResult:
    t0 = time.perf_counter()
    model = _Model(layout, labels, ctx)
    s = z3.Solver(ctx=ctx)
    s.set("rlimit", rlimit)
    s.add(*model.domain)
    marks = {}
    for name, expr in {**model.rules, **model.user}.items():
        mark = z3.Bool(f"@{name}", ctx)
        marks[mark] = name
        s.add(z3.Implies(mark, expr))
    answer = s.check(list(marks))
    if answer == z3.sat:
        result = model.result(s.model(), time.perf_counter() - t0)
        if notes:
            result.shaping_notes = _shaping_notes(layout, labels, result, ctx, rlimit, completed=False)
            result.seconds = time.perf_counter() - t0
        return result
    if answer != z3.unsat:
        raise _too_complex(s.reason_unknown(), rlimit)
    core = [marks[c] for c in s.unsat_core()]
    return model.unsat(core, time.perf_counter() - t0)


def complete_labelling(layout: PatchLayout, labels: Labelling, rlimit: int | None = None) -> LabelResult:
    """A knittable completion of ``labels`` with the fewest seams (in quads of seam length); then the shaping the
    geometry asks for (:mod:`.shaping`): first the fewest patches whose shape is lost (a longer side without short
    rows, rows that change length without increases and decreases), then the fewest patches shaped otherwise than
    asked, then the fewest short-rowed patches (a hat can be knit in shrinking rounds or sideways in short rows:
    the rounds are less work), then no lean; or, when there is none, the explanation of :func:`check_labelling`.
    The user's own labels are kept as they are (they are hard constraints); :attr:`LabelResult.shaping_notes` says
    what each patch's shaping does, and where the shape is lost, why.
    Raises :class:`LabellingTooComplex` when the check or the optimisation needs more than ``rlimit`` of work."""
    return _complete(layout, labels, z3.Context(), rlimit or LABEL_RLIMIT)


def _complete(layout: PatchLayout, labels: Labelling, ctx: z3.Context, rlimit: int,
              notes: bool = True) -> LabelResult:
    t0 = time.perf_counter()
    checked = _check(layout, labels, ctx, rlimit, notes=False)
    if not checked.sat:
        return checked
    model = _Model(layout, labels, ctx)
    opt = z3.Optimize(ctx=ctx)
    opt.set("rlimit", rlimit)
    opt.add(*model.domain, *model.rules.values(), *model.user.values())
    opt.minimize(model.seam_cost())
    # the shape each orientation asks for: seams come first (a seam is sewn by hand; the fewest-seams guarantee
    # stands), and the user's labels are constraints, so this only chooses among what is left to choose
    lost, other, zero = [], [], z3.IntVal(0, ctx)
    for g in layout.grids:
        p = g.id
        for o in model._allowed(p):
            need = shaping_need(layout, p, o)
            here = model.o[p] == o
            other.append(z3.If(z3.And(here, model.sh[p] != SHAPINGS.index(need.wanted)), 1, 0))
            # two ways to lose a shape, counted apart: a patch that cannot have its short rows (a neighbour worked
            # beside it refuses them) still keeps its rows' lengths with increases and decreases, not none
            if need.needs_short_rows:
                lost.append(z3.If(z3.And(here, model.sh[p] != _SHORT), 1, 0))
            if need.course_changes:  # short rows follow the rows' lengths as increases and decreases do
                lost.append(z3.If(z3.And(here, model.sh[p] == _NONE), 1, 0))
    opt.minimize(z3.Sum(lost) if lost else zero)
    opt.minimize(z3.Sum(other) if other else zero)
    opt.minimize(z3.Sum([z3.If(model.sh[g.id] == _SHORT, 1, 0) for g in layout.grids]))
    opt.minimize(z3.Sum([z3.If(model.lean[g.id] == 0, 0, 1) for g in layout.grids]))
    opt.minimize(z3.Sum(list(model.t.values())))  # compact start rows (they only order the patches)
    answer = opt.check()
    if answer == z3.unknown:
        raise _too_complex(opt.reason_unknown(), rlimit)
    if answer != z3.sat:  # cannot happen after a sat check; said rather than assumed
        raise RuntimeError("the completion found no labelling although the check did")
    result = model.result(opt.model(), time.perf_counter() - t0)
    if notes:
        result.shaping_notes = _shaping_notes(layout, labels, result, ctx, rlimit, completed=True)
        result.seconds = time.perf_counter() - t0
    return result


def _side_by_side(layout: PatchLayout, result: LabelResult, p: int) -> list[int]:
    """The patches worked side by side with ``p`` in ``result`` (a row-end side each, not a seam): they share its
    rows, so short rows in one are short rows in the other."""
    orient = result.orientations()
    out = set()
    for a, b in layout.interior_pairs():
        if a.id in result.seams or a.patch == b.patch or p not in (a.patch, b.patch):
            continue
        if side_role(a.label, orient[a.patch]) == side_role(b.label, orient[b.patch]) == "wale":
            out.add(b.patch if a.patch == p else a.patch)
    return sorted(out)


def _why_no_short_rows(layout: PatchLayout, labels: Labelling, result: LabelResult, p: int, ctx: z3.Context,
                       rlimit: int) -> str:
    """Why the completion left out the short rows ``p`` asks for: the user's labels they contradict (the unsat
    core of the same labels with short rows on ``p``), or the seams they would need beyond the fewest."""
    trial = Labelling({**labels.patches, p: PatchLabel(**{**vars(labels.patches.get(p) or PatchLabel()),
                                                         "shaping": _SHORT})},
                      dict(labels.seams), list(labels.equal_counts), dict(labels.textures))
    checked = _check(layout, trial, ctx, rlimit, notes=False)
    mine = f"you set patch {p}'s shaping to short-rows"  # the trial's own label, not a reason
    if not checked.sat:
        return "short rows there contradict: " + "; ".join(e for e in checked.explanation if e != mine)
    done = _complete(layout, trial, ctx, rlimit, notes=False)
    extra = sorted(set(done.seams) - set(result.seams))
    if extra:
        return (f"short rows there need a seam on side{'s' if len(extra) > 1 else ''} "
                f"{', '.join(map(str, extra))}, and the completion keeps the fewest seams: enforce "
                f"{'them' if len(extra) > 1 else 'it'} to keep the shape")
    return "another patch's shape weighed against it"


def _shaping_notes(layout: PatchLayout, labels: Labelling, result: LabelResult, ctx: z3.Context, rlimit: int,
                   completed: bool) -> list[str]:
    """One sentence per patch: what its shaping does to its shape (:func:`.shaping.describe_shaping`) and, where
    the shape is lost, why. A completion speaks of every patch's shaping (chosen or the user's); a check of the
    user's shapings, and of the shaping an undecided patch asks for where it asks for one."""
    assert result.labelling is not None
    orient = result.orientations()
    out = []
    for g in layout.grids:
        p = g.id
        given = labels.patches.get(p) or PatchLabel()
        need: ShapingNeed = shaping_need(layout, p, orient[p])
        sh = result.labelling.patches[p].shaping if completed else given.shaping
        name = None if sh is None else SHAPINGS[sh]
        if name is None and need.wanted == "none":
            continue  # a check of a straight patch nobody has shaped: nothing to say
        # a check's orientation, where the user set none, is one the solver found: the words depend on it
        where = f"patch {p}"
        if not completed and given.orientation is None:
            where += f" (rows towards {ORIENTATIONS[orient[p]]})"
        text = f"{where}: {describe_shaping(need, name)}"
        lost_short = need.needs_short_rows and name not in (None, "short-rows")
        lost_course = not need.needs_short_rows and need.course_changes and name == "none"
        if (lost_short or lost_course) and given.shaping is not None:
            text += f" (you set its shaping to {name})"
        elif lost_short:
            text += f" ({_why_no_short_rows(layout, labels, result, p, ctx, rlimit)})"
        elif name == "short-rows" and not need.needs_short_rows and given.shaping is None:
            beside = [q for q in _side_by_side(layout, result, p)
                      if result.labelling.patches[q].shaping == _SHORT]
            if beside:
                text += (f" (it is worked side by side with patch{'es' if len(beside) > 1 else ''} "
                         f"{', '.join(map(str, beside))}, whose short rows it shares)")
        out.append(text)
    return out
