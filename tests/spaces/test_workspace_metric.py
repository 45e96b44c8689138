"""Workspaces coloured by a Jacobian metric: each sample's metric is that of its own configuration, per-cell
maxima and the min/median/max summary merge exactly, and planar or short chains give the zeros they should."""

from __future__ import annotations

import math

import numpy as np

from kinetree.spaces._occupancy import CellCounts, ValueStats, cell_codes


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
