"""Workspace measures against closed forms: the planar 2R annulus and disc, the 3R reach; the planar rule."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import kinetree
from kinetree._errors import ConfigurationError
from kinetree.model import Robot, default_end_link
from kinetree.spaces import OrientationConstraint, WorkspaceWarning, motion_plane, workspace
from kinetree.spaces._occupancy import boundary_cells, cell_codes, cell_indices
from kinetree.spaces._task import reach_bound
from kinetree.spaces._workspace import default_resolution
from tests.conftest import CORPUS


def two_r(l2: float):
    return Robot.from_planar("RR", [1.0, l2])


def panda():
    [path] = [p for p in CORPUS if str(p).endswith("panda_description/urdf/panda.urdf")]
    return kinetree.load(str(path))


def test_2r_annulus_area_is_2pi():
    """l1 = 1, l2 = 0.5, full turns: π(1.5² − 0.5²) = 2π; the bias is about half the boundary cells."""
    ws = workspace(two_r(0.5), samples=2**18, resolution=0.02, method="sobol")
    assert ws.measure == "area" and ws.dimension == 2
    assert abs(ws.value - 2 * math.pi) / (2 * math.pi) < 0.04
    assert abs(ws.value - ws.boundary_bias - 2 * math.pi) / (2 * math.pi) < 0.01
    assert ws.reach_min == pytest.approx(0.5, abs=1e-4) and ws.reach_max == pytest.approx(1.5, abs=1e-4)
    np.testing.assert_allclose(ws.bounds, [[-1.5, -1.5, 0.0], [1.5, 1.5, 0.0]], atol=1e-3)


def test_2r_area_converges_as_samples_grow_and_resolution_shrinks():
    """Well sampled, the error is the boundary bias, ∝ R; halving R (4× the samples) about halves it."""
    errors = []
    for samples, resolution in [(2**12, 0.08), (2**14, 0.04), (2**16, 0.02), (2**18, 0.01)]:
        ws = workspace(two_r(0.5), samples=samples * 4, resolution=resolution, method="sobol")
        errors.append(abs(ws.value - 2 * math.pi) / (2 * math.pi))
        assert ws.value - 2 * ws.boundary_bias < 2 * math.pi < ws.value  # interior cells ≤ truth ≤ all cells
    assert errors[-1] < 0.015
    assert all(b < a for a, b in zip(errors, errors[1:])), errors


def test_2r_equal_links_cover_the_full_disc():
    """l1 = l2 = 1: the disc of radius 2, area 4π, the base itself reachable."""
    ws = workspace(two_r(1.0), samples=2**18, resolution=0.02, method="halton")
    assert abs(ws.value - ws.boundary_bias - 4 * math.pi) / (4 * math.pi) < 0.01
    assert ws.reach_min < 0.02
    assert np.any(np.all(ws.cells == 0, axis=1)), "the cell at the base is reached"


def test_planar_3r_reach_is_the_sum_of_the_lengths():
    robot = kinetree.load("planar_3r")
    ws = workspace(robot, samples=200_000, resolution=0.05, seed=2)
    assert ws.link == "gripper"
    assert 2.3 - 5e-3 < ws.reach_max <= 2.3 + 1e-12
    assert reach_bound(robot) == pytest.approx(2.3)
    # L1 = 1 < L2 + L3 = 1.3: the whole disc of radius 2.3 is reachable
    assert abs(ws.value - ws.boundary_bias - math.pi * 2.3**2) / (math.pi * 2.3**2) < 0.03


def test_occupancy_grows_with_the_stream_prefix():
    with pytest.warns(WorkspaceWarning, match="fewer than 4"):  # small on purpose
        small = workspace(two_r(0.5), samples=10_000, resolution=0.05)
    large = workspace(two_r(0.5), samples=40_000, resolution=0.05)
    assert {tuple(c) for c in small.cells} <= {tuple(c) for c in large.cells}
    assert large.counts.sum() == 40_000


@pytest.mark.parametrize("method", ["uniform", "sobol"])
def test_result_does_not_depend_on_the_chunk_size(method):
    robot = kinetree.load("lecture_chain")
    a = workspace(robot, samples=70_000, resolution=0.2, method=method, seed=9, chunk_size=7_000)
    b = workspace(robot, samples=70_000, resolution=0.2, method=method, seed=9)
    assert a.as_dict() == b.as_dict()
    assert np.array_equal(a.cells, b.cells) and np.array_equal(a.counts, b.counts)


def test_grid_method_uses_a_whole_grid():
    with pytest.warns(WorkspaceWarning, match="fewer than 4"):
        ws = workspace(two_r(0.5), samples=10_000, method="grid", resolution=0.05)
    assert ws.samples == 100 * 100


def test_the_planar_rule():
    assert motion_plane(kinetree.load("planar_3r")) is not None
    plane = motion_plane(Robot.from_planar("RPR", [1.0, 0.3, 0.5], base=(1, 2, 0.5)))
    np.testing.assert_allclose(plane.normal, [0, 0, 1])
    assert plane.axis_names() == ("x", "y")
    # prismatic along the revolute axis (SCARA's Tz), non-parallel axes: spatial
    assert motion_plane(kinetree.load("scara")) is None
    assert motion_plane(kinetree.load("lecture_chain")) is None
    assert motion_plane(panda()) is None
    # a chain turning about x in the plane x = const: planar, normal +x, in-plane axes (y, z)
    robot = kinetree.Robot.from_expression("Tx(0.5) Rx(q1) Ty(1) Rx(q2) Ty(1)")
    plane = motion_plane(robot)
    np.testing.assert_allclose(plane.normal, [1, 0, 0])
    assert plane.offset == pytest.approx(0.5)
    assert plane.axis_names() == ("y", "z")


def test_default_link_is_the_default_end_link():
    """The rule is kinetree.model.default_end_link's (tests/model/test_end_link.py): a Panda's hand tcp."""
    assert default_end_link(kinetree.load("planar_3r")) == "gripper"
    assert default_end_link(panda()) == "panda_hand_tcp"
    assert workspace(panda(), samples=1_000, resolution=0.5).link == "panda_hand_tcp"


def test_spatial_robot_reports_a_volume():
    ws = workspace(kinetree.load("lecture_chain"), samples=50_000, resolution=0.25)
    assert ws.measure == "volume" and ws.dimension == 3 and ws.cells.shape[1] == 3
    assert ws.value == pytest.approx(len(ws.cells) * 0.25**3)
    doc = ws.as_dict()
    json.dumps(doc)
    assert {"link", "samples", "bounds", "reach", "volume", "resolution"} <= set(doc)


def test_orientation_constraint_gives_the_dexterous_workspace():
    """planar_3r with the gripper's x axis pointing along +x within 10°: reach 2.3 along +x only."""
    robot = kinetree.load("planar_3r")
    c = OrientationConstraint(direction=(1, 0, 0), tolerance=math.radians(10), tool_axis=(1, 0, 0))
    with pytest.warns(WorkspaceWarning, match="accepted by the orientation constraint"):
        ws = workspace(robot, samples=100_000, resolution=0.05, orientation=c)
    free = workspace(robot, samples=100_000, resolution=0.05)
    assert 0 < ws.accepted < ws.samples
    assert ws.value < free.value
    assert ws.bounds[1, 0] > 2.2 and ws.bounds[0, 0] > -2.0
    assert ws.as_dict()["orientation"]["tolerance_deg"] == pytest.approx(10)
    with pytest.raises(ConfigurationError):
        OrientationConstraint(direction=(0, 0, 0))


def test_cells_codes_round_trip_and_boundary_of_a_square():
    ij = np.array([[i, j] for i in range(-3, 4) for j in range(-3, 4)])  # a 7 × 7 block of pixels
    codes = np.unique(cell_codes((ij + 0.5) * 0.1, 0.1))
    np.testing.assert_array_equal(cell_indices(codes, 2), ij)
    assert boundary_cells(codes, 2) == 24
    cube = np.array([[i, j, k] for i in range(3) for j in range(3) for k in range(3)])
    assert boundary_cells(np.unique(cell_codes(cube + 0.5, 1.0)), 3) == 26
    with pytest.raises(ConfigurationError, match="too fine"):
        cell_codes(np.array([[1e6, 0.0]]), 1e-3)


def test_default_resolution_gives_about_twenty_samples_per_cell():
    robot = kinetree.load("planar_3r")
    r = default_resolution(robot, samples=10**6)
    assert 0.01 <= r <= 0.03
    assert default_resolution(robot, samples=10**4) > r


def test_bad_input_is_a_kinetree_error():
    robot = kinetree.load("planar_3r")
    with pytest.raises(kinetree.NameNotFoundError, match="links are"):
        workspace(robot, "nope")
    with pytest.raises(ConfigurationError):
        workspace(robot, samples=0)
    with pytest.raises(ConfigurationError):
        workspace(robot, samples=10, resolution=float("nan"))


def test_a_robot_without_coordinates_has_a_point_workspace():
    # nq = 0 (fixed joints only): q of shape (n, 0) cannot be reshaped with -1; the link never moves
    robot = kinetree.Robot.from_urdf('<robot name="f"><link name="base"/><link name="a"/>'
                                     '<joint name="j" type="fixed"><origin xyz="0.3 0 0"/><parent link="base"/>'
                                     '<child link="a"/></joint></robot>')
    assert robot.nq == 0
    from kinetree.spaces import task_space

    np.testing.assert_allclose(task_space(robot, np.zeros((5, 0)), "a").p_root_link, [[0.3, 0.0, 0.0]] * 5)
    ws = workspace(robot, "a", samples=50)
    assert ws.accepted == 50 and len(ws.cells) == 1
    np.testing.assert_allclose(ws.bounds, [[0.3, 0.0, 0.0], [0.3, 0.0, 0.0]])
