"""Denavit–Hartenberg tables: rows of (a, α, d, θ) folded into a serial :class:`Robot`.

Conventions (lengths in metres, angles in radians):

- **standard** (distal, Spong/Corke ``DH``): ``A_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i)``, row i holds
  ``a_i, α_i, d_i, θ_i``; DH frame i sits on joint i+1's axis.
- **modified** (proximal, Craig / Corke ``MDH``): ``A_i = Rx(α_{i−1}) Tx(a_{i−1}) Rz(θ_i) Tz(d_i)``, row i
  holds ``a_{i−1}, α_{i−1}, d_i, θ_i``; DH frame i sits on joint i's axis.
- ``T_base_flange(q) = base @ A_1(q_1) @ … @ A_N(q_N) @ tool``.
- **Offsets**: the joint variable adds to the row's constant in its own column: revolute ``θ_i = q_i + theta``,
  prismatic ``d_i = q_i + d``. So ``theta`` (R) or ``d`` (P) *is* the joint offset; ``offset`` is an alias
  for that column (giving both non-zero is an error, never a silent sum).

Frames of the robot (``robot_from_factors`` makes one link per joint, on the joint's axis):

- modified: link ``link<i>`` (or the row's name) *is* DH frame i;
- standard: link i is DH frame i−1 moved by joint i, ``T_0_link_i = T_0_(i−1) Rz(θ_i) Tz(d_i)``, so
  DH frame i = ``T_0_link_i @ Tx(a_i) @ Rx(α_i)``;
- the end effector is ``robot.link_names[-1]``: a fixed link ``flange`` when constants trail the last joint
  (standard ``a_N``/``α_N``, a ``tool``), else the last joint's link (then it already is the flange).
- the root link ``base`` is the frame ``base`` is given in; DH frame 0 = ``base`` (identity by default).
"""

from __future__ import annotations

import math
import os
import sys
from dataclasses import dataclass
from typing import Any, Literal, Mapping, Sequence

import numpy as np

from kinetree._errors import KinetreeError, MissingDependencyError, did_you_mean
from kinetree.io._factors import Factor, robot_from_factors
from kinetree.model import Robot
from kinetree.spatial import matrix_to_rpy

__all__ = ["DHError", "DHRow", "is_mechanism_table", "load_dh", "robot_from_dh"]

_KINDS = ("R", "P")
_CONVENTIONS = ("standard", "modified")


class DHError(KinetreeError, ValueError):
    """A DH row or DH table file that cannot be used; the message names the file, joint, key and choices."""


@dataclass(frozen=True)
class DHRow:
    """One DH row: joint ``kind`` ("R" revolute, "P" prismatic) and the constants ``a, alpha, d, theta``.

    The joint variable adds to ``theta`` (R) or ``d`` (P): that column's value is the joint offset;
    ``offset`` is an alias for it. ``lower``/``upper`` (rad or m, both or neither) default to [−π, π] / [−1, 1].
    ``name`` names the joint (default ``q<i>``).
    """

    kind: Literal["R", "P"]
    a: float
    alpha: float
    d: float
    theta: float = 0.0
    offset: float = 0.0
    lower: float | None = None
    upper: float | None = None
    name: str | None = None

    def __post_init__(self) -> None:
        if self.kind not in _KINDS:
            raise DHError(f"DH row kind {self.kind!r} is not valid; valid kinds are: 'R', 'P'")
        for key in ("a", "alpha", "d", "theta", "offset"):
            value = getattr(self, key)
            if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
                raise DHError(f"DH row {key} = {value!r} is not a number")
            if not math.isfinite(value):
                raise DHError(f"DH row {key} = {value!r} is not finite")
        column = "theta" if self.kind == "R" else "d"
        if self.offset != 0.0 and getattr(self, column) != 0.0:
            raise DHError(f"DH row ({self.kind}): give the joint offset either as {column} = "
                          f"{getattr(self, column)!r} or as offset = {self.offset!r}, not both")
        for key in ("lower", "upper"):
            value = getattr(self, key)
            if value is not None and (isinstance(value, bool) or not isinstance(
                    value, (int, float, np.integer, np.floating)) or not math.isfinite(value)):
                raise DHError(f"DH row {key} = {value!r} is not a finite number (a URDF limit must be finite)")
        if (self.lower is None) != (self.upper is None):
            raise DHError(f"DH row limits: give both lower and upper or neither, got lower = {self.lower!r}, "
                          f"upper = {self.upper!r}")
        if self.lower is not None and not float(self.lower) <= float(self.upper):  # type: ignore[arg-type]
            raise DHError(f"DH row limits: lower = {self.lower!r} exceeds upper = {self.upper!r}")

    @property
    def joint_offset(self) -> float:
        """The constant the joint variable adds to: ``theta`` (R) or ``d`` (P), plus the ``offset`` alias."""
        return float((self.theta if self.kind == "R" else self.d) + self.offset)


def _check_convention(convention: str) -> None:
    if convention not in _CONVENTIONS:
        raise DHError(f"DH convention {convention!r} is not valid; valid conventions are: 'standard', 'modified'")


def _transform_factors(T: Any, what: str = "transform") -> list[Factor]:
    """A rigid 4×4 transform as constant factors ``Tx Ty Tz Rz Ry Rx`` (``Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll)``).

    Zero factors are left out; the matrix must be a rigid transform (rotation orthonormal to 1e-9, det +1,
    last row 0 0 0 1).
    """
    M = np.asarray(T, dtype=float)
    if M.shape != (4, 4) or not np.all(np.isfinite(M)):
        raise DHError(f"{what} must be a finite 4x4 homogeneous transform, got shape {M.shape}")
    R = M[:3, :3]
    if (not np.allclose(M[3], (0.0, 0.0, 0.0, 1.0), rtol=0.0, atol=1e-12) or not np.allclose(R.T @ R, np.eye(3), atol=1e-9)
            or np.linalg.det(R) < 0):
        raise DHError(f"{what} is not a rigid transform (rotation orthonormal with det +1, last row 0 0 0 1)")
    roll, pitch, yaw = matrix_to_rpy(R)
    pairs = [("T", "x", M[0, 3]), ("T", "y", M[1, 3]), ("T", "z", M[2, 3]),
             ("R", "z", yaw), ("R", "y", pitch), ("R", "x", roll)]
    return [Factor(kind, axis, float(v)) for kind, axis, v in pairs if v != 0.0]  # type: ignore[arg-type]


def _row_factors(row: DHRow, variable: str, convention: str) -> list[Factor]:
    """Row i's elementary transforms, the joint factor ordered last among those on its z axis (Rz, Tz
    commute), so that the link frame is DH frame i (modified) or DH frame i−1 moved by joint i (standard)."""
    if row.kind == "R":
        z = [Factor("T", "z", float(row.d)), Factor("R", "z", row.joint_offset, variable)]
    else:
        z = [Factor("R", "z", float(row.theta)), Factor("T", "z", row.joint_offset, variable)]
    x = [Factor("T", "x", float(row.a)), Factor("R", "x", float(row.alpha))]
    return z + x if convention == "standard" else x + z


def robot_from_dh(rows: Sequence[DHRow], *, convention: Literal["standard", "modified"], name: str = "dh_robot",
                  base: Any = None, tool: Any = None) -> Robot:
    """The serial robot of a DH table: ``T_base_flange = base @ A_1 … A_N @ tool`` (module docstring).

    ``base``/``tool`` are 4×4 rigid transforms (default identity). Joints are named ``q1 … qN`` (or the
    rows' names), links ``link1 … linkN`` in q order, then ``flange`` when constants trail the last joint.
    """
    _check_convention(convention)
    rows = list(rows)
    if not rows:
        raise DHError(f"{name}: a DH table needs at least one row")
    for i, row in enumerate(rows):
        if not isinstance(row, DHRow):
            raise DHError(f"{name}: row {i + 1} is a {type(row).__name__}, expected a DHRow")
    names = [row.name or f"q{i + 1}" for i, row in enumerate(rows)]
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise DHError(f"{name}: joint names must be unique, repeated: {', '.join(duplicates)}")
    factors: list[Factor] = [] if base is None else _transform_factors(base, f"{name}: base")
    limits: dict[str, tuple[float, float]] = {}
    for row, variable in zip(rows, names):
        factors += _row_factors(row, variable, convention)
        if row.lower is not None:
            limits[variable] = (float(row.lower), float(row.upper))  # type: ignore[arg-type]
    if tool is not None:
        factors += _transform_factors(tool, f"{name}: tool")
    return robot_from_factors(name, factors, limits=limits, link_names=[f"link{i + 1}" for i in range(len(rows))])


# ----- TOML files -----------------------------------------------------------------------------------------
_TOP_KEYS = ("base", "convention", "joint", "name", "tool")
_JOINT_KEYS = ("a", "alpha", "alpha_deg", "d", "lower", "name", "offset", "theta", "theta_deg", "type", "upper")
_POSE_KEYS = ("rpy", "xyz")


def _toml_loads(text: str, where: str) -> dict[str, Any]:
    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover - exercised on Python 3.10 only
        try:
            import tomli as tomllib
        except ImportError:
            raise MissingDependencyError(f"{where}: reading TOML on Python 3.10", "tomli", extra=None) from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise DHError(f"{where}: not valid TOML: {exc}") from None


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise DHError(f"{where} = {value!r} ({type(value).__name__}) is not a number")
    if not math.isfinite(value):
        raise DHError(f"{where} = {value!r} is not finite")
    return float(value)


def is_mechanism_table(data: Any) -> bool:
    """A TOML table of kinetree.mobility's mechanism format (which ``kinetree dof`` reads), not a DH table."""
    joints = data.get("joint")
    between = isinstance(joints, list) and any(isinstance(j, dict) and "between" in j for j in joints)
    return "convention" not in data and ("space" in data or "ground" in data or between)


def _unknown(keys: Any, valid: Sequence[str], where: str) -> None:
    for key in keys:
        if key not in valid:
            raise DHError(f"{where}: unknown key {key!r}; valid keys are: {', '.join(valid)}" + did_you_mean(key, valid))


def _angle(table: Mapping[str, Any], key: str, where: str, required: bool) -> float:
    if key in table and f"{key}_deg" in table:
        raise DHError(f"{where}: give {key} (radians) or {key}_deg (degrees), not both")
    if key in table:
        return _number(table[key], f"{where}: {key}")
    if f"{key}_deg" in table:
        return math.radians(_number(table[f"{key}_deg"], f"{where}: {key}_deg"))
    if required:
        raise DHError(f"{where}: missing key {key!r} (radians) or {key + '_deg'!r} (degrees)")
    return 0.0


def _row_from_table(table: Any, where: str) -> DHRow:
    if not isinstance(table, dict):
        raise DHError(f"{where}: expected a [[joint]] table, got {table!r}")
    _unknown(table, _JOINT_KEYS, where)
    for key in ("type", "a", "d"):
        if key not in table:
            raise DHError(f"{where}: missing key {key!r}; a joint needs type, a, alpha (or alpha_deg), d")
    kind = table["type"]
    if kind not in _KINDS:
        raise DHError(f"{where}: type = {kind!r} is not valid; valid types are: 'R', 'P'")
    alpha = _angle(table, "alpha", where, required=True)
    theta = _angle(table, "theta", where, required=False)
    values = {k: _number(table[k], f"{where}: {k}") for k in ("a", "d", "offset", "lower", "upper") if k in table}
    name = table.get("name")
    if name is not None and (not isinstance(name, str) or not name):
        raise DHError(f"{where}: name = {name!r} must be a non-empty string")
    try:
        return DHRow(kind, values["a"], alpha, values["d"], theta, values.get("offset", 0.0),
                     values.get("lower"), values.get("upper"), name)
    except DHError as exc:
        raise DHError(f"{where}: {exc}") from None


def _pose(table: Any, where: str) -> np.ndarray:
    if not isinstance(table, dict):
        raise DHError(f"{where}: expected a table with xyz and rpy, got {table!r}")
    _unknown(table, _POSE_KEYS, where)
    parts = []
    for key in _POSE_KEYS:
        v = table.get(key, [0.0, 0.0, 0.0])
        if not isinstance(v, list) or len(v) != 3:
            raise DHError(f"{where}: {key} = {v!r} must be a list of 3 numbers")
        parts.append([_number(x, f"{where}: {key}") for x in v])
    from kinetree.spatial import homogeneous, rpy_to_matrix

    return homogeneous(rpy_to_matrix(np.array(parts[0])), np.array(parts[1]))


def load_dh(path: str | os.PathLike[str]) -> Robot:
    """A robot from a DH table file in TOML (``name``, ``convention``, ``[[joint]]`` rows, optional
    ``[base]``/``[tool]`` with ``xyz``, ``rpy``); see :func:`robot_from_dh`.

    Joint keys: ``type`` ("R"/"P"), ``a``, ``d``, ``alpha`` or ``alpha_deg``; optional ``theta`` or
    ``theta_deg``, ``offset``, ``lower`` + ``upper``, ``name``. Raises :class:`DHError` naming the file,
    the joint (1-based) and key, the bad value and the valid choices.
    """
    where = os.fspath(path)
    try:
        with open(where, encoding="utf-8") as f:
            text = f.read()
    except UnicodeDecodeError:
        raise DHError(f"{where}: not a UTF-8 text file (a DH table is TOML text)") from None
    except OSError as exc:
        raise DHError(f"{where}: cannot read the DH table: {exc.strerror or exc}") from None
    data = _toml_loads(text, where)
    if is_mechanism_table(data):
        raise DHError(f"{where}: a mechanism description (space, ground, [[joint]] between), not a DH table; "
                      "read it with kinetree.mobility.Mechanism.from_toml (on the command line: kinetree dof FILE)")
    _unknown(data, _TOP_KEYS, where)
    if "convention" not in data:
        raise DHError(f"{where}: missing key 'convention'; valid conventions are: 'standard', 'modified'")
    convention = data["convention"]
    if convention not in _CONVENTIONS:
        raise DHError(f"{where}: convention = {convention!r} is not valid; valid conventions are: "
                      "'standard', 'modified'")
    name = data.get("name", os.path.splitext(os.path.basename(where))[0])
    if not isinstance(name, str) or not name:
        raise DHError(f"{where}: name = {name!r} must be a non-empty string")
    joints = data.get("joint")
    if not isinstance(joints, list) or not joints:
        raise DHError(f"{where}: missing the [[joint]] tables (one per DH row)")
    rows = [_row_from_table(t, f"{where}: joint {i + 1}") for i, t in enumerate(joints)]
    base = _pose(data["base"], f"{where}: [base]") if "base" in data else None
    tool = _pose(data["tool"], f"{where}: [tool]") if "tool" in data else None
    try:
        return robot_from_dh(rows, convention=convention, name=name, base=base, tool=tool)
    except DHError as exc:
        raise DHError(f"{where}: {exc}") from None
