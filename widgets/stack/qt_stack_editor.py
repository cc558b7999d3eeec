"""The stack editor of the workbench: the palette, the list of blocks, their parameters
and the whole stack as text.

Public classes (each takes the Workbench and writes back through its intents only):

- ``QtPalette(workbench, entries=None, parent=None)``  objectName "palette"
- ``QtStackEditor(workbench, parent=None)``  objectName "stackEditor", containing the
  QListView "stack" (``QtStackView`` on ``StackItemModel``), the parameter pane
  "blockEditor" (``QtBlockEditor``) and the QLineEdit "stackText".

The list shows the blocks in application order, first applied at the top; the text
field shows them as the product is written, rightmost applied first.
"""

from __future__ import annotations

import itertools
from collections import Counter

from PySide6.QtCore import (
    QEvent,
    QItemSelection,
    QItemSelectionModel,
    QModelIndex,
    QObject,
    QSize,
    Qt,
    QTimer,
    Signal,
)
from PySide6.QtGui import QAction, QDrag, QKeySequence, QPainter, QPalette
from PySide6.QtWidgets import (
    QAbstractItemView,
    QGroupBox,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QListView,
    QMenu,
    QStyledItemDelegate,
    QToolButton,
    QVBoxLayout,
    QWidget,
)

from state.i18n import tr
from widgets.common.binding import acting_as, current_origin
from widgets.stack.qt_block_editor import QtBlockEditor, wrap_without_widening
from widgets.stack.qt_palette import (
    PALETTE_2D,
    PALETTE_3D,
    PaletteEntry,
    QtPalette,
    palette_entries,
)
from widgets.stack.qt_stack_model import (
    MIME_TYPE,
    StackItemModel,
    decode_payload,
    elide_literals,
    numbered_label,
    operation_message,
    splice,
)
from widgets.style import COLORS

__all__ = [
    "MIME_TYPE",
    "PALETTE_2D",
    "PALETTE_3D",
    "PaletteEntry",
    "QtBlockEditor",
    "QtPalette",
    "QtStackEditor",
    "QtStackView",
    "StackItemModel",
    "palette_entries",
]

BUTTON_GLYPHS = {
    "delete": "✕",
    "duplicate": "❐",
    "invert": "⁻¹",
    "toggle": "☑",
    "up": "▲",
    "down": "▼",
}

TEXT_PAUSE_MS = 700  # the stack text is applied after this pause in typing (or on Enter)
# The empty text field's example: no lesson's solution (tests check), so hand-outs and the
# lesson player give nothing away.
TEXT_EXAMPLE = "S(2, 1) R(30deg)"

HEADER_EN = (
    "Applied top to bottom — first block first. The matrix is written in reverse: M = Bₙ···B₁"
)


class _NumberedDelegate(QStyledItemDelegate):
    """Draws "B₁  T(-3, -2)": the number is the block's place in the product, which is
    presentation, so it is not part of the model's DisplayRole (that stays Block.label)."""

    def initStyleOption(self, option, index) -> None:
        super().initStyleOption(option, index)
        block = index.data(StackItemModel.BlockRole)
        if block is not None:
            option.text = numbered_label(index.row(), block)


class QtStackView(QListView):
    """The list of blocks. Drops only forward to the model's ``dropMimeData``."""

    # (global position, row under the pointer or -1): the editor shows its menu.
    context_menu_requested = Signal(object, int)

    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        self.setObjectName("stack")
        self.setAccessibleName(tr("Stack"))
        self.setAccessibleDescription(
            tr("Blocks of the stack in application order, first applied at the top")
        )
        self.setSelectionMode(QAbstractItemView.SelectionMode.ExtendedSelection)
        self.setDragEnabled(True)
        self.setAcceptDrops(True)
        self.setDropIndicatorShown(True)
        self.setDragDropMode(QAbstractItemView.DragDropMode.DragDrop)
        self.setDefaultDropAction(Qt.DropAction.MoveAction)
        self.setIconSize(QSize(24, 24))
        self.setUniformItemSizes(True)
        self.setSpacing(1)
        self.setContextMenuPolicy(Qt.ContextMenuPolicy.DefaultContextMenu)
        self.setItemDelegate(_NumberedDelegate(self))

    def changeEvent(self, event) -> None:
        super().changeEvent(event)
        # A theme switched while running: the icons are drawn from the palette.
        if event.type() in (QEvent.Type.PaletteChange, QEvent.Type.ApplicationPaletteChange):
            model = self.model()
            if isinstance(model, StackItemModel):
                model.refresh_icons()

    def dataChanged(self, top_left, bottom_right, roles=()) -> None:  # noqa: N802 - Qt
        # QListView answers any dataChanged with a delayed layout of every row and a repaint
        # of the whole list (a millisecond for 100 blocks). With uniform item sizes the rows
        # all take the size of the last one, so a change above it moves nothing: repaint
        # just the changed rows, as QAbstractItemView does.
        model = self.model()
        if (
            self.uniformItemSizes()
            and self.viewMode() == QListView.ViewMode.ListMode
            and model is not None
            and top_left.isValid()
            and bottom_right.isValid()
            and bottom_right.row() < model.rowCount() - 1
        ):
            QAbstractItemView.dataChanged(self, top_left, bottom_right, list(roles))
            return
        super().dataChanged(top_left, bottom_right, list(roles))

    def paintEvent(self, event) -> None:
        super().paintEvent(event)
        model = self.model()
        if model is not None and model.rowCount() == 0:
            # An empty stack says what to do with it.
            painter = QPainter(self.viewport())
            painter.setPen(self.palette().color(QPalette.ColorRole.PlaceholderText))
            painter.drawText(
                self.viewport().rect().adjusted(8, 8, -8, -8),
                int(Qt.AlignmentFlag.AlignCenter | Qt.TextFlag.TextWordWrap),
                tr("Drop blocks here from the palette (or press Enter on one)"),
            )
            painter.end()

    def drop_row(self, pos) -> int:
        """The insertion row for a drop at viewport position ``pos``: above or below the
        middle of the row under it, and at the end below the last row."""
        index = self.indexAt(pos)
        if not index.isValid():
            return self.model().rowCount() if self.model() is not None else 0
        rect = self.visualRect(index)
        return index.row() + (1 if pos.y() >= rect.center().y() else 0)

    def _drop_action(self, event) -> Qt.DropAction:
        """Move for blocks dragged within this workbench's stack, Copy with Ctrl held and
        for anything from elsewhere (the palette, another workbench)."""
        payload = decode_payload(event.mimeData())
        model = self.model()
        own = (
            payload is not None
            and payload["op"] == "move"
            and model is not None
            and payload.get("source") == getattr(model, "source_token", None)
        )
        copy_wanted = bool(event.modifiers() & Qt.KeyboardModifier.ControlModifier)
        if own and not copy_wanted and event.possibleActions() & Qt.DropAction.MoveAction:
            return Qt.DropAction.MoveAction
        return Qt.DropAction.CopyAction

    def _accept_if_ours(self, event) -> None:
        if decode_payload(event.mimeData()) is not None:
            event.setDropAction(self._drop_action(event))
            event.accept()
        else:
            event.ignore()

    def dragEnterEvent(self, event) -> None:
        super().dragEnterEvent(event)  # enters the dragging state that draws the indicator
        self._accept_if_ours(event)

    def dragMoveEvent(self, event) -> None:
        super().dragMoveEvent(event)  # places the drop indicator
        self._accept_if_ours(event)

    def dropEvent(self, event) -> None:
        self.setState(QAbstractItemView.State.NoState)
        self.viewport().update()
        model = self.model()
        if model is None or decode_payload(event.mimeData()) is None:
            event.ignore()
            return
        action = self._drop_action(event)
        row = self.drop_row(event.position().toPoint())
        if model.dropMimeData(event.mimeData(), action, row, 0, QModelIndex()):
            event.setDropAction(action)
            event.accept()
        else:
            event.ignore()

    def contextMenuEvent(self, event) -> None:
        index = self.indexAt(event.pos())
        self.context_menu_requested.emit(event.globalPos(), index.row() if index.isValid() else -1)
        event.accept()

    def startDrag(self, supported_actions) -> None:
        model = self.model()
        indexes = [i for i in self.selectedIndexes() if i.flags() & Qt.ItemFlag.ItemIsDragEnabled]
        if model is None or not indexes:
            return
        drag = QDrag(self)
        drag.setMimeData(model.mimeData(indexes))
        icon = model.data(indexes[0], Qt.ItemDataRole.DecorationRole)
        if icon is not None:
            drag.setPixmap(icon.pixmap(self.iconSize()))
        # The drop already moved the blocks through the workbench; whatever exec()
        # returns, nothing may be removed here (Qt's default would delete the rows).
        drag.exec(supported_actions, Qt.DropAction.MoveAction)


class _FocusWatcher(QObject):
    def __init__(self, on_in, on_out, on_escape=None, parent=None) -> None:
        super().__init__(parent)
        self._on_in = on_in
        self._on_out = on_out
        self._on_escape = on_escape

    def eventFilter(self, obj, event) -> bool:
        kind = event.type()
        if kind == QEvent.Type.FocusIn:
            self._on_in()
        elif kind == QEvent.Type.FocusOut:
            self._on_out()
        elif (
            kind in (QEvent.Type.KeyPress, QEvent.Type.ShortcutOverride)
            and self._on_escape is not None
            and event.key() == Qt.Key.Key_Escape
            and event.modifiers() == Qt.KeyboardModifier.NoModifier
        ):
            # Esc belongs to the field (not to a window shortcut): it restores the text.
            event.accept()
            if kind == QEvent.Type.KeyPress:
                self._on_escape()
            return True
        return False


class QtStackEditor(QWidget):
    """The stack of the workbench: list, actions, parameter pane and the stack as text."""

    # The current block (row of the list, = index in workbench.stack.blocks), -1 for none.
    current_block_changed = Signal(int)
    # A change the workbench refused (singular inverse, bad drop ...), for a status bar.
    message = Signal(str)

    def __init__(self, workbench, parent=None) -> None:
        super().__init__(parent)
        self.setObjectName("stackEditor")
        self.setAccessibleName(tr("Stack"))
        self._workbench = workbench
        self._select_after: list[int] | None = None  # rows to select after its own intent
        self._tracked_row = -1
        self._emitted_row = None
        self._text_key = None
        self._text_keys = itertools.count(1)
        self._text_marked = False
        # id(block) -> (block, block.to_text()): a parameter edit re-prints one block, not all.
        self._block_texts: dict[int, tuple] = {}

        self.header = QLabel(self)
        self.header.setObjectName("stackHeader")
        self.header.setWordWrap(True)
        # Keep "M = Bₙ···B₁" on one line when the sentence wraps.
        formula = "M = Bₙ···B₁"
        sentence = tr(HEADER_EN).replace(formula, formula.replace(" ", "\u00a0"))
        self.header.setText(f"<b>{tr('Stack')}</b><br>{sentence}")
        self.header.setAccessibleName(tr(HEADER_EN))

        self.model = StackItemModel(workbench, self)
        self.view = QtStackView(self)
        self.view.setModel(self.model)
        self.view.setMinimumHeight(120)

        self.actions_by_name: dict[str, QAction] = {}
        self._build_actions()
        buttons = QWidget(self)
        buttons.setObjectName("stackButtons")
        buttons.setAccessibleName(tr("Stack actions"))
        row = QHBoxLayout(buttons)
        row.setContentsMargins(0, 0, 0, 0)
        row.setSpacing(2)
        for name, glyph in BUTTON_GLYPHS.items():
            action = self.actions_by_name[name]
            button = QToolButton(buttons)
            # Short glyphs keep the row within the workbench's narrow column (a tool button
            # shows the icon text); menus, tooltips and the accessible name keep the full text.
            action.setIconText(glyph)
            button.setDefaultAction(action)
            button.setObjectName(f"stackButton_{name}")
            button.setAccessibleName(action.text())
            button.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextOnly)
            button.setMinimumWidth(30)
            row.addWidget(button)
        row.addStretch(1)

        self.message_label = QLabel(self)
        self.message_label.setObjectName("stackMessage")
        self.message_label.setWordWrap(True)
        wrap_without_widening(self.message_label)
        self.message_label.setStyleSheet(f"color: {COLORS['error']};")
        self.message_label.hide()

        self.block_editor = QtBlockEditor(workbench, self)
        params = QGroupBox(tr("Parameters"), self)
        params.setObjectName("parametersBox")
        params_layout = QVBoxLayout(params)
        params_layout.addWidget(self.block_editor)

        text_label = QLabel(tr("Stack as text"), self)
        text_label.setObjectName("stackTextLabel")
        self.text_field = QLineEdit(self)
        self.text_field.setObjectName("stackText")
        self.text_field.setAccessibleName(tr("The whole stack in the notation"))
        help_text = tr(
            "As the product is written: the rightmost block is applied first. "
            "Enter applies the text."
        )
        self.text_field.setToolTip(help_text)
        self.text_field.setAccessibleDescription(help_text)
        self.text_field.setPlaceholderText(tr("e.g. {example}", example=TEXT_EXAMPLE))
        self.text_field.setClearButtonEnabled(True)
        text_label.setBuddy(self.text_field)
        self.text_error = QLabel(self)
        self.text_error.setObjectName("stackTextError")
        self.text_error.setWordWrap(True)
        wrap_without_widening(self.text_error)
        self.text_error.setStyleSheet(f"color: {COLORS['error']};")
        self.text_error.hide()
        text_hint = QLabel(help_text, self)
        text_hint.setObjectName("stackTextHint")
        text_hint.setWordWrap(True)
        text_hint.setEnabled(False)

        layout = QVBoxLayout(self)
        layout.addWidget(self.header)
        layout.addWidget(self.view, 1)
        layout.addWidget(buttons)
        layout.addWidget(self.message_label)
        layout.addWidget(params)
        layout.addWidget(text_label)
        layout.addWidget(self.text_field)
        layout.addWidget(self.text_error)
        layout.addWidget(text_hint)

        self._text_timer = QTimer(self)
        self._text_timer.setSingleShot(True)
        self._text_timer.setInterval(TEXT_PAUSE_MS)
        self._text_timer.timeout.connect(lambda: self.commit_text(final=False))
        self.text_field.textEdited.connect(self._on_text_edited)
        self.text_field.returnPressed.connect(lambda: self.commit_text(final=True))
        self._text_watcher = _FocusWatcher(
            self._on_text_focus_in, self._on_text_focus_out, self.restore_text, self
        )
        self.text_field.installEventFilter(self._text_watcher)

        self.view.selectionModel().currentRowChanged.connect(self._on_current_row)
        self.view.selectionModel().selectionChanged.connect(lambda *_: self._update_actions())
        self.model.rows_dropped.connect(self.select_rows)
        self.model.edit_failed.connect(self._show_message)

        # Connected after the model's handler, so the rows exist when selection is restored.
        handler = self._on_stack_change
        workbench.stack_changed.connect(handler)
        self.destroyed.connect(lambda *_: workbench.stack_changed.disconnect(handler))

        self.text_field.setText(self._stack_text(workbench.stack))
        if workbench.stack.blocks:
            self.select_rows([0])
        self._update_actions()

    # -- public --

    @property
    def workbench(self):
        return self._workbench

    def current_row(self) -> int:
        index = self.view.currentIndex()
        return index.row() if index.isValid() else -1

    def selected_rows(self) -> list[int]:
        # From the selection's ranges: selectedRows() asks the model for the flags of every
        # selected row, which is most of an edit's cost when a long stack is all selected.
        ranges = self.view.selectionModel().selection()
        rows = sorted({r for rng in ranges for r in range(rng.top(), rng.bottom() + 1)})
        if not rows and self.current_row() >= 0:
            rows = [self.current_row()]
        return rows

    def select_rows(self, rows) -> None:
        """Select ``rows`` (indices of the stack) and make the first one current."""
        n = self.model.rowCount()
        rows = sorted({r for r in rows if 0 <= r < n})
        sm = self.view.selectionModel()
        if not rows:
            sm.clearSelection()
            self._on_current_row(sm.currentIndex(), QModelIndex())
            return
        selection = QItemSelection()
        for r in rows:
            selection.select(self.model.index(r), self.model.index(r))
        sm.setCurrentIndex(self.model.index(rows[0]), QItemSelectionModel.SelectionFlag.NoUpdate)
        sm.select(
            selection,
            QItemSelectionModel.SelectionFlag.ClearAndSelect
            | QItemSelectionModel.SelectionFlag.Rows,
        )
        self.view.scrollTo(self.model.index(rows[0]))
        self._on_current_row(self.model.index(rows[0]), QModelIndex())

    def action(self, name: str) -> QAction:
        """One of "delete", "duplicate", "invert", "toggle", "up", "down", "expand", "collapse"."""
        return self.actions_by_name[name]

    # -- actions --

    def _build_actions(self) -> None:
        specs = (
            ("delete", tr("Delete"), QKeySequence(QKeySequence.StandardKey.Delete), self.delete),
            ("duplicate", tr("Duplicate"), QKeySequence("Ctrl+D"), self.duplicate),
            ("invert", tr("Invert"), QKeySequence("Ctrl+I"), self.invert),
            ("toggle", tr("Enable / disable"), QKeySequence(Qt.Key.Key_Space), self.toggle),
            ("up", tr("Move up"), QKeySequence("Alt+Up"), lambda: self.move(-1)),
            ("down", tr("Move down"), QKeySequence("Alt+Down"), lambda: self.move(1)),
            (
                "expand",
                tr("Expand rotation about point into T·R·T⁻¹"),
                # "+" and "-" as a tree view expands and collapses (Ctrl+E is Export).
                QKeySequence(Qt.Key.Key_Plus),
                self.expand,
            ),
            (
                "collapse",
                tr("Collapse T·R·T⁻¹ into rotation about point"),
                QKeySequence(Qt.Key.Key_Minus),
                self.collapse,
            ),
        )
        for name, text, shortcut, slot in specs:
            action = QAction(text, self.view)
            action.setObjectName(f"action_{name}")
            action.setShortcut(shortcut)
            # Only while the list has focus: Del and Space must keep working in text fields.
            action.setShortcutContext(Qt.ShortcutContext.WidgetShortcut)
            action.setToolTip(
                f"{text} ({shortcut.toString(QKeySequence.SequenceFormat.NativeText)})"
            )
            action.triggered.connect(slot)
            self.view.addAction(action)
            self.actions_by_name[name] = action
        menu_action = QAction(self.view)
        menu_action.setObjectName("action_contextMenu")
        menu_action.setShortcut(QKeySequence("Shift+F10"))
        menu_action.setShortcutContext(Qt.ShortcutContext.WidgetShortcut)
        menu_action.triggered.connect(self._menu_from_keyboard)
        self.view.addAction(menu_action)
        self.view.context_menu_requested.connect(self._on_context_menu)

    def context_menu(self) -> QMenu:
        self._update_actions()
        menu = QMenu(self.view)
        menu.setObjectName("stackContextMenu")
        for name in ("delete", "duplicate", "invert", "toggle", "up", "down"):
            menu.addAction(self.actions_by_name[name])
        menu.addSeparator()
        menu.addAction(self.actions_by_name["expand"])
        menu.addAction(self.actions_by_name["collapse"])
        return menu

    def _on_context_menu(self, global_pos, row: int) -> None:
        if row >= 0 and row not in self.selected_rows():
            self.select_rows([row])
        self.context_menu().exec(global_pos)

    def _menu_from_keyboard(self) -> None:
        row = self.current_row()
        rect = self.view.visualRect(self.model.index(row)) if row >= 0 else self.view.rect()
        self.context_menu().exec(self.view.viewport().mapToGlobal(rect.center()))

    def _update_actions(self) -> None:
        rows = self.selected_rows()
        n = len(self._workbench.stack.blocks)
        has = bool(rows)
        for name in ("delete", "duplicate", "invert", "toggle"):
            self.actions_by_name[name].setEnabled(has)
        self.actions_by_name["up"].setEnabled(has and rows[0] > 0)
        self.actions_by_name["down"].setEnabled(has and rows[-1] < n - 1)
        current = self.current_row()
        self.actions_by_name["expand"].setEnabled(self._expandable(current))
        self.actions_by_name["collapse"].setEnabled(self._collapse_start(current) is not None)

    def _expandable(self, row: int) -> bool:
        return self._workbench.expandable(row)

    def _collapse_start(self, row: int) -> int | None:
        return self._workbench.collapse_start(row)

    def _run(self, select_after: list[int], intent, *args) -> bool:
        """Call a workbench intent; on success select ``select_after`` (new-stack rows)."""
        self._select_after = select_after
        try:
            with acting_as(self):
                intent(*args)
        except (ValueError, ArithmeticError) as error:
            self._show_message(operation_message(error))
            return False
        finally:
            self._select_after = None
        self._show_message("")
        self._update_actions()
        return True

    def delete(self) -> None:
        rows = self.selected_rows()
        if rows:
            self._run([rows[0]], self._workbench.remove_blocks, rows)

    def duplicate(self) -> None:
        rows = self.selected_rows()
        if rows:
            at = rows[-1] + 1
            self._run(list(range(at, at + len(rows))), self._workbench.duplicate_blocks, rows)

    def invert(self) -> None:
        rows = self.selected_rows()
        if rows:
            self._run(rows, self._workbench.invert_blocks, rows)

    def toggle(self) -> None:
        rows = self.selected_rows()
        if rows:
            self._run(rows, self._workbench.toggle_blocks, rows)

    def move(self, delta: int) -> None:
        rows = self.selected_rows()
        n = len(self._workbench.stack.blocks)
        if not rows or rows[0] + delta < 0 or rows[-1] + delta >= n:
            return
        at = rows[0] + delta
        self._run(list(range(at, at + len(rows))), self._workbench.move_blocks, rows, at)

    def expand(self) -> None:
        row = self.current_row()
        if self._expandable(row):
            self._run([row, row + 1, row + 2], self._workbench.expand_block, row)

    def collapse(self) -> None:
        start = self._collapse_start(self.current_row())
        if start is not None:
            self._run([start], self._workbench.collapse_blocks, start)

    def _show_message(self, text: str) -> None:
        self.message_label.setText(elide_literals(text))
        self.message_label.setToolTip(text)
        self.message_label.setVisible(bool(text))
        if text:
            self.message.emit(text)

    # -- following the document --

    def _on_current_row(self, current, previous) -> None:
        row = current.row() if current.isValid() else -1
        if row >= 0:
            self._tracked_row = row
        self.block_editor.set_block_index(row)
        self._update_actions()
        if row != self._emitted_row:
            self._emitted_row = row
            self.current_block_changed.emit(row)

    def _on_stack_change(self, old, new) -> None:
        self._refresh_text(new)
        before, after = tuple(old.blocks), tuple(new.blocks)
        if current_origin() is self and self._select_after is not None:
            # Its own intent: select what the action said (the moved, pasted, kept rows).
            rows = [r for r in self._select_after if r < len(after)] or (
                [len(after) - 1] if after else []
            )
            self._select_after = None
            self.select_rows(rows)
            return
        first, removed, inserted = splice(before, after)
        tracked = self._tracked_row
        # The same blocks in another order: outside the changed middle both are identical,
        # so comparing the middles is enough (a one-block edit costs no hashing of the rest).
        if removed == inserted > 1 and Counter(before[first : first + removed]) == Counter(
            after[first : first + inserted]
        ):
            # A reordering (undo of a move, a move elsewhere): follow the block itself.
            if 0 <= tracked < len(before):
                block = before[tracked]
                candidates = [j for j, b in enumerate(after) if b == block]
                if candidates:
                    self.select_rows([min(candidates, key=lambda j: abs(j - tracked))])
                    return
        elif removed == 0 and inserted >= 1:
            if not before:
                # A whole new stack (--stack, a file, a lesson step): one current block,
                # as the parameter pane shows one.
                self.select_rows([0])
                return
            # New blocks (a palette item, an undone delete): the new ones become current.
            self.select_rows(list(range(first, first + inserted)))
            return
        if self.view.currentIndex().isValid():
            self._on_current_row(self.view.currentIndex(), QModelIndex())
        elif after:
            self.select_rows([min(max(tracked, 0), len(after) - 1)])
        else:
            self._on_current_row(QModelIndex(), QModelIndex())
        # Each branch went through _on_current_row, which updated the actions.

    # -- the stack as text --

    def _refresh_text(self, stack) -> None:
        if current_origin() is self.text_field:
            return  # the field shows what is being typed; it is rewritten on Enter
        text = self._stack_text(stack)
        if self.text_field.text() != text:
            self.text_field.setText(text)
        self._mark_text(None)

    def _stack_text(self, stack) -> str:
        """``stack.to_text()``, printing again only the blocks that are new since last time."""
        known, texts, parts = self._block_texts, {}, []
        for block in reversed(stack.blocks):
            entry = known.get(id(block))
            if entry is None or entry[0] is not block:
                entry = (block, block.to_text())
            texts[id(block)] = entry
            parts.append(entry[1])
        self._block_texts = texts
        return " ".join(parts)

    def _mark_text(self, error) -> None:
        if error is None:
            if not self._text_marked:
                return  # shown as valid already
            self._text_marked = False
            self.text_field.setStyleSheet("")
            self.text_error.clear()
            self.text_error.setToolTip("")
            self.text_error.hide()
            self.text_field.setAccessibleDescription(self.text_field.toolTip())
            return
        message = str(error)
        self._text_marked = True
        self.text_field.setStyleSheet(
            f"QLineEdit {{ border: 2px solid {COLORS['error']}; border-radius: 3px; }}"
        )
        self.text_error.setText(elide_literals(message))
        self.text_error.setToolTip(message)
        self.text_error.show()
        self.text_field.setAccessibleDescription(message)

    def text_error_message(self) -> str:
        """The reason the text was refused, in full (the label elides long literals)."""
        return self.text_error.toolTip() if self._text_marked else ""

    def restore_text(self) -> None:
        """Esc: the text of the stack in force again, unmarked; nothing is applied."""
        self._text_timer.stop()
        text = self._stack_text(self._workbench.stack)
        if self.text_field.text() != text:
            self.text_field.setText(text)
        self._mark_text(None)

    def _on_text_edited(self, _text: str) -> None:
        self._text_timer.start()

    def _on_text_focus_in(self) -> None:
        self._text_key = ("stack-text", id(self), next(self._text_keys))

    def _on_text_focus_out(self) -> None:
        stack = self._workbench.stack
        if self._text_timer.isActive() or self.text_field.text() != self._stack_text(stack):
            self.commit_text(final=True)
        self._text_key = None

    def commit_text(self, final: bool = True) -> bool:
        """Apply the text field to the stack. ``final`` (Enter, focus-out) also ends the
        undo step and rewrites the field in the canonical notation."""
        self._text_timer.stop()
        text = self.text_field.text()
        try:
            with acting_as(self.text_field):
                self._workbench.set_stack_text(text, merge_key=self._text_key)
        except (ValueError, ArithmeticError) as error:
            self._mark_text(error)
            column = getattr(error, "column", None)
            if final and isinstance(column, int):
                self.text_field.setCursorPosition(max(0, min(column - 1, len(text))))
            return False
        self._mark_text(None)
        if final:
            self._workbench.undo_stack.end_merge()
            if self._text_key is not None:
                self._text_key = ("stack-text", id(self), next(self._text_keys))
            canonical = self._stack_text(self._workbench.stack)
            if self.text_field.text() != canonical:
                self.text_field.setText(canonical)
        return True
