"""Quaternion expressions: the language of ``app.py quat`` and of the quaternion lab's calculator.

    R(120, 1, 1, 1)                      120° about (1, 1, 1): ½ + ½i + ½j + ½k
    rotate(R(120, 1, 1, 1), V(1, 2, 3))  the vector (3, 1, 2)
    Q(1, 1, 1, 1) * conj(Q(1, 1, 1, 1))  4 (q·q* = |q|², lecture erratum 6)
    inv(Q(1, 1, 1, 1))                   ¼ - ¼i - ¼j - ¼k
    (2 + i) * (1 + 3i)                   complex numbers are the quaternions a + bi
    slerp(E(ZYX, 90, 0, 0), R(90, 1, 0, 0), 0.25)

Read without ``eval`` by the recursive-descent parser below. Numbers follow the stack
notation exactly, because every part of an expression that is only numbers (``sqrt(3)/2``,
``pi/4``, ``30deg``, ``2pi``) is handed to ``state.notation.evaluate_expression`` with its
column: the same arithmetic, the same angle rules (a bare angle in degrees, or in radians with
``angle_unit="rad"``; an angle that mentions pi in radians; a ``deg``/``°``/``rad`` suffix wins)
and the same messages. Errors are :class:`state.notation.NotationError` with a 1-based column.

Values and the rules between them:

- a **scalar** is a real number (a number expression, ``norm(q)``); it is also the quaternion
  s + 0i + 0j + 0k, so ``1 + i`` and ``2 * q`` mean what they say;
- a **vector** is a pure quaternion 0 + xi + yj + zk: ``V(x, y, z)``, ``rotate(...)``, and sums,
  differences, negatives and scalar multiples of vectors. The product of two vectors is a
  quaternion (v·u = −v⋅u + v×u);
- a **quaternion**: ``Q(w, x, y, z)``, ``R(angle, ax, ay, az)`` (axis–angle, the axis need not
  be unit), ``E(SEQ, a, b, c)`` (Euler angles, the 24 sequences named as scipy names them),
  ``i``, ``j``, ``k``, and everything else.

Where a rotation is needed (the first argument of ``rotate``, both ends of ``slerp``,
``slerp_long`` and ``nlerp``) the value must be a non-zero quaternion: a scalar or a V(...)
vector there is an error that says why (write ``Q(0, x, y, z)`` to use a vector as the half
turn it is). Where a vector is needed (the second argument of ``rotate``) a quaternion is
accepted when its real part is 0. ``*`` is the Hamilton product (or a scalar multiple); ``/``
divides by a scalar, or by a quaternion that commutes with the dividend (its vector part
parallel, as for complex numbers: ``(1 + 3i) / (2 + i)``); otherwise q·r⁻¹ and r⁻¹·q differ
and ``q / r`` would be ambiguous; ``**``
takes a whole exponent for a quaternion (``q ** -1`` is ``inv(q)``). A number right before
``pi``, ``i``, ``j`` or ``k`` multiplies it (``2pi``, ``3i``); other products need ``*``.

``rotate(q, v)`` is q·v·q* as written, not normalised: for a unit q that is the rotated v;
for any other non-zero q the result is also scaled by |q|², and a note says so (use
``rotate(normalize(q), v)``). ``slerp``, ``slerp_long`` and ``nlerp`` normalise their ends
(with a note when they were not unit); ``slerp`` and ``nlerp`` take the shortest path
(replacing r by −r when q·r < 0), ``slerp_long`` is the formula without that flip. t outside
[0, 1] extrapolates, with a note.

The public API is :func:`evaluate` (text -> :class:`Result`), :data:`FUNCTIONS` (what each name
takes, for help and completion), :class:`Result` and :class:`Note`.
"""

from __future__ import annotations

import difflib
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from state import i18n
from state.i18n import N_
from state.notation import SEQUENCES, NotationError, evaluate_expression, parse_block
from transforms import euler, quaternion
from transforms.errors import TransformError

__all__ = [
    "FUNCTIONS",
    "UNIT_TOL",
    "FunctionSpec",
    "Note",
    "Result",
    "evaluate",
    "locate",
]

#: How far |q| may be from 1 for the result to count as a unit quaternion (a rotation).
UNIT_TOL = 1e-9
# Below this relative size the real part of a quaternion counts as 0 where a vector is needed
# (rounding in q·v·q* leaves about 1e-16 behind).
_PURE_TOL = 1e-12


@dataclass(frozen=True)
class FunctionSpec:
    """A name of the language that is called: its parameters and a one-line English summary
    (``tr(spec.summary)`` is the summary in the interface language)."""

    name: str
    params: tuple[str, ...]
    summary: str

    @property
    def signature(self) -> str:
        return f"{self.name}({', '.join(self.params)})"


_SPECS = (
    ("Q", ("w", "x", "y", "z"), N_("the quaternion w + xi + yj + zk")),
    ("R", ("angle", "ax", "ay", "az"), N_("the rotation by angle about the axis (ax, ay, az)")),
    (
        "E",
        ("SEQ", "a", "b", "c"),
        N_("the rotation of the Euler angles a, b, c in the sequence SEQ"),
    ),
    ("V", ("x", "y", "z"), N_("the vector (x, y, z) as the pure quaternion xi + yj + zk")),
    ("conj", ("q",), N_("the conjugate q* = w − xi − yj − zk")),
    ("inv", ("q",), N_("the inverse q⁻¹ = q* / |q|²")),
    ("norm", ("q",), N_("the length |q| (a number)")),
    ("normalize", ("q",), N_("q / |q|, the unit quaternion in the same direction")),
    ("rotate", ("q", "v"), N_("q·v·q*: the vector v rotated by q (also scaled by |q|²)")),
    ("slerp", ("q", "r", "t"), N_("spherical interpolation from q to r, the short way")),
    ("slerp_long", ("q", "r", "t"), N_("the slerp formula without the sign flip")),
    ("nlerp", ("q", "r", "t"), N_("normalize((1 − t)·q + t·r), the short way")),
    ("sqrt", ("x",), N_("the square root of a number")),
    ("sin", ("x",), N_("the sine of a number (radians, or with a unit)")),
    ("cos", ("x",), N_("the cosine of a number (radians, or with a unit)")),
    ("tan", ("x",), N_("the tangent of a number (radians, or with a unit)")),
)

#: Every name that is called, in the order of the help text.
FUNCTIONS: dict[str, FunctionSpec] = {name: FunctionSpec(name, p, s) for name, p, s in _SPECS}

_CONSTANTS = {"i": (0.0, 1.0, 0.0, 0.0), "j": (0.0, 0.0, 1.0, 0.0), "k": (0.0, 0.0, 0.0, 1.0)}
_NUMBER_FUNCTIONS = ("sqrt", "sin", "cos", "tan")
_PI = ("pi", "π")
_UNITS = ("deg", "rad")
_BUILTIN_NAMES = (*FUNCTIONS, *_CONSTANTS, *_PI, *_UNITS)
# What students type for numbers that are not numbers.
_NOT_FINITE = ("nan", "NaN", "inf", "Inf", "infinity", "Infinity", "∞")


# ---- results ---------------------------------------------------------------------------------


class Note(NamedTuple):
    """Something true about the result that a student should know ("t > 1 extrapolates").

    ``message`` is English; ``str(note)`` is in the interface language.
    """

    template: str
    fields: tuple[tuple[str, str], ...] = ()

    @property
    def message(self) -> str:
        return self.template.format(**dict(self.fields))

    def __str__(self) -> str:
        return i18n.tr(self.template, **dict(self.fields))


@dataclass(frozen=True, eq=False)
class Result:
    """The value of an expression.

    ``kind`` is ``"scalar"``, ``"vector"`` or ``"quaternion"``; ``value`` is always the
    quaternion (w, x, y, z) (a scalar s is (s, 0, 0, 0), a vector (0, x, y, z)). ``notes`` says
    what the student should know about how it was computed.
    """

    kind: str
    value: np.ndarray
    notes: tuple[Note, ...] = ()

    @property
    def scalar(self) -> float | None:
        return float(self.value[0]) if self.kind == "scalar" else None

    @property
    def vector(self) -> np.ndarray | None:
        return self.value[1:].copy() if self.kind == "vector" else None

    @property
    def quaternion(self) -> np.ndarray:
        return self.value.copy()

    @property
    def norm(self) -> float:
        return quaternion.norm(self.value)

    @property
    def is_rotation(self) -> bool:
        """A quaternion (not a scalar or vector result) of length 1 within :data:`UNIT_TOL`."""
        return self.kind == "quaternion" and abs(self.norm - 1.0) <= UNIT_TOL

    def axis_angle(self) -> tuple[np.ndarray, float] | None:
        """(unit axis, angle in [0, π]) of a rotation, or None (see :attr:`is_rotation`).

        q and −q are the same rotation: for w < 0 this is the axis and angle of −q.
        """
        return quaternion.to_axis_angle(self.value) if self.is_rotation else None

    def matrix(self) -> np.ndarray | None:
        """The 3x3 rotation matrix (column vectors) of a rotation, or None."""
        return quaternion.to_matrix(self.value) if self.is_rotation else None


class _Val(NamedTuple):
    kind: str  # "scalar", "vector", "quaternion"
    q: np.ndarray


def _scalar(x: float) -> _Val:
    return _Val("scalar", np.array([float(x), 0.0, 0.0, 0.0]))


# ---- the tokenizer ---------------------------------------------------------------------------


class _Tok(NamedTuple):
    kind: str  # "num", "name", "op", "end", "bad"
    text: str
    col: int  # 1-based
    end: int  # 1-based column just after the token


# The same numbers and names as the stack notation reads.
_NUMBER = re.compile(r"(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")
_NAME = re.compile(r"[^\W\d]\w*")
_OPS = ("**", "+", "-", "*", "/", "(", ")", ",", "°")
# One character for one: the columns of the normalised text are those of the input.
_ALIASES = str.maketrans({"−": "-", "·": "*", "⋅": "*", "∙": "*"})


_HINTS = {
    "×": N_("write * for the product (of numbers, or the Hamilton product of quaternions)"),
    "÷": N_("use / for division"),
    "[": N_("use ( ) around arguments"),
    "]": N_("use ( ) around arguments"),
    ";": N_("separate arguments with ','"),
    "^": N_("use ** for powers"),
}


def _tokenize(text: str) -> list[_Tok]:
    toks: list[_Tok] = []
    i, n = 0, len(text)
    while i < n:
        ch = text[i]
        if ch.isspace():
            i += 1
            continue
        col = i + 1
        for kind, pattern in (("num", _NUMBER), ("name", _NAME)):
            m = pattern.match(text, i)
            if m:
                toks.append(_Tok(kind, m.group(), col, m.end() + 1))
                i = m.end()
                break
        else:
            if text.startswith("⁻¹", i):
                toks.append(_Tok("bad", "⁻¹", col, col + 2))
                i += 2
                continue
            for op in _OPS:
                if text.startswith(op, i):
                    toks.append(_Tok("op", op, col, col + len(op)))
                    i += len(op)
                    break
            else:
                toks.append(_Tok("bad", ch, col, col + 1))
                i += 1
    toks.append(_Tok("end", "", n + 1, n + 1))
    return toks


class _Words(NamedTuple):
    """English words inside a message, in Czech when the message is shown in Czech."""

    text: str

    def localized(self, lang: str = "en") -> str:
        return i18n.tr_lang(lang, self.text)

    def __str__(self) -> str:
        return self.text


def _describe(tok: _Tok) -> str | _Words:
    return _Words(N_("the end of the text")) if tok.kind == "end" else f"'{tok.text}'"


# ---- the syntax tree -------------------------------------------------------------------------


class _Node(NamedTuple):
    op: str  # "num" (only numbers: read by the notation), "const", "name", "neg", "add", ...
    start: int  # column of the first character
    end: int  # column just after the last character
    col: int  # the column an error about this node names (the operator, the function)
    args: tuple = ()
    name: str = ""
    arg_texts: tuple[str, ...] = ()  # for calls: each argument as typed (decimal-comma hint)
    gaps: tuple[str, ...] = ()  # for calls: the text between consecutive arguments


def _num(start: int, end: int) -> _Node:
    return _Node("num", start, end, start)


class _Parser:
    def __init__(self, text: str, names: Mapping[str, _Val]):
        self.text = text
        self.names = names
        self.toks = _tokenize(text)
        self.pos = 0

    # -- tokens --

    @property
    def tok(self) -> _Tok:
        tok = self.toks[self.pos]
        if tok.kind == "bad":
            if tok.text == "⁻¹":
                raise NotationError.build(
                    tok.col,
                    "unexpected character '{char}'; {hint}",
                    char=tok.text,
                    hint=_Words(N_("write inv(q) for the inverse q⁻¹")),
                )
            hint = _HINTS.get(tok.text)
            if hint:
                raise NotationError.build(
                    tok.col,
                    "unexpected character '{char}'; {hint}",
                    char=tok.text,
                    hint=_Words(hint),
                )
            raise NotationError.build(tok.col, "unexpected character '{char}'", char=tok.text)
        return tok

    def advance(self) -> _Tok:
        tok = self.tok
        if tok.kind != "end":
            self.pos += 1
        return tok

    def at(self, kind: str, text: str | None = None) -> bool:
        tok = self.tok
        return tok.kind == kind and (text is None or tok.text == text)

    # -- grammar (the notation's precedence: + - < * / < unary < ** < units) --

    def whole(self) -> _Node:
        if self.at("end"):
            raise NotationError.build(self.tok.col, "expected an expression, found nothing")
        node = self.expression()
        if not self.at("end"):
            self.trailing(node)
        return node

    def trailing(self, node: _Node):
        tok = self.tok
        message = NotationError.build(
            tok.col, "unexpected {found} after the expression", found=_describe(tok)
        )
        after = self.toks[self.pos + 1]
        typed = self.text[node.start - 1 : node.end - 1]
        if (
            tok.text == ","
            and re.fullmatch(r"[+-]?\d+", typed)
            and after.kind == "num"
            and after.col == tok.end
            and re.fullmatch(r"\d+", after.text)
        ):
            raise _decimal_hint(message, [f"{typed}.{after.text}"])
        raise message

    def expression(self) -> _Node:
        left = self.term()
        while self.at("op", "+") or self.at("op", "-"):
            op = self.advance()
            right = self.term()
            left = _binary("add" if op.text == "+" else "sub", left, right, op)
        return left

    def term(self) -> _Node:
        left = self.unary()
        while self.at("op", "*") or self.at("op", "/"):
            op = self.advance()
            right = self.unary()
            left = _binary("mul" if op.text == "*" else "div", left, right, op)
        return left

    def unary(self) -> _Node:
        if self.at("op", "-") or self.at("op", "+"):
            op = self.advance()
            val = self.unary()
            if val.op == "num":
                return _num(op.col, val.end)
            if op.text == "+":
                return val._replace(start=op.col)
            return _Node("neg", op.col, val.end, op.col, (val,))
        return self.power()

    def power(self) -> _Node:
        base = self.postfix()
        if self.at("op", "**"):
            op = self.advance()
            exp = self.unary()
            return _binary("pow", base, exp, op)
        return base

    def postfix(self) -> _Node:
        node = self.primary()
        while True:
            tok = self.tok
            is_unit = tok.text in _UNITS if tok.kind == "name" else tok.text == "°"
            if not is_unit:
                break
            if node.op != "num":
                raise NotationError.build(
                    tok.col, "the unit '{unit}' must follow a number", unit=tok.text
                )
            self.advance()
            node = _num(node.start, tok.end)
        self.no_juxtaposition(node)
        return node

    def no_juxtaposition(self, node: _Node) -> None:
        tok = self.tok
        if not (tok.kind in ("num", "name") or (tok.kind == "op" and tok.text == "(")):
            return
        glued = node.op == "num" and tok.kind == "name" and tok.col == node.end
        if glued and (tok.text in _NUMBER_FUNCTIONS or _suggest(tok.text, _UNITS)):
            # "90degrees", "2sqrt(2)": the notation words these mistakes.
            self.check_numbers(_num(node.start, tok.end))
        raise NotationError.build(
            tok.col,
            "expected an operator before {found}: write * for a product (only a number before "
            "pi, i, j or k multiplies without it, as in 3i)",
            found=_describe(tok),
        )

    def primary(self) -> _Node:
        tok = self.tok
        if tok.kind == "num":
            self.advance()
            nxt = self.tok
            if nxt.kind == "name" and nxt.text in _PI:
                self.advance()
                return _num(tok.col, nxt.end)
            if nxt.kind == "name" and nxt.text in _CONSTANTS:
                self.advance()
                unit = _Node("const", nxt.col, nxt.end, nxt.col, name=nxt.text)
                return _Node("mul", tok.col, nxt.end, nxt.col, (_num(tok.col, tok.end), unit))
            return _num(tok.col, tok.end)
        if tok.kind == "name":
            return self.named(tok)
        if tok.kind == "op" and tok.text == "(":
            self.advance()
            inner = self.expression()
            if not self.at("op", ")"):
                raise NotationError.build(
                    self.tok.col,
                    "expected ')' to close the '(' at column {column}, found {found}",
                    column=tok.col,
                    found=_describe(self.tok),
                )
            close = self.advance()
            if inner.op == "num":
                return _num(tok.col, close.end)
            return inner._replace(start=tok.col, end=close.end)
        if tok.kind == "op" and tok.text == "°":
            raise NotationError.build(tok.col, "the unit '{unit}' must follow a number", unit="°")
        raise NotationError.build(tok.col, "expected a value, found {found}", found=_describe(tok))

    def named(self, tok: _Tok) -> _Node:
        name = tok.text
        self.advance()
        if name in _PI:
            return _num(tok.col, tok.end)
        if name in _CONSTANTS:
            return _Node("const", tok.col, tok.end, tok.col, name=name)
        if name in self.names:
            return _Node("name", tok.col, tok.end, tok.col, name=name)
        if name in _UNITS:
            raise NotationError.build(tok.col, "the unit '{unit}' must follow a number", unit=name)
        if name in FUNCTIONS:
            return self.call(tok)
        if name in _NOT_FINITE:
            raise NotationError.build(
                tok.col,
                "'{name}' is not a finite number; the calculator works with finite numbers only",
                name=name,
            )
        hint = _suggest(name, [*_BUILTIN_NAMES, *self.names])
        if hint:
            raise NotationError.build(
                tok.col, "unknown name '{name}'; did you mean {hint}?", name=name, hint=hint
            )
        raise NotationError.build(
            tok.col,
            "unknown name '{name}'; the names are {names}",
            name=name,
            names=", ".join([*FUNCTIONS, *_CONSTANTS, *_PI, *self.names]),
        )

    def call(self, tok: _Tok) -> _Node:
        name = tok.text
        spec = FUNCTIONS[name]
        if not self.at("op", "("):
            raise NotationError.build(
                self.tok.col,
                "expected '(' after {name}: {signature}",
                name=name,
                signature=spec.signature,
            )
        self.advance()
        args: list[_Node] = []
        if name == "E":
            args.append(self.euler_sequence())
        if not self.at("op", ")") or name == "E":
            while True:
                if self.at("op", ",") or self.at("op", ")"):
                    raise NotationError.build(
                        self.tok.col, "empty argument {n} of {name}", n=len(args) + 1, name=name
                    )
                if self.at("end"):
                    break
                args.append(self.expression())
                if self.at("op", ","):
                    self.advance()
                    continue
                if self.at("op", ")") or self.at("end"):
                    break
                raise NotationError.build(
                    self.tok.col,
                    "expected ',' or ')' after argument {n} of {name}, found {found}",
                    n=len(args),
                    name=name,
                    found=_describe(self.tok),
                )
        if not self.at("op", ")"):
            raise NotationError.build(
                self.tok.col,
                "expected ')' to close {name}( at column {column}, found {found}",
                name=name,
                column=tok.col,
                found=_describe(self.tok),
            )
        close = self.advance()
        texts = tuple(self.text[a.start - 1 : a.end - 1] for a in args)
        gaps = tuple(self.text[a.end - 1 : b.start - 1] for a, b in zip(args, args[1:]))
        node = _Node("call", tok.col, close.end, tok.col, tuple(args), name, texts, gaps)
        if len(args) != len(spec.params):
            raise _arity_error(node, spec)
        if name in _NUMBER_FUNCTIONS and args[0].op == "num":
            return _num(tok.col, close.end)
        return node

    def euler_sequence(self) -> _Node:
        tok = self.tok
        if tok.kind == "name" and tok.text in SEQUENCES:
            self.advance()
            if not self.at("op", ","):
                raise NotationError.build(
                    self.tok.col,
                    "expected ',' between the sequence {seq} and the angles, found {found}",
                    seq=tok.text,
                    found=_describe(self.tok),
                )
            self.advance()
            return _Node("seq", tok.col, tok.end, tok.col, name=tok.text)
        # Not a sequence: the notation explains the 24 names (and suggests one) at this column.
        probe = " " * (tok.col - 3) + "E(" + (tok.text if tok.kind == "name" else "1")
        parse_block(probe + ", 0, 0, 0)", dim=3)
        raise NotationError.build(tok.col, "expected a value, found {found}", found=_describe(tok))

    # -- numbers --

    def check_numbers(self, node: _Node, angle: bool = False, angle_unit: str = "deg") -> float:
        """The value of a part that is only numbers, read by the stack notation in place."""
        span = " " * (node.start - 1) + self.text[node.start - 1 : node.end - 1]
        return evaluate_expression(span, angle=angle, angle_unit=angle_unit)


def _binary(op: str, left: _Node, right: _Node, tok: _Tok) -> _Node:
    if left.op == "num" and right.op == "num":
        return _num(left.start, right.end)
    return _Node(op, left.start, right.end, tok.col, (left, right), name=tok.text)


def _suggest(name: str, choices) -> str | None:
    choices = list(dict.fromkeys(choices))
    for c in choices:
        if c.lower() == name.lower():
            return c
    close = difflib.get_close_matches(name, choices, n=1, cutoff=0.6)
    return close[0] if close else None


def _arity_error(node: _Node, spec: FunctionSpec) -> NotationError:
    n, count = len(spec.params), len(node.args)
    template = (
        "{name} takes 1 argument ({params}), got {count}"
        if n == 1
        else "{name} takes {n} arguments ({params}), got {count}"
    )
    message = NotationError.build(
        node.col, template, name=spec.name, n=n, params=", ".join(spec.params), count=count
    )
    if count == n + 1:
        fixes = [
            f"{a}.{b}"
            for a, b, gap in zip(node.arg_texts, node.arg_texts[1:], node.gaps)
            if re.fullmatch(r"[+-]?\d+", a) and re.fullmatch(r"\d+", b) and gap == ","
        ]
        if fixes:
            return _decimal_hint(message, fixes)
    return message


def _decimal_hint(error: NotationError, fixes: list[str]) -> NotationError:
    return NotationError.build(
        error.column,
        "{message} — the decimal point is '.', write {fix}",
        message=_Nested(error),
        fix=_Choices(tuple(fixes)),
    )


class _Nested(NamedTuple):
    """An error's message used as a field of another message, in the language shown."""

    error: NotationError

    def localized(self, lang: str = "en") -> str:
        return self.error.text.localized(lang)


class _Choices(NamedTuple):
    """Alternatives: "1.5 or 2.5" / "1.5 nebo 2.5"."""

    items: tuple[str, ...]

    def localized(self, lang: str = "en") -> str:
        out = self.items[0]
        for item in self.items[1:]:
            out = i18n.tr_lang(lang, "{items} or {last}", items=out, last=item)
        return out


# ---- evaluation ------------------------------------------------------------------------------


def _short(x: float) -> str:
    """A number inside a message: up to 3 decimals, no trailing zeros, never -0."""
    x = float(x)
    if x != 0 and (abs(x) < 1e-3 or abs(x) >= 1e7):
        text = f"{x:.3g}"
    else:
        text = f"{x:.3f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _vector_text(q: np.ndarray) -> str:
    return "V(" + ", ".join(_short(c) for c in q[1:]) + ")"


class _Evaluator:
    def __init__(self, parser: _Parser, angle_unit: str, names: Mapping[str, _Val]):
        self.parser = parser
        self.angle_unit = angle_unit
        self.names = names
        self.notes: list[Note] = []

    def note(self, template: str, **fields) -> None:
        note = Note(template, tuple((k, str(v)) for k, v in fields.items()))
        if note not in self.notes:
            self.notes.append(note)

    def finite(self, val: _Val, node: _Node) -> _Val:
        if not np.all(np.isfinite(val.q)):
            op = self.op_name(node)
            template = (
                "the value at '{op}' is not a number (NaN)"
                if np.any(np.isnan(val.q))
                else "the value at '{op}' is too large (infinite)"
            )
            raise NotationError.build(node.col, template, op=op)
        return _Val(val.kind, val.q + 0.0)

    def op_name(self, node: _Node) -> str:
        return node.name or self.parser.text[node.col - 1]

    def not_vanished(self, val: _Val, node: _Node) -> _Val:
        """``val``, which cannot be 0 (a product, quotient or power of non-zero quaternions, an
        inverse, a direction): all zeros means the numbers were too small to compute with."""
        if not np.any(val.q):
            raise NotationError.build(
                node.col,
                "the value at '{op}' is too small to compute with (it underflows to 0)",
                op=self.op_name(node),
            )
        return val

    def value(self, node: _Node) -> _Val:
        op = node.op
        if op == "num":
            return _scalar(self.parser.check_numbers(node, angle_unit=self.angle_unit))
        if op == "const":
            return _Val("quaternion", np.array(_CONSTANTS[node.name]))
        if op == "name":
            v = self.names[node.name]
            return _Val(v.kind, v.q.copy())
        if op == "neg":
            v = self.value(node.args[0])
            return _Val(v.kind, -v.q)
        if op in ("add", "sub", "mul", "div", "pow"):
            a, b = (self.value(x) for x in node.args)
            out = self.finite(getattr(self, "_" + op)(a, b, node), node)
            # Quaternions have no zero divisors: a product, quotient or power of non-zero
            # values is never 0 unless it underflowed.
            if op in ("mul", "div", "pow") and np.any(a.q) and np.any(b.q):
                self.not_vanished(out, node)
            return out
        if op == "call":
            try:
                out = getattr(self, "_call_" + node.name)(node)
            except TransformError as e:
                raise NotationError.build(
                    node.col, "{name}: {error}", name=node.name, error=e.reason
                ) from None
            out = self.finite(out, node)
            if node.name in ("inv", "normalize"):
                self.not_vanished(out, node)
            return out
        raise AssertionError(op)

    # -- operators --

    @staticmethod
    def _add(a: _Val, b: _Val, node) -> _Val:
        return _Val(_sum_kind(a, b), a.q + b.q)

    @staticmethod
    def _sub(a: _Val, b: _Val, node) -> _Val:
        return _Val(_sum_kind(a, b), a.q - b.q)

    @staticmethod
    def _mul(a: _Val, b: _Val, node) -> _Val:
        if a.kind == "scalar":
            return _Val(b.kind, a.q[0] * b.q)
        if b.kind == "scalar":
            return _Val(a.kind, a.q * b.q[0])
        return _Val("quaternion", _qmul(a.q, b.q))

    @staticmethod
    def _div(a: _Val, b: _Val, node) -> _Val:
        if b.kind != "scalar":
            if not _commute(a.q, b.q):
                raise NotationError.build(
                    node.col,
                    "dividing by a quaternion is ambiguous (q·r⁻¹ and r⁻¹·q differ); write "
                    "q * inv(r) or inv(r) * q",
                )
            if not np.any(b.q):
                raise NotationError.build(node.col, "division by zero")
            # q and r commute (complex numbers do, and a number with anything): q·r⁻¹ and
            # r⁻¹·q are the same quotient.
            return _Val("quaternion", _qmul(a.q, quaternion.inverse(b.q)))
        if b.q[0] == 0:
            raise NotationError.build(node.col, "division by zero")
        return _Val(a.kind, a.q / b.q[0])

    @staticmethod
    def _pow(a: _Val, b: _Val, node) -> _Val:
        if b.kind != "scalar":
            raise NotationError.build(node.col, "the exponent must be a number, got a quaternion")
        e = float(b.q[0])
        if a.kind == "scalar":
            x = float(a.q[0])
            if x == 0 and e < 0:
                raise NotationError.build(node.col, "0 to a negative power is a division by zero")
            if x < 0 and not e.is_integer():
                raise NotationError.build(
                    node.col, "a negative number to a fractional power is not a real number"
                )
            try:
                return _scalar(math.pow(x, e))
            except OverflowError:
                return _scalar(math.inf)
        if not e.is_integer():
            raise NotationError.build(
                node.col,
                "a quaternion to a power needs a whole exponent (q ** 2 = q * q, "
                "q ** -1 = inv(q)), got {exponent}",
                exponent=_short(e),
            )
        q = a.q
        if e < 0:
            if not np.any(q):
                raise NotationError.build(
                    node.col, "the zero quaternion to a negative power has no inverse"
                )
            q = quaternion.inverse(q)
        n = abs(int(e))
        out = np.array([1.0, 0.0, 0.0, 0.0])
        while n:  # by squaring: q ** 1000000 takes 20 squarings, not a million products
            if n & 1:
                out = _qmul(out, q)
            n >>= 1
            if n:
                q = _qmul(q, q)
            if not (np.all(np.isfinite(out)) and np.all(np.isfinite(q))):
                out = np.full(4, math.inf)  # reported at the operator
                break
        return _Val(a.kind if e == 1 else "quaternion", out)

    # -- arguments --

    def numbers_only(self, node: _Node, fn: str, angle: bool) -> float:
        if node.op != "num":
            raise NotationError.build(
                node.start,
                "the angle of {name} must be a number expression such as 30deg or pi/6, so that "
                "its unit is clear",
                name=fn,
            )
        return self.parser.check_numbers(node, angle=angle, angle_unit=self.angle_unit)

    def number(self, node: _Node, fn: str, param: str) -> float:
        v = self.value(node)
        if v.kind != "scalar":
            template = (
                "{param} of {name} must be a number, got a vector"
                if v.kind == "vector"
                else "{param} of {name} must be a number, got a quaternion"
            )
            raise NotationError.build(node.start, template, param=param, name=fn)
        return float(v.q[0])

    def rotation(self, node: _Node, fn: str, param: str) -> np.ndarray:
        v = self.value(node)
        if v.kind == "scalar":
            raise NotationError.build(
                node.start,
                "{name} needs a rotation for {param}, got the number {value}; a rotation is a "
                "non-zero quaternion such as R(90, 0, 0, 1)",
                name=fn,
                param=param,
                value=_short(v.q[0]),
            )
        if v.kind == "vector":
            raise NotationError.build(
                node.start,
                "{name} needs a rotation for {param}, got the vector {vector}; a vector is the "
                "pure quaternion xi + yj + zk, write Q(0, x, y, z) to use it as the half turn it "
                "is",
                name=fn,
                param=param,
                vector=_vector_text(v.q),
            )
        if not np.any(v.q):
            raise NotationError.build(
                node.start,
                "{name} needs a rotation for {param}, got the zero quaternion, which is no "
                "rotation",
                name=fn,
                param=param,
            )
        return v.q

    def pure_vector(self, node: _Node) -> np.ndarray:
        v = self.value(node)
        if v.kind == "scalar":
            raise NotationError.build(
                node.start,
                "rotate turns a vector: its second argument must be V(x, y, z), got the number "
                "{value}",
                value=_short(v.q[0]),
            )
        size = max(1.0, float(np.max(np.abs(v.q))))
        if v.kind == "quaternion" and abs(v.q[0]) > _PURE_TOL * size:
            raise NotationError.build(
                node.start,
                "rotate turns a vector: its second argument must be V(x, y, z) (a quaternion "
                "with real part 0), got a quaternion with w = {w}",
                w=_short(v.q[0]),
            )
        return np.array([0.0, *v.q[1:]])

    # -- constructors --

    def _call_Q(self, node: _Node) -> _Val:
        names = FUNCTIONS["Q"].params
        return _Val(
            "quaternion", np.array([self.number(a, "Q", p) for a, p in zip(node.args, names)])
        )

    def _call_V(self, node: _Node) -> _Val:
        names = FUNCTIONS["V"].params
        xyz = [self.number(a, "V", p) for a, p in zip(node.args, names)]
        return _Val("vector", np.array([0.0, *xyz]))

    def _call_R(self, node: _Node) -> _Val:
        angle_node, *axis_nodes = node.args
        angle = self.numbers_only(angle_node, "R", angle=True)
        params = FUNCTIONS["R"].params[1:]
        axis = [self.number(a, "R", p) for a, p in zip(axis_nodes, params)]
        if not any(axis):
            raise NotationError.build(
                axis_nodes[0].start,
                "the rotation axis of R is the zero vector (0, 0, 0); give a direction",
            )
        return _Val("quaternion", quaternion.from_axis_angle(axis, angle))

    def _call_E(self, node: _Node) -> _Val:
        seq_node, *angle_nodes = node.args
        angles = [self.numbers_only(a, "E", angle=True) for a in angle_nodes]
        return _Val("quaternion", euler.euler_to_quaternion(seq_node.name, angles))

    # -- functions --

    def _call_conj(self, node: _Node) -> _Val:
        v = self.value(node.args[0])
        if v.kind == "vector":
            return _Val("vector", -v.q)
        return _Val(v.kind, quaternion.conjugate(v.q))

    def _call_inv(self, node: _Node) -> _Val:
        v = self.value(node.args[0])
        if not np.any(v.q):
            template = (
                "0 has no inverse" if v.kind == "scalar" else "the zero quaternion has no inverse"
            )
            raise NotationError.build(node.col, template)
        return _Val(v.kind, quaternion.inverse(v.q))

    def _call_norm(self, node: _Node) -> _Val:
        return _scalar(quaternion.norm(self.value(node.args[0]).q))

    def _call_normalize(self, node: _Node) -> _Val:
        v = self.value(node.args[0])
        if not np.any(v.q):
            template = (
                "0 has no direction, so it cannot be normalised"
                if v.kind == "scalar"
                else "the zero quaternion has no direction, so it cannot be normalised"
            )
            raise NotationError.build(node.col, template)
        return _Val(v.kind, quaternion.normalize(v.q))

    def _call_rotate(self, node: _Node) -> _Val:
        q = self.rotation(node.args[0], "rotate", "q")
        v = self.pure_vector(node.args[1])
        n2 = float(q @ q)
        if abs(n2 - 1.0) > 1e-12:
            self.note(
                N_(
                    "|q| = {norm}, not 1: q·v·q* rotates v and also scales it by |q|² = {scale}; "
                    "rotate(normalize(q), v) only rotates"
                ),
                norm=_short(math.sqrt(n2)),
                scale=_short(n2),
            )
        out = _Val("vector", np.array([0.0, *_qmul(_qmul(q, v), quaternion.conjugate(q))[1:]]))
        return self.not_vanished(out, node) if np.any(v) else out

    def _interpolation(self, node: _Node):
        fn = node.name
        q = self.rotation(node.args[0], fn, "q")
        r = self.rotation(node.args[1], fn, "r")
        t = self.number(node.args[2], fn, "t")
        nq, nr = quaternion.norm(q), quaternion.norm(r)
        if abs(nq - 1.0) > UNIT_TOL or abs(nr - 1.0) > UNIT_TOL:
            self.note(
                N_(
                    "{name} uses the unit quaternions normalize(q) and normalize(r) (|q| = {nq}, "
                    "|r| = {nr})"
                ),
                name=fn,
                nq=_short(nq),
                nr=_short(nr),
            )
        if t < 0:
            self.note(N_("t = {t} < 0: {name} extrapolates back beyond q"), t=_short(t), name=fn)
        elif t > 1:
            self.note(N_("t = {t} > 1: {name} extrapolates on beyond r"), t=_short(t), name=fn)
        dot = float(quaternion.normalize(q) @ quaternion.normalize(r))
        return fn, q, r, t, dot

    def _call_slerp(self, node: _Node) -> _Val:
        fn, q, r, t, dot = self._interpolation(node)
        if dot < 0:
            self.note(
                N_(
                    "q·r = {dot} < 0: {name} uses −r, the same orientation, so that it turns the "
                    "short way"
                ),
                dot=_short(dot),
                name=fn,
            )
        return _Val("quaternion", quaternion.slerp(q, r, t))

    def _call_nlerp(self, node: _Node) -> _Val:
        fn, q, r, t, dot = self._interpolation(node)
        if dot < 0:
            self.note(
                N_(
                    "q·r = {dot} < 0: {name} uses −r, the same orientation, so that it turns the "
                    "short way"
                ),
                dot=_short(dot),
                name=fn,
            )
        return _Val("quaternion", quaternion.nlerp(q, r, t))

    def _call_slerp_long(self, node: _Node) -> _Val:
        fn, q, r, t, dot = self._interpolation(node)
        if dot < 0:
            # The angle the path turns from q to r: 2θ with cos θ = q·r, against the short 2θ'.
            long_turn = math.degrees(2 * math.acos(max(-1.0, dot)))
            self.note(
                N_(
                    "q·r = {dot} < 0: without the sign flip the path turns the long way round, "
                    "{long}° instead of {short}°"
                ),
                dot=_short(dot),
                long=_short(long_turn),
                short=_short(360.0 - long_turn),
            )
        else:
            self.note(
                N_("q·r = {dot} ≥ 0: slerp_long takes the same path as slerp"), dot=_short(dot)
            )
        return _Val("quaternion", quaternion.slerp_unflipped(q, r, t))

    def _number_function(self, node: _Node) -> _Val:
        fn = node.name
        v = self.value(node.args[0])
        if v.kind != "scalar":
            raise NotationError.build(node.col, "{name} takes a number, got a quaternion", name=fn)
        x = float(v.q[0])
        if fn == "sqrt":
            if x < 0:
                raise NotationError.build(
                    node.col,
                    "{name} of a negative number ({value}) is not a real number (NaN)",
                    name=fn,
                    value=_short(x),
                )
            return _scalar(math.sqrt(x))
        return _scalar({"sin": math.sin, "cos": math.cos, "tan": math.tan}[fn](x))

    _call_sqrt = _call_sin = _call_cos = _call_tan = _number_function


def _commute(a: np.ndarray, b: np.ndarray) -> bool:
    """q·r = r·q: their vector parts are parallel (or one is 0), as for complex numbers."""
    va, vb = a[1:], b[1:]
    size = float(np.linalg.norm(va)) * float(np.linalg.norm(vb))
    return float(np.linalg.norm(np.cross(va, vb))) <= 1e-12 * size


def _sum_kind(a: _Val, b: _Val) -> str:
    if a.kind == b.kind:
        return a.kind
    return "quaternion"


def _qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    # Inputs are finite (every step is checked), so qmul's input checks always pass.
    return quaternion.qmul(a, b)


def _check_names(names: Mapping[str, object] | None) -> dict[str, _Val]:
    out: dict[str, _Val] = {}
    for name, value in (names or {}).items():
        if not isinstance(name, str) or not _NAME.fullmatch(name):
            raise ValueError(f"{name!r} is not a name the expressions can use")
        if name in _BUILTIN_NAMES or name in SEQUENCES:
            raise ValueError(f"{name!r} is a name of the language itself")
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            val = _scalar(float(value))
        else:
            a = np.array(value, dtype=np.float64)
            if a.shape == (4,):
                val = _Val("quaternion", a)
            elif a.shape == (3,):
                val = _Val("vector", np.array([0.0, *a]))
            else:
                raise ValueError(f"{name!r}: a value is a number, (x, y, z) or (w, x, y, z)")
        if not np.all(np.isfinite(val.q)):
            raise ValueError(f"{name!r} is not finite")
        out[name] = val
    return out


def locate(
    text: str,
    predicate,
    angle_unit: str = "deg",
    names: Mapping[str, object] | None = None,
) -> int | None:
    """The column of the innermost, leftmost part of ``text`` whose value (w, x, y, z)
    ``predicate`` holds for, or None: where to point at a value that is wrong as a whole
    ("2 + 3j" has a j part: column 4, the j). ``text`` must be valid (see :func:`evaluate`)."""
    values = _check_names(names)
    parser = _Parser(text.translate(_ALIASES), values)
    tree = parser.whole()
    ev = _Evaluator(parser, angle_unit, values)

    def holds(node: _Node) -> bool:
        if node.op == "seq":
            return False
        with np.errstate(all="ignore"):
            return bool(predicate(ev.value(node).q))

    def find(node: _Node) -> int:
        for child in node.args:
            if isinstance(child, _Node) and holds(child):
                return find(child)
        return node.col

    return find(tree) if holds(tree) else None


def evaluate(
    text: str, angle_unit: str = "deg", names: Mapping[str, object] | None = None
) -> Result:
    """The value of a quaternion expression (see the module's docstring for the language).

    ``angle_unit`` is the unit of an angle written as a bare number, as in the notation.
    ``names`` gives the calculator's own values (``{"q": (w, x, y, z), "v": (x, y, z),
    "t": 0.5}``): a number is a scalar, three numbers a vector, four a quaternion. Raises
    :class:`state.notation.NotationError` (with the column) for any bad input, ``ValueError``
    for a bad ``angle_unit`` or ``names``.
    """
    if angle_unit not in ("deg", "rad"):
        raise ValueError(f"angle_unit must be 'deg' or 'rad', not {angle_unit!r}")
    values = _check_names(names)
    normalised = text.translate(_ALIASES)
    try:
        parser = _Parser(normalised, values)
        tree = parser.whole()
        ev = _Evaluator(parser, angle_unit, values)
        # Overflow is reported by the evaluator itself, at the operator's column.
        with np.errstate(all="ignore"):
            val = ev.value(tree)
    except RecursionError:
        raise NotationError.build(
            1, "the expression is nested too deeply to read; simplify it"
        ) from None
    return Result(val.kind, val.q + 0.0, tuple(ev.notes))
