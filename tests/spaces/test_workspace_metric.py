"""Workspaces coloured by a Jacobian metric: each sample's metric is that of its own configuration, per-cell
maxima and the min/median/max summary merge exactly, and planar or short chains give the zeros they should."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import kinetree
from kinetree._errors import ConfigurationError
from kinetree.model import Robot
from kinetree.spaces import (
    ConfigurationSampler,
    MetricSummary,
    OrientationConstraint,
    WorkspaceMetric,
    WorkspaceWarning,
    motion_plane,
    sample_metric,
    sample_task_space,
    task_space,
    workspace,
)
from kinetree.spaces._occupancy import CellCounts, ValueStats, cell_codes


def two_r():
    return Robot.from_planar("RR", [1.0, 0.5])


def _independent(robot, q, link, metric: WorkspaceMetric) -> np.ndarray:
    """The metric from robot.jacobian and robot.jacobian_metrics, not through kinetree.spaces."""
    m = robot.jacobian_metrics(q, link)
    if metric is WorkspaceMetric.PLANAR:  # √det(Jₚ Jₚᵀ) of the in-plane rows, as a 2×2 determinant
        plane = motion_plane(robot, link)
        Jp = np.stack([plane.e1, plane.e2]) @ robot.jacobian(q, link)[:, :3, :]
        return np.sqrt(np.clip(np.linalg.det(Jp @ np.swapaxes(Jp, -1, -2)), 0, None))
    return {WorkspaceMetric.MANIPULABILITY: m.manipulability,
            WorkspaceMetric.TRANSLATIONAL: m.manipulability_translation,
            WorkspaceMetric.ROTATIONAL: m.manipulability_rotation,
            WorkspaceMetric.INVERSE_CONDITION: 1.0 / m.condition}[metric]


@pytest.mark.parametrize("metric", [m for m in WorkspaceMetric if m is not WorkspaceMetric.PLANAR])
def test_each_sample_gets_the_metrics_of_its_own_configuration(metric):
    robot = kinetree.load("lecture_chain")
    q = ConfigurationSampler(robot, "uniform", 3).configurations(0, 500)
    got = task_space(robot, q, "flange", metric=metric.value).metric
    assert got.shape == (500,)
    np.testing.assert_allclose(got, _independent(robot, q, "flange", metric), rtol=1e-12, atol=0)
    if metric is WorkspaceMetric.MANIPULABILITY:  # the definition, from the Jacobian itself
        J = robot.jacobian(q, "flange")
        np.testing.assert_allclose(got, np.sqrt(np.linalg.det(J @ np.swapaxes(J, -1, -2))), rtol=1e-8)
    assert task_space(robot, q, "flange").metric is None


def test_planar_arms_have_no_6d_manipulability_but_an_in_plane_one():
    """2R: l1 l2 |sin θ2| in the plane; 3 joints cannot span six rows (0) nor leave the plane (3 rows: 0)."""
    robot = two_r()
    q = ConfigurationSampler(robot, "uniform", 1).configurations(0, 400)
    np.testing.assert_array_equal(sample_metric(robot, q, "flange", "manipulability"), 0.0)
    np.testing.assert_allclose(sample_metric(robot, q, "flange", "translational"), 0.0, atol=1e-12)
    np.testing.assert_allclose(sample_metric(robot, q, "flange", "planar"), 0.5 * np.abs(np.sin(q[:, 1])),
                               rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(sample_metric(robot, q, "flange", "planar"),
                               _independent(robot, q, "flange", WorkspaceMetric.PLANAR), rtol=1e-9, atol=1e-15)
    r3 = kinetree.load("planar_3r")
    q3 = ConfigurationSampler(r3, "uniform", 1).configurations(0, 400)
    assert np.all(sample_metric(r3, q3, "gripper", "manipulability") == 0.0)
    assert np.all(sample_metric(r3, q3, "gripper", "planar") > 0)


@pytest.mark.parametrize("name, link", [("scara", "tool"), ("urdf_exercise", "tool")])
def test_spatial_chains_of_fewer_than_six_joints_move_in_translation(name, link):
    robot = kinetree.load(name)
    q = ConfigurationSampler(robot, "uniform", 2).configurations(0, 300)
    samples = task_space(robot, q, link, metric="manipulability")
    np.testing.assert_array_equal(samples.metric, 0.0)
    translational = task_space(robot, q, link, metric=WorkspaceMetric.TRANSLATIONAL).metric
    assert np.median(translational) > 1e-3 and np.all(translational >= 0)


def test_bad_metrics_name_the_valid_ones():
    robot = kinetree.load("scara")
    with pytest.raises(ConfigurationError, match="metric must be one of 'manipulability', 'translational', "
                                                 "'rotational', 'planar', 'inverse_condition'.*got 'yoshikawa'"):
        workspace(robot, samples=10, metric="yoshikawa")
    with pytest.raises(ConfigurationError, match="'tool' of scara moves in space: choose one of 'manipulability'"):
        workspace(robot, samples=10, metric="planar")
    with pytest.raises(ConfigurationError, match="moves in space"):
        task_space(robot, robot.neutral_configuration()[None], "tool", metric="planar")


def test_the_stream_carries_the_metric_whatever_the_chunks():
    robot = kinetree.load("planar_3r")
    chunks = list(sample_task_space(robot, 2500, "gripper", seed=4, metric="planar", chunk_size=1000))
    q = ConfigurationSampler(robot, "uniform", 4).configurations(0, 2500)
    whole = task_space(robot, q, "gripper", metric="planar")
    np.testing.assert_array_equal(np.concatenate([c.metric for c in chunks]), whole.metric)


def test_cells_keep_the_largest_metric_of_their_samples_and_the_summary_is_exact():
    """Recomputed from the same seed with robot.fk and robot.jacobian_metrics, a dict per cell."""
    robot, link, n, R = kinetree.load("lecture_chain"), "flange", 30_000, 0.25
    ws = workspace(robot, link, samples=n, resolution=R, seed=7, metric="manipulability")
    q = ConfigurationSampler(robot, "uniform", 7).configurations(0, n)
    p = robot.fk(q, link)[:, :3, 3]
    values = robot.jacobian_metrics(q, link).manipulability
    best: dict[tuple[int, ...], float] = {}
    for cell, v in zip(map(tuple, np.floor(p / R).astype(int)), values):
        best[cell] = max(best.get(cell, -math.inf), float(v))
    assert {tuple(c) for c in ws.cells} == set(best)
    np.testing.assert_array_equal(ws.cell_metric_max, [best[tuple(c)] for c in ws.cells])
    m = ws.metric
    assert isinstance(m, MetricSummary) and m.metric is WorkspaceMetric.MANIPULABILITY and m.samples == n
    assert (m.min, m.max) == (values.min(), values.max())
    lower_median = np.sort(values)[(n + 1) // 2 - 1]
    assert abs(m.median - lower_median) <= 2**-17 * lower_median
    doc = ws.as_dict()
    json.dumps(doc, allow_nan=False)
    assert doc["metric"] == {"name": "manipulability", "samples": n, "min": m.min, "median": m.median, "max": m.max}
    with pytest.warns(WorkspaceWarning, match="fewer than 4"):
        assert "metric" not in workspace(robot, link, samples=1000, resolution=R).as_dict()


def test_metric_results_do_not_depend_on_the_chunk_size():
    robot = kinetree.load("planar_3r")
    a = workspace(robot, samples=50_000, resolution=0.1, seed=2, metric="planar", chunk_size=7_000)
    b = workspace(robot, samples=50_000, resolution=0.1, seed=2, metric="planar")
    assert a.as_dict() == b.as_dict() and a.metric == b.metric
    assert np.array_equal(a.cell_metric_max, b.cell_metric_max)
    assert a.cell_metric_max.shape == (len(a.cells),) and np.all(a.cell_metric_max > 0)


def test_the_dexterous_workspace_summarises_its_accepted_samples_only():
    robot = kinetree.load("planar_3r")
    with pytest.warns(WorkspaceWarning, match="accepted by the orientation constraint"):
        ws = workspace(robot, samples=20_000, resolution=0.1, metric="planar",
                       orientation=OrientationConstraint((1, 0, 0), math.radians(15), (1, 0, 0)))
    assert 0 < ws.accepted < ws.samples and ws.metric.samples == ws.accepted
    with pytest.warns(WorkspaceWarning, match="accepted none"):
        nothing = workspace(robot, samples=1000, resolution=0.1, metric="planar",
                            orientation=OrientationConstraint((0, 0, 1), 0.01, (1, 0, 0)))
    assert nothing.accepted == 0 and nothing.metric.samples == 0 and math.isnan(nothing.metric.median)
    assert nothing.as_dict()["metric"]["median"] is None and nothing.cell_metric_max.shape == (0,)


def test_value_stats_merge_exactly_and_read_the_median():
    rng = np.random.default_rng(0)
    values = np.concatenate([rng.exponential(size=9_999), np.zeros(100), [-0.0]])
    parts = [ValueStats.of_values(v) for v in np.array_split(rng.permutation(values), 7)]
    merged, backwards = ValueStats(), ValueStats()
    for s in parts:
        merged.add(s)
    for s in reversed(parts):
        backwards.add(s)
    assert merged.samples == values.size and (merged.lo, merged.hi) == (0.0, values.max())
    assert merged.median() == backwards.median()
    exact = np.sort(values)[(values.size + 1) // 2 - 1]
    assert abs(merged.median() - exact) <= 2**-17 * exact
    assert ValueStats.of_values(np.zeros(5)).median() == 0.0
    assert ValueStats.of_values(np.full(3, 0.7)).median() == 0.7  # clamped into [min, max]
    assert math.isnan(ValueStats().median())


def test_cell_maxima_merge_in_any_order():
    rng = np.random.default_rng(1)
    p = rng.uniform(-1, 1, (5000, 2))
    v = rng.uniform(size=5000)
    whole = CellCounts.of_codes(cell_codes(p, 0.2), v)
    parts = CellCounts()
    for idx in reversed(np.array_split(np.arange(5000), 9)):
        parts.add(CellCounts.of_codes(cell_codes(p[idx], 0.2), v[idx]))
    parts.merged()
    assert np.array_equal(parts.codes, whole.codes) and np.array_equal(parts.counts, whole.counts)
    assert np.array_equal(parts.maxima, whole.maxima)
    assert CellCounts.of_codes(cell_codes(p, 0.2)).maxima is None
