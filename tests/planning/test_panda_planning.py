"""The Panda in the MotionBenchMaker cage (its MoveIt request and scene): the planned path checked by the
Pinocchio + coal oracle along every segment, finer than the planner looks; the motion bound behind the edge
proof checked against the meshes' vertices; requests and bad starts and goals."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from kinetree.collision import Checker, Scene, robot_shapes
from kinetree.planning import Request, RequestError, plan
from kinetree.planning._motion import displacement, motion_bounds
from kinetree.planning._space import Space
from kinetree.planning._validity import Validity
from tests.collision._oracle import ROBOTS, SHARE, Oracle, _load_kinetree, coal

MOVEIT = Path(__file__).resolve().parents[1] / "data" / "moveit"
URDF, SRDF = "panda_description/urdf/panda.urdf", "panda_description/srdf/panda.srdf"


@pytest.fixture(scope="module")
def cage():
    robot = _load_kinetree(ROBOTS / URDF)
    scene = Scene.from_moveit(MOVEIT / "cage_panda_scene.yaml")
    checker = Checker(robot, srdf=ROBOTS / SRDF, scene=scene, package_roots=[SHARE])
    obstacles = [(o.owner, {"box": lambda s: coal.Box(*s)}[o.kind](o.size), o.T_parent_shape) for o in scene.obstacles]
    oracle = Oracle(robot, ROBOTS / URDF, ROBOTS / SRDF, obstacles)
    return robot, checker, oracle


def _dense(path: np.ndarray, step: float) -> np.ndarray:
    out = [path[:1]]
    for a, b in zip(path[:-1], path[1:]):
        n = max(1, int(np.ceil(np.max(np.abs(b - a)) / step)))
        out.append(a + (np.arange(1, n + 1) / n)[:, None] * (b - a))
    return np.concatenate(out)


def test_the_cage_request_is_planned_and_every_segment_is_free_by_the_oracle(cage):
    robot, checker, oracle = cage
    start, goal, joints = Request.from_moveit(MOVEIT / "cage_panda_request.yaml").configurations(robot)
    result = plan(checker, start, goal, joints=joints, rng=0, time_limit=30)
    assert result.solved, result.reason
    assert np.array_equal(result.path[0], start) and np.array_equal(result.path[-1], goal)
    assert result.joints == joints and np.all(result.path[:, 7] == start[7])  # the fingers are not planned
    dense = _dense(result.path, 0.002)
    hits = [k for k, q in enumerate(dense) if oracle.in_collision(q)]
    assert not hits, f"{len(hits)} of {len(dense)} configurations along the path collide, the first at {dense[hits[0]]}"
    again = plan(checker, start, goal, joints=joints, rng=0, time_limit=30)
    assert np.array_equal(again.path, result.path)


def test_the_motion_bound_holds_for_every_vertex_of_every_mesh(cage):
    robot, checker, _ = cage
    space = Space.of(robot, robot.neutral_configuration())
    bounds = motion_bounds(space, checker)
    shapes = robot_shapes(robot, package_roots=[SHARE])
    owners = list(dict.fromkeys(s.owner for s in shapes))
    rng = np.random.default_rng(3)
    for _ in range(8):
        a, b = space.sample(rng, 2)
        t = np.linspace(0, 1, 201)[:, None]
        Ts = robot.fk(space.full(a + t * (b - a)))
        bound = bounds @ np.abs(b - a)  # per link with shapes, in owners' order
        for row, link in enumerate(owners):
            T = Ts[:, robot.link_index(link)]
            pts = np.concatenate([s.vertices if s.vertices is not None else np.zeros((1, 3)) for s in shapes
                                  if s.owner == link and s.kind == "mesh"] or [np.zeros((1, 3))])
            world = np.einsum("tij,pj->tpi", T[:, :3, :3], pts) + T[:, None, :3, 3]
            moved = np.linalg.norm(world - world[:1], axis=2).max()
            assert moved <= bound[row] + 1e-9, (link, moved, bound[row])
        assert displacement(bounds, b - a) == pytest.approx(bound.max())


def _request_space(cage):
    """The cage request's start, the space of its planned joints, and the proven-edge validity there."""
    robot, checker, _ = cage
    start, _, joints = Request.from_moveit(MOVEIT / "cage_panda_request.yaml").configurations(robot)
    space = Space.of(robot, start, joints)
    return start, space, Validity(space, checker)


def test_an_edge_said_free_is_free_all_along(cage):
    _, _, oracle = cage
    _, space, check = _request_space(cage)
    rng = np.random.default_rng(5)
    said = 0
    while said < 4:
        a = space.sample(rng, 1)[0]
        if not check.free(a[None])[0]:
            continue
        b = a + rng.normal(scale=0.4, size=space.n)
        b = np.clip(b, space.lower, space.upper)
        if check.edge(a, b):
            said += 1
            dense = space.full(_dense(np.array([a, b]), 0.001))
            assert not any(oracle.in_collision(q) for q in dense)


def test_the_radius_known_free_about_an_end_is_at_most_half_its_clearance(cage):
    _, checker, _ = cage
    start, space, check = _request_space(cage)
    rng = np.random.default_rng(8)
    seen = set()
    for x in [space.planned(start)] + list(space.sample(rng, 60)):
        if not check.free(x[None])[0]:
            continue
        d, _ = checker.distance(space.full(x))
        r = check.clearance_radius(x)
        assert 0.0 <= r <= d / 2 + 1e-12, (r, d)
        if d > check.clearance:  # free at the rung below d: at most a factor 2 lost, the top rung the most
            assert r >= min(d / 4, check.length(0) / 2) - 1e-9, (r, d)
        else:  # below the finest rung: half the distance itself
            assert r == pytest.approx(max(0.0, d / 2))
        seen.add(r == check.length(0) / 2)
    assert seen == {True, False}  # both a far end (the top rung) and a near one were met


def test_bad_starts_goals_and_requests_say_why(cage, tmp_path):
    robot, checker, _ = cage
    start, goal, joints = Request.from_moveit(MOVEIT / "cage_panda_request.yaml").configurations(robot)
    into = start.copy()
    into[1], into[3] = 1.2, -0.4  # the arm thrown forward into the cage
    pairs = checker.colliding_pairs(into)
    assert pairs
    result = plan(checker, into, goal, joints=joints)
    assert not result.solved and result.reason.startswith("the start is in collision: ")
    assert f"{pairs[0][0]}–{pairs[0][1]}" in result.reason
    far = goal.copy()
    far[3] = 0.5
    result = plan(checker, start, far, joints=joints)
    assert not result.solved and "the goal: joint 'panda_joint4' at 0.5 is outside its limits" in result.reason
    text = (MOVEIT / "cage_panda_request.yaml").read_text().replace("joint_name: panda_joint5", "joint_name: panda_jiont5")
    bad = tmp_path / "request.yaml"
    bad.write_text(text)
    with pytest.raises(RequestError, match=r"request\.yaml:\d+: joint 'panda_jiont5' is not a joint of the robot.*"
                                           r"did you mean 'panda_joint5'"):
        Request.from_moveit(bad).configurations(robot)


def test_a_goal_given_as_a_pose_is_reached_by_a_collision_free_ik_solution(cage):
    robot, checker, oracle = cage
    start, goal, joints = Request.from_moveit(MOVEIT / "cage_panda_request.yaml").configurations(robot)
    T = robot.fk(goal, "panda_hand")
    result = plan(checker, start, T, link="panda_hand", joints=joints, rng=1, time_limit=30)
    assert result.solved, result.reason
    assert np.allclose(robot.fk(result.path[-1], "panda_hand"), T, atol=1e-6)
    assert not oracle.in_collision(result.path[-1]) and np.array_equal(result.path[0], start)
    with pytest.raises(Exception, match="needs link="):
        plan(checker, start, T, joints=joints)


def test_time_parametrize_follows_the_segments_within_the_limits(cage):
    pytest.importorskip("toppra")
    robot, checker, _ = cage
    start, goal, joints = Request.from_moveit(MOVEIT / "cage_panda_request.yaml").configurations(robot)
    result = plan(checker, start, goal, joints=joints, rng=0, time_limit=30)
    trajectory = result.time_parametrize(acceleration=2.0)
    v = result.velocity_limits
    assert v == pytest.approx([2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61])  # the URDF's
    assert trajectory.duration > 0 and np.all(np.diff(trajectory.times) > 0)
    assert np.all(np.abs(trajectory.velocities[:, result.index]) <= v * (1 + 1e-3))
    assert np.all(np.abs(trajectory.accelerations[:, result.index]) <= 2.0 * (1 + 1e-3))
    for w in result.path:  # every waypoint met, at rest
        k = int(np.argmin(np.linalg.norm(trajectory.positions - w, axis=1)))
        assert np.allclose(trajectory.positions[k], w, atol=1e-12)
        assert np.allclose(trajectory.velocities[k], 0, atol=1e-6)
    # between waypoints it stays on the straight segment
    for q in trajectory.positions[:: max(1, len(trajectory.times) // 50)]:
        d = [_off_segment(q, a, b) for a, b in zip(result.path[:-1], result.path[1:])]
        assert min(d) < 1e-6
    assert np.allclose(trajectory.at(trajectory.duration), goal)
    with pytest.raises(Exception, match="acceleration must be a positive number or 7"):
        result.time_parametrize(acceleration=[1.0, 2.0])


def _off_segment(q: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    d = b - a
    t = float(np.clip(np.dot(q - a, d) / max(np.dot(d, d), 1e-300), 0.0, 1.0))
    return float(np.linalg.norm(q - (a + t * d)))


def test_many_problems_on_dask_give_what_each_gives_alone(cage):
    distributed = pytest.importorskip("distributed")
    from kinetree.planning import plan_many
    from kinetree.planning._many import _one

    robot, checker, _ = cage
    start, goal, joints = Request.from_moveit(MOVEIT / "cage_panda_request.yaml").configurations(robot)
    near = [start.copy(), start.copy()]
    near[0][0] += 0.4
    near[1][2] -= 0.3
    problems = [(start, g) for g in near]
    options = dict(joints=joints, time_limit=20)
    with distributed.Client(processes=False, n_workers=1, threads_per_worker=2, dashboard_address=None) as client:
        remote = plan_many(checker, problems, client=client, rng=3, **options)
    alone = [_one(checker, s, g, 3, i, options) for i, (s, g) in enumerate(problems)]
    assert all(r.solved for r in remote)
    assert all(np.array_equal(a.path, b.path) for a, b in zip(remote, alone))


def test_a_sphere_checker_plans_paths_free_by_the_meshes_and_says_when_its_covers_bulge(cage):
    robot, checker, oracle = cage
    spheres = Checker(robot, srdf=ROBOTS / SRDF, scene=Scene.from_moveit(MOVEIT / "cage_panda_scene.yaml"),
                      package_roots=[SHARE], method="spheres")
    start, goal, joints = Request.from_moveit(MOVEIT / "cage_panda_request.yaml").configurations(robot)
    space = Space.of(robot, start, joints)
    rng = np.random.default_rng(21)
    ends = []
    while len(ends) < 2:  # free by the covers (so by the meshes too)
        q = space.full(space.sample(rng, 1)[0])
        if not spheres.in_collision(q):
            ends.append(q)
    result = plan(spheres, *ends, joints=joints, rng=1, time_limit=30)
    assert result.solved, result.reason
    dense = _dense(result.path, 0.002)
    assert not any(oracle.in_collision(q) for q in dense)
    assert spheres.in_collision(goal) and not checker.in_collision(goal)  # the request's goal is that close
    reason = plan(spheres, start, goal, joints=joints).reason
    assert reason.startswith("the goal is in collision by the sphere covers"), reason
    assert "by the sphere covers" in reason and "method='exact'" in reason, reason
