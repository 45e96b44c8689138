"""Reading ``<link>``: inertial, visuals, collisions; unknown elements anywhere inside become link extras."""

from __future__ import annotations

from lxml.etree import _Element as Element

from ._elements import extra, parts, read_geometry, read_material, read_origin, repeated
from ._report import Report
from ._types import Collision, Extra, Inertia, Inertial, UrdfLink, Visual

__all__ = ["read_link"]

_INERTIA = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
_INERTIAL_PARTS, _VISUAL_PARTS, _COLLISION_PARTS = ("origin", "mass", "inertia"), ("origin", "geometry", "material"), \
    ("origin", "geometry")


def read_link(elem: Element, report: Report) -> UrdfLink | None:
    """One ``<link>``; None when it has no name (reported). Materials are resolved later."""
    name = elem.get("name")
    if name is None or not name.strip():
        name = report.name(elem, "name", "<link>")  # reports it; None
    what = f"link {name!r}"
    extras: list[Extra] = []
    inertial_elem = None
    visuals: list[Visual] = []
    collisions: list[Collision] = []
    for child in elem[:]:  # every node: see _elements
        tag = child.tag
        if tag == "inertial":
            if inertial_elem is not None:
                repeated(child, inertial_elem, what, report)
            else:
                inertial_elem = child
        elif tag == "visual":
            visual = _read_visual(child, what, report, extras)
            if visual is not None:
                visuals.append(visual)
        elif tag == "collision":
            collision = _read_collision(child, what, report, extras)
            if collision is not None:
                collisions.append(collision)
        elif type(tag) is str:
            extras.append(extra(child))
    inertial = None if inertial_elem is None else _read_inertial(inertial_elem, what, report, extras)
    if name is None:
        return None
    if len(extras) > 1:
        extras.sort(key=lambda e: e.line)  # file order (they are found element by element)
    return UrdfLink(name, inertial, tuple(visuals), tuple(collisions), tuple(extras), elem.sourceline or 0)


def _read_inertial(elem: Element, what: str, report: Report, extras: list[Extra]) -> Inertial | None:
    """``<inertial>``. What is missing has no kinematic effect and other readers (sdformat's test files
    have ``<inertial>`` without ``<inertia>``) take it as zero: repairable, 0 in lenient mode. A value
    that is given but bad stays an error."""
    origin_elem, mass_elem, inertia_elem = parts(elem, _INERTIAL_PARTS, f"<inertial> of {what}", report,
                                                 extras)
    origin = read_origin(origin_elem, report)
    mass: float | None = 0.0
    if mass_elem is None:
        report.repair(elem.sourceline, f"<inertial> of {what} has no <mass>", "the mass is taken as 0")
    elif mass_elem.get("value") is None:
        report.repair(mass_elem.sourceline, f"<mass> of {what} has no 'value' attribute", "the mass is taken as 0")
    else:
        mass = report.number(mass_elem, "value", None, "nonneg")
    values: list[float | None] | None
    if inertia_elem is None:
        report.repair(elem.sourceline, f"<inertial> of {what} has no <inertia>", "the inertia is taken as zero")
        values = [0.0] * len(_INERTIA)
    else:
        given = report.numbers(inertia_elem, _INERTIA)
        values = None if given is None else list(given)
        if values is None:  # one by one, for the diagnostics
            absent = [key for key in _INERTIA if inertia_elem.get(key) is None]
            if absent:
                report.repair(inertia_elem.sourceline, f"<inertia> of {what} has no "
                              + ", ".join(repr(key) for key in absent), "taken as 0")
            values = [0.0 if key in absent else report.number(inertia_elem, key, None) for key in _INERTIA]
    if mass is None or None in values:
        return None
    line = 0 if inertia_elem is None else inertia_elem.sourceline or 0
    return Inertial(origin, mass, Inertia(*values, line), elem.sourceline or 0)  # type: ignore[arg-type, call-arg]  # six values, none None


def _read_visual(elem: Element, what: str, report: Report, extras: list[Extra]) -> Visual | None:
    owner = f"<visual> of {what}"
    origin_elem, geometry_elem, material_elem = parts(elem, _VISUAL_PARTS, owner, report, extras)
    origin = read_origin(origin_elem, report)
    geometry = read_geometry(geometry_elem, owner, elem.sourceline, report, extras)
    material = None
    if material_elem is not None:
        material = read_material(material_elem, report, extras, top_level=False)
    if geometry is None:
        return None
    return Visual(elem.get("name"), origin, geometry, material, elem.sourceline or 0)


def _read_collision(elem: Element, what: str, report: Report, extras: list[Extra]) -> Collision | None:
    owner = f"<collision> of {what}"
    origin_elem, geometry_elem = parts(elem, _COLLISION_PARTS, owner, report, extras)
    origin = read_origin(origin_elem, report)
    geometry = read_geometry(geometry_elem, owner, elem.sourceline, report, extras)
    if geometry is None:
        return None
    return Collision(elem.get("name"), origin, geometry, elem.sourceline or 0)
