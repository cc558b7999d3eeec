"""A text field of the quaternion lab bound to one of the document's texts (q, r, v, z, w and
the interpolation's keys): what is typed is checked as it is typed (a text that cannot be read
shows its message with the column marked) and applied on Enter or when the field is left, one
undo step each; until then, and while the text is wrong, the document keeps its last applied
value, which is what the lab shows and a lesson checks. Esc goes back to it."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QFont
from PySide6.QtWidgets import QGridLayout, QLabel, QLineEdit

from state.i18n import tr
from state.notation import NotationError
from widgets import style
from widgets.common.binding import acting_as, subscribe


class QtExpressionField(QLineEdit):
    def __init__(self, document, name: str, signal, parent=None) -> None:
        super().__init__(parent)
        self.document = document
        self.name = name
        self.setObjectName(f"field_{name}")
        self.setFont(style.mono_font())
        self.error = QLabel()
        self.error.setObjectName(f"field_{name}_error")
        self.error.setWordWrap(True)
        self.error.setTextFormat(Qt.TextFormat.PlainText)
        mono = QFont(style.mono_font())
        self.caret = QLabel()
        self.caret.setObjectName(f"field_{name}_caret")
        self.caret.setFont(mono)
        self.caret.setStyleSheet(f"color: {style.COLORS['error']}")
        self.error.hide()
        self.caret.hide()
        self._problem: NotationError | None = None
        self._applied = getattr(document.content, name)
        self.setText(self._applied)
        self.textEdited.connect(self._on_edit)
        self.editingFinished.connect(self._on_finished)
        subscribe(self, [(signal, self._on_document_change)], ignore_own=True)

    @property
    def problem(self) -> NotationError | None:
        return self._problem

    @property
    def pending(self) -> bool:
        """The text differs from the document's and is not applied (not yet, or not valid)."""
        return self.text().strip() != getattr(self.document.content, self.name)

    def _on_edit(self, text: str) -> None:
        # While typing, the text is only checked: a half-typed expression that happens to
        # parse ("conj(q)/norm(q)" on the way to "conj(q)/norm(q)**2") is not the student's
        # answer, so it never becomes the document's value. Enter (or leaving the field)
        # applies a text that is right.
        try:
            self.document.check_text(self.name, text)
        except NotationError as exc:
            self._show_problem(exc, getattr(exc, "field", self.name))
            return
        except ValueError as exc:  # not a notation problem (a field the text depends on)
            self._show_message(str(exc))
            return
        if self.pending:
            self._show_note(tr("Enter applies it; Esc goes back."))
        else:
            self._show_problem(None)

    def _on_finished(self) -> None:
        if not self.pending:
            self._show_problem(None)
            return
        try:
            with acting_as(self):
                self.document.set_text(self.name, self.text())
        except NotationError as exc:
            self._show_problem(exc, getattr(exc, "field", self.name))
            return
        except ValueError as exc:
            self._show_message(str(exc))
            return
        self._applied = getattr(self.document.content, self.name)
        self._show_problem(None)

    def keyPressEvent(self, ev):  # noqa: N802 - Qt override
        if ev.key() == Qt.Key.Key_Escape and self.pending:
            self.revert()
            ev.accept()
            return
        super().keyPressEvent(ev)

    def revert(self) -> None:
        """Back to the document's text (Esc)."""
        self._applied = getattr(self.document.content, self.name)
        if self.text() != self._applied:
            self.setText(self._applied)
        self._show_problem(None)

    def _on_document_change(self, *_) -> None:
        # Undo, a lesson step, a file, the slider of w: a new text of this field replaces
        # what was typed and not applied; a change of another field leaves the typing alone
        # and checks it again (it may use that field).
        text = getattr(self.document.content, self.name)
        if text != self._applied:
            self._applied = text
            self.revert()
        elif self.pending:
            self._on_edit(self.text())

    def _show_problem(self, exc: NotationError | None, field: str | None = None) -> None:
        self._problem = exc
        if exc is None:
            self.error.hide()
            self.caret.hide()
            self.setStyleSheet("")
            return
        self.setStyleSheet(f"border: 2px solid {style.COLORS['error']}")
        prefix = "" if field in (None, self.name) else f"{field}: "
        self._set_error_text(prefix + exc.localized(), style.COLORS["error"])
        if field in (None, self.name):
            column = max(1, min(exc.column, len(self.text()) + 1))
            self.caret.setText(self.text() + "\n" + " " * (column - 1) + "^")
            self.caret.show()
        else:
            self.caret.hide()

    def _show_message(self, text: str) -> None:
        self._problem = None
        self.setStyleSheet(f"border: 2px solid {style.COLORS['error']}")
        self._set_error_text(text, style.COLORS["error"])
        self.caret.hide()

    def _show_note(self, text: str) -> None:
        """Not an error: what to do with a right text that is not applied yet."""
        self._problem = None
        self.setStyleSheet("")
        self._set_error_text(text, "gray")
        self.caret.hide()

    def _set_error_text(self, text: str, color: str) -> None:
        sheet = f"color: {color}"
        if self.error.styleSheet() != sheet:
            self.error.setStyleSheet(sheet)
        self.error.setText(text)
        self.error.show()


def field_grid(rows) -> QGridLayout:
    """``rows`` of (label text, QtExpressionField, hint text): a label, the field, its hint
    beside, and the error under the field."""
    grid = QGridLayout()
    grid.setContentsMargins(0, 0, 0, 0)
    grid.setHorizontalSpacing(8)
    grid.setVerticalSpacing(2)
    r = 0
    for label, field, hint in rows:
        name = QLabel(label)
        name.setBuddy(field)
        grid.addWidget(name, r, 0)
        grid.addWidget(field, r, 1)
        tip = QLabel(hint)
        tip.setStyleSheet("color: gray")
        tip.setWordWrap(True)
        grid.addWidget(tip, r, 2)
        grid.addWidget(field.caret, r + 1, 1, 1, 2)
        grid.addWidget(field.error, r + 2, 1, 1, 2)
        r += 3
    grid.setColumnStretch(1, 2)
    grid.setColumnStretch(2, 3)
    return grid


__all__ = ["QtExpressionField", "field_grid"]
