"""The course's planning lab: a planar 5R arm among square obstacles, validity a callable (the planar
checker), ``max_step`` 0.2; every returned segment checked at a resolution twenty times finer, shortcuts
shorter than the raw path, the same rng the same path, and problems that cannot be solved coming back
unsolved with the reason, within the time limit."""

from __future__ import annotations

import time

import numpy as np
import pytest

from kinetree import ConfigurationError
from kinetree.planar import PlanarChain
from kinetree.planning import plan, resample, shortcut

pytest.importorskip("shapely")
from kinetree.collision import PlanarChecker

LIMITS = (np.full(5, -np.pi), np.full(5, np.pi))


def _square(cx: float, cy: float, side: float) -> list[tuple[float, float]]:
    h = side / 2
    return [(cx - h, cy - h), (cx + h, cy - h), (cx + h, cy + h), (cx - h, cy + h)]


def _problem(seed: int) -> tuple[PlanarChecker, np.ndarray, np.ndarray]:
    """A 5R arm (links 0.5 m) among 4 random squares, a free start and a free goal."""
    rng = np.random.default_rng(seed)
    arm = PlanarChain.from_structure("RRRRR", [0.5] * 5)
    while True:
        centers = rng.uniform(-2.2, 2.2, size=(4, 2))
        if np.all(np.linalg.norm(centers, axis=1) > 0.8):
            break
    checker = PlanarChecker(arm, [_square(x, y, 0.5) for x, y in centers], self_collision=True)
    free = [q for q in rng.uniform(-np.pi, np.pi, size=(400, 5)) if not checker.in_collision(q)]
    return checker, free[0], free[1]


def _valid_along(checker: PlanarChecker, path: np.ndarray, step: float) -> bool:
    """Every segment valid at the points a callable's edge is checked at: every ``step`` (max norm)."""
    for a, b in zip(path[:-1], path[1:]):
        n = max(1, int(np.ceil(np.max(np.abs(b - a)) / step)))
        qs = a + (np.arange(n + 1) / n)[:, None] * (b - a)
        if np.any(checker.in_collision(qs)):
            return False
    return True


@pytest.mark.parametrize("seed", range(5))
def test_random_5r_problems_are_solved_with_valid_short_steps(seed):
    checker, start, goal = _problem(seed)
    valid = lambda q: ~checker.in_collision(q)  # noqa: E731 - the validity callable under test - a batch (B, 5) -> (B,) at once
    result = plan(valid, start, goal, limits=LIMITS, max_step=0.2, resolution=0.01, rng=seed, time_limit=20,
                  vectorized=True)
    assert result.solved, result.reason
    path = result.path
    assert np.array_equal(path[0], start) and np.array_equal(path[-1], goal)
    assert np.max(np.abs(np.diff(path, axis=0))) <= 0.2 + 1e-12
    assert not np.any(checker.in_collision(path))  # every waypoint, the resampled ones too
    assert result.time < 20 and result.iterations >= 0 and result.reason == ""
    edges = plan(valid, start, goal, limits=LIMITS, resolution=0.01, rng=seed, time_limit=20, vectorized=True)
    assert edges.solved and _valid_along(checker, edges.path, 0.01)  # its edges, where the planner checked them

    raw = plan(valid, start, goal, limits=LIMITS, simplify=False, rng=seed, time_limit=20, vectorized=True)
    assert raw.solved
    short = shortcut(valid, raw.path, limits=LIMITS, rng=1, max_iterations=200, vectorized=True)
    assert np.array_equal(short[0], start) and np.array_equal(short[-1], goal)
    assert _valid_along(checker, short, 0.01)
    lengths = [float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1))) for p in (raw.path, short)]
    assert lengths[1] <= lengths[0] + 1e-12
    if len(raw.path) > 2:
        assert lengths[1] < lengths[0]


def test_the_same_rng_gives_the_same_path_and_another_rng_may_not():
    checker, start, goal = _problem(2)
    valid = lambda q: not checker.in_collision(q)  # noqa: E731 - the validity callable under test
    a = plan(valid, start, goal, limits=LIMITS, rng=7)
    b = plan(valid, start, goal, limits=LIMITS, rng=7)
    c = plan(valid, start, goal, limits=LIMITS, rng=np.random.default_rng(7))
    assert a.solved and np.array_equal(a.path, b.path) and np.array_equal(a.path, c.path)
    assert a.iterations == b.iterations


def test_unsolvable_problems_say_why_within_the_time_limit():
    checker, start, _ = _problem(0)
    valid = lambda q: not checker.in_collision(q)  # noqa: E731 - the validity callable under test
    goal_bad = next(q for q in np.random.default_rng(0).uniform(-np.pi, np.pi, (500, 5)) if checker.in_collision(q))
    result = plan(valid, start, goal_bad, limits=LIMITS)
    assert not result.solved and result.reason == "the goal is not valid (the validity callable says so)"
    assert result.path.shape == (0, 5)
    outside = plan(valid, np.array([4.0, 0, 0, 0, 0]), start, limits=LIMITS)
    assert not outside.solved and "joint 'q[0]' at 4 is outside its limits [-3.14159, 3.14159]" in outside.reason

    band = lambda q: not 0.2 <= abs(q[0]) <= 0.4  # noqa: E731 - the validity callable under test - the start's region walled off by a band of q[0]
    t = time.perf_counter()
    stuck = plan(band, np.zeros(5), np.array([1.0, 0, 0, 0, 0]), limits=LIMITS, time_limit=0.5)
    assert not stuck.solved and "no path within time_limit=0.5 s" in stuck.reason
    assert time.perf_counter() - t < 0.5 + 0.2
    few = plan(band, np.zeros(5), np.array([1.0, 0, 0, 0, 0]), limits=LIMITS, max_iterations=50)
    assert not few.solved and few.reason == "no path within max_iterations=50 (50 iterations)"


def test_bad_arguments_are_kinetree_errors():
    valid = lambda q: True  # noqa: E731 - the validity callable under test
    with pytest.raises(ConfigurationError, match="needs limits"):
        plan(valid, np.zeros(5), np.ones(5))
    with pytest.raises(ConfigurationError, match=r"validity must be a kinetree.collision.Checker or a callable"):
        plan(42, np.zeros(5), np.ones(5), limits=LIMITS)
    with pytest.raises(ConfigurationError, match=r"the goal must be one configuration of shape \(5,\), got shape \(4,\)"):
        plan(valid, np.zeros(5), np.ones(4), limits=LIMITS)
    with pytest.raises(ConfigurationError, match=r"planner must be one of \('rrt_connect', 'rrt'\), got 'prm'"):
        plan(valid, np.zeros(5), np.ones(5), limits=LIMITS, planner="prm")
    with pytest.raises(ConfigurationError, match="time_limit must be a positive number"):
        plan(valid, np.zeros(5), np.ones(5), limits=LIMITS, time_limit=0)


def test_rrt_with_goal_bias_solves_an_open_problem():
    result = plan(lambda q: True, np.zeros(5), np.full(5, 2.0), limits=LIMITS, planner="rrt", goal_bias=0.2,
                  simplify=False, range=0.5)
    assert result.solved and np.array_equal(result.path[-1], np.full(5, 2.0))
    assert np.max(np.linalg.norm(np.diff(result.path, axis=0), axis=1)) <= 0.5 + 1e-9


def test_resample_keeps_waypoints_and_bounds_the_step():
    path = np.array([[0.0, 0.0], [1.0, 0.5], [1.0, -0.5]])
    out = resample(path, 0.3)
    assert np.max(np.abs(np.diff(out, axis=0))) <= 0.3 + 1e-12
    for w in path:
        assert np.any(np.all(out == w, axis=1))
    assert np.array_equal(out[0], path[0]) and np.array_equal(out[-1], path[-1])


def test_many_problems_at_once_give_what_each_gives_alone():
    from kinetree.planning import plan_many
    from kinetree.planning._many import _one

    problems = [_problem(seed)[1:] for seed in range(3)]
    checker = _problem(0)[0]
    valid = lambda Q: ~checker.in_collision(Q)  # noqa: E731 - the validity callable under test - one checker for the three (the first problem's)
    problems = [(s, g) for s, g in problems if not checker.in_collision(s) and not checker.in_collision(g)]
    options = dict(limits=LIMITS, vectorized=True, time_limit=20)
    together = plan_many(valid, problems, threads=2, rng=5, **options)
    alone = [_one(valid, s, g, 5, i, options) for i, (s, g) in enumerate(problems)]
    assert [r.solved for r in together] == [r.solved for r in alone]
    assert all(np.array_equal(a.path, b.path) for a, b in zip(together, alone))
    with pytest.raises(ConfigurationError, match="rng must be a non-negative int key"):
        plan_many(valid, problems, rng=np.random.default_rng(0), **options)
