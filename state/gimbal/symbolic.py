"""The rotation matrix of an Euler sequence in symbols, with sympy (imported here only, and
only when asked: importing sympy takes over a second, which the app's start must not pay).

``symbolic_matrix("ZYX")`` is R(α, β, γ) with the written angles α, β, γ; with a lock pole
(``symbolic_matrix("ZYX", math.pi / 2)``) the middle angle is put in and each entry
simplified, which shows that R then depends only on α − γ (or α + γ).

There are only 72 answers (24 sequences; the general matrix and two poles each), and sympy
takes up to a second of CPU for each lock form while holding the GIL, which made a slider
stutter whenever a new answer was being worked out in the background. So sympy's answers are
shipped in ``symbolic_table.json`` (written by ``python -m state.gimbal.symbolic --write``;
the tests check it against sympy and against the numeric matrices) and sympy is asked only
for an answer the table lacks.
"""

from __future__ import annotations

import json
import math
import re
import sys
import threading
from dataclasses import asdict, dataclass
from pathlib import Path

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
TABLE = Path(__file__).with_name("symbolic_table.json")
_table_loaded = False


def poles(seq: str) -> tuple[float, float]:
    """The two lock poles of ``seq``: ±π/2 (Tait-Bryan) or 0 and π (proper Euler)."""
    return (0.5 * math.pi, -0.5 * math.pi) if euler.is_tait_bryan(seq) else (0.0, math.pi)


def _key(seq: str, pole: float | None) -> tuple:
    return (seq, None if pole is None else round(float(pole), 12))


def _load_table() -> None:
    """The shipped answers into the cache, once; a missing or damaged table only means that
    sympy computes them (slowly) instead."""
    global _table_loaded
    if _table_loaded:
        return
    _table_loaded = True
    try:
        rows = json.loads(TABLE.read_text(encoding="utf-8"))
        for row in rows:
            m = SymbolicMatrix(
                row["sequence"],
                row["pole"],
                tuple(tuple(r) for r in row["entries"]),
                row["latex"],
                row["combination"],
            )
            _cache.setdefault(_key(m.sequence, m.pole), m)
    except (OSError, ValueError, KeyError, TypeError):
        pass


def compute(seq: str, pole: float | None = None) -> SymbolicMatrix:
    """The answer worked out by sympy now (never from the table): the table's source."""
    return _compute(seq, None if pole is None else round(float(pole), 12))


def write_table(path: Path = TABLE) -> int:
    """Work out all 72 answers with sympy and write them to ``path``; returns the count."""
    rows = []
    for seq in euler.SEQUENCES:
        for pole in (None, *poles(seq)):
            rows.append(asdict(compute(seq, pole)))
    lines = ",\n".join(json.dumps(row, ensure_ascii=False) for row in rows)
    path.write_text("[\n" + lines + "\n]\n", encoding="utf-8")
    return len(rows)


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
    """R of ``seq`` in symbols; with a lock ``pole`` (radians) the locked form. From the
    shipped table, else computed by sympy and kept."""
    key = _key(seq, pole)
    if key[1] is not None and not any(
        abs(key[1] - p) < 1e-9 for p in (0.0, math.pi, 0.5 * math.pi, -0.5 * math.pi)
    ):
        raise ValueError(f"{pole!r} is not a gimbal-lock pole (±π/2, 0 or π)")
    with _lock:  # sympy's caches are not made for two threads at once
        _load_table()
        result = _cache.get(key)
        if result is None:
            result = _cache[key] = _compute(*key)
        return result


def cached_result(seq: str, pole: float | None = None) -> SymbolicMatrix | None:
    """The answer if it is shipped or was computed already, else None (never computes)."""
    with _lock:
        _load_table()
    return _cache.get(_key(seq, pole))


def is_loaded() -> bool:
    """Whether sympy has been imported already (the lab computes in a thread until it is)."""
    import sys

    return "sympy" in sys.modules


if __name__ == "__main__":
    if sys.argv[1:] != ["--write"]:
        sys.exit("usage: python -m state.gimbal.symbolic --write")
    print(f"wrote {write_table()} matrices to {TABLE}")
