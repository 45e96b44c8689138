"""The per-robot generated kernels (:mod:`kinetree.engine._codegen`, ``kinetree.compile(..., generated=True)``)
against the exact reference: for every batch size, bundled robots (every link), corpus robots (leaves), general axes and
mimic, large angles (the generic fallback), non-finite q, the disk cache in a fresh process."""

from __future__ import annotations

import os
import subprocess
import sys
import zlib
from pathlib import Path

import numpy as np
import pytest

import kinetree
from kinetree import ConfigurationError
from kinetree.engine import _engine
from kinetree.joints import Joint, JointType, Mimic
from kinetree.model import Robot
from kinetree.robots import BUNDLED, bundled_path

from tests.conftest import CORPUS, corpus_id
from tests.engine.test_compiled import TOL, T, _random_q

pytest.importorskip("numba")

CORPUS_SAMPLE = ("panda_description/urdf/panda.urdf", "ur_description/urdf/ur5_robot.urdf",
                 "talos_data/robots/talos_reduced.urdf")


def _check(robot: Robot, q: np.ndarray, links=None) -> None:
    """Generated engines (all links, and each of ``links``) against the reference."""
    ref = robot.fk(q, method="reference")
    engine = kinetree.compile(robot, generated=True)
    assert np.max(np.abs(engine.fk(q) - ref), initial=0.0) <= TOL
    for link in links if links is not None else robot.link_names:
        one = kinetree.compile(robot, link, generated=True).fk(q)
        assert np.max(np.abs(one - ref[..., robot.link_index(link), :, :]), initial=0.0) <= TOL, link


def _uses_generated(robot: Robot, link: str | None) -> bool:
    return kinetree.compile(robot, link, generated=True).uses_generated


@pytest.mark.parametrize("name", list(BUNDLED))
def test_bundled_robots_every_link(name):
    robot = kinetree.load(bundled_path(name))
    _check(robot, _random_q(robot, 11, 150))
    _check(robot, robot.neutral_configuration())
    assert _uses_generated(robot, None) and _uses_generated(robot, robot.link_names[-1])


@pytest.mark.parametrize("cid", CORPUS_SAMPLE)
def test_corpus_sample(cid):
    path = next(p for p in CORPUS if corpus_id(p) == cid)
    robot = kinetree.load(path, strict=False)
    q = _random_q(robot, zlib.crc32(cid.encode()), 3 * 8000 + 77)  # parallel + ragged tail
    leaves = [link for link in robot.link_names if not robot.children(link)]
    _check(robot, q, links=leaves[:3] + [robot.root_link])
    _check(robot, q[:5].reshape(5, 1, -1), links=leaves[:1])
    small = len(robot.joints) <= _engine.GENERATED_MAX_STEPS  # Talos' 59 joints: the generic kernels
    assert _uses_generated(robot, None) == small and _uses_generated(robot, leaves[0])


def _robot_general_axes_and_mimic() -> Robot:
    joints = [
        Joint("r_gen", JointType.REVOLUTE, "base", "l1", T((0.1, 0.2, 0.3), (1.0, -0.5, 2.0)), axis=(1.0, 2.0, -0.5)),
        Joint("p_gen", JointType.PRISMATIC, "l1", "l2", T((0, 0, 0.3), (0, np.pi / 2, 0)), axis=(0.0, 1.0, 1.0)),
        Joint("r_neg", JointType.CONTINUOUS, "l2", "l3", T((0.2, 0, 0), (np.pi / 2, 0, -np.pi / 2)), axis=(0, -1, 0)),
        Joint("p_x", JointType.PRISMATIC, "l3", "l4", axis=(-1, 0, 0)),
        Joint("fix", JointType.FIXED, "l4", "l5", T((0.1, 0.1, 0.1), (0.1, 0.2, 0.3))),
        Joint("mim", JointType.REVOLUTE, "l5", "l6", T((0, 0, 0.1), (0, 0, np.pi)), axis=(1, 0, 0),
              mimic=Mimic("r_neg", -1.5, 0.25)),
        Joint("mim2", JointType.PRISMATIC, "l3", "l7", axis=(0, 0, 1), mimic=Mimic("p_x", 2.0, -0.1)),
        Joint("mim3", JointType.REVOLUTE, "l7", "l8", axis=(0.3, -0.2, 0.9), mimic=Mimic("r_gen", 0.5, -1.0)),
    ]
    links = ["base", "l1", "l2", "l3", "l4", "l5", "l6", "l7", "l8"]
    return Robot.from_joints("general_mimic", links, joints)


def test_general_axes_and_mimic():
    robot = _robot_general_axes_and_mimic()
    _check(robot, _random_q(robot, 3, 300))
    assert _uses_generated(robot, None) and _uses_generated(robot, "l6")


def test_planar_and_floating_use_the_generic_kernels():
    from tests.engine.test_compiled import _robot_all_types

    robot = _robot_all_types()
    q = _random_q(robot, 3, 50)
    _check(robot, q, links=["l6", "l7"])
    assert not _uses_generated(robot, None) and not _uses_generated(robot, "l6")


def test_huge_angles_and_non_finite():
    robot = kinetree.load(bundled_path("lecture_chain"))
    q = _random_q(robot, 9, 5000)
    q[4321, 0] = 3.3e6
    q[17, -1] = -1e5 - 0.5
    _check(robot, q, links=[robot.link_names[-1]])
    for bad_value in (np.nan, np.inf):
        bad = q.copy()
        bad[3000, 0] = bad_value
        with pytest.raises(ConfigurationError, match="non-finite"):
            kinetree.compile(robot, generated=True).fk(bad)
        with pytest.raises(ConfigurationError, match="non-finite"):
            kinetree.compile(robot, robot.link_names[-1], generated=True).fk(bad[2990:3010])


def test_out_parameter():
    robot = kinetree.load(bundled_path("scara"))
    q = _random_q(robot, 5, 3000)
    out = np.full((3000, len(robot.link_names), 4, 4), np.nan)
    assert kinetree.compile(robot, generated=True).fk(q, out=out) is out
    assert np.max(np.abs(out - robot.fk(q, method="reference"))) <= TOL


def test_disk_cache_fresh_process(tmp_path):
    code = ("import numpy as np, kinetree\n"
            "from kinetree.robots import bundled_path\n"
            "from kinetree.engine import _codegen\n"
            "r = kinetree.load(bundled_path('planar_3r'))\n"
            "q = np.random.default_rng(0).uniform(-3, 3, (5000, 3))\n"
            "a = r.fk(q, 'link3')\n"
            "engine = kinetree.compile(r, 'link3', generated=True)\n"
            "print(len(_codegen._MODULES))\n"
            "engine.warm_up()\n"
            "print(len(_codegen._MODULES), engine.uses_generated)\n"
            "print(float(np.abs(engine.fk(q) - a).max()) <= 1e-12)\n")
    env = dict(os.environ, KINETREE_CACHE_DIR=str(tmp_path / "kernels"))
    runs = [subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env)
            for _ in range(2)]
    # FK's and the Jacobian's, built by warm_up, not by compile
    assert runs[0].stdout.split() == ["0", "2", "True", "True"]
    assert runs[1].stdout.split() == ["0", "2", "True", "True"]
    assert list((tmp_path / "kernels").glob("k_*.py"))
    numba_cache = Path(os.environ.get("NUMBA_CACHE_DIR") or tmp_path / "kernels" / "__pycache__")
    assert list(numba_cache.rglob("k_*.nbi"))  # numba's index: the next process loads the compiled code
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    env["KINETREE_CACHE_DIR"] = str(ro / "sub")  # no disk cache: warm_up builds in memory
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env)
    assert out.stdout.split() == ["0", "2", "True", "True"]
