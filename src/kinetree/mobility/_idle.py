"""Idle (passive) freedoms: a leg that spins about the line through its two end joints, nothing else moving.

A leg is a path of non-ground links of degree 2 (an S–S coupler, an S–P–S strut) between end joints at
points a and b. Its spin is the twist ξ = (a × u, u), u = (b − a)/|b − a|. When ξ lies in the span of the
freedoms of both end joints, turning the leg about ab with every other link still satisfies every loop: a
joint velocity in the null space that moves no other link. Spatial mechanisms only (in the plane a link
cannot spin about a line in the plane).
"""

from __future__ import annotations

from typing import NamedTuple, Sequence, cast

import numpy as np

from kinetree.joints import Space

from ._graph import degree_two_chains
from ._mechanism import Mechanism
from ._screws import Normalisation

__all__ = ["IdleFreedom", "idle_freedoms", "numerical_rank"]


class IdleFreedom(NamedTuple):
    """The spin of ``links`` (a leg) about the line through its end ``joints``' points ``through = (a, b)``.

    ``direction`` is the unit u = (b − a)/|b − a|; the spin twist is ξ = (a × u, u) (metres, radians).
    """

    links: tuple[str, ...]
    joints: tuple[str, str]
    through: tuple[tuple[float, ...], tuple[float, ...]]
    direction: tuple[float, ...]


def numerical_rank(matrix: np.ndarray, tol: float) -> int:
    """Number of singular values above ``tol · σ_max`` (0 for an empty or zero matrix)."""
    if matrix.size == 0:
        return 0
    s = np.linalg.svd(matrix, compute_uv=False)
    return int(np.sum(s > tol * s[0])) if s[0] > 0.0 else 0


def idle_freedoms(mechanism: Mechanism, twists: Sequence[np.ndarray], columns: Sequence[slice],
                  norm: Normalisation, tol: float) -> tuple[list[IdleFreedom], np.ndarray]:
    """The independent leg spins, and their joint velocities as columns, shape ``(Σf, n_idle)``.

    ``twists[j]``: joint j's freedom twists ``(f_j, 6)`` in normalised units; ``columns[j]``: its columns in
    the joint velocity vector. A spin is kept when it adds to the rank of those already kept (shortest legs
    first), with the same relative tolerance as the mobility rank.
    """
    sum_f = columns[-1].stop if columns else 0
    found: list[IdleFreedom] = []
    vectors = np.zeros((sum_f, 0))
    if mechanism.space is not Space.SPATIAL:
        return found, vectors
    joints = mechanism.joints
    for links, path in degree_two_chains([j.between for j in joints], mechanism.ground):
        first, last = path[0], path[-1]
        if len(twists[first]) == 0 or len(twists[last]) == 0:
            continue  # a fixed end joint cannot let the leg spin (and may have no point)
        # the analysis runs on complete geometry only: every joint has its point
        at_first, at_last = cast("tuple[float, ...]", joints[first].at), cast("tuple[float, ...]", joints[last].at)
        a, b = norm.point(at_first), norm.point(at_last)
        if np.linalg.norm(b - a) <= tol:
            continue  # the end joints coincide: no line to spin about
        u = (b - a) / np.linalg.norm(b - a)
        xi = np.concatenate([np.cross(a, u), u])
        v = np.zeros(sum_f)
        for joint, leg_link in ((first, links[0]), (last, links[-1])):
            rates = _rates_for(twists[joint], xi if joints[joint].between[1] == leg_link else -xi, tol)
            if rates is None:
                break
            v[columns[joint]] = rates
        else:
            candidate = np.column_stack([vectors, v])
            if numerical_rank(candidate, tol) > vectors.shape[1]:
                vectors = candidate
                found.append(IdleFreedom(
                    tuple(links), (joints[first].name, joints[last].name),
                    (tuple(at_first), tuple(at_last)), tuple(float(c) for c in u)))
    return found, vectors


def _rates_for(freedoms: np.ndarray, twist: np.ndarray, tol: float) -> np.ndarray | None:
    """Rates α with ``freedomsᵀ α = twist`` when ``twist`` is in the span of the rows, else None."""
    if freedoms.shape[0] == 0 or numerical_rank(np.vstack([freedoms, twist]), tol) > numerical_rank(freedoms, tol):
        return None
    return np.linalg.lstsq(freedoms.T, twist, rcond=None)[0]
