"""The immutable kinematic tree: links and joints in topological order, configuration layout, limits."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, Literal, Mapping, Sequence, cast

import numpy as np
from numpy.typing import ArrayLike

from kinetree._errors import ConfigurationError, ModelError, NameNotFoundError
from kinetree._lazy import deprecated
from kinetree.engine import (
    KinematicArrays,
    forward_kinematics,
    jacobian,
    jacobian_derivative,
    jacobian_metrics,
    singular,
)
from kinetree.engine._validate import check_configuration
from kinetree.joints import Joint, JointType
from kinetree.model._building import _BUILDING, CONSTRUCTORS, building
from kinetree.model._coordinates import JointCoordinates
from kinetree.model._reach import reach_problems, resolve_mimics, spans
from kinetree.model._structure import mimic_type_problems, structure_problems
from kinetree.model._topology import tree_topology
from kinetree.spatial import inverse_transform

__all__ = ["Robot", "assemble"]

def assemble(name: str, link_names: Sequence[str], joints: Sequence[Joint], *, source: Any = None) -> Robot:
    """The robot of ``joints`` joining ``link_names`` into one tree, topologically ordered (ModelError if not)."""
    topology, problems = tree_topology(list(link_names), [(j.name, j.parent, j.child) for j in joints])
    if topology is None:
        raise ModelError("; ".join(p.message for p in problems))
    with building():
        return Robot(name, topology.link_order, tuple(joints[i] for i in topology.joint_order), source)


def _batch_shape(batch_shape: Any) -> tuple[int, ...]:
    """``batch_shape`` as a tuple of non-negative ints (one int is a shape of one dimension), or the error."""
    dims = (batch_shape,) if isinstance(batch_shape, (int, np.integer)) else batch_shape
    try:
        dims = tuple(dims)
    except TypeError:
        dims = None
    if dims is None or not all(isinstance(d, (int, np.integer)) and not isinstance(d, (bool, np.bool_)) and d >= 0
                               for d in dims):
        raise ConfigurationError(f"batch_shape must be non-negative ints, e.g. (1000,) or (10, 20), got {batch_shape!r}")
    return tuple(int(d) for d in dims)


@dataclass(frozen=True, eq=False)
class Robot:
    """A robot as a tree of links joined by joints, in topological order.

    ``joints[i]`` moves ``link_names[i + 1]`` relative to its parent; ``link_names[0]`` is the root
    and the base frame of every pose. ``joint_names`` are the joints that own coordinates, in q order.
    Build with :func:`kinetree.load` (a file or bundled name), a named constructor for text and data
    (:meth:`from_urdf`, :meth:`from_expression`, :meth:`from_dh`, :meth:`from_planar`) or
    :class:`kinetree.io.RobotBuilder` in a script; ``Robot(name, link_names, joints)`` and
    :meth:`from_joints` are deprecated. ``source`` keeps the description the robot was read from (e.g. the parsed
    URDF), when there is
    one; ``source_expression`` the lecture product (:class:`kinetree.io.SourceExpression`) of a robot read from
    one, with its named constants. A plain value: derived data (names, limits, :attr:`arrays`) is computed once
    on first use; compiled state lives in the engine the caller holds (:func:`kinetree.compile`).
    """

    name: str
    link_names: tuple[str, ...]
    joints: tuple[Joint, ...]
    source: Any = field(default=None, repr=False)
    source_expression: Any = field(default=None, repr=False)

    @classmethod
    def from_joints(cls, name: str, link_names: Sequence[str], joints: Sequence[Joint], *,
                    source: Any = None) -> Robot:
        """Deprecated (a ``DeprecationWarning``): :class:`kinetree.io.RobotBuilder` in a script, or
        :meth:`from_urdf` for URDF text. Checks that ``joints`` join ``link_names`` into one tree and orders
        both topologically."""
        deprecated("Robot.from_joints", CONSTRUCTORS)
        return assemble(name, link_names, joints, source=source)

    def __post_init__(self) -> None:
        if not _BUILDING.get():
            deprecated("Robot(name, link_names, joints)", CONSTRUCTORS)
        # Links in topological order with joints[i] moving link_names[i + 1] from a parent before it,
        # and unique names, is exactly a tree rooted at link_names[0]: no search needed.
        index = {name: i for i, name in enumerate(self.link_names)}
        ordered = (len(self.joints) == len(self.link_names) - 1 and len(index) == len(self.link_names)
                   and all(j.child == link and index.get(j.parent, i + 1) <= i
                           for i, (j, link) in enumerate(zip(self.joints, self.link_names[1:]))))
        if not ordered:  # (the tree's own problems, else the order: not what it would reach once ordered)
            problems = structure_problems(self.link_names, self.joints, reach=False)
            raise ModelError("; ".join(p.message for p in problems) if problems else
                             "Robot(...) expects link_names in topological order with joints[i] moving "
                             "link_names[i + 1]")
        if len({j.name for j in self.joints}) != len(self.joints):
            raise ModelError("; ".join(p.message for p in structure_problems(self.link_names, self.joints)))
        problems = mimic_type_problems(self.joints) or reach_problems(spans(self.joints), self.link_names[0])
        if problems:
            raise ModelError("; ".join(p.message for p in problems))

    @classmethod
    def from_urdf(cls, source: Any, *, strict: bool = True) -> Robot:
        """From URDF text (a str starting with ``<``) or a parsed :class:`kinetree.io.urdf.UrdfRobot`;
        ``strict=False`` repairs as docs/conventions.md says. A file is :func:`kinetree.load`'s (a path here
        still works, with a ``DeprecationWarning``)."""
        from kinetree.io import parse_urdf_string, read_urdf
        from kinetree.io._robot_from_urdf import robot_from_urdf

        if isinstance(source, str) and source.lstrip().startswith("<"):
            source = parse_urdf_string(source, strict=strict)
        elif not hasattr(source, "joints"):
            deprecated("Robot.from_urdf(path)", "kinetree.load(path)")
            source = read_urdf(source, strict=strict)
        return robot_from_urdf(source)

    @classmethod
    def from_expression(cls, expression: str, params: Mapping[str, float] | None = None,
                        **kwargs: Any) -> Robot:
        """From the lecture's product of elementary transforms, e.g. ``"Rz(θ1) Tz(−L) Rx(θ2)"``
        (keywords ``name``, ``limits`` per joint, ``link_names``; docs/conventions.md, "Expressions")."""
        from kinetree.io._expression import robot_from_expression

        return robot_from_expression(expression, params, **kwargs)

    @classmethod
    def from_dh(cls, rows: Any, *, convention: str | None = None, **kwargs: Any) -> Robot:
        """From a DH table: rows (:class:`kinetree.io.DHRow`) with ``convention`` "standard" or "modified".
        A DH TOML file (which names its convention) is :func:`kinetree.load`'s (a path here still works,
        with a ``DeprecationWarning``)."""
        from kinetree.io._dh import load_dh, robot_from_dh

        if isinstance(rows, (str, os.PathLike)):
            deprecated("Robot.from_dh(path)", "kinetree.load(path)")
            if convention is not None or kwargs:
                raise ConfigurationError("a DH TOML file names its own convention, base and tool; "
                                         "give only the path")
            return load_dh(rows)
        if convention is None:
            raise ConfigurationError('from_dh(rows) needs convention="standard" or convention="modified"')
        return robot_from_dh(rows, convention=cast(Literal["standard", "modified"], convention), **kwargs)

    @classmethod
    def from_planar(cls, structure: Any, lengths: Sequence[float] | None = None, **kwargs: Any) -> Robot:
        """A planar chain in the course convention as a spatial robot in the plane z = 0: a structure
        (``"RPR"``) with one length or angle per joint (``base``, ``gripper``, ``name``, ``limits`` as
        :meth:`kinetree.planar.PlanarChain.from_structure`), or a :class:`~kinetree.planar.PlanarChain`
        itself (joints ``q1 … qn``, links ``link1 … linkn`` then ``flange``, root ``base``)."""
        from kinetree.planar import PlanarChain
        from kinetree.planar._chain import spatial_robot

        if isinstance(structure, PlanarChain):
            if lengths is not None or kwargs:
                raise ConfigurationError("Robot.from_planar(chain) takes the chain alone: its lengths, base and "
                                         "gripper are the chain's")
            return spatial_robot(structure)
        if lengths is None:
            raise ConfigurationError('Robot.from_planar needs a structure and its lengths, e.g. ("RPR", [1.0, 0.5, '
                                     '0.3]), or a PlanarChain')
        return spatial_robot(PlanarChain.from_structure(structure, lengths, **kwargs))

    # ----- names and look-ups -------------------------------------------------------------------
    @property
    def root_link(self) -> str:
        """The base link: every pose is expressed in its frame."""
        return self.link_names[0]

    @cached_property
    def joint_names(self) -> tuple[str, ...]:
        """Joints that own coordinates (not fixed, not mimic), in q order."""
        return tuple(j.name for j in self.joints if j.nq > 0)

    @cached_property
    def all_joint_names(self) -> tuple[str, ...]:
        """Every joint, fixed and mimic joints included, in topological order."""
        return tuple(j.name for j in self.joints)

    @cached_property
    def parent_indices(self) -> tuple[int, ...]:
        """For each joint i, the index in ``link_names`` of its parent link (always ≤ i)."""
        return tuple(self._link_index[j.parent] for j in self.joints)

    @cached_property
    def _link_index(self) -> dict[str, int]:
        return {name: i for i, name in enumerate(self.link_names)}

    @cached_property
    def _joint_by_name(self) -> dict[str, Joint]:
        return {j.name: j for j in self.joints}

    @cached_property
    def _joint_position(self) -> dict[str, int]:
        return {j.name: i for i, j in enumerate(self.joints)}

    @cached_property
    def _q_position(self) -> dict[str, int]:
        return {name: i for i, name in enumerate(self.joint_names)}

    @cached_property
    def _children(self) -> dict[str, tuple[Joint, ...]]:
        out: dict[str, list[Joint]] = {link: [] for link in self.link_names}
        for j in self.joints:
            out[j.parent].append(j)
        return {link: tuple(js) for link, js in out.items()}

    def link_index(self, name: str) -> int:
        """Index of link ``name`` in ``link_names``; the error lists the links that exist."""
        try:
            return self._link_index[name]
        except KeyError:
            raise NameNotFoundError("link", name, self.link_names) from None

    def joint(self, name: str) -> Joint:
        """The joint called ``name`` (any joint, fixed and mimic included)."""
        try:
            return self._joint_by_name[name]
        except KeyError:
            raise NameNotFoundError("joint", name, self.all_joint_names) from None

    def joint_index(self, name: str) -> int:
        """Index of an actuated joint in ``joint_names``; the error lists the actuated joints."""
        try:
            return self._q_position[name]
        except KeyError:
            raise NameNotFoundError("actuated joint", name, self.joint_names) from None

    def q_slice(self, name: str) -> slice:
        """The coordinates of actuated joint ``name`` in q."""
        if name not in self._q_position:
            raise NameNotFoundError("actuated joint", name, self.joint_names)
        c = self.coordinates[self._joint_position[name]]
        return slice(c.start, c.start + c.nq)

    def path_to(self, link: str) -> tuple[int, ...]:
        """Indices into ``joints`` of the joints from the root down to ``link``, root first."""
        i = self.link_index(link)
        path = []
        while i > 0:
            path.append(i - 1)
            i = self.parent_indices[i - 1]
        return tuple(reversed(path))

    def parent_joint(self, link: str) -> Joint | None:
        """The joint whose child is ``link``; None for the root."""
        i = self.link_index(link)
        return self.joints[i - 1] if i > 0 else None

    def children(self, link: str) -> tuple[Joint, ...]:
        """Joints whose parent is ``link``, in order."""
        self.link_index(link)
        return self._children[link]

    # ----- configuration layout -----------------------------------------------------------------
    @cached_property
    def coordinates(self) -> tuple[JointCoordinates, ...]:
        """For every joint in ``joints``, where it reads its value in q (mimic chains resolved)."""
        start: dict[str, int] = {}
        nq = 0
        for j in self.joints:
            if j.nq:
                start[j.name] = nq
                nq += j.nq
        composed = resolve_mimics({j.name: (j.mimic.joint, j.mimic.multiplier, j.mimic.offset)
                                   for j in self.joints if j.mimic is not None})
        out = []
        for j in self.joints:
            multiplier, offset, leader = composed.get(j.name, (1.0, 0.0, j.name))
            out.append(JointCoordinates(j.name, start.get(leader, 0), self._joint_by_name[leader].type.nq,
                                        multiplier, offset, leader))
        return tuple(out)

    @cached_property
    def nq(self) -> int:
        """Length of a configuration vector q."""
        return sum(j.nq for j in self.joints)

    @cached_property
    def dof(self) -> int:
        """Degrees of freedom of the tree: Σ f_i over actuated joints (mimic joints are coupled)."""
        return sum(j.type.dof for j in self.joints if j.nq > 0)

    def _bounds(self) -> tuple[np.ndarray, np.ndarray]:
        lower, upper = np.full(self.nq, -np.inf), np.full(self.nq, np.inf)
        for j, c in zip(self.joints, self.coordinates):
            if j.nq and j.limits is not None and j.type in (JointType.REVOLUTE, JointType.PRISMATIC):
                lower[c.start], upper[c.start] = j.limits.lower, j.limits.upper
            elif j.type is JointType.FLOATING and j.nq:
                lower[c.start + 3:c.start + 7], upper[c.start + 3:c.start + 7] = -1.0, 1.0
        lower.setflags(write=False)
        upper.setflags(write=False)
        return lower, upper

    @cached_property
    def lower_limits(self) -> np.ndarray:
        """Lower position limit per coordinate, ``(nq,)``; −inf where the joint has none."""
        return self._bounds()[0]

    @cached_property
    def upper_limits(self) -> np.ndarray:
        """Upper position limit per coordinate, ``(nq,)``; +inf where the joint has none."""
        return self._bounds()[1]

    def neutral_configuration(self) -> np.ndarray:
        """``(nq,)``: zero for every coordinate (moved into the limits if zero lies outside them);
        a floating joint's quaternion is the identity (0, 0, 0, 1)."""
        q = np.clip(np.zeros(self.nq), self.lower_limits, self.upper_limits)
        for j, c in zip(self.joints, self.coordinates):
            if j.type is JointType.FLOATING and j.nq:
                q[c.start + 3:c.start + 7] = (0.0, 0.0, 0.0, 1.0)
        return q

    def sampling_ranges(self) -> tuple[np.ndarray, np.ndarray]:
        """``(lo, hi)``, each ``(nq,)``: where each coordinate is sampled. The limits where finite; a
        one-sided limit spans one turn (2π) from its finite side; no limits: [−π, π]; planar and floating
        translations [−1, 1] m; floating quaternion components [−1, 1] (normalised after sampling)."""
        lower, upper = self.lower_limits, self.upper_limits
        lo_ok, hi_ok = np.isfinite(lower), np.isfinite(upper)
        lo = np.where(lo_ok, lower, np.where(hi_ok, upper - 2 * math.pi, -math.pi))
        hi = np.where(hi_ok, upper, np.where(lo_ok, lower + 2 * math.pi, math.pi))
        for j, c in zip(self.joints, self.coordinates):
            if j.nq and j.type in (JointType.PLANAR, JointType.FLOATING):
                n_trans = 2 if j.type is JointType.PLANAR else 3
                lo[c.start:c.start + n_trans], hi[c.start:c.start + n_trans] = -1.0, 1.0
        return lo, hi

    def random_configuration(self, rng: np.random.Generator | int, batch_shape: int | tuple[int, ...] = ()
                             ) -> np.ndarray:
        """``(*batch_shape, nq)`` uniform within limits; a one-sided limit spans one turn (2π) from its
        finite side; unlimited coordinates: angles in [−π, π),
        translations of planar/floating joints in [−1, 1) m, floating rotations uniform on SO(3).
        ``rng``: a numpy Generator or an int seed; ``batch_shape``: non-negative ints (or one int)."""
        if isinstance(rng, (int, np.integer)) and not isinstance(rng, (bool, np.bool_)) and rng >= 0:
            rng = np.random.default_rng(int(rng))
        if not isinstance(rng, np.random.Generator):
            raise ConfigurationError(f"rng must be a numpy.random.Generator (np.random.default_rng(seed)) or a "
                                     f"non-negative int seed, got {rng!r}")
        shape = _batch_shape(batch_shape) + (self.nq,)
        lo, hi = self.sampling_ranges()
        u = rng.random(size=shape)
        q = lo * (1.0 - u) + hi * u  # hi − lo could overflow for huge finite limits
        for j, c in zip(self.joints, self.coordinates):
            if j.type is JointType.FLOATING and j.nq:
                quat = rng.standard_normal(shape[:-1] + (4,))
                q[..., c.start + 3:c.start + 7] = quat / np.linalg.norm(quat, axis=-1, keepdims=True)
        return q

    def configuration(self, values: Mapping[str, float | Sequence[float]]) -> np.ndarray:
        """``(nq,)`` from ``{joint name: value}``; joints not named take their neutral value."""
        q = self.neutral_configuration()
        if not isinstance(values, Mapping):
            raise ConfigurationError(f"values must be a mapping {{joint name: value}}, got {type(values).__name__}")
        for name, value in values.items():
            s = self.q_slice(name)
            try:
                v = np.atleast_1d(np.asarray(value, dtype=float))
            except (TypeError, ValueError):
                raise ConfigurationError(f"joint {name!r}: {value!r} is not a number") from None
            if not np.all(np.isfinite(v)):
                raise ConfigurationError(f"joint {name!r}: {value!r} is not finite")
            if v.shape != (s.stop - s.start,):
                raise ConfigurationError(f"joint {name!r} takes {s.stop - s.start} value(s), got {value!r}")
            q[s] = v
        return q

    def check_configuration(self, q: ArrayLike) -> np.ndarray:
        """``q`` as a float array of shape ``(*batch, nq)``; raises naming the expected layout."""
        return check_configuration(self.arrays, q)

    @cached_property
    def arrays(self) -> KinematicArrays:
        """The array form every kinematics kernel reads (built once, read-only)."""
        return KinematicArrays.build(self.name, self.link_names, self.joints, self.parent_indices, self.coordinates)

    # ----- kinematics (kinetree.engine, on the array form) --------------------------------------
    #: ``robot.fk(q, link=None, *, out=None, method="auto")``: see :func:`kinetree.engine.forward_kinematics`
    #: (the method itself: no extra call between the robot and the engine)
    fk = forward_kinematics
    #: ``robot.jacobian(q, link, *, frame="local_world_aligned", point=None, out=None)``: see
    #: :func:`kinetree.engine.jacobian` (frames: docs/conventions.md, "Jacobians")
    jacobian = jacobian
    #: ``robot.jacobian_derivative(q, v, link, *, frame=…, point=None)``: J̇ along a motion with velocity v
    jacobian_derivative = jacobian_derivative
    #: ``robot.jacobian_metrics(q, link, *, point=None)``: manipulability, condition number, σ_min
    jacobian_metrics = jacobian_metrics
    #: ``robot.singular(q, link, tol=1e-6)``: σ_min ≤ tol · σ_max (see :func:`kinetree.engine.singular`)
    singular = singular

    def relative_pose(self, q: ArrayLike, frame: str, of: str) -> np.ndarray:
        """``T_frame_of``, the pose of link ``of`` in the frame of link ``frame``, ``(*batch, 4, 4)``."""
        return inverse_transform(self.fk(q, frame)) @ self.fk(q, of)

    def __repr__(self) -> str:
        return (f"Robot({self.name!r}, links={len(self.link_names)}, joints={len(self.joints)}, "
                f"nq={self.nq})")
