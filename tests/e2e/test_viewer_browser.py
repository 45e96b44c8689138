"""`kinetree view` in a real browser: headless Debian Chromium driven by playwright-core (viewer_e2e.js).

The server runs as a subprocess of the CLI command; the page must draw the robot (a non-blank
screenshot), change where the robot is when two sliders move, and show the `file:line` diagnostic
of a broken edit of the watched URDF. In CI (``CI`` set; ``.ci/run`` installs the browser) a missing
browser is a failure. Elsewhere — the README's test command on a fresh machine with only Python and pip —
it is a skip whose reason, printed in the summary, says what to run to include it.
"""

from __future__ import annotations

import json
import os
import queue
import re
import shutil
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from kinetree.robots import bundled_path

HERE = Path(__file__).parent
REPO = HERE.parent.parent
SCREENSHOT = REPO / "docs" / "images" / "viewer.png"
CHROMIUM = Path(os.environ.get("CHROMIUM", "/usr/bin/chromium"))
SERVER = "import sys; from kinetree.cli._viewer import view; view.main(sys.argv[1:], prog_name='kinetree view')"


def _require_browser() -> str:
    node = shutil.which("node")
    missing = [what for what, ok in (("chromium", CHROMIUM.exists()), ("node", node is not None),
                                     ("playwright-core", (HERE / "node_modules" / "playwright-core").is_dir()))
               if not ok]
    if missing:
        message = f"the browser test needs {', '.join(missing)}: run `bash .ci/install-browser.sh` (as root)"
        if os.environ.get("CI"):
            pytest.fail(message, pytrace=False)
        pytest.skip(message)
    return node  # type: ignore[return-value]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _read_lines(stream, lines: queue.Queue) -> None:
    for line in stream:
        lines.put(line)


@pytest.fixture
def server(tmp_path):
    """A `kinetree view` subprocess watching a copy of urdf_exercise; yields (url, watched file, a queue of
    the lines it prints after the URL)."""
    watched = tmp_path / "robot.urdf"
    shutil.copy(bundled_path("urdf_exercise"), watched)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(REPO / "src"), os.environ.get("PYTHONPATH", "")]))
    proc = subprocess.Popen([sys.executable, "-c", SERVER, str(watched), "--port", str(_free_port()),
                             "--exit-after", "150"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            env=env)
    lines: queue.Queue = queue.Queue()
    threading.Thread(target=_read_lines, args=(proc.stdout, lines), daemon=True).start()
    seen = []
    try:
        deadline = time.monotonic() + 30
        url = None
        while url is None and time.monotonic() < deadline:
            try:
                line = lines.get(timeout=0.5)
            except queue.Empty:
                assert proc.poll() is None, "the viewer exited:\n" + "".join(seen)
                continue
            seen.append(line)
            match = re.search(r"viewing \S+ at (http://\S+)", line)
            url = match.group(1) if match else None
        assert url, "the viewer printed no URL within 30 s:\n" + "".join(seen)
        yield url, watched, lines
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=10)


def _pixels(path: Path) -> np.ndarray:
    with Image.open(path) as image:
        return np.asarray(image.convert("RGB"), dtype=np.int16)


def test_viewer_in_chromium(server, tmp_path):
    node = _require_browser()
    url, watched, lines = server
    broken = tmp_path / "broken.urdf"
    broken.write_text(watched.read_text().replace('type="prismatic"', 'type="prismatc"'))
    line = next(i for i, text in enumerate(broken.read_text().splitlines(), 1) if "prismatc" in text)
    expected = f"robot.urdf:{line}: error"
    out = tmp_path / "out"
    out.mkdir()
    started = time.monotonic()
    home = tmp_path / "home"  # Chromium's dconf and crash-report settings go here, not into the user's home
    env = dict(os.environ, XDG_CACHE_HOME=str(home / "cache"), XDG_CONFIG_HOME=str(home / "config"))
    run = subprocess.run([node, str(HERE / "viewer_e2e.js"), url, str(watched), str(broken), expected, str(out)],
                         cwd=HERE, capture_output=True, text=True, timeout=150, env=env)
    assert run.returncode == 0, f"viewer_e2e.js failed:\n{run.stdout}\n{run.stderr}"
    result = json.loads((out / "result.json").read_text())
    print(f"e2e: {time.monotonic() - started:.1f} s; page ready in {result['page_ready_ms']} ms")

    before, after = _pixels(out / "before.png"), _pixels(out / "after.png")
    scene = before[:, : int(0.68 * before.shape[1])]  # left of the control panel
    assert scene.std() > 10 and len(np.unique(scene.reshape(-1, 3), axis=0)) > 50, "the scene is blank"
    robot_red = (scene[..., 0] > 150) & (scene[..., 1] < 110) & (scene[..., 2] < 110)
    assert robot_red.sum() > 500, "the red cylinders of urdf_exercise are not drawn"
    changed = np.abs(after - before).sum(axis=-1)[:, : scene.shape[1]] > 60
    assert changed.mean() > 0.005, f"moving the sliders changed only {changed.mean():.2%} of the scene"

    assert result["slider_before"] == "0" and result["slider_after"] == "1"
    assert any("(0.000, 0.530, 1.523) m" in text for text in result["readout_after"])  # tool at y=1, tilt 0.9
    assert expected in result["text"] and "does not load" in result["text"]
    assert "urdf_exercise" in result["text"], "the last good model is kept"
    assert result["title"] == "kinetree — urdf_exercise"
    printed = []
    while not any("reload failed" in text for text in printed):  # the terminal says so too
        printed.append(lines.get(timeout=10))
    assert f"reload failed: {watched}:{line}: error" in printed[-1] and "keeping the previous model" in printed[-1]

    if not SCREENSHOT.exists() or os.environ.get("KINETREE_UPDATE_SCREENSHOT"):
        SCREENSHOT.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(out / "after.png", SCREENSHOT)
