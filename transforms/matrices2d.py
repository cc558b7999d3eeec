"""2D transformations as 3x3 homogeneous matrices (column vectors, P' = M·P, radians)."""

from __future__ import annotations

import math

import numpy as np

from transforms.errors import TransformError, finite_scalar, finite_vector

__all__ = [
    "affine2d",
    "reflect2d",
    "rotate2d",
    "rotate2d_about",
    "scale2d",
    "shear2d",
    "shear2d_inverse_slide",
    "translate2d",
    "window_to_viewport",
]


def _fmt(x: float, latex: bool = False) -> str:
    """A short number for labels: integers without decimals, at most 3 decimals otherwise."""
    x = round(float(x), 3)
    if x == 0:
        x = 0.0  # no "-0"
    text = f"{x:.3f}".rstrip("0").rstrip(".")
    return text if latex else text.replace("-", "\u2212")


def _fmt_deg(angle: float, latex: bool = False) -> str:
    deg = _fmt(math.degrees(angle), latex)
    return f"{deg}^\\circ" if latex else f"{deg}°"


def translate2d(dx, dy) -> np.ndarray:
    """T(dx, dy): x' = x + dx, y' = y + dy."""
    m = np.eye(3)
    m[0, 2] = finite_scalar(dx, "dx")
    m[1, 2] = finite_scalar(dy, "dy")
    return m


def _rotation(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rotate2d(angle) -> np.ndarray:
    """R(angle) about the origin, counter-clockwise for a positive angle."""
    return _rotation(finite_scalar(angle, "the angle"))


def rotate2d_about(angle, px, py) -> np.ndarray:
    """Rotation about the point P = (px, py): T(px, py) · R(angle) · T(-px, -py)."""
    m = _rotation(finite_scalar(angle, "the angle"))
    p = np.array([finite_scalar(px, "px"), finite_scalar(py, "py")])
    # Written out rather than multiplied so that P itself stays fixed to the last bit.
    m[:2, 2] = p - m[:2, :2] @ p
    return m


def scale2d(sx, sy) -> np.ndarray:
    """S(sx, sy); a negative factor mirrors across the other axis, zero collapses the plane."""
    return np.diag([finite_scalar(sx, "sx"), finite_scalar(sy, "sy"), 1.0])


def shear2d(shx, shy) -> np.ndarray:
    """Sh(shx, shy): x' = x + shx·y, y' = y + shy·x (singular when shx·shy = 1)."""
    m = np.eye(3)
    m[0, 1] = finite_scalar(shx, "shx")
    m[1, 0] = finite_scalar(shy, "shy")
    return m


def shear2d_inverse_slide(shx, shy) -> np.ndarray:
    """The lecture slide's S_H⁻¹ (erratum 2): correct only when shx = 0 or shy = 0.

    Kept for lessons and tests that show the erratum; use ``analysis.inverse`` for the real
    inverse [[1, -shx], [-shy, 1]] / (1 - shx·shy).
    """
    return shear2d(-finite_scalar(shx, "shx"), -finite_scalar(shy, "shy"))


def reflect2d(angle) -> np.ndarray:
    """Mirror about the line through the origin at ``angle`` from +x.

    reflect2d(0) mirrors about the x axis (y -> -y), reflect2d(pi/2) about the y axis.
    """
    a = 2.0 * finite_scalar(angle, "the angle")
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, s, 0.0], [s, -c, 0.0], [0.0, 0.0, 1.0]])


def affine2d(a, b, c, d, e, f) -> np.ndarray:
    """The general affine matrix [[a, b, c], [d, e, f], [0, 0, 1]]."""
    names = ("a", "b", "c", "d", "e", "f")
    v = [finite_scalar(x, n) for x, n in zip((a, b, c, d, e, f), names, strict=True)]
    return np.array([v[0:3], v[3:6], [0.0, 0.0, 1.0]])


def _rect(value, name: str) -> tuple[float, float, float, float]:
    r = finite_vector(value, name, 4)
    return float(r[0]), float(r[1]), float(r[2]), float(r[3])


def window_to_viewport(window, viewport, flip_y: bool = False) -> np.ndarray:
    """Map the window (xmin, ymin, xmax, ymax) onto the viewport (xmin, ymin, xmax, ymax).

    x' = sx·(x - xW_min) + xV_min with sx = (xV_max - xV_min) / (xW_max - xW_min), and the
    same for y. The slide adds xV_max instead of xV_min (erratum 1), which moves the window's
    corner outside the viewport.

    ``flip_y`` is for screen coordinates, where y grows downward: the window's ymin then maps
    to the viewport's ymax, so the picture is not upside down.
    """
    xw0, yw0, xw1, yw1 = _rect(window, "the window")
    xv0, yv0, xv1, yv1 = _rect(viewport, "the viewport")
    if xw1 == xw0:
        raise TransformError(
            f"the window has zero width (xmin = xmax = {_fmt(xw0)}); "
            "it cannot be stretched onto the viewport"
        )
    if yw1 == yw0:
        raise TransformError(
            f"the window has zero height (ymin = ymax = {_fmt(yw0)}); "
            "it cannot be stretched onto the viewport"
        )
    sx = (xv1 - xv0) / (xw1 - xw0)
    sy = (yv1 - yv0) / (yw1 - yw0)
    m = np.eye(3)
    m[0, 0] = sx
    m[0, 2] = xv0 - sx * xw0
    if flip_y:
        m[1, 1] = -sy
        m[1, 2] = yv1 + sy * yw0
    else:
        m[1, 1] = sy
        m[1, 2] = yv0 - sy * yw0
    if not np.all(np.isfinite(m)):
        raise TransformError(
            "the window is too small for the viewport: the scale factor overflows; "
            "make the window larger"
        )
    return m
