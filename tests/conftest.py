"""Shared fixtures: the example-robot-data corpus, located through its installed package files; what the
suite's tools cache (matplotlib's font list, hypothesis' examples) goes to a temporary directory, never
the user's (``~/.cache``, the checkout)."""

from __future__ import annotations

import os
import tempfile
from importlib import metadata
from pathlib import Path

import pytest
from hypothesis import settings
from hypothesis.configuration import set_hypothesis_home_dir
from hypothesis.database import DirectoryBasedExampleDatabase


def _test_cache() -> Path:
    """A temporary directory of this user's alone (mode 0700), kept between runs; a fresh one when the
    usual one is not this user's."""
    uid = os.getuid() if hasattr(os, "getuid") else None
    usual = Path(tempfile.gettempdir()) / f"kinetree-test-cache-{uid if uid is not None else 'user'}"
    try:
        usual.mkdir(mode=0o700, exist_ok=True)
        if usual.is_symlink() or (uid is not None and usual.lstat().st_uid != uid):
            raise PermissionError(usual)
        usual.chmod(0o700)  # ours: nobody else may write into it
        return usual
    except OSError:
        return Path(tempfile.mkdtemp(prefix="kinetree-test-cache-"))


#: set before anything imports matplotlib, and inherited by the subprocesses tests start
TEST_CACHE = _test_cache()
os.environ.setdefault("MPLCONFIGDIR", str(TEST_CACHE / "matplotlib"))
set_hypothesis_home_dir(TEST_CACHE / "hypothesis-home")  # its own caches (constants, unicode data): not ./.hypothesis
settings.register_profile("kinetree", database=DirectoryBasedExampleDatabase(TEST_CACHE / "hypothesis"))
settings.load_profile("kinetree")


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
