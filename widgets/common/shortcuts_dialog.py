"""Help → Keyboard shortcuts: every key the window answers to, in a table that scrolls (a
message box with thirty rows is taller than a 680 px screen)."""

from __future__ import annotations

import re

from PySide6.QtCore import Qt, QTimer
from PySide6.QtGui import QFont, QFontMetrics
from PySide6.QtWidgets import (
    QDialog,
    QDialogButtonBox,
    QHeaderView,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
)

from state.i18n import tr

_BOLD = re.compile(r"^<b>(.*)</b>$")


class QtShortcutsDialog(QDialog):
    """Rows of (action, keys); an action written as ``<b>…</b>`` with no keys heads a group."""

    def __init__(self, rows, parent=None) -> None:
        super().__init__(parent)
        self.setObjectName("shortcutsDialog")
        self.setWindowTitle(tr("Shortcuts"))
        table = QTableWidget(len(rows), 2, self)
        table.setObjectName("shortcutTable")
        table.setHorizontalHeaderLabels([tr("Action"), tr("Keys")])
        table.verticalHeader().hide()
        table.setEditTriggers(QTableWidget.EditTrigger.NoEditTriggers)
        table.setSelectionMode(QTableWidget.SelectionMode.NoSelection)
        table.setShowGrid(False)
        table.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        # The keys wrap when the screen is too narrow for the longest ("Drag sideways (Shift
        # finer, Ctrl in 5° steps)"): never cut off.
        table.setWordWrap(True)
        bold = QFont(table.font())
        bold.setBold(True)
        for i, (action, keys) in enumerate(rows):
            head = _BOLD.match(action)
            item = QTableWidgetItem(head.group(1) if head else action)
            if head:
                item.setFont(bold)
            table.setItem(i, 0, item)
            key_item = QTableWidgetItem(keys)
            key_item.setFont(bold)
            table.setItem(i, 1, key_item)
        table.resizeRowsToContents()
        header = table.horizontalHeader()
        header.setSectionResizeMode(0, QHeaderView.ResizeMode.ResizeToContents)
        header.setSectionResizeMode(1, QHeaderView.ResizeMode.Stretch)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Close, self)
        buttons.rejected.connect(self.reject)
        buttons.accepted.connect(self.accept)
        layout = QVBoxLayout(self)
        layout.addWidget(table)
        layout.addWidget(buttons)
        self.table = table
        screen = parent.screen().availableGeometry() if parent is not None else None
        # Wide enough for both columns' whole texts (the stretched key column's own width
        # is not in the header's length), within the screen.
        scroll = table.style().pixelMetric(table.style().PixelMetric.PM_ScrollBarExtent)
        width = table.sizeHintForColumn(0) + table.sizeHintForColumn(1) + scroll + 2 * 24 + 20
        height = table.verticalHeader().length() + 100
        if screen is not None:
            width, height = min(width, screen.width() - 40), min(height, screen.height() - 80)
        self.resize(max(width, 420), height)

    def resizeEvent(self, event) -> None:  # noqa: N802 - Qt override
        super().resizeEvent(event)
        # A narrower key column wraps the keys onto more lines (and a wider one back onto
        # one): once the table has its new width, the rows follow it.
        QTimer.singleShot(0, self.table, self.table.resizeRowsToContents)

    def cut_texts(self) -> list[str]:
        """The texts that do not fit their cells (for the tests: none should)."""
        table, out = self.table, []
        for row in range(table.rowCount()):
            for col in range(table.columnCount()):
                item = table.item(row, col)
                rect = table.visualItemRect(item)
                metrics = QFontMetrics(item.font())
                needed = metrics.boundingRect(
                    rect.adjusted(3, 0, -3, 0), int(Qt.TextFlag.TextWordWrap), item.text()
                )
                if needed.width() > rect.width() or needed.height() > rect.height() + 1:
                    out.append(item.text())
        return out
