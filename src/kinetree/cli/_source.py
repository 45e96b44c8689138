"""Where a command's robot comes from: a file or bundled name, an expression, or a planar structure."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any, Callable

import click

from kinetree._errors import KinetreeError, MissingDependencyError

__all__ = ["check_picture_path", "end_link", "is_mechanism", "pairs", "reject_mechanism", "robot_from_options",
           "source_options"]

_MECHANISM_KEY = re.compile(r"^\s*(space|ground|between)\s*=", re.M)
_DH_KEY = re.compile(r"^\s*convention\s*=", re.M)


def is_mechanism(model: str | None) -> bool:
    """A TOML mechanism (``space``, ``ground``, ``[[joint]] between``: :mod:`kinetree.mobility`), not a DH
    table (``convention``)."""
    if model is None or not model.endswith(".toml") or not Path(model).is_file():
        return False
    try:
        import tomllib
    except ImportError:  # Python 3.10
        import tomli as tomllib  # type: ignore[no-redef]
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
                       xacro_args: tuple[str, ...], package_roots: tuple[str, ...], lenient: bool):  # noqa: ANN201
    """The robot the source options describe; exactly one of MODEL, --expr, --planar."""
    given = [x for x, v in (("MODEL", model), ("--expr", expr), ("--planar", planar)) if v is not None]
    if len(given) != 1:
        raise KinetreeError("give one robot: MODEL (a file or bundled robot name), --expr or --planar"
                            + (f"; got {', '.join(given)}" if given else ""))
    if expr is not None:
        from kinetree.io._expression import robot_from_expression

        return robot_from_expression(expr, pairs("--param", params, True), name=name or "expression")
    if planar is not None:
        from kinetree.planar import PlanarChain

        chain = PlanarChain.from_structure(planar, _numbers("--lengths", lengths) or [],
                                           base=tuple(_numbers("--base", base) or (0.0, 0.0, 0.0)),
                                           gripper=gripper, name=name)
        return chain.robot()
    from kinetree._load import load

    context = click.get_current_context(silent=True)
    reject_mechanism(model, context.info_name if context is not None and context.info_name else "this command")
    robot = load(model, strict=not lenient, args=pairs("--arg", xacro_args, False),  # type: ignore[arg-type]
                 package_roots=package_roots)
    for d in getattr(robot.source, "diagnostics", ()):  # lenient repairs and other warnings
        click.echo(str(d), err=True)
    return robot


def end_link(robot: Any, link: str | None) -> str:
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
