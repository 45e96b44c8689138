"""Shared fixtures: the example-robot-data corpus, located through its installed package files; every
compiled kernel the suite builds goes to a temporary cache, never the user's (``~/.cache``)."""

from __future__ import annotations

import os
import tempfile
from importlib import metadata
from pathlib import Path

import pytest

#: set before anything imports numba, and inherited by the subprocesses tests start; kept between runs
#: (a temporary directory per user) so that a second run does not compile again
TEST_CACHE = Path(tempfile.gettempdir()) / f"kinetree-test-cache-{os.getuid() if hasattr(os, 'getuid') else 0}"
os.environ["KINETREE_CACHE_DIR"] = str(TEST_CACHE / "kernels")
os.environ["NUMBA_CACHE_DIR"] = str(TEST_CACHE / "numba")


def corpus_urdfs() -> list[Path]:
    """Every URDF that the example-robot-data package ships (a test dependency)."""
    files = metadata.files("example-robot-data") or []
    paths = sorted(Path(str(f.locate())) for f in files if str(f).endswith(".urdf"))
    return [p for p in paths if p.is_file()]


CORPUS = corpus_urdfs()


def corpus_id(path: Path) -> str:
    """``package_description/urdf/name.urdf`` relative to the corpus' robots folder."""
    parts = path.parts
    return "/".join(parts[parts.index("robots") + 1:]) if "robots" in parts else path.name


@pytest.fixture(scope="session")
def corpus() -> list[Path]:
    assert len(CORPUS) >= 60, f"example-robot-data ships ~70 URDFs, found {len(CORPUS)}"
    return CORPUS
