"""Counting the arithmetic of rotations, to check the lecture's comparison of matrices and
quaternions by running the code instead of trusting a table.

:class:`Counted` is a number that records every multiplication and every addition or
subtraction it takes part in, in an :class:`OpCounter`. :func:`count_operations` feeds Counted
numbers through the app's real formulas (``quaternion.qmul``, ``quaternion.rotate_vector``, ...,
which accept generic elements) and through the explicit matrix formulas :func:`matmul3` and
:func:`matvec3` below.

What counts: ``a * b`` is one multiplication, also when one side is a literal such as ``2``
(a multiplier in hardware is a multiplier; the lecture's counts include no constants, ours
say where they appear). ``a + b``, ``a - b`` and unary ``-a`` are one addition each (a sign
change is an operation too; ``+a`` is not). Operations between two plain numbers are not seen.
Anything else (division, powers, comparisons, float()) is deliberately unsupported, so a
formula cannot hide an operation from the count.
"""

from __future__ import annotations

from dataclasses import dataclass
from numbers import Number

import numpy as np

from transforms import quaternion

__all__ = [
    "LECTURE_COUNTS",
    "Counted",
    "OpCounter",
    "count_operations",
    "matmul3",
    "matvec3",
]

#: The slide "Porovnání s transformačními maticemi": (multiplications, additions/subtractions).
LECTURE_COUNTS: dict[str, tuple[int, int]] = {
    "matrix3_product": (27, 18),
    "matrix3_vector": (9, 6),
    "quaternion_product": (16, 12),
    "quaternion_rotate_vector": (21, 18),
}


@dataclass
class OpCounter:
    """Running totals shared by all the Counted numbers of one measurement."""

    muls: int = 0
    adds: int = 0

    def counts(self) -> tuple[int, int]:
        return self.muls, self.adds

    def reset(self) -> None:
        self.muls = 0
        self.adds = 0

    def wrap(self, values):
        """Counted copies of a number, or of a (nested) list or tuple of numbers."""
        if isinstance(values, (list, tuple)):
            return [self.wrap(v) for v in values]
        return Counted(values, self)


class Counted:
    """A number that reports each ``*``, ``+``, ``-`` (binary and unary) to its counter."""

    __slots__ = ("value", "counter")

    def __init__(self, value, counter: OpCounter):
        self.value = value
        self.counter = counter

    def __repr__(self) -> str:
        return f"Counted({self.value!r})"

    def _other(self, other):
        if isinstance(other, Counted):
            if other.counter is not self.counter:
                raise ValueError("cannot mix Counted numbers of two different counters")
            return other.value
        if isinstance(other, (int, float)):
            return other
        return NotImplemented

    def _add(self, result):
        self.counter.adds += 1
        return Counted(result, self.counter)

    def _mul(self, result):
        self.counter.muls += 1
        return Counted(result, self.counter)

    def __add__(self, other):
        o = self._other(other)
        return NotImplemented if o is NotImplemented else self._add(self.value + o)

    def __radd__(self, other):
        o = self._other(other)
        return NotImplemented if o is NotImplemented else self._add(o + self.value)

    def __sub__(self, other):
        o = self._other(other)
        return NotImplemented if o is NotImplemented else self._add(self.value - o)

    def __rsub__(self, other):
        o = self._other(other)
        return NotImplemented if o is NotImplemented else self._add(o - self.value)

    def __mul__(self, other):
        o = self._other(other)
        return NotImplemented if o is NotImplemented else self._mul(self.value * o)

    def __rmul__(self, other):
        o = self._other(other)
        return NotImplemented if o is NotImplemented else self._mul(o * self.value)

    def __neg__(self):
        return self._add(-self.value)

    def __pos__(self):
        return self


def _numeric(values) -> bool:
    return all(isinstance(c, Number) for c in values)


def matmul3(a, b):
    """The 3x3 matrix product A·B written out: each entry a_i0·b_0j + a_i1·b_1j + a_i2·b_2j.

    27 multiplications and 18 additions. Returns nested lists for Counted (or other generic)
    entries, a float64 array for plain numbers.
    """
    out = [
        [a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j] for j in range(3)]
        for i in range(3)
    ]
    return np.array(out, dtype=np.float64) if _numeric(sum(out, [])) else out


def matvec3(m, v):
    """The 3x3 matrix times a column vector written out: 9 multiplications, 6 additions."""
    out = [m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2] for i in range(3)]
    return np.array(out, dtype=np.float64) if _numeric(out) else out


def _measure(fn, *args) -> tuple[int, int]:
    counter = OpCounter()
    fn(*(counter.wrap(a) for a in args))
    return counter.counts()


def count_operations() -> dict[str, tuple[int, int]]:
    """(multiplications, additions/subtractions) of each operation, measured by running it.

    Keys as :data:`LECTURE_COUNTS`, plus ``"quaternion_product_sv"`` (the scalar-vector form of
    the product) and ``"quaternion_rotate_vector_naive"`` (q·v·q* as two full products and a
    conjugate). ``"quaternion_rotate_vector"`` is what ``quaternion.rotate_vector`` runs: the
    form v + w·t + u×t with t = 2(u×v). The values of the inputs do not matter, only the code.
    """
    m = [[0.5, -0.25, 1.0], [2.0, 0.75, -1.5], [0.125, 3.0, 0.5]]
    n = [[1.0, 2.0, -0.5], [0.25, -1.0, 1.5], [-2.0, 0.5, 1.0]]
    v = [1.0, -2.0, 0.5]
    q = [0.5, 0.5, -0.5, 0.5]
    r = [0.8, 0.0, 0.6, 0.0]
    return {
        "matrix3_product": _measure(matmul3, m, n),
        "matrix3_vector": _measure(matvec3, m, v),
        "quaternion_product": _measure(quaternion.qmul, q, r),
        "quaternion_product_sv": _measure(quaternion.qmul_sv, q, r),
        "quaternion_rotate_vector": _measure(quaternion.rotate_vector, q, v),
        "quaternion_rotate_vector_naive": _measure(quaternion.rotate_vector_naive, q, v),
    }
