"""kinetree vs Pinocchio (and other peers where installed), side by side in ONE process.

    python benchmarks/run.py [--quick] [--out FILE]

The full run writes benchmarks/results.md (or --out); --quick, a smoke run of small batches, only prints
its table unless --out is given. The peers' warnings and stderr chatter are counted in the report's notes,
not shown (--peer-noise shows them).

Every figure is the median over repeats, kinetree and peer runs interleaved (k, p, k, p, …) so both
see the same machine load; ratios are peer time / kinetree time (> 1: kinetree faster). One row per batch
has a floor for its peer: all links into out= on one thread against ``out.fill`` of the same bytes (its
ratio, floor / engine, is 1 at the floor; the target is ≥ 0.8). Then the IK table (benchmarks/_ik.py),
the rows under load (benchmarks/_loaded.py, Panda) and fresh-process wall times: import, whole CLI
commands, and the first calls in one process after import and load (nothing is compiled at run time:
the native core is built at install).
"""

from __future__ import annotations

import argparse
import contextlib
import os
import platform
import statistics
import subprocess
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))  # (sys.path: src, then the repository)

import kinetree
from benchmarks import _collision, _ik, _loaded, _peers, _planning

ROOT = Path(__file__).resolve().parents[1]

ROBOTS = {"Panda": ("panda_description/urdf/panda.urdf", "panda_hand"),
          "UR5": ("ur_description/urdf/ur5_robot.urdf", "tool0"),
          "Talos": ("talos_data/robots/talos_reduced.urdf", "gripper_left_base_link")}


def corpus_path(cid: str) -> Path:
    from tests.conftest import CORPUS, corpus_id

    return next(p for p in CORPUS if corpus_id(p) == cid)


def per_call(fn, n: int) -> float:
    t = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t) / n


def interleave(fns: dict, repeats: int, inner: int) -> dict:
    """name -> median seconds per call of fn, the fns run in turn each repeat."""
    times = {k: [] for k in fns}
    for fn in fns.values():
        fn()  # warm
    order = list(fns.items())
    for r in range(repeats):  # each repeat in another order: no fn is always the one after a cache flush
        for k, fn in order[r % len(order):] + order[:r % len(order)]:
            times[k].append(per_call(fn, inner))
    return {k: statistics.median(v) for k, v in times.items()}


def _interleave_once(fns: dict) -> dict:
    """One call each (the smoke test)."""
    return {k: max(per_call(fn, 1), 1e-12) for k, fn in fns.items()}


def fmt(s: float) -> str:
    for unit, f in (("s", 1), ("ms", 1e-3), ("µs", 1e-6), ("ns", 1e-9)):
        if s >= f:
            return f"{s / f:.3g} {unit}"
    return f"{s / 1e-9:.3g} ns"


def bench_robot(name: str, cid: str, link: str, quick: bool, rows: list, notes: list, loaded: bool = False) -> None:
    path = corpus_path(cid)
    robot = kinetree.load(path)
    to_pin, pin_fk, pin_frames, pin_one = _peers.pinocchio(path, robot, link)
    rng = np.random.default_rng(0)
    reps = 5 if quick else 11
    q1 = robot.random_configuration(rng)
    (qp1,) = to_pin([q1])
    # single configurations: plain robot.fk (auto: the native core), the engine a loop holds
    # (kinetree.compile) into out=, and the numpy reference
    engine_all = kinetree.compile(robot)
    engine_one = kinetree.compile(robot, link)
    engine_all_1 = kinetree.compile(robot, threads=1)  # for the memory-write floor row
    out1 = np.empty((len(robot.link_names), 4, 4))
    out1_one = np.empty((4, 4))
    t = interleave({"kt_all": lambda: robot.fk(q1), "pin_fk": lambda: pin_fk(qp1),
                    "pin_frames": lambda: pin_frames(qp1), "kt_one": lambda: robot.fk(q1, link),
                    "pin_one": lambda: pin_one(qp1), "kt_all_out": lambda: robot.fk(q1, out=out1),
                    "eng_all_out": lambda: engine_all.fk(q1, out1), "eng_all": lambda: engine_all.fk(q1),
                    "eng_one_out": lambda: engine_one.fk(q1, out1_one)},
                   reps, 2000 if not quick else 200)
    ref = interleave({"kt": lambda: robot.fk(q1, method="reference"), "pin": lambda: pin_frames(qp1)},
                     reps, 200 if not quick else 20)
    rows.append((name, "single config, all links, engine.fk(q, out)", t["eng_all_out"], t["pin_frames"],
                 "pin fk+frames"))
    rows.append((name, "single config, all links, engine.fk(q)", t["eng_all"], t["pin_frames"], "pin fk+frames"))
    rows.append((name, "single config, one link, engine.fk(q, out)", t["eng_one_out"], t["pin_one"],
                 "pin fk+1 frame"))
    rows.append((name, "single config, all links, robot.fk(q)", t["kt_all"], t["pin_frames"], "pin fk+frames"))
    rows.append((name, "single config, all links, robot.fk(q, out=)", t["kt_all_out"], t["pin_frames"], "pin fk+frames"))
    rows.append((name, "single config, all links", t["kt_all"], t["pin_fk"], "pin fk (joints only)"))
    rows.append((name, "single config, one link", t["kt_one"], t["pin_one"], "pin fk+1 frame"))
    rows.append((name, "single config, all links, numpy reference", ref["kt"], ref["pin"], "pin fk+frames"))
    for B in ((1000, 10_000) if quick else (1000, 100_000, 1_000_000)):
        q = robot.random_configuration(rng, (B,))
        n_pin = min(B, 2000 if quick else 20_000)
        qps = to_pin(q[:n_pin])
        out_all = np.empty((B, len(robot.link_names), 4, 4)) if B <= 100_000 else None
        out_one = np.empty((B, 4, 4))
        fns = {"one_fresh": lambda q=q: engine_one.fk(q), "one_out": lambda q=q, o=out_one: engine_one.fk(q, o),
               "one_plain": lambda q=q: robot.fk(q, link), "pin_one": lambda qps=qps: [pin_one(x) for x in qps],
               "pin_frames": lambda qps=qps: [pin_frames(x) for x in qps]}
        if out_all is not None:
            fns["all_out"] = lambda q=q, o=out_all: engine_all.fk(q, o)
            fns["all_fresh"] = lambda q=q: engine_all.fk(q)
            fns["all_plain_out"] = lambda q=q, o=out_all: robot.fk(q, out=o)
            fns["all_out_1"] = lambda q=q, o=out_all: engine_all_1.fk(q, o)
            fns["floor"] = lambda o=out_all: o.fill(1.0)  # writing the same bytes, nothing computed
        t = interleave(fns, 3 if B >= 1_000_000 else reps, 1)
        pin1, pinf = t["pin_one"] / n_pin, t["pin_frames"] / n_pin
        rows.append((name, f"B={B:.0e}, one link, engine.fk(q), fresh", t["one_fresh"] / B, pin1,
                     "pin loop fk+1 frame"))
        rows.append((name, f"B={B:.0e}, one link, engine.fk(q, out)", t["one_out"] / B, pin1, "pin loop fk+1 frame"))
        rows.append((name, f"B={B:.0e}, one link, robot.fk(q, link)", t["one_plain"] / B, pin1, "pin loop fk+1 frame"))
        if out_all is not None:
            rows.append((name, f"B={B:.0e}, all links, engine.fk(q, out)", t["all_out"] / B, pinf,
                         "pin loop fk+frames"))
            rows.append((name, f"B={B:.0e}, all links, engine.fk(q), fresh", t["all_fresh"] / B, pinf,
                         "pin loop fk+frames"))
            rows.append((name, f"B={B:.0e}, all links, robot.fk(q, out=)", t["all_plain_out"] / B, pinf,
                         "pin loop fk+frames"))
            # ratio = floor / engine: 1 is the floor, the target ≥ 0.80 (engine ≤ 1.25× the floor)
            rows.append((name, (f"B={B:.0e}, all links into out=: engine threads=1 vs memory-write floor "
                                "(out.fill, same bytes, 1 thread; target: ≤ 1.25× the floor, ratio ≥ 0.80)"),
                         t["all_out_1"] / B, t["floor"] / B, "memory-write floor (out.fill)"))
    if loaded:
        _loaded.loaded_rows(name, robot, link, pin_one, to_pin, quick, interleave, rows, notes)
    if not quick:  # peak memory of the 1e6 batch (all links, fresh output) in chunks of 1e5 vs at once
        q = robot.random_configuration(rng, (1_000_000,))
        tracemalloc.start()
        robot.fk(q[:100_000])
        t0 = time.perf_counter()
        Ts = robot.fk(q)
        dt = time.perf_counter() - t0
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        del Ts
        notes.append(f"{name}: B=1e6 all links, fresh output: peak traced memory {peak / 2**20:.0f} MiB "
                     f"(the output itself {1e6 * len(robot.link_names) * 128 / 2**20:.0f} MiB), {dt / 1e6 * 1e9:.0f} ns/config")
    jacobian_rows(name, path, robot, link, to_pin, quick, reps, rows)
    loaders = _peers.load_times()
    lt = interleave({"kt": lambda: kinetree.load(path), **{k: (lambda f=f: f(path)) for k, f in loaders.items()}},
                    reps, 3)
    if "pinocchio" in lt:
        rows.append((name, "URDF load", lt["kt"], lt["pinocchio"], "pin buildModelFromUrdf"))
    peer_rows(name, path, robot, link, q1, reps, rows, notes)


def jacobian_rows(name, path, robot, link, to_pin, quick, reps, rows) -> None:
    """Jacobian of ``link`` (local_world_aligned): one configuration (the engine into out=, and plain
    ``robot.jacobian``) and batches (the engine into out=), the engine being ``kinetree.compile(robot, link)``,
    against the faster of Pinocchio's ``computeFrameJacobian`` and ``computeJointJacobians + getFrameJacobian``
    (one call per configuration)."""
    pins = {"computeFrameJacobian": _peers.pinocchio_jacobian(path, link),
            "computeJointJacobians+getFrameJacobian": _peers.pinocchio_jacobian(path, link, two_calls=True)}
    engine = kinetree.compile(robot, link)
    rng = np.random.default_rng(3)
    q1 = robot.random_configuration(rng)
    (qp1,) = to_pin([q1])
    out1 = np.empty((6, robot.dof))
    fns = {"eng": lambda: engine.jacobian(q1, out=out1),
           "plain": lambda: robot.jacobian(q1, link)} | {k: (lambda f=f: f(qp1)) for k, f in pins.items()}
    t = interleave(fns, reps, 2000 if not quick else 200)
    peer = min(pins, key=lambda k: t[k])
    label = f"pin {peer}"
    rows.append((name, f"Jacobian 6×{robot.dof}, single config, engine.jacobian(q, out=)", t["eng"], t[peer], label))
    rows.append((name, f"Jacobian 6×{robot.dof}, single config, robot.jacobian(q, link)", t["plain"], t[peer], label))
    for B in ((1000,) if quick else (1000, 100_000)):
        q = robot.random_configuration(rng, (B,))
        n_pin = min(B, 2000 if quick else 20_000)
        qps = to_pin(q[:n_pin])
        out = np.empty((B, 6, robot.dof))
        f = pins[peer]
        t = interleave({"eng": lambda q=q, o=out: engine.jacobian(q, out=o),
                        "pin": lambda f=f, qps=qps: [f(x) for x in qps]}, reps, 1)
        rows.append((name, f"Jacobian B={B:.0e}, engine.jacobian(q, out=)", t["eng"] / B, t["pin"] / n_pin,
                     f"pin loop {peer}"))


def peer_rows(name, path, robot, link, q1, reps, rows, notes) -> None:
    for peer, fns in _peers.others(path, robot, link).items():
        if isinstance(fns, str):
            notes.append(f"{name}: {peer} not measured: {fns}")
            continue
        single, batch = fns
        try:
            t = interleave({"kt": lambda: robot.fk(q1), "peer": lambda single=single: single(q1)}, 3, 20)
            rows.append((name, "single config, all links", t["kt"], t["peer"], peer))
            if batch is not None:
                q = robot.random_configuration(np.random.default_rng(1), (1000,))
                t = interleave({"kt": lambda q=q: robot.fk(q, link), "peer": lambda q=q, batch=batch: batch(q)}, 3, 1)
                rows.append((name, "B=1e+03 batch (peer's own batch API)", t["kt"] / 1000, t["peer"] / 1000, peer))
        except Exception as e:  # noqa: BLE001 - one failing measurement is a note, the run goes on
            notes.append(f"{name}: {peer} failed at run time: {type(e).__name__}: {str(e)[:120]}")


# One fresh process: import, load the Panda, then each first call in turn, timed alone (the first also
# loads the native core: nothing is compiled at run time). T: a random in-limit configuration's pose of
# the link, by the numpy reference, so no native call precedes the timed ones.
FIRST_CALLS = """
import json, sys, time
import numpy as np
import kinetree, kinetree.ik
path, link = sys.argv[1], sys.argv[2]
robot = kinetree.load(path)
rng = np.random.default_rng(0)
q, Q = robot.random_configuration(rng), robot.random_configuration(rng, (1000,))
T = robot.fk(robot.random_configuration(rng), link, method="reference")
calls = {"robot.fk(q)": lambda: robot.fk(q), "robot.fk(Q[1000], link)": lambda: robot.fk(Q, link),
         "robot.jacobian(q, link)": lambda: robot.jacobian(q, link),
         "kinetree.ik.solve(robot, T, link)": lambda: kinetree.ik.solve(robot, T, link)}
times = {}
for k, f in calls.items():
    t = time.perf_counter()
    f()
    times[k] = time.perf_counter() - t
print(json.dumps(times))
"""


def cold(quick: bool) -> list:
    """Fresh-process wall times: python itself, import kinetree, whole CLI processes, and the first calls
    in one process after import and load (the Panda)."""
    import json

    env = dict(os.environ, PYTHONPATH=f"{ROOT / 'src'}{os.pathsep}{ROOT}")
    py = sys.executable
    cid, link = ROBOTS["Panda"]
    panda = str(corpus_path(cid))
    cases = {"import kinetree": [py, "-c", "import kinetree"],
             "cold CLI `kinetree fk planar_3r`": [py, "-m", "kinetree", "fk", "planar_3r"],
             "cold CLI `kinetree ik panda.urdf --xyz \"0.4 0.1 0.5\"`": [py, "-m", "kinetree", "ik", panda, "--xyz",
                                                                        "0.4 0.1 0.5"],
             "cold CLI `kinetree jacobian panda.urdf`": [py, "-m", "kinetree", "jacobian", panda],
             "python startup (baseline)": [py, "-c", "pass"]}
    out = []
    for label, cmd in cases.items():
        ts = []
        for _ in range(3 if quick else 7):
            t = time.perf_counter()
            subprocess.run(cmd, env=env, check=True, capture_output=True)
            ts.append(time.perf_counter() - t)
        out.append((label, statistics.median(ts)))
    runs = [json.loads(subprocess.run([py, "-c", FIRST_CALLS, panda, link], env=env, check=True, capture_output=True,
                                      text=True).stdout) for _ in range(3)]
    for k in runs[0]:
        out.append((f"Panda, first call in one process after import and load, in this order: {k}",
                    statistics.median(r[k] for r in runs)))
    return out


def machine() -> str:
    lines = Path("/proc/cpuinfo").read_text().splitlines() if os.path.exists("/proc/cpuinfo") else []
    cpu = next((line.split(":", 1)[1].strip() for line in lines if line.startswith("model name")),
               platform.processor())
    from kinetree.engine._native import native
    from kinetree.engine._threads import available_cores

    try:
        import pinocchio as pin
        pv = pin.__version__
    except ImportError:
        pv = "not installed"
    core = "its native C++ core" if native() is not None else "no native core (the numpy reference)"
    return (f"{cpu}, {os.cpu_count()} cores, {platform.system()} {platform.release()}; Python "
            f"{platform.python_version()}, numpy {np.__version__}; kinetree {kinetree.__version__} with {core} "
            f"(its own threads: {available_cores()}); Pinocchio {pv}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small batches, few repeats (seconds)")
    ap.add_argument("--robots", default=",".join(ROBOTS), help="comma-separated subset of " + ", ".join(ROBOTS))
    ap.add_argument("--out", help="the report to write (default: benchmarks/results.md; with --quick, none)")
    ap.add_argument("--peer-noise", action="store_true", help="show the peers' warnings and stderr output")
    ap.add_argument("--no-cold", action="store_true", help="skip the fresh-process timings")
    ap.add_argument("--no-loaded", action="store_true", help="skip the rows measured with every core busy")
    ap.add_argument("--only-loaded", action="store_true", help="only the Panda rows measured under load")
    ap.add_argument("--no-ik", action="store_true", help="skip the IK table")
    ap.add_argument("--only-ik", action="store_true", help="only the IK table")
    ap.add_argument("--no-collision", action="store_true", help="skip the collision rows")
    ap.add_argument("--only-collision", action="store_true", help="only the collision rows")
    ap.add_argument("--no-planning", action="store_true", help="skip the motion-planning table")
    ap.add_argument("--only-planning", action="store_true", help="only the motion-planning table")
    args = ap.parse_args(argv)
    rows, notes, ik, planning = [], [], [], []
    with contextlib.nullcontext() if args.peer_noise else _peers.quiet(notes):
        if args.only_planning:
            _planning.planning_rows(args.quick, planning, notes)
        else:
            _measure(args, rows, notes, ik)
            if not (args.no_planning or args.only_ik or args.only_loaded or args.only_collision):
                _planning.planning_rows(args.quick, planning, notes)
    colds = ([] if args.no_cold or args.only_ik or args.only_loaded or args.only_collision or args.only_planning
             else cold(args.quick))
    text = report(rows, notes, colds, args.quick, ik, planning)
    out = args.out if args.out is not None or args.quick else ROOT / "benchmarks" / "results.md"
    if out is not None:
        Path(out).write_text(text)
    print(text)
    return 0


def _measure(args, rows, notes, ik) -> None:
    if args.only_collision:
        _collision.collision_rows(args.quick, interleave, rows, notes)
        return
    if args.only_loaded:
        robot = kinetree.load(corpus_path(ROBOTS["Panda"][0]))
        to_pin, _, _, pin_one = _peers.pinocchio(corpus_path(ROBOTS["Panda"][0]), robot, ROBOTS["Panda"][1])
        _loaded.loaded_rows("Panda", robot, ROBOTS["Panda"][1], pin_one, to_pin, args.quick, interleave, rows, notes)
    for name in [] if args.only_loaded or args.only_ik else args.robots.split(","):
        cid, link = ROBOTS[name]
        bench_robot(name, cid, link, args.quick, rows, notes, loaded=name == "Panda" and not args.no_loaded)
    if not args.no_ik and not args.only_loaded:
        ik_cases(args.quick, ik, notes)
    if not args.no_collision and not args.only_loaded and not args.only_ik:
        _collision.collision_rows(args.quick, interleave, rows, notes)


def ik_cases(quick, ik, notes) -> None:
    """The IK table: Panda and UR5 full poses, a 5-link planar chain (x, y, φ), Talos' left arm (with its two
    torso joints, from the base), the same targets for every solver (benchmarks/_ik.py)."""
    import tempfile

    from kinetree.io.urdf import write_urdf
    from kinetree.planar import PlanarChain

    n = 100 if quick else 1000
    for name in ("Panda", "UR5", "Talos"):
        cid, link = ROBOTS[name]
        path = corpus_path(cid)
        _ik.ik_rows(name if name != "Talos" else "Talos arm + torso", path, kinetree.load(path), link, n, quick, ik,
                    notes)
    chain = PlanarChain.from_structure("RRRRR", [0.4, 0.35, 0.3, 0.25, 0.2], name="planar_5r")
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "planar_5r.urdf"
        robot = kinetree.Robot.from_planar(chain)
        write_urdf(robot, path)
        _ik.ik_rows("planar 5R (x, y, φ)", path, kinetree.load(path), robot.link_names[-1], n, quick, ik, notes)


def report(rows, notes, colds, quick, ik=(), planning=()) -> str:
    lines = ["# kinetree benchmarks", "", f"Machine: {machine()}.", "",
             (f"`python benchmarks/run.py{' --quick' if quick else ''}`, {time.strftime('%Y-%m-%d %H:%M')}. "
              "Medians; per-configuration times for batches; ratio = peer / kinetree (> 1: kinetree faster). "
              "Pinocchio batches are a Python loop over configurations."), "",
             "| robot | measure | kinetree | peer | peer time | ratio |", "|---|---|---|---|---|---|"]
    for robot, what, kt, peer_t, peer in rows:
        lines.append(f"| {robot} | {what} | {fmt(kt)} | {peer} | {fmt(peer_t)} | {peer_t / kt:.2f}× |")
    if ik:
        lines += ["", "## Inverse kinematics", "",
                  ("Targets: poses of random in-limit configurations, the same for every solver; success: position "
                   "and rotation error ≤ 1e-6 (m, rad) by kinetree's FK at the returned q; per-target times one "
                   "call per target unless the row says batched (2 threads)."),
                  ""] + _ik.ik_table(ik)
    if planning:
        lines += ["", "## Motion planning", "",
                  ("The Panda in the MotionBenchMaker cage, the same problems for every planner (benchmarks/_planning.py); "
                   "times per problem, solved ones, one process, 2 threads for kinetree's checks."), "",
                  "| planner | problems | solved | median | 95th percentile |", "|---|---|---|---|---|"]
        lines += [f"| {label} | {n} | {ok} | {fmt(med) if med == med else '—'} | {fmt(p95) if p95 == p95 else '—'} |"
                  for label, n, ok, med, p95 in planning]
    if colds:
        lines += ["", "| fresh process | wall time (median) |", "|---|---|"]
        lines += [f"| {label} | {fmt(s)} |" for label, s in colds]
    if notes:
        lines += ["", "Notes:", ""] + [f"- {n}" for n in notes]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    code = main()
    sys.stdout.flush()
    sys.stderr.flush()
    if "roboticstoolbox" in sys.modules and "--peer-noise" not in sys.argv:
        # its nanobind extensions report "leaked instances" while the interpreter shuts down, after the report
        os.dup2(os.open(os.devnull, os.O_WRONLY), 2)
    raise SystemExit(code)
