"""What float64 can represent: composed mimic relations and every link's distance from the root.

A model is *representable* when every composed mimic multiplier and offset, every value a mimic joint
takes over its leader's limits, and every link's distance from the root over the limits stay within
``REACH_LIMIT`` (1e150): then poses, Jacobians and squared distances (IK errors, metrics) are finite for every
configuration within the limits, on every path (reference and compiled alike). Anything else is a problem
the reader reports at its line. Coordinates without finite limits (continuous angles, planar and floating
joints) are the caller's: their values are not bounded here; nor are an actuated revolute joint's own
limits (any finite angle gives a finite pose), as docs/conventions.md says.

Pure Python over a few numbers per joint, linear in the number of joints (a mimic chain of n joints is
resolved once per joint, not walked n times).
"""

from __future__ import annotations

import math
from typing import Mapping, NamedTuple, Sequence

from kinetree.joints import Joint
from kinetree.model._topology import TreeProblem, TreeProblemKind

__all__ = ["REACH_LIMIT", "Span", "reach_problems", "resolve_mimics", "spans"]

#: the largest magnitude a composed multiplier or offset, a coordinate value or a distance from the root may
#: reach: squares of such values (‖p‖², ‖e‖² in IK) stay finite in float64 (max ≈ 1.8e308)
REACH_LIMIT = 1e150


class Span(NamedTuple):
    """What representability needs of one joint: ``length`` is ‖xyz‖₁ of its origin (a bound on how far it
    moves its child's frame), ``lower``/``upper`` its position limits (±inf where there are none)."""

    name: str
    parent: str
    child: str
    kind: str  # a JointType value: "revolute", "prismatic", ...
    length: float
    lower: float
    upper: float
    mimic: tuple[str, float, float] | None  # (leader, multiplier, offset)


def spans(joints: Sequence[Joint]) -> list[Span]:
    """What ``reach_problems`` needs of each joint."""
    out = []
    for j in joints:
        x, y, z = j.T_parent_joint[:3, 3].tolist()
        lower, upper = (j.limits.lower, j.limits.upper) if j.limits is not None else (-math.inf, math.inf)
        mimic = (j.mimic.joint, j.mimic.multiplier, j.mimic.offset) if j.mimic is not None else None
        out.append(Span(j.name, j.parent, j.child, j.type.value, abs(x) + abs(y) + abs(z), lower, upper, mimic))
    return out


def resolve_mimics(mimic_of: Mapping[str, tuple[str, float, float]]) -> dict[str, tuple[float, float, str]]:
    """``follower → (multiplier, offset, actuated leader)`` with every chain composed: ``q_follower =
    multiplier · q_leader + offset``. Each joint is resolved once (memoised), so chains cost linear time.
    ``mimic_of`` must be loop-free with every leader present or absent from it (an actuated joint)."""
    out: dict[str, tuple[float, float, str]] = {}
    for start in mimic_of:
        chain = []
        node = start
        while node in mimic_of and node not in out:
            chain.append(node)
            node = mimic_of[node][0]
        multiplier, offset, leader = out.get(node, (1.0, 0.0, node))
        for follower in reversed(chain):  # q_f = m·q_l + o, q_l = M·q_L + O  →  q_f = (m·M)·q_L + (m·O + o)
            _, m, o = mimic_of[follower]
            multiplier, offset = m * multiplier, m * offset + o
            out[follower] = (multiplier, offset, leader)
    return out


def _g(value: float) -> str:
    short = f"{value:.6g}"  # all digits where six would round a value beyond the limit onto it
    return short if abs(float(short)) != REACH_LIMIT or abs(value) == REACH_LIMIT else repr(value)


def _mimic_problem(span: Span, composed: tuple[float, float, str], leader: Span | None) -> TreeProblem | None:
    multiplier, offset, name = composed
    if not (abs(multiplier) <= REACH_LIMIT and abs(offset) <= REACH_LIMIT):
        via = "" if span.mimic is None or span.mimic[0] == name else f" (through joint {span.mimic[0]!r})"
        return TreeProblem(
            TreeProblemKind.MIMIC_NOT_REPRESENTABLE,
            f"joint {span.name!r} mimics joint {name!r}{via} as {_g(multiplier)}·q + {_g(offset)}: the composed "
            f"multiplier and offset must be within ±{REACH_LIMIT:g}, where float64 kinematics stay finite",
            joint=span.name)
    if leader is None:
        return None
    ends = [multiplier * b + offset for b in (leader.lower, leader.upper) if math.isfinite(b)]
    biggest = max(map(abs, ends), default=0.0)
    if not biggest <= REACH_LIMIT:
        return TreeProblem(
            TreeProblemKind.MIMIC_NOT_REPRESENTABLE,
            f"joint {span.name!r} = {_g(multiplier)}·q_{name} + {_g(offset)} reaches {_g(biggest)} over the "
            f"limits [{_g(leader.lower)}, {_g(leader.upper)}] of joint {name!r}: values must be within "
            f"±{REACH_LIMIT:g}, where float64 kinematics stay finite", joint=span.name)
    return None


def _motion(span: Span, composed: tuple[float, float, str] | None, spans: Mapping[str, Span]) -> float:
    """The largest distance a prismatic joint moves its child over the (finite) limits; 0 for other types."""
    if span.kind != "prismatic":
        return 0.0
    if composed is None:
        lo, hi, m, o = span.lower, span.upper, 1.0, 0.0
    else:
        m, o, name = composed
        leader = spans.get(name)
        lo, hi = (leader.lower, leader.upper) if leader is not None else (-math.inf, math.inf)
    return max((abs(m * b + o) for b in (lo, hi) if math.isfinite(b)), default=0.0)


def reach_problems(spans: Sequence[Span], root: str) -> list[TreeProblem]:
    """Every reason the joints ``spans`` of a valid tree rooted at ``root`` are not representable.

    A link beyond ``REACH_LIMIT`` is reported once, at the joint that takes its path beyond it (not again for
    every link below it); an overflowing mimic chain at its first joint that overflows.
    """
    mimic_of = {s.name: s.mimic for s in spans if s.mimic is not None}
    composed = resolve_mimics(mimic_of)
    by_name = {s.name: s for s in spans}
    bad = {}
    for s in spans:
        if s.name in composed:
            problem = _mimic_problem(s, composed[s.name], by_name.get(composed[s.name][2]))
            if problem is not None:
                bad[s.name] = problem
    if bad:  # each at the first joint of its chain that overflows (not again at every follower after it);
        # a motion bound from a bad mimic would only repeat it
        return [p for name, p in bad.items() if mimic_of[name][0] not in bad]
    problems = []
    by_child = {s.child: s for s in spans}
    reach: dict[str, float] = {root: 0.0}
    for s in spans:
        chain = []
        link = s.child
        while link not in reach:  # walk up to a link already known, then fill in downwards
            chain.append(by_child[link])
            link = by_child[link].parent
        for joint in reversed(chain):
            above = reach[joint.parent]
            motion = _motion(joint, composed.get(joint.name), by_name)
            step = joint.length + motion
            here = above + step
            if not here <= REACH_LIMIT:
                if above <= REACH_LIMIT:  # this joint takes the path beyond the limit
                    problems.append(TreeProblem(
                        TreeProblemKind.MOTION_OUT_OF_REACH if motion > joint.length else TreeProblemKind.OUT_OF_REACH,
                        f"link {joint.child!r} can lie {_g(here)} m from the root link {root!r} over the joint "
                        f"limits (joint {joint.name!r} moves it up to {_g(step)} m: its origin and its motion): "
                        f"distances must be within {REACH_LIMIT:g} m, where float64 kinematics stay finite",
                        joint=joint.name))
                here = math.inf
            reach[joint.child] = here
    return problems
