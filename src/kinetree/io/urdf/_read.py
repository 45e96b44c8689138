"""The public readers: safe XML loading, the ``<robot>`` element, strict and lenient modes."""

from __future__ import annotations

import os
import re
from dataclasses import replace
from typing import Sequence, Union

from lxml import etree
from lxml.etree import _Element as Element

from kinetree._errors import Diagnostic, URDFError

from ._checks import MeshCheck, MeshSeverity, check_meshes, check_mimics, check_reach, check_tree, resolve_materials
from ._elements import extra, read_material
from ._joint import read_joint
from ._link import read_link
from ._report import Report
from ._resolve import base_dir_of_file
from ._types import Extra, Material, UrdfLink, UrdfRobot

__all__ = ["check_urdf", "check_urdf_string", "parse_urdf_string", "read_urdf", "read_urdf_element"]

PathLike = Union[str, "os.PathLike[str]"]
DEFAULT_MAX_BYTES = 64 * 2**20
_VERSION = re.compile(r"(\d+)\.(\d+)\Z")
#: the newest minor version of URDF 1.x that urdfdom defines (1.1 added <origin quat_xyzw>, 1.2 nothing kinetree reads)
SPEC_MINOR = 2



def read_urdf(source: PathLike, *, strict: bool = True, max_bytes: int = DEFAULT_MAX_BYTES) -> UrdfRobot:
    """Read the URDF file at ``source`` (str or path) into typed data; never opens mesh files.

    Diagnostics name the file as given. A file larger than ``max_bytes`` is refused before parsing.
    Raises ``URDFError`` (all diagnostics, errors first); ``OSError`` when the file cannot be read.

    Strict mode (the default) collects every problem and raises ``URDFError`` if any is an error. With
    ``strict=False`` these repairable problems become warnings (kept in ``UrdfRobot.diagnostics``) and are
    repaired deterministically:

    * revolute/prismatic joint without ``<limit>`` -> ``UrdfLimit(0, 0, 0, 0)`` (as urdfdom);
    * ``<limit>`` without ``effort`` or ``velocity``, ``<safety_controller>`` without ``k_velocity`` -> 0;
    * ``<inertial>`` without ``<mass>`` (or its ``value``) or ``<inertia>``, an ``<inertia>`` without some of
      ``ixx … izz`` -> 0 (no kinematic effect; other readers load such files, sdformat's own tests have them);
    * ``<mimic>`` naming an unknown joint or following a fixed/planar/floating joint -> the mimic is
      removed; the joint stays an independent joint (no joint is ever dropped);
    * a repeated ``<origin>``/``<limit>``/``<inertial>``/... inside one element -> the first is used;
    * a repeated robot-level material -> the first definition is used.

    Warnings in both modes (the kinematics do not change): a ``<mimic>`` on a fixed, planar or floating
    joint (kept in the data, ignored by the model); a visual naming an undefined material (no color).

    Everything else (XML errors, entities, duplicates, cycles, two parents, several roots, missing links,
    unknown joint types, bad or non-finite numbers, negative sizes or mass, lower > upper, mimic loops, a
    missing name/parent/child/geometry) is an error in both modes.
    """
    file = os.fspath(source)
    report = Report(file, strict)
    data = _read_bytes(file, max_bytes, report)
    return _result(_parse(data, report, None) if data is not None else None, report)


def parse_urdf_string(text: str | bytes, *, filename: str = "<string>", strict: bool = True,
                      max_bytes: int = DEFAULT_MAX_BYTES) -> UrdfRobot:
    """Read URDF text (``str``, or ``bytes`` honouring the XML encoding declaration); see ``read_urdf``."""
    report = Report(filename, strict)
    data, encoding = _as_bytes(text, report)
    if data is None or not _size_ok(len(data), max_bytes, report):
        raise URDFError(report.sorted())
    return _result(_parse(data, report, encoding), report)


def check_urdf(source: PathLike, *, strict: bool = True, max_bytes: int = DEFAULT_MAX_BYTES,
               package_roots: Sequence[PathLike] = (), meshes: MeshSeverity = "warning") -> tuple[Diagnostic, ...]:
    """Every diagnostic for the file at ``source``, errors first, without raising (for ``kinetree check``).

    XML syntax errors and an unreadable file are reported as diagnostics too. So is each ``<mesh
    filename>`` naming no file that ``view``/``render`` would find (:func:`resolve_mesh_path` with
    ``package_roots``, then ``$ROS_PACKAGE_PATH``; relative paths from the file's folder), at its line:
    ``meshes`` is ``"warning"`` (the default), ``"error"`` or ``"ignore"``. Mesh files are never opened.
    """
    file = os.fspath(source)
    mesh_check = MeshCheck.of(package_roots, None, meshes)
    report = Report(file, strict)
    try:
        data = _read_bytes(file, max_bytes, report)
    except OSError as exc:
        report.error(0, f"cannot read the file: {exc.strerror or exc}")
        return report.sorted()
    if data is not None:
        _parse(data, report, None, mesh_check._replace(base_dir=base_dir_of_file(file)))
    return report.sorted()


def check_urdf_string(text: str | bytes, *, filename: str = "<string>", strict: bool = True,
                      max_bytes: int = DEFAULT_MAX_BYTES, package_roots: Sequence[PathLike] = (),
                      base_dir: PathLike | None = None, meshes: MeshSeverity = "warning") -> tuple[Diagnostic, ...]:
    """Every diagnostic for URDF text, errors first, without raising; meshes as ``check_urdf``, relative
    paths from ``base_dir`` (without one they cannot be checked and are not reported)."""
    mesh_check = MeshCheck.of(package_roots, base_dir, meshes)
    report = Report(filename, strict)
    data, encoding = _as_bytes(text, report)
    if data is not None and _size_ok(len(data), max_bytes, report):
        _parse(data, report, encoding, mesh_check)
    return report.sorted()


def read_urdf_element(root: Element, *, filename: str, strict: bool = True) -> UrdfRobot:
    """Read an lxml ``<robot>`` element built in code (its ``sourceline`` values become the lines of the
    diagnostics), with exactly the checks of ``read_urdf``; raises ``URDFError``."""
    report = Report(filename, strict)
    return _result(_read_robot(root, report), report)


def _result(robot: UrdfRobot | None, report: Report) -> UrdfRobot:
    if robot is None or report.has_errors:
        raise URDFError(report.sorted())
    return robot


def _as_bytes(text: str | bytes, report: Report) -> tuple[bytes | None, str | None]:
    """UTF-8 bytes of ``text`` (a str: the parser then ignores any encoding declaration); None, with the
    error at its line in ``report``, for a str holding a lone surrogate (not a character: no encoding has it)."""
    if isinstance(text, str):
        try:
            return text.encode("utf-8"), "utf-8"
        except UnicodeEncodeError as e:
            line = text.count("\n", 0, e.start) + 1
            column = e.start - (text.rfind("\n", 0, e.start) + 1) + 1
            report.error(line, f"the text holds a lone surrogate U+{ord(text[e.start]):04X} at column {column}: not a "
                               "Unicode character (a str decoded with errors='surrogateescape'?); give bytes, or "
                               "valid text", column)
            return None, None
    return bytes(text), None


def _size_ok(size: int, max_bytes: int, report: Report) -> bool:
    if size > max_bytes:
        report.error(0, f"the document is {size} bytes, more than max_bytes={max_bytes}; refusing to parse it")
        return False
    return True


def _read_bytes(file: str, max_bytes: int, report: Report) -> bytes | None:
    size = os.stat(file).st_size
    if not _size_ok(size, max_bytes, report):
        return None
    with open(file, "rb") as stream:
        # at most max_bytes + 1 bytes; read(max_bytes + 1) would allocate that much (64 MiB) every time
        data = stream.read(size + 1)
        if len(data) > size:  # it grew since stat (or stat does not know its size): read on, to the limit
            data += stream.read(max_bytes + 1 - len(data))
    return data if _size_ok(len(data), max_bytes, report) else None


_COMMENT = re.compile(rb"<!--.*?(?:-->|\Z)", re.DOTALL)
_ELEMENT = re.compile(rb"<[A-Za-z_:]")


def _entity_index(data: bytes) -> int:
    """Where the prolog (before the root element, comments blanked out) declares an entity; −1: nowhere.
    The text ``<!ENTITY`` in a comment, an attribute or the body is not a declaration."""
    cleaned = _COMMENT.sub(lambda m: b" " * len(m.group()), data)
    start = _ELEMENT.search(cleaned)
    return cleaned.find(b"<!ENTITY", 0, start.start() if start else len(cleaned))


def _entity_line(data: bytes) -> int:
    index = _entity_index(data)
    return data.count(b"\n", 0, index) + 1 if index >= 0 else 1


def _load(data: bytes, report: Report, encoding: str | None) -> Element | None:
    """The root element, or None with the error reported. Entities are never expanded nor fetched."""
    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False, dtd_validation=False,
                             huge_tree=False, remove_comments=False, encoding=encoding)
    entity_message = "entity declarations are not allowed (<!DOCTYPE> with <!ENTITY>)"
    try:
        root = etree.fromstring(data, parser)
    except etree.XMLSyntaxError as exc:
        if _entity_index(data) >= 0:
            report.error(_entity_line(data), entity_message)
        position = getattr(exc, "position", None) or (exc.lineno, 0)
        report.error(exc.lineno, f"XML syntax error: {exc.msg}", position[1] or 0)
        return None
    if root is None:
        report.error(1, "XML syntax error: the document is empty")
        return None
    dtd = root.getroottree().docinfo.internalDTD
    if dtd is not None and (_entity_index(data) >= 0 or any(True for _ in dtd.iterentities())):
        report.error(_entity_line(data), entity_message)
        return None
    return root


#: libxml2 (through lxml) records source lines in 16 bits: later lines all read as this one.
MAX_LINE = 65535


def _parse(data: bytes, report: Report, encoding: str | None, meshes: MeshCheck | None = None) -> UrdfRobot | None:
    root = _load(data, report, encoding)
    if root is None:
        return None
    if root.tag != "robot":
        report.error(root.sourceline, f"the root element is <{root.tag}>; expected <robot>")
        return None
    robot = _read_robot(root, report, meshes)
    if any(d.line >= MAX_LINE for d in report.items):
        report.warn(0, f"lines past {MAX_LINE} are all reported as line {MAX_LINE} (a limit of the XML parser)")
        if robot is not None:
            robot = replace(robot, diagnostics=report.sorted())
    return robot


def _read_robot(root: Element, report: Report, meshes: MeshCheck | None = None) -> UrdfRobot | None:
    name = report.name(root, "name", "<robot>")
    version = root.get("version", "1.0")
    match = _VERSION.match(version.strip())
    if match is None:
        report.error(root.sourceline, f'robot version="{version}": expected "major.minor", e.g. "1.0"')
    elif match.group(1) != "1":
        report.error(root.sourceline, f'robot version="{version}": unsupported; versions 1.x are supported')
    else:
        report.version = (1, int(match.group(2)))
        if report.version[1] > SPEC_MINOR:
            report.warn(root.sourceline, f'robot version="{version}": newer than the versions the URDF '
                                         f'specification defines (1.0 to 1.{SPEC_MINOR}); read as 1.{SPEC_MINOR}')
    links: list[UrdfLink] = []
    reads = []
    materials: list[Material] = []
    extras: list[Extra] = []
    unnamed_links = 0
    for child in root[:]:  # every node: see _elements
        tag = child.tag
        if tag == "link":
            link = read_link(child, report)
            if link is not None:
                links.append(link)
            else:
                unnamed_links += 1
        elif tag == "joint":
            reads.append(read_joint(child, report))
        elif tag == "material":
            material = read_material(child, report, extras, top_level=True)
            if material is not None:
                materials.append(material)
        elif type(tag) is str:
            extras.append(extra(child))
    tree_root = check_tree(links, reads, root.sourceline or 0, report, unnamed_links=unnamed_links)
    joints = check_mimics([read.joint for read in reads], report)
    if tree_root is not None and not report.has_errors:  # a valid tree, valid mimics: representable?
        check_reach(joints, tree_root, report)
    resolved, links = resolve_materials(materials, links, report)
    if meshes is not None:  # check_urdf only: reading never looks at mesh files
        check_meshes(links, meshes, report)
    if report.has_errors or name is None:
        return None
    return UrdfRobot(name, tuple(links), tuple(joints), resolved, tuple(extras), version, report.file,
                     report.sorted())
