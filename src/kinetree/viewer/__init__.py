"""See a robot in the browser: ``view`` (the ``view`` extra: viser, trimesh), over a pure core that tests
run without a server. A picture file without a browser: :func:`kinetree.viz.render`.

The core: :func:`build_scene` (each link's visual/collision primitives and meshes with their poses and
colours; missing meshes become placeholders; it lives in :mod:`kinetree.viz`, which draws the same scene),
:func:`slider_specs` and :func:`configuration_from_sliders`
(one slider per joint coordinate within its limits), :func:`format_pose` (the selected link's readout),
and :class:`Reloader` (live reload that keeps the last good robot and turns errors into diagnostics).
Names are imported on first use: ``import kinetree.viewer`` loads neither viser nor trimesh nor numpy.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from kinetree._lazy import lazy_exports

__all__ = [
    "LoadedMesh",
    "MeshLoader",
    "ModelSource",
    "ReloadEvent",
    "Reloader",
    "Scene",
    "SceneGeometry",
    "SliderSpec",
    "TriangleMesh",
    "Viewer",
    "build_scene",
    "carry_over_values",
    "configuration_from_sliders",
    "decimate",
    "diagnostics_text",
    "format_pose",
    "slider_specs",
    "view",
    "watched_files",
]

_LAZY = {
    "LoadedMesh": "kinetree.viz._meshes",
    "MeshLoader": "kinetree.viz._meshes",
    "ModelSource": "kinetree.viewer._reload",
    "ReloadEvent": "kinetree.viewer._reload",
    "Reloader": "kinetree.viewer._reload",
    "diagnostics_text": "kinetree.viewer._reload",
    "watched_files": "kinetree.viewer._reload",
    "Scene": "kinetree.viz._scene",
    "SceneGeometry": "kinetree.viz._scene",
    "build_scene": "kinetree.viz._scene",
    "SliderSpec": "kinetree.viewer._sliders",
    "carry_over_values": "kinetree.viewer._sliders",
    "configuration_from_sliders": "kinetree.viewer._sliders",
    "slider_specs": "kinetree.viewer._sliders",
    "TriangleMesh": "kinetree.viz._shapes",
    "decimate": "kinetree.viz._shapes",
    "format_pose": "kinetree.viewer._readout",
    "Viewer": "kinetree.viewer._server",
    "view": "kinetree.viewer._server",
}

if TYPE_CHECKING:
    from kinetree.viz._meshes import LoadedMesh, MeshLoader
    from kinetree.viewer._readout import format_pose
    from kinetree.viewer._reload import ModelSource, ReloadEvent, Reloader, diagnostics_text, watched_files
    from kinetree.viz._scene import Scene, SceneGeometry, build_scene
    from kinetree.viewer._server import Viewer, view
    from kinetree.viz._shapes import TriangleMesh, decimate
    from kinetree.viewer._sliders import SliderSpec, carry_over_values, configuration_from_sliders, slider_specs


__getattr__, __dir__ = lazy_exports(__name__, _LAZY)
