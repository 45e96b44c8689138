"""What the viewer says, in the page and in the terminal: the status box, the browser tab's title, the
line each reload prints."""

from __future__ import annotations

import html
import json
from typing import TYPE_CHECKING, Any, Sequence

if TYPE_CHECKING:
    from kinetree.model import Robot

__all__ = ["reload_line", "set_page_title", "status_html", "tab_title"]


def status_html(diagnostics: str, warnings: Sequence[str], has_robot: bool) -> str:
    """The page's status box: a failed load's diagnostics (wrapped, verbatim) and the warnings."""
    pre = '<pre style="white-space: pre-wrap; word-break: break-word; font-size: 0.75em; margin: 0.3em 0">'
    parts = []
    if diagnostics:
        kept = "showing the last good model" if has_robot else "nothing to show yet"
        parts.append(f'<div style="color: #b00020"><b>⚠ the description does not load ({kept}); fix the file '
                     f"and save:</b>{pre}{html.escape(diagnostics)}</pre></div>")
    if warnings:
        parts.append(f"<div><b>{len(warnings)} warning(s):</b>{pre}{html.escape(chr(10).join(warnings))}</pre></div>")
    return "".join(parts)


def tab_title(robot_name: str | None, file_name: str | None = None) -> str:
    """The browser tab's title: ``kinetree — NAME`` (the robot, or the file while nothing loads yet)."""
    name = robot_name or file_name
    return f"kinetree — {name}" if name else "kinetree"


def reload_line(file_name: str, robot: Robot | None, diagnostics: str, has_robot: bool) -> str:
    """What the terminal says after a reload: ``reloaded FILE: …`` or ``reload failed: file:line: …;
    keeping the previous model`` (a second and later diagnostic on lines of their own)."""
    if robot is not None and not diagnostics:
        return (f"kinetree view: reloaded {file_name}: {robot.name!r}, {len(robot.link_names)} links, "
                f"nq = {robot.nq}")
    first, *rest = diagnostics.splitlines() or ["(no message)"]
    kept = "keeping the previous model" if has_robot else "nothing to show yet"
    return "\n".join([f"kinetree view: reload failed: {first}; {kept}", *(f"  {line}" for line in rest)])


def set_page_title(server: Any, title: str) -> None:
    """Name the browser tab of ``server``'s pages (a ``viser.ViserServer``; its page says "Viser"). viser 1.1
    has no call for it, so this sends the message viser itself uses to run its Plotly setup script, kept
    for pages that connect later; without that message (another viser) the tab keeps viser's title."""
    try:
        from viser._messages import RunJavascriptMessage

        interface = server.gui._websock_interface
    except (ImportError, AttributeError):
        return
    interface.queue_message(RunJavascriptMessage(source=f"document.title = {json.dumps(title)};"))
