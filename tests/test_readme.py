"""The README's snippets that carry logic run as printed; its quick start stays two commands."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import kinetree

README = (Path(__file__).parent.parent / "README.md").read_text(encoding="utf-8")


def _blocks(language: str) -> list[str]:
    return re.findall(rf"^```{language}\n(.*?)^```", README, flags=re.MULTILINE | re.DOTALL)


def test_quick_start_is_two_commands():
    quick = README.split("## Quick start", 1)[1].split("\n## ", 1)[0]
    (block,) = re.findall(r"^```sh\n(.*?)^```", quick, flags=re.MULTILINE | re.DOTALL)
    assert block.splitlines() == ['pip install . && kinetree fk planar_3r --q "0.3 -0.5 0.8"',
                                  'pip install ".[test]" && python -m pytest -q']


@pytest.mark.parametrize("n", [150_000, 100_000, 1])
def test_out_chunk_loop_fills_every_configuration(n):
    """The preallocated ``out=`` loop: 150,000 configurations are a chunk of 100,000 and one of 50,000."""
    (snippet,) = [b for b in _blocks("python") if "out[: len(qs)]" in b]
    robot = kinetree.load("planar_3r")
    q = robot.random_configuration(np.random.default_rng(3), (n,))
    seen = np.zeros(n, dtype=int)

    def use(start, Ts):
        stop = start + len(Ts)
        seen[start:stop] += 1
        np.testing.assert_allclose(Ts, robot.fk(q[start:stop], method="reference"), atol=1e-12)

    exec(snippet, {"np": np, "kinetree": kinetree, "robot": robot, "q": q, "use": use})
    assert (seen == 1).all()
