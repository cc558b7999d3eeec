"""3D transformations as 4x4 homogeneous matrices, equal to GLM's (column vectors, radians)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from transforms.errors import TransformError, finite_scalar, finite_vector
from transforms.matrices2d import _fmt, _fmt_deg

__all__ = [
    "Factor",
    "look_at",
    "orthographic",
    "perspective",
    "rotate_axis",
    "rotate_axis_factors",
    "rotate_x",
    "rotate_y",
    "rotate_z",
    "scale3d",
    "shear_x",
    "shear_y",
    "shear_z",
    "translate3d",
]


def translate3d(dx, dy, dz) -> np.ndarray:
    """T(dx, dy, dz) = glm.translate(mat4(1), vec3(dx, dy, dz))."""
    m = np.eye(4)
    m[:3, 3] = [finite_scalar(dx, "dx"), finite_scalar(dy, "dy"), finite_scalar(dz, "dz")]
    return m


def scale3d(sx, sy, sz) -> np.ndarray:
    """S(sx, sy, sz) = glm.scale(mat4(1), vec3(sx, sy, sz)); negative factors mirror."""
    return np.diag([finite_scalar(sx, "sx"), finite_scalar(sy, "sy"), finite_scalar(sz, "sz"), 1.0])


def shear_x(hy, hz) -> np.ndarray:
    """The lecture's S_HX: x' = x + hy·y + hz·z (row 0 = [1, hy, hz, 0])."""
    m = np.eye(4)
    m[0, 1] = finite_scalar(hy, "hy")
    m[0, 2] = finite_scalar(hz, "hz")
    return m


def shear_y(hx, hz) -> np.ndarray:
    """The lecture's S_HY: y' = hx·x + y + hz·z (row 1 = [hx, 1, hz, 0])."""
    m = np.eye(4)
    m[1, 0] = finite_scalar(hx, "hx")
    m[1, 2] = finite_scalar(hz, "hz")
    return m


def shear_z(hx, hy) -> np.ndarray:
    """The lecture's S_HZ: z' = hx·x + hy·y + z (row 2 = [hx, hy, 1, 0])."""
    m = np.eye(4)
    m[2, 0] = finite_scalar(hx, "hx")
    m[2, 1] = finite_scalar(hy, "hy")
    return m


def _rx(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]])


def _rz(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1.0, 0], [0, 0, 0, 1]])


def rotate_x(a) -> np.ndarray:
    """Rx(a): y' = y·cos a - z·sin a, z' = y·sin a + z·cos a."""
    return _rx(finite_scalar(a, "the angle"))


def rotate_y(a) -> np.ndarray:
    """Ry(a) with +sin a at row 0, column 2 (GLM's sign; the slide prints Ry(-a), erratum 3).

    Ry(+90°) takes +z to +x, as the right-hand rule about +y demands.
    """
    a = finite_scalar(a, "the angle")
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s, 0], [0, 1.0, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1]])


def rotate_z(a) -> np.ndarray:
    """Rz(a): x' = x·cos a - y·sin a, y' = x·sin a + y·cos a."""
    return _rz(finite_scalar(a, "the angle"))


def _unit_axis(axis) -> np.ndarray:
    v = finite_vector(axis, "the rotation axis", 3)
    big = float(np.max(np.abs(v)))
    if big == 0.0:
        raise TransformError("the rotation axis is the zero vector (0, 0, 0); give a direction")
    # Dividing by the largest component first keeps tiny or huge axes from under/overflowing.
    v = v / big
    return v / math.sqrt(float(v @ v))


def _point(point) -> np.ndarray:
    return finite_vector(point, "the point on the axis", 3)


def rotate_axis(angle, axis, point=(0, 0, 0)) -> np.ndarray:
    """Rotation by ``angle`` about ``axis`` (any length but zero) through ``point``.

    Rodrigues' formula R = cos·I + (1 - cos)·a·aᵀ + sin·[a]×, computed term by term as
    glm.rotate does, so that it equals glm.rotate(dmat4(1), angle, axis) for a point at the
    origin. For another point P the matrix is T(P)·R·T(-P).
    """
    a = finite_scalar(angle, "the angle")
    u = _unit_axis(axis)
    p = _point(point)
    c, s = math.cos(a), math.sin(a)
    x, y, z = u
    t = (1.0 - c) * u
    m = np.eye(4)
    m[:3, :3] = [
        [c + t[0] * x, t[1] * x - s * z, t[2] * x + s * y],
        [t[0] * y + s * z, c + t[1] * y, t[2] * y - s * x],
        [t[0] * z - s * y, t[1] * z + s * x, c + t[2] * z],
    ]
    m[:3, 3] = p - m[:3, :3] @ p
    return m


@dataclass(frozen=True, eq=False)
class Factor:
    """One matrix of the lecture's decomposition of a rotation about a general axis.

    ``angle`` is the value (radians) of the Greek letter in ``name``: α for both "Rx(α)" and
    "Rx(α)⁻¹" (whose matrix rotates by -α), None for the translations.
    """

    name: str
    matrix: np.ndarray
    angle: float | None
    label: str
    latex: str


def rotate_axis_factors(angle, axis, point=(0, 0, 0)) -> list[Factor]:
    """M = T⁻¹ · Rx(α)⁻¹ · Rz(β)⁻¹ · Rx(ω) · Rz(β) · Rx(α) · T, in written order.

    T moves the point P to the origin, Rx(α) turns the axis about x into the XY plane (onto
    its +y half), Rz(β) turns it onto +x, Rx(ω) is the wanted rotation, and the inverses undo
    the set-up. The product equals ``rotate_axis(angle, axis, point)``.

    When the axis already lies along ±x its projection onto the YZ plane is zero and any α
    works; α = 0 is chosen, and an axis along -x then needs β = ±180°.
    """
    omega = finite_scalar(angle, "the angle")
    u = _unit_axis(axis)
    p = _point(point)
    ux, uy, uz = (float(c) for c in u)

    d = math.hypot(uy, uz)
    alpha = 0.0 if d == 0.0 else -math.atan2(uz, uy)
    # After Rx(α) the axis is (ux, d, 0); atan2 puts β in [-π, 0], so -x needs β = -π.
    beta = -math.atan2(d, ux)

    t = translate3d(-p[0], -p[1], -p[2])
    t_inv = translate3d(p[0], p[1], p[2])
    rx_a, rz_b, rx_w = _rx(alpha), _rz(beta), _rx(omega)

    tl = ", ".join(_fmt(-c) for c in p)
    tx = ", ".join(_fmt(-c, latex=True) for c in p)
    inv, inv_tex = "\u207b\u00b9", "^{-1}"

    def rot(letter: str, greek: str, a: float, mat: np.ndarray, inverse: bool) -> Factor:
        suffix, tex_suffix = (inv, inv_tex) if inverse else ("", "")
        return Factor(
            name=f"R{letter}({greek}){suffix}",
            matrix=mat.T.copy() if inverse else mat,
            angle=a,
            label=f"R{letter}({_fmt_deg(a)}){suffix}",
            latex=f"R_{{{letter.upper()}}}({_fmt_deg(a, latex=True)}){tex_suffix}",
        )

    return [
        Factor("T\u207b\u00b9", t_inv, None, f"T({tl}){inv}", f"T({tx}){inv_tex}"),
        rot("x", "α", alpha, rx_a, True),
        rot("z", "β", beta, rz_b, True),
        rot("x", "ω", omega, rx_w, False),
        rot("z", "β", beta, rz_b, False),
        rot("x", "α", alpha, rx_a, False),
        Factor("T", t, None, f"T({tl})", f"T({tx})"),
    ]


def _safe_range(v: np.ndarray) -> np.ndarray:
    big = float(np.max(np.abs(v)))
    return v if 1e-150 < big < 1e150 else v / big


def _glm_normalize(v: np.ndarray) -> np.ndarray:
    # GLM's v * inversesqrt(dot(v, v)), so that the rounding matches glm::lookAt; rescaled
    # first only when dot(v, v) would under- or overflow.
    v = _safe_range(v)
    return v * (1.0 / math.sqrt(float(v @ v)))


def look_at(eye, center, up) -> np.ndarray:
    """The view matrix of a camera at ``eye`` looking at ``center`` (glm.lookAt, RH).

    The camera looks down its -z axis; ``up`` only needs to be not parallel to the view
    direction.
    """
    e = finite_vector(eye, "the eye", 3)
    c = finite_vector(center, "the center", 3)
    u = finite_vector(up, "the up vector", 3)
    f = c - e
    if not np.any(f):
        raise TransformError(
            "the eye and the center are the same point; the camera has no view direction"
        )
    if not np.all(np.isfinite(f)):
        raise TransformError("the eye and the center are too far apart to compute with")
    if not np.any(u):
        raise TransformError("the up vector is the zero vector (0, 0, 0); give a direction")
    f = _glm_normalize(f)
    u = _safe_range(u)
    s = np.cross(f, u)
    if float(np.linalg.norm(s)) <= 1e-12 * float(np.linalg.norm(u)):
        raise TransformError(
            "the up vector is parallel to the view direction (center - eye); "
            "choose an up that points sideways from the view"
        )
    s = _glm_normalize(s)
    u2 = np.cross(s, f)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u2, -f
    m[0, 3] = -float(s @ e)
    m[1, 3] = -float(u2 @ e)
    m[2, 3] = float(f @ e)
    return m


def perspective(fovy, aspect, near, far) -> np.ndarray:
    """The OpenGL perspective projection (glm.perspective = perspectiveRH_NO).

    ``fovy`` is the vertical field of view in radians; the visible depths -near..-far of
    camera space map to normalised depth -1..+1.
    """
    fovy = finite_scalar(fovy, "the field of view")
    aspect = finite_scalar(aspect, "the aspect ratio")
    near = finite_scalar(near, "near")
    far = finite_scalar(far, "far")
    if not 0.0 < fovy < math.pi:
        raise TransformError(
            f"the field of view must be between 0 and π radians (0° and 180°), got {_fmt(fovy)}"
        )
    if aspect <= 0.0:
        raise TransformError(
            f"the aspect ratio (width / height) must be positive, got {_fmt(aspect)}"
        )
    if near <= 0.0:
        raise TransformError(
            f"near must be a positive distance in front of the camera, got {_fmt(near)}"
        )
    if far <= near:
        raise TransformError(f"far ({_fmt(far)}) must be farther than near ({_fmt(near)})")
    t = math.tan(fovy / 2.0)
    m = np.zeros((4, 4))
    m[0, 0] = 1.0 / (aspect * t)
    m[1, 1] = 1.0 / t
    m[2, 2] = -(far + near) / (far - near)
    m[3, 2] = -1.0
    m[2, 3] = -(2.0 * far * near) / (far - near)
    return m


def orthographic(l, r, b, t, n, f) -> np.ndarray:
    """The OpenGL orthographic projection (glm.ortho = orthoRH_NO) of the box l..r, b..t,
    depths -n..-f, onto the cube -1..+1."""
    vals = {}
    for key, v in zip(
        ("left", "right", "bottom", "top", "near", "far"), (l, r, b, t, n, f), strict=True
    ):
        vals[key] = finite_scalar(v, key)
    for lo, hi, size in (
        ("left", "right", "width"),
        ("bottom", "top", "height"),
        ("near", "far", "depth"),
    ):
        if vals[lo] == vals[hi]:
            raise TransformError(
                f"{lo} and {hi} are equal ({_fmt(vals[lo])}); the box has no {size}"
            )
    l, r, b, t, n, f = vals.values()
    m = np.eye(4)
    m[0, 0] = 2.0 / (r - l)
    m[1, 1] = 2.0 / (t - b)
    m[2, 2] = -2.0 / (f - n)
    m[0, 3] = -(r + l) / (r - l)
    m[1, 3] = -(t + b) / (t - b)
    m[2, 3] = -(f + n) / (f - n)
    return m
