"""The decomposition M = T·R·Sh·S of ``transforms.analysis`` written in the stack notation.

transforms/ returns the factors as blocks (a kind, its numbers, its matrix) and knows no
notation; this module writes them, so every decomposition the app prints is notation that
``state.notation.parse_stack`` reads back:

    decomposition_text(d)
        "T(1, 2, 3) · R(60°, 1, 1, 0) · ShY(0, 0) · ShX(1, 0.5) · S(1, 1, 1)"
    factor_text(f, decimals=3)
        "R(60°, 1, 1, 0)", a caption under a matrix

Without ``decimals`` the text is exact: it parses back to the same matrix to about 1e-12
(each number has the fewest of 12, 15 or all 17 significant digits that reads back within
1e-12; shear factors and axis components below 1e-12, the QR's rounding noise, are 0).
With ``decimals`` numbers are rounded for reading; the text still parses, to a matrix that
close. Angles carry their unit (°), so they read the same whatever the angle-unit setting; a
3D axis is scaled so that its largest component is ±1: R(60°, 1, 1, 0), not
R(60°, 0.707, 0.707, 0) (the notation normalises the axis, so both are the same rotation).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["decomposition_text", "factor_text", "factor_texts"]

# Within this relative distance a shorter form of a number counts as the number itself.
_EXACT_TOL = 1e-12
# Shear factors and axis components (numbers of size 1) this small are rounding noise of the
# QR decomposition, 2.2e-16 where the matrix has 0.
_NOISE = 1e-12


def _exact(x: float) -> str:
    x = float(x)
    if x == 0:
        return "0"
    for digits in (12, 15):
        text = f"{x:.{digits}g}"
        if abs(float(text) - x) <= _EXACT_TOL * max(1.0, abs(x)):
            return text
    return repr(x)


def _rounded(x: float, decimals: int) -> str:
    text = f"{float(x):.{decimals}f}"
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def factor_text(factor, decimals: int | None = None) -> str:
    """One ``transforms.analysis.BlockFactor`` as a block of the notation ("S(2, -3)")."""
    number = _exact if decimals is None else (lambda x: _rounded(x, decimals))
    params = [float(p) for p in factor.params]
    args: list[str] = []
    if factor.kind == "R":
        degrees = number(math.degrees(params.pop(0)))
        args.append(degrees + "°")
        if params:  # 3D: the axis, its largest component ±1
            axis = np.array(params)
            params = [_denoise(c) for c in axis / np.max(np.abs(axis))]
    elif factor.kind.startswith("Sh"):
        params = [_denoise(c) for c in params]
    args += [number(p) for p in params]
    return f"{factor.kind}({', '.join(args)})"


def _denoise(x: float) -> float:
    return 0.0 if abs(x) <= _NOISE else float(x)


def factor_texts(decomposition, decimals: int | None = None) -> list[str]:
    """Every factor of a Decomposition2D/3D as notation, in written order."""
    return [factor_text(f, decimals) for f in decomposition.factors()]


def decomposition_text(decomposition, decimals: int | None = None, sep: str = " · ") -> str:
    """The whole decomposition as one stack: the factors in written order, joined by ``sep``
    (" · " reads like the lecture; the notation allows it between blocks)."""
    return sep.join(factor_texts(decomposition, decimals))
