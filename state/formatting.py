"""Numbers and matrices as text: for panels, the clipboard and the command line.

``format_number`` shows the exact forms a student meets in the lecture when a value is within
1e-12 of one: rational multiples of 1, √2 and √3 (½, -¼, ⅔, √2/2, √2, 3√2/2, √3/3), so R(45°)
reads as √2/2 and not 0.707, and its product with S(2) as √2, not 1.414. ``format_matrix`` writes
plain text, LaTeX, NumPy or GLM code; GLM stores matrices by columns, so its constructor takes
the entries column after column (the code says so in a comment).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "EXACT_TOL",
    "exact_text",
    "format_matrix",
    "format_number",
    "format_quaternion",
    "format_vector",
    "prose_number",
    "prose_point",
]

EXACT_TOL = 1e-12

# Rational multiples p/q of 1, √2 and √3 a student meets in the lecture's matrices: ½ and ¼ of a
# scale, √2/2 and √3/2 of a rotation, √2, 3√2/2 and √2/8 of their products. One rule for all, so
# where √2/2 is exact, √2 and -¼ are exact too (not 1.414 and -0.250).
_ROOTS = (1, 2, 3)
_DENOMINATORS = (1, 2, 3, 4, 6, 8)
_MAX_NUMERATOR = 24
_GLYPHS = {(1, 2): "½", (1, 3): "⅓", (2, 3): "⅔", (1, 4): "¼", (3, 4): "¾"}

FORMATS = ("text", "latex", "numpy", "glm")


def _rational_multiple(x: float) -> tuple[int, int, int] | None:
    """(p, q, r) with x = p/q·√r within EXACT_TOL, q > 0 smallest, or None."""
    for r in _ROOTS:
        root = math.sqrt(r)
        for q in _DENOMINATORS:
            if r == 1 and q == 6:
                continue  # sixths of plain numbers are no form the lecture writes
            p = round(x * q / root)
            if p == 0 or abs(p) > _MAX_NUMERATOR:
                continue
            if abs(x - p * root / q) <= EXACT_TOL:
                g = math.gcd(p, q)
                return p // g, q // g, r
    return None


def _exact_form(x: float) -> tuple[str, str, str] | None:
    """(unicode, latex, numpy) of an exact form within EXACT_TOL of x, else None."""
    r = round(x)
    if abs(x - r) <= EXACT_TOL and abs(r) < 1e15:
        text = str(int(r))
        return text, text, f"{int(r)}.0"
    found = _rational_multiple(x)
    if found is None:
        return None
    p, q, root = found
    sign = "-" if p < 0 else ""
    p = abs(p)
    if root == 1:
        if (p, q) in _GLYPHS:
            uni = _GLYPHS[(p, q)]
        elif q in (2, 4, 8):
            uni = f"{p / q:g}"  # 1.5, 2.25, 0.375: the exact decimal reads better than 9/4
        else:
            uni = f"{p}/{q}"
        tex = f"\\tfrac{{{p}}}{{{q}}}" if q in (3, 6) or p < q else f"{p / q:g}"
        code = f"{p / q!r}" if q in (2, 4, 8) else f"{p} / {q}"
        return sign + uni, sign + tex, sign + code
    coef = "" if p == 1 else str(p)
    uni = f"{coef}√{root}" + (f"/{q}" if q > 1 else "")
    tex = f"{coef}\\sqrt{{{root}}}" if q == 1 else f"\\tfrac{{{coef}\\sqrt{{{root}}}}}{{{q}}}"
    code = (f"{p} * " if p > 1 else "") + f"np.sqrt({root})" + (f" / {q}" if q > 1 else "")
    return sign + uni, sign + tex, sign + code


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
    """x as text: an exact form (integers, ½, -¼, 1.5, 4/3, √2/2, √2, 3√2/2, √3/3 ...) when
    ``exact`` and within 1e-12, otherwise fixed ``decimals`` (None: shortest round-trip),
    never -0."""
    _check_decimals(decimals)
    x = float(x)
    if not math.isfinite(x):
        return "NaN" if math.isnan(x) else ("∞" if x > 0 else "-∞")
    if exact:
        form = _exact_form(x)
        if form is not None:
            return form[0]
        return _short(x, decimals)
    return _fixed(x, decimals)


def exact_text(x: float, latex: bool = False) -> str | None:
    """The exact form of x (2, ½, -¼, √2, 3√2/2 …; with ``latex`` as LaTeX, \\sqrt{2}) when it
    has one within 1e-12, else None."""
    x = float(x)
    if not math.isfinite(x):
        return None
    form = _exact_form(x)
    return None if form is None else form[1 if latex else 0]


def prose_number(x: float, lang: str, decimals: int = 3) -> str:
    """A number in a sentence: the exact form where there is one (2√2, ⅓), otherwise up to
    ``decimals`` decimals without trailing zeros; a real minus sign, and the decimal comma in
    Czech (1,5)."""
    text = format_number(x, decimals, exact=True)
    if "." in text and "e" not in text:
        text = text.rstrip("0").rstrip(".")
    if text in ("-0", ""):
        text = "0"
    text = text.replace("-", "−")
    return text.replace(".", ",") if lang == "cs" else text


def prose_point(v, lang: str, decimals: int = 3) -> str:
    """A point or vector in a sentence, "(3, 1,5)" being ambiguous: (3, 1.5) in English,
    (3; 1,5) in Czech."""
    sep = "; " if lang == "cs" else ", "
    return "(" + sep.join(prose_number(c, lang, decimals) for c in np.ravel(v)) + ")"


def _short(x: float, decimals) -> str:
    """Fixed decimals, without the trailing zeros of a value they show exactly (1.2, not
    1.200: the zeros would say it was rounded)."""
    text = _fixed(x, decimals)
    if decimals and "." in text and "e" not in text and abs(float(text) - x) <= EXACT_TOL:
        text = text.rstrip("0").rstrip(".")
    return text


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
        return _short(x, decimals)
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
