"""API misuse gets kinetree's own errors naming the bad value (issue: "Reliability", item 5): link lists,
batch shapes, non-numeric joint values, complex / date / masked q; random_configuration takes an int seed."""

from __future__ import annotations

import numpy as np
import pytest

import kinetree
from kinetree import ConfigurationError, KinetreeError


@pytest.fixture
def robot():
    return kinetree.load("planar_3r")


@pytest.mark.parametrize("method", ["auto", "reference"])
def test_a_link_that_is_not_a_name(robot, method):
    with pytest.raises(KinetreeError, match=r"\['a'\]"):
        robot.fk(np.zeros(3), link=["a"], method=method)


@pytest.mark.parametrize("shape", [(-1,), None, (1.5,), "ab", (True,)])
def test_bad_batch_shapes(robot, shape):
    with pytest.raises(ConfigurationError, match="batch_shape"):
        robot.random_configuration(np.random.default_rng(0), shape)


def test_random_configuration_takes_an_int_seed_and_an_int_shape(robot):
    a = robot.random_configuration(7, (4,))
    assert np.array_equal(a, robot.random_configuration(np.random.default_rng(7), (4,)))
    assert robot.random_configuration(7, 4).shape == (4, 3)
    with pytest.raises(ConfigurationError, match="seed"):
        robot.random_configuration(-1)
    with pytest.raises(ConfigurationError, match="seed"):
        robot.random_configuration("7")


def test_configuration_values_must_be_numbers(robot):
    with pytest.raises(ConfigurationError, match="'theta1'.*'x' is not a number"):
        robot.configuration({"theta1": "x"})
    with pytest.raises(ConfigurationError, match="not finite"):
        robot.configuration({"theta1": float("nan")})
    with pytest.raises(ConfigurationError, match="mapping"):
        robot.configuration([("theta1", 0.1)])


@pytest.mark.parametrize("method", ["auto", "reference"])
def test_complex_dates_and_masked_q(robot, method):
    with pytest.raises(ConfigurationError, match="imaginary"):
        robot.fk(np.array([1 + 1j, 0, 0]), method=method)
    np.testing.assert_allclose(robot.fk(np.array([0.3 + 0j, 0, 0]), method=method),
                               robot.fk(np.array([0.3, 0, 0]), method=method))
    with pytest.raises(ConfigurationError, match="datetime64"):
        robot.fk(np.array(["2020-01-01"] * 3, dtype="datetime64[D]"), method=method)
    with pytest.raises(ConfigurationError, match="timedelta64"):
        robot.fk(np.array([1, 2, 3], dtype="timedelta64[s]"), method=method)
    with pytest.raises(ConfigurationError, match="masked"):
        robot.fk(np.ma.masked_array([0.0, 0, 0], mask=[1, 0, 0]), method=method)
    unmasked = np.ma.masked_array([0.3, 0, 0], mask=[0, 0, 0])
    np.testing.assert_allclose(robot.fk(unmasked, method=method), robot.fk(np.array([0.3, 0, 0]), method=method))
    with pytest.raises(ConfigurationError, match="imaginary"):
        robot.jacobian([1j, 0, 0], "gripper", method=method)
