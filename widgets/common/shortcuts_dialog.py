"""Help → Keyboard shortcuts: every key the window answers to, in a table that scrolls (a
message box with thirty rows is taller than a 680 px screen)."""

from __future__ import annotations

import re

from PySide6.QtCore import Qt
from PySide6.QtGui import QFont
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
        table.setWordWrap(False)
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
        width = table.horizontalHeader().length() + 60
        height = table.verticalHeader().length() + 100
        if screen is not None:
            width, height = min(width + 120, screen.width() - 40), min(height, screen.height() - 80)
        self.resize(max(width, 420), height)
