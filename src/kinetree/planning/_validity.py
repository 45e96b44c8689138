"""What a planner may visit: straight edges, valid by a Checker (proven free) or by a callable (sampled).

With a :class:`kinetree.collision.Checker`, an edge is proven free by intervals. Along the edge, every point of
the robot's geometry moves at most ``displacement`` (:mod:`._motion`, proportional to the joint motion); cut
that into intervals of displacement ``L``: the interval's middle configuration, free at the checker's padding
grown by ``L``, makes every configuration of the interval free (each of two links closes the gap by at most
``L / 2`` from the middle to either end). Intervals start ``clearance · 2**levels`` long; one whose middle is
not free at its padding is halved, down to ``clearance``, below which the edge is refused (it may pass closer
than that to an obstacle; it is then not proven, so not taken). A free start or goal needs no interval within
half its clearance. So every configuration of a valid edge, its ends included, is free against the checker's
geometry: the whole segment, not only samples. With a callable ``q -> bool`` (True: valid), there is no
geometry to reason about: an edge is sampled every ``resolution`` (max norm, radians or metres), its far end
included; ``vectorized=True`` asks it for a batch ``(B, nq) -> (B,)`` at once.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Callable

import numpy as np

from kinetree._errors import ConfigurationError
from kinetree.planning._motion import displacement, motion_bounds
from kinetree.planning._space import Space

if TYPE_CHECKING:
    from kinetree.collision import Checker

__all__ = ["Validity"]


class Validity:
    """Edges of ``space`` valid by ``validity`` (module docstring); ``calls`` counts the configurations
    asked."""

    def __init__(self, space: Space, validity: Any, *, clearance: float = 0.001, levels: int = 6,
                 resolution: float = 0.01, vectorized: bool = False) -> None:
        from kinetree.collision import Checker

        if not (np.isfinite(clearance) and clearance > 0):
            raise ConfigurationError(f"clearance must be a positive number of metres, got {clearance!r}")
        if isinstance(levels, bool) or not isinstance(levels, int) or not 0 <= levels <= 12:
            raise ConfigurationError(f"levels must be an integer from 0 to 12, got {levels!r}")
        if not (np.isfinite(resolution) and resolution > 0):
            raise ConfigurationError(f"resolution must be a positive step (max norm), got {resolution!r}")
        self.space, self.clearance, self.levels, self.resolution = space, float(clearance), levels, float(resolution)
        self.calls, self.vectorized = 0, bool(vectorized)
        if isinstance(validity, Checker):
            if validity.robot.nq != len(space.base):
                raise ConfigurationError("the checker is for another robot than the one planned")
            self.checker: Checker | None = validity
            self.bounds = motion_bounds(space, validity)
            self.fn: Callable[[np.ndarray], bool] | None = None
        elif callable(validity):
            self.checker = None
            self.bounds = np.empty((0, space.n))
            self.fn = validity
        else:
            raise ConfigurationError("validity must be a kinetree.collision.Checker or a callable q -> bool (True: "
                                     f"valid) with limits=(lower, upper), got {type(validity).__name__}")

    @property
    def proven(self) -> bool:
        """Whether edges are proven free (a Checker) rather than sampled (a callable)."""
        return self.checker is not None

    def _geometry(self) -> Checker:
        """The Checker (where there is one: edges are then proven, not sampled)."""
        if self.checker is None:
            raise TypeError("a validity callable has no collision geometry")
        return self.checker

    def _at_level(self, k: int) -> Any:
        """The checker with its padding grown by level ``k``'s interval length (kept with the checker)."""
        checker = self._geometry()
        return checker.with_padding(checker.padding + self.length(k))

    def length(self, k: int) -> float:
        """Level ``k``'s interval length (displacement, m): ``clearance · 2**(levels − k)``."""
        return self.clearance * 2.0 ** (self.levels - k)

    # ----- states ------------------------------------------------------------------------------
    def free(self, x: np.ndarray, level: int | None = None) -> np.ndarray:
        """``(B,)``: which planned states ``x (B, n)`` are valid (with a Checker: at its own padding, or at
        ``level``'s grown one)."""
        x = np.asarray(x, dtype=float).reshape(-1, self.space.n)
        self.calls += len(x)
        q = self.space.full(x)
        if self.fn is not None:
            if self.vectorized:
                out = np.asarray(self.fn(q), dtype=bool).reshape(-1)
                if out.shape != (len(q),):
                    raise ConfigurationError(f"a vectorized validity must return ({len(q)},) bools for ({len(q)}, "
                                             f"{q.shape[1]}) configurations, got shape {np.shape(self.fn(q))}")
                return out
            return np.array([bool(self.fn(qi)) for qi in q], dtype=bool)
        checker = self._geometry() if level is None else self._at_level(level)
        return ~np.asarray(checker.in_collision(q), dtype=bool).reshape(len(x))

    def why_not(self, x: np.ndarray, what: str) -> str:
        """Why the start or goal ``x (n,)`` is not valid, "" when it is: the joint out of its limits, the
        colliding pairs, or the callable's no."""
        out = self.space.outside(x)
        if out:
            return f"the {what}: {out}"
        if self.fn is not None:
            return "" if self.free(x[None])[0] else f"the {what} is not valid (the validity callable says so)"
        if self.free(np.asarray(x, dtype=float)[None])[0]:
            return ""
        checker = self._geometry()
        pairs = checker.colliding_pairs(self.space.full(x))
        if pairs:
            shown = ", ".join(f"{a}–{b}" for a, b in pairs[:4]) + (" …" if len(pairs) > 4 else "")
            if checker.method == "spheres":  # the covers bulge: say so, and what decides by the meshes
                return (f"the {what} is in collision by the sphere covers: {shown} (the covers reach beyond the "
                        "meshes, by up to about 2 % of a mesh's size; a Checker with method='exact' decides by the "
                        "meshes)")
            return f"the {what} is in collision: {shown}"
        return ""

    def clearance_radius(self, x: np.ndarray) -> float:
        """How far (displacement, m) about the free start or goal ``x`` every configuration is known free:
        half a lower bound of its clearance (0 for a callable). The bound is the largest level padding at which
        ``x`` is free, one check per level; below the finest, the checker's distance."""
        if self.checker is None:
            return 0.0
        x = np.asarray(x, dtype=float)
        for k in range(self.levels + 1):  # the paddings, largest first
            if self.free(x[None], level=k)[0]:
                return self.length(k) / 2
        d, _ = self.checker.distance(self.space.full(x))
        return max(0.0, (float(d) - self.checker.padding) / 2)

    # ----- edges -------------------------------------------------------------------------------
    def edge(self, a: np.ndarray, b: np.ndarray, r_a: float = 0.0, r_b: float = 0.0) -> bool:
        """Whether every configuration of the straight edge from ``a`` to ``b`` is valid, ``b`` included
        (``a`` is known to be); ``r_a``, ``r_b``: how far about each end is known free (displacement, m)."""
        d = self.space.delta(a, b)
        a = np.asarray(a, dtype=float)
        if self.fn is not None:
            steps = max(1, int(np.ceil(np.max(np.abs(d), initial=0.0) / self.resolution)))
            return bool(self.free(a + (np.arange(1, steps + 1) / steps)[:, None] * d).all())
        total = float(displacement(self.bounds, d))
        lo, hi = r_a, total - r_b
        if hi <= lo or total == 0.0:
            return True
        L = self.length(0)
        n = int(np.ceil((hi - lo) / L - 1e-12))
        starts = lo + L * np.arange(n)  # intervals [s, s + L] (the last may pass hi: harmless)
        for k in range(self.levels + 1):
            L = self.length(k)
            middles = np.clip((starts + L / 2) / total, 0.0, 1.0)
            x = a + middles[:, None] * d
            ok = self.free(x, level=k)
            starts = starts[~ok]
            if not len(starts):
                return True
            if k == self.levels or not self.free(x[~ok]).all():  # a middle in collision: no halving frees it
                return False
            starts = np.concatenate([starts, starts + L / 2])  # each failed interval halved
        return False
