"""Numbers and matrices as text: for panels, the clipboard and the command line.

``format_number`` shows the exact forms a student meets in the lecture (½, √2/2, √3/2) when a
value is within 1e-12 of one, so R(45°) reads as √2/2 and not 0.707. ``format_matrix`` writes
plain text, LaTeX, NumPy or GLM code; GLM stores matrices by columns, so its constructor takes
the entries column after column (the code says so in a comment).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["EXACT_TOL", "format_matrix", "format_number", "format_quaternion", "format_vector"]

EXACT_TOL = 1e-12

_SQRT2_2 = math.sqrt(2) / 2
_SQRT3_2 = math.sqrt(3) / 2

# value, unicode, LaTeX, NumPy
_EXACT = (
    (0.5, "½", r"\tfrac{1}{2}", "0.5"),
    (_SQRT2_2, "√2/2", r"\tfrac{\sqrt{2}}{2}", "np.sqrt(2) / 2"),
    (_SQRT3_2, "√3/2", r"\tfrac{\sqrt{3}}{2}", "np.sqrt(3) / 2"),
)

FORMATS = ("text", "latex", "numpy", "glm")


def _exact_form(x: float) -> tuple[str, str, str] | None:
    """(unicode, latex, numpy) of an exact form within EXACT_TOL of x, else None."""
    r = round(x)
    if abs(x - r) <= EXACT_TOL and abs(r) < 1e15:
        text = str(int(r))
        return text, text, f"{int(r)}.0"
    for value, uni, tex, code in _EXACT:
        for sign in (1, -1):
            if abs(x - sign * value) <= EXACT_TOL:
                if sign == 1:
                    return uni, tex, code
                return "-" + uni, "-" + tex, "-" + code
    return None


def _fixed(x: float, decimals: int | None) -> str:
    if decimals is None:
        s = repr(float(x))
        return "0" if s in ("-0.0", "0.0") else s.removesuffix(".0")
    # Beyond 1e15 fixed notation prints digits that float noise made up.
    s = f"{x:.{decimals}e}" if abs(x) >= 1e15 else f"{x:.{decimals}f}"
    # "-0.000" is a rounding artefact of a tiny negative number: a student reads it as a bug.
    return s[1:] if s.startswith("-") and float(s) == 0 else s


def _check_decimals(decimals):
    if decimals is not None and (not isinstance(decimals, int) or decimals < 0):
        raise ValueError(f"decimals must be a whole number >= 0 or None, not {decimals!r}")


def format_number(x: float, decimals: int | None = 3, exact: bool = True) -> str:
    """x as text: an exact form (0, 1, -1, ½, -½, √2/2, √3/2, ..., integers) when ``exact``
    and within 1e-12, otherwise fixed ``decimals`` (None: shortest round-trip), never -0."""
    _check_decimals(decimals)
    x = float(x)
    if not math.isfinite(x):
        return "NaN" if math.isnan(x) else ("∞" if x > 0 else "-∞")
    if exact:
        form = _exact_form(x)
        if form is not None:
            return form[0]
    return _fixed(x, decimals)


def format_vector(v, decimals: int | None = 3, exact: bool = True) -> str:
    """A point or vector as "(3, 1)"."""
    return "(" + ", ".join(format_number(x, decimals, exact) for x in np.ravel(v)) + ")"


def format_quaternion(q, decimals: int | None = 3, exact: bool = True) -> str:
    """(w, x, y, z) as "w + xi + yj + zk": "½ + ½i - ½j + (√2/2)k"; every term is shown, zeros
    too. With ``exact=False`` the text is also an expression of ``state.quat_expr``."""
    w, *v = (format_number(c, decimals, exact) for c in np.ravel(q))
    text = w
    for number, unit in zip(v, "ijk"):
        sign, digits = ("-", number[1:]) if number.startswith("-") else ("+", number)
        if "/" in digits:
            digits = f"({digits})"  # √2/2k would read as √2/(2k)
        text += f" {sign} {digits}{unit}"
    return text


def _latex_number(x: float, decimals, exact: bool) -> str:
    if exact:
        form = _exact_form(x)
        if form is not None:
            return form[1]
    return _fixed(x, decimals)


def _code_number(x: float, decimals, exact: bool, numpy: bool) -> str:
    if exact:
        form = _exact_form(x)
        if form is not None:
            if numpy:
                return form[2]
            # C++ has no exact form to write: the full double is the honest literal.
            return _c_literal(x)
    if decimals is not None:
        x = round(x, decimals)
    return _c_literal(x)


def _c_literal(x: float) -> str:
    s = repr(float(x))
    if s == "-0.0":
        return "0.0"
    return s if ("." in s or "e" in s or "n" in s) else s + ".0"


def _as_matrix(M) -> np.ndarray:
    m = np.array(M, dtype=np.float64)
    if m.ndim != 2 or 0 in m.shape:
        raise ValueError(f"format_matrix needs a 2-D matrix, got shape {m.shape}")
    return m


def format_matrix(M, fmt: str = "text", decimals: int | None = 3, exact: bool = False) -> str:
    """M as "text" (aligned columns in brackets), "latex" (bmatrix), "numpy" (np.array code)
    or "glm" (glm::mat3/mat4 constructor, written column by column as GLM stores it)."""
    _check_decimals(decimals)
    m = _as_matrix(M)
    if fmt == "text":
        return _text(m, decimals, exact)
    if fmt == "latex":
        rows = [" & ".join(_latex_number(x, decimals, exact) for x in row) for row in m]
        return "\\begin{bmatrix}\n" + " \\\\\n".join(rows) + "\n\\end{bmatrix}"
    if fmt == "numpy":
        rows = [
            "    [" + ", ".join(_code_number(x, decimals, exact, True) for x in row) + "],"
            for row in m
        ]
        return "np.array([\n" + "\n".join(rows) + "\n])"
    if fmt == "glm":
        return _glm(m, decimals, exact)
    raise ValueError(f"unknown matrix format {fmt!r}; use one of {', '.join(FORMATS)}")


def _text(m: np.ndarray, decimals, exact: bool) -> str:
    cells = [[format_number(x, decimals, exact) for x in row] for row in m]
    widths = [max(len(row[c]) for row in cells) for c in range(m.shape[1])]
    lines = []
    n = len(cells)
    for i, row in enumerate(cells):
        if n == 1:
            left, right = "[", "]"
        elif i == 0:
            left, right = "⎡", "⎤"
        elif i == n - 1:
            left, right = "⎣", "⎦"
        else:
            left, right = "⎢", "⎥"
        body = "  ".join(cell.rjust(w) for cell, w in zip(row, widths))
        lines.append(f"{left} {body} {right}")
    return "\n".join(lines)


def _glm(m: np.ndarray, decimals, exact: bool) -> str:
    rows, cols = m.shape
    if not (2 <= rows <= 4 and 2 <= cols <= 4):
        raise ValueError(f"GLM has matrices of 2 to 4 rows and columns, not {rows}x{cols}")
    # float (mat) keeps about 7 digits; asking for more needs the double type (dmat).
    prefix = "dmat" if decimals is None or decimals > 7 else "mat"
    name = f"glm::{prefix}{cols}" if rows == cols else f"glm::{prefix}{cols}x{rows}"
    lines = [
        "// GLM is column-major: the constructor takes COLUMNS, so each line below is one",
        "// column of the matrix (m[col][row]), not a row as printed in the lecture.",
        f"{name}(",
    ]
    for c in range(cols):
        values = ", ".join(_code_number(x, decimals, exact, False) for x in m[:, c])
        end = ")" if c == cols - 1 else ","
        lines.append(f"    {values}{end}  // column {c}")
    return "\n".join(lines)


def vertex_name(i: int) -> str:
    """A, B, ..., Z, A1, B1, ... so any number of vertices gets a label."""
    letter = chr(ord("A") + i % 26)
    return letter if i < 26 else f"{letter}{i // 26}"
