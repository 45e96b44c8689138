"""The one error of the mobility layer: a mechanism description that cannot be analysed."""

from __future__ import annotations

from kinetree._errors import KinetreeError

__all__ = ["MechanismError"]


class MechanismError(KinetreeError, ValueError):
    """An invalid mechanism: the message names the source, the joint, the bad value and the valid choices.

    ``source`` is the file (or ``"<dict>"``, ``"<Mechanism>"``) and ``where`` the element to blame, e.g.
    ``"[[joint]] 3 ('B')"`` (joints are numbered from 1 in file order); ``reason`` is the bare message.
    The text is ``"{source}: {where}: {reason}"`` with the empty parts left out.
    """

    def __init__(self, reason: str, *, source: str | None = None, where: str | None = None) -> None:
        self.reason = reason
        self.source = source
        self.where = where
        super().__init__(": ".join(part for part in (source, where, reason) if part))

    def located(self, source: str) -> MechanismError:
        """The same error attributed to ``source`` (a file name) instead of its current one."""
        return MechanismError(self.reason, source=source, where=self.where)
