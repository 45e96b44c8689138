"""The viewer's path player: a planned path's waypoints on a time slider, and a play button.

``PathPlayer(viewer, path)`` adds a "path" folder: the slider runs from waypoint 0 to K − 1 (between two
waypoints, the configuration linearly between them, as the planner's edges run), moving the joint sliders;
"play" runs it from the start in ``seconds`` (a background thread; the sliders stay usable after).
"""

from __future__ import annotations

import threading
import time
from typing import Any

import numpy as np

from kinetree._errors import ConfigurationError

__all__ = ["PathPlayer", "read_path"]


def read_path(file: str, nq: int | None = None) -> np.ndarray:
    """``(K, nq)``: the ``path`` of a ``kinetree plan -o`` JSON file (or a bare list of configurations)."""
    import json

    try:
        with open(file, encoding="utf-8") as stream:
            data = json.load(stream)
    except (OSError, ValueError) as e:
        raise ConfigurationError(f"{file}: cannot read the path: {e}") from None
    path = np.asarray(data.get("path") if isinstance(data, dict) else data, dtype=float)
    if path.ndim != 2 or (nq is not None and path.shape[1] != nq) or not len(path) or not np.all(np.isfinite(path)):
        raise ConfigurationError(f"{file}: a path is (K, {nq or 'nq'}) finite configurations (kinetree plan -o "
                                 f"writes one), got shape {path.shape}")
    return path


class PathPlayer:
    """Plays ``path (K, nq)`` in ``viewer`` (module docstring)."""

    def __init__(self, viewer: Any, path: np.ndarray, seconds: float = 4.0) -> None:
        self.viewer, self.path, self.seconds = viewer, np.asarray(path, dtype=float), float(seconds)
        nq = viewer.robot.nq if viewer.robot is not None else self.path.shape[-1]
        if self.path.ndim != 2 or self.path.shape[1] != nq or not len(self.path):
            raise ConfigurationError(f"a path to play is (K, {nq}) configurations of this robot, got shape "
                                     f"{self.path.shape}")
        gui = viewer.server.gui
        with gui.add_folder("path"):
            last = max(len(self.path) - 1, 1)
            self.slider = gui.add_slider("waypoint", min=0.0, max=float(last), step=0.01, initial_value=0.0,
                                         hint=f"{len(self.path)} waypoints: 0 is the start, {len(self.path) - 1} the goal")
            self.play_button = gui.add_button("play")
        self.slider.on_update(lambda _: self.show(float(self.slider.value)))
        self.play_button.on_click(lambda _: self.play())
        self._thread: threading.Thread | None = None

    def configuration(self, s: float) -> np.ndarray:
        """``(nq,)`` at path time ``s`` (waypoint index, fractional between two)."""
        s = float(np.clip(s, 0.0, len(self.path) - 1))
        k = min(int(np.floor(s)), len(self.path) - 2) if len(self.path) > 1 else 0
        if len(self.path) == 1:
            return self.path[0].copy()
        t = s - k
        return self.path[k] + t * (self.path[k + 1] - self.path[k])

    def show(self, s: float) -> None:
        q = self.configuration(s)
        robot = self.viewer.robot
        values = {}
        for spec in self.viewer._specs:
            sl = robot.q_slice(spec.joint)
            if sl.stop - sl.start == 1 and spec.part == 0:
                values[spec.label] = float(q[sl.start])
        self.viewer.set_sliders(values)

    def play(self, block: bool = False) -> None:
        """Run the path from the start (in a thread unless ``block``)."""
        if self._thread is not None and self._thread.is_alive():
            return

        def run() -> None:
            t0, last = time.monotonic(), len(self.path) - 1
            while True:
                s = min((time.monotonic() - t0) / self.seconds, 1.0) * last
                self.slider.value = s
                self.show(s)
                if s >= last:
                    break
                time.sleep(1 / 30)

        if block:
            run()
        else:
            self._thread = threading.Thread(target=run, daemon=True, name="kinetree-viewer-path")
            self._thread.start()
