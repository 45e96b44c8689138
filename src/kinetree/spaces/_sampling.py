"""Configurations within joint limits as a deterministic stream, read in any chunks.

A :class:`ConfigurationSampler` defines sample ``i`` (0-based) of its stream independently of how the
stream is cut into chunks, so any chunking — in process or over Dask workers — gives bit-identical samples:

- ``uniform``: sample i comes from block ``b = i // BLOCK`` (``BLOCK`` = 65536 samples, a constant, not the
  chunk size); block b is drawn by ``Generator(Philox(SeedSequence(seed, spawn_key=(b,))))`` as
  ``random((BLOCK, d))`` and sample i is its row ``i % BLOCK``. A counter-based generator keyed per block.
- ``sobol`` / ``halton``: scrambled ``scipy.stats.qmc`` sequences seeded with ``seed``, started at point i
  (Sobol: ``fast_forward``; at most 2**30 points). Needs the ``workspace`` extra (scipy).
- ``grid``: the cell centres of a ``k × … × k`` grid over the unit cube in C order (the last coordinate
  varies fastest): sample i is ``(unravel_index(i, (k,)*d) + 0.5) / k``; the stream has ``k**d`` samples.

A unit sample ``u ∈ [0, 1)^d`` (``d = nq``) maps to q per coordinate as ``q = lo·(1 − u) + hi·u`` over the
ranges of :func:`sampling_ranges`: the joint limits; a continuous (unlimited) angle a full turn [−π, π);
a one-sided limit one turn from its finite side; planar and floating translations [−1, 1) m. A floating
joint's quaternion (xyzw) is uniform on SO(3) from its first three unit coordinates (Shoemake's method).
Conventions: docs/conventions.md (units: radians and metres).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Iterator

import numpy as np

from kinetree._errors import ConfigurationError
from kinetree.joints import JointType
from kinetree.model import Robot

__all__ = ["BLOCK", "METHODS", "ConfigurationSampler", "chunk_ranges", "sampling_ranges", "unit_to_configuration"]

#: Samples per block of the ``uniform`` stream; fixed so that the stream never depends on the chunking.
BLOCK = 65536
#: The sampling methods, in the order the CLI lists them.
METHODS = ("uniform", "sobol", "halton", "grid")
_SOBOL_MAX = 2**30


def sampling_ranges(robot: Robot) -> tuple[np.ndarray, np.ndarray]:
    """``(lo, hi)``, each ``(nq,)``: the interval each coordinate is sampled in (see the module docstring
    and :meth:`kinetree.model.Robot.sampling_ranges`, which defines it)."""
    return robot.sampling_ranges()


def unit_to_configuration(robot: Robot, u: np.ndarray) -> np.ndarray:
    """Map unit samples ``u: (n, nq)`` in [0, 1) to configurations ``(n, nq)`` (see the module docstring)."""
    lo, hi = sampling_ranges(robot)
    q = lo * (1.0 - u) + hi * u  # hi − lo could overflow for huge finite limits
    for j, c in zip(robot.joints, robot.coordinates):
        if j.type is JointType.FLOATING and j.nq:  # Shoemake: uniform unit quaternion from 3 uniforms
            u1, u2, u3 = (u[:, c.start + 3 + k] for k in range(3))
            a, b = np.sqrt(1.0 - u1), np.sqrt(u1)
            q[:, c.start + 3:c.start + 7] = np.stack([a * np.sin(2 * np.pi * u2), a * np.cos(2 * np.pi * u2),
                                                      b * np.sin(2 * np.pi * u3), b * np.cos(2 * np.pi * u3)], -1)
    return q


def chunk_ranges(samples: int, chunk_size: int) -> list[tuple[int, int]]:
    """``[(start, stop), …]`` covering ``range(samples)`` in chunks of ``chunk_size`` (the last one shorter)."""
    if chunk_size < 1:
        raise ConfigurationError(f"chunk size must be at least 1, got {chunk_size}")
    return [(s, min(s + chunk_size, samples)) for s in range(0, samples, chunk_size)]


@dataclass(frozen=True)
class ConfigurationSampler:
    """The stream of configurations of ``robot`` for ``method`` (one of :data:`METHODS`) and ``seed``.

    ``grid_points`` (k, per coordinate) is required for ``grid`` and ignored otherwise. Read samples
    ``[start, stop)`` with :meth:`configurations` (``(stop − start, nq)``, radians/metres) or the unit
    samples with :meth:`unit`; the values never depend on how the stream is cut (module docstring).
    """

    robot: Robot
    method: str = "uniform"
    seed: int = 0
    grid_points: int | None = None

    def __post_init__(self) -> None:
        if self.method not in METHODS:
            raise ConfigurationError(f"unknown sampling method {self.method!r}; methods are: "
                                     + ", ".join(repr(m) for m in METHODS))
        if isinstance(self.seed, bool) or not isinstance(self.seed, (int, np.integer)) or self.seed < 0:
            raise ConfigurationError(f"seed must be a non-negative integer, got {self.seed!r}")
        if self.method == "grid" and (self.grid_points is None or self.grid_points < 1):
            raise ConfigurationError(f"grid sampling needs grid_points ≥ 1 per coordinate, got {self.grid_points!r}")

    @property
    def dimension(self) -> int:
        """Dimension d of the unit cube sampled: ``robot.nq``."""
        return self.robot.nq

    @property
    def size(self) -> int | None:
        """Number of samples in the stream: ``k**d`` for ``grid``, ``2**30`` for ``sobol``, else None (unbounded)."""
        if self.method == "grid":
            return int(self.grid_points or 0) ** self.dimension  # (checked ≥ 1 for a grid)
        return _SOBOL_MAX if self.method == "sobol" else None

    def unit(self, start: int, stop: int) -> np.ndarray:
        """Unit samples ``[start, stop)`` of the stream, ``(stop − start, d)`` in [0, 1)."""
        if start < 0 or stop < start:
            raise ConfigurationError(f"sample range [{start}, {stop}) is not a range of sample indices")
        if self.size is not None and stop > self.size:
            raise ConfigurationError(f"{self.method} sampling of {self.robot.name} has {self.size} samples, "
                                     f"asked for samples up to {stop}")
        d, n = self.dimension, stop - start
        if d == 0 or n == 0:
            return np.zeros((n, d))
        if self.method == "uniform":
            return self._uniform(start, stop)
        if self.method == "grid":
            k = int(self.grid_points)  # type: ignore[arg-type]
            index = np.stack(np.unravel_index(np.arange(start, stop, dtype=np.int64), (k,) * d), axis=-1)
            return (index + 0.5) / k
        return self._qmc(start, n)

    def _uniform(self, start: int, stop: int) -> np.ndarray:
        out = np.empty((stop - start, self.dimension))
        for block in range(start // BLOCK, (stop - 1) // BLOCK + 1):
            first = block * BLOCK
            rng = np.random.Generator(np.random.Philox(np.random.SeedSequence(int(self.seed), spawn_key=(block,))))
            rows = rng.random((BLOCK, self.dimension))
            lo, hi = max(start, first), min(stop, first + BLOCK)
            out[lo - start:hi - start] = rows[lo - first:hi - first]
        return out

    def _qmc(self, start: int, n: int) -> np.ndarray:
        from kinetree._errors import require

        qmc = require(f"{self.method} sampling", "scipy.stats.qmc", extra="workspace")
        rng = np.random.default_rng(int(self.seed))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # Sobol's "n should be a power of 2" balance note
            if self.method == "sobol":
                engine = qmc.Sobol(self.dimension, scramble=True, rng=rng)
                if start:  # scipy cannot fast-forward by 0
                    engine.fast_forward(start)
            else:
                engine = qmc.Halton(self.dimension, scramble=True, rng=rng)
                engine.num_generated = start  # Halton point i depends on i only: an O(1) fast-forward
            return engine.random(n)

    def configurations(self, start: int, stop: int) -> np.ndarray:
        """Configurations ``[start, stop)`` of the stream, ``(stop − start, nq)``."""
        return unit_to_configuration(self.robot, self.unit(start, stop))

    def chunks(self, samples: int, chunk_size: int = BLOCK) -> Iterator[tuple[int, np.ndarray]]:
        """``(start, q)`` for the first ``samples`` samples, ``q: (≤ chunk_size, nq)``: memory stays flat."""
        for start, stop in chunk_ranges(samples, chunk_size):
            yield start, self.configurations(start, stop)
