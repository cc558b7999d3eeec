"""The stack of blocks as a Qt item model, and the drag-and-drop payload.

The model is a thin adapter over ``Workbench.stack``: it keeps a snapshot of the
blocks so that Qt's begin/end protocol always sees consistent row counts, writes
every change back through a workbench intent (so it is undoable) and follows the
document through ``stack_changed``. All drop logic lives in ``dropMimeData`` so it
can be tested without a real drag (see docs/headless.md, "Drag and drop").
"""

from __future__ import annotations

import html
import json
import os
import re

from PySide6.QtCore import QAbstractListModel, QByteArray, QMimeData, QModelIndex, Qt, Signal
from PySide6.QtGui import QFont, QPalette
from PySide6.QtWidgets import QApplication

from state.i18n import tr, tr_ctx
from widgets.stack.icons import block_icon, icon_key

MIME_TYPE = "application/x-transformlab-block"
DROP_OPS = ("new", "move")


_SUBSCRIPTS = str.maketrans("0123456789", "₀₁₂₃₄₅₆₇₈₉")


def subscript(n: int) -> str:
    return str(n).translate(_SUBSCRIPTS)


def numbered_label(row: int, block) -> str:
    """The row's text as drawn: the block's place in the product, then its label."""
    return f"B{subscript(row + 1)}   {block.label}"


def block_title(block) -> str:
    """The student-facing name of a block's kind, in the UI language."""
    from state.notation import KINDS

    if block.kind == "R" and block.dim == 2 and len(block.params) == 3:
        return tr("Rotate about point")
    spec = KINDS.get(block.kind)
    if spec is None:
        return block.kind
    from state.i18n import language

    return spec.title(language())


def kind_formula(kind: str) -> str:
    from state.notation import KINDS

    spec = KINDS.get(kind)
    return getattr(spec, "formula", "") or ""


# ---- messages for labels ------------------------------------------------------------------

ELIDE_LIMIT = 30  # characters of one literal a message label shows; the tooltip has them all

_LONG = f"{{{ELIDE_LIMIT + 1},}}"  # a regular expression's "more than ELIDE_LIMIT times"
_QUOTED = re.compile(rf"'([^'\n]{_LONG})'|\"([^\"\n]{_LONG})\"")
_WORD = re.compile(rf"[^\s'\"]{_LONG}")


def _elide(text: str) -> str:
    head = ELIDE_LIMIT * 2 // 3
    return f"{text[:head]}…{text[-(ELIDE_LIMIT - head - 1) :]}"


def elide_literals(message: str) -> str:
    """``message`` with every quoted literal, and every unbroken run of characters, longer
    than ELIDE_LIMIT shortened in the middle: a 309-digit number cannot wrap, so it would
    widen its label (and the window) past the screen."""
    if len(message) <= ELIDE_LIMIT:
        return message

    def quoted(m: re.Match) -> str:
        inner, quote = (m.group(1), "'") if m.group(1) is not None else (m.group(2), '"')
        return f"{quote}{_elide(inner)}{quote}"

    message = _QUOTED.sub(quoted, message)
    return _WORD.sub(lambda m: _elide(m.group(0)), message)


def operation_message(error: Exception) -> str:
    """Why a block operation (invert, append, drop) was refused, in the interface language.

    A NotationError raised there carries "column 1:" of a text nobody typed, so only its
    message is shown; any other error as it is.
    """
    from state.i18n import language
    from state.notation import NotationError

    if isinstance(error, NotationError):
        return error.text.localized(language())
    return str(error)


def encode_payload(payload: dict) -> QMimeData:
    mime = QMimeData()
    mime.setData(MIME_TYPE, QByteArray(json.dumps(payload).encode("utf-8")))
    return mime


def decode_payload(mime: QMimeData | None) -> dict | None:
    """The JSON payload of a drag, or None when it is not one of ours or is malformed."""
    if mime is None or not mime.hasFormat(MIME_TYPE):
        return None
    try:
        payload = json.loads(bytes(mime.data(MIME_TYPE).data()).decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError):
        return None
    if not isinstance(payload, dict) or payload.get("op") not in DROP_OPS:
        return None
    if payload["op"] == "new" and not isinstance(payload.get("text"), str):
        return None
    if payload["op"] == "move":
        rows = payload.get("rows")
        if not isinstance(rows, list) or not all(isinstance(r, int) for r in rows):
            return None
    return payload


def new_block_mime(text: str) -> QMimeData:
    """What the palette drags: a new block in the notation."""
    mime = encode_payload({"op": "new", "text": text})
    mime.setText(text)
    return mime


def splice(before, after) -> tuple[int, int, int]:
    """(first changed index, rows removed, rows inserted) turning ``before`` into ``after``."""
    prefix = 0
    while prefix < min(len(before), len(after)) and before[prefix] == after[prefix]:
        prefix += 1
    suffix = 0
    while (
        suffix < min(len(before), len(after)) - prefix
        and before[len(before) - 1 - suffix] == after[len(after) - 1 - suffix]
    ):
        suffix += 1
    return prefix, len(before) - prefix - suffix, len(after) - prefix - suffix


class StackItemModel(QAbstractListModel):
    """The blocks of ``workbench.stack`` in application order (row 0 is applied first)."""

    BlockRole = Qt.ItemDataRole.UserRole + 1  # the state.notation.Block
    TextRole = Qt.ItemDataRole.UserRole + 2  # the block in the notation ("R(90deg, 3, 2)")
    LabelRole = Qt.ItemDataRole.UserRole + 3  # "B₁  T(-3, -2)": the label as the list draws it

    # Rows (in the new stack) that a drop placed, so the view can select them.
    rows_dropped = Signal(list)
    # A drop or check-box edit the document refused; the text says why.
    edit_failed = Signal(str)

    def __init__(self, workbench, parent=None) -> None:
        super().__init__(parent)
        self._workbench = workbench
        self._blocks = tuple(workbench.stack.blocks)
        # Identifies drags that started on this workbench (any view of it, this process).
        self._source_token = f"{os.getpid()}:{id(workbench)}"
        handler = self._on_stack_change
        workbench.stack_changed.connect(handler)
        self.destroyed.connect(lambda *_: workbench.stack_changed.disconnect(handler))

    @property
    def workbench(self):
        return self._workbench

    @property
    def source_token(self) -> str:
        """Marks drags that started on this workbench (they move; others copy)."""
        return self._source_token

    @property
    def blocks(self) -> tuple:
        return self._blocks

    # -- reading --

    def rowCount(self, parent=QModelIndex()) -> int:  # noqa: B008 - Qt's default argument
        return 0 if parent.isValid() else len(self._blocks)

    def data(self, index, role=Qt.ItemDataRole.DisplayRole):
        if not index.isValid() or not 0 <= index.row() < len(self._blocks):
            return None
        row = index.row()
        block = self._blocks[row]
        if role == Qt.ItemDataRole.DisplayRole:
            return block.label
        if role == Qt.ItemDataRole.AccessibleTextRole:
            state = "" if block.enabled else f" ({tr('disabled: left out of the product')})"
            return f"B{row + 1}: {block_title(block)} {block.label}{state}"
        if role == Qt.ItemDataRole.DecorationRole:
            return block_icon(icon_key(block), self._palette(), enabled=block.enabled)
        if role == Qt.ItemDataRole.CheckStateRole:
            return Qt.CheckState.Checked if block.enabled else Qt.CheckState.Unchecked
        if role == Qt.ItemDataRole.ToolTipRole:
            return self._tooltip(row, block)
        if role == Qt.ItemDataRole.ForegroundRole and not block.enabled:
            return self._palette().brush(QPalette.ColorGroup.Disabled, QPalette.ColorRole.Text)
        if role == Qt.ItemDataRole.FontRole and not block.enabled:
            font = QFont(QApplication.font())
            font.setItalic(True)
            return font
        if role == self.BlockRole:
            return block
        if role == self.TextRole:
            return block.to_text()
        if role == self.LabelRole:
            return numbered_label(row, block)
        return None

    def _palette(self) -> QPalette:
        app = QApplication.instance()
        return app.palette() if app is not None else QPalette()

    def _tooltip(self, row: int, block) -> str:
        lines = [
            f"<b>B{subscript(row + 1)} · {html.escape(block_title(block))}</b>",
            f"<code>{html.escape(block.to_text())}</code>",
            html.escape(tr("applied as block {i}", i=row + 1)),
        ]
        formula = kind_formula(block.kind)
        if formula:
            lines.append(f"<pre>{html.escape(formula)}</pre>")
        if not block.enabled:
            lines.append(f"<i>{html.escape(tr('disabled: left out of the product'))}</i>")
        return "<br>".join(lines)

    def refresh_icons(self) -> None:
        """Redraw the icons (and the disabled rows' grey) from the current palette: the
        views call this when the theme changes."""
        if self._blocks:
            self.dataChanged.emit(
                self.index(0),
                self.index(len(self._blocks) - 1),
                [Qt.ItemDataRole.DecorationRole, Qt.ItemDataRole.ForegroundRole],
            )

    def flags(self, index):
        if not index.isValid():
            # Only the gaps between rows take drops: a block is inserted, never dropped "onto".
            return Qt.ItemFlag.ItemIsDropEnabled
        return _ROW_FLAGS

    # -- writing (through intents) --

    def setData(self, index, value, role=Qt.ItemDataRole.EditRole) -> bool:
        if role != Qt.ItemDataRole.CheckStateRole or not index.isValid():
            return False
        if not 0 <= index.row() < len(self._blocks):
            return False
        checked = _check_state(value) == Qt.CheckState.Checked
        if checked != self._blocks[index.row()].enabled:
            self._workbench.set_block_enabled(index.row(), checked)
        return True

    # -- drag and drop --

    def supportedDropActions(self):
        return Qt.DropAction.MoveAction | Qt.DropAction.CopyAction

    def supportedDragActions(self):
        return Qt.DropAction.MoveAction | Qt.DropAction.CopyAction

    def mimeTypes(self) -> list[str]:
        return [MIME_TYPE]

    def mimeData(self, indexes) -> QMimeData:
        rows = sorted({i.row() for i in indexes if i.isValid() and i.row() < len(self._blocks)})
        texts = [self._blocks[r].to_text() for r in rows]
        mime = encode_payload(
            {"op": "move", "rows": rows, "texts": texts, "source": self._source_token}
        )
        # Dropped into a text editor, the blocks read as notation in written order.
        mime.setText(" ".join(reversed(texts)))
        return mime

    def canDropMimeData(self, data, action, row, column, parent) -> bool:
        return decode_payload(data) is not None and action in (
            Qt.DropAction.MoveAction,
            Qt.DropAction.CopyAction,
        )

    def dropMimeData(self, data, action, row, column, parent) -> bool:
        """Insert (op "new") or move/copy (op "move") blocks so they start at ``row``.

        ``row`` counts in the stack as it is before the drop; -1 with a valid parent
        means "onto that row" (insert before it), -1 without one means "append".
        """
        payload = decode_payload(data)
        if payload is None:
            return False
        if action == Qt.DropAction.IgnoreAction:
            return True
        n = len(self._blocks)
        if row < 0:
            row = parent.row() if parent is not None and parent.isValid() else n
        row = max(0, min(row, n))
        try:
            if payload["op"] == "move" and payload.get("source") == self._source_token:
                placed = self._drop_move(payload["rows"], row, action)
            else:
                texts = [payload["text"]] if payload["op"] == "new" else payload.get("texts", [])
                placed = self._drop_new(texts, row)
        except (ValueError, ArithmeticError) as error:
            self.edit_failed.emit(operation_message(error))
            return False
        if placed is None:
            return False
        self.rows_dropped.emit(placed)
        return True

    def _drop_new(self, texts: list, row: int) -> list[int] | None:
        from state.notation import parse_stack

        wb = self._workbench
        unit = wb.settings.angle_unit
        blocks: list = []
        # Texts are in application order; each may itself be a short stack in written order.
        for text in texts:
            if not isinstance(text, str):
                return None
            blocks.extend(parse_stack(text, dim=wb.dim, angle_unit=unit).blocks)
        if not blocks:
            return None
        wb.insert_blocks(row, blocks)
        return list(range(row, row + len(blocks)))

    def _drop_move(self, rows: list[int], row: int, action) -> list[int] | None:
        wb = self._workbench
        blocks = list(wb.stack.blocks)
        rows = sorted({r for r in rows if 0 <= r < len(blocks)})
        if not rows:
            return None
        if action == Qt.DropAction.CopyAction:
            copies = [blocks[r] for r in rows]
            label = None if len(copies) == 1 else tr_ctx("undo", "Copy {n} blocks", n=len(copies))
            wb.insert_blocks(row, copies, label)
            return list(range(row, row + len(copies)))
        # The insertion point, counted after the moved rows are taken out.
        dst = row - sum(1 for r in rows if r < row)
        return wb.move_blocks(rows, dst)

    # -- following the document --

    def _on_stack_change(self, old, new) -> None:
        """Tell the views the smallest change that turns the snapshot into ``new``."""
        before, after = self._blocks, tuple(new.blocks)
        if before == after:
            return
        prefix, removed, inserted = splice(before, after)
        if removed and inserted:
            if removed == inserted:
                self._blocks = after
                self.dataChanged.emit(self.index(prefix), self.index(prefix + removed - 1))
                return
            self.beginResetModel()
            self._blocks = after
            self.endResetModel()
            return
        if inserted:
            self.beginInsertRows(QModelIndex(), prefix, prefix + inserted - 1)
            self._blocks = after
            self.endInsertRows()
        else:
            self.beginRemoveRows(QModelIndex(), prefix, prefix + removed - 1)
            self._blocks = after
            self.endRemoveRows()
        # Rows below the change are numbered afresh (tooltips, accessible text).
        first = prefix + inserted
        if first < len(after):
            self.dataChanged.emit(self.index(first), self.index(len(after) - 1))


# Built once: the views ask for every painted row's flags, and OR-ing enums costs microseconds.
_ROW_FLAGS = (
    Qt.ItemFlag.ItemIsSelectable
    | Qt.ItemFlag.ItemIsEnabled
    | Qt.ItemFlag.ItemIsUserCheckable
    | Qt.ItemFlag.ItemIsDragEnabled
    | Qt.ItemFlag.ItemNeverHasChildren
)


def _check_state(value) -> Qt.CheckState:
    if isinstance(value, Qt.CheckState):
        return value
    try:
        return Qt.CheckState(int(value))
    except (TypeError, ValueError):
        return Qt.CheckState.Unchecked
