"""Adapters for the peers: each returns (single_all, single_one, batch_one | None) callables or raises
with the reason it cannot run. All float64, CPU. Imported only by benchmarks/run.py."""

from __future__ import annotations

import contextlib
import io
import sys
import warnings
from collections import Counter
from pathlib import Path
from typing import Iterator

import numpy as np

#: the adapters that call the peers: a warning a peer raises with a stacklevel lands on their lines
_ADAPTERS = {Path(__file__).resolve(), Path(__file__).resolve().with_name("_ik.py")}


@contextlib.contextmanager
def quiet(notes: list) -> Iterator[None]:
    """Keep the peers' noise off the console: their ``warnings`` (ikpy's fixed-link warning), what they write
    to ``sys.stderr`` (pytorch_kinematics' urdf_parser_py prints a line per unknown URDF attribute) and log
    records without a handler; each kind counted in one note of the report. A warning counts as a peer's when
    it is raised in an installed package or in the adapters that call them; the rest (kinetree runs from the
    checkout's src/) are shown as usual."""
    err = io.StringIO()
    try:
        with warnings.catch_warnings(record=True) as caught, contextlib.redirect_stderr(err):
            warnings.simplefilter("always")
            yield
    except BaseException:
        sys.stderr.write(err.getvalue())  # a run that fails shows everything
        raise
    theirs = Counter()
    for w in caught:
        if (package := _package_of(w.filename)) is None:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
        else:
            theirs[f"{w.category.__name__} from {package}"] += 1
    lines = [line for line in err.getvalue().splitlines() if line.strip()]
    if theirs:
        notes.append("peers' warnings, not shown: " + ", ".join(f"{k} ×{n}" for k, n in theirs.most_common()))
    if lines:
        notes.append(f"peers wrote {len(lines)} line{'s' * (len(lines) != 1)} to stderr, not shown; the first: "
                     f"`{lines[0][:100]}`")


def _package_of(filename: str) -> str | None:
    """The peer a warning raised in ``filename`` comes from: the installed package (the folder after
    site-packages), "a peer" for the adapters' own lines; None for any other file."""
    path = Path(filename).resolve()
    if path in _ADAPTERS:
        return "a peer, via " + path.name
    parts = path.parts
    for marker in ("site-packages", "dist-packages"):
        if marker in parts[:-1]:
            return parts[parts.index(marker) + 1].removesuffix(".py")
    return None


def pinocchio(path, robot, link):
    import pinocchio as pin

    from tests.fk.test_pinocchio_corpus import _pin_q

    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    fid = model.getFrameId(link, pin.BODY)

    def to_pin(qs):
        return [_pin_q(model, robot, q) for q in qs]

    def fk(qp):
        pin.forwardKinematics(model, data, qp)

    def fk_frames(qp):
        pin.framesForwardKinematics(model, data, qp)

    def fk_one(qp):
        pin.forwardKinematics(model, data, qp)
        pin.updateFramePlacement(model, data, fid)

    return to_pin, fk, fk_frames, fk_one


def pinocchio_jacobian(path, link, two_calls=False):
    """Pinocchio's frame Jacobian (LOCAL_WORLD_ALIGNED) of ``link``: ``f(q_pin) -> (6, nv)``, by
    ``computeFrameJacobian`` or (``two_calls``) ``computeJointJacobians`` then ``getFrameJacobian``."""
    import pinocchio as pin

    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    fid = model.getFrameId(link, pin.BODY)
    ref = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED

    def jac(qp):
        return pin.computeFrameJacobian(model, data, qp, fid, ref)

    def jac2(qp):
        pin.computeJointJacobians(model, data, qp)
        return pin.getFrameJacobian(model, data, fid, ref)

    return jac2 if two_calls else jac


def load_times():
    """name -> loader(path) for URDF load time."""
    out = {}
    try:
        import pinocchio as pin
        out["pinocchio"] = lambda p: pin.buildModelFromUrdf(str(p))
    except Exception:  # noqa: BLE001 - a peer that fails to import or load is reported, not fatal
        pass
    return out


def others(path, robot, link):
    """name -> (callable(q) for one configuration, all links where the peer gives them; or reason str)."""
    peers = {}
    names = robot.joint_names

    def attempt(name, build):
        try:
            peers[name] = build()
        except Exception as e:  # noqa: BLE001 - the reason goes into results.md
            peers[name] = f"{type(e).__name__}: {str(e).splitlines()[0][:120] if str(e) else ''}"

    def rtb():
        return _roboticstoolbox(path, robot, link)

    def pk():
        import pytorch_kinematics as pk_
        import torch

        chain = pk_.build_chain_from_urdf(Path(path).read_bytes()).to(dtype=torch.float64)
        order = chain.get_joint_parameter_names()
        values = _all_joint_values(robot)
        return (lambda q: chain.forward_kinematics(torch.as_tensor(values(q[None], order)[0])),
                lambda qs: chain.forward_kinematics(torch.as_tensor(values(qs, order))))

    def kinpy():
        import kinpy as kp

        chain = kp.build_chain_from_urdf(Path(path).read_bytes())
        return lambda q: chain.forward_kinematics(dict(zip(names, q))), None

    def ikpy():
        from ikpy.chain import Chain

        chain = Chain.from_urdf_file(str(path), base_elements=[robot.root_link])
        order = [link.name for link in chain.links]
        values = _all_joint_values(robot)
        return lambda q: chain.forward_kinematics(values(q[None], order)[0], full_kinematics=True), None

    def yourdfpy():
        import yourdfpy as yd

        u = yd.URDF.load(str(path), load_meshes=False, build_scene_graph=True)
        return lambda q: (u.update_cfg(dict(zip(names, q))), [u.get_transform(l_) for l_ in robot.link_names]), None

    for name, build in [("roboticstoolbox", rtb), ("pytorch_kinematics", pk), ("kinpy", kinpy), ("ikpy", ikpy),
                        ("yourdfpy", yourdfpy)]:
        attempt(name, build)
    return peers


def _roboticstoolbox(path, robot, link):
    """Robotics Toolbox on the same URDF file: (fkine_all for one configuration, ETS.eval batch of ``link``),
    or the reason it is not timed.

    ``rtb.Robot.URDF(path)`` runs the file through xacro, which cannot resolve the corpus' ``package://NAME/``
    URIs; so each NAME is registered in xacrodoc's package cache as the ancestor folder of that name (what RTB
    itself does for robot_descriptions files), and the file is loaded with RTB's own
    ``models.URDF.URDFRobot.URDF_file`` + ``Robot(elinks)``, which is what ``Robot.URDF`` does (minus its
    deprecation warning). kinetree's q is mapped to RTB's q (jindex order, mimic joints resolved) by joint
    name, once per input array, outside the timed call, as Pinocchio's q is. Before any timing the pose of
    ``link`` from both calls is checked against ``robot.fk(q, link)``, and fkine_all's every link against
    ``robot.fk(q)``, on random configurations; a mismatch is returned as the reason instead of a timing."""
    import re

    import roboticstoolbox as rtb_
    from roboticstoolbox.models.URDF.URDFRobot import URDF_file
    from xacrodoc import packages

    path = Path(path).resolve()
    names = set(re.findall(r"package://([^/]+)/", path.read_text()))
    packages.update_package_cache({p.name: str(p) for p in path.parents if p.name in names})
    elinks, name, _ = URDF_file(path)
    r = rtb_.Robot(elinks, name=name)
    joints = sorted((lk for lk in r.links if lk.isjoint), key=lambda lk: lk.jindex)
    if [lk.jindex for lk in joints] != list(range(r.n)):
        return f"RTB joint indices are not 0..{r.n - 1}"
    order = [lk._joint_name for lk in joints]
    missing = [n for n in order if n not in {j.name for j in robot.joints}]
    if missing:
        return f"RTB joints not in the URDF's kinetree model: {missing[:3]}"
    all_values = _all_joint_values(robot)

    def values(qs):
        return all_values(np.atleast_2d(qs), order)

    ets = r.ets(end=link)
    k_index = {n: i for i, n in enumerate(robot.link_names)}
    shared = [(lk.number, k_index[lk.name]) for lk in r.links if lk.name in k_index]

    q = robot.random_configuration(np.random.default_rng(123), (5,))
    qr = values(q)
    err_eval = float(np.abs(ets.eval(qr) - robot.fk(q, link)).max())
    rtb_rows, kt_rows = [a for a, _ in shared], [b for _, b in shared]
    err_all = max(float(np.abs(np.asarray(r.fkine_all(x).A)[rtb_rows] - robot.fk(y)[kt_rows]).max())
                  for x, y in zip(qr, q))
    if err_eval > 1e-9 or err_all > 1e-9:
        return (f"wrong poses on this URDF, so not timed: ETS.eval({link}) off by {err_eval:.1e}, fkine_all "
                f"(all links) off by {err_all:.1e} vs kinetree on 5 random configurations")

    one, many = _memo_last(lambda q1: values(q1)[0]), _memo_last(values)

    def single(q1):
        return r.fkine_all(one(q1))

    def batch(qs):
        return ets.eval(many(qs))

    return single, batch


def _memo_last(convert):
    """convert(x), recomputed only when x is not the array of the previous call (the benchmark repeats one array)."""
    last = [None, None]

    def cached(x):
        if x is not last[0]:
            last[:] = [x, convert(x)]
        return last[1]

    return cached


def _all_joint_values(robot):
    """values(qs, joint_names) -> (B, len(joint_names)): every named joint's value, mimic resolved, 0 else."""
    where = {j.name: c for j, c in zip(robot.joints, robot.coordinates) if c.nq == 1 and j.type.nq == 1}

    def values(qs, order):
        out = np.zeros((len(qs), len(order)))
        for k, name in enumerate(order):
            c = where.get(name)
            if c is not None:
                out[:, k] = c.multiplier * qs[:, c.start] + c.offset
        return out

    return values
