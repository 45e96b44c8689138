"""Planar serial manipulators in the course's convention: ``PlanarChain.from_structure("RPR", lengths)``.

Poses in SE(2) (``chain.fk(q)``), and ``Robot.from_planar(chain)``, the same chain as a spatial :class:`Robot`
(z rotations, plane z = 0). Conventions: docs/conventions.md.
"""

from kinetree.planar._chain import PlanarChain, PlanarFK, se2_to_se3

__all__ = ["PlanarChain", "PlanarFK", "se2_to_se3"]
