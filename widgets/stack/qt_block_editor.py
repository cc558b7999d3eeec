"""Parameter editors for one block of the stack: a field per parameter, and a slider.

Fields accept the notation's expressions (``pi/4``, ``30deg``, ``sqrt(2)/2``); the
workbench re-parses the whole block, so a field can never put a value into the stack
that the notation would refuse. Stepping: Up/Down or the mouse wheel change an angle
by 5° and any other number by 0.1; with Shift the step is ten times finer (0.5°,
0.01); Page Up/Page Down step ten times coarser (50°, 1).

Typing is applied after a short pause (FIELD_PAUSE_MS), on Enter or on focus-out, and
only when the text is valid as a whole: a half-typed ``1e999`` never puts ``1e99`` into
the stack. Invalid text is marked with the reason; on focus-out it gives way to the value
in force again. Esc brings back the value the field had when it got focus (undoing the
live edits of this visit). The document refuses values it cannot draw (beyond ±1e12 for
translations, scales, shears, matrix entries and centres); the field shows its reason.

Scrubbing: dragging a field sideways changes its value by SCRUB_DEG_PER_PX degrees (or
SCRUB_UNITS_PER_PX) per pixel, a tenth of that with Shift, in whole 5° (0.1) steps with
Ctrl: the fine control a 75 px slider for 720° cannot give.

Undo: each visit of a field (focus in .. focus out or Enter), each slider drag and each
scrub (press .. release) carries its own merge key, so it is one undo step however many
live edits it made.
"""

from __future__ import annotations

import itertools
import math

from PySide6.QtCore import QEvent, QObject, Qt, QTimer, Signal
from PySide6.QtGui import QKeySequence
from PySide6.QtWidgets import (
    QGridLayout,
    QLabel,
    QLineEdit,
    QSizePolicy,
    QSlider,
    QVBoxLayout,
    QWidget,
)

from state.i18n import tr
from state.notation import NotationError, evaluate_expression
from state.workbench import replace_param
from widgets.common.binding import acting_as, current_origin, updating
from widgets.stack.qt_stack_model import elide_literals, operation_message
from widgets.style import COLORS

ANGLE_STEP_DEG = 5.0
NUMBER_STEP = 0.1
FINE = 0.1  # Shift
COARSE = 10.0  # Page Up / Page Down
# Scrubbing a field: degrees (or units) per pixel dragged; Shift is FINE times that, Ctrl
# snaps to ANGLE_STEP_DEG (or NUMBER_STEP). 360° is then 720 px, far more than the slider's.
SCRUB_DEG_PER_PX = 0.5
SCRUB_UNITS_PER_PX = 0.01
SCRUB_THRESHOLD_PX = 4
SESSION_IDLE_MS = 800  # a wheel or keyboard run on a slider ends after this pause
FIELD_PAUSE_MS = 350  # typed text is applied after this pause in typing (or on Enter)

# Display names as in the lecture; the notation's ASCII names stay the objectNames.
_ANGLE_NAMES = {"a": "α", "alpha": "α", "angle": "α", "b": "β", "c": "γ"}

_INVALID_CSS = f"QLineEdit {{ border: 2px solid {COLORS['error']}; border-radius: 3px; }}"


def display_name(name: str, is_angle: bool, block=None) -> str:
    """The lecture's name of a parameter: α for an angle, but ω for the angle of the 3D
    rotation about an axis R(ω, v, P) (in chapter 3, α is the tilt of Rx(α))."""
    if not is_angle:
        return name
    if block is not None and block.kind == "R" and block.dim == 3 and name == "a":
        return "ω"
    return _ANGLE_NAMES.get(name, name)


def matrix_grid(block) -> bool:
    """Whether ``block``'s fields are laid out as the matrix they fill (a 3D M block: three
    rows of four, under them the fixed row 0 0 0 1), not one row per parameter."""
    return block is not None and block.kind == "M" and block.dim == 3


def param_names(block) -> list[str]:
    """The lecture's names of ``block``'s parameters (from state.notation.KINDS)."""
    from state.notation import KINDS

    spec = KINDS.get(block.kind)
    if spec is not None:
        arity = spec.arities.get(block.dim) or []
        options = [arity] if arity and isinstance(arity[0], str) else list(arity)
        for option in options:
            if len(option) == len(block.params):
                return list(option)
    return [f"p{i + 1}" for i in range(len(block.params))]


def angle_params(block) -> set[str]:
    from state.notation import KINDS

    spec = KINDS.get(block.kind)
    return set(getattr(spec, "angle_params", ()) or ()) if spec is not None else set()


def slider_range(block, index: int, name: str, is_angle: bool) -> tuple[float, float, int] | None:
    """(minimum, maximum, slider ticks per unit) where a range makes sense, else None."""
    if is_angle:
        return (-360.0, 360.0, 1)
    if block.kind == "M":
        row_length = block.dim + 1
        return (-10.0, 10.0, 100) if index % row_length == block.dim else (-3.0, 3.0, 100)
    if name in ("dx", "dy", "dz", "px", "py", "pz"):
        return (-10.0, 10.0, 100)
    if name in ("sx", "sy", "sz", "k", "shx", "shy", "hx", "hy", "hz"):
        return (-3.0, 3.0, 100)
    if block.kind == "Q" or name in ("ax", "ay", "az"):
        return (-1.0, 1.0, 100)
    return None


def format_number(x: float) -> str:
    """A short, exact-enough literal that parses back (no "-0", no 0.30000000000000004)."""
    x = round(float(x), 9)
    if x == 0:
        x = 0.0
    text = f"{x:.10g}"
    return text


class ParamField(QLineEdit):
    """A line edit that also steps its value with the arrow keys and the mouse wheel, and
    scrubs it when dragged sideways (a slider of any length: the whole screen)."""

    stepped = Signal(float)  # signed number of steps (fine steps are 0.1, coarse 10)
    scrub_started = Signal()
    scrubbed = Signal(float, bool)  # pixels moved since the last report, snap to coarse steps
    scrub_finished = Signal()
    focus_entered = Signal()
    focus_left = Signal()
    escape_pressed = Signal()

    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        self._wheel_rest = 0
        self._press_x: float | None = None  # where the left button went down
        self._last_x = 0.0
        self._scrubbing = False

    @property
    def scrubbing(self) -> bool:
        return self._scrubbing

    # A press and release without moving is a click (the cursor goes there); a sideways
    # drag of a few pixels turns into scrubbing, and selecting text by dragging gives way.
    def mousePressEvent(self, event) -> None:
        if event.button() == Qt.MouseButton.LeftButton:
            self._press_x = self._last_x = event.position().x()
        super().mousePressEvent(event)

    def mouseMoveEvent(self, event) -> None:
        if self._press_x is None or not event.buttons() & Qt.MouseButton.LeftButton:
            super().mouseMoveEvent(event)
            return
        x = event.position().x()
        if not self._scrubbing:
            if abs(x - self._press_x) < SCRUB_THRESHOLD_PX:
                return
            self._scrubbing = True
            self._last_x = self._press_x
            self.deselect()
            self.setCursor(Qt.CursorShape.SizeHorCursor)
            self.scrub_started.emit()
        mods = event.modifiers()
        dx = x - self._last_x
        self._last_x = x
        if mods & Qt.KeyboardModifier.ShiftModifier:
            dx *= FINE
        self.scrubbed.emit(dx, bool(mods & Qt.KeyboardModifier.ControlModifier))
        event.accept()

    def mouseReleaseEvent(self, event) -> None:
        if event.button() == Qt.MouseButton.LeftButton:
            self._press_x = None
            if self._scrubbing:
                self._scrubbing = False
                self.unsetCursor()
                self.scrub_finished.emit()
                event.accept()
                return
        super().mouseReleaseEvent(event)

    # Ctrl+Z / Ctrl+Shift+Z take back what was typed and not yet applied; with nothing of
    # that they are the document's Undo and Redo (the window's shortcuts): QLineEdit's own
    # history would bring an applied value back as a new edit. Applying the text forgets the
    # typing (forget_typing), so the field's history is only ever the unapplied part.
    @staticmethod
    def _history_key(event) -> str | None:
        if event.matches(QKeySequence.StandardKey.Undo):
            return "undo"
        combo = event.keyCombination().toCombined()
        redo_keys = (
            QKeySequence("Ctrl+Shift+Z")[0].toCombined(),
            QKeySequence("Ctrl+Y")[0].toCombined(),
        )
        if event.matches(QKeySequence.StandardKey.Redo) or combo in redo_keys:
            return "redo"
        return None

    def _owns_history_key(self, event) -> bool:
        which = self._history_key(event)
        if which is None:
            return True
        return self.isUndoAvailable() if which == "undo" else self.isRedoAvailable()

    def event(self, event) -> bool:
        if event.type() == QEvent.Type.ShortcutOverride and not self._owns_history_key(event):
            event.ignore()  # not the field's: the window's Undo / Redo takes the key
            return True
        return super().event(event)

    def forget_typing(self) -> None:
        """The text was applied: clear the field's own undo history (the cursor stays)."""
        if not (self.isUndoAvailable() or self.isRedoAvailable()):
            return
        cursor = self.cursorPosition()
        with updating(self):
            self.setText(self.text())
        self.setCursorPosition(cursor)

    def keyPressEvent(self, event) -> None:
        if not self._owns_history_key(event):
            event.ignore()  # no window took it: nothing, never an old text as a new edit
            return
        key = event.key()
        fine = bool(event.modifiers() & Qt.KeyboardModifier.ShiftModifier)
        if key in (Qt.Key.Key_Up, Qt.Key.Key_Down):
            sign = 1.0 if key == Qt.Key.Key_Up else -1.0
            self.stepped.emit(sign * (FINE if fine else 1.0))
            event.accept()
            return
        if key in (Qt.Key.Key_PageUp, Qt.Key.Key_PageDown):
            sign = 1.0 if key == Qt.Key.Key_PageUp else -1.0
            self.stepped.emit(sign * COARSE)
            event.accept()
            return
        if key == Qt.Key.Key_Escape:
            self.escape_pressed.emit()
            event.accept()
            return
        super().keyPressEvent(event)

    def wheelEvent(self, event) -> None:
        delta = event.angleDelta()
        # Some platforms turn Shift+wheel into a horizontal scroll.
        amount = delta.y() or delta.x()
        self._wheel_rest += amount
        notches = int(self._wheel_rest / 120)
        if notches:
            self._wheel_rest -= notches * 120
            fine = bool(event.modifiers() & Qt.KeyboardModifier.ShiftModifier)
            self.stepped.emit(notches * (FINE if fine else 1.0))
        event.accept()

    def focusInEvent(self, event) -> None:
        super().focusInEvent(event)
        # The field's own context menu neither ends nor starts a visit.
        if event.reason() != Qt.FocusReason.PopupFocusReason:
            self.focus_entered.emit()

    def focusOutEvent(self, event) -> None:
        super().focusOutEvent(event)
        if event.reason() != Qt.FocusReason.PopupFocusReason:
            self.focus_left.emit()


class _ParamRow:
    """The widgets and the undo session of one parameter."""

    def __init__(self, index: int, name: str, is_angle: bool, rng) -> None:
        self.index = index
        self.name = name
        self.shown = name  # the lecture's name (α, ω) the field is labelled with
        self.in_grid = False  # one of the twelve fields of a 4×4 matrix
        self.is_angle = is_angle
        self.range = rng
        self.field: ParamField | None = None
        self.slider: QSlider | None = None
        self.error: QLabel | None = None
        self.value: QLabel | None = None
        self.label: QLabel | None = None
        self.field_key = None
        self.slider_key = None
        self.wheel_key = None
        self.scrub_key = None
        self.scrub_value = 0.0  # the unsnapped value while scrubbing (degrees for angles)
        self.invalid: str | None = None
        self.help = ""
        # The block when the field got focus (or Enter was last pressed): what Esc restores.
        self.entry_block = None
        # Set when the row's widgets are being thrown away, so their last focus-out
        # cannot write an old field's text into the block that replaced it.
        self.dead = False


class _SliderFocusWatcher(QObject):
    def __init__(self, on_focus_out, parent=None) -> None:
        super().__init__(parent)
        self._on_focus_out = on_focus_out

    def eventFilter(self, obj, event) -> bool:
        if event.type() == QEvent.Type.FocusOut:
            self._on_focus_out(obj)
        return False


class QtBlockEditor(QWidget):
    """Fields and sliders for the parameters of block ``block_index`` of the stack."""

    def __init__(self, workbench, parent=None) -> None:
        super().__init__(parent)
        self.setObjectName("blockEditor")
        self.setAccessibleName(tr("Parameters"))
        self._workbench = workbench
        self._index = -1
        self._signature = None
        self._rows: list[_ParamRow] = []
        self._keys = itertools.count(1)
        self._watcher = _SliderFocusWatcher(self._on_slider_focus_out, self)

        self._title = QLabel(self)
        self._title.setObjectName("blockTitle")
        self._title.setWordWrap(True)
        self._grid_host = QWidget(self)
        self._grid = QGridLayout(self._grid_host)
        self._grid.setContentsMargins(0, 0, 0, 0)
        self._grid.setHorizontalSpacing(8)
        self._grid.setVerticalSpacing(2)
        self._grid.setColumnStretch(1, 3)
        self._grid.setColumnStretch(2, 2)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self._title)
        layout.addWidget(self._grid_host)
        layout.addStretch(1)  # in a taller pane the fields stay under the title

        self._idle = QTimer(self)
        self._idle.setSingleShot(True)
        self._idle.setInterval(SESSION_IDLE_MS)
        self._idle.timeout.connect(self._end_idle_sessions)
        # One field is typed into at a time: its text is applied when this pause runs out.
        self._typing = QTimer(self)
        self._typing.setSingleShot(True)
        self._typing.setInterval(FIELD_PAUSE_MS)
        self._typing.timeout.connect(self._on_typing_pause)
        self._typing_row: _ParamRow | None = None

        handler = self._on_stack_change
        workbench.stack_changed.connect(handler)
        self.destroyed.connect(lambda *_: workbench.stack_changed.disconnect(handler))
        self._rebuild()

    # -- public --

    @property
    def block_index(self) -> int:
        return self._index

    def set_block_index(self, index: int) -> None:
        if index == self._index:
            return
        self._close_sessions()
        self._index = index
        self._rebuild()

    def field(self, name: str) -> ParamField | None:
        """The field of parameter ``name`` (the notation's name: "a", "dx", "px" ...)."""
        row = self._row(name)
        return row.field if row else None

    def slider(self, name: str) -> QSlider | None:
        row = self._row(name)
        return row.slider if row else None

    def error_text(self, name: str) -> str:
        row = self._row(name)
        return (row.invalid or "") if row else ""

    def names(self) -> list[str]:
        return [r.name for r in self._rows]

    # -- building --

    def _block(self):
        blocks = self._workbench.stack.blocks
        return blocks[self._index] if 0 <= self._index < len(blocks) else None

    def _row(self, name: str) -> _ParamRow | None:
        return next((r for r in self._rows if r.name == name), None)

    def _rebuild(self) -> None:
        from widgets.stack.qt_stack_model import block_title, subscript

        block = self._block()
        self._signature = _signature(block)
        self._typing.stop()
        self._typing_row = None
        for row in self._rows:
            row.dead = True
        while self._grid.count():
            widget = self._grid.takeAt(0).widget()
            if widget is not None:
                # Deleted later (a focused field may be inside its own key handler); until
                # then nameless, so findChild never returns a widget of the old block.
                for child in (widget, *widget.findChildren(QWidget)):
                    child.setObjectName("")
                widget.hide()
                widget.deleteLater()
        self._rows = []
        if block is None:
            self._title.setText(tr("Select a block in the stack to edit its parameters."))
            return
        title = f"B{subscript(self._index + 1)} · {block_title(block)}"
        seq = getattr(block, "seq", None)
        if seq:
            title += " · " + tr("sequence {seq}", seq=seq)
        self._title.setText(f"<b>{title}</b>")
        self._title.setAccessibleName(title)
        if not block.params:
            self._title.setText(f"<b>{title}</b> — {tr('This block has no parameters.')}")
        angles = angle_params(block)
        for i, name in enumerate(param_names(block)):
            is_angle = name in angles
            rng = None if matrix_grid(block) else slider_range(block, i, name, is_angle)
            row = _ParamRow(i, name, is_angle, rng)
            row.shown = display_name(name, is_angle, block)
            self._rows.append(row)
        if matrix_grid(block):
            self._build_matrix(block_title(block))
        else:
            for i, row in enumerate(self._rows):
                self._build_row(row, block_title(block), 2 * i)
        # Tab goes from value field to value field; the sliders follow the last field, so
        # they are reachable from the keyboard without standing in between.
        chain = [r.field for r in self._rows] + [r.slider for r in self._rows if r.slider]
        for a, b in zip(chain, chain[1:]):
            QWidget.setTabOrder(a, b)
        self._refresh(block)

    def _make_field(self, row: _ParamRow, block_name: str, host: QWidget) -> None:
        """The value field of ``row`` with its help and signals, and its error and value
        labels (not yet placed)."""
        shown = row.shown
        field = ParamField(host)
        field.setObjectName(f"param_{row.name}")
        field.setAccessibleName(tr("Parameter {name} of {block}", name=shown, block=block_name))
        step = f"{ANGLE_STEP_DEG:g}°" if row.is_angle else f"{NUMBER_STEP:g}"
        fine = f"{ANGLE_STEP_DEG * FINE:g}°" if row.is_angle else f"{NUMBER_STEP * FINE:g}"
        coarse = f"{ANGLE_STEP_DEG * COARSE:g}°" if row.is_angle else f"{NUMBER_STEP * COARSE:g}"
        row.help = " ".join(
            (
                tr("Accepts expressions: pi/4, 30deg, sqrt(2)/2."),
                tr(
                    "Up/Down or the mouse wheel: ±{step}; with Shift ±{fine}; "
                    "Page Up/Down: ±{coarse}.",
                    step=step,
                    fine=fine,
                    coarse=coarse,
                ),
                tr("Esc restores the value in force."),
                tr(
                    "Drag sideways to change it: {rate} per pixel, with Shift finer, with Ctrl "
                    "in steps of {step}.",
                    rate=f"{SCRUB_DEG_PER_PX:g}°" if row.is_angle else f"{SCRUB_UNITS_PER_PX:g}",
                    step=step,
                ),
            )
        )
        field.setToolTip(row.help)
        field.setPlaceholderText(shown)
        field.focus_entered.connect(lambda r=row: self._on_field_focus_in(r))
        field.focus_left.connect(lambda r=row: self._on_field_focus_out(r))
        field.textEdited.connect(lambda text, r=row: self._on_field_edited(r, text))
        field.returnPressed.connect(lambda r=row: self._on_field_enter(r))
        field.stepped.connect(lambda steps, r=row: self._on_field_step(r, steps))
        field.escape_pressed.connect(lambda r=row: self._on_field_escape(r))
        field.scrub_started.connect(lambda r=row: self._on_scrub_start(r))
        field.scrubbed.connect(lambda dx, snap, r=row: self._on_scrub(r, dx, snap))
        field.scrub_finished.connect(lambda r=row: self._on_scrub_end(r))
        row.field = field

        row.value = QLabel(host)
        row.value.setObjectName(f"paramValue_{row.name}")
        row.value.setEnabled(False)  # the disabled text colour: a quiet hint line
        row.error = QLabel(host)
        row.error.setObjectName(f"paramError_{row.name}")
        row.error.setWordWrap(True)
        wrap_without_widening(row.error)
        row.error.setStyleSheet(f"color: {COLORS['error']};")
        row.error.hide()
        small = row.value.font()
        small.setPointSizeF(max(6.0, small.pointSizeF() * 0.85))
        row.value.setFont(small)
        row.error.setFont(small)

    def _build_matrix(self, block_name: str) -> None:
        """The twelve fields of a 4×4 M block as the matrix's top three rows, with the fixed
        row 0 0 0 1 under them: a compact grid as narrow as four short numbers, so the pane
        (and the window) never grows for it; what a field holds beyond its width shows in
        its tooltip and under the grid."""
        host = QWidget(self._grid_host)
        host.setObjectName("matrixFields")
        grid = QGridLayout(host)
        grid.setContentsMargins(0, 0, 0, 0)
        grid.setHorizontalSpacing(3)
        grid.setVerticalSpacing(3)
        for i, row in enumerate(self._rows):
            self._make_field(row, block_name, host)
            row.in_grid = True
            r, c = divmod(i, 4)
            row.field.setMinimumWidth(24)
            row.field.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Fixed)
            row.field.setAccessibleName(
                tr(
                    "Parameter {name} of {block} (row {row}, column {column})",
                    name=row.shown,
                    block=block_name,
                    row=r + 1,
                    column=c + 1,
                )
            )
            grid.addWidget(row.field, r, c)
            grid.setColumnStretch(c, 1)
        for c, text in enumerate(("0", "0", "0", "1")):
            fixed = QLabel(text, host)
            fixed.setObjectName(f"matrixFixed_{c}")
            fixed.setEnabled(False)
            fixed.setAlignment(Qt.AlignmentFlag.AlignCenter)
            fixed.setToolTip(tr("The last row of an affine matrix is always 0 0 0 1."))
            grid.addWidget(fixed, 3, c)
        notes = QWidget(host)
        notes_layout = QVBoxLayout(notes)
        notes_layout.setContentsMargins(2, 0, 0, 4)
        notes_layout.setSpacing(0)
        for row in self._rows:
            row.value.hide()  # the values of expressions are in the fields' tooltips
            notes_layout.addWidget(row.error)
            notes_layout.addWidget(row.value)
        grid.addWidget(notes, 4, 0, 1, 4)
        self._grid.addWidget(host, 0, 0, 1, 3)
        host.show()
        for child in host.findChildren(QWidget):
            if child.objectName().startswith(("param_", "matrixFixed_")) or child is notes:
                child.show()

    def _build_row(self, row: _ParamRow, block_name: str, grid_row: int) -> None:
        shown = row.shown
        host = self._grid_host
        row.label = QLabel(shown, host)
        row.label.setObjectName(f"paramLabel_{row.name}")
        self._make_field(row, block_name, host)
        field = row.field
        row.label.setBuddy(field)
        notes = QWidget(host)
        notes_layout = QVBoxLayout(notes)
        notes_layout.setContentsMargins(2, 0, 0, 4)
        notes_layout.setSpacing(0)
        notes_layout.addWidget(row.error)
        notes_layout.addWidget(row.value)

        self._grid.addWidget(row.label, grid_row, 0, Qt.AlignmentFlag.AlignVCenter)
        self._grid.addWidget(field, grid_row, 1)
        self._grid.addWidget(notes, grid_row + 1, 1, 1, 2)
        # Shown now rather than at the layout's next event, so a marked error is visible at once.
        for widget in (row.label, field, notes):
            widget.show()
        if row.range is not None:
            lo, hi, ticks = row.range
            slider = QSlider(Qt.Orientation.Horizontal, host)
            slider.setObjectName(f"slider_{row.name}")
            slider.setAccessibleName(
                tr(
                    "Slider for {name} of {block} (one drag is one undo step)",
                    name=shown,
                    block=block_name,
                )
            )
            slider.setRange(round(lo * ticks), round(hi * ticks))
            slider.setSingleStep(round((ANGLE_STEP_DEG if row.is_angle else NUMBER_STEP) * ticks))
            slider.setPageStep(slider.singleStep() * 10)
            slider.setMinimumWidth(80)
            slider.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Fixed)
            slider.setToolTip(f"{lo:g} … {hi:g}" + ("°" if row.is_angle else ""))
            slider.sliderPressed.connect(lambda r=row: self._on_slider_pressed(r))
            slider.sliderReleased.connect(lambda r=row: self._on_slider_released(r))
            slider.valueChanged.connect(lambda v, r=row: self._on_slider_value(r, v))
            slider.installEventFilter(self._watcher)
            row.slider = slider
            self._grid.addWidget(slider, grid_row, 2)
            slider.show()

    # -- showing the state --

    def _on_stack_change(self, old, new) -> None:
        block = self._block()
        if _signature(block) != self._signature:
            self._rebuild()
        else:
            self._refresh(block)

    def _refresh(self, block) -> None:
        if block is None:
            return
        # The control being typed in or dragged already shows its value: leave it alone.
        writer = current_origin()
        for row in self._rows:
            if row.field is not writer:
                text = self._text_of(block, row)
                if row.field.text() != text:
                    row.field.setText(text)
                self._mark(row, None)
            if row.slider is not None and row.slider is not writer:
                self._show_on_slider(row, block.params[row.index])
            self._show_value(row, self._value_text(block, row))

    @staticmethod
    def _show_value(row: _ParamRow, text: str) -> None:
        if row.in_grid:
            # No room under a grid's field: its value goes to the tooltip.
            if row.invalid is None:
                row.field.setToolTip(f"{row.shown} {text}\n{row.help}" if text else row.help)
            return
        label = row.value
        if label.text() == text:
            return
        label.setText(text)
        # A fixed size turns QLabel's updateGeometry() into a no-op: otherwise every edit
        # asks each layout up to the main window for a new geometry, and the tab widget
        # there repaints the whole window. The size only grows, when a longer value needs it.
        hint = label.sizeHint()
        fixed = label.minimumSize() == label.maximumSize()
        width = max(hint.width(), label.minimumWidth() if fixed else 0)
        if not fixed or (width, hint.height()) != (label.minimumWidth(), label.minimumHeight()):
            label.setFixedSize(width, hint.height())

    def _text_of(self, block, row: _ParamRow) -> str:
        exprs = getattr(block, "exprs", None)
        if exprs and row.index < len(exprs) and exprs[row.index]:
            return exprs[row.index]
        value = block.params[row.index]
        return f"{format_number(math.degrees(value))}deg" if row.is_angle else format_number(value)

    def _value_text(self, block, row: _ParamRow) -> str:
        value = block.params[row.index]
        if row.is_angle:
            return f"= {format_number(round(math.degrees(value), 4))}° = {value:.4g} rad"
        text = self._text_of(block, row)
        try:
            literal = float(text) == value
        except ValueError:
            literal = False
        return "" if literal else f"= {value:.6g}"

    def _show_on_slider(self, row: _ParamRow, value: float) -> None:
        lo, hi, ticks = row.range
        shown = math.degrees(value) if row.is_angle else value
        position = round(min(max(shown, lo), hi) * ticks)
        with updating(row.slider):
            row.slider.setValue(position)

    def _mark(self, row: _ParamRow, reason: str | None) -> None:
        if reason is None and row.invalid is None:
            return  # already shown as valid: nothing to restyle or lay out again
        row.invalid = reason
        if reason:
            block = self._block()
            in_force = self._text_of(block, row) if block is not None else ""
            shown = reason + (f" ({tr('in force: {value}', value=in_force)})" if in_force else "")
            row.field.setStyleSheet(_INVALID_CSS)
            row.field.setToolTip(reason)
            row.field.setAccessibleDescription(reason)
            row.error.setText(elide_literals(shown))
            row.error.setToolTip(shown)
            row.error.show()
        else:
            row.field.setStyleSheet("")
            row.field.setToolTip(getattr(row, "help", ""))
            row.field.setAccessibleDescription("")
            row.error.clear()
            row.error.setToolTip("")
            row.error.hide()

    # -- writing to the state --

    def _new_key(self, kind: str, row: _ParamRow):
        return ("block-param", kind, id(self), row.name, next(self._keys))

    def _apply(self, row: _ParamRow, text: str, key, source: str) -> bool:
        block = self._block()
        if block is None:
            return False
        unit = self._workbench.settings.angle_unit
        control = row.slider if source == "slider" else row.field
        try:
            new = replace_param(block, row.index, text, unit)
            with acting_as(control):
                self._workbench.set_block(self._index, new, merge_key=key)
        except (ValueError, ArithmeticError) as error:
            self._mark(row, _reason(error, text, row, unit))
            return False
        if source == "field":
            row.field.forget_typing()
        self._mark(row, None)
        block = self._block()
        if block is not None:
            self._show_value(row, self._value_text(block, row))
        return True

    def _on_field_focus_in(self, row: _ParamRow) -> None:
        if row.dead:
            return
        row.field_key = self._new_key("field", row)
        row.entry_block = self._block()

    def _on_field_edited(self, row: _ParamRow, text: str) -> None:
        if row.dead:
            return
        if row.field_key is None:
            row.field_key = self._new_key("field", row)
        if self._typing_row is not None and self._typing_row is not row:
            self._on_typing_pause()  # another field's pending text first
        # Applied when typing pauses: every prefix of "1e999" on the way is left alone.
        self._typing_row = row
        self._typing.start()

    def _on_typing_pause(self) -> None:
        row, self._typing_row = self._typing_row, None
        self._typing.stop()
        if row is None or row.dead:
            return
        self._apply(row, row.field.text(), row.field_key, "field")

    def _cancel_typing(self, row: _ParamRow) -> None:
        if self._typing_row is row:
            self._typing.stop()
            self._typing_row = None

    def _on_field_enter(self, row: _ParamRow) -> None:
        if row.dead:
            return
        self._cancel_typing(row)
        ok = self._apply(row, row.field.text(), row.field_key, "field")
        self._workbench.undo_stack.end_merge()
        row.field_key = self._new_key("field", row)
        if ok:
            self._show_canonical(row)
            row.entry_block = self._block()  # Enter commits: Esc now returns to this value

    def _on_field_focus_out(self, row: _ParamRow) -> None:
        if row.dead:
            return
        self._cancel_typing(row)
        block = self._block()
        if block is not None and row.field.text() != self._text_of(block, row):
            self._apply(row, row.field.text(), row.field_key, "field")
        self._workbench.undo_stack.end_merge()
        row.field_key = None
        row.entry_block = None
        # Valid text is shown in its canonical form; invalid text gives way to the value in
        # force (its reason was shown while typing).
        self._show_canonical(row)
        self._mark(row, None)

    def _on_field_escape(self, row: _ParamRow) -> None:
        if row.dead:
            return
        self._cancel_typing(row)
        self._restore_entry(row)
        self._show_canonical(row)
        self._mark(row, None)

    def _restore_entry(self, row: _ParamRow) -> None:
        """Undo the live edits of this visit of ``row``'s field, inside its undo step."""
        entry, block = row.entry_block, self._block()
        if entry is None or block is None or block == entry:
            return
        if _same_but(block, entry, row.index):
            restored = entry
        else:
            # Something else changed the block meanwhile: put back this parameter only.
            try:
                restored = replace_param(
                    block, row.index, self._text_of(entry, row), self._workbench.settings.angle_unit
                )
            except (ValueError, ArithmeticError):
                return
        try:
            self._workbench.set_block(self._index, restored, merge_key=row.field_key)
        except (ValueError, ArithmeticError):
            return

    def _show_canonical(self, row: _ParamRow) -> None:
        block = self._block()
        if block is not None:
            text = self._text_of(block, row)
            if row.field.text() != text:
                row.field.setText(text)

    def _on_field_step(self, row: _ParamRow, steps: float) -> None:
        if row.dead:
            return
        block = self._block()
        if block is None:
            return
        self._cancel_typing(row)  # a step starts from the value in force, not half-typed text
        value = block.params[row.index]
        if row.is_angle:
            text = f"{format_number(math.degrees(value) + steps * ANGLE_STEP_DEG)}deg"
        else:
            text = format_number(value + steps * NUMBER_STEP)
        if row.field.hasFocus():
            key = row.field_key or self._new_key("field", row)
            row.field_key = key
        else:
            # A wheel over a field without focus: one run of notches is one undo step.
            key = row.wheel_key or self._new_key("wheel", row)
            row.wheel_key = key
            self._idle.start()
        row.field.setText(text)
        self._apply(row, text, key, "field")

    # -- scrubbing a field --

    def _on_scrub_start(self, row: _ParamRow) -> None:
        if row.dead:
            return
        block = self._block()
        if block is None:
            return
        self._cancel_typing(row)
        value = block.params[row.index]
        row.scrub_value = math.degrees(value) if row.is_angle else value
        row.scrub_key = self._new_key("scrub", row)  # one drag, one undo step

    def _on_scrub(self, row: _ParamRow, dx: float, snap: bool) -> None:
        if row.dead or row.scrub_key is None:
            return
        rate = SCRUB_DEG_PER_PX if row.is_angle else SCRUB_UNITS_PER_PX
        row.scrub_value += dx * rate
        value = row.scrub_value
        step = ANGLE_STEP_DEG if row.is_angle else NUMBER_STEP
        if snap:
            value = round(value / step) * step
        else:
            # Whole fine steps: the field shows 30.5deg, not 30.4999999deg.
            value = round(value / (step * FINE * FINE)) * (step * FINE * FINE)
        text = f"{format_number(value)}deg" if row.is_angle else format_number(value)
        if text == row.field.text():
            return
        row.field.setText(text)
        self._apply(row, text, row.scrub_key, "field")

    def _on_scrub_end(self, row: _ParamRow) -> None:
        if row.dead:
            return
        self._workbench.undo_stack.end_merge()
        row.scrub_key = None

    def _slider_text(self, row: _ParamRow, position: int) -> str:
        ticks = row.range[2]
        value = position / ticks
        return f"{format_number(value)}deg" if row.is_angle else format_number(value)

    def _on_slider_pressed(self, row: _ParamRow) -> None:
        if row.dead:
            return
        row.slider_key = self._new_key("slider", row)

    def _on_slider_released(self, row: _ParamRow) -> None:
        if row.dead:
            return
        self._workbench.undo_stack.end_merge()
        row.slider_key = None

    def _on_slider_value(self, row: _ParamRow, position: int) -> None:
        if row.dead:
            return
        if row.slider_key is None:
            # Keyboard or wheel on the slider: the run ends after a pause or on focus-out.
            row.slider_key = self._new_key("slider", row)
        if not row.slider.isSliderDown():
            self._idle.start()
        text = self._slider_text(row, position)
        row.field.setText(text)
        self._apply(row, text, row.slider_key, "slider")

    def _on_slider_focus_out(self, slider) -> None:
        for row in self._rows:
            if row.slider is slider and not slider.isSliderDown() and row.slider_key is not None:
                self._workbench.undo_stack.end_merge()
                row.slider_key = None

    def _end_idle_sessions(self) -> None:
        # A fresh merge key per run is what separates undo steps; dropping the key is enough.
        for row in self._rows:
            row.wheel_key = None
            if row.slider is not None and not row.slider.isSliderDown():
                row.slider_key = None

    def _close_sessions(self) -> None:
        if any(r.field_key or r.slider_key or r.wheel_key for r in self._rows):
            self._workbench.undo_stack.end_merge()
        for row in self._rows:
            row.field_key = row.slider_key = row.wheel_key = None


def _signature(block):
    if block is None:
        return None
    return (block.kind, block.dim, len(block.params), getattr(block, "seq", None))


def wrap_without_widening(label: QLabel) -> None:
    """Let a word-wrapped message label take the width it is given instead of asking for
    the width of its longest word (the layout's heightForWidth still makes it taller)."""
    policy = label.sizePolicy()
    policy.setHorizontalPolicy(QSizePolicy.Policy.Ignored)
    policy.setVerticalPolicy(QSizePolicy.Policy.Preferred)
    label.setSizePolicy(policy)


def _reason(error: Exception, text: str, row: _ParamRow, unit: str) -> str:
    """The mark of a refused field text: the notation's column when the typed text itself
    is wrong; the bare reason when it is fine but the block refuses it (a singular
    inverse), since that column counts in the block's printed form, not in the field."""
    if isinstance(error, NotationError):
        try:
            evaluate_expression(text, angle=row.is_angle, angle_unit=unit)
        except (ValueError, ArithmeticError):
            return str(error)
        return operation_message(error)
    return str(error)


def _same_but(a, b, index: int) -> bool:
    """Whether blocks ``a`` and ``b`` differ at most in parameter ``index``."""

    def kind(block) -> tuple:
        return block.kind, block.dim, block.inverted, block.enabled, block.seq, len(block.params)

    if kind(a) != kind(b):
        return False
    n = len(a.params)
    ea, eb = a.exprs or (None,) * n, b.exprs or (None,) * n
    return all(a.params[i] == b.params[i] and ea[i] == eb[i] for i in range(n) if i != index)
