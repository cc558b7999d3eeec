"""Euler angles: all 12 axis sequences, intrinsic and extrinsic, with scipy's meaning.

Names (as ``scipy.spatial.transform.Rotation``):

- upper case ``"XYZ"``: intrinsic, the axes turn with the body. R = Rx(a)·Ry(b)·Rz(c).
- lower case ``"xyz"``: extrinsic, the axes stay fixed. First a about x, then b about y, then
  c about z: R = Rz(c)·Ry(b)·Rx(a). So ``"xyz"`` (a, b, c) is the same rotation as ``"ZYX"``
  (c, b, a).

Tait-Bryan sequences use three different axes (XYZ, XZY, YXZ, YZX, ZXY, ZYX); proper Euler
sequences repeat the first axis (XYX, XZX, YXY, YZY, ZXZ, ZYZ).

Ranges returned by :func:`matrix_to_euler` (see :func:`describe_ranges`): the first and the
third angle in (−π, π]; the middle one in [−π/2, π/2] (Tait-Bryan) or [0, π] (proper).

Gimbal lock: when the middle angle is at ±π/2 (Tait-Bryan) or at 0 or π (proper), the first
and the third axes line up and only their sum or difference is determined. Then, like scipy,
the THIRD angle (as written in the sequence) is set to 0 and the whole rotation about the
lined-up axis is put in the FIRST angle; ``locked`` is True. The test is on the matrix: the
element pair that equals |cos b| (Tait-Bryan) or |sin b| (proper) is below :data:`LOCK_TOL`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from transforms.errors import TransformError, finite_vector
from transforms.quaternion import from_axis_angle, from_matrix, qmul

__all__ = [
    "LOCK_TOL",
    "PROPER",
    "SEQUENCES",
    "TAIT_BRYAN",
    "EulerAngles",
    "axis_rotation",
    "describe_ranges",
    "euler_to_matrix",
    "euler_to_quaternion",
    "is_intrinsic",
    "is_tait_bryan",
    "matrix_to_euler",
]

TAIT_BRYAN = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")
PROPER = ("XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ")
_INTRINSIC = TAIT_BRYAN + PROPER
#: The 24 names: 12 intrinsic (upper case) then 12 extrinsic (lower case).
SEQUENCES = _INTRINSIC + tuple(s.lower() for s in _INTRINSIC)

#: Gimbal lock is declared when |cos b| (Tait-Bryan) or |sin b| (proper), read from the matrix,
#: is below this, i.e. the middle angle is within about 1e-10 rad of the pole. Setting the third
#: angle to 0 there moves the matrix by at most about twice that distance, which keeps the
#: round trip matrix -> angles -> matrix exact to 1e-9. scipy's threshold of 1e-7 rad would
#: move it by up to ~2e-7; above 1e-10 the general formulas are still accurate (they are
#: computed from the quaternion, so the ill-determined half of the angles only affects the
#: matrix in proportion to the distance from the pole).
LOCK_TOL = 1e-10

_AXIS = {"X": 0, "Y": 1, "Z": 2}


@dataclass(frozen=True, eq=False)
class EulerAngles:
    """Angles (radians) of ``seq``; ``locked`` says gimbal lock was hit and angle 3 set to 0."""

    seq: str
    angles: np.ndarray
    locked: bool

    @property
    def degrees(self) -> np.ndarray:
        return np.degrees(self.angles)


def _check_seq(seq) -> str:
    if not isinstance(seq, str) or seq not in SEQUENCES:
        valid = ", ".join(SEQUENCES[:12])
        raise TransformError(
            f"unknown Euler sequence {seq!r}; use one of {valid} (intrinsic, rotating axes) or "
            "the same in lower case, e.g. 'xyz' (extrinsic, fixed axes)"
        )
    return seq


def is_tait_bryan(seq: str) -> bool:
    """True for three different axes (e.g. XYZ, yaw-pitch-roll), False for proper (e.g. ZXZ)."""
    s = _check_seq(seq)
    return s[0].upper() != s[2].upper()


def is_intrinsic(seq: str) -> bool:
    """True for upper case (rotating axes), False for lower case (fixed axes)."""
    return _check_seq(seq).isupper()


def describe_ranges(seq: str) -> str:
    """A sentence on the ranges and the gimbal-lock choice of :func:`matrix_to_euler`."""
    s = _check_seq(seq)
    kind = "intrinsic (rotating axes)" if s.isupper() else "extrinsic (fixed axes)"
    a1, a2, a3 = s.upper()
    if is_tait_bryan(s):
        middle = "[−π/2, π/2] (−90° to 90°)"
        lock = "±π/2 (±90°)"
    else:
        middle = "[0, π] (0° to 180°)"
        lock = "0 or π (0° or 180°)"
    family = "Tait-Bryan" if is_tait_bryan(s) else "proper Euler"
    return (
        f"{s}: {kind}, {family}. Angle 1 (about {a1}) and angle 3 (about {a3}) lie in (−π, π] "
        f"(−180° to 180°]; angle 2 (about {a2}) lies in {middle}. At gimbal lock (angle 2 = "
        f"{lock}) angles 1 and 3 turn about the same line; angle 3 is then set to 0 and angle 1 "
        "carries the whole turn."
    )


def _elementary(axis: int, angle: float) -> np.ndarray:
    # GLM's signs (erratum 3): Ry has +sin at row 0, column 2.
    c, s = math.cos(angle), math.sin(angle)
    if axis == 0:
        return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    if axis == 1:
        return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def axis_rotation(axis: str, angle: float) -> np.ndarray:
    """The 3x3 rotation by ``angle`` (radians) about the coordinate axis "X", "Y" or "Z"."""
    if not isinstance(axis, str) or axis.upper() not in _AXIS:
        raise TransformError(f"unknown axis {axis!r}; use X, Y or Z")
    return _elementary(_AXIS[axis.upper()], float(angle))


def euler_to_matrix(seq: str, angles) -> np.ndarray:
    """The 3x3 rotation of the Euler angles (radians), column vectors, scipy's meaning."""
    s = _check_seq(seq)
    a = _angles(angles)
    m = [_elementary(_AXIS[c], float(v)) for c, v in zip(s.upper(), a, strict=True)]
    if s.isupper():
        return m[0] @ m[1] @ m[2]
    return m[2] @ m[1] @ m[0]


def euler_to_quaternion(seq: str, angles) -> np.ndarray:
    """The unit quaternion (w, x, y, z) of the Euler angles (radians): the product of the three
    elementary quaternions in the order of :func:`euler_to_matrix`, so its matrix is that one.

    Not reduced to w >= 0: E(ZYX, 360°, 0, 0) gives −1, the full turn the angles describe
    (the same rotation as +1).
    """
    s = _check_seq(seq)
    a = _angles(angles)
    axes = [np.eye(3)[_AXIS[c]] for c in s.upper()]
    q = [from_axis_angle(axis, float(v)) for axis, v in zip(axes, a, strict=True)]
    if s.isupper():
        return qmul(qmul(q[0], q[1]), q[2])
    return qmul(qmul(q[2], q[1]), q[0])


def _angles(angles) -> np.ndarray:
    if _has_nonfinite(angles):
        arr = np.asarray(angles, dtype=np.float64)
        i = int(np.flatnonzero(~np.isfinite(arr))[0])
        raise TransformError(f"Euler angle {i + 1} is not a finite number (NaN or infinite)")
    return finite_vector(angles, "the list of Euler angles", 3)


def _has_nonfinite(angles) -> bool:
    try:
        arr = np.asarray(angles, dtype=np.float64)
    except (TypeError, ValueError):
        return False  # finite_vector explains what is wrong with the input
    return arr.shape == (3,) and not bool(np.all(np.isfinite(arr)))


def _wrap(angle: float) -> float:
    """The same angle in (−π, π]."""
    # math.remainder is exact, where the usual (x + π) % 2π − π can round π + ε to −π.
    r = math.remainder(angle, 2.0 * math.pi)
    return math.pi if r <= -math.pi else r + 0.0


def _parity(i: int, j: int, k: int) -> int:
    return 1 if (i, j, k) in ((0, 1, 2), (1, 2, 0), (2, 0, 1)) else -1


def _intrinsic(axes: str, R: np.ndarray, q: np.ndarray, zero_first: bool):
    """Angles of R = R_i(a)·R_j(b)·R_k(c); at lock, zero a (zero_first) or c.

    The axes are relabelled by a proper signed permutation P (i → x, j → y, the remaining one
    → ±z), which turns the sequence into XYZ or XYX with the same angles (the third negated for
    an odd Tait-Bryan order). Those two are solved from the quaternion (w, x, y, z) of P·R·Pᵀ,
    where the half-sum and half-difference of angles 1 and 3 each come from one atan2
    (Bernardes & Viollet, 2022): near the poles the one that becomes ill-determined is the one
    the matrix hardly depends on, so the round trip keeps full precision.
    """
    i, j, k = (_AXIS[c] for c in axes)
    w = float(q[0])
    v = q[1:]
    if i != k:
        sign = _parity(i, j, k)
        x, y, z = float(v[i]), float(v[j]), sign * float(v[k])
        # XYZ: w ± y = (cos(b/2) ± sin(b/2))·cos((a ± c)/2), x ± z the same with sin.
        plus = math.hypot(x + z, w + y)
        minus = math.hypot(x - z, w - y)
        b = 0.5 * math.pi - 2.0 * math.atan2(minus, plus)
        half_sum = math.atan2(x + z, w + y)
        half_diff = math.atan2(x - z, w - y)
        cos_b = math.hypot(R[i, i], R[i, j])
        locked = cos_b < LOCK_TOL
        north = b > 0.0
    else:
        m = 3 - i - j
        sign = 1
        x, y, z = float(v[i]), float(v[j]), _parity(i, j, m) * float(v[m])
        # XYX: w = cos(b/2)·cos((a + c)/2), x = cos(b/2)·sin(..), y, z: sin(b/2), (a − c)/2.
        b = 2.0 * math.atan2(math.hypot(y, z), math.hypot(w, x))
        half_sum = math.atan2(x, w)
        half_diff = math.atan2(z, y)
        sin_b = math.hypot(R[i, j], R[i, m])
        locked = sin_b < LOCK_TOL
        north = b < 0.5 * math.pi
    if not locked:
        a, c = half_sum + half_diff, half_sum - half_diff
    elif north:
        # Only a + c is determined (the half-difference is noise).
        a, c = (0.0, 2.0 * half_sum) if zero_first else (2.0 * half_sum, 0.0)
    else:
        # Only a − c is determined (Tait-Bryan at −π/2, proper at π).
        a, c = (0.0, -2.0 * half_diff) if zero_first else (2.0 * half_diff, 0.0)
    return np.array([_wrap(a), b, _wrap(sign * c)]), locked


def matrix_to_euler(seq: str, R) -> EulerAngles:
    """Euler angles of the 3x3 (or 4x4, no translation) rotation R; ranges and lock as above.

    euler_to_matrix(seq, matrix_to_euler(seq, R).angles) reproduces R to about 1e-15, and to
    better than 1e-9 within :data:`LOCK_TOL` of gimbal lock. Matrices that are not rotations
    raise TransformError (see ``quaternion.from_matrix``).
    """
    s = _check_seq(seq)
    q = from_matrix(R)
    m = np.asarray(R, dtype=np.float64)[:3, :3]
    if s.isupper():
        angles, locked = _intrinsic(s, m, q, zero_first=False)
    else:
        # "xyz" (a, b, c) is "ZYX" (c, b, a): solve that and zero ITS first angle at lock, which
        # is our third.
        rev, locked = _intrinsic(s.upper()[::-1], m, q, zero_first=True)
        angles = rev[::-1].copy()
    return EulerAngles(s, angles, bool(locked))
