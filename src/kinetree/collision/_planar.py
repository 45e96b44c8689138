"""Planar chains among polygons, the course's planning lab: each link of a :class:`~kinetree.planar.PlanarChain`
is the segment from its frame's origin to the next one's (the gripper the segment to the flange), checked
against 2-D polygon obstacles and, optionally, against the chain's own non-adjacent links; batched through
shapely's vectorised predicates (exact segment–polygon intersection; touching counts as collision).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Sequence

import numpy as np

from kinetree._errors import ConfigurationError, require

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["PlanarChecker"]


def _polygon(shapely: Any, obstacle: Any, k: int) -> Any:
    if isinstance(obstacle, shapely.geometry.base.BaseGeometry):
        if obstacle.is_empty or obstacle.geom_type not in ("Polygon", "MultiPolygon"):
            raise ConfigurationError(f"obstacle {k}: a polygon, got a {obstacle.geom_type}")
        return obstacle
    points = np.asarray(obstacle, dtype=float)
    if points.ndim != 2 or points.shape[1] != 2 or len(points) < 3 or not np.all(np.isfinite(points)):
        raise ConfigurationError(f"obstacle {k}: a polygon is a shapely Polygon or ≥ 3 finite (x, y) vertices, "
                                 f"got shape {points.shape}")
    polygon = shapely.Polygon(points)
    if not polygon.is_valid:
        raise ConfigurationError(f"obstacle {k}: the polygon is not valid ({shapely.is_valid_reason(polygon)})")
    return polygon


class PlanarChecker:
    """``PlanarChecker(chain, obstacles, self_collision=True)``: ``obstacles`` shapely polygons or vertex lists
    ``(m, 2)`` in the chain's base frame. Immutable; needs shapely (the collision extra)."""

    __slots__ = ("_tree", "chain", "obstacles", "self_collision")
    chain: Any  # a kinetree.planar.PlanarChain
    obstacles: tuple[Any, ...]  # shapely polygons
    self_collision: bool
    _tree: Any  # shapely's STRtree of the obstacles

    def __init__(self, chain: Any, obstacles: Sequence[Any] = (), *, self_collision: bool = True) -> None:
        shapely = require("planar collision checking", "shapely", extra="collision")
        polygons = tuple(_polygon(shapely, o, k) for k, o in enumerate(obstacles))
        for name, value in (("chain", chain), ("obstacles", polygons), ("self_collision", bool(self_collision)),
                            ("_tree", shapely.STRtree(list(polygons)) if polygons else None)):
            object.__setattr__(self, name, value)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"a PlanarChecker is immutable: make a new one instead of setting {name!r}")

    def __reduce__(self):  # noqa: ANN204 - rebuilt from its value (the tree again)
        return _rebuild, (self.chain, self.obstacles, self.self_collision)

    @property
    def n_links(self) -> int:
        """Segments per configuration: one per joint, and the gripper when it has a length."""
        return self.chain.n + (1 if self.chain.gripper != 0.0 else 0)

    def segments(self, q: ArrayLike) -> np.ndarray:
        """``(*batch, n_links, 2, 2)``: each link's segment (start, end) in the base frame."""
        fk = self.chain.fk(q)
        points = fk.Ts_base_frame[..., :2, 2]
        if self.chain.gripper != 0.0:
            points = np.concatenate([points, fk.T_base_flange[..., None, :2, 2]], axis=-2)
        return np.stack([points[..., :-1, :], points[..., 1:, :]], axis=-2)

    def _hits(self, q: ArrayLike) -> tuple[np.ndarray, tuple[int, ...], list[tuple[int, int, int]]]:
        """``(B,)`` any-collision, the batch shape, and every ``(b, link, obstacle)`` hit (obstacle −1 − j for
        a self-collision with link j)."""
        shapely = require("planar collision checking", "shapely", extra="collision")
        seg = self.segments(q)
        batch = seg.shape[:-3]
        seg = seg.reshape(-1, self.n_links, 2, 2)
        B, n = seg.shape[:2]
        lines = shapely.linestrings(seg.reshape(-1, 2, 2))  # (B n,) in (b, link) order
        hits: list[tuple[int, int, int]] = []
        if self._tree is not None:
            line_index, obstacle = self._tree.query(lines, predicate="intersects")
            hits += [(int(k) // n, int(k) % n, int(o)) for k, o in zip(line_index, obstacle)]
        if self.self_collision and n > 2:
            a, b = np.array([(i, j) for i in range(n) for j in range(i + 2, n)]).T
            grid = lines.reshape(B, n)
            touch = shapely.intersects(grid[:, a], grid[:, b])
            hits += [(int(k), int(a[p]), -1 - int(b[p])) for k, p in zip(*np.nonzero(touch))]
        out = np.zeros(B, dtype=bool)
        for k, _, _ in hits:
            out[k] = True
        return out, batch, hits

    def in_collision(self, q: ArrayLike) -> bool | np.ndarray:
        """Whether any link touches an obstacle (or, with ``self_collision``, a non-adjacent link) at
        ``q (n,)``; ``(*batch,)`` bools for a batch."""
        out, batch, _ = self._hits(q)
        return out.reshape(batch) if batch else bool(out[0])

    def colliding_links(self, q: ArrayLike) -> list[tuple[int, int | str]]:
        """At one configuration: ``(link, obstacle index)`` for each link touching an obstacle, and
        ``(link, "link j")`` for a self-collision; links numbered from 0 at the base."""
        if np.asarray(q).ndim != 1:
            raise ConfigurationError("colliding_links takes one configuration (n,)")
        _, _, hits = self._hits(q)
        return [(link, o if o >= 0 else f"link {-1 - o}") for _, link, o in sorted(hits, key=lambda h: (h[1], h[2] < 0,
                                                                                                  abs(h[2])))]


def _rebuild(chain: Any, obstacles: tuple, self_collision: bool) -> PlanarChecker:
    return PlanarChecker(chain, obstacles, self_collision=self_collision)
