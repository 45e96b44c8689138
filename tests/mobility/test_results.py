"""Result types: Grübler's breakdown as the lecture writes it, JSON data, printing, and the public surface."""

from __future__ import annotations

import ast
import inspect
import json
from pathlib import Path

import pytest

import kinetree.mobility as mobility_package
from kinetree.mobility import Grubler, JointCount, Mechanism, MechanismJoint, grubler, mobility

PLANAR_FOUR_BAR = Mechanism("planar", "ground", tuple(
    MechanismJoint(n, "R", (a, b), at) for n, a, b, at in [
        ("A", "ground", "crank", (0, 0)), ("B", "crank", "coupler", (0.5, 1.2)),
        ("C", "coupler", "rocker", (2.6, 1.9)), ("D", "rocker", "ground", (3, 0))]))


def test_grubler_breakdown_is_checkable_by_hand():
    count = grubler(PLANAR_FOUR_BAR)
    assert count == Grubler(3, 4, 4, 4, 1, tuple(JointCount(n, "R", 1, 2) for n in "ABCD"))
    assert count.formula(ascii=True) == "3(4 - 1 - 4) + 4 = 1"
    assert count.to_dict() == {"m": 3, "links": 4, "joints": 4, "sum_f": 4, "grubler": 1,
                               "per_joint": [{"name": n, "type": "R", "f": 1, "c": 2} for n in "ABCD"],
                               "grubler_breakdown": "3(4 − 1 − 4) + 4 = 1"}


def test_negative_grubler_is_printed_with_a_minus_sign():
    count = Grubler(6, 4, 4, 4, -2, tuple(JointCount(n, "R", 1, 5) for n in "ABCD"))
    assert str(count) == "6(4 − 1 − 4) + 4 = −2"
    assert count.formula(ascii=True) == "6(4 - 1 - 4) + 4 = -2"


def test_one_joint_sum_is_one_number():
    weld = Mechanism("spatial", "wall", (MechanismJoint("weld", "fixed", ("wall", "door")),))
    assert str(grubler(weld)) == "6(2 − 1 − 1) + 0 = 0"
    ball = Mechanism("spatial", "ground", (MechanismJoint("ball", "S", ("ground", "link")),))
    assert str(grubler(ball)) == "6(2 − 1 − 1) + 3 = 3"


def test_to_dict_keys_and_json():
    data = mobility(PLANAR_FOUR_BAR).to_dict()
    assert {"space", "links", "joints", "grubler", "mobility", "dependent_constraints", "idle",
            "effective_mobility", "grubler_breakdown"} <= set(data)
    assert (data["space"], data["links"], data["joints"], data["grubler"], data["mobility"]) == ("planar", 4, 4, 1, 1)
    assert data["dependent_constraints"] == 0 and data["idle"] == [] and data["effective_mobility"] == 1
    assert data["grubler_breakdown"] == "3(4 − 1 − 4) + 4 = 1"
    assert data["moving_joints"] == ["A", "B", "C", "D"] and data["loops"] == [["A", "B", "C", "D"]]
    assert json.loads(json.dumps(data)) == data


def test_idle_freedoms_in_json():
    path = Path(__file__).parents[2] / "examples" / "mechanisms" / "rssr_spatial_four_bar.toml"
    data = mobility(Mechanism.from_toml(path)).to_dict()
    assert data["idle"] == [{"links": ["coupler"], "joints": ["B", "C"], "through": [[0.8, 0.3, 0.1], [2.1, 1.2, 0.9]],
                             "direction": pytest.approx(data["idle"][0]["direction"])}]
    assert (data["mobility"], data["effective_mobility"]) == (2, 1)
    json.dumps(data)


def test_str_prints_the_computation():
    text = str(mobility(PLANAR_FOUR_BAR))
    assert "Grübler: 3(4 − 1 − 4) + 4 = 1" in text
    assert "mobility: 1 (Σf 4 − rank 3; 0 of 3 loop constraints dependent)" in text


def test_velocities_are_read_only():
    result = mobility(PLANAR_FOUR_BAR)
    with pytest.raises(ValueError):
        result.velocities[0, 0] = 1.0


def test_public_names_are_documented():
    assert mobility_package.__doc__
    assert sorted(mobility_package.__all__) == ["Grubler", "IdleFreedom", "JointCount", "Mechanism",
                                                "MechanismError", "MechanismJoint", "Mobility", "RobotDof", "grubler",
                                                "mobility", "robot_dof"]
    for name in mobility_package.__all__:
        obj = getattr(mobility_package, name)
        doc = obj.__dict__.get("__doc__") if inspect.isclass(obj) else obj.__doc__
        assert doc and doc.strip() and not doc.startswith(f"{obj.__name__}("), name


ALLOWED = {"kinetree._errors", "kinetree.spatial", "kinetree.joints", "kinetree.model", "kinetree.io", "kinetree.engine"}


def test_mobility_imports_only_lower_layers_and_numpy():
    folder = Path(mobility_package.__file__).parent
    for path in folder.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = ([node.module] if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module
                     else [a.name for a in node.names] if isinstance(node, ast.Import) else [])
            for name in names:
                assert not name.startswith("scipy"), path.name
                if name.startswith("kinetree.") and not name.startswith("kinetree.mobility"):
                    assert any(name == a or name.startswith(a + ".") for a in ALLOWED), (path.name, name)
