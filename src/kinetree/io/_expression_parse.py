"""Read the lecture's products of elementary transforms: ``Rz(θ1) Tz(−L) Rx(θ2) …`` → factors → robot.

A small recursive-descent parser over a tokenizer (no ``eval``). Grammar, whitespace free between tokens::

    product := factor (("*" | "·")? factor)*
    factor  := ("Rx" | "Ry" | "Rz" | "Tx" | "Ty" | "Tz") "(" sum ")"
    sum     := term (("+" | "-" | "−") term)*
    term    := unary (("*" | "·" | "/") unary)*
    unary   := ("+" | "-" | "−") unary | atom
    atom    := NUMBER NAME? | NAME | "(" sum ")"        (NUMBER NAME, as in 3π, multiplies)

A NAME is a parameter from ``params`` (these take precedence), ``π``/``pi``, or a joint variable
``θ<n>``, ``theta<n>``, ``q<n>``, ``d<n>`` (``θ`` is normalised to ``theta``: ``θ1`` is joint ``theta1``).
An argument is ``constant + sign·variable`` with at most one variable and ``sign`` = ±1; constants are
evaluated as floats in the usual order (``π/2`` is ``math.pi / 2``); each factor also keeps its constant
as written (:data:`kinetree.io._factors.Formula`: names and π unevaluated), which the robot carries in
``robot.source_expression`` for ``kinetree.symbolic``. Folding into a robot:
:func:`kinetree.io._factors.robot_from_factors`.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, replace
from typing import Mapping, NamedTuple, Sequence

from kinetree._errors import KinetreeError, did_you_mean
from kinetree.io._factors import Factor, Formula, robot_from_factors
from kinetree.model import Robot
from kinetree.model._building import building

__all__ = ["ExpressionError", "SourceExpression", "checked_param_names", "is_joint_variable", "parse_expression",
           "robot_from_expression"]

FACTOR_NAMES = ("Rx", "Ry", "Rz", "Tx", "Ty", "Tz")
_VARIABLE = re.compile(r"(?:θ|theta|q|d)[0-9]+")
_VARIABLE_HINT = "joint variables look like θ1, theta1, q1, d1"
_VALID_FACTORS = "Rx, Ry, Rz, Tx, Ty or Tz"
_TOKEN = re.compile(r"(?P<ws>\s+)|(?P<num>(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+\-−]?[0-9]+)?)"
                    r"|(?P<name>[^\W\d]\w*)|(?P<op>[()+\-−*/·])")
_CANONICAL_OP = {"−": "-", "·": "*"}


class ExpressionError(KinetreeError, ValueError):
    """A transform expression that cannot be read: ``expression:line:column: reason``, the line, a caret.

    ``column`` is 1-based (in characters); ``line``/``column`` are 0 when the problem has no position.
    """

    def __init__(self, reason: str, text: str = "", pos: int | None = None) -> None:
        self.reason, self.text = reason, text
        if pos is None:
            self.line = self.column = 0
            super().__init__(f"expression: {reason}")
            return
        self.line = text.count("\n", 0, pos) + 1
        start = text.rfind("\n", 0, pos) + 1
        end = text.find("\n", pos)
        self.column = pos - start + 1
        shown = text[start:] if end < 0 else text[start:end]
        super().__init__(f"expression:{self.line}:{self.column}: {reason}\n  {shown}\n  {' ' * (self.column - 1)}^")


def is_joint_variable(name: str) -> bool:
    """True if ``name`` is spelled as a joint variable: ``θ<n>``, ``theta<n>``, ``q<n>`` or ``d<n>``."""
    return _VARIABLE.fullmatch(name) is not None


def _normalise(name: str) -> str:
    return "theta" + name[1:] if name.startswith("θ") else name


class _Token(NamedTuple):
    kind: str  # "num", "name", "op", "end"
    text: str  # as written
    pos: int  # 0-based index into the text

    @property
    def op(self) -> str:
        return _CANONICAL_OP.get(self.text, self.text) if self.kind == "op" else ""

    def describe(self) -> str:
        return "the end of the expression" if self.kind == "end" else repr(self.text)


def _tokenize(text: str) -> list[_Token]:
    tokens, pos = [], 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None:
            raise ExpressionError(f"unexpected character {text[pos]!r}; an expression is a product of "
                                  f"{_VALID_FACTORS} factors such as Rz(θ1) Tz(−L)", text, pos)
        if m.lastgroup != "ws":
            tokens.append(_Token(m.lastgroup or "", m.group(), pos))
        pos = m.end()
    tokens.append(_Token("end", "", len(text)))
    return tokens


@dataclass(frozen=True)
class _Linear:
    """``c + k·var`` (``var`` None: a constant); ``token`` is where the variable was written; ``formula`` is
    ``c`` as written (:data:`~kinetree.io._factors.Formula`)."""

    c: float
    k: float = 0.0
    var: str | None = None
    token: _Token = _Token("end", "", 0)
    formula: Formula = ("num", "0")


class _Parser:
    def __init__(self, text: str, params: Mapping[str, float]) -> None:
        self.text, self.params = text, params
        self.tokens = _tokenize(text)
        self.i = 0

    def fail(self, reason: str, token: _Token) -> ExpressionError:
        return ExpressionError(reason, self.text, token.pos)

    def column(self, token: _Token) -> int:
        return token.pos - self.text.rfind("\n", 0, token.pos)

    def peek(self) -> _Token:
        return self.tokens[self.i]

    def take(self) -> _Token:
        token = self.tokens[self.i]
        self.i += 1
        return token

    def product(self) -> tuple[Factor, ...]:
        if self.peek().kind == "end":
            raise self.fail(f"empty expression; expected a product of {_VALID_FACTORS} factors such as "
                            "Rz(θ1) Tz(−L)", self.peek())
        factors = [self.factor()]
        while self.peek().kind != "end":
            if self.peek().op == "*":
                separator = self.take()
                if self.peek().kind == "end":
                    raise self.fail(f"expected a factor ({_VALID_FACTORS}) after {separator.text!r}, found "
                                    "the end of the expression", self.peek())
            factors.append(self.factor())
        return tuple(factors)

    def factor(self) -> Factor:
        name = self.take()
        if name.kind != "name":
            raise self.fail(f"expected a factor ({_VALID_FACTORS}), found {name.describe()}", name)
        if name.text not in FACTOR_NAMES:
            close = [f for f in FACTOR_NAMES if f.lower() == name.text.lower()]
            hint = f" (did you mean {close[0]}?)" if close else ""
            raise self.fail(f"unknown transform {name.text!r}{hint}; valid transforms are: "
                            f"{', '.join(FACTOR_NAMES)}", name)
        opening = self.take()
        if opening.op != "(":
            raise self.fail(f"expected '(' after {name.text}, found {opening.describe()}", opening)
        if self.peek().op == ")":
            raise self.fail(f"empty argument of {name.text}(); expected a number, a parameter, π or a joint "
                            "variable, e.g. Rz(θ1), Tz(L + θ4)", self.peek())
        value = self.sum()
        closing = self.take()
        if closing.op != ")":
            raise self.fail(f"expected ')' to close the '(' at column {self.column(opening)}, found "
                            f"{closing.describe()}", closing)
        if not math.isfinite(value.c):
            raise self.fail(f"the argument of {name.text} evaluates to {value.c}, not a finite number", opening)
        if value.var is not None and value.k not in (1.0, -1.0):
            raise self.fail(f"joint variable {value.token.text!r} must enter with coefficient +1 or −1 (as in "
                            f"Rz(θ1), Rz(−θ6), Tz(L + θ4)); here its coefficient is {value.k:g}", value.token)
        sign = 1.0 if value.var is None else value.k
        return Factor(name.text[0], name.text[1], value.c + 0.0, value.var, sign,  # type: ignore[arg-type]
                      formula=value.formula)

    def sum(self) -> _Linear:
        a = self.term()
        while self.peek().op in ("+", "-"):
            op = self.take()
            b = self.term()
            if a.var is not None and b.var is not None:
                reason = (f"joint variable {b.token.text!r} appears twice in one factor" if a.var == b.var else
                          f"two joint variables in one factor ({a.token.text!r} and {b.token.text!r}); "
                          "each factor moves with one joint variable")
                raise self.fail(reason, b.token)
            s = 1.0 if op.op == "+" else -1.0
            c = a.c + b.c if s > 0 else a.c - b.c
            formula = (op.op, a.formula, b.formula)
            a = (_Linear(c, a.k, a.var, a.token, formula) if a.var is not None else
                 _Linear(c, s * b.k, b.var, b.token, formula))
        return a

    def term(self) -> _Linear:
        a = self.unary()
        while self.peek().op in ("*", "/"):
            op = self.take()
            a = self.multiply(a, self.unary(), op)
        return a

    def multiply(self, a: _Linear, b: _Linear, op: _Token) -> _Linear:
        if op.op == "/":
            if b.var is not None:
                raise self.fail(f"dividing by joint variable {b.token.text!r} is not linear; an argument "
                                "is constant ± one joint variable", op)
            if b.c == 0.0:
                raise self.fail("division by zero", op)
            return _Linear(a.c / b.c, a.k / b.c, a.var, a.token, ("/", a.formula, b.formula))
        if a.var is not None and b.var is not None:
            raise self.fail(f"product of joint variables {a.token.text!r} and {b.token.text!r} is not "
                            "linear; an argument is constant ± one joint variable", op)
        formula = ("*", a.formula, b.formula)
        if a.var is not None:
            return _Linear(a.c * b.c, a.k * b.c, a.var, a.token, formula)
        return _Linear(a.c * b.c, b.k * a.c, b.var, b.token, formula)

    def unary(self) -> _Linear:
        if self.peek().op in ("+", "-"):
            op = self.take()
            a = self.unary()
            return a if op.op == "+" else _Linear(-a.c, -a.k, a.var, a.token, ("neg", a.formula))
        return self.atom()

    def atom(self) -> _Linear:
        token = self.take()
        if token.kind == "num":
            value = _Linear(float(token.text.replace("−", "-")), formula=("num", token.text.replace("−", "-")))
            if not math.isfinite(value.c):
                raise self.fail(f"the number {token.text} is too large", token)
            after = self.peek()
            if after.kind == "name" and after.pos == token.pos + len(token.text):  # 3π, 2L
                return self.multiply(value, self.name(self.take()), token)
            return value
        if token.kind == "name":
            return self.name(token)
        if token.op == "(":
            value = self.sum()
            closing = self.take()
            if closing.op != ")":
                raise self.fail(f"expected ')' to close the '(' at column {self.column(token)}, found "
                                f"{closing.describe()}", closing)
            return value
        raise self.fail(f"expected a number, a parameter, π, a joint variable or '(', found {token.describe()}",
                        token)

    def name(self, token: _Token) -> _Linear:
        text = token.text
        if text in self.params:
            raw = self.params[text]
            try:
                value = float(raw)
            except (TypeError, ValueError):
                raise self.fail(f"parameter {text!r} = {raw!r} is not a number", token) from None
            if not math.isfinite(value):
                raise self.fail(f"parameter {text!r} = {value} is not finite", token)
            return _Linear(value, formula=("name", text))
        if text in ("π", "pi"):
            return _Linear(math.pi, formula=("pi",))
        if is_joint_variable(text):
            return _Linear(0.0, 1.0, _normalise(text), token)
        function = "functions are not supported; " if self.peek().op == "(" else ""
        known = ", ".join(self.params) or "(none)"
        raise self.fail(f"unknown name {text!r}; {function}parameters are: {known}; {_VARIABLE_HINT}"
                        + did_you_mean(text, self.params), token)


@dataclass(frozen=True)
class SourceExpression:
    """The product of elementary transforms a robot was read from (``robot.source_expression``).

    ``text`` as given; ``params``, ``(name, value)`` pairs, the named constants it uses, in order of first
    use; ``factors`` the parsed product, each constant also as written (``Factor.formula``), so that
    ``kinetree.symbolic`` can keep ``L`` a symbol where the robot's joints hold 0.5.
    """

    text: str
    params: tuple[tuple[str, float], ...]
    factors: tuple[Factor, ...]


def _names(formula: Formula | None) -> list[str]:
    """The parameter names in ``formula``, in order of appearance."""
    if formula is None or formula[0] in ("num", "pi"):
        return []
    if formula[0] == "name":
        return [str(formula[1])]
    return [n for part in formula[1:] for n in _names(part)]  # type: ignore[arg-type]


def checked_param_names(params: Mapping[str, float] | None) -> dict[str, float]:
    """A copy of ``params``; raises if a key is not a name or is reserved (π, pi, Rx … Tz)."""
    params = dict(params or {})
    for key in params:
        if not isinstance(key, str) or not key.isidentifier():
            raise ExpressionError(f"parameter name {key!r} is not a name (letters, digits, '_')")
        if key in ("π", "pi") or key in FACTOR_NAMES:
            raise ExpressionError(f"parameter name {key!r} is reserved (π, pi and the transform names)")
    return params


def parse_expression(text: str, params: Mapping[str, float] | None = None) -> tuple[Factor, ...]:
    """The factors of a product such as ``"Rz(θ1) Tz(−L) Rx(θ2)"`` with ``params={"L": 0.5}``.

    Each factor is ``R<axis>``/``T<axis>`` of ``constant + sign·variable`` (radians or metres, see
    docs/conventions.md); ``θ<n>`` is named ``theta<n>``. Raises :class:`ExpressionError` with the
    column of the bad token.
    """
    params = checked_param_names(params)
    if not isinstance(text, str):
        raise ExpressionError(f"an expression is a string, got {type(text).__name__}")
    return _Parser(text, params).product()


def robot_from_expression(text: str, params: Mapping[str, float] | None = None, *, name: str = "expression",
                          limits: Mapping[str, tuple[float, float]] | None = None,
                          link_names: Sequence[str] | None = None) -> Robot:
    """A serial robot from a product of elementary transforms (:func:`parse_expression`, then
    :func:`~kinetree.io._factors.robot_from_factors`): joints named after their variables, links
    ``base``, ``link1 … linkN`` (or ``link_names``) and a fixed ``flange`` for trailing constants.

    ``limits`` is keyed by variable (``θ1`` or ``theta1``); defaults: [−π, π] rad, [−1, 1] m. The robot
    keeps the product as written in ``robot.source_expression`` (:class:`SourceExpression`).
    """
    factors = parse_expression(text, params)
    keyed = {_normalise(k): v for k, v in (limits or {}).items()}
    robot = robot_from_factors(name, factors, limits=keyed, link_names=link_names)
    used = dict.fromkeys(n for f in factors for n in _names(f.formula))
    values = tuple((n, float(params[n])) for n in used)  # type: ignore[index]
    with building():
        return replace(robot, source_expression=SourceExpression(text, values, factors))
