"""A small parser for transfer-function strings (:func:`parse`); :func:`fotf.fotf` calls it.

Grammar (recursive descent, no ``eval``)::

    expr    := term (("+" | "-") term)*
    term    := unary (("*" | "/") unary | primary-starting-with-s-exp-or-paren)*
    unary   := ("+" | "-") unary | power
    power   := primary (("^" | "**") unary)?        # exponent: a real constant
    primary := NUMBER | "s" | NAME | "exp" "(" expr ")" | "(" expr ")"

Juxtaposition is multiplication (``2s``, ``2 s^0.5``, ``(s+1)(s+2)``), so ``-s^2``
means ``-(s^2)`` and ``s^-0.5`` is allowed. ``exp(arg)`` is a delay: ``arg`` must
be ``-tau*s`` with ``tau >= 0``. A ``NAME`` other than ``s`` and ``exp`` is a
named parameter: :func:`parse` substitutes its value from ``params`` (anywhere a
number may stand: a gain, an exponent, a delay). The two-line output of ``str(G)`` (numerator,
a line of dashes with an optional ``exp(-tau*s) *`` prefix, denominator) is read
back as well.
"""

from __future__ import annotations

import math
import numbers
import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from .config import get_default, register_default
from .core import FOTF

#: deepest nesting of parentheses, exp(...) and unary signs the parser accepts
register_default("parse.max_depth", 100)

__all__ = ["FOTFParseError", "parse"]


class FOTFParseError(ValueError):
    """A transfer-function string could not be parsed.

    Parameters
    ----------
    message : str
        What went wrong.
    text : str
        The text that was parsed.
    position : int
        Index of the offending character in `text`.

    Attributes
    ----------
    text : str
        The text that was parsed.
    position : int
        Index of the offending character (0-based).

    Examples
    --------
    >>> from fotf import fotf, FOTFParseError
    >>> try:
    ...     fotf("1/(s^0.5 + x)")
    ... except FOTFParseError as err:
    ...     print(err.position)
    11
    """

    def __init__(self, message: str, text: str, position: int) -> None:
        self.text = text
        self.position = position
        self.message = message
        super().__init__(f"{message} at position {position}:\n  {text}\n  {' ' * position}^")


@dataclass(frozen=True)
class _Token:
    kind: str  # "num", "name", "op", "end"
    text: str
    pos: int


_NUMBER = re.compile(r"(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")
_NAME = re.compile(r"[A-Za-z_][A-Za-z_0-9]*")
_OPS = ("**", "+", "-", "*", "/", "^", "(", ")")


def _tokenise(text: str) -> list[_Token]:
    tokens: list[_Token] = []
    i = 0
    while i < len(text):
        ch = text[i]
        if ch.isspace():
            i += 1
            continue
        m = _NUMBER.match(text, i)
        if m:
            tokens.append(_Token("num", m.group(), i))
            i = m.end()
            continue
        m = _NAME.match(text, i)
        if m:
            tokens.append(_Token("name", m.group(), i))
            i = m.end()
            continue
        for op in _OPS:
            if text.startswith(op, i):
                tokens.append(_Token("op", op, i))
                i += len(op)
                break
        else:
            raise FOTFParseError(
                f"unexpected character {ch!r} (allowed: numbers, s, exp, + - * / ^ ** ( ))",
                text,
                i,
            )
    tokens.append(_Token("end", "", len(text)))
    return tokens


_ONE = FOTF([1.0], [0.0], [1.0], [0.0])
_S = FOTF([1.0], [1.0], [1.0], [0.0])


#: the names the grammar itself uses
_RESERVED = frozenset({"s", "exp"})


def _names(text: str) -> list[str]:
    """The parameter names in `text` (names other than ``s`` and ``exp``), first use first."""
    seen: dict[str, None] = {}
    for tok in _tokenise(_join_fraction(text)):
        if tok.kind == "name" and tok.text not in _RESERVED:
            seen.setdefault(tok.text)
    return list(seen)


def _check_params(params: Any) -> dict[str, float]:
    """`params` as ``{name: finite float}`` with names the tokeniser reads as one name."""
    if not isinstance(params, Mapping):
        raise TypeError(f"params must be a mapping name -> value, got {type(params).__name__}")
    out: dict[str, float] = {}
    for name, value in params.items():
        if not (isinstance(name, str) and _NAME.fullmatch(name)) or name in _RESERVED:
            raise ValueError(
                f"params: {name!r} is not a parameter name (a letter or _ then letters, digits "
                "or _; not 's' or 'exp')"
            )
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise TypeError(f"params[{name!r}] must be a real number, got {value!r}")
        if not math.isfinite(value):
            raise ValueError(f"params[{name!r}] must be finite, got {value}")
        out[name] = float(value)
    return out


class _Parser:
    def __init__(self, text: str, params: Mapping[str, float]) -> None:
        self.text = text
        self.params = params
        self.tokens = _tokenise(text)
        self.i = 0
        self.depth = 0
        self.max_depth = int(get_default("parse.max_depth"))

    def nested(self, tok: _Token) -> None:
        """Enter one level of nesting at `tok` (parenthesis, exp, sign or exponent)."""
        self.depth += 1
        if self.depth > self.max_depth:
            raise self.error(
                f"nesting deeper than {self.max_depth} levels (parentheses, exp(...), signs "
                "and exponents; the limit is fotf.config 'parse.max_depth')",
                tok.pos,
            )

    # token helpers
    def peek(self) -> _Token:
        return self.tokens[self.i]

    def take(self) -> _Token:
        tok = self.tokens[self.i]
        self.i += 1
        return tok

    def error(self, message: str, pos: int) -> FOTFParseError:
        return FOTFParseError(message, self.text, pos)

    def expect(self, op: str) -> _Token:
        tok = self.peek()
        if tok.kind != "op" or tok.text != op:
            found = "end of input" if tok.kind == "end" else repr(tok.text)
            raise self.error(f"expected {op!r}, found {found}", tok.pos)
        return self.take()

    def apply(self, func: Any, pos: int) -> FOTF:
        """Run an arithmetic step, turning its errors into parse errors at `pos`."""
        try:
            return func()
        except (ValueError, ZeroDivisionError) as err:
            raise self.error(str(err), pos) from err

    # grammar
    def parse(self) -> FOTF:
        value = self.expr()
        tok = self.peek()
        if tok.kind != "end":
            raise self.error(f"unexpected {tok.text!r} after a complete expression", tok.pos)
        return value

    def expr(self) -> FOTF:
        value = self.term()
        while (tok := self.peek()).kind == "op" and tok.text in "+-":
            self.take()
            rhs = self.term()
            if tok.text == "+":
                value = self.apply(lambda a=value, b=rhs: a + b, tok.pos)
            else:
                value = self.apply(lambda a=value, b=rhs: a - b, tok.pos)
        return value

    def term(self) -> FOTF:
        value = self.unary()
        while True:
            tok = self.peek()
            if tok.kind == "op" and tok.text in ("*", "/"):
                self.take()
                rhs = self.unary()
                if tok.text == "*":
                    value = self.apply(lambda a=value, b=rhs: a * b, tok.pos)
                else:
                    value = self.apply(lambda a=value, b=rhs: a / b, tok.pos)
            elif tok.kind == "name" or (tok.kind == "op" and tok.text == "("):
                rhs = self.power()  # implicit multiplication: 2s, (s+1)(s+2)
                value = self.apply(lambda a=value, b=rhs: a * b, tok.pos)
            else:
                return value

    def unary(self) -> FOTF:
        tok = self.peek()
        if tok.kind == "op" and tok.text in "+-":
            self.take()
            self.nested(tok)
            operand = self.unary()
            self.depth -= 1
            return -operand if tok.text == "-" else operand
        return self.power()

    def power(self) -> FOTF:
        base = self.primary()
        tok = self.peek()
        if tok.kind == "op" and tok.text in ("^", "**"):
            self.take()
            exp_pos = self.peek().pos
            self.nested(tok)
            exponent = self.unary()
            self.depth -= 1
            if not exponent.is_static():
                raise self.error(
                    "the exponent must be a real constant (no s, no exp)", exp_pos
                )
            alpha = exponent.dcgain()
            return self.apply(lambda: base**alpha, tok.pos)
        return base

    def primary(self) -> FOTF:
        tok = self.take()
        if tok.kind == "num":
            value = float(tok.text)
            if not math.isfinite(value):
                raise self.error(f"number {tok.text!r} overflows a float (max ~1.8e308)", tok.pos)
            return FOTF([value], [0.0], [1.0], [0.0])
        if tok.kind == "name":
            if tok.text == "s":
                return _S
            if tok.text == "exp":
                self.expect("(")
                self.nested(tok)
                arg_pos = self.peek().pos
                arg = self.expr()
                self.expect(")")
                self.depth -= 1
                return self.delay_factor(arg, arg_pos)
            if tok.text in self.params:
                return FOTF([self.params[tok.text]], [0.0], [1.0], [0.0])
            allowed = "the variable 's' and 'exp'"
            if self.params:
                allowed = f"the variable 's', 'exp' and the parameters {', '.join(self.params)}"
            raise self.error(f"unknown name {tok.text!r} (allowed: {allowed})", tok.pos)
        if tok.kind == "op" and tok.text == "(":
            self.nested(tok)
            value = self.expr()
            self.expect(")")
            self.depth -= 1
            return value
        found = "end of input" if tok.kind == "end" else repr(tok.text)
        raise self.error(f"expected a number, 's', 'exp(' or '(', found {found}", tok.pos)

    def delay_factor(self, arg: FOTF, pos: int) -> FOTF:
        if arg.is_zero():
            return _ONE
        ok = (
            arg.delay == 0.0
            and arg.num.size == 1
            and arg.den.size == 1
            and arg.num_orders[0] == 1.0
            and arg.den_orders[0] == 0.0
            and arg.num[0] / arg.den[0] <= 0
        )
        if not ok:
            raise self.error("the argument of exp must be -tau*s with tau >= 0", pos)
        return FOTF([1.0], [0.0], [1.0], [0.0], delay=float(-arg.num[0] / arg.den[0]))


_DASHES = re.compile(r"^(.*?)-+\s*$")


def _join_fraction(text: str) -> str:
    """Turn the three-line layout of ``str(G)`` into ``prefix (num)/(den)``."""
    if "\n" not in text:
        return text
    lines = [ln for ln in text.splitlines() if ln.strip()]
    if len(lines) == 3:
        m = _DASHES.match(lines[1].strip())
        if m:
            prefix = m.group(1).strip()
            if prefix == "" or prefix.endswith("*"):
                return f"{prefix} ({lines[0].strip()}) / ({lines[2].strip()})".strip()
    return " ".join(ln.strip() for ln in lines)


def parse(text: str, params: Mapping[str, float] | None = None) -> FOTF:
    """Parse a transfer-function string into an :class:`FOTF`.

    Parameters
    ----------
    text : str
        E.g. ``"(s^0.5+1)/(2s^1.3+0.5)"``, ``"1/(0.8*s**2.2 + 0.5*s**0.9 + 1)"``,
        ``"exp(-0.5*s)/(s^0.5 + 1)"``, or the two-line output of ``str(G)``.
    params : mapping of str to float, optional
        Values of named parameters in `text` (e.g. ``{"K": 2, "a": 0.5}`` for
        ``"K*s^a/(s^a + 1)"``): each name is read as its number wherever it stands.
        Names are letters, digits and ``_`` (not starting with a digit), other than
        ``s`` and ``exp``; values are finite reals. The text is never evaluated.

    Returns
    -------
    FOTF
        The normalised system.

    Raises
    ------
    FOTFParseError
        (a ``ValueError``) with the position of the offending character and a caret
        line under the text; also for nesting (parentheses, ``exp(...)``, signs and
        exponents) deeper than the default ``"parse.max_depth"`` (100), and for
        coefficients that leave double precision (``1e200*1e200``).

    Examples
    --------
    >>> from fotf import parse
    >>> G = parse("2s^0.5/(s^1.5 + 1)")
    >>> G.num.tolist(), G.num_orders.tolist()
    ([2.0], [0.5])
    >>> print(parse("K*exp(-T*s)/(s^a + 1)", params={"K": 2, "T": 0.1, "a": 0.5}))
                  2
    exp(-0.1*s) * ---------
                  s^0.5 + 1
    """
    if not isinstance(text, str):
        raise TypeError(f"text must be a string, got {type(text).__name__}")
    values = _check_params({} if params is None else params)
    joined = _join_fraction(text)
    if not joined.strip():
        raise FOTFParseError("empty expression", joined, 0)
    return _Parser(joined, values).parse()
