"""``kinetree view`` (the browser viewer, live reload) and ``kinetree render`` (a picture, no browser)."""

from __future__ import annotations

import sys
import time
from typing import Any

import click

from kinetree._errors import KinetreeError
from kinetree.cli._source import (
    check_picture_path,
    pairs,
    parse_q,
    reject_mechanism,
    robot_from_options,
    source_options,
)

__all__ = ["render", "view"]


@click.command("view", short_help="Show the robot in the browser, with joint sliders.")
@source_options
@click.option("--host", default="127.0.0.1", show_default=True,
              help="Address to serve on (0.0.0.0: every network interface).")
@click.option("--port", type=click.IntRange(0, 65535), default=8080,
              show_default=True, help="Port (the next free one if it is taken).")
@click.option("--open", "open_browser", is_flag=True, help="Open the page in the default browser.")
@click.option("--no-watch", is_flag=True, help="Do not reload MODEL when it changes.")
@click.option("--scene", "scene_file", type=click.Path(dir_okay=False),
              help="Obstacles to show (a MoveIt planning-scene YAML); the links in collision turn red.")
@click.option("--srdf", type=click.Path(dir_okay=False),
              help="The SRDF whose disabled pairs the collision checks leave out (turns the checks on).")
@click.option("--path", "path_file", type=click.Path(dir_okay=False),
              help="A planned path to play on a time slider (the JSON of kinetree plan -o).")
@click.option("--exit-after", type=float, default=None, hidden=True, help="Stop after SECONDS (for tests).")
def view(host: str, port: int, open_browser: bool, exit_after: float | None, no_watch: bool,
         scene_file: str | None, srdf: str | None, path_file: str | None, **source: Any) -> None:
    """Serve the robot in the browser: joint sliders, collision and frame toggles, the selected link's
    pose; with --scene or --srdf, the obstacles and the links in collision in red as the sliders move.
    MODEL files are watched: save an edit and the page reloads it (a broken edit shows its
    diagnostics). Bound to 127.0.0.1 unless --host says otherwise; stops on Ctrl-C."""
    from kinetree.viewer._reload import ModelSource
    from kinetree.viewer._server import Viewer

    scene = None
    if scene_file is not None:
        from kinetree.collision import Scene

        scene = Scene.from_moveit(scene_file)
    path = None
    if path_file is not None:
        from kinetree.viewer._path_player import read_path

        path = read_path(path_file)

    if source["model"] is not None and source["expr"] is None and source["planar"] is None:
        from kinetree._load import resolve_source

        reject_mechanism(source["model"], "view")
        target: Any = ModelSource(resolve_source(source["model"]), strict=not source["lenient"],
                                  args=pairs("--arg", source["xacro_args"], False),
                                  package_roots=tuple(source["package_roots"]))
    else:
        target = robot_from_options(**source)
    viewer = Viewer(target, host=host, port=port, package_roots=source["package_roots"], watch=not no_watch,
                    scene=scene, srdf=srdf, path=path)
    try:
        if viewer.diagnostics:
            click.echo(viewer.diagnostics, err=True)
            click.echo("kinetree view: the description does not load yet; the page shows why and reloads "
                       "when you save", err=True)
        name = viewer.robot.name if viewer.robot is not None else source["model"]
        click.echo(f"kinetree: viewing {name} at {viewer.url} (scene ready in {viewer.ready_seconds:.2f} s; "
                   "Ctrl-C to stop)")
        sys.stdout.flush()
        if open_browser:
            import webbrowser

            webbrowser.open(viewer.url)
        deadline = None if exit_after is None else time.monotonic() + exit_after
        while deadline is None or time.monotonic() < deadline:
            time.sleep(0.2 if deadline is None else max(0.0, min(0.2, deadline - time.monotonic())))
    except KeyboardInterrupt:
        pass
    finally:
        viewer.close()


@click.command("render", short_help="Draw the robot to an image file (no browser).")
@source_options
@click.option("-o", "--output", required=True, type=click.Path(dir_okay=False),
              help="The image to write: .png, .svg, .pdf, …")
@click.option("--q", "q_text", metavar="'v1 v2 …'",
              help="Configuration: nq numbers, or name=value pairs. Default: the neutral configuration.")
@click.option("--collision", is_flag=True, help="Draw the collision geometry instead of the visual.")
@click.option("--size", default="800x800", show_default=True, help="Image size in pixels, WIDTHxHEIGHT.")
@click.option("--elevation", type=float, default=25.0, show_default=True, help="View elevation (degrees).")
@click.option("--azimuth", type=float, default=-60.0, show_default=True, help="View azimuth (degrees).")
@click.option("--title", help="Title (default: the robot's name).")
@click.option("--scene", "scene_file", type=click.Path(dir_okay=False),
              help="Obstacles to draw (a MoveIt planning-scene YAML); the links in collision drawn red.")
@click.option("--srdf", type=click.Path(dir_okay=False), help="With --scene: the SRDF's pairs are not checked.")
def render(output: str, q_text: str | None, collision: bool, size: str, elevation: float, azimuth: float,
            title: str | None, scene_file: str | None, srdf: str | None, **source: Any) -> None:
    """Draw the robot at a configuration to an image file (PNG, SVG, PDF, … as matplotlib writes), offscreen:
    its visual (or collision) geometry in its colours, axes in metres."""
    from kinetree.viz import render as draw

    try:
        width, height = (int(v) for v in size.lower().split("x"))
    except ValueError:
        width = height = 0
    if not (16 <= width <= 8192 and 16 <= height <= 8192):
        raise KinetreeError(f"--size {size!r}: expected WIDTHxHEIGHT in pixels, each from 16 to 8192, e.g. 800x600")
    check_picture_path(output)
    robot = robot_from_options(**source)
    q = parse_q(robot, q_text)
    obstacles = None
    highlight: tuple[str, ...] = ()
    if scene_file is not None:
        from kinetree.collision import Checker, Scene

        obstacles = Scene.from_moveit(scene_file)
        checker = Checker(robot, srdf=srdf, scene=obstacles, package_roots=source["package_roots"])
        robot_links = set(robot.link_names)
        highlight = tuple(sorted({n for pair in checker.colliding_pairs(q) for n in pair if n in robot_links}))
        if highlight:
            click.echo(f"in collision: {', '.join(highlight)} (drawn red)", err=True)
    path = draw(robot, output, q, kind="collision" if collision else "visual",
                package_roots=source["package_roots"], size=(width, height), elevation=elevation,
                azimuth=azimuth, title=title, obstacles=obstacles, highlight=highlight)
    click.echo(f"wrote {path}", err=True)
