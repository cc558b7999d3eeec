"""Step-through of the stack: a scrubber, Play/Pause, the speed, and the reading switch.

The controls only move ``workbench.step`` (k blocks and a fraction of the next) and change
settings; what a fractional step looks like (a rotation turning, a translation sliding) is
``Workbench.matrix_at``'s business, so no mathematics happens here.

Play advances by elapsed time (QElapsedTimer), not by counting timer ticks: a slow frame
makes the animation skip ahead instead of running slow, so one block takes the chosen
number of seconds on any machine. The step label changes every frame of Play; it keeps one
size whatever it says (its own row, a fixed height, elided text), so a frame repaints the
label and never relays the window out.
"""

from __future__ import annotations

import math

from PySide6.QtCore import QElapsedTimer, QLocale, QSize, Qt, QTimer
from PySide6.QtGui import QKeySequence, QPainter, QPalette, QShortcut
from PySide6.QtWidgets import (
    QComboBox,
    QDoubleSpinBox,
    QHBoxLayout,
    QLabel,
    QSizePolicy,
    QSlider,
    QStyle,
    QToolButton,
    QVBoxLayout,
    QWidget,
)

from state.i18n import N_, language, tr
from widgets.common.binding import subscribe, updating

READING_TEXTS = {
    "fixed": N_("The object moves in fixed axes (read M right to left)"),
    "moving": N_("The axes move with the object (read M left to right)"),
}


FRAME_MS = 16  # about 60 Hz


def number_locale() -> QLocale:
    """The locale of numbers shown in spin boxes: the interface language's decimal comma or
    point (1,5 in Czech, 1.5 in English), never a thousands separator."""
    locale = QLocale(QLocale.Language.Czech) if language() == "cs" else QLocale.c()
    locale.setNumberOptions(QLocale.NumberOption.OmitGroupSeparator)
    return locale


class _StepLabel(QWidget):
    """One line of text that never asks for a new layout.

    A QLabel calls updateGeometry() on every setText(), and that relays the whole window
    out; at 60 frames a second of Play that is most of a frame's work. This label has a
    fixed height, takes the width it is given (Ignored) and elides what does not fit, so
    ``setText`` only repaints it. The full text is in ``text()``, the tooltip and the
    accessible name.
    """

    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        self._text = ""
        self._elided: tuple[int, str] | None = None  # (width, elided text) of the last paint
        self.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Fixed)
        self.setFixedHeight(self.fontMetrics().height() + 4)

    def text(self) -> str:
        return self._text

    def setText(self, text: str) -> None:
        if text == self._text:
            return
        self._text = text
        self._elided = None
        self.setToolTip(text)
        self.setAccessibleName(text)
        self.update()

    def displayed_text(self) -> str:
        """The text as painted at the current width (ends with … when it does not fit)."""
        width = self.contentsRect().width()
        if self._elided is None or self._elided[0] != width:
            elided = self.fontMetrics().elidedText(self._text, Qt.TextElideMode.ElideRight, width)
            self._elided = (width, elided)
        return self._elided[1]

    def sizeHint(self) -> QSize:
        return QSize(self.fontMetrics().horizontalAdvance(self._text) + 4, self.height())

    def minimumSizeHint(self) -> QSize:
        return QSize(0, self.height())

    def paintEvent(self, event) -> None:
        painter = QPainter(self)
        painter.setPen(self.palette().color(QPalette.ColorRole.WindowText))
        align = Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignVCenter
        painter.drawText(self.contentsRect(), align, self.displayed_text())
        painter.end()


# One line of text that relays nothing out when it changes: the 3D canvas says with it what
# the step-through's current factor does.
OneLineLabel = _StepLabel


class QtStepControls(QWidget):
    def __init__(self, workbench, parent=None) -> None:
        super().__init__(parent)
        self.workbench = workbench
        self.setObjectName("stepControls")
        self.setAccessibleName(tr("Step-through"))

        self.slider = QSlider(Qt.Orientation.Horizontal)
        self.slider.setObjectName("stepSlider")
        self.slider.setAccessibleName(tr("Step"))
        self.slider.setToolTip(tr("Apply only the first k blocks (←/→ or [ and ], Home, End)"))
        self.slider.setTickPosition(QSlider.TickPosition.TicksBelow)
        self.slider.setTickInterval(1)
        self.slider.setSingleStep(1)
        self.slider.setPageStep(1)
        self.slider.valueChanged.connect(self._on_slider)

        self.play_button = QToolButton()
        self.play_button.setObjectName("playButton")
        self.play_button.setAccessibleName(tr("Play"))
        self.play_button.setToolTip(tr("Play: animate each block in turn"))
        self.play_button.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextBesideIcon)
        self.play_button.clicked.connect(self.toggle_play)

        self.speed_box = QDoubleSpinBox()
        self.speed_box.setObjectName("speedBox")
        self.speed_box.setAccessibleName(tr("Speed"))
        self.speed_box.setToolTip(tr("Seconds each block takes when playing"))
        self.speed_box.setRange(0.05, 60.0)
        self.speed_box.setDecimals(2)
        self.speed_box.setSingleStep(0.25)
        self.speed_box.setSuffix(tr(" s per block"))
        # "1,00 s na blok" in Czech: the number in the language's own decimal form.
        self.speed_box.setLocale(number_locale())
        # Typing "2.5" must not make three undo steps (2, 2., 2.5).
        self.speed_box.setKeyboardTracking(False)
        self.speed_box.valueChanged.connect(self._on_speed)

        self.reading_switch = QComboBox()
        self.reading_switch.setObjectName("readingSwitch")
        self.reading_switch.setAccessibleName(tr("Reading"))
        self.reading_switch.setToolTip(
            tr(
                "Both readings give the same M. Fixed axes: apply the rightmost block first. "
                "Moving axes: apply the leftmost block first, each to the frame the previous "
                "ones left."
            )
        )
        for value, text in READING_TEXTS.items():
            self.reading_switch.addItem(tr(text), value)
        # As wide as its longest text when there is room, narrower (elided) when not, so a
        # narrow centre column is not held open by a long sentence.
        full_width = self.reading_switch.sizeHint().width()
        self.reading_switch.setSizeAdjustPolicy(
            QComboBox.SizeAdjustPolicy.AdjustToMinimumContentsLengthWithIcon
        )
        self.reading_switch.setMinimumContentsLength(12)
        self.reading_switch.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Fixed)
        self.reading_switch.setMaximumWidth(full_width)
        self.reading_switch.currentIndexChanged.connect(self._on_reading)

        self.label = _StepLabel()
        self.label.setObjectName("stepLabel")

        self.reading_label = QLabel(tr("Reading:"))
        self.reading_label.setBuddy(self.reading_switch)
        top = QHBoxLayout()
        top.addWidget(self.play_button)
        top.addWidget(self.slider, 1)
        top.addWidget(self.speed_box)
        # The step text and the reading switch each have a row: the text ("block 2 of 3:
        # R(90°, 3, 2) — 50 %") can be long, and sharing a row made them run into each other.
        reading = QHBoxLayout()
        reading.addWidget(self.reading_label)
        reading.addWidget(self.reading_switch, 1)
        reading.addStretch(0)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 2, 4, 2)
        layout.setSpacing(2)
        layout.addLayout(top)
        layout.addWidget(self.label)
        layout.addLayout(reading)

        for key, handler in (("[", self.step_back), ("]", self.step_forward)):
            shortcut = QShortcut(QKeySequence(key), self)
            shortcut.setContext(Qt.ShortcutContext.WidgetWithChildrenShortcut)
            shortcut.activated.connect(handler)

        self._timer = QTimer(self)
        self._timer.setTimerType(Qt.TimerType.PreciseTimer)
        self._timer.setInterval(FRAME_MS)
        self._timer.timeout.connect(self._on_tick)
        self._clock = QElapsedTimer()
        self._play_from = 0.0

        subscribe(
            self,
            [
                (workbench.stack_changed, self._on_stack_change),
                (workbench.step_changed, self._on_step_change),
                (workbench.settings_changed, self._on_settings_change),
            ],
        )
        self._sync_all()

    # -- state → widgets --

    @property
    def count(self) -> int:
        return len(self.workbench.stack.blocks)

    def position(self) -> float:
        step = self.workbench.step
        return float(self.count) if step is None else float(step)

    @property
    def playing(self) -> bool:
        return self._timer.isActive()

    def _sync_all(self) -> None:
        self._sync_range()
        self._sync_settings()
        self._sync_play_button()

    def _sync_range(self) -> None:
        n = self.count
        with updating(self.slider):
            self.slider.setRange(0, n)
            self.slider.setValue(int(math.floor(self.position())))
        self.slider.setEnabled(n > 0)
        self.play_button.setEnabled(n > 0)
        self._sync_label()

    def _sync_settings(self) -> None:
        s = self.workbench.settings
        if abs(self.speed_box.value() - s.seconds_per_block) > 1e-9:
            with updating(self.speed_box):
                self.speed_box.setValue(s.seconds_per_block)
        index = self.reading_switch.findData(s.reading)
        if index != self.reading_switch.currentIndex():
            self.reading_switch.setCurrentIndex(index)

    def _sync_play_button(self) -> None:
        icon = (
            QStyle.StandardPixmap.SP_MediaPause
            if self.playing
            else QStyle.StandardPixmap.SP_MediaPlay
        )
        self.play_button.setIcon(self.style().standardIcon(icon))
        text = tr("Pause") if self.playing else tr("Play")
        self.play_button.setText(text)
        self.play_button.setAccessibleName(text)

    def block_at(self, k: int):
        """The k-th block in reading order (1-based): application order, or written order."""
        return self.workbench.stack.blocks[self.workbench.reading_index(k - 1)]

    def step_text(self) -> str:
        n = self.count
        if n == 0:
            return tr("no blocks yet: add one from the palette")
        pos = self.position()
        k = int(math.floor(pos))
        if pos == k:
            if k == 0:
                return tr("before block 1 of {n}: nothing applied (identity)", n=n)
            return tr("after block {k} of {n}: {label}", k=k, n=n, label=self._label(k))
        percent = int(round(100 * (pos - k)))
        return tr(
            "block {k} of {n}: {label} — {percent} %",
            k=k + 1,
            n=n,
            label=self._label(k + 1),
            percent=percent,
        )

    def _label(self, k: int) -> str:
        block = self.block_at(k)
        return block.label + ("" if block.enabled else tr(" (disabled)"))

    def _sync_label(self) -> None:
        self.label.setText(self.step_text())

    def _on_stack_change(self, old, new) -> None:
        self._sync_range()

    def _on_step_change(self) -> None:
        value = int(math.floor(self.position()))
        if self.slider.value() != value:
            with updating(self.slider):
                self.slider.setValue(value)
        self._sync_label()

    def _on_settings_change(self, old, new) -> None:
        self._sync_settings()
        if old.reading != new.reading:
            self._sync_label()
        if self.playing and old.seconds_per_block != new.seconds_per_block:
            self._rebase()

    # -- widgets → state --

    def set_position(self, position: float | None) -> None:
        """Show ``position`` blocks; the last position is 'all' (None), so new blocks show."""
        if position is not None and position >= self.count:
            position = None
        self.workbench.set_step(position)

    def _on_slider(self, value: int) -> None:
        self.pause()
        self.set_position(value)

    def step_back(self) -> None:
        self.pause()
        pos = self.position()
        self.set_position(max(0.0, math.ceil(pos) - 1.0))

    def step_forward(self) -> None:
        self.pause()
        self.set_position(min(float(self.count), math.floor(self.position()) + 1.0))

    def _on_speed(self, value: float) -> None:
        if abs(value - self.workbench.settings.seconds_per_block) > 1e-9:
            self.workbench.update_settings(seconds_per_block=value)

    def _on_reading(self, index: int) -> None:
        value = self.reading_switch.itemData(index)
        if value != self.workbench.settings.reading:
            self.workbench.update_settings(reading=value)

    # -- playing --

    def toggle_play(self) -> None:
        if self.playing:
            self.pause()
        else:
            self.play()

    def play(self) -> None:
        if self.count == 0 or self.playing:
            return
        if self.position() >= self.count:
            self.set_position(0.0)  # at the end Play means "from the start"
        self._rebase()
        self._timer.start()
        self._sync_play_button()

    def pause(self) -> None:
        if not self.playing:
            return
        self._timer.stop()
        self._sync_play_button()

    def _rebase(self) -> None:
        self._play_from = self.position()
        self._clock.start()

    def _on_tick(self) -> None:
        seconds = self._clock.elapsed() / 1000.0
        pos = self._play_from + seconds / self.workbench.settings.seconds_per_block
        if pos >= self.count:
            self.set_position(None)
            self.pause()
            return
        self.set_position(pos)

    def hideEvent(self, event) -> None:
        # A hidden tab must not keep animating (and redrawing) in the background.
        self.pause()
        super().hideEvent(event)
