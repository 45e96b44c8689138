"""Finding the file a ``<mesh filename>`` or ``<texture filename>`` names, without ever using the network;
saying where it was looked for when it is not found (``kinetree check``, ``view`` and ``render`` alike)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Sequence, Union
from urllib.parse import unquote, urlsplit

__all__ = ["base_dir_of_file", "find_package", "missing_mesh_message", "resolve_mesh_path"]

#: how diagnostics name xacro output (``kinetree._load``): the file named before it is the xacro file
XACRO_SUFFIX = " (as expanded by xacro)"

PathLike = Union[str, "os.PathLike[str]"]


def _file_path(path: str) -> Path:
    """The local path of a ``file://`` URI's path part: ``/C:/m.stl`` → ``C:\\m.stl`` on Windows, unquoted."""
    from urllib.request import url2pathname  # (a heavy import: only for file:// URIs)

    return Path(url2pathname(path))


def resolve_mesh_path(uri: str, *, package_roots: Sequence[PathLike] = (),
                      base_dir: PathLike | None = None) -> Path | None:
    """The existing file ``uri`` names, or None; never reads the file and never uses the network.

    * ``package://pkg/rest``: ``root/pkg/rest`` (or ``root/rest`` when ``root`` is itself named ``pkg``) for
      each root in ``package_roots``, then in ``$ROS_PACKAGE_PATH``; the first existing file wins.
    * ``file:///abs/path`` and plain absolute paths: only when the file lies inside one of those roots or
      inside ``base_dir``.
    * relative paths: against ``base_dir`` (None without one).
    * any other scheme (``http://``, ``https://``, …): None.

    The result is resolved (symlinks followed); a path that escapes its root with ``..`` or a symlink is refused.
    """
    roots = _search_roots(package_roots)
    if uri.startswith("package://"):
        # "package:///pkg/rest" (three slashes, as some real files write it) means "package://pkg/rest"
        package, _, rest = uri[len("package://"):].lstrip("/").partition("/")
        if not package or not rest:
            return None
        for root in roots:
            for package_dir in ((root / package,) + ((root,) if root.name == package else ())):
                found = _inside(package_dir / unquote(rest), package_dir)
                if found is not None:
                    return found
        return None
    allowed = roots + ([Path(base_dir)] if base_dir is not None else [])
    if uri.startswith("file://"):
        parts = urlsplit(uri)
        if parts.netloc not in ("", "localhost"):
            return None
        return _in_any(_file_path(parts.path), allowed)
    if "://" in uri:
        return None
    path = Path(uri)
    if path.is_absolute():
        return _in_any(path, allowed)
    if base_dir is None:
        return None
    candidate = (Path(base_dir) / path).resolve()
    return candidate if candidate.is_file() else None


def _search_roots(package_roots: Sequence[PathLike]) -> list[Path]:
    """The caller's roots, then the entries of ``$ROS_PACKAGE_PATH``."""
    roots = [Path(root).expanduser() for root in package_roots]  # "~/ws/src" as a shell would
    ros_path = os.environ.get("ROS_PACKAGE_PATH")
    if ros_path:
        roots += [Path(entry).expanduser() for entry in ros_path.split(os.pathsep) if entry]
    return roots


def find_package(package: str, package_roots: Sequence[PathLike] = ()) -> Path | None:
    """The folder of ROS package ``package``: ``root/package``, or a root itself named ``package``, for
    each root in ``package_roots`` then ``$ROS_PACKAGE_PATH``; None when no root has it."""
    if not package or "/" in package or package in (".", ".."):
        return None
    for root in _search_roots(package_roots):
        for candidate in (root / package, root):
            if candidate.name == package and candidate.is_dir():
                return candidate.resolve()
    return None


def _inside(candidate: Path, root: Path) -> Path | None:
    try:
        resolved = candidate.resolve()
        root_resolved = root.resolve()
    except (OSError, RuntimeError):
        return None
    if resolved.is_relative_to(root_resolved) and resolved.is_file():
        return resolved
    return None


def _in_any(path: Path, roots: Sequence[Path]) -> Path | None:
    for root in roots:
        found = _inside(path, root)
        if found is not None:
            return found
    return None


def base_dir_of_file(file: str | None) -> Path | None:
    """The folder relative mesh paths start from for a description read from ``file`` (a diagnostics file
    name: a path, a xacro file's ``"… (as expanded by xacro)"``, or ``"<string>"``); None when it is no file."""
    if not file or file.startswith("<"):
        return None
    path = Path(file.removesuffix(XACRO_SUFFIX))
    return path.resolve().parent if path.is_file() else None


def _listed(paths: Sequence[Path]) -> str:
    return ", ".join(str(p) for p in paths)


def missing_mesh_message(uri: str, *, package_roots: Sequence[PathLike] = (),
                         base_dir: PathLike | None = None) -> str:
    """Why ``resolve_mesh_path(uri, …)`` found nothing, for a warning: ``mesh 'uri' not found (searched:
    …)``, with the roots or the folder searched and, for a package no root holds, how to give one."""
    roots = _search_roots(package_roots)
    what = f"mesh {uri!r}"
    if uri.startswith("package://"):
        package, _, rest = uri[len("package://"):].lstrip("/").partition("/")
        if not package or not rest:
            return f"{what} names no file: expected package://PACKAGE/PATH"
        homes = [d for root in roots for d in (root / package, root) if d.name == package and d.is_dir()]
        if homes:
            return f"{what} not found: package {package!r} has no {unquote(rest)!r} (searched: {_listed(homes)})"
        searched = _listed(roots) if roots else "no package roots given, $ROS_PACKAGE_PATH not set"
        return (f"{what} not found (searched: {searched}); hint: --package-root DIR (Python: "
                f"package_roots=[DIR]) with DIR the folder holding package {package!r}")
    allowed = roots + ([Path(base_dir)] if base_dir is not None else [])
    if uri.startswith("file://") or ("://" not in uri and Path(uri).is_absolute()):
        parts = urlsplit(uri)
        if uri.startswith("file://") and parts.netloc not in ("", "localhost"):
            return f"{what} is on host {parts.netloc!r}: only local files are read"
        path = _file_path(parts.path) if uri.startswith("file://") else Path(uri)
        if path.is_file():
            inside = _listed(allowed) if allowed else "none given"
            return (f"{what} lies outside the package roots and the description's folder ({inside}); "
                    "files are read inside those only: give its folder with --package-root DIR")
        return f"{what} not found (searched: {path})"
    if "://" in uri:
        return f"{what} is not read: only package://, file:// and file paths are (kinetree never uses the network)"
    if base_dir is None:
        return f"{what} is relative, and the description was not read from a file (no folder to start from)"
    return f"{what} not found (searched: {Path(base_dir) / uri})"
