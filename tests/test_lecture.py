"""docs/lecture.md runs, and shows exactly what it prints: the tutorial cannot drift from the library.

Every ```python block of the tutorial runs in order in one namespace (as a notebook would), in a scratch
directory where ``examples/`` is the repository's, with matplotlib's Agg backend; the ```text block right
after a python block is what that block prints (trailing whitespace ignored; a block that prints nothing
has none). Other fences are not allowed: nothing in the tutorial is shown without being run. The pictures
the tutorial shows (``images/lecture_*.png``) are written by its own code into the scratch directory; here
they must come out as valid PNGs of the committed pictures' size.

Regenerate the outputs and the pictures (docs/images/lecture_*.png) after changing the tutorial or the
library — never edit an output block by hand::

    python tests/test_lecture.py --update
"""

from __future__ import annotations

import contextlib
import difflib
import importlib.util
import io
import os
import re
import shutil
import struct
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "lecture.md"
IMAGES = ROOT / "docs" / "images"
#: the file name tracebacks and the builder's diagnostics give for the tutorial's lines
DOC_NAME = "docs/lecture.md"
PICTURE = re.compile(r"!\[[^\]]*\]\(images/(lecture_[\w-]+\.png)\)")
MARKER = "<!-- SYMBOLIC:"
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


@dataclass(frozen=True)
class Block:
    """One python block: its ``code``, the doc line (1-based) of its first code line, the shown ``output``
    (None when no text block follows), and where it sits in the doc's lines (0-based): ``close`` the
    code's closing fence, ``output_end`` one past the output block's closing fence (``close + 1`` if none)."""

    code: str
    line: int
    output: str | None
    close: int
    output_end: int


class DocError(ValueError):
    """The tutorial's Markdown breaks the rules of this module's docstring; the message names the line."""


def _fence(line: str) -> str | None:
    """The info string of a fence line (``"python"``, ``""`` for a closing fence), None for other lines."""
    stripped = line.strip()
    return stripped[3:].strip() if stripped.startswith("```") else None


def parse(text: str) -> list[Block]:
    """The python blocks of ``text`` with the output shown after each; raises :class:`DocError`."""
    lines = text.split("\n")
    blocks: list[Block] = []
    i = 0
    while i < len(lines):
        info = _fence(lines[i])
        if info is None:
            i += 1
            continue
        if info != "python":
            what = "an output block must follow a python block" if info == "text" else (
                f"a ```{info} block is shown without being run; use ```python (printing what it shows)")
            raise DocError(f"{DOC_NAME}:{i + 1}: {what}")
        close = _closing(lines, i)
        code = "\n".join(lines[i + 1:close])
        j = close + 1
        while j < len(lines) and not lines[j].strip():
            j += 1
        output, end = None, close + 1
        if j < len(lines) and _fence(lines[j]) == "text":
            output_close = _closing(lines, j)
            output, end = "\n".join(lines[j + 1:output_close]), output_close + 1
        blocks.append(Block(code, i + 2, output, close, end))
        i = end
    return blocks


def _closing(lines: list[str], start: int) -> int:
    for k in range(start + 1, len(lines)):
        if _fence(lines[k]) == "":
            return k
    raise DocError(f"{DOC_NAME}:{start + 1}: the block opened here is never closed")


def normalise(text: str) -> str:
    """Trailing whitespace of every line and trailing blank lines removed."""
    return "\n".join(line.rstrip() for line in text.rstrip().split("\n")) if text.strip() else ""


@contextlib.contextmanager
def _scratch_state(workdir: Path):
    """Run in ``workdir`` with numpy's print options and matplotlib's backend restored afterwards."""
    import matplotlib
    import numpy as np

    backend, options, cwd = matplotlib.get_backend(), np.get_printoptions(), os.getcwd()
    matplotlib.use("Agg")
    os.chdir(workdir)
    try:
        yield
    finally:
        os.chdir(cwd)
        np.set_printoptions(**options)
        matplotlib.use(backend)


def prepare(workdir: Path) -> None:
    """A scratch directory in which the tutorial's relative paths (``examples/…``) resolve."""
    try:
        (workdir / "examples").symlink_to(ROOT / "examples", target_is_directory=True)
    except OSError:  # no symlinks (some Windows setups): a copy reads the same
        shutil.copytree(ROOT / "examples", workdir / "examples")


def run(blocks: list[Block], workdir: Path) -> list[str]:
    """Run every block in order in one namespace inside ``workdir``; what each printed, normalised.

    Code is compiled with the doc's name and line numbers, so a traceback (and a builder diagnostic)
    points at the tutorial's line.
    """
    namespace: dict[str, object] = {"__name__": "__lecture__"}
    printed = []
    with _scratch_state(workdir):
        for block in blocks:
            code = compile("\n" * (block.line - 1) + block.code, DOC_NAME, "exec")
            buffer = io.StringIO()
            with contextlib.redirect_stdout(buffer):
                exec(code, namespace)
            printed.append(normalise(buffer.getvalue()))
    return printed


def with_outputs(text: str, blocks: list[Block], printed: list[str]) -> str:
    """``text`` with each block's output block replaced by what it printed (none when it printed nothing)."""
    lines = text.split("\n")
    for block, out in reversed(list(zip(blocks, printed))):
        shown = ["```text", *out.split("\n"), "```"] if out else []
        lines[block.close + 1:block.output_end] = shown
    return "\n".join(lines)


def pictures(text: str) -> list[str]:
    """File names of the pictures the tutorial shows (``images/lecture_*.png``), in order."""
    return PICTURE.findall(text)


def png_size(path: Path) -> tuple[int, int]:
    """(width, height) of a PNG file; raises ValueError when it is not one."""
    data = path.read_bytes()
    if len(data) < 33 or not data.startswith(PNG_SIGNATURE) or data[12:16] != b"IHDR":
        raise ValueError(f"{path} is not a PNG file")
    width, height = struct.unpack(">II", data[16:24])
    return width, height


def update() -> None:
    """Run the tutorial, write what every block prints into docs/lecture.md and its pictures into docs/images.

    Runs again until nothing changes: an output that names a line of the tutorial (a builder diagnostic)
    moves when the outputs above it change length.
    """
    for _ in range(4):
        text = DOC.read_text(encoding="utf-8")
        blocks = parse(text)
        with tempfile.TemporaryDirectory(prefix="kinetree-lecture-") as scratch:
            workdir = Path(scratch)
            prepare(workdir)
            printed = run(blocks, workdir)
            for name in pictures(text):
                shutil.copyfile(workdir / name, IMAGES / name)
        changed = sum(a != normalise(b.output or "") for a, b in zip(printed, blocks))
        print(f"{DOC_NAME}: {len(blocks)} blocks run, {changed} output(s) changed", file=sys.stderr)
        if not changed:
            print(f"pictures written: {', '.join('docs/images/' + n for n in pictures(text))}", file=sys.stderr)
            return
        DOC.write_text(with_outputs(text, blocks, printed), encoding="utf-8")
    sys.exit(f"{DOC_NAME}: the outputs do not settle; does a block print something that changes every run?")


# ----------------------------------------------------------------------------------------------- tests


@pytest.fixture(scope="module")
def lecture(tmp_path_factory):
    """(doc text, blocks, what each printed, the scratch directory): the tutorial run once."""
    pytest.importorskip("matplotlib")
    text = DOC.read_text(encoding="utf-8")
    blocks = parse(text)
    workdir = tmp_path_factory.mktemp("lecture")
    prepare(workdir)
    return text, blocks, run(blocks, workdir), workdir


def test_parse_pairs_each_python_block_with_the_text_block_after_it():
    text = "intro\n```python\nprint(1)\n```\n\n```text\n1\n```\nmore\n```python\nx = 2\n```\nend"
    first, second = parse(text)
    assert (first.code, first.line, first.output) == ("print(1)", 3, "1")
    assert (second.code, second.line, second.output) == ("x = 2", 11, None)
    assert with_outputs(text, [first, second], ["2", "x"]) == (
        "intro\n```python\nprint(1)\n```\n```text\n2\n```\nmore\n```python\nx = 2\n```\n```text\nx\n```\nend")
    assert with_outputs(text, [first, second], ["", ""]) == "intro\n```python\nprint(1)\n```\nmore\n```python\nx = 2\n```\nend"


@pytest.mark.parametrize("text, where", [
    ("```sh\nkinetree list\n```", ":1: a ```sh block is shown without being run"),
    ("words\n```text\n1\n```", ":2: an output block must follow a python block"),
    ("```python\nprint(1)\n", ":1: the block opened here is never closed"),
])
def test_parse_refuses_blocks_that_are_not_run(text, where):
    with pytest.raises(DocError, match=re.escape(DOC_NAME + where)):
        parse(text)


def test_the_tutorial_has_only_blocks_that_run():
    blocks = parse(DOC.read_text(encoding="utf-8"))
    assert len(blocks) >= 20


def test_every_block_prints_what_the_tutorial_shows(lecture):
    text, blocks, printed, _ = lecture
    wrong = []
    for block, out in zip(blocks, printed):
        shown = normalise(block.output or "")
        if out != shown:
            diff = "\n".join(difflib.unified_diff(shown.split("\n"), out.split("\n"), "shown", "printed", lineterm=""))
            wrong.append(f"{DOC_NAME}:{block.line}:\n{diff}")
    assert not wrong, ("the tutorial's outputs are stale; run `python tests/test_lecture.py --update`:\n"
                       + "\n\n".join(wrong))


def test_every_picture_is_made_by_the_tutorial_and_committed(lecture):
    import numpy as np
    from PIL import Image  # matplotlib depends on Pillow

    text, _, _, workdir = lecture
    names = pictures(text)
    assert len(names) >= 3 and len(set(names)) == len(names)
    for name in names:
        made, committed = workdir / name, IMAGES / name
        assert made.is_file(), f"the tutorial shows images/{name} but its code did not write {name}"
        assert committed.is_file(), f"docs/images/{name} is not committed; run `python tests/test_lecture.py --update`"
        width, height = png_size(made)
        assert width > 100 and height > 100
        assert (width, height) == png_size(committed), f"docs/images/{name} is stale (another size)"
        with Image.open(made) as image:
            image.load()  # decodes every chunk: a truncated file fails here
            assert len(np.unique(np.asarray(image.convert("L")))) > 10, f"{name} is blank"
    stale = sorted(p.name for p in IMAGES.glob("lecture_*.png") if p.name not in names)
    assert not stale, f"pictures no longer shown by docs/lecture.md: {stale}"


def test_png_size_refuses_other_files(tmp_path):
    path = tmp_path / "not.png"
    path.write_bytes(b"GIF89a" + bytes(40))
    with pytest.raises(ValueError, match="is not a PNG file"):
        png_size(path)


def test_symbolic_results_are_filled_in_once_kinetree_symbolic_exists():
    text = DOC.read_text(encoding="utf-8")
    markers = [n + 1 for n, line in enumerate(text.split("\n")) if MARKER in line]
    assert all(text.split("\n")[n - 1].strip().startswith(MARKER) for n in markers), "a marker shares its line"
    if importlib.util.find_spec("kinetree.symbolic") is None:
        pytest.skip(f"kinetree.symbolic is not in this tree; {len(markers)} SYMBOLIC markers wait for it")
    assert not markers, f"{DOC_NAME}: symbolic results still to write at lines {markers}"


def test_readme_links_the_tutorial():
    assert "(docs/lecture.md)" in (ROOT / "README.md").read_text(encoding="utf-8")


if __name__ == "__main__":
    if sys.argv[1:] != ["--update"]:
        sys.exit(f"usage: python {Path(__file__).name} --update   (the checks run under pytest)")
    update()
