"""The viewer's collision layer: the scene's obstacles, and the links in collision drawn red as q changes.

A :class:`CollisionOverlay` belongs to one :class:`~kinetree.viewer.Viewer`. It draws the obstacles of a
:class:`kinetree.collision.Scene` (translucent, under ``/obstacles``), and, while its checkbox is on, asks a
:class:`kinetree.collision.Checker` (the robot against itself, less the SRDF's pairs, and the obstacles)
which pairs collide at the sliders' configuration: their links' geometry (visual and collision) turns red,
an obstacle they hit too, and the page says which pairs and how far the robot is from contact.
"""

from __future__ import annotations

import os
import warnings
from typing import Any

import numpy as np

from kinetree._errors import KinetreeError
from kinetree.viz._render import HIGHLIGHT_RGBA, OBSTACLE_RGBA, obstacle_meshes

__all__ = ["CollisionOverlay"]

_RED = tuple(round(255 * c) for c in HIGHLIGHT_RGBA[:3])
_OBSTACLE = tuple(round(255 * c) for c in OBSTACLE_RGBA[:3])


class CollisionOverlay:
    """Obstacles and colliding links for ``viewer`` (``scene`` a Scene or None, ``srdf`` a path or None)."""

    def __init__(self, viewer: Any, scene: Any = None, srdf: str | os.PathLike[str] | None = None) -> None:
        self.viewer, self.scene, self.srdf = viewer, scene, srdf
        self.checker: Any = None
        self.pairs: list[tuple[str, str]] = []
        self.error = ""
        self._obstacles: dict[str, list[Any]] = {}
        self._links: dict[str, list[tuple[Any, tuple[int, int, int]]]] = {}
        self._red: set[str] = set()

    # ----- what the viewer calls ---------------------------------------------------------------
    def clear(self) -> None:
        """Forget the robot (a reload): its checker and its geometry handles; the obstacles stay."""
        self.checker, self.pairs, self.error, self._links, self._red = None, [], "", {}, set()

    def register(self, link: str, handle: Any, color: tuple[int, int, int]) -> None:
        """A geometry handle of ``link`` drawn in ``color``: turned red while the link collides."""
        self._links.setdefault(link, []).append((handle, color))
        if link in self._red:
            handle.color = _RED

    def draw_obstacles(self) -> None:
        if self.scene is None or self._obstacles:
            return
        for o, mesh in zip(self.scene.obstacles, obstacle_meshes(self.scene)):
            handle = self.viewer.server.scene.add_mesh_simple(
                f"/obstacles/{_safe(o.owner)}", mesh.vertices, mesh.faces, color=_OBSTACLE,
                opacity=float(OBSTACLE_RGBA[3]), flat_shading=False, side="double")
            self._obstacles.setdefault(o.owner, []).append(handle)

    def update(self, q: np.ndarray, enabled: bool) -> str:
        """Check ``q`` (when ``enabled``), recolour, and return the page's line about it."""
        if not enabled or self.viewer.robot is None:
            self._paint(set(), set())
            self.pairs = []
            return ""
        checker = self._checker()
        if checker is None:
            self._paint(set(), set())
            return f"collision checks unavailable: {self.error}"
        self.pairs = checker.colliding_pairs(q)
        names = set(self.viewer.robot.link_names)
        hit = {n for pair in self.pairs for n in pair}
        self._paint(hit & names, hit - names)
        if self.pairs:
            shown = ", ".join(f"`{a}`–`{b}`" for a, b in self.pairs[:6])
            more = f" and {len(self.pairs) - 6} more" if len(self.pairs) > 6 else ""
            return f"**in collision**: {shown}{more}"
        distance, pair = checker.distance(q)
        if pair is None:
            return "free (no pairs to check)"
        return f"free · nearest `{pair[0]}`–`{pair[1]}` at {distance * 1000:.1f} mm"

    # ----- inside ------------------------------------------------------------------------------
    def _checker(self) -> Any:
        if self.checker is None and not self.error:
            from kinetree.collision import Checker

            try:
                with warnings.catch_warnings(record=True) as caught:
                    warnings.simplefilter("always")
                    self.checker = Checker(self.viewer.robot, srdf=self.srdf, scene=self.scene,
                                           package_roots=self.viewer._package_roots, meshes="ignore")
                for w in caught:
                    self.viewer.warnings += (str(w.message),)
            except (KinetreeError, ImportError, OSError) as e:
                self.error = str(e)
        return self.checker

    def _paint(self, links: set[str], obstacles: set[str]) -> None:
        with self.viewer.server.atomic():
            for link in self._red ^ links:
                for handle, color in self._links.get(link, ()):
                    handle.color = _RED if link in links else color
            for name, handles in self._obstacles.items():
                for handle in handles:
                    handle.color = _RED if name in obstacles else _OBSTACLE
        self._red = set(links)


def _safe(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name) or "_"
