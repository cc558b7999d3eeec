"""Gimbal lock made visible in words and numbers: how far the middle angle is from lock (with
the tolerance the student sets), what is lost there, and how fast the outer and inner rings
must turn to follow a steady rotation (1/cos β), with a small plot of that growth.
"""

from __future__ import annotations

import math

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QEvent, Qt
from PySide6.QtWidgets import (
    QDoubleSpinBox,
    QFrame,
    QHBoxLayout,
    QLabel,
    QScrollArea,
    QVBoxLayout,
    QWidget,
)

from state.gimbal.document import Gimbal, list_separator, number_text
from state.i18n import tr
from transforms import euler
from transforms.gimbal import rate_curve
from widgets import style
from widgets.common.binding import subscribe
from widgets.common.step_controls import number_locale
from widgets.gimbal import plot_theme

RATE_CAP = 40.0


def _num(x: float, decimals: int = 1) -> str:
    return number_text(x, decimals)


def _vector(v) -> str:
    return "(" + list_separator().join(_num(c, 2) for c in v) + ")"


class QtLockIndicator(QWidget):
    """objectName ``gimbalLockIndicator``."""

    def __init__(self, document: Gimbal, parent=None):
        super().__init__(parent)
        self.doc = document
        self.setObjectName("gimbalLockIndicator")
        self.setAccessibleName(tr("Gimbal lock"))
        layout = QVBoxLayout(self)
        layout.setContentsMargins(6, 6, 6, 6)
        self.banner = QLabel()
        self.banner.setObjectName("lockBanner")
        self.banner.setWordWrap(True)
        self.banner.setMargin(6)
        layout.addWidget(self.banner)

        row = QHBoxLayout()
        tol_label = QLabel(tr("Lock tolerance:"))
        self.tolerance = QDoubleSpinBox()
        self.tolerance.setObjectName("lockTolerance")
        self.tolerance.setRange(0.01, 30.0)
        self.tolerance.setDecimals(2)
        self.tolerance.setSingleStep(0.5)
        self.tolerance.setSuffix("°")
        self.tolerance.setLocale(number_locale())  # the decimal comma in Czech
        self.tolerance.setToolTip(
            tr("How close to the pole the middle angle must be to count as gimbal lock")
        )
        tol_label.setBuddy(self.tolerance)
        row.addWidget(tol_label)
        row.addWidget(self.tolerance)
        row.addStretch(1)
        layout.addLayout(row)

        # What follows may need more lines than the side has (at lock, in Czech, in a small
        # window): it scrolls inside the panel instead of making the window taller.
        self.scroll = QScrollArea()
        self.scroll.setObjectName("lockScroll")
        self.scroll.setWidgetResizable(True)
        self.scroll.setFrameShape(QFrame.Shape.NoFrame)
        self.scroll.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        body = QWidget()
        body.setObjectName("lockBody")
        inner = QVBoxLayout(body)
        inner.setContentsMargins(0, 0, 0, 0)
        self.distance = QLabel()
        self.distance.setObjectName("lockDistance")
        self.explain = QLabel()
        self.explain.setObjectName("lockExplanation")
        self.rates = QLabel()
        self.rates.setObjectName("lockRates")
        self.exact = QLabel()
        self.exact.setObjectName("lockExact")
        for label in (self.distance, self.explain, self.rates, self.exact):
            label.setWordWrap(True)
            label.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
            inner.addWidget(label)

        self.plot = pg.PlotWidget()
        self.plot.setObjectName("lockRatePlot")
        self.plot.setMinimumHeight(110)
        self.plot.setMaximumHeight(150)
        self.plot.setMenuEnabled(False)
        self.plot.setMouseEnabled(False, False)
        self.plot.hideButtons()
        self.plot.setLabel("bottom", "β (°)")
        self.plot.setLabel("left", tr("rate ×"))
        self.plot.setYRange(0, 12, padding=0)
        self.curve = self.plot.plot([], [], pen=pg.mkPen(style.COLORS["highlight"], width=2))
        self.marker = pg.ScatterPlotItem(size=10, brush=pg.mkBrush(style.COLORS["error"]))
        self.plot.addItem(self.marker)
        inner.addWidget(self.plot)
        inner.addStretch(1)
        self.scroll.setWidget(body)
        layout.addWidget(self.scroll, 1)
        self._curve_seq = None
        self._dirty = True
        plot_theme.apply(self.plot, [self.plot.getPlotItem()], self.palette())

        self.tolerance.valueChanged.connect(self._on_tolerance)
        subscribe(
            self,
            [
                (document.pose_changed, self._on_change),
                (document.settings_changed, self._on_change),
            ],
        )
        self.refresh()

    def changeEvent(self, ev):  # noqa: N802
        if ev.type() in (QEvent.Type.PaletteChange, QEvent.Type.StyleChange) and hasattr(
            self, "plot"
        ):
            plot_theme.apply(self.plot, [self.plot.getPlotItem()], self.palette())
        super().changeEvent(ev)

    def _on_tolerance(self, value: float) -> None:
        if abs(value - self.doc.settings.lock_tolerance) > 1e-9:
            self.doc.update_settings(lock_tolerance=float(value))

    def _on_change(self, *_):
        # Behind another tab nobody reads it: a drag elsewhere does not pay for its texts.
        self._dirty = True
        if self.isVisible():
            self.refresh()

    def showEvent(self, ev):  # noqa: N802
        if self._dirty:
            self.refresh()
        super().showEvent(ev)

    def refresh(self) -> None:
        self._dirty = False
        doc = self.doc
        d = doc.derived()
        s = doc.settings
        self.tolerance.blockSignals(True)
        self.tolerance.setValue(s.lock_tolerance)
        self.tolerance.blockSignals(False)
        tb = euler.is_tait_bryan(doc.sequence)
        if d.locked:
            text, color = tr("GIMBAL LOCK"), style.COLORS["highlight"]
        elif d.near_lock:
            text, color = tr("Near gimbal lock: the outer and inner angles race"), "#b8860b"
        else:
            text, color = (
                tr("No lock: the three rings turn about three independent axes"),
                (style.COLORS["ok"]),
            )
        self.banner.setText(f"<b>{text}</b>")
        self.banner.setStyleSheet(
            f"QLabel {{ border: 2px solid {color}; border-radius: 4px; color: {color}; }}"
        )
        beta = math.degrees(doc.angles[1])
        self.distance.setText(
            tr(
                "β = {beta}°: {distance}° from the lock at {pole}° (counted as lock within "
                "{tolerance}°).",
                beta=_num(beta, 2),
                distance=_num(math.degrees(d.lock_distance), 2),
                pole=_num(math.degrees(d.lock_pole), 0),
                tolerance=_num(s.lock_tolerance, 2),
            )
        )
        combination = "α + γ" if d.lock_sign > 0 else "α − γ"
        if d.locked:
            self.explain.setText(
                tr(
                    "The inner ring's axis lies along the outer ring's axis, so α and γ turn the "
                    "airplane about the same line and R depends only on {combination}; the "
                    "middle ring lies in the outer ring's plane.",
                    combination=combination,
                )
                + "<br>"
                + tr(
                    "Lost direction (magenta arrow) {vector}: no small change of the three "
                    "angles rotates the airplane about this axis.",
                    vector=_vector(d.lost_direction),
                )
            )
            self.explain.show()
        else:
            self.explain.hide()
        rates = d.rates_for(np.radians(10.0) * d.lost_direction)
        if rates is None or d.rate_factor > 1e6:
            self.rates.setText(
                tr("At lock no speed of the rings follows a turn about the lost direction.")
            )
        else:
            _, order = d.intrinsic
            outer, inner = abs(math.degrees(rates[order[0]])), abs(math.degrees(rates[order[2]]))
            self.rates.setText(
                tr(
                    "To turn the airplane steadily at 10°/s about the direction it follows "
                    "worst, the outer ring must turn at {outer}°/s and the inner ring at "
                    "{inner}°/s: {factor}× as fast (1/{trig} β).",
                    outer=_num(outer),
                    inner=_num(inner),
                    factor=_num(d.rate_factor),
                    trig="cos" if tb else "sin",
                )
            )
        if d.exactly_locked:
            self.exact.setText(
                tr(
                    "Exactly at lock only {combination} is determined: reading the angles back "
                    "sets γ = 0 and puts the whole turn in α, as scipy does.",
                    combination=combination,
                )
            )
            self.exact.show()
        else:
            self.exact.hide()
        if self._curve_seq != doc.sequence:
            self._curve_seq = doc.sequence
            b, f = rate_curve(doc.sequence, 721, RATE_CAP)
            self.curve.setData(np.degrees(b), f)
            self.plot.setXRange(-180, 180, padding=0.02)
        self.marker.setData([beta if abs(beta) <= 180 else math.remainder(beta, 360)],
                            [min(d.rate_factor, 11.5)])  # fmt: skip
