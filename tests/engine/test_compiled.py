"""The native FK path against the exact reference: bundled robots, the example-robot-data corpus (every
link of every robot), every joint type (planar, floating, general axes, mimic), large angles, ``out=``,
errors; the native sincos polynomial."""

from __future__ import annotations

import zlib

import numpy as np
import pytest

import kinetree
from kinetree import ConfigurationError
from kinetree.model import Robot
from kinetree.robots import BUNDLED, bundled_path
from tests.conftest import CORPUS, corpus_id
from tests.engine._robots import SKIP, TOL, random_q, robot_all_types, robot_general_axes_and_mimic


def _check(robot: Robot, q: np.ndarray, links=None) -> None:
    ref = robot.fk(q, method="reference")
    fast = robot.fk(q, method="fast")
    assert fast.shape == ref.shape
    assert np.max(np.abs(fast - ref), initial=0.0) <= TOL
    for link in links if links is not None else robot.link_names:
        i = robot.link_index(link)
        one = robot.fk(q, link, method="fast")
        assert np.max(np.abs(one - ref[..., i, :, :]), initial=0.0) <= TOL, link


@pytest.mark.parametrize("name", list(BUNDLED))
def test_bundled_robots(name):
    robot = kinetree.load(bundled_path(name))
    _check(robot, random_q(robot, 1, 40))
    _check(robot, robot.neutral_configuration())


def _corpus():
    return [p for p in CORPUS if corpus_id(p) not in SKIP]


@pytest.mark.parametrize("path", _corpus(), ids=corpus_id)
def test_corpus(path):
    robot = kinetree.load(path, strict=False)
    q = random_q(robot, zlib.crc32(corpus_id(path).encode()), 24)
    leaves = [link for link in robot.link_names if not robot.children(link)]
    _check(robot, q, links=leaves[:6] + [robot.root_link])


def test_parallel_kernel_and_batch_shapes():
    robot = kinetree.load(next(p for p in CORPUS if corpus_id(p) == "panda_description/urdf/panda.urdf"))
    q = random_q(robot, 7, 3 * (8000 + 41)).reshape(3, -1, robot.nq)  # parallel, ragged tail
    _check(robot, q, links=["panda_hand", "panda_link4"])
    assert robot.fk(q[:, :0], method="fast").shape == (3, 0, len(robot.link_names), 4, 4)


def test_huge_angles_use_libm():
    robot = kinetree.load(bundled_path("planar_3r"))
    q = np.array([[1e6, -3e7, 2.5e5], [1e5 + 0.1, 12345.6, -99999.9]])
    _check(robot, q)


def test_sincos_polynomial_accuracy():
    from kinetree import _native

    x = np.concatenate([np.random.default_rng(0).uniform(-1e5, 1e5, 200_000),
                        np.arange(-400, 400) * (np.pi / 2), [0.0, -0.0, 1e-300, 5e-324, 1e5, 1e5 + 1, -3e8]])
    s, c = np.empty_like(x), np.empty_like(x)
    _native.sincos(x, s, c)
    assert np.max(np.abs(s - np.sin(x))) <= 3.3e-16
    assert np.max(np.abs(c - np.cos(x))) <= 3.3e-16


def test_every_joint_type_and_mimic():
    robot = robot_all_types()
    q = random_q(robot, 3, 50)
    q[:, 3:7] *= np.random.default_rng(4).uniform(0.1, 3.0, (50, 1))  # quaternion normalised on use
    _check(robot, q)


def test_out_parameter():
    robot = kinetree.load(bundled_path("lecture_chain"))
    q = random_q(robot, 5, 10)
    for method in ("fast", "reference", "auto"):
        out = np.full((10, len(robot.link_names), 4, 4), np.nan)
        assert robot.fk(q, out=out, method=method) is out
        assert np.max(np.abs(out - robot.fk(q, method="reference"))) <= TOL
        out1 = np.empty((10, 4, 4))
        assert robot.fk(q, "link3", out=out1, method=method) is out1
    with pytest.raises(ConfigurationError, match="out must be"):
        robot.fk(q, out=np.empty((10, 4, 4)), method="fast")
    with pytest.raises(ConfigurationError, match="out must be"):
        robot.fk(q, out=np.empty((10, 4, 4)), method="reference")
    with pytest.raises(ConfigurationError, match="method must be"):
        robot.fk(q, method="turbo")


def test_invalid_configurations_raise_as_reference():
    robot = robot_all_types()
    q = random_q(robot, 6, 4)
    for bad_value in (np.nan, np.inf):
        bad = q.copy()
        bad[2, -1] = bad_value
        with pytest.raises(ConfigurationError, match="non-finite"):
            robot.fk(bad, method="fast")
    zero = q.copy()
    zero[1, 3:7] = 0.0
    with pytest.raises(ConfigurationError, match="floating joint 'float'"):
        robot.fk(zero, method="fast")
    with pytest.raises(ConfigurationError, match="nq = "):
        robot.fk(q[:, :-1], method="fast")
    assert np.allclose(robot.fk(q.tolist(), method="fast"), robot.fk(q, method="reference"), atol=TOL)


def test_a_robot_is_freed_with_its_compiled_plan():
    import gc
    import weakref

    robot = kinetree.load(bundled_path("scara"))
    robot.fk(random_q(robot, 9, 100), method="fast")
    robot.fk(random_q(robot, 9, 100), "tool", method="fast")
    robot.fk(robot.neutral_configuration(), method="fast")
    alive = weakref.ref(robot)
    del robot
    gc.collect()
    assert alive() is None  # the plan cache is weak-keyed: nothing in it may hold the robot


def test_a_robot_stays_a_plain_value():
    import pickle

    robot = kinetree.load(bundled_path("scara"))
    q = random_q(robot, 15, 1)[0]
    before = set(robot.__dict__)
    T = robot.fk(q, method="fast")
    robot.fk(q[None].repeat(3000, 0))
    robot.fk(q, "tool")
    from functools import cached_property

    derived = {name for name, v in vars(Robot).items() if isinstance(v, cached_property)}
    assert set(robot.__dict__) - before <= derived  # memoised derivations only: no compiled state, no counters
    copy = pickle.loads(pickle.dumps(robot))
    assert np.array_equal(copy.fk(q), T)


def test_general_axes_and_mimic_every_link():
    robot = robot_general_axes_and_mimic()
    _check(robot, random_q(robot, 3, 300))
    for q in random_q(robot, 4, 5):  # one configuration: the same kernels, n = 1
        _check(robot, q)


def test_huge_angles_and_non_finite_in_big_batches():
    robot = kinetree.load(bundled_path("lecture_chain"))
    q = random_q(robot, 9, 5000)
    q[4321, 0] = 3.3e6
    q[17, -1] = -1e5 - 0.5
    _check(robot, q, links=[robot.link_names[-1]])
    for bad_value in (np.nan, np.inf):
        bad = q.copy()
        bad[3000, 0] = bad_value
        with pytest.raises(ConfigurationError, match="non-finite"):
            kinetree.compile(robot).fk(bad)
        with pytest.raises(ConfigurationError, match="non-finite"):
            kinetree.compile(robot, robot.link_names[-1]).fk(bad[2990:3010])


def test_out_parameter_big_batch_and_several_links():
    robot = kinetree.load(bundled_path("scara"))
    q = random_q(robot, 5, 3000)
    ref = robot.fk(q, method="reference")
    out = np.full((3000, len(robot.link_names), 4, 4), np.nan)
    assert kinetree.compile(robot).fk(q, out=out) is out
    assert np.max(np.abs(out - ref)) <= TOL
    links = [robot.link_names[-1], robot.root_link, robot.link_names[1]]
    engine = kinetree.compile(robot, links=links)
    got = engine.fk(q)
    want = ref[:, [robot.link_index(name) for name in links]]
    assert got.shape == (3000, 3, 4, 4) and np.max(np.abs(got - want)) <= TOL
    assert np.array_equal(engine.fk(q[7]), got[7])


def test_batches_bigger_than_the_caches_keep_every_bit():
    """All links of a batch of more than STREAM_BYTES of poses (written around the caches when out is
    16-byte aligned, plainly when it is not): the reference's values, and each row's bits alone."""
    robot = kinetree.load(bundled_path("scara"))
    n_links = len(robot.link_names)
    B = 8 * 2**20 // (n_links * 128) + 37  # more than 8 MiB of poses, the last block partial
    q = random_q(robot, 11, B)
    engine = kinetree.compile(robot)
    ref = robot.fk(q[::997], method="reference")
    aligned = engine.fk(q)
    assert np.max(np.abs(aligned[::997] - ref)) <= TOL
    raw = np.empty(B * n_links * 16 + 1)
    shifted = raw[1:].reshape(B, n_links, 4, 4)  # 8 bytes off the allocation's alignment
    assert shifted.ctypes.data % 16 != aligned.ctypes.data % 16
    assert engine.fk(q, out=shifted) is shifted
    assert np.array_equal(shifted, aligned)
    for b in (0, 1, B // 2, B - 1):
        assert np.array_equal(engine.fk(q[b]), aligned[b])


def test_q_inside_out_and_odd_arrays_get_numpys_rules():
    """q a view into out (read whole before a row is written, on any number of threads), an ``out`` of
    another rank or misaligned (refused, by name), a masked q (the reference's error, with or without out)."""
    robot = kinetree.load(bundled_path("scara"))
    B, nq = 40000, robot.nq
    q = random_q(robot, 12, B)
    want = kinetree.compile(robot, robot.link_names[-1], threads=1).fk(q)
    for threads in (1, 2):
        engine = kinetree.compile(robot, robot.link_names[-1], threads=threads)
        out = np.empty((B, 4, 4))
        out.reshape(-1)[:B * nq] = q.reshape(-1)
        assert engine.fk(out.reshape(-1)[:B * nq].reshape(B, nq), out=out) is out
        assert np.array_equal(out, want), threads
        J = np.empty((B, 6, robot.dof))
        J.reshape(-1)[:B * nq] = q.reshape(-1)
        engine.jacobian(J.reshape(-1)[:B * nq].reshape(B, nq), out=J)
        assert np.array_equal(J, engine.jacobian(q)), threads
    engine = kinetree.compile(robot, robot.link_names[-1])
    with pytest.raises(ConfigurationError, match=r"shape \(4, 4\), got a float64 array of shape \(1, 4, 4\)"):
        engine.fk(q[0], out=np.empty((1, 4, 4)))
    misaligned = np.frombuffer(bytearray(16 * 8 + 1), np.float64, 16, offset=1).reshape(4, 4)
    misaligned.setflags(write=True)
    with pytest.raises(ConfigurationError, match="misaligned"):
        engine.fk(q[0], out=misaligned)
    masked = np.ma.masked_array(q[0], mask=np.eye(1, nq, dtype=bool)[0])
    for out in (None, np.empty((4, 4))):
        with pytest.raises(Exception) as raised:
            robot.fk(masked, robot.link_names[-1], method="reference")
        with pytest.raises(type(raised.value)):
            engine.fk(masked, out=out)
