"""The arcball view: the object inside Shoemake's arcball circle, turned by dragging it.

The camera never moves: it looks down −z with x to the right and y up, so the arcball's sphere
coordinates are the world's (``state.quaternion.arcball``). The circle is drawn over the 3D
scene with radius half the view's smaller side; while dragging, the two points on the sphere
and the arc between them, and (dashed) where the drag takes p0: twice the arc. With Shift the
drag is constrained to one axis and the three constraint circles are drawn.

The mouse is turned into ``ArcballSession`` calls; the object follows the document.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from PySide6.QtCore import QEvent, Qt
from PySide6.QtGui import QColor, QPalette

from state.camera import Camera
from state.i18n import tr, tr_ctx
from state.quaternion.arcball import ArcballSession
from transforms import arcball as A
from transforms import meshes
from transforms import quaternion as Q
from widgets import style
from widgets.common.binding import subscribe
from widgets.common.gl_view import QtGLView

#: The camera: identity orientation (looking down −z, x right, y up); the object's bounding
#: sphere fills about three quarters of the arcball circle.
FOV = math.radians(30.0)
SPHERE_RADIUS = 1.15
TURN_STEP = math.radians(15.0)
ARC_SAMPLES = 41


@functools.cache
def object_mesh(name: str) -> meshes.Mesh:
    """The lab's object centred on the origin (it turns about its middle); built once."""
    mesh = meshes.airplane() if name == "airplane" else meshes.letter_f()
    lo, hi = mesh.bounds()
    centre = 0.5 * (lo + hi)
    t = np.eye(4)
    t[:3, 3] = -centre
    return mesh.transformed(t)


def object_color() -> tuple[float, float, float, float]:
    c = QColor(style.COLORS["shape"])
    return (c.redF(), c.greenF(), c.blueF(), 1.0)


def camera_for(width: int, height: int) -> Camera:
    """The fixed camera, at the distance that puts SPHERE_RADIUS on the arcball circle."""
    aspect = max(width, 1) / max(height, 1)
    distance = SPHERE_RADIUS / (math.tan(0.5 * FOV) * min(1.0, aspect))
    return Camera(orientation=(1.0, 0.0, 0.0, 0.0), distance=distance, fov=FOV)


class QtObjectView(QtGLView):
    """A GL view of the lab's object(s) with the fixed camera and no camera interaction."""

    def __init__(self, parent=None) -> None:
        super().__init__(camera_for(400, 400), parent)
        self._items: dict[str, object] = {}
        self._shown = "airplane"
        self._matrix = np.eye(4)
        for name in ("airplane", "letter_f"):
            item = self.add_mesh(object_mesh(name), object_color())
            item.setVisible(name == self._shown)
            self._items[name] = item
        self.setToolTip("")

    def set_object(self, name: str) -> None:
        if name == self._shown:
            return
        self._items[self._shown].setVisible(False)
        self._shown = name
        self._items[name].setVisible(True)
        self._items[name].set_matrix(self._matrix)
        self.update()

    def set_rotation(self, rotation) -> None:
        """Turn the object by a 3x3 matrix (need not be a rotation) about its centre."""
        m = np.eye(4)
        m[:3, :3] = rotation
        self._matrix = m
        self._items[self._shown].set_matrix(m)
        self.update()

    def item(self):
        return self._items[self._shown]

    def resizeGL(self, w, h):  # noqa: N802 - Qt override
        self.set_camera(camera_for(w, h))
        super().resizeGL(w, h)

    # No orbit, pan or zoom: the object turns, the camera stays.
    def mousePressEvent(self, ev):  # noqa: N802
        ev.ignore()

    def mouseMoveEvent(self, ev):  # noqa: N802
        ev.ignore()

    def mouseReleaseEvent(self, ev):  # noqa: N802
        ev.ignore()

    def wheelEvent(self, ev):  # noqa: N802
        ev.ignore()

    def keyPressEvent(self, ev):  # noqa: N802
        ev.ignore()


def sphere_to_screen(p, width: float, height: float) -> tuple[float, float]:
    """The inverse of ``arcball.map_to_sphere`` on the front half: sphere point → pixel."""
    r = 0.5 * min(width, height)
    return 0.5 * width + r * float(p[0]), 0.5 * height - r * float(p[1])


class QtArcballView(QtObjectView):
    """The arcball: the object inside the circle, turned by the mouse (see the module)."""

    def __init__(self, document, session: ArcballSession, parent=None) -> None:
        super().__init__(parent)
        self.document = document
        self.session = session
        self.setObjectName("arcballView")
        self.setAccessibleName(tr("Arcball"))
        self.setAccessibleDescription(
            tr(
                "Drag inside the circle to turn the object; Shift+drag turns about one axis; "
                "arrows turn by 15°, Home resets, Esc cancels a drag."
            )
        )
        self.setToolTip(self.accessibleDescription())
        self.setMouseTracking(True)
        self._shift = False
        self._focus_frame = False  # focused from the keyboard: the frame says where keys go
        self._hover: tuple[float, float] | None = None
        from widgets.quaternion.screen_lines import QtScreenLines

        self._lines = QtScreenLines(self)
        self._static_key = None
        self._static = (0, 0)
        self.set_object(document.content.object)
        self._on_orientation_change()
        subscribe(
            self,
            [
                (document.orientation_changed, self._on_orientation_change),
                (document.object_changed, self._on_object_change),
                (document.settings_changed, self._on_settings_change),
                (session.drag_changed, self._rebuild_overlay),
            ],
        )
        self._rebuild_overlay()

    # -- following the document --

    def _on_orientation_change(self) -> None:
        self.set_rotation(Q.to_matrix(self.document.content.orientation))

    def _on_object_change(self) -> None:
        self.set_object(self.document.content.object)

    def _on_settings_change(self, *_):
        self._rebuild_overlay()

    def resizeGL(self, w, h):  # noqa: N802
        super().resizeGL(w, h)
        size = (max(self.width(), 1), max(self.height(), 1))
        if self.session.dragging and tuple(self.session.size) != size:
            # The sphere a drag maps the mouse onto is the circle it began on; on a circle of
            # another size the same pixels mean other points. The drag ends where it got to
            # (one undo step) rather than go on with its dots and arc away from the cursor.
            self.session.release()
        self.session.resize(*size)
        self._lines.place(self.camera, self.width(), self.height())
        self._rebuild_overlay()

    def changeEvent(self, ev):  # noqa: N802
        super().changeEvent(ev)
        if ev.type() == QEvent.Type.PaletteChange and hasattr(self, "_lines"):
            self._rebuild_overlay()

    # -- the mouse and the keys --

    def mousePressEvent(self, ev):  # noqa: N802
        if ev.button() != Qt.MouseButton.LeftButton:
            ev.ignore()
            return
        self.setFocus(Qt.FocusReason.MouseFocusReason)
        self.session.resize(max(self.width(), 1), max(self.height(), 1))
        pos = ev.position()
        shift = bool(ev.modifiers() & Qt.KeyboardModifier.ShiftModifier)
        self.session.press(pos.x(), pos.y(), constrained=shift)
        ev.accept()

    def mouseMoveEvent(self, ev):  # noqa: N802
        pos = ev.position()
        if self.session.dragging:
            if not ev.buttons() & Qt.MouseButton.LeftButton:  # the release went elsewhere
                self.session.release()
            else:
                self.session.move(pos.x(), pos.y())
            ev.accept()
            return
        shift = bool(ev.modifiers() & Qt.KeyboardModifier.ShiftModifier)
        if shift or self._shift:
            self._shift = shift
            self._hover = (pos.x(), pos.y())
            self._rebuild_overlay()
        ev.accept()

    def mouseReleaseEvent(self, ev):  # noqa: N802
        if ev.button() == Qt.MouseButton.LeftButton and self.session.dragging:
            pos = ev.position()
            self.session.release(pos.x(), pos.y())
            ev.accept()
            return
        ev.ignore()

    def leaveEvent(self, ev):  # noqa: N802
        self._hover = None
        self._rebuild_overlay()
        super().leaveEvent(ev)

    def focusInEvent(self, ev):  # noqa: N802
        # A click focuses the view too, but the mouse is already there: only the keyboard's
        # focus (Tab, Shift+Tab, a shortcut) shows the frame.
        self._focus_frame = ev.reason() != Qt.FocusReason.MouseFocusReason
        self._rebuild_overlay()
        super().focusInEvent(ev)

    def focusOutEvent(self, ev):  # noqa: N802
        # Shift+Tab leaves with Shift still down: its release goes to the next widget, so
        # the constraint circles would stay until the mouse came back.
        self._focus_frame = False
        self._shift = False
        self._rebuild_overlay()
        super().focusOutEvent(ev)

    def keyPressEvent(self, ev):  # noqa: N802
        key = ev.key()
        if key == Qt.Key.Key_Shift:
            self._shift = True
            self._rebuild_overlay()
        elif key == Qt.Key.Key_Escape and self.session.dragging:
            self.session.cancel()
        elif key in (Qt.Key.Key_Left, Qt.Key.Key_Right, Qt.Key.Key_Up, Qt.Key.Key_Down):
            axis, sign = {
                Qt.Key.Key_Left: ((0, 1, 0), -1),
                Qt.Key.Key_Right: ((0, 1, 0), 1),
                Qt.Key.Key_Up: ((1, 0, 0), -1),
                Qt.Key.Key_Down: ((1, 0, 0), 1),
            }[key]
            if ev.modifiers() & Qt.KeyboardModifier.ShiftModifier and key in (
                Qt.Key.Key_Left,
                Qt.Key.Key_Right,
            ):
                axis = (0, 0, 1)  # Shift+Left/Right: about the axis towards you
                sign = -sign
            step = Q.from_axis_angle(axis, sign * TURN_STEP)
            turned = Q.qmul(step, self.document.orientation)
            self.document.set_orientation(turned, tr_ctx("undo", "Turn object"))
        elif key == Qt.Key.Key_Home:
            self.document.set_orientation(Q.identity(), tr_ctx("undo", "Reset orientation"))
        else:
            ev.ignore()
            return
        ev.accept()

    def keyReleaseEvent(self, ev):  # noqa: N802
        if ev.key() == Qt.Key.Key_Shift:
            self._shift = False
            self._rebuild_overlay()
        ev.ignore()

    def shortcut_rows(self) -> list[tuple[str, str]]:
        return []

    # -- the overlay: lines in pixels, drawn by the GL view itself (see screen_lines) --

    def _rebuild_overlay(self) -> None:
        lines = self._lines
        w, h = max(self.width(), 1), max(self.height(), 1)
        dark = style.is_dark(self.palette())
        ink = (0.9, 0.9, 0.92, 1.0) if dark else (0.16, 0.16, 0.19, 1.0)
        # The circle and the axes change only with the size and the theme: kept, not redrawn.
        key = (w, h, dark)
        if self._static_key != key:
            lines.clear()
            r = 0.5 * min(w, h)
            lines.circle((0.5 * w, 0.5 * h), r - 1.0, (*ink[:3], 0.45), segments=144)
            self._gizmo(lines, w, h)
            self._static = lines.mark()
            self._static_key = key
        else:
            lines.keep(self._static)
        if self._focus_frame and self.hasFocus():
            frame = _rgba(self.palette().color(QPalette.ColorRole.Highlight))
            corners = [(1.5, 1.5), (w - 1.5, 1.5), (w - 1.5, h - 1.5), (1.5, h - 1.5), (1.5, 1.5)]
            lines.polyline(corners, frame, thick=True)
        drag = self.session.drag
        if drag is None and self._shift:
            self._constraints(lines, w, h, highlight=self._hover_axis())
        elif drag is not None and drag.axis is not None:
            self._constraints(lines, w, h, highlight=drag.axis_index, only=True)
        if drag is not None:
            accent = _rgba(style.COLORS["highlight"])
            if self.document.settings.show_double_arc and drag.arc_angle > 1e-6:
                # Where the drag takes p0: the arc continued by the same angle (twice the arc).
                pts = A.arc_points(drag.p0, drag.p1, ARC_SAMPLES, extend=2.0)
                lines.polyline(self._screen(pts, w, h, front_only=True), accent, dashed=7.0)
            if drag.arc_angle > 1e-6:
                pts = A.arc_points(drag.p0, drag.p1, ARC_SAMPLES)
                lines.polyline(self._screen(pts, w, h), accent, thick=True)
            for p, filled in ((drag.p0, False), (drag.p1, True)):
                centre = sphere_to_screen(p, w, h)
                lines.dot(centre, 5.5, ink, fill=accent if filled else (*accent[:3], 0.35))
        lines.show()
        self.update()

    def _screen(self, points, w, h, front_only: bool = False) -> np.ndarray:
        pts = np.asarray(points, dtype=np.float64)
        r = 0.5 * min(w, h)
        out = np.stack([0.5 * w + r * pts[:, 0], 0.5 * h - r * pts[:, 1]], axis=1)
        if front_only:
            out[np.asarray(points)[:, 2] < -1e-9] = np.nan
        return out

    def _hover_axis(self) -> int | None:
        if self._hover is None:
            return None
        try:
            return self.session.nearest_axis(*self._hover)
        except Exception:  # noqa: BLE001 - a hover outside any sensible pixel: no highlight
            return None

    def _constraints(self, lines, w, h, highlight=None, only=False) -> None:
        for i, axis in enumerate(self.session.constraint_axes()):
            if only and i != highlight:
                continue
            color = _rgba(style.COLORS[f"frame_{'xyz'[i]}"])
            if i != highlight:
                color = (*color[:3], 0.5)
            pts = A.great_circle(axis, 97)
            lines.polyline(self._screen(pts, w, h, front_only=True), color, thick=i == highlight)

    def _gizmo(self, lines, w, h) -> None:
        # The axes of the view, which are the world's: x right, y up, z towards the viewer.
        ox, oy, n = 34.0, h - 44.0, 22.0
        x, y, z = (_rgba(style.COLORS[f"frame_{c}"]) for c in "xyz")
        lines.polyline([(ox, oy), (ox + n, oy)], x, thick=True)
        lines.polyline([(ox + n - 5, oy - 4), (ox + n, oy), (ox + n - 5, oy + 4)], x)
        lines.text((ox + n + 4, oy - 4), "x", 8, x)
        lines.polyline([(ox, oy), (ox, oy - n)], y, thick=True)
        lines.polyline([(ox - 4, oy - n + 5), (ox, oy - n), (ox + 4, oy - n + 5)], y)
        lines.text((ox - 3, oy - n - 12), "y", 8, y)
        lines.circle((ox, oy), 4.5, z, segments=20)
        lines.dot((ox, oy), 1.6, z, fill=z)
        lines.text((ox - 20, oy + 8), "z", 8, z)


def _rgba(color) -> tuple[float, float, float, float]:
    c = QColor(color)
    return (c.redF(), c.greenF(), c.blueF(), 1.0)


class QtTrackballView(QtObjectView):
    """The comparison: the object as the naive trackball turns it on the same mouse path."""

    def __init__(self, document, session: ArcballSession, parent=None) -> None:
        super().__init__(parent)
        self.document = document
        self.session = session
        self.setObjectName("trackballView")
        self.setAccessibleName(tr("Naive trackball"))
        self.setToolTip(tr("the same mouse path, rotating about the screen axis across each move"))
        self.set_object(document.content.object)
        self._on_trackball_change()
        subscribe(
            self,
            [
                (session.trackball_changed, self._on_trackball_change),
                (document.object_changed, lambda: self.set_object(document.content.object)),
            ],
        )

    def _on_trackball_change(self) -> None:
        self.set_rotation(Q.to_matrix(self.session.trackball))
