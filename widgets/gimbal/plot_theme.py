"""The gimbal lab's pyqtgraph plots in the colours of the current theme (light or dark)."""

from __future__ import annotations

import pyqtgraph as pg
from PySide6.QtGui import QColor

from widgets import style


def apply(background_widget, plot_items, palette) -> None:
    """Background and axes of ``plot_items`` (PlotItems) from ``palette``."""
    fg, bg = QColor(style.fg(palette)), QColor(style.bg(palette))
    background_widget.setBackground(bg)
    for item in plot_items:
        for name in ("left", "bottom"):
            axis = item.getAxis(name)
            axis.setPen(pg.mkPen(fg))
            axis.setTextPen(pg.mkPen(fg))
        legend = getattr(item, "legend", None)
        if legend is not None:
            legend.setLabelTextColor(fg)
