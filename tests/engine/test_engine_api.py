"""The engine as an object: targets (one link, a list, every link), immutability, pickling, threads,
errors that name the valid choices; and the named robot constructors."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import kinetree
from kinetree import ConfigurationError, NameNotFoundError
from kinetree.engine import FKMethod, KinematicArrays
from kinetree.model import Robot
from kinetree.model._robot import assemble
from kinetree.robots import bundled_path
from tests.engine._robots import TOL, random_q, robot_all_types


def test_a_list_of_links_in_the_given_order():
    robot = robot_all_types()
    q = random_q(robot, 21, 3000)  # threaded batch
    links = ["l6", robot.root_link, "cart", "l7"]
    ref = robot.fk(q, method="reference")[:, [robot.link_index(x) for x in links]]
    engine = kinetree.compile(robot, links=links)
    assert np.max(np.abs(engine.fk(q) - ref)) <= TOL
    assert np.max(np.abs(engine.fk(q[7]) - ref[7])) <= TOL  # one configuration of a list: (k, 4, 4)
    with pytest.raises(ConfigurationError, match="'l6' more than once"):
        kinetree.compile(robot, links=["l6", "cart", "l6"])
    out = np.full((3000, len(links), 4, 4), np.nan)
    assert engine.fk(q, out) is out and np.max(np.abs(out - ref)) <= TOL
    only_root = kinetree.compile(robot, links=[robot.root_link]).fk(q[:3])
    assert np.array_equal(only_root, np.broadcast_to(np.eye(4), (3, 1, 4, 4)))


def test_engine_is_immutable_and_pickles():
    robot = kinetree.load(bundled_path("lecture_chain"))
    engine = kinetree.compile(robot, "flange", threads=1)
    with pytest.raises(AttributeError):  # a frozen dataclass
        engine.threads = 4
    q = random_q(robot, 22, 50)
    copy = pickle.loads(pickle.dumps(engine))
    assert (copy.link, copy.threads) == ("flange", 1)
    assert np.array_equal(copy.fk(q), engine.fk(q)) and np.array_equal(copy.fk(q[0]), engine.fk(q[0]))
    assert not copy.arrays.T_parent_joint.flags.writeable  # the array form stays read-only
    assert "flange" in repr(engine)


def test_threads_do_not_change_bits(monkeypatch):
    from kinetree.engine import _compiled, _compiled_batch

    monkeypatch.setattr(_compiled, "idle_cores", lambda cores: cores)  # as on an idle machine
    claims = []
    run_claimed = _compiled_batch.run_claimed
    monkeypatch.setattr(_compiled_batch, "run_claimed", lambda claim, n, threads: claims.append(threads) or run_claimed(
        lambda state: claims.append(0) or claim(state), n, threads))
    robot = kinetree.load(bundled_path("scara"))
    q = random_q(robot, 23, 20_000)
    q[123, 0] = 3e5  # one chunk with an angle beyond the polynomial's range (libm for that row)
    engines = [kinetree.compile(robot, threads=t) for t in (1, 2, 3, 8)]
    results = [e.fk(q) for e in engines]
    assert all(np.array_equal(r, results[0]) for r in results[1:])
    assert {2, 3, 8} <= set(claims) and claims.count(0) >= 2 + 3 + 8  # every thread of each engine claimed
    assert np.max(np.abs(results[0] - robot.fk(q, method="reference"))) <= TOL


def test_errors_name_the_choices():
    robot = kinetree.load(bundled_path("scara"))
    with pytest.raises(NameNotFoundError, match="tool"):
        kinetree.compile(robot, "no_such_link")
    with pytest.raises(ConfigurationError, match="not both"):
        kinetree.compile(robot, "tool", links=["tool"])
    with pytest.raises(ConfigurationError, match="sequence of link names"):
        kinetree.compile(robot, links="tool")
    for bad in (0, -1, 1.5, True):
        with pytest.raises(ConfigurationError, match="threads must be"):
            kinetree.compile(robot, threads=bad)
    with pytest.raises(ConfigurationError, match="'auto', 'reference', 'fast'"):
        robot.fk(robot.neutral_configuration(), method="turbo")
    engine = kinetree.compile(robot, "tool")
    with pytest.raises(ConfigurationError, match="nq = 4"):
        engine.fk(np.zeros(3))
    with pytest.raises(ConfigurationError, match="out must be"):
        engine.fk(np.zeros(4), np.empty((4, 4), dtype=np.float32))
    with pytest.raises(ConfigurationError, match="out must be"):
        engine.fk(np.zeros(4), np.empty((4, 4))[::-1])


def test_method_enum_and_names_are_the_same():
    robot = kinetree.load(bundled_path("planar_3r"))
    q = random_q(robot, 24, 10)
    for member in FKMethod:
        assert np.array_equal(robot.fk(q, method=member), robot.fk(q, method=member.value))


def test_array_form():
    robot = robot_all_types()
    a = robot.arrays
    assert isinstance(a, KinematicArrays) and robot.arrays is a  # built once
    n = len(robot.joints)
    assert a.parent_indices.shape == (n,) and a.T_parent_joint.shape == (n, 4, 4) and a.axis.shape == (n, 3)
    assert tuple(a.parent_indices) == robot.parent_indices and (a.nq, a.nv) == (robot.nq, robot.dof)
    assert np.allclose(np.linalg.norm(a.axis[a.kind != 0], axis=1), 1.0)
    mim = robot.all_joint_names.index("mim")
    assert (a.multiplier[mim], a.offset[mim]) == (-1.5, 0.25)
    assert a.q_start[mim] == robot.q_slice("r_neg").start and a.v_start[mim] == a.v_start[robot.all_joint_names.index("r_neg")]
    with pytest.raises(ValueError):
        a.axis[0, 0] = 2.0


def test_named_constructors():
    path = bundled_path("scara")
    urdf = kinetree.io.read_urdf(path)
    from_path, from_text, from_data = kinetree.load(path), Robot.from_urdf(path.read_text()), Robot.from_urdf(urdf)
    q = random_q(from_path, 25, 4)
    for other in (from_text, from_data):
        assert other.link_names == from_path.link_names and np.array_equal(other.fk(q), from_path.fk(q))
    expr = Robot.from_expression("Tz(l0) Rz(q1) Ty(l1)", {"l0": 0.4, "l1": 0.35})
    assert expr.nq == 1 and np.allclose(expr.fk([0.0])[-1][:3, 3], [0, 0.35, 0.4])
    planar = Robot.from_planar("RR", [1.0, 0.5])
    assert np.allclose(planar.fk([0.0, 0.0])[-1][:3, 3], [1.5, 0, 0])
    from kinetree.io import DHRow

    dh = Robot.from_dh([DHRow("R", a=1.0, alpha=0.0, d=0.0, theta=0.0)], convention="standard")
    assert np.allclose(dh.fk([0.0])[-1][:3, 3], [1.0, 0, 0])
    with pytest.raises(ConfigurationError, match="convention"):
        Robot.from_dh([DHRow("R", a=1.0, alpha=0.0, d=0.0, theta=0.0)])


def test_single_configuration_edge_cases():
    root_only = assemble("root_only", ["base"], [])
    assert np.array_equal(root_only.fk(np.zeros(0)), np.eye(4)[None])
    assert np.array_equal(kinetree.compile(root_only).fk(np.zeros((3, 0))), np.broadcast_to(np.eye(4), (3, 1, 4, 4)))
    robot = kinetree.load(bundled_path("scara"))
    engine = kinetree.compile(robot)
    q = random_q(robot, 26, 1)[0]
    frozen = np.empty((len(robot.link_names), 4, 4))
    frozen.setflags(write=False)
    with pytest.raises(ConfigurationError, match="read-only"):
        engine.fk(q, frozen)
    with pytest.raises(ConfigurationError, match="non-contiguous"):
        engine.fk(q, np.empty((len(robot.link_names), 4, 8))[:, :, ::2])
    masked = np.ma.masked_array(q, mask=[False] * robot.nq)
    assert np.max(np.abs(engine.fk(masked) - robot.fk(q, method="reference"))) <= TOL


def test_threads_after_fork_and_engines_through_pickle(monkeypatch):
    import multiprocessing

    from kinetree.engine import _compiled

    monkeypatch.setattr(_compiled, "idle_cores", lambda cores: cores)
    robot = kinetree.load(bundled_path("scara"))
    engine = kinetree.compile(robot, threads=2)
    q = random_q(robot, 27, 30_000)
    expected = engine.fk(q)  # the parent's thread pool now exists
    ctx = multiprocessing.get_context("fork")
    with ctx.Pool(1) as pool:  # a forked child has no pool threads: it makes its own
        got = pool.apply(_fk_in_child, (engine, q))
    assert np.array_equal(got, expected)


def _fk_in_child(engine, q):
    return engine.fk(q)
