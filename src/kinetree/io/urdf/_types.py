"""The typed, immutable result of reading a URDF file: one dataclass per element of the URDF XML spec.

Conventions shared by every class here:

* numbers are Python floats, vectors are tuples of floats, collections are tuples (never lists);
* ``line`` is the 1-based source line of the element (for a start tag written over several lines, the
  line of its closing ``>``, as libxml2 records it); ``0`` means the element was absent from the file
  and the value is the spec default. ``line`` is excluded from ``==`` so that a default built in code
  compares equal to the same default read from a file;
* values are stored as written: axes are not normalised, limits not clamped (the kinematic model does that).

Spec: http://wiki.ros.org/urdf/XML (``robot``, ``link``, ``joint``, ``material`` pages).
"""

from __future__ import annotations

from dataclasses import MISSING, dataclass, field, fields
from typing import TYPE_CHECKING, Any, Literal, TypeVar

from kinetree._errors import Diagnostic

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
]

Vec3 = tuple[float, float, float]
UrdfJointType = Literal["fixed", "revolute", "continuous", "prismatic", "planar", "floating"]
JOINT_TYPES: tuple[str, ...] = ("fixed", "revolute", "continuous", "prismatic", "planar", "floating")


def _line() -> int:
    return field(default=0, compare=False)


_T = TypeVar("_T")


if TYPE_CHECKING:  # a type checker sees the frozen dataclass each value type is
    from typing_extensions import dataclass_transform
else:
    def dataclass_transform(**_: Any) -> Any:
        return lambda f: f


@dataclass_transform(frozen_default=True)
def _value_type(cls: type[_T]) -> type[_T]:
    """``@dataclass(frozen=True)``, with an ``__init__`` that fills the instance dict directly.

    A frozen dataclass' own ``__init__`` calls ``object.__setattr__`` once per field, most of the cost of
    building one, and reading a URDF builds thousands. This one has the same parameters and defaults and
    makes the same instance; the class stays frozen (assignment raises ``FrozenInstanceError``).
    """
    cls = dataclass(frozen=True)(cls)
    own = fields(cls)  # type: ignore[arg-type]  # a dataclass since the line above
    if hasattr(cls, "__post_init__") or any(f.default_factory is not MISSING or f.kw_only for f in own):
        raise TypeError(f"{cls.__name__}: _value_type makes no __post_init__ call, default_factory or kw_only")
    params = ", ".join(f.name if f.default is MISSING else f"{f.name}=_default_{f.name}" for f in own)
    stores = "".join(f"\n    d[{f.name!r}] = {f.name}" for f in own)
    namespace = {f"_default_{f.name}": f.default for f in own if f.default is not MISSING}
    exec(f"def __init__(self, {params}):\n    d = self.__dict__{stores}", namespace)
    init = namespace["__init__"]
    init.__qualname__ = f"{cls.__qualname__}.__init__"
    init.__annotations__ = cls.__init__.__annotations__
    cls.__init__ = init  # type: ignore[method-assign]
    return cls


@_value_type
class Origin:
    """``<origin xyz rpy>``: the pose of a child frame in its parent, ``T_parent_child``.

    Rotation then translation: ``p_parent = R @ p_child + xyz`` with ``R = Rz(yaw) @ Ry(pitch) @ Rx(roll)``
    and ``rpy = (roll, pitch, yaw)``. A URDF 1.1 ``quat_xyzw`` is converted to ``rpy`` on reading.
    """

    xyz: Vec3 = (0.0, 0.0, 0.0)
    rpy: Vec3 = (0.0, 0.0, 0.0)
    line: int = _line()


IDENTITY = Origin()


@_value_type
class Extra:
    """An element the URDF spec does not define (``<transmission>``, ``<gazebo>``, …), kept verbatim.

    ``tag`` is the qualified name as written (``"gazebo"``, ``"xacro:property"``); ``xml`` is the element
    serialised by lxml (its text, children and attributes; not its tail).
    """

    tag: str
    xml: str
    line: int = _line()


@_value_type
class Inertia:
    """``<inertia>``: the rotational inertia about the centre of mass, in the inertial frame (kg m²)."""

    ixx: float
    ixy: float
    ixz: float
    iyy: float
    iyz: float
    izz: float
    line: int = _line()


@_value_type
class Inertial:
    """``<inertial>``: ``origin`` is the centre-of-mass frame in the link frame; ``mass`` in kg."""

    origin: Origin
    mass: float
    inertia: Inertia
    line: int = _line()


@_value_type
class Box:
    """``<box size>``: side lengths (x, y, z) in metres, centred on the origin."""

    size: Vec3
    line: int = _line()


@_value_type
class Cylinder:
    """``<cylinder radius length>``, centred on the origin, its axis along z."""

    radius: float
    length: float
    line: int = _line()


@_value_type
class Capsule:
    """``<capsule radius length>`` (URDF 1.1 / ROS 2): a cylinder of ``length`` along z with hemispherical caps."""

    radius: float
    length: float
    line: int = _line()


@_value_type
class Sphere:
    """``<sphere radius>``, centred on the origin."""

    radius: float
    line: int = _line()


@_value_type
class Mesh:
    """``<mesh filename scale>``: ``filename`` as written (see ``resolve_mesh_path``); ``scale`` may be negative."""

    filename: str
    scale: Vec3 = (1.0, 1.0, 1.0)
    line: int = _line()


Geometry = Box | Cylinder | Capsule | Sphere | Mesh


@_value_type
class Material:
    """``<material name>`` with optional ``<color rgba>`` (each in [0, 1]) and ``<texture filename>``.

    A visual's material that only names a material defined elsewhere carries that material's color and
    texture, with ``reference=True`` (so that it is written back as the bare reference it was).
    """

    name: str
    color: tuple[float, float, float, float] | None = None
    texture: str | None = None
    line: int = _line()
    reference: bool = False


@_value_type
class Visual:
    """``<visual name>``: ``geometry`` placed at ``origin`` in the link frame."""

    name: str | None
    origin: Origin
    geometry: Geometry
    material: Material | None = None
    line: int = _line()


@_value_type
class Collision:
    """``<collision name>``: ``geometry`` placed at ``origin`` in the link frame."""

    name: str | None
    origin: Origin
    geometry: Geometry
    line: int = _line()


@_value_type
class UrdfLink:
    """``<link name>``. ``extras`` holds every unknown element found anywhere inside the link, in order."""

    name: str
    inertial: Inertial | None = None
    visuals: tuple[Visual, ...] = ()
    collisions: tuple[Collision, ...] = ()
    extras: tuple[Extra, ...] = ()
    line: int = _line()


@_value_type
class Calibration:
    """``<calibration rising falling reference_position>``: joint positions of the reference edges (None: absent)."""

    rising: float | None = None
    falling: float | None = None
    reference_position: float | None = None
    line: int = _line()


@_value_type
class Dynamics:
    """``<dynamics damping friction>``: viscous damping (N s/m or N m s/rad) and static friction (N or N m)."""

    damping: float = 0.0
    friction: float = 0.0
    line: int = _line()


@_value_type
class UrdfLimit:
    """``<limit lower upper effort velocity>``: position bounds (rad or m, default 0), max |effort|, max |velocity|."""

    lower: float = 0.0
    upper: float = 0.0
    effort: float = 0.0
    velocity: float = 0.0
    line: int = _line()


@_value_type
class UrdfMimic:
    """``<mimic joint multiplier offset>``: ``q_this = multiplier * q_joint + offset``."""

    joint: str
    multiplier: float = 1.0
    offset: float = 0.0
    line: int = _line()


@_value_type
class SafetyController:
    """``<safety_controller soft_lower_limit soft_upper_limit k_position k_velocity>`` (absent values: 0)."""

    soft_lower_limit: float = 0.0
    soft_upper_limit: float = 0.0
    k_position: float = 0.0
    k_velocity: float = 0.0
    line: int = _line()


@_value_type
class UrdfJoint:
    """``<joint name type>`` joining ``parent`` to ``child`` (link names); ``origin`` is ``T_parent_child`` at q = 0.

    ``axis`` is ``<axis xyz>`` as written (default (1, 0, 0)), expressed in the joint (child) frame; it is
    the rotation axis, the sliding direction, or the plane normal of a planar joint.
    """

    name: str
    type: UrdfJointType
    parent: str
    child: str
    origin: Origin = IDENTITY
    axis: Vec3 = (1.0, 0.0, 0.0)
    calibration: Calibration | None = None
    dynamics: Dynamics | None = None
    limit: UrdfLimit | None = None
    mimic: UrdfMimic | None = None
    safety_controller: SafetyController | None = None
    extras: tuple[Extra, ...] = ()
    line: int = _line()


@_value_type
class UrdfRobot:
    """``<robot name version>``: every link, joint, robot-level material and unknown element, in file order.

    ``file`` is the path as given (or the ``filename`` of a string); ``diagnostics`` holds the warnings
    found while reading (lenient repairs); a robot is only returned when there are no errors.
    """

    name: str
    links: tuple[UrdfLink, ...]
    joints: tuple[UrdfJoint, ...]
    materials: tuple[Material, ...] = ()
    extras: tuple[Extra, ...] = ()
    version: str = "1.0"
    file: str = "<string>"
    diagnostics: tuple[Diagnostic, ...] = ()
