"""The Vertices tab: the shape's vertices as numbers (x, y editable; x′, y′ after M), and
the points and vectors, each cell checked as it is typed."""

from __future__ import annotations

import math

from PySide6.QtCore import QRectF, Qt
from PySide6.QtGui import (
    QBrush,
    QColor,
    QFont,
    QIcon,
    QKeySequence,
    QPainter,
    QPalette,
    QPen,
    QPixmap,
    QShortcut,
)
from PySide6.QtWidgets import (
    QHBoxLayout,
    QHeaderView,
    QLabel,
    QLineEdit,
    QListWidget,
    QPushButton,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
    QWidget,
)

from state import i18n
from state.i18n import tr, tr_ctx
from state.workbench.shapes import vertex_name
from widgets import style
from widgets.common.binding import subscribe, updating
from widgets.workbench.canvas_layers import faded, label_number, quiet

# ---- typed vertices, points and vectors ---------------------------------------------------


def _parse_number(text: str) -> float:
    """A number or a safe expression (``sqrt(2)/2``); ValueError with a readable reason."""
    from state.notation import evaluate_expression

    try:
        value = evaluate_expression(text)
    except ValueError as exc:
        # A NotationError's "column 1: " points into the stack text; a cell has no columns.
        text = getattr(exc, "text", None)
        reason = text.localized(i18n.language()) if hasattr(text, "localized") else str(exc)
        raise ValueError(reason or tr("not a number: {text}", text=text)) from None
    if not math.isfinite(value):
        raise ValueError(tr("not a number: {text}", text=text))
    return value


_error_icon_cache: list[QIcon] = []


def _error_icon() -> QIcon:
    """A red disc with a white "!": it shows on a selected cell, where a tint would not."""
    if not _error_icon_cache:
        size = 16
        pixmap = QPixmap(size, size)
        pixmap.fill(Qt.GlobalColor.transparent)
        painter = QPainter(pixmap)
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        painter.setPen(QPen(QColor("white"), 1.0))
        painter.setBrush(QBrush(QColor(style.COLORS["error"])))
        painter.drawEllipse(QRectF(0.5, 0.5, size - 1.0, size - 1.0))
        font = QFont()
        font.setBold(True)
        font.setPixelSize(12)
        painter.setFont(font)
        painter.drawText(QRectF(0, 0, size, size), Qt.AlignmentFlag.AlignCenter, "!")
        painter.end()
        icon = QIcon(pixmap)
        icon.addPixmap(pixmap, QIcon.Mode.Selected)  # untinted by the selection colour
        _error_icon_cache.append(icon)
    return _error_icon_cache[0]


def _error_label(name: str) -> QLabel:
    label = QLabel()
    label.setObjectName(name)
    label.setWordWrap(True)
    label.setStyleSheet(f"color: {style.COLORS['error']};")
    label.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
    label.hide()
    return label


def _mark(widget_or_item, error: str | None, palette: QPalette) -> None:
    """Show a bad value in place, with the reason, instead of refusing the keystroke."""
    error_color = QColor(style.COLORS["error"])
    if isinstance(widget_or_item, QTableWidgetItem):
        if error:
            # Background, text colour and an icon: a selected cell paints the highlight over
            # the first two, the icon stays.
            widget_or_item.setBackground(QBrush(faded(error_color, 70)))
            widget_or_item.setForeground(QBrush(error_color))
            widget_or_item.setIcon(_error_icon())
            widget_or_item.setToolTip(tr("{error} — the last valid value stays", error=error))
        else:
            for role in (
                Qt.ItemDataRole.BackgroundRole,
                Qt.ItemDataRole.ForegroundRole,
                Qt.ItemDataRole.DecorationRole,
            ):
                widget_or_item.setData(role, None)
            widget_or_item.setToolTip("")
        return
    widget_or_item.setProperty("invalid", bool(error))
    if error:
        widget_or_item.setStyleSheet(f"QLineEdit {{ border: 2px solid {error_color.name()}; }}")
        widget_or_item.setToolTip(tr("{error} — the last valid value stays", error=error))
    else:
        widget_or_item.setStyleSheet("")
        widget_or_item.setToolTip("")


class QtVertexTable(QWidget):
    """The shape's vertices as numbers (x, y editable; x', y' after M), and points/vectors."""

    def __init__(self, workbench, parent=None) -> None:
        super().__init__(parent)
        self.workbench = workbench
        self.setObjectName("vertexTable")
        self.setAccessibleName(tr("Vertex table"))

        self.table = QTableWidget(0, 4)
        self.table.setObjectName("vertexGrid")
        self.table.setAccessibleName(tr("Vertices"))
        self.table.setHorizontalHeaderLabels(["x", "y", "x'", "y'"])
        self.table.horizontalHeader().setSectionResizeMode(QHeaderView.ResizeMode.Stretch)
        self.table.itemChanged.connect(self._on_item_changed)
        # Why the last typed value was refused, in words under the table (not only a tooltip).
        self.vertex_error = _error_label("vertexError")

        self.add_vertex_button = QPushButton(tr("Add vertex"))
        self.add_vertex_button.setObjectName("addVertexButton")
        self.add_vertex_button.clicked.connect(self._add_vertex)
        self.remove_vertex_button = QPushButton(tr("Remove vertex"))
        self.remove_vertex_button.setObjectName("removeVertexButton")
        self.remove_vertex_button.clicked.connect(self._remove_vertex)
        vrow = QHBoxLayout()
        vrow.addWidget(self.add_vertex_button)
        vrow.addWidget(self.remove_vertex_button)

        points_label = QLabel(tr("Points and vectors"))
        self.point_x = QLineEdit("1")
        self.point_x.setObjectName("pointX")
        self.point_x.setAccessibleName(tr("Point or vector x"))
        self.point_y = QLineEdit("1")
        self.point_y.setObjectName("pointY")
        self.point_y.setAccessibleName(tr("Point or vector y"))
        self.point_error = _error_label("pointError")
        for edit in (self.point_x, self.point_y):
            edit.textEdited.connect(self._recheck_point_fields)
        tip = tr("A point (w = 1) moves with every block; a vector (w = 0) ignores translation")
        self.add_point_button = QPushButton(tr("Add point"))
        self.add_point_button.setObjectName("addPointButton")
        self.add_point_button.setToolTip(tip)
        self.add_point_button.clicked.connect(lambda: self._add_point(vector=False))
        self.add_vector_button = QPushButton(tr("Add vector"))
        self.add_vector_button.setObjectName("addVectorButton")
        self.add_vector_button.setToolTip(tip)
        self.add_vector_button.clicked.connect(lambda: self._add_point(vector=True))
        prow = QHBoxLayout()
        prow.addWidget(QLabel("x"))
        prow.addWidget(self.point_x)
        prow.addWidget(QLabel("y"))
        prow.addWidget(self.point_y)
        brow = QHBoxLayout()
        brow.addWidget(self.add_point_button)
        brow.addWidget(self.add_vector_button)
        self.point_list = QListWidget()
        self.point_list.setObjectName("pointList")
        self.point_list.setAccessibleName(tr("Points and vectors"))
        self.remove_point_button = QPushButton(tr("Remove"))
        self.remove_point_button.setObjectName("removePointButton")
        self.remove_point_button.clicked.connect(self._remove_point)
        delete = QShortcut(QKeySequence(QKeySequence.StandardKey.Delete), self.point_list)
        delete.setContext(Qt.ShortcutContext.WidgetShortcut)
        delete.activated.connect(self._remove_point)
        for w in (
            self.add_vertex_button,
            self.remove_vertex_button,
            self.add_point_button,
            self.add_vector_button,
            self.remove_point_button,
        ):
            w.setAccessibleName(w.text())

        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addWidget(self.table, 2)
        layout.addWidget(self.vertex_error)
        layout.addLayout(vrow)
        layout.addSpacing(6)
        layout.addWidget(points_label)
        layout.addLayout(prow)
        layout.addWidget(self.point_error)
        layout.addLayout(brow)
        layout.addWidget(self.point_list, 1)
        layout.addWidget(self.remove_point_button)

        subscribe(
            self,
            [
                (workbench.shape_changed, self._fill),
                (workbench.stack_changed, self._on_matrix_change),
                (workbench.step_changed, self._on_matrix_change),
                (workbench.points_changed, self._fill_points),
                (workbench.settings_changed, self._on_matrix_change),
            ],
        )
        self._fill()
        self._fill_points()

    def _fmt(self, x: float) -> str:
        return label_number(x, self.workbench.settings.decimals, False)

    @quiet
    def _on_matrix_change(self, *args) -> None:
        self._fill_transformed()
        self._fill_points()

    @quiet
    def _fill(self) -> None:
        verts = self.workbench.shape.array()
        self._show_vertex_error(None)  # new items: whatever was refused is history
        with updating(self.table):
            self.table.setRowCount(len(verts))
            self.table.setVerticalHeaderLabels([vertex_name(i) for i in range(len(verts))])
            for row, (x, y) in enumerate(verts):
                for col, value in enumerate((x, y)):
                    item = QTableWidgetItem(self._fmt(value))
                    item.setData(Qt.ItemDataRole.UserRole, float(value))
                    self.table.setItem(row, col, item)
            self.remove_vertex_button.setEnabled(len(verts) > 1)
        self._fill_transformed()

    def _fill_transformed(self) -> None:
        verts = self.workbench.transformed_vertices()
        with updating(self.table):
            for row, (x, y) in enumerate(verts):
                for col, value in ((2, x), (3, y)):
                    item = self.table.item(row, col)
                    if item is None:
                        item = QTableWidgetItem()
                        item.setFlags(item.flags() & ~Qt.ItemFlag.ItemIsEditable)
                        item.setForeground(self.palette().color(QPalette.ColorRole.PlaceholderText))
                        self.table.setItem(row, col, item)
                    item.setText(self._fmt(value))

    def _on_item_changed(self, item: QTableWidgetItem) -> None:
        if item.column() > 1:
            return
        row, col = item.row(), item.column()
        verts = self.workbench.shape.array()
        if row >= len(verts):
            return
        try:
            value = _parse_number(item.text())
        except ValueError as exc:
            # The edit has ended (the cell committed it): the cell goes back to the value in
            # force, marked, and the reason is spelled out under the table.
            in_force = self._fmt(verts[row][col])
            with updating(self.table):
                item.setText(in_force)
                _mark(item, str(exc), self.palette())
            cell = f"{vertex_name(row)}, {'xy'[col]}"
            self._show_vertex_error(
                tr(
                    "{cell}: {error} — the value in force ({value}) stays",
                    cell=cell,
                    error=str(exc),
                    value=in_force,
                )
            )
            return
        with updating(self.table):
            _mark(item, None, self.palette())
        self._show_vertex_error(None)
        x, y = verts[row]
        x, y = (value, y) if col == 0 else (x, value)
        self.workbench.move_vertex(row, x, y)

    def _show_vertex_error(self, message: str | None) -> None:
        self.vertex_error.setText(message or "")
        self.vertex_error.setVisible(bool(message))

    def is_marked(self, row: int, col: int) -> bool:
        item = self.table.item(row, col)
        return item is not None and item.data(Qt.ItemDataRole.DecorationRole) is not None

    def _add_vertex(self) -> None:
        verts = self.workbench.shape.array()
        # Halfway back to the first vertex, so the new vertex sits on the closing edge.
        new = (verts[-1] + verts[0]) / 2 if len(verts) > 1 else verts[-1] + 1.0
        self.workbench.set_vertices(
            [*verts.tolist(), new.tolist()], label=tr_ctx("undo", "Add vertex")
        )

    def _remove_vertex(self) -> None:
        verts = self.workbench.shape.array().tolist()
        if len(verts) <= 1:
            return
        row = self.table.currentRow()
        row = row if 0 <= row < len(verts) else len(verts) - 1
        del verts[row]
        self.workbench.set_vertices(verts, label=tr_ctx("undo", "Remove vertex"))

    def _check_point_fields(self) -> list[float] | None:
        """Both fields read as numbers, or None; a bad one is marked and explained."""
        values, errors = [], []
        for axis, edit in (("x", self.point_x), ("y", self.point_y)):
            try:
                values.append(_parse_number(edit.text()))
                _mark(edit, None, self.palette())
            except ValueError as exc:
                _mark(edit, str(exc), self.palette())
                errors.append(f"{axis}: {exc}")
        self.point_error.setText("\n".join(errors))
        self.point_error.setVisible(bool(errors))
        return values if not errors else None

    def _recheck_point_fields(self, *_) -> None:
        # Once a field is marked, typing re-checks it, so a fixed value loses its mark.
        if any(e.property("invalid") for e in (self.point_x, self.point_y)):
            self._check_point_fields()

    def _add_point(self, vector: bool) -> None:
        values = self._check_point_fields()
        if values is not None:
            self.workbench.add_point(values[0], values[1], vector=vector)

    def _remove_point(self) -> None:
        row = self.point_list.currentRow()
        if 0 <= row < len(self.workbench.points):
            self.workbench.remove_point(row)

    @quiet
    def _fill_points(self) -> None:
        wb = self.workbench
        self.point_list.clear()
        for i, (p, moved) in enumerate(zip(wb.points, wb.transformed_points())):
            name = wb.point_name(i)
            w = "0" if p.is_vector else "1"
            self.point_list.addItem(
                f"{name} = ({self._fmt(p.x)}, {self._fmt(p.y)}, w={w}) → "
                f"{name}' = ({self._fmt(moved[0])}, {self._fmt(moved[1])})"
            )
        self.remove_point_button.setEnabled(bool(wb.points))


# The contract names QtStepControls next to the canvas; it lives in its own module.
from widgets.common.step_controls import QtStepControls  # noqa: E402, F401
