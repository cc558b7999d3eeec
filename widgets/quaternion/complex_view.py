"""Complex numbers and 2D rotation: z·w on a small 2D canvas beside w's rotation matrix.

The lecture's way into quaternions: multiplying by w = |w|·e^{iα} turns the plane by α and
scales it by |w|. A plot of our own (pyqtgraph), not the workbench's canvas: a lab's widgets
never import another lab's.
"""

from __future__ import annotations

import math
import re
from itertools import count

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt
from PySide6.QtGui import QBrush, QColor, QPen
from PySide6.QtWidgets import (
    QGraphicsEllipseItem,
    QHBoxLayout,
    QLabel,
    QSlider,
    QVBoxLayout,
    QWidget,
)

from state.i18n import tr
from widgets import style
from widgets.common.binding import subscribe
from widgets.quaternion.fields import QtExpressionField, field_grid
from widgets.quaternion.plot import QtThemedPlot
from widgets.quaternion.text import Fmt, esc

_moves = count(1)


class QtComplexPanel(QWidget):
    def __init__(self, document, parent=None) -> None:
        super().__init__(parent)
        self.document = document
        self.setObjectName("complexPanel")
        self.setAccessibleName(tr("Complex numbers and 2D rotation"))
        sig = document.complex_changed
        self.fields = {n: QtExpressionField(document, n, sig) for n in ("z", "w")}
        grid = field_grid(
            [
                ("z =", self.fields["z"], tr("a complex number, e.g. 2 + i")),
                (
                    "w =",
                    self.fields["w"],
                    tr("the multiplier, e.g. 1 + i or cos(30deg) + i*sin(30deg)"),
                ),
            ]
        )
        self.angle_slider = QSlider(Qt.Orientation.Horizontal)
        self.angle_slider.setObjectName("complexAngle")
        self.angle_slider.setRange(-180, 180)
        self.angle_slider.setAccessibleName(tr("arg w (turn w, keep |w|):"))
        self.angle_slider.valueChanged.connect(self._on_slider)
        self.angle_slider.sliderReleased.connect(document.undo_stack.end_merge)
        self._slider_key = None
        slider_row = QHBoxLayout()
        slider_row.addWidget(QLabel(tr("arg w (turn w, keep |w|):")))
        slider_row.addWidget(self.angle_slider, 1)
        self.plot = QtThemedPlot()
        self.plot.setObjectName("complexPlot")
        self.plot.setAccessibleName(tr("Complex plane"))
        self.plot.setAspectLocked(True)
        self.plot.showGrid(x=True, y=True, alpha=0.35)
        self.plot.setLabel("bottom", "Re")
        self.plot.setLabel("left", "Im")
        # Large numbers as themselves on the ticks, not "1e+273" beside a "(x1e+27)".
        for side in ("bottom", "left"):
            self.plot.getAxis(side).enableAutoSIPrefix(False)
        self._circle = self.plot.plot(pen=pg.mkPen((128, 128, 128), width=1.5))
        self._arc = self.plot.plot(pen=pg.mkPen(style.COLORS["highlight"], width=2.5))
        self._zw = self.plot.plot(pen=pg.mkPen(style.COLORS["frame_x"], width=3))
        # z over z·w: when w = 1 they coincide, and z is the point the student was given.
        self._z = self.plot.plot(pen=pg.mkPen(style.COLORS["shape"], width=3))
        self._w = self.plot.plot(
            pen=pg.mkPen(style.COLORS["point"], width=1.5, style=Qt.PenStyle.DashLine)
        )
        # Dots as ellipses, not a scatter plot: its symbols are cached pixmaps, which would be
        # rasters in an SVG, a PDF or a hand-out.
        self._dots = []
        for color in (style.COLORS["shape"], style.COLORS["point"], style.COLORS["frame_x"]):
            dot = QGraphicsEllipseItem()
            dot.setBrush(QBrush(QColor(color)))
            dot.setPen(QPen(Qt.PenStyle.NoPen))
            self.plot.addItem(dot)
            self._dots.append(dot)
        self._dots[0].setZValue(self._dots[2].zValue() + 1)  # z's dot over z·w's
        # z below right, w below right, z·w above left: z and z·w apart when w = 1.
        anchors = ((-0.1, -0.1), (-0.1, -0.1), (1.1, 1.1))
        self._labels = [pg.TextItem(anchor=a) for a in anchors]
        for item in self._labels:
            self.plot.addItem(item)
        t = np.linspace(0, 2 * math.pi, 181)
        self._circle.setData(np.cos(t), np.sin(t))
        self.info = QLabel()
        self.info.setObjectName("complexInfo")
        self.info.setTextFormat(Qt.TextFormat.RichText)
        self.info.setWordWrap(True)
        self.info.setAlignment(Qt.AlignmentFlag.AlignTop | Qt.AlignmentFlag.AlignLeft)
        self.info.setMinimumWidth(260)
        # The plane and its numbers, without the controls: the hand-out's figure.
        self.figure = QWidget()
        self.figure.setObjectName("complexFigure")
        row = QHBoxLayout(self.figure)
        row.setContentsMargins(0, 0, 0, 0)
        row.addWidget(self.plot, 3)
        row.addWidget(self.info, 2)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addLayout(grid)
        layout.addLayout(slider_row)
        layout.addWidget(self.figure, 1)
        self._writing = False
        self.refresh()
        subscribe(self, [(sig, self.refresh), (document.settings_changed, self._on_settings)])

    def _on_settings(self, *_):
        self.refresh()

    def _on_slider(self, value: int) -> None:
        if self._writing:
            return
        text = polar_text(self.document.content.w, self.document.complex().modulus, value)
        if not self.angle_slider.isSliderDown():
            self._slider_key = None
        elif self._slider_key is None:
            self._slider_key = ("complex-angle", next(_moves))
        self._writing = True
        try:
            self.document.set_text("w", text, self._slider_key)
        finally:
            self._writing = False
        self.fields["w"].setText(text)

    def refresh(self) -> None:
        c = self.document.complex()
        s = self.document.settings
        f = Fmt(s.decimals, s.exact)
        z, w, zw = c.z, c.w, c.product
        self._z.setData([0, z.real], [0, z.imag])
        self._zw.setData([0, zw.real], [0, zw.imag])
        self._w.setData([0, w.real], [0, w.imag])
        colors = [style.COLORS["shape"], style.COLORS["point"], style.COLORS["frame_x"]]
        pts = [z, w, zw]
        reach = max(1.0, abs(z), abs(w), abs(zw)) * 1.25
        r = 0.035 * reach
        for dot, p in zip(self._dots, pts):
            dot.setRect(p.real - r, p.imag - r, 2 * r, 2 * r)
        for item, name, p, color in zip(self._labels, ("z", "w", "z·w"), pts, colors):
            item.setText(name, color=QColor(color))
            item.setPos(p.real, p.imag)
        if c.angle is not None and abs(z) > 0:
            a0 = math.atan2(z.imag, z.real)
            t = np.linspace(a0, a0 + c.angle, 61)
            rad = np.linspace(abs(z), abs(zw), 61)
            self._arc.setData(rad * np.cos(t), rad * np.sin(t))
        else:
            self._arc.setData([], [])
        self.plot.setRange(xRange=(-reach, reach), yRange=(-reach, reach), padding=0)
        if c.angle is not None and not self.angle_slider.isSliderDown():
            self._writing = True
            try:
                self.angle_slider.setValue(round(math.degrees(c.angle)))
            finally:
                self._writing = False
        self.info.setText(complex_html(c, f))


_POLAR = re.compile(
    r"^(?:(?P<m>.+?)\s*\*\s*)?\(?cos\((?P<a>-?\d+)deg\)\s*\+\s*i\s*\*\s*sin\((?P=a)deg\)\)?$"
)


def polar_text(current: str, modulus: float, degrees: int) -> str:
    """w turned to ``degrees`` by the slider, keeping |w|: "sqrt(2)*(cos(45deg) + i*sin(45deg))".

    The polar form keeps the length exactly, and so does its factor: the one the text already
    has, the exact √n or whole number |w| is, or |w| to 6 digits once (a text of the
    slider's own keeps that factor from then on, so moving the slider never drifts |w|)."""
    found = _POLAR.match(current.strip())
    if found:
        factor = found.group("m")
    elif modulus <= 0:
        factor = None
    elif abs(modulus - 1.0) <= 1e-12:
        factor = None
    elif abs(modulus - round(modulus)) <= 1e-12 * modulus:
        factor = str(round(modulus))
    elif abs(modulus**2 - round(modulus**2)) <= 1e-9 * modulus**2:
        factor = f"sqrt({round(modulus**2)})"
    else:
        factor = f"{modulus:.6g}"
    turn = f"cos({degrees}deg) + i*sin({degrees}deg)"
    return turn if factor is None else f"{factor}*({turn})"


def _cnum(z: complex, f: Fmt) -> str:
    re, im = f.num(z.real), f.num(abs(z.imag))
    sign = "−" if z.imag < 0 else "+"
    return f"{re} {sign} {'' if im == '1' else im}i"


def complex_html(c, f: Fmt) -> str:
    z, w, zw = c.z, c.w, c.product
    x, y, a, b = z.real, z.imag, w.real, w.imag
    out = [f"<h3>{esc(tr('Multiplying by w'))}</h3>"]
    out.append(
        "<table cellspacing='0' cellpadding='1'>"
        f"<tr><td>z</td><td>= {esc(_cnum(z, f))}</td></tr>"
        f"<tr><td>w</td><td>= {esc(_cnum(w, f))}</td></tr>"
        f"<tr><td>z·w</td><td>= (x·a − y·b) + (x·b + y·a)i</td></tr>"
        f"<tr><td></td><td>= ({esc(f.num(x * a))} − {esc(f.num(y * b))}) + "
        f"({esc(f.num(x * b))} + {esc(f.num(y * a))})i</td></tr>"
        f"<tr><td></td><td>= <b>{esc(_cnum(zw, f))}</b></td></tr></table>"
    )
    if c.angle is None:
        out.append(f"<p>{esc(tr('w = 0 has no angle: z·w = 0'))}</p>")
    else:
        out.append(
            "<p>"
            + esc(
                tr(
                    "w = |w|·e^(iα): |w| = {m}, α = arg w = {a}",
                    m=f.num(c.modulus),
                    a=f.angle(c.angle),
                )
            )
            + "</p>"
        )
    out.append(f"<p>{esc(tr('as a matrix (column vectors)'))}:</p>")
    out.append(f.matrix(c.matrix))
    out.append(f"<p>{esc(tr('as 2D blocks'))}: <code>{esc(c.blocks())}</code></p>")
    out.append(
        "<p>"
        + esc(
            tr("|w| = 1: a pure rotation, as a unit quaternion in 3D.")
            if c.is_unit
            else tr("|w| ≠ 1: a rotation and a scaling by |w| (they commute).")
        )
        + "</p>"
    )
    return "".join(out)
