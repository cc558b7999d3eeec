"""The peers the canvas is judged against: the same scene, drawn by plain QPainter and by
matplotlib embedded in Qt. Both read the same Workbench the canvas reads, so the work of
the document (prefix matrices, transformed vertices) is the same on every side."""

from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QBrush, QColor, QPainter, QPen, QPolygonF
from PySide6.QtWidgets import QWidget

from state.workbench.shapes import vertex_name
from widgets import style
from widgets.workbench.canvas_layers import css_color


class QPainterPeer(QWidget):
    """The floor: grid, axes, the ghost, every intermediate shape, the shape and its labels."""

    def __init__(self, workbench, rect: QRectF) -> None:
        super().__init__()
        self.workbench = workbench
        self.rect_data = rect
        self.setAttribute(Qt.WidgetAttribute.WA_OpaquePaintEvent)
        workbench.stack_changed.connect(self._on_stack_change)
        self._on_stack_change(None, None)

    def _on_stack_change(self, old, new) -> None:
        wb = self.workbench
        self.ghost = wb.shape.array()
        self.steps = wb.intermediate_vertices()
        self.shown = wb.transformed_vertices()
        self.update()

    def _map(self, pts: np.ndarray) -> QPolygonF:
        r = self.rect_data
        k = min(self.width() / r.width(), self.height() / r.height())
        return QPolygonF(
            [
                QPointF((x - r.left()) * k, self.height() - (y - r.top()) * k)
                for x, y in np.asarray(pts)
            ]
        )

    def paintEvent(self, event) -> None:
        p = QPainter(self)
        pal = self.palette()
        p.fillRect(self.rect(), style.bg(pal))
        r = self.rect_data
        k = min(self.width() / r.width(), self.height() / r.height())
        p.setPen(QPen(style.grid_color(pal), 1))
        for gx in range(math.floor(r.left()), math.ceil(r.right()) + 1):
            x = (gx - r.left()) * k
            p.drawLine(QPointF(x, 0), QPointF(x, self.height()))
        for gy in range(math.floor(r.top()), math.ceil(r.bottom()) + 1):
            y = self.height() - (gy - r.top()) * k
            p.drawLine(QPointF(0, y), QPointF(self.width(), y))
        p.setPen(QPen(style.fg(pal), 1))
        for gx in range(math.floor(r.left()), math.ceil(r.right()) + 1):
            p.drawText(QPointF((gx - r.left()) * k + 2, self.height() - 4), str(gx))
        # The same rendering choices as the canvas (plain fills, smooth 1 px outlines), so
        # the figure compares the canvas's overhead, not two ways of drawing.
        n = len(self.steps)
        polys = [self._map(verts) for verts in self.steps]
        colors = [style.intermediate_color(i, n) for i in range(n)]
        p.setPen(Qt.PenStyle.NoPen)
        for poly, c in zip(polys, colors):
            fill = QColor(c)
            fill.setAlpha(c.alpha() // 6)
            p.setBrush(QBrush(fill))
            p.drawPolygon(poly)
        p.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        p.setBrush(Qt.BrushStyle.NoBrush)
        for poly, c in zip(polys, colors):
            p.setPen(QPen(c, 1.0))
            p.drawPolygon(poly)
        ghost_pen = QPen(QColor(style.COLORS["ghost"]), 1.5, Qt.PenStyle.DashLine)
        p.setPen(ghost_pen)
        p.setBrush(Qt.BrushStyle.NoBrush)
        p.drawPolygon(self._map(self.ghost))
        p.setPen(QPen(QColor(style.COLORS["shape"]), 2))
        p.setBrush(QBrush(css_color(style.COLORS["shape_fill"])))
        poly = self._map(self.shown)
        p.drawPolygon(poly)
        p.setPen(QPen(style.fg(pal)))
        for i in range(poly.size()):
            p.drawText(poly.at(i) + QPointF(6, -6), vertex_name(i) + "'")
        p.end()


def make_matplotlib_peer(workbench, rect: QRectF):
    """matplotlib embedded in Qt, updated the way a teacher would: set_xy and draw."""
    from matplotlib.backends.backend_qtagg import FigureCanvasQTAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import Polygon

    fig = Figure(figsize=(8, 6), dpi=100)
    ax = fig.add_subplot(1, 1, 1)
    ax.set_xlim(rect.left(), rect.right())
    ax.set_ylim(rect.top(), rect.bottom())
    ax.set_aspect("equal")
    ax.grid(True, alpha=0.3)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.axhline(0, color="0.4", lw=0.8)
    ax.axvline(0, color="0.4", lw=0.8)
    n = len(workbench.stack.blocks)
    colors = style.COLORS["intermediate"]
    steps = [
        ax.add_patch(
            Polygon(
                np.zeros((3, 2)),
                closed=True,
                edgecolor=colors[i % len(colors)],
                facecolor=colors[i % len(colors)] + "30",
                lw=1.3,
            )
        )
        for i in range(n)
    ]
    ghost = ax.add_patch(
        Polygon(workbench.shape.array(), closed=True, fill=False, ls="--", ec="0.55", lw=1.5)
    )
    shown = ax.add_patch(
        Polygon(
            np.zeros((3, 2)),
            closed=True,
            ec=style.COLORS["shape"],
            fc=style.COLORS["shape_fill"],
            lw=2,
        )
    )
    labels = [ax.text(0, 0, vertex_name(i) + "'") for i in range(len(workbench.shape.vertices))]
    canvas = FigureCanvasQTAgg(fig)

    def on_stack_change(old, new):
        for patch, verts in zip(steps, workbench.intermediate_vertices()):
            patch.set_xy(verts)
        verts = workbench.transformed_vertices()
        shown.set_xy(verts)
        for label, (x, y) in zip(labels, verts):
            label.set_position((x, y))
        ghost.set_xy(workbench.shape.array())
        canvas.draw()

    workbench.stack_changed.connect(on_stack_change)
    on_stack_change(None, None)
    return canvas
