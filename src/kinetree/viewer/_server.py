"""The browser viewer: a thin viser layer over the scene, slider, readout and reload core.

``Viewer`` serves one page (bound to 127.0.0.1 unless told otherwise) with the robot's visual geometry,
toggles for collision geometry and link frames, a slider per joint coordinate, "random" and "zero"
buttons, the selected link's pose and an IK handle for it (drag the gizmo, the sliders follow), and the
diagnostics of a broken edit; with a ``scene`` (and an ``srdf``), the obstacles, and the links in
collision drawn red as the sliders move (:mod:`kinetree.viewer._collisions`). Needs the ``view`` extra.
"""

from __future__ import annotations

import os
import sys
import threading
import time
from types import ModuleType
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np

from kinetree._errors import KinetreeError, MissingDependencyError
from kinetree.model import default_end_link
from kinetree.spatial import matrix_to_quat_wxyz
from kinetree.viewer._collisions import CollisionOverlay
from kinetree.viewer._ik_handle import IKHandle
from kinetree.viewer._page import reload_line, set_page_title, status_html, tab_title
from kinetree.viewer._path_player import PathPlayer
from kinetree.viewer._readout import pose_markdown
from kinetree.viewer._reload import ModelSource, Reloader
from kinetree.viewer._sliders import (
    SliderSpec,
    carry_over_values,
    configuration_from_sliders,
    slider_specs,
)
from kinetree.viz._meshes import DEFAULT_MAX_FACES, MeshLoader
from kinetree.viz._scene import Scene, base_dir_of, build_scene, link_poses, robot_size

if TYPE_CHECKING:
    from kinetree.model import Robot

__all__ = ["Viewer"]


def _viser() -> ModuleType:
    try:
        import viser
    except ImportError:
        raise MissingDependencyError("the browser viewer", ("viser", "trimesh"), extra="view") from None
    return viser


def _rgb(rgba: Sequence[float]) -> tuple[int, int, int]:
    out = tuple(int(round(255 * min(max(c, 0.0), 1.0))) for c in rgba[:3])  # noqa: RUF046 - numpy float32's round() is a float
    return out  # type: ignore[return-value]


class Viewer:
    """A running viewer of ``robot`` (a :class:`~kinetree.Robot`, or a :class:`ModelSource` to load and
    watch). ``url`` is where to open it; ``q`` the configuration the sliders show; ``close()`` stops it.

    With a ``ModelSource`` and ``watch=True`` a background thread polls the files every
    ``poll_interval`` seconds and reloads; a broken edit keeps the last good robot and shows its
    diagnostics in the page (``diagnostics``); each reload says what it did on stderr. ``page_title`` is
    the browser tab's title, ``kinetree — ROBOT``. ``scene`` (a :class:`kinetree.collision.Scene`) and
    ``srdf`` (a path): the obstacles drawn, and collision checks on from the start (``collisions``); ``path``
    ``(K, nq)``: a planned path on a time slider with a play button (``player``).
    """

    def __init__(self, robot: Robot | ModelSource, *, host: str = "127.0.0.1", port: int = 8080,
                 package_roots: Sequence[str | os.PathLike[str]] = (), watch: bool = True,
                 poll_interval: float = 0.3, max_faces: int = DEFAULT_MAX_FACES, scene: Any = None,
                 srdf: str | os.PathLike[str] | None = None, path: Any = None) -> None:
        viser = _viser()
        t0 = time.perf_counter()
        self._lock = threading.RLock()
        self._source = robot if isinstance(robot, ModelSource) else None
        self._package_roots = tuple(str(r) for r in (self._source.package_roots if self._source else package_roots))
        self._max_faces = max_faces
        self._reloader = Reloader(self._source) if self._source else None
        self.robot: Robot | None = None
        self.scene: Scene | None = None
        self.diagnostics = ""
        self.warnings: tuple[str, ...] = ()
        self._specs: tuple[SliderSpec, ...] = ()
        self._sliders: dict[str, Any] = {}
        self._frames: list[Any] = []
        self._scene_handles: list[Any] = []
        self._collision_handles: list[Any] | None = None
        self._batch = False
        self._selected: str | None = None
        self.ik_handle = IKHandle(self)
        self.collisions = CollisionOverlay(self, scene, srdf)

        self.server = viser.ViserServer(host=host, port=port, label="kinetree", verbose=False)
        self._gui()
        if self._reloader is not None:
            event = self._reloader.load()
            if event.status == "loaded" and event.robot is not None:
                self._install(event.robot, {}, event.warnings)
            else:
                self._show_status(event.diagnostics, failed=True)
        elif not isinstance(robot, ModelSource):
            self._install(robot, {}, tuple(str(d) for d in getattr(robot.source, "diagnostics", ())))
        try:
            self.player = PathPlayer(self, path) if path is not None else None
        except KinetreeError:
            self.server.stop()  # nothing keeps serving a viewer that was never returned
            raise
        self.ready_seconds = time.perf_counter() - t0
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        if self._reloader is not None and watch:
            self._thread = threading.Thread(target=self._watch, args=(poll_interval,), daemon=True,
                                            name="kinetree-viewer-reload")
            self._thread.start()

    # ----- public ---------------------------------------------------------------------------------
    @property
    def url(self) -> str:
        """The page's address, e.g. ``http://127.0.0.1:8080``."""
        host = self.server.get_host()
        host = "127.0.0.1" if host in ("0.0.0.0", "") else host
        return f"http://{host}:{self.server.get_port()}"

    @property
    def q(self) -> np.ndarray:
        """``(nq,)``: the configuration the sliders show."""
        with self._lock:
            return configuration_from_sliders(self.robot, self._specs, self.slider_values())

    def slider_values(self) -> dict[str, float]:
        """``{slider label: value}`` as the page shows them."""
        with self._lock:
            return {label: float(h.value) for label, h in self._sliders.items()}

    def set_sliders(self, values: dict[str, float]) -> None:
        """Move sliders by label (clipped to their ranges) and redraw once."""
        with self._lock:
            self._batch = True
            try:
                for spec in self._specs:
                    if spec.label in values:
                        self._sliders[spec.label].value = spec.clip(values[spec.label])
            finally:
                self._batch = False
            self._update_poses()

    def reload(self) -> str:
        """Load the watched file now; returns ``"loaded"`` or ``"failed"`` (see ``diagnostics``)."""
        if self._reloader is None:
            raise KinetreeError("this viewer shows a Robot object; reloading needs a file (view a path)")
        event = self._reloader.load()
        with self._lock:
            if event.status == "loaded" and event.robot is not None:
                self._install(event.robot, self.slider_values(), event.warnings)
            else:
                self._show_status(event.diagnostics, failed=True)
            print(reload_line(self._source.path.name if self._source else "", event.robot if event.status == "loaded" else None,
                              event.diagnostics, self.robot is not None), file=sys.stderr, flush=True)
        return event.status

    def close(self) -> None:
        """Stop the reload thread and the server."""
        if self._thread is not None:
            self._stop.set()
            self._thread.join(timeout=5)
        self.server.stop()

    def __enter__(self) -> Viewer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ----- page -----------------------------------------------------------------------------------
    def _gui(self) -> None:
        gui = self.server.gui
        gui.configure_theme(control_width="large", show_share_button=False)
        self._set_page_title(tab_title(None, self._source.path.name if self._source else None))
        self._title = gui.add_markdown("**kinetree**")
        self._status = gui.add_html("", visible=False)
        self._show_collision = gui.add_checkbox("collision geometry", False)
        self._show_frames = gui.add_checkbox("link frames", False)
        on = self.collisions.scene is not None or self.collisions.srdf is not None
        self._check_collisions = gui.add_checkbox("check collisions (red: in collision)", on)
        self._collision_line = gui.add_markdown("")
        self._check_collisions.on_update(lambda _: self._update_poses())
        self._show_collision.on_update(lambda _: self._toggle_collision())
        self._show_frames.on_update(lambda _: self._toggle_frames())
        buttons = gui.add_button_group("configuration", ("zero", "random"))
        buttons.on_click(lambda event: self._button(event.target.value))
        self._joints_folder = gui.add_folder("joints")
        with gui.add_folder("selected link"):
            self._link_dropdown = gui.add_dropdown("link", ("—",))
            self._readout = gui.add_markdown("")
            self._ik_checkbox = gui.add_checkbox("IK handle (drag the link)", False)
            self._ik_status = gui.add_markdown("")
        self._link_dropdown.on_update(lambda _: self._select(self._link_dropdown.value))
        self._ik_checkbox.on_update(lambda _: self._toggle_ik())
        self._rng = np.random.default_rng()

    def _set_page_title(self, title: str) -> None:
        self.page_title = title
        set_page_title(self.server, title)

    def _show_status(self, text: str, *, failed: bool) -> None:
        self.diagnostics = text if failed else ""
        self._status.content = status_html(text if failed else "", self.warnings, self.robot is not None)
        self._status.visible = bool(failed or self.warnings)

    def _button(self, which: str) -> None:
        with self._lock:
            if which == "zero":
                values = {s.label: s.initial for s in self._specs}
            else:
                values = {s.label: float(self._rng.uniform(s.min, s.max)) for s in self._specs}
            self.set_sliders(values)

    # ----- model ----------------------------------------------------------------------------------
    def _install(self, robot: Robot, old_values: dict[str, float], load_warnings: tuple[str, ...]) -> None:
        """Show ``robot``: its scene, sliders (keeping ``old_values`` by label) and readout."""
        with self._lock, self.server.atomic():
            self.robot = robot
            self._loader = MeshLoader(self._package_roots, base_dir_of(robot), self._max_faces)
            self.scene = build_scene(robot, kinds=("visual",), loader=self._loader)
            self.warnings = load_warnings + self.scene.warnings
            for w in self.scene.warnings:
                print(f"kinetree view: warning: {w}", file=sys.stderr)
            self._clear_scene()
            self.collisions.clear()
            self.collisions.draw_obstacles()
            self._specs = slider_specs(robot)
            values = carry_over_values(old_values, self._specs)
            self._make_sliders(values)
            Ts = link_poses(robot, configuration_from_sliders(robot, self._specs, values))
            self._size = robot_size(self.scene, Ts)
            self._make_scene(self.scene, Ts)
            self._title.content = (f"**kinetree** · `{robot.name}` · {len(robot.link_names)} links, "
                                   f"nq = {robot.nq}")
            if self.page_title != tab_title(robot.name):
                self._set_page_title(tab_title(robot.name))
            links = tuple(robot.link_names)
            selected = self._selected if self._selected in links else default_end_link(robot)
            self._link_dropdown.options = links
            self._link_dropdown.value = selected
            self._selected = selected
            self._show_status("", failed=False)
            self._update_poses()
            if self._ik_checkbox.value:  # the gizmo on the new robot's link
                self.ik_handle.attach()

    def _clear_scene(self) -> None:
        for handle in self._scene_handles + self._frames + (self._collision_handles or []):
            handle.remove()
        self._scene_handles, self._frames, self._collision_handles = [], [], None
        for handle in self._sliders.values():
            handle.remove()
        self._sliders = {}

    def _make_sliders(self, values: dict[str, float]) -> None:
        with self._joints_folder:
            for spec in self._specs:
                unit = "m" if spec.unit == "m" else "rad"
                handle = self.server.gui.add_slider(
                    spec.label, min=spec.min, max=spec.max if not spec.fixed else spec.min + spec.step,
                    step=spec.step, initial_value=values[spec.label], disabled=spec.fixed,
                    marks=((spec.min, f"{spec.min:.3g}"), (spec.max, f"{spec.max:.3g}")),
                    hint=f"{spec.joint}: [{spec.min:.4g}, {spec.max:.4g}] {unit}")
                handle.on_update(lambda _: self._update_poses())
                self._sliders[spec.label] = handle

    def _make_scene(self, scene: Scene, Ts_root_link: np.ndarray) -> None:
        scene_api = self.server.scene
        axes = 0.15 * self._size
        for i, _link in enumerate(scene.link_names):
            frame = scene_api.add_frame(f"/robot/link{i}", show_axes=bool(self._show_frames.value),
                                        axes_length=axes, axes_radius=axes / 25)
            self._frames.append(frame)
        self._scene_handles += self._add_geometries(scene, "visual")
        meshes = [m.vertices for _, m in scene.world_meshes(Ts_root_link)] + [Ts_root_link[:, :3, 3]]
        points = np.concatenate(meshes)
        lo, hi = points.min(axis=0), points.max(axis=0)
        center = (lo + hi) / 2
        grid = max(1.0, float(np.ceil(1.5 * self._size)))
        self._scene_handles.append(scene_api.add_grid("/grid", width=grid, height=grid, cell_size=grid / 20,
                                                      section_size=grid / 4, position=(center[0], center[1], lo[2])))
        d = 0.75 * self._size
        self.server.initial_camera.position = tuple(center + np.array([d, d, 0.7 * d]))
        self.server.initial_camera.look_at = tuple(center)
        if self._show_collision.value:
            self._toggle_collision()

    def _add_geometries(self, scene: Scene, kind: str) -> list[Any]:
        index = {name: i for i, name in enumerate(scene.link_names)}
        handles = []
        for g in scene.of_kind(kind):  # type: ignore[arg-type]
            name = f"/robot/link{index[g.link]}/{kind}{g.index}"
            wxyz = matrix_to_quat_wxyz(g.T_link_geometry[:3, :3])
            handle = self.server.scene.add_mesh_simple(
                name, g.mesh.vertices, g.mesh.faces, color=_rgb(g.rgba),
                opacity=None if g.rgba[3] >= 1.0 else float(g.rgba[3]), flat_shading=False,
                side="double" if g.is_placeholder or kind == "collision" else "front",
                wxyz=wxyz, position=g.T_link_geometry[:3, 3])
            link = g.link
            self.collisions.register(link, handle, _rgb(g.rgba))
            handle.on_click(lambda _, link=link: self._select(link))
            handles.append(handle)
            if g.is_placeholder:
                handles.append(self.server.scene.add_label(f"{name}/label", g.label))
        return handles

    def _toggle_collision(self) -> None:
        with self._lock:
            if self.robot is None:
                return
            on = bool(self._show_collision.value)
            if self._collision_handles is None and on:  # loaded on first use: the page opens sooner
                collision = build_scene(self.robot, kinds=("collision",), loader=self._loader)
                self._collision_handles = self._add_geometries(collision, "collision")
            for handle in self._collision_handles or []:
                handle.visible = on

    def _toggle_frames(self) -> None:
        with self._lock:
            for frame in self._frames:
                frame.show_axes = bool(self._show_frames.value)

    def _select(self, link: str) -> None:
        with self._lock:
            if self.robot is None or link not in self.robot.link_names:
                return
            self._selected = link
            if self._link_dropdown.value != link:
                self._link_dropdown.value = link
            self._update_readout(link_poses(self.robot, self.q))
            if self._ik_checkbox.value:
                self.ik_handle.attach()

    def _toggle_ik(self) -> None:
        with self._lock:
            if self._ik_checkbox.value:
                self.ik_handle.attach()
            else:
                self.ik_handle.detach()
                self._ik_status.content = ""

    def _update_poses(self) -> None:
        if self._batch:
            return
        with self._lock:
            if self.robot is None:
                return
            Ts = link_poses(self.robot, self.q)
            quats = matrix_to_quat_wxyz(Ts[:, :3, :3])
            with self.server.atomic():
                for frame, T, wxyz in zip(self._frames, Ts, quats):
                    frame.position = T[:3, 3]
                    frame.wxyz = wxyz
            self._update_readout(Ts)
            self._collision_line.content = self.collisions.update(self.q, bool(self._check_collisions.value))

    def _update_readout(self, Ts_root_link: np.ndarray) -> None:
        link = self._selected
        if link is None or self.robot is None:
            return
        T = Ts_root_link[self.robot.link_index(link)]
        self._readout.content = pose_markdown(link, self.robot.root_link, T, digits=3)

    def _watch(self, interval: float) -> None:
        assert self._reloader is not None
        while not self._stop.wait(interval):
            try:
                if not self._reloader.changed():
                    continue
                time.sleep(min(interval, 0.1))  # let an editor finish writing
                self.reload()
            except Exception as e:  # noqa: BLE001 - keep watching whatever happens; say it in the page and the terminal
                message = f"internal error while reloading: {type(e).__name__}: {e}"
                print(f"kinetree view: {message}", file=sys.stderr, flush=True)
                with self._lock:
                    self._show_status(message, failed=True)
