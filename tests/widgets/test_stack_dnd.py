"""Drag and drop between the palette and the stack, at the three levels of docs/headless.md:

1. the model's mimeData()/dropMimeData() directly;
2. the real view, with QDragEnterEvent / QDragMoveEvent / QDropEvent sent to its viewport;
3. a real drag with the mouse, under xcb only (offscreen's QDrag.exec returns at once).

Level 3 runs with: env -u QT_QPA_PLATFORM .venv/bin/python -m pytest tests/widgets/test_stack_dnd.py
--xvfb-backend=xvfb (pytest-xvfb provides the X server).
"""

from __future__ import annotations

import json

import pytest
from PySide6.QtCore import QByteArray, QMimeData, QModelIndex, QPoint, QPointF, Qt, QTimer
from PySide6.QtGui import QDrag, QDragEnterEvent, QDragMoveEvent, QDropEvent, QGuiApplication
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication, QHBoxLayout, QWidget

from state.notation import parse_block
from state.workbench import Workbench
from widgets.stack.qt_palette import PALETTE_2D
from widgets.stack.qt_stack_editor import QtPalette, QtStackEditor
from widgets.stack.qt_stack_model import MIME_TYPE, StackItemModel, decode_payload, new_block_mime

ROTATE_ABOUT_P = "T(3, 2) R(90deg) T(-3, -2)"
COPY = Qt.DropAction.CopyAction
MOVE = Qt.DropAction.MoveAction


@pytest.fixture
def wb():
    workbench = Workbench()
    workbench.set_stack_text(ROTATE_ABOUT_P)
    workbench.undo_stack.clear()
    return workbench


@pytest.fixture
def editor(qtbot, wb):
    widget = QtStackEditor(wb)
    qtbot.addWidget(widget)
    widget.resize(360, 700)
    widget.show()
    qtbot.waitExposed(widget)
    return widget


def texts(wb) -> list[str]:
    return [b.to_text() for b in wb.stack.blocks]


def raw_mime(payload) -> QMimeData:
    mime = QMimeData()
    data = payload if isinstance(payload, bytes) else json.dumps(payload).encode()
    mime.setData(MIME_TYPE, QByteArray(data))
    return mime


# ---- level 1: the model ------------------------------------------------------------------


def test_mime_data_of_rows_is_a_move_payload(qapp, wb):
    model = StackItemModel(wb)
    mime = model.mimeData([model.index(2), model.index(0)])
    payload = decode_payload(mime)
    assert payload["op"] == "move"
    assert payload["rows"] == [0, 2]
    assert payload["texts"] == ["T(-3, -2)", "T(3, 2)"]
    assert model.mimeTypes() == [MIME_TYPE]
    # Dropped into a text editor it reads as notation, in written order.
    assert mime.text() == "T(3, 2) T(-3, -2)"


def test_drop_new_inserts_at_the_row_as_one_undo_step(qapp, wb):
    model = StackItemModel(wb)
    placed = []
    model.rows_dropped.connect(placed.append)
    assert model.canDropMimeData(new_block_mime("S(2, 1)"), COPY, 1, 0, QModelIndex())
    assert model.dropMimeData(new_block_mime("S(2, 1)"), COPY, 1, 0, QModelIndex())
    assert texts(wb) == ["T(-3, -2)", "S(2, 1)", "R(90deg)", "T(3, 2)"]
    assert placed == [[1]]
    assert model.rowCount() == 4
    assert wb.undo_stack.undo_label == "Add Scale"
    wb.undo_stack.undo()
    assert wb.stack.to_text() == ROTATE_ABOUT_P


def test_drop_row_minus_one_appends_and_onto_a_row_inserts_before_it(qapp, wb):
    model = StackItemModel(wb)
    model.dropMimeData(new_block_mime("Sh(0.5, 0)"), COPY, -1, -1, QModelIndex())
    assert texts(wb)[-1] == "Sh(0.5, 0)"
    model.dropMimeData(new_block_mime("Ref(0)"), COPY, -1, -1, model.index(1))
    assert wb.stack.blocks[1] == parse_block("Ref(0)")


@pytest.mark.parametrize(
    "rows, row, expected",
    [
        ([0], 3, ["R(90deg)", "T(3, 2)", "T(-3, -2)"]),  # first to the end
        ([2], 0, ["T(3, 2)", "T(-3, -2)", "R(90deg)"]),  # last to the top
        ([0], 2, ["R(90deg)", "T(-3, -2)", "T(3, 2)"]),  # down by one
        ([0], 1, ["T(-3, -2)", "R(90deg)", "T(3, 2)"]),  # onto itself: nothing changes
        ([0, 2], 1, ["T(-3, -2)", "T(3, 2)", "R(90deg)"]),  # two rows at once
    ],
)
def test_drop_move_reorders_the_stack(qapp, wb, rows, row, expected):
    model = StackItemModel(wb)
    mime = model.mimeData([model.index(r) for r in rows])
    assert model.dropMimeData(mime, MOVE, row, 0, QModelIndex())
    assert texts(wb) == expected
    if expected != ["T(-3, -2)", "R(90deg)", "T(3, 2)"]:
        assert len(wb.undo_stack) == 1  # one drop, one undo step
        wb.undo_stack.undo()
    assert wb.stack.to_text() == ROTATE_ABOUT_P


def test_drop_move_with_copy_action_duplicates(qapp, wb):
    model = StackItemModel(wb)
    mime = model.mimeData([model.index(1)])
    assert model.dropMimeData(mime, COPY, 0, 0, QModelIndex())
    assert texts(wb) == ["R(90deg)", "T(-3, -2)", "R(90deg)", "T(3, 2)"]


def test_a_move_from_another_workbench_is_a_copy(qapp, wb):
    other = Workbench()
    other.set_stack_text("S(2, 1) Sh(1, 0)")
    source = StackItemModel(other)
    mime = source.mimeData([source.index(0), source.index(1)])
    model = StackItemModel(wb)
    assert model.dropMimeData(mime, MOVE, 0, 0, QModelIndex())
    assert texts(wb)[:2] == ["Sh(1, 0)", "S(2, 1)"]
    assert texts(other) == ["Sh(1, 0)", "S(2, 1)"]  # the source is untouched


@pytest.mark.parametrize(
    "payload",
    [
        b"not json",
        b"\xff\xfe",
        {"op": "teleport", "text": "T(1, 2)"},
        {"op": "new"},
        {"op": "move", "rows": "0"},
        ["op", "new"],
    ],
)
def test_malformed_payloads_are_refused(qapp, wb, payload):
    model = StackItemModel(wb)
    mime = raw_mime(payload)
    assert not model.canDropMimeData(mime, COPY, 0, 0, QModelIndex())
    assert not model.dropMimeData(mime, COPY, 0, 0, QModelIndex())
    assert wb.stack.to_text() == ROTATE_ABOUT_P


def test_foreign_mime_type_is_refused(qapp, wb):
    model = StackItemModel(wb)
    mime = QMimeData()
    mime.setText("T(1, 2)")
    assert not model.canDropMimeData(mime, COPY, 0, 0, QModelIndex())
    assert not model.dropMimeData(mime, COPY, 0, 0, QModelIndex())


def test_bad_notation_or_dimension_is_refused_with_a_reason(qapp, wb):
    model = StackItemModel(wb)
    reasons = []
    model.edit_failed.connect(reasons.append)
    assert not model.dropMimeData(new_block_mime("T(1, 2"), COPY, 0, 0, QModelIndex())
    assert not model.dropMimeData(new_block_mime("Rx(30deg)"), COPY, 0, 0, QModelIndex())
    assert wb.stack.to_text() == ROTATE_ABOUT_P
    # Nobody typed the dropped text, so the reasons name no column of it.
    assert reasons == [
        "expected ')' after 2 arguments of T",
        "Rx is a 3D block but the stack is 2D (the stack was declared 2D)",
    ]


def test_every_palette_entry_drops_into_the_stack(qapp, wb):
    model = StackItemModel(wb)
    for entry in PALETTE_2D:
        assert model.dropMimeData(new_block_mime(entry.text), COPY, 0, 0, QModelIndex())
        assert wb.stack.blocks[0] == parse_block(entry.text)


def test_palette_mime_data_is_a_new_payload(qtbot, wb):
    palette = QtPalette(wb)
    qtbot.addWidget(palette)
    mime = palette.mimeData([palette.item(2)])
    assert decode_payload(mime) == {"op": "new", "text": "R(45deg, 1, 1)"}
    assert mime.text() == "R(45deg, 1, 1)"


# ---- level 2: events through the real view -----------------------------------------------


def _point(p):
    # Qt 6.12 wants QPointF in the drag-event constructors; older 6.x only has QPoint.
    return QPointF(p)


def _send_drag(view, mime, pos: QPoint, actions, modifiers=Qt.KeyboardModifier.NoModifier):
    """Enter, move and drop at ``pos`` of the viewport; returns the three events."""
    no_buttons = Qt.MouseButton.NoButton
    no_mods = modifiers
    viewport = view.viewport()
    try:
        enter = QDragEnterEvent(_point(pos), actions, mime, no_buttons, no_mods)
    except TypeError:
        enter = QDragEnterEvent(pos, actions, mime, no_buttons, no_mods)
    QApplication.sendEvent(viewport, enter)
    try:
        move = QDragMoveEvent(_point(pos), actions, mime, no_buttons, no_mods)
    except TypeError:
        move = QDragMoveEvent(pos, actions, mime, no_buttons, no_mods)
    QApplication.sendEvent(viewport, move)
    drop = QDropEvent(_point(pos), actions, mime, no_buttons, no_mods)
    QApplication.sendEvent(viewport, drop)
    return enter, move, drop


def _upper_half(view, row: int) -> QPoint:
    rect = view.visualRect(view.model().index(row))
    return QPoint(rect.center().x(), rect.top() + 2)


def _lower_half(view, row: int) -> QPoint:
    rect = view.visualRect(view.model().index(row))
    return QPoint(rect.center().x(), rect.bottom() - 2)


def test_view_accepts_a_palette_block_and_inserts_it_where_it_is_dropped(editor, wb):
    view = editor.view
    enter, move, drop = _send_drag(view, new_block_mime("S(2, 1)"), _upper_half(view, 1), COPY)
    assert enter.isAccepted()
    assert move.isAccepted()
    assert drop.isAccepted()
    assert drop.dropAction() == COPY
    assert texts(wb) == ["T(-3, -2)", "S(2, 1)", "R(90deg)", "T(3, 2)"]
    assert editor.selected_rows() == [1]
    assert editor.block_editor.names() == ["sx", "sy"]


def test_drop_in_the_lower_half_of_a_row_inserts_below_it(editor, wb):
    view = editor.view
    _send_drag(view, new_block_mime("Ref(0)"), _lower_half(view, 2), COPY)
    assert wb.stack.blocks[3] == parse_block("Ref(0)")


def test_drop_below_the_last_row_appends(editor, wb):
    view = editor.view
    below = _lower_half(view, 2) + QPoint(0, 40)
    assert not view.indexAt(below).isValid()
    _send_drag(view, new_block_mime("Sh(0.5, 0)"), below, COPY)
    assert texts(wb)[-1] == "Sh(0.5, 0)"


def test_reordering_in_the_view_keeps_the_moved_block_selected(editor, wb):
    view = editor.view
    editor.select_rows([0])
    mime = editor.model.mimeData([editor.model.index(0)])
    enter, move, drop = _send_drag(view, mime, _lower_half(view, 2), MOVE | COPY)
    assert enter.isAccepted() and drop.isAccepted()
    assert drop.dropAction() == MOVE
    assert texts(wb) == ["R(90deg)", "T(3, 2)", "T(-3, -2)"]
    assert editor.selected_rows() == [2]
    assert editor.block_editor.field("dx").text() == "-3"
    assert len(wb.stack.blocks) == 3  # moved, not copied, not deleted afterwards


def test_ctrl_drag_in_the_view_copies(editor, wb):
    view = editor.view
    mime = editor.model.mimeData([editor.model.index(1)])
    _send_drag(view, mime, _upper_half(view, 0), MOVE | COPY, Qt.KeyboardModifier.ControlModifier)
    assert texts(wb) == ["R(90deg)", "T(-3, -2)", "R(90deg)", "T(3, 2)"]


def test_view_ignores_drags_that_are_not_blocks(editor, wb):
    view = editor.view
    mime = QMimeData()
    mime.setText("T(1, 2)")
    enter, move, drop = _send_drag(view, mime, _upper_half(view, 1), COPY)
    assert not enter.isAccepted()
    assert not drop.isAccepted()
    assert wb.stack.to_text() == ROTATE_ABOUT_P


def test_a_refused_drop_is_reported_and_changes_nothing(editor, wb):
    view = editor.view
    messages = []
    editor.message.connect(messages.append)
    enter, move, drop = _send_drag(view, new_block_mime("T(1,"), _upper_half(view, 0), COPY)
    assert enter.isAccepted()  # it looks like a block until it is parsed
    assert not drop.isAccepted()
    assert wb.stack.to_text() == ROTATE_ABOUT_P
    assert messages == ["expected argument 2 of T, found the end of the text"]


def test_start_drag_never_deletes_rows_itself(editor, wb):
    # Offscreen, QDrag.exec() returns at once without a drop: Qt's default startDrag
    # would then remove the "moved" rows. Ours leaves the stack to dropMimeData.
    editor.select_rows([0, 1])
    # Under xcb exec() runs a real drag loop: cancel it, which also drops nothing.
    QTimer.singleShot(200, QDrag.cancel)
    editor.view.startDrag(MOVE | COPY)
    assert wb.stack.to_text() == ROTATE_ABOUT_P
    assert editor.model.rowCount() == 3


def test_empty_stack_accepts_a_drop(qtbot):
    wb = Workbench()
    editor = QtStackEditor(wb)
    qtbot.addWidget(editor)
    editor.show()
    qtbot.waitExposed(editor)
    center = editor.view.viewport().rect().center()
    enter, _, drop = _send_drag(editor.view, new_block_mime("T(1, 1)"), center, COPY)
    assert enter.isAccepted() and drop.isAccepted()
    assert texts(wb) == ["T(1, 1)"]
    assert editor.current_row() == 0


# ---- level 3: a real drag with the mouse (xcb only) --------------------------------------


@pytest.fixture
def window(qtbot, wb):
    if QGuiApplication.platformName() == "offscreen":
        pytest.skip("offscreen's QDrag.exec() returns at once; a real drag needs xcb")
    host = QWidget()
    layout = QHBoxLayout(host)
    palette = QtPalette(wb)
    editor = QtStackEditor(wb)
    layout.addWidget(palette)
    layout.addWidget(editor)
    qtbot.addWidget(host)
    host.resize(720, 600)
    host.show()
    qtbot.waitExposed(host)
    host.activateWindow()
    qtbot.waitActive(host)
    return host, palette, editor


def _real_drag(qtbot, host, source_widget, start: QPoint, target_widget, end: QPoint):
    handle = host.windowHandle()
    start_w = source_widget.mapTo(host, start)
    end_w = target_widget.mapTo(host, end)
    no = Qt.KeyboardModifier.NoModifier
    done = []

    def finish():
        # Runs inside QDrag.exec()'s own event loop.
        for step in range(1, 6):
            QTest.mouseMove(handle, start_w + (end_w - start_w) * (step / 5))
            QTest.qWait(20)
        QTest.mouseRelease(handle, Qt.MouseButton.LeftButton, no, end_w)
        done.append(True)

    QTimer.singleShot(300, finish)
    QTimer.singleShot(3000, QDrag.cancel)  # CI can never hang in the drag loop
    QTest.mousePress(handle, Qt.MouseButton.LeftButton, no, start_w)
    distance = QApplication.startDragDistance() + 5
    QTest.mouseMove(handle, start_w + QPoint(distance, 0))
    QTest.mouseMove(handle, start_w + QPoint(2 * distance, 0))
    qtbot.waitUntil(lambda: bool(done), timeout=5000)


def test_real_drag_from_the_palette_into_the_stack(qtbot, window, wb):
    host, palette, editor = window
    rows = {e.key: i for i, e in enumerate(PALETTE_2D)}
    item = palette.item(rows["scale"])
    start = palette.visualItemRect(item).center()
    end = _upper_half(editor.view, 1)
    _real_drag(qtbot, host, palette.viewport(), start, editor.view.viewport(), end)
    qtbot.waitUntil(lambda: len(wb.stack.blocks) == 4, timeout=3000)
    assert texts(wb) == ["T(-3, -2)", "S(2, 1)", "R(90deg)", "T(3, 2)"]


def test_real_drag_reorders_within_the_stack(qtbot, window, wb):
    host, palette, editor = window
    view = editor.view
    editor.select_rows([0])
    start = view.visualRect(editor.model.index(0)).center() + QPoint(30, 0)
    end = _lower_half(view, 2)
    _real_drag(qtbot, host, view.viewport(), start, view.viewport(), end)
    qtbot.waitUntil(lambda: texts(wb)[-1] == "T(-3, -2)", timeout=3000)
    assert texts(wb) == ["R(90deg)", "T(3, 2)", "T(-3, -2)"]
    assert editor.selected_rows() == [2]
