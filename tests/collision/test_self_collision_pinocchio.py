"""Self-collision of every example-robot-data robot that ships an SRDF against Pinocchio + coal: the same
pairs, and the same answer at random in-limit configurations (no disagreement allowed except within
1e-4 m of contact)."""

from __future__ import annotations

import numpy as np
import pytest

from kinetree.collision import Checker, SRDFError
from tests.collision._oracle import SHARE, Oracle, _load_kinetree, srdf_pairs

PAIRS = srdf_pairs()
N = 40


@pytest.mark.parametrize(("srdf", "urdf"), [(s, u) for _, s, u in PAIRS], ids=[i for i, _, _ in PAIRS])
def test_self_collision_matches_pinocchio(srdf, urdf):
    robot = _load_kinetree(urdf)
    checker = Checker(robot, srdf=srdf, package_roots=[SHARE])
    oracle = Oracle(robot, urdf, srdf)
    assert len(checker.pairs) == len(oracle.geom.collisionPairs)
    Q = robot.random_configuration(np.random.default_rng(7), (N,))
    ours = checker.in_collision(Q)
    assert ours.shape == (N,) and ours.dtype == bool
    theirs = np.array([oracle.in_collision(q) for q in Q])
    for b in np.flatnonzero(ours != theirs):
        d, pair = checker.distance(Q[b])
        assert abs(d) < 1e-4, f"q[{b}]: kinetree {ours[b]}, Pinocchio {theirs[b]}, nearest {pair} at {d} m"
    for b in range(min(N, 4)):  # one configuration alone: the batch's answer
        assert checker.in_collision(Q[b]) == ours[b]
        assert bool(checker.colliding_pairs(Q[b])) == ours[b]


def test_the_corpus_has_srdf_robots():
    assert len(PAIRS) >= 30


def test_an_srdf_for_another_robot_names_the_link_and_line():
    from tests.collision._oracle import ROBOTS

    solo8 = _load_kinetree(ROBOTS / "solo_description/robots/solo.urdf")
    with pytest.raises(SRDFError, match=r"solo\.srdf:\d+: error: <disable_collisions> link1='FL_SHOULDER': the "
                                        r"robot has no such link"):
        Checker(solo8, srdf=ROBOTS / "solo_description/srdf/solo.srdf", package_roots=[SHARE])
