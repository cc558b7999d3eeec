"""A row of the lab's object, side by side, each turned by its own matrix: the calculator's q,
−q and the slide's R(q), or the interpolation's four methods.

Seen from the front of the row along −z (x right, y up, as the arcball sees the object). Each
slot can carry a faint sphere and a path on it (the interpolation draws where each object's
nose goes); all spheres are one line item and all paths another, so the scene costs a few
GL items whatever the number of slots. Titles are drawn in the overlay.
"""

from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import QRectF, Qt
from PySide6.QtGui import QColor, QFont, QFontMetricsF

from state.camera import Camera
from transforms import arcball as A
from widgets import style
from widgets.common.gl_view import QtGLView, gl
from widgets.quaternion.arcball_view import object_mesh

FOV = math.radians(30.0)
SPACING = 2.2  # between the slots' centres
SLOT_RADIUS = 1.0  # the room one object needs around its centre
# The sphere each path lies on passes through the airplane's nose tip, so the nose traces it.
PATH_RADIUS = 0.82


class QtObjectRow(QtGLView):
    """``count`` copies of the object in a row; ``set_matrix(i, M)`` turns copy i."""

    def __init__(
        self, count: int, colors, titles=(), *, spheres: bool = False, titles_over=True, parent=None
    ):
        self.count = count
        self.vertical = False  # a column in a tall view, else a row
        self._titles_over = titles_over
        super().__init__(self._camera_for(400, 300), parent)
        self.titles = list(titles) or [""] * count
        self.notes = [""] * count
        self._colors = list(colors)
        self._object = "airplane"
        self._items: dict[str, list] = {}
        self._rotations = [np.eye(3) for _ in range(count)]
        self._matrices = [self._slot(i) for i in range(count)]
        self._raw_paths: tuple = ((), 10)
        for name in ("airplane", "letter_f"):
            mesh = object_mesh(name)
            self._items[name] = [
                self.add_mesh(mesh, self.shown_color(i), matrix=self._slot(i)) for i in range(count)
            ]
            for item in self._items[name]:
                item.setVisible(name == self._object)
        self._spheres = None
        self._paths = None
        if spheres:
            self._spheres = gl.GLLinePlotItem(
                pos=self._sphere_lines(), mode="lines", color=self._faint(), width=1.0,
                antialias=True, glOptions="translucent",
            )  # fmt: skip
            self.addItem(self._spheres)
            self._paths = gl.GLLinePlotItem(
                pos=np.zeros((2, 3), dtype=np.float32), mode="lines", width=2.5,
                antialias=True, glOptions="translucent",
            )  # fmt: skip
            self.addItem(self._paths)
        self.setToolTip("")
        if titles_over:  # an animated view has its titles beside it: a QPainter costs a frame
            self.set_overlay(self._paint_titles)

    # -- placement --

    def _half_height(self, width: int, height: int, vertical: bool) -> float:
        """Half the height of the world the view must show for ``vertical`` or a row."""
        aspect = max(width, 1) / max(height, 1)
        along = 0.5 * (self.count - 1) * SPACING + SLOT_RADIUS
        across = SLOT_RADIUS * 1.3  # room for a title under each object
        if vertical:
            half_w, half_h = across, along + 0.7 * SLOT_RADIUS
        else:
            half_w, half_h = along, across
        return max(half_h, half_w / aspect)

    def _camera_for(self, width: int, height: int) -> Camera:
        half = self._half_height(width, height, self.vertical)
        distance = half / math.tan(0.5 * FOV) + SLOT_RADIUS
        return Camera(orientation=(1.0, 0.0, 0.0, 0.0), distance=distance, fov=FOV)

    def _wants_column(self, w: int, h: int) -> bool:
        """A column where it shows the objects larger than a row does (the calculator's
        three airplanes in a view taller than wide), else a row."""
        if self.count < 2:
            return False
        if not self._titles_over:  # titles in a strip under the view: a row, unless very tall
            return h > 1.6 * w
        return self._half_height(w, h, True) < 0.95 * self._half_height(w, h, False)

    def centre(self, i: int) -> np.ndarray:
        offset = (i - 0.5 * (self.count - 1)) * SPACING
        if self.vertical:
            return np.array([0.0, -offset * 1.08 + 0.12 * SLOT_RADIUS, 0.0])
        return np.array([offset, 0.12 * SLOT_RADIUS, 0.0])

    def _slot(self, i: int, m3=None) -> np.ndarray:
        m = np.eye(4)
        if m3 is not None:
            m[:3, :3] = m3
        m[:3, 3] = self.centre(i)
        return m

    def resizeGL(self, w, h):  # noqa: N802 - Qt override
        vertical = self._wants_column(self.width(), self.height())
        if vertical != self.vertical:
            self.vertical = vertical
            for i in range(self.count):
                self._matrices[i] = self._slot(i, self._rotations[i])
                for items in self._items.values():
                    items[i].set_matrix(self._matrices[i])
            if self._spheres is not None:
                self._spheres.setData(pos=self._sphere_lines())
                self.set_paths(*self._raw_paths)
        self.set_camera(self._camera_for(w, h))
        super().resizeGL(w, h)

    # -- what is shown --

    def set_object(self, name: str) -> None:
        if name == self._object:
            return
        for item in self._items[self._object]:
            item.setVisible(False)
        self._object = name
        for i, item in enumerate(self._items[name]):
            item.setVisible(True)
            item.set_matrix(self._matrices[i])
        self.update()

    def set_matrix(self, i: int, m3) -> None:
        """Turn copy i by the 3x3 ``m3`` (None: keep it, e.g. where a method has no value)."""
        if m3 is None:
            return
        self._rotations[i] = np.asarray(m3, dtype=np.float64)
        self._matrices[i] = self._slot(i, m3)
        self._items[self._object][i].set_matrix(self._matrices[i])
        self.update()

    def matrix(self, i: int) -> np.ndarray:
        return self._matrices[i].copy()

    def item(self, i: int):
        return self._items[self._object][i]

    def set_paths(self, paths, marks_every: int = 10) -> None:
        """A path per slot on its sphere (arrays (N, 3) of unit-ish directions, NaN gaps), in
        the slot's colour, with a tick every ``marks_every`` samples to show the speed."""
        if self._paths is None:
            return
        self._raw_paths = (tuple(paths), marks_every)
        segs, cols = [], []
        for i, path in enumerate(paths):
            p = np.asarray(path, dtype=np.float64) * PATH_RADIUS + self.centre(i)
            color = np.array(self._colors[i], dtype=np.float32)
            ok = np.all(np.isfinite(p), axis=1)
            for a, b, good in zip(p[:-1], p[1:], ok[:-1] & ok[1:]):
                if good:
                    segs += [a, b]
                    cols += [color, color]
            for k in range(0, len(p), marks_every):
                if ok[k]:
                    tick = 0.035 * SLOT_RADIUS
                    for d in (
                        np.array([tick, 0, 0]),
                        np.array([0, tick, 0]),
                        np.array([0, 0, tick]),
                    ):
                        segs += [p[k] - d, p[k] + d]
                        cols += [color, color]
        if not segs:
            segs, cols = [np.zeros(3), np.zeros(3)], [np.zeros(4)] * 2
        self._paths.setData(
            pos=np.array(segs, dtype=np.float32), color=np.array(cols, dtype=np.float32)
        )
        self.update()

    def _faint(self):
        return (0.8, 0.8, 0.84, 0.22) if style.is_dark(self.palette()) else (0.2, 0.2, 0.3, 0.18)

    def _sphere_lines(self) -> np.ndarray:
        segs = []
        for i in range(self.count):
            for axis in np.eye(3):
                pts = A.great_circle(axis, 73) * PATH_RADIUS + self.centre(i)
                for a, b in zip(pts[:-1], pts[1:]):
                    segs += [a, b]
        return np.array(segs, dtype=np.float32)

    def _apply_palette(self) -> None:
        super()._apply_palette()
        if getattr(self, "_spheres", None) is not None:
            self._spheres.setData(color=self._faint())
        for items in getattr(self, "_items", {}).values():
            for i, item in enumerate(items):
                item.set_color(self.shown_color(i))

    def shown_color(self, i: int) -> tuple[float, float, float, float]:
        """Object i's colour as drawn: on the dark background a third lighter, so that the
        shaded blue, purple and red stand out from it as they do on the light one."""
        r, g, b, a = self._colors[i]
        if style.is_dark(self.palette()):
            r, g, b = (c + (1.0 - c) * 0.35 for c in (r, g, b))
        return (r, g, b, a)

    # -- titles --

    def _paint_titles(self, painter, size) -> None:
        w = size.width()
        dark = style.is_dark(self.palette())
        ink = QColor(230, 230, 235) if dark else QColor(40, 40, 48)
        font = QFont(painter.font())
        font.setBold(True)
        small = QFont(painter.font())
        metrics = QFontMetricsF(font)
        for i in range(self.count):
            base = self.centre(i) - np.array([0.0, 1.2 * SLOT_RADIUS, 0.0])
            x, y = self.project(base)
            width = w if self.vertical else w / self.count
            painter.setFont(font)
            color = QColor.fromRgbF(*self._colors[i][:3])
            painter.setPen(color.lighter(130) if dark else color.darker(115))
            rect = QRectF(x - width / 2, y, width, metrics.height() + 2)
            painter.drawText(rect, Qt.AlignmentFlag.AlignHCenter, self.titles[i])
            if self.notes[i]:
                painter.setFont(small)
                painter.setPen(ink)
                rect2 = QRectF(x - width / 2, y + metrics.height() + 2, width, 3 * metrics.height())
                painter.drawText(
                    rect2, Qt.AlignmentFlag.AlignHCenter | Qt.TextFlag.TextWordWrap, self.notes[i]
                )
