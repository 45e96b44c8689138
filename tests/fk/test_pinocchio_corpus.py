"""FK of every example-robot-data URDF against Pinocchio: all links, random q, 1e-12.

Coordinates are mapped by joint name: Pinocchio stores a continuous joint as (cos, sin) and a planar
joint as (x, y, cos, sin); mimic joints are independent joints in Pinocchio (mimic=False), so they get
the value kinetree derives from their leader. Fixed joints become frames in Pinocchio: links are
compared as BODY frames.
"""

from __future__ import annotations

import zlib

import numpy as np
import pytest

import kinetree
from kinetree import URDFError
from kinetree.joints import JointType
from tests.conftest import CORPUS, corpus_id

pin = pytest.importorskip("pinocchio")

#: Files that strict mode rejects, with the reason; they are checked in lenient mode.
STRICT_REJECTS = {
    "alex_description/urdf/alex_psyonic_hands.urdf": "mimic joints name 'index_q1', which does not exist",
}

#: Files that are not robots: both kinetree (strict and lenient) and Pinocchio refuse them.
NOT_A_ROBOT = {
    "ur_description/urdf/ur3.urdf": "an empty <robot> (xacro output without its macros): no name, no links",
}

#: Files Pinocchio cannot load, with the reason (kinetree must still load them). None so far.
PINOCCHIO_CANNOT_LOAD: dict[str, str] = {}

TOL = 1e-12


def _load_kinetree(path):
    cid = corpus_id(path)
    if cid in STRICT_REJECTS:
        with pytest.raises(URDFError):
            kinetree.load(path)
        return kinetree.load(path, strict=False)
    return kinetree.load(path)


def _pin_q(model, robot, q: np.ndarray, *, pin_mimic: bool = False) -> np.ndarray:
    """Pinocchio's q for kinetree's q: every joint's value, mimic joints included unless Pinocchio
    models them itself (``pin_mimic``: built with ``mimic=True``)."""
    q_pin = pin.neutral(model)
    for joint, c in zip(robot.joints, robot.coordinates):
        if joint.type is JointType.FIXED or (pin_mimic and joint.mimic is not None):
            continue
        v = c.multiplier * q[c.start:c.start + c.nq] + c.offset
        jid = model.getJointId(joint.name)
        assert jid < model.njoints, f"Pinocchio has no joint {joint.name!r}"
        jm = model.joints[jid]
        i, nq = jm.idx_q, jm.nq
        if joint.type is JointType.CONTINUOUS:
            q_pin[i:i + 2] = np.cos(v[0]), np.sin(v[0])
        elif joint.type is JointType.PLANAR:
            q_pin[i:i + 4] = v[0], v[1], np.cos(v[2]), np.sin(v[2])
        else:
            assert nq == len(v), (joint.name, nq, v)
            q_pin[i:i + nq] = v
    return q_pin


@pytest.mark.parametrize("path", CORPUS, ids=corpus_id)
def test_fk_matches_pinocchio(path):
    cid = corpus_id(path)
    if cid in NOT_A_ROBOT:
        for strict in (True, False):
            with pytest.raises(URDFError):
                kinetree.load(path, strict=strict)
        with pytest.raises(ValueError, match="does not contain a valid URDF model"):
            pin.buildModelFromUrdf(str(path))
        return
    robot = _load_kinetree(path)
    if cid in PINOCCHIO_CANNOT_LOAD:
        with pytest.raises(Exception):  # noqa: B017 - Pinocchio raises its C++ exceptions, of no common type
            pin.buildModelFromUrdf(str(path))
        assert robot.fk(robot.neutral_configuration()).shape == (len(robot.link_names), 4, 4)
        return
    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    rng = np.random.default_rng(zlib.crc32(cid.encode()))  # reproducible across processes
    qs = robot.random_configuration(rng, (4,))
    # continuous joints also at large angles, where argument reduction matters
    for joint, c in zip(robot.joints, robot.coordinates):
        if joint.type is JointType.CONTINUOUS and joint.nq:
            qs[:, c.start] = rng.uniform(-50.0, 50.0, size=len(qs))
    Ts = robot.fk(qs)
    frame_ids = [model.getFrameId(name, pin.BODY) for name in robot.link_names]
    missing = [n for n, f in zip(robot.link_names, frame_ids) if f >= model.nframes]
    assert not missing, f"links without a Pinocchio body frame: {missing}"
    worst = 0.0
    for q, T_kt in zip(qs, Ts):
        pin.framesForwardKinematics(model, data, _pin_q(model, robot, q))
        T_pin = np.stack([data.oMf[f].homogeneous for f in frame_ids])
        worst = max(worst, float(np.max(np.abs(T_kt - T_pin))))
    assert worst <= TOL, f"{cid}: max |T_kinetree − T_pinocchio| = {worst:.3g}"


def test_corpus_is_whole():
    ids = {corpus_id(p) for p in CORPUS}
    assert len(ids) >= 60
    assert set(STRICT_REJECTS) <= ids
    assert set(PINOCCHIO_CANNOT_LOAD) <= ids
    assert set(NOT_A_ROBOT) <= ids


#: Files whose mimic joints Pinocchio cannot model itself (mimic=True), with its message.
PINOCCHIO_MIMIC_FAILS = {
    "romeo_description/urdf/romeo.urdf": "The parent joint of the mimic joint is not in the kinematic tree",
    "talos_data/robots/talos_full_v2.urdf": "The parent joint of the mimic joint is not in the kinematic tree",
    "talos_data/robots/talos_full_v2_box.urdf": "The parent joint of the mimic joint is not in the kinematic tree",
}


def _with_mimic(paths):
    out = []
    for path in paths:
        cid = corpus_id(path)
        if cid in NOT_A_ROBOT or cid in STRICT_REJECTS:
            continue
        if any(j.mimic is not None for j in kinetree.load(path).joints):  # not just <mimic> on fixed joints
            out.append(path)
    return out


@pytest.mark.parametrize("path", _with_mimic(CORPUS), ids=corpus_id)
def test_mimic_joints_against_pinocchio_own_mimic_model(path):
    """An independent check of mimic arithmetic: Pinocchio (mimic=True) derives the followers itself."""
    cid = corpus_id(path)
    robot = kinetree.load(path)
    if cid in PINOCCHIO_MIMIC_FAILS:
        with pytest.raises(Exception, match=PINOCCHIO_MIMIC_FAILS[cid]):
            pin.buildModelFromUrdf(str(path), mimic=True)
        return
    model = pin.buildModelFromUrdf(str(path), mimic=True)
    data = model.createData()
    qs = robot.random_configuration(np.random.default_rng(zlib.crc32(cid.encode())), (4,))
    frames = [model.getFrameId(name, pin.BODY) for name in robot.link_names]
    for q, T in zip(qs, robot.fk(qs)):
        pin.framesForwardKinematics(model, data, _pin_q(model, robot, q, pin_mimic=True))
        T_pin = np.stack([data.oMf[f].homogeneous for f in frames])
        assert np.max(np.abs(T - T_pin)) <= TOL


def test_mimic_check_covers_real_files():
    checked = [corpus_id(p) for p in _with_mimic(CORPUS) if corpus_id(p) not in PINOCCHIO_MIMIC_FAILS]
    assert len(checked) >= 4, checked
