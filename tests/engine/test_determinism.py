"""A result is a function of the call's arguments: ``robot.fk``, ``robot.jacobian``, an engine and IK give
the same bits in fresh processes whatever was computed before (long histories of single calls, batches
on every thread), on one core or all of them."""

from __future__ import annotations

import os
import subprocess
import sys

CALLS = """
import hashlib, numpy as np, kinetree, kinetree.ik
from kinetree.robots import bundled_path
digest = hashlib.sha256()
for name in ("planar_3r", "lecture_chain", "scara"):
    r = kinetree.load(bundled_path(name))
    rng = np.random.default_rng(7)
    q1 = r.random_configuration(rng)
    for q in (q1, r.random_configuration(rng, (5,)), r.random_configuration(rng, (30000,)),
              r.random_configuration(rng, (2, 70))):
        for link in (None, r.link_names[-1]):
            digest.update(r.fk(q, link).tobytes())
            digest.update(r.relative_pose(q, r.link_names[1], r.link_names[-1]).tobytes())
        for frame in ("world", "local", "local_world_aligned"):
            digest.update(r.jacobian(q, r.link_names[-1], frame=frame).tobytes())
    digest.update(r.fk(q1.tolist()).tobytes())
    T = r.fk(r.random_configuration(rng, (9,)), r.link_names[-1])
    result = kinetree.ik.solve(r, T, r.link_names[-1], rng=3)
    digest.update(result.q.tobytes())
    digest.update(result.converged.tobytes())
print(digest.hexdigest())
"""

HISTORY = """
import numpy as np, kinetree, kinetree.ik
from kinetree.robots import bundled_path
for name in ("scara", "planar_3r", "lecture_chain"):
    r = kinetree.load(bundled_path(name))
    q = r.random_configuration(np.random.default_rng(1), (40000,))
    for k in range(2500):  # many single calls, as a control loop
        r.fk(q[k])
        r.jacobian(q[k], r.link_names[-1])
    r.fk(q)
    r.fk(q, method="reference")
    kinetree.compile(r, r.link_names[-1], threads=2).jacobian(q, frame="world")
    kinetree.ik.solve(r, r.fk(q[:50], r.link_names[-1]), r.link_names[-1])
"""


def _run(code: str, env: dict | None = None) -> str:
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env or dict(os.environ))
    assert result.returncode == 0, result.stderr
    return result.stdout.strip().splitlines()[-1]


def test_same_bits_in_any_process_state():
    plain = _run(CALLS)
    assert _run(HISTORY + CALLS) == plain  # long call histories, batches on every thread, IK before
    if hasattr(os, "sched_setaffinity"):
        one_core = "import os\nos.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})\n"
        assert _run(one_core + CALLS) == plain  # one thread instead of every core
