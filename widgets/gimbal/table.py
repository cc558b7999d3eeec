"""One orientation, many names: the current orientation in all 24 sequences, the lock flag
and the other solution; a click on a row switches the gimbal to that sequence, a click on
its other solution switches to that triple.

The 24 extractions are refreshed only while the table is shown (a drag elsewhere does not
pay for them).
"""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QColor, QFont
from PySide6.QtWidgets import (
    QAbstractItemView,
    QHeaderView,
    QLabel,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
    QWidget,
)

from state.gimbal.document import Gimbal, degrees_text, euler_text, list_separator
from state.i18n import N_, tr
from widgets import style
from widgets.common.binding import subscribe

COLUMNS = (N_("Sequence"), N_("Frame"), "α", "β", "γ", N_("Lock"), N_("Other solution (α, β, γ)"))
OTHER_COLUMN = 6


def _deg(x: float) -> str:
    return degrees_text(x, 1)


class QtEulerTable(QWidget):
    """objectName ``eulerTable`` (the QTableWidget inside is ``eulerTableView``)."""

    def __init__(self, document: Gimbal, parent=None):
        super().__init__(parent)
        self.doc = document
        self.setObjectName("eulerTable")
        self.setAccessibleName(tr("One orientation, many names"))
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        hint = QLabel(
            tr(
                "Click a row to use that sequence (same orientation); click its other solution "
                "to switch to that triple."
            )
        )
        hint.setWordWrap(True)
        layout.addWidget(hint)
        self.view = QTableWidget(24, len(COLUMNS))
        self.view.setObjectName("eulerTableView")
        self.view.setHorizontalHeaderLabels([tr(c) if c not in "αβγ" else c for c in COLUMNS])
        self.view.verticalHeader().hide()
        self.view.setEditTriggers(QAbstractItemView.EditTrigger.NoEditTriggers)
        self.view.setSelectionBehavior(QAbstractItemView.SelectionBehavior.SelectRows)
        self.view.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
        # Every column as wide as its widest text, on one line: a stretched last column got
        # only what was left of the width and elided the other solution ("−160.0, 150.0, …")
        # however far it was scrolled.
        header = self.view.horizontalHeader()
        header.setSectionResizeMode(QHeaderView.ResizeMode.ResizeToContents)
        header.setStretchLastSection(False)
        self.view.setWordWrap(False)
        self.view.setTextElideMode(Qt.TextElideMode.ElideNone)
        self.view.verticalHeader().setSectionResizeMode(QHeaderView.ResizeMode.ResizeToContents)
        for r in range(24):
            for c in range(len(COLUMNS)):
                item = QTableWidgetItem()
                if 2 <= c <= 4:
                    item.setTextAlignment(
                        Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter
                    )
                self.view.setItem(r, c, item)
        layout.addWidget(self.view, 1)
        self.view.cellClicked.connect(self._on_click)
        self.view.cellActivated.connect(self._on_click)
        self._dirty = True
        self._held = (False, False)  # (the sequence, the other solution) held by an exercise
        subscribe(
            self,
            [
                (document.pose_changed, self._on_change),
                (document.settings_changed, self._on_change),
            ],
        )
        self.refresh()

    def _on_change(self, *_):
        self._dirty = True
        if self.isVisible():
            self.refresh()

    def showEvent(self, ev):  # noqa: N802
        if self._dirty:
            self.refresh()
        super().showEvent(ev)

    def rows(self):
        return self.doc.derived().names

    def refresh(self) -> None:
        self._dirty = False
        current = self.doc.sequence
        bold = QFont(self.font())
        bold.setBold(True)
        normal = QFont(self.font())
        lock_color = QColor(style.COLORS["highlight"])
        for r, row in enumerate(self.rows()):
            texts = [
                row.sequence,
                tr("intrinsic") if row.sequence.isupper() else tr("extrinsic"),
                *(_deg(a) for a in row.angles),
                tr("exact") if row.exactly_locked else (tr("near") if row.near else ""),
                list_separator().join(_deg(a) for a in row.other),
            ]
            for c, text in enumerate(texts):
                item = self.view.item(r, c)
                item.setText(text)
                item.setFont(bold if row.sequence == current else normal)
                item.setData(Qt.ItemDataRole.UserRole, row.sequence)
                if c == 5:
                    item.setForeground(lock_color)
                if c == OTHER_COLUMN:
                    item.setToolTip(
                        tr("Switch to the other solution")
                        + ": "
                        + euler_text(row.sequence, row.other)
                    )
        index = next(i for i, row in enumerate(self.rows()) if row.sequence == current)
        self.view.blockSignals(True)
        self.view.selectRow(index)
        self.view.blockSignals(False)

    def hold(self, *, sequence: bool, other: bool) -> None:
        """While an exercise holds them, a click switches neither the sequence nor to the
        other solution (the table still names the orientation)."""
        self._held = (sequence, other)

    def _on_click(self, r: int, c: int) -> None:
        row = self.rows()[r]
        sequence_held, other_held = self._held
        if c == OTHER_COLUMN and other_held:
            return
        if row.sequence != self.doc.sequence and sequence_held:
            return
        if c == OTHER_COLUMN:
            self.doc.set_pose(row.sequence, row.other, "Switch to the other solution")
        elif row.sequence != self.doc.sequence:
            self.doc.set_sequence(row.sequence)
