"""Export what a lab shows as PNG, SVG or PDF.

pyqtgraph's own SVG exporter fails on PySide6 >= 6.11 (HEADLESS.md), so SVG and
PDF are made by rendering the widget tree with QPainter into a QSvgGenerator or
a QPdfWriter: QGraphicsView items are painted as vector paths, text stays text.
"""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import QMarginsF, QPoint, QRect, QSize
from PySide6.QtGui import QPageLayout, QPageSize, QPainter, QPdfWriter
from PySide6.QtWidgets import QApplication, QFileDialog, QMessageBox, QWidget

from state import i18n
from state.i18n import tr

i18n.register(
    {
        "Export screenshot": "Exportovat snímek",
        "Images (*.png);;SVG drawings (*.svg);;PDF documents (*.pdf)": (
            "Obrázky (*.png);;Kresby SVG (*.svg);;Dokumenty PDF (*.pdf)"
        ),
        "Exported {path}": "Exportováno {path}",
        "Cannot export": "Nelze exportovat",
    }
)

FORMATS = ("png", "svg", "pdf")


def _prepare(widget: QWidget, size: QSize | None) -> None:
    if size is not None and widget.size() != size:
        widget.resize(size)
    layout = widget.layout()
    if layout is not None:
        layout.activate()
    QApplication.processEvents()


def export_widget(widget: QWidget, path, fmt: str | None = None, size: QSize | None = None) -> Path:
    """Write ``widget`` to ``path``; the format follows the suffix unless ``fmt`` is given."""
    path = Path(path)
    fmt = (fmt or path.suffix.lstrip(".") or "png").lower()
    if fmt not in FORMATS:
        raise ValueError(f"unknown image format {fmt!r}; use one of {', '.join(FORMATS)}")
    path.parent.mkdir(parents=True, exist_ok=True)
    _prepare(widget, size)
    if fmt == "png":
        image = widget.grab()
        if image.isNull() or not image.save(str(path), "PNG"):
            raise OSError(f"could not write {path}")
    elif fmt == "svg":
        from PySide6.QtSvg import QSvgGenerator

        gen = QSvgGenerator()
        gen.setFileName(str(path))
        gen.setSize(widget.size())
        gen.setViewBox(QRect(0, 0, widget.width(), widget.height()))
        gen.setTitle("TransformLab")
        gen.setDescription(widget.accessibleName() or widget.objectName())
        painter = QPainter(gen)
        try:
            widget.render(painter, QPoint(0, 0))
        finally:
            painter.end()
    else:
        writer = QPdfWriter(str(path))
        writer.setPageSize(QPageSize(QPageSize.PageSizeId.A4))
        writer.setPageOrientation(QPageLayout.Orientation.Landscape)
        writer.setPageMargins(QMarginsF(10, 10, 10, 10), QPageLayout.Unit.Millimeter)
        writer.setResolution(150)
        painter = QPainter(writer)
        try:
            render_fitted(painter, widget, painter.viewport())
        finally:
            painter.end()
    return path


def render_fitted(painter: QPainter, widget: QWidget, target: QRect) -> None:
    """Paint ``widget`` scaled uniformly into ``target`` (PDF pages, hand-outs)."""
    scale = min(target.width() / max(widget.width(), 1), target.height() / max(widget.height(), 1))
    painter.save()
    painter.translate(target.x(), target.y())
    painter.scale(scale, scale)
    widget.render(painter, QPoint(0, 0))
    painter.restore()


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
