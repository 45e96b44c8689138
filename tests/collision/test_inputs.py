"""What the collision module reads and refuses: SRDF rules (file:line, did-you-mean, safe XML), scenes
(MoveIt YAML, unit quaternions, cylinder [height, radius]), meshes (missing, unreadable, ignored with a
warning), configurations; and its answers on a two-link arm worked by hand."""

from __future__ import annotations

import pickle
import warnings
from pathlib import Path

import numpy as np
import pytest

import kinetree
from kinetree import ConfigurationError
from kinetree.collision import Checker, MeshError, Scene, SceneError, SRDFError, parse_srdf_string, robot_shapes

MOVEIT = Path(__file__).resolve().parents[1] / "data" / "moveit"  # one MotionBenchMaker problem

#: a 0.1 m cube on a base, a 1 m arm about z carrying a 0.1 × 0.1 × 0.6 box from x = 0.2 to 0.8
ARM = """<robot name="arm">
  <link name="base"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <link name="upper"><collision><origin xyz="0.5 0 0"/><geometry><box size="0.6 0.1 0.1"/></geometry></collision></link>
  <link name="tool"><collision><geometry>{tool}</geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="fixed"><parent link="upper"/><child link="tool"/><origin xyz="1 0 0"/></joint>
</robot>
"""


@pytest.fixture
def arm(tmp_path):
    path = tmp_path / "arm.urdf"
    path.write_text(ARM.format(tool='<sphere radius="0.05"/>'))
    return kinetree.load(path)


def test_srdf_rules_and_their_errors():
    links = ["base", "upper", "tool", "hand"]
    srdf = parse_srdf_string("""<robot name="arm">
  <group name="g"><joint name="j1"/></group>
  <disable_collisions link1="base" link2="upper" reason="Adjacent"/>
  <disable_default_collisions link="hand"/>
  <enable_collisions link1="hand" link2="tool"/>
  <rotor_params/>
</robot>""", links)
    assert not srdf.allows("upper", "base") and srdf.allows("base", "tool")
    assert not srdf.allows("hand", "base") and srdf.allows("tool", "hand")
    assert srdf.disabled[0].reason == "Adjacent" and srdf.disabled[0].line == 3
    cases = {
        '<disable_collisions link1="base" link2="uppr"/>': r"<string>:2: error: <disable_collisions> link2='uppr': "
                                                           r"the robot has no such link; did you mean 'upper'\?",
        '<disable_collisions link1="base"/>': r"<string>:2: error: <disable_collisions> has no link2= attribute",
        '<disable_collision link1="base" link2="upper"/>': r"unknown SRDF element <disable_collision>; did you mean "
                                                           r"'disable_collisions'\?",
        '<disable_collisions link1="base" link2="upper">': r"<string>:\d+: error: XML syntax error",
    }
    for body, message in cases.items():
        with pytest.raises(SRDFError, match=message):
            parse_srdf_string(f"<robot>\n{body}\n</robot>", links)
    with pytest.raises(SRDFError, match="entity declarations are not allowed"):
        parse_srdf_string('<?xml version="1.0"?>\n<!DOCTYPE r [<!ENTITY e "base">]>\n<robot>'
                          '<disable_collisions link1="&e;" link2="upper"/></robot>', links)
    with pytest.raises(SRDFError, match="root element is <robot>"):
        parse_srdf_string("<scene/>", links)


def test_hand_worked_answers(arm):
    T = np.eye(4)
    T[0, 3] = 1.3  # a wall at x = 1.25 … 1.35
    checker = Checker(arm, scene=Scene().with_box("wall", (0.1, 2, 2), T))
    assert len(checker.pairs) == 2 + 3  # base×upper, base×tool (upper and tool: one body), 3 × wall
    assert not checker.in_collision([0.0])  # the tool sphere reaches x = 1.05
    d, pair = checker.distance([0.0])
    assert pair == ("base", "upper") and d == pytest.approx(0.15, abs=1e-9)  # base to x = 0.05, upper from 0.2
    srdf = parse_srdf_string('<robot><disable_collisions link1="upper" link2="base"/></robot>', arm.link_names)
    d, pair = Checker(arm, srdf=srdf, scene=checker_scene(T)).distance([0.0])
    assert pair == ("tool", "wall") and d == pytest.approx(0.2, abs=1e-9)
    padded = Checker(arm, scene=checker_scene(T), padding=0.25)
    assert padded.in_collision([0.0]) and padded.colliding_pairs([0.0]) == [("base", "upper"), ("tool", "wall")]
    inside = T.copy()
    inside[0, 3] = 0.7  # the wall through the upper box and clear of the tool sphere (x 0.95 … 1.05)
    hit = Checker(arm, scene=checker_scene(inside))
    assert hit.colliding_pairs([0.0]) == [("upper", "wall")]
    d, pair = hit.distance([0.0])
    assert pair == ("upper", "wall") and d < 0
    Q = np.array([[0.0], [np.pi / 2], [np.pi]])
    assert hit.in_collision(Q).tolist() == [True, False, False]
    assert hit.in_collision(Q[:, None]).shape == (3, 1)


def checker_scene(T: np.ndarray) -> Scene:
    return Scene().with_box("wall", (0.1, 2, 2), T)


def test_a_checker_is_immutable_and_picklable(arm):
    checker = Checker(arm, scene=checker_scene(np.eye(4)).with_points("cloud", [[0.5, 0, 0.3], [2, 2, 2]], 0.26))
    with pytest.raises(AttributeError, match="immutable"):
        checker.padding = 1.0
    copy = pickle.loads(pickle.dumps(checker))
    Q = np.linspace(-3, 3, 25)[:, None]
    assert np.array_equal(copy.in_collision(Q), checker.in_collision(Q))
    assert ("upper", "cloud") in checker.colliding_pairs([0.0])  # a point 0.25 m above the box's top face


def test_bad_configurations(arm):
    checker = Checker(arm, scene=checker_scene(np.eye(4)))
    with pytest.raises(ConfigurationError, match="non-finite"):
        checker.in_collision([np.nan])
    with pytest.raises(ConfigurationError, match="nq = 1"):
        checker.in_collision([0.0, 1.0])
    with pytest.raises(ConfigurationError, match="one configuration"):
        checker.colliding_pairs([[0.0], [1.0]])


def test_meshes_missing_unreadable_or_ignored(tmp_path):
    (tmp_path / "bad.stl").write_text("not a mesh")
    for mesh, message in (("package://nowhere/m.stl", r"arm\.urdf:4: link 'tool' <collision> 0: mesh "
                                                       r"'package://nowhere/m\.stl' not found \(searched:"),
                          ("bad.stl", r"mesh 'bad\.stl' \(.*bad\.stl\) could not be read")):
        path = tmp_path / "arm.urdf"
        path.write_text(ARM.format(tool=f'<mesh filename="{mesh}"/>'))
        robot = kinetree.load(path)
        with pytest.raises(MeshError, match=message):
            robot_shapes(robot)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            shapes = robot_shapes(robot, meshes="ignore")
        assert [s.owner for s in shapes] == ["base", "upper"] and "left out" in str(caught[0].message)
    with pytest.raises(ValueError, match="meshes must be one of"):
        robot_shapes(robot, meshes="skip")


def test_a_scaled_mesh_is_the_file_times_its_scale(tmp_path):
    trimesh = pytest.importorskip("trimesh")
    trimesh.creation.box((1, 1, 1)).export(tmp_path / "cube.stl")
    path = tmp_path / "arm.urdf"
    path.write_text(ARM.format(tool='<mesh filename="cube.stl" scale="0.1 0.2 -0.3"/>'))
    tool = [s for s in robot_shapes(kinetree.load(path)) if s.owner == "tool"][0]
    assert tool.kind == "mesh" and np.allclose(np.ptp(tool.vertices, axis=0), (0.1, 0.2, 0.3))


def test_moveit_scene():
    scene = Scene.from_moveit(MOVEIT / "cage_panda_scene.yaml")
    assert len(scene) == 8 and scene.names[0] == "Cube1"
    cube = scene["Cube1"]
    assert cube.kind == "box" and cube.size == pytest.approx((0.07, 0.07, 0.07))
    assert cube.T_parent_shape[:3, 3] == pytest.approx((0.765484512417772, 0.007979963488479506, 0.3992319639955735))
    with pytest.raises(KeyError, match="did you mean 'Cube1'"):
        scene["cube1"]


def _write(tmp_path, text: str) -> Path:
    path = tmp_path / "scene.yaml"
    path.write_text(text)
    return path


def test_moveit_scene_errors(tmp_path):
    head = "world:\n  collision_objects:\n    - id: obj\n"
    pose = "      primitive_poses:\n        - position: [0, 0, 0]\n          orientation: {q}\n"
    cylinder = "      primitives:\n        - type: cylinder\n          dimensions: [0.5, 0.1]\n"
    scene = Scene.from_moveit(_write(tmp_path, head + cylinder + pose.format(q="[0, 0, 0, 1]")))
    assert scene["obj"].size == (0.1, 0.5)  # [height, radius] → radius 0.1, length 0.5
    with pytest.raises(SceneError, match=r"scene\.yaml:\d+: collision object 'obj': the orientation .* is not a "
                                         r"unit quaternion"):
        Scene.from_moveit(_write(tmp_path, head + cylinder + pose.format(q="[0, 0, 0, 2]")))
    cone = cylinder.replace("cylinder", "cone")
    with pytest.raises(SceneError, match=r"scene\.yaml:\d+: collision object 'obj': unknown primitive type 'cone'; "
                                         r"valid: box, sphere, cylinder"):
        Scene.from_moveit(_write(tmp_path, head + cone + pose.format(q="[0, 0, 0, 1]")))
    with pytest.raises(SceneError, match="not YAML"):
        Scene.from_moveit(_write(tmp_path, "world: [unclosed"))
    with pytest.raises(SceneError, match="positive"):
        Scene().with_box("b", (1, -1, 1))
    with pytest.raises(SceneError, match="not rigid"):
        Scene().with_sphere("s", 1.0, np.diag([2.0, 1, 1, 1]))
    with pytest.raises(SceneError, match="unique"):
        Scene().with_sphere("s", 1.0).with_sphere("s", 2.0)


def test_moveit_frames_fixed_frame_transforms_and_links(tmp_path):
    """``header.frame_id``: a frame of the scene's ``fixed_frame_transforms``, the root link, a link fixed to
    it, or ``world`` (the planning frame); a moving link or an unknown frame is refused with the valid ones."""
    robot = kinetree.load(_write_urdf(tmp_path, ARM.replace(
        '<joint name="j1"', '<link name="mount"/><joint name="m" type="fixed"><parent link="base"/>'
        '<child link="mount"/><origin xyz="0 0 2"/></joint>\n  <joint name="j1"').format(tool='<sphere radius="0.05"/>')))

    def scene(frame: str, fixed: str = "") -> Scene:
        text = ("world:\n  collision_objects:\n    - id: ball\n      header: {frame_id: \"" + frame + "\"}\n"
                "      primitives:\n        - type: sphere\n          dimensions: [0.1]\n"
                "      primitive_poses:\n        - position: [1, 0, 0]\n          orientation: [0, 0, 0, 1]\n" + fixed)
        return Scene.from_moveit(_write(tmp_path, text))

    shelf = ("fixed_frame_transforms:\n  - child_frame_id: shelf\n    transform:\n      translation: [0, 3, 0]\n"
             "      rotation: [0, 0, 0.7071067811865476, 0.7071067811865476]\n")
    assert scene("shelf", shelf)["ball"].T_parent_shape[:3, 3] == pytest.approx((0, 4, 0))  # rotated by 90° about z
    for frame, at in (("", (1, 0, 0)), ("world", (1, 0, 0)), ("/base", (1, 0, 0)), ("mount", (1, 0, 2))):
        obstacle = Checker(robot, scene=scene(frame)).obstacles[0]
        assert obstacle.T_parent_shape[:3, 3] == pytest.approx(at) and obstacle.frame == "", frame
    with pytest.raises(SceneError, match=r"scene\.yaml:\d+: obstacle 'ball': frame 'upper' moves with the robot: "
                                         r"attached objects are not supported.*'world', 'base', 'mount'"):
        Checker(robot, scene=scene("upper"))
    with pytest.raises(SceneError, match=r"frame 'mont' is not a link of the robot.*did you mean 'mount'"):
        Checker(robot, scene=scene("mont"))


def _write_urdf(tmp_path, text: str) -> Path:
    path = tmp_path / "arm.urdf"
    path.write_text(text)
    return path


def test_with_padding_answers_as_a_checker_built_with_it_and_is_kept(arm):
    scene = Scene().with_box("wall", (0.1, 2.0, 1.0), np.eye(4) @ np.diag([1, 1, 1, 1]) + _shift(1.2, 0, 0))
    checker = Checker(arm, scene=scene)
    padded = checker.with_padding(0.05)
    assert padded is checker.with_padding(0.05) and checker.with_padding(0.0) is checker
    built = Checker(arm, scene=scene, padding=0.05)
    Q = arm.random_configuration(np.random.default_rng(0), (400,))
    assert np.array_equal(padded.in_collision(Q), built.in_collision(Q))
    assert padded.padding == 0.05 and padded.pairs is checker.pairs
    with pytest.raises(ValueError, match="padding must be a finite number ≥ 0"):
        checker.with_padding(-1.0)


def _shift(x: float, y: float, z: float) -> np.ndarray:
    T = np.zeros((4, 4))
    T[:3, 3] = (x, y, z)
    return T
