"""What the quaternion calculator shows, computed once from its inputs q, r and v.

Every number of the calculator's panel is here, so the panel only formats (and the lesson
checks read the same values): the product q·r in both of the lecture's forms with their
parts, conjugate, magnitude, inverse, normalised, q·q*, q·v·q* step by step, r·q against q·r,
q and −q, the matrix R(q) and the slide's transposed R(q) (erratum 4), which is the rotation
of q*, the other way round.

A value that does not exist (the inverse of the zero quaternion, the rotation of a quaternion
that is none) is None, with the reason in :attr:`Calculation.problems` (English templates with
their Czech registered here, put into words by ``state.i18n.tr``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from state.i18n import N_
from transforms import quaternion as Q

#: How far |q| may be from 1 and still count as a unit quaternion.
UNIT_TOL = 1e-9

#: The multiplication table of the units 1, i, j, k: row · column, as (sign, unit).
IJK_TABLE = (
    (("+", "1"), ("+", "i"), ("+", "j"), ("+", "k")),
    (("+", "i"), ("-", "1"), ("+", "k"), ("-", "j")),
    (("+", "j"), ("-", "k"), ("-", "1"), ("+", "i")),
    (("+", "k"), ("+", "j"), ("-", "i"), ("-", "1")),
)
UNITS = ("1", "i", "j", "k")


@dataclass(frozen=True, eq=False)
class Rotation:
    """A non-zero quaternion as a rotation: its unit form, axis, angle and matrices."""

    unit: np.ndarray  # the normalised quaternion
    axis: np.ndarray  # unit axis (AXIS_AT_ZERO_ANGLE for no rotation)
    angle: float  # radians, 0..π
    matrix: np.ndarray  # 3x3, column vectors (glm.mat3_cast)

    @classmethod
    def of(cls, q) -> Rotation | None:
        if Q.norm(q) == 0.0:
            return None
        axis, angle = Q.to_axis_angle(q)
        return cls(Q.normalize(q), axis, angle, Q.to_matrix(q))


@dataclass(frozen=True, eq=False)
class Product:
    """q1·q2 in the two forms of the lecture, with the parts of the scalar-vector form."""

    components: np.ndarray  # the component formula (quaternion.qmul)
    scalar_vector: np.ndarray  # ⟨s1s2 − v1·v2, s1v2 + s2v1 + v1×v2⟩ (quaternion.qmul_sv)
    s1s2: float
    v1_dot_v2: float
    s1v2: np.ndarray
    s2v1: np.ndarray
    v1_cross_v2: np.ndarray

    @classmethod
    def of(cls, q1, q2) -> Product:
        a, b = np.asarray(q1, dtype=float), np.asarray(q2, dtype=float)
        return cls(
            components=Q.qmul(a, b),
            scalar_vector=Q.qmul_sv(a, b),
            s1s2=float(a[0] * b[0]),
            v1_dot_v2=float(a[1:] @ b[1:]),
            s1v2=a[0] * b[1:],
            s2v1=b[0] * a[1:],
            v1_cross_v2=np.cross(a[1:], b[1:]),
        )

    @property
    def forms_agree(self) -> bool:
        scale = max(1.0, float(np.max(np.abs(self.components))))
        return bool(np.allclose(self.components, self.scalar_vector, atol=1e-12 * scale))


@dataclass(frozen=True, eq=False)
class VectorRotation:
    """v′ = q·v·q* step by step: v as the pure quaternion (0, v), p = q·v, then p·q*."""

    pure: np.ndarray  # (0, vx, vy, vz)
    qv: np.ndarray  # p = q·v
    qvq: np.ndarray  # p·q* = (0, v″), v″ = |q|²·(the rotated v)
    scale: float  # |q|²: 1 for a unit q
    rotated: np.ndarray  # the rotated v (q normalised first): quaternion.rotate_vector
    by_matrix: np.ndarray  # R(q)·v, the same vector through the matrix


@dataclass(frozen=True, eq=False)
class Calculation:
    q: np.ndarray
    r: np.ndarray
    v: np.ndarray
    product: Product  # q·r
    reverse: Product  # r·q
    conjugate: np.ndarray  # q*
    norm: float  # |q|
    norm_squared: float
    inverse: np.ndarray | None  # q⁻¹ = q*/|q|²
    normalized: np.ndarray | None  # q/|q|
    q_times_conjugate: np.ndarray  # q·q* = |q|² (erratum 6)
    conjugate_times_q: np.ndarray  # q*·q
    rotation_q: Rotation | None
    rotation_r: Rotation | None
    rotation_neg_q: Rotation | None  # −q: the same rotation
    first_q_then_r: Rotation | None  # r·q
    first_r_then_q: Rotation | None  # q·r
    slide_matrix: np.ndarray | None  # the slide's R(q): the transpose (erratum 4)
    slide_rotation: Rotation | None  # which rotation the slide's matrix is: that of q*
    vector: VectorRotation | None
    problems: dict[str, str] = field(default_factory=dict)

    @property
    def is_unit(self) -> bool:
        return abs(self.norm - 1.0) <= UNIT_TOL

    def value(self, name: str) -> np.ndarray | None:
        """A checked value by name (lesson goals): q, r, v, product (q·r), reverse (r·q),
        conjugate, inverse, normalized, q_times_conjugate, rotated (the rotated v)."""
        if name == "rotated":
            return None if self.vector is None else self.vector.rotated
        if name in ("product", "reverse"):
            return getattr(self, name).components
        value = getattr(self, name)
        return None if value is None else np.asarray(value)


CALCULATOR_VALUES = (
    "q",
    "r",
    "v",
    "product",
    "reverse",
    "conjugate",
    "inverse",
    "normalized",
    "q_times_conjugate",
    "rotated",
)


def calculate(q, r, v) -> Calculation:
    """Everything the calculator shows for the quaternions q, r and the vector v."""
    q = np.asarray(q, dtype=float)
    r = np.asarray(r, dtype=float)
    v = np.asarray(v, dtype=float)
    problems: dict[str, str] = {}
    norm = Q.norm(q)
    conj = Q.conjugate(q)
    if norm == 0.0:
        inverse = normalized = None
        problems["inverse"] = N_("the zero quaternion has no inverse")
        problems["normalized"] = N_(
            "the zero quaternion has no direction, so it cannot be normalised"
        )
        problems["rotation_q"] = N_("the zero quaternion is no rotation")
    else:
        inverse = Q.inverse(q)
        normalized = Q.normalize(q)
    if Q.norm(r) == 0.0:
        problems["rotation_r"] = N_("the zero quaternion is no rotation")
    rot_q = Rotation.of(q)
    vector = None
    slide = slide_rotation = None
    if rot_q is not None:
        pure = np.array([0.0, *v])
        qv = Q.qmul(q, pure)
        qvq = Q.qmul(qv, conj)
        vector = VectorRotation(
            pure=pure,
            qv=qv,
            qvq=qvq + 0.0,
            scale=norm * norm,
            rotated=Q.rotate_vector(q, v),
            by_matrix=rot_q.matrix @ v,
        )
        slide = Q.to_matrix_slide(q)
        slide_rotation = Rotation.of(conj)
    return Calculation(
        q=q,
        r=r,
        v=v,
        product=Product.of(q, r),
        reverse=Product.of(r, q),
        conjugate=conj,
        norm=norm,
        norm_squared=norm * norm,
        inverse=inverse,
        normalized=normalized,
        q_times_conjugate=Q.qmul(q, conj),
        conjugate_times_q=Q.qmul(conj, q),
        rotation_q=rot_q,
        rotation_r=Rotation.of(r),
        rotation_neg_q=Rotation.of(-q),
        first_q_then_r=Rotation.of(Q.compose(q, r)),
        first_r_then_q=Rotation.of(Q.compose(r, q)),
        slide_matrix=slide,
        slide_rotation=slide_rotation,
        vector=vector,
        problems=problems,
    )
