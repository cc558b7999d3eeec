"""Homogeneous coordinates: points (w = 1), vectors (w = 0), the divide by w, and normals."""

from __future__ import annotations

import numpy as np

from transforms.analysis import _is_singular, _singular_reason
from transforms.errors import (
    SingularMatrixError,
    TransformError,
    finite_matrix,
    finite_points,
    finite_scalar,
)

__all__ = [
    "normal_matrix",
    "perspective_divide",
    "to_homogeneous",
    "transform_normals",
    "transform_points",
    "transform_vectors",
]


def _dim(M: np.ndarray) -> int:
    return M.shape[0] - 1


def _last_size(value, sizes: tuple[int, int], name: str) -> int:
    """The number of coordinates per point, checked against ``sizes`` before any conversion."""
    try:
        shape = np.shape(value)
    except ValueError:
        raise TransformError(f"{name} must be a regular array (rows of equal length)") from None
    if len(shape) not in (1, 2) or shape[-1] not in sizes:
        a, b = sizes
        raise TransformError(
            f"{name} must have {a} or {b} coordinates each (shape (N, {a}) or (N, {b})), "
            f"got shape {shape}"
        )
    return shape[-1]


def to_homogeneous(pts, w=1.0) -> np.ndarray:
    """Append the weight ``w`` to each row of (N, d) ``pts``: 1 for points, 0 for vectors.

    A single point of shape (d,) gives shape (d + 1,).
    """
    w = finite_scalar(w, "w")
    p, single = finite_points(pts, "the points", _last_size(pts, (2, 3), "the points"))
    h = np.hstack([p, np.full((p.shape[0], 1), w)])
    return h[0] if single else h


def perspective_divide(h) -> np.ndarray:
    """Cartesian coordinates x = X/w, ... of homogeneous points: (N, d + 1) -> (N, d).

    A row with w = 0 is a direction (a point at infinity), not a point, and cannot be divided.
    """
    name = "the homogeneous points"
    p, single = finite_points(h, name, _last_size(h, (3, 4), name))
    w = p[:, -1]
    zero = np.flatnonzero(w == 0.0)
    if zero.size:
        i = int(zero[0])
        where = "the point" if single else f"point {i}"
        raise TransformError(
            f"{where} has w = 0: it is a direction (a point at infinity), not a point, "
            "so it cannot be divided by w"
        )
    out = p[:, :-1] / w[:, None]
    return out[0] if single else out


def transform_points(M, pts) -> np.ndarray:
    """Apply M to points: P' = M·[p, 1], then divide by w. (N, d) -> (N, d), d = size of M - 1.

    A single point of shape (d,) gives shape (d,).
    """
    M = finite_matrix(M)
    d = _dim(M)
    p, single = finite_points(pts, "the points", d)
    h = np.hstack([p, np.ones((p.shape[0], 1))]) @ M.T
    w = h[:, -1]
    zero = np.flatnonzero(w == 0.0)
    if zero.size:
        i = int(zero[0])
        where = "the point" if single else f"point {i}"
        room = "the plane" if d == 2 else "space"
        raise TransformError(
            f"{where} is sent to infinity (w = 0 after the projective matrix); "
            f"it has no position in {room}"
        )
    out = h[:, :d] / w[:, None]
    return out[0] if single else out


def transform_points_each(matrices, pts) -> np.ndarray:
    """Apply each of K matrices to the same points in one product: (K, N, d).

    The step-through draws the shape after every prefix of a long stack; one batched
    product keeps that cheap where K separate calls would each validate again.
    """
    Ms = np.asarray(matrices, dtype=float)
    if Ms.ndim != 3 or Ms.shape[1] != Ms.shape[2] or Ms.shape[1] not in (3, 4):
        raise TransformError("expected a list of 3x3 or 4x4 matrices")
    if not np.all(np.isfinite(Ms)):
        raise TransformError("a matrix has an entry that is NaN or infinite")
    d = Ms.shape[1] - 1
    p, _ = finite_points(pts, "the points", d)
    h = np.einsum("kij,nj->kni", Ms, np.hstack([p, np.ones((p.shape[0], 1))]))
    w = h[..., -1]
    if np.any(w == 0.0):
        raise TransformError("a point is sent to infinity (w = 0 after a projective matrix)")
    return h[..., :d] / w[..., None]


def transform_vectors(M, vecs) -> np.ndarray:
    """Apply M to direction vectors: v' = M·[v, 0], so the translation is ignored.

    Only the linear d x d part of M acts; (N, d) -> (N, d), a single (d,) gives (d,).
    """
    M = finite_matrix(M)
    d = _dim(M)
    v, single = finite_points(vecs, "the vectors", d)
    out = v @ M[:d, :d].T
    return out[0] if single else out


def normal_matrix(M) -> np.ndarray:
    """(A⁻¹)ᵀ for the linear d x d part A of M: the matrix that keeps normals perpendicular.

    Normals are not directions: a normal must stay perpendicular to every tangent t, and
    (A⁻¹ᵀ n)·(A t) = n·t, which A n does not keep unless A is a rotation times a uniform scale.
    """
    M = finite_matrix(M)
    d = _dim(M)
    A = M[:d, :d]
    if _is_singular(A):
        reason = _singular_reason(A)
        raise SingularMatrixError(f"no normal matrix: the linear part has no inverse ({reason})")
    N = np.linalg.inv(A).T
    if not np.all(np.isfinite(N)):
        raise SingularMatrixError(
            "no normal matrix: the linear part is so tiny that its inverse is too large for "
            "floating-point numbers"
        )
    return N


def transform_normals(M, normals, normalize=False) -> np.ndarray:
    """Transform normals by the normal matrix: n' = (A⁻¹)ᵀ·n; ``normalize`` rescales to length 1."""
    N = normal_matrix(M)
    d = N.shape[0]
    n, single = finite_points(normals, "the normals", d)
    out = n @ N.T
    if normalize:
        lengths = np.linalg.norm(out, axis=1)
        zero = np.flatnonzero(lengths == 0.0)
        if zero.size:
            i = int(zero[0])
            where = "the normal" if single else f"normal {i}"
            raise TransformError(f"{where} is the zero vector; it has no direction to normalize")
        out = out / lengths[:, None]
    return out[0] if single else out
