"""Closed-form planar IK: every branch verified by FK on random reachable targets for every structure
it covers, the branch count, unreachable targets, limits, and the numeric solver agreeing."""

from __future__ import annotations

import numpy as np
import pytest

from kinetree import ConfigurationError, ModelError
from kinetree.model import Robot
from kinetree.planar import PlanarChain

STRUCTURES = ["RR", "RP", "PR", "PP", "RRR", "PRR", "RPR", "RRP", "PPR", "PRP", "RPP"]


def _chain(structure, rng):
    lengths = [rng.uniform(0.3, 1.2) if c == "R" else rng.uniform(-1.2, 1.2) for c in structure]
    return PlanarChain.from_structure(structure, lengths, base=(0.2, -0.1, 0.4), gripper=0.15)


@pytest.mark.parametrize("structure", STRUCTURES)
def test_every_branch_reaches_the_target(structure):
    rng = np.random.default_rng(len(structure) * 7 + sum(map(ord, structure)))
    for _ in range(30):
        chain = _chain(structure, rng)
        lo, hi = np.array(chain.limits).T
        q = rng.uniform(lo, hi)
        xyphi = chain.fk(q).xyphi
        target = xyphi[:2] if chain.n == 2 else xyphi
        sols = chain.ik(target)
        assert len(sols) >= 1
        for sol in sols:
            got = chain.fk(sol).xyphi
            np.testing.assert_allclose(got[:2], xyphi[:2], atol=1e-9)
            if chain.n == 3:
                assert abs(np.angle(np.exp(1j * (got[2] - xyphi[2])))) <= 1e-9
            for c, v in zip(structure, sol):
                if c == "R":
                    assert -np.pi < v <= np.pi
        wrapped = np.where(np.array(list(structure)) == "R", np.angle(np.exp(1j * q)), q)
        assert np.abs(sols - wrapped).max(axis=1).min() <= 1e-7  # the configuration we came from is among them


def test_rrr_elbow_up_and_down_and_unreachable():
    chain = PlanarChain.from_structure("RRR", [1.0, 0.8, 0.3])
    sols = chain.ik([1.2, 0.5, 0.3])
    assert sols.shape == (2, 3) and np.sign(sols[0, 1]) != np.sign(sols[1, 1])
    assert chain.ik([5.0, 0.0, 0.0]).shape == (0, 3)
    stretched = chain.ik([2.1, 0.0, 0.0])  # the arm straight: the two branches meet
    assert stretched.shape == (1, 3)
    np.testing.assert_allclose(stretched[0], 0.0, atol=1e-6)


def test_within_limits_and_bad_input():
    chain = PlanarChain.from_structure("RR", [1.0, 1.0], limits=[(-3.0, 3.0), (0.0, 3.0)])
    both = chain.ik([1.0, 1.0])
    inside = chain.ik([1.0, 1.0], within_limits=True)
    assert len(both) == 2 and len(inside) == 1 and inside[0, 1] >= 0
    with pytest.raises(ConfigurationError, match="position"):
        chain.ik([1.0, 1.0, 0.0])
    with pytest.raises(ConfigurationError, match="finite"):
        chain.ik([np.nan, 1.0])
    with pytest.raises(ModelError, match="kinetree.ik.solve"):
        PlanarChain.from_structure("RRRR", [1, 1, 1, 1]).ik([1, 1, 0])
    with pytest.raises(ModelError, match="no isolated"):
        PlanarChain.from_structure("PPP", [0.0, 1.0, 0.5]).ik([1, 1, 0])


def test_agrees_with_the_numeric_solver():
    from kinetree import ik
    from kinetree.planar import se2_to_se3

    chain = PlanarChain.from_structure("RRR", [1.0, 0.8, 0.5])
    robot = Robot.from_planar(chain)
    rng = np.random.default_rng(3)
    for q in rng.uniform(-3, 3, (10, 3)):
        T = se2_to_se3(chain.fk(q).T_base_flange)
        r = ik.solve(robot, T, robot.link_names[-1], seeds=8)
        assert r.converged
        analytic = chain.ik(chain.fk(q).xyphi)
        assert np.abs(analytic - r.q).max(axis=1).min() <= 1e-5  # the numeric one is one of the branches
