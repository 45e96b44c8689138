"""The ``kinetree`` command: list, info, check, fk, convert."""

from __future__ import annotations

import json
import os
import sys
import warnings
from typing import TYPE_CHECKING, Any, NoReturn

import click

from kinetree._errors import KinetreeError, URDFError
from kinetree.cli._source import end_link, parse_q, robot_from_options, source_options

if TYPE_CHECKING:
    from kinetree.model import Robot

__all__ = ["cli", "main"]


def _fail(message: str, code: int = 2) -> NoReturn:
    from kinetree._errors import MESSAGE_LIMIT, shorten

    click.echo(f"kinetree: error: {shorten(message, MESSAGE_LIMIT)}", err=True)
    sys.exit(code)


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="kinetree")
def cli() -> None:
    """Exact kinematics of robot mechanisms, no ROS needed.

    MODEL is a URDF, xacro or DH-table (.toml) file or a bundled robot name (see `kinetree list`);
    --expr "Rz(q1) Tx(L) …" or --planar RRP describe a robot inline. `kinetree dof` also reads
    mechanisms (.toml) with closed loops.
    """


@cli.command("list")
@click.option("--json", "as_json", is_flag=True, help='JSON {"robots": [{"name", "description"}]}.')
def list_cmd(as_json: bool) -> None:
    """List the bundled robots."""
    from kinetree.robots import BUNDLED

    if as_json:
        doc = {"robots": [{"name": name, "description": text} for name, text in BUNDLED.items()]}
        click.echo(json.dumps(doc, indent=2, ensure_ascii=False))
        return
    width = max(map(len, BUNDLED))
    for name, text in BUNDLED.items():
        click.echo(f"{name.ljust(width)}  {text}")


_SYMBOLIC_HELP = ("The formulas instead of numbers: T(q) in the joint symbols (and the named constants of "
                  "--expr), x, y, φ for a chain turning about z (needs kinetree[symbolic]).")
_LATEX_HELP = "With --symbolic: LaTeX, ready for a slide (implies --symbolic)."


@cli.command()
@source_options
@click.option("--json", "as_json", is_flag=True, help='JSON {"name", "root", "nq", "dof", "links", "q", '
              '"joints": [{"name", "type", "parent", "child", "axis", "origin", "limits", "mimic", "q"}], '
              '"expression"}.')
@click.option("--symbolic", is_flag=True, help="Also the end link's pose as formulas (see `kinetree fk --symbolic`).")
@click.option("--latex", is_flag=True, help=_LATEX_HELP)
def info(as_json: bool, symbolic: bool, latex: bool, **source: Any) -> None:
    """Links, joints (type, axis, limits), nq, the tree drawn as text, and the lecture's transform product."""
    from kinetree.cli._format import joint_table, robot_json, summary, tree_text

    if symbolic or latex:
        from kinetree.cli._symbolic import check_symbolic_options

        check_symbolic_options(json=as_json)  # (and sympy installed) before any output
    robot = robot_from_options(**source)
    if as_json:
        click.echo(json.dumps(robot_json(robot, _product(robot)), indent=2, ensure_ascii=False))
        return
    click.echo(summary(robot))
    click.echo(f"q = ({', '.join(robot.joint_names)})\n")
    click.echo(joint_table(robot) + "\n")
    click.echo(tree_text(robot))
    product = _product(robot)
    if product:
        click.echo(f"\nT_{robot.root_link}_{robot.link_names[-1]} = {product}")
    if symbolic or latex:
        from kinetree.cli._symbolic import print_symbolic_pose

        click.echo("")
        print_symbolic_pose(robot, end_link(robot, None), latex)


def _product(robot: Robot) -> str | None:
    """The robot as a product of elementary transforms, when it is a chain that has one."""
    from kinetree._errors import ModelError
    from kinetree.io import ExpressionError, expression_of

    try:
        return expression_of(robot)
    except (ExpressionError, ModelError):
        return None


@cli.command()
@click.argument("model")
@click.option("--arg", "xacro_args", multiple=True, metavar="NAME=VALUE", help="A xacro argument.")
@click.option("--package-root", "package_roots", multiple=True, metavar="DIR",
              help="A folder holding ROS packages, for $(find pkg) in xacro and package:// meshes (repeatable).")
@click.option("--lenient", is_flag=True, help="Report repairable problems as warnings, as --lenient loads do.")
@click.option("--meshes", type=click.Choice(["warning", "error", "ignore"]), default="warning", show_default=True,
              help="What a mesh file that view/render would not find is (searched in --package-root, "
              "$ROS_PACKAGE_PATH, the file's folder).")
@click.option("--json", "as_json", is_flag=True, help='JSON {"model", "errors", "warnings", "diagnostics": '
              '[{"file", "line", "column", "severity", "message"}]} (also for a file that cannot be read: exit 2).')
def check(model: str, xacro_args: tuple[str, ...], package_roots: tuple[str, ...], lenient: bool, meshes: str,
          as_json: bool) -> None:
    """Print every diagnostic as file:line: error: …; exit 1 if there is any error (warnings: 0)."""
    from kinetree._load import check_description
    from kinetree.cli._format import diagnostics_json
    from kinetree.cli._source import is_mechanism, pairs

    try:
        if is_mechanism(model):  # what `kinetree dof` reads: does it read?
            diagnostics = _check_mechanism(model)
        else:
            diagnostics = check_description(model, args=pairs("--arg", xacro_args, False),
                                            package_roots=package_roots, strict=not lenient, meshes=meshes)
    except (KinetreeError, OSError) as e:
        if not as_json or isinstance(e, URDFError):
            raise
        message = str(e) if isinstance(e, KinetreeError) else f"{e.strerror or e}"  # no file to read at all
        click.echo(json.dumps({"model": model, "errors": 1, "warnings": 0, "diagnostics": [
            {"file": model, "line": None, "column": None, "severity": "error", "message": message}]}, indent=2))
        sys.exit(2)
    errors = sum(d.severity == "error" for d in diagnostics)
    warnings = len(diagnostics) - errors
    if as_json:
        click.echo(json.dumps({"model": model, "errors": errors, "warnings": warnings,
                               "diagnostics": diagnostics_json(diagnostics)}, indent=2))
    else:
        for d in diagnostics:
            click.echo(str(d))
        click.echo(f"{model}: {errors} error(s), {warnings} warning(s)", err=True)
    sys.exit(1 if errors else 0)


def _check_mechanism(model: str) -> tuple:
    """The mechanism file's one error as a diagnostic (the reader stops at the first), or none."""
    from kinetree._errors import Diagnostic
    from kinetree.mobility import Mechanism, MechanismError

    try:
        Mechanism.from_toml(model)
    except MechanismError as e:
        return (Diagnostic(model, 0, "error", ": ".join(p for p in (e.where, e.reason) if p)),)
    return ()


@cli.command()
@source_options
@click.option("--q", "q_text", metavar="'v1 v2 …'", help="Configuration: nq numbers, or name=value pairs "
              "(planar/floating values joined by ':'). Default: the neutral configuration.")
@click.option("--deg", is_flag=True, help="Angles of --q in degrees (printed results stay in radians).")
@click.option("--link", help="Only this link.")
@click.option("--json", "as_json", is_flag=True, help='JSON {"robot", "q": {joint: value}, "poses": {link: 4×4}}.')
@click.option("--symbolic", is_flag=True, help=_SYMBOLIC_HELP + " One link: --link, or the end of the trunk.")
@click.option("--latex", is_flag=True, help=_LATEX_HELP)
def fk(q_text: str | None, deg: bool, link: str | None, as_json: bool, symbolic: bool, latex: bool,
       **source: Any) -> None:
    """Base-frame pose of every link (or one) for a configuration; --symbolic: as formulas."""
    from kinetree.cli._format import pose_table, summary

    if symbolic or latex:
        from kinetree.cli._symbolic import check_symbolic_options, print_symbolic_pose

        check_symbolic_options(q=q_text, deg=deg, json=as_json)
        robot = robot_from_options(**source)
        print_symbolic_pose(robot, end_link(robot, link), latex)
        return
    robot = robot_from_options(**source)
    q = parse_q(robot, q_text, deg)
    names = list(robot.link_names) if link is None else [robot.link_names[robot.link_index(link)]]
    # one configuration, printed: the exact reference (microseconds either way)
    poses = robot.fk(q, method="reference") if link is None else robot.fk(q, link, method="reference")[None]
    q_named = {}
    for name in robot.joint_names:
        s = robot.q_slice(name)
        q_named[name] = float(q[s][0]) if s.stop - s.start == 1 else [float(v) for v in q[s]]
    if as_json:
        doc = {"robot": robot.name, "q": q_named,
               "poses": {n: [[float(v) for v in row] for row in T] for n, T in zip(names, poses)}}
        click.echo(json.dumps(doc, indent=2))
        return
    click.echo(summary(robot))
    click.echo("q = " + ", ".join(f"{n}={v:.6g}" if isinstance(v, float) else f"{n}=({', '.join(f'{x:.6g}' for x in v)})"
                                  for n, v in q_named.items()) + "\n")
    click.echo(pose_table(names, poses))


@cli.command()
@source_options
@click.option("-o", "--output", type=click.Path(dir_okay=False), help="The URDF file to write (default: stdout).")
def convert(output: str | None, **source: Any) -> None:
    """Write any robot source (URDF, xacro, DH table, --expr, --planar) as a URDF file."""
    from kinetree.io import urdf_to_string

    text = urdf_to_string(robot_from_options(**source))
    if output is None:
        click.echo(text, nl=False)
        return
    with open(output, "w", encoding="utf-8") as stream:
        stream.write(text)
    click.echo(f"wrote {output}", err=True)


def _register() -> None:
    from kinetree.cli._collide import collide, srdf
    from kinetree.cli._dof import dof
    from kinetree.cli._ik import ik
    from kinetree.cli._jacobian import jacobian
    from kinetree.cli._plan import plan_command
    from kinetree.cli._spaces import SPACES_COMMANDS
    from kinetree.cli._viewer import render, view

    cli.add_command(dof)
    cli.add_command(collide)
    cli.add_command(srdf)
    cli.add_command(jacobian)
    cli.add_command(ik)
    cli.add_command(plan_command)
    cli.add_command(view)
    cli.add_command(render)
    for command in SPACES_COMMANDS:  # workspace, plot, animate, cspace
        cli.add_command(command)


_register()


def _long_options_like(e: click.NoSuchOption) -> list[str]:
    """For an unknown short option such as ``-q``, the command's long options it may have meant (``--q``,
    ``--quiet``); click itself suggests only names close to it by spelling."""
    name = e.option_name
    if e.ctx is None or name.startswith("--") or not name.startswith("-"):
        return []
    longs = [o for p in e.ctx.command.params for o in p.opts + p.secondary_opts if o.startswith("--")]
    return sorted(o for o in longs if o[2:].startswith(name[1:]))


def _one_line_warning(message: Warning | str, category: type, filename: str, lineno: int, file: Any = None,
                      line: str | None = None) -> None:
    click.echo(f"kinetree: warning: {message}", err=True)


def main(argv: list[str] | None = None) -> None:
    """Entry point: run the CLI, turning every error into one line and a non-zero exit code (and every
    warning into one line, without the source line Python's default format adds)."""
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _one_line_warning
            cli.main(args=argv, prog_name="kinetree", standalone_mode=False)
    except click.exceptions.Exit as e:
        sys.exit(e.exit_code)
    except click.NoSuchOption as e:
        e.possibilities = e.possibilities or _long_options_like(e)  # type: ignore[misc]  # click: Final, read later
        e.show()
        sys.exit(e.exit_code)
    except click.ClickException as e:
        e.show()
        sys.exit(e.exit_code)
    except click.exceptions.Abort:
        _fail("aborted", 130)
    except URDFError as e:  # every diagnostic, one per line, as `kinetree check` prints them
        for d in e.diagnostics:
            click.echo(str(d), err=True)
        _fail(f"{len([d for d in e.diagnostics if d.severity == 'error'])} error(s) in the robot description")
    except KinetreeError as e:
        diagnostics = getattr(e, "diagnostics", ())  # an SRDF's: one per line, then the count
        for d in diagnostics:
            click.echo(str(d), err=True)
        _fail(f"{len(diagnostics)} error(s) in {diagnostics[0].file}" if diagnostics else str(e))
    except OSError as e:
        _fail(f"{e.filename or ''}: {e.strerror or e}".lstrip(": "))
    except Exception as e:  # never a traceback for the user; KINETREE_DEBUG=1 shows it
        if os.environ.get("KINETREE_DEBUG"):
            raise
        _fail(f"internal error: {type(e).__name__}: {e} (set KINETREE_DEBUG=1 for the traceback)", 3)
