"""The lecture's comparison of matrices and quaternions, every count measured by running the
app's own code (``transforms.opcount.operation_table``)."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QColor
from PySide6.QtWidgets import (
    QAbstractItemView,
    QHeaderView,
    QLabel,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
    QWidget,
)

from state import i18n
from state.i18n import N_, tr
from transforms.opcount import operation_table
from widgets import style

COLUMNS = (
    N_("operation"),
    N_("multiplications"),
    N_("additions"),
    N_("lecture (× / +)"),
    N_("note"),
)


class QtOperationCounts(QWidget):
    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        self.setObjectName("operationCounts")
        self.setAccessibleName(tr("Operation counts, measured"))
        self.rows = operation_table()
        title = QLabel(f"<h3>{tr('Operation counts, measured')}</h3>")
        intro = QLabel(
            tr(
                "Each count is measured now: the app's own formulas run on numbers that count "
                "every multiplication and every addition or subtraction they take part in. "
                "“lecture” is the slide's figure where it gives one."
            )
        )
        intro.setWordWrap(True)
        self.table = QTableWidget(len(self.rows), len(COLUMNS))
        self.table.setObjectName("opcountTable")
        self.table.setHorizontalHeaderLabels([tr(c) for c in COLUMNS])
        self.table.verticalHeader().setVisible(False)
        self.table.setEditTriggers(QAbstractItemView.EditTrigger.NoEditTriggers)
        self.table.setWordWrap(True)
        for i, row in enumerate(self.rows):
            cells = [
                i18n.localize(row.name),
                str(row.muls),
                str(row.adds),
                "—" if row.lecture is None else f"{row.lecture[0]} / {row.lecture[1]}",
                i18n.localize(row.note),
            ]
            for j, text in enumerate(cells):
                item = QTableWidgetItem(text)
                if j in (1, 2, 3):
                    item.setTextAlignment(Qt.AlignmentFlag.AlignCenter)
                if j == 3 and row.lecture is not None:
                    ok = row.matches_lecture
                    item.setForeground(QColor(style.COLORS["ok" if ok else "error"]))
                    item.setToolTip(tr("= lecture") if ok else tr("≠ lecture"))
                self.table.setItem(i, j, item)
        header = self.table.horizontalHeader()
        header.setSectionResizeMode(0, QHeaderView.ResizeMode.ResizeToContents)
        for j in (1, 2, 3):
            header.setSectionResizeMode(j, QHeaderView.ResizeMode.ResizeToContents)
        header.setSectionResizeMode(4, QHeaderView.ResizeMode.Stretch)
        # Each row as tall as its wrapped text at the columns' widths as they are now: rows
        # sized once, before the columns settled, stayed three to five times too tall.
        self.table.verticalHeader().setSectionResizeMode(QHeaderView.ResizeMode.ResizeToContents)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(8, 8, 8, 8)
        layout.addWidget(title)
        layout.addWidget(intro)
        layout.addWidget(self.table, 1)
