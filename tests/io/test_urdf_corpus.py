"""Every URDF of example-robot-data: strict mode reads all but the files with real errors (listed with why).

The files are found through the installed package's metadata (``tests.conftest.CORPUS``), never a fixed path.
"""

from __future__ import annotations

import pytest
from lxml import etree

from kinetree import URDFError
from kinetree.io.urdf import check_urdf, read_urdf
from tests.conftest import CORPUS, corpus_id

#: Files strict mode rejects, with the reason (a key word of every error of the file).
STRICT_REJECTS = {
    # mimic joints Left_/Right_{index,middle,ring,pinky}_q2 name "index_q1" etc.; the joints are "Left_index_q1"
    "alex_description/urdf/alex_psyonic_hands.urdf": "which does not exist",
    # an empty <robot> (xacro output without its macros): no name, no links
    "ur_description/urdf/ur3.urdf": "no 'name'|no links",
}
#: Files strict mode reads with warnings (findings that do not change the kinematics), with the reason.
STRICT_WARNINGS = {
    # gripper joints turned fixed by the "reduced" variants still carry <mimic>: no coordinate, no effect
    "talos_data/robots/talos_left_arm.urdf": "has no effect",
    "talos_data/robots/talos_reduced.urdf": "has no effect",
    "talos_data/robots/talos_reduced_box.urdf": "has no effect",
    # as talos_reduced, and visuals name material "FlatBlack", defined only inside a <gazebo> extension
    "talos_data/robots/talos_reduced_corrected.urdf": "has no effect|not defined",
}
#: Of the rejected files, those lenient mode cannot repair either.
LENIENT_REJECTS = {"ur_description/urdf/ur3.urdf"}

ROBOTS = {corpus_id(path): path for path in CORPUS}


def test_the_corpus_is_found(corpus):
    assert len(ROBOTS) == len(CORPUS) >= 60
    assert set(STRICT_REJECTS) <= set(ROBOTS)


def test_exactly_the_expected_files_fail_strict_mode(corpus):
    failing = {cid for cid, path in ROBOTS.items()
               if any(d.severity == "error" for d in check_urdf(path))}
    print("strict-mode rejects:", sorted(failing))
    assert failing == set(STRICT_REJECTS)


@pytest.mark.parametrize("cid", sorted(STRICT_REJECTS))
def test_rejected_files_fail_for_the_stated_reason(cid):
    with pytest.raises(URDFError) as info:
        read_urdf(ROBOTS[cid])
    errors = [d for d in info.value.diagnostics if d.severity == "error"]
    words = STRICT_REJECTS[cid].split("|")
    assert errors and all(any(word in d.message for word in words) for d in errors)
    assert all(d.file == str(ROBOTS[cid]) and d.line > 0 for d in errors)


def _raw_counts(path) -> tuple[list[str], list[str]]:
    """Link and joint names straight from the XML, independently of the reader."""
    root = etree.parse(str(path), etree.XMLParser(resolve_entities=False, no_network=True)).getroot()
    return ([e.get("name") for e in root.findall("link")], [e.get("name") for e in root.findall("joint")])


@pytest.mark.parametrize("cid", sorted(set(ROBOTS) - set(STRICT_REJECTS)))
def test_strict_mode_reads_the_file(cid):
    robot = read_urdf(ROBOTS[cid])
    links, joints = _raw_counts(ROBOTS[cid])
    assert [link.name for link in robot.links] == links
    assert [joint.name for joint in robot.joints] == joints
    if cid in STRICT_WARNINGS:
        words = STRICT_WARNINGS[cid].split("|")
        assert robot.diagnostics
        assert all(d.severity == "warning" and any(w in d.message for w in words) for d in robot.diagnostics)
    else:
        assert robot.diagnostics == ()


@pytest.mark.parametrize("cid", sorted(set(STRICT_REJECTS) - LENIENT_REJECTS))
def test_lenient_mode_reads_the_rejected_files_and_keeps_every_joint(cid):
    robot = read_urdf(ROBOTS[cid], strict=False)
    links, joints = _raw_counts(ROBOTS[cid])
    assert [link.name for link in robot.links] == links
    assert [joint.name for joint in robot.joints] == joints
    assert robot.diagnostics and all(d.severity == "warning" for d in robot.diagnostics)


def test_alex_psyonic_hands_names_the_missing_mimic_leader_at_its_line():
    path = ROBOTS["alex_description/urdf/alex_psyonic_hands.urdf"]
    lines = path.read_text().splitlines()
    mimic_lines = [i + 1 for i, text in enumerate(lines) if "<mimic" in text and '"index_q1"' in text]
    assert len(mimic_lines) == 2  # left and right hands
    with pytest.raises(URDFError) as info:
        read_urdf(path)
    index = [d for d in info.value.diagnostics if "'index_q1'" in d.message]
    assert [d.line for d in index] == mimic_lines
    assert all(d.severity == "error" and "does not exist" in d.message for d in index)
    assert len(info.value.diagnostics) == 8  # {index, middle, ring, pinky} x {left, right}

    robot = read_urdf(path, strict=False)
    assert len(robot.diagnostics) == 8
    assert [d.line for d in robot.diagnostics if "'index_q1'" in d.message] == mimic_lines
    assert len(robot.joints) == len(_raw_counts(path)[1])
    followers = {j.name for j in robot.joints if "_q2" in j.name and "thumb" not in j.name}
    assert len(followers) == 8 and all(j.mimic is None for j in robot.joints if j.name in followers)


def test_movable_joints_match_pinocchio():
    pin = pytest.importorskip("pinocchio")
    for cid in ("panda_description/urdf/panda.urdf", "ur_description/urdf/ur5_robot.urdf",
                "talos_data/robots/talos_full_v2.urdf", "double_pendulum_description/urdf/double_pendulum.urdf"):
        model = pin.buildModelFromUrdf(str(ROBOTS[cid]))
        robot = read_urdf(ROBOTS[cid])
        assert sorted(j.name for j in robot.joints if j.type != "fixed") == sorted(model.names[1:]), cid
        for joint in robot.joints:
            if joint.type in ("revolute", "prismatic"):
                i = model.idx_qs[model.getJointId(joint.name)]
                assert (model.lowerPositionLimit[i], model.upperPositionLimit[i]) == (
                    joint.limit.lower, joint.limit.upper), (cid, joint.name)
