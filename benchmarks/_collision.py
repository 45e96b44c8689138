"""Collision checking side by side with Pinocchio + coal (benchmarks/run.py).

Panda in the MoveIt cage scene of ``tests/data/moveit`` (a MotionBenchMaker problem) plus a sphere and a cylinder
(10 obstacles), and
self-collision alone on the Panda and Talos (their SRDFs): ``Checker.in_collision(Q)`` for a batch of random
in-limit configurations against a Python loop of ``computeCollisions`` (stopping at the first collision, as a
planner's check does) over the same configurations. Per-configuration medians.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

import kinetree

SCENE = Path(__file__).resolve().parents[1] / "tests" / "data" / "moveit" / "cage_panda_scene.yaml"
CASES = {"Panda": ("panda_description/urdf/panda.urdf", "panda_description/srdf/panda.srdf"),
         "Talos": ("talos_data/robots/talos_reduced.urdf", "talos_data/srdf/talos.srdf")}


def pinocchio_geometry(urdf: Path, srdf: Path, share: Path, scene):
    """Pinocchio's model and collision model: the URDF's COLLISION geometry, all pairs less the SRDF's, and
    every obstacle of ``scene`` (boxes, spheres, cylinders) against every robot geometry."""
    import coal
    import pinocchio as pin

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        model = pin.buildModelFromUrdf(str(urdf))
        geom = pin.buildGeomFromUrdf(model, str(urdf), pin.COLLISION, package_dirs=[str(share)])
    n = len(geom.geometryObjects)
    geom.addAllCollisionPairs()
    pin.removeCollisionPairs(model, geom, str(srdf))
    for o in scene.obstacles:
        shape = {"box": lambda s: coal.Box(*s), "sphere": lambda s: coal.Sphere(s[0]),
                 "cylinder": lambda s: coal.Cylinder(*s)}[o.kind](o.size)
        T = o.T_parent_shape
        k = geom.addGeometryObject(pin.GeometryObject(o.owner, 0, pin.SE3(T[:3, :3], T[:3, 3]), shape))
        for i in range(n):
            geom.addCollisionPair(pin.CollisionPair(i, k))
    return model, geom


def _pinocchio(urdf: Path, srdf: Path, share: Path, scene):
    import pinocchio as pin

    model, geom = pinocchio_geometry(urdf, srdf, share, scene)
    data, gdata, gdata_contact = model.createData(), pin.GeometryData(geom), pin.GeometryData(geom)
    for request in gdata_contact.collisionRequests:
        request.enable_contact = True

    def loop(qs, g=gdata):
        return [pin.computeCollisions(model, data, geom, g, q, True) for q in qs]

    return loop, lambda qs: loop(qs, gdata_contact), len(geom.collisionPairs)


def collision_rows(quick: bool, interleave, rows: list, notes: list) -> None:
    from benchmarks.run import corpus_path
    from kinetree.collision import Checker, Scene
    from tests.fk.test_pinocchio_corpus import _pin_q

    B = 200 if quick else 10_000
    for name, (cid, srdf_id) in CASES.items():
        urdf = corpus_path(cid)
        robots = next(p for p in urdf.parents if p.name == "robots" and p.parent.name == "example-robot-data")
        share = robots.parent.parent
        robot = kinetree.load(urdf)
        scenes = [("self-collision", Scene())]
        if name == "Panda" and SCENE.is_file():
            cage = Scene.from_moveit(SCENE)
            T = np.eye(4)
            T[:3, 3] = (0.45, -0.35, 0.55)
            scenes.append(("cage scene + sphere + cylinder (10 obstacles)",
                           cage.with_sphere("ball", 0.08, T).with_cylinder("post", 0.04, 1.2, np.eye(4) @ _at(-0.3, 0.4))))
        for label, scene in scenes:
            checker = Checker(robot, srdf=robots / srdf_id, scene=scene, package_roots=[share])
            pin_loop, pin_contact, n_pairs = _pinocchio(urdf, robots / srdf_id, share, scene)
            Q = robot.random_configuration(np.random.default_rng(1), (B,))
            model_q = [_pin_q(_model(urdf), robot, q) for q in Q]
            ours = checker.in_collision(Q)
            theirs = np.array(pin_loop(model_q))
            t = interleave({"kt": lambda: checker.in_collision(Q), "pin": lambda: pin_loop(model_q)},
                           3 if quick else 5, 1)
            rows.append((name, f"collision, {label}, B={B:.0e}, in_collision(Q)", t["kt"] / B, t["pin"] / B,
                         "pin computeCollisions loop"))
            if name == "Panda" and label.startswith("cage"):  # with every core busy with other processes
                from benchmarks._loaded import busy_processes
                from kinetree.engine._threads import available_cores

                cores = available_cores()
                one = Checker(robot, srdf=robots / srdf_id, scene=scene, package_roots=[share], threads=1)
                t_one = interleave({"kt": lambda: one.in_collision(Q)}, 3 if quick else 5, 1)
                with busy_processes(cores):
                    t_busy = interleave({"kt": lambda: checker.in_collision(Q), "pin": lambda: pin_loop(model_q)},
                                        3 if quick else 5, 1)
                rows.append((name, f"collision, {label}, B={B:.0e}, {cores} busy processes: in_collision(Q)",
                             t_busy["kt"] / B, t_busy["pin"] / B, "pin computeCollisions loop, same load"))
                rows.append((name, f"collision, {label}, B={B:.0e}, {cores} busy processes vs idle, one thread",
                             t_busy["kt"] / B, t_one["kt"] / B, "kinetree idle, threads=1"))
            if name == "Panda" and label.startswith("cage"):
                _sphere_rows(robot, robots / srdf_id, share, scene, checker, Q, model_q, pin_loop, label, quick,
                             interleave, rows, notes)
            bad = np.flatnonzero(ours != theirs)
            depth = [checker.distance(Q[b])[0] for b in bad]
            with_contact = np.array(pin_contact([model_q[b] for b in bad]), dtype=bool)
            notes.append(f"{name} {label}: {len(checker.pairs)} pairs ({n_pairs} in Pinocchio), "
                         f"{ours.mean():.1%} of the configurations in collision, {len(bad)} disagreements with "
                         f"Pinocchio's default request" + (
                             f" (kinetree says {', '.join('collision' if ours[b] else 'free' for b in bad)} "
                             f"there, at signed distances {', '.join(f'{d * 1e3:.4f}' for d in depth)} mm; "
                             f"Pinocchio asking coal for contacts "
                             f"agrees with kinetree on {int((with_contact == ours[bad]).sum())} of them: its default "
                             "asks for none, and coal's boolean test then misses some mesh penetrations)"
                             if len(bad) else ""))


def _vamp_environment(scene):
    """The scene for VAMP: boxes as cuboids, spheres, cylinders as capsules (VAMP has no cylinder)."""
    import vamp

    from kinetree.spatial import matrix_to_rpy

    env = vamp.Environment()
    for o in scene.obstacles:
        T = o.T_parent_shape
        rpy = [float(a) for a in matrix_to_rpy(T[:3, :3])]  # VAMP's "Euler XYZ" is R = Rz Ry Rx, as URDF's rpy
        if o.kind == "box":
            env.add_cuboid(vamp.Cuboid(list(T[:3, 3]), rpy, [x / 2 for x in o.size]))
        elif o.kind == "sphere":
            env.add_sphere(vamp.Sphere(list(T[:3, 3]), o.size[0]))
        elif o.kind == "cylinder":
            env.add_capsule(vamp.Cylinder(list(T[:3, 3]), rpy, o.size[0], o.size[1]))
        else:
            raise ValueError(f"no VAMP counterpart for a {o.kind}")
    return env


def _sphere_rows(robot, srdf, share, scene, exact, Q, model_q, pin_loop, label, quick, interleave, rows,
                 notes) -> None:
    """``method="spheres"`` against the Pinocchio loop and VAMP's ``validate`` (its own Panda spheres), idle and
    with every core busy; and how often each says free where the exact answer is a collision."""
    from kinetree.collision import Checker

    B = len(Q)
    spheres = Checker(robot, srdf=srdf, scene=scene, package_roots=[share], method="spheres")
    runs = {"kt": lambda: spheres.in_collision(Q), "pin": lambda: pin_loop(model_q)}
    try:
        import vamp
    except ImportError:
        vamp = None
        notes.append("VAMP not installed (pip install ../shared/wheels/vamp_planner-*.whl): no VAMP rows")
    if vamp is not None:
        env = _vamp_environment(scene)
        fingers = sorted({c.start for c in robot.coordinates if "finger" in c.name and c.nq})
        Qv = np.array(Q)
        Qv[:, fingers] = 0.04  # VAMP's Panda holds its fingers open
        qs = [np.asarray(q[:7], dtype=np.float32) for q in Qv]
        validate = vamp.panda.validate
        runs["vamp"] = lambda: [validate(q, env) for q in qs]
    t = interleave(runs, 3 if quick else 5, 1)
    rows.append(("Panda", f"collision, {label}, B={B:.0e}, method='spheres' in_collision(Q)", t["kt"] / B,
                 t["pin"] / B, "pin computeCollisions loop (exact)"))
    if vamp is None:
        return
    rows.append(("Panda", f"collision, {label}, B={B:.0e}, method='spheres' in_collision(Q)", t["kt"] / B,
                 t["vamp"] / B, "VAMP panda.validate loop (its spheres)"))
    rows.append(("Panda", f"collision, {label}, B={B:.0e}, exact in_collision(Q)", exact_time := interleave(
        {"kt": lambda: exact.in_collision(Q)}, 3 if quick else 5, 1)["kt"] / B, t["vamp"] / B,
        "VAMP panda.validate loop (its spheres)"))
    from benchmarks._loaded import busy_processes
    from kinetree.engine._threads import available_cores

    with busy_processes(available_cores()):
        t_busy = interleave({"kt": lambda: spheres.in_collision(Q), "vamp": runs["vamp"]}, 3 if quick else 5, 1)
    rows.append(("Panda", f"collision, {label}, B={B:.0e}, {available_cores()} busy processes: method='spheres'",
                 t_busy["kt"] / B, t_busy["vamp"] / B, "VAMP panda.validate loop, same load"))
    truth = np.asarray(exact.in_collision(Qv))
    ours = np.asarray(spheres.in_collision(Qv))
    theirs = ~np.array([validate(q, env) for q in qs])
    notes.append(f"Panda {label}, fingers open (VAMP's): exact {truth.mean():.1%} in collision; method='spheres' "
                 f"{ours.mean():.1%}, free where exact collides {int(np.sum(truth & ~ours))} (never allowed), "
                 f"collision where exact is free {np.sum(ours & ~truth) / max(1, np.sum(~truth)):.1%} of the free; "
                 f"VAMP {theirs.mean():.1%}, free where exact collides {int(np.sum(truth & ~theirs))} "
                 f"({np.sum(truth & ~theirs) / max(1, truth.sum()):.1%} of the collisions), collision where exact is "
                 f"free {np.sum(theirs & ~truth) / max(1, np.sum(~truth)):.1%}; exact kinetree {exact_time * 1e6:.2f} µs")


def _at(x: float, y: float) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = (x, y, 0.6)
    return T


_MODELS: dict = {}


def _model(urdf: Path):
    import pinocchio as pin

    if urdf not in _MODELS:
        _MODELS[urdf] = pin.buildModelFromUrdf(str(urdf))
    return _MODELS[urdf]
