"""Configuration, task and work space: sampling within joint limits, workspace measures, Dask scale-out.

``ConfigurationSampler`` streams configurations (uniform, grid, Sobol, Halton; a sample stream that does not
depend on the chunking); ``sample_task_space`` maps them to a link's pose; ``workspace`` measures bounds,
reach and the reachable area (planar robots, ``motion_plane``) or volume (spatial) from an occupancy grid;
``workspace(..., metric="manipulability")`` (a :class:`WorkspaceMetric`) also gives the Jacobian metric of
every sample (largest per cell, min/median/max overall; per sample from ``task_space(..., metric=)``);
a :class:`WorkspaceWarning` says when too few samples were accepted for the resolution;
``dask_client`` runs the same computation on a Dask cluster with bit-identical results.
Conventions: docs/conventions.md; lengths in metres, angles in radians, poses in the root link's frame.
"""

from kinetree._lazy import lazy_exports
from kinetree.spaces._dask import DaskError, dask_client
from kinetree.spaces._metric import MetricSummary, WorkspaceMetric, sample_metric
from kinetree.spaces._plane import Plane, motion_plane
from kinetree.spaces._sampling import METHODS, ConfigurationSampler
from kinetree.spaces._task import TaskSamples, sample_task_space, task_space
from kinetree.spaces._workspace import OrientationConstraint, Workspace, WorkspaceWarning, workspace

__all__ = [
    "METHODS",
    "ConfigurationSampler",
    "DaskError",
    "MetricSummary",
    "OrientationConstraint",
    "Plane",
    "TaskSamples",
    "Workspace",
    "WorkspaceMetric",
    "WorkspaceWarning",
    "dask_client",
    "motion_plane",
    "sample_metric",
    "sample_task_space",
    "task_space",
    "workspace",
]

#: names that moved: each still answers, with a DeprecationWarning naming its one home
__getattr__, _ = lazy_exports(__name__, {}, {"default_link": ("kinetree.model", "kinetree.model.default_end_link")})
