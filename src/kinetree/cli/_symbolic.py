"""``--symbolic`` and ``--latex`` of ``kinetree fk``, ``kinetree jacobian`` and ``kinetree info``: the formulas.

Pretty text (sympy's unicode printer) or LaTeX ready for a slide; the whole matrix when it fits the terminal
(LaTeX: when no row is longer than 300 characters), else one entry per line. The joint symbols and named constants come
first, the time and size of the derivation last, on stderr; a warning when simplification was skipped.
"""

from __future__ import annotations

import shutil
import time
import warnings
from typing import TYPE_CHECKING, Any, Callable, Sequence

import click

from kinetree._errors import KinetreeError, ModelError, require

if TYPE_CHECKING:
    from kinetree.model import Robot

__all__ = ["check_symbolic_options", "print_symbolic_jacobian", "print_symbolic_pose"]

_ROWS = ("vx", "vy", "vz", "wx", "wy", "wz")


def check_symbolic_options(**given: Any) -> None:
    """Fail when a numeric option (``--q``, ``--deg``, ``--json``) comes with ``--symbolic``/``--latex``, or
    when sympy is missing (before any other work or output)."""
    numeric = [f"--{name}" for name, value in given.items() if value]
    if numeric:
        raise KinetreeError(f"--symbolic prints formulas in the joint symbols; {', '.join(numeric)} "
                            f"{'is' if len(numeric) == 1 else 'are'} for numbers: give one or the other")
    require("symbolic kinematics", "sympy", extra="symbolic")


def _derive(what: Callable[[], Any]) -> tuple[Any, float]:
    """``what()`` timed, with its :class:`~kinetree.symbolic.SimplificationSkipped` warnings on stderr."""
    from kinetree import symbolic

    start = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", symbolic.SimplificationSkipped)
        result = what()
    seconds = time.perf_counter() - start
    for w in caught:
        if issubclass(w.category, symbolic.SimplificationSkipped):
            click.echo(f"warning: {w.message}", err=True)
        else:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    return result, seconds


def _header(robot: Robot, what: str, latex: bool) -> None:
    import sympy

    from kinetree import symbolic

    q = ", ".join(sympy.latex(s) if latex else sympy.pretty(s) for s in symbolic.joint_symbols(robot))
    constants = ", ".join(f"{sympy.latex(k) if latex else sympy.pretty(k)} = {_decimal(v)}"
                          for k, v in symbolic.parameters(robot).items())
    mark = "% " if latex else ""
    click.echo(f"{mark}{robot.name}: {what}, q = ({q})" + (f"; {constants}" if constants else ""))


def _decimal(value: Any) -> str:
    """A named constant's value (a sympy Integer or Float) as the shortest decimal of its float (``2``,
    ``0.5``, ``0.123456789``): not sympy's 15 digits, and ``format(Integer, "g")`` is a TypeError."""
    v = float(value)
    return str(int(v)) if v.is_integer() and abs(v) < 2.0 ** 53 else repr(v)


def _matrix(name: str, M: Any, latex: bool, labels: Callable[[int, int], str], skip: Callable[[int, int], bool]
            ) -> None:
    import sympy

    width = shutil.get_terminal_size((100, 24)).columns
    if latex:
        rows = [sum(len(sympy.latex(e)) for e in M.row(i)) for i in range(M.rows)]
        if max(rows) <= 300:
            click.echo(f"{name} = " + sympy.latex(M, mat_str="bmatrix", mat_delim=""))
            return
    else:
        whole = sympy.pretty(M, use_unicode=True, wrap_line=False)
        if max(map(len, whole.splitlines())) + len(name) + 3 <= width:
            lines = whole.splitlines()
            middle = len(lines) // 2
            for k, line in enumerate(lines):
                click.echo((f"{name} = " if k == middle else " " * (len(name) + 3)) + line)
            return
    for i in range(M.rows):
        for j in range(M.cols):
            if skip(i, j):
                continue
            label = labels(i, j)
            if latex:
                click.echo(f"{label} = {sympy.latex(M[i, j])}")
            else:
                lines = sympy.pretty(M[i, j], use_unicode=True, wrap_line=False).splitlines()
                for k, line in enumerate(lines):
                    click.echo((f"{label} = " if k == len(lines) // 2 else " " * (len(label) + 3)) + line)


def _stats(seconds: float, exprs: Sequence[Any]) -> None:
    import sympy

    ops = sum(sympy.count_ops(e) for e in exprs)
    chars = sum(len(str(e)) for e in exprs)
    click.echo(f"derived in {seconds:.2f} s: {ops} operations (sympy.count_ops), {chars} characters", err=True)


def print_symbolic_pose(robot: Robot, link: str, latex: bool) -> None:
    """``T_root_link(q)`` of ``link``, and (x, y, φ) when the path turns about z only."""
    from kinetree import symbolic

    def derive() -> tuple[Any, Any]:
        T = symbolic.fk(robot, link)
        try:
            planar = symbolic.planar_pose(robot, link)
        except ModelError:
            planar = None
        return T, planar

    (T, planar), seconds = _derive(derive)
    _header(robot, f"pose of {link!r} in {robot.root_link!r}", latex)
    _matrix("T", T, latex, lambda i, j: f"T_{{{i + 1}{j + 1}}}" if latex else f"T{i + 1}{j + 1}",
            lambda i, j: i == 3)
    if planar is not None:
        import sympy

        for name, tex, value in zip(("x", "y", "φ"), ("x", "y", r"\varphi"), planar):
            click.echo(f"{tex} = {sympy.latex(value)}" if latex else
                       f"{name} = {sympy.pretty(value, use_unicode=True, wrap_line=False)}")
    _stats(seconds, list(T))


def print_symbolic_jacobian(robot: Robot, link: str, frame: str, columns: Sequence[str], latex: bool) -> None:
    """The Jacobian of ``link`` in ``frame`` (linear rows first), entries labelled by row and column."""
    from kinetree import symbolic

    J, seconds = _derive(lambda: symbolic.jacobian(robot, link, frame=frame))
    _header(robot, f"Jacobian of {link!r} ({frame}), rows {', '.join(_ROWS)}", latex)
    _matrix("J", J, latex, lambda i, j: f"J_{{{i + 1},{j + 1}}}" if latex else f"J[{_ROWS[i]}, {columns[j]}]",
            lambda i, j: J[i, j] == 0)
    _stats(seconds, list(J))
