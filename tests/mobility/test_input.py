"""Reading mechanisms (Python, dict, TOML) and every error: the bad value, where, and the valid choices."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from kinetree import KinetreeError
from kinetree.joints import PairType, Space
from kinetree.mobility import Mechanism, MechanismError, MechanismJoint, grubler

FOUR_BAR = {"space": "planar", "ground": "ground", "joint": [
    {"name": "A", "type": "R", "between": ["ground", "crank"], "at": [0.0, 0.0]},
    {"name": "B", "type": "R", "between": ["crank", "coupler"], "at": [0.5, 1.2]},
    {"name": "C", "type": "R", "between": ["coupler", "rocker"], "at": [2.6, 1.9]},
    {"name": "D", "type": "R", "between": ["rocker", "ground"], "at": [3.0, 0.0]}]}


def edited(change, data=FOUR_BAR):
    data = copy.deepcopy(data)
    change(data)
    return data


def test_dict_reading_normalises_everything():
    mech = Mechanism.from_dict(edited(lambda d: d["joint"][0].update(axis=[0, 0, -2])))
    assert mech.space is Space.PLANAR and mech.m == 3
    assert mech.ground == ("ground",)
    assert mech.links == ("ground", "crank", "coupler", "rocker")
    assert [j.type for j in mech.joints] == [PairType.R] * 4
    assert mech.joints[0].axis == (0.0, 0.0, -1.0) and mech.joints[1].at == (0.5, 1.2)
    assert isinstance(mech.joints[1].at[0], float)


def test_default_joint_names_and_case_insensitive_types():
    data = edited(lambda d: [j.pop("name") for j in d["joint"]] and d["joint"][2].update(type="r"))
    mech = Mechanism.from_dict(data)
    assert [j.name for j in mech.joints] == ["J1", "J2", "J3", "J4"]
    assert mech.joints[2].type is PairType.R


def test_python_construction_accepts_strings_and_arrays_and_is_frozen():
    joints = (MechanismJoint("a", "S", ("g", "b"), np.array([0, 0, 0])),
              MechanismJoint("u", PairType.U, ("b", "c"), (0, 0, 1), np.array([[1, 0, 0], [0, 3, 0]])))
    mech = Mechanism(Space.SPATIAL, "g", joints)
    assert mech.joints[1].axis == ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
    assert mech.joints[0].at == (0.0, 0.0, 0.0)
    with pytest.raises(AttributeError):
        mech.space = Space.PLANAR  # type: ignore[misc]
    assert grubler(mech).n == 6 * (3 - 1 - 2) + 5


def test_toml_file(tmp_path):
    path = tmp_path / "arm.toml"
    path.write_text('space = "spatial"\nground = "base"\n\n[[joint]]\ntype = "H"\nbetween = ["base", "nut"]\n'
                    'at = [0.0, 0.0, 0.0]\naxis = [0.0, 0.0, 1.0]\npitch = 0.01\n', encoding="utf-8")
    mech = Mechanism.from_toml(path)
    assert mech.joints[0].pitch == 0.01 and mech.joints[0].type is PairType.H
    assert str(grubler(mech)) == "6(2 − 1 − 1) + 1 = 1"


def test_toml_syntax_error_names_the_file(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text('space = "planar\n', encoding="utf-8")
    with pytest.raises(MechanismError, match=r"broken\.toml: not a valid TOML file"):
        Mechanism.from_toml(path)


def test_toml_error_names_file_joint_index_and_name(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('space = "planar"\nground = "g"\n[[joint]]\ntype = "R"\nbetween = ["g", "a"]\n'
                    '[[joint]]\nname = "elbow"\ntype = "Q"\nbetween = ["a", "b"]\n', encoding="utf-8")
    with pytest.raises(MechanismError) as info:
        Mechanism.from_toml(path)
    assert str(info.value).startswith(f"{path}: [[joint]] 2 ('elbow'): unknown joint type 'Q'")
    assert info.value.source == str(path) and info.value.where == "[[joint]] 2 ('elbow')"


ERRORS = [
    # (change to the four-bar, text the message must contain)
    (lambda d: d["joint"][1].update(type="X"), "[[joint]] 2 ('B'): unknown joint type 'X'; valid types are: "
                                               "'R', 'P', 'H', 'C', 'U', 'S', 'fixed'"),
    (lambda d: d["joint"][1].update(type="E"), "unknown joint type 'E'"),
    (lambda d: d["joint"][1].update(type=3), "unknown joint type 3"),
    (lambda d: d["joint"][2].update(between=["rocker", "rocker"]), "[[joint]] 3 ('C'): 'between' joins link "
                                                                  "'rocker' to itself"),
    (lambda d: d["joint"][2].update(between=["rocker"]), "'between' must be two link names"),
    (lambda d: d["joint"][2].update(between="rocker"), "'between' must be two link names"),
    (lambda d: d["joint"].append({"type": "R", "between": ["x", "y"]}),
     "links 'x', 'y' are not connected to the ground 'ground'"),
    (lambda d: d["joint"][0].update(type="S"), "[[joint]] 1 ('A'): joint type 'S' is spatial only (use space = "
                                               "\"spatial\"); planar mechanisms allow 'R', 'P', 'fixed'"),
    (lambda d: d["joint"][0].update(type="U"), "joint type 'U' is spatial only"),
    (lambda d: d["joint"][0].update(type="H"), "joint type 'H' is spatial only"),
    (lambda d: d["joint"][0].update(type="C"), "joint type 'C' is spatial only"),
    (lambda d: d["joint"][1].update(at=[1, 2, 3]), "[[joint]] 2 ('B'): 'at' must be a point [x, y] in a planar "
                                                   "mechanism (2 finite numbers), got [1, 2, 3]"),
    (lambda d: d["joint"][1].update(at="here"), "'at' must be a point [x, y]"),
    (lambda d: d["joint"][1].update(at=[1, float("nan")]), "'at' must be a point"),
    (lambda d: d["joint"][1].update(at=[True, 1]), "'at' must be a point"),
    (lambda d: d["joint"][1].update(axis=[1, 0, 0]), "a planar R joint turns about the plane normal"),
    (lambda d: d["joint"][1].update(type="P", axis=[0, 0]), "'axis' must not be zero"),
    (lambda d: d["joint"][1].update(type="P", axis=[1, 0, 0]), "'axis' (the P direction) must be [dx, dy]"),
    (lambda d: d["joint"][1].update(pitch=0.1), "'pitch' belongs to H (helical) joints only; this joint is 'R'"),
    (lambda d: d["joint"][1].update(axes=[0, 0, 1]), "[[joint]] 2 ('B'): unknown key 'axes'; valid keys are: "
                                                     "'type', 'between', 'at', 'axis', 'name', 'pitch'; "
                                                     "did you mean 'axis'?"),
    (lambda d: d.update(joints=[]), "unknown key 'joints'; valid keys are: 'space', 'ground', 'joint'"),
    (lambda d: d.update(ground="base"), "ground link 'base' is not a link of the mechanism; links are: "
                                        "'ground', 'crank', 'coupler', 'rocker'"),
    (lambda d: d.update(ground="grund"), "ground link 'grund' is not a link of the mechanism; links are: "
                                         "'ground', 'crank', 'coupler', 'rocker'; did you mean 'ground'?"),
    (lambda d: d.update(ground=[]), "'ground' must be a link name or a non-empty list"),
    (lambda d: d.update(ground=["ground", "ground"]), "'ground' lists a link twice"),
    (lambda d: d.update(ground=["ground", "rocker"]), "ground link 'rocker' is not joined to ground link "
                                                      "'ground' by fixed joints"),
    (lambda d: d.update(space="3d"), "unknown space '3d'; valid values: 'planar' (m = 3), 'spatial' (m = 6)"),
    (lambda d: d.pop("space"), "missing key 'space'; valid values: 'planar', 'spatial'"),
    (lambda d: d.pop("ground"), "missing key 'ground'"),
    (lambda d: d.pop("joint"), "missing key 'joint'"),
    (lambda d: d.update(joint=[]), "a mechanism needs at least one joint"),
    (lambda d: d.update(joint={"type": "R"}), "'joint' must be a list of tables ([[joint]])"),
    (lambda d: d["joint"][3].pop("type"), "[[joint]] 4 ('D'): missing key 'type'; valid types are"),
    (lambda d: d["joint"][3].pop("between"), "[[joint]] 4 ('D'): missing key 'between'"),
    (lambda d: d["joint"][3].update(name="A"), "[[joint]] 4 ('A'): duplicate joint name 'A' (also [[joint]] 1)"),
    (lambda d: d["joint"][3].update(name=""), "'name' must be a non-empty string"),
    (lambda d: d["joint"].__setitem__(0, "R"), "[[joint]] 1: a joint is a table"),
]


@pytest.mark.parametrize("change, text", ERRORS)
def test_errors_name_the_joint_the_value_and_the_choices(change, text):
    with pytest.raises(MechanismError) as info:
        Mechanism.from_dict(edited(change), source="four_bar.toml")
    assert text in str(info.value)
    assert str(info.value).startswith("four_bar.toml: ")
    assert isinstance(info.value, KinetreeError) and isinstance(info.value, ValueError)


SPATIAL = {"space": "spatial", "ground": "g", "joint": [{"type": "R", "between": ["g", "a"], "at": [0, 0, 0]}]}

SPATIAL_ERRORS = [
    (lambda d: d["joint"][0].update(at=[0, 0]), "'at' must be a point [x, y, z] in a spatial mechanism"),
    (lambda d: d["joint"][0].update(axis=[0, 1]), "'axis' (the R axis) must be [x, y, z] in a spatial mechanism"),
    (lambda d: d["joint"][0].update(type="U", axis=[0, 0, 1]), "a U joint takes its two axes as [[x1, y1, z1], "
                                                               "[x2, y2, z2]]"),
    (lambda d: d["joint"][0].update(type="U", axis=[[0, 0, 1], [0, 0, -2]]), "the two axes of a U joint must not "
                                                                            "be parallel"),
    (lambda d: d["joint"][0].update(type="U", axis=[[0, 0, 1], [0, 0, 0]]), "U axis 2 must not be zero"),
    (lambda d: d["joint"][0].update(type="S", axis=[0, 0, 1]), "a 'S' joint takes no 'axis'"),
    (lambda d: d["joint"][0].update(type="fixed", axis=[0, 0, 1]), "a 'fixed' joint takes no 'axis'"),
    (lambda d: d["joint"][0].update(type="H", pitch="fine"), "'pitch' must be a finite number (metres per radian)"),
    (lambda d: d.update(ground=["g", "a"]), "ground link 'a' is not joined to ground link 'g' by fixed joints"),
]


@pytest.mark.parametrize("change, text", SPATIAL_ERRORS)
def test_spatial_geometry_errors(change, text):
    with pytest.raises(MechanismError, match="^<dict>: ") as info:
        Mechanism.from_dict(edited(change, SPATIAL))
    assert text in str(info.value)


def test_ground_of_several_links_joined_by_fixed_joints():
    data = edited(lambda d: d.update(ground=["g", "h", "k"]) or d["joint"].extend([
        {"type": "fixed", "between": ["h", "g"]}, {"type": "fixed", "between": ["k", "h"]}]), SPATIAL)
    mech = Mechanism.from_dict(data)
    assert mech.ground == ("g", "h", "k")
    assert grubler(mech).n == 6 * (4 - 1 - 3) + 1
    # joined only through a moving link: not one rigid body
    bad = edited(lambda d: d.update(ground=["g", "h"]) or d["joint"].append({"type": "R", "between": ["a", "h"]}),
                 SPATIAL)
    with pytest.raises(MechanismError, match="ground link 'h' is not joined"):
        Mechanism.from_dict(bad)


def test_python_construction_errors():
    with pytest.raises(MechanismError, match=r"^\[\[joint\]\] 1 \('a'\): unknown joint type 'Z'"):
        Mechanism("planar", "g", (MechanismJoint("a", "Z", ("g", "b")),))
    with pytest.raises(MechanismError, match=r"unknown joint type 'F'; valid types are"):
        Mechanism("spatial", "g", (MechanismJoint("a", PairType.F, ("g", "b")),))
    with pytest.raises(MechanismError, match="joints must be MechanismJoint, got dict"):
        Mechanism("planar", "g", ({"type": "R"},))  # type: ignore[arg-type]
    with pytest.raises(MechanismError, match="joint names link 'b', which is not in 'links'"):
        Mechanism("planar", "g", (MechanismJoint("a", "R", ("g", "b")),), links=("g",))
    with pytest.raises(MechanismError, match="link 'lonely' is not connected"):
        Mechanism("planar", "g", (MechanismJoint("a", "R", ("g", "b")),), links=("g", "b", "lonely"))
    with pytest.raises(MechanismError, match="a table of 'space', 'ground', 'joint', got list"):
        Mechanism.from_dict([])  # type: ignore[arg-type]
