"""Occupancy of pixels (planar, 2-D) or voxels (spatial, 3-D) at a resolution R (metres per cell).

A point p lies in cell ``floor(p / R)`` (per coordinate, integer); a cell is stored as one int64 code
packing three 21-bit indices offset by 2**20 (so each index lies in [−2**20, 2**20)). Sets of cells are
sorted unique code arrays with integer hit counts, so merging chunks is exact and order-independent: any
chunking and any number of workers give bit-identical results.

**Bias.** The occupied area (volume) ``cells · R^d`` converges to the true measure as samples → ∞ and
R → 0. For a fixed R and many samples every cell that touches the workspace is hit, so the estimate
exceeds the truth by about half the boundary cells (a boundary cell has an empty 4-/6-neighbour) — an
overestimate of order ``perimeter · R / 2`` (area) or ``surface · R / 2`` (volume). Too few samples miss
interior cells (an underestimate). Well sampled, the truth lies between the interior cells' measure
``(cells − boundary) · R^d`` and ``cells · R^d``. Reported: the boundary cell count (the bias is of the
order of half their measure) and the measure at R/2 (``fine``): when both resolutions are well sampled the two differ by
about the halved boundary term; when the R/2 figure is much smaller, R/2 is undersampled (and R may be).

**Values.** A per-sample value (a Jacobian metric, ``_metric``) merges exactly too: each cell keeps the
largest value of its samples (max is order-independent), and :class:`ValueStats` keeps the min, the max
and a histogram with integer counts of the values' float64 bit patterns cut to 16 mantissa bits, from
which the median is read to a relative 2⁻¹⁷.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from kinetree._errors import ConfigurationError

__all__ = ["CellCounts", "ChunkStats", "ValueStats", "boundary_cells", "cell_codes", "cell_indices"]

_BITS = 21
_OFFSET = 1 << (_BITS - 1)
_MASK = (1 << _BITS) - 1


def cell_codes(points: np.ndarray, resolution: float) -> np.ndarray:
    """Codes ``(n,)`` int64 of the cells holding ``points: (n, 2) or (n, 3)`` at ``resolution`` (m)."""
    index = np.floor(np.asarray(points, dtype=float) / resolution)
    if index.size and (index.min() < -_OFFSET or index.max() >= _OFFSET):
        raise ConfigurationError(f"resolution {resolution:g} m is too fine for a workspace this large "
                                 f"(more than {_OFFSET} cells from the base along an axis); choose a coarser one")
    index = index.astype(np.int64) + _OFFSET
    if index.shape[-1] == 2:
        index = np.concatenate([index, np.full((len(index), 1), _OFFSET, dtype=np.int64)], axis=-1)
    return (index[:, 0] << (2 * _BITS)) | (index[:, 1] << _BITS) | index[:, 2]


def cell_indices(codes: np.ndarray, dimension: int) -> np.ndarray:
    """The integer cell indices ``(n, dimension)`` of ``codes`` (the inverse of :func:`cell_codes`)."""
    codes = np.asarray(codes, dtype=np.int64)
    index = np.stack([(codes >> (2 * _BITS)) & _MASK, (codes >> _BITS) & _MASK, codes & _MASK], axis=-1) - _OFFSET
    return index[:, :dimension]


def boundary_cells(codes: np.ndarray, dimension: int) -> int:
    """How many of the cells ``codes`` (sorted, unique) have an unoccupied 4- (2-D) or 6-neighbour (3-D)."""
    codes = np.asarray(codes, dtype=np.int64)
    if codes.size == 0:
        return 0
    steps = [1 << (2 * _BITS), 1 << _BITS, 1][:dimension]  # one step per axis in the packed code
    boundary = np.zeros(codes.size, dtype=bool)
    for step in steps:
        for sign in (1, -1):
            boundary |= ~np.isin(codes + sign * step, codes, assume_unique=True)
    return int(boundary.sum())


@dataclass
class CellCounts:
    """A set of occupied cells: sorted unique ``codes`` (int64) with their hit ``counts`` (int64) and,
    when the samples carry a value, ``maxima`` (float64): the largest value of each cell's samples.

    Adding is buffered: parts are merged when the pending ones outgrow the merged set (amortised
    O(N log N)); :meth:`merged` gives the exact union, whatever the order the parts were added in.
    """

    codes: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    counts: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    maxima: np.ndarray | None = None
    _pending: list[tuple[np.ndarray, np.ndarray, np.ndarray | None]] = field(default_factory=list, repr=False)
    _pending_size: int = field(default=0, repr=False)

    @classmethod
    def of_codes(cls, codes: np.ndarray, values: np.ndarray | None = None) -> CellCounts:
        """The cells of a raw (unsorted, repeated) code array, each counted once per occurrence; with
        ``values (n,)`` (one per code), each cell's largest value."""
        unique, inverse, counts = np.unique(np.asarray(codes, dtype=np.int64), return_inverse=True,
                                            return_counts=True)
        return cls(unique, counts.astype(np.int64), None if values is None else _maxima(unique.size, inverse, values))

    def add(self, other: CellCounts) -> None:
        """Add the cells (and hits, and maxima) of ``other``."""
        other = other.merged()
        self._pending.append((other.codes, other.counts, other.maxima))
        self._pending_size += other.codes.size
        if self._pending_size > max(self.codes.size, 1 << 16):
            self._merge()

    def _merge(self) -> None:
        if not self._pending:
            return
        parts = [(self.codes, self.counts, self.maxima)] + self._pending
        codes = np.concatenate([c for c, _, _ in parts])
        counts = np.concatenate([n for _, n, _ in parts])
        unique, inverse = np.unique(codes, return_inverse=True)
        summed = np.zeros(unique.size, dtype=np.int64)
        np.add.at(summed, inverse, counts)
        maxima = None
        if any(m is not None for _, _, m in parts):  # −inf, the identity of max, for a part without values
            values = np.concatenate([np.full(c.size, -np.inf) if m is None else m for c, _, m in parts])
            maxima = _maxima(unique.size, inverse, values)
        self.codes, self.counts, self.maxima = unique, summed, maxima
        self._pending, self._pending_size = [], 0

    def merged(self) -> CellCounts:
        """Self, with every pending part merged in."""
        self._merge()
        return self

    def __len__(self) -> int:
        return int(self.merged().codes.size)


def _maxima(size: int, inverse: np.ndarray, values: np.ndarray) -> np.ndarray:
    out = np.full(size, -np.inf)
    np.maximum.at(out, np.ravel(inverse), np.asarray(values, dtype=float))
    return out


#: Low bits of a value's float64 pattern dropped by a :class:`ValueStats` histogram bin (16 mantissa bits kept).
_DROPPED_BITS = 36


@dataclass
class ValueStats:
    """Exact, mergeable statistics of a non-negative per-sample value: ``samples`` counted, ``lo``/``hi``
    (min and max; ±inf when empty) and ``bins``, the values' float64 bit patterns shifted right by 36
    (monotone for values ≥ 0: bin k holds the values whose top 28 bits are k) with integer counts."""

    samples: int = 0
    lo: float = np.inf
    hi: float = -np.inf
    bins: CellCounts = field(default_factory=CellCounts)

    @classmethod
    def of_values(cls, values: np.ndarray) -> ValueStats:
        """The stats of ``values (n,)``, each ≥ 0 (−0.0 counts as 0.0)."""
        values = np.ascontiguousarray(values, dtype=np.float64) + 0.0  # −0.0 + 0.0 is +0.0
        if values.size == 0:
            return cls()
        keys = values.view(np.int64) >> _DROPPED_BITS
        return cls(int(values.size), float(values.min()), float(values.max()), CellCounts.of_codes(keys))

    def add(self, other: ValueStats) -> None:
        """Merge ``other`` into self."""
        self.samples += other.samples
        self.lo, self.hi = min(self.lo, other.lo), max(self.hi, other.hi)
        self.bins.add(other.bins)

    def median(self) -> float:
        """The lower median (the ⌈n/2⌉-th smallest value), as the centre of its bin clamped to [lo, hi]:
        within a relative 2⁻¹⁷ (≈ 8·10⁻⁶) of the exact value. NaN when empty."""
        if self.samples == 0:
            return math.nan
        bins = self.bins.merged()
        key = int(bins.codes[np.searchsorted(np.cumsum(bins.counts), (self.samples + 1) // 2)])
        if key == 0:  # the bin of 0.0 (and of subnormals below 3e-313)
            return self.lo
        centre = float(np.array([(key << _DROPPED_BITS) | (1 << (_DROPPED_BITS - 1))], dtype=np.int64)
                       .view(np.float64)[0])
        return min(max(centre, self.lo), self.hi)


@dataclass
class ChunkStats:
    """What a chunk of samples contributes to a workspace; :meth:`add` merges exactly (integers, min, max).

    ``samples`` read, ``accepted`` (those meeting the orientation constraint); over the accepted ones:
    ``lo``/``hi`` ``(3,)`` position bounds (m, root frame), ``reach_min``/``reach_max`` (m, distance from
    the root origin), occupied ``cells`` at the resolution R (with each cell's largest value when the
    samples carry one) and ``fine`` at R/2; ``values``: the :class:`ValueStats` of the values, or None.
    """

    samples: int = 0
    accepted: int = 0
    lo: np.ndarray = field(default_factory=lambda: np.full(3, np.inf))
    hi: np.ndarray = field(default_factory=lambda: np.full(3, -np.inf))
    reach_min: float = np.inf
    reach_max: float = -np.inf
    cells: CellCounts = field(default_factory=CellCounts)
    fine: CellCounts = field(default_factory=CellCounts)
    values: ValueStats | None = None

    @classmethod
    def of_points(cls, samples: int, p_root_link: np.ndarray, coordinates: np.ndarray,
                  resolution: float, values: np.ndarray | None = None) -> ChunkStats:
        """Stats of accepted positions ``p_root_link (n, 3)`` whose cell coordinates are ``coordinates (n, d)``,
        and of their ``values (n,)`` (≥ 0) when given."""
        out = cls(samples=samples, accepted=len(p_root_link))
        if values is not None:
            out.values = ValueStats.of_values(values)
        if len(p_root_link):
            out.lo, out.hi = p_root_link.min(axis=0), p_root_link.max(axis=0)
            r = np.linalg.norm(p_root_link, axis=-1)
            out.reach_min, out.reach_max = float(r.min()), float(r.max())
            out.cells = CellCounts.of_codes(cell_codes(coordinates, resolution), values)
            out.fine = CellCounts.of_codes(cell_codes(coordinates, resolution / 2))
        return out

    def add(self, other: ChunkStats) -> None:
        """Merge ``other`` into self."""
        self.samples += other.samples
        self.accepted += other.accepted
        self.lo, self.hi = np.minimum(self.lo, other.lo), np.maximum(self.hi, other.hi)
        self.reach_min, self.reach_max = min(self.reach_min, other.reach_min), max(self.reach_max, other.reach_max)
        self.cells.add(other.cells)
        self.fine.add(other.fine)
        if other.values is not None:
            if self.values is None:
                self.values = ValueStats()
            self.values.add(other.values)
