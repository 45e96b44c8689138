"""Planar chains among polygons: hand-worked cases of the lecture's 3R arm, and random chains, polygons and
configurations against an independent segment–polygon test written here (segments crossing an edge, or an
end inside the polygon by the even–odd rule)."""

from __future__ import annotations

import pickle

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kinetree import ConfigurationError
from kinetree.collision import PlanarChecker
from kinetree.planar import PlanarChain

pytest.importorskip("shapely")


def _cross(o, a, b) -> float:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _segments_meet(p, q, r, s) -> bool:
    d1, d2, d3, d4 = _cross(r, s, p), _cross(r, s, q), _cross(p, q, r), _cross(p, q, s)
    if ((d1 > 0) != (d2 > 0)) and ((d3 > 0) != (d4 > 0)) and 0 not in (d1, d2, d3, d4):
        return True

    def on(a, b, c) -> bool:
        return min(a[0], b[0]) <= c[0] <= max(a[0], b[0]) and min(a[1], b[1]) <= c[1] <= max(a[1], b[1])

    return ((d1 == 0 and on(r, s, p)) or (d2 == 0 and on(r, s, q)) or (d3 == 0 and on(p, q, r))
            or (d4 == 0 and on(p, q, s)))


def _inside(point, polygon) -> bool:
    x, y = point
    inside = False
    for k in range(len(polygon)):
        (x1, y1), (x2, y2) = polygon[k], polygon[(k + 1) % len(polygon)]
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            inside = not inside
    return inside


def _oracle(segment, polygon) -> bool:
    p, q = segment
    edges = [(polygon[k], polygon[(k + 1) % len(polygon)]) for k in range(len(polygon))]
    return any(_segments_meet(p, q, a, b) for a, b in edges) or _inside(p, polygon)


ARM = PlanarChain.from_structure("RRR", [1.0, 0.8, 0.4])


def test_hand_worked_cases():
    wall = [(1.5, -1.0), (2.0, -1.0), (2.0, 1.0), (1.5, 1.0)]
    checker = PlanarChecker(ARM, [wall])
    assert checker.in_collision([0.0, 0.0, 0.0])  # stretched along x: 0 … 2.2 crosses the wall
    assert checker.colliding_links([0.0, 0.0, 0.0]) == [(1, 0), (2, 0)]  # links 1 (1 … 1.8) and 2 (1.8 … 2.2)
    assert not checker.in_collision([np.pi / 2, 0.0, 0.0])  # straight up
    folded = [0.0, 3.0, 2.5]  # link 2 folds back across link 0
    assert checker.in_collision(folded) and (0, "link 2") in checker.colliding_links(folded)
    assert not PlanarChecker(ARM, [wall], self_collision=False).in_collision(folded)
    Q = np.array([[0.0, 0.0, 0.0], [np.pi / 2, 0.0, 0.0], folded])
    assert checker.in_collision(Q).tolist() == [True, False, True]
    assert checker.in_collision(Q.reshape(3, 1, 3)).shape == (3, 1)
    assert np.array_equal(pickle.loads(pickle.dumps(checker)).in_collision(Q), checker.in_collision(Q))
    with pytest.raises(ConfigurationError, match="obstacle 0: a polygon is"):
        PlanarChecker(ARM, [[(0, 0), (1, 1)]])
    with pytest.raises(ConfigurationError, match="not valid"):
        PlanarChecker(ARM, [[(0, 0), (1, 1), (1, 0), (0, 1)]])  # a bow tie
    with pytest.raises(ConfigurationError, match="non-finite"):
        checker.in_collision([np.nan, 0.0, 0.0])


_point = st.tuples(st.floats(-2.5, 2.5), st.floats(-2.5, 2.5))


@settings(max_examples=40, deadline=None)
@given(structure=st.sampled_from(["RR", "RRR", "PRR", "RPR", "RRRR"]), seed=st.integers(0, 2**16),
       centre=_point, radius=st.floats(0.1, 1.0), sides=st.integers(3, 7))
def test_random_chains_and_polygons_match_an_independent_test(structure, seed, centre, radius, sides):
    rng = np.random.default_rng(seed)
    chain = PlanarChain.from_structure(structure, [0.3 if c == "P" else float(rng.uniform(0.3, 1.0)) for c in structure],
                                       gripper=float(rng.choice([0.0, 0.2])))
    angles = np.sort(rng.uniform(0, 2 * np.pi, sides))
    polygon = [(centre[0] + radius * np.cos(a), centre[1] + radius * np.sin(a)) for a in angles]  # convex, valid
    checker = PlanarChecker(chain, [polygon], self_collision=False)
    lo, hi = np.array(chain.limits).T
    Q = rng.uniform(lo, hi, (30, chain.n))
    ours = checker.in_collision(Q)
    segments = checker.segments(Q)
    want = np.array([any(_oracle(s, polygon) for s in segs) for segs in segments])
    assert np.array_equal(ours, want)
