"""Reading URDF robot descriptions into plain, immutable, line-numbered data (``kinetree.io.urdf``).

``read_urdf(path)`` / ``parse_urdf_string(text)`` return a ``UrdfRobot`` or raise ``URDFError`` with every
diagnostic found; ``check_urdf`` returns the diagnostics without raising, each mesh file that cannot be found
among them; ``resolve_mesh_path`` finds mesh files (reading a URDF never touches them). The XML is parsed safely:
no entity expansion, no network.
"""

from kinetree._lazy import lazy_exports

from ._read import check_urdf, check_urdf_string, parse_urdf_string, read_urdf
from ._resolve import resolve_mesh_path
from ._types import (
    JOINT_TYPES,
    Box,
    Calibration,
    Capsule,
    Collision,
    Cylinder,
    Dynamics,
    Extra,
    Geometry,
    Inertia,
    Inertial,
    Material,
    Mesh,
    Origin,
    SafetyController,
    Sphere,
    UrdfJoint,
    UrdfJointType,
    UrdfLimit,
    UrdfLink,
    UrdfMimic,
    UrdfRobot,
    Visual,
)

# the writer loads on first use (reading, e.g. the CLI's fk, never needs it)
__getattr__, __dir__ = lazy_exports(__name__, {"urdf_to_string": "kinetree.io.urdf._write",
                                               "write_urdf": "kinetree.io.urdf._write"})

__all__ = [
    "JOINT_TYPES",
    "Box",
    "Calibration",
    "Capsule",
    "Collision",
    "Cylinder",
    "Dynamics",
    "Extra",
    "Geometry",
    "Inertia",
    "Inertial",
    "Material",
    "Mesh",
    "Origin",
    "SafetyController",
    "Sphere",
    "UrdfJoint",
    "UrdfJointType",
    "UrdfLimit",
    "UrdfLink",
    "UrdfMimic",
    "UrdfRobot",
    "Visual",
    "check_urdf",
    "check_urdf_string",
    "parse_urdf_string",
    "read_urdf",
    "resolve_mesh_path",
    "urdf_to_string",
    "write_urdf",
]
