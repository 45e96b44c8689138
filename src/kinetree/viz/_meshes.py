"""Loading ``<mesh filename>`` files (STL, DAE, OBJ, … through trimesh) for drawing, never failing.

A file that cannot be found or read becomes a placeholder with a warning; a huge one is decimated.
Files are found with :func:`kinetree.io.urdf.resolve_mesh_path`, as ``kinetree check`` looks for them, and
a missing one is described in the same words.
"""

from __future__ import annotations

import os
import threading
from pathlib import Path
from typing import NamedTuple, Sequence

import numpy as np

from kinetree.io._mesh_files import NeedsPycollada, read_mesh_file
from kinetree.io.urdf._resolve import missing_mesh_message, resolve_mesh_path
from kinetree.viz._shapes import TriangleMesh, decimate, merge_vertices, placeholder_mesh

__all__ = ["LoadedMesh", "MeshLoader"]

#: Faces kept per mesh file: enough to look right, few enough that a humanoid opens at once.
DEFAULT_MAX_FACES = 20_000


class LoadedMesh(NamedTuple):
    """A mesh file as drawn: ``mesh`` in the file's own frame (unscaled), the file's own colour
    ``rgba`` (or None), ``path`` (None when not found) and ``warning`` (None when it loaded)."""

    mesh: TriangleMesh
    rgba: tuple[float, float, float, float] | None
    path: Path | None
    warning: str | None


class MeshLoader:
    """Finds and reads mesh files once each (a cache keyed by the resolved path and file mtime).

    ``package_roots`` and ``base_dir`` are those of :func:`resolve_mesh_path`; ``max_faces`` bounds each
    mesh (vertex-clustering decimation above it).
    """

    def __init__(self, package_roots: Sequence[str | os.PathLike[str]] = (),
                 base_dir: str | os.PathLike[str] | None = None, max_faces: int = DEFAULT_MAX_FACES) -> None:
        self.package_roots = tuple(package_roots)
        self.base_dir = base_dir
        self.max_faces = max_faces
        self._cache: dict[tuple[Path, float], tuple[TriangleMesh, tuple | None]] = {}
        self._lock = threading.Lock()

    def resolve(self, uri: str) -> Path | None:
        """The file ``uri`` names, or None (see :func:`kinetree.io.urdf.resolve_mesh_path`)."""
        return resolve_mesh_path(uri, package_roots=self.package_roots, base_dir=self.base_dir)

    def load(self, uri: str) -> LoadedMesh:
        """The mesh ``uri`` names; a placeholder with a warning when it is missing or unreadable."""
        path = self.resolve(uri)
        if path is None:  # the words of `kinetree check`
            return LoadedMesh(placeholder_mesh(), None, None, missing_mesh_message(
                uri, package_roots=self.package_roots, base_dir=self.base_dir))
        try:
            key = (path, path.stat().st_mtime)
        except OSError as e:
            return LoadedMesh(placeholder_mesh(), None, path, f"mesh {uri!r}: {e.strerror or e}")
        with self._lock:
            cached = self._cache.get(key)
        if cached is None:
            try:
                cached = _read(path, self.max_faces)
            except NeedsPycollada as e:
                return LoadedMesh(placeholder_mesh(), None, path, f"mesh {uri!r} ({path}): {e}")
            except Exception as e:  # noqa: BLE001 - trimesh raises many kinds (ValueError, KeyError, ImportError, …)
                return LoadedMesh(placeholder_mesh(), None, path,
                                  f"mesh {uri!r} ({path}) could not be read: {type(e).__name__}: {e}")
            with self._lock:
                self._cache[key] = cached
        return LoadedMesh(cached[0], cached[1], path, None)


def _read(path: Path, max_faces: int) -> tuple[TriangleMesh, tuple[float, float, float, float] | None]:
    stl = _read_binary_stl(path) if path.suffix.lower() == ".stl" else None
    if stl is not None:  # the common case, read without importing trimesh
        return decimate(stl, max_faces), None
    vertices, faces, rgba = read_mesh_file(path, extra="view")
    return decimate(TriangleMesh(vertices, faces), max_faces), rgba


_STL_RECORD = np.dtype([("normal", "<f4", (3,)), ("vertices", "<f4", (3, 3)), ("attribute", "<u2")])


def _read_binary_stl(path: Path) -> TriangleMesh | None:
    """A binary STL file (80-byte header, uint32 count, 50-byte triangles), or None when the file is
    not one (ASCII STL: trimesh reads it)."""
    data = path.read_bytes()
    if len(data) < 84:
        return None
    count = int(np.frombuffer(data, dtype="<u4", count=1, offset=80)[0])
    if count == 0 or len(data) != 84 + 50 * count:
        return None
    records = np.frombuffer(data, dtype=_STL_RECORD, count=count, offset=84)
    corners = records["vertices"].reshape(-1, 3)
    return merge_vertices(corners, np.arange(3 * count, dtype=np.int64).reshape(-1, 3))
