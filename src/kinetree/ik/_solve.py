"""``kinetree.ik.solve``: which configuration puts a link at a pose, for any robot, batched over targets.

The problem is set up here once per :class:`Solver` (the link's path and its velocity columns, bounds,
seeds) as the native core's problem record; each call checks its targets and hands a work record (the
targets, the base configuration, the result columns) to the native Levenberg–Marquardt, every target and
its seeds in native code, on the idle cores (``src/native/ik.cpp``). Conventions: docs/conventions.md,
"Inverse kinematics".
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np

from kinetree._errors import ConfigurationError
from kinetree.engine._constants import IK_CHUNK, Motion
from kinetree.joints import JointType

if TYPE_CHECKING:
    from kinetree.model import Robot

__all__ = ["IKResult", "Solver", "solve"]

#: starts tried per target until one converges: a target that converges stops at its first (most do at seed 0
#: or 1), so more seeds cost only the rare hard targets (a Panda's tight limits trap ~0.8 % of single starts
#: twice in a row: 8 seeds solve 99.2–99.7 %, 32 seeds 99.9–100 % of random targets — one of 6,000 needed its
#: 34th start —, 64 seeds all of them, at the same mean iterations); an unreachable target stalls out of each
#: start after ~10 iterations
DEFAULT_SEEDS = 64

#: how far a target's rotation may be from orthonormal (‖RᵀR − I‖ max entry) and its last row from (0 0 0 1)
RIGID_TOL = 1e-6


@dataclass(frozen=True, eq=False)
class IKResult:
    """What :func:`solve` found for each target (``batch`` = the targets' batch shape)."""

    #: ``(*batch, nq)`` the configuration (within every joint's limits); the best one found when not converged
    q: np.ndarray
    #: ``(*batch,)`` bool: position error ≤ tol_position and (unless position_only) rotation error ≤ tol_rotation
    converged: np.ndarray
    #: ``(*batch,)`` ‖p_target − p(q)‖ in metres
    position_error: np.ndarray
    #: ``(*batch,)`` the angle of R_target R(q)ᵀ in radians (reported even with position_only)
    rotation_error: np.ndarray
    #: ``(*batch,)`` Levenberg–Marquardt iterations, summed over the seeds tried
    iterations: np.ndarray
    #: ``(*batch,)`` the seed q came from (0: ``q0`` when given; the seeds are tried in order)
    seed: np.ndarray

    def __repr__(self) -> str:
        n = self.converged.size
        return (f"IKResult({int(self.converged.sum())}/{n} converged, max position error "
                f"{float(np.max(self.position_error, initial=0.0)):.3g} m, max rotation error "
                f"{float(np.max(self.rotation_error, initial=0.0)):.3g} rad)")


def _columns(steps: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The velocity columns that move the link (its path's joints, mimic joints as their leaders),
    each one's q coordinate and, for a floating joint's rotation, its axis (else −1)."""
    found: dict[int, tuple[int, int]] = {}
    for s in steps[steps["motion"] != Motion.FIXED]:
        v, q = int(s["v_start"]), int(s["q_start"])
        if s["motion"] == Motion.FLOATING:
            for k in range(3):
                found[v + k], found[v + 3 + k] = (q + k, -1), (q + 3, k)
        elif s["motion"] == Motion.PLANAR:
            for k in range(3):
                found[v + k] = (q + k, -1)
        else:
            found[v] = (q, -1)
    cols = np.array(sorted(found), dtype=np.int64)
    qidx = np.array([found[c][0] for c in cols], dtype=np.int64)
    rot = np.array([found[c][1] for c in cols], dtype=np.int64)
    return cols, qidx, rot


def _bounds(robot: Robot) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(lo, hi, wrap)`` per coordinate: the box (±inf: none; quaternions not boxed), and the angles
    that wrap: 1 without limits (to (−π, π]), 2 with limits a turn or more apart (a turn back inside)."""
    lo, hi = np.array(robot.lower_limits, dtype=float), np.array(robot.upper_limits, dtype=float)
    wrap = np.zeros(robot.nq, dtype=np.int64)
    for j, c in zip(robot.joints, robot.coordinates):
        if not j.nq:
            continue
        if j.type is JointType.FLOATING:
            lo[c.start + 3:c.start + 7], hi[c.start + 3:c.start + 7] = -np.inf, np.inf
        elif j.type in (JointType.CONTINUOUS, JointType.REVOLUTE):
            if not np.isfinite(lo[c.start]) and not np.isfinite(hi[c.start]):
                wrap[c.start] = 1  # into (−π, π]
            elif hi[c.start] - lo[c.start] >= 2 * math.pi:
                wrap[c.start] = 2  # a turn back inside the limits
    return lo, hi, wrap


def _targets(target: Any, position_only: bool) -> tuple[np.ndarray, tuple[int, ...]]:
    """``(B, 4, 4)`` float64 targets and their batch shape, or the error naming the bad one."""
    try:
        t = np.asarray(target, dtype=float)
    except (TypeError, ValueError) as e:
        raise ConfigurationError(f"target must be numbers: {e}") from None
    if position_only:
        if t.shape[-1:] != (3,):
            raise ConfigurationError(f"with position_only, target is a position of shape (*batch, 3), got shape "
                                     f"{t.shape}")
        batch = t.shape[:-1]
        T = np.broadcast_to(np.eye(4), batch + (4, 4)).copy()
        T[..., :3, 3] = t
    else:
        if t.shape[-2:] != (4, 4):
            raise ConfigurationError(f"target is a pose T_root_link of shape (*batch, 4, 4), got shape {t.shape} "
                                     "(a position (*batch, 3) needs position_only=True)")
        batch, T = t.shape[:-2], t
    T = np.ascontiguousarray(T.reshape((-1, 4, 4)), dtype=np.float64)
    from kinetree.engine._native import require_native

    k = require_native("kinetree.ik").first_not_rigid(T, RIGID_TOL, not position_only)  # (a µs, not 30)
    if k >= 0:
        i = list(np.unravel_index(k, batch)) if batch else ""
        if not np.isfinite(T[k]).all():
            raise ConfigurationError(f"target{i} is not finite (nan or inf)")
        R = T[k, :3, :3]
        dev = float(np.abs(R.T @ R - np.eye(3)).max())
        row = float(np.abs(T[k, 3] - (0.0, 0.0, 0.0, 1.0)).max())
        why = (f"its last row is {T[k, 3].tolist()}, not (0, 0, 0, 1)" if row > RIGID_TOL else
               f"its rotation is not orthonormal (max |RᵀR − I| = {dev:.3g})" if dev > RIGID_TOL else
               "its rotation is a reflection (det R < 0)")
        raise ConfigurationError(f"target{i} is not a rigid transform: {why}; allowed deviation {RIGID_TOL:g}")
    return T, batch


def _weights(weights: Any, position_only: bool) -> np.ndarray:
    if weights is None:
        w = np.ones(6)
    else:
        try:
            w = np.asarray(weights, dtype=float).reshape(-1)
        except (TypeError, ValueError) as e:
            raise ConfigurationError(f"weights must be numbers: {e}") from None
        if w.shape == (2,):
            w = np.repeat(w, 3)
        if w.shape != (6,) or not np.all(np.isfinite(w)) or np.any(w < 0) or not np.any(w[:3] > 0):
            raise ConfigurationError(f"weights are 6 non-negative numbers (x y z, then rotation about x y z) or 2 "
                                     f"(position, rotation), with some position weight > 0; got {weights!r}")
    if position_only:
        w = w.copy()
        w[3:] = 0.0
    return w


def _key(rng: Any) -> np.uint64:
    """The key of the seeds' streams: None → 0, an int → itself, a Generator → one draw from it."""
    if rng is None:
        return np.uint64(0)
    if isinstance(rng, (int, np.integer)) and not isinstance(rng, bool):
        return np.uint64(int(rng) % 2**64)
    if isinstance(rng, np.random.Generator):
        return np.uint64(int(rng.integers(0, 2**63)))
    raise ConfigurationError(f"rng must be None (a fixed key), an int or a numpy.random.Generator, got "
                             f"{type(rng).__name__}")


def _base(robot: Robot, q0: Any, B: int, batch: tuple[int, ...], setup: dict) -> np.ndarray:
    """``(B or 1, nq)``: q0 (checked against the limits, to 1e-9) or the neutral configuration: seed 0 when
    q0 is given, and the value of every coordinate that does not move the link."""
    if q0 is None:
        return setup["neutral"][None]
    lo, hi = setup["lo"], setup["hi"]
    q0 = robot.check_configuration(q0)
    try:
        base = np.broadcast_to(q0, batch + (robot.nq,)).reshape(-1, robot.nq)
    except ValueError:
        raise ConfigurationError(f"q0 of shape {q0.shape} does not broadcast with the targets' batch {batch}: "
                                 f"give ({robot.nq},) or (*batch, {robot.nq})") from None
    margin = 1e-9 * np.maximum(1.0, np.abs(np.where(np.isfinite(lo), lo, 0.0)))
    outside = (base < lo - margin) | (base > hi + margin)
    if outside.any():
        k = int(np.argmax(outside.any(axis=0)))
        name = next(j.name for j, c in zip(robot.joints, robot.coordinates) if j.nq and c.start <= k < c.start + j.nq)
        raise ConfigurationError(f"q0: joint {name!r} = {base[np.argmax(outside[:, k]), k]!r} is outside its "
                                 f"limits [{lo[k]}, {hi[k]}]")
    return np.ascontiguousarray(np.clip(base, lo, hi))


def _setup(robot: Robot, lo: np.ndarray, hi: np.ndarray, moving: np.ndarray) -> dict:
    """What drawing seeds needs: the sampling ranges, the coordinates drawn uniformly (moving, not a
    quaternion), the moving quaternions' starts, the limits and the neutral configuration."""
    quats = np.array([c.start + 3 for j, c in zip(robot.joints, robot.coordinates)
                      if j.nq and j.type is JointType.FLOATING and moving[c.start + 3]], dtype=np.int64)
    draw = moving.copy()
    for k in quats:
        draw[k:k + 4] = False
    lo_s, hi_s = robot.sampling_ranges()
    narrow = np.isfinite(lo) & np.isfinite(hi) & (hi - lo < 2 * math.pi)  # limits less than a turn apart
    return {"sampling": (np.ascontiguousarray(lo_s), np.ascontiguousarray(hi_s)), "narrow": narrow, "moving_draw": draw,
            "quaternions": quats, "lo": lo, "hi": hi, "neutral": robot.neutral_configuration()}


@dataclass(frozen=True, eq=False)
class Solver:
    """The IK of one robot's link, set up once (the link's path and its columns, the bounds, the options):
    ``Solver(robot, link, …).solve(target, q0=None, rng=None)``. Immutable and picklable; a result depends
    only on the solver and the call's arguments. See :func:`solve`."""

    robot: Robot
    link: str
    seeds: int = DEFAULT_SEEDS
    position_only: bool = False
    weights: Any = None
    tol_position: float = 1e-6
    tol_rotation: float = 1e-6
    max_iterations: int = 100
    threads: int | None = None

    def __post_init__(self) -> None:
        robot, link = self.robot, self.link
        robot.arrays.link_index(link)  # (the error listing the links)
        for name in ("seeds", "max_iterations"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
                raise ConfigurationError(f"{name} must be a positive integer, got {value!r}")
        for name in ("tol_position", "tol_rotation"):
            value = getattr(self, name)
            if isinstance(value, bool) or not (isinstance(value, (int, float, np.floating)) and math.isfinite(value)
                                               and value > 0):
                raise ConfigurationError(f"{name} must be a positive number, got {value!r}")
        threads = self.threads
        if threads is not None and (isinstance(threads, bool) or not isinstance(threads, int) or threads < 1):
            raise ConfigurationError(f"threads must be a positive integer or None (every core), got {threads!r}")
        from kinetree.engine._native import require_native

        require_native("kinetree.ik")  # (before the engine's own, less specific, refusal)
        if not len(self._columns[0]):
            raise ConfigurationError(f"link {link!r} of {robot.name} has no actuated joint on its path from "
                                     f"{robot.root_link!r}: no configuration moves it")
        _ = self._problem  # the native core required, the problem record built: now, not at the first solve

    def __reduce__(self) -> tuple:
        return (Solver, (self.robot, self.link, self.seeds, self.position_only, self.weights, self.tol_position,
                         self.tol_rotation, self.max_iterations, self.threads))

    def __repr__(self) -> str:
        return (f"Solver({self.robot.name!r}, {self.link!r}, seeds={self.seeds}, position_only={self.position_only}, "
                f"tol=({self.tol_position:g} m, {self.tol_rotation:g} rad), joints moving={int(self._moving.sum())})")

    @cached_property
    def _plan(self) -> Any:
        """The link's FK plan, as ``robot.fk(q, link)`` runs it."""
        from kinetree.engine._dispatch import default_engine

        return default_engine(self.robot, self.link).plan

    @cached_property
    def _columns(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return _columns(self._plan.steps)

    @cached_property
    def _bounds(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return _bounds(self.robot)

    @cached_property
    def _moving(self) -> np.ndarray:
        _, qidx, rot = self._columns
        moving = np.zeros(self.robot.nq, dtype=bool)
        moving[qidx] = True
        moving[[q + k for q, r in zip(qidx, rot) if r == 0 for k in range(4)]] = True
        return moving

    @cached_property
    def _setup(self) -> dict:
        lo, hi, _ = self._bounds
        return _setup(self.robot, lo, hi, self._moving)

    @cached_property
    def _problem(self) -> Any:
        """The native core's problem record (``src/native/ik.hpp``: what every call shares)."""
        from kinetree.engine._native import require_native

        native = require_native("kinetree.ik")
        cols, qidx, rot = self._columns
        if list(cols) != list(self._plan.native.columns):
            raise AssertionError(f"IK columns {list(cols)} differ from the plan's {list(self._plan.native.columns)}")
        lo, hi, wrap = self._bounds
        st = self._setup
        return native.IKProblem(
            plan=self._plan.native, qidx=qidx, rot_axis=rot, lo=lo, hi=hi, wrap=wrap,
            weights=_weights(self.weights, self.position_only), tol_position=float(self.tol_position),
            tol_rotation=float(self.tol_rotation), max_iterations=int(self.max_iterations), seeds=int(self.seeds),
            sample_lo=st["sampling"][0], sample_hi=st["sampling"][1], narrow=st["narrow"].astype(np.uint8),
            moving=st["moving_draw"].astype(np.uint8), quaternions=st["quaternions"])

    def solve(self, target: Any, *, q0: Any = None, rng: Any = None) -> IKResult:
        """Configurations for ``target`` (``(*batch, 4, 4)``, or ``(*batch, 3)`` for a position-only solver),
        from ``q0`` then seeds keyed by each target and ``rng``; see :func:`solve`."""
        from kinetree.engine._native import require_native
        from kinetree.engine._threads import available_cores, idle_cores, run_claimed

        robot, nq = self.robot, self.robot.nq
        T, batch = _targets(target, self.position_only)
        B = len(T)
        base = _base(robot, q0, B, batch, self._setup)
        q, converged = np.empty((B, nq)), np.zeros(B, dtype=np.uint8)
        position_error, rotation_error = np.empty(B), np.empty(B)
        iterations, seed = np.zeros(B, dtype=np.int64), np.zeros(B, dtype=np.int64)
        work = require_native("kinetree.ik").IKBatch(
            targets=T, base=np.ascontiguousarray(base, dtype=np.float64), q=q, converged=converged,
            position_error=position_error, rotation_error=rotation_error, iterations=iterations, seed=seed,
            first=q0 is not None, key=int(_key(rng)))
        problem = self._problem
        if B:
            n_chunks = (B + IK_CHUNK - 1) // IK_CHUNK
            if n_chunks == 1:
                problem.solve_range(work, 0, 1)
            else:
                n_threads = idle_cores(self.threads or available_cores())
                run_claimed(lambda state: problem.solve_claim(work, state), n_chunks, n_threads)
        return IKResult(q.reshape(batch + (nq,)), converged.astype(bool).reshape(batch),
                        position_error.reshape(batch), rotation_error.reshape(batch), iterations.reshape(batch),
                        seed.reshape(batch))


def solve(robot: Robot, target: Any, link: str, *, q0: Any = None, seeds: int = DEFAULT_SEEDS, rng: Any = None,
          position_only: bool = False, weights: Any = None, tol_position: float = 1e-6,
          tol_rotation: float = 1e-6, max_iterations: int = 100, threads: int | None = None) -> IKResult:
    """Configurations that put ``link`` at ``target``, within every joint's limits (Levenberg–Marquardt on the pose
    error, in the native core; docs/conventions.md, "Inverse kinematics").

    Seeds: ``q0`` first (when given), then random configurations within the limits until one converges; a
    target's seeds come from a stream keyed by the target itself and ``rng``, so its result depends on nothing
    else (not the batch's other targets, nor the threads). Only the joints on the path to ``link`` move; the others
    keep ``q0`` (or the neutral configuration). In a loop over targets, make a :class:`Solver` once.

    Args:
        target: ``T_root_link (*batch, 4, 4)``, or a position ``(*batch, 3)`` with ``position_only``.
        link: the link's name.
        q0: ``(nq,)`` or ``(*batch, nq)``: the first seed, and the values of the joints that do not move.
        seeds: the most seeds tried per target.
        rng: None (key 0), an int key, or a ``numpy.random.Generator`` (one draw).
        position_only: reach the position only.
        weights: 6 (x y z, rx ry rz) or 2 (position, rotation) non-negative weights of the error.
        tol_position, tol_rotation: convergence: position error ≤ ``tol_position`` (m) and rotation error ≤
            ``tol_rotation`` (rad).
        max_iterations: per seed.
        threads: the most threads a batch runs on (None: every core this process may use).

    Returns:
        An :class:`IKResult`: ``q (*batch, nq)``, ``converged (*batch,)``, the errors, iterations and seed.

    Raises:
        ConfigurationError: a target of the wrong shape or not rigid, bad weights or tolerances.
        NameNotFoundError: an unknown ``link``.
        NativeCoreMissing: the native core is not built.
    """
    return Solver(robot, link, seeds=seeds, position_only=position_only, weights=weights, tol_position=tol_position,
                  tol_rotation=tol_rotation, max_iterations=max_iterations, threads=threads).solve(target, q0=q0,
                                                                                                 rng=rng)
