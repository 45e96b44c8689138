"""The compact trigonometric form, within a size budget, and the warning when an entry is over it.

Every product is expanded (so that equal terms cancel), then pairs of terms that differ only in
``cos a cos b`` ↔ ``∓ sin a sin b`` or ``sin a cos b`` ↔ ``± cos a sin b`` are collected into
``cos(a ± b)`` and ``sin(a ± b)``, again until none is left (``cos θ1 cos θ2 − sin θ1 sin θ2`` →
``cos(θ1 + θ2)``, then with θ3 → ``cos(θ1 + θ2 + θ3)``), and pairs ``r sin²a`` ↔ ``r cos²a`` into ``r`` (a
local Jacobian's ``L₂ sin²θ₂ + L₂ cos²θ₂`` is ``L₂``). Only sums of two different arguments are
formed: ``L sin θ + L cos θ`` stays as it is (sympy's ``TR10i`` would write ``√2 L sin(θ + π/4)``).
``expand`` never expands ``cos(θ1 + θ2)`` back. An entry of more than ``budget`` terms after expansion
is left expanded, and the caller is told (:class:`SimplificationSkipped`). (The expansion itself is what
takes the time, and the size of the formula is what it is: a Panda's entries have up to 25 terms, its
local Jacobian's up to 120; a chain of floating, planar and general-axis joints grows much faster.)
"""

from __future__ import annotations

import warnings
from typing import Any

from kinetree._errors import require

sympy = require("symbolic kinematics", "sympy", extra="symbolic")

__all__ = ["DEFAULT_BUDGET", "SimplificationSkipped", "Simplifier", "collect_angle_sums"]

#: terms above which an expanded entry is not searched for sums of angles (a Panda's have at most 120)
DEFAULT_BUDGET = 1000


class SimplificationSkipped(UserWarning):
    """Some entries of a symbolic result were too large to simplify and are left expanded (correct, but
    sums of angles not collected); the message says how many, of what, and the budget to raise."""


class Simplifier:
    """Expands and compacts expressions (module docstring); counts the entries left expanded.

    ``simplify=False`` only expands. Not a value type: one is made per derivation and thrown away.
    """

    def __init__(self, simplify: bool = True, budget: int = DEFAULT_BUDGET) -> None:
        if isinstance(budget, bool) or not isinstance(budget, int) or budget < 0:
            from kinetree._errors import ConfigurationError

            raise ConfigurationError(f"budget must be a non-negative int (terms per entry), got {budget!r}")
        self.simplify, self.budget = bool(simplify), budget
        self.skipped = 0
        self.largest = 0

    def __call__(self, expr: Any) -> Any:
        expr = sympy.expand(expr)
        if not self.simplify or expr.is_number or expr.is_Symbol:
            return expr
        size = len(expr.args) if expr.is_Add else 1
        if size > self.budget:
            self.skipped += 1
            self.largest = max(self.largest, size)
            return expr
        return collect_angle_sums(expr)

    def matrix(self, M: Any) -> Any:
        """``M`` with every entry compacted."""
        return M.applyfunc(self)

    def warn(self, what: str) -> None:
        """Warn (:class:`SimplificationSkipped`) if any entry was left expanded while deriving ``what``."""
        if self.skipped:
            warnings.warn(SimplificationSkipped(
                f"{what}: simplification skipped for size: {self.skipped} intermediate or final entr"
                f"{'y' if self.skipped == 1 else 'ies'} of up to {self.largest} terms (more than "
                f"budget={self.budget}) left expanded; the result is correct, with sums of angles not "
                "collected there (give a larger budget= to simplify them)"), stacklevel=3)


def _trig_pairs(term: Any) -> list[tuple[Any, Any, Any]]:
    """``(rest, (f, a), (g, b))`` for each pair of distinct sin/cos factors of a product ``term``."""
    factors = term.args if term.is_Mul else (term,)
    trig = [f for f in factors if isinstance(f, (sympy.sin, sympy.cos))]
    out = []
    for i, u in enumerate(trig):
        for w in trig[i + 1:]:
            if u.args[0] == w.args[0]:
                continue
            rest = sympy.Mul(*[f for f in factors if f is not u and f is not w])
            out.append((rest, u, w))
    return out


_PARTNER = {(sympy.cos, sympy.cos): (sympy.sin, sympy.sin), (sympy.sin, sympy.sin): (sympy.cos, sympy.cos),
            (sympy.sin, sympy.cos): (sympy.cos, sympy.sin), (sympy.cos, sympy.sin): (sympy.sin, sympy.cos)}


def _combine(rest_1: Any, u: Any, w: Any, rest_2: Any) -> Any:
    """``rest_1·u·w + rest_2·u'·w'`` (the partner pair) as one sine or cosine of a sum, ``rest_2 = ±rest_1``."""
    sign = 1 if rest_2 == rest_1 else -1
    if isinstance(u, sympy.cos) and isinstance(w, sympy.cos):  # cos a cos b ± sin a sin b = cos(a ∓ b)
        return rest_1 * sympy.cos(u.args[0] - sign * w.args[0])
    if isinstance(u, sympy.sin) and isinstance(w, sympy.sin):  # sin a sin b ± cos a cos b = ±cos(a ∓ b)
        return sign * rest_1 * sympy.cos(u.args[0] - sign * w.args[0])
    if isinstance(u, sympy.sin):  # sin a cos b ± cos a sin b = sin(a ± b)
        return rest_1 * sympy.sin(u.args[0] + sign * w.args[0])
    return sign * rest_1 * sympy.sin(u.args[0] + sign * w.args[0])  # cos a sin b ± sin a cos b = ±sin(a ± b)


def _pythagoras(terms: list[Any], k: int, squares: dict[Any, int]) -> bool:
    """Replace ``terms[k] = r·sin(a)²`` and an earlier ``r·cos(a)²`` (or the other way round) by ``r``;
    else record ``terms[k]``'s squares in ``squares`` and return False."""
    term = terms[k]
    for f in sympy.Mul.make_args(term):
        if not (f.is_Pow and isinstance(f.base, (sympy.sin, sympy.cos)) and f.exp.is_Integer and f.exp >= 2):
            continue
        rest, kind = term / f.base**2, type(f.base)
        other = squares.get((rest, sympy.cos if kind is sympy.sin else sympy.sin, f.base.args[0]))
        if other is not None and terms[other] is not None:
            terms[k], terms[other] = rest, None
            return True
        squares.setdefault((rest, kind, f.base.args[0]), k)
    return False


def collect_angle_sums(expr: Any) -> Any:
    """An expanded sum with its pairs ``cos a cos b ∓ sin a sin b`` and ``sin a cos b ± cos a sin b`` collected
    into ``cos(a ± b)``, ``sin(a ± b)``, repeatedly (module docstring); other expressions unchanged."""
    if not expr.is_Add:
        return expr
    terms = list(expr.args)
    changed = True
    while changed:
        changed = False
        seen: dict[Any, int] = {}  # (|coefficient|, rest, {f(a), g(b)}) -> index of the term that has it
        squares: dict[Any, int] = {}  # (r, kind, a) -> index of the term r·kind(a)²
        for k, term in enumerate(terms):
            if term is None:
                continue
            if _pythagoras(terms, k, squares):
                changed = True
                break
            for rest, u, w in _trig_pairs(term):
                coeff, body = rest.as_coeff_Mul()
                partner = tuple(f(x.args[0]) for f, x in zip(_PARTNER[(type(u), type(w))], (u, w)))
                other = seen.get((abs(coeff), body, frozenset(partner)))
                if other is not None and terms[other] is not None:
                    rest_2 = terms[other] / (partner[0] * partner[1])
                    terms[k], terms[other] = _combine(rest, u, w, rest_2), None
                    changed = True
                    break
                seen.setdefault((abs(coeff), body, frozenset((u, w))), k)
        terms = [t for t in terms if t is not None]
    return sympy.Add(*terms)
