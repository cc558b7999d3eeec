"""Everything reachable from the keyboard, and F1 saying how."""

from __future__ import annotations

import pytest
from PySide6.QtCore import Qt, QTimer
from PySide6.QtGui import QAction, QKeySequence, QShortcut
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication, QDialog

import app
from widgets.lessons.player import install_lesson_player


@pytest.fixture
def window(qtbot, tmp_path, monkeypatch):
    monkeypatch.setenv("TRANSFORMLAB_DATA_DIR", str(tmp_path / "data"))
    win = app.build_main_window(["--lang", "en", "--stack", "T(3, 2) R(90deg) T(-3, -2)"])
    qtbot.addWidget(win)
    install_lesson_player(win, restore=False, show=True, progress_dir=tmp_path / "progress")
    win.show()
    qtbot.waitExposed(win)
    yield win
    for lab in win.labs.values():
        lab.undo_stack.set_clean()


def _native(seq: QKeySequence) -> str:
    return seq.toString(QKeySequence.SequenceFormat.NativeText)


def test_f1_lists_every_shortcut(qtbot, window):
    rows = window.shortcut_rows()
    keys = " | ".join(k for _, k in rows)
    # Every key the window answers to: menu actions, the stack's actions, window shortcuts.
    expected = set()
    for action in window.findChildren(QAction):
        for seq in action.shortcuts():
            # Not the dedicated Undo/Redo keys some keyboards have (StandardKey adds them).
            if not seq.isEmpty() and seq[0].key().value < Qt.Key.Key_Back.value:
                expected.add(_native(seq))
    for shortcut in window.findChildren(QShortcut):
        if not shortcut.key().isEmpty():
            expected.add(_native(shortcut.key()))
    missing = sorted(k for k in expected if k not in keys)
    assert not missing, missing
    for key in ("Del", "Space", "Ctrl+I", "Alt+Up", "Alt+Down", "Enter", "Tab", "Home"):
        assert key in keys, key
    assert any("palette" in what.lower() for what, _ in rows)
    # F1 opens them, in a window that fits the screen and scrolls. The dialog is modal, so
    # a timer looks for it from inside its exec(), again until it is there (a loaded machine
    # may take longer than any one delay to show it; a missed look must not leave it open).
    shown = []
    poll = QTimer()
    poll.setInterval(50)

    def close():
        dialogs = [
            w for w in QApplication.topLevelWidgets() if isinstance(w, QDialog) and w.isVisible()
        ]
        if dialogs:
            poll.stop()
            shown.append(dialogs[0])
            dialogs[0].accept()

    poll.timeout.connect(close)
    poll.start()
    window.activateWindow()
    qtbot.waitUntil(window.isActiveWindow, timeout=2000)
    QTest.keyClick(window, Qt.Key.Key_F1)
    try:
        qtbot.waitUntil(lambda: bool(shown), timeout=5000)
    finally:
        poll.stop()
    table = shown[0].findChild(object, "shortcutTable")
    assert table is not None and table.rowCount() >= len(rows)
    assert shown[0].height() <= window.screen().availableGeometry().height()


def test_tab_goes_from_value_field_to_value_field(qtbot, window):
    lab = window.current_lab
    editor = lab.stack_editor
    editor.select_rows([0])  # T(-3, -2): dx, dy
    block = editor.block_editor
    window.activateWindow()
    qtbot.waitUntil(window.isActiveWindow, timeout=2000)
    block.field("dx").setFocus()
    qtbot.waitUntil(lambda: block.field("dx").hasFocus())
    QTest.keyClick(QApplication.focusWidget(), Qt.Key.Key_Tab)
    assert QApplication.focusWidget() is block.field("dy"), QApplication.focusWidget()
    # The sliders come after the fields, still reachable.
    QTest.keyClick(QApplication.focusWidget(), Qt.Key.Key_Tab)
    assert QApplication.focusWidget() is block.slider("dx")
    QTest.keyClick(QApplication.focusWidget(), Qt.Key.Key_Tab)
    assert QApplication.focusWidget() is block.slider("dy")
    QTest.keyClick(QApplication.focusWidget(), Qt.Key.Key_Backtab)
    QTest.keyClick(QApplication.focusWidget(), Qt.Key.Key_Backtab)
    QTest.keyClick(QApplication.focusWidget(), Qt.Key.Key_Backtab)
    assert QApplication.focusWidget() is block.field("dx")
    # A block with three parameters: the same from the first field to the last.
    lab.workbench.set_stack_text("R(90deg, 3, 2)")
    editor.select_rows([0])
    block.field("a").setFocus()
    qtbot.waitUntil(lambda: block.field("a").hasFocus())
    for name in ("px", "py"):
        QTest.keyClick(QApplication.focusWidget(), Qt.Key.Key_Tab)
        assert QApplication.focusWidget() is block.field(name)


@pytest.mark.parametrize("width", [None, 520])
def test_no_shortcut_text_is_cut_off(qtbot, window, width):
    # "Drag sideways (Shift finer, Ctrl in 5° steps)" was cut off in the key column.
    from widgets.common.shortcuts_dialog import QtShortcutsDialog

    dialog = QtShortcutsDialog(window.shortcut_rows(), window)
    qtbot.addWidget(dialog)
    if width is not None:
        dialog.resize(width, dialog.height())  # a narrow screen: the keys wrap instead
    dialog.show()
    qtbot.waitExposed(dialog)
    qtbot.wait(20)
    assert any(
        "Drag sideways" in dialog.table.item(r, 1).text() for r in range(dialog.table.rowCount())
    )
    assert dialog.cut_texts() == []


def test_undo_in_a_value_field_is_the_documents_undo(qtbot, window):
    # QLineEdit's own Ctrl+Z put the old text back and the field applied it as a new edit,
    # so the next document Undo brought back the value just undone: T(1,1), dx 5 + Enter,
    # Ctrl+Z in the field, click the stack, Ctrl+Z gave T(5, 1).
    lab = window.current_lab
    wb = lab.workbench
    wb.set_stack_text("T(1, 1)")
    wb.undo_stack.clear()
    editor = lab.stack_editor
    editor.select_rows([0])
    block = editor.block_editor
    window.activateWindow()
    qtbot.waitUntil(window.isActiveWindow, timeout=2000)
    dx = block.field("dx")
    dx.setFocus()
    qtbot.waitUntil(dx.hasFocus)
    dx.selectAll()
    QTest.keyClicks(dx, "5")
    QTest.keyClick(dx, Qt.Key.Key_Return)
    assert wb.stack.to_text() == "T(5, 1)"
    QTest.keyClick(dx, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert wb.stack.to_text() == "T(1, 1)" and dx.text() == "1"  # the value in force
    editor.view.setFocus()
    qtbot.waitUntil(editor.view.hasFocus)
    QTest.keyClick(editor.view, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert wb.stack.to_text() == "T(1, 1)" and not wb.undo_stack.can_undo
    # Redo from the field is the document's too.
    dx.setFocus()
    qtbot.waitUntil(dx.hasFocus)
    shift_ctrl = Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier
    QTest.keyClick(dx, Qt.Key.Key_Z, shift_ctrl)
    assert wb.stack.to_text() == "T(5, 1)" and dx.text() == "5"
    # Typing not applied yet: Ctrl+Z takes back the typing only, and nothing is applied.
    block._typing.setInterval(60_000)
    QTest.keyClicks(dx, "7")
    assert dx.text() == "57" and wb.stack.to_text() == "T(5, 1)"
    QTest.keyClick(dx, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert dx.text() == "5" and wb.stack.to_text() == "T(5, 1)" and wb.undo_stack.can_redo is False
    QTest.keyClick(dx, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert wb.stack.to_text() == "T(1, 1)" and dx.text() == "1"
    editor.view.setFocus()  # leaving the field applies nothing: it shows the value in force
    assert wb.stack.to_text() == "T(1, 1)" and wb.undo_stack.can_redo
