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
    QImage,
    QPageLayout,
    QPageSize,
    QPainter,
    QPalette,
    QPdfWriter,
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


def _write_png_to(widget: QWidget, path, size: QSize | None = None) -> Path:
    """The widget's pixels, ``size`` (default: the widget's size) large: a widget that could not
    be made that small is scaled down to fit, on its window colour, never distorted."""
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
    if image.isNull() or not image.save(str(path), "PNG"):
        raise OSError(f"could not write {path}")
    return path


_SVG_SIZE = re.compile(rb'(<svg\b[^>]*?)\swidth="[^"]*"\s+height="[^"]*"', re.S)


def _write_svg_to(
    widget: QWidget, path, size: QSize | None = None, title: str = "TransformLab"
) -> Path:
    """The widget as an SVG drawing declared ``size`` pixels large (default: the widget's
    size); a widget that could not be made that small is scaled down to fit, never distorted."""
    from PySide6.QtSvg import QSvgGenerator

    path = Path(path)
    size = QSize(size or widget.size())
    w, h = size.width(), size.height()
    data = QByteArray()
    buffer = QBuffer(data)
    buffer.open(QIODevice.OpenModeFlag.WriteOnly)
    gen = QSvgGenerator()
    gen.setOutputDevice(buffer)
    # The widget's fonts are sized for its screen; at the same resolution the drawing's are too.
    gen.setResolution(widget.logicalDpiY())
    gen.setSize(size)
    gen.setViewBox(QRect(0, 0, w, h))
    gen.setTitle(title)
    gen.setDescription(widget.accessibleName() or widget.objectName())
    painter = QPainter(gen)
    if not painter.isActive():
        raise OSError(f"could not write {path}")
    try:
        if widget.size() == size:
            render_vector(painter, widget)
        else:
            painter.fillRect(QRect(0, 0, w, h), widget.palette().color(QPalette.ColorRole.Window))
            render_vector(painter, widget, fitted_rect(widget.size(), size))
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


def _write_pdf_to(widget: QWidget, path, title: str = "TransformLab") -> Path:
    """The widget on one landscape A4 page, as large as fits."""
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
        render_vector(painter, widget, QRectF(painter.viewport()))
    finally:
        painter.end()
    return path


def _atomically(path, write) -> Path:
    """Write through a temporary file beside ``path``: a crash or a full disk mid-write
    leaves the old hand-out in place, never half of a new one."""
    path = Path(path)
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp{path.suffix}")
    try:
        write(tmp)
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        reason = exc.strerror or str(exc).replace(str(tmp), str(path))
        raise OSError(f"could not write {path}: {reason}") from None
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path


def write_png(widget: QWidget, path, size: QSize | None = None) -> Path:
    return _atomically(path, lambda tmp: _write_png_to(widget, tmp, size))


def write_svg(widget: QWidget, path, size: QSize | None = None, title: str = "TransformLab"):
    return _atomically(path, lambda tmp: _write_svg_to(widget, tmp, size, title))


def write_pdf(widget: QWidget, path, title: str = "TransformLab") -> Path:
    return _atomically(path, lambda tmp: _write_pdf_to(widget, tmp, title))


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
