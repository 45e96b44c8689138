"""Reading mesh files (STL, OBJ, DAE, … through trimesh) exactly as they are: every triangle in the file's own
frame, with the file's own colour. The viewer decimates what it draws; the collision checks take it whole.
"""

from __future__ import annotations

import importlib.util
import io
from pathlib import Path

import numpy as np

__all__ = ["NeedsPycollada", "read_mesh_file"]


def read_mesh_file(path: Path, *, extra: str = "view") -> tuple[np.ndarray, np.ndarray,
                                                                 tuple[float, float, float, float] | None]:
    """``(vertices (n, 3), faces (m, 3), rgba or None)`` of every triangle of the mesh file ``path`` (a scene's
    geometries concatenated in the scene's frame); :class:`NeedsPycollada` for a .dae without pycollada
    (naming ``kinetree[extra]``), ValueError for a file without triangles, trimesh's own errors otherwise."""
    path = Path(path)
    dae = path.suffix.lower() == ".dae"
    if dae and importlib.util.find_spec("collada") is None:
        raise NeedsPycollada("reading COLLADA (.dae) needs pycollada: pip install pycollada "
                             f'(part of pip install "kinetree[{extra}]")')
    import trimesh

    loaded = _one_mesh(trimesh.load(str(path), force="mesh", process=False))
    if loaded is None and dae:  # pycollada drops a geometry whose material has a broken reference
        loaded = _one_mesh(trimesh.load(io.BytesIO(_without_materials(path)), file_type="dae", force="mesh",
                                        process=False))
    if loaded is None:
        raise ValueError("no triangles in the file")
    return (np.asarray(loaded.vertices, dtype=float), np.asarray(loaded.faces, dtype=np.int64),
            _main_color(loaded))


class NeedsPycollada(ImportError):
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
    except Exception:  # noqa: BLE001 - a visual trimesh cannot summarise: fall back to the URDF's or default colour
        return None
    return rgba if len(rgba) == 4 else None
