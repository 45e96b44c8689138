"""Without the native core (a source tree never built, a stale or broken build): ``robot.fk`` and
``robot.jacobian`` run the numpy reference after one warning saying why; ``kinetree.compile``, IK and the
CLI's ``ik`` refuse with :class:`NativeCoreMissing`, saying how to get it. Each case is a fresh process."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

HIDE = "import sys\nsys.modules['kinetree._native'] = None\n"
STALE = ("import sys, types\nfake = types.ModuleType('kinetree._native')\nfake.STEP_SIZE = 1\n"
         "sys.modules['kinetree._native'] = fake\n")

CALLS = """
import warnings
warnings.simplefilter("always")
import numpy as np, kinetree, kinetree.ik
from kinetree.engine._native import NativeCoreMissing
r = kinetree.load("lecture_chain")
rng = np.random.default_rng(0)
q, link = r.random_configuration(rng, (300,)), r.link_names[-1]
with warnings.catch_warnings(record=True) as seen:
    warnings.simplefilter("always")
    checks = [np.array_equal(r.fk(q), r.fk(q, method="reference")),
              np.array_equal(r.fk(q[0], link), r.fk(q[0], link, method="reference")),
              np.array_equal(r.jacobian(q, link), r.jacobian(q, link, method="reference")),
              np.array_equal(r.jacobian(q[1], link, frame="world"), r.jacobian(q[1], link, frame="world", method="reference"))]
    r.fk(q)
print("warnings", len([w for w in seen if issubclass(w.category, RuntimeWarning)]))
print("why", str(seen[0].message))
print("same", all(checks))
for call in (lambda: kinetree.compile(r, link), lambda: kinetree.ik.solve(r, r.fk(q[0], link), link),
             lambda: r.fk(q, method="fast")):
    try:
        call()
        print("refused", False)
    except NativeCoreMissing as e:
        print("refused", isinstance(e, ImportError) and "pip install ." in str(e) and "C++17" in str(e))
"""


def _run(code: str) -> dict[str, str]:
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=dict(os.environ))
    assert result.returncode == 0, result.stderr
    lines = [line.split(" ", 1) for line in result.stdout.splitlines()]
    found: dict[str, str] = {}
    for key, value in lines:
        found[key] = found.get(key, "") + value + ";"
    return found


@pytest.mark.parametrize(("block", "why"), [(HIDE, "import of kinetree._native halted"),
                                            (STALE, "built from other sources")])
def test_the_reference_after_one_warning_and_clear_refusals(block, why):
    found = _run(block + CALLS)
    assert found["warnings"] == "1;"  # once per process, however many calls
    assert why in found["why"] and "numpy reference" in found["why"] and "pip install ." in found["why"]
    assert found["same"] == "True;"
    assert found["refused"] == "True;True;True;"


def test_the_cli_says_why_in_one_line():
    code = HIDE + "from kinetree.cli import main\nmain(['ik', 'lecture_chain', '--xyz', '0.1 0.2 0.3'])\n"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode != 0
    assert "Traceback" not in result.stderr and "native core" in result.stderr, result.stderr
    code = HIDE + "from kinetree.cli import main\nmain(['fk', 'lecture_chain'])\n"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0 and "Traceback" not in result.stderr, result.stderr
