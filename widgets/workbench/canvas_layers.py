"""The canvas' scene items: one per kind of thing (polygons, arrows, dots, labels), each
painting all its pieces in one ``paint()`` call, in device pixels (so arrowheads and labels
keep their size when the student zooms)."""

from __future__ import annotations

import functools
import math

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import (
    QBrush,
    QColor,
    QFont,
    QFontMetricsF,
    QPainter,
    QPen,
    QPolygonF,
)

from state.formatting import format_number


def label_number(x: float, decimals: int, exact: bool) -> str:
    """One coordinate for a label: exact forms where simple, no trailing zeros (2.5, not 2.500)."""
    text = format_number(float(x), decimals, exact)
    if "." in text and text.lstrip("-").replace(".", "").isdigit():
        text = text.rstrip("0").rstrip(".")
    return "0" if text == "-0" else text


Z_INTERMEDIATE = 10
Z_GHOST = 20
Z_TARGET = 25  # under the shape: a shape on target covers the dashed outline
Z_SHAPE = 30
Z_FRAME = 40
Z_POINTS = 50
Z_LABELS = 60
Z_HOVER = 70
HIT_RADIUS_PX = 9.0
FIT_MARGIN = 0.12
# Content half the view (in both directions) or smaller is refitted after an edit, a drag
# or Play, unless the student has panned or zoomed. A fit leaves the content at
# 1/(1 + 2·margin) ≈ 0.8 of the view, so a few degrees of a slider never zoom, but a scale
# dragged up and back, a translation undone or a full turn played do.
REFIT_SMALL = 0.5
# The view never reaches past ±MAX_COORD: T(1e300, 0) would otherwise give a range whose
# ticks and pixel mapping lose every digit. What lies beyond stays off screen.
MAX_COORD = 1e12
MERGE_POLL_MS = 150  # while a drag's undo step is open, look this often whether it ended
COINCIDE_PX = 6.0  # a transformed vertex this close to its original shares one label


def quiet(method):
    """Run ``method`` with numpy's floating-point warnings off: a stack like S(1e300) S(1e300)
    overflows to inf, which the canvas then leaves undrawn; the console stays clean."""

    @functools.wraps(method)
    def wrapper(*args, **kwargs):
        with np.errstate(all="ignore"):
            return method(*args, **kwargs)

    return wrapper


def clamped(rect: QRectF) -> QRectF:
    """``rect`` cut to ±MAX_COORD on both axes (it always contains the origin)."""
    lim = MAX_COORD
    x0 = min(max(rect.left(), -lim), lim)
    x1 = min(max(rect.right(), -lim), lim)
    y0 = min(max(rect.top(), -lim), lim)
    y1 = min(max(rect.bottom(), -lim), lim)
    return QRectF(QPointF(x0, y0), QPointF(x1, y1))


def merge_open(undo_stack) -> bool:
    """Whether the undo stack is still merging a run of changes (a drag not yet released)."""
    return bool(undo_stack.merge_open)


def finite_rows(items, n: int = 2) -> list:
    """The entries whose first ``n`` values are finite numbers (NaN or inf cannot be drawn)."""
    return [it for it in items if all(math.isfinite(v) for v in it[:n])]


def css_color(text: str) -> QColor:
    """A colour from style.COLORS: ``#RRGGBBAA`` is the web's order, Qt reads ``#AARRGGBB``."""
    if len(text) == 9 and text.startswith("#"):
        color = QColor(text[:7])
        color.setAlpha(int(text[7:], 16))
        return color
    return QColor(text)


def pixel_pen(color: QColor, width: float = 1.5, dash: bool = False) -> QPen:
    pen = QPen(color, width)  # layers paint in device pixels, so the width is in pixels
    pen.setJoinStyle(Qt.PenJoinStyle.RoundJoin)
    pen.setCapStyle(Qt.PenCapStyle.RoundCap)
    if dash:
        pen.setStyle(Qt.PenStyle.CustomDashLine)
        pen.setDashPattern([4.0, 3.0])
    return pen


def faded(color: QColor, alpha: int) -> QColor:
    c = QColor(color)
    c.setAlpha(max(0, min(255, alpha)))
    return c


def qpolygon(verts: np.ndarray) -> QPolygonF:
    """A QPolygonF filled through its memory: a hundred shapes cost microseconds, not a loop."""
    poly = pg.functions.create_qpolygonf(len(verts))
    if len(verts):
        pg.functions.ndarray_from_qpolygonf(poly)[:] = verts
    return poly


def rect_of(points: np.ndarray) -> QRectF | None:
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    pts = pts[np.all(np.isfinite(pts), axis=1)]
    if len(pts) == 0:
        return None
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    return QRectF(QPointF(lo[0], lo[1]), QPointF(hi[0], hi[1]))


# ---- scene items: one per kind of thing, each painting all its pieces at once -------------


class Layer(pg.GraphicsObject):
    """Base of the batched items: a data-space rectangle grown by a margin in pixels."""

    pad_px = 4.0

    def __init__(self, z: float) -> None:
        super().__init__()
        self.setZValue(z)
        self._data_rect = QRectF()
        self._pixel = None  # (width, height) of one device pixel in data units, cached
        self._empty = True

    def _set_extent(self, points: np.ndarray | None) -> None:
        self.prepareGeometryChange()
        rect = None if points is None else rect_of(points)
        self._empty = rect is None
        self._data_rect = rect if rect is not None else QRectF()
        self.update()

    def _pixel_size(self) -> tuple[float, float]:
        if self._pixel is None:
            w, h = self.pixelWidth(), self.pixelHeight()
            if not (w > 0 and h > 0):
                return 0.0, 0.0  # not shown yet: no cache, ask again next time
            self._pixel = (w, h)
        return self._pixel

    def viewTransformChanged(self) -> None:
        super().viewTransformChanged()
        self._pixel = None
        # The margin is in pixels, so a zoom changes the rectangle in data units.
        self.prepareGeometryChange()

    def boundingRect(self) -> QRectF:
        if self._empty:
            return QRectF()
        pw, ph = self._pixel_size()
        return self._data_rect.adjusted(
            -self.pad_px * pw, -self.pad_px * ph, self.pad_px * pw, self.pad_px * ph
        )


class PolygonLayer(Layer):
    """Polygons, each with its own pen and brush.

    The corners are mapped to device pixels once per paint and drawn with an identity
    transform: Qt's raster engine fills and strokes several times faster that way than
    through a scaling world transform with cosmetic pens (measured: 2.9 ms against 7.2 ms
    for the benchmark's scene).
    """

    def __init__(self, z: float, antialias: bool = True) -> None:
        super().__init__(z)
        self._entries: list[tuple[QPolygonF, QPen, QBrush]] = []
        self.antialias = antialias
        self.fill_antialias = antialias
        self.polygons: list[np.ndarray] = []
        self.tags: list[tuple[float, float, str, QColor]] = []
        self._tag_font = QFont()
        self._tag_font.setPointSizeF(max(7.0, self._tag_font.pointSizeF() * 0.85))

    def set_tags(self, tags) -> None:
        """Small texts at data points (the step number at each intermediate shape)."""
        self.tags = finite_rows(tags)
        self.update()

    def set_polygons(self, polygons, pens, brushes) -> None:
        self.polygons = [np.array(p, dtype=float).reshape(-1, 2) for p in polygons]
        stacked = np.vstack(self.polygons) if self.polygons else None
        drawn = zip(self.polygons, pens, brushes)
        if stacked is not None and not np.isfinite(stacked).all():
            # A corner at inf (S(1e300) twice) has no place on screen: skip that polygon.
            drawn = [e for e in drawn if np.isfinite(e[0]).all()]
        self._entries = [(qpolygon(p), pen, brush) for p, pen, brush in drawn]
        self._set_extent(stacked)

    def paint(self, painter: QPainter, option, widget=None) -> None:
        t = painter.transform()
        painter.save()
        painter.resetTransform()
        mapped = [t.map(poly) for poly, _, _ in self._entries]
        if self.fill_antialias == self.antialias:
            painter.setRenderHint(QPainter.RenderHint.Antialiasing, self.antialias)
            for poly, (_, pen, brush) in zip(mapped, self._entries):
                painter.setPen(pen)
                painter.setBrush(brush)
                painter.drawPolygon(poly)
        else:
            # Fills first without antialiasing (the costly part for many translucent
            # polygons), then smooth outlines on top, which hide the jagged fill edges.
            painter.setRenderHint(QPainter.RenderHint.Antialiasing, self.fill_antialias)
            painter.setPen(Qt.PenStyle.NoPen)
            for poly, (_, _, brush) in zip(mapped, self._entries):
                painter.setBrush(brush)
                painter.drawPolygon(poly)
            painter.setRenderHint(QPainter.RenderHint.Antialiasing, self.antialias)
            painter.setBrush(Qt.BrushStyle.NoBrush)
            for poly, (_, pen, _) in zip(mapped, self._entries):
                painter.setPen(pen)
                painter.drawPolygon(poly)
        if self.tags:
            painter.setFont(self._tag_font)
            for x, y, text, color in self.tags:
                p = t.map(QPointF(x, y))
                painter.setPen(QPen(color))
                painter.drawText(
                    QRectF(p.x() - 30, p.y() - 9, 60, 18), Qt.AlignmentFlag.AlignCenter, text
                )
        painter.restore()


class ArrowLayer(Layer):
    """Arrows whose shafts end exactly at the data point; heads a fixed size in pixels."""

    pad_px = 12.0
    head_px = 11.0

    def __init__(self, z: float) -> None:
        super().__init__(z)
        self.arrows: list[tuple[float, float, float, float, QColor, float, bool]] = []

    def set_arrows(self, arrows) -> None:
        self.arrows = finite_rows(arrows, 4)
        pts = [(a[0], a[1]) for a in self.arrows] + [(a[2], a[3]) for a in self.arrows]
        self._set_extent(np.array(pts, dtype=float) if pts else None)

    def paint(self, painter: QPainter, option, widget=None) -> None:
        t = painter.transform()
        painter.save()
        painter.resetTransform()
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        for x0, y0, x1, y1, color, width, dash in self.arrows:
            p0 = t.map(QPointF(x0, y0))
            p1 = t.map(QPointF(x1, y1))
            dx, dy = p1.x() - p0.x(), p1.y() - p0.y()
            length = math.hypot(dx, dy)
            pen = QPen(color, width)
            pen.setCapStyle(Qt.PenCapStyle.FlatCap)
            if dash:
                pen.setStyle(Qt.PenStyle.DashLine)
            painter.setPen(pen)
            if length < 1.0:
                continue
            ux, uy = dx / length, dy / length
            head = min(self.head_px, 0.45 * length)
            # The shaft stops inside the head, so a thick line never pokes past the tip.
            base = QPointF(p1.x() - ux * head * 0.8, p1.y() - uy * head * 0.8)
            painter.drawLine(p0, base)
            nx, ny = -uy, ux
            half = head * 0.42
            back = QPointF(p1.x() - ux * head, p1.y() - uy * head)
            painter.setPen(Qt.PenStyle.NoPen)
            painter.setBrush(QBrush(color))
            painter.drawPolygon(
                QPolygonF(
                    [
                        p1,
                        QPointF(back.x() + nx * half, back.y() + ny * half),
                        QPointF(back.x() - nx * half, back.y() - ny * half),
                    ]
                )
            )
            painter.setBrush(Qt.BrushStyle.NoBrush)
        painter.restore()


class DotLayer(Layer):
    """Round markers of a fixed pixel size: vertices, points, origins."""

    pad_px = 8.0

    def __init__(self, z: float) -> None:
        super().__init__(z)
        self.dots: list[tuple[float, float, QColor, float, bool]] = []

    def set_dots(self, dots) -> None:
        self.dots = finite_rows(dots)
        self._set_extent(np.array([(d[0], d[1]) for d in self.dots]) if self.dots else None)

    def paint(self, painter: QPainter, option, widget=None) -> None:
        t = painter.transform()
        painter.save()
        painter.resetTransform()
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        for x, y, color, radius, filled in self.dots:
            p = t.map(QPointF(x, y))
            painter.setPen(QPen(color, 1.5))
            painter.setBrush(QBrush(color) if filled else Qt.BrushStyle.NoBrush)
            painter.drawEllipse(p, radius, radius)
        painter.restore()


# The directions a label tries, turned from its own outward one (radians), nearest first.
_TURNS = (0.0, 0.6, -0.6, 1.2, -1.2, 1.9, -1.9, math.pi)


def _moved_inside(rect: QRectF, bounds: QRectF | None) -> QRectF:
    """``rect`` shifted the least so that it lies inside ``bounds`` (as far as it fits)."""
    if bounds is None:
        return rect
    dx = max(0.0, bounds.left() - rect.left()) - max(0.0, rect.right() - bounds.right())
    dy = max(0.0, bounds.top() - rect.top()) - max(0.0, rect.bottom() - bounds.bottom())
    return rect.translated(dx, dy)


class LabelLayer(Layer):
    """Text next to data points, pushed outwards along a direction given in data units."""

    pad_px = 70.0

    def __init__(self, z: float, boxed: bool = False) -> None:
        super().__init__(z)
        self.labels: list[tuple[float, float, str, QColor, float, float]] = []
        self.pairs: list[tuple[int, int, str]] = []
        self._boxed = boxed
        self._font = QFont()
        self._font.setPointSizeF(max(8.0, self._font.pointSizeF() * 0.95))
        self._metrics = QFontMetricsF(self._font)
        self.box_brush = QBrush(QColor(255, 255, 220))
        self.box_pen = QPen(QColor(0, 0, 0, 120))

    def set_labels(self, labels, pairs=()) -> None:
        """``labels``: (x, y, text, colour, dx, dy). ``pairs``: (i, j, text): when labels i and
        j land within a few pixels of each other, ``text`` is drawn at i instead of both
        (the transformed vertex A' on top of the original A reads "A = A'"); a ``text`` of
        None keeps label i as it is and leaves j out."""
        labels = list(labels)
        self.labels = finite_rows(labels)
        if len(self.labels) != len(labels):
            pairs = ()  # the indices no longer match; a vertex at inf has no neighbour anyway
        self.pairs = list(pairs)
        self._set_extent(np.array([(lb[0], lb[1]) for lb in self.labels]) if self.labels else None)

    def placed(self, t=None, bounds: QRectF | None = None) -> list[tuple[QRectF, str, QColor]]:
        """(text box in device pixels, text, colour) of every label as painted with the item's
        device transform ``t`` (by default the one of the view it is shown in).

        Each label goes beyond its point in its outward direction; where that box would cover
        a label placed before it or leave ``bounds`` (by default the view's own rectangle), the
        next of a few turned directions is tried, and a box still outside is moved in: a label
        is never clipped at the view's edge nor drawn over another where there is room."""
        if t is None:
            t = self.deviceTransform_()  # pyqtgraph's: None until the view is shown
            if t is None:
                return []
        if bounds is None:
            bounds = self._view_bounds()
        fm = self._metrics
        mapped = [t.map(QPointF(x, y)) for x, y, *_ in self.labels]
        texts = [lb[2] for lb in self.labels]
        skip = set()
        for i, j, text in self.pairs:
            a, b = mapped[i], mapped[j]
            if math.hypot(a.x() - b.x(), a.y() - b.y()) <= COINCIDE_PX:
                if text is not None:  # None: label i says it already
                    texts[i] = text
                skip.add(j)
        out: list[tuple[QRectF, str, QColor]] = []
        taken: list[QRectF] = []
        for index, (x, y, _, color, dx, dy) in enumerate(self.labels):
            if index in skip:
                continue
            text = texts[index]
            p = mapped[index]
            q = t.map(QPointF(x + dx, y + dy))
            ux, uy = q.x() - p.x(), q.y() - p.y()
            n = math.hypot(ux, uy)
            ux, uy = (ux / n, uy / n) if n > 1e-9 else (0.7, -0.7)
            w, h = fm.horizontalAdvance(text), fm.height()
            boxes = []
            for turn in _TURNS:
                c, s = math.cos(turn), math.sin(turn)
                vx, vy = ux * c - uy * s, ux * s + uy * c
                # Centre of the text box 10 px beyond the point, in that direction.
                cx = p.x() + vx * (10 + w / 2)
                cy = p.y() + vy * (8 + h / 2)
                boxes.append(QRectF(cx - w / 2, cy - h / 2, w, h))
            free = [b for b in boxes if not any(b.intersects(o) for o in taken)]
            inside = [b for b in free if bounds is None or bounds.contains(b)]
            rect = inside[0] if inside else _moved_inside((free or boxes)[0], bounds)
            taken.append(rect)
            out.append((rect, text, color))
        return out

    def _view_bounds(self) -> QRectF | None:
        """The view's rectangle in device pixels, less a small margin; None before it is
        shown."""
        vb = self.getViewBox()
        if vb is None:
            return None
        rect = vb.mapRectToDevice(vb.boundingRect())
        if rect is None or rect.width() < 40 or rect.height() < 30:
            return None
        return rect.adjusted(2, 2, -2, -2)

    def paint(self, painter: QPainter, option, widget=None) -> None:
        t = painter.transform()
        painter.save()
        painter.resetTransform()
        painter.setFont(self._font)
        painter.setRenderHint(QPainter.RenderHint.TextAntialiasing, True)
        for rect, text, color in self.placed(t):
            if self._boxed:
                painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
                painter.setPen(self.box_pen)
                painter.setBrush(self.box_brush)
                painter.drawRoundedRect(rect.adjusted(-4, -2, 4, 2), 3, 3)
            painter.setPen(QPen(color))
            painter.drawText(rect, Qt.AlignmentFlag.AlignCenter, text)
        painter.restore()


class CanvasViewBox(pg.ViewBox):
    """A ViewBox that offers drags to the canvas first (vertex drags), then pans."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self.drag_handler = None

    def mouseDragEvent(self, ev, axis=None) -> None:
        if self.drag_handler is not None and self.drag_handler(ev):
            return
        super().mouseDragEvent(ev, axis)


# ---- the canvas ---------------------------------------------------------------------------
