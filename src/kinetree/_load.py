"""``kinetree.load``: one entry point for every robot source."""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Mapping, Sequence

from kinetree._errors import Diagnostic, KinetreeError, did_you_mean
from kinetree.model import Robot
from kinetree.robots import BUNDLED, bundled_path

if TYPE_CHECKING:
    from kinetree.io.urdf import UrdfRobot

__all__ = ["check_description", "load", "read_description", "resolve_source"]

PathLike = str | os.PathLike[str]


def resolve_source(source: PathLike) -> Path:
    """The file behind ``source``: a bundled robot name or a path to an existing file."""
    text = os.fspath(source)
    if text in BUNDLED:
        return bundled_path(text)
    path = Path(text)
    if path.is_file():
        return path
    if path.exists():
        raise KinetreeError(f"{text}: not a file")
    names = ", ".join(BUNDLED)
    raise KinetreeError(f"{text}: no such file, and not a bundled robot (bundled robots are: {names})"
                        + did_you_mean(text, BUNDLED))


def _is_xacro(path: Path) -> bool:
    return path.suffix == ".xacro"


def read_description(source: PathLike, *, strict: bool = True, args: Mapping[str, object] | None = None,
                     package_roots: Sequence[PathLike] = ()) -> UrdfRobot:
    """The URDF data of a URDF or xacro file (or bundled robot); raises ``URDFError``/``XacroError``."""
    from kinetree.io import expand_xacro, parse_urdf_string, read_urdf

    path = resolve_source(source)
    if path.suffix == ".toml":
        from kinetree.io._dh import load_dh

        return load_dh(path).source
    if not _is_xacro(path):
        if args:
            raise KinetreeError(f"{path}: args={dict(args)!r} apply to .xacro files only")
        return read_urdf(path, strict=strict)
    text, _ = expand_xacro(path, args=args, package_roots=package_roots)
    return parse_urdf_string(text, filename=f"{path} (as expanded by xacro)", strict=strict)


def check_description(source: PathLike, *, strict: bool = True, args: Mapping[str, object] | None = None,
                      package_roots: Sequence[PathLike] = (), meshes: str = "warning") -> tuple[Diagnostic, ...]:
    """Every diagnostic of a URDF or xacro file, errors first, without raising on bad content.

    ``package_roots`` serve ``$(find pkg)`` and ``package://`` meshes alike; each mesh file that cannot be
    found is a ``meshes`` diagnostic (``"warning"``, ``"error"`` or ``"ignore"``: see ``check_urdf``),
    relative paths from the folder of the URDF or xacro file.
    """
    from kinetree.io import check_urdf, check_urdf_string, expand_xacro
    from kinetree.io.urdf._checks import MeshCheck

    MeshCheck.of(package_roots, None, meshes)  # a bad value is an error before any work
    path = resolve_source(source)
    if path.suffix == ".toml":
        from kinetree.io import DHError
        from kinetree.io._dh import load_dh

        try:
            load_dh(path)
        except (DHError, KinetreeError) as e:
            return (Diagnostic(str(path), 0, "error", str(e)),)
        return ()
    if not _is_xacro(path):
        return check_urdf(path, strict=strict, package_roots=package_roots, meshes=meshes)  # type: ignore[arg-type]
    text, warnings = expand_xacro(path, args=args, package_roots=package_roots)
    found = check_urdf_string(text, filename=f"{path} (as expanded by xacro)", strict=strict,
                              package_roots=package_roots, base_dir=path.resolve().parent,
                              meshes=meshes)  # type: ignore[arg-type]
    return found + warnings


def load(source: PathLike | Robot, *, strict: bool = True, args: Mapping[str, object] | None = None,
         package_roots: Sequence[PathLike] = ()) -> Robot:
    """Load a robot from a file or a bundled name: the one way for files.

    Args:
        source: a URDF, ``.xacro`` or DH-table ``.toml`` file, or a bundled robot name (``kinetree list``); a
            :class:`Robot` is returned as it is.
        strict: reject every diagnostic of docs/conventions.md with ``file:line`` (default); False repairs what
            can be repaired and keeps the warnings on ``robot.source``.
        args: xacro arguments (``<xacro:arg>``); ``.xacro`` files only.
        package_roots: folders where ``$(find pkg)`` and ``package://`` look for packages (then
            ``$ROS_PACKAGE_PATH``).

    Returns:
        The immutable :class:`Robot`.

    Raises:
        URDFError: the file's problems, each a ``Diagnostic`` at ``file:line``.
        XacroError: xacro could not expand the file.
        KinetreeError: no such file and no bundled robot of that name (with a did-you-mean).
    """
    if isinstance(source, Robot):
        return source
    from kinetree.io._dh import load_dh
    from kinetree.io._robot_from_urdf import robot_from_urdf

    path = resolve_source(source)
    if path.suffix == ".toml":  # a DH table builds its robot itself
        return load_dh(path)
    return robot_from_urdf(read_description(path, strict=strict, args=args, package_roots=package_roots))
