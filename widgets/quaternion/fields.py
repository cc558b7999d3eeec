"""A text field of the quaternion lab bound to one of the document's texts (q, r, v, z, w and
the interpolation's keys): every edit is applied as it is typed (one undo step per visit of
the field); a text that cannot be read shows its message with the column marked, and the
document keeps its last good value."""

from __future__ import annotations

from itertools import count

from PySide6.QtCore import Qt
from PySide6.QtGui import QFont
from PySide6.QtWidgets import QGridLayout, QLabel, QLineEdit

from state.notation import NotationError
from widgets import style
from widgets.common.binding import subscribe

_visits = count(1)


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
        self.error.setStyleSheet(f"color: {style.COLORS['error']}")
        mono = QFont(style.mono_font())
        self.caret = QLabel()
        self.caret.setObjectName(f"field_{name}_caret")
        self.caret.setFont(mono)
        self.caret.setStyleSheet(f"color: {style.COLORS['error']}")
        self.error.hide()
        self.caret.hide()
        self._merge_key = None
        self._writing = False
        self.setText(getattr(document.content, name))
        self.textEdited.connect(self._on_edit)
        self.editingFinished.connect(self._on_finished)
        subscribe(self, [(signal, self._on_document_change)])

    @property
    def problem(self) -> NotationError | None:
        return getattr(self, "_problem", None)

    def focusInEvent(self, ev):  # noqa: N802 - Qt override
        self._merge_key = ("field", self.name, next(_visits))
        super().focusInEvent(ev)

    def _on_edit(self, text: str) -> None:
        if self._merge_key is None:
            self._merge_key = ("field", self.name, next(_visits))
        self._writing = True
        try:
            self.document.set_text(self.name, text, self._merge_key)
        except NotationError as exc:
            self._show_problem(exc, getattr(exc, "field", self.name))
            return
        except ValueError as exc:  # not a notation problem (a field the text depends on)
            self._show_message(str(exc))
            return
        finally:
            self._writing = False
        self._show_problem(None)

    def _on_finished(self) -> None:
        self.document.undo_stack.end_merge()
        self._merge_key = None

    def _on_document_change(self, *_) -> None:
        if self._writing:
            return
        text = getattr(self.document.content, self.name)
        if text != self.text():
            self.setText(text)
        self._show_problem(None)

    def _show_problem(self, exc: NotationError | None, field: str | None = None) -> None:
        self._problem = exc
        if exc is None:
            self.error.hide()
            self.caret.hide()
            self.setStyleSheet("")
            return
        self.setStyleSheet(f"border: 2px solid {style.COLORS['error']}")
        prefix = "" if field in (None, self.name) else f"{field}: "
        self.error.setText(prefix + exc.localized())
        self.error.show()
        if field in (None, self.name):
            column = max(1, min(exc.column, len(self.text()) + 1))
            self.caret.setText(self.text() + "\n" + " " * (column - 1) + "^")
            self.caret.show()
        else:
            self.caret.hide()

    def _show_message(self, text: str) -> None:
        self._problem = None
        self.setStyleSheet(f"border: 2px solid {style.COLORS['error']}")
        self.error.setText(text)
        self.error.show()
        self.caret.hide()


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
