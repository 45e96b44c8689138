"""Inverse kinematics: ``kinetree.ik.solve(robot, target, link)`` (numeric, any robot, batched over
targets and seeds, within joint limits; ``Solver(robot, link)`` to set up once and solve many times). Closed forms
for planar chains: ``PlanarChain.ik``.
Conventions: docs/conventions.md, "Inverse kinematics"."""

from kinetree.ik._solve import IKResult, Solver, solve

__all__ = ["IKResult", "Solver", "solve"]
