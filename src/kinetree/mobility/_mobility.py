"""True (instantaneous) mobility from the loop-closure constraints, compared with Grübler's count.

Each joint not in a spanning tree from the ground closes one independent loop; around it the freedom twists
S_j (normalised units, :mod:`._screws`) sum to zero, Σ ±S_j q̇_j = 0, the sign + where the loop runs along
the joint's direction (``between[0]`` → ``between[1]``). Stacking the loops gives J, shape
``(m · n_loops, Σf)``; the allowed joint velocities are its null space and

    mobility = Σf − rank(J),   dependent constraints = m · n_loops − rank(J) = mobility − Grübler.

rank(J) counts the singular values above ``tol · σ_max``. The mobility is instantaneous: the dimension of
the joint velocities the geometry allows at the given configuration (at a singular configuration, e.g. a
flattened four-bar, it exceeds the mobility of nearby configurations).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from kinetree.joints import Space

from ._errors import MechanismError
from ._graph import joint_graph
from ._grubler import Grubler, grubler
from ._idle import IdleFreedom, idle_freedoms
from ._mechanism import Mechanism
from ._screws import freedom_labels, freedom_twists, normalisation, slide_freedoms

__all__ = ["Mobility", "mobility"]

#: A joint moves when its rows of the orthonormal velocity basis have a norm above this.
MOVING = 1e-6


@dataclass(frozen=True, eq=False)
class Mobility:
    """The mechanism's mobility, with everything needed to check it.

    ``mobility = Σf − rank`` (None without geometry); ``constraints = m · n_loops`` loop equations;
    ``dependent_constraints = constraints − rank = mobility − grubler.n``; ``idle`` the leg spins that move
    one leg only, ``effective = mobility − len(idle)``. ``singular_values``: of J (normalised units),
    descending; ``rank`` counts those above ``tolerance · σ_max``. ``velocities``: a basis of the allowed
    joint velocities (rad/s, m/s for slides), shape ``(Σf, mobility)``, rows labelled by ``freedoms``
    (orthonormal in normalised units, before slide rows are multiplied by ℓ); ``moving_joints`` the joints
    with a non-zero rate in some allowed motion. ``loops``: the joint names of each independent loop;
    ``characteristic_length``: ℓ of the normalisation (metres). All are None/empty without geometry.
    """

    space: Space
    grubler: Grubler
    mobility: int | None
    rank: int | None
    constraints: int
    dependent_constraints: int | None
    idle: tuple[IdleFreedom, ...]
    effective: int | None
    singular_values: tuple[float, ...]
    tolerance: float
    explanation: str
    loops: tuple[tuple[str, ...], ...]
    freedoms: tuple[str, ...]
    velocities: np.ndarray | None
    characteristic_length: float | None
    moving_joints: tuple[str, ...] | None

    @property
    def decision(self) -> tuple[float | None, float | None]:
        """(smallest counted, largest dropped) singular value over σ_max: how clear the rank decision was."""
        s = np.asarray(self.singular_values)
        if self.rank is None or s.size == 0 or s[0] == 0.0:
            return None, None
        kept = s[self.rank - 1] / s[0] if self.rank else None
        dropped = s[self.rank] / s[0] if self.rank < s.size else None
        return (None if kept is None else float(kept)), (None if dropped is None else float(dropped))

    def __str__(self) -> str:
        g, n_loops = self.grubler, len(self.loops)
        lines = [f"{self.space.value} mechanism: {g.links} links, {g.joints} joints, {n_loops} "
                 f"loop{'' if n_loops == 1 else 's'}", f"  Grübler: {g}"]
        if self.mobility is None:
            lines.append("  mobility: unknown (no geometry)")
        else:
            lines.append(f"  mobility: {self.mobility} (Σf {g.sum_f} − rank {self.rank}; "
                         f"{self.dependent_constraints} of {self.constraints} loop constraints dependent)")
            if self.idle:
                lines.append(f"  idle: {len(self.idle)}, effective mobility: {self.effective}")
        return "\n".join(lines + [f"  {self.explanation}"])

    def to_dict(self) -> dict[str, Any]:
        """JSON-able data: space, links, joints, grubler, mobility (null without geometry), dependent
        constraints, idle, effective_mobility, grubler_breakdown and the rank details."""
        g = self.grubler
        kept, dropped = self.decision
        return {
            "space": self.space.value, "links": g.links, "joints": g.joints, "m": g.m, "sum_f": g.sum_f,
            "grubler": g.n, "grubler_breakdown": g.formula(), "per_joint": [j._asdict() for j in g.per_joint],
            "loops": [list(loop) for loop in self.loops], "constraints": self.constraints, "rank": self.rank,
            "mobility": self.mobility, "dependent_constraints": self.dependent_constraints,
            "idle": [{"links": list(i.links), "joints": list(i.joints), "through": [list(p) for p in i.through],
                      "direction": list(i.direction)} for i in self.idle],
            "effective_mobility": self.effective, "singular_values": list(self.singular_values),
            "tolerance": self.tolerance, "smallest_counted": kept, "largest_dropped": dropped,
            "characteristic_length": self.characteristic_length,
            "moving_joints": None if self.moving_joints is None else list(self.moving_joints),
            "explanation": self.explanation,
        }


def mobility(mechanism: Mechanism, *, tol: float = 1e-9) -> Mobility:
    """The instantaneous mobility of ``mechanism`` at its given geometry, next to Grübler's count.

    ``tol``: relative rank tolerance, in (0, 1): singular values of the normalised J above ``tol · σ_max``
    count. Without complete geometry, ``mobility`` is None and only Grübler's count is given.
    """
    if not (isinstance(tol, (int, float)) and 0.0 < tol < 1.0):
        raise MechanismError(f"tol must be a number in (0, 1), got {tol!r}")
    count = grubler(mechanism)
    joints, m = mechanism.joints, mechanism.m
    graph = joint_graph(mechanism.ground[0], mechanism.links, [j.between for j in joints])
    loops = [graph.loop(c, joints[c].between) for c in graph.chords]
    loop_names = tuple(tuple(joints[j].name for j in sorted(loop)) for loop in loops)
    freedoms = tuple(label for j in joints for label in freedom_labels(j))
    base: dict[str, Any] = dict(space=mechanism.space, grubler=count, constraints=m * len(loops), tolerance=float(tol),
                loops=loop_names, freedoms=freedoms)
    missing = mechanism.missing_geometry()
    if missing:
        needs = "; ".join(f"joint {name!r} needs {', '.join(what)}" for name, what in missing.items())
        return Mobility(**base, mobility=None, rank=None, dependent_constraints=None, idle=(), effective=None,
                        singular_values=(), velocities=None, characteristic_length=None, moving_joints=None,
                        explanation=(
                            f"No geometry for the true mobility ({needs}); Grübler's count is {count.n}, "
                            "which holds for generic geometry only."))
    norm = normalisation(joints, 2 if mechanism.space is Space.PLANAR else 3)
    twists = [freedom_twists(j, mechanism.space, norm) for j in joints]
    stops = np.cumsum([0] + [len(t) for t in twists])
    columns = [slice(int(a), int(b)) for a, b in zip(stops[:-1], stops[1:])]
    J = np.zeros((m * len(loops), count.sum_f))
    for row, loop in enumerate(loops):
        for j, sign in loop.items():
            J[row * m:(row + 1) * m, columns[j]] += sign * twists[j].T
    rank, singular, basis = _rank_and_null_space(J, tol)
    idle, _ = idle_freedoms(mechanism, twists, columns, norm, tol)
    moving = tuple(j.name for j, c in zip(joints, columns) if np.linalg.norm(basis[c]) > MOVING)
    slides = np.array([length for j in joints for length in slide_freedoms(j)], dtype=bool)
    velocities = basis * np.where(slides, norm.length, 1.0)[:, None]  # normalised → SI units
    velocities.flags.writeable = False
    moves = count.sum_f - rank
    result = Mobility(**base, mobility=moves, rank=rank, dependent_constraints=m * len(loops) - rank,
                      idle=tuple(idle), effective=moves - len(idle), singular_values=singular,
                      velocities=velocities, characteristic_length=norm.length, moving_joints=moving,
                      explanation="")
    return replace(result, explanation=_explain(result))


def _rank_and_null_space(J: np.ndarray, tol: float) -> tuple[int, tuple[float, ...], np.ndarray]:
    """rank (σ > tol · σ_max), singular values (descending) and an orthonormal null-space basis ``(Σf, k)``."""
    cols = J.shape[1]
    if J.shape[0] == 0 or cols == 0:
        return 0, (), np.eye(cols)
    _, s, vt = np.linalg.svd(J)
    rank = int(np.sum(s > tol * s[0])) if s[0] > 0.0 else 0
    return rank, tuple(float(x) for x in s), vt[rank:].T


def _explain(r: Mobility) -> str:
    g, n_loops = r.grubler, len(r.loops)
    if n_loops == 0:
        text = f"No loops: an open chain (serial or tree) moves with every joint freedom, mobility = Σf = {g.sum_f}."
    elif r.dependent_constraints == 0:
        text = (f"Grübler's count is right here: the {r.constraints} loop constraints of the {n_loops} "
                f"loop{'s' * (n_loops > 1)} are independent (rank {r.rank}); mobility {r.mobility}.")
    else:
        k = r.dependent_constraints
        text = (f"Grübler says {g.n} but the mechanism has mobility {r.mobility} at this configuration "
                f"(instantaneous): {k} constraint{' is' if k == 1 else 's are'} dependent (rank {r.rank} of "
                f"{r.constraints} loop constraints): over-constrained or special geometry (e.g. parallel, "
                "equal bars).")
    if r.idle:
        spins = "; ".join(f"{', '.join(map(repr, i.links))} spinning about the line through joints "
                          f"{i.joints[0]!r} and {i.joints[1]!r}" for i in r.idle)
        k = len(r.idle)
        text += (f" {k} of these freedoms {'is' if k == 1 else 'are'} idle ({spins}): effective mobility "
                 f"{r.effective}.")
    kept, dropped = r.decision
    if kept is not None or dropped is not None:
        text += (f" Rank decision (singular values over the largest, threshold {r.tolerance:.0e}): smallest counted "
                 f"{'–' if kept is None else f'{kept:.1e}'}, largest dropped {'–' if dropped is None else f'{dropped:.1e}'}.")
    return text
