"""See a robot in the browser: ``view(robot)`` (the ``view`` extra: viser, trimesh) serves it with a slider
per joint coordinate, collision and frame toggles and the selected link's pose; a file (a
:class:`ModelSource`) is watched and reloaded when it changes, keeping the last good robot and showing a
broken edit's diagnostics. A picture file without a browser: :func:`kinetree.viz.render`.

The pure core, tested without a server, lives in private modules: the scene (:mod:`kinetree.viz`, which
draws the same scene), the sliders, the pose readout and the reloader.
Names are imported on first use: ``import kinetree.viewer`` loads neither viser nor trimesh nor numpy.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from kinetree._lazy import lazy_exports

__all__ = ["ModelSource", "Viewer", "view"]

_LAZY = {
    "ModelSource": "kinetree.viewer._reload",
    "Viewer": "kinetree.viewer._server",
    "view": "kinetree.viewer._view",
}

if TYPE_CHECKING:
    from kinetree.viewer._reload import ModelSource
    from kinetree.viewer._server import Viewer
    from kinetree.viewer._view import view


__getattr__, __dir__ = lazy_exports(__name__, _LAZY)
