"""Planar serial manipulators from a structure string ("RRR", "PRR", "RPRP", …), the course's exercise.

Convention (docs/conventions.md, the lecture's planar FK): joint i with parameter ``l_i`` contributes

- revolute ``R``:  ``R(q_i) Tx(l_i)``   (``l_i`` a link length, m),
- prismatic ``P``: ``R(l_i) Tx(q_i)``   (``l_i`` a fixed rotation angle, rad),

after the base pose ``T_base_frame0 = Tx(x) Ty(y) R(φ)`` and before the gripper ``Tx(g)``:
``T_base_flange = T_base_frame0 · Π_i contribution_i · Tx(g)``, all in SE(2). ``base`` is the fixed frame
the base pose is given in; frame 0 is the base pose, frame i the frame after joint i's contribution.
Read-out as the lecture: x = T13, y = T23, φ = atan2(T21, T22) ∈ [−π, π].
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NamedTuple, Sequence

import numpy as np

from kinetree._errors import ConfigurationError, ModelError
from kinetree._lazy import deprecated
from kinetree.model import Robot
from kinetree.spatial import se2_to_xyphi

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["PlanarChain", "PlanarFK", "se2_to_se3", "spatial_robot"]

_LETTERS = ("R", "P")


class PlanarFK(NamedTuple):
    """Planar forward kinematics of a :class:`PlanarChain` for ``q: (*batch, n)``.

    ``T_base_flange: (*batch, 3, 3)`` = ``Ts_base_frame[..., n, :, :] @ Tx(g)``;
    ``Ts_base_frame: (*batch, n + 1, 3, 3)``, frame 0 the base pose, frame i after joint i's contribution;
    ``xyphi: (*batch, 3)`` the flange's (x, y, φ) = (T13, T23, atan2(T21, T22)).
    """

    T_base_flange: np.ndarray
    Ts_base_frame: np.ndarray
    xyphi: np.ndarray


def _finite(value: Any, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ModelError(f"{what} = {value!r} is not a number")
    if not math.isfinite(value):
        raise ModelError(f"{what} = {value!r} is not finite")
    return float(value)


def _as_tuple(values: Any) -> tuple[Any, ...] | None:
    """``values`` as a tuple when it is a flat sequence (a list, tuple or 1-d array), else None."""
    if isinstance(values, (str, bytes)) or np.ndim(values) != 1:
        return None
    return tuple(values)


def _se2(phi: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """``[[c, −s, x], [s, c, y], [0, 0, 1]]`` for arrays of equal shape ``(*s,) -> (*s, 3, 3)``."""
    c, s = np.cos(phi), np.sin(phi)
    T = np.zeros(phi.shape + (3, 3))
    T[..., 0, 0], T[..., 0, 1], T[..., 0, 2] = c, -s, x
    T[..., 1, 0], T[..., 1, 1], T[..., 1, 2] = s, c, y
    T[..., 2, 2] = 1.0
    return T


def se2_to_se3(T: Any) -> np.ndarray:
    """An SE(2) pose embedded in the plane z = 0 of SE(3), rotating about z: ``(*batch, 3, 3) -> (*batch, 4, 4)``."""
    T = np.asarray(T, dtype=float)
    if T.shape[-2:] != (3, 3):
        raise ConfigurationError(f"an SE(2) matrix has shape (*batch, 3, 3), got {T.shape}")
    out = np.zeros(T.shape[:-2] + (4, 4))
    out[..., :2, :2] = T[..., :2, :2]
    out[..., :2, 3] = T[..., :2, 2]
    out[..., 2, 2] = out[..., 3, 3] = 1.0
    return out


@dataclass(frozen=True)
class PlanarChain:
    """A planar serial chain: ``structure`` ("R"/"P" per joint), parameters ``lengths`` (one per joint:
    a length for R, a fixed angle for P), ``base = (x, y, φ)``, ``gripper`` length ``g``, and ``limits``
    ((lower, upper) per joint; default [−π, π] for R and [−1, 1] m for P). See the module docstring.
    """

    structure: str
    lengths: tuple[float, ...]
    base: tuple[float, float, float] = (0.0, 0.0, 0.0)
    gripper: float = 0.0
    limits: tuple[tuple[float, float], ...] | None = None
    name: str | None = None

    def __post_init__(self) -> None:
        s = self.structure
        if not isinstance(s, str) or not s:
            raise ModelError(f"a planar structure is a non-empty string of joint letters R and P, got {s!r}")
        for i, letter in enumerate(s):
            if letter not in _LETTERS:
                raise ModelError(f"structure {s!r}: letter {letter!r} at position {i + 1} is not a joint type; "
                                 "valid letters are: 'R' (revolute), 'P' (prismatic)")
        lengths = _as_tuple(self.lengths)
        if lengths is None or len(lengths) != len(s):
            raise ModelError(f"structure {s!r} has {len(s)} joints and needs {len(s)} link parameters, "
                             f"got {self.lengths!r}")
        object.__setattr__(self, "lengths", tuple(_finite(v, f"lengths[{i}]") for i, v in enumerate(lengths)))
        base = _as_tuple(self.base)
        if base is None or len(base) != 3:
            raise ModelError(f"base is the pose (x, y, phi), got {self.base!r}")
        object.__setattr__(self, "base", tuple(_finite(v, f"base[{i}]") for i, v in enumerate(base)))
        object.__setattr__(self, "gripper", _finite(self.gripper, "gripper"))
        if self.limits is None:
            limits = tuple((-math.pi, math.pi) if c == "R" else (-1.0, 1.0) for c in s)
        else:
            pairs = list(self.limits) if isinstance(self.limits, (list, tuple, np.ndarray)) else []
            limits = tuple(_as_tuple(pair) or () for pair in pairs)
            if len(limits) != len(s) or any(len(pair) != 2 for pair in limits):
                raise ModelError(f"structure {s!r} needs {len(s)} (lower, upper) limit pairs, got {self.limits!r}")
            limits = tuple((_finite(lo, f"limits[{i}][0]"), _finite(hi, f"limits[{i}][1]"))
                           for i, (lo, hi) in enumerate(limits))
            for i, (lo, hi) in enumerate(limits):
                if lo > hi:
                    raise ModelError(f"limits[{i}]: lower {lo} exceeds upper {hi}")
        object.__setattr__(self, "limits", limits)
        if self.name is None:
            object.__setattr__(self, "name", f"planar_{s.lower()}")

    @classmethod
    def from_structure(cls, structure: str, lengths: Sequence[float], *, base: Sequence[float] = (0.0, 0.0, 0.0),
                       gripper: float = 0.0, limits: Sequence[tuple[float, float]] | None = None,
                       name: str | None = None) -> PlanarChain:
        """The chain of ``structure`` (e.g. "PRR") with one parameter per joint (see the class docstring)."""
        return cls(structure, lengths, base, gripper, limits, name)  # type: ignore[arg-type]

    @property
    def n(self) -> int:
        """Number of joints (= coordinates of q)."""
        return len(self.structure)

    def fk(self, q: ArrayLike) -> PlanarFK:
        """Flange pose, every frame and (x, y, φ) for ``q: (*batch, n)`` (see :class:`PlanarFK`).

        Closed form of the product: φ_i = φ_(i−1) + angle_i, p_i = p_(i−1) + shift_i (cos φ_i, sin φ_i),
        with (angle_i, shift_i) = (q_i, l_i) for R and (l_i, q_i) for P; vectorised over the batch.
        """
        q = np.asarray(q, dtype=float)
        if q.ndim == 0 or q.shape[-1] != self.n:
            raise ConfigurationError(f"{self.name}: q must have shape (*batch, {self.n}) for structure "
                                     f"{self.structure!r}, got shape {q.shape}")
        if not np.all(np.isfinite(q)):
            raise ConfigurationError(f"{self.name}: q contains non-finite values (nan or inf)")
        revolute = np.array([c == "R" for c in self.structure])
        l = np.broadcast_to(np.array(self.lengths), q.shape)
        angle = np.where(revolute, q, l)
        shift = np.where(revolute, l, q)
        x0, y0, phi0 = self.base
        phi = phi0 + np.cumsum(angle, axis=-1)
        x = x0 + np.cumsum(shift * np.cos(phi), axis=-1)
        y = y0 + np.cumsum(shift * np.sin(phi), axis=-1)
        batch = q.shape[:-1]
        first = np.ones(batch + (1,))
        Ts_base_frame = _se2(np.concatenate([phi0 * first, phi], axis=-1),
                             np.concatenate([x0 * first, x], axis=-1),
                             np.concatenate([y0 * first, y], axis=-1))
        g, phi_n = self.gripper, phi[..., -1]
        T_base_flange = _se2(phi_n, x[..., -1] + g * np.cos(phi_n), y[..., -1] + g * np.sin(phi_n))
        return PlanarFK(T_base_flange, Ts_base_frame, se2_to_xyphi(T_base_flange))

    def jacobian(self, q: ArrayLike) -> np.ndarray:
        """``(*batch, 3, n)``: ∂(x, y, φ) of the flange / ∂q, in the base frame (the course convention).

        A revolute joint i turns everything after frame i − 1 about its origin p_(i−1):
        column ``(−(y − y_(i−1)), x − x_(i−1), 1)``; a prismatic joint slides along its direction φ_i:
        ``(cos φ_i, sin φ_i, 0)``.
        """
        fk = self.fk(q)
        frames = fk.Ts_base_frame  # (*batch, n + 1, 3, 3): frame 0 the base pose
        x, y = fk.T_base_flange[..., 0, 2], fk.T_base_flange[..., 1, 2]
        J = np.zeros(frames.shape[:-3] + (3, self.n))
        for i, letter in enumerate(self.structure):
            if letter == "R":
                J[..., 0, i] = -(y - frames[..., i, 1, 2])
                J[..., 1, i] = x - frames[..., i, 0, 2]
                J[..., 2, i] = 1.0
            else:  # the direction of frame i's x axis
                J[..., 0, i] = frames[..., i + 1, 0, 0]
                J[..., 1, i] = frames[..., i + 1, 1, 0]
        return J

    def ik(self, target: Any, *, within_limits: bool = False) -> np.ndarray:
        """Every solution branch ``(k, n)`` for the flange at ``target`` — ``(x, y)`` for a chain of two
        joints (RR, RP, PR, PP), ``(x, y, φ)`` for three (RRR, PRR, RPR, RRP, PPR, PRP, RPP) — angles in
        (−π, π]; ``(0, n)`` when unreachable (RRR: elbow up and down, two rows). ``within_limits``: only
        solutions inside ``limits``. Other structures: ``kinetree.ik.solve(Robot.from_planar(chain), …)``."""
        from kinetree.planar._ik import planar_ik

        return planar_ik(self, target, within_limits)

    def robot(self) -> Robot:
        """Deprecated (a ``DeprecationWarning``): ``Robot.from_planar(chain)``, the same robot
        (``spatial_robot``)."""
        deprecated("PlanarChain.robot()", "Robot.from_planar(chain)")
        return spatial_robot(self)


def spatial_robot(chain: PlanarChain) -> Robot:
    """``chain`` as a spatial :class:`Robot` in the plane z = 0 (R ↔ Rz, Tx ↔ Tx; base Tx(x) Ty(y) Rz(φ)).

    Joints ``q1 … qn`` (revolute about +z or prismatic along +x), links ``link1 … linkn`` then ``flange``
    when constants trail the last joint; root ``base``. Link i is the frame right after joint i's
    motion: for P it is frame i, for R frame i = link i @ Tx(l_i). ``fk`` of the end link
    (``link_names[-1]``) is ``se2_to_se3(T_base_flange)``.
    """
    from kinetree.io._factors import Factor, robot_from_factors

    x0, y0, phi0 = chain.base
    factors = [Factor("T", "x", x0), Factor("T", "y", y0), Factor("R", "z", phi0)]
    for i, (letter, l) in enumerate(zip(chain.structure, chain.lengths)):
        if letter == "R":
            factors += [Factor("R", "z", 0.0, f"q{i + 1}"), Factor("T", "x", l)]
        else:
            factors += [Factor("R", "z", l), Factor("T", "x", 0.0, f"q{i + 1}")]
    factors.append(Factor("T", "x", chain.gripper))
    limits = {f"q{i + 1}": pair for i, pair in enumerate(chain.limits or ())}
    return robot_from_factors(chain.name or "planar_chain", factors, limits=limits)
