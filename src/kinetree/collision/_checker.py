"""``Checker``: does the robot hit itself or the scene at ``q``? Exact against the collision geometry.

The pairs checked are every pair of collision shapes on two links that can move relative to each other
(links joined through fixed joints only form one rigid body and are never checked against each other,
as Pinocchio's ``addAllCollisionPairs`` does), less the pairs the SRDF disables, plus every robot shape
against every obstacle. A pair is first tested by bounding spheres (vectorised over the batch); only
pairs whose spheres overlap reach the exact narrow phase, coal's GJK/EPA and BVH tests. A pair that cannot
move (a shape on the root link's rigid body against an obstacle) is decided once, exactly, when first needed.

``padding`` (metres, ≥ 0) inflates the robot: a pair closer than ``padding`` is in collision.

``method="spheres"`` answers by each robot shape's sphere cover instead (:mod:`kinetree.collision._spheres`:
spheres holding every surface point, built once): a pair collides when its bounding spheres overlap, its
bounding boxes overlap (:mod:`kinetree.collision._bounds`) and the covers touch (a cover against an obstacle
box, sphere, cylinder or capsule is tested against the solid itself, exactly). It never says free where the
exact test finds a collision, and may say collision where the exact test finds the shapes a little apart (by
less than the covers poke out, about 1 cm on the Panda).
"""

from __future__ import annotations

import os
import threading
from typing import TYPE_CHECKING, Any, Sequence, cast

import numpy as np

from kinetree._errors import ConfigurationError, require
from kinetree.collision._bounds import boxes_apart, local_box
from kinetree.collision._coal import coal_geometry, coal_transform, expand_points
from kinetree.collision._scene import Scene
from kinetree.collision._shapes import Shape, rigid_bodies, robot_shapes
from kinetree.collision._spheres import cover_gap, placed, sphere_cover
from kinetree.collision._srdf import Srdf, read_srdf

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from kinetree.model import Robot

__all__ = ["METHODS", "Checker"]

METHODS = ("exact", "spheres")


class Checker:
    """Collision checks of one robot against itself and a scene; immutable and picklable, built once.

    Args:
        robot: the :class:`~kinetree.Robot` whose URDF ``<collision>`` shapes are checked.
        srdf: a path (or a read :class:`Srdf`) whose ``<disable_collisions>`` pairs are left out.
        scene: the obstacles (a :class:`Scene`).
        package_roots: where ``package://`` meshes are found.
        padding: (m, ≥ 0) a pair closer than this is in collision.
        method: ``"exact"`` (the collision geometry, coal's narrow phase) or ``"spheres"`` (sphere covers of the
            robot's shapes: never misses a collision, may report one up to the covers' bulge early).
        meshes: ``"error"``, or ``"ignore"`` to leave out (with a warning) meshes that cannot be read.
        threads: the most threads a batch runs on (None: every core this process may use; a batch takes only
            the idle ones).

    Raises:
        ValueError: a bad ``method`` or ``padding``. ConfigurationError: bad ``threads``.
        MeshError: a mesh that cannot be read (with ``meshes="error"``). SRDFError, SceneError: at ``file:line``.
    """

    __slots__ = (
        "_T_link_shape",
        "_boxes",
        "_centers",
        "_covers",
        "_fixed",
        "_link_index",
        "_lock",
        "_native",
        "_objects",
        "_padded",
        "_radii",
        "_static",
        "method",
        "names",
        "obstacles",
        "padding",
        "pairs",
        "robot",
        "shapes",
        "srdf",
        "threads",
    )

    robot: Robot
    shapes: tuple[Shape, ...]
    obstacles: tuple[Shape, ...]
    pairs: np.ndarray  # (n_pairs, 2) shape indices: robot shapes, then obstacles
    padding: float
    method: str
    srdf: Srdf | None
    threads: int | None
    names: tuple[str, ...]
    _link_index: list[int]
    _T_link_shape: np.ndarray
    _centers: np.ndarray
    _radii: np.ndarray
    _covers: tuple[Any, ...] | None
    _boxes: tuple[Any, ...] | None
    _fixed: np.ndarray
    _objects: list[Any] | None
    _static: dict[tuple[int, int], bool] | None
    _native: Any
    _padded: dict[float, Checker]
    _lock: threading.Lock

    def __init__(self, robot: Robot, *, srdf: str | os.PathLike[str] | Srdf | None = None, scene: Scene | None = None,
                 package_roots: Sequence[str | os.PathLike[str]] = (), padding: float = 0.0,
                 method: str = "exact", meshes: str = "error", threads: int | None = None) -> None:
        if threads is not None and (isinstance(threads, bool) or not isinstance(threads, int) or threads < 1):
            raise ConfigurationError(f"threads must be a positive integer or None (every core), got {threads!r}")
        if method not in METHODS:
            raise ValueError(f"method must be one of {METHODS}, got {method!r}")
        padding = float(padding)
        if not np.isfinite(padding) or padding < 0:
            raise ValueError(f"padding must be a finite number ≥ 0 (metres), got {padding!r}")
        if srdf is not None and not isinstance(srdf, Srdf):
            srdf = read_srdf(srdf, robot.link_names)
        scene = Scene() if scene is None else scene.in_root_frame(robot)
        shapes = robot_shapes(robot, package_roots=package_roots, meshes=meshes)
        groups = tuple(expand_points(o) for o in scene.obstacles)
        obstacles = tuple(s for group in groups for s in group)
        body = rigid_bodies(robot)
        pairs = []
        for i, a in enumerate(shapes):
            for j in range(i + 1, len(shapes)):
                b = shapes[j]
                if body[a.owner] != body[b.owner] and (srdf is None or srdf.allows(a.owner, b.owner)):
                    pairs.append((i, j))
        n = len(shapes)
        pairs += [(i, n + k) for i in range(n) for k in range(len(obstacles))]
        self._set(robot, shapes, obstacles, np.array(pairs, dtype=np.int64).reshape(-1, 2), padding, method, srdf,
                  threads)

    def _set(self, robot: Robot, shapes: tuple, obstacles: tuple, pairs: np.ndarray, padding: float, method: str,
             srdf: Srdf | None, threads: int | None = None, covers: tuple | None = None) -> None:
        pairs.setflags(write=False)
        every = shapes + obstacles
        if method == "spheres" and covers is None:  # the robot's shapes and the obstacle meshes; solids are exact
            covers = tuple(sphere_cover(s) for s in shapes) + tuple(
                sphere_cover(o) if o.kind == "mesh" else None for o in obstacles)
        derived = {  # what every call reads, from the shapes once
            "names": tuple(s.owner for s in shapes) + tuple(_obstacle_name(o) for o in obstacles),
            "_link_index": [robot.link_index(s.owner) for s in shapes],
            "_T_link_shape": np.array([s.T_parent_shape for s in shapes]).reshape(-1, 4, 4),
            "_centers": np.array([s._local_center() for s in every]).reshape(-1, 3),
            "_radii": np.array([s.radius for s in every]),
            "_covers": covers if method == "spheres" else None,
            "_boxes": tuple(local_box(x) for x in every) if method == "spheres" else None,
            "_fixed": _fixed_pairs(robot, shapes, pairs),
        }
        value: Any
        for name, value in (("robot", robot), ("shapes", shapes), ("obstacles", obstacles), ("pairs", pairs),
                            ("padding", padding), ("method", method), ("srdf", srdf), ("threads", threads),
                            *derived.items(), ("_objects", None), ("_static", None), ("_native", None),
                            ("_padded", {}), ("_lock", threading.Lock())):
            object.__setattr__(self, name, value)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"a Checker is immutable: make a new one instead of setting {name!r}")

    def __reduce__(self):  # noqa: ANN204 - its value, without coal's objects (rebuilt on first use)
        return _rebuild, (self.robot, self.shapes, self.obstacles, np.array(self.pairs), self.padding, self.method,
                          self.srdf, self.threads, self._covers)

    def __repr__(self) -> str:
        return (f"Checker({self.robot.name!r}: {len(self.shapes)} shapes, {len(self.obstacles)} obstacles, "
                f"{len(self.pairs)} pairs, padding={self.padding}, method={self.method!r})")

    # ----- the pieces (``names``: the owner of each shape index, robot links then obstacles) --------
    def _coal(self) -> tuple[Any, list[Any]]:
        coal = require("collision checking", "coal", extra="collision")
        if self._objects is None:
            with self._lock:
                if self._objects is None:
                    object.__setattr__(self, "_objects",
                                       [coal_geometry(coal, s) for s in self.shapes + self.obstacles])
        return coal, cast("list[Any]", self._objects)  # set just above

    def _compiled(self) -> Any:
        """The native model (``kinetree._collide``, coal's C++ narrow phase), or None where it was not built."""
        if self._native is None:
            with self._lock:
                if self._native is None:
                    from kinetree.collision._compiled import native_model

                    object.__setattr__(self, "_native", native_model(self) or False)
        return self._native or None

    def _poses(self, q: ArrayLike) -> tuple[np.ndarray, tuple[int, ...]]:
        """``T_root_shape (B, n_shapes, 4, 4)`` for ``q (*batch, nq)`` (obstacles: their fixed poses)."""
        q = self.robot.check_configuration(q)
        batch = q.shape[:-1]
        q2 = q.reshape(-1, self.robot.nq)
        Ts = self.robot.fk(q2)[:, self._link_index] if self.shapes else np.empty((len(q2), 0, 4, 4))
        T_robot = Ts @ self._T_link_shape
        T_obst = np.broadcast_to(np.array([o.T_parent_shape for o in self.obstacles]).reshape(-1, 4, 4),
                                 (len(q2), len(self.obstacles), 4, 4))
        return np.concatenate([T_robot, T_obst], axis=1), batch

    def _candidates(self, T: np.ndarray) -> np.ndarray:
        """``(B, n_pairs)`` bool: pairs whose bounding spheres (padded) overlap."""
        return self._sphere_gaps(T) <= self.padding

    def _sphere_gaps(self, T: np.ndarray) -> np.ndarray:
        """``(B, n_pairs)``: each pair's distance between bounding spheres (a lower bound of theirs)."""
        c = np.einsum("bkij,kj->bki", T[..., :3, :3], self._centers) + T[..., :3, 3]
        a, b = self.pairs[:, 0], self.pairs[:, 1]
        return np.linalg.norm(c[:, a] - c[:, b], axis=-1) - self._radii[a] - self._radii[b]

    def _static_answers(self) -> dict[tuple[int, int], bool]:
        """The exact answer of each pair that cannot move (:attr:`_fixed`), by shape indices."""
        if self._static is None:
            with self._lock:
                if self._static is None and not len(self._fixed):
                    object.__setattr__(self, "_static", {})
            if self._static is None:
                coal, objects = self._coal()
                T, _ = self._poses(self.robot.neutral_configuration())
                answers = {(int(i), int(j)): self._collide(coal, objects, T[0], int(i), int(j))
                           for i, j in self.pairs[self._fixed]}
                with self._lock:
                    object.__setattr__(self, "_static", answers)
        return cast("dict[tuple[int, int], bool]", self._static)  # set just above

    def with_padding(self, padding: float) -> Checker:
        """The same checker at another ``padding`` (m, ≥ 0), sharing its shapes, pairs and covers, with its own
        native model; kept with this one, so asking again is free. The pairs that cannot move keep this
        checker's answers (they never move, so no padding for motion applies to them)."""
        padding = float(padding)
        if not np.isfinite(padding) or padding < 0:
            raise ValueError(f"padding must be a finite number ≥ 0 (metres), got {padding!r}")
        if padding == self.padding:
            return self
        with self._lock:
            copy = self._padded.get(padding)
        if copy is None:
            copy = _rebuild(self.robot, self.shapes, self.obstacles, self.pairs, padding, self.method,
                            self.srdf, self.threads, self._covers)
            object.__setattr__(copy, "_static", dict(self._static_answers()))
            with self._lock:
                copy = self._padded.setdefault(padding, copy)
        return copy

    def _touch(self, T: np.ndarray, i: int, j: int) -> bool:
        """Whether shapes ``i`` and ``j`` collide at ``T (n_shapes, 4, 4)`` by this checker's method (after
        their bounding spheres were found to overlap); a pair that cannot move, exactly."""
        static = self._static_answers().get((i, j))
        if static is not None:
            return static
        if self._covers is not None:  # boxes apart: so are the shapes (as the compiled core decides)
            boxes = cast("tuple[Any, ...]", self._boxes)  # made with the covers
            if boxes_apart(T[i], boxes[i], T[j], boxes[j], self.padding):
                return False
            return self._cover_gap(T, i, j) <= self.padding
        coal, objects = self._coal()
        return self._collide(coal, objects, T, i, j)

    def _cover_gap(self, T: np.ndarray, i: int, j: int) -> float:
        covers = cast("tuple[Any, ...]", self._covers)  # the sphere mode's
        a = placed(covers[i], T[i])
        if covers[j] is None:  # an obstacle primitive: its solid
            return cover_gap(a, None, self.obstacles[j - len(self.shapes)], T[j])
        return cover_gap(a, placed(covers[j], T[j]))

    def _collide(self, coal: Any, objects: list[Any], T: np.ndarray, i: int, j: int) -> bool:
        request = coal.CollisionRequest()
        request.security_margin = self.padding
        result = coal.CollisionResult()
        return bool(coal.collide(objects[i], coal_transform(coal, T[i]), objects[j], coal_transform(coal, T[j]), request,
                                 result))

    # ----- the answers -----------------------------------------------------------------------------
    def in_collision(self, q: ArrayLike) -> bool | np.ndarray:
        """Whether any checked pair is in collision.

        Args:
            q: ``(nq,)`` or ``(*batch, nq)`` configurations; a batch runs in the compiled core on the idle cores.

        Returns:
            A bool for one configuration, ``(*batch,)`` bools for a batch.

        Raises:
            ConfigurationError: ``q`` of the wrong shape or not finite.
        """
        model = self._compiled() if len(self.pairs) else None
        if model is not None:
            from kinetree.collision._compiled import run_native

            q = self.robot.check_configuration(q)
            batch = q.shape[:-1]
            if any(self._static_answers().values()):  # the robot's base hits the scene: every q collides
                return np.ones(batch, dtype=bool) if batch else True
            out = run_native(model, self.robot.fk(q.reshape(-1, self.robot.nq)), self.threads)
            return out.reshape(batch) if batch else bool(out[0])
        T, batch = self._poses(q)
        if not len(self.pairs):
            out = np.zeros(len(T), dtype=bool)
            return out.reshape(batch) if batch else False
        return self._in_collision_python(T, batch)

    def _in_collision_python(self, T: np.ndarray, batch: tuple[int, ...]) -> bool | np.ndarray:
        """As :meth:`in_collision`, pair by pair through coal's Python bindings (the fallback, and the
        compiled path's reference in the tests)."""
        candidates = self._candidates(T)
        out = np.zeros(len(T), dtype=bool)
        for b in np.flatnonzero(candidates.any(axis=1)):
            for p in np.flatnonzero(candidates[b]):
                i, j = self.pairs[p]
                if self._touch(T[b], int(i), int(j)):
                    out[b] = True
                    break
        return out.reshape(batch) if batch else bool(out[0])

    def colliding_pairs(self, q: ArrayLike) -> list[tuple[str, str]]:
        """The pairs in collision at one configuration ``q (nq,)``, by link and obstacle name (each pair
        once, in the order of the checker's pairs)."""
        T, batch = self._poses(q)
        if batch:
            raise ConfigurationError(f"colliding_pairs takes one configuration (nq,), got a batch of shape {batch}")
        names = self.names
        found: dict[tuple[str, str], None] = {}
        if len(self.pairs):
            for p in np.flatnonzero(self._candidates(T)[0]):
                i, j = (int(x) for x in self.pairs[p])
                key = (names[i], names[j])
                if key not in found and self._touch(T[0], i, j):
                    found[key] = None
        return list(found)

    def distance(self, q: ArrayLike) -> tuple[float, tuple[str, str] | None]:
        """The smallest signed distance over the checked pairs at one configuration ``q (nq,)`` and its
        pair: ≥ 0 when free, minus the penetration depth when not (padding not subtracted); ``(inf, None)``
        without pairs. With ``method="spheres"``, a lower bound of the distance instead: per pair the larger
        of the bounding spheres' and the covers' gaps (≤ 0 where the covers touch, but not a depth); exact
        for a pair whose bounding boxes are apart, or that cannot move."""
        T, batch = self._poses(q)
        if batch:
            raise ConfigurationError(f"distance takes one configuration (nq,), got a batch of shape {batch}")
        if not len(self.pairs):
            return float("inf"), None
        lower = self._sphere_gaps(T)[0]  # no pair is closer than this
        best, best_pair = float("inf"), None
        names = self.names
        for p in np.argsort(lower, kind="stable"):
            if lower[p] > best:
                break
            i, j = (int(x) for x in self.pairs[p])
            if (self._covers is not None and (i, j) not in self._static_answers()
                    and not boxes_apart(T[0, i], cast("tuple[Any, ...]", self._boxes)[i], T[0, j],
                                        cast("tuple[Any, ...]", self._boxes)[j], self.padding)):
                d = max(float(lower[p]), self._cover_gap(T[0], i, j))
                if d < best:
                    best, best_pair = d, (names[i], names[j])
                continue
            coal, objects = self._coal()
            result = coal.DistanceResult()
            d = float(coal.distance(objects[i], coal_transform(coal, T[0, i]), objects[j], coal_transform(coal, T[0, j]),
                                    coal.DistanceRequest(), result))
            if d < best:
                best, best_pair = d, (names[i], names[j])
        return best, best_pair


def _fixed_pairs(robot: Robot, shapes: tuple, pairs: np.ndarray) -> np.ndarray:
    """``(k,)`` the indices of the pairs that cannot move: a shape on the root link's rigid body against an
    obstacle (read-only)."""
    body = rigid_bodies(robot)
    root = body[robot.root_link]
    n = len(shapes)
    out = np.array([p for p, (i, j) in enumerate(pairs) if j >= n and body[shapes[i].owner] == root], dtype=np.int64)
    out.setflags(write=False)
    return out


def _obstacle_name(shape: Shape) -> str:
    """A point's obstacle is its cloud's name."""
    name = shape.owner
    return name[: name.rindex("[")] if shape.label == "point" and name.endswith("]") else name


def _rebuild(robot: Robot, shapes: tuple, obstacles: tuple, pairs: np.ndarray, padding: float, method: str,
             srdf: Srdf | None, threads: int | None = None, covers: tuple | None = None) -> Checker:
    checker = Checker.__new__(Checker)
    checker._set(robot, shapes, obstacles, pairs, padding, method, srdf, threads, covers)
    return checker
