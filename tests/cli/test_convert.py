"""`kinetree convert` from every kind of source, and `info` showing the lecture's transform product."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import kinetree
from tests.cli._helpers import run

DATA = Path(__file__).parent.parent / "data"


def _same_poses(a, b, link_a: str, link_b: str | None = None) -> None:
    q = a.random_configuration(np.random.default_rng(0), (20,))
    np.testing.assert_allclose(a.fk(q, link_a), b.fk(q, link_b or link_a), atol=1e-12)


def test_convert_urdf_to_file_round_trips(capsys, tmp_path):
    out = tmp_path / "scara.urdf"
    code, _, err = run(capsys, "convert", "scara", "-o", str(out))
    assert code == 0 and "wrote" in err
    _same_poses(kinetree.load("scara"), kinetree.load(out), "tool")
    assert kinetree.load(out).source.links == kinetree.load("scara").source.links


def test_convert_expression(capsys, tmp_path):
    out = tmp_path / "chain.urdf"
    expr = "Rz(θ1) Tz(−L) Rx(θ2) Ty(L) Ty(θ3) Tz(L + θ4) Ty(L) Ry(θ5) Rz(−θ6) Tz(L) Rz(π/2) Rx(π)"
    code, _, _ = run(capsys, "convert", "--expr", expr, "--param", "L=0.5", "--name", "chain", "-o", str(out))
    assert code == 0
    robot = kinetree.load(out)
    assert robot.name == "chain"
    ref = kinetree.load("lecture_chain")
    q = ref.random_configuration(np.random.default_rng(1), (20,))
    np.testing.assert_allclose(robot.fk(q, "flange"), ref.fk(q, "flange"), atol=1e-12)


def test_convert_planar_to_stdout(capsys):
    code, out, _ = run(capsys, "convert", "--planar", "RRR", "--lengths", "1 0.8 0.5")
    assert code == 0 and out.startswith("<?xml")
    robot = kinetree.Robot.from_urdf(out)
    q = np.array([0.3, -0.5, 0.8])
    np.testing.assert_allclose(robot.fk(q)[-1][:3, 3], kinetree.load("planar_3r").fk(q, "gripper")[:3, 3],
                               atol=1e-12)


def test_convert_dh_table(capsys, tmp_path):
    out = tmp_path / "puma.urdf"
    code, _, _ = run(capsys, "convert", str(DATA / "puma560_dh.toml"), "-o", str(out))
    assert code == 0
    _same_poses(kinetree.load(DATA / "puma560_dh.toml"), kinetree.load(out), kinetree.load(out).link_names[-1])


def test_info_shows_the_transform_product(capsys):
    code, out, _ = run(capsys, "info", "scara")
    assert code == 0
    assert "T_base_tool = Tz(0.4) Rz(θ1) Ty(0.35) Rz(θ2) Ty(0.3) Rz(θ3) Tz(−θ4)" in out
    code, out, _ = run(capsys, "info", "--expr", "Tz(l0) Rz(q1) Ty(l1)", "--param", "l0=1", "--param", "l1=2")
    assert code == 0 and "Tz(1) Rz(q1) Ty(2)" in out


@pytest.mark.parametrize("argv, words", [
    (["convert"], ["give one robot"]),
    (["convert", "scara", "--expr", "Rz(q1)"], ["give one robot", "MODEL", "--expr"]),
    (["convert", "--expr", "Rz(q1) Tz(M)"], ["unknown name 'M'", "^"]),
    (["convert", "--expr", "Rz(q1)", "--param", "L"], ["NAME=VALUE"]),
    (["convert", "--planar", "RXR", "--lengths", "1 1 1"], ["X"]),
    (["convert", "--planar", "RR", "--lengths", "1"], ["2"]),
])
def test_convert_errors(capsys, argv, words):
    code, out, err = run(capsys, *argv)
    assert code == 2 and "Traceback" not in err
    for w in words:
        assert w in err
