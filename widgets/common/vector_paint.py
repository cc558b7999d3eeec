"""Vector painting with the screen's clipping, for SVG and PDF.

On the screen every widget is clipped to the part of it that shows (Qt's *system clip*: the
viewport of a scroll area, the tab bar of a tab widget); the SVG and PDF paint engines ignore
that clip, and SVG viewers built on QtSvg (SVG Tiny 1.2) ignore ``clip-path`` altogether. So
widgets paint into a :class:`VectorCanvas`, a paint device whose engine does the clipping
itself — the system clip and the painter's clips, in geometry — and hands what is left, already
cut, to the SVG or PDF painter: a primitive inside the clip is forwarded unchanged (text stays
text), one outside it is dropped, and one across its edge is cut (a line at the edge, a filled
path by intersection, text as glyph outlines, a pixmap by its source rectangle). While it
paints, graphics views and their items paint themselves rather than from their pixmap caches,
so that tick labels are text and lines, not screen pixels.
"""

from __future__ import annotations

import logging

from PySide6.QtCore import (
    QPoint,
    QPointF,
    QRect,
    QRectF,
    QSize,
    Qt,
)
from PySide6.QtGui import (
    QBrush,
    QColor,
    QFont,
    QFontMetricsF,
    QPaintDevice,
    QPaintEngine,
    QPainter,
    QPainterPath,
    QPainterPathStroker,
    QPalette,
    QPen,
    QPolygonF,
    QRegion,
    QTransform,
)
from PySide6.QtWidgets import (
    QGraphicsItem,
    QGraphicsView,
    QWidget,
)

_log = logging.getLogger(__name__)

_F = QPaintEngine.PaintEngineFeature
_D = QPaintEngine.DirtyFlag
_MODE = QPaintEngine.PolygonDrawMode
# What QSvgPaintEngine declares: QPainter then hands over paths, text items and pixmaps as they
# are, with the transformation in the state (so forwarded text stays text).
_FEATURES = _F.AllFeatures & ~_F.PerspectiveTransform & ~_F.ConicalGradientFill & ~_F.PorterDuff
_EPS = 1e-3


# ---- clipping in geometry ------------------------------------------------------------------


class _Clip:
    """A clip in the canvas' device coordinates: a path, and the rectangle when it is one."""

    __slots__ = ("path", "rect")

    def __init__(self, path: QPainterPath, rect: QRectF | None = None) -> None:
        self.path = path
        self.rect = rect if rect is not None else _as_rect(path)

    @classmethod
    def of_region(cls, region: QRegion) -> _Clip:
        path = QPainterPath()
        path.addRegion(region)
        rect = QRectF(region.boundingRect()) if region.rectCount() == 1 else None
        return cls(path, rect)

    def intersected(self, other: _Clip) -> _Clip:
        if self.rect is not None and other.rect is not None:
            rect = self.rect.intersected(other.rect)
            path = QPainterPath()
            path.addRect(rect)
            return _Clip(path, rect)
        return _Clip(self.path.intersected(other.path))

    def bounds(self) -> QRectF:
        return self.rect if self.rect is not None else self.path.boundingRect()

    def contains(self, rect: QRectF) -> bool:
        if rect.width() <= 0 or rect.height() <= 0:  # QRectF.contains() says no to a line
            corners = (rect.topLeft(), rect.bottomRight())
            if self.rect is not None:
                grown = self.rect.adjusted(-_EPS, -_EPS, _EPS, _EPS)
                return all(grown.contains(c) for c in corners)
            return all(self.path.contains(c) for c in corners)
        if self.rect is not None:
            return self.rect.adjusted(-_EPS, -_EPS, _EPS, _EPS).contains(rect)
        return self.path.contains(rect)

    def misses(self, rect: QRectF) -> bool:
        if self.rect is not None:
            r = self.rect
            return (
                rect.left() >= r.right()
                or rect.right() <= r.left()
                or rect.top() >= r.bottom()
                or rect.bottom() <= r.top()
            )
        if rect.isEmpty():  # a vertical or horizontal line: grow it a hair to ask the path
            rect = rect.adjusted(-_EPS, -_EPS, _EPS, _EPS)
        return not self.path.intersects(rect)


def _as_rect(path: QPainterPath) -> QRectF | None:
    """The rectangle ``path`` is, when it is an axis-aligned one (what clips nearly always are)."""
    n = path.elementCount()
    if n not in (4, 5):
        return None
    box = path.boundingRect()
    xs, ys = (box.left(), box.right()), (box.top(), box.bottom())
    for i in range(n):
        e = path.elementAt(i)
        if not (e.isMoveTo() if i == 0 else e.isLineTo()):
            return None
        if not (_near(e.x, xs) and _near(e.y, ys)):
            return None
    return box


def _near(v: float, options) -> bool:
    return any(abs(v - o) < _EPS for o in options)


def _clip_polyline(points: list[QPointF], rect: QRectF) -> list[list[QPointF]]:
    """The pieces of a polyline inside ``rect`` (Liang–Barsky on each segment)."""
    pieces: list[list[QPointF]] = []
    current: list[QPointF] = []
    x0, y0, x1, y1 = rect.left(), rect.top(), rect.right(), rect.bottom()
    for a, b in zip(points, points[1:]):
        dx, dy = b.x() - a.x(), b.y() - a.y()
        t0, t1 = 0.0, 1.0
        inside = True
        for p, q in ((-dx, a.x() - x0), (dx, x1 - a.x()), (-dy, a.y() - y0), (dy, y1 - a.y())):
            if abs(p) < 1e-12:
                if q < 0:
                    inside = False
                    break
                continue
            t = q / p
            if p < 0:
                t0 = max(t0, t)
            else:
                t1 = min(t1, t)
            if t0 > t1:
                inside = False
                break
        if not inside:
            if current:
                pieces.append(current)
                current = []
            continue
        start = QPointF(a.x() + t0 * dx, a.y() + t0 * dy)
        end = QPointF(a.x() + t1 * dx, a.y() + t1 * dy)
        if current and t0 == 0.0:
            current.append(end)
        else:
            if current:
                pieces.append(current)
            current = [start, end]
        if t1 < 1.0:
            pieces.append(current)
            current = []
    if current:
        pieces.append(current)
    return pieces


class _ClippingEngine(QPaintEngine):
    """Clips what the widgets paint and forwards the rest to ``out`` (see the module's doc)."""

    def __init__(self, canvas: VectorCanvas) -> None:
        super().__init__(_FEATURES)
        self._canvas = canvas
        self.out: QPainter = canvas.out
        self._base = QTransform()
        self._t = QTransform()
        self._pen = QPen()
        self._brush = QBrush()
        self._clip: _Clip | None = None
        self._clip_on = False
        self._font_scale = 1.0
        self.paper: tuple[QColor, QColor] | None = None  # (the window colour, the paper's)
        self.errors: list[str] = []

    # ---- QPaintEngine ----

    def type(self):
        return QPaintEngine.Type.User

    def begin(self, pdev) -> bool:
        out = self.out
        if not out.isActive():
            return False
        out.save()
        self._base = out.worldTransform()
        out_dpi = out.device().logicalDpiY() if out.device() is not None else 0
        self._font_scale = self._canvas.dpi / out_dpi if out_dpi > 0 else 1.0
        return True

    def end(self) -> bool:
        self.out.restore()
        return True

    def updateState(self, state) -> None:
        try:
            self._update_state(state)
        except Exception as exc:  # never let an exception unwind into Qt's C++ painter
            self._error(exc)

    def drawPath(self, path) -> None:
        self._guard(self._draw_path, path)

    def drawPolygon(self, points, mode) -> None:
        self._guard(self._draw_polygon, [QPointF(p) for p in points], mode)

    def drawRects(self, rects) -> None:
        self._guard(self._draw_rects, [QRectF(r) for r in rects])

    def drawLines(self, lines) -> None:
        self._guard(self._draw_lines, list(lines))

    def drawEllipse(self, r) -> None:
        self._guard(self._draw_ellipse, QRectF(r))

    def drawPoints(self, points) -> None:
        self._guard(self._draw_points, [QPointF(p) for p in points])

    def drawTextItem(self, p, textItem) -> None:
        self._guard(self._draw_text, QPointF(p), textItem)

    def drawPixmap(self, r, pm, sr) -> None:
        self._guard(self._draw_image, QRectF(r), pm, QRectF(sr), False)

    def drawImage(self, r, pm, sr, flags=Qt.ImageConversionFlag.AutoColor) -> None:
        self._guard(self._draw_image, QRectF(r), pm, QRectF(sr), True)

    # ---- state ----

    def _guard(self, fn, *args) -> None:
        try:
            fn(*args)
        except Exception as exc:  # never let an exception unwind into Qt's C++ painter
            self._error(exc)

    def _error(self, exc: Exception) -> None:
        if not self.errors:
            _log.warning("vector export: %s: %s", type(exc).__name__, exc)
        self.errors.append(f"{type(exc).__name__}: {exc}")

    def _update_state(self, state) -> None:
        flags = state.state()
        out = self.out
        if flags & _D.DirtyTransform:
            self._t = state.transform()
        if flags & _D.DirtyPen:
            self._pen = QPen(state.pen())
            out.setPen(self._pen)
        if flags & _D.DirtyBrush:
            self._brush = self._on_paper(QBrush(state.brush()))
            out.setBrush(self._brush)
        if flags & _D.DirtyBrushOrigin:
            out.setBrushOrigin(state.brushOrigin())
        if flags & _D.DirtyBackground:
            out.setBackground(self._on_paper(QBrush(state.backgroundBrush())))
        if flags & _D.DirtyBackgroundMode:
            out.setBackgroundMode(state.backgroundMode())
        if flags & _D.DirtyHints:
            out.setRenderHints(state.renderHints())
        if flags & _D.DirtyOpacity:
            out.setOpacity(state.opacity())
        if flags & _D.DirtyCompositionMode:
            out.setCompositionMode(state.compositionMode())
        if flags & _D.DirtyClipPath:
            self._set_clip(_Clip(self._t.map(state.clipPath())), state.clipOperation())
        if flags & _D.DirtyClipRegion:
            region = state.clipRegion()
            if self._t.isIdentity():
                clip = _Clip.of_region(region)
            else:
                path = QPainterPath()
                path.addRegion(region)
                clip = _Clip(self._t.map(path))
            self._set_clip(clip, state.clipOperation())
        if flags & _D.DirtyClipEnabled:
            self._clip_on = state.isClipEnabled()

    def _on_paper(self, brush: QBrush) -> QBrush:
        if (
            self.paper is not None
            and brush.style() == Qt.BrushStyle.SolidPattern
            and brush.color().rgba() == self.paper[0].rgba()
        ):
            return QBrush(self.paper[1])
        return brush

    def _set_clip(self, clip: _Clip, op) -> None:
        if op == Qt.ClipOperation.NoClip:
            self._clip, self._clip_on = None, False
            return
        if op == Qt.ClipOperation.IntersectClip and self._clip is not None:
            clip = self._clip.intersected(clip)
        self._clip, self._clip_on = clip, True

    def _current_clip(self) -> _Clip | None:
        clip = self._clip if self._clip_on else None
        system = self.systemClip()  # the part of the widget being painted that shows
        if not system.isEmpty():
            sys_clip = _Clip.of_region(system)
            clip = sys_clip if clip is None else clip.intersected(sys_clip)
        return clip

    def _where(self, rect: QRectF):
        """None when ``rect`` (device) is wholly inside the clip, False when it is outside it,
        else the clip to cut with."""
        clip = self._current_clip()
        if clip is None or clip.contains(rect):
            return None
        if clip.misses(rect):
            return False
        return clip

    # ---- drawing ----

    def _forward(self) -> QPainter:
        self.out.setWorldTransform(self._t * self._base)
        return self.out

    def _pen_reach(self) -> float:
        """How far the pen's ink reaches beyond the path, in device units."""
        if self._pen.style() == Qt.PenStyle.NoPen:
            return 0.0
        w = self._pen.widthF() or 1.0
        if not self._pen.isCosmetic():
            t = self._t
            w *= max(abs(t.m11()) + abs(t.m21()), abs(t.m12()) + abs(t.m22()))
        join = self._pen.joinStyle()
        if join in (Qt.PenJoinStyle.MiterJoin, Qt.PenJoinStyle.SvgMiterJoin):
            return w * max(self._pen.miterLimit(), 1.0) / 2 + _EPS
        return w * 0.75 + _EPS  # a square cap's corner reaches w/√2

    def _shape(self, path: QPainterPath, fill: bool) -> bool:
        """Draw what of ``path`` shows, cut at the clip's edge; True when it needs no cutting
        (the caller forwards it as it is)."""
        dev = self._t.map(path)
        reach = self._pen_reach()
        where = self._where(dev.controlPointRect().adjusted(-reach, -reach, reach, reach))
        if where is None:
            return True
        if where is False:
            return False
        clip: _Clip = where
        out = self.out
        out.save()
        out.setWorldTransform(self._base)
        has_brush = fill and self._brush.style() != Qt.BrushStyle.NoBrush
        if has_brush:
            inside = dev.intersected(clip.path)
            if not inside.isEmpty():
                brush = QBrush(self._brush)
                brush.setTransform(brush.transform() * self._t)
                out.setPen(Qt.PenStyle.NoPen)
                out.setBrush(brush)
                out.drawPath(inside)
        if self._pen.style() != Qt.PenStyle.NoPen:
            if self._pen.isCosmetic() and clip.rect is not None:
                # A hairline keeps its pen: cut its centre line at the clip's rectangle.
                out.setPen(self._pen)
                out.setBrush(Qt.BrushStyle.NoBrush)
                for polygon in dev.toSubpathPolygons():
                    for piece in _clip_polyline(list(polygon), clip.rect):
                        out.drawPolyline(QPolygonF(piece))
            else:
                self._stroke_cut(path, dev, clip)
        out.restore()
        return False

    def _stroke_cut(self, path: QPainterPath, dev: QPainterPath, clip: _Clip) -> None:
        pen = self._pen
        stroker = QPainterPathStroker(pen)
        if pen.isCosmetic():
            stroker.setWidth(pen.widthF() or 1.0)
            outline = stroker.createStroke(dev)
        else:
            outline = self._t.map(stroker.createStroke(path))
        ink = outline.intersected(clip.path)
        if ink.isEmpty():
            return
        brush = QBrush(pen.brush())
        if not pen.isCosmetic():
            brush.setTransform(brush.transform() * self._t)
        self.out.setPen(Qt.PenStyle.NoPen)
        self.out.setBrush(brush)
        self.out.drawPath(ink)

    def _draw_path(self, path: QPainterPath) -> None:
        if self._shape(path, True):
            self._forward().drawPath(path)

    def _draw_polygon(self, points: list[QPointF], mode) -> None:
        polygon = QPolygonF(points)
        path = QPainterPath()
        path.addPolygon(polygon)
        if mode == _MODE.PolylineMode:
            if self._shape(path, False):
                self._forward().drawPolyline(polygon)
            return
        path.closeSubpath()
        rule = Qt.FillRule.WindingFill if mode == _MODE.WindingMode else Qt.FillRule.OddEvenFill
        path.setFillRule(rule)
        if self._shape(path, True):
            self._forward().drawPolygon(polygon, rule)

    def _draw_rects(self, rects: list[QRectF]) -> None:
        for rect in rects:
            path = QPainterPath()
            path.addRect(rect)
            if self._shape(path, True):
                self._forward().drawRect(rect)

    def _draw_lines(self, lines) -> None:
        for line in lines:
            path = QPainterPath(QPointF(line.p1()))
            path.lineTo(QPointF(line.p2()))
            if self._shape(path, False):
                self._forward().drawLine(line)

    def _draw_ellipse(self, rect: QRectF) -> None:
        path = QPainterPath()
        path.addEllipse(rect)
        if self._shape(path, True):
            self._forward().drawEllipse(rect)

    def _draw_points(self, points: list[QPointF]) -> None:
        reach = max(self._pen_reach(), 0.5)
        for p in points:
            d = self._t.map(p)
            if self._where(QRectF(d.x() - reach, d.y() - reach, 2 * reach, 2 * reach)) is False:
                continue
            self._forward().drawPoint(p)

    def _draw_text(self, p: QPointF, item) -> None:
        text = item.text()
        if not text:
            return
        font = QFont(item.font())
        # The item's font is the one to draw with, every attribute of it: with its resolve mask
        # empty (as rich text leaves it), QPainter.setFont() would take the weight and the size
        # from the painter's default font instead.
        font.setResolveMask(0xFFFFFFFF)
        # QPainter draws underline, overline and strike-out itself, as rectangles.
        font.setUnderline(False)
        font.setOverline(False)
        font.setStrikeOut(False)
        # Cut text only where its ink crosses the clip by more than antialiasing would show (a
        # label's line box is often taller than the label, and its ink touches its edges): text
        # that stays text can be searched and copied.
        ink = QFontMetricsF(font, self._canvas).tightBoundingRect(text).translated(p)
        if ink.isEmpty():  # spaces
            return
        ink = self._t.mapRect(ink)
        if ink.width() > 1 and ink.height() > 1:
            ink = ink.adjusted(0.5, 0.5, -0.5, -0.5)
        where = self._where(ink)
        if where is False:
            return
        if where is None:
            if font.pixelSize() <= 0 and self._font_scale != 1.0:
                font.setPointSizeF(font.pointSizeF() * self._font_scale)
            out = self._forward()
            out.setFont(font)
            out.drawText(p, text)
            return
        glyphs = QPainterPath()
        glyphs.addText(p, font, text)
        ink = self._t.map(glyphs).intersected(where.path)
        if ink.isEmpty():
            return
        out = self.out
        out.save()
        out.setWorldTransform(self._base)
        out.setPen(Qt.PenStyle.NoPen)
        out.setBrush(self._pen.brush())
        out.drawPath(ink)
        out.restore()

    def _draw_image(self, r: QRectF, image, sr: QRectF, is_image: bool) -> None:
        if r.isEmpty() or sr.isEmpty():
            return
        dev = self._t.mapRect(r)
        where = self._where(dev)
        if where is False:
            return
        affine = self._t.type().value <= QTransform.TransformationType.TxScale.value
        if where is not None and affine:
            cut = dev.intersected(where.bounds())
            inverse, _ok = self._t.inverted()
            shown = inverse.mapRect(cut)
            sx, sy = sr.width() / r.width(), sr.height() / r.height()
            sr = QRectF(
                sr.x() + (shown.x() - r.x()) * sx,
                sr.y() + (shown.y() - r.y()) * sy,
                shown.width() * sx,
                shown.height() * sy,
            )
            r = shown
        # QSvgPaintEngine ignores the source rectangle and would write the whole pixmap (a
        # style's nine-patch frame as nine squashed copies): hand over only the part asked for.
        whole = QRectF(0, 0, image.width(), image.height())
        if sr != whole:
            cell = sr.toAlignedRect().intersected(whole.toAlignedRect())
            if cell.isEmpty():
                return
            sx, sy = r.width() / sr.width(), r.height() / sr.height()
            r = QRectF(
                r.x() + (cell.x() - sr.x()) * sx,
                r.y() + (cell.y() - sr.y()) * sy,
                cell.width() * sx,
                cell.height() * sy,
            )
            image = image.copy(cell)
            sr = QRectF(0, 0, cell.width(), cell.height())
        out = self._forward()
        if is_image:
            out.drawImage(r, image, sr)
        else:
            out.drawPixmap(r, image, sr)


class VectorCanvas(QPaintDevice):
    """A paint device the size of a widget whose painting lands, clipped as on the screen,
    on another painter (an SVG or PDF page) under that painter's current transformation."""

    def __init__(self, out: QPainter, size: QSize, dpi: int = 96) -> None:
        super().__init__()
        self.out = out
        self.size = QSize(size)
        self.dpi = max(int(dpi), 1)
        self._engine = _ClippingEngine(self)

    @property
    def errors(self) -> list[str]:
        return self._engine.errors

    def set_paper(self, window: QColor, paper: QColor) -> None:
        """Fill with ``paper`` where the widgets fill with ``window`` (their background)."""
        self._engine.paper = (QColor(window), QColor(paper))

    def paintEngine(self):
        return self._engine

    def metric(self, m) -> int:
        M = QPaintDevice.PaintDeviceMetric
        w, h, dpi = self.size.width(), self.size.height(), self.dpi
        values = {
            M.PdmWidth: w,
            M.PdmHeight: h,
            M.PdmWidthMM: round(w * 25.4 / dpi),
            M.PdmHeightMM: round(h * 25.4 / dpi),
            M.PdmNumColors: 0x7FFFFFFF,
            M.PdmDepth: 32,
            M.PdmDpiX: dpi,
            M.PdmDpiY: dpi,
            M.PdmPhysicalDpiX: dpi,
            M.PdmPhysicalDpiY: dpi,
            M.PdmDevicePixelRatio: 1,
            M.PdmDevicePixelRatioScaled: int(QPaintDevice.devicePixelRatioFScale()),
        }
        return values.get(m, 0)


def render_vector(
    painter: QPainter,
    widget: QWidget,
    target: QRectF | None = None,
    *,
    source: QRect | None = None,
    paper: QColor | None = None,
) -> float:
    """Paint ``widget`` and its visible children onto ``painter`` as vectors, each clipped to
    what of it shows on the screen; scaled uniformly to fit ``target`` (placed at its top-left
    corner), or at the painter's scale when there is no target. Returns the scale.

    ``source`` is the part of the widget to paint (default: all of it). With ``paper``, fills in
    the window colour of the widget's palette become that colour, as a browser prints a page
    without its background colours (grey panels on a white hand-out)."""
    source = QRect(widget.rect() if source is None else source).intersected(widget.rect())
    scale = 1.0
    painter.save()
    uncached = _without_pixmap_caches(widget)
    try:
        if target is not None:
            target = QRectF(target)
            scale = min(
                target.width() / max(source.width(), 1), target.height() / max(source.height(), 1)
            )
            painter.translate(target.topLeft())
            painter.scale(scale, scale)
        canvas = VectorCanvas(painter, source.size(), widget.logicalDpiY())
        if paper is not None:
            canvas.set_paper(widget.palette().color(QPalette.ColorRole.Window), paper)
        inner = QPainter(canvas)
        if not inner.isActive():
            raise OSError("could not start painting")
        try:
            # Unbound, so a subclass's own render() (pyqtgraph's GraphicsView) is not used.
            QWidget.render(
                widget,
                inner,
                QPoint(0, 0),  # where the source's top-left corner goes
                QRegion(source),
                QWidget.RenderFlag.DrawWindowBackground | QWidget.RenderFlag.DrawChildren,
            )
            paint_gl_children(inner, widget, source.topLeft())
        finally:
            inner.end()
    finally:
        _restore_caches(uncached)
        painter.restore()
    return scale


def paint_gl_children(painter: QPainter, widget: QWidget, origin: QPoint | None = None) -> int:
    """Paint each visible OpenGL view under ``widget`` from its own framebuffer, where it is
    (``origin``: the widget's point that is at the painter's (0, 0)); the count painted.

    Rendering or grabbing a parent composes an OpenGL child from its last frame without what
    the child painted over the scene with a QPainter (the 3D views' labels, drawn in
    ``paintGL``); ``grabFramebuffer()`` renders a whole frame, labels included. A 3D view has
    no vector form, so in SVG and PDF it is this image.
    """
    from PySide6.QtOpenGLWidgets import QOpenGLWidget

    origin = QPoint(0, 0) if origin is None else origin
    count = 0
    for gl in widget.findChildren(QOpenGLWidget):
        if not gl.isVisibleTo(widget) or gl.width() <= 0 or gl.height() <= 0:
            continue
        visible = gl.visibleRegion().boundingRect()
        if visible.isEmpty():
            continue
        image = gl.grabFramebuffer()
        if image.isNull():
            continue
        image.setDevicePixelRatio(1.0)
        at = gl.mapTo(widget, QPoint(0, 0)) - origin
        scale_x = image.width() / gl.width()
        scale_y = image.height() / gl.height()
        src = QRectF(
            visible.x() * scale_x,
            visible.y() * scale_y,
            visible.width() * scale_x,
            visible.height() * scale_y,
        )
        painter.drawImage(QRectF(visible.translated(at)), image, src)
        count += 1
    return count


def _without_pixmap_caches(widget: QWidget) -> list:
    """Switch off the pixmap caches of graphics views and their items under ``widget`` (the
    canvas caches its axes so: on paper they would be screen pixels, not text and lines);
    return what to switch back on."""
    views = widget.findChildren(QGraphicsView)
    if isinstance(widget, QGraphicsView):
        views.append(widget)
    changed: list = []
    scenes = set()
    for view in views:
        if view.cacheMode() != QGraphicsView.CacheModeFlag.CacheNone:
            changed.append((view, view.cacheMode()))
            view.setCacheMode(QGraphicsView.CacheModeFlag.CacheNone)
        scene = view.scene()
        if scene is None or id(scene) in scenes:
            continue
        scenes.add(id(scene))
        for item in scene.items():
            if item.cacheMode() != QGraphicsItem.CacheMode.NoCache:
                changed.append((item, item.cacheMode()))
                item.setCacheMode(QGraphicsItem.CacheMode.NoCache)
    return changed


def _restore_caches(changed: list) -> None:
    for thing, mode in changed:
        thing.setCacheMode(mode)
