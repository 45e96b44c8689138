"""``kinetree ik``: the configuration that puts a link at a pose (numeric IK, within joint limits)."""

from __future__ import annotations

import json
from typing import Any

import click

from kinetree.cli._source import end_link, parse_q, robot_from_options, source_options

__all__ = ["ik"]


def _numbers(text: str, n: int, option: str) -> list[float]:
    try:
        values = [float(v) for v in text.replace(",", " ").split()]
    except ValueError:
        raise click.BadParameter(f"{text!r} is not {n} numbers", param_hint=option) from None
    if len(values) != n or not all(abs(v) < float("inf") for v in values):
        raise click.BadParameter(f"expected {n} finite numbers, got {text!r}", param_hint=option)
    return values


@click.command()
@source_options
@click.option("--link", help="The link to place (default: the robot's end link, as every command picks it).")
@click.option("--xyz", required=True, metavar="'x y z'", help="Target position of the link origin, base frame, m.")
@click.option("--rpy", metavar="'r p y'", help="Target orientation as roll, pitch, yaw (rad, URDF convention).")
@click.option("--quat-xyzw", "quat", metavar="'x y z w'", help="Target orientation as a quaternion (x y z w).")
@click.option("--position-only", is_flag=True, help="Reach the position, any orientation.")
@click.option("--q0", "q0_text", metavar="'v1 v2 …'", help="Start (seed 0): nq numbers or name=value pairs.")
@click.option("--seeds", type=click.IntRange(min=1), default=64, show_default=True,  # kinetree.ik DEFAULT_SEEDS
              help="Starts tried in turn until one converges (after --q0: random within the limits).")
@click.option("--json", "as_json", is_flag=True, help='JSON {"robot", "link", "converged", "q" (by joint), '
              '"position_error", "rotation_error", "iterations", "seed"}.')
def ik(link: str | None, xyz: str, rpy: str | None, quat: str | None, position_only: bool, q0_text: str | None,
       seeds: int, as_json: bool, **source: Any) -> None:
    """Joint values that put a link at a pose (or a position), within the joint limits; exit status 1
    when no start converged (the best configuration found is printed)."""
    import numpy as np

    from kinetree import ik as ik_
    from kinetree.spatial import quat_xyzw_to_matrix, rpy_to_matrix

    if rpy is not None and quat is not None:
        raise click.UsageError("give --rpy or --quat-xyzw, not both")
    if position_only and (rpy is not None or quat is not None):
        raise click.UsageError("--position-only ignores the orientation: drop --rpy/--quat-xyzw")
    robot = robot_from_options(**source)
    link = end_link(robot, link)
    p = np.array(_numbers(xyz, 3, "--xyz"))
    if position_only:
        target: Any = p
    else:
        T = np.eye(4)
        T[:3, 3] = p
        if quat is not None:
            x = np.array(_numbers(quat, 4, "--quat-xyzw"))
            if not np.linalg.norm(x) > 0:
                raise click.BadParameter("a zero quaternion is not a rotation", param_hint="--quat-xyzw")
            T[:3, :3] = quat_xyzw_to_matrix(x / np.linalg.norm(x))
        elif rpy is not None:
            T[:3, :3] = rpy_to_matrix(np.array(_numbers(rpy, 3, "--rpy")))
        target = T
    q0 = None if q0_text is None else parse_q(robot, q0_text)
    r = ik_.solve(robot, target, link, q0=q0, seeds=seeds, position_only=position_only)
    names = [j.name for j in robot.joints if j.nq]
    values = {name: [float(v) for v in r.q[robot.q_slice(name)]] for name in names}
    if as_json:
        click.echo(json.dumps({"robot": robot.name, "link": link, "converged": bool(r.converged),
                               "q": {k: (v[0] if len(v) == 1 else v) for k, v in values.items()},
                               "position_error": float(r.position_error), "rotation_error": float(r.rotation_error),
                               "iterations": int(r.iterations), "seed": int(r.seed)}, indent=2))
    else:
        state = "converged" if r.converged else "NOT converged (the best configuration found)"
        click.echo(f"{robot.name}: {link!r} at the target — {state}")
        width = max(len(n) for n in names)
        for name, v in values.items():
            click.echo(f"  {name:<{width}}  " + " ".join(f"{x: .9f}" for x in v))
        click.echo(f"position error {float(r.position_error):.3g} m, rotation error {float(r.rotation_error):.3g} rad"
                   + (" (ignored: --position-only)" if position_only else "")
                   + f"; {int(r.iterations)} iterations, seed {int(r.seed)}")
    if not r.converged:
        raise SystemExit(1)
