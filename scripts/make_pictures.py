"""Regenerate the README pictures in docs/images/ by calling the ``kinetree`` command line.

Run from the repository root: ``python scripts/make_pictures.py`` (needs the ``plot`` extra). The pictures
are deterministic: fixed seeds, fixed configurations.
"""

from __future__ import annotations

import sys
from pathlib import Path

IMAGES = Path(__file__).resolve().parent.parent / "docs" / "images"

COMMANDS = [
    ["plot", "planar_3r", "--q", "0.5 -0.9 0.7", "-o", "robot_planar_3r.png"],
    ["workspace", "planar_3r", "--samples", "1000000", "--resolution", "0.02", "--seed", "0", "--quiet",
     "--q", "0.5 -0.9 0.7", "--plot", "workspace_planar_3r.png"],
    ["workspace", "--planar", "RR", "--lengths", "1 0.5", "--samples", "1000000", "--resolution", "0.01",
     "--quiet", "--plot", "workspace_2r.png"],
    ["cspace", "--planar", "RR", "--lengths", "1 0.5", "--quantity", "reach", "-o", "cspace_2r.png"],
    ["workspace", "planar_3r", "--samples", "1000000", "--resolution", "0.04", "--seed", "0", "--quiet",
     "--color", "planar", "--q", "0.5 -0.9 0.7", "--plot", "workspace_manipulability.png"],
]


def kinetree(argv: list[str]) -> None:
    """Run ``kinetree ARGV`` in this process, as the installed command does."""
    from kinetree.cli import cli, main
    from kinetree.cli._spaces import SPACES_COMMANDS

    for command in SPACES_COMMANDS:  # registered by kinetree.cli already; idempotent otherwise
        if command.name not in cli.commands:
            cli.add_command(command)
    try:
        main(argv)
    except SystemExit as e:
        if e.code:
            raise


def ik_picture(path: Path) -> None:
    """The planar 3R arm's two closed-form branches (``PlanarChain.ik``) for one target, and what the
    numeric solver (``kinetree.ik.solve``) finds from the stretched-out arm."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from kinetree import ik
    from kinetree.model import Robot
    from kinetree.planar import PlanarChain, se2_to_se3
    from kinetree.viz._robot import draw_planar_robot

    chain = PlanarChain.from_structure("RRR", [1.0, 0.8, 0.5], name="planar_3r")
    robot = Robot.from_planar(chain)
    target = np.array([1.1, 0.9, 0.6])  # x, y, φ
    branches = chain.ik(target)
    numeric = ik.solve(robot, se2_to_se3(chain.fk(branches[0]).T_base_flange), robot.link_names[-1],
                       q0=np.zeros(3))
    fig, axes = plt.subplots(1, 3, figsize=(12.0, 4.6))
    names = ["closed form: elbow down", "closed form: elbow up",
             f"ik.solve from q0 = 0: {numeric.iterations} iterations"]
    for ax, q, name in zip(axes, [branches[0], branches[1], numeric.q], names):
        draw_planar_robot(robot, q, ax=ax, frames=False, labels=False,
                          title=f"{name}\nq = ({', '.join(f'{v:.3f}' for v in q)})")
        ax.plot(*target[:2], marker="x", ms=14, mew=3, color="crimson", zorder=7)
        ax.annotate("", xy=target[:2] + 0.35 * np.array([np.cos(target[2]), np.sin(target[2])]), xytext=target[:2],
                    arrowprops={"arrowstyle": "-|>", "color": "crimson", "lw": 2}, zorder=7)
        ax.set_xlim(-0.4, 2.2)
        ax.set_ylim(-0.6, 1.9)
    fig.suptitle("Inverse kinematics of the planar 3R arm: target (x, y, φ) = (1.1, 0.9, 0.6)")
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def run() -> None:
    """Write every picture of :data:`COMMANDS` into docs/images/, then the IK picture."""
    IMAGES.mkdir(parents=True, exist_ok=True)
    for argv in COMMANDS:
        argv = [str(IMAGES / a) if a.endswith(".png") else a for a in argv]
        print("kinetree", " ".join(f"'{a}'" if " " in a else a for a in argv), file=sys.stderr)
        kinetree(argv)
    ik_picture(IMAGES / "ik_planar_3r.png")


if __name__ == "__main__":
    run()
