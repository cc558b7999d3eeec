"""The physical gimbal in 3D: three nested rings, the airplane on the inner one, the rotation
axes, and at lock the lost direction.

Meshes are built once; a pose moves item transforms only (``state.gimbal.scene`` says where).
The mouse: drag a ring to turn its angle, drag the airplane to turn it with the arcball (the
angles follow), drag elsewhere to orbit the camera. Without OpenGL the lab shows
``QtNoOpenGL`` here instead.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from PySide6.QtCore import QPointF, QRectF, Qt, Signal
from PySide6.QtGui import QColor, QFont, QFontMetricsF, QPainter, QPen
from PySide6.QtWidgets import QVBoxLayout, QWidget

from state.camera import Camera
from state.gimbal.document import RING_RADII, RING_TUBE, Gimbal, degrees_text
from state.gimbal.interaction import ObjectDrag, RingDrag, pick
from state.gimbal.scene import (
    LEADER_PIXELS,
    STAND,
    WORLD_AXIS_LENGTH,
    keep_out_points,
    leader_end,
    place_labels,
)
from state.i18n import tr
from transforms import meshes
from widgets import style
from widgets.common.binding import subscribe
from widgets.common.gl_view import QtGLView, QtNoOpenGL, opengl_available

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
    # The pivots' knobs are outlined by their shading alone: their meridians would be noise
    # (and three quarters of the ring's lines to draw).
    knob = dataclasses.replace(meshes.sphere(RING_TUBE * 2.1, 12, 6), edges=np.zeros((0, 2)))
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
    """The GL view with the gimbal's items and its own mouse handling (rings, airplane).

    Items (each costs about half a millisecond a frame on software OpenGL, so they are few):
    the grid, the world axes, three rings carrying their axles (the outer one its stand too)
    as line sets, the airplane, the see-through target, and one arrow mesh drawn at four
    poses (the three rotation axes and the lost direction). The angle labels, the axis names
    and the lock banner are painted over the scene in one QPainter.
    """

    pose_dragged = Signal()

    def __init__(self, document: Gimbal, parent=None):
        super().__init__(default_camera(), parent)
        self.doc = document
        self.setObjectName("gimbalGL")
        self._drag_tool = None
        self._held: tuple[int, ...] = ()  # angles an exercise keeps: their rings do not turn
        self._lock_state = None
        self._labels: list = []  # (world anchor, text, colour, leader?) for the overlay
        self._label_cache = None
        self._label_font = QFont(self.font())
        self._label_font.setPixelSize(14)
        self._label_font.setBold(True)
        self._label_metrics = QFontMetricsF(self._label_font)
        self._label_sizes: dict[str, tuple[float, float]] = {}
        self.add_grid(8.0, 0.5)
        self.add_axes(WORLD_AXIS_LENGTH)
        self._world_axis_points = np.eye(3) * WORLD_AXIS_LENGTH * 1.1
        self._label_offsets = None  # each label's last place relative to its anchor
        self._label_offsets_for = None

        self.ring_items = []
        for k in range(3):
            item = self.add_mesh(_ring_mesh(k), (0.5, 0.5, 0.5, 1.0), edges=True)
            item.add_lines(_axle_segments(k), (0.45, 0.45, 0.5, 1.0), width=3.0)
            self.ring_items.append(item)
        self.ring_items[0].add_lines(STAND, (0.45, 0.45, 0.5, 1.0), width=5.0)
        self.airplane = self.add_mesh(meshes.airplane(), AIRPLANE_COLOR, edges=True)
        # An exercise's target orientation, see-through (shown only while a step asks for one).
        self.target = self.add_mesh(meshes.airplane(), (0.3, 0.55, 0.95, 0.35), edges=False)
        self.target.setVisible(False)
        self.arrows = self.add_mesh(
            meshes.arrow(1.0, 0.016, 0.085, 0.045), (0.5, 0.5, 0.5, 1.0), edges=False
        )
        self.setToolTip(
            tr(
                "Drag a ring to turn its angle, drag the airplane to turn it freely (the angles "
                "follow), drag elsewhere to orbit the view."
            )
        )
        self.setMouseTracking(True)
        self.set_overlay(self._paint_overlay_labels)
        subscribe(
            self,
            [
                (document.pose_changed, self._on_pose_change),
                (document.settings_changed, self._on_settings_change),
            ],
        )
        self.refresh()

    # -- drawing --

    @property
    def lost_shown(self) -> bool:
        """Whether the lost-direction arrow is drawn (at lock)."""
        return self._lost_shown

    def refresh(self) -> None:
        d = self.doc.derived()
        scene = d.scene
        for item, m in zip(self.ring_items, scene.rings):
            item.set_matrix(m)
        self.airplane.set_matrix(scene.airplane)
        locked = d.locked
        state = (locked, self.doc.sequence)
        if self._lock_state is None or state[1] != self._lock_state[1]:
            self._label_offsets = None  # new rings: the labels find new places
        if state != self._lock_state:
            self._lock_state = state
            for k, item in enumerate(self.ring_items):
                hot = locked and k != 1
                item.set_color(LOCK_COLOR if hot else axis_color(scene.axis_letters[k]))
        settings = self.doc.settings
        arrows = []
        if settings.show_axes:
            arrows = [(m, axis_color(scene.axis_letters[k])) for k, m in enumerate(scene.axes)]
        if locked:
            arrows.append((scene.lost, LOST_COLOR))
        self._lost_shown = locked
        self.arrows.set_instances(arrows)
        labels = []
        if settings.show_labels:
            decimals = settings.decimals
            for k in range(3):
                i = d.intrinsic[1][k]
                text = f"{GREEK[i]} = {degrees_text(self.doc.angles[i], decimals)}°"
                color = LOCK_COLOR if (locked and k != 1) else axis_color(scene.axis_letters[k])
                labels.append((scene.ring_label_points[k], text, QColor(color).darker(115), True))
            if settings.show_axes:
                # The outer ring turns about a world axis, which the world's own label names
                # (a second "z" beside it was a duplicate, or covered it).
                for k in (1, 2):
                    name = scene.axis_letters[k].lower() + PRIMES[k]
                    color = QColor(axis_color(scene.axis_letters[k]))
                    labels.append((scene.axis_label_points[k], name, color, False))
            if locked:
                labels.append((scene.lost_label_point, tr("lost"), QColor(LOST_COLOR), False))
        self._labels = labels
        self._label_cache = None
        self.update()

    def hold(self, angles) -> None:
        """The written angles (0, 1, 2) an exercise keeps: dragging their rings or the
        airplane orbits the camera instead."""
        self._held = tuple(angles)

    def set_target(self, matrix) -> None:
        """Show the see-through target airplane at this 4x4 pose, or hide it (None)."""
        if matrix is None:
            self.target.setVisible(False)
        else:
            self.target.set_matrix(matrix)
            self.target.setVisible(True)
        self.update()

    def label_boxes(self) -> list[tuple[str, QRectF, np.ndarray, bool]]:
        """(text, box in pixels, its anchor in pixels, whether a leader line joins them) of
        every label painted now, in the order of ``_labels``.

        ``state.gimbal.scene.place_labels`` puts them: the angle labels first, each pushed
        outward from its ring until it covers no ring, no arrow and no other label; then the
        axis names beyond their arrows' tips, the same way.
        """
        w, h = max(self.width(), 1), max(self.height(), 1)
        key = (self.camera, w, h)
        if self._label_cache is not None and self._label_cache[0] == key:
            return self._label_cache[1]
        out = []
        if self._labels:
            d = self.doc.derived()
            cam = self.camera
            n = len(self._labels)
            world = keep_out_points(d.scene, arrows=self.doc.settings.show_axes)
            # One projection for everything: the anchors, the centre, the world axes' names
            # and the points the labels keep clear of.
            pix = cam.project(
                np.concatenate(
                    [
                        np.array([p for p, *_ in self._labels]),
                        np.zeros((1, 3)),
                        self._world_axis_points,
                        world,
                    ]
                ),
                w,
                h,
            )
            anchors, centre = pix[:n], pix[n]
            names, keep_out = pix[n + 1 : n + 4], pix[n + 4 :]
            obstacles = [(x - 7, y - 9, x + 7, y + 9) for x, y in names]
            if d.locked:
                obstacles.append(self._banner_rect().getCoords())
            sizes = [self._label_size(t) for _, t, _, _ in self._labels]
            keep = self._label_offsets
            if keep is None or len(keep) != n or self._label_offsets_for != (w, h):
                keep = None
            leaders = [ring for *_, ring in self._labels]
            boxes = place_labels(
                anchors,
                sizes,
                centre,
                keep_out,
                (w, h),
                obstacles,
                gap=6.0,
                keep=keep,
                leaders=leaders,
            )
            self._label_offsets = boxes[:, :2] - anchors
            self._label_offsets_for = (w, h)
            for (_, text, _, ring), a, b in zip(self._labels, anchors, boxes):
                box = QRectF(b[0], b[1], b[2] - b[0], b[3] - b[1])
                end = leader_end(a, b)
                far = math.hypot(end[0] - a[0], end[1] - a[1]) > LEADER_PIXELS
                out.append((text, box, a, ring or far))
        self._label_cache = (key, out)
        return out

    def _label_size(self, text: str) -> tuple[float, float]:
        size = self._label_sizes.get(text)
        if size is None:
            fm = self._label_metrics
            size = self._label_sizes[text] = (fm.horizontalAdvance(text) + 8.0, fm.height())
            if len(self._label_sizes) > 2048:
                self._label_sizes.clear()
        return size

    def _banner_rect(self) -> QRectF:
        font = self._banner_font()
        fm = QFontMetricsF(font)
        text = tr("GIMBAL LOCK")
        return QRectF(10, 10, fm.horizontalAdvance(text) + 20, fm.height() + 10)

    def _banner_font(self) -> QFont:
        font = QFont(self.font())
        font.setBold(True)
        font.setPixelSize(16)
        return font

    def _paint_overlay_labels(self, painter: QPainter, size) -> None:
        dark = style.is_dark(self.palette())
        back = QColor(26, 26, 30, 190) if dark else QColor(250, 250, 251, 200)
        painter.setFont(self._label_font)
        for (_, text, color, ring), (_, box, anchor, leader) in zip(
            self._labels, self.label_boxes()
        ):
            shown = QColor(color).lighter(150) if dark else color
            painter.setPen(Qt.PenStyle.NoPen)
            painter.setBrush(back)
            painter.drawRoundedRect(box, 4, 4)
            if leader:
                start = QPointF(anchor[0], anchor[1])
                end = QPointF(*leader_end(anchor, box.getCoords()))
                painter.setPen(QPen(shown, 1.2))
                painter.drawLine(start, end)
                if ring:
                    painter.setBrush(shown)
                    painter.drawEllipse(start, 2.5, 2.5)
            painter.setPen(shown)
            painter.drawText(box, Qt.AlignmentFlag.AlignCenter, text)
        if self.doc.derived().locked:
            self._paint_banner(painter)

    def _paint_banner(self, painter: QPainter) -> None:
        painter.setFont(self._banner_font())
        box = self._banner_rect()
        painter.setPen(QPen(QColor(LOCK_COLOR), 2))
        back = QColor(LOCK_COLOR)
        back.setAlpha(40)
        painter.setBrush(back)
        painter.drawRoundedRect(box, 5, 5)
        painter.setPen(QColor(LOCK_COLOR).darker(130))
        painter.drawText(box, Qt.AlignmentFlag.AlignCenter, tr("GIMBAL LOCK"))

    def _on_pose_change(self, old, new) -> None:
        self.refresh()

    def _on_settings_change(self, old, new) -> None:
        if old.lock_tolerance != new.lock_tolerance:
            self._lock_state = None
        if (old.lock_tolerance, old.show_axes, old.show_labels, old.decimals) != (
            new.lock_tolerance,
            new.show_axes,
            new.show_labels,
            new.decimals,
        ):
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
            if hit is not None and self._held:
                # A kept angle's ring stays; turning the airplane would turn it too.
                if hit[0] != "ring" or self.doc.angle_of_ring(hit[1]) in self._held:
                    hit = None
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
