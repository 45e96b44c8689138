"""Workspace measures: bounds, reach, and the reachable area (planar) or volume (spatial) of one link.

The workspace of ``link`` is the set of positions it reaches over the configurations sampled by a
:class:`~kinetree.spaces.ConfigurationSampler` (joint limits respected, continuous joints a full turn).
Measures come from an occupancy grid at resolution R (m per pixel/voxel; see ``_occupancy`` for the bias
and its estimates): the area for a planar robot (the rule in ``_task``: cells in the motion plane), the
volume otherwise. With an :class:`OrientationConstraint` only samples whose tool axis points in a given
direction count: the dexterous workspace for that orientation. Positions are ``p_root_link`` (root frame).
With a ``metric`` (:class:`~kinetree.spaces.WorkspaceMetric`, ``_metric``) each accepted sample also gets the
Jacobian metric of its own configuration; each cell keeps the largest, and the result summarises them
(min, median, max). Every quantity is an exact merge over chunks (min, max, integer counts, set union), so
the result is bit-identical for a given seed whatever the chunk size or number of Dask workers.

**Too few samples.** A workspace whose orientation constraint accepts no sample, or whose accepted samples
fall fewer than :data:`MIN_SAMPLES_PER_CELL` to an occupied cell on average (cells are then missed and the
measure is underestimated), comes with a :class:`WorkspaceWarning` giving the counts and the remedies.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from typing import Any, Sequence, cast

import numpy as np

from kinetree._errors import ConfigurationError
from kinetree.model import Robot, default_end_link
from kinetree.spaces._metric import MetricSummary, WorkspaceMetric, check_metric, sample_metric
from kinetree.spaces._occupancy import ChunkStats, boundary_cells, cell_indices
from kinetree.spaces._plane import Plane, motion_plane
from kinetree.spaces._sampling import BLOCK, ConfigurationSampler, chunk_ranges
from kinetree.spaces._task import reach_bound, task_space

__all__ = ["MIN_SAMPLES_PER_CELL", "OrientationConstraint", "Workspace", "WorkspaceSpec", "WorkspaceWarning",
           "default_resolution", "sampling_problem", "workspace"]

#: Fewer accepted samples than this per occupied pixel/voxel, on average, undersample the area/volume: a cell
#: expecting 4 hits is missed with probability e⁻⁴ ≈ 2 %.
MIN_SAMPLES_PER_CELL = 4


class WorkspaceWarning(UserWarning):
    """A workspace its samples cannot support: the orientation constraint accepted none, or too few per
    occupied cell for the resolution. The message gives the counts and the remedies."""


def _unit(v: Sequence[float], what: str) -> tuple[float, float, float]:
    a = np.asarray(v, dtype=float)
    if a.shape != (3,) or not np.all(np.isfinite(a)) or not np.any(a):
        raise ConfigurationError(f"{what} must be a finite, non-zero 3-vector, got {v!r}")
    return tuple(float(x) for x in a / np.linalg.norm(a))  # type: ignore[return-value]


@dataclass(frozen=True)
class OrientationConstraint:
    """Accept a sample when the link's ``tool_axis`` (unit, link frame) makes an angle of at most
    ``tolerance`` (rad) with ``direction`` (unit, root frame): ``(R_root_link @ tool_axis)·direction ≥ cos tol``.
    Default: the link's z axis pointing down (−z) within 10°."""

    direction: tuple[float, float, float] = (0.0, 0.0, -1.0)
    tolerance: float = math.radians(10.0)
    tool_axis: tuple[float, float, float] = (0.0, 0.0, 1.0)

    def __post_init__(self) -> None:
        object.__setattr__(self, "direction", _unit(self.direction, "the orientation direction"))
        object.__setattr__(self, "tool_axis", _unit(self.tool_axis, "the tool axis"))
        if not 0.0 <= self.tolerance <= math.pi:
            raise ConfigurationError(f"orientation tolerance must lie in [0, π] rad, got {self.tolerance!r}")

    def accepts(self, R_root_link: np.ndarray) -> np.ndarray:
        """``(n,)`` bool for orientations ``R_root_link: (n, 3, 3)``."""
        axis_root = R_root_link @ np.asarray(self.tool_axis)
        return axis_root @ np.asarray(self.direction) >= math.cos(self.tolerance)


@dataclass(frozen=True)
class WorkspaceSpec:
    """Everything one chunk needs (picklable, sent to Dask workers): the sampler, the link, the resolution
    R (m), the motion ``plane`` (None: spatial), the optional orientation constraint and metric."""

    sampler: ConfigurationSampler
    link: str
    resolution: float
    plane: Plane | None
    constraint: OrientationConstraint | None = None
    metric: WorkspaceMetric | None = None

    def chunk(self, start: int, stop: int) -> ChunkStats:
        """The stats of samples ``[start, stop)`` of the stream."""
        robot = self.sampler.robot
        task = task_space(robot, self.sampler.configurations(start, stop), self.link, self.constraint is not None)
        q, p = task.q, task.p_root_link
        if self.constraint is not None:
            accepted = self.constraint.accepts(cast(np.ndarray, task.R_root_link))  # asked for above
            q, p = q[accepted], p[accepted]
        values = None if self.metric is None else sample_metric(robot, q, self.link, self.metric, self.plane)
        coordinates = self.plane.coordinates(p) if self.plane is not None else p
        return ChunkStats.of_points(stop - start, p, coordinates, self.resolution, values)


def _chunk(spec: WorkspaceSpec, start: int, stop: int) -> ChunkStats:
    return spec.chunk(start, stop)


@dataclass(frozen=True, eq=False)
class Workspace:
    """The workspace of ``link`` of robot ``robot`` from ``samples`` samples (``accepted`` of them meeting the
    constraint). ``bounds (2, 3)``: min and max position (m, root frame); ``reach_min``/``reach_max``: distance
    (m) from the root origin; ``measure`` ``"area"`` (m², planar, in ``plane``) or ``"volume"`` (m³) = occupied
    ``cells (k, d)`` (integer indices, cell i spans ``[i·R, (i+1)·R)`` in plane coordinates or root xyz)
    × R^d; ``counts (k,)`` hits per cell; ``value_fine`` the measure at R/2; ``boundary_cells`` at R. With a
    metric: ``metric`` its :class:`~kinetree.spaces.MetricSummary` over the accepted samples and
    ``cell_metric_max (k,)`` the largest metric of the samples in each cell (None without a metric)."""

    robot: str
    link: str
    samples: int
    accepted: int
    method: str
    seed: int
    resolution: float
    plane: Plane | None
    bounds: np.ndarray
    reach_min: float
    reach_max: float
    cells: np.ndarray
    counts: np.ndarray
    value_fine: float
    boundary_cells: int
    constraint: OrientationConstraint | None = field(default=None)
    metric: MetricSummary | None = field(default=None)
    cell_metric_max: np.ndarray | None = field(default=None)

    @property
    def dimension(self) -> int:
        """2 for a planar robot (pixels), 3 for a spatial one (voxels)."""
        return 2 if self.plane is not None else 3

    @property
    def measure(self) -> str:
        """``"area"`` (planar) or ``"volume"`` (spatial)."""
        return "area" if self.plane is not None else "volume"

    @property
    def value(self) -> float:
        """The occupied area (m²) or volume (m³) at the resolution R: ``len(cells) · R^d``."""
        return len(self.cells) * self.resolution ** self.dimension

    @property
    def boundary_bias(self) -> float:
        """The order of the overestimate of :attr:`value` once every cell touching the workspace is hit:
        half the boundary cells' measure, ``boundary_cells · R^d / 2`` (m² or m³)."""
        return 0.5 * self.boundary_cells * self.resolution ** self.dimension

    def as_dict(self) -> dict[str, Any]:
        """A JSON-ready summary: link, samples, bounds, reach, area or volume, resolution and the bias figures;
        with a metric, ``"metric": {"name", "samples", "min", "median", "max"}``."""
        finite = self.accepted > 0
        doc: dict[str, Any] = {
            "robot": self.robot, "link": self.link, "samples": self.samples, "accepted": self.accepted,
            "method": self.method, "seed": self.seed, "resolution": self.resolution,
            "bounds": {"min": _floats(self.bounds[0]) if finite else None,
                       "max": _floats(self.bounds[1]) if finite else None},
            "reach": {"min": self.reach_min if finite else None, "max": self.reach_max if finite else None},
            self.measure: self.value,
            f"{self.measure}_fine": self.value_fine,
            "boundary_cells": self.boundary_cells,
            "boundary_bias": self.boundary_bias,
            "cells": len(self.cells),
            "planar": self.plane is not None,
        }
        if self.plane is not None:
            doc["plane"] = {"normal": _floats(self.plane.normal), "offset": self.plane.offset}
        if self.constraint is not None:
            c = self.constraint
            doc["orientation"] = {"direction": list(c.direction), "tool_axis": list(c.tool_axis),
                                  "tolerance_deg": math.degrees(c.tolerance)}
        if self.metric is not None:
            doc["metric"] = self.metric.as_dict()
        return doc


def _floats(a: np.ndarray) -> list[float]:
    return [float(x) for x in a]


def _nice(x: float) -> float:
    """The largest 1, 2 or 5 × 10^k not above ``x``."""
    e = math.floor(math.log10(x))
    for m in (5.0, 2.0, 1.0):
        if m * 10.0 ** e <= x * (1 + 1e-12):
            return float(f"{m * 10.0 ** e:.12g}")
    return 10.0 ** e


def _coarser_resolution(ws: Workspace) -> float | None:
    """The finest 1, 2 or 5 × 10^k m at which even the bounding box of the accepted positions (in the plane's
    coordinates for a planar workspace) spans at most ``accepted / MIN_SAMPLES_PER_CELL`` cells: the mean per
    occupied cell is then at least ``MIN_SAMPLES_PER_CELL``. None when fewer samples than that were accepted."""
    if ws.accepted < MIN_SAMPLES_PER_CELL:
        return None
    extent = ws.bounds[1] - ws.bounds[0]
    if ws.plane is not None:  # an upper bound of the extent along e1 and e2
        extent = np.array([np.abs(ws.plane.e1) @ extent, np.abs(ws.plane.e2) @ extent])
    e = math.floor(math.log10(ws.resolution))
    while True:
        for m in (1.0, 2.0, 5.0):
            r = float(f"{m * 10.0 ** e:.12g}")
            if r > ws.resolution and np.prod(np.floor(extent / r) + 1) * MIN_SAMPLES_PER_CELL <= ws.accepted:
                return r
        e += 1


def sampling_problem(ws: Workspace) -> str | None:
    """Why ``ws``'s samples cannot support its measure, with the remedies, or None: the orientation
    constraint accepted none of them, or fewer than :data:`MIN_SAMPLES_PER_CELL` per occupied cell."""
    what = f"{'dexterous ' if ws.constraint else ''}workspace of {ws.robot}:{ws.link}"
    widen = "widen the tolerance (tolerance=, --within), " if ws.constraint is not None else ""
    c = ws.constraint
    if ws.accepted == 0 and c is not None:  # (without a constraint every sample is accepted)
        return (f"{what}: the orientation constraint accepted none of the {ws.samples} samples (tool axis "
                f"{_vector_text(c.tool_axis)} within {math.degrees(c.tolerance):.3g}° of "
                f"{_vector_text(c.direction)}); "
                f"{widen}take more samples (samples=, --samples) or check the direction and the tool axis "
                "(direction= and tool_axis=, --pointing and --tool-axis)")
    per_cell = ws.accepted / max(len(ws.cells), 1)
    if per_cell >= MIN_SAMPLES_PER_CELL or ws.accepted == 0:
        return None
    kind = "pixel" if ws.dimension == 2 else "voxel"
    coarser = _coarser_resolution(ws)
    accepted = (f"{ws.accepted} of {ws.samples} samples accepted by the orientation constraint"
                if ws.constraint is not None else f"{ws.samples} samples")
    return (f"{what}: {accepted}, {per_cell:.3g} per occupied {kind} at resolution {ws.resolution:g} m (fewer "
            f"than {MIN_SAMPLES_PER_CELL}): {kind}s are missed and the {ws.measure} is underestimated; {widen}take "
            "more samples (samples=, --samples)" + ("" if coarser is None else
                                                      f" or a coarser resolution (resolution=, --resolution: {coarser:g} m "
                                                      "is enough)"))


def _vector_text(v: Sequence[float]) -> str:
    return "(" + ", ".join(f"{x:.3g}" for x in v) + ")"


def default_resolution(robot: Robot, link: str | None = None, samples: int = 100_000,
                       dimension: int | None = None) -> float:
    """A resolution (m) giving about 20 samples per cell over the reach's bounding box, between 8 and 1000
    cells per axis, rounded down to 1, 2 or 5 × 10^k: ``2·reach_bound / clip((samples/20)^(1/d), 8, 1000)``."""
    if dimension is None:
        dimension = 2 if motion_plane(robot, link) is not None else 3
    per_axis = min(max((samples / 20.0) ** (1.0 / dimension), 8.0), 1000.0)
    return _nice(2.0 * max(reach_bound(robot, link), 1e-3) / per_axis)


def workspace(robot: Robot, link: str | None = None, *, samples: int = 100_000, resolution: float | None = None,
              method: str = "uniform", seed: int = 0, orientation: OrientationConstraint | None = None,
              metric: WorkspaceMetric | str | None = None, chunk_size: int | None = None, client: Any = None,
              progress: bool = False) -> Workspace:
    """Sample configurations within the joint limits and measure the workspace of ``link`` from an occupancy grid.

    The result does not depend on ``chunk_size`` nor on the workers: the same arguments give the same bits in
    process and on Dask. A :class:`WorkspaceWarning` says when the samples cannot support the measure
    (:func:`sampling_problem`).

    Args:
        link: the link (default :func:`~kinetree.model.default_end_link`).
        samples: how many configurations. method, seed: the stream (``"uniform"``, ``"sobol"``, ``"halton"``,
            ``"grid"``: ``floor(samples^(1/nq))`` points per coordinate).
        resolution: (m) the cell size; default about 20 samples per cell over the reach's bounding box, rounded
            down to 1, 2 or 5 × 10^k (the result says which).
        orientation: an :class:`OrientationConstraint`: only samples that meet it count (the dexterous
            workspace).
        metric: a :class:`~kinetree.spaces.WorkspaceMetric` or its name (``"manipulability"``, …): also the
            Jacobian metric of each accepted sample (min, median, max; the largest per cell).
        chunk_size: samples per chunk (default 65536 in process, up to 262144 on Dask).
        client: a ``distributed.Client`` to run the chunks on (None: in this process).
        progress: a progress bar on stderr for jobs longer than about a second.

    Returns:
        A :class:`Workspace`: bounds ``(2, 3)``, reach, the area (planar motion, in its plane) or volume, the
        occupied cells.

    Raises:
        ConfigurationError: bad ``samples``, ``resolution``, ``method``, ``metric`` (``"planar"`` for a spatial
            link) or ``chunk_size``. NameNotFoundError: an unknown ``link``.
    """
    link = default_end_link(robot) if link is None else robot.link_names[robot.link_index(link)]
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 1:
        raise ConfigurationError(f"samples must be a positive integer, got {samples!r}")
    grid_points = None
    if method == "grid":
        grid_points = max(math.floor(samples ** (1.0 / max(robot.nq, 1)) + 1e-9), 1)
        samples = grid_points ** robot.nq
    sampler = ConfigurationSampler(robot, method, seed, grid_points)
    plane = motion_plane(robot, link)
    if metric is not None:  # a bad name, or planar for a spatial link, fails before sampling
        metric, _ = check_metric(robot, link, metric, plane)
    dimension = 2 if plane is not None else 3
    if resolution is None:
        resolution = default_resolution(robot, link, samples, dimension)
    if not (isinstance(resolution, (int, float)) and math.isfinite(resolution) and resolution > 0):
        raise ConfigurationError(f"resolution must be a positive number of metres, got {resolution!r}")
    spec = WorkspaceSpec(sampler, link, float(resolution), plane, orientation, metric)
    from kinetree.spaces._progress import ProgressBar

    with ProgressBar(samples, f"workspace of {robot.name}:{link}", enabled=progress) as bar:
        if client is None:
            stats = ChunkStats()
            for start, stop in chunk_ranges(samples, chunk_size or BLOCK):
                stats.add(spec.chunk(start, stop))
                bar.advance(stop - start)
        else:
            from kinetree.spaces._dask import run_on_dask

            stats = run_on_dask(client, _chunk, spec, samples, chunk_size, bar)
    cells = stats.cells.merged()
    fine = stats.fine.merged()
    summary = None
    if metric is not None:
        values = stats.values
        summary = (MetricSummary(metric, values.samples, values.lo, values.median(), values.hi)
                   if values is not None and values.samples else MetricSummary(metric, 0, math.nan, math.nan, math.nan))
    ws = Workspace(robot.name, link, samples, stats.accepted, method, int(seed), float(resolution), plane,
                   np.stack([stats.lo, stats.hi]), stats.reach_min, stats.reach_max,
                   cell_indices(cells.codes, dimension), cells.counts, len(fine.codes) * (resolution / 2) ** dimension,
                   boundary_cells(cells.codes, dimension), orientation, summary,
                   None if metric is None else (cells.maxima if cells.maxima is not None else np.zeros(0)))
    if (problem := sampling_problem(ws)) is not None:
        warnings.warn(problem, WorkspaceWarning, stacklevel=2)
    return ws
