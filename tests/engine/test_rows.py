"""A configuration of a batch gets the pose it would get alone: rows a kernel cannot take (angles beyond
the polynomial range, extreme quaternions) go elsewhere by row; q overlapping out; arrays whose float64
dtype is another object; warm_up compiles the threads' kernels too; a numba that cannot be imported."""

from __future__ import annotations

import os
import pickle
import subprocess
import sys

import numpy as np
import pytest

import kinetree
from kinetree.robots import bundled_path

from tests.engine.test_compiled import TOL, _random_q, _robot_all_types

pytest.importorskip("numba")


def _alone(engine, q):
    return np.stack([engine.fk(q[i:i + 1])[0] for i in range(len(q))])


@pytest.mark.parametrize("generated", [False, True])
def test_a_huge_angle_changes_only_its_own_row(generated):
    robot = kinetree.load(bundled_path("lecture_chain"))
    engine = kinetree.compile(robot, generated=generated)
    q = _random_q(robot, 31, 300)
    clean = engine.fk(q)
    q[150, 0] = 3.3e6  # one row beyond the polynomial's range
    mixed = engine.fk(q)
    rows = np.arange(300) != 150
    assert np.array_equal(mixed[rows], clean[rows])
    assert np.array_equal(mixed[150], engine.fk(q[150:151])[0])
    assert np.max(np.abs(mixed - robot.fk(q, method="reference"))) <= TOL


def test_an_extreme_quaternion_changes_only_its_own_row():
    robot = _robot_all_types()
    engine = kinetree.compile(robot)
    q = _random_q(robot, 32, 300)
    clean = engine.fk(q)
    q[7, 3:7] *= 1e-160  # |quat|² below 1e-290: the reference for that row
    mixed = engine.fk(q)
    rows = np.arange(300) != 7
    assert np.array_equal(mixed[rows], clean[rows])
    assert np.max(np.abs(mixed[7] - robot.fk(q[7], method="reference"))) <= TOL
    assert np.array_equal(mixed[:20], _alone(engine, q[:20]))


def test_batch_reading_q_from_its_own_out():
    robot = kinetree.load(bundled_path("scara"))
    q = _random_q(robot, 33, 50)
    out = np.zeros((50, len(robot.link_names), 4, 4))
    shared = out.reshape(50, -1)[:, :robot.nq]  # each q row is a view into out
    shared[:] = q
    assert np.max(np.abs(kinetree.compile(robot).fk(shared, out) - robot.fk(q, method="reference"))) <= TOL


def test_float64_in_another_dtype_object():
    robot = kinetree.load(bundled_path("scara"))
    engine = kinetree.compile(robot)
    q = _random_q(robot, 34, 3)
    out = pickle.loads(pickle.dumps(np.empty((len(robot.link_names), 4, 4))))  # an equal, other dtype object
    q1 = pickle.loads(pickle.dumps(q[0]))
    ref = robot.fk(q[0], method="reference")
    for T in (engine.fk(q1, out), robot.fk(q1, out=out), engine.fk(q1)):
        assert np.max(np.abs(T - ref)) <= TOL
    assert engine.fk(q1, out) is out


def test_warm_up_compiles_what_threads_run():
    from kinetree.engine import _kernels

    robot = kinetree.load(bundled_path("scara"))
    engine = kinetree.compile(robot, "tool", generated=True).warm_up()
    assert _kernels.fk_claim.signatures and _kernels.atomic_load.signatures
    assert engine._generated().claim.signatures


def test_pickled_engine_keeps_threads_as_asked():
    engine = kinetree.compile(kinetree.load(bundled_path("scara")))
    assert engine.threads is None and pickle.loads(pickle.dumps(engine)).threads is None


def test_a_numba_that_cannot_be_imported(tmp_path):
    fake = tmp_path / "numba"
    fake.mkdir()
    (fake / "__init__.py").write_text("raise ImportError('Numba needs NumPy 9.9 or less')\n")
    code = ("import warnings, numpy as np, kinetree\n"
            "r = kinetree.load('scara')\n"
            "with warnings.catch_warnings(record=True) as w:\n"
            "    warnings.simplefilter('always')\n"
            "    T = r.fk(np.zeros(r.nq))\n"
            "print(np.array_equal(T, r.fk(np.zeros(r.nq), method='reference')), 'NumPy 9.9' in str(w[0].message))\n"
            "try:\n    kinetree.compile(r)\nexcept kinetree.MissingDependencyError as e:\n    print('NumPy 9.9' in str(e))\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(tmp_path)] + sys.path))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["True", "True", "True"]
