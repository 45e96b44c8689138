"""``kinetree jacobian``: a link's Jacobian at a configuration, labelled, with its metrics."""

from __future__ import annotations

import json
from typing import TYPE_CHECKING, Any

import click

from kinetree.cli._source import end_link, parse_q, robot_from_options, source_options

if TYPE_CHECKING:
    from kinetree.model import Robot

__all__ = ["jacobian"]

_ROWS = ("vx", "vy", "vz", "wx", "wy", "wz")
_FRAMES = ("local_world_aligned", "local", "world")


def _column_labels(robot: Robot) -> list[str]:
    from kinetree.engine import velocity_columns

    labels = [""] * robot.dof
    for name, cols in velocity_columns(robot).items():
        n = cols.stop - cols.start
        suffix = {1: ("",), 3: (":u", ":v", ":θ"), 6: (":vx", ":vy", ":vz", ":wx", ":wy", ":wz")}[n]
        for k in range(n):
            labels[cols.start + k] = name + suffix[k]
    return labels


@click.command()
@source_options
@click.option("--link", help="The link (default: the robot's end link, as every command picks it).")
@click.option("--q", "q_text", metavar="'v1 v2 …'", help="Configuration: nq numbers or name=value pairs "
              "(default: the neutral configuration).")
@click.option("--deg", is_flag=True, help="Angles of --q in degrees.")
@click.option("--frame", type=click.Choice(_FRAMES), default="local_world_aligned", show_default=True,
              help="local_world_aligned: velocity of the link origin and ω, base axes; local: the body twist; "
                   "world: the twist at the base origin.")
@click.option("--json", "as_json", is_flag=True, help='JSON {"robot", "link", "frame", "q", "rows", "columns", '
              '"jacobian", "metrics"}.')
@click.option("--symbolic", is_flag=True, help="The Jacobian as formulas in the joint symbols (and the named "
              "constants of --expr), instead of numbers and metrics (needs kinetree[symbolic]).")
@click.option("--latex", is_flag=True, help="With --symbolic: LaTeX, ready for a slide (implies --symbolic).")
def jacobian(link: str | None, q_text: str | None, deg: bool, frame: str, as_json: bool, symbolic: bool,
             latex: bool, **source: Any) -> None:
    """A link's Jacobian (6 × dof, linear rows first) with row and column labels, and its metrics:
    manipulability, condition number, smallest singular value; --symbolic: as formulas."""
    import numpy as np


    if symbolic or latex:
        from kinetree.cli._symbolic import check_symbolic_options

        check_symbolic_options(q=q_text, deg=deg, json=as_json)
    robot = robot_from_options(**source)
    link = end_link(robot, link)
    if symbolic or latex:
        from kinetree.cli._symbolic import print_symbolic_jacobian

        print_symbolic_jacobian(robot, link, frame, _column_labels(robot), latex)
        return
    q = parse_q(robot, q_text, deg)
    # one answer: the exact reference (microseconds either way)
    J = robot.jacobian(q, link, frame=frame, method="reference")
    m = robot.jacobian_metrics(q, link, method="reference")
    columns = _column_labels(robot)
    metrics = {"manipulability": float(m.manipulability), "manipulability_translation":
               float(m.manipulability_translation), "manipulability_rotation": float(m.manipulability_rotation),
               "condition": float(m.condition), "sigma_min": float(m.sigma_min),
               "singular": bool(robot.singular(q, link, method="reference"))}
    if as_json:  # an infinite condition number (a singular J) is null: JSON has no infinity
        metrics_json = {k: (None if isinstance(v, float) and not np.isfinite(v) else v) for k, v in metrics.items()}
        click.echo(json.dumps({"robot": robot.name, "link": link, "frame": frame, "q": [float(v) for v in q],
                               "rows": list(_ROWS), "columns": columns,
                               "jacobian": [[float(v) for v in row] for row in J], "metrics": metrics_json},
                              indent=2, allow_nan=False))
        return
    width = max([9] + [len(c) for c in columns])
    click.echo(f"{robot.name}: Jacobian of {link!r} ({frame}), linear rows first")
    click.echo(" " * 4 + "".join(f"{c:>{width + 1}}" for c in columns))
    for name, row in zip(_ROWS, J):
        click.echo(f"{name:<4}" + "".join(f"{v:>{width + 1}.6f}" for v in row))
    click.echo("")
    click.echo(f"manipulability sqrt(det(J Jᵀ)): {metrics['manipulability']:.6g} "
               f"(translation {metrics['manipulability_translation']:.6g}, "
               f"rotation {metrics['manipulability_rotation']:.6g})")
    click.echo(f"condition number: {metrics['condition']:.6g}; smallest singular value: {metrics['sigma_min']:.6g}"
               + ("  — singular" if metrics["singular"] else ""))
