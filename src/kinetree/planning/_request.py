"""A MoveIt motion-plan request (the MotionBenchMaker format): its start state and its joint goal.

``Request.from_moveit(path)`` reads ``start_state.joint_state`` (``name``, ``position``) and the first of
``goal_constraints``' ``joint_constraints`` (``joint_name``, ``position``), with ``group_name``,
``planner_id`` and ``allowed_planning_time`` kept as said. ``configurations(robot)`` resolves them against a
robot: the start is the robot's neutral configuration with the start state's joints set; the goal is the
start with the constrained joints set; the planned joints are the constrained ones. A joint the robot does
not have is a :class:`RequestError` at ``file:line`` with a did-you-mean.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from kinetree._errors import KinetreeError, did_you_mean

if TYPE_CHECKING:
    from kinetree.model import Robot

__all__ = ["Request", "RequestError"]


class RequestError(KinetreeError, ValueError):
    """A motion-plan request that cannot be used: ``file:line: …``."""


@dataclass(frozen=True)
class Request:
    """``start`` and ``goal``: ``((joint, value, line), …)``; ``file``: where it was read from."""

    start: tuple[tuple[str, float, int], ...]
    goal: tuple[tuple[str, float, int], ...]
    group: str = ""
    planner_id: str = ""
    allowed_planning_time: float | None = None
    file: str = ""

    @classmethod
    def from_moveit(cls, path: str | os.PathLike[str]) -> Request:
        """The start state and joint goal of a MoveIt motion-plan request (module docstring).

        Args:
            path: a ``moveit_msgs/MotionPlanRequest`` YAML file (the MotionBenchMaker format).

        Returns:
            A :class:`Request`; ``request.configurations(robot)`` gives ``(start, goal, joints)``.

        Raises:
            RequestError: at ``file:line``: not YAML, no start state or goal, a joint named twice (unknown joints
                are named by ``configurations``, with a did-you-mean).
        """
        from kinetree.collision._moveit import load_yaml

        file = os.fspath(path)
        try:
            data = load_yaml(path)
        except KinetreeError as e:
            raise RequestError(str(e).replace("cannot read the scene", "cannot read the request")) from None
        if not isinstance(data, dict):
            raise RequestError(f"{file}: a motion-plan request is a mapping (start_state, goal_constraints, …)")
        state = (data.get("start_state") or {}).get("joint_state") if isinstance(data.get("start_state"), dict) else None
        start: list[tuple[str, float, int]] = []
        if state is not None:
            names, values = state.get("name") or [], state.get("position") or []
            line = getattr(state, "line", 0)
            if len(names) != len(values):
                raise RequestError(f"{file}:{line}: start_state.joint_state has {len(names)} names but "
                                   f"{len(values)} positions")
            start = [(str(n), _number(v, file, line, n), line) for n, v in zip(names, values)]
        goals = data.get("goal_constraints") or []
        if not isinstance(goals, list) or not goals or not isinstance(goals[0], dict):
            raise RequestError(f"{file}:{getattr(data, 'line', 0)}: a request needs goal_constraints with "
                               "joint_constraints")
        goal = []
        for c in goals[0].get("joint_constraints") or []:
            line = getattr(c, "line", 0)
            if not isinstance(c, dict) or "joint_name" not in c or "position" not in c:
                raise RequestError(f"{file}:{line}: a joint constraint has joint_name and position")
            goal.append((str(c["joint_name"]), _number(c["position"], file, line, c["joint_name"]), line))
        if not goal:
            raise RequestError(f"{file}:{getattr(goals[0], 'line', 0)}: the goal has no joint_constraints (only joint "
                               "goals are read)")
        t = data.get("allowed_planning_time")
        return cls(tuple(start), tuple(goal), str(data.get("group_name") or ""), str(data.get("planner_id") or ""),
                   float(t) if isinstance(t, (int, float)) and t > 0 else None, file)

    def configurations(self, robot: Robot) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
        """``(start (nq,), goal (nq,), planned joints)`` for ``robot`` (module docstring)."""
        coords = {c.name: c for c in robot.coordinates}
        movable = [c.name for c in robot.coordinates if c.nq == 1]
        start = robot.neutral_configuration()

        def coordinate(name: str, line: int) -> Any:
            c = coords.get(name)
            if c is None or c.nq != 1:
                why = "does not move (a fixed joint)" if c is not None else "is not a joint of the robot"
                raise RequestError(f"{self.file}:{line}: joint {name!r} {why}; its joints: {', '.join(movable)}"
                                   + did_you_mean(name, movable))
            return c

        for name, value, line in self.start:
            c = coordinate(name, line)
            if c.leader == name:  # a mimic joint follows its leader: its own value is the leader's image
                start[c.start] = value
        goal = start.copy()
        joints = []
        for name, value, line in self.goal:
            c = coordinate(name, line)
            if c.leader != name:
                raise RequestError(f"{self.file}:{line}: joint {name!r} mimics {c.leader!r}: constrain that one")
            goal[c.start] = value
            joints.append(name)
        return start, goal, tuple(joints)


def _number(value: Any, file: str, line: int, name: Any) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        v = float("nan")
    if not np.isfinite(v):
        raise RequestError(f"{file}:{line}: joint {name!r}: a position must be a finite number, got {value!r}")
    return v
