"""Closed-form IK of planar chains (``PlanarChain.ik``): every solution branch, or none.

In the chain's convention (docs/conventions.md, "Planar chains"): φ_i = φ_(i−1) + angle_i and
p_i = p_(i−1) + shift_i (cos φ_i, sin φ_i), (angle, shift) = (q, l) for R and (l, q) for P, the gripper
g along the last direction. Two joints reach a position (x, y), three a pose (x, y, φ); each structure
reduces to one of three problems in absolute directions: two lengths to a point (two circles), a length
and a slide along a known direction (a circle and a line), two slides (two lines).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from kinetree._errors import ConfigurationError, ModelError

__all__ = ["planar_ik"]


def _u(phi: float) -> np.ndarray:
    return np.array([math.cos(phi), math.sin(phi)])


def _roots(b: float, c: float, scale: float) -> list[float]:
    """Real roots of s² + 2 b s + c = 0 (a double root once; a discriminant within rounding of 0 is 0)."""
    d = b * b - c
    if d < -1e-12 * scale * scale:
        return []
    if d <= 1e-24 * scale * scale:
        return [-b]
    r = math.sqrt(max(d, 0.0))
    return [-b - r, -b + r]


def _circles(w: np.ndarray, la: float, lb: float) -> list[tuple[float, float]]:
    """Directions (φa, φb) with la u(φa) + lb u(φb) = w."""
    d2, scale = float(w @ w), abs(la) + abs(lb) + 1.0
    if la == 0.0 or lb == 0.0:
        raise ModelError("a link of length 0 leaves a joint's angle free: no isolated solutions")
    c = (d2 - la * la - lb * lb) / (2.0 * la * lb)  # cos(φb − φa)
    if abs(c) > 1.0 + 1e-12 * scale:
        return []
    c = min(1.0, max(-1.0, c))
    out = []
    for s in ({math.sqrt(1.0 - c * c), -math.sqrt(1.0 - c * c)} if c * c < 1.0 else {0.0}):
        rel = math.atan2(s, c)
        phi_a = math.atan2(w[1], w[0]) - math.atan2(lb * s, la + lb * c)
        out.append((phi_a, phi_a + rel))
    return out


def _circle_line(w: np.ndarray, fixed: float, length: float, first: bool) -> list[tuple[float, float]]:
    """(slide s, direction φ) with s u(fixed) + length u(φ) = w (``first``: the slide comes first in
    the chain; the order does not change the sum)."""
    u = _u(fixed)
    b = -float(w @ u)
    out = []
    for s in _roots(b, float(w @ w) - length * length, float(np.abs(w).sum()) + abs(length) + 1.0):
        r = w - s * u
        out.append((s, math.atan2(r[1], r[0])))
    return out


def _lines(w: np.ndarray, phi1: float, phi2: float) -> list[tuple[float, float]]:
    """(s1, s2) with s1 u(φ1) + s2 u(φ2) = w."""
    M = np.column_stack([_u(phi1), _u(phi2)])
    if abs(np.linalg.det(M)) < 1e-12:
        raise ModelError("two parallel slides: the position along them is not determined (no isolated solutions)")
    s = np.linalg.solve(M, w)
    return [(float(s[0]), float(s[1]))]


def _wrap(x: float) -> float:
    y = math.remainder(x, 2.0 * math.pi)
    return math.pi if y == -math.pi else y


def planar_ik(chain: Any, target: Any, within_limits: bool = False) -> np.ndarray:
    """``(k, n)``: every q putting the chain's flange at ``target`` — ``(x, y)`` for a chain of two
    joints, ``(x, y, φ)`` for three — angles in (−π, π]; ``(0, n)`` when it cannot be reached. With
    ``within_limits``, only the solutions inside the chain's limits."""
    s, l, g, n = chain.structure, chain.lengths, chain.gripper, chain.n
    t = np.asarray(target, dtype=float).reshape(-1)
    if not np.all(np.isfinite(t)):
        raise ConfigurationError(f"{chain.name}: target must be finite numbers, got {target!r}")
    want = {2: 2, 3: 3}.get(n)
    if want is None:
        raise ModelError(f"{chain.name}: closed forms exist here for 2 joints (a position) and 3 joints (a pose); "
                         f"structure {s!r} has {n}: use kinetree.ik.solve(Robot.from_planar(chain), …)")
    if t.shape != (want,):
        raise ConfigurationError(f"{chain.name}: a chain of {n} joints reaches "
                                 f"{'a position (x, y)' if n == 2 else 'a pose (x, y, φ)'}, got {t.shape[0]} numbers")
    x0, y0, phi0 = chain.base
    c, sn = math.cos(-phi0), math.sin(-phi0)
    dx, dy = t[0] - x0, t[1] - y0
    p = np.array([c * dx - sn * dy, sn * dx + c * dy])  # in the base frame
    sols: list[list[float]] = []
    if n == 2:
        if s == "RR":
            sols = [[a, b - a] for a, b in _circles(p, l[0], l[1] + g)]
        elif s == "RP":  # R(φ1) [l1 + S cos l2, S sin l2] = p, S = q2 + g
            cl, sl = math.cos(l[1]), math.sin(l[1])
            for S in _roots(l[0] * cl, l[0] * l[0] - float(p @ p), float(np.abs(p).sum()) + abs(l[0]) + 1.0):
                phi1 = math.atan2(p[1], p[0]) - math.atan2(S * sl, l[0] + S * cl)
                sols.append([phi1, S - g])
        elif s == "PR":
            sols = [[q1, phi2 - l[0]] for q1, phi2 in _circle_line(p, l[0], l[1] + g, True)]
        else:  # PP
            sols = [[a, b - g] for a, b in _lines(p, l[0], l[0] + l[1])]
    else:
        phi = t[2] - phi0
        w = p - g * _u(phi)  # the end of the third link
        if s == "RRR":
            sols = [[a, b - a, phi - b] for a, b in _circles(w - l[2] * _u(phi), l[0], l[1])]
        elif s == "PRR":
            sols = [[q1, phi2 - l[0], phi - phi2] for q1, phi2 in _circle_line(w - l[2] * _u(phi), l[0], l[1], True)]
        elif s == "RPR":
            r = w - l[2] * _u(phi)
            cl, sl = math.cos(l[1]), math.sin(l[1])
            for q2 in _roots(l[0] * cl, l[0] * l[0] - float(r @ r), float(np.abs(r).sum()) + abs(l[0]) + 1.0):
                phi1 = math.atan2(r[1], r[0]) - math.atan2(q2 * sl, l[0] + q2 * cl)
                sols.append([phi1, q2, phi - phi1 - l[1]])
        elif s == "RRP":
            phi2 = phi - l[2]
            sols = [[phi1, phi2 - phi1, q3] for q3, phi1 in _circle_line(w - l[1] * _u(phi2), phi, l[0], False)]
        elif s == "PPR":
            sols = [[a, b, phi - l[0] - l[1]] for a, b in _lines(w - l[2] * _u(phi), l[0], l[0] + l[1])]
        elif s == "PRP":
            phi2 = phi - l[2]
            sols = [[a, phi2 - l[0], b] for a, b in _lines(w - l[1] * _u(phi2), l[0], phi)]
        elif s == "RPP":
            phi1 = phi - l[1] - l[2]
            sols = [[phi1, a, b] for a, b in _lines(w - l[0] * _u(phi1), phi1 + l[1], phi)]
        else:  # PPP: φ = l1 + l2 + l3 always
            raise ModelError(f"{chain.name}: a PPP chain cannot turn (φ is always {sum(l):g}) and its three slides "
                             "leave one direction free: no isolated solutions")
    q = np.array([[_wrap(v) if s[i] == "R" else v for i, v in enumerate(sol)] for sol in sols]).reshape(-1, n)
    if len(q) > 1:  # a double root (tangency) counted once
        keep = [0] + [i for i in range(1, len(q)) if np.abs(q[i] - q[:i]).max(axis=1).min() > 1e-12]
        q = q[keep]
    if within_limits and len(q):
        lo, hi = np.array(chain.limits).T
        q = q[np.all((q >= lo) & (q <= hi), axis=1)]
    return q
