"""``kinetree workspace | plot | animate | cspace``: measure and draw configuration, task and work space.

Module-level :class:`click.Command` objects; ``kinetree.cli._main`` registers them with ``cli.add_command``.
Pictures need the ``plot`` extra, Sobol/Halton sampling and the progress bar the ``workspace`` extra, and
``--scheduler``/``--workers`` the ``dask`` extra; a missing extra is one error line naming it. ``workspace
--color METRIC`` adds a Jacobian metric of the samples (``kinetree.spaces.WorkspaceMetric``); a
``WorkspaceWarning`` (no sample accepted, too few per cell) is one ``warning:`` line on stderr after the result.
"""

from __future__ import annotations

import json
import math
import time
import warnings
from typing import TYPE_CHECKING, Any

import click

from kinetree._errors import ConfigurationError, KinetreeError
from kinetree.cli._source import check_picture_path, end_link, parse_q, robot_from_options, source_options

if TYPE_CHECKING:
    from kinetree.model import Robot

__all__ = ["SPACES_COMMANDS", "animate", "cspace", "plot", "workspace"]

_METHODS = ("uniform", "sobol", "halton", "grid")  # kinetree.spaces.METHODS, without importing numpy here
#: ``--color``: none, then the values of kinetree.spaces.WorkspaceMetric (without importing numpy here)
_COLORS = ("none", "manipulability", "translational", "rotational", "planar", "inverse_condition")
_Q_HELP = "nq numbers, or name=value pairs (the rest neutral)"


def _vector(option: str, text: str) -> tuple[float, float, float]:
    names = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}
    t = text.strip().lower()
    if t.lstrip("+-") in names:
        sign = -1.0 if t.startswith("-") else 1.0
        return tuple(sign * v for v in names[t.lstrip("+-")])  # type: ignore[return-value]
    try:
        values = [float(v) for v in text.replace(",", " ").split()]
    except ValueError:
        values = []
    if len(values) != 3:
        raise ConfigurationError(f"{option} {text!r}: expected three numbers 'x y z' or an axis x, y, z, -x, -y, -z")
    return tuple(values)  # type: ignore[return-value]


def _save(fig: Any, path: str, dpi: int) -> None:
    check_picture_path(path)
    fig.savefig(path, dpi=dpi)
    click.echo(f"wrote {path}", err=True)


def _run(robot: Robot, options: dict[str, Any], scheduler: str | None, workers: int | None, progress: bool) -> Any:
    """The workspace, in process or on Dask (``--scheduler``, ``--workers N``, or big jobs on a local cluster)."""
    from kinetree.spaces import dask_client, workspace
    from kinetree.spaces._dask import DASK_THRESHOLD

    if scheduler is not None and workers is not None:
        raise KinetreeError("give --scheduler (an existing cluster) or --workers (a local one), not both")
    if workers is not None and workers < 0:
        raise KinetreeError(f"--workers {workers}: expected 0 (in this process) or a number of workers")
    use_dask = scheduler is not None or (workers or 0) > 0 or (workers is None and options["samples"] >= DASK_THRESHOLD)
    if not use_dask:
        return workspace(robot, **options, progress=progress)
    with dask_client(scheduler, workers or None) as client:
        return workspace(robot, **options, client=client, progress=progress)


def _text(ws: Any, seconds: float) -> str:
    unit = {"area": "m²", "volume": "m³"}[ws.measure]
    kind = "pixels" if ws.measure == "area" else "voxels"
    lines = [f"{ws.robot}: {'dexterous ' if ws.constraint else ''}workspace of {ws.link} "
             + (f"(planar, normal {tuple(round(float(v), 6) for v in ws.plane.normal)})" if ws.plane is not None
                else "(spatial)"),
             f"samples     {ws.samples} ({ws.method}, seed {ws.seed}), {ws.accepted} accepted, "
             f"{seconds:.2f} s ({ws.samples / max(seconds, 1e-9):,.0f} samples/s)"]
    if ws.accepted:
        lines.append("bounds      " + ", ".join(f"{a} [{lo:.4g}, {hi:.4g}] m"
                                                for a, lo, hi in zip("xyz", ws.bounds[0], ws.bounds[1])))
        lines.append(f"reach       min {ws.reach_min:.4g} m, max {ws.reach_max:.4g} m")
    lines.append(f"{ws.measure:<11} {ws.value:.6g} {unit} at resolution {ws.resolution:g} m ({len(ws.cells)} {kind}, "
                 f"{ws.boundary_cells} on the boundary: overestimate ≈ {ws.boundary_bias:.3g} {unit}); "
                 f"at {ws.resolution / 2:g} m: {ws.value_fine:.6g} {unit}")
    if ws.metric is not None and ws.metric.samples:
        m = ws.metric
        lines.append(f"{m.metric.value:<11} min {m.min:.4g}, median {m.median:.4g}, max {m.max:.4g} "
                     f"over {m.samples} samples: {m.metric.label}, {m.metric.units}")
    return "\n".join(lines)


def _zero_metric_note(ws: Any, robot: Robot) -> str | None:
    """A hint when the metric is 0 at every sample (fewer joints than rows move the link)."""
    if ws.metric is None or not ws.metric.samples or ws.metric.max > 0:
        return None
    hint = "--color planar (in-plane)" if ws.plane is not None else "--color translational or rotational"
    return (f"note: {ws.metric.metric.value} is 0 at every sample: the joints moving {ws.link} of {robot.name} "
            f"do not span the rows it measures; try {hint}")


@click.command("workspace")
@source_options
@click.option("--link", help="The link whose workspace is measured (default: the robot's end link, as every "
              "command picks it).")
@click.option("--samples", type=click.IntRange(min=1), default=100_000, show_default=True,
              help="Configurations sampled.")
@click.option("--resolution", type=float, help="Pixel/voxel size in metres (default: ~20 samples per cell).")
@click.option("--method", type=click.Choice(_METHODS), default="uniform", show_default=True,
              help="Sampling: uniform (counter-based), sobol, halton (scrambled QMC), grid.")
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True, help="Seed of the sample stream.")
@click.option("--pointing", metavar="'dx dy dz'", help="Dexterous workspace: the tool axis must point along this "
              "base-frame direction (or an axis: -z).")
@click.option("--within", type=click.FloatRange(0, 180), default=10.0, show_default=True,
              help="Tolerance of --pointing in degrees.")
@click.option("--tool-axis", metavar="'ax ay az'", help="The tool axis in the link frame for --pointing "
              "(default: x for planar robots, z for spatial ones).")
@click.option("--plot", "plot_path", type=click.Path(dir_okay=False), help="Also draw the workspace to this file.")
@click.option("--color", "color", type=click.Choice(_COLORS), default="none", show_default=True,
              help="Colour --plot by a Jacobian metric of the sampled configurations, the largest per pixel/voxel "
                   "(none: by sample density); the text and --json give its min, median, max. manipulability: "
                   "√det(J Jᵀ) of all 6 rows; translational/rotational: of the 3 linear/angular rows; planar: of "
                   "the 2 in-plane linear rows (planar robots); inverse_condition: σ_min/σ_max.")
@click.option("--q", "q_text", metavar="'v1 v2 …'", help=f"Configuration of the robot drawn over --plot: {_Q_HELP}.")
@click.option("--json", "as_json", is_flag=True, help='JSON {"link", "samples", "bounds", "reach", "area" or '
              '"volume", "resolution", …, "metric" with --color}.')
@click.option("--scheduler", metavar="ADDR", help="Run on an existing Dask cluster (e.g. tcp://host:8786).")
@click.option("--workers", type=int, help="Run on a local Dask cluster of N workers (0: in this process). "
              "Default: in this process, a local cluster from 20,000,000 samples.")
@click.option("--chunk-size", type=click.IntRange(min=1), help="Samples per task (the result does not depend on it).")
@click.option("--quiet", is_flag=True, help="No progress bar.")
def workspace(link: str | None, samples: int, resolution: float | None, method: str, seed: int,
              pointing: str | None, within: float, tool_axis: str | None, plot_path: str | None, color: str,
              q_text: str | None, as_json: bool,
              scheduler: str | None, workers: int | None, chunk_size: int | None, quiet: bool, **source: Any) -> None:
    """Bounds, reach and reachable area (planar robots) or volume (spatial) of a link's workspace; with
    --color, a Jacobian metric of the samples too (min, median, max; the picture coloured by its largest)."""
    from kinetree.spaces import OrientationConstraint, WorkspaceWarning, motion_plane
    from kinetree.spaces._metric import check_metric
    from kinetree.spaces._progress import progress_enabled

    robot = robot_from_options(**source)
    link = end_link(robot, link)
    constraint = None
    if pointing is not None:
        planar = motion_plane(robot, link) is not None
        axis = _vector("--tool-axis", tool_axis) if tool_axis else ((1.0, 0, 0) if planar else (0, 0, 1.0))
        constraint = OrientationConstraint(_vector("--pointing", pointing), math.radians(within), axis)
    elif tool_axis is not None:
        raise KinetreeError("--tool-axis is the axis --pointing constrains; give --pointing too")
    metric = None
    if color != "none":  # planar for a spatial link fails now, not after starting a cluster
        metric, _ = check_metric(robot, link, color)
    options = {"link": link, "samples": samples, "resolution": resolution, "method": method, "seed": seed,
               "orientation": constraint, "metric": metric, "chunk_size": chunk_size}
    q_plot = None
    if plot_path is not None:  # fail on a bad picture name or --q now, not after sampling
        check_picture_path(plot_path)
        q_plot = parse_q(robot, q_text)
    start = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:  # the sampling hint goes after the result
        warnings.simplefilter("always", WorkspaceWarning)
        ws = _run(robot, options, scheduler, workers, progress_enabled(quiet))
    seconds = time.perf_counter() - start
    click.echo(json.dumps(ws.as_dict(), indent=2) if as_json else _text(ws, seconds))
    for w in caught:
        if issubclass(w.category, WorkspaceWarning):
            click.echo(f"warning: {w.message}", err=True)
        else:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    if (note := _zero_metric_note(ws, robot)) is not None:
        click.echo(note, err=True)
    if plot_path is not None:
        from kinetree.viz import plot_workspace

        _save(plot_workspace(ws, robot, q_plot), plot_path, 120)


@click.command("plot")
@source_options
@click.option("--q", "q_text", metavar="'v1 v2 …'", help=f"Configuration: {_Q_HELP}. Default: neutral.")
@click.option("-o", "--output", type=click.Path(dir_okay=False), required=True, help="Picture file (.png, .svg, …).")
@click.option("--no-frames", is_flag=True, help="Do not draw the link frames.")
@click.option("--dpi", type=click.IntRange(min=10), default=120, show_default=True)
def plot(q_text: str | None, output: str, no_frames: bool, dpi: int, **source: Any) -> None:
    """Draw the robot at a configuration: planar as in the lecture, spatial as a 3-D skeleton."""
    from kinetree.viz import draw_robot

    robot = robot_from_options(**source)
    _save(draw_robot(robot, parse_q(robot, q_text), frames=not no_frames), output, dpi)


@click.command("animate")
@source_options
@click.option("--from", "q_from", metavar="'v1 v2 …'", required=True, help=f"Start configuration: {_Q_HELP}.")
@click.option("--to", "q_to", metavar="'v1 v2 …'", required=True, help=f"End configuration: {_Q_HELP}.")
@click.option("--frames", type=click.IntRange(min=2), default=40, show_default=True,
              help="Frames of the straight line in configuration space.")
@click.option("--fps", type=click.IntRange(min=1), default=20, show_default=True)
@click.option("-o", "--output", type=click.Path(dir_okay=False), required=True, help="Animation file (.gif, .mp4).")
def animate(q_from: str, q_to: str, frames: int, fps: int, output: str, **source: Any) -> None:
    """Animate the robot moving from one configuration to another (linear in q) as a GIF or MP4."""
    import numpy as np

    from kinetree.viz import animate_robot

    robot = robot_from_options(**source)
    a, b = parse_q(robot, q_from), parse_q(robot, q_to)
    s = np.linspace(0.0, 1.0, frames)[:, None]
    animate_robot(robot, a * (1 - s) + b * s, output, fps=fps)
    click.echo(f"wrote {output}", err=True)


@click.command("cspace")
@source_options
@click.option("--link", help="The link the colour is computed for (default: the robot's end link, as every "
              "command picks it).")
@click.option("--quantity", type=click.Choice(["reach", "x", "y", "z", "phi"]), default="reach", show_default=True,
              help="Colour: distance from the base, a coordinate (m), or the angle in the plane (rad).")
@click.option("--points", type=click.IntRange(min=2, max=4000), default=300, show_default=True,
              help="Grid points per joint.")
@click.option("-o", "--output", type=click.Path(dir_okay=False), required=True, help="Picture file (.png, .svg, …).")
@click.option("--dpi", type=click.IntRange(min=10), default=120, show_default=True)
def cspace(link: str | None, quantity: str, points: int, output: str, dpi: int, **source: Any) -> None:
    """Picture of the configuration space of a 2-DoF robot, coloured by a task-space quantity."""
    from kinetree.viz import plot_cspace

    robot = robot_from_options(**source)
    _save(plot_cspace(robot, end_link(robot, link), quantity, points), output, dpi)


#: The commands, for ``for command in SPACES_COMMANDS: cli.add_command(command)``.
SPACES_COMMANDS = (workspace, plot, animate, cspace)
