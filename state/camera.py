"""The camera of the 3D views: view state, not document content (kept in QSettings, never in
undo or files). No Qt.

A :class:`Camera` orbits a ``target`` point at a ``distance``. Its ``orientation`` is the unit
quaternion (w, x, y, z) of the rotation **from camera to world**: the columns of its matrix
are the camera's right, up and backward axes in world coordinates. The camera looks down its
own −z (OpenGL, GLM), so the eye is at target + distance · backward. The world is z-up.

The orbit is Shoemake's arcball (``transforms.arcball``) applied to the world as seen from
the camera: a drag turns the world-to-camera rotation W = q* by the arc quaternion D in view
coordinates, W' = D·W. The arcball has no poles, so nothing clamps or flips over the top;
each drag starts from the camera it was given, so a new drag never jumps; and the rotation
depends only on the press point and the current point, so a mouse path that comes back to
where it started gives back the orientation it started with.

Perspective and orthographic share one scale: the orthographic view box is as high as the
perspective frustum at the target's depth (2·distance·tan(fov/2)), so switching projection
keeps the object under the target the same size, and a pan moves the target plane by the
same world distance per pixel in both.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np

from transforms import homogeneous
from transforms import matrices3d as m3
from transforms import quaternion as Q
from transforms.arcball import Arcball
from transforms.errors import TransformError

__all__ = [
    "DEFAULT_DISTANCE",
    "DEFAULT_FOV",
    "MAX_DISTANCE",
    "MIN_DISTANCE",
    "PRESETS",
    "PROJECTIONS",
    "Camera",
    "CameraDrag",
    "CameraError",
    "preset_orientation",
]

PROJECTIONS = ("perspective", "orthographic")
PRESETS = ("front", "back", "left", "right", "top", "bottom", "isometric")
MIN_DISTANCE = 0.05
MAX_DISTANCE = 1000.0
DEFAULT_DISTANCE = 6.0
DEFAULT_FOV = math.radians(45.0)
#: The field of view must lie strictly between these (radians).
FOV_RANGE = (math.radians(1.0), math.radians(170.0))

_SQ2, _SQ3, _SQ6 = math.sqrt(2.0), math.sqrt(3.0), math.sqrt(6.0)

# Right, up and backward axes (world coordinates) of each preset; right = up × backward.
# The views are named after the side of the world the camera is on: "front" stands on −y
# and looks along +y with x to the right and z up; "top" looks down −z with x to the right
# and y up; "isometric" looks from (1, −1, 1), in front, right and above.
_PRESET_AXES = {
    "front": ((1, 0, 0), (0, 0, 1), (0, -1, 0)),
    "back": ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
    "right": ((0, 1, 0), (0, 0, 1), (1, 0, 0)),
    "left": ((0, -1, 0), (0, 0, 1), (-1, 0, 0)),
    "top": ((1, 0, 0), (0, 1, 0), (0, 0, 1)),
    "bottom": ((1, 0, 0), (0, -1, 0), (0, 0, -1)),
    "isometric": (
        (1 / _SQ2, 1 / _SQ2, 0),
        (-1 / _SQ6, 1 / _SQ6, 2 / _SQ6),
        (1 / _SQ3, -1 / _SQ3, 1 / _SQ3),
    ),
}


class CameraError(ValueError):
    """A camera value that cannot be used; ``key`` names the field (as in ``to_dict``)."""

    def __init__(self, key: str, message: str):
        super().__init__(f"camera {key}: {message}")
        self.key = key


def preset_orientation(name: str) -> tuple[float, float, float, float]:
    """The camera-to-world quaternion of a preset view (see :data:`PRESETS`)."""
    if name not in _PRESET_AXES:
        raise CameraError("preset", f"unknown view {name!r}; use one of {', '.join(PRESETS)}")
    r, u, b = (np.asarray(a, dtype=np.float64) for a in _PRESET_AXES[name])
    return tuple(Q.from_matrix(np.column_stack([r, u, b])).tolist())


def _number(value, key: str) -> float:
    if isinstance(value, bool):
        raise CameraError(key, f"expected a number, got {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise CameraError(key, f"expected a number, got {value!r}") from None
    if not math.isfinite(x):
        raise CameraError(key, f"{value!r} is not a finite number")
    return x


def _numbers(value, key: str, n: int) -> tuple[float, ...]:
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != n:
        raise CameraError(key, f"expected {n} numbers, got {value!r}")
    return tuple(_number(v, f"{key}[{i}]") for i, v in enumerate(value))


@dataclass(frozen=True)
class Camera:
    """An orbiting camera (immutable; every change returns a new Camera).

    ``orientation`` camera-to-world unit quaternion (w, x, y, z), normalised on creation;
    ``distance`` from the eye to ``target`` (MIN_DISTANCE..MAX_DISTANCE); ``projection``
    "perspective" or "orthographic"; ``fov`` the vertical field of view in radians.
    Bad values raise :class:`CameraError` naming the field.
    """

    orientation: tuple[float, float, float, float] = preset_orientation("isometric")
    distance: float = DEFAULT_DISTANCE
    target: tuple[float, float, float] = (0.0, 0.0, 0.0)
    projection: str = "perspective"
    fov: float = DEFAULT_FOV

    def __post_init__(self):
        q = _numbers(self.orientation, "orientation", 4)
        n = math.hypot(*q)
        if n == 0.0:
            raise CameraError("orientation", "the zero quaternion (0, 0, 0, 0) is no rotation")
        # Dividing a unit quaternion by its norm again can change its last bits; leaving it
        # alone keeps replace(), to_dict() and from_dict() exact.
        object.__setattr__(
            self, "orientation", q if abs(n - 1.0) < 1e-15 else tuple(c / n for c in q)
        )
        d = _number(self.distance, "distance")
        if not MIN_DISTANCE <= d <= MAX_DISTANCE:
            raise CameraError(
                "distance", f"{d:g} is outside {MIN_DISTANCE:g}..{MAX_DISTANCE:g} (world units)"
            )
        object.__setattr__(self, "distance", d)
        object.__setattr__(self, "target", _numbers(self.target, "target", 3))
        if self.projection not in PROJECTIONS:
            raise CameraError(
                "projection", f"{self.projection!r} is neither {' nor '.join(PROJECTIONS)}"
            )
        fov = _number(self.fov, "fov")
        lo, hi = FOV_RANGE
        if not lo < fov < hi:
            raise CameraError(
                "fov",
                f"{math.degrees(fov):g}° is outside {math.degrees(lo):g}°..{math.degrees(hi):g}°",
            )
        object.__setattr__(self, "fov", fov)

    # -- construction ----------------------------------------------------------------------

    @classmethod
    def preset(cls, name: str, **fields) -> Camera:
        """A camera with a preset orientation (:data:`PRESETS`); other fields as given."""
        return cls(orientation=preset_orientation(name), **fields)

    def with_preset(self, name: str) -> Camera:
        """The same camera (target, distance, projection) turned to a preset view."""
        return replace(self, orientation=preset_orientation(name))

    def with_projection(self, projection: str) -> Camera:
        return replace(self, projection=projection)

    def toggled_projection(self) -> Camera:
        other = "orthographic" if self.projection == "perspective" else "perspective"
        return replace(self, projection=other)

    # -- axes and matrices -----------------------------------------------------------------

    def rotation(self) -> np.ndarray:
        """The 3x3 camera-to-world rotation; its columns are right, up and backward."""
        return self._rotation.copy()

    # A frozen camera never changes, so its matrices are computed once (a view asks for them
    # every frame).
    @cached_property
    def _rotation(self) -> np.ndarray:
        return Q.to_matrix(self.orientation)

    @cached_property
    def _view(self) -> np.ndarray:
        return m3.look_at(self.eye, self.target, self.up)

    @property
    def right(self) -> np.ndarray:
        return self._rotation[:, 0].copy()

    @property
    def up(self) -> np.ndarray:
        return self._rotation[:, 1].copy()

    @property
    def forward(self) -> np.ndarray:
        """The direction the camera looks in (its −z axis), in world coordinates."""
        return -self._rotation[:, 2]

    @property
    def eye(self) -> np.ndarray:
        return np.asarray(self.target) - self.distance * self.forward

    def view_matrix(self) -> np.ndarray:
        """World → camera, glm.lookAt(eye, target, up)."""
        return self._view.copy()

    def clip_range(self) -> tuple[float, float]:
        """(near, far) distances of the clipping planes.

        Perspective: distance/100 to 100·distance + 100, which keeps the depth buffer fine
        enough at the target at every zoom. Orthographic has no need to stop at the eye:
        its box reaches as far behind the camera as in front, so zooming in never cuts the
        scene.
        """
        far = 100.0 * self.distance + 100.0
        if self.projection == "orthographic":
            return -far, far
        return self.distance / 100.0, far

    def view_height(self) -> float:
        """The height of the view at the target's depth, in world units."""
        return 2.0 * self.distance * math.tan(0.5 * self.fov)

    def projection_matrix(self, aspect) -> np.ndarray:
        """Camera → clip space for a viewport of ``aspect`` = width / height.

        glm.perspective(fov, aspect, near, far), or glm.ortho of the box as high as the view
        at the target (see :meth:`view_height`).
        """
        try:
            aspect = float(aspect)
        except (TypeError, ValueError):
            raise CameraError("aspect", f"expected a number, got {aspect!r}") from None
        if not (math.isfinite(aspect) and aspect > 0):
            raise CameraError("aspect", f"the aspect ratio must be positive, got {aspect!r}")
        near, far = self.clip_range()
        if self.projection == "perspective":
            return m3.perspective(self.fov, aspect, near, far)
        half_h = 0.5 * self.view_height()
        half_w = half_h * aspect
        return m3.orthographic(-half_w, half_w, -half_h, half_h, near, far)

    def pixel_size(self, height) -> float:
        """World units per pixel at the target's depth, in a view ``height`` pixels high."""
        return self.view_height() / float(height)

    def project(self, points, width, height) -> np.ndarray:
        """World points (N, 3) or (3,) → pixels (x right, y down, origin top-left).

        The pixel (0, 0) covers [0, 1) × [0, 1), so the view's centre is (width/2, height/2).
        A point in the plane of the eye has no image (TransformError).
        """
        w, h = float(width), float(height)
        mvp = self.projection_matrix(w / h) @ self.view_matrix()
        ndc = homogeneous.transform_points(mvp, points)
        x = (ndc[..., 0] + 1.0) * 0.5 * w
        y = (1.0 - ndc[..., 1]) * 0.5 * h
        return np.stack([x, y], axis=-1)

    # -- moves -----------------------------------------------------------------------------

    def rotated_in_view(self, q) -> Camera:
        """The camera after the world turns by ``q`` about axes of the current view.

        W' = q·W for the world-to-camera W = orientation*, so orientation' = orientation·q*.
        """
        world_to_camera = Q.conjugate(self.orientation)
        new = Q.normalize(Q.qmul(q, world_to_camera))
        return replace(self, orientation=tuple(Q.conjugate(new).tolist()))

    def turned(self, right=0.0, up=0.0) -> Camera:
        """The world turned as a drag would turn it: ``right`` radians about the view's
        vertical axis (positive brings the near side to the right), then ``up`` radians about
        its horizontal axis (positive brings the near side up)."""
        q = Q.qmul(Q.from_axis_angle((1, 0, 0), -float(up)), Q.from_axis_angle((0, 1, 0), right))
        return self.rotated_in_view(q)

    def zoomed(self, factor) -> Camera:
        """Distance times ``factor`` (< 1 comes closer), clamped to MIN..MAX_DISTANCE."""
        f = _number(factor, "zoom factor")
        if f <= 0:
            raise CameraError("zoom factor", f"must be positive, got {f:g}")
        return replace(self, distance=min(max(self.distance * f, MIN_DISTANCE), MAX_DISTANCE))

    def panned(self, dx, dy, height) -> Camera:
        """The target moved so that the scene follows the mouse by (dx, dy) pixels (y down).

        Exact for points at the target's depth (all points, in orthographic).
        """
        s = self.pixel_size(height)
        shift = -self.right * (_number(dx, "dx") * s) + self.up * (_number(dy, "dy") * s)
        return replace(self, target=tuple((np.asarray(self.target) + shift).tolist()))

    # -- settings --------------------------------------------------------------------------

    def to_dict(self) -> dict:
        """Plain data for QSettings or JSON (fov in radians)."""
        return {
            "orientation": list(self.orientation),
            "distance": self.distance,
            "target": list(self.target),
            "projection": self.projection,
            "fov": self.fov,
        }

    @classmethod
    def from_dict(cls, data, default: Camera | None = None) -> Camera:
        """A camera from :meth:`to_dict` data; missing keys are taken from ``default``.

        Raises CameraError (a ValueError) naming the key for NaN, a zero quaternion, a
        negative distance, a wrong type ...; the caller then keeps its default camera.
        Unknown keys are ignored (a newer version may have written them).
        """
        if not isinstance(data, dict):
            raise CameraError("settings", f"expected a mapping, got {type(data).__name__}")
        base = default or cls()
        fields = {}
        for key in ("orientation", "distance", "target", "projection", "fov"):
            fields[key] = data.get(key, getattr(base, key))
        if not isinstance(fields["projection"], str):
            raise CameraError("projection", f"expected a name, got {fields['projection']!r}")
        return cls(**fields)


class CameraDrag:
    """One mouse drag on a view of ``width`` x ``height`` pixels, started at (x, y).

    ``mode`` "orbit" turns the camera with the arcball; "pan" moves the target with the
    mouse. ``move(x, y)`` returns the camera for the mouse at (x, y), always computed from
    the camera at the press (no drift, no dependence on the path). Without a press point the
    first ``move`` is the press.
    """

    def __init__(self, camera: Camera, width, height, x=None, y=None, mode: str = "orbit"):
        if mode not in ("orbit", "pan"):
            raise CameraError("drag mode", f"{mode!r} is neither 'orbit' nor 'pan'")
        try:
            self._arcball = Arcball(width, height, orientation=Q.conjugate(camera.orientation))
        except TransformError as exc:
            raise CameraError("viewport", str(exc)) from None
        self.mode = mode
        self._start = camera
        self._camera = camera
        self._height = float(height)
        self._press: tuple[float, float] | None = None
        if x is not None and y is not None:
            self._begin(x, y)

    def _begin(self, x, y) -> None:
        self._press = (_number(x, "x"), _number(y, "y"))
        self._arcball.begin(*self._press)

    @property
    def start(self) -> Camera:
        return self._start

    @property
    def camera(self) -> Camera:
        return self._camera

    @property
    def arcball(self) -> Arcball:
        """The arcball of an orbit (its ``drag_quaternion`` is the turn so far, in view axes)."""
        return self._arcball

    def move(self, x, y) -> Camera:
        if self._press is None:
            self._begin(x, y)
            return self._camera
        x, y = _number(x, "x"), _number(y, "y")
        if self.mode == "orbit":
            world_to_camera = self._arcball.drag(x, y)
            q = tuple(Q.conjugate(world_to_camera).tolist())
            self._camera = replace(self._start, orientation=q)
        else:
            px, py = self._press
            self._camera = self._start.panned(x - px, y - py, self._height)
        return self._camera

    def end(self) -> Camera:
        self._arcball.end()
        return self._camera

    def cancel(self) -> Camera:
        """Back to the camera at the press (Escape during a drag)."""
        self._arcball.cancel()
        self._camera = self._start
        return self._camera
