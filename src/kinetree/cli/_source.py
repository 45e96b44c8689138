"""Where a command's robot comes from: a file or bundled name, an expression, or a planar structure."""

from __future__ import annotations

import re
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable

import click

from kinetree._errors import KinetreeError, MissingDependencyError

if TYPE_CHECKING:
    import numpy as np

    from kinetree.model import Robot

__all__ = ["check_picture_path", "end_link", "is_mechanism", "pairs", "parse_q", "reject_mechanism",
           "robot_from_options", "source_options"]

_MECHANISM_KEY = re.compile(r"^\s*(space|ground|between)\s*=", re.MULTILINE)
_DH_KEY = re.compile(r"^\s*convention\s*=", re.MULTILINE)


def is_mechanism(model: str | None) -> bool:
    """A TOML mechanism (``space``, ``ground``, ``[[joint]] between``: :mod:`kinetree.mobility`), not a DH
    table (``convention``)."""
    if model is None or not model.endswith(".toml") or not Path(model).is_file():
        return False
    try:
        import tomllib
    except ImportError:  # Python 3.10
        import tomli as tomllib
    from kinetree.io._dh import is_mechanism_table

    text = Path(model).read_text(encoding="utf-8", errors="replace")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError:  # the reader that takes it says what is wrong
        return _DH_KEY.search(text) is None and _MECHANISM_KEY.search(text) is not None
    return is_mechanism_table(data)


def reject_mechanism(model: str | None, command: str) -> None:
    """The error for a mechanism given to a command that takes robots: ``kinetree dof`` reads it."""
    if is_mechanism(model):
        raise KinetreeError(f"{model} is a mechanism description, not a robot (`kinetree {command}` takes a "
                            f"URDF, xacro or DH-table file or a bundled robot); use `kinetree dof {model}`")


def pairs(option: str, items: tuple[str, ...], number: bool) -> dict[str, Any]:
    """``NAME=VALUE`` items of a repeatable option as a dict (values as floats when ``number``)."""
    out: dict[str, Any] = {}
    for item in items:
        try:
            item.encode("utf-8")
        except UnicodeEncodeError as e:  # bytes the locale could not decode reach Python as lone surrogates
            bad = item[e.start].encode("utf-8", "surrogateescape")
            raise KinetreeError(f"{option} {item.encode('utf-8', 'surrogateescape')!r}: byte {bad!r} is not valid "
                                "UTF-8 text; give the value as UTF-8") from None
        name, sep, value = item.partition("=")
        if not sep or not name:
            raise KinetreeError(f"{option} {item!r}: expected NAME=VALUE")
        if name in out:
            raise KinetreeError(f"{option} {name!r} is given twice")
        if number:
            try:
                out[name] = float(value)
            except ValueError:
                raise KinetreeError(f"{option} {item!r}: {value!r} is not a number") from None
        else:
            out[name] = value
    return out


def _numbers(option: str, text: str | None) -> list[float] | None:
    if text is None:
        return None
    try:
        return [float(t) for t in text.replace(",", " ").split()]
    except ValueError:
        raise KinetreeError(f"{option} {text!r}: expected numbers separated by spaces or commas") from None


def source_options(command: Callable[..., Any]) -> Callable[..., Any]:
    """MODEL (a URDF/xacro/DH-table file or a bundled robot) or --expr / --planar, with their settings."""
    options = [
        click.argument("model", required=False),
        click.option("--expr", metavar="'Rz(q1) Tx(L) …'", help="A product of elementary transforms "
                     "(the lecture's notation) instead of MODEL."),
        click.option("--param", "params", multiple=True, metavar="NAME=VALUE",
                     help="A named constant of --expr (repeatable), e.g. --param L=0.5."),
        click.option("--planar", metavar="RRP…", help="A planar chain: R(q) Tx(l) per R, R(l) Tx(q) per P."),
        click.option("--lengths", metavar="'l1 l2 …'", help="The l_i of --planar."),
        click.option("--base", metavar="'x y phi'", help="Base pose of --planar in the plane."),
        click.option("--gripper", type=float, default=0.0, show_default=True, help="Gripper length of --planar."),
        click.option("--name", help="Robot name for --expr / --planar."),
        click.option("--arg", "xacro_args", multiple=True, metavar="NAME=VALUE", help="A xacro argument."),
        click.option("--package-root", "package_roots", multiple=True, metavar="DIR",
                     help="A folder holding ROS packages, for $(find pkg) in xacro (repeatable)."),
        click.option("--lenient", is_flag=True, help="Repair what can be repaired (missing limits, unknown "
                     "mimic leaders) with a warning."),
    ]
    for option in reversed(options):
        command = option(command)
    return command


def robot_from_options(model: str | None, expr: str | None, params: tuple[str, ...], planar: str | None,
                       lengths: str | None, base: str | None, gripper: float, name: str | None,
                       xacro_args: tuple[str, ...], package_roots: tuple[str, ...], lenient: bool) -> Robot:
    """The robot the source options describe; exactly one of MODEL, --expr, --planar."""
    given = [x for x, v in (("MODEL", model), ("--expr", expr), ("--planar", planar)) if v is not None]
    if len(given) != 1:
        raise KinetreeError("give one robot: MODEL (a file or bundled robot name), --expr or --planar"
                            + (f"; got {', '.join(given)}" if given else ""))
    if expr is not None:
        from kinetree.io._expression import robot_from_expression

        return robot_from_expression(expr, pairs("--param", params, True), name=name or "expression")
    if planar is not None:
        from kinetree.model import Robot

        return Robot.from_planar(planar, _numbers("--lengths", lengths) or [],
                                 base=tuple(_numbers("--base", base) or (0.0, 0.0, 0.0)), gripper=gripper, name=name)
    from kinetree._load import load

    context = click.get_current_context(silent=True)
    reject_mechanism(model, context.info_name if context is not None and context.info_name else "this command")
    robot = load(model, strict=not lenient, args=pairs("--arg", xacro_args, False),  # type: ignore[arg-type]
                 package_roots=package_roots)
    for d in getattr(robot.source, "diagnostics", ()):  # lenient repairs and other warnings
        click.echo(str(d), err=True)
    return robot


def end_link(robot: Robot, link: str | None) -> str:
    """``link`` when given (an unknown name is the error listing the links), else the robot's default end link
    (``kinetree.model.default_end_link``), said on stderr: every command that needs one picks it the same way."""
    if link is not None:
        return robot.link_names[robot.link_index(link)]
    from kinetree.model import end_link_choice

    choice = end_link_choice(robot)
    click.echo(f"link: {choice.link} (default: {choice.reason()}; --link to choose)", err=True)
    return choice.link


def check_picture_path(path: str) -> None:
    """Fail before any work when matplotlib cannot write a picture with ``path``'s suffix."""
    try:
        from matplotlib.backend_bases import FigureCanvasBase
    except ImportError:
        raise MissingDependencyError("drawing a picture", "matplotlib", extra="plot") from None
    suffix = Path(path).suffix.lower().lstrip(".")
    supported = FigureCanvasBase.get_supported_filetypes()
    if suffix not in supported:
        raise KinetreeError(f"cannot write a picture as {Path(path).name!r}; valid suffixes are: "
                            + ", ".join(f"'.{s}'" for s in sorted(supported)))


# ----- --q: a configuration on the command line -------------------------------------------------------
def _angle_coordinates(robot: Robot) -> dict[int, str]:
    """q index → joint name of every angle (revolute/continuous joints, a planar joint's θ)."""
    from kinetree.joints import JointType

    out = {}
    for j, c in zip(robot.joints, robot.coordinates):
        if j.nq and j.type in (JointType.REVOLUTE, JointType.CONTINUOUS):
            out[c.start] = j.name
        elif j.nq and j.type is JointType.PLANAR:
            out[c.start + 2] = j.name
    return out


def _check_q(robot: Robot, q: np.ndarray, deg: bool) -> np.ndarray:
    """``q`` with its angles in radians (``deg``: they were given in degrees); a warning on stderr for each
    value outside its joint's limits, and for angles that look like degrees."""
    import math

    import numpy as np

    angles = _angle_coordinates(robot)
    q = np.array(q, dtype=float)
    if deg:
        for k in angles:
            q[k] = math.radians(q[k])
    lo, hi = robot.lower_limits, robot.upper_limits
    names = {c.start + i: j.name for j, c in zip(robot.joints, robot.coordinates) if j.nq for i in range(j.nq)}
    for k, name in names.items():
        unit = "rad" if k in angles else "m"
        if not deg and k in angles and abs(q[k]) > 2 * math.pi:
            click.echo(f"warning: joint {name!r} = {q[k]:g}: more than a turn; angles are radians (--deg reads "
                       "them as degrees)", err=True)
        elif q[k] < lo[k] - 1e-12 or q[k] > hi[k] + 1e-12:
            click.echo(f"warning: joint {name!r} = {q[k]:g} {unit} is outside its limits [{lo[k]:g}, {hi[k]:g}] "
                       f"{unit}", err=True)
    return q


def parse_q(robot: Robot, text: str | None, deg: bool = False) -> np.ndarray:
    """``"v1 v2 …"`` (all nq values) or ``"name=value …"`` (the rest neutral); angles in radians, or degrees
    with ``deg``; values outside the limits (or angles that look like degrees) warned about on stderr."""
    q = _read_q(robot, text)
    return q if text is None else _check_q(robot, q, deg)


def _read_q(robot: Robot, text: str | None) -> np.ndarray:
    import numpy as np

    from kinetree._errors import ConfigurationError

    if text is None:
        return robot.neutral_configuration()
    tokens = text.replace(",", " ").split()
    if tokens and all("=" in t for t in tokens):
        values = {}
        for t in tokens:
            name, _, value = t.partition("=")
            if name in values:
                raise ConfigurationError(f"--q: joint {name!r} is given twice")
            try:
                values[name] = [float(v) for v in value.split(":")]
            except ValueError:
                raise ConfigurationError(f"--q: {t!r}: {value!r} is not a number") from None
        return robot.configuration({k: v if len(v) > 1 else v[0] for k, v in values.items()})
    try:
        q = np.array([float(t) for t in tokens])
    except ValueError as e:
        raise ConfigurationError(f"--q: {e}; expected {robot.nq} numbers or name=value pairs") from None
    if q.shape != (robot.nq,):
        raise ConfigurationError(
            f"--q: got {len(tokens)} value(s), {robot.name} needs nq = {robot.nq} "
            f"({', '.join(robot.joint_names)}); or give name=value pairs")
    return q
