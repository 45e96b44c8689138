"""Readers for the elements shared by links and joints: origin, geometry, material, extras."""

from __future__ import annotations

from typing import Callable, Iterator

from lxml import etree
from lxml.etree import _Element as Element

from ._report import Report
from ._types import (
    IDENTITY,
    Box,
    Capsule,
    Cylinder,
    Extra,
    Geometry,
    Material,
    Mesh,
    Origin,
    Sphere,
)

__all__ = ["children", "extra", "read_geometry", "read_material", "read_origin", "repeated", "singletons"]

SHAPES = ("box", "cylinder", "sphere", "mesh", "capsule")
_MATERIAL_PARTS = frozenset(("color", "texture"))


def extra(elem: Element) -> Extra:
    """``elem`` kept verbatim."""
    tag = elem.tag
    if tag[0] == "{":
        local = etree.QName(elem).localname
        tag = f"{elem.prefix}:{local}" if elem.prefix else local
    return Extra(tag, etree.tostring(elem, encoding="unicode", with_tail=False), elem.sourceline or 0)


def children(elem: Element) -> Iterator:
    """The element children of ``elem`` (comments, processing instructions and entities skipped)."""
    return elem.iterchildren(etree.Element)


# The readers iterate ``for child in elem[:]``: every child node, as ``iter(elem)`` gives them (a slice is
# built in one call, much cheaper than lxml's child iterator), and dispatch on ``child.tag``, which is a
# str for elements only (comments, processing instructions and entities have a factory function as their
# tag): known tags are str, so only the fallback branch needs the ``type(tag) is str`` test.


def singletons(elem: Element, known: frozenset[str], what: str, report: Report,
               extras: list[Extra]) -> dict[str, Element]:
    """Children of ``elem`` by tag for tags that may appear once; unknown children go to ``extras``.

    A repeated known child is a repairable problem (the first one is used, as urdfdom does).
    """
    found: dict[str, object] = {}
    for child in elem[:]:
        tag = child.tag
        if tag in known:
            if tag in found:
                repeated(child, found[tag], what, report)
            else:
                found[tag] = child
        elif type(tag) is str:
            extras.append(extra(child))
    return found


def parts(elem: Element, tags: tuple[str, ...], what: str, report: Report, extras: list[Extra]) -> list:
    """As :func:`singletons` for a few known tags, in one pass without a dict: the first child of each
    tag of ``tags`` (None where there is none), in the order of ``tags``."""
    found: list = [None] * len(tags)
    for child in elem[:]:
        tag = child.tag
        if tag in tags:
            i = tags.index(tag)
            if found[i] is None:
                found[i] = child
            else:
                repeated(child, found[i], what, report)
        elif type(tag) is str:
            extras.append(extra(child))
    return found


def repeated(child: Element, first: Element, what: str, report: Report) -> None:
    """Report ``child``, a second element of the tag of ``first`` in ``what`` (repairable: it is ignored)."""
    report.repair(child.sourceline, f"{what} has a second <{child.tag}> (the first is at line "
                  f"{first.sourceline})", "the second is ignored")


_ZERO3 = (0.0, 0.0, 0.0)


def read_origin(elem: Element, report: Report) -> Origin:
    """``<origin xyz rpy>`` or ``<origin xyz quat_xyzw>``; ``elem=None`` gives the identity."""
    if elem is None:
        return IDENTITY
    xyz = report.floats(elem, "xyz", 3, _ZERO3)
    rpy = report.floats(elem, "rpy", 3, _ZERO3)
    if elem.get("quat_xyzw") is not None and report.version < (1, 1):  # as urdfdom (its PR #235)
        report.warn(elem.sourceline, 'origin quat_xyzw ignored: it exists from URDF version 1.1 and this document '
                                     'is version 1.0 (give <robot version="1.1"> to use it); rpy used')
    elif elem.get("quat_xyzw") is not None:
        if elem.get("rpy") is not None:
            report.error(elem.sourceline, "origin has both rpy and quat_xyzw; give one of them")
        quat = report.floats(elem, "quat_xyzw", 4, None)
        if quat is not None:
            rpy = _rpy_from_quat_xyzw(quat, elem, report)
    return Origin(xyz, rpy, elem.sourceline or 0)  # type: ignore[arg-type]


def _rpy_from_quat_xyzw(quat: tuple[float, ...], elem: Element, report: Report) -> tuple[float, float, float]:
    """(roll, pitch, yaw) with R(q) = Rz(yaw) Ry(pitch) Rx(roll); the quaternion is normalised first,
    and the gimbal-lock rule is the library's (``kinetree.spatial.matrix_to_rpy``)."""
    import numpy as np

    from kinetree.spatial import matrix_to_rpy, quat_xyzw_to_matrix

    if not any(quat):
        report.error(elem.sourceline, f'origin quat_xyzw="{elem.get("quat_xyzw")}": expected a non-zero quaternion')
        return (0.0, 0.0, 0.0)
    q = np.array(quat, dtype=float)
    roll, pitch, yaw = matrix_to_rpy(quat_xyzw_to_matrix(q / np.max(np.abs(q))))
    return (float(roll), float(pitch), float(yaw))


def _box(e: Element, r: Report) -> Geometry | None:
    size = r.floats(e, "size", 3, None, "nonneg")
    return None if size is None else Box(size, e.sourceline or 0)  # type: ignore[arg-type]


def _round(kind: type) -> Callable[[object, Report], Geometry | None]:
    def read(e: Element, r: Report) -> Geometry | None:
        radius = r.number(e, "radius", None, "nonneg")
        length = r.number(e, "length", None, "nonneg")
        if radius is None or length is None:
            return None
        return kind(radius, length, e.sourceline or 0)
    return read


def _sphere(e: Element, r: Report) -> Geometry | None:
    radius = r.number(e, "radius", None, "nonneg")
    return None if radius is None else Sphere(radius, e.sourceline or 0)


def _mesh(e: Element, r: Report) -> Geometry | None:
    filename = e.get("filename")
    scale = r.floats(e, "scale", 3, (1.0, 1.0, 1.0))
    if not filename:
        r.error(e.sourceline, "<mesh> has no 'filename' attribute" if filename is None
                else "<mesh> has an empty 'filename' attribute")
        return None
    return Mesh(filename, scale, e.sourceline or 0)  # type: ignore[arg-type]


_SHAPE_READERS = {"box": _box, "cylinder": _round(Cylinder), "capsule": _round(Capsule),
                  "sphere": _sphere, "mesh": _mesh}


def read_geometry(elem: Element, owner: str, line: int, report: Report, extras: list[Extra]) -> Geometry | None:
    """The single shape inside ``<geometry>``; None (with an error) when absent or invalid."""
    if elem is None:
        report.error(line, f"{owner} has no <geometry>")
        return None
    shapes = []
    for child in elem[:]:
        tag = child.tag
        if tag in _SHAPE_READERS:
            shapes.append(child)
        elif type(tag) is str:
            extras.append(extra(child))
    if not shapes:
        report.error(elem.sourceline, f"<geometry> of {owner} has no shape; expected one of "
                     + ", ".join(SHAPES))
        return None
    if len(shapes) > 1:
        report.error(shapes[1].sourceline, f"<geometry> of {owner} has {len(shapes)} shapes "
                     f"(<{shapes[0].tag}> and <{shapes[1].tag}>); expected exactly one")
    return _SHAPE_READERS[shapes[0].tag](shapes[0], report)


def read_material(elem: Element, report: Report, extras: list[Extra], *, top_level: bool) -> Material | None:
    """``<material name>`` with optional ``<color rgba>`` and ``<texture filename>``."""
    name = elem.get("name")  # urdfdom accepts an empty name; only a missing one is an error
    if name is None:
        report.error(elem.sourceline, ("robot-level <material>" if top_level else "<material>")
                     + " has no 'name' attribute")
    parts = singletons(elem, _MATERIAL_PARTS, f"material {name!r}", report, extras)
    color = texture = None
    if "color" in parts:
        c = parts["color"]
        rgba = report.floats(c, "rgba", 4, None)
        if rgba is not None and not all(0.0 <= v <= 1.0 for v in rgba):
            report.error(c.sourceline, f'color rgba="{c.get("rgba")}": expected 4 numbers in [0, 1]')
        # An invalid color is an error (the read fails); the placeholder keeps it a definition, so that
        # no second, misleading "material not defined" error follows.
        color = rgba if rgba is not None else (0.0, 0.0, 0.0, 0.0)
    if "texture" in parts:
        t = parts["texture"]
        texture = t.get("filename") or None  # <texture/> is legal: no texture
    if name is None:
        return None
    return Material(name, color, texture, elem.sourceline or 0)  # type: ignore[arg-type]
