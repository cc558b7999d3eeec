"""Numbers as text: compact labels, exact canonical text, and an angle's unit put back on the
student's own expression when a stack is printed."""

from __future__ import annotations

import math
import re


def _close(a: float, b: float, tol: float = 1e-12) -> bool:
    return abs(a - b) <= tol * max(1.0, abs(a), abs(b))


def _short(x: float) -> str:
    """A compact number for labels: up to 3 decimals, no trailing zeros, never -0."""
    if x != 0 and (abs(x) < 1e-3 or abs(x) >= 1e7):
        s = f"{x:.3g}"
    else:
        s = f"{x:.3f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "", "0") else s


def _float_text(x: float) -> str:
    """Exact (round-tripping) text for a number that came from code, not from the user."""
    if x == 0:
        return "0"
    if float(x).is_integer() and abs(x) < 1e15:
        return str(int(x))
    return repr(float(x))


def _degrees_text(angle: float) -> str:
    """Degrees with up to 12 significant digits, or all of them when 12 would not read back
    within 1e-12 (Stack.equivalent's tolerance)."""
    d = math.degrees(angle)
    s = f"{d:.12g}"
    if not _close(math.radians(float(s)), angle):
        s = repr(d)
    return ("0" if s in ("-0", "0", "-0.0", "0.0") else s) + "deg"


_PLAIN_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")


def _wrapped(expr: str) -> bool:
    """True when the whole expression is one parenthesised group, "(45+45)"."""
    if not (expr.startswith("(") and expr.endswith(")")):
        return False
    depth = 0
    for i, ch in enumerate(expr):
        depth += ch == "("
        depth -= ch == ")"
        if depth == 0 and i < len(expr) - 1:
            return False
    return True


def _with_unit(expr: str, unit: str) -> str:
    expr = expr.strip()
    if _PLAIN_NUMBER.match(expr) or _wrapped(expr):
        return expr + unit
    return f"({expr}){unit}"
