"""``kinetree dof``: Grübler's count and the true mobility of a mechanism or a robot."""

from __future__ import annotations

import json
from typing import Any

import click

from kinetree.cli._source import end_link, is_mechanism, parse_q, robot_from_options, source_options

__all__ = ["dof"]


@click.command()
@source_options
@click.option("--link", help="The end effector of a robot (default: its end link, as every command picks it).")
@click.option("--q", "q_text", metavar="'v1 v2 …'", help="A robot configuration for the task-space rank "
              "(default: the generic rank over random configurations).")
@click.option("--tol", type=click.FloatRange(0.0, 1.0, min_open=True, max_open=True), default=1e-9,
              show_default=True, help="Relative rank tolerance.")
@click.option("--json", "as_json", is_flag=True, help='JSON with at least {"space", "links", "joints", '
              '"grubler", "mobility", "dependent_constraints"}.')
def dof(link: str | None, q_text: str | None, tol: float, as_json: bool, **source: Any) -> None:
    """Degrees of freedom: Grübler's formula with its breakdown, and the true mobility.

    MODEL is a mechanism in TOML (links, joints, ground, optional geometry) or any robot source.
    """
    if not 0.0 < tol < 1.0:  # also refuses nan, which click's range lets through
        raise click.BadParameter(f"{tol!r} is not in the open range (0, 1)", param_hint="'--tol'")
    if is_mechanism(source["model"]):
        from kinetree.mobility import Mechanism, mobility

        result: Any = mobility(Mechanism.from_toml(source["model"]), tol=tol)
    else:
        from kinetree.mobility import robot_dof

        robot = robot_from_options(**source)
        link = end_link(robot, link)
        result = robot_dof(robot, link=link, q=None if q_text is None else parse_q(robot, q_text), tol=tol,
                           method="reference")  # one answer: the exact reference
    click.echo(json.dumps(result.to_dict(), indent=2) if as_json else str(result))
