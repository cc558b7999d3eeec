"""Interpolation side by side: SLERP, nlerp, matrix lerp and Euler lerp between two keys,
animated together, with each one's angular speed over t and the path of its nose on a sphere.

The samples come from ``state.quaternion.interpolation`` (through the document). Playing the
animation moves the shown t only (no undo steps); the slider and the t box set the
document's t, which a lesson may check.
"""

from __future__ import annotations

import time
from itertools import count

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QPoint, QRect, QRectF, Qt, QTimer
from PySide6.QtGui import QColor, QFont, QPainter
from PySide6.QtWidgets import (
    QCheckBox,
    QDoubleSpinBox,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QSizePolicy,
    QSlider,
    QSplitter,
    QVBoxLayout,
    QWidget,
)

from state.i18n import N_, tr
from state.quaternion.interpolation import MARK_EVERY, METHOD_TITLES, METHODS
from widgets import style
from widgets.common.binding import acting_as, current_origin, subscribe
from widgets.common.gl_view import QtNoOpenGL
from widgets.common.step_controls import number_locale
from widgets.quaternion.fields import QtExpressionField, field_grid
from widgets.quaternion.plot import QtThemedPlot

COLORS = {
    "slerp": (0.12, 0.47, 0.71, 1.0),
    "nlerp": (0.17, 0.63, 0.17, 1.0),
    "matrix": (0.84, 0.15, 0.16, 1.0),
    "euler": (1.0, 0.50, 0.05, 1.0),
}
#: Seconds the animation takes from t = 0 to t = 1.
PERIOD = 3.0
_drags = count(1)


class QtSlotTitles(QWidget):
    """The titles and notes under a row of objects, each centred under its object (placed by
    the 3D view's own projection), repainted alone when a note changes."""

    def __init__(self, titles, colors, objects, parent=None) -> None:
        super().__init__(parent)
        self.titles = list(titles)
        self.colors = list(colors)
        self.objects = objects
        self.notes = [""] * len(self.titles)
        self.setSizePolicy(QSizePolicy.Policy.Preferred, QSizePolicy.Policy.Fixed)
        self.setFixedHeight(3 * self.fontMetrics().height() + 6)

    def set_notes(self, notes) -> None:
        notes = list(notes)
        if notes == self.notes:
            return
        changed = [i for i, (a, b) in enumerate(zip(notes, self.notes)) if a != b]
        self.notes = notes
        # Only the notes that changed are repainted: in a window with an OpenGL view every
        # repainted pixel is composed again, and the det of the matrix lerp changes each frame.
        xs = self.centres()
        slot = self.width() / max(len(xs), 1)
        line = self.fontMetrics().height()
        for i in changed:
            self.update(QRect(int(xs[i] - slot / 2), 2 * line, int(slot) + 1, line + 6))

    def centres(self) -> list[float]:
        """The x of each object's centre in this strip's pixels."""
        n = len(self.titles)
        if hasattr(self.objects, "centre") and self.objects.width() > 0:
            xs = [float(self.objects.project(self.objects.centre(i))[0]) for i in range(n)]
            return [
                self.mapFromGlobal(self.objects.mapToGlobal(QPoint(round(x), 0))).x() for x in xs
            ]
        return [(i + 0.5) * self.width() / n for i in range(n)]

    def paintEvent(self, ev):  # noqa: N802 - Qt override
        painter = QPainter(self)
        dark = style.is_dark(self.palette())
        bold = QFont(self.font())
        bold.setBold(True)
        xs = self.centres()
        slot = self.width() / max(len(xs), 1)
        line = self.fontMetrics().height()
        for x, title, color, note in zip(xs, self.titles, self.colors, self.notes):
            c = QColor.fromRgbF(*color[:3])
            painter.setPen(c.lighter(135) if dark else c.darker(115))
            painter.setFont(bold)
            rect = QRectF(x - slot / 2, 0, slot, 2 * line)
            flags = Qt.AlignmentFlag.AlignHCenter | Qt.AlignmentFlag.AlignTop
            painter.drawText(rect, flags | Qt.TextFlag.TextWordWrap, title)
            if note:
                painter.setFont(self.font())
                painter.setPen(style.fg(self.palette()))
                painter.drawText(QRectF(x - slot / 2, 2 * line, slot, line + 4), flags, note)
        painter.end()


class QtSlerpPanel(QWidget):
    def __init__(self, document, *, gl: bool = True, reason: str = "", parent=None) -> None:
        super().__init__(parent)
        self.document = document
        self.setObjectName("slerpView")
        self.setAccessibleName(tr("Interpolation side by side"))
        sig = document.interpolation_changed
        self.fields = {n: QtExpressionField(document, n, sig) for n in ("key0", "key1")}
        hint = tr("a rotation: Q(...), R(angle, axis), E(ZYX, yaw, pitch, roll)")
        grid = field_grid(
            [
                (tr("key 1 (t = 0)"), self.fields["key0"], hint),
                (tr("key 2 (t = 1)"), self.fields["key1"], ""),
            ]
        )
        self.shortest = QCheckBox(tr("Shortest path (use −q₂ when q₁·q₂ < 0)"))
        self.shortest.setObjectName("shortestPath")
        self.shortest.toggled.connect(self._on_shortest)
        self.slider = QSlider(Qt.Orientation.Horizontal)
        self.slider.setObjectName("slerpT")
        self.slider.setRange(0, 1000)
        self.slider.setAccessibleName("t")
        self.slider.valueChanged.connect(self._on_slider)
        self.slider.sliderPressed.connect(self._begin_drag)
        self.slider.sliderReleased.connect(self._end_drag)
        self.spin = QDoubleSpinBox()
        self.spin.setObjectName("slerpTBox")
        self.spin.setRange(-1.0, 2.0)
        self.spin.setDecimals(3)
        self.spin.setSingleStep(0.05)
        self.spin.setLocale(number_locale())  # the decimal comma in Czech
        self.spin.setAccessibleName("t")
        # A typed t counts when it is complete (Enter, Tab away); the arrows count at once.
        self.spin.setKeyboardTracking(False)
        self.spin.valueChanged.connect(self._on_spin)
        self.play = QPushButton(tr("Play"))
        self.play.setObjectName("slerpPlay")
        self.play.setCheckable(True)
        self.play.toggled.connect(self._on_play)
        self.play.clicked.connect(self._on_play_clicked)
        keys = QHBoxLayout()
        keys.addStretch(1)
        for i, text in enumerate((N_("Key 1 from the arcball"), N_("Key 2 from the arcball"))):
            button = QPushButton(tr(text))
            button.setObjectName(f"useAsKey{i + 1}")
            button.setToolTip(tr("the object's orientation in the Arcball tab"))
            button.clicked.connect(lambda _=False, k=i: document.set_key(k, document.orientation))
            keys.addWidget(button)
        row = QHBoxLayout()
        row.addWidget(self.shortest)
        row.addSpacing(12)
        row.addWidget(QLabel("t ="))
        row.addWidget(self.slider, 1)
        row.addWidget(self.spin)
        row.addWidget(self.play)
        self.notes = QLabel()
        self.notes.setObjectName("slerpNotes")
        self.notes.setWordWrap(True)
        if gl:
            from widgets.quaternion.object_row import QtObjectRow

            self.objects = QtObjectRow(
                4,
                [COLORS[m] for m in METHODS],
                [tr(METHOD_TITLES[m]) for m in METHODS],
                spheres=True,
                titles_over=False,
            )
            self.objects.setObjectName("slerpObjects")
        else:
            self.objects = QtNoOpenGL(reason)
            self.objects.setObjectName("slerpObjects")
        self.plot = QtThemedPlot()
        self.plot.setObjectName("slerpSpeeds")
        self.plot.setMouseEnabled(False, False)
        self.plot.showGrid(x=True, y=True, alpha=0.2)
        self.plot.setLabel("bottom", "t")
        self.plot.setLabel("left", "°/t")
        self.plot.setTitle(tr("angular speed (° per unit of t)"))
        self.plot.addLegend(offset=(8, 8))
        self.plot._apply_theme()
        self._curves = {
            m: self.plot.plot(
                name=tr(METHOD_TITLES[m]), pen=pg.mkPen(QColor.fromRgbF(*COLORS[m]), width=2)
            )
            for m in METHODS
        }
        self._marker = pg.InfiniteLine(
            angle=90, movable=False, pen=pg.mkPen((128, 128, 128), width=1)
        )
        self.plot.addItem(self._marker)
        legend = QLabel(
            tr(
                "The marks on each path are t = 0, 0.1, …, 1: evenly spaced for SLERP, closer at "
                "the ends for nlerp. The matrix lerp is no rotation in between (det < 1: it "
                "shrinks and shears); its nose path leaves the sphere."
            )
        )
        legend.setWordWrap(True)
        legend.setStyleSheet("color: gray")
        # The titles under the four objects, in a strip of their own: the view is animated,
        # and a QPainter over the 3D scene costs a frame (see object_row).
        self.titles = QtSlotTitles(
            [tr(METHOD_TITLES[m]) for m in METHODS], [COLORS[m] for m in METHODS], self.objects
        )
        self.titles.setObjectName("slerpTitles")
        view_box = QWidget()
        vbox = QVBoxLayout(view_box)
        vbox.setContentsMargins(0, 0, 0, 0)
        vbox.setSpacing(0)
        vbox.addWidget(self.objects, 1)
        vbox.addWidget(self.titles)
        self.splitter = QSplitter(Qt.Orientation.Vertical)
        self.splitter.setObjectName("slerpSplitter")
        self.splitter.addWidget(view_box)
        self.splitter.addWidget(self.plot)
        self.splitter.setStretchFactor(0, 3)
        self.splitter.setStretchFactor(1, 2)
        self.splitter.setSizes([380, 220])
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addLayout(grid)
        layout.addLayout(keys)
        layout.addLayout(row)
        layout.addWidget(self.notes)
        layout.addWidget(self.splitter, 1)
        layout.addWidget(legend)
        self.timer = QTimer(self)
        self.timer.setInterval(16)
        self.timer.timeout.connect(self._tick)
        self._started = 0.0
        self._writing = False
        self._drag_key = None
        self.shown_t = document.content.t
        self._on_keys()
        subscribe(self, [(sig, self._on_keys), (document.object_changed, self._on_object)])

    # -- following the document --

    def _on_object(self) -> None:
        if hasattr(self.objects, "set_object"):
            self.objects.set_object(self.document.content.object)

    def _on_keys(self) -> None:
        interp = self.document.interpolation()
        c = self.document.content
        # The control the student is using already shows the new t (a box being typed in
        # must not be written into, a slider being dragged not moved): only the others are.
        origin = current_origin()
        self._writing = True
        try:
            self.shortest.setChecked(c.shortest)
            if not self.timer.isActive():
                self.shown_t = c.t
                if origin is not self.slider:
                    self.slider.setValue(round(min(max(c.t, 0.0), 1.0) * 1000))
                if origin is not self.spin:
                    self.spin.setValue(c.t)
        finally:
            self._writing = False
        for m in METHODS:
            self._curves[m].setData(interp.speed_t, interp.speeds[m], connect="finite")
        finite = np.concatenate([s[np.isfinite(s)] for s in interp.speeds.values()])
        slerp_speed = float(np.nanmax(interp.speeds["slerp"])) if finite.size else 0.0
        top = float(finite.max()) if finite.size else 1.0
        if slerp_speed > 0:
            top = min(top, 3.0 * slerp_speed)  # the matrix lerp's collapse would flatten the rest
        self.plot.setRange(xRange=(0, 1), yRange=(0, max(top * 1.1, 1.0)), padding=0.02)
        if hasattr(self.objects, "set_paths"):
            self.objects.set_object(c.object)
            self.objects.set_paths([interp.paths[m] for m in METHODS], MARK_EVERY)
        self.show_t(self.shown_t)

    def show_t(self, t: float) -> None:
        """One frame: the four objects, the marker and the notes at ``t``."""
        self.shown_t = t
        interp = self.document.interpolation()
        mats = interp.matrices(t)
        self._marker.setValue(t)
        notes = []
        for i, m in enumerate(METHODS):
            if hasattr(self.objects, "set_matrix"):
                self.objects.set_matrix(i, mats[m])
            if mats[m] is None:
                notes.append(tr("no orientation here"))
            elif m == "matrix":
                notes.append(tr("det = {det}", det=f"{interp.determinant(t):.3f}"))
            else:
                notes.append("")
        if hasattr(self.objects, "notes"):
            self.objects.notes = notes
        self._show_titles(notes)
        text = "  ".join(str(n) for n in interp.notes(t))
        if text != self.notes.text():
            self.notes.setText(text)

    def _show_titles(self, notes) -> None:
        self.titles.set_notes(notes)

    # -- the controls --

    def _on_shortest(self, on: bool) -> None:
        if not self._writing:
            self.document.set_shortest(on)

    def _begin_drag(self) -> None:
        self.play.setChecked(False)
        self._drag_key = ("slerp-t", next(_drags))

    def _end_drag(self) -> None:
        self._drag_key = None
        self.document.undo_stack.end_merge()

    def _on_slider(self, value: int) -> None:
        if self._writing:
            return
        with acting_as(self.slider):
            self._set_t(value / 1000.0, self._drag_key)

    def _on_spin(self, value: float) -> None:
        if self._writing:
            return
        with acting_as(self.spin):
            self._set_t(value, None)

    def _set_t(self, t: float, merge_key) -> None:
        self.play.setChecked(False)
        self.document.set_t(t, merge_key)

    def _on_play(self, on: bool) -> None:
        self.play.setText(tr("Pause") if on else tr("Play"))
        if on:
            start = self.shown_t if 0.0 <= self.shown_t < 1.0 else 0.0
            self._started = time.perf_counter() - start * PERIOD
            self.timer.start()
        else:
            # Stopped by the slider, the t box or leaving the tab: what they set, or the
            # document's t, shows again. Pause itself keeps the frame (_on_play_clicked).
            self.timer.stop()
            self._paused_at = self.shown_t
            self.show_t(self.document.content.t)

    def _on_play_clicked(self, checked: bool) -> None:
        if checked:
            return
        # Pause: the t the animation stopped at becomes the document's t (one undo step), so
        # the slider, the box, the objects and the plot's marker all show the same t.
        t = round(getattr(self, "_paused_at", self.document.content.t), 3)
        self.document.set_t(t)

    def _tick(self) -> None:
        t = ((time.perf_counter() - self._started) / PERIOD) % 1.0
        self._writing = True
        try:
            self.slider.setValue(round(t * 1000))
        finally:
            self._writing = False
        self.show_t(t)

    def hideEvent(self, ev):  # noqa: N802 - Qt override
        self.play.setChecked(False)
        super().hideEvent(ev)
