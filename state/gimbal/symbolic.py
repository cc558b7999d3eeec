"""The rotation matrix of an Euler sequence in symbols, with sympy (imported here only, and
only when asked: importing sympy takes over a second, which the app's start must not pay).

``symbolic_matrix("ZYX")`` is R(α, β, γ) with the written angles α, β, γ; with a lock pole
(``symbolic_matrix("ZYX", math.pi / 2)``) the middle angle is put in and each entry
simplified, which shows that R then depends only on α − γ (or α + γ). The answers are cached:
the lab asks from a worker thread and shows the result when it comes.
"""

from __future__ import annotations

import math
import re
import threading
from dataclasses import dataclass

from transforms import euler

GREEK = ("α", "β", "γ")
_lock = threading.Lock()


@dataclass(frozen=True)
class SymbolicMatrix:
    sequence: str
    pole: float | None  # the middle angle put in, or None for the general matrix
    entries: tuple[tuple[str, ...], ...]  # 3x3, as shown (cα = cos α, sβ = sin β)
    latex: str  # the matrix in LaTeX (pmatrix), for Copy
    combination: str | None  # at lock: "α − γ" or "α + γ", the only thing R depends on


def _sympy():
    import sympy  # noqa: PLC0415 - deliberately lazy (see the module's docstring)

    return sympy


def _rotation(sp, axis: str, t):
    c, s = sp.cos(t), sp.sin(t)
    if axis == "X":
        return sp.Matrix([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "Y":
        return sp.Matrix([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return sp.Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def product(seq: str, pole=None):
    """The sympy Matrix of ``seq`` in the symbols α, β, γ (β replaced by ``pole`` if given),
    built as ``transforms.euler.euler_to_matrix`` multiplies (tests compare the two)."""
    sp = _sympy()
    euler.is_intrinsic(seq)  # validates
    syms = sp.symbols(" ".join(GREEK), real=True)
    angles = list(syms)
    if pole is not None:
        angles[1] = _exact_pole(sp, pole)
    m = [_rotation(sp, a, t) for a, t in zip(seq.upper(), angles)]
    r = m[0] * m[1] * m[2] if seq.isupper() else m[2] * m[1] * m[0]
    return r.applyfunc(sp.expand), syms


def _exact_pole(sp, pole: float):
    for exact in (sp.pi / 2, -sp.pi / 2, sp.Integer(0), sp.pi):
        if abs(float(exact) - pole) < 1e-9:
            return exact
    raise ValueError(f"{pole!r} is not a gimbal-lock pole (±π/2, 0 or π)")


_NAME_ORDER = {g: i for i, g in enumerate(GREEK)}


def _factor_text(sp, f) -> tuple[int, str]:
    if isinstance(f, (sp.sin, sp.cos)):
        arg = f.args[0]
        letter = "s" if isinstance(f, sp.sin) else "c"
        if isinstance(arg, sp.Symbol):
            return _NAME_ORDER.get(arg.name, 9), f"{letter}{arg.name}"
        name = "sin" if letter == "s" else "cos"
        return 5, f"{name}({_linear_text(sp, arg)})"
    if isinstance(f, sp.Pow) and isinstance(f.base, (sp.sin, sp.cos)):
        order, text = _factor_text(sp, f.base)
        return order, f"{text}{_superscript(int(f.exp))}"
    return 8, str(f)


def _superscript(n: int) -> str:
    return str(n).translate(str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻"))


def _linear_text(sp, arg) -> str:
    """α − γ, α + γ, ... in the order α, β, γ."""
    terms = sorted(
        sp.Add.make_args(arg),
        key=lambda t: min((_NAME_ORDER.get(s.name, 9) for s in t.free_symbols), default=9),
    )
    out = ""
    for i, t in enumerate(terms):
        coeff, rest = t.as_coeff_Mul()
        body = str(rest) if coeff in (1, -1) else f"{abs(coeff)}{rest}"
        if i == 0:
            out = ("−" if coeff < 0 else "") + body
        else:
            out += (" − " if coeff < 0 else " + ") + body
    return out


def entry_text(sp, expr) -> str:
    """One entry as shown: "cα·sβ·cγ + sα·sγ", "−sin(α − γ)", "0"."""
    expr = sp.expand(expr) if not expr.has(sp.Add) or expr.is_Add else expr
    if expr == 0:
        return "0"
    parts = []
    for term in sp.Add.make_args(expr):
        coeff, rest = term.as_coeff_Mul()
        factors = sorted(_factor_text(sp, f) for f in sp.Mul.make_args(rest) if f != 1)
        body = "·".join(text for _, text in factors)
        c = float(coeff)
        if not body:
            body = _number(abs(c))
        elif abs(abs(c) - 1.0) > 1e-12:
            body = f"{_number(abs(c))}·{body}"
        parts.append((c < 0, body))
    parts.sort(key=lambda p: p[0])  # a leading plus term reads better
    text = ""
    for i, (negative, body) in enumerate(parts):
        if i == 0:
            text = ("−" if negative else "") + body
        else:
            text += (" − " if negative else " + ") + body
    return text


def _number(x: float) -> str:
    return f"{x:g}"


_cache: dict[tuple, SymbolicMatrix] = {}


def _compute(seq: str, pole: float | None) -> SymbolicMatrix:
    sp = _sympy()
    r, syms = product(seq, pole)
    combination = None
    if pole is not None:
        r = r.applyfunc(sp.trigsimp)
        alpha, _beta, gamma = syms
        args = {f.args[0] for f in r.atoms(sp.sin, sp.cos)}
        combos = [a for a in args if a.free_symbols == {alpha, gamma}]
        if combos:
            combination = _linear_text(sp, combos[0])
    entries = tuple(tuple(entry_text(sp, r[i, j]) for j in range(3)) for i in range(3))
    latex = sp.latex(r, mat_str="pmatrix", mat_delim="")
    latex = re.sub(r"\\left\(|\\right\)", "", latex) if latex.startswith("\\left") else latex
    return SymbolicMatrix(seq, pole, entries, latex, combination)


def symbolic_matrix(seq: str, pole: float | None = None) -> SymbolicMatrix:
    """R of ``seq`` in symbols; with a lock ``pole`` (radians) the locked form. Cached."""
    key = None if pole is None else round(float(pole), 12)
    if key is not None and not any(
        abs(key - p) < 1e-9 for p in (0.0, math.pi, 0.5 * math.pi, -0.5 * math.pi)
    ):
        raise ValueError(f"{pole!r} is not a gimbal-lock pole (±π/2, 0 or π)")
    with _lock:  # sympy's caches are not made for two threads at once
        result = _cache.get((seq, key))
        if result is None:
            result = _cache[(seq, key)] = _compute(seq, key)
        return result


def cached_result(seq: str, pole: float | None = None) -> SymbolicMatrix | None:
    """The answer if it was computed already, else None (never computes)."""
    key = None if pole is None else round(float(pole), 12)
    return _cache.get((seq, key))


def is_loaded() -> bool:
    """Whether sympy has been imported already (the lab computes in a thread until it is)."""
    import sys

    return "sympy" in sys.modules
