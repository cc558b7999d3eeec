"""What the 3D workbench's view shows and where its camera looks, without Qt.

The view draws what these functions say: the points a picture must contain (the original,
the result, every intermediate when shown, the extra points and their images, the world
axes) and a camera that shows them all. The camera is view state (``state.camera.Camera``,
kept in QSettings by the widget): fitting it is never an undo step.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from state.camera import MAX_DISTANCE, MIN_DISTANCE, Camera, preset_orientation
from transforms import homogeneous

__all__ = [
    "AXES_LENGTH",
    "PRESET_NAMES",
    "content_points",
    "fitted_camera",
    "image_labels",
    "preset_camera",
    "shown_points",
    "too_small",
    "unshown_distance",
]

#: The world axes are drawn this long; the view always shows them.
AXES_LENGTH = 1.5
#: The presets the view offers (the keys 1, 3, 7 and 0); "right" is the side view.
PRESET_NAMES = ("front", "right", "top", "isometric")
# A camera's target stays within this distance of the origin: beyond it single-precision
# OpenGL coordinates lose the object (the document refuses values above 1e12 anyway).
_MAX_TARGET = 1e4
_MARGIN = 1.15


def content_points(workbench) -> np.ndarray:
    """(N, 3) points the picture must show: the origin and the axes' tips, the original shape
    (when shown as a ghost), the shape as shown and after every prefix of the stack (so that
    the whole step-through stays in the picture without the camera moving), the points and
    vectors before and after."""
    wb = workbench
    parts = [np.zeros((1, 3)), np.eye(3) * AXES_LENGTH]
    shape = wb.shape.array()
    if wb.settings.show_ghost:
        parts.append(shape)
    parts.append(wb.transformed_vertices())
    parts.extend(wb.intermediate_vertices())
    for axis in wb.rotation_axes():
        parts.append(np.array([axis.point, axis.point + axis.direction]))
    for p, moved in zip(wb.points, wb.transformed_points()):
        parts.append(np.asarray(moved, dtype=float).reshape(1, 3))
        if wb.settings.show_ghost:
            parts.append(np.array([p.coords(3)], dtype=float))
    pts = np.vstack(parts)
    with np.errstate(all="ignore"):
        return pts[np.all(np.isfinite(pts), axis=1)]


def _half_fov(camera: Camera, aspect: float) -> float:
    half = 0.5 * camera.fov
    if aspect < 1.0:
        half = math.atan(math.tan(half) * max(aspect, 0.1))
    return half


def _bounds(pts: np.ndarray) -> tuple[np.ndarray, float]:
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    centre = (lo + hi) / 2.0
    return centre, float(np.max(np.linalg.norm(pts - centre, axis=1)))


def shown_points(camera: Camera, points, aspect: float = 4 / 3) -> np.ndarray:
    """The part of ``points`` one camera can frame: all of them when the camera's range of
    distances (up to MAX_DISTANCE) takes them in, otherwise those nearest the origin as far
    as it does. ``T(1e5, 0, 0)`` puts the object 10⁵ away from the origin, the grid and the
    ghost: no picture shows both, so the view shows what lies near the origin (and says what
    it leaves out) rather than a blank frame around both."""
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    with np.errstate(all="ignore"):
        pts = pts[np.all(np.isfinite(pts), axis=1)]
    if len(pts) <= 1:
        return pts
    reach = MAX_DISTANCE * math.sin(_half_fov(camera, aspect)) / _MARGIN
    if _bounds(pts)[1] <= reach:
        return pts
    pts = pts[np.argsort(np.linalg.norm(pts, axis=1), kind="stable")]
    lo, hi = 1, len(pts)  # the first k points fit for k = lo, not for k = hi
    while hi - lo > 1:
        k = (lo + hi) // 2
        if _bounds(pts[:k])[1] <= reach:
            lo = k
        else:
            hi = k
    return pts[:lo]


def unshown_distance(camera: Camera, points, aspect: float = 4 / 3) -> float:
    """How far from the origin the farthest point lies that a fitted camera leaves out of the
    picture (0.0: it shows them all)."""
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    with np.errstate(all="ignore"):
        pts = pts[np.all(np.isfinite(pts), axis=1)]
    if len(shown_points(camera, pts, aspect)) == len(pts):
        return 0.0
    return float(np.max(np.linalg.norm(pts, axis=1)))


def fitted_camera(camera: Camera, points, aspect: float = 4 / 3) -> Camera:
    """``camera`` turned as it is, moved so that ``points`` fit in a view of ``aspect``
    (width / height): the target at the centre of their box, the distance so that the sphere
    around them fills the narrower field of view with a margin. Points no camera could frame
    with the rest are left out (:func:`shown_points`), so the picture is never empty."""
    pts = shown_points(camera, points, aspect)
    if not len(pts):
        pts = np.zeros((1, 3))
    centre, radius = _bounds(pts)
    centre = np.clip(centre, -_MAX_TARGET, _MAX_TARGET)
    radius = max(radius, 0.5)
    distance = _MARGIN * radius / math.sin(_half_fov(camera, aspect))
    distance = min(max(distance, MIN_DISTANCE), MAX_DISTANCE)
    return replace(camera, target=tuple(float(c) for c in centre), distance=distance)


def too_small(camera: Camera, points, width: int, height: int, share: float = 0.05) -> bool:
    """Whether ``points`` (those a fitted camera shows) cover less than ``share`` of the
    view's smaller side: a picture left far away, after the content came back near."""
    pts = shown_points(camera, points, width / max(height, 1))
    if len(pts) < 2:
        return False
    try:
        px = camera.project(pts, width, height)
    except ValueError:
        return False
    with np.errstate(all="ignore"):
        extent = float(np.max(np.ptp(px, axis=0)))
    return math.isfinite(extent) and extent < share * min(width, height)


def preset_camera(name: str, camera: Camera | None = None) -> Camera:
    """``camera`` (the default one if None) turned to the preset ``name``; "side" is "right"."""
    base = camera or Camera()
    return replace(base, orientation=preset_orientation("right" if name == "side" else name))


def project_ok(camera: Camera, points, width: int, height: int) -> bool:
    """Whether every point lands inside a view of ``width`` x ``height`` pixels."""
    try:
        px = camera.project(np.asarray(points, dtype=float).reshape(-1, 3), width, height)
    except ValueError:
        return False
    with np.errstate(all="ignore"):
        inside = (px[:, 0] >= 0) & (px[:, 0] <= width) & (px[:, 1] >= 0) & (px[:, 1] <= height)
    return bool(np.all(inside))


def image_labels(name: str, before, after, identity: bool) -> tuple[str, str]:
    """(the label at the image, the label at the original) of a point or vector ``name``.

    Primes mark images only: with nothing applied the point is just P; a point the stack
    leaves where it was (on a rotation's axis) is "P = P′"; a point it moves is P′ where it
    went and P where it was (the ghost's label, "" when there is no ghost to label)."""
    if identity:
        return name, ""
    b, a = np.asarray(before, dtype=float), np.asarray(after, dtype=float)
    if np.all(np.isfinite(a)) and np.max(np.abs(a - b)) <= 1e-9 * max(
        1.0, float(np.max(np.abs(b)))
    ):
        return f"{name} = {name}′", ""
    return f"{name}′", name


def frame_segments(matrices) -> np.ndarray:
    """(6K, 3) end points of the x, y, z axes of K frames (the images of the unit axes from
    the image of the origin), for one line item."""
    mats = list(matrices)
    if not mats:
        return np.zeros((0, 3))
    unit = np.vstack([np.zeros(3), np.eye(3)])
    pts = homogeneous.transform_points_each(mats, unit)  # (K, 4, 3): o, x, y, z per frame
    return pts[:, [0, 1, 0, 2, 0, 3], :].reshape(-1, 3)
