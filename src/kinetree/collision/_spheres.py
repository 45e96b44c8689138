"""Sphere covers: a few spheres whose union holds a collision shape, so "apart by the spheres" is apart.

A cover is built once per shape (:func:`sphere_cover`, remembered for shapes of the same data) as
``(k, 4)`` rows ``[x, y, z, r]`` in the shape's own frame:

- a sphere is itself; a box is a grid of cells, each in the sphere through its corners; a cylinder is
  slices along its axis, each in the sphere through its rims; a capsule is those slices and one sphere per cap;
- a mesh is cut into boxes, one sphere per box holding every corner of what of the surface lies in the
  box (the triangles clipped to it), hence by convexity all of that part; when the mesh is closed, the
  box's corners inside the solid too, which puts the sphere deeper in the solid. The box whose sphere may
  poke out of the mesh the most is cut in two first, until none pokes out by more than :data:`BULGE` of the
  mesh's diagonal or the cover has :data:`MAX_SPHERES`. The cover holds the whole surface, which is what
  the exact test tests (a mesh is a surface to coal).

Every radius is grown by :data:`ROUNDING` so that rounding never lets a cover miss a surface point. A
cover is conservative, never exact: spheres may say two shapes touch when they do not, never the reverse.
"""

from __future__ import annotations

import hashlib
import heapq
import threading
from typing import Any, cast

import numpy as np

__all__ = ["BULGE", "MAX_SPHERES", "ROUNDING", "cover_gap", "placed", "sphere_cover", "sphere_primitive_gaps"]

#: the most spheres in the cover of one shape
MAX_SPHERES = 32
#: metres every cover radius is grown by, beyond a relative 1e-12, against rounding
ROUNDING = 1e-9
#: a mesh's cover is split until no sphere may poke out of it by more than this fraction of its diagonal
BULGE = 0.02

_REMEMBERED = 512  # mesh covers kept (by their vertices and faces): a robot's meshes are covered once per process
_MESH_COVERS: dict[bytes, np.ndarray] = {}
_LOCK = threading.Lock()


def _grown(rows: np.ndarray) -> np.ndarray:
    rows = np.ascontiguousarray(rows, dtype=float).reshape(-1, 4)
    rows[:, 3] = rows[:, 3] * (1 + 1e-12) + ROUNDING
    rows.setflags(write=False)
    return rows


def _box(size: tuple[float, ...]) -> np.ndarray:
    s = np.asarray(size, dtype=float)
    cell = max(float(s.min()), float(np.prod(s) / MAX_SPHERES) ** (1 / 3))
    n = np.clip(np.ceil(s / cell - 1e-9).astype(int), 1, MAX_SPHERES)
    while np.prod(n) > MAX_SPHERES:  # within the budget: fewer cells along the side that has the most
        n[np.argmax(n)] -= 1
    h = s / n
    axes = [(-s[k] / 2 + h[k] * (np.arange(n[k]) + 0.5)) for k in range(3)]
    centers = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    return np.column_stack([centers, np.full(len(centers), np.linalg.norm(h) / 2)])


def _slices(radius: float, length: float) -> np.ndarray:
    """Spheres through the rims of ``n`` equal slices of a cylinder about z, centred at the origin."""
    n = int(np.clip(np.ceil(length / max(radius, 1e-12) - 1e-9), 1, MAX_SPHERES - 2))
    h = length / n
    z = -length / 2 + h * (np.arange(n) + 0.5)
    return np.column_stack([np.zeros((n, 2)), z, np.full(n, np.hypot(radius, h / 2))])


def _closed(faces: np.ndarray, vertices: np.ndarray) -> bool:
    """Whether the triangles close a volume: every edge (corners merged by position) on exactly two of them."""
    _, ids = np.unique(np.round(vertices, 9), axis=0, return_inverse=True)
    f = ids.reshape(-1)[faces]
    edges = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    return bool(len(counts)) and bool(np.all(counts == 2))


def _inside(points: np.ndarray, tri: np.ndarray) -> np.ndarray:
    """``(n,)`` whether each point is inside the closed triangle surface ``tri (m, 3, 3)`` (winding number)."""
    a, b, c = (tri[None, :, k] - points[:, None] for k in range(3))
    la, lb, lc = (np.linalg.norm(x, axis=2) for x in (a, b, c))
    num = np.einsum("nmi,nmi->nm", a, np.cross(b, c))
    den = (la * lb * lc + np.einsum("nmi,nmi->nm", a, b) * lc + np.einsum("nmi,nmi->nm", b, c) * la
           + np.einsum("nmi,nmi->nm", c, a) * lb)
    return np.abs(np.arctan2(num, den).sum(axis=1)) > np.pi  # |winding| > 1/2


def _on_triangles(points: np.ndarray, tri: np.ndarray, tol: float) -> np.ndarray:
    """``(n,)`` whether each point lies on one of the triangles ``tri (m, 3, 3)`` (within ``tol``)."""
    a, u, v = tri[:, 0], tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    n = np.cross(u, v)
    area2 = np.einsum("mi,mi->m", n, n)
    w = points[:, None] - a[None]
    with np.errstate(divide="ignore", invalid="ignore"):
        height = np.einsum("pmi,mi->pm", w, n) / np.sqrt(area2)
        s = np.einsum("pmi,mi->pm", np.cross(w, v[None]), n) / area2
        t = np.einsum("pmi,mi->pm", np.cross(u[None], w), n) / area2
        eps = 1e-12
        on = (area2 > 0) & (np.abs(height) <= tol) & (s >= -eps) & (t >= -eps) & (s + t <= 1 + eps)
    return on.any(axis=1)


_CORNERS = np.array([[i, j, k] for i in (0, 1) for j in (0, 1) for k in (0, 1)], dtype=float)
_BOX_EDGES = [(a, b) for a in range(8) for b in range(a + 1, 8) if np.abs(_CORNERS[a] - _CORNERS[b]).sum() == 1]


def _piece(tri: np.ndarray, lo: np.ndarray, hi: np.ndarray, closed: bool) -> np.ndarray:
    """``(n, 3)`` the corners of what of the surface ``tri (m, 3, 3)`` lies in the box ``[lo, hi]`` (and, when
    closed, of the solid in it): every point of that part lies in their convex hull."""
    tol = 1e-12 * (1.0 + float(np.abs(np.concatenate([lo, hi])).max()))
    inside_box = lambda p: np.all((p >= lo - tol) & (p <= hi + tol), axis=-1)  # noqa: E731 - a one-line predicate beside its data
    whole = tri
    near = np.all((tri.max(axis=1) >= lo - tol) & (tri.min(axis=1) <= hi + tol), axis=1)
    tri = tri[near]
    if not len(tri):
        return np.empty((0, 3))
    points = [tri.reshape(-1, 3)[inside_box(tri.reshape(-1, 3))]]  # the triangles' corners in the box
    p, q = tri.reshape(-1, 3), np.roll(tri, -1, axis=1).reshape(-1, 3)
    d = q - p
    for k in range(3):  # the triangles' edges through the box's faces
        with np.errstate(divide="ignore", invalid="ignore"):
            for plane in (lo[k], hi[k]):
                t = (plane - p[:, k]) / d[:, k]
                hit = (t >= 0) & (t <= 1)
                x = p[hit] + t[hit, None] * d[hit]
                x[:, k] = plane
                points.append(x[inside_box(x)])
    corners = lo + _CORNERS * (hi - lo)
    e0 = corners[[a for a, _ in _BOX_EDGES]]
    e1 = corners[[b for _, b in _BOX_EDGES]]
    u, v = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]  # the box's edges through the triangles (Möller–Trumbore)
    dirs = e1 - e0
    h = np.cross(dirs[:, None], v[None])
    det = np.einsum("mi,emi->em", u, h)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = e0[:, None] - tri[None, :, 0]
        bu = np.einsum("emi,emi->em", s, h) / det
        qv = np.cross(s, u[None])
        bv = np.einsum("ei,emi->em", dirs, qv) / det
        t = np.einsum("mi,emi->em", v, qv) / det
        eps = 1e-12
        hit = (np.abs(det) > 0) & (bu >= -eps) & (bv >= -eps) & (bu + bv <= 1 + eps) & (t >= -eps) & (t <= 1 + eps)
    e, _ = np.nonzero(hit)
    points.append(e0[e] + t[hit][:, None] * dirs[e])
    points.append(corners[_on_triangles(corners, tri, tol)])  # the box's corners on a triangle (a flat box)
    surface = np.concatenate(points)
    if not len(surface):
        return surface
    if closed:  # the box's corners in the solid: the ball then holds the solid's piece, centred in it
        surface = np.concatenate([surface, corners[_inside(corners, whole)]])
    return surface


def _ball(points: np.ndarray) -> tuple[np.ndarray, float]:
    """A small sphere holding ``points (n, 3)``: about their box's centre, then moved towards the farthest
    point while that shrinks it (its radius is always the farthest point's distance: it holds them all)."""
    center = (points.min(axis=0) + points.max(axis=0)) / 2
    r = float(np.sqrt(((points - center) ** 2).sum(axis=1).max()))
    step = 0.25
    for _ in range(12):
        d = np.sqrt(((points - center) ** 2).sum(axis=1))
        trial = center + step * (points[int(np.argmax(d))] - center)
        r_trial = float(np.sqrt(((points - trial) ** 2).sum(axis=1).max()))
        if r_trial < r:
            center, r = trial, r_trial
        else:
            step /= 2
    return center, r


def _samples(tri: np.ndarray, spacing: float) -> np.ndarray:
    """Points over the triangles ``tri (m, 3, 3)`` about ``spacing`` apart (each triangle's corners at least)."""
    out = [tri.reshape(-1, 3)]
    edges = np.linalg.norm(tri - np.roll(tri, 1, axis=1), axis=2).max(axis=1)
    per = np.clip(np.ceil(edges / spacing), 1, 32).astype(int)  # divisions of each triangle's sides
    for n in np.unique(per[per > 1]):
        i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="ij")
        keep = i + j <= n
        w = np.column_stack([i[keep], j[keep]]) / n
        bary = np.column_stack([1 - w.sum(axis=1), w])
        out.append(np.einsum("pk,mki->mpi", bary, tri[per == n]).reshape(-1, 3))
    return np.concatenate(out)


def _mesh(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """The cover of a triangle mesh: one sphere per box of its surface (and, when the mesh is closed, of
    its solid: the sphere then sits deeper), the box whose sphere may poke out the most (its radius less its
    centre's depth in the solid) split first, at the middle of its longest side."""
    if faces is None or not len(faces):
        return np.empty((0, 4))
    tri = vertices[faces]
    closed = _closed(faces, vertices)
    lo, hi = tri.reshape(-1, 3).min(axis=0), tri.reshape(-1, 3).max(axis=0)
    target = max(BULGE * float(np.linalg.norm(hi - lo)), 1e-6)
    samples = _samples(tri, max(float(np.linalg.norm(hi - lo)) / 32, 1e-9))
    counter = iter(range(1 << 62))

    def cell(a: np.ndarray, b: np.ndarray) -> tuple | None:
        points = _piece(tri, a, b, closed)
        if not len(points):
            return None
        center, r = _ball(points)
        if r <= 1e-12 * scale and first is not None:  # the surface only touches this box (at a point or along
            return None                                  # an edge): the boxes beside it hold that too
        depth = float(np.sqrt(((samples - center) ** 2).sum(axis=1).min()))
        if not closed or not _inside(center[None], tri)[0]:
            depth = -depth
        return (-(r - depth), next(counter), center, r, points.min(axis=0), points.max(axis=0))

    scale, first = 1.0 + float(np.abs(np.concatenate([lo, hi])).max()), None
    first = cell(lo, hi)
    heap = [first] if first is not None else []
    done: list[tuple] = []
    while heap and len(heap) + len(done) < MAX_SPHERES:
        item = heapq.heappop(heap)
        if -item[0] <= target:
            done.append(item)
            continue
        a, b = item[4], item[5]
        k = int(np.argmax(b - a))
        if b[k] - a[k] <= 1e-9 * (1 + abs(a[k])):  # a point: nothing left to split
            done.append(item)
            continue
        hi_left, lo_right = b.copy(), a.copy()
        hi_left[k] = lo_right[k] = (a[k] + b[k]) / 2
        for child in (cell(a, hi_left), cell(lo_right, b)):
            if child is not None:
                heapq.heappush(heap, child)
    return np.array([[*item[2], item[3]] for item in done + heap]).reshape(-1, 4)


def sphere_cover(shape: Any) -> np.ndarray:
    """``(k, 4)`` ``[x, y, z, r]`` rows in ``shape``'s frame whose spheres hold it (module docstring); read-only."""
    kind, size = shape.kind, shape.size
    if kind == "sphere":
        rows = np.array([[0.0, 0.0, 0.0, size[0]]])
    elif kind == "box":
        rows = _box(size)
    elif kind == "cylinder":
        rows = _slices(size[0], size[1])
    elif kind == "capsule":
        caps = np.array([[0.0, 0.0, -size[1] / 2, size[0]], [0.0, 0.0, size[1] / 2, size[0]]])
        rows = np.concatenate([_slices(size[0], size[1]), caps]) if size[1] > 0 else caps[:1]
    elif kind == "points":
        rows = np.column_stack([shape.vertices, np.full(len(shape.vertices), size[0])])
    else:
        vertices = np.ascontiguousarray(shape.vertices, dtype=float)
        faces = np.ascontiguousarray(shape.faces, dtype=np.int64)
        key = hashlib.blake2b(vertices.tobytes() + b"|" + faces.tobytes(), digest_size=20).digest()
        with _LOCK:
            known = _MESH_COVERS.get(key)
        if known is None:
            known = _grown(_mesh(vertices, faces))
            with _LOCK:
                _MESH_COVERS[key] = known
                while len(_MESH_COVERS) > _REMEMBERED:
                    _MESH_COVERS.pop(next(iter(_MESH_COVERS)))
        return known
    return _grown(rows)


def sphere_primitive_gaps(centers: np.ndarray, radii: np.ndarray, shape: Any, T_root_shape: np.ndarray) -> np.ndarray:
    """``(k,)``: how far each sphere (``centers (k, 3)`` in the root frame) is from a solid box, sphere,
    cylinder or capsule at ``T_root_shape (4, 4)``: ≤ 0 where they touch (not a depth: 0 inside)."""
    p = (centers - T_root_shape[:3, 3]) @ T_root_shape[:3, :3]
    kind, size = shape.kind, shape.size
    if kind == "box":
        d = np.linalg.norm(np.maximum(np.abs(p) - np.asarray(size) / 2, 0.0), axis=1)
    elif kind == "sphere":
        d = np.maximum(np.linalg.norm(p, axis=1) - size[0], 0.0)
    elif kind == "cylinder":
        radial = np.maximum(np.hypot(p[:, 0], p[:, 1]) - size[0], 0.0)
        d = np.hypot(radial, np.maximum(np.abs(p[:, 2]) - size[1] / 2, 0.0))
    elif kind == "capsule":
        z = np.clip(p[:, 2], -size[1] / 2, size[1] / 2)
        d = np.maximum(np.sqrt(p[:, 0] ** 2 + p[:, 1] ** 2 + (p[:, 2] - z) ** 2) - size[0], 0.0)
    else:
        raise TypeError(f"not a solid primitive: {kind!r}")
    return d - radii


def placed(cover: np.ndarray, T_root_shape: np.ndarray) -> np.ndarray:
    """``(k, 4)``: a cover's rows with their centres in the root frame, for the shape at ``T_root_shape``."""
    return np.column_stack([cover[:, :3] @ T_root_shape[:3, :3].T + T_root_shape[:3, 3], cover[:, 3]])


def cover_gap(a: np.ndarray, b: np.ndarray | None, shape_b: Any = None, T_root_b: np.ndarray | None = None) -> float:
    """The least gap between the placed cover ``a (k, 4)`` and the placed cover ``b (l, 4)``, or (``b`` None)
    the solid primitive ``shape_b`` at ``T_root_b``: ≤ 0 where they touch; ``inf`` for an empty cover."""
    if not len(a) or (b is not None and not len(b)):
        return float("inf")
    if b is None:
        return float(sphere_primitive_gaps(a[:, :3], a[:, 3], shape_b, cast(np.ndarray, T_root_b)).min())
    d = np.linalg.norm(a[:, None, :3] - b[None, :, :3], axis=2) - a[:, None, 3] - b[None, :, 3]
    return float(d.min())
