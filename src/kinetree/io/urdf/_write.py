"""Writing ``UrdfRobot`` data back to URDF XML, losslessly: ``read(write(robot)) == robot``, bit for bit.

Numbers are written with ``repr(float)`` (the shortest text that reads back to the same float, ``-0.0``
included). Elements the reader marks as absent (``line == 0`` and the spec default, or ``None``) are left
out; everything else is written, unknown elements (``Extra``) verbatim. The tree is built with lxml, so
names and attribute values are escaped by lxml; extras are parsed with the reader's safe parser settings.
"""

from __future__ import annotations

import heapq
import math
import os
from typing import TYPE_CHECKING, Any, Iterable, Iterator, Union

from lxml import etree
from lxml.etree import _Element as Element

from kinetree._errors import KinetreeError

from ._joint import _HAS_AXIS
from ._joint import _PARTS as _JOINT_PARTS
from ._types import (
    Box,
    Calibration,
    Capsule,
    Collision,
    Cylinder,
    Extra,
    Geometry,
    Inertial,
    Material,
    Mesh,
    Origin,
    Sphere,
    UrdfJoint,
    UrdfLink,
    UrdfRobot,
    Visual,
)

if TYPE_CHECKING:
    from kinetree.model import Robot

__all__ = ["urdf_to_string", "write_urdf"]

PathLike = Union[str, "os.PathLike[str]"]
DECLARATION = '<?xml version="1.0" encoding="utf-8"?>\n'
INDENT = "  "
DEFAULT_AXIS = (1.0, 0.0, 0.0)
DEFAULT_SCALE = (1.0, 1.0, 1.0)
#: Tags an extra must not have where it is written: the reader would take it for a URDF element.
_KNOWN_IN = {
    "robot": frozenset(("link", "joint", "material")),
    "link": frozenset(("inertial", "visual", "collision")),
    "joint": _JOINT_PARTS,
}


def write_urdf(robot: Robot, path: PathLike | None = None) -> str:
    """The URDF text of ``robot`` (a ``UrdfRobot``, or a ``kinetree.Robot`` read from one); writes ``path`` too.

    The text starts with an XML declaration and is written to ``path`` (when given) as UTF-8. Order: the
    robot-level materials, then links, joints and robot-level extras in file order (by their ``line``;
    elements built in code, ``line == 0``, follow in the order links, joints, extras); inside a link its
    inertial, visuals, collisions and extras likewise; a joint's extras after its URDF elements. Raises
    ``KinetreeError`` for a ``Robot`` without a URDF description, a non-finite number, or an extra whose
    tag the reader would take for a URDF element where it is written.
    """
    text = urdf_to_string(robot)
    if path is not None:
        with open(os.fspath(path), "wb") as stream:
            stream.write(text.encode("utf-8"))
    return text


def urdf_to_string(robot: Robot) -> str:
    """The URDF text of ``robot``, exactly as ``write_urdf`` writes it (XML declaration included)."""
    data = _urdf_data(robot)
    writer = _Writer()
    root = writer.robot(data)
    writer.indent(root, 0)
    return DECLARATION + etree.tostring(root, encoding="unicode") + "\n"


def _urdf_data(robot: Robot) -> UrdfRobot:
    if isinstance(robot, UrdfRobot):
        return robot
    from kinetree.model import Robot  # numpy: only for a kinematic Robot, already loaded then

    if not isinstance(robot, Robot):
        raise TypeError(f"write_urdf expects a UrdfRobot or a kinetree Robot, got {type(robot).__name__}")
    if robot.source is None:
        raise KinetreeError(f"robot {robot.name!r} has no description to write: its source is None "
                            "(only a Robot read from a URDF, e.g. by kinetree.load, keeps one)")
    if not isinstance(robot.source, UrdfRobot):
        raise KinetreeError(f"robot {robot.name!r} has no URDF description to write: its source is a "
                            f"{type(robot.source).__name__}, expected a UrdfRobot")
    return robot.source


def _num(value: float, where: str) -> str:
    number = float(value)
    if not math.isfinite(number):
        raise KinetreeError(f"{where} = {number!r}: URDF numbers must be finite")
    return repr(number)


def _nums(values: Iterable[float], where: str) -> str:
    return " ".join(_num(v, where) for v in values)


def _same_bits(values: tuple[float, ...], default: tuple[float, ...]) -> bool:
    """``values == default`` with ``-0.0 != 0.0`` (so that a written ``-0.0`` is never dropped)."""
    return len(values) == len(default) and all(repr(float(v)) == repr(d) for v, d in zip(values, default))


def _absent(origin: Origin) -> bool:
    """An origin the reader filled in for a missing ``<origin>``: line 0 and exactly the identity."""
    return origin.line == 0 and _same_bits(origin.xyz, (0.0, 0.0, 0.0)) and _same_bits(origin.rpy, (0.0, 0.0, 0.0))


def _by_line(*groups: Iterable) -> Iterator:
    """The items of ``groups`` merged by ``line`` (0, built in code: last); each group keeps its own order."""
    def key(item: Any) -> float:
        return item.line if item.line > 0 else math.inf
    return heapq.merge(*groups, key=key)


class _Writer:
    """Builds one ``<robot>`` tree; remembers the verbatim extras so that indentation leaves them alone."""

    def __init__(self) -> None:
        self.verbatim: list = []  # the extra elements, kept referenced so that their ids stay theirs
        self.verbatim_ids: set[int] = set()
        self.parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False,
                                      dtd_validation=False, huge_tree=False, remove_comments=False)

    # -- layout ------------------------------------------------------------------------------------------

    def indent(self, elem: Element, depth: int) -> None:
        """Two-space indentation for the elements written here; the inside of an extra is not touched."""
        kids = list(elem)
        if not kids or id(elem) in self.verbatim_ids:
            return
        inner = "\n" + INDENT * (depth + 1)
        elem.text = inner
        for kid in kids:
            kid.tail = inner
            self.indent(kid, depth + 1)
        kids[-1].tail = "\n" + INDENT * depth

    def extra(self, parent: Element, extra: Extra, where: str, level: str) -> None:
        try:
            elem = etree.fromstring(extra.xml.encode("utf-8"), self.parser)
        except etree.XMLSyntaxError as exc:
            raise KinetreeError(f"extra <{extra.tag}> of {where} is not well-formed XML: {exc.msg}") from exc
        if elem.tag in _KNOWN_IN[level]:
            raise KinetreeError(
                f"extra <{extra.tag}> of {where} (line {extra.line}) cannot be written inside <{level}>: it "
                f"would be read as a URDF element there ({', '.join(sorted(_KNOWN_IN[level]))} are); the "
                "data does not say which element it was nested in")
        elem.tail = None
        parent.append(elem)
        self.verbatim.append(elem)
        self.verbatim_ids.add(id(elem))

    # -- robot ---------------------------------------------------------------------------------------------

    def robot(self, robot: UrdfRobot) -> object:
        root = etree.Element("robot", name=robot.name)
        if robot.version != "1.0":
            root.set("version", robot.version)
        for material in robot.materials:
            self.material(root, material, f"robot material {material.name!r}")
        for item in _by_line(robot.links, robot.joints, robot.extras):
            if isinstance(item, UrdfLink):
                self.link(root, item)
            elif isinstance(item, UrdfJoint):
                self.joint(root, item)
            else:
                self.extra(root, item, f"robot {robot.name!r}", "robot")
        return root

    def material(self, parent: Element, material: Material, where: str) -> None:
        elem = etree.SubElement(parent, "material", name=material.name)
        if material.color is not None:
            etree.SubElement(elem, "color", rgba=_nums(material.color, f"{where} color rgba"))
        if material.texture is not None:
            etree.SubElement(elem, "texture", filename=material.texture)

    def origin(self, parent: Element, origin: Origin, where: str) -> None:
        if not _absent(origin):
            etree.SubElement(parent, "origin", xyz=_nums(origin.xyz, f"{where} origin xyz"),
                             rpy=_nums(origin.rpy, f"{where} origin rpy"))

    # -- link ----------------------------------------------------------------------------------------------

    def link(self, parent: Element, link: UrdfLink) -> None:
        elem = etree.SubElement(parent, "link", name=link.name)
        where = f"link {link.name!r}"
        inertial = () if link.inertial is None else (link.inertial,)
        for item in _by_line(inertial, link.visuals, link.collisions, link.extras):
            if isinstance(item, Inertial):
                self.inertial(elem, item, where)
            elif isinstance(item, Visual):
                self.visual(elem, item, where)
            elif isinstance(item, Collision):
                self.collision(elem, item, where)
            else:
                self.extra(elem, item, where, "link")

    def inertial(self, parent: Element, inertial: Inertial, where: str) -> None:
        elem = etree.SubElement(parent, "inertial")
        where = f"<inertial> of {where}"
        self.origin(elem, inertial.origin, where)
        etree.SubElement(elem, "mass", value=_num(inertial.mass, f"{where} mass"))
        i = inertial.inertia
        etree.SubElement(elem, "inertia", **{key: _num(getattr(i, key), f"{where} inertia {key}")
                                             for key in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")})

    def visual(self, parent: Element, visual: Visual, where: str) -> None:
        elem, where = self._shape(parent, "visual", visual, where)
        if visual.material is not None and visual.material.reference:
            etree.SubElement(elem, "material", name=visual.material.name)  # a bare reference, as it was
        elif visual.material is not None:
            self.material(elem, visual.material, f"{where} material {visual.material.name!r}")

    def collision(self, parent: Element, collision: Collision, where: str) -> None:
        self._shape(parent, "collision", collision, where)

    def _shape(self, parent: Element, tag: str, shape: Visual | Collision, where: str) -> tuple[Element, str]:
        """``<visual>``/``<collision>`` with its name, origin and geometry; returns it and its context."""
        elem = etree.SubElement(parent, tag)
        if shape.name is not None:
            elem.set("name", shape.name)
        where = f"<{tag}> of {where}"
        self.origin(elem, shape.origin, where)
        self.geometry(elem, shape.geometry, where)
        return elem, where

    def geometry(self, parent: Element, geometry: Geometry, where: str) -> None:
        elem = etree.SubElement(parent, "geometry")
        if isinstance(geometry, Box):
            etree.SubElement(elem, "box", size=_nums(geometry.size, f"{where} box size"))
        elif isinstance(geometry, (Cylinder, Capsule)):
            tag = "cylinder" if isinstance(geometry, Cylinder) else "capsule"
            etree.SubElement(elem, tag, radius=_num(geometry.radius, f"{where} {tag} radius"),
                             length=_num(geometry.length, f"{where} {tag} length"))
        elif isinstance(geometry, Sphere):
            etree.SubElement(elem, "sphere", radius=_num(geometry.radius, f"{where} sphere radius"))
        elif isinstance(geometry, Mesh):
            mesh = etree.SubElement(elem, "mesh", filename=geometry.filename)
            if not _same_bits(geometry.scale, DEFAULT_SCALE):
                mesh.set("scale", _nums(geometry.scale, f"{where} mesh scale"))
        else:
            raise TypeError(f"{where}: unknown geometry {type(geometry).__name__}; expected Box, Cylinder, "
                            "Capsule, Sphere or Mesh")

    # -- joint ---------------------------------------------------------------------------------------------

    def joint(self, parent: Element, joint: UrdfJoint) -> None:
        elem = etree.SubElement(parent, "joint", name=joint.name, type=joint.type)
        where = f"joint {joint.name!r}"
        self.origin(elem, joint.origin, where)
        etree.SubElement(elem, "parent", link=joint.parent)
        etree.SubElement(elem, "child", link=joint.child)
        if joint.type in _HAS_AXIS or not _same_bits(joint.axis, DEFAULT_AXIS):
            etree.SubElement(elem, "axis", xyz=_nums(joint.axis, f"{where} axis xyz"))
        if joint.calibration is not None:
            self.calibration(elem, joint.calibration, where)
        if (d := joint.dynamics) is not None:
            etree.SubElement(elem, "dynamics", damping=_num(d.damping, f"{where} dynamics damping"),
                             friction=_num(d.friction, f"{where} dynamics friction"))
        if (limit := joint.limit) is not None:
            etree.SubElement(elem, "limit", **{key: _num(getattr(limit, key), f"{where} limit {key}")
                                               for key in ("lower", "upper", "effort", "velocity")})
        if (m := joint.mimic) is not None:
            etree.SubElement(elem, "mimic", joint=m.joint, multiplier=_num(m.multiplier, f"{where} mimic multiplier"),
                             offset=_num(m.offset, f"{where} mimic offset"))
        if (s := joint.safety_controller) is not None:
            etree.SubElement(elem, "safety_controller", **{
                key: _num(getattr(s, key), f"{where} safety_controller {key}")
                for key in ("soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity")})
        for extra in joint.extras:
            self.extra(elem, extra, where, "joint")

    def calibration(self, parent: Element, calibration: Calibration, where: str) -> None:
        elem = etree.SubElement(parent, "calibration")
        for key in ("rising", "falling", "reference_position"):
            value = getattr(calibration, key)
            if value is not None:
                elem.set(key, _num(value, f"{where} calibration {key}"))
