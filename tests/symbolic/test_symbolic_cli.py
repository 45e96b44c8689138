"""``kinetree fk/jacobian/info --symbolic [--latex]``: the formulas as text or LaTeX, the time and size on
stderr, the warning when simplification is skipped, errors without tracebacks (sympy missing included)."""

from __future__ import annotations

import sys

import pytest

pytest.importorskip("sympy")

from tests.cli._helpers import run
from tests.symbolic._helpers import LECTURE_CHAIN
from tests.test_missing_dependency import hide


def test_fk_prints_the_lecture_formula(capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "120")
    code, out, err = run(capsys, "fk", "planar_3r", "--symbolic")
    assert code == 0, err
    assert out.startswith("planar_3r: pose of 'gripper' in 'base', q = (θ₁, θ₂, θ₃)\n")
    assert "x = cos(θ₁) + 0.8⋅cos(θ₁ + θ₂) + 0.5⋅cos(θ₁ + θ₂ + θ₃)\n" in out
    assert "y = sin(θ₁) + 0.8⋅sin(θ₁ + θ₂) + 0.5⋅sin(θ₁ + θ₂ + θ₃)\n" in out and out.endswith("φ = θ₁ + θ₂ + θ₃\n")
    assert "T = ⎢" in out and "⎡cos(θ₁ + θ₂ + θ₃)  -sin(θ₁ + θ₂ + θ₃)  0" in out  # the whole matrix: it fits
    link, derived = err.splitlines()[:2]  # the default link said first, as every command says it
    assert link.startswith("link: gripper (default:")
    assert derived.startswith("derived in ") and "operations (sympy.count_ops)" in derived


def test_latex_for_a_slide(capsys):
    code, out, _ = run(capsys, "fk", "planar_3r", "--latex")
    assert code == 0
    lines = out.splitlines()
    assert lines[0].startswith("% planar_3r: pose of 'gripper'") and lines[1].startswith(r"T = \begin{bmatrix}")
    assert lines[-1] == r"\varphi = \theta_{1} + \theta_{2} + \theta_{3}"


def test_an_inline_chain_keeps_its_constant(capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "80")  # too narrow for the matrix: one entry per line
    code, out, _ = run(capsys, "info", "--expr", LECTURE_CHAIN, "--param", "L=0.5", "--symbolic")
    assert code == 0
    assert "expression: pose of 'flange' in 'base', q = (θ₁, θ₂, θ₃, θ₄, θ₅, θ₆); L = 0.5" in out
    assert "T34 = 2⋅L⋅sin(θ₂) + L⋅cos(θ₂)⋅cos(θ₅) + L⋅cos(θ₂) - L + θ₃⋅sin(θ₂) + θ₄⋅cos(θ₂)\n" in out
    assert "x = " not in out  # the chain turns about x and y too: no planar read-out


def test_the_constants_are_printed_as_given(capsys):
    code, out, err = run(capsys, "fk", "--expr", "Rz(θ1) Tx(L) Rz(θ2) Tx(L2)", "--param", "L=0.123456789",
                         "--param", "L2=2", "--symbolic")
    assert code == 0, err  # an Integer value (L2 = 2) was an internal error: format(Integer, "g")
    assert out.splitlines()[0].endswith("q = (θ₁, θ₂); L = 0.123456789, L₂ = 2")
    code, out, err = run(capsys, "fk", "--expr", "Rz(θ1) Tx(L)", "--param", "L=0.5", "--latex")
    assert code == 0 and out.splitlines()[0].endswith("q = (\\theta_{1}); L = 0.5"), out  # not 0.500000000000000


def test_jacobian_labels_rows_and_columns(capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "40")
    code, out, _ = run(capsys, "jacobian", "planar_3r", "--symbolic", "--frame", "world")
    assert code == 0
    assert "Jacobian of 'gripper' (world), rows vx, vy, vz, wx, wy, wz" in out
    assert "J[vx, theta2] = sin(θ₁)\n" in out and "J[wz, theta3] = 1\n" in out
    assert "J[vz, theta1]" not in out  # zeros are left out


def test_a_skipped_simplification_is_said(capsys, monkeypatch):
    from kinetree.symbolic import _fk

    monkeypatch.setattr(_fk.fk, "__kwdefaults__", {"simplify": True, "budget": 2})  # entries of 3 terms or more
    code, out, err = run(capsys, "fk", "lecture_chain", "--symbolic")
    assert code == 0 and "pose of 'flange'" in out
    assert "warning: the pose of 'flange': simplification skipped for size" in err


@pytest.mark.parametrize("argv, message", [
    (("fk", "planar_3r", "--symbolic", "--q", "0 0 0"), "--q is for numbers"),
    (("jacobian", "planar_3r", "--latex", "--json", "--deg"), "--deg, --json are for numbers"),
    (("fk", "planar_3r", "--symbolic", "--link", "nope"), "link 'nope' not found; links are: 'base'"),
])
def test_errors_are_one_line(argv, message, capsys):
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == "" and message in err and "Traceback" not in err


def test_without_sympy_the_cli_names_the_extra(capsys, monkeypatch):
    import kinetree.symbolic

    for name in [n for n in kinetree.symbolic.__all__ if n in vars(kinetree.symbolic)]:  # cached lazy exports
        monkeypatch.delattr(kinetree.symbolic, name)
    for name in [m for m in sys.modules if m.startswith("kinetree.symbolic.")]:
        monkeypatch.delitem(sys.modules, name)
    hide(monkeypatch, "sympy")
    code, out, err = run(capsys, "fk", "planar_3r", "--symbolic")
    assert (code, out) == (2, "")
    assert err == 'kinetree: error: symbolic kinematics needs sympy: pip install "kinetree[symbolic]"\n'
