"""What a matrix does: determinant, inverse, classification and decomposition into T·R·Sh·S.

Every function takes a 3x3 (2D) or 4x4 (3D) homogeneous matrix. A matrix whose last row is
exactly (0, ..., 0, 1) up to 1e-12 is affine; any other last row makes it projective.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from transforms.errors import Reason, SingularMatrixError, TransformError, finite_matrix
from transforms.matrices2d import _fmt, rotate2d, scale2d, shear2d, translate2d
from transforms.matrices3d import scale3d, shear_x, shear_y, translate3d

__all__ = [
    "Analysis",
    "BlockFactor",
    "Classification",
    "Decomposition2D",
    "Decomposition3D",
    "analyze",
    "classify",
    "decompose2d",
    "decompose3d",
    "determinant",
    "inverse",
]

# |det| below this fraction of the product of the row lengths (Hadamard's bound) counts as 0.
# Measured against the rows, not absolutely, so that S(1e-6, 1e-6) is still invertible.
SINGULAR_TOL = 1e-12
# How far AᵀA may be from k²·I and still count as rigid or a similarity: loose enough for
# angles typed in degrees, tight enough that a visible shear or stretch is never hidden.
METRIC_TOL = 1e-9
AFFINE_TOL = 1e-12

_AXES = "xyz"


# ---------------------------------------------------------------------------------------------
# determinant and singularity


def _det(A: np.ndarray) -> float:
    # Cofactor formulas for small matrices give exact zeros for the integer and half-integer
    # matrices of the lessons, where LU would leave 1e-17 behind.
    n = A.shape[0]
    if n == 1:
        return float(A[0, 0])
    if n == 2:
        return float(A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0])
    if n == 3:
        return float(
            A[0, 0] * (A[1, 1] * A[2, 2] - A[1, 2] * A[2, 1])
            - A[0, 1] * (A[1, 0] * A[2, 2] - A[1, 2] * A[2, 0])
            + A[0, 2] * (A[1, 0] * A[2, 1] - A[1, 1] * A[2, 0])
        )
    if _is_affine(A):
        return _det(A[:-1, :-1])
    return float(np.linalg.det(A))


def _is_affine(M: np.ndarray) -> bool:
    n = M.shape[0]
    expected = np.zeros(n)
    expected[-1] = 1.0
    return bool(np.all(np.abs(M[-1] - expected) <= AFFINE_TOL))


def _unit_rows(A: np.ndarray) -> np.ndarray | None:
    """A with every row scaled to length 1 (None if a row is zero).

    |det| of this is |det A| over Hadamard's bound (the product of the row lengths): 1 for
    perpendicular rows, 0 for dependent ones, whatever the size of the entries.
    """
    big = np.max(np.abs(A), axis=1)
    if np.any(big == 0.0):
        return None
    # Dividing by the largest entry first keeps tiny or huge rows from under/overflowing.
    R = A / big[:, None]
    return R / np.linalg.norm(R, axis=1)[:, None]


def _is_singular(A: np.ndarray) -> bool:
    """Singular up to rounding: |det A| is a negligible part of Hadamard's bound."""
    R = _unit_rows(A)
    return R is None or abs(_det(R)) <= SINGULAR_TOL


def _orientation_sign(A: np.ndarray) -> float:
    # Scaling rows by positive numbers keeps the sign of det and avoids its underflow.
    R = _unit_rows(A)
    return 0.0 if R is None else math.copysign(1.0, _det(R))


def _combo(target: int, coeffs: dict[int, float]) -> Reason:
    # The reasons are Reasons (template and fields), so state/ can word them in Czech.
    terms = []
    for i, k in coeffs.items():
        if abs(k) < 1e-12:
            continue
        kk = _fmt(abs(k))
        term = Reason("row {i}", i=i) if kk == "1" else Reason("{k}·row {i}", k=kk, i=i)
        sign = "−" if k < 0 else "+"
        terms.append((sign, term))
    if not terms:
        return Reason("row {i} = 0", i=target)
    first_sign, first = terms[0]
    parts: tuple = (("−",) if first_sign == "−" else ()) + (first,)
    for sign, term in terms[1:]:
        parts += (f" {sign} ", term)
    return Reason("row {i} = {terms}", i=target, terms=parts)


# Whole sentences rather than "{where} {verb} {onto}": another language declines the parts
# differently in each (Czech puts "a line" in one case after one verb, in another after the
# other).
_COLLAPSES = {
    (2, False, 0): Reason("the plane collapses onto a single point"),
    (2, False, 1): Reason("the plane collapses onto a line"),
    (2, False, 2): Reason("the plane collapses onto a plane"),
    (3, False, 0): Reason("space collapses onto a single point"),
    (3, False, 1): Reason("space collapses onto a line"),
    (3, False, 2): Reason("space collapses onto a plane"),
    (2, True, 0): Reason("the plane is projected onto a single point"),
    (2, True, 1): Reason("the plane is projected onto a line"),
    (2, True, 2): Reason("the plane is projected onto a plane"),
    (3, True, 0): Reason("space is projected onto a single point"),
    (3, True, 1): Reason("space is projected onto a line"),
    (3, True, 2): Reason("space is projected onto a plane"),
}


def _collapse(d: int, image_dim: int, projective: bool) -> Reason:
    return _COLLAPSES[(2 if d == 2 else 3, projective, max(image_dim, 0))]


def _and(parts: list) -> Reason:
    """ "a and b and c" as nested Reasons, each "and" translatable."""
    out = parts[0]
    for part in parts[1:]:
        out = Reason("{first} and {second}", first=out, second=part)
    return out


def _singular_reason(A: np.ndarray, projective: bool = False) -> Reason:
    """Why the square matrix A has no inverse, in words a student can check by hand.

    A is the linear part of an affine matrix, or the whole matrix when it is projective.
    """
    n = A.shape[0]
    d = n - 1 if projective else n
    scale = float(np.max(np.abs(A)))
    if scale == 0.0:
        return _det0(Reason("every entry is 0"), _collapse(d, 0, projective))
    # Relations between rows do not change with the overall size, which could underflow.
    shear_form = A
    A = A / scale
    sv = np.linalg.svd(A, compute_uv=False)
    rank = int(np.sum(sv > 1e-10 * sv[0])) if sv[0] > 0 else 0
    rank = min(rank, n - 1)
    collapse = _collapse(d, rank - 1 if projective else rank, projective)

    off = A - np.diag(np.diag(A))
    zeros = [i for i in range(n) if abs(A[i, i]) <= 1e-12]
    if not projective and zeros and np.all(np.abs(off) <= 1e-12):
        names = [f"s{_AXES[i]}" for i in zeros]
        if len(names) == 1:
            cause = Reason("the scale factor {name} is 0", name=names[0])
        else:
            cause = Reason(
                "the scale factors {names} and {last} are 0",
                names=", ".join(names[:-1]),
                last=names[-1],
            )
        return _det0(cause, collapse)

    S = shear_form
    if not projective and n == 2 and abs(S[0, 0] - 1) <= 1e-12 and abs(S[1, 1] - 1) <= 1e-12:
        shx, shy = float(S[0, 1]), float(S[1, 0])
        cause = Reason(
            "the shear factors satisfy shx*shy = 1 ({shx} × {shy} = 1)",
            shx=_fmt(shx),
            shy=_fmt(shy),
        )
        return _det0(cause, collapse)

    row_norms = np.linalg.norm(A, axis=1)
    zero_rows = [i for i in range(n) if row_norms[i] <= 1e-12]
    if zero_rows:
        i = zero_rows[0]
        if projective and i == n - 1:
            cause = Reason("the last row is all zeros (every point gets w = 0)")
        elif projective:
            cause = Reason("row {i} is all zeros", i=i)
        else:
            cause = Reason(
                "row {i} is all zeros (every point gets the same {axis})", i=i, axis=_AXES[i]
            )
        return _det0(cause, collapse)

    col_norms = np.linalg.norm(A, axis=0)
    zero_cols = [j for j in range(n) if col_norms[j] <= 1e-12]
    if zero_cols and not projective:
        j = zero_cols[0]
        cause = Reason(
            "column {j} is all zeros (the {axis} direction is squashed to nothing)",
            j=j,
            axis=_AXES[j],
        )
        return _det0(cause, collapse)

    if rank <= 1:
        # No row is zero here, so every row is a multiple of row 0.
        r = 0
        base = A[r]
        parts = [_combo(i, {r: float(A[i] @ base / (base @ base))}) for i in range(n) if i != r]
        cause = Reason("the rows are multiples of each other ({rows})", rows=_and(parts))
        return _det0(cause, collapse)

    # Rank n - 1: a left null vector y (yᵀA = 0) says which rows depend on which.
    u, _, _ = np.linalg.svd(A)
    y = u[:, -1]
    # Which row is written as the others decides the sentence, so the choice must not hang
    # on the last bits of an SVD (they differ between BLAS builds): magnitudes are compared
    # rounded, and among equals the last row is the one expressed.
    rel = np.abs(y) / float(np.max(np.abs(y)))
    support = [k for k in range(n) if rel[k] > 1e-9]
    if len(support) == 2:
        t = support[1]  # two rows: the later one as a multiple of the earlier
    else:
        t = max(support, key=lambda k: (round(float(rel[k]), 9), k))
    relation = _combo(t, {i: float(-y[i] / y[t]) for i in support if i != t})
    return _det0(Reason("the rows are dependent ({relation})", relation=relation), collapse)


def _det0(cause: Reason, collapse: Reason) -> Reason:
    return Reason("det = 0: {cause}, so {collapse}", cause=cause, collapse=collapse)


def _dim_of(M: np.ndarray) -> int:
    return M.shape[0] - 1


def determinant(M) -> float:
    """det M; for an affine matrix this is the det of its linear part (the signed area or
    volume factor)."""
    return _det(finite_matrix(M))


def inverse(M) -> np.ndarray:
    """M⁻¹, or SingularMatrixError whose ``reason`` explains why there is none."""
    M = finite_matrix(M)
    d = _dim_of(M)
    if _is_affine(M):
        A, t = M[:d, :d], M[:d, d]
        if _is_singular(A):
            raise SingularMatrixError(_singular_reason(A))
        # Built from the blocks so that the inverse's last row is exactly (0, ..., 0, 1).
        Ai = np.linalg.inv(A)
        out = np.eye(d + 1)
        out[:d, :d] = Ai
        with np.errstate(over="ignore", invalid="ignore"):
            out[:d, d] = -Ai @ t
    else:
        if _is_singular(M):
            raise SingularMatrixError(_singular_reason(M, projective=True))
        out = np.linalg.inv(M)
    return _finite_inverse(out)


def _finite_inverse(out: np.ndarray) -> np.ndarray:
    if not np.all(np.isfinite(out)):
        raise SingularMatrixError(
            Reason(
                "the matrix is invertible in principle, but its entries are so tiny that the "
                "inverse is too large for floating-point numbers"
            )
        )
    return out


# ---------------------------------------------------------------------------------------------
# classification


@dataclass(frozen=True)
class Classification:
    """kind: "linear" | "affine" | "projective"; metric: "rigid" | "similarity" | "general";
    orientation: "preserving" | "reversing" | "degenerate"; factor: how areas (2D) or volumes
    (3D) scale, |det| of the linear part; dim: 2 or 3.

    For a projective matrix the factor changes from point to point; ``factor`` is then the
    factor at the origin, |det M| / |w|^(d+1) with w = M[d, d] (inf when the origin is sent to
    infinity), and the metric is "general".
    """

    kind: str
    metric: str
    orientation: str
    factor: float
    dim: int

    def describe(self) -> str:
        what = "area" if self.dim == 2 else "volume"
        return (
            f"{self.kind}, {self.metric}, orientation {self.orientation}, "
            f"{what} factor {_fmt(self.factor).replace(chr(0x2212), '-')}"
        )


def _metric(A: np.ndarray) -> str:
    d = A.shape[0]
    I = np.eye(d)
    if np.max(np.abs(A.T @ A - I)) <= METRIC_TOL:
        return "rigid"
    # A similarity is k·(rotation or mirror); divide out the size so tiny k cannot underflow.
    B = A / np.max(np.abs(A))
    G = B.T @ B
    if np.max(np.abs(G / (np.trace(G) / d) - I)) <= METRIC_TOL:
        return "similarity"
    return "general"


def classify(M) -> Classification:
    """What kind of map M is: see :class:`Classification`."""
    M = finite_matrix(M)
    d = _dim_of(M)
    if _is_affine(M):
        A, t = M[:d, :d], M[:d, d]
        scale = max(1.0, float(np.max(np.abs(A))))
        kind = "linear" if np.all(np.abs(t) <= 1e-12 * scale) else "affine"
        singular = _is_singular(A)
        sign = _orientation_sign(A)
        factor = 0.0 if singular else abs(_det(A))
        metric = "general" if singular else _metric(A)
    else:
        kind, metric = "projective", "general"
        singular = _is_singular(M)
        sign = _orientation_sign(M)
        w = float(M[d, d])
        if singular:
            factor = 0.0
        else:
            factor = math.inf if w == 0.0 else abs(_det(M)) / abs(w) ** (d + 1)
    if singular:
        orientation = "degenerate"
    else:
        orientation = "preserving" if sign > 0 else "reversing"
    return Classification(kind, metric, orientation, float(factor), d)


# ---------------------------------------------------------------------------------------------
# decomposition


def _check_decomposable(M: np.ndarray, d: int) -> None:
    if not _is_affine(M):
        last = ", ".join(_fmt(x) for x in M[-1])
        want = ", ".join(["0"] * d + ["1"])
        raise TransformError(
            Reason(
                "the last row is ({last}), not ({want}): a projective matrix has no "
                "T·R·Sh·S decomposition",
                last=last,
                want=want,
            )
        )
    A = M[:d, :d]
    if _is_singular(A):
        raise SingularMatrixError(
            Reason(
                "{reason}; a collapsed map has no T·R·Sh·S decomposition (one scale factor "
                "would be 0 and the rotation undefined)",
                reason=_singular_reason(A),
            )
        )


@dataclass(frozen=True, eq=False)
class BlockFactor:
    """One factor of a decomposition as a block of the stack notation.

    ``kind`` names the block (T, R, Sh, S in 2D; T, R, ShY, ShX, S in 3D), ``params`` are its
    numbers in the notation's order with the angle in radians (R's first; a 3D R is
    R(angle, ax, ay, az) with a unit axis), and ``matrix`` is the block's homogeneous matrix.
    transforms/ knows no notation: ``state.decomposition`` writes these as text.
    """

    kind: str
    params: tuple[float, ...]
    matrix: np.ndarray


def _product(factors: list[BlockFactor], size: int) -> np.ndarray:
    out = np.eye(size)
    for f in factors:
        out = out @ f.matrix
    return out


@dataclass(frozen=True)
class Decomposition2D:
    """M = T(tx, ty) · R(angle) · Sh(shear, 0) · S(sx, sy), with sx >= 0.

    A reflection is carried by sy < 0; ``angle`` is in radians, in (-π, π].
    """

    translation: tuple[float, float]
    angle: float
    shear: float
    scale: tuple[float, float]

    def factors(self) -> list[BlockFactor]:
        """The blocks in written order: T, R, Sh, S."""
        tx, ty = self.translation
        sx, sy = self.scale
        return [
            BlockFactor("T", (tx, ty), translate2d(tx, ty)),
            BlockFactor("R", (self.angle,), rotate2d(self.angle)),
            BlockFactor("Sh", (self.shear, 0.0), shear2d(self.shear, 0.0)),
            BlockFactor("S", (sx, sy), scale2d(sx, sy)),
        ]

    def recompose(self) -> np.ndarray:
        return _product(self.factors(), 3)


def decompose2d(M) -> Decomposition2D:
    """Split an invertible affine 3x3 matrix into T · R · Sh · S (QR of its linear part).

    The linear part is A = R · U with U = Sh·S = [[sx, shear·sy], [0, sy]] upper triangular:
    the first column of A fixes sx (its length) and the angle (its direction); the rest of U
    is Rᵀ·A. Raises SingularMatrixError or TransformError with the reason when there is none.
    """
    M = finite_matrix(M, sizes=(3,))
    _check_decomposable(M, 2)
    A = M[:2, :2]
    a0 = A[:, 0]
    sx = math.hypot(a0[0], a0[1])
    angle = math.atan2(a0[1], a0[0])
    c, s = a0[0] / sx, a0[1] / sx
    u01 = c * A[0, 1] + s * A[1, 1]
    sy = -s * A[0, 1] + c * A[1, 1]
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        shear = u01 / sy
    _check_finite_decomposition((shear,))
    return Decomposition2D(
        translation=(float(M[0, 2]), float(M[1, 2])),
        angle=float(angle),
        shear=float(shear),
        scale=(float(sx), float(sy)),
    )


def _check_finite_decomposition(values) -> None:
    if not all(math.isfinite(v) for v in values):
        raise SingularMatrixError(
            Reason(
                "the matrix is so close to singular that its shear factor is too large for "
                "floating-point numbers; no T·R·Sh·S decomposition can be shown"
            )
        )


def _axis_angle(R: np.ndarray) -> tuple[np.ndarray, float]:
    """Axis and angle in [0, π] of a rotation matrix, stable near 0 and near π."""
    skew = 0.5 * np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    sin = float(np.linalg.norm(skew))
    cos = (float(np.trace(R)) - 1.0) / 2.0
    angle = math.atan2(sin, cos)
    if angle < 1e-12:
        return np.array([0.0, 0.0, 1.0]), 0.0
    if cos > -0.9:
        return skew / sin, angle
    # Near 180° the skew part vanishes, but R + Rᵀ - 2·cos·I = 2·(1 - cos)·a·aᵀ still holds
    # the axis a in every non-zero column.
    B = R + R.T - 2.0 * cos * np.eye(3)
    norms = np.round(np.linalg.norm(B, axis=0) / float(np.max(np.linalg.norm(B, axis=0))), 9)
    col = B[:, int(np.argmax(norms))]  # the first of equal columns, whatever the rounding
    axis = col / np.linalg.norm(col)
    if sin > 1e-9:
        if float(axis @ skew) < 0:
            axis = -axis
    elif _first_significant(axis) < 0:
        # At 180° the axis and its opposite are the same rotation and the skew part is only
        # rounding noise: the printed axis gets its first clear component positive.
        axis = -axis
    return axis + 0.0, angle


def _first_significant(v) -> float:
    for c in v:
        if abs(c) > 1e-9:
            return float(c)
    return 0.0


@dataclass(frozen=True, eq=False)
class Decomposition3D:
    """M = T · R · Sh · S with R a proper rotation (det +1) and
    Sh = [[1, xy, xz], [0, 1, yz], [0, 0, 1]] unit upper triangular.

    sx, sy >= 0; a reflection is carried by sz < 0. In the lecture's shears,
    Sh = ShY(0, yz) · ShX(xy, xz).
    """

    translation: tuple[float, float, float]
    rotation: np.ndarray
    shear: tuple[float, float, float]
    scale: tuple[float, float, float]

    def factors(self) -> list[BlockFactor]:
        """The blocks in written order: T, R, ShY, ShX, S (Sh = ShY(0, yz) · ShX(xy, xz)).

        R's matrix is :attr:`rotation` itself; R(angle, axis) in the notation is the same
        rotation to rounding (axis and angle are read from it, stable near 0° and 180°).
        """
        xy, xz, yz = self.shear
        r4 = np.eye(4)
        r4[:3, :3] = self.rotation
        axis, angle = _axis_angle(self.rotation)
        return [
            BlockFactor("T", tuple(self.translation), translate3d(*self.translation)),
            BlockFactor("R", (angle, *(float(c) for c in axis)), r4),
            BlockFactor("ShY", (0.0, yz), shear_y(0.0, yz)),
            BlockFactor("ShX", (xy, xz), shear_x(xy, xz)),
            BlockFactor("S", tuple(self.scale), scale3d(*self.scale)),
        ]

    def recompose(self) -> np.ndarray:
        return _product(self.factors(), 4)


def decompose3d(M) -> Decomposition3D:
    """Split an invertible affine 4x4 matrix into T · R · Sh · S (QR of its linear part).

    A = R · U with U = Sh·S upper triangular; Householder QR gives it up to signs, which are
    fixed so that sx, sy > 0 and det R = +1 (a reflection then shows up as sz < 0).
    """
    M = finite_matrix(M, sizes=(4,))
    _check_decomposable(M, 3)
    A = M[:3, :3]
    Q, U = np.linalg.qr(A)
    signs = np.where(np.diag(U) < 0, -1.0, 1.0)
    Q = Q * signs  # flips columns of Q
    U = signs[:, None] * U  # and the matching rows of U, so Q·U is unchanged
    if _det(Q) < 0:
        Q[:, 2] = -Q[:, 2]
        U[2, :] = -U[2, :]
    sx, sy, sz = float(U[0, 0]), float(U[1, 1]), float(U[2, 2])
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        _check_finite_decomposition((U[0, 1] / sy, U[0, 2] / sz, U[1, 2] / sz))
    return Decomposition3D(
        translation=(float(M[0, 3]), float(M[1, 3]), float(M[2, 3])),
        rotation=Q,
        shear=(float(U[0, 1] / sy), float(U[0, 2] / sz), float(U[1, 2] / sz)),
        scale=(sx, sy, sz),
    )


# ---------------------------------------------------------------------------------------------
# everything at once


@dataclass(frozen=True, eq=False)
class Analysis:
    """All of the above for one matrix, for the analysis panel and the command line."""

    det: float
    inverse: np.ndarray | None
    inverse_reason: Reason | None
    classification: Classification
    decomposition: Decomposition2D | Decomposition3D | None
    decomposition_reason: Reason | str | None


def analyze(M) -> Analysis:
    """Determinant, inverse (or why not), classification and decomposition (or why not)."""
    M = finite_matrix(M)
    try:
        inv, inv_reason = inverse(M), None
    except SingularMatrixError as e:
        inv, inv_reason = None, e.reason
    try:
        dec = decompose2d(M) if M.shape[0] == 3 else decompose3d(M)
        dec_reason = None
    except TransformError as e:
        dec, dec_reason = None, e.reason
    return Analysis(
        det=determinant(M),
        inverse=inv,
        inverse_reason=inv_reason,
        classification=classify(M),
        decomposition=dec,
        decomposition_reason=dec_reason,
    )
