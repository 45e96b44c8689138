"""``kinetree collide``: whether the robot hits itself or a scene at a configuration, which pairs, and its
smallest distance; exit status 1 when it collides. ``kinetree srdf``: the pairs a checker may leave out."""

from __future__ import annotations

import json
from typing import Any

import click

from kinetree.cli._source import parse_q, robot_from_options, source_options

__all__ = ["collide", "srdf"]


@click.command()
@source_options
@click.option("--q", "q_text", metavar="'v1 v2 …'", help="Configuration: nq numbers or name=value pairs "
              "(default: the neutral configuration).")
@click.option("--deg", is_flag=True, help="Angles of --q in degrees.")
@click.option("--srdf", type=click.Path(dir_okay=False), help="An SRDF whose <disable_collisions> pairs are "
              "not checked.")
@click.option("--scene", "scene_file", type=click.Path(dir_okay=False),
              help="Obstacles: a MoveIt planning-scene YAML (world: collision_objects).")
@click.option("--padding", type=click.FloatRange(min=0.0), default=0.0, show_default=True,
              help="Metres: a pair closer than this counts as colliding.")
@click.option("--json", "as_json", is_flag=True, help='JSON {"robot", "q", "in_collision", "pairs", "distance", '
              '"nearest", "checked_pairs"}.')
def collide(q_text: str | None, deg: bool, srdf: str | None, scene_file: str | None, padding: float,
            as_json: bool, **source: Any) -> None:
    """Self-collision and collisions with a scene at one configuration, exact against the URDF's
    <collision> geometry (needs kinetree[collision]); exit 1 when in collision."""
    from kinetree.collision import Checker, Scene

    robot = robot_from_options(**source)
    q = parse_q(robot, q_text, deg)
    scene = Scene.from_moveit(scene_file) if scene_file else None
    checker = Checker(robot, srdf=srdf, scene=scene, package_roots=source["package_roots"], padding=padding)
    pairs = checker.colliding_pairs(q)
    distance, nearest = checker.distance(q)
    if as_json:
        slices = {name: robot.q_slice(name) for name in robot.joint_names}
        q_named = {n: float(q[s][0]) if s.stop - s.start == 1 else [float(v) for v in q[s]]
                   for n, s in slices.items() if s.stop > s.start}
        click.echo(json.dumps({"robot": robot.name, "q": q_named,
                               "in_collision": bool(pairs), "pairs": [list(p) for p in pairs],
                               "distance": distance if distance != float("inf") else None,
                               "nearest": list(nearest) if nearest else None,
                               "checked_pairs": len(checker.pairs)}, indent=2))
    else:
        click.echo(f"robot {robot.name!r}: {len(checker.shapes)} collision shapes, {len(checker.obstacles)} "
                   f"obstacles, {len(checker.pairs)} pairs checked")
        if pairs:
            click.echo(f"IN COLLISION: {len(pairs)} pair(s)")
            for a, b in pairs:
                click.echo(f"  {a} — {b}")
        else:
            click.echo("free")
        if nearest is not None:
            what = "penetration" if distance < 0 else "distance"
            click.echo(f"smallest {what}: {abs(distance):.6f} m ({nearest[0]} — {nearest[1]})")
    if pairs:
        raise SystemExit(1)


@click.command()
@source_options
@click.option("-o", "--output", type=click.Path(dir_okay=False), help="The SRDF file to write (default: stdout).")
@click.option("--samples", type=click.IntRange(min=1), default=10_000, show_default=True,
              help="Random in-limit configurations: pairs free in all of them are disabled as Never.")
@click.option("--seed", type=int, default=0, show_default=True, help="The samples' seed (stated in the file).")
def srdf(output: str | None, samples: int, seed: int, **source: Any) -> None:
    """An SRDF of the pairs a collision checker may leave out, as MoveIt's setup assistant writes one:
    Adjacent links, pairs in collision at the neutral configuration (Default) or in ≥ 95 % of the samples
    (Always), and pairs never in collision over the samples (Never)."""
    from kinetree.collision._srdf_write import write_srdf

    robot = robot_from_options(**source)
    text = write_srdf(robot, samples=samples, seed=seed, package_roots=source["package_roots"])
    if output is None:
        click.echo(text, nl=False)
    else:
        with open(output, "w", encoding="utf-8") as f:
            f.write(text)
        click.echo(f"wrote {output}", err=True)
