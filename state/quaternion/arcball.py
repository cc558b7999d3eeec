"""The arcball lab's interaction, without Qt: mouse pixels in, the object's orientation out.

Shoemake's arcball (``transforms.arcball``) turns the object, not the camera. The arcball view
looks at the object along −z with x to the right and y up, so the arcball's sphere coordinates
are the world's and every quaternion the readout shows is in the same axes as the object's.

A drag is one undo step (a merge key per drag; a drag back to where it started leaves none).
With a constraint (Shift in the view) the drag turns about one axis only: of the view's x, y, z
(or the object's own axes), the one whose great circle passes nearest the press point
(Shoemake's rule). The comparison trackball replays every mouse move on a naive trackball,
rotating about the screen axis perpendicular to the move; it is view state, like the drag.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from itertools import count

import numpy as np

from state.events import Signal
from state.i18n import tr_ctx
from transforms import arcball as A
from transforms import quaternion as Q
from transforms.errors import TransformError

VIEW_AXES = np.eye(3)
_drag_numbers = count(1)


@dataclass(frozen=True, eq=False)
class DragInfo:
    """The drag in progress, for the overlay and the readout."""

    p0: np.ndarray  # the press point on the sphere (constrained when an axis is used)
    p1: np.ndarray  # the current point on the sphere
    quaternion: np.ndarray  # q = [p0·p1, p0×p1]
    start: np.ndarray  # the orientation when the drag began
    axis: np.ndarray | None  # the constraint axis, or None
    axis_index: int | None  # 0, 1, 2 for x, y, z of the constraint frame
    trackball_start: np.ndarray | None  # the trackball's orientation when the drag began

    @property
    def arc_angle(self) -> float:
        """θ, the angle between p0 and p1 on the sphere (radians)."""
        return 2.0 * math.atan2(
            float(np.linalg.norm(self.p0 - self.p1)), float(np.linalg.norm(self.p0 + self.p1))
        )

    @property
    def rotation_angle(self) -> float:
        """The angle the object turns: 2θ (radians, 0..2π)."""
        return 2.0 * self.arc_angle

    @property
    def rotation_axis(self) -> np.ndarray | None:
        """The unit axis p0×p1/|p0×p1| (None while p0 = p1 or they are opposite)."""
        c = np.cross(self.p0, self.p1)
        n = float(np.linalg.norm(c))
        return None if n < 1e-12 else c / n


class ArcballSession:
    """The arcball view's drags on one ``QuaternionDocument``."""

    def __init__(self, document, width: float = 400.0, height: float = 400.0) -> None:
        self.document = document
        self.drag_changed = Signal()  # a drag began, moved, ended or was cancelled
        self.trackball_changed = Signal()
        self._arcball = A.Arcball(width, height, document.orientation)
        self._drag: DragInfo | None = None
        self._merge_key = None
        self._last_pixel: tuple[float, float] | None = None
        self._trackball = document.orientation
        self._moving = False
        document.orientation_changed.connect(self._on_orientation_change)

    # -- the view's size --

    @property
    def size(self) -> tuple[float, float]:
        return self._arcball.size

    def resize(self, width: float, height: float) -> None:
        self._arcball.resize(width, height)

    # -- what the views show --

    @property
    def drag(self) -> DragInfo | None:
        return self._drag

    @property
    def dragging(self) -> bool:
        return self._drag is not None

    @property
    def trackball(self) -> np.ndarray:
        """The naive trackball's orientation (the comparison)."""
        return self._trackball.copy()

    def reset_trackball(self) -> None:
        """Put the trackball back on the arcball's orientation."""
        self._set_trackball(self.document.orientation)

    def trackball_difference(self) -> float:
        """The angle (radians) between the trackball's and the arcball's orientation."""
        d = Q.qmul(self._trackball, Q.conjugate(self.document.orientation))
        return Q.to_axis_angle(d)[1]

    def constraint_axes(self) -> np.ndarray:
        """The three axes a constrained drag may turn about (rows): the view's, or the
        object's own (the columns of its rotation matrix)."""
        if self.document.settings.constraint_frame == "object":
            return Q.to_matrix(self.document.orientation).T.copy()
        return VIEW_AXES.copy()

    def nearest_axis(self, x: float, y: float) -> int:
        """The constraint axis a drag starting at pixel (x, y) would use."""
        w, h = self.size
        return A.nearest_axis(A.map_to_sphere(x, y, w, h), self.constraint_axes())

    def sphere_point(self, x: float, y: float) -> np.ndarray:
        w, h = self.size
        return A.map_to_sphere(x, y, w, h)

    # -- the mouse --

    def press(self, x: float, y: float, constrained: bool = False) -> None:
        if self._drag is not None:
            self.cancel()
        axes = self.constraint_axes()
        index = self.nearest_axis(x, y) if constrained else None
        axis = None if index is None else axes[index]
        self._arcball.orientation = self.document.orientation
        self._arcball.axis = axis
        self._arcball.begin(x, y)
        self._merge_key = ("arcball", next(_drag_numbers))
        self._last_pixel = (float(x), float(y))
        p0 = self._arcball.point(x, y)
        self._drag = DragInfo(
            p0=p0,
            p1=p0,
            quaternion=Q.identity(),
            start=self.document.orientation,
            axis=None if axis is None else axis.copy(),
            axis_index=index,
            trackball_start=self._trackball.copy(),
        )
        self.drag_changed.emit()

    def move(self, x: float, y: float) -> None:
        if self._drag is None:
            return
        try:
            orientation = self._arcball.drag(x, y)
        except TransformError:
            return  # a pixel the arcball cannot use (NaN from a broken event): ignore it
        p1 = self._arcball.point(x, y)
        if self.document.settings.compare_trackball:
            self._step_trackball(x, y)
        else:
            self._last_pixel = (float(x), float(y))
        self._drag = DragInfo(
            p0=self._drag.p0,
            p1=p1,
            quaternion=self._arcball.drag_quaternion,
            start=self._drag.start,
            axis=self._drag.axis,
            axis_index=self._drag.axis_index,
            trackball_start=self._drag.trackball_start,
        )
        self._moving = True
        try:
            self.document.set_orientation(
                orientation, tr_ctx("undo", "Drag arcball"), self._merge_key
            )
        finally:
            self._moving = False
        self.drag_changed.emit()

    def release(self, x: float | None = None, y: float | None = None) -> None:
        if self._drag is None:
            return
        if x is not None and y is not None:
            self.move(x, y)
        self._arcball.end()
        self._drag = None
        self._last_pixel = None
        self.document.undo_stack.end_merge()
        self.drag_changed.emit()

    def cancel(self) -> None:
        """Escape: back to the orientations the drag started from."""
        if self._drag is None:
            return
        start, tb = self._drag.start, self._drag.trackball_start
        self._arcball.cancel()
        self._drag = None
        self._last_pixel = None
        self._moving = True
        try:
            self.document.set_orientation(start, tr_ctx("undo", "Drag arcball"), self._merge_key)
        finally:
            self._moving = False
        self.document.undo_stack.end_merge()
        if tb is not None:
            self._set_trackball(tb)
        self.drag_changed.emit()

    # -- the comparison trackball --

    def _step_trackball(self, x: float, y: float) -> None:
        if self._last_pixel is None:
            self._last_pixel = (float(x), float(y))
            return
        w, h = self.size
        x0, y0 = self._last_pixel
        self._last_pixel = (float(x), float(y))
        step = A.trackball_quaternion(x0, y0, x, y, w, h)
        self._set_trackball(Q.normalize(Q.qmul(step, self._trackball)))

    def _set_trackball(self, q) -> None:
        q = Q.normalize(q)
        if np.array_equal(q, self._trackball):
            return
        self._trackball = q
        self.trackball_changed.emit()

    def _on_orientation_change(self) -> None:
        # Undo, a lesson step or a typed orientation moves the arcball: the trackball follows,
        # so the comparison starts again from the same place. The drag's own moves do not.
        if not self._moving and self._drag is None:
            self._set_trackball(self.document.orientation)


@dataclass(frozen=True, eq=False)
class Readout:
    """Every number of the arcball's readout."""

    orientation: np.ndarray  # accumulated (w, x, y, z)
    axis: np.ndarray
    angle: float  # radians, 0..π
    matrix: np.ndarray  # 3x3, column vectors
    drag: DragInfo | None
    dot: float | None  # p0·p1 = cos θ
    cross: np.ndarray | None  # p0×p1 = n·sin θ
    trackball: np.ndarray | None  # the trackball's orientation, when comparing
    trackball_difference: float | None  # radians between the two objects


def readout(session: ArcballSession) -> Readout:
    doc = session.document
    q = doc.orientation
    axis, angle = Q.to_axis_angle(q)
    drag = session.drag
    compare = doc.settings.compare_trackball
    return Readout(
        orientation=q,
        axis=axis,
        angle=angle,
        matrix=Q.to_matrix(q),
        drag=drag,
        dot=None if drag is None else float(drag.p0 @ drag.p1),
        cross=None if drag is None else np.cross(drag.p0, drag.p1),
        trackball=session.trackball if compare else None,
        trackball_difference=session.trackball_difference() if compare else None,
    )
