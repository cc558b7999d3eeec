"""The palette of transformation blocks a student drags into the stack.

The palette is built from a plain list of entries (``PALETTE_2D``, ``PALETTE_3D``), so
the 3D workbench gets its palette by passing another list, not another widget.
"""

from __future__ import annotations

import html
from dataclasses import dataclass

from PySide6.QtCore import QEvent, QItemSelectionModel, QSize, Qt, Signal
from PySide6.QtGui import QDrag, QPalette
from PySide6.QtWidgets import QAbstractItemView, QListView, QListWidget, QListWidgetItem

from state.i18n import N_, tr
from widgets.stack.icons import block_icon
from widgets.stack.qt_stack_model import kind_formula, new_block_mime, operation_message
from widgets.style import is_dark


@dataclass(frozen=True)
class PaletteEntry:
    key: str  # stable id, used in objectNames and tests
    title: str  # English (marked N_); translated with state.i18n.tr when the palette is built
    text: str  # the block it adds, in the stack notation
    icon: str  # a key of widgets.stack.icons.ICON_KEYS
    note: str = ""  # one more line for the tooltip (English marked N_, or a formula)
    short: str = ""  # the list's label when the title is too long for a narrow column

    @property
    def label(self) -> str:
        return self.short or self.title

    @property
    def kind(self) -> str:
        return self.text.split("(", 1)[0].strip()


PALETTE_2D: tuple[PaletteEntry, ...] = (
    PaletteEntry("translate", N_("Translate"), "T(1, 1)", "T"),
    PaletteEntry(
        "rotate", N_("Rotate"), "R(30deg)", "R", N_("about the origin, counter-clockwise")
    ),
    PaletteEntry(
        "rotate_about_point",
        N_("Rotate about point"),
        "R(45deg, 1, 1)",
        "Rp",
        "R(α, px, py) = T(px, py) · R(α) · T(−px, −py)",
    ),
    PaletteEntry("scale", N_("Scale"), "S(2, 1)", "S", N_("a negative factor mirrors")),
    PaletteEntry("shear", N_("Shear"), "Sh(0.5, 0)", "Sh", "x′ = x + shx·y,  y′ = y + shy·x"),
    PaletteEntry(
        "mirror_x",
        N_("Mirror about the x axis"),
        "Ref(0)",
        "RefX",
        "Ref(0): y → −y",
        N_("Mirror (x axis)"),
    ),
    PaletteEntry(
        "mirror_y",
        N_("Mirror about the y axis"),
        "Ref(90deg)",
        "RefY",
        "Ref(90°): x → −x",
        N_("Mirror (y axis)"),
    ),
    PaletteEntry(
        "mirror_line",
        N_("Mirror about a line through the origin"),
        "Ref(30deg)",
        "Ref",
        N_("the line at the angle α from the x axis"),
        N_("Mirror (line)"),
    ),
    PaletteEntry(
        "matrix", N_("General affine matrix"), "M(1, 0, 0, 0, 1, 0)", "M", "M(a, b, c, d, e, f)"
    ),
)

PALETTE_3D: tuple[PaletteEntry, ...] = (
    PaletteEntry("translate", N_("Translate"), "T(1, 1, 1)", "T"),
    PaletteEntry("rotate_x", N_("Rotate about x"), "Rx(30deg)", "Rx"),
    PaletteEntry("rotate_y", N_("Rotate about y"), "Ry(30deg)", "Ry"),
    PaletteEntry("rotate_z", N_("Rotate about z"), "Rz(30deg)", "Rz"),
    PaletteEntry("rotate_axis", N_("Rotate about an axis"), "R(30deg, 1, 1, 0)", "R3"),
    PaletteEntry(
        "rotate_axis_point",
        N_("Rotate about an axis through a point"),
        "R(30deg, 1, 1, 0, 2, 0, 0)",
        "R3",
        "",
        N_("Rotate about axis, point"),
    ),
    PaletteEntry("scale", N_("Scale"), "S(2, 1, 1)", "S"),
    PaletteEntry("shear_x", N_("Shear along x"), "ShX(1, 0)", "ShX"),
    PaletteEntry("shear_y", N_("Shear along y"), "ShY(1, 0)", "ShY"),
    PaletteEntry("shear_z", N_("Shear along z"), "ShZ(1, 0)", "ShZ"),
    PaletteEntry("quaternion", N_("Quaternion"), "Q(1, 0, 0, 0)", "Q", "q = w + xi + yj + zk"),
    PaletteEntry("euler", N_("Euler angles"), "E(ZYX, 30deg, 0, 0)", "E"),
    PaletteEntry(
        "matrix", N_("General affine matrix"), "M(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0)", "M"
    ),
)


GRID_WIDTH, GRID_HEIGHT = 156, 34


def palette_entries(dim: int) -> tuple[PaletteEntry, ...]:
    return PALETTE_3D if dim == 3 else PALETTE_2D


class QtPalette(QListWidget):
    """The list of blocks; Enter/double-click appends one, a drag inserts it anywhere."""

    EntryRole = Qt.ItemDataRole.UserRole + 1  # the PaletteEntry
    TextRole = Qt.ItemDataRole.UserRole + 2  # its notation

    # The stack index a palette action appended at (after the workbench took it).
    block_appended = Signal(int)
    # A block the workbench refused (the text says why), for a status bar.
    message = Signal(str)

    def __init__(self, workbench, entries=None, parent=None) -> None:
        super().__init__(parent)
        self._workbench = workbench
        self._entries = tuple(entries if entries is not None else palette_entries(workbench.dim))
        self.setObjectName("palette")
        self.setAccessibleName(tr("Blocks"))
        self.setAccessibleDescription(
            tr("Transformation blocks: Enter or double-click appends, drag inserts into the stack")
        )
        self.setIconSize(QSize(28, 28))
        self.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
        self.setDragEnabled(True)
        self.setDragDropMode(QAbstractItemView.DragDropMode.DragOnly)
        self.setDefaultDropAction(Qt.DropAction.CopyAction)
        # Two columns in the workbench's narrow left column; one per row when narrower.
        self.setViewMode(QListView.ViewMode.ListMode)
        self.setFlow(QListView.Flow.LeftToRight)
        self.setWrapping(True)
        self.setResizeMode(QListView.ResizeMode.Adjust)
        self.setGridSize(QSize(GRID_WIDTH, GRID_HEIGHT))
        self.setTextElideMode(Qt.TextElideMode.ElideRight)
        self._icon_colors = _icon_colors(self.palette())
        for entry in self._entries:
            self.addItem(self._make_item(entry))
        if self.count():
            # Current (for Enter) but not highlighted: nothing is "chosen" yet.
            self.setCurrentRow(0, QItemSelectionModel.SelectionFlag.NoUpdate)
        self.itemDoubleClicked.connect(lambda item: self.append_row(self.row(item)))

    @property
    def entries(self) -> tuple[PaletteEntry, ...]:
        return self._entries

    def _make_item(self, entry: PaletteEntry) -> QListWidgetItem:
        title = tr(entry.title)
        item = QListWidgetItem(block_icon(entry.icon, self.palette()), tr(entry.label))
        item.setData(self.EntryRole, entry)
        item.setData(self.TextRole, entry.text)
        item.setData(Qt.ItemDataRole.AccessibleTextRole, f"{title}, {entry.text}")
        item.setToolTip(self.tooltip(entry))
        item.setFlags(
            Qt.ItemFlag.ItemIsEnabled | Qt.ItemFlag.ItemIsSelectable | Qt.ItemFlag.ItemIsDragEnabled
        )
        return item

    @staticmethod
    def tooltip(entry: PaletteEntry) -> str:
        title, text = html.escape(tr(entry.title)), html.escape(entry.text)
        parts = [f"<b>{title}</b> &nbsp; <code>{text}</code>"]
        formula = kind_formula(entry.kind)
        if formula:
            parts.append(f"<pre>{html.escape(formula)}</pre>")
        if entry.note:
            parts.append(html.escape(tr(entry.note)))
        hint = tr("Enter or double-click: append to the stack. Drag: insert anywhere in the stack.")
        parts.append(f"<i>{html.escape(hint)}</i>")
        return "<br>".join(parts)

    def append_row(self, row: int) -> bool:
        """Append the block of palette row ``row`` to the stack (one undo step)."""
        from state.notation import parse_block

        item = self.item(row)
        if item is None:
            return False
        wb = self._workbench
        try:
            text = item.data(self.TextRole)
            block = parse_block(text, dim=wb.dim, angle_unit=wb.settings.angle_unit)
            wb.add_block(block)
        except (ValueError, ArithmeticError) as error:
            self.message.emit(operation_message(error))
            return False
        self.block_appended.emit(len(wb.stack.blocks) - 1)
        return True

    def refresh_icons(self) -> None:
        """Draw the icons again when the palette's colours changed (a theme switch)."""
        palette = self.palette()
        colors = _icon_colors(palette)
        if colors == getattr(self, "_icon_colors", None):
            return
        self._icon_colors = colors
        for row in range(self.count()):
            item = self.item(row)
            item.setIcon(block_icon(item.data(self.EntryRole).icon, palette))

    # -- Qt overrides --

    def changeEvent(self, event) -> None:
        super().changeEvent(event)
        if event.type() in (QEvent.Type.PaletteChange, QEvent.Type.ApplicationPaletteChange):
            self.refresh_icons()

    def sizeHint(self) -> QSize:
        # Tall enough for every entry in two columns, so a splitter shows them all at first.
        rows = (len(self._entries) + 1) // 2
        frame = 2 * self.frameWidth() + 4
        return QSize(2 * GRID_WIDTH + frame + 16, rows * GRID_HEIGHT + frame)

    def minimumSizeHint(self) -> QSize:
        return QSize(GRID_WIDTH + 24, 2 * GRID_HEIGHT)

    def keyPressEvent(self, event) -> None:
        if event.key() in (Qt.Key.Key_Return, Qt.Key.Key_Enter) and self.currentRow() >= 0:
            self.append_row(self.currentRow())
            event.accept()
            return
        super().keyPressEvent(event)

    def mimeTypes(self) -> list[str]:
        from widgets.stack.qt_stack_model import MIME_TYPE

        return [MIME_TYPE, "text/plain"]

    def mimeData(self, items):
        items = list(items)
        text = items[0].data(self.TextRole) if items else ""
        return new_block_mime(text)

    def startDrag(self, supported_actions) -> None:
        item = self.currentItem()
        if item is None:
            return
        drag = QDrag(self)
        drag.setMimeData(self.mimeData([item]))
        drag.setPixmap(item.icon().pixmap(self.iconSize()))
        drag.exec(Qt.DropAction.CopyAction, Qt.DropAction.CopyAction)


def _icon_colors(palette: QPalette) -> tuple:
    """What the icons take from a palette (see widgets.stack.icons.block_icon)."""
    return palette.color(QPalette.ColorRole.Text).rgba(), is_dark(palette)
