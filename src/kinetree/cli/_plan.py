"""``kinetree plan``: a collision-free path from a start to a goal (or a MoveIt request), every segment proven
free against the URDF's collision geometry; exit status 1 when no path is found."""

from __future__ import annotations

import json
from typing import TYPE_CHECKING, Any

import click

from kinetree.cli._source import parse_q, robot_from_options, source_options

if TYPE_CHECKING:
    from kinetree.model import Robot

__all__ = ["plan_command"]


@click.command("plan", short_help="Plan a collision-free path, every segment proven free.")
@source_options
@click.option("--request", "request_file", type=click.Path(dir_okay=False),
              help="A MoveIt motion-plan request YAML: its start state and joint goal (MotionBenchMaker).")
@click.option("--start", "start_text", metavar="'v1 v2 …'", help="Start: nq numbers or name=value pairs.")
@click.option("--goal", "goal_text", metavar="'v1 v2 …'", help="Goal: nq numbers or name=value pairs (the rest as "
              "the start).")
@click.option("--scene", "scene_file", type=click.Path(dir_okay=False), help="Obstacles: a MoveIt planning-scene YAML.")
@click.option("--srdf", type=click.Path(dir_okay=False), help="An SRDF whose <disable_collisions> pairs are not checked.")
@click.option("--joints", help="The joints to plan, comma-separated (default: the request's goal joints, or all).")
@click.option("--planner", type=click.Choice(["rrt_connect", "rrt"]), default="rrt_connect", show_default=True)
@click.option("--time-limit", type=click.FloatRange(min=0.0, min_open=True), default=10.0, show_default=True,
              help="Seconds.")
@click.option("--max-step", type=click.FloatRange(min=0.0, min_open=True), help="The largest step between returned "
              "waypoints (max norm).")
@click.option("--no-simplify", is_flag=True, help="Return the search's path as found.")
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True, help="The planner's random seed.")
@click.option("--json", "as_json", is_flag=True, help='JSON {"robot", "solved", "reason", "time", "iterations", '
              '"length", "joints", "path"}.')
@click.option("-o", "--output", type=click.Path(dir_okay=False), help="Write the path as JSON to this file "
              "(kinetree view --path plays it).")
def plan_command(request_file: str | None, start_text: str | None, goal_text: str | None, scene_file: str | None,
                 srdf: str | None, joints: str | None, planner: str, time_limit: float, max_step: float | None,
                 no_simplify: bool, seed: int, as_json: bool, output: str | None, **source: Any) -> None:
    """Plan a path (RRT-Connect by default) that is free along its whole length against the robot's collision
    geometry, itself (less the SRDF's pairs) and the scene (needs kinetree[collision]); exit 1 when unsolved."""
    from kinetree._errors import ConfigurationError
    from kinetree.collision import Checker, Scene
    from kinetree.planning import Request, plan

    robot = robot_from_options(**source)
    planned: tuple[str, ...] | None = None
    if request_file is not None:
        if start_text or goal_text:
            raise ConfigurationError("give --request or --start/--goal, not both")
        start, goal, planned = Request.from_moveit(request_file).configurations(robot)
    else:
        if goal_text is None:
            raise ConfigurationError("give --goal (and --start, default the neutral configuration) or --request")
        start = parse_q(robot, start_text)
        goal = _goal(robot, start, goal_text, parse_q)
    if joints:
        planned = tuple(j.strip() for j in joints.split(",") if j.strip())
    scene = Scene.from_moveit(scene_file) if scene_file else None
    checker = Checker(robot, srdf=srdf, scene=scene, package_roots=source["package_roots"])
    result = plan(checker, start, goal, joints=planned, planner=planner, time_limit=time_limit, max_step=max_step,
                  simplify=not no_simplify, rng=seed)
    record = {"robot": robot.name, "solved": result.solved, "reason": result.reason, "time": result.time,
              "planning_time": result.planning_time, "simplify_time": result.simplify_time,
              "iterations": result.iterations, "length": result.length, "joints": list(result.joints),
              "nq": robot.nq, "path": result.path.tolist()}
    if output is not None:
        with open(output, "w", encoding="utf-8") as stream:
            json.dump(record, stream, indent=1)
    if as_json:
        click.echo(json.dumps(record, indent=2))
    else:
        if result.solved:
            click.echo(f"solved in {result.time * 1000:.1f} ms ({result.planning_time * 1000:.1f} ms searching, "
                       f"{result.simplify_time * 1000:.1f} ms simplifying), {result.iterations} iterations")
            click.echo(f"path: {len(result.path)} waypoints, length {result.length:.4f} over "
                       f"{', '.join(result.joints)}")
        else:
            click.echo(f"not solved: {result.reason}")
            if srdf is None and "in collision" in result.reason:
                click.echo("(no --srdf: adjacent links are checked against each other too; `kinetree srdf ROBOT "
                           "-o F` writes the pairs to leave out)", err=True)
        if output is not None:
            click.echo(f"wrote {output}", err=True)
    if not result.solved:
        raise SystemExit(1)


def _goal(robot: Robot, start: Any, text: str, parse: Any) -> Any:
    """The goal: all nq numbers, or name=value pairs over the start."""
    import numpy as np

    if "=" not in text:
        return parse(robot, text)
    goal = np.array(start, dtype=float)
    named = parse(robot, text)
    for pair in text.split():
        s = robot.q_slice(pair.split("=", 1)[0])
        goal[s] = named[s]
    return goal
