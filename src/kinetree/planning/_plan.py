"""``plan(validity, start, goal, …)``: a collision-free path, each of its edges valid (proven, with a Checker).

The search runs over the planned coordinates (:class:`~kinetree.planning._space.Space`), the states and edges
valid by :class:`~kinetree.planning._validity.Validity`; then (``simplify``) random shortcuts and a smoothing
pass; then, with ``max_step``, every edge cut into steps of at most that (max norm). A start or goal that is not
valid, a walled-off goal, ``time_limit`` or ``max_iterations`` give ``solved=False`` with the reason, never a
path that is not valid.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np

from kinetree._errors import ConfigurationError
from kinetree.planning._rrt import rrt, rrt_connect
from kinetree.planning._simplify import length, resample_states, shortcut_states, smooth_states
from kinetree.planning._space import Space
from kinetree.planning._validity import Validity

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from kinetree.model import Robot

__all__ = ["PLANNERS", "PlanResult", "plan", "resample", "shortcut"]

PLANNERS = ("rrt_connect", "rrt")


@dataclass(frozen=True)
class PlanResult:
    """``solved``; ``path (K, nq)``: the configurations, ``path[0]`` the start and ``path[-1]`` the goal
    exactly (``(0, nq)`` unsolved); ``iterations``: the search's extensions; ``time``: seconds in all
    (``planning_time`` searching, ``simplify_time`` simplifying); ``reason``: why not solved ("" when it is);
    ``length``: the path's length over the planned coordinates; ``checks``: configurations checked;
    ``joints``: the planned joints (``path[:, index]`` their coordinates)."""

    solved: bool
    path: np.ndarray
    iterations: int
    time: float
    reason: str = ""
    planning_time: float = 0.0
    simplify_time: float = 0.0
    length: float = 0.0
    checks: int = 0
    joints: tuple[str, ...] = ()
    index: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=np.int64))
    velocity_limits: np.ndarray = field(default_factory=lambda: np.empty(0))

    def __bool__(self) -> bool:
        return self.solved

    def time_parametrize(self, velocity: Any = None, acceleration: Any = 1.0, dt: float = 0.01) -> Any:
        """A time-optimal trajectory along the path's segments, each at rest at its ends (toppra; the ``planning`` extra).

        Args:
            velocity: rad/s or m/s, one number or one per planned joint (default the URDF's velocity limits).
            acceleration: rad/s², m/s², one number or one per planned joint.
            dt: the trajectory's sampling step (s).

        Returns:
            A :class:`~kinetree.planning._timing.Trajectory`: its duration and ``(t, q, q̇, q̈)`` samples.

        Raises:
            MissingDependencyError: toppra is not installed. ConfigurationError: limits that are not positive, or
                an unsolved result.
        """
        from kinetree.planning._timing import time_parametrize

        if not self.solved:
            raise ConfigurationError(f"an unsolved plan has no path to time ({self.reason})")
        if velocity is None:
            velocity = self.velocity_limits
            if not len(velocity) or not np.all(np.isfinite(velocity) & (velocity > 0)):
                raise ConfigurationError("the planned joints have no velocity limits: give velocity=")
        return time_parametrize(self.path, self.index, velocity, acceleration, dt)


def _rng(rng: Any) -> np.random.Generator:
    if rng is None:
        return np.random.default_rng(0)
    if isinstance(rng, np.random.Generator):
        return rng
    if isinstance(rng, (int, np.integer)) and not isinstance(rng, bool) and rng >= 0:
        return np.random.default_rng(int(rng))
    raise ConfigurationError(f"rng must be None, a non-negative int seed or a numpy Generator, got {rng!r}")


def _positive(name: str, value: Any, integer: bool = False) -> Any:
    ok = isinstance(value, (int, np.integer)) and not isinstance(value, bool) if integer else \
        isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool)
    if not ok or not np.isfinite(value) or value <= 0:
        raise ConfigurationError(f"{name} must be a positive {'integer' if integer else 'number'}, got {value!r}")
    return value


def _configuration(nq: int, q: ArrayLike, what: str) -> np.ndarray:
    q = np.asarray(q, dtype=float)
    if q.shape != (nq,):
        raise ConfigurationError(f"the {what} must be one configuration of shape ({nq},), got shape {q.shape}")
    return q


def plan(validity: Any, start: Any, goal: Any, *, limits: Any = None, joints: Sequence[str] | None = None,
         planner: str = "rrt_connect", goal_bias: float = 0.05, range: float | None = None,
         max_step: float | None = None, time_limit: float = 5.0, max_iterations: int = 100_000,
         simplify: bool = True, shortcut_iterations: int = 100, clearance: float = 0.001, resolution: float = 0.01,
         vectorized: bool = False, rng: Any = None, link: str | None = None, ik_solutions: int = 16) -> PlanResult:
    """A path from ``start`` to ``goal`` valid along every segment (the guarantee: :mod:`kinetree.planning._validity`).

    Args:
        validity: a :class:`kinetree.collision.Checker` (every segment proven free against its geometry), or a
            callable ``q -> bool`` (True: valid) with ``limits`` (edges sampled every ``resolution``).
        start, goal: ``(nq,)`` configurations; a ``goal`` of shape ``(4, 4)`` is a pose ``T_root_link`` of
            ``link``, reached by the nearest of up to ``ik_solutions`` collision-free IK solutions that connects.
        limits: ``(lower, upper)``, each ``(nq,)``: where a callable's planner samples.
        joints: the joints planned (a Checker's default: every revolute, continuous and prismatic one).
        planner: one of :data:`PLANNERS`. goal_bias: RRT's chance of sampling the goal.
        range: the longest extension (default a fifth of the widest joint range).
        max_step: the largest step between returned waypoints (max norm; None: as planned).
        time_limit: seconds from the call, always honoured. max_iterations: extensions.
        simplify, shortcut_iterations: random shortcuts, then smoothing.
        clearance: (m) the proof's finest interval: an edge closer than about this to an obstacle is refused.
        resolution: a callable's sampling step (max norm). vectorized: the callable takes ``(B, nq)``.
        rng: None (seed 0), an int seed or a Generator: the same arguments give the same path.

    Returns:
        A :class:`PlanResult`: ``solved``, ``path (K, nq)`` (``path[0]`` the start and ``path[-1]`` the goal,
        exactly), ``reason`` when unsolved (the colliding pair, the joint out of its limits, the limit reached),
        the times, iterations and checks.

    Raises:
        ConfigurationError: a validity that is neither, configurations of the wrong shape, a goal that differs
            from the start in a coordinate not planned, bad options.
    """
    t0 = time.perf_counter()
    from kinetree.collision import Checker

    if planner not in PLANNERS:
        raise ConfigurationError(f"planner must be one of {PLANNERS}, got {planner!r}")
    time_limit = _positive("time_limit", time_limit)
    max_iterations = _positive("max_iterations", max_iterations, integer=True)
    if max_step is not None:
        max_step = _positive("max_step", max_step)
    if not 0.0 <= goal_bias <= 1.0:
        raise ConfigurationError(f"goal_bias must be a probability in [0, 1], got {goal_bias!r}")
    generator = _rng(rng)
    if isinstance(validity, Checker):
        start_q = _configuration(validity.robot.nq, start, "start")
        space = Space.of(validity.robot, start_q, joints)
    elif callable(validity):
        if limits is None:
            raise ConfigurationError("a validity callable needs limits=(lower, upper): where to sample")
        space = Space.box(*limits)
        start_q = _configuration(len(space.base), start, "start")
    else:
        raise ConfigurationError("validity must be a kinetree.collision.Checker or a callable q -> bool (True: "
                                 f"valid) with limits=(lower, upper), got {type(validity).__name__}")
    check = Validity(space, validity, clearance=clearance, resolution=resolution, vectorized=vectorized)
    if np.shape(goal) == (4, 4) or link is not None:  # a pose (a configuration is (nq,))
        return _plan_to_pose(check, space, start_q, goal, link, ik_solutions, t0, time_limit,
                             dict(planner=planner, goal_bias=goal_bias, range=range, max_step=max_step,
                                  max_iterations=max_iterations, simplify=simplify,
                                  shortcut_iterations=shortcut_iterations, rng=generator),
                             validity, joints, clearance, resolution)
    goal_q = _configuration(len(space.base), goal, "goal")
    fixed = np.ones(len(space.base), dtype=bool)
    fixed[space.index] = False
    if np.any(fixed & (goal_q != start_q)):
        k = int(np.flatnonzero(fixed & (goal_q != start_q))[0])
        raise ConfigurationError(f"the goal differs from the start in coordinate {k}, which is not planned "
                                 f"(planned: {', '.join(space.names)})")
    x_start, x_goal = space.planned(start_q), space.planned(goal_q)
    done: dict[str, Any] = dict(joints=space.names, index=space.index, velocity_limits=_velocities(space))

    def unsolved(reason: str, iterations: int = 0, searching: float = 0.0) -> PlanResult:
        return PlanResult(False, np.empty((0, len(space.base))), iterations, time.perf_counter() - t0, reason,
                          searching, 0.0, 0.0, check.calls, **done)

    for x, what in ((x_start, "start"), (x_goal, "goal")):
        reason = check.why_not(x, what)
        if reason:
            return unsolved(reason)
    r_start, r_goal = check.clearance_radius(x_start), check.clearance_radius(x_goal)
    if range is None:  # a fifth of the widest joint range
        range = 0.2 * float(np.max(space.upper - space.lower, initial=0.0)) or 1.0  # noqa: A001 - the option is range, as in OMPL
    range = _positive("range", range)  # noqa: A001 - the option is range, as in OMPL
    deadline = t0 + time_limit
    t_search = time.perf_counter()
    if planner == "rrt_connect":
        states, iterations = rrt_connect(check, x_start, x_goal, generator, range, max_iterations, deadline,
                                         r_start, r_goal)
    else:
        states, iterations = rrt(check, x_start, x_goal, generator, range, max_iterations, deadline, r_start,
                                 r_goal, goal_bias)
    searching = time.perf_counter() - t_search
    if states is None:
        why = (f"no path within time_limit={time_limit} s" if time.perf_counter() > deadline
               else f"no path within max_iterations={max_iterations}")
        return unsolved(why + f" ({iterations} iterations)", iterations, searching)
    t_simplify = time.perf_counter()
    if simplify:
        # within what is left of time_limit: a shorter path is kept, never one past the deadline
        states = shortcut_states(check, states, generator, shortcut_iterations, (r_start, r_goal), deadline)
        states = smooth_states(check, states, 3, (r_start, r_goal), deadline)
    resampled = resample_states(space, states, max_step)
    if not check.proven and len(resampled) > len(states) and not check.free(resampled).all():
        # a callable's edges are only sampled: a new waypoint between two samples may not be valid
        return unsolved(f"a waypoint resampled to max_step={max_step} is not valid: an edge passed between "
                        f"its samples (lower resolution={resolution})", iterations, searching)
    states = resampled
    simplifying = time.perf_counter() - t_simplify
    path = space.full(states)
    path[0], path[-1] = start_q, goal_q
    path.setflags(write=False)
    return PlanResult(True, path, iterations, time.perf_counter() - t0, "", searching, simplifying,
                      length(check, states), check.calls, **done)


def _velocities(space: Space) -> np.ndarray:
    """The URDF's velocity limit of each planned joint (inf where none is given)."""
    if space.robot is None:
        return np.full(space.n, np.inf)
    joints = {j.name: j for j in space.robot.joints}
    out = []
    for name in space.names:
        limits = joints[name].limits
        v = getattr(limits, "velocity", None) if limits is not None else None
        out.append(float(v) if v is not None and v > 0 else np.inf)
    return np.array(out)


def _plan_to_pose(check: Validity, space: Space, start_q: np.ndarray, T: Any, link: str | None, count: int,
                  t0: float, time_limit: float, options: dict, validity: Any, joints: Any, clearance: float,
                  resolution: float) -> PlanResult:
    """Plan to the nearest collision-free IK solution of ``link`` at ``T`` that connects."""
    from kinetree.planning._goals import pose_goals

    goals = pose_goals(check, space, start_q, T, link, _positive("ik_solutions", count, integer=True))
    if not goals:
        return PlanResult(False, np.empty((0, len(space.base))), 0, time.perf_counter() - t0,
                          f"no collision-free IK solution of {link!r} at the pose among {count} tried", joints=space.names,
                          index=space.index)
    tried, iterations = [], 0
    for k, goal in enumerate(goals):
        left = time_limit - (time.perf_counter() - t0)
        if left <= 0:
            break
        result = plan(validity, start_q, goal, joints=joints, time_limit=left, clearance=clearance,
                      resolution=resolution, **options)
        iterations += result.iterations
        if result.solved:
            return PlanResult(True, result.path, iterations, time.perf_counter() - t0, "", result.planning_time,
                              result.simplify_time, result.length, check.calls + result.checks, result.joints,
                              result.index, result.velocity_limits)
        tried.append(f"solution {k}: {result.reason}")
    return PlanResult(False, np.empty((0, len(space.base))), iterations, time.perf_counter() - t0,
                      f"none of {len(goals)} IK solutions connected within time_limit={time_limit} s ("
                      + "; ".join(tried[:3]) + ")", joints=space.names, index=space.index)


def _path(path: Any, nq: int | None = None) -> np.ndarray:
    path = np.asarray(path, dtype=float)
    if path.ndim != 2 or len(path) < 1 or (nq is not None and path.shape[1] != nq) or not np.all(np.isfinite(path)):
        want = f"(K, {nq})" if nq is not None else "(K, n)"
        raise ConfigurationError(f"a path is {want} finite configurations, K ≥ 1; got shape {path.shape}")
    return path


def _space_of(validity: Any, path: np.ndarray, limits: Any, joints: Sequence[str] | None) -> Space:
    from kinetree.collision import Checker

    if isinstance(validity, Checker):
        return Space.of(validity.robot, path[0], joints)
    if callable(validity):
        lower, upper = (path.min(axis=0), path.max(axis=0)) if limits is None else limits
        return Space.box(lower, upper)
    raise ConfigurationError("validity must be a kinetree.collision.Checker or a callable q -> bool (True: "
                             f"valid), got {type(validity).__name__}")


def shortcut(validity: Any, path: Any, *, max_iterations: int = 100, max_step: float | None = None,
             rng: Any = None, smooth: bool = True, joints: Sequence[str] | None = None, limits: Any = None,
             clearance: float = 0.001, resolution: float = 0.01, vectorized: bool = False) -> np.ndarray:
    """A path shortened by random shortcuts (each new edge valid by ``validity``), then smoothed and resampled.

    Args:
        validity, joints, limits, clearance, resolution, vectorized: as :func:`plan`'s.
        path: ``(K, nq)`` waypoints; the coordinates not planned must not change along it (they are taken
            from ``path[0]``).
        max_iterations: random shortcuts tried (a refused one is never asked again).
        max_step: the largest step between returned waypoints (max norm; None: as shortened).
        rng: None (seed 0), an int seed or a Generator.
        smooth: then the smoothing pass.

    Returns:
        ``(K', nq)`` waypoints, no longer than ``path``; its ends kept exactly.

    Raises:
        ConfigurationError: a path of the wrong shape or not finite, bad options.
    """
    path = _path(path)
    space = _space_of(validity, path, limits, joints)
    path = _path(path, len(space.base))
    check = Validity(space, validity, clearance=clearance, resolution=resolution, vectorized=vectorized)
    states = space.planned(path)
    ends = (check.clearance_radius(states[0]), check.clearance_radius(states[-1]))
    generator = _rng(rng)
    states = shortcut_states(check, states, generator, _positive("max_iterations", max_iterations, integer=True),
                             ends)
    if smooth:
        states = smooth_states(check, states, 3, ends)
    states = resample_states(space, states, None if max_step is None else _positive("max_step", max_step))
    out = space.full(states) if space.robot is not None else states
    out[0], out[-1] = path[0], path[-1]
    return out


def resample(path: Any, max_step: float, *, robot: Robot | None = None) -> np.ndarray:
    """Every edge of a path cut into equal steps.

    Args:
        path: ``(K, nq)`` waypoints.
        max_step: the largest step (max norm, rad or m).
        robot: with it, its continuous joints go the short way round.

    Returns:
        ``(K', nq)``: the waypoints kept exactly, the steps between them at most ``max_step``.

    Raises:
        ConfigurationError: a path of the wrong shape, a ``max_step`` that is not positive.
    """
    path = _path(path)
    max_step = _positive("max_step", max_step)
    if robot is None:
        space = Space.box(path.min(axis=0), path.max(axis=0))
    else:
        space = Space.of(robot, path[0])
        path = _path(path, robot.nq)
    states = resample_states(space, space.planned(path), max_step)
    out = space.full(states) if robot is not None else states
    return out

