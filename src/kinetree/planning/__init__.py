"""Motion planning: ``plan(validity, start, goal)`` finds a path whose every segment is valid — with a
:class:`kinetree.collision.Checker`, proven free along its whole length, not only at samples — by RRT-Connect
(or RRT), then shortens and smooths it (``shortcut``, ``resample``); ``Request.from_moveit`` reads a MoveIt
motion-plan request's start and joint goal. Needs the ``collision`` extra for a Checker; any callable
``q -> bool`` with ``limits`` plans too."""

from typing import TYPE_CHECKING

from kinetree._lazy import lazy_exports

__all__ = ["PLANNERS", "PlanResult", "Request", "RequestError", "plan", "plan_many", "resample", "shortcut"]

_LAZY = {
    "PLANNERS": "kinetree.planning._plan",
    "PlanResult": "kinetree.planning._plan",
    "plan": "kinetree.planning._plan",
    "resample": "kinetree.planning._plan",
    "shortcut": "kinetree.planning._plan",
    "plan_many": "kinetree.planning._many",
    "Request": "kinetree.planning._request",
    "RequestError": "kinetree.planning._request",
}

if TYPE_CHECKING:
    from kinetree.planning._many import plan_many
    from kinetree.planning._plan import PLANNERS, PlanResult, plan, resample, shortcut
    from kinetree.planning._request import Request, RequestError

__getattr__, __dir__ = lazy_exports(__name__, _LAZY)
