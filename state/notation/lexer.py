"""The tokenizer: numbers, names and operators with their 1-based columns."""

from __future__ import annotations

import re
from typing import NamedTuple

from state.notation.messages import _t, _Text


class _Tok(NamedTuple):
    kind: str  # "num", "name", "op", "end", "bad"
    text: str
    col: int  # 1-based
    end: int  # 1-based column just after the token


# The names an expression may use; a kind may not take one of them.
FUNCTIONS = ("sqrt", "sin", "cos", "tan", "asin", "acos", "atan", "atan2")
# The inverse functions give an angle in radians, so an angle that uses one is read in radians,
# as one that mentions pi is.
INVERSE_FUNCTIONS = ("asin", "acos", "atan", "atan2")
# Names a student may type for a value that is not a finite number.
NOT_FINITE_NAMES = ("nan", "inf", "infinity")
CONSTANTS = ("pi", "π")
UNITS = ("deg", "rad")
EXPRESSION_NAMES = CONSTANTS + FUNCTIONS + UNITS

_NUMBER = re.compile(r"(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")
_NAME = re.compile(r"[^\W\d]\w*")
_OPS = ("**", "⁻¹", "+", "-", "*", "/", "(", ")", ",", "^", "~", "·", "°", "{", "}")
# Characters pasted from slides, word processors or LaTeX output.
_ALIASES = {"−": "-", "⋅": "·", "∙": "·"}
_HINTS = {
    "×": _t("use * for multiplication"),
    "÷": _t("use / for division"),
    "[": _t("use ( ) around arguments"),
    "]": _t("use ( ) around arguments"),
    ";": _t("separate arguments with ','"),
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
        m = _NUMBER.match(text, i)
        if m:
            toks.append(_Tok("num", m.group(), col, m.end() + 1))
            i = m.end()
            continue
        m = _NAME.match(text, i)
        if m:
            toks.append(_Tok("name", m.group(), col, m.end() + 1))
            i = m.end()
            continue
        ch = _ALIASES.get(ch, ch)
        for op in _OPS:
            if text.startswith(op, i) or (len(op) == 1 and ch == op):
                toks.append(_Tok("op", op, col, col + len(op)))
                i += len(op)
                break
        else:
            toks.append(_Tok("bad", text[i], col, col + 1))
            i += 1
    toks.append(_Tok("end", "", n + 1, n + 1))
    return toks


def _describe(tok: _Tok) -> str | _Text:
    if tok.kind == "end":
        return _t("the end of the text")
    return f"'{tok.text}'"
