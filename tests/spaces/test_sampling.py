"""The sample stream: within limits, full turns for continuous joints, independent of the chunking."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import kinetree
from kinetree._errors import ConfigurationError
from kinetree.model import Robot
from kinetree.spaces import METHODS, ConfigurationSampler, sample_task_space, task_space
from kinetree.spaces._sampling import BLOCK, sampling_ranges, unit_to_configuration

CONTINUOUS = """<robot name="wheel">
  <link name="base"/><link name="wheel"/><link name="free"/>
  <joint name="spin" type="continuous"><parent link="base"/><child link="wheel"/><axis xyz="0 0 1"/></joint>
  <joint name="float" type="floating"><parent link="wheel"/><child link="free"/></joint>
</robot>"""


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    path = tmp_path_factory.mktemp("urdf") / "wheel.urdf"
    path.write_text(CONTINUOUS)
    return kinetree.load(str(path))


@pytest.mark.parametrize("method", ["uniform", "sobol", "halton"])
def test_samples_lie_within_the_limits(method):
    robot = kinetree.load("lecture_chain")
    q = ConfigurationSampler(robot, method, seed=3).configurations(0, 5000)
    assert q.shape == (5000, robot.nq)
    assert np.all(q >= robot.lower_limits) and np.all(q <= robot.upper_limits)
    # the samples fill the box: every coordinate comes within 1 % of both limits
    span = robot.upper_limits - robot.lower_limits
    assert np.all(q.min(axis=0) - robot.lower_limits < 0.01 * span)
    assert np.all(robot.upper_limits - q.max(axis=0) < 0.01 * span)


def test_continuous_joint_spans_a_full_turn_and_floating_rotations_are_unit(wheel):
    lo, hi = sampling_ranges(wheel)
    s = wheel.q_slice("spin")
    assert (lo[s][0], hi[s][0]) == (-math.pi, math.pi)
    q = ConfigurationSampler(wheel, "uniform", 1).configurations(0, 20000)
    spin = q[:, s][:, 0]
    assert spin.min() < -math.pi + 0.01 and spin.max() > math.pi - 0.01
    quat = q[:, wheel.q_slice("float")][:, 3:]
    np.testing.assert_allclose(np.linalg.norm(quat, axis=-1), 1.0, atol=1e-12)
    assert abs(np.mean(quat[:, 3] ** 2) - 0.25) < 0.01  # uniform on SO(3): E[w²] = 1/4


@settings(max_examples=25, deadline=None)
@given(method=st.sampled_from(METHODS), seed=st.integers(0, 2**32),
       cuts=st.lists(st.integers(0, 3 * BLOCK // 2), max_size=4))
def test_any_chunking_gives_the_same_samples(method, seed, cuts):
    robot = Robot.from_planar("RRP", [1.0, 0.5, 0.2])
    sampler = ConfigurationSampler(robot, method, seed, grid_points=70 if method == "grid" else None)
    n = min(3 * BLOCK // 2, sampler.size or 10**9)
    edges = sorted({0, n, *[min(c, n) for c in cuts]})
    whole = sampler.unit(0, n)
    parts = np.concatenate([sampler.unit(a, b) for a, b in zip(edges[:-1], edges[1:])])
    assert np.array_equal(whole, parts)


def test_seeds_select_streams():
    robot = kinetree.load("planar_3r")
    a, b = (ConfigurationSampler(robot, "uniform", s).unit(0, 100) for s in (0, 1))
    assert not np.array_equal(a, b)
    assert np.array_equal(a, ConfigurationSampler(robot, "uniform", 0).unit(0, 100))


def test_grid_is_the_cell_centres_in_c_order():
    robot = Robot.from_planar("RR", [1.0, 1.0])
    sampler = ConfigurationSampler(robot, "grid", grid_points=4)
    assert sampler.size == 16
    u = sampler.unit(0, 16)
    np.testing.assert_allclose(u[:5], [[0.125, 0.125], [0.125, 0.375], [0.125, 0.625], [0.125, 0.875],
                                       [0.375, 0.125]])
    with pytest.raises(ConfigurationError, match="has 16 samples"):
        sampler.unit(0, 17)


def test_bad_method_and_seed_name_the_choices():
    robot = kinetree.load("planar_3r")
    with pytest.raises(ConfigurationError, match="'uniform', 'sobol', 'halton', 'grid'"):
        ConfigurationSampler(robot, "random")
    with pytest.raises(ConfigurationError, match="seed"):
        ConfigurationSampler(robot, seed=-1)


def test_unit_to_configuration_maps_the_cube_onto_the_ranges():
    robot = kinetree.load("urdf_exercise")
    lo, hi = sampling_ranges(robot)
    np.testing.assert_allclose(unit_to_configuration(robot, np.zeros((1, robot.nq)))[0], lo)
    np.testing.assert_allclose(unit_to_configuration(robot, np.full((1, robot.nq), 0.5))[0], (lo + hi) / 2)


def test_task_space_stream_is_the_fk_of_the_stream():
    robot = kinetree.load("planar_3r")
    chunks = list(sample_task_space(robot, 2500, "gripper", seed=4, orientation=True, chunk_size=1000))
    assert [len(c.q) for c in chunks] == [1000, 1000, 500]
    q = ConfigurationSampler(robot, "uniform", 4).configurations(0, 2500)
    whole = task_space(robot, q, "gripper", orientation=True)
    np.testing.assert_array_equal(np.concatenate([c.p_root_link for c in chunks]), whole.p_root_link)
    np.testing.assert_array_equal(np.concatenate([c.R_root_link for c in chunks]), whole.R_root_link)
    np.testing.assert_allclose(whole.p_root_link, robot.fk(q, "gripper")[:, :3, 3])
    assert task_space(robot, q[:3], "gripper").R_root_link is None
