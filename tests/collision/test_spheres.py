"""``method="spheres"``: each cover holds its shape (every point of a primitive's solid, every point of a
mesh's surface, for closed, open and non-convex meshes), so the sphere checks never say free where the
Pinocchio + coal oracle finds a collision; the compiled and the Python checks agree; distances are lower
bounds and colliding pairs a superset of the exact ones."""

from __future__ import annotations

import pickle

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kinetree.collision import Checker, Scene, Shape, robot_shapes
from kinetree.collision._spheres import ROUNDING, sphere_cover
from tests.collision._oracle import ROBOTS, SHARE, Oracle, _load_kinetree
from tests.collision.test_world_pinocchio import ROBOT_FILES, TABLE, _scene, _spec

trimesh = pytest.importorskip("trimesh")


def _uncovered(points: np.ndarray, cover: np.ndarray) -> np.ndarray:
    """The points no sphere of the cover holds."""
    d = np.linalg.norm(points[:, None] - cover[None, :, :3], axis=2) - cover[None, :, 3]
    return points[d.min(axis=1) > 0]


def _solid_points(kind: str, size: tuple, rng: np.random.Generator, n: int = 4000) -> np.ndarray:
    """Points filling a primitive's solid, its boundary included (corners, rims, caps)."""
    u = rng.uniform(-1, 1, size=(n, 3))
    u[: n // 4] = np.sign(u[: n // 4])  # corners and edges of the unit cube: the hardest points
    if kind == "box":
        return u * np.asarray(size) / 2
    r = size[0]
    disc = u[:, :2] / np.maximum(np.linalg.norm(u[:, :2], axis=1, keepdims=True), 1.0)
    if kind == "sphere":
        v = u / np.maximum(np.linalg.norm(u, axis=1, keepdims=True), 1.0)
        return v * r
    z = u[:, 2:] * size[1] / 2
    p = np.column_stack([disc * r, z])
    if kind == "capsule":  # and the caps' points, beyond the ends
        v = u / np.maximum(np.linalg.norm(u, axis=1, keepdims=True), 1.0) * r
        p = np.concatenate([p, v + (0, 0, size[1] / 2), v - (0, 0, size[1] / 2)])
    return p


_size = st.floats(0.002, 2.0)


@settings(max_examples=60, deadline=None)
@given(kind=st.sampled_from(["box", "sphere", "cylinder", "capsule"]), size=st.tuples(_size, _size, _size),
       seed=st.integers(0, 2**16))
def test_a_primitive_s_cover_holds_its_solid(kind, size, seed):
    size = size if kind == "box" else size[:1] if kind == "sphere" else size[:2]
    cover = sphere_cover(Shape("o", 0, kind, tuple(size), np.eye(4)))
    assert 1 <= len(cover) <= 48
    assert not len(_uncovered(_solid_points(kind, size, np.random.default_rng(seed)), cover))


def _surface_points(vertices: np.ndarray, faces: np.ndarray, n: int = 20000) -> np.ndarray:
    mesh = trimesh.Trimesh(vertices, faces, process=False)
    edges = vertices[faces][:, [0, 1, 2, 0]]
    t = np.linspace(0, 1, 7)[:, None, None]
    on_edges = (edges[:, None, :-1] * (1 - t) + edges[:, None, 1:] * t).reshape(-1, 3)
    return np.concatenate([np.asarray(mesh.sample(n, seed=0)), vertices[np.unique(faces)], on_edges])


def _meshes() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    torus = trimesh.creation.torus(0.3, 0.08)  # closed, not convex
    cup = trimesh.creation.icosphere(2, 0.2)  # open: a sphere with a cap cut off
    keep = cup.triangles_center[:, 2] < 0.12
    plate = (np.array([[0, 0, 0], [1.5, 0, 0], [0, 0.9, 0.0]]), np.array([[0, 1, 2]]))  # one big flat triangle
    parts = trimesh.util.concatenate([trimesh.creation.box((0.4, 0.05, 0.05)),
                                      trimesh.creation.box((0.05, 0.05, 0.3)).apply_translation((0.3, 0, 0.2))])
    return {"torus": (torus.vertices, torus.faces), "open cup": (cup.vertices, cup.faces[keep]), "plate": plate,
            "two boxes": (parts.vertices, parts.faces)}


@pytest.mark.parametrize("name", list(_meshes()))
def test_a_mesh_s_cover_holds_its_surface(name):
    vertices, faces = (np.asarray(a) for a in _meshes()[name])
    cover = sphere_cover(Shape("m", 0, "mesh", (1.0, 1.0, 1.0), np.eye(4), np.asarray(vertices, float),
                               np.asarray(faces, np.int64)))
    assert 1 <= len(cover) <= 48 and np.all(cover[:, 3] > ROUNDING)
    assert not len(_uncovered(_surface_points(vertices, faces), cover))


@pytest.mark.parametrize("name", list(ROBOT_FILES))
def test_every_collision_mesh_of_the_robots_is_covered_and_the_cover_is_snug(name):
    robot = _load_kinetree(ROBOTS / ROBOT_FILES[name][0])
    for shape in robot_shapes(robot, package_roots=[SHARE]):
        cover = sphere_cover(shape)
        if shape.kind == "mesh":
            assert not len(_uncovered(_surface_points(shape.vertices, shape.faces, 5000), cover)), shape.owner
            # snug: no sphere reaches farther from the mesh's centre than the bounding sphere and a third
            reach = np.linalg.norm(cover[:, :3] - shape._local_center(), axis=1) + cover[:, 3]
            assert reach.max() < 1.34 * shape.radius, shape.owner
        assert sphere_cover(shape) is cover or shape.kind != "mesh"  # built once per mesh


def _checkers(name: str, specs) -> tuple:
    urdf, srdf = (ROBOTS / f for f in ROBOT_FILES[name])
    robot = _load_kinetree(urdf)
    scene, obstacles = _scene(specs)
    exact = Checker(robot, srdf=srdf, scene=scene, package_roots=[SHARE])
    spheres = Checker(robot, srdf=srdf, scene=scene, package_roots=[SHARE], method="spheres")
    return robot, exact, spheres, Oracle(robot, urdf, srdf, obstacles)


def _never_free_where_the_oracle_collides(name: str, specs, n: int, seed: int) -> tuple[float, float]:
    robot, exact, spheres, oracle = _checkers(name, specs)
    Q = robot.random_configuration(np.random.default_rng(seed), (n,))
    theirs = np.array([oracle.in_collision(q) for q in Q])
    ours = spheres.in_collision(Q)
    missed = np.flatnonzero(theirs & ~ours)
    assert not len(missed), f"spheres say free at q[{missed[0]}] where Pinocchio finds a collision"
    assert not np.any(exact.in_collision(Q) & ~ours)
    return float(theirs.mean()), float(ours.mean())


@pytest.mark.parametrize("name", list(ROBOT_FILES))
def test_spheres_never_miss_a_collision_in_the_table_scene_or_with_the_robot_itself(name):
    theirs, ours = _never_free_where_the_oracle_collides(name, TABLE, 300, 5)
    assert 0.05 < theirs <= ours < 0.99
    theirs, ours = _never_free_where_the_oracle_collides(name, [], 300, 6)
    assert theirs <= ours


@settings(max_examples=10, deadline=None)
@given(specs=st.lists(_spec, min_size=1, max_size=5), name=st.sampled_from(list(ROBOT_FILES)),
       seed=st.integers(0, 2**16))
def test_spheres_never_miss_a_collision_in_generated_scenes(specs, name, seed):
    _never_free_where_the_oracle_collides(
        name, [(k, s if k == "box" else s[:1] if k == "sphere" else s[:2], p, u) for k, s, p, u in specs], 20, seed)


def test_compiled_and_python_sphere_checks_agree_and_bound_the_exact_answers():
    robot, exact, spheres, _ = _checkers("panda", TABLE)
    Q = robot.random_configuration(np.random.default_rng(8), (200,))
    T, batch = spheres._poses(Q)
    native = spheres.in_collision(Q)
    assert np.array_equal(spheres._in_collision_python(T, batch), native)
    for q in Q[:25]:
        d_exact, _ = exact.distance(q)
        d_spheres, pair = spheres.distance(q)
        assert d_spheres <= max(d_exact, 0.0) + 1e-9  # a lower bound of the distance (not of a depth)
        assert (d_spheres <= 0) == bool(spheres.in_collision(q)) or spheres.padding
        assert set(exact.colliding_pairs(q)) <= set(spheres.colliding_pairs(q))
        assert bool(spheres.colliding_pairs(q)) == bool(spheres.in_collision(q))


def test_a_sphere_checker_pickles_with_its_covers_and_answers_the_same():
    robot, _, spheres, _ = _checkers("ur5", TABLE[:2])
    again = pickle.loads(pickle.dumps(spheres))
    assert again.method == "spheres" and all(
        (a is None and b is None) or np.array_equal(a, b) for a, b in zip(again._covers, spheres._covers))
    Q = robot.random_configuration(np.random.default_rng(2), (64,))
    assert np.array_equal(again.in_collision(Q), spheres.in_collision(Q))


def test_padding_grows_the_spheres_too():
    robot, _, spheres, _ = _checkers("panda", TABLE)
    padded = Checker(robot, srdf=spheres.srdf, scene=Scene(spheres.obstacles), package_roots=[SHARE],
                     method="spheres", padding=0.05)
    Q = robot.random_configuration(np.random.default_rng(4), (300,))
    a, b = spheres.in_collision(Q), padded.in_collision(Q)
    assert np.all(b[a]) and b.sum() > a.sum()


def test_an_unknown_method_names_the_valid_ones():
    robot = _load_kinetree(ROBOTS / ROBOT_FILES["ur5"][0])
    with pytest.raises(ValueError, match=r"method must be one of \('exact', 'spheres'\), got 'sphere'"):
        Checker(robot, method="sphere")
