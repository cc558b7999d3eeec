"""Four ways to interpolate between two orientations, and how fast each one turns.

The lecture's reason for quaternions: a rotation matrix is hard to interpolate. Between the
key orientations q0 (t = 0) and q1 (t = 1):

- ``"slerp"``: spherical linear interpolation of the quaternions, a rotation about one fixed
  axis at a constant angular speed (``quaternion.slerp``);
- ``"nlerp"``: normalize((1 − t)·q0 + t·q1), the same path, faster in the middle;
- ``"matrix"``: (1 − t)·R0 + t·R1 entry by entry, which is not a rotation at all in between:
  the object shrinks and shears (at 180° apart it collapses flat);
- ``"euler"``: the Euler angles of both keys (``ZYX``, yaw-pitch-roll, as the app reads them)
  interpolated linearly, a rotation, but along a curve and at a changing speed.

``shortest`` chooses the sign of q1 for the two quaternion methods: with it, q1 is replaced by
−q1 when q0·q1 < 0 (the same orientation), so they turn the short way; without it, the
formulas are used as written and turn the long way round. The matrix and Euler methods have
no sign to choose. Everything returns 3x3 matrices (column vectors); numpy only.
"""

from __future__ import annotations

import math

import numpy as np

from transforms import euler, quaternion
from transforms.errors import TransformError, finite_matrix, finite_scalar

__all__ = [
    "EULER_SEQUENCE",
    "METHODS",
    "angle_between",
    "angular_speeds",
    "speeds_of",
    "interpolate",
    "nearest_rotation",
    "nlerp_unflipped",
]

METHODS = ("slerp", "nlerp", "matrix", "euler")
#: The sequence the Euler method reads the keys in: yaw, pitch, roll of the z-up world.
EULER_SEQUENCE = "ZYX"


def nlerp_unflipped(q0, q1, t) -> np.ndarray:
    """normalize((1 − t)·q0 + t·q1) with q1 as given (no sign flip), q0 and q1 normalised.

    When q0·q1 < 0 this turns the long way round; for q1 = −q0 it passes through the zero
    quaternion at t = 0.5, which has no direction and is rejected.
    """
    a = quaternion.normalize(q0)
    b = quaternion.normalize(q1)
    t = finite_scalar(t, "the interpolation parameter t")
    v = (1.0 - t) * a + t * b
    n = math.hypot(*v.tolist())
    if n < 1e-12:
        raise TransformError(
            "this interpolation passes through the zero quaternion (the keys are q and −q, "
            "opposite in 4D); it has no orientation there"
        )
    return v / n


def _check_method(method: str) -> str:
    if method not in METHODS:
        raise TransformError(f"unknown interpolation {method!r}; use one of {', '.join(METHODS)}")
    return method


def interpolate(method: str, q0, q1, t, shortest: bool = True) -> np.ndarray:
    """The 3x3 matrix of ``method`` (see :data:`METHODS`) at ``t`` between q0 and q1.

    t outside [0, 1] extrapolates. Only ``"matrix"`` can give a matrix that is not a rotation.
    """
    _check_method(method)
    t = finite_scalar(t, "the interpolation parameter t")
    if method == "slerp":
        q = quaternion.slerp(q0, q1, t) if shortest else quaternion.slerp_unflipped(q0, q1, t)
        return quaternion.to_matrix(q)
    if method == "nlerp":
        q = quaternion.nlerp(q0, q1, t) if shortest else nlerp_unflipped(q0, q1, t)
        return quaternion.to_matrix(q)
    r0, r1 = quaternion.to_matrix(q0), quaternion.to_matrix(q1)
    if method == "matrix":
        return (1.0 - t) * r0 + t * r1
    a0 = euler.matrix_to_euler(EULER_SEQUENCE, r0).angles
    a1 = euler.matrix_to_euler(EULER_SEQUENCE, r1).angles
    return euler.euler_to_matrix(EULER_SEQUENCE, (1.0 - t) * a0 + t * a1)


def nearest_rotation(M) -> np.ndarray:
    """The rotation nearest to the 3x3 matrix M (the polar decomposition's orthogonal part).

    For a matrix that is not a rotation (a matrix lerp in between) this is the turn it makes
    apart from its stretching. A singular M (collapsed flat) has no unique nearest rotation;
    the SVD's choice is returned, with det = +1.
    """
    m = finite_matrix(M, "the matrix", sizes=(3,))
    u, _s, vt = np.linalg.svd(m)
    d = np.sign(np.linalg.det(u @ vt)) or 1.0
    return u @ np.diag([1.0, 1.0, d]) @ vt


def angle_between(r0, r1) -> float:
    """The angle (radians, 0..π) of the rotation that takes the rotation r0 to r1 (r1·r0ᵀ)."""
    a = finite_matrix(r0, "the first rotation", sizes=(3,))
    b = finite_matrix(r1, "the second rotation", sizes=(3,))
    d = b @ a.T
    # atan2 of |axis part| and (trace − 1)/2 keeps precision near 0 and near π.
    s = 0.5 * math.hypot(d[2, 1] - d[1, 2], d[0, 2] - d[2, 0], d[1, 0] - d[0, 1])
    c = 0.5 * (np.trace(d) - 1.0)
    return math.atan2(s, c)


def speeds_of(matrices, ts, nearest: bool = False) -> np.ndarray:
    """The angular speed (radians per unit of t) between consecutive ``matrices`` at ``ts``.

    Entry i is the angle turned from ts[i] to ts[i + 1] divided by ts[i + 1] − ts[i] (one entry
    fewer than ``ts``); NaN where a matrix is None. ``nearest`` measures the turn of the
    nearest rotations, for matrices that are not rotations (a matrix lerp).
    """
    t = np.asarray(ts, dtype=np.float64)
    if t.ndim != 1 or len(t) < 2 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise TransformError("ts must be at least two finite, increasing numbers")
    if len(matrices) != len(t):
        raise TransformError(f"give one matrix per t: {len(matrices)} matrices, {len(t)} values")
    rots = [None if m is None else (nearest_rotation(m) if nearest else m) for m in matrices]
    out = np.full(len(t) - 1, np.nan)
    for i, (a, b) in enumerate(zip(rots, rots[1:])):
        if a is not None and b is not None:
            out[i] = angle_between(a, b) / (t[i + 1] - t[i])
    return out


def angular_speeds(method: str, q0, q1, ts, shortest: bool = True) -> np.ndarray:
    """:func:`speeds_of` the matrices of ``method`` at ``ts`` (see :func:`interpolate`).

    SLERP gives the same number everywhere: the angle between the keys.
    """
    _check_method(method)
    t = np.asarray(ts, dtype=np.float64)
    if t.ndim != 1 or not np.all(np.isfinite(t)):
        raise TransformError("ts must be at least two finite, increasing numbers")
    mats = [interpolate(method, q0, q1, x, shortest) for x in t]
    return speeds_of(mats, t, nearest=method == "matrix")


# ---- many values of t at once (the view's samples, the speed plot) --------------------------


def _quaternion_matrices(q: np.ndarray) -> np.ndarray:
    """(N, 3, 3) rotation matrices of (N, 4) unit quaternions: ``quaternion.to_matrix`` row by
    row, vectorised."""
    w, x, y, z = q.T
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        axis=1,
    )


def _euler_matrices(seq: str, angles: np.ndarray) -> np.ndarray:
    """(N, 3, 3) of ``euler.euler_to_matrix`` for (N, 3) angles, vectorised."""
    n = len(angles)
    out = np.broadcast_to(np.eye(3), (n, 3, 3)).copy()
    order = seq.upper() if seq.isupper() else seq.upper()[::-1]
    cols = range(3) if seq.isupper() else range(2, -1, -1)
    for axis_name, k in zip(order, cols):
        a = angles[:, k]
        c, s = np.cos(a), np.sin(a)
        m = np.broadcast_to(np.eye(3), (n, 3, 3)).copy()
        i = "XYZ".index(axis_name)
        j, l = [(1, 2), (0, 2), (0, 1)][i]
        sign = -1.0 if i == 1 else 1.0  # GLM's signs: Ry has +sin at row 0, column 2
        m[:, j, j], m[:, l, l] = c, c
        m[:, j, l], m[:, l, j] = -sign * s, sign * s
        out = out @ m
    return out


def sample(method: str, q0, q1, ts, shortest: bool = True) -> np.ndarray:
    """:func:`interpolate` at every t of ``ts`` at once: an (N, 3, 3) array.

    Where :func:`interpolate` has no value (nlerp without the flip through the zero
    quaternion, SLERP without the flip between q and −q) the matrix is NaN.
    """
    _check_method(method)
    t = np.asarray(ts, dtype=np.float64).reshape(-1)
    if not np.all(np.isfinite(t)):
        raise TransformError("the interpolation parameters t must be finite numbers")
    a, b = quaternion.normalize(q0), quaternion.normalize(q1)
    if method in ("slerp", "nlerp"):
        if shortest and float(a @ b) < 0.0:
            b = -b
        if method == "nlerp":
            v = (1.0 - t)[:, None] * a + t[:, None] * b
            n = np.linalg.norm(v, axis=1)
            with np.errstate(invalid="ignore", divide="ignore"):
                v = np.where(n[:, None] < 1e-12, np.nan, v / n[:, None])
            return _quaternion_matrices(v)
        theta = 2.0 * math.atan2(float(np.linalg.norm(a - b)), float(np.linalg.norm(a + b)))
        if math.sin(theta) < 1e-10:
            if theta > 0.5 * math.pi:
                # q and −q without the flip: the formula has no path (it divides by 0).
                return np.full((len(t), 3, 3), np.nan)
            v = (1.0 - t)[:, None] * a + t[:, None] * b
        else:
            v = (
                np.sin((1.0 - t) * theta)[:, None] * a + np.sin(t * theta)[:, None] * b
            ) / math.sin(theta)
        return _quaternion_matrices(v / np.linalg.norm(v, axis=1)[:, None])
    r0, r1 = quaternion.to_matrix(a), quaternion.to_matrix(b)
    if method == "matrix":
        return (1.0 - t)[:, None, None] * r0 + t[:, None, None] * r1
    e0 = euler.matrix_to_euler(EULER_SEQUENCE, r0).angles
    e1 = euler.matrix_to_euler(EULER_SEQUENCE, r1).angles
    return _euler_matrices(EULER_SEQUENCE, (1.0 - t)[:, None] * e0 + t[:, None] * e1)


def speeds_of_samples(matrices: np.ndarray, ts, nearest: bool = False) -> np.ndarray:
    """:func:`speeds_of` for an (N, 3, 3) array (NaN matrices give NaN speeds), vectorised."""
    m = np.asarray(matrices, dtype=np.float64)
    t = np.asarray(ts, dtype=np.float64)
    if m.ndim != 3 or m.shape[1:] != (3, 3) or len(m) != len(t) or len(t) < 2:
        raise TransformError("give one 3x3 matrix per t, for at least two values of t")
    if np.any(np.diff(t) <= 0):
        raise TransformError("ts must be at least two finite, increasing numbers")
    if nearest:
        ok = np.all(np.isfinite(m), axis=(1, 2))
        u, _s, vt = np.linalg.svd(np.where(ok[:, None, None], m, np.eye(3)))
        d = np.sign(np.linalg.det(u @ vt))
        d[d == 0] = 1.0
        fix = np.broadcast_to(np.eye(3), m.shape).copy()
        fix[:, 2, 2] = d
        m = np.where(ok[:, None, None], u @ fix @ vt, np.nan)
    d = m[1:] @ np.swapaxes(m[:-1], 1, 2)
    s = 0.5 * np.sqrt(
        (d[:, 2, 1] - d[:, 1, 2]) ** 2
        + (d[:, 0, 2] - d[:, 2, 0]) ** 2
        + (d[:, 1, 0] - d[:, 0, 1]) ** 2
    )
    c = 0.5 * (np.trace(d, axis1=1, axis2=2) - 1.0)
    return np.arctan2(s, c) / np.diff(t)
