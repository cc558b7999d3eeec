"""The angles: the sequence and frame, three fields and sliders, the E notation, and the line
that says which ring is which factor of R = R₁·R₂·R₃.

Fields take the notation's expressions ("90/2", "pi/4", "45deg"); Up/Down and the wheel step
by 1° (Shift 10°, Alt or Ctrl 0.1°). A slider drag is one undo step; Shift while dragging a
slider moves it ten times finer.
"""

from __future__ import annotations

import math

from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import (
    QComboBox,
    QGridLayout,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QSizePolicy,
    QSlider,
    QVBoxLayout,
    QWidget,
)

from state import i18n
from state.gimbal.document import Gimbal, GimbalError, degrees_text, parse_euler
from state.gimbal.interaction import SNAP_DEG, snap_to_lock
from state.i18n import N_, tr
from transforms import euler
from widgets import style
from widgets.common.binding import subscribe

GREEK = ("α", "β", "γ")
RING_WORDS = (N_("outer"), N_("middle"), N_("inner"))
AIRCRAFT = {"Z": N_("yaw"), "Y": N_("pitch"), "X": N_("roll")}
SLIDER_SCALE = 10  # slider units per degree
STEP_DEG = 1.0


def factor_name(axis: str, angle_index: int) -> str:
    """Rz(α): the rotation about ``axis`` by the written angle ``angle_index``."""
    return f"R{axis.lower()}({GREEK[angle_index]})"


def factors_text(doc: Gimbal) -> str:
    """The product R = R₁·R₂·R₃ with each ring's factor, and how the sequence reads."""
    axes, order = doc.derived().intrinsic
    factors = [factor_name(a, i) for a, i in zip(axes, order)]
    seq = doc.sequence
    line = tr(
        "R = {product}: the outer ring is {outer}, the middle ring {middle}, the inner ring "
        "{inner} (it carries the airplane).",
        product="·".join(factors),
        outer=factors[0],
        middle=factors[1],
        inner=factors[2],
    )
    letters = seq.upper()
    names = dict(first=GREEK[0], second=GREEK[1], third=GREEK[2])
    if seq.islower():
        how = tr(
            "Extrinsic: first {first} about the fixed {a1}, then {second} about the fixed {a2}, "
            "then {third} about the fixed {a3}; as a gimbal that is the intrinsic {intrinsic}.",
            a1=letters[0].lower(),
            a2=letters[1].lower(),
            a3=letters[2].lower(),
            intrinsic=axes,
            **names,
        )
    else:
        how = tr(
            "Intrinsic: {first} about {a1}, then {second} about the turned {a2}′, then {third} "
            "about the twice-turned {a3}″.",
            a1=letters[0].lower(),
            a2=letters[1].lower(),
            a3=letters[2].lower(),
            **names,
        )
    return line + " " + how


class QtFineSlider(QSlider):
    """A slider that moves ten times finer while Shift is held during a drag."""

    def __init__(self, parent=None):
        super().__init__(Qt.Orientation.Horizontal, parent)
        self._anchor: tuple[float, int] | None = None
        self.fine = False  # Shift held during the drag (no snapping then)

    def mousePressEvent(self, ev):  # noqa: N802
        self.fine = bool(ev.modifiers() & Qt.KeyboardModifier.ShiftModifier)
        super().mousePressEvent(ev)
        self._anchor = (ev.position().x(), self.sliderPosition())

    def mouseMoveEvent(self, ev):  # noqa: N802
        fine = bool(ev.modifiers() & Qt.KeyboardModifier.ShiftModifier)
        self.fine = fine
        if fine and self.isSliderDown() and self._anchor is not None:
            x0, v0 = self._anchor
            units_per_px = (self.maximum() - self.minimum()) / max(self.width(), 1)
            self.setSliderPosition(round(v0 + (ev.position().x() - x0) * units_per_px / 10))
            ev.accept()
            return
        super().mouseMoveEvent(ev)
        self._anchor = (ev.position().x(), self.sliderPosition())

    def mouseReleaseEvent(self, ev):  # noqa: N802
        self._anchor = None
        super().mouseReleaseEvent(ev)
        self.fine = False


class QtAngleField(QLineEdit):
    """One angle as text; arrows and the wheel step it."""

    stepped = Signal(float)  # degrees to add

    def keyPressEvent(self, ev):  # noqa: N802
        if ev.key() in (Qt.Key.Key_Up, Qt.Key.Key_Down):
            self.stepped.emit(_step(ev.modifiers()) * (1 if ev.key() == Qt.Key.Key_Up else -1))
            ev.accept()
            return
        super().keyPressEvent(ev)

    def wheelEvent(self, ev):  # noqa: N802
        notches = ev.angleDelta().y() / 120.0
        if notches:
            self.stepped.emit(_step(ev.modifiers()) * notches)
        ev.accept()


def _step(mods) -> float:
    if mods & Qt.KeyboardModifier.ShiftModifier:
        return 10 * STEP_DEG
    if mods & (Qt.KeyboardModifier.AltModifier | Qt.KeyboardModifier.ControlModifier):
        return 0.1 * STEP_DEG
    return STEP_DEG


class QtAngleControls(QWidget):
    """The sequence, the frame, three angle rows, the E text and the product line."""

    status = Signal(str)  # an error to show in the status bar ("" clears it)

    def __init__(self, document: Gimbal, parent=None):
        super().__init__(parent)
        self.doc = document
        self.setObjectName("eulerAngles")
        self._drag_serial = 0
        self._keep: tuple[int, ...] = ()  # angles an exercise holds at the step's values
        self._sequence_fixed = False  # an exercise holds the sequence
        self._shown_sequence = None
        self._errors: dict = {}  # widget → its error tooltip, while it shows an error
        outer = QVBoxLayout(self)
        outer.setContentsMargins(6, 6, 6, 6)

        top = QGridLayout()
        top.setColumnStretch(1, 1)
        self.sequence = QComboBox()
        self.sequence.setObjectName("eulerSequence")
        self.sequence.setAccessibleName(tr("Sequence"))
        for seq in euler.TAIT_BRYAN + euler.PROPER:
            family = tr("Tait–Bryan") if seq in euler.TAIT_BRYAN else tr("proper Euler")
            self.sequence.addItem(f"{seq}  ({family})", seq)
        self.frame = QComboBox()
        self.frame.setObjectName("eulerFrame")
        self.frame.setAccessibleName(tr("Frame"))
        self.frame.addItem(tr("intrinsic (turning axes)"), "intrinsic")
        self.frame.addItem(tr("extrinsic (fixed axes)"), "extrinsic")
        seq_label = QLabel(tr("Sequence:"))
        seq_label.setBuddy(self.sequence)
        frame_label = QLabel(tr("Frame:"))
        frame_label.setBuddy(self.frame)
        # One row each, as wide as their longest item: a cut "intrinsic (turning axe" reads
        # as a typo, in Czech as much as in English.
        for row, (label, combo) in enumerate(
            ((seq_label, self.sequence), (frame_label, self.frame))
        ):
            combo.setSizeAdjustPolicy(QComboBox.SizeAdjustPolicy.AdjustToContents)
            top.addWidget(label, row, 0)
            top.addWidget(combo, row, 1, Qt.AlignmentFlag.AlignLeft)
        outer.addLayout(top)

        # Each angle: its label on a line of its own (the whole width, so it is never cut),
        # then its field and a slider as wide as the column allows (a narrow one moves
        # several degrees a pixel).
        grid = QGridLayout()
        grid.setColumnStretch(1, 1)
        grid.setVerticalSpacing(2)
        self.labels, self.fields, self.sliders = [], [], []
        for i in range(3):
            label = QLabel()
            label.setObjectName(f"eulerAngle{i}Label")
            label.setWordWrap(True)
            field = QtAngleField()
            field.setObjectName(f"eulerAngle{i}")
            field.setAccessibleName(GREEK[i])
            field.setToolTip(
                tr(
                    "Type an angle (degrees unless a unit: 45, 90/2, pi/4, 30deg); Up/Down step "
                    "1°, Shift 10°, Alt or Ctrl 0.1°"
                )
            )
            field.setMaximumWidth(90)
            field.setMinimumWidth(70)
            field.setAlignment(Qt.AlignmentFlag.AlignRight)
            label.setBuddy(field)
            slider = QtFineSlider()
            slider.setObjectName(f"eulerAngle{i}Slider")
            slider.setAccessibleName(GREEK[i])
            slider.setRange(-180 * SLIDER_SCALE, 180 * SLIDER_SCALE)
            slider.setSingleStep(SLIDER_SCALE)
            slider.setPageStep(10 * SLIDER_SCALE)
            slider.setToolTip(
                tr("Drag to turn the ring; hold Shift for fine control")
                if i != 1
                else tr(
                    "Drag to turn the ring; near the lock it snaps onto it, hold Shift for "
                    "fine control"
                )
            )
            slider.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Fixed)
            slider.setMinimumWidth(120)
            grid.addWidget(label, 2 * i, 0, 1, 2)
            grid.addWidget(field, 2 * i + 1, 0)
            grid.addWidget(slider, 2 * i + 1, 1)
            self.labels.append(label)
            self.fields.append(field)
            self.sliders.append(slider)
            field.editingFinished.connect(lambda i=i: self._on_field(i))
            field.stepped.connect(lambda deg, i=i: self._on_step(i, deg))
            slider.sliderPressed.connect(self._on_slider_press)
            slider.valueChanged.connect(lambda v, i=i: self._on_slider(i, v))
            slider.sliderReleased.connect(self._on_slider_release)
        outer.addLayout(grid)

        text_row = QHBoxLayout()
        text_label = QLabel(tr("Euler angles:"))
        self.text = QLineEdit()
        self.text.setObjectName("eulerText")
        self.text.setToolTip(tr("The whole pose in the notation, e.g. E(ZYX, 40, 90, 10)"))
        text_label.setBuddy(self.text)
        text_row.addWidget(text_label)
        text_row.addWidget(self.text, 1)
        outer.addLayout(text_row)
        self.text.editingFinished.connect(self._on_text)
        # What was wrong with the last input, under the fields, until it is corrected: a
        # tooltip or the status bar alone is gone once the focus moves on.
        self.error = QLabel()
        self.error.setObjectName("eulerError")
        self.error.setWordWrap(True)
        self.error.setStyleSheet(f"color: {style.COLORS['error']};")
        self.error.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.error.hide()
        outer.addWidget(self.error)

        self.factors = QLabel()
        self.factors.setObjectName("eulerFactors")
        self.factors.setWordWrap(True)
        self.factors.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        outer.addWidget(self.factors)
        outer.addStretch(1)

        self._tooltips = {w: w.toolTip() for w in (*self.fields, self.text)}
        self.sequence.activated.connect(self._on_sequence)
        self.frame.activated.connect(self._on_frame)
        subscribe(
            self,
            [
                (document.pose_changed, self._on_pose_change),
                (document.settings_changed, self._on_settings_change),
            ],
        )
        self.refresh()

    def resizeEvent(self, ev):  # noqa: N802
        super().resizeEvent(ev)
        self._fit_height()

    def _fit_height(self) -> None:
        # Word-wrapped labels need more lines when the column is narrow (and in Czech): ask
        # the splitter for the height the text takes at this width, so nothing is cut off.
        height = self.layout().totalHeightForWidth(self.width())
        if height > 0 and height != self.minimumHeight():
            self.setMinimumHeight(height)

    # -- from the document --

    def refresh(self) -> None:
        """Show the document. Only what changed is touched: a slider step sets one field, one
        slider and the E text, not the sequence, the labels or the product line (a style
        sheet set again, even to the same text, restyles the widget)."""
        doc = self.doc
        decimals = doc.settings.decimals
        seq = doc.sequence
        if self._shown_sequence != (seq, i18n.language()):
            self._shown_sequence = (seq, i18n.language())
            self.sequence.setCurrentIndex(self.sequence.findData(seq.upper()))
            self.frame.setCurrentIndex(0 if doc.frame == "intrinsic" else 1)
            _, order = doc.derived().intrinsic
            tait_bryan = euler.is_tait_bryan(seq)
            for i in range(3):
                axis = seq.upper()[i]
                text = f"<b>{GREEK[i]}</b> " + tr(
                    "about {axis}, {ring} ring",
                    axis=axis.lower(),
                    ring=tr(RING_WORDS[order.index(i)]),
                )
                if tait_bryan:
                    text += f" · {tr(AIRCRAFT[axis])}"
                color = style.COLORS[f"frame_{axis.lower()}"]
                self.labels[i].setText(f"<span style='color:{color}'>■</span> {text}")
            self.factors.setText(factors_text(doc))
        for i in range(3):
            value = doc.angles[i]
            field = self.fields[i]
            shown = degrees_text(value, decimals) + "°"
            if field.text() != shown:
                field.setText(shown)
            self._clear_error(field)
            slider = self.sliders[i]
            position = round(math.degrees(math.remainder(value, 2 * math.pi)) * SLIDER_SCALE)
            if not slider.isSliderDown() and slider.value() != position:
                slider.blockSignals(True)
                slider.setValue(position)
                slider.blockSignals(False)
        text = doc.pose.text()
        if self.text.text() != text:
            self.text.setText(text)
            if not self.text.hasFocus():
                self.text.setCursorPosition(0)  # the sequence's name in view, not the end
        self._clear_error(self.text)

    def _on_pose_change(self, old, new) -> None:
        self.refresh()

    def _on_settings_change(self, old, new) -> None:
        if old.decimals != new.decimals:
            self.refresh()

    # -- to the document --

    def _error(self, widget: QWidget, exc: GimbalError) -> None:
        widget.setStyleSheet(f"border: 2px solid {style.COLORS['error']};")
        widget.setToolTip(str(exc))
        self._errors[widget] = str(exc)
        self._show_errors()
        self.status.emit(str(exc))

    def _clear_error(self, widget: QWidget) -> None:
        if widget in self._errors:
            del self._errors[widget]
            widget.setStyleSheet("")
            widget.setToolTip(self._tooltips[widget])
            self._show_errors()

    def _show_errors(self) -> None:
        text = "\n".join(self._errors.values())
        if text != self.error.text() or bool(text) != self.error.isVisibleTo(self):
            self.error.setText(text)
            self.error.setVisible(bool(text))
            self._fit_height()

    def _on_field(self, i: int) -> None:
        field = self.fields[i]
        shown = degrees_text(self.doc.angles[i], self.doc.settings.decimals)
        if field.text().strip() in (shown + "°", shown):
            self._clear_error(field)
            return  # left as shown: the exact angle stays (not its rounded text)
        text = field.text().replace("−", "-").replace("°", "deg").strip()
        try:
            self.doc.set_angle_text(i, text)
        except GimbalError as exc:
            self._error(field, exc)
            return
        self.status.emit("")
        self.refresh()

    def _on_step(self, i: int, degrees: float) -> None:
        value = self.doc.angles[i] + math.radians(degrees)
        self.doc.set_angle(i, value, merge_key=("angle keys", i))

    def _on_slider_press(self) -> None:
        self._drag_serial += 1
        self.doc.end_drag()

    def _on_slider(self, i: int, value: int) -> None:
        slider = self.sliders[i]
        down = slider.isSliderDown()
        key = ("slider", i, self._drag_serial) if down else ("slider keys", i)
        angle = math.radians(value / SLIDER_SCALE)
        if down and not slider.fine:
            # Within two degrees, or a pixel and a half where the slider is coarser.
            per_pixel = 360.0 / max(slider.width(), 1)
            within = max(SNAP_DEG, 1.5 * per_pixel)
            angle = snap_to_lock(self.doc.sequence, i, angle, within)
        current = math.degrees(math.remainder(self.doc.angles[i], 2 * math.pi))
        if round(current * SLIDER_SCALE) == round(math.degrees(angle) * SLIDER_SCALE):
            return
        self.doc.set_angle(i, angle, merge_key=key)

    def _on_slider_release(self) -> None:
        self.doc.end_drag()
        self.refresh()  # a snapped drag: the handle goes where the angle is

    def hold(self, keep, sequence_fixed: bool) -> None:
        """While an exercise holds them: the kept angles' fields and sliders and (with
        ``sequence_fixed``) the sequence and frame menus are off, and the E field takes no
        other sequence and no other value of a kept angle."""
        self._keep, self._sequence_fixed = tuple(keep), bool(sequence_fixed)
        self.sequence.setEnabled(not self._sequence_fixed)
        self.frame.setEnabled(not self._sequence_fixed)
        for i in range(3):
            held = i in self._keep
            self.fields[i].setEnabled(not held)
            self.sliders[i].setEnabled(not held)

    def _held_text_problem(self, text: str) -> str | None:
        """Why the exercise does not let the E field take ``text`` (None: it may)."""
        if not (self._keep or self._sequence_fixed):
            return None
        try:
            seq, angles = parse_euler(text)
        except GimbalError:
            return None  # the document says what is wrong with it
        doc = self.doc
        if self._sequence_fixed and seq != doc.sequence:
            return tr(
                "This exercise keeps the {seq} gimbal: write the angles as E({seq}, …).",
                seq=doc.sequence,
            )
        moved = [
            i
            for i in self._keep
            if seq != doc.sequence
            or abs(math.remainder(angles[i] - doc.angles[i], 2 * math.pi)) > 1e-9
        ]
        if moved:
            return tr(
                "This exercise keeps {names} as they are: change only {others}.",
                names=", ".join(GREEK[i] for i in self._keep),
                others=", ".join(GREEK[i] for i in range(3) if i not in self._keep),
            )
        return None

    def _on_text(self) -> None:
        text = self.text.text()
        if text == self.doc.pose.text():
            return
        problem = self._held_text_problem(text)
        if problem is not None:
            self._error(self.text, GimbalError(problem))
            return
        try:
            self.doc.set_euler_text(text)
        except GimbalError as exc:
            self._error(self.text, exc)
            return
        self.status.emit("")

    def _on_sequence(self, index: int) -> None:
        letters = self.sequence.itemData(index)
        seq = letters if self.doc.frame == "intrinsic" else letters.lower()
        self.doc.set_sequence(seq)
        self.refresh()

    def _on_frame(self, index: int) -> None:
        self.doc.set_frame(self.frame.itemData(index))
        self.refresh()
