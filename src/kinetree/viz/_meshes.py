"""Loading ``<mesh filename>`` files (STL, DAE, OBJ, … through trimesh) for drawing, never failing.

A file that cannot be found or read becomes a placeholder with a warning; a huge one is decimated.
Files are found with :func:`kinetree.io.urdf.resolve_mesh_path`, as ``kinetree check`` looks for them, and
a missing one is described in the same words.
"""

from __future__ import annotations

import importlib.util
import io
import os
import threading
from pathlib import Path
from typing import NamedTuple, Sequence

import numpy as np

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
            except _NeedsPycollada as e:
                return LoadedMesh(placeholder_mesh(), None, path, f"mesh {uri!r} ({path}): {e}")
            except Exception as e:  # trimesh raises many kinds (ValueError, KeyError, ImportError, …)
                return LoadedMesh(placeholder_mesh(), None, path,
                                  f"mesh {uri!r} ({path}) could not be read: {type(e).__name__}: {e}")
            with self._lock:
                self._cache[key] = cached
        return LoadedMesh(cached[0], cached[1], path, None)


def _read(path: Path, max_faces: int) -> tuple[TriangleMesh, tuple[float, float, float, float] | None]:
    stl = _read_binary_stl(path) if path.suffix.lower() == ".stl" else None
    if stl is not None:  # the common case, read without importing trimesh
        return decimate(stl, max_faces), None
    dae = path.suffix.lower() == ".dae"
    if dae and importlib.util.find_spec("collada") is None:
        raise _NeedsPycollada("reading COLLADA (.dae) needs pycollada: pip install pycollada "
                              '(part of pip install "kinetree[view]")')
    import trimesh

    loaded = _one_mesh(trimesh.load(str(path), force="mesh", process=False))
    if loaded is None and dae:  # pycollada drops a geometry whose material has a broken reference
        loaded = _one_mesh(trimesh.load(io.BytesIO(_without_materials(path)), file_type="dae", force="mesh",
                                        process=False))
    if loaded is None:
        raise ValueError("no triangles in the file")
    rgba = _main_color(loaded)
    mesh = TriangleMesh(np.asarray(loaded.vertices, dtype=float), np.asarray(loaded.faces, dtype=np.int64))
    return decimate(mesh, max_faces), rgba


class _NeedsPycollada(ImportError):
    """A .dae file and no pycollada: the message says what to install."""


def _one_mesh(loaded):  # noqa: ANN001, ANN202 - what trimesh.load returns
    """``loaded`` as one ``trimesh.Trimesh`` with triangles (a scene's geometries concatenated in the scene's
    frame), or None when it has none."""
    import trimesh

    if isinstance(loaded, trimesh.Scene):
        if not loaded.geometry:
            return None
        loaded = loaded.to_geometry() if hasattr(loaded, "to_geometry") else loaded.dump(concatenate=True)
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        return None
    return loaded


def _without_materials(path: Path) -> bytes:
    """The COLLADA document at ``path`` without its ``<bind_material>`` elements: pycollada skips an
    ``<instance_geometry>`` whose material it cannot resolve (anymal_b's foot names a texture surface that
    is not there), so the triangles are read without materials (drawn in the URDF's or the default colour)."""
    from lxml import etree

    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False, huge_tree=True)
    root = etree.parse(str(path), parser).getroot()
    for bind in root.iter("{*}bind_material"):
        bind.getparent().remove(bind)
    return etree.tostring(root)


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


def _main_color(mesh) -> tuple[float, float, float, float] | None:  # noqa: ANN001 - a trimesh.Trimesh
    """The file's own colour (DAE/OBJ materials), when it has one that is not trimesh's default."""
    try:
        visual = mesh.visual
        if visual.kind is None:
            return None
        if visual.kind == "texture":
            color = visual.material.main_color
        else:
            color = visual.main_color
        rgba = tuple(float(c) / 255.0 for c in np.asarray(color).reshape(-1)[:4])
    except Exception:  # a visual trimesh cannot summarise: fall back to the URDF's or default colour
        return None
    return rgba if len(rgba) == 4 else None
