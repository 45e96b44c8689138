"""Build a robot in code: links with primitives, joints, materials; the URDF reader's checks apply.

The builder writes the URDF element tree it describes, stamps each element with the file and line of
the builder call that made it, and reads that tree with the URDF reader itself, so a mistake in a
script gets the same diagnostic as in a file, pointing at the script's line.
"""

from __future__ import annotations

import os
import sys
from dataclasses import dataclass
from typing import Sequence

import numpy as np
from lxml import etree
from lxml.etree import _Element as Element

from kinetree._errors import ModelError
from kinetree.io._robot_from_urdf import robot_from_urdf
from kinetree.io.urdf._read import read_urdf_element
from kinetree.io.urdf._types import Box, Cylinder, Mesh, Sphere, UrdfRobot
from kinetree.model import Robot
from kinetree.spatial import matrix_to_rpy

__all__ = ["RobotBuilder", "Shape", "box", "cylinder", "mesh", "sphere"]

Vec3 = Sequence[float]
MaterialSpec = str | Sequence[float] | None


@dataclass(frozen=True)
class Shape:
    """A visual/collision primitive placed at ``xyz``/``rpy`` in its link, with an optional material
    (a material name, or an rgba colour for an unnamed one)."""

    geometry: Box | Cylinder | Sphere | Mesh
    xyz: tuple[float, ...] = (0.0, 0.0, 0.0)
    rpy: tuple[float, ...] = (0.0, 0.0, 0.0)
    material: MaterialSpec = None
    name: str | None = None


def box(x: float, y: float, z: float, *, xyz: Vec3 = (0, 0, 0), rpy: Vec3 = (0, 0, 0),
        material: MaterialSpec = None, name: str | None = None) -> Shape:
    """A box of side lengths (x, y, z) metres, centred on its origin."""
    return Shape(Box((x, y, z)), tuple(xyz), tuple(rpy), material, name)


def cylinder(radius: float, length: float, *, xyz: Vec3 = (0, 0, 0), rpy: Vec3 = (0, 0, 0),
             material: MaterialSpec = None, name: str | None = None) -> Shape:
    """A cylinder along its origin's z axis, centred on the origin."""
    return Shape(Cylinder(radius, length), tuple(xyz), tuple(rpy), material, name)


def sphere(radius: float, *, xyz: Vec3 = (0, 0, 0), material: MaterialSpec = None,
           name: str | None = None) -> Shape:
    """A sphere centred on ``xyz``."""
    return Shape(Sphere(radius), tuple(xyz), (0.0, 0.0, 0.0), material, name)


def mesh(filename: str, *, scale: Vec3 | None = None, xyz: Vec3 = (0, 0, 0), rpy: Vec3 = (0, 0, 0),
         material: MaterialSpec = None, name: str | None = None) -> Shape:
    """A mesh file (``package://`` or a path); it is never opened for kinematics."""
    sx, sy, sz = (1.0, 1.0, 1.0) if scale is None else scale
    return Shape(Mesh(filename, (float(sx), float(sy), float(sz))), tuple(xyz), tuple(rpy),
                 material, name)


def _num(x: object) -> str:
    """Exact text of a number (repr round-trips a float); other values as given, for the reader to judge."""
    if isinstance(x, (bool, np.bool_)):
        return str(x)
    if isinstance(x, (int, float, np.integer, np.floating)):
        return repr(float(x))
    return str(x)


def _nums(values: object) -> str:
    if isinstance(values, (str, bytes)) or not hasattr(values, "__iter__"):
        return _num(values)
    return " ".join(_num(v) for v in values)


_HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # the kinetree package


def _caller() -> tuple[str, int]:
    """File and line of the first frame outside kinetree: where the user called the builder."""
    frame = sys._getframe(1)
    while frame is not None and os.path.abspath(frame.f_code.co_filename).startswith(_HERE + os.sep):
        frame = frame.f_back  # type: ignore[assignment]
    if frame is None:
        return "<builder>", 0
    return frame.f_code.co_filename, frame.f_lineno


class RobotBuilder:
    """Declare links and joints in code; :meth:`build` gives the same :class:`Robot` as ``kinetree.load``.

    Every method returns the builder, so calls chain. Lengths in metres, angles in radians; an origin is
    ``xyz``/``rpy`` (URDF: ``Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll)``) or a 4×4 ``origin`` transform.
    """

    def __init__(self, name: str) -> None:
        self._file, line = _caller()
        self._root = etree.Element("robot", name=str(name))
        self._root.sourceline = line

    def _element(self, parent: Element, tag: str, line: int, **attributes: str | None) -> Element:
        elem = etree.SubElement(parent, tag, {k: v for k, v in attributes.items() if v is not None})
        elem.sourceline = line
        return elem

    def material(self, name: str, rgba: Sequence[float] | None = None, texture: str | None = None
                 ) -> RobotBuilder:
        """A robot-level material that shapes name by ``material="name"``."""
        _, line = _caller()
        elem = self._element(self._root, "material", line, name=name)
        if rgba is not None:
            self._element(elem, "color", line, rgba=_nums(rgba))
        if texture is not None:
            self._element(elem, "texture", line, filename=texture)
        return self

    def link(self, name: str, *visuals: Shape, collision: bool | Sequence[Shape] = True,
             mass: float | None = None, inertia: Sequence[float] | None = None,
             com: Vec3 | None = None) -> RobotBuilder:
        """A link drawn by ``visuals``; ``collision=True`` uses them as collision shapes too.

        With ``mass`` and no ``inertia`` (ixx, ixy, ixz, iyy, iyz, izz), the inertia is that of a solid
        first primitive of uniform density, about its centre (the inertial origin is the shape's origin).
        """
        _, line = _caller()
        link = self._element(self._root, "link", line, name=name)
        if mass is not None:
            self._inertial(link, line, mass, inertia, com, visuals[0] if visuals else None)
        for shape in visuals:
            self._shape(link, "visual", shape, line)
        for shape in (visuals if collision is True else collision or ()):
            self._shape(link, "collision", shape, line)
        return self

    def _inertial(self, link: Element, line: int, mass: float, inertia: Sequence[float] | None, com: Vec3 | None,
                  shape: Shape | None) -> None:
        elem = self._element(link, "inertial", line)
        xyz, rpy = (com, (0, 0, 0)) if com is not None else ((shape.xyz, shape.rpy) if shape else ((0, 0, 0),) * 2)
        self._element(elem, "origin", line, xyz=_nums(xyz), rpy=_nums(rpy))
        self._element(elem, "mass", line, value=_num(mass))
        if inertia is None:
            inertia = _solid_inertia(mass, shape.geometry if shape is not None else None)
        keys = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
        self._element(elem, "inertia", line, **{k: _num(v) for k, v in zip(keys, inertia)})

    def _shape(self, link: Element, tag: str, shape: Shape, line: int) -> None:
        elem = self._element(link, tag, line, name=shape.name)
        self._element(elem, "origin", line, xyz=_nums(shape.xyz), rpy=_nums(shape.rpy))
        geometry = self._element(elem, "geometry", line)
        g = shape.geometry
        if isinstance(g, Box):
            self._element(geometry, "box", line, size=_nums(g.size))
        elif isinstance(g, Cylinder):
            self._element(geometry, "cylinder", line, radius=_num(g.radius), length=_num(g.length))
        elif isinstance(g, Sphere):
            self._element(geometry, "sphere", line, radius=_num(g.radius))
        else:
            scale = None if tuple(g.scale) == (1.0, 1.0, 1.0) else _nums(g.scale)
            self._element(geometry, "mesh", line, filename=g.filename, scale=scale)
        if tag == "visual" and shape.material is not None:
            if isinstance(shape.material, str):
                self._element(elem, "material", line, name=shape.material)
            else:
                material = self._element(elem, "material", line, name="")
                self._element(material, "color", line, rgba=_nums(shape.material))

    def joint(self, name: str, type: str, parent: str, child: str, *, xyz: Vec3 = (0, 0, 0),
              rpy: Vec3 = (0, 0, 0), origin: np.ndarray | None = None, axis: Vec3 | None = None,
              limits: tuple[float, float] | None = None, effort: float | None = None,
              velocity: float | None = None, mimic: str | tuple[str, float, float] | None = None,
              damping: float | None = None, friction: float | None = None,
              safety: dict[str, float] | None = None, calibration: dict[str, float] | None = None,
              ) -> RobotBuilder:
        """A joint of URDF ``type`` moving ``child`` relative to ``parent``.

        ``limits=(lower, upper)`` (rad or m; revolute and prismatic need them), ``effort``/``velocity``
        default to 0; ``mimic`` is a leader name or ``(leader, multiplier, offset)``; ``safety`` takes
        the ``<safety_controller>`` attributes, ``calibration`` ``rising``/``falling``/``reference_position``.
        """
        _, line = _caller()
        elem = self._element(self._root, "joint", line, name=name, type=type)
        if origin is not None:
            if tuple(xyz) != (0, 0, 0) or tuple(rpy) != (0, 0, 0):
                raise ModelError(f"joint {name!r}: give the origin as xyz/rpy or as origin=, not both")
            T = np.asarray(origin.as_matrix() if hasattr(origin, "as_matrix") else origin, dtype=float)
            xyz, rpy = tuple(T[:3, 3]), tuple(matrix_to_rpy(T[:3, :3]))
        self._element(elem, "origin", line, xyz=_nums(xyz), rpy=_nums(rpy))
        self._element(elem, "parent", line, link=parent)
        self._element(elem, "child", line, link=child)
        if axis is not None:
            self._element(elem, "axis", line, xyz=_nums(axis))
        if limits is not None or effort is not None or velocity is not None:
            lower, upper = (None, None) if limits is None else (_num(limits[0]), _num(limits[1]))
            self._element(elem, "limit", line, lower=lower, upper=upper, effort=_num(effort or 0.0),
                          velocity=_num(velocity or 0.0))
        if damping is not None or friction is not None:
            self._element(elem, "dynamics", line, damping=None if damping is None else _num(damping),
                          friction=None if friction is None else _num(friction))
        if mimic is not None:
            leader, multiplier, offset = (mimic, 1.0, 0.0) if isinstance(mimic, str) else mimic
            self._element(elem, "mimic", line, joint=leader, multiplier=_num(multiplier), offset=_num(offset))
        if safety is not None:
            self._element(elem, "safety_controller", line, **{k: _num(v) for k, v in safety.items()})
        if calibration is not None:
            self._element(elem, "calibration", line, **{k: _num(v) for k, v in calibration.items()})
        return self

    def extra(self, xml: str) -> RobotBuilder:
        """An element kept verbatim (``<transmission>``, ``<gazebo>`` …), written back unchanged."""
        _, line = _caller()
        parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False)
        elem = etree.fromstring(xml, parser)
        for e in elem.iter():
            e.sourceline = line
        self._root.append(elem)
        return self

    def description(self, *, strict: bool = True) -> UrdfRobot:
        """The URDF data, checked as the reader checks a file; raises ``URDFError`` (file:line of the
        builder calls)."""
        root = etree.fromstring(etree.tostring(self._root))  # a copy: the builder can go on
        for copy, original in zip(root.iter(), self._root.iter()):
            copy.sourceline = original.sourceline
        return read_urdf_element(root, filename=self._file, strict=strict)

    def build(self, *, strict: bool = True) -> Robot:
        """The immutable :class:`Robot` (``robot.source`` is the URDF data)."""
        return robot_from_urdf(self.description(strict=strict))

    def to_urdf(self) -> str:
        """The robot as URDF text."""
        from kinetree.io.urdf import urdf_to_string

        return urdf_to_string(self.description())


def _solid_inertia(mass: float, geometry: object) -> tuple[float, ...]:
    """(ixx, ixy, ixz, iyy, iyz, izz) of a uniform solid about its centre; a point mass without shape."""
    m = float(mass)
    if isinstance(geometry, Box):
        x, y, z = geometry.size
        return (m * (y * y + z * z) / 12, 0.0, 0.0, m * (x * x + z * z) / 12, 0.0, m * (x * x + y * y) / 12)
    if isinstance(geometry, Cylinder):
        r, h = geometry.radius, geometry.length
        side = m * (3 * r * r + h * h) / 12
        return (side, 0.0, 0.0, side, 0.0, m * r * r / 2)
    if isinstance(geometry, Sphere):
        i = 2 * m * geometry.radius ** 2 / 5
        return (i, 0.0, 0.0, i, 0.0, i)
    return (0.0,) * 6  # a mesh or no shape: give inertia= explicitly for a meaningful value
