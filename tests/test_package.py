"""The package's shape: public names, layering, a light import, modules that stay small."""

from __future__ import annotations

import ast
import importlib
import inspect
import subprocess
import sys
from pathlib import Path

import pytest

import kinetree

SRC = Path(kinetree.__file__).parent
PUBLIC = ["kinetree", "kinetree.spatial", "kinetree.spatial.plane", "kinetree.joints", "kinetree.engine", "kinetree.model",
          "kinetree.io", "kinetree.io.urdf", "kinetree.planar", "kinetree.robots", "kinetree.cli",
          "kinetree.mobility", "kinetree.spaces", "kinetree.symbolic", "kinetree.viz", "kinetree.viewer",
          "kinetree.collision", "kinetree.planning"]

#: Layers, lowest first: a module may import kinetree modules of its own layer or below only.
LAYERS = ["_errors", "_lazy", "spatial", "joints", "engine", "model", "robots", "io", "_load", "planar", "fk", "ik",
          "collision", "planning", "symbolic", "mobility", "spaces", "viz", "viewer",
          "cli", "__init__", "__main__"]
#: The sanctioned upward imports: the named constructors Robot.from_urdf / from_expression / from_dh /
#: from_planar call the readers above the model, inside the classmethod. Kinematics never goes upward:
#: Robot.fk runs kinetree.engine, below the model (no model↔fk or model↔engine cycle).
FACADE = {("model", "io"), ("model", "planar")}


@pytest.mark.parametrize("module", PUBLIC)
def test_all_is_complete_and_documented(module):
    mod = importlib.import_module(module)
    assert mod.__doc__
    for name in mod.__all__:
        obj = getattr(mod, name)
        if not (inspect.isclass(obj) or inspect.isfunction(obj) or inspect.ismodule(obj)):
            continue  # constants and type aliases (Union, Literal) are documented where they are defined
        doc = obj.__dict__.get("__doc__") if inspect.isclass(obj) else obj.__doc__
        assert doc and doc.strip(), f"{module}.{name} has no docstring"
        assert not doc.startswith(f"{obj.__name__}("), f"{module}.{name}: only the dataclass' generated docstring"


def _layer(module: str) -> int:
    part = module.split(".")[1] if "." in module else "__init__"
    return LAYERS.index(part)


def _imports(path: Path) -> list[tuple[str, bool]]:
    """(imported kinetree module, at module level?) for every import in ``path``."""
    tree = ast.parse(path.read_text())
    top = {id(n) for n in tree.body}
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [node.module]
        elif isinstance(node, ast.ImportFrom) and node.level:
            continue  # relative: same package
        elif isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        else:
            continue
        found += [(n, id(node) in top) for n in names if n.startswith("kinetree.")]
    return found


@pytest.mark.parametrize("path", sorted(SRC.rglob("*.py")), ids=lambda p: str(p.relative_to(SRC)))
def test_layers_import_only_downward(path):
    rel = path.relative_to(SRC)
    me = "kinetree." + ".".join(rel.with_suffix("").parts)
    for target, _ in _imports(path):
        mine, theirs = _layer(me), _layer(target)
        pair = (LAYERS[mine], LAYERS[theirs])
        assert theirs <= mine or pair in FACADE, f"{me} imports {target}: {pair[0]} is below {pair[1]}"


def test_no_import_cycle_between_packages():
    edges: dict[str, set[str]] = {}
    for path in SRC.rglob("*.py"):
        me = LAYERS[_layer("kinetree." + ".".join(path.relative_to(SRC).with_suffix("").parts))]
        for target, _ in _imports(path):
            them = LAYERS[_layer(target)]
            if them != me and (me, them) not in FACADE:
                edges.setdefault(me, set()).add(them)
    for a, targets in edges.items():
        for b in targets:
            assert a not in edges.get(b, set()), f"{a} and {b} import each other"
    assert not any("fk" in pair or "engine" in pair for pair in FACADE)
    assert "fk" not in edges.get("model", set()) and "model" not in edges.get("engine", set())


def _module(path: Path) -> str:
    """``kinetree.a.b`` of ``src/kinetree/a/b.py`` (``kinetree.a`` of ``a/__init__.py``)."""
    parts = ("kinetree",) + path.relative_to(SRC).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _every_import(path: Path, modules: set[str]) -> set[str]:
    """Every module of ``modules`` that ``path`` imports, at module level or inside a function (relative
    imports resolved; ``from m import x`` is module ``m.x`` when there is one, else ``m``), except under
    ``if TYPE_CHECKING:``."""
    tree = ast.parse(path.read_text())
    typing_only = {id(n) for node in ast.walk(tree) if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test)
                   for n in ast.walk(node)}
    me = _module(path)
    package = me if path.name == "__init__.py" else me.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(tree):
        if id(node) in typing_only:
            continue
        if isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                base = ".".join(up + ([node.module] if node.module else []))
            found |= {f"{base}.{a.name}" if f"{base}.{a.name}" in modules else base for a in node.names}
        elif isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
    return found


def test_no_import_cycle_within_a_package():
    """The modules of one package (its ``__init__`` included) import each other without a cycle, counting
    the imports inside functions too: a lazy import still ties two modules together."""
    paths = {_module(p): p for p in SRC.rglob("*.py")}
    package_of = {m: m if p.name == "__init__.py" else m.rpartition(".")[0] for m, p in paths.items()}
    graph = {m: {t for t in _every_import(p, set(paths)) if t in paths and t != m
                 and (package_of[t] == package_of[m] or t == package_of[m])} for m, p in paths.items()}
    state: dict[str, int] = {}  # 1: on the current path, 2: done

    def visit(m: str, path: list[str]) -> None:
        state[m] = 1
        for t in sorted(graph[m]):
            if state.get(t) == 1:
                cycle = path[path.index(t):] + [t]
                pytest.fail("import cycle within a package: " + " → ".join(cycle))
            if t not in state:
                visit(t, path + [t])
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            visit(m, [m])


def test_module_size():
    big = {str(p.relative_to(SRC)): n for p in SRC.rglob("*.py")
           if (n := len(p.read_text().splitlines())) > 400}
    assert not big, f"modules over 400 lines: {big}"


def test_import_is_light():
    code = "import sys, kinetree; print(sorted(m for m in ('numpy', 'lxml', 'click') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_version_matches_metadata():
    from importlib.metadata import version

    assert kinetree.__version__ == version("kinetree")


def test_the_entry_points_document_their_arguments_results_and_errors_in_one_style():
    """The one way of each task says its arguments, what it returns and what it raises, in sections (as mink
    does), each argument named as the signature names it."""
    from kinetree import ik
    from kinetree.collision import Checker, Scene
    from kinetree.planning import PlanResult, Request, plan, plan_many, resample, shortcut
    from kinetree.spaces import workspace

    for f in (kinetree.load, kinetree.Robot.fk, kinetree.Robot.jacobian, kinetree.compile, ik.solve,
              Checker, Checker.in_collision, Scene.from_moveit, plan, shortcut, resample, plan_many,
              Request.from_moveit, PlanResult.time_parametrize, workspace):
        doc = inspect.getdoc(f) or ""
        sections = ("Args:", "Raises:") if inspect.isclass(f) else ("Args:", "Returns:", "Raises:")
        assert all(f"\n{s}\n" in doc for s in sections), f"{f.__qualname__}: sections {sections} expected"
        args = doc.split("Args:\n", 1)[1].split("\n\n", 1)[0]
        named = {n.strip() for line in args.splitlines() if line.startswith("    ") and not line.startswith("     ")
                 for n in line.split(":", 1)[0].split(",")}
        parameters = set(inspect.signature(f.__init__ if inspect.isclass(f) else f).parameters) - {"self"}
        assert named <= parameters, f"{f.__qualname__} documents {named - parameters}, not parameters of it"


def test_only_declared_dependencies_are_imported_at_run_time():
    """typing_extensions (a type checker's) is installed here by the linters but is no dependency of kinetree:
    every package imports, and FK runs, with it blocked."""
    code = ("import builtins\nreal = builtins.__import__\n"
            "def guarded(name, *args, **kwargs):\n"
            "    if name.split('.')[0] == 'typing_extensions':\n        raise ImportError('not a dependency')\n"
            "    return real(name, *args, **kwargs)\n"
            "builtins.__import__ = guarded\n"
            "import kinetree, numpy as np\n"
            "for name in " + repr(PUBLIC) + ":\n    __import__(name)\n"
            "print(kinetree.load('planar_3r').fk(np.zeros(3)).shape)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0 and out.stdout.strip() == "(5, 4, 4)", out.stderr
