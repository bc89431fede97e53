"""An assembly as a kinematic tree with loop closures: part poses from connector parameters, and the
residuals (target pose, loop closure) with their exact Jacobians.

Built from a parsed :class:`~ecofab.hacks.fabhal.AssemblyProgram`: start environments are fixed; every
``connect`` that brings in a new part is a tree edge (the new part hangs from the placed one), every
``connect`` between two placed parts closes a loop. For a tree edge with the placed primitive p (on part
P) and the new one c (on part Q): Q = P·B_p·C_p(q_p)·A·C_c(q_c)⁻¹·B_c⁻¹ (A: the pair's alignment). A loop
edge (first, second) asks P1·B1·C1·A = P2·B2·C2. Lengths mm, angles degrees.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .connectivity import alignment
from .fabhal import AssemblyProgram
from .library import PartSpec, load_library, resolve_part
from .primitives import Dof, Primitive, arc_connectors, batched_connectors, batched_kind, rod_connectors, shape_arrays
from .transforms import frame

__all__ = ["Kinematics", "KinematicsError", "ROTATION_SCALE_MM"]

#: rotation differences are weighed as displacements at this distance (mm) from the connector
ROTATION_SCALE_MM = 20.0


class KinematicsError(ValueError):
    """An assembly that cannot be made into a tree from its fixed environments (a part hangs from nothing)."""


@dataclass
class _Node:
    id: str
    prims: dict[str, Primitive]
    mass: float  # grams
    com: np.ndarray
    fixed: bool = False
    pose: np.ndarray = field(default_factory=lambda: np.eye(4))
    spec: PartSpec | None = None


@dataclass
class _Edge:
    first: tuple[str, str]  # (part id, primitive name): the placed / first-named primitive
    second: tuple[str, str]
    flip: bool
    fixed_joint: bool
    loop: bool
    sl_first: slice = field(default_factory=lambda: slice(0, 0))
    sl_second: slice = field(default_factory=lambda: slice(0, 0))
    line: int | None = None


def _inv(m: np.ndarray) -> np.ndarray:
    out = np.eye(4)
    r = m[:3, :3].T
    out[:3, :3] = r
    out[:3, 3] = -r @ m[:3, 3]
    return out


def _inv_batch(m: np.ndarray) -> np.ndarray:
    """Inverses of a stack of rigid transforms, (k, 4, 4)."""
    out = np.zeros_like(m)
    rt = np.swapaxes(m[:, :3, :3], 1, 2)
    out[:, :3, :3] = rt
    out[:, :3, 3] = -(rt @ m[:, :3, 3:4])[:, :, 0]
    out[:, 3, 3] = 1.0
    return out


class _PartJacobians(dict):
    """d pose / dx per part, (n, 4, 4), computed when first asked for: a solver step needs the target's and the
    loop parts' only, and building all of them was a third of an evaluation on the reading nook."""

    def __init__(self, pose: dict[str, np.ndarray], twist: np.ndarray, moved_by: dict[str, np.ndarray]) -> None:
        super().__init__()
        self.pose, self.twist, self.moved_by = pose, twist, moved_by

    def __missing__(self, pid: str) -> np.ndarray:
        j = np.zeros((len(self.twist), 4, 4))
        rows = self.moved_by[pid]
        if len(rows):
            j[rows] = self.twist[rows] @ self.pose[pid]
        self[pid] = j
        return j


class Kinematics:
    """Poses and residuals of an assembly as functions of the stacked connector parameters x."""

    def __init__(self, program: AssemblyProgram, library: dict[str, PartSpec] | None = None) -> None:
        lib = library or load_library()
        self.nodes: dict[str, _Node] = {}
        for p in program.parts:
            if "type" in p:
                spec = resolve_part(lib, p["type"], p.get("params"))
                self.nodes[p["id"]] = _Node(p["id"], dict(spec.primitives), spec.mass_g, np.array(spec.com), spec=spec)
        # lone primitives (a rod as the "door") are parts of their own, massless
        from .primitives import make_primitive

        for p in program.parts:
            if "primitive" in p:
                shape = {k: v for k, v in p["shape"].items() if isinstance(v, (int, float)) and not isinstance(v, bool)}
                flags = {k: p["shape"][k] for k in ("is_open", "is_open_for_connect") if k in p["shape"]}
                self.nodes[p["id"]] = _Node(p["id"], {p["id"]: make_primitive(p["primitive"], shape, name=p["id"],
                                                                             **flags)}, 0.0, np.zeros(3))
        self.env_members = {e["id"]: e["members"] for e in program.environments}
        for s in program.starts:
            self._fix(s)
        self.edges: list[_Edge] = []
        placed = {n for n, node in self.nodes.items() if node.fixed}
        for c in program.connections:
            a, b = self._resolve(c["a"]), self._resolve(c["b"])
            if a[0] in placed and b[0] in placed:
                self.edges.append(_Edge(a, b, c["alignment"] == "flip", c["is_fixed"], True, line=c.get("line")))
            elif a[0] in placed or b[0] in placed:
                first, second = (a, b) if a[0] in placed else (b, a)
                self.edges.append(_Edge(first, second, c["alignment"] == "flip", c["is_fixed"], False,
                                        line=c.get("line")))
                placed.add(second[0])
            else:
                raise KinematicsError(f"line {c.get('line')}: connect({c['a']}, {c['b']}) joins two parts that hang "
                                      "from nothing yet; connect one of them to the assembly first")
        self.end = self._resolve_target(program.end) if program.end else None
        # end_with(ENV) targets the frame of the environment's first primitive, as end_with(ENV.prim) does:
        # fitting the part frame instead put the soap bottle 138 mm off (1.6 mm this way)
        self.end_is_part = False
        end = program.end or {}
        #: the program's own target tolerance (None: the solver's default) and the target object's weight
        self.tolerance_mm: float | None = end.get("tolerance_mm")
        self.tolerance_deg: float | None = end.get("tolerance_deg")
        self.load_g: float | None = None
        if end.get("load_g") is not None:
            self.set_load(end["load_g"])

        self.target = frame(program.end["frame"]["pos"], program.end["frame"]["rot"]) if program.end and \
            program.end.get("frame") else None
        dofs: list[Dof] = []
        for e in self.edges:
            for side in ("first", "second"):
                pid, pname = getattr(e, side)
                d = self.nodes[pid].prims[pname].dofs()
                setattr(e, f"sl_{side}", slice(len(dofs), len(dofs) + len(d)))
                dofs += d
        self.dofs = dofs
        self.lo = np.array([d.lo for d in dofs])
        self.hi = np.array([d.hi for d in dofs])
        self.x0 = np.array([d.default for d in dofs])
        self.unbounded = np.array([d.kind == "unbounded" for d in dofs])

    def set_load(self, grams: float) -> None:
        """The target object weighs ``grams`` (a full mug rather than the library's empty one)."""
        self.load_g = float(grams)
        if self.end is not None and not self.nodes[self.end[0]].fixed:
            self.nodes[self.end[0]].mass = self.load_g

    def dof_owner(self, i: int) -> tuple[str, str]:
        """(part id, primitive name) whose connection parameter x[i] is."""
        for e in self.edges:
            if e.sl_first.start <= i < e.sl_first.stop:
                return e.first
            if e.sl_second.start <= i < e.sl_second.stop:
                return e.second
        raise IndexError(f"no connection parameter {i}")

    # --- building ------------------------------------------------------------------------------------

    def _resolve(self, ref: str) -> tuple[str, str]:
        head, _, tail = ref.partition(".")
        if head in self.env_members:
            members = self.env_members[head]
            if tail in members and members[tail] in self.nodes and tail not in self.nodes[members[tail]].prims:
                pid = members[tail]
                return pid, next(iter(self.nodes[pid].prims))  # a lone primitive in the environment
            for pid in members.values():
                if tail in self.nodes[pid].prims:
                    return pid, tail
            raise KinematicsError(f"{ref}: environment {head} has no primitive {tail!r}")
        if head in self.nodes:
            node = self.nodes[head]
            name = tail or next(iter(node.prims))
            if name not in node.prims:
                raise KinematicsError(f"{ref}: {head} has no primitive {name!r}")
            return head, name
        raise KinematicsError(f"{ref}: no such part")

    def _resolve_target(self, entry: dict[str, Any]) -> tuple[str, str]:
        ref = entry["ref"]
        if ref in self.env_members:  # a whole environment: its (first) part's first primitive
            pid = next(iter(self.env_members[ref].values()))
            return pid, next(iter(self.nodes[pid].prims))
        return self._resolve(ref)

    def _fix(self, start: dict[str, Any]) -> None:
        ref = start["ref"]
        pose = frame(start["frame"]["pos"], start["frame"]["rot"]) if start.get("frame") else np.eye(4)
        head, _, tail = ref.partition(".")
        members = self.env_members.get(head, {})
        for pid in members.values():
            self.nodes[pid].fixed = True
            self.nodes[pid].mass = 0.0
        if tail and members:
            pid, pname = self._resolve(ref)
            node = self.nodes[pid]
            if len(node.prims) == 1:
                node.pose = pose
            else:  # one primitive of a multi-primitive environment is placed: the part follows
                node.pose = pose @ _inv(node.prims[pname].base)
            return
        for pid in members.values() or [head]:
            self.nodes[pid].fixed = True
            self.nodes[pid].pose = pose

    # --- forward kinematics ----------------------------------------------------------------------------

    def poses(self, x: np.ndarray, with_jacobian: bool = False) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
        """World pose of every part; with ``with_jacobian``, d pose / dx as (n, 4, 4) per part.

        The last answer is kept: a solver asks for the target and the loop residuals (and their Jacobians) at
        the same x, and the chain is the expensive part. Callers must not modify what is returned.
        """
        key = np.asarray(x, dtype=float).tobytes()
        cached = getattr(self, "_last_poses", None)
        if cached is not None and cached[0] == key and (cached[1] or not with_jacobian):
            return cached[2], cached[3]
        out = self._poses(np.asarray(x, dtype=float), with_jacobian)
        self._last_poses = (key, with_jacobian, *out)
        return out

    def _plan(self) -> dict[str, Any]:
        """What forward kinematics needs, built once (the assembly does not change): every connection's two
        sides grouped by connector kind for batched evaluation, the alignments, the tree order, and per part
        the parameters that move it (those of every tree edge on its path to a fixed root)."""
        plan = self.__dict__.get("_plan_cache")
        if plan is not None:
            return plan
        sides = []  # (edge index, side, primitive, first parameter index)
        for ei, e in enumerate(self.edges):
            for side, end, sl in (("first", e.first, e.sl_first), ("second", e.second, e.sl_second)):
                sides.append((ei, side, self.nodes[end[0]].prims[end[1]], sl.start))
        arc = [i for i, (_, _, p, _) in enumerate(sides) if p.type in ("Hook", "Ring") and p.variant != "Ctl"]
        rod = [i for i, (_, _, p, _) in enumerate(sides) if p.type == "Rod" and p.variant != "Ctl"]
        rest = [i for i in range(len(sides)) if i not in set(arc) | set(rod)]
        groups: dict[str, list[int]] = {}
        for i in rest:
            kind = batched_kind(sides[i][2])
            if kind is not None:
                groups.setdefault(kind, []).append(i)
        other = [i for i in rest if batched_kind(sides[i][2]) is None]

        def prims_of(ids: list[int]) -> list[Primitive]:
            return [sides[i][2] for i in ids]

        arc_p = prims_of(arc)
        rod_p = prims_of(rod)
        plan = {
            "n_sides": len(sides),
            "arc": np.array(arc, dtype=int), "arc_theta": np.array([sides[i][3] for i in arc], dtype=int),
            "arc_flex": np.array([p.variant == "Flex" for p in arc_p], dtype=bool),
            "arc_rho": np.array([p.shape["arc_radius"] - p.shape["thickness"] for p in arc_p]),
            "arc_base": np.array([p.base for p in arc_p]).reshape(-1, 4, 4),
            "rod": np.array(rod, dtype=int), "rod_t": np.array([sides[i][3] for i in rod], dtype=int),
            "rod_len": np.array([p.shape["length"] for p in rod_p]),
            "rod_r": np.array([p.shape["radius"] for p in rod_p]),
            "rod_base": np.array([p.base for p in rod_p]).reshape(-1, 4, 4),
            # the other kinds, one batch per kind: (sides, their parameter indices (k, n), shapes, bases)
            "batched": [(kind, np.array(ids, dtype=int),
                         np.array([sides[i][3] for i in ids], dtype=int)[:, None]
                         + np.arange(sides[ids[0]][2].n_dofs)[None, :],
                         shape_arrays(kind, prims_of(ids)), np.array([p.base for p in prims_of(ids)]))
                        for kind, ids in sorted(groups.items())],
            "other": [(i, sides[i][2], sides[i][3]) for i in other],
            "align": np.array([alignment(self.nodes[e.first[0]].prims[e.first[1]],
                                         self.nodes[e.second[0]].prims[e.second[1]], e.flip)
                               for e in self.edges]).reshape(-1, 4, 4),
        }
        tree = [i for i, e in enumerate(self.edges) if not e.loop]
        moved_by: dict[str, list[int]] = {pid: [] for pid in self.nodes}
        for i in tree:  # placement order: a parent's list is complete before its children copy it
            e = self.edges[i]
            own = list(range(e.sl_first.start, e.sl_first.stop)) + list(range(e.sl_second.start, e.sl_second.stop))
            moved_by[e.second[0]] = moved_by[e.first[0]] + own
        plan["tree"] = tree
        plan["moved_by"] = {p: np.array(sorted(v), dtype=int) for p, v in moved_by.items()}
        # per parameter of a tree edge: its edge's position in the tree list and which side it is on
        tp_param, tp_edge, tp_second = [], [], []
        for t, i in enumerate(tree):
            e = self.edges[i]
            for sl, second in ((e.sl_first, False), (e.sl_second, True)):
                for k in range(sl.start, sl.stop):
                    tp_param.append(k)
                    tp_edge.append(t)
                    tp_second.append(second)
        plan["tp_param"] = np.array(tp_param, dtype=int)
        plan["tp_edge"] = np.array(tp_edge, dtype=int)
        plan["tp_second"] = np.array(tp_second, dtype=bool)
        self.__dict__["_plan_cache"] = plan
        return plan

    def _frames(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Every connection side's connector frame in its part (base·C(q)), (2·edges, 4, 4), side 2i the first
        of edge i; and d(frame)/dx_k for every parameter k, (n, 4, 4) — each parameter belongs to one side.
        Each connector kind is evaluated in one vectorised pass (a Python call per connection was most of an
        evaluation)."""
        plan = self._plan()
        frames = np.zeros((plan["n_sides"], 4, 4))
        dframes = np.zeros((len(x), 4, 4))
        if len(plan["arc"]):
            theta_at, flex = plan["arc_theta"], plan["arc_flex"]
            phi = np.where(flex, x[np.where(flex, theta_at + 1, 0)], 90.0)
            c, d_theta, d_phi = arc_connectors(plan["arc_rho"], x[theta_at], phi)
            base = plan["arc_base"]
            frames[plan["arc"]] = base @ c
            dframes[theta_at] = base @ d_theta
            if flex.any():
                dframes[theta_at[flex] + 1] = base[flex] @ d_phi[flex]
        if len(plan["rod"]):
            t_at = plan["rod_t"]
            c, d_t, d_phi = rod_connectors(plan["rod_len"], plan["rod_r"], x[t_at], x[t_at + 1])
            base = plan["rod_base"]
            frames[plan["rod"]] = base @ c
            dframes[t_at] = base @ d_t
            dframes[t_at + 1] = base @ d_phi
        for kind, ids, at, shape, base in plan["batched"]:
            c, d = batched_connectors(kind, shape, x[at])
            frames[ids] = base @ c
            dframes[at] = base[:, None] @ d
        for i, prim, start in plan["other"]:
            c, dc = prim.connector(x[start:start + prim.n_dofs])
            frames[i] = prim.base @ c
            if len(dc):
                dframes[start:start + len(dc)] = prim.base @ dc
        return frames, dframes

    def _poses(self, x: np.ndarray, with_jacobian: bool) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
        """Forward kinematics over the tree; the Jacobian through world twists.

        A parameter q_k of a tree edge moves the child part and everything below it rigidly: for any part D
        below, dD/dq_k = W_k·D with the world twist W_k = (dChild/dq_k)·Child⁻¹. So one 4×4 per parameter
        serves every part downstream (the product-rule chain per part cost 10× more on the reading nook).
        """
        n = len(x)
        plan = self._plan()
        frames, dframes = self._frames(x)
        self._last_frames = (x.tobytes(), frames, dframes)
        tree = plan["tree"]
        pose = {k: v.pose.copy() for k, v in self.nodes.items() if v.fixed}
        first = frames[[2 * i for i in tree]]
        second = frames[[2 * i + 1 for i in tree]]
        second_inv = _inv_batch(second)
        relative = first @ plan["align"][tree] @ second_inv
        parents = np.zeros((len(tree), 4, 4))
        children = np.zeros((len(tree), 4, 4))
        for t, i in enumerate(tree):
            e = self.edges[i]
            parents[t] = pose[e.first[0]]
            children[t] = pose[e.second[0]] = parents[t] @ relative[t]
        jac: dict[str, np.ndarray] = {}
        if with_jacobian:
            twist = np.zeros((n, 4, 4))
            k, t, on_second = plan["tp_param"], plan["tp_edge"], plan["tp_second"]
            if len(k):
                # first side: parent·dMf·Mf⁻¹·parent⁻¹; second side: −child·dMs·Ms⁻¹·child⁻¹
                left = np.where(on_second[:, None, None], children[t], parents[t])
                own = np.where(on_second[:, None, None], second[t], first[t])
                right = _inv_batch(own) @ _inv_batch(left)
                sign = np.where(on_second, -1.0, 1.0)[:, None, None]
                twist[k] = sign * (left @ dframes[k] @ right)
            jac = _PartJacobians(pose, twist, plan["moved_by"])
        return pose, jac

    def gravity(self, x: np.ndarray, parts: list[str]) -> tuple[float, np.ndarray]:
        """Σ mass × height of the centres of mass of ``parts`` (g·mm) and its gradient over x, through the
        twists: d/dx_k = (W_k · Σ_{parts k moves} m·c)_z, with no per-part Jacobian."""
        pose, jac = self.poses(x, True)
        plan = self._plan()
        weighted = {p: self.nodes[p].mass * (pose[p] @ np.append(self.nodes[p].com, 1.0)) for p in parts}
        energy = float(sum(w[2] for w in weighted.values()))
        sums = np.zeros((len(x), 4))
        for p, w in weighted.items():
            rows = plan["moved_by"][p]
            if len(rows):
                sums[rows] += w
        twist = jac.twist if isinstance(jac, _PartJacobians) else np.zeros((len(x), 4, 4))
        return energy, np.einsum("kj,kj->k", twist[:, 2, :], sums)

    def _side_frames(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        cached = getattr(self, "_last_frames", None)
        if cached is not None and cached[0] == x.tobytes():
            return cached[1], cached[2]
        frames, dframes = self._frames(x)
        self._last_frames = (x.tobytes(), frames, dframes)
        return frames, dframes

    # --- residuals ----------------------------------------------------------------------------------

    @staticmethod
    def _frame_residual(m1: np.ndarray, m2: np.ndarray) -> np.ndarray:
        """12 numbers: position difference (mm) and rotation difference scaled to mm."""
        return np.concatenate([m1[:3, 3] - m2[:3, 3], ROTATION_SCALE_MM * (m1[:3, :3] - m2[:3, :3]).ravel()])

    def loop_residual(self, x: np.ndarray, with_jacobian: bool = False) -> tuple[np.ndarray, np.ndarray | None]:
        """Stacked loop-closure residuals (12 per loop edge) and their Jacobian (12·loops × n)."""
        x = np.asarray(x, dtype=float)
        pose, jac = self.poses(x, with_jacobian)
        frames, dframes = self._side_frames(x)
        aligns = self._plan()["align"]
        res, rows = [], []
        n = len(x)
        for i, e in enumerate(self.edges):
            if not e.loop:
                continue
            mf, ms, a = frames[2 * i], frames[2 * i + 1], aligns[i]
            dmf, dms = dframes[e.sl_first], dframes[e.sl_second]
            w1 = pose[e.first[0]] @ mf @ a
            w2 = pose[e.second[0]] @ ms
            res.append(self._frame_residual(w1, w2))
            if with_jacobian:
                d1 = jac[e.first[0]] @ mf @ a
                d2 = jac[e.second[0]] @ ms
                for k, dm in zip(range(e.sl_first.start, e.sl_first.stop), dmf, strict=True):
                    d1[k] += pose[e.first[0]] @ dm @ a
                for k, dm in zip(range(e.sl_second.start, e.sl_second.stop), dms, strict=True):
                    d2[k] += pose[e.second[0]] @ dm
                dd = d1 - d2
                rows.append(np.hstack([dd[:, :3, 3], ROTATION_SCALE_MM * dd[:, :3, :3].reshape(n, 9)]).T)
        r = np.concatenate(res) if res else np.zeros(0)
        if not with_jacobian:
            return r, None
        return r, (np.vstack(rows) if rows else np.zeros((0, n)))

    def target_residual(self, x: np.ndarray, with_jacobian: bool = False) -> tuple[np.ndarray, np.ndarray | None]:
        """The end primitive's frame against the target, and its Jacobian.

        Position (mm) always; orientation only up to the primitive's own symmetry (reference §5.4, done on
        axes rather than Euler components): a rod, tube or ring only fixes its axis up to sign, a hemisphere its
        axis, a surface or clip its frame up to a half turn about its normal, an edge up to a half turn about y.
        """
        if self.end is None or self.target is None:
            return np.zeros(0), (np.zeros((0, len(x))) if with_jacobian else None)
        pose, jac = self.poses(x, with_jacobian)
        pid, pname = self.end
        prim = self.nodes[pid].prims[pname]
        base = np.eye(4) if self.end_is_part else prim.base
        w = pose[pid] @ base
        t = self.target
        s = ROTATION_SCALE_MM
        kind = prim.type

        def rot_part(m: np.ndarray, tr: np.ndarray) -> np.ndarray:
            return s * (m[:3, :3] - tr).ravel()

        if kind in ("Rod", "Tube", "Ring", "Hemisphere"):
            axis = 0 if kind == "Ring" else 2
            sign = 1.0 if kind == "Hemisphere" or w[:3, axis] @ t[:3, axis] >= 0 else -1.0
            r = np.concatenate([w[:3, 3] - t[:3, 3], s * (w[:3, axis] - sign * t[:3, axis])])
            if not with_jacobian:
                return r, None
            dw = jac[pid] @ base
            return r, np.hstack([dw[:, :3, 3], s * dw[:, :3, axis]]).T
        copies = [np.eye(3)]
        if kind in ("Surface", "Clip"):
            copies.append(np.diag([-1.0, -1.0, 1.0]))  # half turn about z
        elif kind == "Edge":
            copies.append(np.diag([-1.0, 1.0, -1.0]))  # half turn about y
        tr = min((t[:3, :3] @ c for c in copies), key=lambda m: np.linalg.norm(w[:3, :3] - m))
        r = np.concatenate([w[:3, 3] - t[:3, 3], rot_part(w, tr)])
        if not with_jacobian:
            return r, None
        dw = jac[pid] @ base
        return r, np.hstack([dw[:, :3, 3], s * dw[:, :3, :3].reshape(len(x), 9)]).T
