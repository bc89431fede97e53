"""Pictures of a build sheet's steps, drawn on the server from the same display meshes the 3-D page shows.

Each picture is the fixture after one step: the parts placed so far at their rest-pose frames, flat-shaded and
painted far to near (painter's algorithm over triangles: the meshes are small, and Pillow fills a triangle in C),
from the sheet's one camera (:class:`~ecofab.hacks.build_sheet.View`, orthographic), framed on the whole finished
fixture so that the pictures line up. The fixed environment is drawn lighter and cut away where it would stand
between the eye and the fixture; the part added in the step is orange and its connection ringed.
"""

from __future__ import annotations

import functools
import io

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from .build_sheet import BuildSheet
from .kinematics import Kinematics
from .tolerances import DEGENERATE_DET, DEGENERATE_NORMAL_MM2, FLAT_EDGE_PX

__all__ = ["PICTURE_SIZE", "render_step_pictures"]

#: the picture's size in pixels (drawn at SUPERSAMPLE times this and scaled down: smooth edges)
PICTURE_SIZE = (720, 540)
SUPERSAMPLE = 2
#: a part's mesh is simplified to at most this many triangles for a picture a few centimetres wide on paper
MAX_PICTURE_FACES = 1500
#: the margin round the fixture, as a fraction of the picture
MARGIN = 0.07

BACKGROUND = (255, 255, 255)
ENVIRONMENT = np.array([192, 199, 208])
PLACED = np.array([112, 132, 158])
LOAD = np.array([128, 160, 118])
ADDED = np.array([236, 112, 24])
MARK = (200, 30, 30)


@functools.lru_cache(maxsize=128)
def _simplified(vertices: bytes, faces: bytes, n_faces: int) -> tuple[np.ndarray, np.ndarray]:
    v = np.frombuffer(vertices, dtype=np.float64).reshape(-1, 3)
    f = np.frombuffer(faces, dtype=np.int64).reshape(-1, 3)
    if n_faces > MAX_PICTURE_FACES:
        import fast_simplification  # the same quadric collapse the shipped meshes were decimated with

        vs, fs = fast_simplification.simplify(v.astype(np.float32), f.astype(np.int32),
                                              target_reduction=1.0 - MAX_PICTURE_FACES / n_faces)
        if len(fs):
            return np.asarray(vs, dtype=np.float64), np.asarray(fs, dtype=np.int64)
    return v, f


def _part_meshes(k: Kinematics) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Every part's display mesh (as ``GET …/scene.glb`` builds it), simplified: vertices (n, 3) mm in the part
    frame, faces (m, 3)."""
    from .display_mesh import display_mesh

    out = {}
    for pid, node in k.nodes.items():
        mesh = display_mesh(node.spec.name if node.spec else None, node.prims,
                            node.spec.own_mesh if node.spec else None)
        v = np.ascontiguousarray(mesh.vertices, dtype=np.float64)
        f = np.ascontiguousarray(mesh.faces, dtype=np.int64)
        out[pid] = _simplified(v.tobytes(), f.tobytes(), len(f))
    return out


class _Buffers:
    """A picture being drawn: depth (h·w,) mm, colour (h·w, 3) and which part (h·w,) per pixel."""

    def __init__(self, w: int, h: int) -> None:
        self.w, self.h = w, h
        self.z = np.full(w * h, np.inf)
        self.colour = np.full((w * h, 3), BACKGROUND, dtype=np.uint8)
        self.part = np.full(w * h, -1, dtype=np.int64)

    def copy(self) -> _Buffers:
        out = _Buffers.__new__(_Buffers)
        out.w, out.h, out.z, out.colour, out.part = self.w, self.h, self.z.copy(), self.colour.copy(), self.part.copy()
        return out

    def draw(self, fragments: tuple[np.ndarray, np.ndarray, np.ndarray], colour: np.ndarray, part: int) -> None:
        """Z-buffer a part's fragments (:func:`_fragments`) with a colour per triangle: the nearest one wins a pixel
        (a tie too, so a part drawn again over itself takes its new colour)."""
        pix, d, tri = fragments
        if not len(pix):
            return
        np.minimum.at(self.z, pix, d)
        # z only decreases: a fragment that wins now and loses to a later one is overwritten then
        win = d <= self.z[pix]
        self.colour[pix[win]] = colour[tri[win]]
        self.part[pix[win]] = part


def _fragments(px: np.ndarray, depth: np.ndarray, w: int, h: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The pixels triangles cover: (pixel index y·w + x, depth there, which triangle), each (f,).

    Scan lines, vectorised: every triangle is cut into the pixel rows it spans, every row into the pixels whose
    centres it covers, so the work is the rows plus the pixels covered (a box test per candidate pixel cost 30 s a
    picture on a rod's long thin sides). A row or triangle thinner than a pixel still gets one, so that a wire
    seen from afar does not break up.

    Parameters
    ----------
    px : (t, 3, 2) float, pixel coordinates of the corners
    depth : (t, 3) float, their depth (mm; smaller is nearer)
    """
    empty = (np.zeros(0, dtype=np.int64), np.zeros(0), np.zeros(0, dtype=np.int64))
    xs, ys = px[..., 0], px[..., 1]
    on = np.flatnonzero((xs.max(1) >= 0) & (ys.max(1) >= 0) & (xs.min(1) < w) & (ys.min(1) < h))
    xs, ys, depth = xs[on], ys[on], depth[on]
    if not len(xs):
        return empty
    # depth as a plane over the picture: z = gx·x + gy·y + z0 (orthographic, so depth is linear in pixels)
    e1x, e1y, e1z = xs[:, 1] - xs[:, 0], ys[:, 1] - ys[:, 0], depth[:, 1] - depth[:, 0]
    e2x, e2y, e2z = xs[:, 2] - xs[:, 0], ys[:, 2] - ys[:, 0], depth[:, 2] - depth[:, 0]
    det = e1x * e2y - e1y * e2x
    det = np.where(np.abs(det) < DEGENERATE_DET, DEGENERATE_DET, det)
    gx = (e1z * e2y - e2z * e1y) / det
    gy = (e2z * e1x - e1z * e2x) / det
    y_min, y_max = ys.min(1), ys.max(1)
    d_min, d_max = depth.min(1), depth.max(1)
    # rows whose pixel centres (y + ½) lie within the triangle; at least one
    y_lo = np.ceil(y_min - 0.5).astype(np.int64)
    y_hi = np.floor(y_max - 0.5).astype(np.int64)
    thin = y_hi < y_lo
    y_lo[thin] = y_hi[thin] = np.floor(ys[thin].mean(1)).astype(np.int64)
    y_lo, y_hi = np.maximum(y_lo, 0), np.minimum(y_hi, h - 1)
    rows = np.maximum(y_hi - y_lo + 1, 0)
    tri = np.repeat(np.arange(len(xs)), rows)
    y = y_lo[tri] + np.arange(len(tri)) - np.repeat(np.cumsum(rows) - rows, rows)
    yc = np.clip(y + 0.5, y_min[tri], y_max[tri])
    x_left = np.full(len(tri), np.inf)
    x_right = np.full(len(tri), -np.inf)
    for i, j in ((0, 1), (1, 2), (2, 0)):
        ya, yb, xa, xb = ys[tri, i], ys[tri, j], xs[tri, i], xs[tri, j]
        crosses = (yc >= np.minimum(ya, yb)) & (yc <= np.maximum(ya, yb))
        flat = np.abs(yb - ya) < FLAT_EDGE_PX
        x_at = np.where(flat, xa, xa + (yc - ya) * (xb - xa) / np.where(flat, 1.0, yb - ya))
        x_left = np.where(crosses, np.minimum(x_left, np.where(flat, np.minimum(xa, xb), x_at)), x_left)
        x_right = np.where(crosses, np.maximum(x_right, np.where(flat, np.maximum(xa, xb), x_at)), x_right)
    ok = np.isfinite(x_left)
    tri, y, x_left, x_right = tri[ok], y[ok], x_left[ok], x_right[ok]
    x_lo = np.ceil(x_left - 0.5).astype(np.int64)
    x_hi = np.floor(x_right - 0.5).astype(np.int64)
    narrow = x_hi < x_lo
    x_lo[narrow] = x_hi[narrow] = np.floor((x_left[narrow] + x_right[narrow]) / 2).astype(np.int64)
    x_lo, x_hi = np.maximum(x_lo, 0), np.minimum(x_hi, w - 1)
    count = np.maximum(x_hi - x_lo + 1, 0)
    f_tri = np.repeat(tri, count)
    f_y = np.repeat(y, count)
    f_x = np.repeat(x_lo, count) + np.arange(len(f_tri)) - np.repeat(np.cumsum(count) - count, count)
    d = depth[f_tri, 0] + gx[f_tri] * (f_x + 0.5 - xs[f_tri, 0]) + gy[f_tri] * (f_y + 0.5 - ys[f_tri, 0])
    # a sliver's plane extrapolates wildly: keep its depth within its corners'
    d = np.clip(d, d_min[f_tri], d_max[f_tri])
    return f_y * w + f_x, d, on[f_tri]


def _outline(zbuf: np.ndarray, ibuf: np.ndarray, w: int, h: int, jump_mm: float) -> np.ndarray:
    """(h, w) bool: pixels where the part changes, or the depth jumps by more than ``jump_mm`` (a silhouette)."""
    z = np.where(np.isfinite(zbuf), zbuf, 1e12).reshape(h, w)
    i = ibuf.reshape(h, w)
    out = np.zeros((h, w), dtype=bool)
    across = (i[:, 1:] != i[:, :-1]) | (np.abs(z[:, 1:] - z[:, :-1]) > jump_mm)
    down = (i[1:, :] != i[:-1, :]) | (np.abs(z[1:, :] - z[:-1, :]) > jump_mm)
    out[:, 1:] |= across
    out[1:, :] |= down
    return out


def render_step_pictures(sheet: BuildSheet, k: Kinematics, poses: dict[str, np.ndarray],
                         size: tuple[int, int] = PICTURE_SIZE) -> list[bytes]:
    """One PNG per step of ``sheet``: the fixture after that step.

    Parameters
    ----------
    sheet : the build sheet (its steps say which parts are present and which one is added; its view the camera)
    k : the kinematics it was made from
    poses : part id → (4, 4) world frame, mm (``k.poses(x)`` at the sheet's parameters)
    size : (width, height) pixels
    """
    axes = sheet.view.axes()  # rows: right, up, forward
    meshes = _part_meshes(k)
    # every part's triangles in camera coordinates, once: (m, 3, 3) of (screen x, screen y, depth)
    tris: dict[str, np.ndarray] = {}
    shade: dict[str, np.ndarray] = {}
    light = np.array([-0.35, 0.55, -0.76])  # from the upper left, towards the scene (camera coordinates)
    light /= np.linalg.norm(light)
    for pid, (v, f) in meshes.items():
        world = v @ poses[pid][:3, :3].T + poses[pid][:3, 3]
        t = (world @ axes.T)[f]
        n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
        norm = np.linalg.norm(n, axis=1)
        keep = norm > DEGENERATE_NORMAL_MM2
        tris[pid] = t[keep]
        # flat shading by |n·l|: the meshes' windings are not all consistent, so both faces are lit alike
        shade[pid] = 0.45 + 0.55 * np.abs((n[keep] / norm[keep, None]) @ light)

    env = set(sheet.environment_ids) & {pid for pid, node in k.nodes.items() if node.fixed}
    fixture = [pid for pid in tris if pid not in env]
    framed = np.concatenate([tris[p].reshape(-1, 3) for p in fixture]) if fixture else \
        np.concatenate([t.reshape(-1, 3) for t in tris.values()])
    # the environment's connection points belong in the frame too (the rod a hook hangs on)
    points = np.array([s.at_mm for s in sheet.steps]).reshape(-1, 3) @ axes.T
    framed = np.concatenate([framed, points])
    lo, hi = framed.min(axis=0), framed.max(axis=0)
    w, h = size[0] * SUPERSAMPLE, size[1] * SUPERSAMPLE
    span = np.maximum(hi[:2] - lo[:2], 1.0)
    scale = min(w * (1 - 2 * MARGIN) / span[0], h * (1 - 2 * MARGIN) / span[1])
    centre = (lo[:2] + hi[:2]) / 2
    # environment nearer the eye than the fixture's front (a room's near wall) is cut away
    near = lo[2] - 0.05 * float(max(span))
    ident = {pid: i for i, pid in enumerate(tris)}

    def to_pixels(cam: np.ndarray) -> np.ndarray:
        px = np.empty(cam.shape[:-1] + (2,))
        px[..., 0] = w / 2 + (cam[..., 0] - centre[0]) * scale
        px[..., 1] = h / 2 - (cam[..., 1] - centre[1]) * scale
        return px

    colours: dict[tuple[str, str], np.ndarray] = {}

    def coloured(pid: str, role: str) -> np.ndarray:
        if (pid, role) not in colours:
            s = shade[pid][:, None]
            if role == "environment":  # lighter: towards white whatever the light
                c = 255 - (255 - ENVIRONMENT[None, :]) * s
            else:
                c = {"added": ADDED, "load": LOAD, "placed": PLACED}[role][None, :] * s
            colours[pid, role] = c.clip(0, 255).astype(np.uint8)
        return colours[pid, role]

    fragments = {}
    for pid, t in tris.items():
        keep = np.ones(len(t), dtype=bool) if pid not in env else t[..., 2].max(axis=1) >= near
        pix, d, tri = _fragments(to_pixels(t[keep]), t[keep][..., 2], w, h)
        fragments[pid] = (pix, d, np.flatnonzero(keep)[tri])
    # each picture is the one before with the step's part added: a running picture of the parts in place
    # (each part drawn into it once, in its placed colour), and per step a copy with the step's part orange
    running = _Buffers(w, h)
    for pid in env:  # the fixed environment is in every picture
        running.draw(fragments[pid], coloured(pid, "environment"), ident[pid])
    pictures = []
    for step in sheet.steps:
        picture = running.copy()
        if step.highlight is not None and step.highlight not in env:
            picture.draw(fragments[step.highlight], coloured(step.highlight, "added"), ident[step.highlight])
        if step.adds is not None and step.adds not in env:
            role = "load" if step.adds == sheet.load_id else "placed"
            running.draw(fragments[step.adds], coloured(step.adds, role), ident[step.adds])
        zbuf, cbuf, ibuf = picture.z, picture.colour, picture.part
        edges = _outline(zbuf, ibuf, w, h, jump_mm=3.0 * SUPERSAMPLE / scale + 2.0)
        image_array = cbuf.reshape(h, w, 3)
        image_array[edges] = (image_array[edges] * 0.45).astype(np.uint8)
        image = Image.fromarray(image_array, "RGB")
        draw = ImageDraw.Draw(image)
        # ring the connection this step makes
        cx, cy = to_pixels(np.array(step.at_mm) @ axes.T)
        r = 16 * SUPERSAMPLE
        draw.ellipse([cx - r, cy - r, cx + r, cy + r], outline=MARK, width=3 * SUPERSAMPLE)
        if step.fixes:  # a connection to glue or tape: said beside its ring, on the side with more room
            font = ImageFont.load_default(size=24 * SUPERSAMPLE)
            label = "fix here"
            tw = draw.textlength(label, font=font)
            tx = cx + r + 4 * SUPERSAMPLE if cx + r + tw + 8 * SUPERSAMPLE < w else cx - r - tw - 4 * SUPERSAMPLE
            draw.text((tx, cy - 13 * SUPERSAMPLE), label, fill=MARK, font=font, stroke_width=3 * SUPERSAMPLE,
                      stroke_fill=BACKGROUND)
        # the mean of each SUPERSAMPLE² block: smooth edges (a Lanczos resize cost as much as the drawing)
        image = image.reduce(SUPERSAMPLE)
        buf = io.BytesIO()
        # quick compression: the PDF writer decodes and compresses the picture again
        image.save(buf, format="PNG", compress_level=1)
        pictures.append(buf.getvalue())
    return pictures
