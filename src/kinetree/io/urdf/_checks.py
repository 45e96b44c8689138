"""Checks across elements: the tree (via ``kinetree.model._topology``), mimic relations, material names;
and, for ``check_urdf`` only, the mesh files (reading never touches them).

Each structural problem names a joint or a link; it is reported at the line of that element (the second one
for duplicates, the ``<parent>``/``<child>`` element for a missing link).
"""

from __future__ import annotations

import math
import os
from collections import defaultdict
from dataclasses import replace
from typing import Literal, NamedTuple, Sequence

from kinetree._errors import ConfigurationError
from kinetree.model._reach import Span, reach_problems
from kinetree.model._topology import TreeProblemKind, mimic_problems, tree_topology

from ._joint import CAN_MIMIC, JointRead
from ._report import Report
from ._resolve import missing_mesh_message, resolve_mesh_path
from ._types import JOINT_TYPES, Collision, Material, Mesh, UrdfJoint, UrdfLink, Visual

__all__ = ["MESH_SEVERITIES", "MeshCheck", "check_meshes", "check_mimics", "check_reach", "check_tree",
           "resolve_materials"]

MeshSeverity = Literal["warning", "error", "ignore"]
#: what a mesh file that cannot be found is, for ``check_urdf(meshes=…)`` and ``kinetree check --meshes``
MESH_SEVERITIES: tuple[str, ...] = ("warning", "error", "ignore")


class MeshCheck(NamedTuple):
    """Where ``check_meshes`` looks (as :func:`resolve_mesh_path`) and what a missing file is."""

    package_roots: Sequence[str | os.PathLike[str]]
    base_dir: str | os.PathLike[str] | None
    severity: MeshSeverity

    @classmethod
    def of(cls, package_roots: Sequence[str | os.PathLike[str]], base_dir: str | os.PathLike[str] | None,
           severity: str) -> MeshCheck:
        """Checked arguments: ``severity`` one of :data:`MESH_SEVERITIES`; ``package_roots`` a sequence of paths."""
        if severity not in MESH_SEVERITIES:
            raise ConfigurationError(f"meshes={severity!r} is not valid; valid values are: "
                                     + ", ".join(repr(m) for m in MESH_SEVERITIES))
        if isinstance(package_roots, (str, os.PathLike)):  # one root given bare: not its characters
            package_roots = (package_roots,)
        return cls(tuple(package_roots), base_dir, severity)  # type: ignore[arg-type]  # checked above


def check_meshes(links: Sequence[UrdfLink], check: MeshCheck, report: Report) -> None:
    """Report each ``<mesh filename>`` that names no file ``view``/``render`` would find, at its line.

    A relative path without ``base_dir`` (text read from a string) cannot be checked: it is left out.
    """
    if check.severity == "ignore":
        return
    say = report.error if check.severity == "error" else report.warn
    found: dict[str, bool] = {}  # each file name is looked for once
    for link in links:
        elements: tuple[Visual | Collision, ...] = (*link.visuals, *link.collisions)
        for element in elements:
            mesh = element.geometry
            if not isinstance(mesh, Mesh):
                continue
            uri = mesh.filename
            if check.base_dir is None and "://" not in uri and not os.path.isabs(uri):
                continue
            if uri not in found:
                found[uri] = resolve_mesh_path(uri, package_roots=check.package_roots,
                                               base_dir=check.base_dir) is not None
            if not found[uri]:
                say(mesh.line or element.line, missing_mesh_message(uri, package_roots=check.package_roots,
                                                                     base_dir=check.base_dir))


_LINK_OF = {  # a missing link is reported at the <parent>/<child> element that names it
    TreeProblemKind.MISSING_PARENT_LINK: lambda read: (read.joint.parent, read.parent_line),
    TreeProblemKind.MISSING_CHILD_LINK: lambda read: (read.joint.child, read.child_line),
}
_DUPLICATE = frozenset((TreeProblemKind.DUPLICATE_JOINT, TreeProblemKind.DUPLICATE_LINK))


def check_tree(links: Sequence[UrdfLink], reads: Sequence[JointRead], robot_line: int,
               report: Report, *, unnamed_links: int = 0) -> str | None:
    """Report every problem ``tree_topology`` finds, at the line of the element it names (by its kind); the
    root link of the tree, or None when there is none.

    Links without a name (already reported) are left out of the tree.
    """
    topology, problems = tree_topology([link.name for link in links],
                                       [(r.joint.name, r.joint.parent, r.joint.child) for r in reads])
    if not problems:
        return None if topology is None else topology.root
    link_lines: dict[str, list[int]] = defaultdict(list)
    for link in links:
        link_lines[link.name].append(link.line)
    by_joint: dict[str, list[JointRead]] = defaultdict(list)
    for read in reads:
        by_joint[read.joint.name].append(read)
    repeats: dict[tuple[TreeProblemKind, str | None], int] = defaultdict(int)
    for problem in problems:
        kind = problem.kind
        nth = 0  # which element of that name: the k-th duplicate is reported at occurrence k (0 is the first)
        if kind in _DUPLICATE:
            key = (kind, problem.joint if kind is TreeProblemKind.DUPLICATE_JOINT else problem.link)
            repeats[key] += 1
            nth = repeats[key]
        if problem.joint is not None and problem.joint in by_joint:
            occurrences = by_joint[problem.joint]
            read = occurrences[min(nth, len(occurrences) - 1)]
            line = read.joint.line
            if kind in _LINK_OF:
                link, link_line = _LINK_OF[kind](read)
                if not link:
                    continue  # the missing <parent>/<child> (or its link attribute) is already reported
                line = link_line or line
        elif problem.link is not None and problem.link in link_lines:
            occurrences_l = link_lines[problem.link]
            line = occurrences_l[min(nth, len(occurrences_l) - 1)]
        elif kind is TreeProblemKind.NO_LINKS and unnamed_links:
            continue  # it has links, but none with a name (already reported)
        else:
            line = robot_line
        report.error(line, problem.message)

    return None

def check_mimics(joints: list[UrdfJoint], report: Report) -> list[UrdfJoint]:
    """Report mimics of unknown or non-mimicable joints (repairable: the mimic is removed) and loops.

    Returns ``joints`` with the repairable mimics removed; the joints themselves are always kept.
    """
    kind_of = {joint.name: joint.type for joint in joints}
    # a <mimic> on a joint without a coordinate has no effect (a warning when read): nothing to check
    leader_of = {joint.name: joint.mimic.joint for joint in joints
                 if joint.mimic is not None and joint.type in CAN_MIMIC}
    mimic_line = {joint.name: joint.mimic.line for joint in joints if joint.mimic is not None}
    remove: set[str] = set()
    for problem in mimic_problems([joint.name for joint in joints], leader_of):
        follower = problem.joint
        line = mimic_line.get(follower, 0) if follower is not None else 0
        if problem.kind is TreeProblemKind.MISSING_MIMIC_LEADER and follower is not None:
            report.repair(line, problem.message, "the <mimic> is ignored and the joint is independent")
            remove.add(follower)
        else:  # a loop
            report.error(line, problem.message)
    for follower, leader in leader_of.items():
        kind = kind_of.get(leader)
        if kind in JOINT_TYPES and kind not in CAN_MIMIC:  # an invalid type is reported already
            report.repair(mimic_line[follower], f"joint {follower!r} mimics joint {leader!r} of type {kind}, "
                          f"which has no single coordinate; only {', '.join(sorted(CAN_MIMIC))} joints "
                          "can be mimicked", "the <mimic> is ignored and the joint is independent")
            remove.add(follower)
    if not remove:
        return joints
    return [replace(j, mimic=None) if j.name in remove else j for j in joints]


def check_reach(joints: Sequence[UrdfJoint], root: str, report: Report) -> None:
    """Report what float64 kinematics cannot represent (``kinetree.model._reach``): an overflowing composed
    mimic at its ``<mimic>``, a link beyond reach at the ``<origin>``, or the ``<limit>`` / ``<mimic>`` that
    sets the motion, of the joint that takes it there (whichever moves it further). ``joints`` must form a valid
    tree with valid mimics."""
    spans = []
    for j in joints:
        x, y, z = j.origin.xyz
        limit = j.limit if j.type in ("revolute", "prismatic") else None  # as the model reads them
        lower, upper = (limit.lower, limit.upper) if limit is not None else (-math.inf, math.inf)
        mimic = j.mimic if j.type in CAN_MIMIC else None
        spans.append(Span(j.name, j.parent, j.child, j.type, abs(x) + abs(y) + abs(z), lower, upper,
                          None if mimic is None else (mimic.joint, mimic.multiplier, mimic.offset)))
    by_name = {j.name: j for j in joints}
    for problem in reach_problems(spans, root):
        joint = by_name[str(problem.joint)]  # reach problems all name their joint
        line = joint.line
        if problem.kind is TreeProblemKind.MIMIC_NOT_REPRESENTABLE and joint.mimic is not None:
            line = joint.mimic.line or line
        elif problem.kind is TreeProblemKind.OUT_OF_REACH:
            line = joint.origin.line or line
        elif problem.kind is TreeProblemKind.MOTION_OUT_OF_REACH:  # its mimic, or its own limits, move it
            element = joint.mimic if joint.mimic is not None else joint.limit
            line = getattr(element, "line", 0) or line
        report.error(line, problem.message)


def resolve_materials(top_level: Sequence[Material], links: list[UrdfLink],
                      report: Report) -> tuple[tuple[Material, ...], list[UrdfLink]]:
    """Resolve each visual material that only names a material to that material's color and texture.

    As urdfdom: names are looked up among robot-level materials, then among named materials defined
    inline (with a color or texture) earlier in the file. A repeated robot-level name is repairable
    (the first definition wins); an undefined name is a warning (the visual keeps no color: it does
    not change the kinematics, and real files name materials defined only in ``<gazebo>``).
    """
    known: dict[str, Material] = {}
    materials: list[Material] = []
    for material in top_level:
        if material.name in known:
            report.repair(material.line, f"robot-level material {material.name!r} is defined twice (the first "
                          f"at line {known[material.name].line})", "the first definition is used")
            continue
        known[material.name] = material
        materials.append(material)
    out: list[UrdfLink] = []
    for link in links:
        visuals = []
        changed = False
        for visual in link.visuals:
            used = visual.material
            if used is not None and used.color is None and used.texture is None:
                defined = known.get(used.name)
                if defined is None:
                    listed = ", ".join(repr(name) for name in known) or "(none)"
                    report.warn(used.line, f"material {used.name!r} of a visual of link "
                                f"{link.name!r} is not defined; materials are: {listed}; "
                                "the visual has no color")
                else:
                    resolved = Material(used.name, defined.color, defined.texture, used.line, True)
                    visual = Visual(visual.name, visual.origin, visual.geometry, resolved, visual.line)
                    changed = True
            elif used is not None and used.name not in known:
                known[used.name] = used
            visuals.append(visual)
        # (the constructor rather than dataclasses.replace: the same link, without replace's field walk)
        out.append(UrdfLink(link.name, link.inertial, tuple(visuals), link.collisions, link.extras, link.line)
                   if changed else link)
    return tuple(materials), out
