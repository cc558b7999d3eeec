"""Counting the arithmetic of rotations, to check the lecture's comparison of matrices and
quaternions by running the code instead of trusting a table.

:class:`Counted` is a number that records every multiplication and every addition or
subtraction it takes part in, in an :class:`OpCounter`. :func:`count_operations` feeds Counted
numbers through the app's real formulas (``quaternion.qmul``, ``quaternion.to_matrix``,
``quaternion.rotate_vector``, ..., which accept generic elements) and through the explicit
matrix formulas :func:`matmul3` and :func:`matvec3` below; :func:`operation_table` puts the
results beside the lecture's figures.

What counts: ``a * b`` is one multiplication, also when one side is a literal such as ``2``
(a multiplier in hardware is a multiplier). ``a + b``, ``a - b`` and unary ``-a`` are one
addition each (a sign change is an operation too; ``+a`` is not). Operations between two plain
numbers are not seen. Anything else (division, powers, comparisons, float()) is deliberately
unsupported, so a formula cannot hide an operation from the count.

The lecture's 21 multiplications and 18 additions for rotating a vector with a quaternion are
the path GPUs take: the quaternion is turned into a 3×3 matrix (12 and 12, three of the
multiplications being the doublings 2x, 2y, 2z) and the matrix multiplies the vector (9 and 6).
Both parts are measured here, from ``quaternion.to_matrix`` and :func:`matvec3`.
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
    "OperationRow",
    "constant_multiplications",
    "count_operations",
    "matmul3",
    "matvec3",
    "operation_table",
    "quaternion_to_matrix_as_written",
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
    #: How many of ``muls`` had a plain number (a constant such as 2) on one side.
    constant_muls: int = 0

    def counts(self) -> tuple[int, int]:
        return self.muls, self.adds

    def reset(self) -> None:
        self.muls = 0
        self.adds = 0
        self.constant_muls = 0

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

    def _mul(self, result, other):
        self.counter.muls += 1
        if not isinstance(other, Counted):
            self.counter.constant_muls += 1
        return Counted(result, self.counter)

    def __mul__(self, other):
        o = self._other(other)
        return NotImplemented if o is NotImplemented else self._mul(self.value * o, other)

    def __rmul__(self, other):
        o = self._other(other)
        return NotImplemented if o is NotImplemented else self._mul(o * self.value, other)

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


def quaternion_to_matrix_as_written(q):
    """R(q) evaluated entry by entry as its formula reads, 2·(x·y − w·z) and so on (the
    column-vector matrix, erratum 4), sharing nothing: every entry pays its own doubling.

    Only for counting, beside ``quaternion.to_matrix``, which doubles x, y and z once first and
    gives the same numbers bit for bit. Nested lists for Counted entries, an array otherwise.
    """
    w, x, y, z = q
    out = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ]
    return np.array(out, dtype=np.float64) if _numeric(sum(out, [])) else out


def _rotate_via_matrix(q, v):
    return matvec3(quaternion.to_matrix(q), v)


def _rotate_via_general_products(q, v):
    # q·v·q* through the general product: v's real part is a literal 0 that is multiplied,
    # the conjugate's signs are computed, and the real part of the result is computed too.
    p = quaternion.qmul(quaternion.qmul(q, (0, *v)), quaternion.conjugate(q))
    return tuple(p)[1:]


def _measure(fn, *args) -> tuple[int, int]:
    return _run(fn, *args).counts()


def _run(fn, *args) -> OpCounter:
    counter = OpCounter()
    fn(*(counter.wrap(a) for a in args))
    return counter


def constant_multiplications(key: str) -> int:
    """How many of the multiplications counted for ``key`` (of :func:`count_operations`) are by
    a constant such as 2."""
    fn, args = _operations()[key]
    return _run(fn, *args).constant_muls


# Sample inputs: the values do not change the counts (no formula branches on them).
_M = [[0.5, -0.25, 1.0], [2.0, 0.75, -1.5], [0.125, 3.0, 0.5]]
_N = [[1.0, 2.0, -0.5], [0.25, -1.0, 1.5], [-2.0, 0.5, 1.0]]
_V = [1.0, -2.0, 0.5]
_Q = [0.5, 0.5, -0.5, 0.5]
_R = [0.8, 0.0, 0.6, 0.0]


def _operations() -> dict:
    # Looked up when measured, so a test can swap a kernel and see every figure follow.
    return {
        "matrix3_product": (matmul3, (_M, _N)),
        "matrix3_vector": (matvec3, (_M, _V)),
        "quaternion_product": (quaternion.qmul, (_Q, _R)),
        "quaternion_product_sv": (quaternion.qmul_sv, (_Q, _R)),
        "quaternion_to_matrix": (quaternion.to_matrix, (_Q,)),
        "quaternion_to_matrix_as_written": (quaternion_to_matrix_as_written, (_Q,)),
        "quaternion_rotate_vector": (quaternion.rotate_vector, (_Q, _V)),
        "quaternion_rotate_vector_naive": (quaternion.rotate_vector_naive, (_Q, _V)),
        "quaternion_rotate_vector_general": (_rotate_via_general_products, (_Q, _V)),
        "quaternion_rotate_vector_via_matrix": (_rotate_via_matrix, (_Q, _V)),
    }


def count_operations() -> dict[str, tuple[int, int]]:
    """(multiplications, additions/subtractions) of each operation, measured by running it.

    ``"matrix3_product"``, ``"matrix3_vector"``: :func:`matmul3`, :func:`matvec3`.
    ``"quaternion_product"``, ``"quaternion_product_sv"``: ``quaternion.qmul`` and its
    scalar-vector form ``qmul_sv``. ``"quaternion_to_matrix"``: ``quaternion.to_matrix``;
    ``"quaternion_to_matrix_as_written"``: :func:`quaternion_to_matrix_as_written`.
    ``"quaternion_rotate_vector"``: ``quaternion.rotate_vector``, the form v + w·t + u×t with
    t = 2(u×v). ``"quaternion_rotate_vector_naive"``: ``quaternion.rotate_vector_naive``,
    q·v·q* written out without the terms that are 0. ``"quaternion_rotate_vector_general"``:
    q·v·q* through two general products, zeros and all. ``"quaternion_rotate_vector_via_matrix"``:
    ``quaternion.to_matrix`` then :func:`matvec3`, in one measurement.
    """
    return {key: _measure(fn, *args) for key, (fn, args) in _operations().items()}


@dataclass(frozen=True)
class OperationRow:
    """One line of :func:`operation_table`: what is computed, what it cost when it ran, and the
    lecture's figure for it (None where the lecture gives none). ``name``/``note`` are English,
    ``name_cs``/``note_cs`` Czech; a note quotes only measured counts."""

    key: str
    name: str
    name_cs: str
    muls: int
    adds: int
    lecture: tuple[int, int] | None
    note: str
    note_cs: str

    @property
    def matches_lecture(self) -> bool | None:
        return None if self.lecture is None else (self.muls, self.adds) == self.lecture


def _pair(counts: tuple[int, int]) -> str:
    return f"{counts[0]}/{counts[1]}"


def operation_table() -> list[OperationRow]:
    """The lecture's comparison of matrices and quaternions, every count measured now.

    Rows: composing two rotations as 3×3 matrices and as quaternions; rotating one vector with
    a 3×3 matrix, with q·v·q* written out, with the optimised v + w·t + u×t, and by turning q
    into a matrix first (that matrix alone in its own row). Counts are multiplications/additions.
    """
    c = count_operations()
    lec = LECTURE_COUNTS
    mv, qm = c["matrix3_vector"], c["quaternion_to_matrix"]
    doublings = constant_multiplications("quaternion_to_matrix")
    general, written = c["quaternion_rotate_vector_general"], c["quaternion_to_matrix_as_written"]

    def row(key, measured, lecture, name, name_cs, note, note_cs) -> OperationRow:
        return OperationRow(key, name, name_cs, *c[measured], lecture, note, note_cs)

    return [
        row(
            "compose_matrices",
            "matrix3_product",
            lec["matrix3_product"],
            "compose two rotations as 3×3 matrices",
            "složení dvou otočení jako matic 3×3",
            "each of the 9 entries is a row times a column",
            "každý z 9 prvků je součin řádku a sloupce",
        ),
        row(
            "compose_quaternions",
            "quaternion_product",
            lec["quaternion_product"],
            "compose two rotations as quaternions",
            "složení dvou otočení jako kvaternionů",
            "the Hamilton product r·q; the scalar-vector form costs the same "
            f"({_pair(c['quaternion_product_sv'])})",
            "Hamiltonův součin r·q; tvar skalár-vektor stojí stejně "
            f"({_pair(c['quaternion_product_sv'])})",
        ),
        row(
            "rotate_matrix",
            "matrix3_vector",
            lec["matrix3_vector"],
            "rotate a vector with a 3×3 matrix",
            "otočení vektoru maticí 3×3",
            "M·v: three rows times the vector",
            "M·v: tři řádky krát vektor",
        ),
        row(
            "rotate_qvq",
            "quaternion_rotate_vector_naive",
            None,
            "rotate a vector by q·v·q* written out",
            "otočení vektoru výpočtem q·v·q*",
            "two products without the terms that are 0 (v's real part, the result's real "
            f"part); through two general products it would be {_pair(general)}",
            "dva součiny bez členů, které jsou 0 (reálná část v i výsledku); přes dva obecné "
            f"součiny by to bylo {_pair(general)}",
        ),
        row(
            "rotate_optimised",
            "quaternion_rotate_vector",
            None,
            "rotate a vector by v + w·t + u×t, t = 2(u×v)",
            "otočení vektoru jako v + w·t + u×t, t = 2(u×v)",
            "the form the app uses for one vector (quaternion.rotate_vector)",
            "tvar, kterým aplikace otáčí jeden vektor (quaternion.rotate_vector)",
        ),
        row(
            "rotate_via_matrix",
            "quaternion_rotate_vector_via_matrix",
            lec["quaternion_rotate_vector"],
            "rotate a vector: quaternion → matrix, then M·v",
            "otočení vektoru: kvaternion → matice, pak M·v",
            f"the lecture's figure: the matrix ({_pair(qm)}) plus M·v ({_pair(mv)}); for many "
            f"vectors the matrix is made once and each vector costs {_pair(mv)}",
            f"číslo z přednášky: matice ({_pair(qm)}) a k tomu M·v ({_pair(mv)}); pro mnoho "
            f"vektorů se matice sestaví jednou a každý vektor stojí {_pair(mv)}",
        ),
        row(
            "quaternion_to_matrix",
            "quaternion_to_matrix",
            None,
            "quaternion → 3×3 matrix",
            "kvaternion → matice 3×3",
            f"{doublings} of the multiplications are the doublings 2x, 2y, 2z "
            f"(quaternion.to_matrix); each entry written as 2(xy − wz) costs {_pair(written)}",
            f"{doublings} z násobení jsou zdvojení 2x, 2y, 2z (quaternion.to_matrix); každý "
            f"prvek zvlášť jako 2(xy − wz) stojí {_pair(written)}",
        ),
    ]
