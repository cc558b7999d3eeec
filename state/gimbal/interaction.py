"""The mouse on the gimbal view, without Qt: what is under the pointer, turning a ring by
dragging it, and turning the airplane with Shoemake's arcball.

Pixels are the view's (x right, y down, origin top-left), as ``state.camera.Camera.project``.
"""

from __future__ import annotations

import math

import numpy as np

from state.camera import Camera
from state.gimbal.document import Derived
from state.gimbal.scene import ring_points_world
from transforms import gimbal, homogeneous
from transforms import quaternion as Q
from transforms.arcball import arc_quaternion, map_to_sphere

#: A ring is picked when the pointer is this close to its drawn circle (pixels).
PICK_PIXELS = 9.0
#: The airplane is picked within this fraction of its drawn half-length from its centre.
AIRPLANE_PICK = 0.7
_AIRPLANE_HALF = 0.8
#: A plain drag of the middle angle's slider lands on the lock within this many degrees.
SNAP_DEG = 2.0
# Below this |cos| between the view ray and a ring's axis the ring is seen nearly edge-on,
# and the point under the mouse is taken on the plane facing the camera instead.
_EDGE_ON = 0.25


def mouse_ray(camera: Camera, width, height, x, y) -> tuple[np.ndarray, np.ndarray]:
    """The world ray (origin, unit direction) under pixel (x, y)."""
    w, h = float(width), float(height)
    inv = np.linalg.inv(camera.projection_matrix(w / h) @ camera.view_matrix())
    nx, ny = 2.0 * x / w - 1.0, 1.0 - 2.0 * y / h
    near = homogeneous.transform_points(inv, [nx, ny, -1.0])
    far = homogeneous.transform_points(inv, [nx, ny, 1.0])
    d = far - near
    return near, d / np.linalg.norm(d)


def _segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ab = b - a
    t = np.clip(
        np.einsum("ij,ij->i", p - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-12), 0, 1
    )
    return np.linalg.norm(a + t[:, None] * ab - p, axis=1)


def pick(derived: Derived, camera: Camera, width, height, x, y):
    """("ring", k) for the ring under the pointer, ("airplane", None), or None.

    Where a ring and the airplane are both under the pointer, the one nearer the camera wins
    (a ring seen edge-on crosses the airplane in the middle of the view).
    """
    p = np.array([float(x), float(y)])
    best, best_d, best_depth = None, PICK_PIXELS, math.inf
    for k in range(3):
        world = ring_points_world(derived, k)
        px = camera.project(world, width, height)
        d = _segment_distance(np.broadcast_to(p, px.shape), px, np.roll(px, -1, axis=0))
        i = int(np.argmin(d))
        if float(d[i]) < best_d:
            best, best_d = ("ring", k), float(d[i])
            best_depth = float((world[i] - camera.eye) @ camera.forward)
    centre = camera.project([0.0, 0.0, 0.0], width, height)
    edge = camera.project(camera.right * _AIRPLANE_HALF, width, height)
    on_airplane = np.linalg.norm(p - centre) <= AIRPLANE_PICK * np.linalg.norm(edge - centre)
    if on_airplane:
        depth = float((np.zeros(3) - camera.eye) @ camera.forward)
        if best is None or best_depth > depth:
            return ("airplane", None)
    return best


class RingDrag:
    """Dragging ring ``ring`` round its axis: ``move(x, y)`` gives the new value of the written
    angle it carries, the press value plus the angle the pointer went round the axis."""

    def __init__(self, derived: Derived, ring: int, camera: Camera, width, height, x, y):
        self.ring = ring
        self.angle_index = derived.intrinsic[1][ring]
        self.start_value = float(derived.pose.angles[self.angle_index])
        self._camera, self._size = camera, (float(width), float(height))
        self._axis = derived.axes[ring] / np.linalg.norm(derived.axes[ring])
        e = np.zeros(3)
        e[int(np.argmin(np.abs(self._axis)))] = 1.0
        u = e - (e @ self._axis) * self._axis
        self._u = u / np.linalg.norm(u)
        self._v = np.cross(self._axis, self._u)
        self._last = self._angle_at(x, y)
        self._turned = 0.0

    def _angle_at(self, x, y) -> float:
        origin, d = mouse_ray(self._camera, *self._size, x, y)
        n = self._axis
        if abs(float(d @ n)) < _EDGE_ON:
            n = -self._camera.forward  # edge-on: the plane facing the camera
        t = -float(origin @ n) / float(d @ n)
        p = origin + t * d
        p = p - (p @ self._axis) * self._axis
        return math.atan2(float(p @ self._v), float(p @ self._u))

    def move(self, x, y) -> float:
        a = self._angle_at(x, y)
        self._turned += math.remainder(a - self._last, 2.0 * math.pi)
        self._last = a
        return self.start_value + self._turned


class ObjectDrag:
    """Turning the airplane with the arcball: the drag's arc quaternion, in the camera's axes,
    turned into world axes and put before the orientation at the press."""

    def __init__(self, q_start, camera: Camera, width, height, x, y):
        self._start = Q.normalize(q_start)
        self._camera = np.asarray(camera.orientation, dtype=np.float64)
        self._size = (float(width), float(height))
        self._p0 = map_to_sphere(x, y, *self._size)

    def move(self, x, y) -> np.ndarray:
        d_view = arc_quaternion(self._p0, map_to_sphere(x, y, *self._size))
        c = self._camera
        d_world = Q.qmul(Q.qmul(c, d_view), Q.conjugate(c))
        return Q.normalize(Q.qmul(d_world, self._start))


def snap_to_lock(sequence: str, index: int, value: float, within_deg: float = SNAP_DEG) -> float:
    """``value`` (radians) of written angle ``index`` put on the lock pole (±90° Tait–Bryan,
    0° or 180° proper) when it is the middle angle and within ``within_deg`` of it, else
    ``value`` unchanged: a plain slider drag can land on lock however coarse its pixels."""
    if index != 1:
        return value
    pole = gimbal.lock_pole(sequence, (0.0, value, 0.0))
    off = math.remainder(value - pole, 2.0 * math.pi)
    return value - off if abs(off) <= math.radians(within_deg) else value
