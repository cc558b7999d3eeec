"""Quaternions q = w + xi + yj + zk, stored as float64 arrays ``(w, x, y, z)`` as in the lecture.

Other libraries order the components differently (scipy: ``x, y, z, w``; ``glm.dquat(w, x, y,
z)`` constructs in our order but GLM stores ``x, y, z, w`` in memory); convert at the boundary.

Rotation conventions are GLM's: column vectors, right-handed, radians; :func:`to_matrix` equals
``glm.mat3_cast``. A quaternion that stands for a rotation is normalised before it is used as
one (:func:`to_matrix`, :func:`rotate_vector`, :func:`to_axis_angle`, :func:`slerp`), so any
non-zero multiple of a unit quaternion gives the same rotation; the algebra (:func:`qmul`,
:func:`conjugate`, ...) never normalises.

Generic elements: :func:`qmul`, :func:`qmul_sv`, :func:`conjugate`, :func:`compose`,
:func:`to_matrix`, :func:`rotate_vector` and :func:`rotate_vector_naive` also accept sequences
whose elements are not plain numbers (for example :class:`transforms.opcount.Counted`, or
symbols). They then run the very same formulas on those elements, skip validation and
normalisation (the caller promises a unit quaternion) and return tuples. That is how
``opcount`` counts the operations of the code the app really runs, instead of a copy of it.
"""

from __future__ import annotations

import cmath
import math
from numbers import Number

import numpy as np

from transforms.errors import TransformError, finite_matrix, finite_scalar, finite_vector

__all__ = [
    "AXIS_AT_ZERO_ANGLE",
    "ROTATION_TOL",
    "complex_rotation",
    "compose",
    "conjugate",
    "dot",
    "from_axis_angle",
    "from_matrix",
    "identity",
    "inverse",
    "nlerp",
    "norm",
    "normalize",
    "qmul",
    "qmul_sv",
    "rotate_complex",
    "rotate_vector",
    "rotate_vector_naive",
    "slerp",
    "slerp_unflipped",
    "to_axis_angle",
    "to_matrix",
    "to_matrix4",
    "to_matrix_slide",
]

#: The axis :func:`to_axis_angle` reports for the identity rotation (angle 0), where every axis
#: is equally right.
AXIS_AT_ZERO_ANGLE = (1.0, 0.0, 0.0)

#: How far a matrix may be from a rotation (largest entry of RᵀR − I, and |det R − 1|) and still
#: be accepted by :func:`from_matrix`: loose enough for matrices typed with 6-7 digits.
ROTATION_TOL = 1e-6

# Below this sine of the 4D angle between the two quaternions, slerp's division by sin(θ)
# loses more precision than nlerp's approximation error (about θ³), so it falls back to nlerp.
_SLERP_MIN_SIN = 1e-10

_NAMES = "wxyz"


# --------------------------------------------------------------------------------------------
# Input handling: plain numbers become validated float64 arrays, anything else passes through.


def _is_generic(seq) -> bool:
    if isinstance(seq, np.ndarray):
        return seq.dtype == object
    if isinstance(seq, (str, bytes)):
        return False
    try:
        items = list(seq)
    except TypeError:
        return False
    # Nested lists and arrays are numeric input of the wrong shape, reported by _quat.
    plain = (Number, np.ndarray, list, tuple, str, bytes)
    return any(not isinstance(c, plain) for c in items)


def _quat(q, name: str = "the quaternion") -> np.ndarray:
    """``q`` as a new float64 array (w, x, y, z), or a TransformError a student can read."""
    if isinstance(q, (str, bytes)):
        raise TransformError(f"{name} must be 4 numbers (w, x, y, z), got the text {q!r}")
    try:
        raw = np.asarray(q)
    except (TypeError, ValueError):
        raise TransformError(f"{name} must be 4 numbers (w, x, y, z)") from None
    if np.iscomplexobj(raw):
        raise TransformError(f"{name} must be 4 real numbers (w, x, y, z), got complex ones")
    try:
        a = np.array(raw, dtype=np.float64)
    except (TypeError, ValueError):
        raise TransformError(f"{name} must be 4 numbers (w, x, y, z)") from None
    if a.shape != (4,):
        raise TransformError(f"{name} needs 4 numbers (w, x, y, z), got shape {a.shape}")
    for i in range(4):
        if not math.isfinite(a[i]):
            word = "NaN (not a number)" if math.isnan(a[i]) else "infinite"
            raise TransformError(f"the {_NAMES[i]} component of {name} is {word}")
    return a


def _parts(q, name: str = "the quaternion"):
    """The four components and whether they are generic (not plain numbers)."""
    if _is_generic(q):
        items = tuple(q)
        if len(items) != 4:
            raise TransformError(f"{name} needs 4 components (w, x, y, z), got {len(items)}")
        return items, True
    return tuple(_quat(q, name).tolist()), False


def _vec3_parts(v, name: str = "the vector"):
    if _is_generic(v):
        items = tuple(v)
        if len(items) != 3:
            raise TransformError(f"{name} needs 3 components (x, y, z), got {len(items)}")
        return items, True
    return tuple(finite_vector(v, name, 3).tolist()), False


def _pack(values, generic: bool):
    return tuple(values) if generic else np.array(values, dtype=np.float64)


# --------------------------------------------------------------------------------------------
# Algebra


def identity() -> np.ndarray:
    """The identity rotation 1 + 0i + 0j + 0k."""
    return np.array([1.0, 0.0, 0.0, 0.0])


def qmul(q0, q1):
    """The Hamilton product q0·q1 in component form, written as on the lecture slide.

    16 multiplications and 12 additions/subtractions. Not commutative: q0·q1 ≠ q1·q0 in general.
    """
    (w0, x0, y0, z0), g0 = _parts(q0, "the first quaternion")
    (w1, x1, y1, z1), g1 = _parts(q1, "the second quaternion")
    w = w0 * w1 - x0 * x1 - y0 * y1 - z0 * z1
    x = x0 * w1 + w0 * x1 + y0 * z1 - z0 * y1
    y = y0 * w1 + w0 * y1 + z0 * x1 - x0 * z1
    z = z0 * w1 + w0 * z1 + x0 * y1 - y0 * x1
    return _pack((w, x, y, z), g0 or g1)


def qmul_sv(q0, q1):
    """The same product in scalar-vector form ⟨s0·s1 − v0·v1, s0·v1 + s1·v0 + v0×v1⟩.

    Kept as a separate implementation (not a call to :func:`qmul`) so the two forms of the
    lecture can be checked against each other.
    """
    (s0, a0, b0, c0), g0 = _parts(q0, "the first quaternion")
    (s1, a1, b1, c1), g1 = _parts(q1, "the second quaternion")
    v0_dot_v1 = a0 * a1 + b0 * b1 + c0 * c1
    cross = (b0 * c1 - c0 * b1, c0 * a1 - a0 * c1, a0 * b1 - b0 * a1)
    s = s0 * s1 - v0_dot_v1
    v = (
        s0 * a1 + s1 * a0 + cross[0],
        s0 * b1 + s1 * b0 + cross[1],
        s0 * c1 + s1 * c0 + cross[2],
    )
    return _pack((s, *v), g0 or g1)


def conjugate(q):
    """q* = w − xi − yj − zk. For a unit quaternion this is also the inverse."""
    (w, x, y, z), g = _parts(q)
    return _pack((w, -x, -y, -z), g)


def dot(q0, q1) -> float:
    """The 4D dot product w0·w1 + x0·x1 + y0·y1 + z0·z1 (cosine of the half angle between them)."""
    a = _quat(q0, "the first quaternion")
    b = _quat(q1, "the second quaternion")
    return float(a @ b)


def norm(q) -> float:
    """|q| = √(w² + x² + y² + z²)."""
    # math.hypot scales internally, so huge or tiny quaternions do not overflow or underflow.
    return math.hypot(*_quat(q).tolist())


def normalize(q) -> np.ndarray:
    """q / |q|, the unit quaternion in the same direction; the zero quaternion has none."""
    a = _quat(q)
    n = math.hypot(*a.tolist())
    if n == 0.0:
        raise TransformError(
            "the quaternion is zero (0, 0, 0, 0); it has no direction, so it cannot be "
            "normalised and does not describe a rotation"
        )
    return a / n


def inverse(q) -> np.ndarray:
    """q⁻¹ = q* / |q|², so that q·q⁻¹ = q⁻¹·q = 1.

    Lecture erratum 6: q*·q = q·q* = |q|², which is 1 only for a unit quaternion, so the
    conjugate alone is the inverse only then.
    """
    a = _quat(q)
    n = math.hypot(*a.tolist())
    if n == 0.0:
        raise TransformError("the quaternion is zero (0, 0, 0, 0), which has no inverse")
    # Dividing twice by |q| (rather than once by |q|²) cannot overflow for tiny quaternions.
    return np.array([a[0], -a[1], -a[2], -a[3]]) / n / n


def compose(q, r):
    """The rotation "r after q": first q, then r, which is the product r·q (lecture)."""
    return qmul(r, q)


# --------------------------------------------------------------------------------------------
# Axis-angle and matrices


def _unit_axis(axis, name: str = "the rotation axis") -> np.ndarray:
    a = finite_vector(axis, name, 3)
    n = math.hypot(*a.tolist())
    if n == 0.0:
        raise TransformError(f"{name} is the zero vector (0, 0, 0); give a direction")
    a /= np.max(np.abs(a))  # keeps tiny (subnormal) axes exact before normalising
    return a / math.hypot(*a.tolist())


def from_axis_angle(axis, angle) -> np.ndarray:
    """q = cos(α/2) + a·sin(α/2) for the unit axis a (the axis need not be unit on input).

    The angle is taken as given (not reduced), like ``glm.angleAxis``: α and α + 2π give q and
    −q, the same rotation.
    """
    a = _unit_axis(axis)
    half = 0.5 * finite_scalar(angle, "the rotation angle")
    s = math.sin(half)
    return np.array([math.cos(half), s * a[0], s * a[1], s * a[2]])


def to_axis_angle(q) -> tuple[np.ndarray, float]:
    """(unit axis, angle in [0, π]) of the rotation q (normalised first).

    q and −q give the same answer. For the identity (angle 0) every axis is right and
    :data:`AXIS_AT_ZERO_ANGLE` = (1, 0, 0) is returned. At exactly 180° both a and −a are
    right; the one q points to is returned.
    """
    u = normalize(q)
    if u[0] < 0.0:
        u = -u
    v = u[1:]
    s = math.hypot(*v.tolist())
    if s == 0.0:
        return np.array(AXIS_AT_ZERO_ANGLE), 0.0
    # atan2 keeps full precision near 0 and near 180°, where acos(w) or asin(|v|) would not.
    angle = 2.0 * math.atan2(s, float(u[0]))
    # Scaling by the largest component first keeps the axis unit even when v is subnormal.
    axis = v / np.max(np.abs(v))
    return axis / math.hypot(*axis.tolist()), angle


def _matrix_kernel(w, x, y, z):
    # The doublings first (tx = 2x, ...), then nine products: 12 multiplications and 12
    # additions, the count the lecture quotes. Bit for bit the same numbers as the entries
    # written 2(xy − wz): scaling by 2 is exact in binary floating point.
    tx, ty, tz = 2 * x, 2 * y, 2 * z
    twx, twy, twz = tx * w, ty * w, tz * w
    txx, txy, txz = tx * x, ty * x, tz * x
    tyy, tyz, tzz = ty * y, tz * y, tz * z
    return (
        (1 - (tyy + tzz), txy - twz, txz + twy),
        (txy + twz, 1 - (txx + tzz), tyz - twx),
        (txz - twy, tyz + twx, 1 - (txx + tyy)),
    )


def to_matrix(q) -> np.ndarray:
    """The 3x3 rotation matrix of q for column vectors (P' = R·P), equal to ``glm.mat3_cast``.

    Row 0 is (1 − 2y² − 2z², 2xy − 2wz, 2xz + 2wy). The lecture's slide prints the transpose
    (erratum 4, see :func:`to_matrix_slide`). q is normalised first, so the result is a rotation
    for any non-zero q (``glm.mat3_cast`` assumes a unit quaternion and does not). Generic
    elements give nested tuples (rows).
    """
    if _is_generic(q):
        return _matrix_kernel(*_parts(q)[0])
    return np.array(_matrix_kernel(*normalize(q).tolist()))


def to_matrix4(q) -> np.ndarray:
    """:func:`to_matrix` in a 4x4 homogeneous matrix (no translation), as ``glm.mat4_cast``."""
    m = np.eye(4)
    m[:3, :3] = to_matrix(q)
    return m


def to_matrix_slide(q, size: int = 3) -> np.ndarray:
    """R(q) exactly as the lecture's slide prints it: the TRANSPOSE of :func:`to_matrix`.

    Erratum 4: the slide's row 0 is (1 − 2y² − 2z², 2xy + 2wz, 2xz − 2wy). That matrix is right
    for row vectors (P' = P·R) and rotates the other way for column vectors. For lessons and
    tests only. ``size=4`` returns the 4x4 form the slide shows.
    """
    if size not in (3, 4):
        raise TransformError(f"size must be 3 or 4, got {size!r}")
    w, x, y, z = normalize(q).tolist()
    # Written from the slide, not as to_matrix(q).T, so a test can check the erratum.
    r = np.array(
        [
            [1.0 - 2.0 * y * y - 2.0 * z * z, 2.0 * x * y + 2.0 * w * z, 2.0 * x * z - 2.0 * w * y],
            [2.0 * x * y - 2.0 * w * z, 1.0 - 2.0 * x * x - 2.0 * z * z, 2.0 * y * z + 2.0 * w * x],
            [2.0 * x * z + 2.0 * w * y, 2.0 * y * z - 2.0 * w * x, 1.0 - 2.0 * x * x - 2.0 * y * y],
        ]
    )
    if size == 3:
        return r
    m = np.eye(4)
    m[:3, :3] = r
    return m


def _rotation_part(R) -> np.ndarray:
    m = finite_matrix(R, "the rotation matrix", sizes=(3, 4))
    if m.shape == (4, 4):
        bottom = m[3, :3]
        if np.max(np.abs(bottom)) > ROTATION_TOL or abs(m[3, 3] - 1.0) > ROTATION_TOL:
            raise TransformError(
                "the 4x4 matrix is not a rotation: its bottom row must be (0, 0, 0, 1), got "
                f"({', '.join(f'{v:.6g}' for v in m[3])})"
            )
        t = m[:3, 3]
        if np.max(np.abs(t)) > ROTATION_TOL:
            raise TransformError(
                "the 4x4 matrix is not a pure rotation: it also translates by "
                f"({', '.join(f'{v:.6g}' for v in t)}); use its upper-left 3x3 for the rotation"
            )
        m = m[:3, :3].copy()
    err = float(np.max(np.abs(m.T @ m - np.eye(3))))
    if err > ROTATION_TOL:
        raise TransformError(
            "the matrix is not a rotation: its columns are not unit vectors at right angles "
            f"(RᵀR differs from the identity by up to {err:.3g}); it may scale or shear"
        )
    det = float(np.linalg.det(m))
    if abs(det - 1.0) > ROTATION_TOL:
        raise TransformError(
            f"the matrix is not a rotation: its determinant is {det:.6g}, not 1, so it "
            "mirrors (a reflection); a rotation keeps the handedness"
        )
    return m


def from_matrix(R) -> np.ndarray:
    """The unit quaternion of a 3x3 or 4x4 rotation matrix (column-vector convention), w >= 0.

    Shepperd's method: of w, x, y, z it first computes the one with the largest magnitude from
    the diagonal (trace, R00, R11 or R22), then divides the off-diagonal sums by it. The naive
    w = √(1 + trace)/2 loses all precision near 180°, where w → 0.

    A 4x4 matrix must have no translation and bottom row (0, 0, 0, 1). Matrices further than
    :data:`ROTATION_TOL` from a rotation (not orthonormal, or det = −1) are rejected. When w is
    exactly 0 (180°) the sign is chosen so that the first non-zero of x, y, z is positive.
    """
    m = _rotation_part(R)
    r00, r01, r02 = m[0]
    r10, r11, r12 = m[1]
    r20, r21, r22 = m[2]
    trace = r00 + r11 + r22
    k = int(np.argmax([trace, r00, r11, r22]))
    if k == 0:
        w = 0.5 * math.sqrt(max(1.0 + trace, 0.0))
        f = 0.25 / w
        q = [w, (r21 - r12) * f, (r02 - r20) * f, (r10 - r01) * f]
    elif k == 1:
        x = 0.5 * math.sqrt(max(1.0 + r00 - r11 - r22, 0.0))
        f = 0.25 / x
        q = [(r21 - r12) * f, x, (r01 + r10) * f, (r02 + r20) * f]
    elif k == 2:
        y = 0.5 * math.sqrt(max(1.0 - r00 + r11 - r22, 0.0))
        f = 0.25 / y
        q = [(r02 - r20) * f, (r01 + r10) * f, y, (r12 + r21) * f]
    else:
        z = 0.5 * math.sqrt(max(1.0 - r00 - r11 + r22, 0.0))
        f = 0.25 / z
        q = [(r10 - r01) * f, (r02 + r20) * f, (r12 + r21) * f, z]
    a = np.array(q)
    a /= math.hypot(*q)  # a matrix accepted within ROTATION_TOL gives a nearly unit q
    if a[0] < 0.0 or (a[0] == 0.0 and _first_nonzero_negative(a[1:])):
        a = -a
    return a + 0.0  # turns -0.0 into 0.0 so printed quaternions do not show "-0"


def _first_nonzero_negative(v) -> bool:
    for c in v:
        if c != 0.0:
            return c < 0.0
    return False


# --------------------------------------------------------------------------------------------
# Rotating vectors


def _rotate_kernel(w, x, y, z, vx, vy, vz):
    # v' = v + 2w(u×v) + 2u×(u×v) written as v + w·t + u×t with t = 2(u×v): 18 multiplications
    # (the 2 counts) and 12 additions, against 24 and 18 for q·v·q* written out.
    tx = 2 * (y * vz - z * vy)
    ty = 2 * (z * vx - x * vz)
    tz = 2 * (x * vy - y * vx)
    return (
        vx + w * tx + (y * tz - z * ty),
        vy + w * ty + (z * tx - x * tz),
        vz + w * tz + (x * ty - y * tx),
    )


def _rotation_inputs(q, v):
    """Components of q (normalised when numeric), columns of v, generic flag, many flag."""
    qg = _is_generic(q)
    comps = _parts(q)[0] if qg else tuple(normalize(q).tolist())
    if not qg and not _is_generic(v) and not isinstance(v, (str, bytes)):
        try:
            arr = np.asarray(v)
        except (TypeError, ValueError):
            arr = None  # ragged input: _vec3_parts below reports it
        if arr is not None and arr.ndim == 2:
            pts = _finite_rows(arr)
            return comps, (pts[:, 0], pts[:, 1], pts[:, 2]), False, True
    vec, vg = _vec3_parts(v)
    return comps, vec, qg or vg, False


def _finite_rows(arr) -> np.ndarray:
    if arr.shape[1:] != (3,) or np.iscomplexobj(arr):
        raise TransformError(
            f"the vectors must have 3 real coordinates each (shape (N, 3)), got {arr.shape}"
        )
    try:
        a = np.array(arr, dtype=np.float64)
    except (TypeError, ValueError):
        raise TransformError("the vectors must be numbers") from None
    bad = np.argwhere(~np.isfinite(a))
    if bad.size:
        r, c = (int(i) for i in bad[0])
        raise TransformError(f"coordinate {c} of vector {r} is not a finite number")
    return a


def rotate_vector(q, v):
    """v' = q·v·q*: v rotated by the rotation of q (column-vector sense, as ``glm`` q * v).

    q is normalised first, which makes the result equal q·v·q⁻¹ for any non-zero q (the
    literal q·v·q* of a non-unit q would also scale v by |q|²). ``v`` may be one vector (3,) or
    an (N, 3) array of vectors. Computed as v + 2w(u×v) + 2u×(u×v) with q = (w, u), which
    equals q·v·q* for unit q and costs fewer operations (see ``transforms.opcount``).
    """
    (w, x, y, z), (vx, vy, vz), generic, many = _rotation_inputs(q, v)
    out = _rotate_kernel(w, x, y, z, vx, vy, vz)
    if many:
        return np.stack(out, axis=1)
    return _pack(out, generic)


def _rotate_literal_kernel(w, x, y, z, vx, vy, vz):
    # p = q·v with v = 0 + vx·i + vy·j + vz·k: the products with v's zero real part are left
    # out (they are 0), 12 multiplications and 9 additions (one is the sign of p's real part).
    pw = -x * vx - y * vy - z * vz
    px = w * vx + y * vz - z * vy
    py = w * vy + z * vx - x * vz
    pz = w * vz + x * vy - y * vx
    # p·q* with q* = (w, −x, −y, −z) folded into the signs; only the vector part, since the
    # real part of q·v·q* is 0 for a pure v: 12 multiplications and 9 additions.
    return (
        px * w - pw * x - py * z + pz * y,
        py * w - pw * y - pz * x + px * z,
        pz * w - pw * z - px * y + py * x,
    )


def rotate_vector_naive(q, v):
    """q·v·q* computed literally as two quaternion products, v = 0 + v0·i + v1·j + v2·k.

    The same result as :func:`rotate_vector` (q normalised first); kept to show and count the
    textbook form. Written out fairly: no product with v's zero real part, no real part of the
    result (it is 0), the conjugate's signs folded into the second product (24 multiplications,
    18 additions; see ``transforms.opcount``). Only one vector (3,) at a time.
    """
    if _is_generic(q):
        qq, _ = _parts(q)
    else:
        qq = tuple(normalize(q).tolist())
    (vx, vy, vz), vg = _vec3_parts(v)
    return _pack(_rotate_literal_kernel(*qq, vx, vy, vz), _is_generic(q) or vg)


# --------------------------------------------------------------------------------------------
# Interpolation


def _endpoints(q0, q1, shortest: bool):
    a = normalize(q0)
    b = normalize(q1)
    d = float(a @ b)
    # q and −q are the same rotation; the sign of the dot product picks which of the two arcs
    # between the orientations the 4D interpolation follows.
    if (shortest and d < 0.0) or (not shortest and d > 0.0):
        b = -b
    return a, b


def slerp(q0, q1, t, shortest: bool = True) -> np.ndarray:
    """Spherical linear interpolation: q0 at t = 0, q1 (or −q1) at t = 1, constant angular speed.

    ``shortest=True`` (as ``glm.slerp``) turns the short way, by at most 180°;
    ``shortest=False`` takes the other arc, the long way round (more than 180°). When the two
    orientations are nearly equal, slerp falls back to nlerp, which is then exact to rounding.
    The long way between two equal orientations is a full turn about no particular axis and is
    rejected. t outside [0, 1] extrapolates along the same great circle.
    """
    a, b = _endpoints(q0, q1, shortest)
    return _slerp_arc(
        a,
        b,
        t,
        "the two orientations are the same, so the long way round (a full turn) has no "
        "defined axis; use shortest=True",
    )


def slerp_unflipped(q0, q1, t) -> np.ndarray:
    """The slerp formula exactly as written, without choosing the sign of q1:

    (sin((1 − t)·θ)·q0 + sin(t·θ)·q1) / sin θ,  cos θ = q0·q1.

    When q0·q1 < 0 the 4D angle θ is more than 90°, so the path turns the long way round (more
    than 180°): that is why :func:`slerp` replaces q1 by −q1 first. When q0·q1 >= 0 this is
    :func:`slerp`. q0 and q1 are normalised first; q1 = −q0 (θ = 180°, sin θ = 0) has no
    defined path and is rejected.
    """
    return _slerp_arc(
        normalize(q0),
        normalize(q1),
        t,
        "the second quaternion is the negative of the first (the same orientation): without "
        "the sign flip the formula divides by sin 180° = 0",
    )


def _slerp_arc(a: np.ndarray, b: np.ndarray, t, opposite: str) -> np.ndarray:
    t = finite_scalar(t, "the interpolation parameter t")
    # The 4D angle from |a − b| and |a + b| stays accurate when it is tiny, unlike acos(a·b).
    theta = 2.0 * math.atan2(math.hypot(*(a - b).tolist()), math.hypot(*(a + b).tolist()))
    s = math.sin(theta)
    if s < _SLERP_MIN_SIN:
        if theta > 0.5 * math.pi:
            raise TransformError(opposite)
        return _normalized_or_error((1.0 - t) * a + t * b)
    r = (math.sin((1.0 - t) * theta) * a + math.sin(t * theta) * b) / s
    return r / math.hypot(*r.tolist())


def _normalized_or_error(v: np.ndarray) -> np.ndarray:
    n = math.hypot(*v.tolist())
    if n == 0.0:
        raise TransformError(
            "nlerp passes through the zero quaternion here (the endpoints are opposite and "
            "t = 0.5); use slerp or shortest=True"
        )
    return v / n


def nlerp(q0, q1, t, shortest: bool = True) -> np.ndarray:
    """Normalised linear interpolation: normalize((1 − t)·q0 + t·q1).

    The same path as :func:`slerp` but not at constant angular speed (faster in the middle);
    cheaper, and a good approximation for nearby orientations. ``shortest`` as in slerp.
    """
    a, b = _endpoints(q0, q1, shortest)
    t = finite_scalar(t, "the interpolation parameter t")
    return _normalized_or_error((1.0 - t) * a + t * b)


# --------------------------------------------------------------------------------------------
# Complex numbers: the 2D case the lecture starts from


def complex_rotation(angle) -> complex:
    """e^{iα} = cos α + i·sin α, the unit complex number that rotates the plane by α."""
    return cmath.exp(1j * finite_scalar(angle, "the rotation angle"))


def rotate_complex(x, y, angle) -> tuple[float, float]:
    """(x', y') from (x + yi)·e^{iα} = (x cos α − y sin α) + (x sin α + y cos α)i."""
    p = complex(finite_scalar(x, "x"), finite_scalar(y, "y")) * complex_rotation(angle)
    return p.real, p.imag
