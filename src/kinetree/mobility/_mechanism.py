"""A mechanism: links joined by joints (kinematic pairs), one rigid ground; read from Python, a dict or TOML.

The TOML format (``examples/mechanisms/*.toml``)::

    space = "planar"            # "planar" (m = 3) or "spatial" (m = 6)
    ground = "ground"           # or a list of links, joined to one another by fixed joints
    [[joint]]
    type = "R"                  # R, P, H, C, U, S or fixed (case-insensitive)
    between = ["ground", "crank"]   # the joint moves "crank" relative to "ground"
    at = [0.0, 0.0]             # optional geometry: [x, y] (planar) or [x, y, z] (spatial), metres
    axis = [0.0, 0.0, 1.0]      # optional: R/H/C axis, P direction, U's two axes [[…], […]]
    name = "A"                  # optional; default "J<k>" for the k-th joint (from 1)
    pitch = 0.01                # H only, metres per radian

Links are the distinct names in ``between``, in order of first appearance. Geometry is optional: Grübler's
count needs none; the true mobility needs ``at`` on every non-fixed joint, an axis where one is needed.
"""

from __future__ import annotations

import os
import sys
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import Any, Mapping, Sequence

from kinetree._errors import MissingDependencyError, did_you_mean
from kinetree.joints import PairType, Space

from ._errors import MechanismError
from ._graph import reachable
from ._values import check_between, check_geometry, check_name, check_type, missing_geometry

__all__ = ["Mechanism", "MechanismJoint"]

_TOP_KEYS = ("space", "ground", "joint")
_JOINT_KEYS = ("type", "between", "at", "axis", "name", "pitch")


@dataclass(frozen=True)
class MechanismJoint:
    """A kinematic pair joining ``between = (a, b)``; its freedoms move link ``b`` relative to link ``a``.

    ``at``: a point on the joint, ``(2,)`` planar or ``(3,)`` spatial (metres). ``axis``: the unit R/H/C axis
    or P direction ``(2,)``/``(3,)``; for U the pair of unit axes ``((3,), (3,))``. ``pitch``: H only, metres
    per radian (``v = p × ω + pitch · ω``). Values are checked and normalised by :class:`Mechanism`.
    """

    name: str
    type: PairType
    between: tuple[str, str]
    at: tuple[float, ...] | None = None
    axis: Any = None
    pitch: float | None = None


@dataclass(frozen=True)
class Mechanism:
    """Links joined by joints in the plane (m = 3) or in space (m = 6), one rigid ground.

    ``ground`` is one link or several, which must then be joined to one another by fixed joints (so that
    they are one rigid body and Grübler's count of links and joints stays right); ``ground[0]`` is the
    reference body of every twist. ``links`` are the distinct names in the joints' ``between``, in order of
    first appearance (when given, they must be exactly those). Construction checks everything and raises
    :class:`MechanismError`; ``space`` may be given as "planar"/"spatial", ``ground`` as one name.
    """

    space: Space
    ground: tuple[str, ...]
    joints: tuple[MechanismJoint, ...]
    links: tuple[str, ...] = field(default=())

    def __post_init__(self) -> None:
        space = _space(self.space)
        joints = tuple(_checked_joint(k, joint, space) for k, joint in enumerate(self.joints, 1))
        if not joints:
            raise MechanismError("a mechanism needs at least one joint ([[joint]] table)")
        names: dict[str, int] = {}
        for k, joint in enumerate(joints, 1):
            if joint.name in names:
                raise MechanismError(f"duplicate joint name {joint.name!r} (also [[joint]] {names[joint.name]})",
                                     where=_where(k, joint.name))
            names[joint.name] = k
        found = tuple(dict.fromkeys(link for joint in joints for link in joint.between))
        links = tuple(self.links) or found
        for k, joint in enumerate(joints, 1):
            for link in joint.between:
                if link not in links:
                    raise MechanismError(f"joint names link {link!r}, which is not in 'links'; links are: "
                                         f"{_listed(links)}" + did_you_mean(link, links), where=_where(k, joint.name))
        ground = _ground(self.ground, links)
        _check_connected(ground, links, joints)
        object.__setattr__(self, "space", space)
        object.__setattr__(self, "ground", ground)
        object.__setattr__(self, "joints", joints)
        object.__setattr__(self, "links", links)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], source: str = "<dict>") -> Mechanism:
        """The mechanism described by ``data`` (the TOML layout); errors name ``source`` and the joint."""
        try:
            if not isinstance(data, Mapping):
                raise MechanismError(f"a mechanism description is a table of {_listed(_TOP_KEYS)}, "
                                     f"got {type(data).__name__}")
            _no_unknown_keys(data, _TOP_KEYS, "")
            for key in ("space", "ground", "joint"):
                if key not in data:
                    raise MechanismError(f"missing key {key!r}" + (
                        "; valid values: 'planar', 'spatial'" if key == "space" else ""))
            space = _space(data["space"])
            tables = data["joint"]
            if isinstance(tables, Mapping) or not isinstance(tables, Sequence) or isinstance(tables, str):
                raise MechanismError(f"'joint' must be a list of tables ([[joint]]), got {type(tables).__name__}")
            joints = tuple(_joint_of_table(k, table, space) for k, table in enumerate(tables, 1))
            return cls(space, data["ground"], joints)
        except MechanismError as error:
            raise error.located(source) from None

    @classmethod
    def from_toml(cls, path: str | os.PathLike[str]) -> Mechanism:
        """Read a mechanism from a TOML file (format in this module's docstring)."""
        toml = _toml_module()
        text = Path(path).read_bytes()
        try:
            data = toml.loads(text.decode("utf-8"))
        except (toml.TOMLDecodeError, UnicodeDecodeError) as error:
            raise MechanismError(f"not a valid TOML file: {error}", source=os.fspath(path)) from None
        return cls.from_dict(data, source=os.fspath(path))

    @property
    def m(self) -> int:
        """Degrees of freedom of a free body: 3 planar, 6 spatial."""
        return self.space.m

    def missing_geometry(self) -> dict[str, list[str]]:
        """Per joint name, what the mobility analysis still needs (``"at"``, ``"axis"``, ``"pitch"``); empty if none."""
        missing = {j.name: missing_geometry(j.type, self.space, j.at, j.axis, j.pitch) for j in self.joints}
        return {name: what for name, what in missing.items() if what}


def _space(value: Any) -> Space:
    if isinstance(value, Space):
        return value
    if isinstance(value, str):
        for space in Space:
            if value.lower() == space.value:
                return space
    raise MechanismError(f"unknown space {value!r}; valid values: 'planar' (m = 3), 'spatial' (m = 6)")


def _checked_joint(k: int, joint: Any, space: Space) -> MechanismJoint:
    if not isinstance(joint, MechanismJoint):
        raise MechanismError(f"joints must be MechanismJoint, got {type(joint).__name__}", where=_where(k, None))
    try:
        name = check_name(joint.name)
        pair = check_type(joint.type, space)
        between = check_between(joint.between)
        at, axis, pitch = check_geometry(pair, space, joint.at, joint.axis, joint.pitch)
    except MechanismError as error:
        raise MechanismError(error.reason, where=_where(k, getattr(joint, "name", None))) from None
    return MechanismJoint(name, pair, between, at, axis, pitch)


def _joint_of_table(k: int, table: Any, space: Space) -> MechanismJoint:
    name = table.get("name") if isinstance(table, Mapping) else None
    where = _where(k, name if isinstance(name, str) else None)
    if not isinstance(table, Mapping):
        raise MechanismError(f"a joint is a table ([[joint]]), got {table!r}", where=where)
    _no_unknown_keys(table, _JOINT_KEYS, where)
    for key in ("type", "between"):
        if key not in table:
            raise MechanismError(f"missing key {key!r}" + (
                "; valid types are: 'R', 'P', 'H', 'C', 'U', 'S', 'fixed'" if key == "type" else
                "; give the two links it joins, e.g. between = [\"ground\", \"crank\"]"), where=where)
    name = table.get("name", f"J{k}")
    return MechanismJoint(name, table["type"], table["between"], table.get("at"), table.get("axis"),
                          table.get("pitch"))


def _no_unknown_keys(table: Mapping[str, Any], valid: Sequence[str], where: str) -> None:
    for key in table:
        if key not in valid:
            raise MechanismError(f"unknown key {key!r}; valid keys are: {_listed(valid)}" + did_you_mean(key, valid),
                                 where=where or None)


def _ground(value: Any, links: Sequence[str]) -> tuple[str, ...]:
    names = (value,) if isinstance(value, str) else value
    if not isinstance(names, (list, tuple)) or not names or not all(isinstance(n, str) for n in names):
        raise MechanismError(f"'ground' must be a link name or a non-empty list of link names, got {value!r}")
    if len(set(names)) != len(names):
        raise MechanismError(f"'ground' lists a link twice: {list(names)!r}")
    for name in names:
        if name not in links:
            raise MechanismError(f"ground link {name!r} is not a link of the mechanism; links are: {_listed(links)}"
                                 + did_you_mean(name, links))
    return tuple(names)


def _check_connected(ground: tuple[str, ...], links: Sequence[str], joints: Sequence[MechanismJoint]) -> None:
    rigid = [j.between for j in joints if j.type is PairType.FIXED and set(j.between) <= set(ground)]
    apart = [g for g in ground if g not in reachable([ground[0]], rigid)]
    if apart:
        raise MechanismError(
            f"ground {_links(apart)} {'is' if len(apart) == 1 else 'are'} not joined to ground link {ground[0]!r} "
            "by fixed joints; the links listed in 'ground' form one rigid body: join them with "
            "type = \"fixed\" joints (or name one link)")
    loose = [link for link in links if link not in reachable(ground, [j.between for j in joints])]
    if loose:
        raise MechanismError(f"{_links(loose)} {'is' if len(loose) == 1 else 'are'} not connected to the ground "
                             f"{_listed(ground)}")


def _where(k: int, name: str | None) -> str:
    return f"[[joint]] {k}" + (f" ({name!r})" if name else "")


def _links(names: Sequence[str]) -> str:
    return ("link " if len(names) == 1 else "links ") + _listed(names)


def _listed(names: Sequence[str]) -> str:
    return ", ".join(repr(n) for n in names)


def _toml_module() -> ModuleType:
    if sys.version_info >= (3, 11):
        import tomllib

        return tomllib
    try:
        import tomli
    except ImportError:  # pragma: no cover - Python 3.10 without tomli
        raise MissingDependencyError("reading TOML on Python 3.10", "tomli", extra=None) from None
    return tomli
