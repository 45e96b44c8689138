"""A progress bar on stderr (rich) for jobs longer than about a second; off with --quiet or without a TTY."""

from __future__ import annotations

import sys
import time
from typing import IO, Any

__all__ = ["ProgressBar", "progress_enabled"]


def progress_enabled(quiet: bool = False, stream: IO[str] | None = None) -> bool:
    """Whether to show progress: not ``quiet`` and ``stream`` (default stderr) is a terminal."""
    stream = sys.stderr if stream is None else stream
    if quiet:
        return False
    isatty = getattr(stream, "isatty", None)
    try:
        return bool(isatty and isatty())
    except (ValueError, OSError):  # a closed stream
        return False


class ProgressBar:
    """Counts work done out of ``total``; when ``enabled``, a rich bar on ``stream`` (default stderr)
    appears once the job has run ``delay`` seconds (default 1 s) and disappears when it ends.

    Use as a context manager and call :meth:`advance` with the amount of work just done.
    """

    def __init__(self, total: int, description: str = "working", *, enabled: bool = True, delay: float = 1.0,
                 stream: IO[str] | None = None) -> None:
        self.total, self.description, self.enabled, self.delay = int(total), description, enabled, delay
        self.stream = stream
        self.done = 0
        self.shown = False
        self._start = time.monotonic()
        self._bar: Any = None
        self._task: Any = None

    def __enter__(self) -> ProgressBar:
        self._start = time.monotonic()
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def advance(self, amount: int) -> None:
        """Record ``amount`` more units of work done (and draw, if the bar is showing)."""
        self.done += int(amount)
        if not self.enabled:
            return
        if self._bar is None and time.monotonic() - self._start >= self.delay and self.done < self.total:
            self._show()
        if self._bar is not None:
            self._bar.update(self._task, completed=self.done)

    def _show(self) -> None:
        from kinetree._errors import require

        progress = require("the progress bar", "rich.progress", extra="workspace")
        console = require("the progress bar", "rich.console", extra="workspace").Console(
            file=self.stream if self.stream is not None else sys.stderr)
        self._bar = progress.Progress(
            progress.TextColumn("{task.description}"), progress.BarColumn(), progress.MofNCompleteColumn(),
            progress.TextColumn("samples"), progress.TimeRemainingColumn(), console=console, transient=True)
        self._bar.start()
        self._task = self._bar.add_task(self.description, total=self.total, completed=self.done)
        self.shown = True

    def close(self) -> None:
        """Remove the bar (if shown)."""
        if self._bar is not None:
            self._bar.stop()
            self._bar = None
