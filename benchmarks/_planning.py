"""Motion planning side by side (benchmarks/run.py): kinetree, VAMP and OMPL + Pinocchio on the same problems.

The problems are the MotionBenchMaker cage of ``tests/data/moveit`` (its request) and goals drawn in it: the
request's start, and goal configurations uniform within the arm's limits that are free by the exact meshes
and by VAMP's spheres. kinetree plans with ``Checker`` (the meshes, every edge proven free), VAMP with its own
Panda spheres (``rrtc``; its simplification separately), OMPL's RRTConnect with a Pinocchio + coal validity
checker at its default motion resolution (what a Python user assembles today). Every kinetree path is then
checked by Pinocchio + coal along every segment every 0.002 rad.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

import kinetree

MOVEIT = Path(__file__).resolve().parents[1] / "tests" / "data" / "moveit"


def _problems(robot, checker, vamp_env, n: int):  # noqa: ANN001, ANN202
    from kinetree.planning import Request

    start, goal, joints = Request.from_moveit(MOVEIT / "cage_panda_request.yaml").configurations(robot)
    rng = np.random.default_rng(11)
    idx = np.array([robot.q_slice(j).start for j in joints])
    return [(start, goal)] + [(start, _free(robot, idx, checker, vamp_env, rng, start)) for _ in range(n - 1)], joints


def _free(robot, idx, checker, vamp_env, rng, base):  # noqa: ANN001, ANN202
    """``base`` with the coordinates ``idx`` drawn uniform in their limits until free by the meshes and VAMP."""
    while True:
        q = np.array(base, dtype=float)
        q[idx] = rng.uniform(robot.lower_limits[idx], robot.upper_limits[idx])
        if not checker.in_collision(q) and (vamp_env is None or _vamp_valid(q, vamp_env)):
            return q


def _oracle(robot, urdf, srdf, scene):  # noqa: ANN001, ANN202
    """Pinocchio + coal for the robot among the scene's boxes and cylinders."""
    import coal

    from tests.collision._oracle import Oracle

    shapes = {"box": lambda o: coal.Box(*o.size), "cylinder": lambda o: coal.Cylinder(*o.size)}
    return Oracle(robot, urdf, srdf, [(o.owner, shapes[o.kind](o), o.T_parent_shape) for o in scene.obstacles])


def _kinetree(checker, problems, joints, oracle, **options):  # noqa: ANN001, ANN202
    """``([(solved, seconds), …], [PlanResult, …], paths with a collision by the oracle every 0.002 rad)``
    (``oracle`` None: not checked, 0)."""
    from kinetree.planning import plan

    results = [plan(checker, s, g, joints=joints, rng=k, time_limit=30, **options) for k, (s, g) in enumerate(problems)]
    bad = sum(any(oracle.in_collision(q) for q in _dense(r.path, 0.002)) for r in results
              if r.solved and oracle is not None)
    return [(r.solved, r.time) for r in results], results, bad


def _vamp(vamp, env, problems, simplify: bool = False):  # noqa: ANN001, ANN202
    """VAMP's rrtc on ``problems``: ``[(solved, seconds searching), …]`` and, with ``simplify``, the same with
    its simplification added."""
    vr, planner, settings, simp_settings = vamp.configure_robot_and_planner_with_kwargs("panda", "rrtc")
    search, simplified = [], []
    for s, g in problems:
        sampler = vamp.panda.halton()
        t = time.perf_counter()
        res = planner(s[:7].tolist(), g[:7].tolist(), env, settings, sampler)
        t_plan = time.perf_counter() - t
        search.append((bool(res.solved), t_plan))
        if simplify:
            t = time.perf_counter()
            if res.solved:
                vr.simplify(res.path, env, simp_settings, sampler)
            simplified.append((bool(res.solved), t_plan + time.perf_counter() - t))
    return search, simplified


def _at(x: float, y: float, z: float, yaw: float = 0.0) -> np.ndarray:
    T = np.eye(4)
    c, s = np.cos(yaw), np.sin(yaw)
    T[:2, :2] = [[c, -s], [s, c]]
    T[:3, 3] = (x, y, z)
    return T


def _scenes():  # noqa: ANN202
    """MotionBenchMaker-style scenes beside the cage: a table with things on it, and a shelf of three boards."""
    from kinetree.collision import Scene

    table = (Scene().with_box("table", (0.8, 1.2, 0.04), _at(0.65, 0.0, 0.28))
             .with_box("crate", (0.2, 0.25, 0.18), _at(0.55, -0.3, 0.39, 0.3))
             .with_box("book", (0.15, 0.22, 0.05), _at(0.75, 0.25, 0.325, -0.4))
             .with_cylinder("can", 0.04, 0.14, _at(0.5, 0.15, 0.37))
             .with_cylinder("bottle", 0.035, 0.26, _at(0.8, -0.05, 0.43)))
    shelf = Scene()
    for k, z in enumerate((0.25, 0.6, 0.95)):
        shelf = shelf.with_box(f"board{k}", (0.35, 0.9, 0.025), _at(0.75, 0.0, z))
    shelf = (shelf.with_box("left", (0.35, 0.025, 1.0), _at(0.75, -0.45, 0.6))
             .with_box("right", (0.35, 0.025, 1.0), _at(0.75, 0.45, 0.6))
             .with_box("back", (0.025, 0.9, 1.0), _at(0.93, 0.0, 0.6)))
    return {"table": table, "shelf": shelf}


def scene_rows(robot, urdf, srdf, share, quick: bool, rows: list, notes: list) -> None:  # noqa: ANN001
    """kinetree against VAMP on random free start–goal pairs in the table and shelf scenes."""
    from kinetree.collision import Checker

    from benchmarks._collision import _vamp_environment

    try:
        import vamp
    except ImportError:
        vamp = None
    arm = [f"panda_joint{i}" for i in range(1, 8)]
    idx = np.array([robot.q_slice(j).start for j in arm])
    for name, scene in _scenes().items():
        checker = Checker(robot, srdf=srdf, scene=scene, package_roots=[share])
        env = _vamp_environment(scene) if vamp is not None else None
        rng = np.random.default_rng(5)
        base = robot.neutral_configuration()
        problems = [tuple(_free(robot, idx, checker, env, rng, base) for _ in range(2))
                    for _ in range(2 if quick else 10)]
        kt, _, bad = _kinetree(checker, problems, arm, _oracle(robot, urdf, srdf, scene))
        _row(rows, f"{name}: kinetree plan, with simplification", kt)
        notes.append(f"planning, {name} scene: {len(problems)} random free start–goal pairs; kinetree paths with a "
                     f"collision by Pinocchio + coal every 0.002 rad: {bad}")
        if vamp is not None:
            _vamp(vamp, env, problems[:1])  # its first call in a scene sets itself up: not timed
            _row(rows, f"{name}: VAMP rrtc (its spheres), search only", _vamp(vamp, env, problems)[0])


def _vamp_valid(q, env) -> bool:  # noqa: ANN001
    import vamp

    return bool(vamp.panda.validate(np.asarray(q[:7], dtype=np.float32), env))


def _ompl(model, geom, lower, upper, robot, idx, start):  # noqa: ANN001, ANN202
    """OMPL RRTConnect over the arm with a Pinocchio + coal validity callback."""
    import pinocchio as pin
    from ompl import base as ob
    from ompl import geometric as og

    from tests.fk.test_pinocchio_corpus import _pin_q

    data, gdata = model.createData(), pin.GeometryData(geom)
    space = ob.RealVectorStateSpace(len(idx))
    bounds = ob.RealVectorBounds(len(idx))
    for k in range(len(idx)):
        bounds.setLow(k, float(lower[k]))
        bounds.setHigh(k, float(upper[k]))
    space.setBounds(bounds)
    setup = og.SimpleSetup(space)

    def valid(state) -> bool:  # noqa: ANN001
        q = start.copy()
        q[idx] = [state[k] for k in range(len(idx))]
        return not pin.computeCollisions(model, data, geom, gdata, _pin_q(model, robot, q), True)

    setup.setStateValidityChecker(valid)
    setup.setPlanner(og.RRTConnect(setup.getSpaceInformation()))

    def solve(goal, limit: float) -> tuple[bool, float]:  # noqa: ANN001
        s, g = space.allocState(), space.allocState()
        for k, i in enumerate(idx):
            s[k], g[k] = float(start[i]), float(goal[i])
        setup.clear()
        setup.setStartAndGoalStates(s, g)
        t = time.perf_counter()
        solved = setup.solve(limit)
        return bool(solved) and setup.haveExactSolutionPath(), time.perf_counter() - t

    return solve


def planning_rows(quick: bool, rows: list, notes: list) -> None:
    from kinetree.collision import Checker, Scene
    from kinetree.planning import plan

    from benchmarks._collision import _vamp_environment
    from benchmarks.run import corpus_path

    urdf = corpus_path("panda_description/urdf/panda.urdf")
    robots = next(p for p in urdf.parents if p.name == "robots" and p.parent.name == "example-robot-data")
    share, srdf = robots.parent.parent, robots / "panda_description/srdf/panda.srdf"
    robot = kinetree.load(urdf)
    scene = Scene.from_moveit(MOVEIT / "cage_panda_scene.yaml")
    checker = Checker(robot, srdf=srdf, scene=scene, package_roots=[share])
    try:
        import vamp
        env = _vamp_environment(scene)
    except ImportError:
        vamp, env = None, None
        notes.append("VAMP not installed (pip install ../shared/wheels/vamp_planner-*.whl): no VAMP planning rows")
    n = 4 if quick else 20
    problems, joints = _problems(robot, checker, env, n)
    idx = np.array([robot.q_slice(j).start for j in joints])
    kt, _, bad_paths = _kinetree(checker, problems, joints, _oracle(robot, urdf, srdf, scene))
    _, raw, _ = _kinetree(checker, problems, joints, None, simplify=False)
    sequential = sum(t for _, t in kt)
    _row(rows, "kinetree plan (exact meshes, edges proven), with simplification", kt)
    _row(rows, "kinetree plan, search only", [(r.solved, r.planning_time) for r in raw])
    from benchmarks._loaded import busy_processes
    from kinetree.engine._threads import available_cores
    from kinetree.planning import plan_many

    t = time.perf_counter()
    many = plan_many(checker, problems, joints=joints, time_limit=30)
    wall = time.perf_counter() - t
    rows.append((f"kinetree plan_many, {len(problems)} problems on {available_cores()} threads: wall time per "
                 f"problem (one after another: {sequential / len(problems) * 1e3:.0f} ms)",
                 len(many), sum(r.solved for r in many), wall / len(many), float("nan")))
    if vamp is not None:  # VAMP's first call sets itself up: not timed
        _vamp(vamp, env, problems[:1])
    with busy_processes(available_cores()):
        loaded = [plan(checker, s, g, joints=joints, rng=k, time_limit=30) for k, (s, g) in enumerate(problems)]
        loaded_vamp = _vamp(vamp, env, problems)[0] if vamp is not None else None
    _row(rows, f"kinetree plan with simplification, {available_cores()} busy processes",
         [(r.solved, r.time) for r in loaded])
    if loaded_vamp is not None:
        _row(rows, f"VAMP rrtc, {available_cores()} busy processes", loaded_vamp)
    if vamp is not None:
        v, v_simp = _vamp(vamp, env, problems, simplify=True)
        _row(rows, "VAMP rrtc (its spheres), search only", v)
        _row(rows, "VAMP rrtc + simplify", v_simp)
    try:
        from benchmarks._collision import pinocchio_geometry

        model, geom = pinocchio_geometry(urdf, srdf, share, scene)
        solve = _ompl(model, geom, robot.lower_limits[idx], robot.upper_limits[idx], robot, idx, problems[0][0])
        o = [solve(g, 10.0 if quick else 30.0) for _, g in problems[: max(2, n // 4)]]
        _row(rows, f"OMPL RRTConnect + Pinocchio/coal validity ({len(o)} problems)", o)
    except ImportError as e:
        notes.append(f"OMPL not installed ({e}): no OMPL rows")
    scene_rows(robot, urdf, srdf, share, quick, rows, notes)
    notes.append(f"planning: {len(problems)} Panda problems in the MotionBenchMaker cage (the request's, and goals "
                 f"drawn free by the meshes and VAMP's spheres); kinetree paths with a collision by Pinocchio + coal "
                 f"every 0.002 rad: {bad_paths}")


def _dense(path: np.ndarray, step: float) -> np.ndarray:
    out = [path[:1]]
    for a, b in zip(path[:-1], path[1:]):
        m = max(1, int(np.ceil(np.max(np.abs(b - a)) / step)))
        out.append(a + (np.arange(1, m + 1) / m)[:, None] * (b - a))
    return np.concatenate(out)


def _row(rows: list, label: str, results: list) -> None:
    solved = [t for ok, t in results if ok]
    med = float(np.median(solved)) if solved else float("nan")
    p95 = float(np.percentile(solved, 95)) if solved else float("nan")
    rows.append((label, len(results), sum(ok for ok, _ in results), med, p95))
