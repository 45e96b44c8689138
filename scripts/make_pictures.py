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


def run() -> None:
    """Write every picture of :data:`COMMANDS` into docs/images/."""
    IMAGES.mkdir(parents=True, exist_ok=True)
    for argv in COMMANDS:
        argv = [str(IMAGES / a) if a.endswith(".png") else a for a in argv]
        print("kinetree", " ".join(f"'{a}'" if " " in a else a for a in argv), file=sys.stderr)
        kinetree(argv)


if __name__ == "__main__":
    run()
