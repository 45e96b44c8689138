"""The progress bar: on only for a TTY and without --quiet, shown after the delay, removed at the end."""

from __future__ import annotations

import io

from kinetree.spaces._progress import ProgressBar, progress_enabled


class FakeTTY(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_needs_a_tty_and_no_quiet():
    assert progress_enabled(False, FakeTTY()) is True
    assert progress_enabled(True, FakeTTY()) is False
    assert progress_enabled(False, io.StringIO()) is False
    closed = io.StringIO()  # a closed stream: isatty() raises
    closed.close()
    assert progress_enabled(False, closed) is False
    assert progress_enabled() is False  # pytest captures stderr: not a TTY


def test_bar_appears_after_the_delay_and_counts():
    stream = FakeTTY()
    with ProgressBar(100, "test", enabled=True, delay=0.0, stream=stream) as bar:
        bar.advance(40)
        assert bar.shown and bar.done == 40
    assert bar._bar is None


def test_short_or_disabled_jobs_show_nothing():
    stream = FakeTTY()
    with ProgressBar(100, enabled=True, delay=60.0, stream=stream) as bar:
        bar.advance(100)
    assert not bar.shown and stream.getvalue() == ""
    with ProgressBar(100, enabled=False, delay=0.0, stream=stream) as bar:
        bar.advance(50)
    assert not bar.shown and bar.done == 50
