"""``kinetree collide``: the Panda of example-robot-data alone and in the MoveIt cage scene; exit 1 when in
collision, JSON, and the SRDF's errors one per line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tests.cli._helpers import run
from tests.collision._oracle import ROBOTS, SHARE

pytest.importorskip("coal")
PANDA = ROBOTS / "panda_description"
SCENE = Path(__file__).resolve().parents[1] / "data" / "moveit" / "cage_panda_scene.yaml"
BASE = ("collide", str(PANDA / "urdf/panda.urdf"), "--srdf", str(PANDA / "srdf/panda.srdf"), "--package-root",
        str(SHARE))


def test_free_and_colliding(capsys):
    code, out, _ = run(capsys, *BASE)
    assert code == 0 and "free" in out and "44 pairs checked" in out and "smallest distance" in out
    code, out, _ = run(capsys, *BASE, "--scene", str(SCENE), "--q", "panda_joint2=1.5")
    assert code == 1 and "IN COLLISION" in out and "panda_hand — base" in out and "smallest penetration" in out


def test_json(capsys):
    code, out, _ = run(capsys, *BASE, "--scene", str(SCENE), "--q", "panda_joint2=1.5", "--json")
    doc = json.loads(out)
    assert code == 1 and doc["in_collision"] and ["panda_hand", "base"] in doc["pairs"]
    assert doc["distance"] < 0 and doc["checked_pairs"] == 44 + 17 * 8 and doc["q"]["panda_joint2"] == 1.5


def test_errors_without_traceback(capsys):
    code, _, err = run(capsys, "collide", str(PANDA / "urdf/panda.urdf"), "--package-root", str(SHARE), "--srdf",
                       str(ROBOTS / "solo_description/srdf/solo.srdf"))
    assert code == 2 and "solo.srdf:" in err and "the robot has no such link" in err and "Traceback" not in err
    code, _, err = run(capsys, "collide", str(PANDA / "urdf/panda.urdf"))  # no package root: the mesh's roots
    assert code == 2 and "not found" in err and "--package-root" in err
    code, _, err = run(capsys, *BASE, "--scene", str(PANDA / "urdf/panda.urdf"))
    assert code == 2 and "error" in err and "Traceback" not in err


def test_srdf_writes_the_setup_assistants_pairs(capsys, tmp_path):
    """The Panda: the same 35 disabled pairs as the SRDF example-robot-data ships (MoveIt's setup assistant),
    every Adjacent one Adjacent; N and the seed in the file; the same file for the same seed."""
    import kinetree
    from kinetree.collision import parse_srdf_string

    out = tmp_path / "panda.srdf"
    code, _, err = run(capsys, "srdf", str(PANDA / "urdf/panda.urdf"), "--package-root", str(SHARE), "--samples",
                       "2000", "--seed", "3", "-o", str(out))
    assert code == 0 and "wrote" in err
    text = out.read_text()
    assert "2000 random in-limit configurations, seed 3" in text
    links = kinetree.load(PANDA / "urdf/panda.urdf").link_names
    mine = {p.key: p.reason for p in parse_srdf_string(text, links).disabled}
    shipped = {p.key: p.reason for p in parse_srdf_string((PANDA / "srdf/panda.srdf").read_bytes(), links).disabled}
    assert set(mine) == set(shipped)
    assert all(mine[k] == "Adjacent" for k, r in shipped.items() if r == "Adjacent")
    code, again, _ = run(capsys, "srdf", str(PANDA / "urdf/panda.urdf"), "--package-root", str(SHARE), "--samples",
                         "2000", "--seed", "3")
    assert code == 0 and again == text


def test_render_draws_the_scene_and_the_colliding_links(capsys, tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "cage.png"
    code, _, err = run(capsys, "render", str(PANDA / "urdf/panda.urdf"), "--package-root", str(SHARE), "--scene",
                       str(SCENE), "--srdf", str(PANDA / "srdf/panda.srdf"), "--q",
                       "panda_joint1=0.2 panda_joint2=1.2 panda_joint4=-1.0 panda_joint6=1.6", "-o", str(out),
                       "--size", "200x200")
    assert code == 0 and "in collision: panda_link4, panda_link5 (drawn red)" in err
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
