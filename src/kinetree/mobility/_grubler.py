"""Grübler's formula n = m(L − 1 − N) + Σ f_i (= m(L − 1) − Σ c_i), with its whole computation kept.

L counts every link including the ground (each ground link), N every joint including fixed ones; f_i and
c_i = m − f_i come from the lecture's table of pairs (:func:`kinetree.joints.pair_freedom`).
"""

from __future__ import annotations

from typing import Any, NamedTuple

from kinetree.joints import pair_freedom

from ._mechanism import Mechanism

__all__ = ["Grubler", "JointCount", "grubler"]


class JointCount(NamedTuple):
    """One joint's entry in Grübler's sum: ``f`` freedoms and ``c = m − f`` constraints."""

    name: str
    type: str
    f: int
    c: int


class Grubler(NamedTuple):
    """Grübler's count ``n = m(L − 1 − N) + Σ f_i`` with its parts; ``str()`` prints the lecture's line.

    ``m`` 3 (planar) or 6 (spatial), ``links`` = L (ground included), ``joints`` = N, ``sum_f`` = Σ f_i,
    ``per_joint`` the (name, type, f, c) of every joint in file order. Valid for generic geometry only.
    """

    m: int
    links: int
    joints: int
    sum_f: int
    n: int
    per_joint: tuple[JointCount, ...]

    def formula(self, ascii: bool = False) -> str:
        """The computation as the lecture writes it: ``3(5 − 1 − 6) + 6 = 0``.

        Σf is one number when every joint has f = 1 or there is one joint, else its terms:
        ``3(6 − 1 − 5) + (1 + 1 + 1 + 1 + 0) = 4``.
        ``ascii=True`` writes '-' for the minus sign.
        """
        minus = "-" if ascii else "−"
        fs = [j.f for j in self.per_joint]
        total = str(self.sum_f) if all(f == 1 for f in fs) or len(fs) == 1 else "(" + " + ".join(map(str, fs)) + ")"
        n = f"{minus}{-self.n}" if self.n < 0 else str(self.n)
        return f"{self.m}({self.links} {minus} 1 {minus} {self.joints}) + {total} = {n}"

    def __str__(self) -> str:
        return self.formula()

    def to_dict(self) -> dict[str, Any]:
        """JSON-able: m, links, joints, sum_f, grubler (= n), per_joint, grubler_breakdown."""
        return {"m": self.m, "links": self.links, "joints": self.joints, "sum_f": self.sum_f, "grubler": self.n,
                "per_joint": [j._asdict() for j in self.per_joint], "grubler_breakdown": self.formula()}


def grubler(mechanism: Mechanism) -> Grubler:
    """Grübler's mobility count of ``mechanism``: ``n = m(L − 1 − N) + Σ f_i``, with the breakdown."""
    m, space = mechanism.m, mechanism.space
    per_joint = []
    for joint in mechanism.joints:
        pair = pair_freedom(joint.type, space)
        per_joint.append(JointCount(joint.name, joint.type.value, pair.dof, pair.constraints))
    links, joints = len(mechanism.links), len(mechanism.joints)
    sum_f = sum(j.f for j in per_joint)
    return Grubler(m, links, joints, sum_f, m * (links - 1 - joints) + sum_f, tuple(per_joint))
