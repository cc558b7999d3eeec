"""The safe arithmetic of a parameter: ``+ - * / **``, parentheses, pi, sqrt, sin, cos, tan, their
inverses asin, acos, atan and atan2(y, x), and the angle units ``deg``, ``°`` and ``rad``, read by
recursive descent (never ``eval``).

``_ExpressionParser`` reads expressions from a token list; ``parser._Parser`` extends it with
blocks and stacks. An angle with an explicit unit is in radians as soon as it is read; a bare
number becomes an angle only where the block says so (``angle_value``).
"""

from __future__ import annotations

import math
import re
from typing import NamedTuple

from state.notation.lexer import (
    _HINTS,
    CONSTANTS,
    EXPRESSION_NAMES,
    FUNCTIONS,
    INVERSE_FUNCTIONS,
    NOT_FINITE_NAMES,
    UNITS,
    _describe,
    _Tok,
    _tokenize,
)
from state.notation.messages import NotationError, _decimal_hint, _suggest, _t
from state.notation.numbers import _short
from state.notation.registry import KINDS

ANGLE_UNITS = ("deg", "rad")


class _Value(NamedTuple):
    v: float
    unit: bool  # carries an explicit angle unit (value already in radians)
    unit_col: int | None


class _Arg(NamedTuple):
    value: _Value
    text: str
    col: int
    mentions_pi: bool


class _ExpressionParser:
    """Recursive descent over the tokens of ``text``; every error names its column."""

    def __init__(self, text: str, angle_unit: str):
        if angle_unit not in ANGLE_UNITS:
            raise ValueError(f"angle_unit must be 'deg' or 'rad', not {angle_unit!r}")
        self.text = text
        self.angle_unit = angle_unit
        self.toks = _tokenize(text)
        self.pos = 0
        self.pi_seen = False
        self.last_end = 1

    # -- token access --

    @property
    def tok(self) -> _Tok:
        tok = self.toks[self.pos]
        if tok.kind == "bad":
            hint = _HINTS.get(tok.text)
            if hint:
                raise NotationError.build(
                    tok.col, "unexpected character '{char}'; {hint}", char=tok.text, hint=hint
                )
            raise NotationError.build(tok.col, "unexpected character '{char}'", char=tok.text)
        return tok

    def advance(self) -> _Tok:
        tok = self.tok
        if tok.kind != "end":
            self.pos += 1
            self.last_end = tok.end
        return tok

    def at(self, kind: str, text: str | None = None) -> bool:
        tok = self.tok
        return tok.kind == kind and (text is None or tok.text == text)

    # -- expressions --

    def expression(self) -> _Value:
        left = self.term()
        while self.at("op", "+") or self.at("op", "-"):
            op = self.advance()
            right = self.term()
            if left.unit != right.unit:
                raise NotationError.build(
                    op.col,
                    "'{op}' mixes an angle with a unit and a plain number; "
                    "give both sides a unit (for example pi/2 rad + 10deg)",
                    op=op.text,
                )
            v = left.v + right.v if op.text == "+" else left.v - right.v
            left = _Value(self.finite(v, op), left.unit, left.unit_col or right.unit_col)
        return left

    def term(self) -> _Value:
        left = self.unary()
        while self.at("op", "*") or self.at("op", "/"):
            op = self.advance()
            right = self.unary()
            if op.text == "*":
                if left.unit and right.unit:
                    raise NotationError(op.col, "cannot multiply an angle by an angle")
                v = left.v * right.v
            else:
                if right.unit:
                    raise NotationError(op.col, "cannot divide by an angle with a unit")
                if right.v == 0:
                    if left.v == 0:
                        raise NotationError(op.col, "0/0 is not a number (NaN)")
                    raise NotationError(op.col, "division by zero: the value would be infinite")
                v = left.v / right.v
            unit = left.unit or right.unit
            left = _Value(self.finite(v, op), unit, left.unit_col or right.unit_col)
        return left

    def unary(self) -> _Value:
        if self.at("op", "-") or self.at("op", "+"):
            op = self.advance()
            val = self.unary()
            return val._replace(v=-val.v) if op.text == "-" else val
        return self.power()

    def power(self) -> _Value:
        base = self.postfix()
        if self.at("op", "**"):
            op = self.advance()
            exp = self.unary()
            if base.unit or exp.unit:
                raise NotationError(op.col, "an angle with a unit cannot be used in a power")
            try:
                v = math.pow(base.v, exp.v)
            except OverflowError:
                raise NotationError(op.col, "the power is too large: infinite") from None
            except ValueError:
                if base.v == 0:
                    raise NotationError(
                        op.col, "0 to a negative power is a division by zero (infinite)"
                    ) from None
                raise NotationError(
                    op.col,
                    "a negative number to a fractional power is not a real number (NaN)",
                ) from None
            return _Value(self.finite(v, op), False, None)
        return base

    def postfix(self) -> _Value:
        val = self.primary()
        while True:
            tok = self.tok
            is_unit = tok.text in UNITS if tok.kind == "name" else tok.text == "°"
            if tok.kind == "name" and not is_unit and tok.col == self.last_end:
                if tok.text in FUNCTIONS:
                    raise NotationError.build(
                        tok.col,
                        "write * between a number and {name}, e.g. 2*{name}(x)",
                        name=tok.text,
                    )
                # Glued to the number ("90degrees"), so it was meant as a unit.
                hint = _suggest(tok.text, UNITS)
                if hint:
                    raise NotationError.build(
                        tok.col,
                        "unknown unit '{unit}'; did you mean {hint}?",
                        unit=tok.text,
                        hint=hint,
                    )
                raise NotationError.build(
                    tok.col, "unknown unit '{unit}'; the units are deg, ° and rad", unit=tok.text
                )
            if not (is_unit and tok.kind in ("name", "op")):
                return val
            self.advance()
            if val.unit:
                raise NotationError.build(
                    tok.col, "a second unit '{unit}'; the value has one", unit=tok.text
                )
            v = val.v if tok.text == "rad" else math.radians(val.v)
            val = _Value(v, True, tok.col)

    def primary(self) -> _Value:
        tok = self.tok
        if tok.kind == "num":
            self.advance()
            v = float(tok.text)
            if not math.isfinite(v):
                raise NotationError.build(
                    tok.col, "the number {number} is too large (infinite)", number=tok.text
                )
            nxt = self.tok
            # "2pi" and "2π" are how students write it; allow that one implicit product.
            if nxt.kind == "name" and nxt.text in CONSTANTS:
                self.advance()
                self.pi_seen = True
                v *= math.pi
            return _Value(v, False, None)
        if tok.kind == "name":
            name = tok.text
            if name in CONSTANTS:
                self.advance()
                self.pi_seen = True
                return _Value(math.pi, False, None)
            if name in FUNCTIONS:
                self.advance()
                if not self.at("op", "("):
                    raise NotationError.build(self.tok.col, "expected '(' after {name}", name=name)
                self.advance()
                args = [self.expression()]
                if name == "atan2":
                    if not self.at("op", ","):
                        raise NotationError.build(
                            self.tok.col,
                            "atan2 takes two numbers, atan2(y, x); expected ',' after y, "
                            "found {found}",
                            found=_describe(self.tok),
                        )
                    self.advance()
                    args.append(self.expression())
                if not self.at("op", ")"):
                    raise NotationError.build(
                        self.tok.col,
                        "expected ')' to close {name}( at column {column}, found {found}",
                        name=name,
                        column=tok.col,
                        found=_describe(self.tok),
                    )
                self.advance()
                return self.function(name, args, tok)
            if name in UNITS:
                raise NotationError.build(
                    tok.col, "the unit '{unit}' must follow a number", unit=name
                )
            if name in KINDS:
                raise NotationError.build(
                    tok.col, "expected a number, found the block name {kind}", kind=name
                )
            if name.lower() in NOT_FINITE_NAMES:
                raise NotationError.build(
                    tok.col,
                    "'{name}' is not allowed: NaN and infinity are not numbers here; give a "
                    "finite number",
                    name=name,
                )
            hint = _suggest(name, EXPRESSION_NAMES)
            if hint:
                raise NotationError.build(
                    tok.col, "unknown name '{name}'; did you mean {hint}?", name=name, hint=hint
                )
            raise NotationError.build(
                tok.col,
                "unknown name '{name}'; numbers may use pi, π, sqrt, sin, cos, tan, asin, "
                "acos, atan, atan2",
                name=name,
            )
        if tok.kind == "op" and tok.text == "(":
            self.advance()
            val = self.expression()
            if not self.at("op", ")"):
                raise NotationError.build(
                    self.tok.col,
                    "expected ')' to close the '(' at column {column}, found {found}",
                    column=tok.col,
                    found=_describe(self.tok),
                )
            self.advance()
            return val
        if tok.kind == "op" and tok.text == "°":
            raise NotationError.build(tok.col, "the unit '{unit}' must follow a number", unit="°")
        raise NotationError.build(tok.col, "expected a number, found {found}", found=_describe(tok))

    def function(self, name: str, args: list[_Value], tok: _Tok) -> _Value:
        arg = args[0]
        if name == "sqrt":
            if arg.unit:
                raise NotationError(tok.col, "sqrt of an angle with a unit")
            if arg.v < 0:
                raise NotationError.build(
                    tok.col,
                    "sqrt of a negative number ({number}) is not a real number (NaN)",
                    number=_short(arg.v),
                )
            return _Value(math.sqrt(arg.v), False, None)
        if name in INVERSE_FUNCTIONS:
            # An inverse function takes a plain number (a ratio, a cosine) and gives an angle
            # in radians: the argument it stands in is read in radians, as with pi.
            if any(a.unit for a in args):
                raise NotationError.build(
                    tok.col,
                    "{name} takes a plain number, not an angle with a unit; it gives the "
                    "angle (in radians)",
                    name=name,
                )
            if name in ("asin", "acos") and not -1 <= arg.v <= 1:
                raise NotationError.build(
                    tok.col,
                    "{name} of {number} is not a real number (NaN): its argument must lie "
                    "between -1 and 1",
                    name=name,
                    number=_short(arg.v),
                )
            self.pi_seen = True
            if name == "atan2":
                v = math.atan2(arg.v, args[1].v)
            else:
                v = {"asin": math.asin, "acos": math.acos, "atan": math.atan}[name](arg.v)
            return _Value(v, False, None)
        # sin, cos and tan read radians; an argument with a unit is already in radians.
        v = {"sin": math.sin, "cos": math.cos, "tan": math.tan}[name](arg.v)
        return _Value(self.finite(v, tok), False, None)

    def finite(self, v: float, tok: _Tok) -> float:
        if math.isnan(v):
            raise NotationError.build(
                tok.col, "the value at '{op}' is not a number (NaN)", op=tok.text
            )
        if math.isinf(v):
            raise NotationError.build(
                tok.col, "the value at '{op}' is too large (infinite)", op=tok.text
            )
        return v

    def argument(self) -> _Arg:
        start = self.tok
        self.pi_seen = False
        val = self.expression()
        text = self.text[start.col - 1 : self.last_end - 1].strip()
        return _Arg(val, text, start.col, self.pi_seen)

    def angle_value(self, arg: _Arg) -> float:
        if arg.value.unit or arg.mentions_pi or self.angle_unit == "rad":
            return arg.value.v
        return math.radians(arg.value.v)


def _too_deep(text: str) -> NotationError:
    return NotationError(1, "the expression is nested too deeply to read; simplify it")


def evaluate_expression(text: str, angle: bool = False, angle_unit: str = "deg") -> float:
    """The value of one parameter expression; for an angle, in radians."""
    try:
        return _evaluate_expression(text, angle, angle_unit)
    except RecursionError:
        # Thousands of nested brackets or signs exhaust Python's stack in the recursive
        # descent; that is bad input like any other, not a crash.
        raise _too_deep(text) from None


def _evaluate_expression(text: str, angle: bool, angle_unit: str) -> float:
    p = _ExpressionParser(text, angle_unit)
    if p.at("end"):
        raise NotationError(p.tok.col, "expected a number, found nothing")
    arg = p.argument()
    if not p.at("end"):
        if p.at("op", "^"):
            raise NotationError(p.tok.col, "use ** for powers")
        message = _t("unexpected {found} after the expression", found=_describe(p.tok))
        after = p.toks[p.pos + 1]
        if (
            p.at("op", ",")
            and re.fullmatch(r"[+-]?\d+", arg.text)
            and after.kind == "num"
            and after.col == p.tok.end
            and re.fullmatch(r"\d+", after.text)
            and p.toks[p.pos + 2].kind == "end"
        ):
            # "1,5" typed into a parameter field: the Czech decimal comma.
            message = _decimal_hint(message, [f"{arg.text}.{after.text}"])
        raise NotationError(p.tok.col, message)
    if angle:
        return p.angle_value(arg)
    if arg.value.unit:
        raise NotationError(arg.value.unit_col, "a unit on a number that is not an angle")
    return arg.value.v


def _analyze_expr(text: str) -> _Arg | None:
    """Value, unit and pi-mention of an expression, or None when it does not parse alone."""
    try:
        p = _ExpressionParser(text, "rad")
        if p.at("end"):
            return None
        arg = p.argument()
        return arg if p.at("end") else None
    except NotationError:
        return None
