"""A pyqtgraph plot in the colours of the theme (light or dark), following a theme change."""

from __future__ import annotations

import pyqtgraph as pg
from PySide6.QtCore import QEvent

from widgets import style


class QtThemedPlot(pg.PlotWidget):
    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        self.setMenuEnabled(False)
        self.hideButtons()
        self._apply_theme()

    def changeEvent(self, ev):  # noqa: N802 - Qt override
        if ev.type() in (QEvent.Type.PaletteChange, QEvent.Type.StyleChange):
            self._apply_theme()
        super().changeEvent(ev)

    def _apply_theme(self) -> None:
        if getattr(self, "plotItem", None) is None:  # a change event during construction
            return
        pal = self.palette()
        fg = style.fg(pal)
        self.setBackground(style.bg(pal))
        for name in ("left", "bottom"):
            axis = self.getPlotItem().getAxis(name)
            axis.setPen(pg.mkPen(fg))
            axis.setTextPen(pg.mkPen(fg))
        legend = self.getPlotItem().legend
        if legend is not None:
            legend.setLabelTextColor(fg)
