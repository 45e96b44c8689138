"""Inverse kinematics: ``kinetree.ik.solve(robot, target, link)`` (numeric, any robot, batched over
targets and seeds, within joint limits). Closed forms for planar chains: ``PlanarChain.ik``.
Conventions: docs/conventions.md, "Inverse kinematics"."""

from kinetree.ik._solve import IKResult, solve

__all__ = ["IKResult", "solve"]
