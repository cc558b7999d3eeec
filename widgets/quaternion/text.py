"""Numbers, quaternions and matrices as rich text for the quaternion lab's panels.

Formatting only: the values come from ``state.quaternion``; the forms (exact ½ and √2/2, a
fixed number of decimals) from ``state.formatting``.
"""

from __future__ import annotations

import html
import math

import numpy as np
from PySide6.QtCore import QEvent, QRectF, QSize
from PySide6.QtGui import QAbstractTextDocumentLayout, QPainter, QPalette, QTextDocument
from PySide6.QtWidgets import QSizePolicy, QWidget

from state.formatting import format_number, format_quaternion


class Fmt:
    """Formats with the lab's decimals and exact-forms setting."""

    def __init__(self, decimals: int = 3, exact: bool = True) -> None:
        self.decimals = decimals
        self.exact = exact

    def num(self, x: float) -> str:
        return format_number(float(x), self.decimals, self.exact).replace("-", "−")

    def vec(self, v) -> str:
        return "(" + ", ".join(self.num(c) for c in np.ravel(v)) + ")"

    def quat(self, q) -> str:
        """w + xi + yj + zk."""
        return format_quaternion(q, self.decimals, self.exact).replace("-", "−")

    def angle(self, radians: float) -> str:
        """Both units, as everywhere an angle is read: 120° (2.094 rad)."""
        deg = math.degrees(radians)
        return f"{format_number(deg, min(self.decimals, 2), False).replace('-', '−')}° " + (
            f"({format_number(radians, self.decimals, False).replace('-', '−')} rad)"
        )

    def matrix(self, m, highlight=None) -> str:
        """A matrix as an HTML table between bars; ``highlight`` cells (row, col) in bold."""
        rows = []
        cells_hl = set(highlight or ())
        for i, row in enumerate(np.asarray(m)):
            tds = []
            for j, x in enumerate(row):
                text = html.escape(self.num(x))
                if (i, j) in cells_hl:
                    text = f"<b>{text}</b>"
                tds.append(f"<td align='right'>&nbsp;{text}&nbsp;</td>")
            rows.append("<tr>" + "".join(tds) + "</tr>")
        return (
            "<table cellspacing='0' cellpadding='1' style='border-left: 1px solid gray; "
            "border-right: 1px solid gray'>" + "".join(rows) + "</table>"
        )


def esc(text: str) -> str:
    return html.escape(text)


class QtRichText(QWidget):
    """Rich text that repaints only itself when it changes.

    A QLabel asks its layout again on every setText, and in a window with an OpenGL view a
    relayout on each mouse move of a drag repainted the whole window. This widget tells its
    layout only when the height the text needs has changed (a drag's table appearing), not
    when the numbers in it do.
    """

    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        self._doc = QTextDocument(self)
        self._doc.setDocumentMargin(0)
        self._doc.setDefaultFont(self.font())
        self._html = ""
        self._height = 0
        self.setSizePolicy(QSizePolicy.Policy.Preferred, QSizePolicy.Policy.Fixed)

    def text(self) -> str:
        return self._html

    def setText(self, html: str) -> None:  # noqa: N802 - QLabel's name, for the callers
        if html == self._html:
            return
        self._html = html
        self._doc.setHtml(html)
        self._fit()
        self.update()

    def _fit(self) -> None:
        self._doc.setTextWidth(max(self.width(), 50))
        height = math.ceil(self._doc.size().height())
        if height != self._height:
            self._height = height
            self.updateGeometry()

    def sizeHint(self) -> QSize:  # noqa: N802
        return QSize(int(self._doc.idealWidth()) + 1, self._height)

    def minimumSizeHint(self) -> QSize:  # noqa: N802
        return QSize(50, self._height)

    def resizeEvent(self, ev):  # noqa: N802
        super().resizeEvent(ev)
        self._fit()

    def changeEvent(self, ev):  # noqa: N802
        super().changeEvent(ev)
        if ev.type() in (QEvent.Type.FontChange, QEvent.Type.PaletteChange):
            self._doc.setDefaultFont(self.font())
            self._doc.setHtml(self._html)
            self._fit()
            self.update()

    def paintEvent(self, ev):  # noqa: N802
        painter = QPainter(self)
        ctx = QAbstractTextDocumentLayout.PaintContext()
        ctx.palette = self.palette()
        ctx.palette.setColor(
            QPalette.ColorRole.Text, self.palette().color(QPalette.ColorRole.WindowText)
        )
        ctx.clip = QRectF(ev.rect())
        self._doc.documentLayout().draw(painter, ctx)
        painter.end()
