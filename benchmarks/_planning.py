"""Motion planning side by side (benchmarks/run.py): kinetree, VAMP and OMPL + Pinocchio on the same problems.

The problems are the MotionBenchMaker cage of ``tests/data/moveit`` (its request, and goals drawn in it: the
request's start, and goal configurations uniform within the arm's limits that are free by the exact meshes and
by VAMP's spheres), then table, shelf and box problems for the Panda and the UR5
(benchmarks/_planning_scenes.py). kinetree plans with a ``Checker`` two ways, every edge proven free: exact
(the meshes) and ``method="spheres"`` (covers that hold the meshes, so proven free by the meshes too); VAMP with
its own robots' spheres (``rrtc``; its simplification separately); OMPL's RRTConnect with a Pinocchio + coal
validity checker at its default motion resolution (what a Python user assembles today). Every kinetree path is
then checked by Pinocchio + coal along every segment every 0.002 rad.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

import kinetree

MOVEIT = Path(__file__).resolve().parents[1] / "tests" / "data" / "moveit"


def _problems(robot, checker, vamp_env, n: int):
    from kinetree.planning import Request

    start, goal, joints = Request.from_moveit(MOVEIT / "cage_panda_request.yaml").configurations(robot)
    rng = np.random.default_rng(11)
    idx = np.array([robot.q_slice(j).start for j in joints])
    return [(start, goal)] + [(start, _free(robot, idx, checker, vamp_env, rng, start)) for _ in range(n - 1)], joints


def _free(robot, idx, checker, vamp_env, rng, base):
    """``base`` with the coordinates ``idx`` drawn uniform in their limits until free by the meshes and VAMP."""
    while True:
        q = np.array(base, dtype=float)
        q[idx] = rng.uniform(robot.lower_limits[idx], robot.upper_limits[idx])
        if not checker.in_collision(q) and (vamp_env is None or _vamp_valid(q, vamp_env)):
            return q


def _oracle(robot, urdf, srdf, scene):
    """Pinocchio + coal for the robot among the scene's boxes and cylinders."""
    import coal

    from tests.collision._oracle import Oracle

    shapes = {"box": lambda o: coal.Box(*o.size), "cylinder": lambda o: coal.Cylinder(*o.size)}
    return Oracle(robot, urdf, srdf, [(o.owner, shapes[o.kind](o), o.T_parent_shape) for o in scene.obstacles])


def _kinetree(checker, problems, joints, oracle, **options):
    """``([(solved, seconds), …], [PlanResult, …], paths with a collision by the oracle every 0.002 rad)``
    (``oracle`` None: not checked, 0)."""
    from kinetree.planning import plan

    results = [plan(checker, s, g, joints=joints, rng=k, time_limit=30, **options) for k, (s, g) in enumerate(problems)]
    bad = sum(any(oracle.in_collision(q) for q in _dense(r.path, 0.002)) for r in results
              if r.solved and oracle is not None)
    return [(r.solved, r.time) for r in results], results, bad


def _vamp(vamp, robot_name, env, problems, arm=None, simplify: bool = False):
    """VAMP's rrtc for ``robot_name`` on ``problems``: ``[(solved, seconds searching), …]`` and, with
    ``simplify``, the same with its simplification added (``arm``: which coordinates are planned; None: the
    Panda's first seven)."""
    vr, planner, settings, simp_settings = vamp.configure_robot_and_planner_with_kwargs(robot_name, "rrtc")
    idx = list(range(7)) if arm is None else [arm.robot.q_slice(j).start for j in arm.joints]
    search, simplified = [], []
    for s, g in problems:
        sampler = vr.halton()
        t = time.perf_counter()
        res = planner(s[idx].tolist(), g[idx].tolist(), env, settings, sampler)
        t_plan = time.perf_counter() - t
        search.append((bool(res.solved), t_plan))
        if simplify:
            t = time.perf_counter()
            if res.solved:
                vr.simplify(res.path, env, simp_settings, sampler)
            simplified.append((bool(res.solved), t_plan + time.perf_counter() - t))
    return search, simplified


def scene_rows(robots: Path, quick: bool, rows: list, notes: list, totals: dict) -> None:
    """kinetree (exact, and sphere covers) against VAMP on the Panda's and the UR5's table, shelf and box
    problems (benchmarks/_planning_scenes.py); every kinetree path checked by the oracle."""
    from benchmarks._collision import _vamp_environment
    from benchmarks._planning_scenes import arms, draw_problems, scenes, workdir
    from kinetree.collision import Checker

    try:
        import vamp
    except ImportError:
        vamp = None
    share = robots.parent.parent
    for arm in arms(robots, workdir()):
        for name, (scene, region) in scenes(arm).items():
            exact = Checker(arm.robot, srdf=arm.srdf, scene=scene, package_roots=[share])
            spheres = Checker(arm.robot, srdf=arm.srdf, scene=scene, package_roots=[share], method="spheres")
            env = _vamp_environment(scene) if vamp is not None else None
            problems = draw_problems(arm, exact, env, region, 2 if quick else 10, seed=5)
            oracle = _oracle(arm.robot, arm.urdf, arm.srdf, scene)
            label = f"{arm.name} {name}"
            kt, _, bad = _kinetree(exact, problems, list(arm.joints), oracle)
            _, raw, _ = _kinetree(exact, problems, list(arm.joints), None, simplify=False)
            sp, sp_results, bad_sp = _kinetree(spheres, problems, list(arm.joints), oracle)
            _row(rows, f"{label}: kinetree plan (exact meshes), with simplification", kt)
            _row(rows, f"{label}: kinetree plan (exact meshes), search only", [(r.solved, r.planning_time) for r in raw])
            _row(rows, f"{label}: kinetree plan (sphere covers), with simplification", sp)
            for what, results, n_bad in (("exact", kt, bad), ("spheres", sp, bad_sp)):
                totals.setdefault(what, [0, 0, 0])
                totals[what][0] += len(results)
                totals[what][1] += sum(ok for ok, _ in results)
                totals[what][2] += n_bad
            ends = sum(r.reason.startswith(("the start is in collision by the sphere",
                                            "the goal is in collision by the sphere")) for r in sp_results)
            notes.append(f"planning, {label}: {len(problems)} problems (start free, goal "
                         f"{'with the hand in the pick region' if region is not None else 'free'}); kinetree paths "
                         f"with a collision by Pinocchio + coal every 0.002 rad: {bad} exact, {bad_sp} spheres; sphere "
                         f"covers calling an end colliding that the meshes call free: {ends}")
            if vamp is not None:
                _vamp(vamp, arm.vamp_name, env, problems[:1], arm)  # its first call in a scene sets itself up
                v, v_simp = _vamp(vamp, arm.vamp_name, env, problems, arm, simplify=True)
                _row(rows, f"{label}: VAMP rrtc (its spheres), search only", v)
                _row(rows, f"{label}: VAMP rrtc + simplify", v_simp)


def _vamp_valid(q, env) -> bool:
    import vamp

    return bool(vamp.panda.validate(np.asarray(q[:7], dtype=np.float32), env))


def _ompl(model, geom, lower, upper, robot, idx, start):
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

    def valid(state) -> bool:
        q = start.copy()
        q[idx] = [state[k] for k in range(len(idx))]
        return not pin.computeCollisions(model, data, geom, gdata, _pin_q(model, robot, q), True)

    setup.setStateValidityChecker(valid)
    setup.setPlanner(og.RRTConnect(setup.getSpaceInformation()))

    def solve(goal, limit: float) -> tuple[bool, float]:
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
    from benchmarks._collision import _vamp_environment
    from benchmarks.run import corpus_path
    from kinetree.collision import Checker, Scene
    from kinetree.planning import plan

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
    _row(rows, "Panda cage: kinetree plan (exact meshes, edges proven), with simplification", kt)
    _row(rows, "Panda cage: kinetree plan (exact meshes), search only", [(r.solved, r.planning_time) for r in raw])
    spheres = Checker(robot, srdf=srdf, scene=scene, package_roots=[share], method="spheres")
    sp, sp_results, bad_sp = _kinetree(spheres, problems, joints, _oracle(robot, urdf, srdf, scene))
    _, sp_raw, _ = _kinetree(spheres, problems, joints, None, simplify=False)
    _row(rows, "Panda cage: kinetree plan (sphere covers, edges proven), with simplification", sp)
    _row(rows, "Panda cage: kinetree plan (sphere covers), search only", [(r.solved, r.planning_time) for r in sp_raw])
    totals = {"exact": [len(kt), sum(ok for ok, _ in kt), bad_paths], "spheres": [len(sp), sum(ok for ok, _ in sp), bad_sp]}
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
        _vamp(vamp, "panda", env, problems[:1])
    with busy_processes(available_cores()):
        loaded = [plan(checker, s, g, joints=joints, rng=k, time_limit=30) for k, (s, g) in enumerate(problems)]
        loaded_vamp = _vamp(vamp, "panda", env, problems)[0] if vamp is not None else None
        loaded_sp = [plan(spheres, s, g, joints=joints, rng=k, time_limit=30) for k, (s, g) in enumerate(problems)]
    _row(rows, f"Panda cage: kinetree plan (exact) with simplification, {available_cores()} busy processes",
         [(r.solved, r.time) for r in loaded])
    _row(rows, f"Panda cage: kinetree plan (spheres) with simplification, {available_cores()} busy processes",
         [(r.solved, r.time) for r in loaded_sp])
    if loaded_vamp is not None:
        _row(rows, f"Panda cage: VAMP rrtc, {available_cores()} busy processes", loaded_vamp)
    if vamp is not None:
        v, v_simp = _vamp(vamp, "panda", env, problems, simplify=True)
        _row(rows, "Panda cage: VAMP rrtc (its spheres), search only", v)
        _row(rows, "Panda cage: VAMP rrtc + simplify", v_simp)
    try:
        from benchmarks._collision import pinocchio_geometry

        model, geom = pinocchio_geometry(urdf, srdf, share, scene)
        solve = _ompl(model, geom, robot.lower_limits[idx], robot.upper_limits[idx], robot, idx, problems[0][0])
        o = [solve(g, 10.0 if quick else 30.0) for _, g in problems[: max(2, n // 4)]]
        _row(rows, f"Panda cage: OMPL RRTConnect + Pinocchio/coal validity (the first {len(o)} problems)", o)
        _row(rows, f"Panda cage: kinetree plan (exact), the same {len(o)} problems", kt[: len(o)])
        _row(rows, f"Panda cage: kinetree plan (spheres), the same {len(o)} problems", sp[: len(o)])
    except ImportError as e:
        notes.append(f"OMPL not installed ({e}): no OMPL rows")
    ends = sum(r.reason.startswith(("the start is in collision by the sphere", "the goal is in collision by the sphere"))
               for r in sp_results)
    notes.append(f"planning: {len(problems)} Panda problems in the MotionBenchMaker cage (the request's, and goals "
                 f"drawn free by the meshes and VAMP's spheres); kinetree paths with a collision by Pinocchio + coal "
                 f"every 0.002 rad: {bad_paths} exact, {bad_sp} spheres; sphere covers calling an end colliding that "
                 f"the meshes call free: {ends}")
    scene_rows(robots, quick, rows, notes, totals)
    for what, (n_all, n_solved, n_bad) in totals.items():
        notes.append(f"planning, every problem above, kinetree {what}: {n_solved}/{n_all} solved "
                     f"({100 * n_solved / max(1, n_all):.1f} %), {n_bad} paths with a collision by the oracle")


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
