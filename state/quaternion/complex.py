"""Complex numbers and 2D rotation, the lecture's way into quaternions.

Multiplying z = x + yi by w = |w|·e^{iα} turns z by α about the origin and scales it by |w|:
the 2D blocks R(α) and S(|w|) (which commute), and the matrix [[a, −b], [b, a]] for w = a + bi.
A unit w (|w| = 1) is a pure rotation, as a unit quaternion is in 3D.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class ComplexProduct:
    z: complex
    w: complex
    product: complex  # z·w
    modulus: float  # |w|
    angle: float | None  # arg w in radians, (−π, π]; None for w = 0
    matrix: np.ndarray  # 2x2 [[a, −b], [b, a]]: z·w as a matrix times (x, y)

    @classmethod
    def of(cls, z, w) -> ComplexProduct:
        """From (re, im) pairs or complex numbers."""
        zc = complex(*z) if not isinstance(z, complex) else z
        wc = complex(*w) if not isinstance(w, complex) else w
        modulus = abs(wc)
        angle = math.atan2(wc.imag, wc.real) if modulus > 0.0 else None
        a, b = wc.real, wc.imag
        return cls(
            z=zc,
            w=wc,
            product=zc * wc,
            modulus=modulus,
            angle=angle,
            matrix=np.array([[a, -b], [b, a]]),
        )

    @property
    def is_unit(self) -> bool:
        return abs(self.modulus - 1.0) <= 1e-9

    def blocks(self) -> str:
        """The 2D blocks of multiplying by w, in the stack notation (R after S, they commute)."""
        if self.angle is None:
            return "S(0)"
        deg = math.degrees(self.angle)
        parts = [f"R({deg:.6g}deg)"]
        if not self.is_unit:
            parts.append(f"S({self.modulus:.6g})")
        return " ".join(parts)
