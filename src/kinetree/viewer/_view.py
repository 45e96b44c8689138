"""``view(robot)``: serve a robot in the browser and print where (blocking outside Jupyter)."""

from __future__ import annotations

import os
import sys
import time
from typing import TYPE_CHECKING, Any, Sequence

from kinetree.viewer._reload import ModelSource
from kinetree.viewer._server import Viewer

if TYPE_CHECKING:
    from kinetree.model import Robot

__all__ = ["view"]


def view(robot: Robot, *, host: str = "127.0.0.1", port: int = 8080, block: bool | None = None,
         package_roots: Sequence[str | os.PathLike[str]] = (), strict: bool = True,
         args: dict[str, object] | None = None, scene: Any = None,
         srdf: str | os.PathLike[str] | None = None) -> Viewer:
    """Show ``robot`` in the browser: a :class:`~kinetree.Robot`, or a path / bundled robot name, which is
    then watched and reloaded when it changes. Prints the URL. ``block`` (default: unless in Jupyter)
    serves until Ctrl-C; otherwise returns the running :class:`Viewer`. ``scene``, ``srdf``: obstacles
    and collision checks (:class:`Viewer`)."""
    from kinetree.model import Robot

    if not isinstance(robot, (Robot, ModelSource)):
        from kinetree._load import resolve_source

        robot = ModelSource(resolve_source(robot), strict, dict(args or {}), tuple(str(r) for r in package_roots))
    viewer = Viewer(robot, host=host, port=port, package_roots=package_roots, scene=scene, srdf=srdf)
    print(f"kinetree: viewing at {viewer.url}", flush=True)
    if block is None:
        block = "ipykernel" not in sys.modules
    if block:
        try:
            while True:
                time.sleep(1.0)
        except KeyboardInterrupt:
            pass
        finally:
            viewer.close()
    return viewer

