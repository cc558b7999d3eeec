"""The three angles along a smooth rotation, with the quaternion's components beside them.

The path is a slerp between two orientations or a steady spin about a fixed axis
(``state.gimbal.paths``). The angles are read as the lab reads them (principal values), so
they wrap and jump where the rotation itself is smooth; the quaternion does not. The scrubber
moves the airplane along the path (one undo step per drag) and Play runs it.
"""

from __future__ import annotations

import html
import math

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QElapsedTimer, QEvent, Qt, QTimer
from PySide6.QtGui import QBrush, QColor, QPen
from PySide6.QtWidgets import (
    QComboBox,
    QGraphicsEllipseItem,
    QGraphicsItem,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QPushButton,
    QSlider,
    QVBoxLayout,
    QWidget,
)

from state.gimbal.document import Gimbal, GimbalError
from state.gimbal.paths import on_path, path_data, quaternion_at, zyx_degrees
from state.i18n import tr
from state.notation import NotationError, evaluate_expression
from widgets import style
from widgets.common.binding import subscribe
from widgets.gimbal import plot_theme

GREEK = ("α", "β", "γ")
# w in the text colour of the theme (set with the theme); x, y, z in the axes' colours.
QUAT_COLORS = (None, style.COLORS["frame_x"], style.COLORS["frame_y"], style.COLORS["frame_z"])
SCRUB_STEPS = 1000
PLAY_SECONDS = 8.0


class QtEulerPlot(QWidget):
    """objectName ``eulerPlot``."""

    def __init__(self, document: Gimbal, parent=None):
        super().__init__(parent)
        self.doc = document
        self.setObjectName("eulerPlot")
        self.setAccessibleName(tr("Angles along a rotation"))
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)

        row = QHBoxLayout()
        row.addWidget(QLabel(tr("Path:")))
        self.kind = QComboBox()
        self.kind.setObjectName("eulerPathKind")
        self.kind.addItem(tr("slerp from start to end"), "slerp")
        self.kind.addItem(tr("steady spin about an axis"), "spin")
        row.addWidget(self.kind, 1)
        layout.addLayout(row)
        # The path's ends on a line of their own: beside the combo they made the side panel
        # too wide for the 3D view to get the room it needs.
        ends = QHBoxLayout()
        self.start_button = QPushButton(tr("Start here"))
        self.start_button.setObjectName("eulerPathStart")
        self.start_button.setToolTip(tr("The current orientation becomes the path's start"))
        self.end_button = QPushButton(tr("End here"))
        self.end_button.setObjectName("eulerPathEnd")
        self.end_button.setToolTip(tr("The current orientation becomes the path's end"))
        self.axis_label = QLabel(tr("Axis:"))
        self.axis = QLineEdit()
        self.axis.setObjectName("eulerSpinAxis")
        self.axis.setMaximumWidth(110)
        self.axis.setToolTip(tr("The spin axis (fixed in the world), e.g. 0, 1, 0"))
        for w in (self.start_button, self.end_button, self.axis_label, self.axis):
            ends.addWidget(w)
        ends.addStretch(1)
        layout.addLayout(ends)

        self.graphs = pg.GraphicsLayoutWidget()
        self.graphs.setObjectName("eulerPlotGraphs")
        self.angle_plot = self.graphs.addPlot(row=0, col=0)
        self.quat_plot = self.graphs.addPlot(row=1, col=0)
        self.quat_plot.setXLink(self.angle_plot)
        # What each plot shows and its curves' colours as a title above it: a legend inside
        # covered the curves, and two vertical axis titles overlapped where the plots are low.
        self.angle_plot.setLabel("bottom", "")
        self.angle_plot.hideAxis("bottom")
        self.quat_plot.setLabel("bottom", "t")
        self.angle_plot.setYRange(-185, 185, padding=0)
        self.quat_plot.setYRange(-1.05, 1.05, padding=0)
        for p in (self.angle_plot, self.quat_plot):
            p.setMenuEnabled(False)
            p.setMouseEnabled(False, False)
            p.hideButtons()
            p.showGrid(x=True, y=True, alpha=0.2)
            p.setXRange(0, 1, padding=0.025)  # room for the dots at t = 0 and t = 1
        self.lock_region = pg.PlotDataItem(
            [],
            [],
            pen=None,
            symbol="o",
            symbolSize=4,
            symbolBrush=pg.mkBrush(style.COLORS["highlight"]),
        )
        # α, β, γ in the colours of their axes, as the rings and the fields show them (set per
        # sequence in refresh).
        self.angle_curves = [self.angle_plot.plot([], [], name=GREEK[i]) for i in range(3)]
        self.angle_plot.addItem(self.lock_region)
        self.quat_curves = [
            self.quat_plot.plot(
                [], [], pen=pg.mkPen(c or style.fg(self.palette()), width=2), name=n
            )
            for n, c in zip("wxyz", QUAT_COLORS)
        ]
        self.cursors = [
            pg.InfiniteLine(0.0, angle=90, pen=pg.mkPen("#888", width=1)) for _ in range(2)
        ]
        self.angle_plot.addItem(self.cursors[0])
        self.quat_plot.addItem(self.cursors[1])
        # Where the airplane is now, one dot per angle: plain items moved by setPos, drawn in
        # pixels (a ScatterPlotItem rebuilds its points on every setData, a millisecond a
        # slider step). Shown only while the airplane is on the path at the scrubber's t.
        self.now = []
        for _ in range(3):
            dot = QGraphicsEllipseItem(-4.5, -4.5, 9.0, 9.0)
            dot.setPen(QPen(QColor("black"), 1.0))
            dot.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIgnoresTransformations)
            self.angle_plot.addItem(dot, ignoreBounds=True)
            dot.setZValue(20)
            self.now.append(dot)
        self._colors_for = None
        layout.addWidget(self.graphs, 1)

        note = QLabel(
            tr(
                "The angles jump where the rotation is smooth; the quaternion (w, x, y, z) "
                "does not."
            )
        )
        note.setWordWrap(True)
        layout.addWidget(note)

        scrub_row = QHBoxLayout()
        self.play = QPushButton(tr("Play"))
        self.play.setObjectName("eulerPathPlay")
        self.play.setCheckable(True)
        self.scrub = QSlider(Qt.Orientation.Horizontal)
        self.scrub.setObjectName("eulerPathScrub")
        self.scrub.setRange(0, SCRUB_STEPS)
        self.scrub.setToolTip(tr("Move the airplane along the path"))
        scrub_row.addWidget(self.play)
        scrub_row.addWidget(self.scrub, 1)
        layout.addLayout(scrub_row)

        plot_theme.apply(self.graphs, [self.angle_plot, self.quat_plot], self.palette())
        self._t = 0.0
        self._serial = 0
        self._data_key = None
        self._timer = QTimer(self)
        self._timer.setInterval(30)
        self._clock = QElapsedTimer()
        self._timer.timeout.connect(self._on_tick)
        self.play.toggled.connect(self._on_play)
        self.scrub.sliderPressed.connect(self._on_scrub_press)
        self.scrub.valueChanged.connect(self._on_scrub)
        self.scrub.sliderReleased.connect(self.doc.end_drag)
        self.kind.activated.connect(lambda i: self.doc.update_settings(path=self.kind.itemData(i)))
        self.start_button.clicked.connect(self._set_start)
        self.end_button.clicked.connect(self._set_end)
        self.axis.editingFinished.connect(self._on_axis)
        subscribe(
            self,
            [
                (document.pose_changed, self._on_pose_change),
                (document.settings_changed, self._on_settings_change),
            ],
        )
        self.refresh()

    def changeEvent(self, ev):  # noqa: N802
        if ev.type() in (QEvent.Type.PaletteChange, QEvent.Type.StyleChange) and hasattr(
            self, "graphs"
        ):
            plot_theme.apply(self.graphs, [self.angle_plot, self.quat_plot], self.palette())
            self.quat_curves[0].setPen(pg.mkPen(style.fg(self.palette()), width=2))
            self._colors_for = None
            if hasattr(self, "_data_key"):
                self._set_colors()
        super().changeEvent(ev)

    def angle_colors(self) -> list[str]:
        """α, β, γ's colours: their axes' in the current sequence."""
        return [style.COLORS[f"frame_{a}"] for a in self.doc.sequence.lower()]

    def _set_colors(self) -> None:
        seq = self.doc.sequence
        if self._colors_for == seq:
            return
        self._colors_for = seq
        colors = self.angle_colors()
        for i, (curve, dot, color) in enumerate(zip(self.angle_curves, self.now, colors)):
            # A proper Euler sequence turns α and γ about one axis: γ's curve is dashed.
            dashed = i == 2 and seq[0].lower() == seq[2].lower()
            style_ = Qt.PenStyle.DashLine if dashed else Qt.PenStyle.SolidLine
            curve.setPen(pg.mkPen(color, width=2, style=style_))
            dot.setBrush(QBrush(QColor(color)))
        fg = style.fg(self.palette())
        angles = "  ".join(
            f"<span style='color:{c}'>{'┅' if i == 2 and seq[0].lower() == seq[2].lower() else '━'}"
            f" {GREEK[i]}</span>"
            for i, c in enumerate(colors)
        )
        self.angle_plot.setTitle(
            f"<span style='color:{fg}'>{html.escape(tr('Euler angles (°)'))}:</span>  {angles}",
            size="9pt",
            justify="left",
            color=fg,
        )
        quat = "  ".join(
            f"<span style='color:{c or fg}'>━ {n}</span>" for n, c in zip("wxyz", QUAT_COLORS)
        )
        self.quat_plot.setTitle(
            f"<span style='color:{fg}'>{html.escape(tr('quaternion'))}:</span>  {quat}",
            size="9pt",
            justify="left",
            color=fg,
        )

    # -- drawing --

    def refresh(self) -> None:
        s = self.doc.settings
        key = (self.doc.sequence, s.path, s.path_start, s.path_end, s.spin_axis)
        if key != self._data_key:
            self._data_key = key
            data = path_data(self.doc.sequence, s)
            deg = np.degrees(data.angles)
            for i, curve in enumerate(self.angle_curves):
                connect = np.ones(len(data.t), dtype=bool)
                connect[:-1] = ~data.jumps[:, i]
                curve.setData(data.t, deg[:, i], connect=connect)
            near = data.lock_distance <= math.radians(max(s.lock_tolerance, 2.0))
            self.lock_region.setData(data.t[near], deg[near, 1])
            for i, curve in enumerate(self.quat_curves):
                curve.setData(data.t, data.quaternions[:, i])
            spin = s.path == "spin"
            self.kind.setCurrentIndex(1 if spin else 0)
            self.end_button.setVisible(not spin)
            self.axis_label.setVisible(spin)
            self.axis.setVisible(spin)
            self.axis.setText(", ".join(f"{c:g}" for c in s.spin_axis))
            self.axis.setStyleSheet("")
        self._set_colors()
        for c in self.cursors:
            c.setValue(self._t)
        here = on_path(s, self._t, self.doc.derived().quaternion)
        for dot, a in zip(self.now, self.doc.angles):
            dot.setVisible(here)
            if here:
                dot.setPos(self._t, math.degrees(math.remainder(a, 2 * math.pi)))

    def _on_pose_change(self, old, new) -> None:
        self.refresh()

    def _on_settings_change(self, old, new) -> None:
        self.refresh()

    # -- the path --

    def _go(self, t: float, merge_key) -> None:
        self._t = t
        q = quaternion_at(self.doc.settings, t)
        self.doc.set_orientation(q, "Follow the path", merge_key=merge_key)
        self.refresh()

    def _on_scrub_press(self) -> None:
        self._serial += 1
        self.doc.end_drag()

    def _on_scrub(self, value: int) -> None:
        key = ("path", self._serial) if self.scrub.isSliderDown() else ("path keys",)
        self._go(value / SCRUB_STEPS, key)

    def _on_play(self, on: bool) -> None:
        self.play.setText(tr("Pause") if on else tr("Play"))
        if on:
            self._serial += 1
            self.doc.end_drag()
            if self._t >= 1.0:
                self._t = 0.0
            self._start_t = self._t
            self._clock.start()
            self._timer.start()
        else:
            self._timer.stop()
            self.doc.end_drag()

    def _on_tick(self) -> None:
        t = min(1.0, self._start_t + self._clock.elapsed() / 1000.0 / PLAY_SECONDS)
        self.scrub.blockSignals(True)
        self.scrub.setValue(round(t * SCRUB_STEPS))
        self.scrub.blockSignals(False)
        self._go(t, ("path play", self._serial))
        if t >= 1.0:
            self.play.setChecked(False)

    def _set_start(self) -> None:
        self.doc.update_settings(path_start=zyx_degrees(self.doc.derived().quaternion))
        self._t = 0.0
        self.scrub.blockSignals(True)
        self.scrub.setValue(0)
        self.scrub.blockSignals(False)
        self.refresh()

    def _set_end(self) -> None:
        self.doc.update_settings(path_end=zyx_degrees(self.doc.derived().quaternion))

    def _on_axis(self) -> None:
        text = self.axis.text().replace(";", ",")
        try:
            values = [evaluate_expression(p, angle=False) for p in text.split(",")]
            if len(values) != 3 or math.hypot(*values) < 1e-9:
                raise ValueError
            self.doc.update_settings(spin_axis=tuple(values))
        except (NotationError, ValueError, GimbalError):
            self.axis.setStyleSheet(f"border: 2px solid {style.COLORS['error']};")
            self.axis.setToolTip(
                tr("the spin axis must be three numbers such as 0, 1, 0, not all zero")
            )

    def stop(self) -> None:
        self.play.setChecked(False)
