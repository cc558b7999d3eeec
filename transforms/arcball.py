"""Shoemake's arcball (Graphics Gems IV, 1994): dragging the mouse over a virtual sphere.

The sphere is drawn as the circle of radius min(width, height)/2 centred in the viewport. A
mouse point is lifted onto the front half of the unit sphere (:func:`map_to_sphere`); a drag
from p0 to p1 turns by the quaternion q = (p0·p1, p0×p1) (:func:`arc_quaternion`), which is a
rotation about p0×p1 by TWICE the arc from p0 to p1. That doubling is what makes the arcball
free of hysteresis: the rotation depends only on the two points, so a closed mouse path
returns the object to where it started, and dragging across the whole circle turns it a full
360°.

Coordinates: screen pixels (x to the right, y DOWN, origin at the top-left corner) in; sphere
coordinates (x to the right, y UP, z towards the viewer), right-handed, out. Rotations are in
the same view (camera) frame and compose on the left of the orientation.
"""

from __future__ import annotations

import math

import numpy as np

from transforms.errors import TransformError, finite_scalar, finite_vector
from transforms.quaternion import compose, from_axis_angle, identity, normalize

__all__ = [
    "Arcball",
    "arc_points",
    "arc_quaternion",
    "constrain_to_axis",
    "great_circle",
    "map_to_sphere",
    "nearest_axis",
    "trackball_quaternion",
]

# Below this length the projection of a point on the constraint plane has no usable direction
# (the point lies on the axis).
_PARALLEL_TOL = 1e-12


def _viewport(width, height) -> tuple[float, float]:
    w = finite_scalar(width, "the viewport width")
    h = finite_scalar(height, "the viewport height")
    if w <= 0.0 or h <= 0.0:
        raise TransformError(f"the viewport must have a positive size, got {w:g} x {h:g} pixels")
    return w, h


def map_to_sphere(x, y, width, height) -> np.ndarray:
    """The unit vector on the arcball sphere under the pixel (x, y) of a width x height view.

    The centre of the view maps to (0, 0, 1). Points outside the circle go to its rim: the
    nearest point of the circle, with z = 0.
    """
    w, h = _viewport(width, height)
    radius = 0.5 * min(w, h)
    px = (finite_scalar(x, "x") - 0.5 * w) / radius
    py = (0.5 * h - finite_scalar(y, "y")) / radius  # screen y grows down, sphere y up
    d2 = px * px + py * py
    if d2 <= 1.0:
        return np.array([px, py, math.sqrt(1.0 - d2)])
    d = math.sqrt(d2)
    return np.array([px / d, py / d, 0.0])


def _unit(v, name: str) -> np.ndarray:
    a = finite_vector(v, name, 3)
    n = math.hypot(*a.tolist())
    if n == 0.0:
        raise TransformError(f"{name} is the zero vector (0, 0, 0); give a direction")
    return a / n


def arc_quaternion(p0, p1) -> np.ndarray:
    """q = (p0·p1, p0×p1): the rotation about p0×p1 by twice the angle between p0 and p1.

    With θ the angle from p0 to p1, p0·p1 = cos θ and |p0×p1| = sin θ, so q = cos θ + n·sin θ
    is the quaternion of the angle 2θ (the half angle is θ). The points are normalised first.
    Opposite points give q = −1, a full 360° turn, which is no rotation at all.
    """
    a = _unit(p0, "the first arcball point")
    b = _unit(p1, "the second arcball point")
    c = np.cross(a, b)
    return np.array([float(a @ b), c[0], c[1], c[2]])


def constrain_to_axis(p, axis) -> np.ndarray:
    """p moved onto the great circle perpendicular to ``axis`` (Shoemake's ConstrainToAxis).

    Two constrained points give an arc quaternion about ±axis only. The result is flipped onto
    the front half (z >= 0) so it can be drawn; a flipped point gives −q, the same rotation. A
    point on the axis, whose projection has no direction, maps to a fixed perpendicular.
    """
    a = _unit(axis, "the constraint axis")
    v = finite_vector(p, "the arcball point", 3)
    on_plane = v - (v @ a) * a
    n = math.hypot(*on_plane.tolist())
    if n > _PARALLEL_TOL:
        on_plane /= n
        # When p is nearly on the axis the subtraction cancels and leaves a small component
        # along the axis; a second projection of the unit vector removes it ("twice is
        # enough", as in Gram-Schmidt).
        on_plane -= (on_plane @ a) * a
        on_plane /= math.hypot(*on_plane.tolist())
        if on_plane[2] < 0.0:
            on_plane = -on_plane
        return on_plane + 0.0
    # Any perpendicular is as good. The coordinate axis least aligned with the constraint,
    # made perpendicular, is exactly perpendicular even for an axis a hair off x, y or z;
    # for the axis z it gives (1, 0, 0), Shoemake's choice.
    e = np.zeros(3)
    e[int(np.argmin(np.abs(a)))] = 1.0
    perp = e - (e @ a) * a
    return perp / math.hypot(*perp.tolist()) + 0.0


def nearest_axis(p, axes) -> int:
    """The index of the axis whose great circle passes nearest the sphere point ``p``.

    Shoemake's rule for constraint axes: a drag that starts at p turns about the axis whose
    circle of rotation (the great circle perpendicular to it) is closest to p, the one with
    the smallest |p·a|. Ties go to the first.
    """
    v = _unit(p, "the arcball point")
    units = [_unit(a, f"constraint axis {i + 1}") for i, a in enumerate(axes)]
    if not units:
        raise TransformError("give at least one constraint axis")
    return int(np.argmin([abs(float(v @ a)) for a in units]))


def arc_points(p0, p1, n: int = 33, extend: float = 1.0) -> np.ndarray:
    """``n`` points (n, 3) along the great circle from p0 towards p1, for drawing the arc.

    ``extend=1`` ends at p1; ``extend=2`` goes on by the same angle again, to where the drag
    rotation (twice the arc) takes p0. Equal or opposite points have no single great circle
    between them: the result is p0 repeated (equal) or a half circle through a perpendicular.
    """
    a = _unit(p0, "the first arcball point")
    b = _unit(p1, "the second arcball point")
    count = int(n)
    if count < 2:
        raise TransformError(f"an arc needs at least 2 points, got {n!r}")
    factor = finite_scalar(extend, "the arc's extent")
    c = np.cross(a, b)
    s = math.hypot(*c.tolist())
    theta = math.atan2(s, float(a @ b))
    if s < 1e-15:
        if theta < 0.5 * math.pi:
            return np.repeat(a[None, :], count, axis=0)
        # Opposite points: every great circle through them is a shortest arc; take the one
        # through the perpendicular that constrain_to_axis would pick.
        e = np.zeros(3)
        e[int(np.argmin(np.abs(a)))] = 1.0
        c = e - (e @ a) * a
        s = math.hypot(*c.tolist())
    u = c / s
    w = np.cross(u, a)  # a, w span the circle; w points from a towards b
    phi = np.linspace(0.0, factor * theta, count)
    return np.cos(phi)[:, None] * a + np.sin(phi)[:, None] * w


def great_circle(axis, n: int = 97) -> np.ndarray:
    """``n`` points (n, 3) around the great circle perpendicular to ``axis`` (closed: the last
    equals the first), the path a constrained drag's points move on."""
    a = _unit(axis, "the constraint axis")
    count = int(n)
    if count < 3:
        raise TransformError(f"a circle needs at least 3 points, got {n!r}")
    e = np.zeros(3)
    e[int(np.argmin(np.abs(a)))] = 1.0
    u = e - (e @ a) * a
    u /= math.hypot(*u.tolist())
    v = np.cross(a, u)
    phi = np.linspace(0.0, 2.0 * math.pi, count)
    return np.cos(phi)[:, None] * u + np.sin(phi)[:, None] * v


def trackball_quaternion(x0, y0, x1, y1, width, height) -> np.ndarray:
    """One mouse move of a naive "trackball", for comparison with the arcball.

    It turns about the screen axis perpendicular to the move, (−dy, dx, 0) in sphere
    coordinates, by 2·|d|/r radians (r = min(width, height)/2): the same as the arcball for a
    short move near the centre. Applied move by move (each composed on the left of the
    orientation), the turns do not commute, so a closed mouse loop leaves the object turned;
    the arcball's turn depends only on the end points and comes back.
    """
    w, h = _viewport(width, height)
    radius = 0.5 * min(w, h)
    dx = finite_scalar(x1, "x") - finite_scalar(x0, "x")
    dy = finite_scalar(y0, "y") - finite_scalar(y1, "y")  # screen y grows down, sphere y up
    d = math.hypot(dx, dy)
    if d == 0.0:
        return identity()
    return from_axis_angle((-dy / d, dx / d, 0.0), 2.0 * d / radius)


class Arcball:
    """The state of one arcball: the orientation, the drag in progress, an optional axis.

    ``begin(x, y)`` on mouse press, ``drag(x, y)`` on every move (returns the orientation),
    ``end()`` on release; ``cancel()`` drops the drag and restores the orientation from
    ``begin``. Each drag composes onto the orientation held at ``begin``: orientation =
    q_drag · q_begin ("q_drag after q_begin"), so moving back to the press point undoes it.
    ``axis`` (view coordinates, or None) restricts the drag to turns about that axis.
    """

    def __init__(self, width, height, orientation=None, axis=None):
        self._width, self._height = _viewport(width, height)
        self._orientation = identity() if orientation is None else normalize(orientation)
        self._axis = None if axis is None else _unit(axis, "the constraint axis")
        self._start_point: np.ndarray | None = None
        self._start_orientation = self._orientation.copy()
        self._drag = identity()

    # -- configuration ---------------------------------------------------------------------

    @property
    def size(self) -> tuple[float, float]:
        return self._width, self._height

    def resize(self, width, height) -> None:
        self._width, self._height = _viewport(width, height)

    @property
    def axis(self) -> np.ndarray | None:
        return None if self._axis is None else self._axis.copy()

    @axis.setter
    def axis(self, axis) -> None:
        self._axis = None if axis is None else _unit(axis, "the constraint axis")

    @property
    def orientation(self) -> np.ndarray:
        return self._orientation.copy()

    @orientation.setter
    def orientation(self, q) -> None:
        self._orientation = normalize(q)
        if self._start_point is not None:
            self._start_orientation = self._orientation.copy()
            self._drag = identity()

    @property
    def dragging(self) -> bool:
        return self._start_point is not None

    @property
    def drag_quaternion(self) -> np.ndarray:
        """The rotation of the drag in progress (identity when not dragging)."""
        return self._drag.copy()

    # -- interaction -----------------------------------------------------------------------

    def point(self, x, y) -> np.ndarray:
        """The sphere point under (x, y), constrained to the axis when one is set."""
        p = map_to_sphere(x, y, self._width, self._height)
        return p if self._axis is None else constrain_to_axis(p, self._axis)

    def begin(self, x, y) -> None:
        self._start_point = self.point(x, y)
        self._start_orientation = self._orientation.copy()
        self._drag = identity()

    def drag(self, x, y) -> np.ndarray:
        """Move the drag to (x, y) and return the new orientation.

        A drag without ``begin`` (a press the view missed) begins there instead.
        """
        if self._start_point is None:
            self.begin(x, y)
            return self.orientation
        p = self.point(x, y)
        if np.array_equal(p, self._start_point):
            # Back at the press point: exactly the orientation the drag began with (the
            # product with p0·p0 would differ in the last bit, and a drag that ended where it
            # started would leave an undo step).
            self._drag = identity()
            self._orientation = self._start_orientation.copy()
            return self.orientation
        self._drag = arc_quaternion(self._start_point, p)
        # Normalising stops rounding from piling up over thousands of drags.
        self._orientation = normalize(compose(self._start_orientation, self._drag))
        return self.orientation

    def end(self) -> np.ndarray:
        """Finish the drag, keeping its rotation; returns the orientation."""
        self._start_point = None
        self._drag = identity()
        return self.orientation

    def cancel(self) -> np.ndarray:
        """Abandon the drag (Escape), back to the orientation at ``begin``."""
        if self._start_point is not None:
            self._orientation = self._start_orientation.copy()
        return self.end()
