"""Pictures (matplotlib, the ``plot`` extra): robots at a configuration, animations, workspaces, C-spaces.

Every ``draw_*``/``plot_*`` function returns a :class:`matplotlib.figure.Figure` built without pyplot (Agg
canvas; save it with ``fig.savefig(path)``). ``render(robot, path, q)`` writes a picture file of the robot's
visual or collision geometry (its meshes in their colours, as the browser viewer shows them; ``kinetree
render``). Axes are labelled with units (metres, radians); titles name the robot. matplotlib is imported
when a picture is made, not when this package is.
"""

from kinetree.viz._cspace import QUANTITIES, ConfigurationGrid, configuration_grid, plot_cspace
from kinetree.viz._render import render
from kinetree.viz._robot import animate_robot, draw_planar_robot, draw_robot, draw_spatial_robot
from kinetree.viz._workspace import plot_workspace

__all__ = [
    "QUANTITIES",
    "ConfigurationGrid",
    "animate_robot",
    "configuration_grid",
    "draw_planar_robot",
    "draw_robot",
    "draw_spatial_robot",
    "plot_cspace",
    "plot_workspace",
    "render",
]
