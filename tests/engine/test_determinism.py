"""``robot.fk`` is a function of its arguments: the same bits in fresh processes whatever was imported
first, whatever was computed before, with an empty or a full kernel cache, on one core or all of them;
without numba it is the reference, and compiled paths are never chosen by history."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

pytest.importorskip("numba")

CALLS = """
import hashlib, numpy as np, kinetree
from kinetree.robots import bundled_path
digest = hashlib.sha256()
for name in ("planar_3r", "lecture_chain", "scara"):
    r = kinetree.load(bundled_path(name))
    rng = np.random.default_rng(7)
    q1 = r.random_configuration(rng)
    for q in (q1, r.random_configuration(rng, (5,)), r.random_configuration(rng, (3000,)),
              r.random_configuration(rng, (2, 70))):
        for link in (None, r.link_names[-1]):
            digest.update(r.fk(q, link).tobytes())
            digest.update(r.relative_pose(q, r.link_names[1], r.link_names[-1]).tobytes())
    digest.update(r.fk(q1.tolist()).tobytes())
print(digest.hexdigest())
"""

HISTORY = """
import numba  # imported first
import numpy as np, kinetree
from kinetree.robots import bundled_path
for name in ("planar_3r", "lecture_chain", "scara"):
    r = kinetree.load(bundled_path(name))
    q = r.random_configuration(np.random.default_rng(1), (4000,))
    for k in range(2500):  # many single calls, as a control loop
        r.fk(q[k])
    r.fk(q)
    r.fk(q, method="reference")
    kinetree.compile(r, r.link_names[-1], generated=True).warm_up().fk(q)  # a generated kernel in the cache
    kinetree.compile(r, generated=True).warm_up()
"""


def _run(code: str, env: dict | None = None) -> str:
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env or dict(os.environ))
    assert result.returncode == 0, result.stderr
    return result.stdout.strip().splitlines()[-1]


def test_same_bits_in_any_process_state(tmp_path):
    plain = _run(CALLS)
    assert _run(HISTORY + CALLS) == plain  # numba imported first, long call histories, a warm cache
    cold = dict(os.environ, KINETREE_CACHE_DIR=str(tmp_path / "empty"))
    assert _run(CALLS, cold) == plain  # an empty generated-kernel cache
    one_core = "import os\nos.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})\n"
    if hasattr(os, "sched_setaffinity"):
        assert _run(one_core + CALLS) == plain  # one thread instead of every core


def test_without_numba_auto_is_the_reference():
    block = "import sys\nsys.modules['numba'] = None\n"
    code = block + CALLS.replace("r.fk(q, link)", "r.fk(q, link, method='reference')").replace(
        "r.relative_pose(q, r.link_names[1], r.link_names[-1])",
        "(np.linalg.inv(r.fk(q, r.link_names[1], method='reference')) @ r.fk(q, r.link_names[-1], method='reference'))")
    reference = _run(code)
    assert _run(block + CALLS.replace("r.relative_pose(q, r.link_names[1], r.link_names[-1])",
                                      "(np.linalg.inv(r.fk(q, r.link_names[1])) @ r.fk(q, r.link_names[-1]))")) == reference
    message = _run(block + "import kinetree\ntry:\n    kinetree.compile(kinetree.load('scara'))\n"
                   "except kinetree.KinetreeError as e:\n    print(e)\n")
    assert 'pip install "kinetree[fast]"' in message
