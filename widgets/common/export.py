"""Export what a lab shows as PNG, SVG or PDF.

PNG is ``QWidget.grab()``. SVG and PDF are vector: the widget tree is painted with
``QWidget.render`` (QGraphicsView items become paths, text stays text) through
:func:`widgets.common.vector_paint.render_vector`, which clips in geometry as the screen does,
so the picture is the same in every viewer. pyqtgraph's own SVG exporter fails on
PySide6 >= 6.11 (docs/headless.md); this path does not use it.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path

from PySide6.QtCore import (
    QBuffer,
    QByteArray,
    QIODevice,
    QMarginsF,
    QRect,
    QRectF,
    QSize,
)
from PySide6.QtGui import (
    QAbstractTextDocumentLayout,
    QColor,
    QFont,
    QImage,
    QPageLayout,
    QPageSize,
    QPainter,
    QPalette,
    QPdfWriter,
    QTextBlockFormat,
    QTextCharFormat,
    QTextCursor,
    QTextDocument,
)
from PySide6.QtWidgets import (
    QApplication,
    QFileDialog,
    QMessageBox,
    QWidget,
)

from state.i18n import tr
from widgets.common.vector_paint import render_vector

FORMATS = ("png", "svg", "pdf")

# ---- files ----------------------------------------------------------------------------------


def _prepare(widget: QWidget, size: QSize | None) -> None:
    if size is not None and widget.size() != size:
        widget.resize(size)
    layout = widget.layout()
    if layout is not None:
        layout.activate()
    QApplication.processEvents()


def fitted_rect(inner: QSize, outer: QSize) -> QRectF:
    """``inner`` scaled uniformly to fit ``outer``, centred in it."""
    scale = min(outer.width() / max(inner.width(), 1), outer.height() / max(inner.height(), 1))
    w, h = inner.width() * scale, inner.height() * scale
    return QRectF((outer.width() - w) / 2, (outer.height() - h) / 2, w, h)


def _grab_with_gl(widget: QWidget) -> QImage:
    """``widget.grab()``, with every OpenGL child painted in again from its own framebuffer.

    QWidget.grab() composes a QOpenGLWidget from the texture of its last frame without what
    paintGL drew with a QPainter (labels, overlays); grabFramebuffer() renders a frame of its
    own and keeps them.
    """
    from PySide6.QtOpenGLWidgets import QOpenGLWidget

    image = widget.grab().toImage()
    gl_children = [w for w in widget.findChildren(QOpenGLWidget) if w.isVisibleTo(widget)]
    if not gl_children:
        return image
    ratio = image.devicePixelRatio()
    painter = QPainter(image)
    try:
        for child in gl_children:
            frame = child.grabFramebuffer()
            if frame.isNull():
                continue  # no OpenGL (offscreen): keep what grab() drew
            frame.setDevicePixelRatio(ratio)
            top_left = child.mapTo(widget, child.rect().topLeft())
            painter.drawImage(top_left, frame)
    finally:
        painter.end()
    return image


# ---- a caption above the picture (the exercise's title and task) ----------------------------


@dataclass(frozen=True)
class Caption:
    """Text set above a picture: a bold title and a Markdown body, at print sizes (points)."""

    title: str
    text: str = ""
    title_pt: float = 13.0
    body_pt: float = 11.0


CAPTION_PAD_PT = 8.0  # around the caption and between it and the picture


def caption_document(caption: Caption, width: float, device) -> QTextDocument:
    """The caption laid out ``width`` device units wide for ``device`` (its resolution makes
    the points points)."""
    doc = QTextDocument()
    doc.documentLayout().setPaintDevice(device)
    font = QFont(QApplication.font())
    font.setPointSizeF(caption.body_pt)
    doc.setDefaultFont(font)
    doc.setDocumentMargin(0)
    cursor = QTextCursor(doc)
    block = QTextBlockFormat()
    block.setBottomMargin(0.4 * caption.body_pt * device.logicalDpiY() / 72)
    cursor.setBlockFormat(block)
    bold = QTextCharFormat()
    bold.setFontWeight(QFont.Weight.Bold)
    bold.setFontPointSize(caption.title_pt)
    cursor.insertText(caption.title, bold)
    if caption.text:
        cursor.insertBlock()
        cursor.setCharFormat(QTextCharFormat())
        cursor.insertMarkdown(caption.text)
    doc.setTextWidth(width)
    return doc


def paint_caption(painter: QPainter, doc: QTextDocument, x: float, y: float, colour) -> None:
    context = QAbstractTextDocumentLayout.PaintContext()
    context.palette.setColor(QPalette.ColorRole.Text, QColor(colour))
    painter.save()
    painter.translate(x, y)
    doc.documentLayout().draw(painter, context)
    painter.restore()


def _write_png_to(
    widget: QWidget, path, size: QSize | None = None, caption: Caption | None = None
) -> Path:
    """The widget's pixels, ``size`` (default: the widget's size) large: a widget that could not
    be made that small is scaled down to fit, on its window colour, never distorted. A
    ``caption`` is set above them, the picture growing by its height."""
    path = Path(path)
    size = QSize(size or widget.size())
    image = _grab_with_gl(widget)
    image.setDevicePixelRatio(1.0)
    if image.size() != size:
        # A high-DPI screen grabs at its device pixel ratio (same aspect: a plain scale-down);
        # a widget held above ``size`` by its minimum size gets bands of its background.
        canvas = QImage(size, QImage.Format.Format_RGB32)
        canvas.fill(widget.palette().color(QPalette.ColorRole.Window))
        painter = QPainter(canvas)
        painter.setRenderHint(QPainter.RenderHint.SmoothPixmapTransform)
        painter.drawImage(fitted_rect(image.size(), size), image)
        painter.end()
        image = canvas
    if caption is not None:
        image = _captioned(widget, image, caption)
    if image.isNull() or not image.save(str(path), "PNG"):
        raise OSError(f"could not write {path}")
    return path


def _captioned(widget: QWidget, image: QImage, caption: Caption) -> QImage:
    dpm = round(widget.logicalDpiY() / 0.0254)
    image.setDotsPerMeterX(dpm)
    image.setDotsPerMeterY(dpm)
    pad = round(CAPTION_PAD_PT * widget.logicalDpiY() / 72)
    doc = caption_document(caption, image.width() - 2 * pad, image)
    top = round(doc.size().height()) + 2 * pad
    out = QImage(image.width(), image.height() + top, QImage.Format.Format_RGB32)
    out.setDotsPerMeterX(dpm)
    out.setDotsPerMeterY(dpm)
    palette = widget.palette()
    out.fill(palette.color(QPalette.ColorRole.Window))
    painter = QPainter(out)
    try:
        painter.setRenderHint(QPainter.RenderHint.TextAntialiasing)
        paint_caption(painter, doc, pad, pad, palette.color(QPalette.ColorRole.WindowText))
        painter.drawImage(0, top, image)
    finally:
        painter.end()
    return out


_SVG_SIZE = re.compile(rb'(<svg\b[^>]*?)\swidth="[^"]*"\s+height="[^"]*"', re.S)


def _write_svg_to(
    widget: QWidget,
    path,
    size: QSize | None = None,
    title: str = "TransformLab",
    caption: Caption | None = None,
) -> Path:
    """The widget as an SVG drawing declared ``size`` pixels large (default: the widget's
    size); a widget that could not be made that small is scaled down to fit, never distorted.
    A ``caption`` is set above it, the drawing growing by its height."""
    from PySide6.QtSvg import QSvgGenerator

    path = Path(path)
    size = QSize(size or widget.size())
    top = 0
    doc = None
    if caption is not None:
        pad = round(CAPTION_PAD_PT * widget.logicalDpiY() / 72)
        probe = QImage(1, 1, QImage.Format.Format_RGB32)
        dpm = round(widget.logicalDpiY() / 0.0254)
        probe.setDotsPerMeterX(dpm)
        probe.setDotsPerMeterY(dpm)
        doc = caption_document(caption, size.width() - 2 * pad, probe)
        top = round(doc.size().height()) + 2 * pad
    w, h = size.width(), size.height() + top
    data = QByteArray()
    buffer = QBuffer(data)
    buffer.open(QIODevice.OpenModeFlag.WriteOnly)
    gen = QSvgGenerator()
    gen.setOutputDevice(buffer)
    # The widget's fonts are sized for its screen; at the same resolution the drawing's are too.
    gen.setResolution(widget.logicalDpiY())
    gen.setSize(QSize(w, h))
    gen.setViewBox(QRect(0, 0, w, h))
    gen.setTitle(title)
    gen.setDescription(widget.accessibleName() or widget.objectName())
    painter = QPainter(gen)
    if not painter.isActive():
        raise OSError(f"could not write {path}")
    try:
        palette = widget.palette()
        if doc is not None:
            painter.fillRect(QRect(0, 0, w, top), palette.color(QPalette.ColorRole.Window))
            paint_caption(painter, doc, pad, pad, palette.color(QPalette.ColorRole.WindowText))
            painter.translate(0, top)
        if widget.size() == size:
            render_print(painter, widget, QRectF(0, 0, size.width(), size.height()))
        else:
            painter.fillRect(QRect(0, 0, *size.toTuple()), palette.color(QPalette.ColorRole.Window))
            render_print(painter, widget, fitted_rect(widget.size(), size))
    finally:
        painter.end()
    buffer.close()
    # QSvgGenerator declares the size in millimetres, which viewers turn back into pixels at
    # different resolutions (QtSvg at 90 dpi, browsers at 96): say pixels, as the viewBox does.
    svg, n = _SVG_SIZE.subn(rb'\1 width="%d" height="%d"' % (w, h), bytes(data.data()), count=1)
    if n != 1:
        raise OSError(f"could not write {path}: unexpected SVG header from Qt")
    try:
        path.write_bytes(svg)
    except OSError as exc:
        raise OSError(f"could not write {path}: {exc.strerror or exc}") from None
    return path


def _write_pdf_to(
    widget: QWidget, path, title: str = "TransformLab", caption: Caption | None = None
) -> Path:
    """The widget on one landscape A4 page, as large as fits (under the ``caption``)."""
    path = Path(path)
    writer = QPdfWriter(str(path))
    writer.setPageSize(QPageSize(QPageSize.PageSizeId.A4))
    writer.setPageOrientation(QPageLayout.Orientation.Landscape)
    writer.setPageMargins(QMarginsF(10, 10, 10, 10), QPageLayout.Unit.Millimeter)
    writer.setResolution(300)
    writer.setTitle(title)
    writer.setCreator("TransformLab")
    painter = QPainter(writer)
    if not painter.isActive():
        raise OSError(f"could not write {path}")
    try:
        page = QRectF(painter.viewport())
        if caption is not None:
            doc = caption_document(caption, page.width(), writer)
            paint_caption(painter, doc, 0, 0, QColor("black"))
            top = doc.size().height() + CAPTION_PAD_PT * writer.resolution() / 72
            page.setTop(top)
        render_print(painter, widget, page)
    finally:
        painter.end()
    return path


def atomically(path, write):
    """``write(tmp)`` to a temporary file beside ``path``, then put it in place: a crash or a
    full disk mid-write leaves the old hand-out in place, never half of a new one. Returns
    what ``write`` returned."""
    path = Path(path)
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp{path.suffix}")
    try:
        result = write(tmp)
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        reason = exc.strerror or str(exc).replace(str(tmp), str(path))
        raise OSError(f"could not write {path}: {reason}") from None
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return result


def write_png(widget: QWidget, path, size: QSize | None = None, caption=None) -> Path:
    atomically(path, lambda tmp: _write_png_to(widget, tmp, size, caption))
    return Path(path)


def write_svg(
    widget: QWidget, path, size: QSize | None = None, title: str = "TransformLab", caption=None
) -> Path:
    atomically(path, lambda tmp: _write_svg_to(widget, tmp, size, title, caption))
    return Path(path)


def write_pdf(widget: QWidget, path, title: str = "TransformLab", caption=None) -> Path:
    atomically(path, lambda tmp: _write_pdf_to(widget, tmp, title, caption))
    return Path(path)


def export_widget(widget: QWidget, path, fmt: str | None = None, size: QSize | None = None) -> Path:
    """Write ``widget`` to ``path``; the format follows the suffix unless ``fmt`` is given."""
    path = Path(path)
    fmt = (fmt or path.suffix.lstrip(".") or "png").lower()
    if fmt not in FORMATS:
        raise ValueError(f"unknown image format {fmt!r}; use one of {', '.join(FORMATS)}")
    path.parent.mkdir(parents=True, exist_ok=True)
    _prepare(widget, size)
    if fmt == "png":
        return write_png(widget, path)
    if fmt == "svg":
        return write_svg(widget, path)
    return write_pdf(widget, path)


def render_fitted(painter: QPainter, widget: QWidget, target: QRect) -> None:
    """Paint ``widget`` scaled uniformly into ``target`` (PDF pages, hand-outs)."""
    render_vector(painter, widget, QRectF(target))


def render_print(
    painter: QPainter, widget: QWidget, target: QRectF, *, paper: QColor | None = None
) -> tuple[float, list[QRectF]]:
    """Paint ``widget`` into ``target`` for paper: as vectors (:func:`render_vector`), with
    each OpenGL view in it as an image at the painter's resolution, one image pixel per
    device unit. OpenGL has no vector form, and the frame a screen shows would print blurred;
    a view that can draw itself larger (``render_scaled``) does so, labels and line widths
    included. Returns the scale (device units per widget pixel) and the rectangles of the
    images."""
    from PySide6.QtOpenGLWidgets import QOpenGLWidget

    target = QRectF(target)
    scale = min(target.width() / max(widget.width(), 1), target.height() / max(widget.height(), 1))
    views = [] if isinstance(widget, QOpenGLWidget) else [widget]
    gl_views = [widget] if isinstance(widget, QOpenGLWidget) else []
    gl_views += [w for w in widget.findChildren(QOpenGLWidget) if w.isVisibleTo(widget)]
    for view in views:
        render_vector(painter, view, target, paper=paper)
    rects = []
    for view in gl_views:
        corner = view.mapTo(widget, view.rect().topLeft()) if view is not widget else None
        x, y = (corner.x(), corner.y()) if corner is not None else (0, 0)
        rect = QRectF(
            target.left() + x * scale,
            target.top() + y * scale,
            view.width() * scale,
            view.height() * scale,
        )
        render = getattr(view, "render_scaled", None)
        frame = render(scale) if render is not None else view.grabFramebuffer()
        if frame.isNull():
            continue  # no OpenGL (offscreen): what render_vector drew stays
        painter.drawImage(rect, frame)
        rects.append(rect)
    return scale, rects


def export_dialog(window, lab) -> Path | None:
    target = lab.export_widget() if hasattr(lab, "export_widget") else lab
    path, _ = QFileDialog.getSaveFileName(
        window,
        tr("Export screenshot"),
        "transformlab.png",
        tr("Images (*.png);;SVG drawings (*.svg);;PDF documents (*.pdf)"),
    )
    if not path:
        return None
    try:
        out = export_widget(target, path)
    except (OSError, ValueError) as exc:
        QMessageBox.warning(window, tr("Cannot export"), str(exc))
        return None
    window.statusBar().showMessage(tr("Exported {path}", path=str(out)), 5000)
    return out
