"""Small pictograms of the transformation blocks, drawn with QPainter.

No image files: the icons are drawn from the widget's QPalette, so they stay legible
in light and dark themes, and they are drawn at two resolutions so high-DPI screens
get sharp lines. Every drawing works in a 32 x 32 box; the painter scales it.
"""

from __future__ import annotations

import math

from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import (
    QBrush,
    QColor,
    QFont,
    QIcon,
    QPainter,
    QPainterPath,
    QPalette,
    QPen,
    QPixmap,
    QPolygonF,
    QTransform,
)
from PySide6.QtWidgets import QApplication

from widgets.style import COLORS, is_dark

ICON_KEYS = (
    "T",
    "R",
    "Rp",
    "S",
    "Sh",
    "RefX",
    "RefY",
    "Ref",
    "M",
    "Rx",
    "Ry",
    "Rz",
    "R3",
    "ShX",
    "ShY",
    "ShZ",
    "Q",
    "E",
)

_cache: dict[tuple, QIcon] = {}


def icon_key(block) -> str:
    """The pictogram for a block: rotation about a point and the two axis mirrors get their own."""
    kind = block.kind
    if kind == "R":
        if block.dim == 2:
            return "Rp" if len(block.params) == 3 else "R"
        return "R3"
    if kind == "Ref" and block.params:
        degrees = math.degrees(block.params[0]) % 180.0
        if math.isclose(degrees, 0.0, abs_tol=1e-9) or math.isclose(degrees, 180.0, abs_tol=1e-9):
            return "RefX"
        if math.isclose(degrees, 90.0, abs_tol=1e-9):
            return "RefY"
        return "Ref"
    return kind if kind in ICON_KEYS else "M"


def block_icon(key: str, palette: QPalette | None = None, enabled: bool = True) -> QIcon:
    """A QIcon for ``key`` (see ICON_KEYS; unknown keys get the matrix grid)."""
    if palette is None:
        app = QApplication.instance()
        palette = app.palette() if app is not None else QPalette()
    fg = QColor(palette.color(QPalette.ColorRole.Text))
    dark = is_dark(palette)
    cache_key = (key, enabled, fg.rgba(), dark)
    icon = _cache.get(cache_key)
    if icon is None:
        icon = QIcon()
        for size in (32, 64):
            icon.addPixmap(_pixmap(key, size, fg, enabled))
        _cache[cache_key] = icon
    return icon


def _pixmap(key: str, size: int, fg: QColor, enabled: bool) -> QPixmap:
    pixmap = QPixmap(size, size)
    pixmap.fill(Qt.GlobalColor.transparent)
    accent = QColor(COLORS["shape"])
    ghost = QColor(COLORS["ghost"])
    point = QColor(COLORS["highlight"])
    if not enabled:
        # A disabled block is left out of the product: draw it as a faint outline.
        grey = QColor(COLORS["ghost"])
        grey.setAlpha(150)
        fg = accent = point = grey
        ghost = QColor(grey)
        ghost.setAlpha(90)
    painter = QPainter(pixmap)
    painter.setRenderHint(QPainter.RenderHint.Antialiasing)
    painter.scale(size / 32.0, size / 32.0)
    _DRAW.get(key, _draw_matrix)(_Pens(painter, fg, accent, ghost, point, enabled), key)
    painter.end()
    return pixmap


class _Pens:
    def __init__(self, painter, fg: QColor, accent: QColor, ghost: QColor, point: QColor, enabled):
        self.p = painter
        self.fg = fg
        self.accent = accent
        self.ghost = ghost
        self.point = point
        self.enabled = enabled

    def frame(self, i: int) -> QColor:
        if not self.enabled:
            return self.accent
        return QColor(COLORS[("frame_x", "frame_y", "frame_z")[i]])

    def pen(self, color: QColor, width: float = 2.0, dashed: bool = False) -> QPen:
        pen = QPen(color, width)
        pen.setCapStyle(Qt.PenCapStyle.RoundCap)
        pen.setJoinStyle(Qt.PenJoinStyle.RoundJoin)
        if dashed:
            pen.setStyle(Qt.PenStyle.DashLine)
            pen.setDashPattern([2.0, 1.5])
        return pen

    def ghost_shape(self, polygon: QPolygonF) -> None:
        self.p.setPen(self.pen(self.ghost, 1.4, dashed=True))
        self.p.setBrush(Qt.BrushStyle.NoBrush)
        self.p.drawPolygon(polygon)

    def solid_shape(self, polygon: QPolygonF) -> None:
        fill = QColor(self.accent)
        fill.setAlpha(70)
        self.p.setPen(self.pen(self.accent, 2.0))
        self.p.setBrush(QBrush(fill))
        self.p.drawPolygon(polygon)

    def arrow(self, a: QPointF, b: QPointF, color: QColor | None = None, head: float = 5.0) -> None:
        color = color or self.fg
        self.p.setPen(self.pen(color, 2.0))
        self.p.drawLine(a, b)
        self.arrow_head(b, math.atan2(b.y() - a.y(), b.x() - a.x()), color, head)

    def arrow_head(self, tip: QPointF, direction: float, color: QColor, head: float = 5.0) -> None:
        left = direction + math.radians(150)
        right = direction - math.radians(150)
        poly = QPolygonF(
            [
                tip,
                QPointF(tip.x() + head * math.cos(left), tip.y() + head * math.sin(left)),
                QPointF(tip.x() + head * math.cos(right), tip.y() + head * math.sin(right)),
            ]
        )
        self.p.setPen(self.pen(color, 1.0))
        self.p.setBrush(QBrush(color))
        self.p.drawPolygon(poly)

    def arc(self, center: QPointF, radius: float, start_deg: float, span_deg: float) -> None:
        """A counter-clockwise arc (mathematical sense, y up) ending in an arrow head."""
        rect = QRectF(center.x() - radius, center.y() - radius, 2 * radius, 2 * radius)
        self.p.setPen(self.pen(self.fg, 2.0))
        self.p.setBrush(Qt.BrushStyle.NoBrush)
        path = QPainterPath()
        path.arcMoveTo(rect, start_deg)
        path.arcTo(rect, start_deg, span_deg)
        self.p.drawPath(path)
        end = math.radians(start_deg + span_deg)
        tip = QPointF(center.x() + radius * math.cos(end), center.y() - radius * math.sin(end))
        # Screen y points down, so the tangent of a counter-clockwise arc is (-sin, -cos).
        self.arrow_head(tip, math.atan2(-math.cos(end), -math.sin(end)), self.fg)

    def dot(self, c: QPointF, color: QColor, r: float = 2.2) -> None:
        self.p.setPen(Qt.PenStyle.NoPen)
        self.p.setBrush(QBrush(color))
        self.p.drawEllipse(c, r, r)

    def letter(self, text: str, rect: QRectF, color: QColor | None = None, px: int = 11) -> None:
        font = QFont(self.p.font())
        font.setPixelSize(px)
        font.setBold(True)
        self.p.setFont(font)
        self.p.setPen(self.pen(color or self.fg, 1.0))
        self.p.drawText(rect, Qt.AlignmentFlag.AlignCenter, text)


def _square(x: float, y: float, w: float, h: float | None = None) -> QPolygonF:
    h = w if h is None else h
    return QPolygonF([QPointF(x, y), QPointF(x + w, y), QPointF(x + w, y + h), QPointF(x, y + h)])


def _draw_translate(d: _Pens, key: str) -> None:
    d.ghost_shape(_square(3, 18, 11))
    d.solid_shape(_square(18, 3, 11))
    d.arrow(QPointF(9, 23), QPointF(21, 11))


def _draw_rotate(d: _Pens, key: str) -> None:
    center = QPointF(16, 16)
    d.ghost_shape(_square(16, 10, 10, 6))
    d.p.save()
    d.p.translate(center)
    d.p.rotate(-90)
    d.p.translate(-center)
    d.solid_shape(_square(16, 10, 10, 6))
    d.p.restore()
    d.arc(center, 12, 10, 250)
    d.dot(center, d.fg)


def _draw_rotate_about_point(d: _Pens, key: str) -> None:
    # Origin axes in the corner, the rotation centre P elsewhere: "about a point, not the origin".
    d.p.setPen(d.pen(d.ghost, 1.2))
    d.p.drawLine(QPointF(2, 30), QPointF(12, 30))
    d.p.drawLine(QPointF(2, 30), QPointF(2, 20))
    center = QPointF(18, 14)
    d.arc(center, 10, 200, 250)
    d.dot(center, d.point, 3.0)
    d.letter("P", QRectF(20, 15, 12, 12), d.point, 9)


def _draw_scale(d: _Pens, key: str) -> None:
    d.solid_shape(_square(4, 6, 22))
    d.ghost_shape(_square(4, 18, 10))
    d.arrow(QPointF(10, 22), QPointF(22, 10), d.fg, 4.5)


def _draw_shear(d: _Pens, key: str) -> None:
    d.ghost_shape(_square(4, 9, 16, 18))
    d.solid_shape(QPolygonF([QPointF(4, 27), QPointF(20, 27), QPointF(29, 9), QPointF(13, 9)]))


def _letter_f() -> QPainterPath:
    path = QPainterPath()
    path.moveTo(0, 10)
    path.lineTo(0, 0)
    path.lineTo(6, 0)
    path.moveTo(0, 4.5)
    path.lineTo(4.5, 4.5)
    return path


def _draw_mirror(d: _Pens, key: str) -> None:
    center = QPointF(16, 16)
    if key == "RefX":
        angle = 0.0
    elif key == "RefY":
        angle = 90.0
    else:
        angle = 30.0
    # The mirror line through the centre; screen y is down, so the angle is negated.
    rad = math.radians(angle)
    dx, dy = 15 * math.cos(rad), -15 * math.sin(rad)
    d.p.setPen(d.pen(d.fg, 1.3, dashed=True))
    d.p.drawLine(QPointF(16 - dx, 16 - dy), QPointF(16 + dx, 16 + dy))

    f = _letter_f()
    # Place the F on one side of the line, then reflect it about the line for its image.
    normal = (-math.sin(rad), -math.cos(rad))  # screen-space unit normal pointing "above" the line
    place = QTransform()
    place.translate(center.x() + 7 * normal[0] - 3, center.y() + 7 * normal[1] - 5)
    reflect = QTransform()
    reflect.translate(center.x(), center.y())
    reflect.rotate(-angle)
    reflect.scale(1, -1)
    reflect.rotate(angle)
    reflect.translate(-center.x(), -center.y())
    d.p.setBrush(Qt.BrushStyle.NoBrush)
    d.p.setPen(d.pen(d.accent, 2.2))
    d.p.drawPath(place.map(f))
    d.p.setPen(d.pen(d.ghost, 2.0))
    d.p.drawPath((place * reflect).map(f))


def _draw_matrix(d: _Pens, key: str) -> None:
    d.p.setPen(d.pen(d.fg, 1.8))
    d.p.setBrush(Qt.BrushStyle.NoBrush)
    for x, s in ((4, 1), (28, -1)):
        d.p.drawPolyline(
            QPolygonF(
                [QPointF(x + 3 * s, 4), QPointF(x, 4), QPointF(x, 28), QPointF(x + 3 * s, 28)]
            )
        )
    for r in range(3):
        for c in range(3):
            color = d.ghost if r == 2 else d.accent
            d.p.setPen(Qt.PenStyle.NoPen)
            d.p.setBrush(QBrush(color))
            d.p.drawRoundedRect(QRectF(8.5 + 5.5 * c, 7.5 + 6 * r, 4, 4), 1, 1)


def _draw_axis_rotation(d: _Pens, key: str) -> None:
    center = QPointF(13, 17)
    d.p.setPen(d.pen(d.ghost, 1.4, dashed=True))
    d.p.drawLine(QPointF(13, 31), QPointF(13, 3))
    d.p.setBrush(Qt.BrushStyle.NoBrush)
    d.arc(center, 9, 200, 260)
    label = {"Rx": "x", "Ry": "y", "Rz": "z"}.get(key, "")
    if label:
        d.letter(label, QRectF(20, 18, 12, 13), d.accent, 12)
    else:
        d.dot(QPointF(13, 5), d.accent, 2.5)


def _draw_shear3d(d: _Pens, key: str) -> None:
    d.ghost_shape(_square(3, 10, 13, 15))
    d.solid_shape(QPolygonF([QPointF(3, 25), QPointF(16, 25), QPointF(22, 10), QPointF(9, 10)]))
    d.letter(key[-1].lower(), QRectF(20, 18, 12, 13), d.accent, 12)


def _draw_quaternion(d: _Pens, key: str) -> None:
    d.p.setPen(d.pen(d.fg, 1.6))
    d.p.setBrush(Qt.BrushStyle.NoBrush)
    d.p.drawEllipse(QPointF(16, 16), 13, 13)
    d.letter("q", QRectF(4, 3, 24, 24), d.accent, 18)


def _draw_euler(d: _Pens, key: str) -> None:
    d.p.setBrush(Qt.BrushStyle.NoBrush)
    for color, rx, ry in ((d.frame(0), 13, 13), (d.frame(1), 13, 5), (d.frame(2), 5, 13)):
        d.p.setPen(d.pen(color, 1.8))
        d.p.drawEllipse(QPointF(16, 16), rx, ry)


_DRAW = {
    "T": _draw_translate,
    "R": _draw_rotate,
    "Rp": _draw_rotate_about_point,
    "S": _draw_scale,
    "Sh": _draw_shear,
    "RefX": _draw_mirror,
    "RefY": _draw_mirror,
    "Ref": _draw_mirror,
    "M": _draw_matrix,
    "Rx": _draw_axis_rotation,
    "Ry": _draw_axis_rotation,
    "Rz": _draw_axis_rotation,
    "R3": _draw_axis_rotation,
    "ShX": _draw_shear3d,
    "ShY": _draw_shear3d,
    "ShZ": _draw_shear3d,
    "Q": _draw_quaternion,
    "E": _draw_euler,
}
