"""IK side by side: the same reachable targets (poses of random in-limit configurations) for every solver,
success within 1e-6 m / 1e-6 rad checked by kinetree's FK at the returned q, q within the limits, time per
target. Imported only by benchmarks/run.py.

Peers: Robotics Toolbox's C++ ``ETS.ik_LM`` (``tol=1e-14``: its tolerance is on ½‖e‖², so its default
reports success near 1e-3) and Python ``ETS.ikine_LM``, ikpy's ``inverse_kinematics_frame``,
pytorch_kinematics' ``PseudoInverseIK`` (batched, float64, CPU) and Pinocchio's damped-least-squares loop
of its CLIK example (which ignores limits). Each gets 8 restarts where it has a notion of them."""

from __future__ import annotations

import statistics
import time
from pathlib import Path

import numpy as np

from kinetree import ik
from kinetree.spatial import so3_log

TOL = 1e-6


def _errors(robot, link, q, T):
    """(success, within limits) per target, by kinetree's FK at q ``(N, nq)``."""
    Tq = robot.fk(q, link)
    pe = np.linalg.norm(Tq[:, :3, 3] - T[:, :3, 3], axis=1)
    re = np.array([np.linalg.norm(so3_log(a[:3, :3] @ b[:3, :3].T)) for a, b in zip(T, Tq)])
    inside = np.all((q >= robot.lower_limits - 1e-12) & (q <= robot.upper_limits + 1e-12), axis=1)
    return (pe <= TOL * (1 + 1e-9)) & (re <= TOL * (1 + 1e-9)), inside


def _row(rows, name, solver, ok, inside, times, note=""):
    rows.append((name, solver, len(ok), 100 * float(np.mean(ok)), 100 * float(np.mean(inside)),
                 statistics.median(times) * 1e6, float(np.percentile(times, 95)) * 1e6, note))


def _timed(fn, items):
    out, times = [], []
    for x in items:
        t = time.perf_counter()
        out.append(fn(x))
        times.append(time.perf_counter() - t)
    return out, times


def _names_to_q(robot, names, values, q_base):
    """kinetree q from a peer's joint values by name (single-coordinate joints; mimic joints skipped)."""
    q = q_base.copy()
    for j, c in zip(robot.joints, robot.coordinates):
        if j.nq == 1 and j.name in names:
            q[c.start] = values[names.index(j.name)]
    return q


def ik_rows(name, path, robot, link, n, quick, rows, notes):
    rng = np.random.default_rng(11)
    T = robot.fk(robot.random_configuration(rng, (n,)), link)
    base = robot.neutral_configuration()
    solver = ik.Solver(robot, link)  # the default seeds (kinetree.ik._solve.DEFAULT_SEEDS)
    solver.solve(T[:8])  # compile
    solver.solve(T[0])
    t = time.perf_counter()
    r = solver.solve(T)
    batch = (time.perf_counter() - t) / n
    ok, inside = _errors(robot, link, r.q, T)
    assert np.array_equal(ok, r.converged) or np.mean(ok == r.converged) > 0.999, "converged flag disagrees with FK"
    rows.append((name, f"kinetree Solver.solve, batched ({solver.seeds} seeds)", n,
                 100 * float(np.mean(ok)), 100 * float(np.mean(inside)),
                 batch * 1e6, float("nan"), "per target: batch time / N"))
    res, times = _timed(solver.solve, T[: min(n, 200)])
    q = np.array([x.q for x in res])
    ok1, in1 = _errors(robot, link, q, T[: len(q)])
    _row(rows, name, "kinetree Solver.solve, one call per target", ok1, in1, times, "the Solver made once")
    t = time.perf_counter()
    for x in T[:20]:
        ik.solve(robot, x, link)
    notes.append(f"{name}: ik.solve(robot, target, link) for one target, setting the problem up each call: "
                 f"{(time.perf_counter() - t) / 20 * 1e6:.0f} µs per call (a Solver made once saves the set-up)")
    m = min(n, 50 if quick else 200)
    for solver, make in (("Pinocchio DLS loop (CLIK example)", _pinocchio), ("RTB ETS.ik_LM (C++, tol=1e-14)", _rtb_cpp),
                         ("RTB ETS.ikine_LM (Python)", _rtb_py), ("ikpy inverse_kinematics_frame", _ikpy),
                         ("pytorch_kinematics PseudoInverseIK (batched)", _pk)):
        try:
            make(name, solver, path, robot, link, T[: m if "Python" in solver or "ikpy" in solver else n], base, rows)
        except Exception as e:  # noqa: BLE001 - the reason goes into results.md
            notes.append(f"{name}: {solver} not measured: {type(e).__name__}: {str(e).splitlines()[0][:140] if str(e) else ''}")


def _pinocchio(name, solver, path, robot, link, T, base, rows):
    import pinocchio as pin

    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    fid = model.getFrameId(link, pin.BODY)
    order = [model.names[i] for i in range(1, model.njoints)]
    def solve(Tt):
        oMdes = pin.SE3(Tt[:3, :3].copy(), Tt[:3, 3].copy())
        for _ in range(8):
            qp = pin.randomConfiguration(model)
            for _ in range(200):  # the example's loop (iMd, Jlog6, damped pseudo-inverse), with a full step
                pin.framesForwardKinematics(model, data, qp)
                iMd = data.oMf[fid].actInv(oMdes)
                err = pin.log(iMd).vector
                if np.linalg.norm(err[:3]) < 1e-7 and np.linalg.norm(err[3:]) < 1e-7:
                    return qp
                J = -pin.Jlog6(iMd.inverse()) @ pin.computeFrameJacobian(model, data, qp, fid)
                v = -J.T @ np.linalg.solve(J @ J.T + 1e-12 * np.eye(6), err)
                qp = pin.integrate(model, qp, v)
        return qp

    res, times = _timed(solve, T)
    q = np.array([_names_to_q(robot, order, [float(x[model.joints[model.getJointId(nm)].idx_q]) for nm in order], base)
                  for x in res])
    ok, inside = _errors(robot, link, q, T)
    _row(rows, name, solver, ok, inside, times, "limits ignored, as in the example; 8 restarts × 200 steps")


def _rtb_ets(path, robot, link):
    import re
    from pathlib import Path

    import roboticstoolbox as rtb_
    from roboticstoolbox.models.URDF.URDFRobot import URDF_file
    from xacrodoc import packages

    path = Path(path).resolve()
    names = set(re.findall(r"package://([^/]+)/", path.read_text()))
    packages.update_package_cache({p.name: str(p) for p in path.parents if p.name in names})
    elinks, rname, _ = URDF_file(path)
    r = rtb_.Robot(elinks, name=rname)
    joints = {lk.jindex: lk._joint_name for lk in r.links if lk.isjoint}
    ets = r.ets(end=link)
    return ets, [joints[j] for j in ets.jindices]


def _rtb_cpp(name, solver, path, robot, link, T, base, rows):
    ets, names = _rtb_ets(path, robot, link)
    res, times = _timed(lambda Tt: ets.ik_LM(Tt, ilimit=30, slimit=100, tol=1e-14, joint_limits=True), T)
    q = np.array([_names_to_q(robot, names, list(x[0]), base) for x in res])
    ok, inside = _errors(robot, link, q, T)
    _row(rows, name, solver, ok, inside, times, "30 iterations × up to 100 searches")


def _rtb_py(name, solver, path, robot, link, T, base, rows):
    ets, names = _rtb_ets(path, robot, link)
    res, times = _timed(lambda Tt: ets.ikine_LM(Tt, ilimit=30, slimit=100, tol=1e-14, joint_limits=True, seed=1), T)
    q = np.array([_names_to_q(robot, names, list(x.q), base) for x in res])
    ok, inside = _errors(robot, link, q, T)
    _row(rows, name, solver, ok, inside, times, "30 iterations × up to 100 searches")


def _ikpy(name, solver, path, robot, link, T, base, rows):
    import warnings

    from ikpy.chain import Chain

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        chain = Chain.from_urdf_file(str(path), base_elements=[robot.root_link], last_link_vector=None)
    names = [lk.name for lk in chain.links]
    res, times = _timed(lambda Tt: chain.inverse_kinematics_frame(Tt, orientation_mode="all"), T)
    q = np.array([_names_to_q(robot, names, list(x), base) for x in res])
    ok, inside = _errors(robot, link, q, T)
    _row(rows, name, solver, ok, inside, times, "one start (its default)")


def _pk(name, solver, path, robot, link, T, base, rows):
    import pytorch_kinematics as pk
    import torch

    chain = pk.build_serial_chain_from_urdf(Path(path).read_bytes(), link).to(dtype=torch.float64)
    names = chain.get_joint_parameter_names()
    lim = torch.tensor(np.array(chain.get_joint_limits()).T, dtype=torch.float64)
    solver_ = pk.PseudoInverseIK(chain, max_iterations=100, num_retries=8, joint_limits=lim,
                                 early_stopping_any_converged=True, lr=0.2, pos_tolerance=1e-6, rot_tolerance=1e-6)
    tgt = pk.Transform3d(matrix=torch.as_tensor(T))
    t = time.perf_counter()
    sol = solver_.solve(tgt)
    per = (time.perf_counter() - t) / len(T)
    qs = sol.solutions.detach().numpy()
    err = (sol.err_pos + sol.err_rot).detach().numpy()
    pick = err.argmin(axis=1)
    q = np.array([_names_to_q(robot, names, list(qs[i, pick[i]]), base) for i in range(len(T))])
    ok, inside = _errors(robot, link, q, T)
    rows.append((name, solver, len(T), 100 * float(np.mean(ok)), 100 * float(np.mean(inside)), per * 1e6,
                 float("nan"), "8 retries in one batch; per target: batch time / N"))


def ik_table(rows) -> list[str]:
    out = ["| robot | solver | targets | success (1e-6 m, 1e-6 rad) | q within limits | median µs/target | "
           "95th pct µs | note |", "|---|---|---|---|---|---|---|---|"]
    for name, solver, n, ok, inside, med, p95, note in rows:
        p95s = "—" if p95 != p95 else f"{p95:.0f}"
        out.append(f"| {name} | {solver} | {n} | {ok:.1f} % | {inside:.1f} % | {med:.1f} | {p95s} | {note} |")
    return out
