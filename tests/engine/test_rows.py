"""A configuration of a batch gets the pose it would get alone: rows a kernel cannot take (angles beyond
the polynomial range, extreme quaternions) go elsewhere by row; q overlapping out; arrays whose float64
dtype is another object; numba is not needed (nor imported)."""

from __future__ import annotations

import os
import pickle
import subprocess
import sys

import numpy as np

import kinetree
from kinetree.robots import bundled_path
from tests.engine._robots import TOL, random_q, robot_all_types


def _alone(engine, q):
    return np.stack([engine.fk(q[i:i + 1])[0] for i in range(len(q))])


def test_a_huge_angle_changes_only_its_own_row():
    robot = kinetree.load(bundled_path("lecture_chain"))
    engine = kinetree.compile(robot)
    q = random_q(robot, 31, 300)
    clean = engine.fk(q)
    q[150, 0] = 3.3e6  # one row beyond the polynomial's range
    mixed = engine.fk(q)
    rows = np.arange(300) != 150
    assert np.array_equal(mixed[rows], clean[rows])
    assert np.array_equal(mixed[150], engine.fk(q[150:151])[0])
    assert np.max(np.abs(mixed - robot.fk(q, method="reference"))) <= TOL


def test_an_extreme_quaternion_changes_only_its_own_row():
    robot = robot_all_types()
    engine = kinetree.compile(robot)
    q = random_q(robot, 32, 300)
    clean = engine.fk(q)
    q[7, 3:7] *= 1e-160  # |quat|² below 1e-290: the reference for that row
    mixed = engine.fk(q)
    rows = np.arange(300) != 7
    assert np.array_equal(mixed[rows], clean[rows])
    assert np.max(np.abs(mixed[7] - robot.fk(q[7], method="reference"))) <= TOL
    assert np.array_equal(mixed[:20], _alone(engine, q[:20]))


def test_batch_reading_q_from_its_own_out():
    robot = kinetree.load(bundled_path("scara"))
    q = random_q(robot, 33, 50)
    out = np.zeros((50, len(robot.link_names), 4, 4))
    shared = out.reshape(50, -1)[:, :robot.nq]  # each q row is a view into out
    shared[:] = q
    assert np.max(np.abs(kinetree.compile(robot).fk(shared, out) - robot.fk(q, method="reference"))) <= TOL


def test_float64_in_another_dtype_object():
    robot = kinetree.load(bundled_path("scara"))
    engine = kinetree.compile(robot)
    q = random_q(robot, 34, 3)
    out = pickle.loads(pickle.dumps(np.empty((len(robot.link_names), 4, 4))))  # an equal, other dtype object
    q1 = pickle.loads(pickle.dumps(q[0]))
    ref = robot.fk(q[0], method="reference")
    for T in (engine.fk(q1, out), robot.fk(q1, out=out), engine.fk(q1)):
        assert np.max(np.abs(T - ref)) <= TOL
    assert engine.fk(q1, out) is out


def test_warm_up_is_kept_and_does_nothing():
    engine = kinetree.compile(kinetree.load(bundled_path("scara")), "tool")
    assert engine.warm_up() is engine


def test_pickled_engine_keeps_threads_as_asked():
    engine = kinetree.compile(kinetree.load(bundled_path("scara")))
    assert engine.threads is None and pickle.loads(pickle.dumps(engine)).threads is None


def test_numba_is_neither_needed_nor_imported(tmp_path):
    fake = tmp_path / "numba"
    fake.mkdir()
    (fake / "__init__.py").write_text("raise ImportError('Numba needs NumPy 9.9 or less')\n")
    code = ("import sys, warnings, numpy as np, kinetree, kinetree.ik\n"
            "warnings.simplefilter('error')\n"
            "r = kinetree.load('scara')\n"
            "q = r.random_configuration(np.random.default_rng(0), (5000,))\n"
            "T = r.fk(q, 'tool')\n"
            "print(np.max(np.abs(T - r.fk(q, 'tool', method='reference'))) <= 1e-12)\n"
            "print(kinetree.compile(r, 'tool').jacobian(q).shape == (5000, 6, r.dof))\n"
            "print(bool(kinetree.ik.solve(r, T[:20], 'tool').converged.all()))\n"
            "print('numba' not in sys.modules)\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(tmp_path)] + sys.path))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["True", "True", "True", "True"]
