"""Configuration, task and work space: sampling within joint limits, workspace measures, Dask scale-out.

``ConfigurationSampler`` streams configurations (uniform, grid, Sobol, Halton; a sample stream that does not
depend on the chunking); ``sample_task_space`` maps them to a link's pose; ``workspace`` measures bounds,
reach and the reachable area (planar robots, ``motion_plane``) or volume (spatial) from an occupancy grid;
``dask_client`` runs the same computation on a Dask cluster with bit-identical results.
Conventions: docs/conventions.md; lengths in metres, angles in radians, poses in the root link's frame.
"""

from kinetree.spaces._dask import DASK_THRESHOLD, DaskError, dask_client
from kinetree.spaces._occupancy import boundary_cells, cell_codes, cell_indices
from kinetree.spaces._progress import ProgressBar, progress_enabled
from kinetree.spaces._sampling import BLOCK, METHODS, ConfigurationSampler, sampling_ranges, unit_to_configuration
from kinetree.spaces._task import (
    Plane,
    TaskSamples,
    default_link,
    motion_plane,
    reach_bound,
    sample_task_space,
    task_space,
)
from kinetree.spaces._workspace import OrientationConstraint, Workspace, default_resolution, workspace

__all__ = [
    "BLOCK",
    "DASK_THRESHOLD",
    "METHODS",
    "ConfigurationSampler",
    "DaskError",
    "OrientationConstraint",
    "Plane",
    "ProgressBar",
    "TaskSamples",
    "Workspace",
    "boundary_cells",
    "cell_codes",
    "cell_indices",
    "dask_client",
    "default_link",
    "default_resolution",
    "motion_plane",
    "progress_enabled",
    "reach_bound",
    "sample_task_space",
    "sampling_ranges",
    "task_space",
    "unit_to_configuration",
    "workspace",
]
