"""The physical gimbal in 3D: three nested rings, the airplane on the inner one, the rotation
axes, and at lock the lost direction.

Meshes are built once; a pose moves item transforms only (``state.gimbal.scene`` says where).
The mouse: drag a ring to turn its angle, drag the airplane to turn it with the arcball (the
angles follow), drag elsewhere to orbit the camera. Without OpenGL the lab shows
``QtNoOpenGL`` here instead.
"""

from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import QRectF, Qt, Signal
from PySide6.QtGui import QColor, QFont, QFontMetricsF, QPainter, QPen
from PySide6.QtWidgets import QVBoxLayout, QWidget

from state import i18n
from state.camera import Camera
from state.gimbal.document import RING_RADII, RING_TUBE, Gimbal
from state.gimbal.interaction import ObjectDrag, RingDrag, pick
from state.gimbal.scene import build_scene
from state.i18n import tr
from transforms import meshes
from widgets import style
from widgets.common.binding import subscribe
from widgets.common.gl_view import QtGLView, QtNoOpenGL, opengl_available

i18n.register(
    {
        "Gimbal": "Kardanův závěs",
        "Drag a ring to turn its angle, drag the airplane to turn it freely (the angles "
        "follow), drag elsewhere to orbit the view.": "Táhněte prstencem pro změnu jeho "
        "úhlu, letadlem pro volné otáčení (úhly ho sledují), jinde pro otáčení pohledu.",
        "GIMBAL LOCK": "ZÁMEK KARDANU",
        "lost": "ztracená",
        "outer": "vnější",
        "middle": "prostřední",
        "inner": "vnitřní",
    }
)

GREEK = ("α", "β", "γ")
LOCK_COLOR = style.COLORS["highlight"]
LOST_COLOR = "#c2185b"
AIRPLANE_COLOR = (0.86, 0.86, 0.82, 1.0)
PRIMES = ("", "′", "″")


def axis_color(letter: str) -> str:
    return style.COLORS[f"frame_{letter.lower()}"]


def default_camera() -> Camera:
    # From in front, to the right and above, a little closer than the isometric preset: the
    # three rings, the airplane's nose and wings and all three arrows are apart.
    from transforms import quaternion as Q
    from transforms.euler import euler_to_matrix

    r = euler_to_matrix("ZXZ", [math.radians(62), math.radians(66), 0.0])
    return Camera(orientation=tuple(Q.from_matrix(r).tolist()), distance=6.4)


def _ring_mesh(ring: int) -> meshes.Mesh:
    r = RING_RADII[ring]
    knob = meshes.sphere(RING_TUBE * 2.1, 12, 6)
    parts = [(meshes.ring(r, RING_TUBE, 96, 12), "ring", None)]
    for p in ((r, 0, 0), (-r, 0, 0), (0, r, 0), (0, -r, 0)):
        m = np.eye(4)
        m[:3, 3] = p
        parts.append((knob.transformed(m), "ring", None))
    return meshes.combine(parts, name=f"ring {ring}")


def _axle_segments(ring: int) -> np.ndarray:
    """In the ring's own frame: the shafts to the ring it carries (or to the airplane)."""
    r = RING_RADII[ring]
    inner = RING_RADII[ring + 1] if ring < 2 else 0.12
    return np.array([[0, r, 0], [0, inner, 0], [0, -r, 0], [0, -inner, 0]], dtype=np.float32)


class QtGimbalGLView(QtGLView):
    """The GL view with the gimbal's items and its own mouse handling (rings, airplane)."""

    pose_dragged = Signal()

    def __init__(self, document: Gimbal, parent=None):
        super().__init__(default_camera(), parent)
        self.doc = document
        self.setObjectName("gimbalGL")
        self._drag_tool = None
        self._lock_state = None
        self._sequence = None
        self.add_grid(8.0, 0.5)
        self.add_axes(2.5)
        import pyqtgraph.opengl as gl

        self.ring_items = []
        self.axle_items = []
        for k in range(3):
            item = self.add_mesh(_ring_mesh(k), (0.5, 0.5, 0.5, 1.0), edges=True)
            self.ring_items.append(item)
            axle = gl.GLLinePlotItem(
                parentItem=item,
                pos=_axle_segments(k),
                mode="lines",
                width=3.0,
                color=(0.45, 0.45, 0.5, 1.0),
                antialias=True,
            )
            self.axle_items.append(axle)
        self.stand = gl.GLLinePlotItem(
            pos=np.zeros((4, 3), dtype=np.float32),
            mode="lines",
            width=5.0,
            color=(0.45, 0.45, 0.5, 1.0),
            antialias=True,
        )
        self.addItem(self.stand)
        self.airplane = self.add_mesh(meshes.airplane(), AIRPLANE_COLOR, edges=True)
        # An exercise's target orientation, see-through (shown only while a step asks for one).
        self.target = self.add_mesh(meshes.airplane(), (0.3, 0.55, 0.95, 0.35), edges=False)
        self.target.setVisible(False)
        arrow = meshes.arrow(1.0, 0.012, 0.09, 0.035)
        self.axis_items = [
            self.add_mesh(arrow, (0.5, 0.5, 0.5, 1.0), edges=False) for _ in range(3)
        ]
        self.lost_item = self.add_mesh(arrow, LOST_COLOR, edges=False)
        self.labels = self.add_labels([], pixel_size=14)
        self.setToolTip(
            tr(
                "Drag a ring to turn its angle, drag the airplane to turn it freely (the angles "
                "follow), drag elsewhere to orbit the view."
            )
        )
        self.setMouseTracking(True)
        self.set_overlay(self._draw_labels_overlay)
        subscribe(
            self,
            [
                (document.pose_changed, self._on_pose_change),
                (document.settings_changed, self._on_settings_change),
            ],
        )
        self.refresh()

    # -- drawing --

    def refresh(self) -> None:
        d = self.doc.derived()
        scene = build_scene(d)
        if self._sequence != self.doc.sequence:
            self._sequence = self.doc.sequence
            self.stand.setData(pos=scene.stand.astype(np.float32))
            self._lock_state = None  # the colours depend on the sequence too
        for item, m in zip(self.ring_items, scene.rings):
            item.set_matrix(m)
        self.airplane.set_matrix(scene.airplane)
        show_axes = self.doc.settings.show_axes
        for item, m in zip(self.axis_items, scene.axes):
            item.set_matrix(m)
            item.setVisible(show_axes)
        locked = d.locked
        self.lost_item.set_matrix(scene.lost)
        self.lost_item.setVisible(locked)
        state = (locked, self.doc.sequence)
        if state != self._lock_state:
            self._lock_state = state
            for k, item in enumerate(self.ring_items):
                hot = locked and k != 1
                item.set_color(LOCK_COLOR if hot else axis_color(scene.axis_letters[k]))
            for k, item in enumerate(self.axis_items):
                item.set_color(axis_color(scene.axis_letters[k]))
        labels = []
        if self.doc.settings.show_labels:
            decimals = self.doc.settings.decimals
            for k in range(3):
                i = d.intrinsic[1][k]
                value = math.degrees(self.doc.angles[i])
                text = f"{GREEK[i]} = {value:.{decimals}f}°".replace("-", "−")
                color = LOCK_COLOR if (locked and k != 1) else axis_color(scene.axis_letters[k])
                labels.append((scene.ring_label_points[k], text, QColor(color).darker(115)))
            if show_axes:
                for k in range(3):
                    name = scene.axis_letters[k].lower() + PRIMES[k]
                    labels.append(
                        (scene.axis_label_points[k], name, axis_color(scene.axis_letters[k]))
                    )
            if locked:
                labels.append((scene.lost_label_point, tr("lost"), LOST_COLOR))
        self.labels.set_labels(labels)
        self.update()

    def set_target(self, matrix) -> None:
        """Show the see-through target airplane at this 4x4 pose, or hide it (None)."""
        if matrix is None:
            self.target.setVisible(False)
        else:
            self.target.set_matrix(matrix)
            self.target.setVisible(True)
        self.update()

    def _draw_labels_overlay(self, painter: QPainter, size) -> None:
        d = self.doc.derived()
        if not d.locked:
            return
        font = QFont(self.font())
        font.setBold(True)
        font.setPixelSize(16)
        painter.setFont(font)
        text = tr("GIMBAL LOCK")
        fm = QFontMetricsF(font)
        w, h = fm.horizontalAdvance(text) + 20, fm.height() + 10
        box = QRectF(10, 10, w, h)
        painter.setPen(QPen(QColor(LOCK_COLOR), 2))
        back = QColor(LOCK_COLOR)
        back.setAlpha(40)
        painter.setBrush(back)
        painter.drawRoundedRect(box, 5, 5)
        painter.setPen(QColor(LOCK_COLOR).darker(130))
        painter.drawText(box, Qt.AlignmentFlag.AlignCenter, text)

    def _on_pose_change(self, old, new) -> None:
        self.refresh()

    def _on_settings_change(self, old, new) -> None:
        self._lock_state = None
        self.refresh()

    # -- the mouse --

    def _size(self):
        return max(self.width(), 1), max(self.height(), 1)

    def mousePressEvent(self, ev):  # noqa: N802
        plain = not ev.modifiers() & (
            Qt.KeyboardModifier.ShiftModifier | Qt.KeyboardModifier.ControlModifier
        )
        if ev.button() == Qt.MouseButton.LeftButton and plain:
            pos = ev.position()
            d = self.doc.derived()
            hit = pick(d, self.camera, *self._size(), pos.x(), pos.y())
            if hit is not None:
                if hit[0] == "ring":
                    self._drag_tool = RingDrag(
                        d, hit[1], self.camera, *self._size(), pos.x(), pos.y()
                    )
                else:
                    self._drag_tool = ObjectDrag(
                        d.quaternion, self.camera, *self._size(), pos.x(), pos.y()
                    )
                self._drag_start = self.doc.pose
                self.doc.end_drag()
                ev.accept()
                return
        super().mousePressEvent(ev)

    def mouseMoveEvent(self, ev):  # noqa: N802
        tool = self._drag_tool
        if tool is None:
            if not ev.buttons():
                pos = ev.position()
                hit = pick(self.doc.derived(), self.camera, *self._size(), pos.x(), pos.y())
                shape = Qt.CursorShape.OpenHandCursor if hit else Qt.CursorShape.ArrowCursor
                if self.cursor().shape() != shape:
                    self.setCursor(shape)
            super().mouseMoveEvent(ev)
            return
        if not ev.buttons() & Qt.MouseButton.LeftButton:
            self._finish_drag()
            return
        pos = ev.position()
        self._apply(tool, pos.x(), pos.y())
        ev.accept()

    def _apply(self, tool, x, y) -> None:
        # The document's signal redraws this view with every other one.
        if isinstance(tool, RingDrag):
            self.doc.set_angle(tool.angle_index, tool.move(x, y), merge_key=("ring drag", id(tool)))
        else:
            self.doc.set_orientation(tool.move(x, y), merge_key=("airplane drag", id(tool)))
        self.pose_dragged.emit()

    def mouseReleaseEvent(self, ev):  # noqa: N802
        if self._drag_tool is not None and ev.button() == Qt.MouseButton.LeftButton:
            pos = ev.position()
            self._apply(self._drag_tool, pos.x(), pos.y())
            self._finish_drag()
            ev.accept()
            return
        super().mouseReleaseEvent(ev)

    def _finish_drag(self) -> None:
        self._drag_tool = None
        self.doc.end_drag()

    def keyPressEvent(self, ev):  # noqa: N802
        if ev.key() == Qt.Key.Key_Escape and self._drag_tool is not None:
            tool, self._drag_tool = self._drag_tool, None
            start = self._drag_start
            key = ("ring drag" if isinstance(tool, RingDrag) else "airplane drag", id(tool))
            self.doc.set_pose(start.sequence, start.angles, merge_key=key)
            self.doc.end_drag()
            ev.accept()
            return
        super().keyPressEvent(ev)


class QtGimbalView(QWidget):
    """The lab's 3D panel (objectName ``gimbalView``): the GL view, or why there is none."""

    def __init__(self, document: Gimbal, parent=None):
        super().__init__(parent)
        self.setObjectName("gimbalView")
        self.setAccessibleName(tr("Gimbal"))
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        ok, reason = opengl_available()
        self.gl: QtGimbalGLView | None = None
        if ok:
            self.gl = QtGimbalGLView(document, self)
            layout.addWidget(self.gl)
        else:
            layout.addWidget(QtNoOpenGL(reason, self))

    def shortcut_rows(self) -> list[tuple[str, str]]:
        return self.gl.shortcut_rows() if self.gl is not None else []
