"""The stack editor and the palette: model contract, actions, parameter fields, stack text.

Runs offscreen: QT_QPA_PLATFORM=offscreen .venv/bin/python -m pytest tests/widgets -p no:xvfb
"""

from __future__ import annotations

import dataclasses
import math

import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QFontDatabase, QPalette, QWheelEvent
from PySide6.QtTest import QAbstractItemModelTester, QTest
from PySide6.QtWidgets import QApplication, QLineEdit, QListView, QSlider, QToolButton, QWidget

from state import i18n
from state.notation import KINDS, parse_block, parse_stack
from state.workbench import Workbench
from widgets.stack import icons
from widgets.stack.qt_palette import PALETTE_2D, PALETTE_3D
from widgets.stack.qt_stack_editor import HEADER_EN, QtPalette, QtStackEditor
from widgets.stack.qt_stack_model import StackItemModel

ROTATE_ABOUT_P = "T(3, 2) R(90deg) T(-3, -2)"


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
    widget.resize(360, 760)
    widget.show()
    qtbot.waitExposed(widget)
    return widget


@pytest.fixture
def focused_view(qtbot, editor):
    """The list with keyboard focus in an active window, so its shortcuts fire."""
    editor.activateWindow()
    editor.view.setFocus()
    qtbot.waitUntil(lambda: editor.view.hasFocus())
    return editor.view


@pytest.fixture
def czech():
    i18n.set_language("cs")
    yield
    i18n.set_language("en")


def texts(wb) -> list[str]:
    return [b.to_text() for b in wb.stack.blocks]


def key(widget, k, modifiers=Qt.KeyboardModifier.NoModifier):
    QTest.keyClick(widget, k, modifiers)


# ---- fonts and icons ---------------------------------------------------------------------


def test_a_font_with_the_math_glyphs_is_installed(qapp):
    # Without fonts Qt draws empty boxes and prints nothing (docs/headless.md).
    assert any(f.startswith("DejaVu Sans") for f in QFontDatabase.families())


@pytest.mark.parametrize("key_name", icons.ICON_KEYS)
def test_every_icon_draws_something(qapp, key_name):
    image = icons.block_icon(key_name).pixmap(32, 32).toImage()
    painted = sum(
        1 for x in range(0, 32, 2) for y in range(0, 32, 2) if image.pixelColor(x, y).alpha() > 0
    )
    assert painted > 10
    disabled = icons.block_icon(key_name, enabled=False).pixmap(32, 32).toImage()
    assert disabled != image


@pytest.mark.parametrize(
    "text, expected",
    [
        ("T(1, 2)", "T"),
        ("R(30deg)", "R"),
        ("R(90deg, 3, 2)", "Rp"),
        ("Ref(0)", "RefX"),
        ("Ref(180deg)", "RefX"),
        ("Ref(90deg)", "RefY"),
        ("Ref(30deg)", "Ref"),
        ("M(1, 0, 0, 0, 1, 0)", "M"),
    ],
)
def test_icon_key_tells_the_pictograms_apart(text, expected):
    assert icons.icon_key(parse_block(text)) == expected


DECORATION = Qt.ItemDataRole.DecorationRole


@pytest.fixture
def restore_palette(qapp):
    saved = QPalette(qapp.palette())
    yield
    qapp.setPalette(saved)


def _lightness(icon) -> int:
    # A pixel on the arrow of the translation pictogram, drawn in the palette's text colour.
    return icon.pixmap(32, 32).toImage().pixelColor(15, 17).lightness()


def test_icons_follow_a_theme_switch_while_running(qtbot, wb, restore_palette):
    from widgets.style import dark_palette

    palette = QtPalette(wb)
    editor = QtStackEditor(wb)
    qtbot.addWidget(palette)
    qtbot.addWidget(editor)
    translate = next(i for i, e in enumerate(PALETTE_2D) if e.icon == "T")
    light_palette_icon = _lightness(palette.item(translate).icon())
    row = 0  # T(-3, -2)
    light_stack_icon = _lightness(editor.model.data(editor.model.index(row), DECORATION))
    changed = []
    editor.model.dataChanged.connect(
        lambda tl, br, roles: changed.append((tl.row(), br.row(), roles))
    )
    QApplication.setPalette(dark_palette())
    QApplication.processEvents()
    assert _lightness(palette.item(translate).icon()) > light_palette_icon + 100
    assert _lightness(editor.model.data(editor.model.index(row), DECORATION)) > (
        light_stack_icon + 100
    )
    # The list was told to draw its icons again.
    assert any(tl == 0 and br == 2 and DECORATION in roles for tl, br, roles in changed)


# ---- the item model ----------------------------------------------------------------------


def _modeltest_failures(qtlog) -> list[str]:
    return [r.message for r in qtlog.records if "FAIL" in r.message]


def test_model_passes_qt_item_model_tester_through_every_kind_of_edit(qapp, wb, qtlog):
    model = StackItemModel(wb)
    # Kept in a variable: a tester Python has collected checks nothing. Its failures are
    # "qt.modeltest" warnings, which pytest-qt turns into a failed test.
    tester = QAbstractItemModelTester(model, QAbstractItemModelTester.FailureReportingMode.Warning)
    wb.add_block(parse_block("S(2, 1)"), 1)  # insert
    wb.remove_blocks([0])  # remove
    wb.move_block(0, 2)  # permutation
    wb.set_block_enabled(1, False)  # one row changes
    wb.invert_block(0)
    wb.set_stack_text("R(90deg, 3, 2)")  # mixed: reset
    wb.expand_block(0)
    wb.collapse_blocks(1)
    while wb.undo_stack.undo():
        pass
    wb.set_stack_text("")
    assert model.rowCount() == 0
    assert _modeltest_failures(qtlog) == []
    del tester


def test_model_also_passes_pytest_qt_python_tester(qtmodeltester, wb):
    model = StackItemModel(wb)
    qtmodeltester.check(model, force_py=True)
    wb.add_block(parse_block("Sh(1.5, 0)"))
    wb.move_block(3, 0)
    wb.remove_blocks([1, 2])
    wb.undo_stack.undo()


def test_model_rows_follow_application_order_with_labels_and_checkboxes(qapp, wb):
    model = StackItemModel(wb)
    assert model.rowCount() == 3
    for row, block in enumerate(wb.stack.blocks):
        index = model.index(row)
        assert model.data(index) == block.label
        assert model.data(index, StackItemModel.LabelRole) == f"B{'₁₂₃'[row]}   {block.label}"
        assert model.data(index, StackItemModel.BlockRole) == block
        assert model.data(index, Qt.ItemDataRole.CheckStateRole) == Qt.CheckState.Checked
        assert index.flags() & Qt.ItemFlag.ItemIsUserCheckable
    # Row 0 is the block applied first: the rightmost of the written text.
    assert model.data(model.index(0)) == "T(-3, -2)"


def test_inverted_and_disabled_blocks_are_shown_as_such(qapp, wb):
    model = StackItemModel(wb)
    wb.invert_block(0)
    wb.set_block_enabled(1, False)
    assert model.data(model.index(0)).endswith("⁻¹")
    disabled = model.index(1)
    assert model.data(disabled, Qt.ItemDataRole.CheckStateRole) == Qt.CheckState.Unchecked
    grey = qapp.palette().color(QPalette.ColorGroup.Disabled, QPalette.ColorRole.Text)
    assert model.data(disabled, Qt.ItemDataRole.ForegroundRole).color() == grey
    assert model.data(disabled, Qt.ItemDataRole.FontRole).italic()
    assert model.data(model.index(0), Qt.ItemDataRole.ForegroundRole) is None


def test_checkbox_edit_goes_through_the_workbench_and_is_undoable(qapp, wb):
    model = StackItemModel(wb)
    assert model.setData(model.index(2), Qt.CheckState.Unchecked, Qt.ItemDataRole.CheckStateRole)
    assert wb.stack.blocks[2].enabled is False
    assert wb.undo_stack.undo_label.startswith("Disable")
    wb.undo_stack.undo()
    assert wb.stack.blocks[2].enabled is True
    # An int, as a delegate may send it, works too.
    model.setData(model.index(0), 0, Qt.ItemDataRole.CheckStateRole)
    assert wb.stack.blocks[0].enabled is False


def test_clicking_the_checkbox_in_the_view_toggles_the_block(editor, wb):
    view = editor.view
    rect = view.visualRect(editor.model.index(1))
    # The check box sits at the left edge of the row.
    QTest.mouseClick(
        view.viewport(),
        Qt.MouseButton.LeftButton,
        Qt.KeyboardModifier.NoModifier,
        QPoint(rect.left() + 10, rect.center().y()),
    )
    assert wb.stack.blocks[1].enabled is False


# ---- the editor: structure, names, languages ---------------------------------------------


def test_controls_have_object_and_accessible_names(editor):
    assert editor.findChild(QListView, "stack") is editor.view
    assert editor.findChild(QLineEdit, "stackText") is editor.text_field
    assert editor.findChild(QWidget, "blockEditor") is editor.block_editor
    interactive = (
        editor.findChildren(QLineEdit)
        + editor.findChildren(QSlider)
        + editor.findChildren(QToolButton)
        + editor.findChildren(QListView)
    )
    assert len(interactive) >= 8
    for widget in interactive:
        if isinstance(widget.parent(), QLineEdit):
            continue  # Qt's own clear button inside a line edit
        assert widget.objectName(), widget
        assert widget.accessibleName(), widget.objectName()


def test_header_says_first_block_first_and_the_product_is_reversed(editor):
    text = editor.header.text().replace("\u00a0", " ")
    assert "Applied top to bottom — first block first" in text
    assert "M = Bₙ···B₁" in text


def test_czech_strings_are_registered_and_used(qtbot, czech):
    wb = Workbench()
    editor = QtStackEditor(wb)
    palette = QtPalette(wb)
    qtbot.addWidget(editor)
    qtbot.addWidget(palette)
    assert "Použije se shora dolů" in editor.header.text()
    assert editor.action("delete").text() == "Smazat"
    titles = [palette.item(i).text() for i in range(palette.count())]
    assert "Posunutí" in titles and "Otočení kolem bodu" in titles and "Zkosení" in titles
    assert editor.text_field.accessibleName() == "Celý zásobník v notaci"
    assert i18n.tr(HEADER_EN) != HEADER_EN


# ---- the palette -------------------------------------------------------------------------


def test_palette_lists_the_lecture_blocks_with_icons_and_formula_tooltips(qtbot, wb):
    palette = QtPalette(wb)
    qtbot.addWidget(palette)
    assert palette.objectName() == "palette"
    assert palette.accessibleName()
    texts_ = [palette.item(i).data(QtPalette.TextRole) for i in range(palette.count())]
    assert texts_ == [e.text for e in PALETTE_2D]
    assert {"Ref(0)", "Ref(90deg)", "Ref(30deg)", "M(1, 0, 0, 0, 1, 0)", "R(45deg, 1, 1)"} <= set(
        texts_
    )
    for i in range(palette.count()):
        item = palette.item(i)
        entry = item.data(QtPalette.EntryRole)
        assert not item.icon().isNull()
        first_line = KINDS[entry.kind].formula.splitlines()[0]
        assert first_line.replace("<", "&lt;") in item.toolTip() or first_line in item.toolTip()


def test_mirror_entries_are_the_three_mirrors(qapp):
    mirrors = {e.key: parse_block(e.text) for e in PALETTE_2D if e.kind == "Ref"}
    assert mirrors["mirror_x"].params == (0.0,)
    assert mirrors["mirror_y"].params[0] == pytest.approx(math.pi / 2)
    assert mirrors["mirror_line"].params[0] == pytest.approx(math.radians(30))


def test_enter_and_double_click_append_one_undoable_block(qtbot, wb):
    palette = QtPalette(wb)
    qtbot.addWidget(palette)
    palette.show()
    qtbot.waitExposed(palette)
    rows = {e.key: i for i, e in enumerate(PALETTE_2D)}
    palette.setCurrentRow(rows["shear"])
    with qtbot.waitSignal(palette.block_appended) as appended:
        key(palette, Qt.Key.Key_Return)
    assert appended.args == [3]
    assert texts(wb)[-1] == "Sh(0.5, 0)"
    item = palette.item(rows["mirror_y"])
    where = palette.visualItemRect(item).center()
    no = Qt.KeyboardModifier.NoModifier
    # Qt 6's mouseDClick sends no press of its own; the view needs one to know the item.
    QTest.mousePress(palette.viewport(), Qt.MouseButton.LeftButton, no, where)
    QTest.mouseDClick(palette.viewport(), Qt.MouseButton.LeftButton, no, where)
    assert len(wb.stack.blocks) == 5
    assert wb.stack.blocks[-1].kind == "Ref"
    wb.undo_stack.undo()
    wb.undo_stack.undo()
    assert wb.stack.to_text() == ROTATE_ABOUT_P


def test_a_whole_new_stack_selects_one_block(qtbot):
    wb = Workbench()
    editor = QtStackEditor(wb)
    qtbot.addWidget(editor)
    wb.set_stack_text(ROTATE_ABOUT_P)  # as `app.py --stack` does, after the window is built
    assert editor.selected_rows() == [0]
    assert editor.current_row() == 0 and editor.block_editor.block_index == 0
    # Another whole stack keeps the current row where it still exists.
    editor.select_rows([1])
    wb.set_stack_text("S(2, 1) Sh(1, 0) R(30deg) T(1, 1) Ref(0)")
    assert editor.selected_rows() == [1] and editor.block_editor.block_index == 1
    wb.set_stack_text("S(2, 1)")
    assert editor.selected_rows() == [0]


def test_appended_block_becomes_current_in_the_stack(qtbot, editor, wb):
    palette = QtPalette(wb)
    qtbot.addWidget(palette)
    palette.append_row(0)
    assert editor.current_row() == 3
    assert editor.block_editor.names() == ["dx", "dy"]


# ---- stack actions -----------------------------------------------------------------------


def test_delete_key_removes_the_selected_block_and_undo_restores_it(editor, focused_view, wb):
    editor.select_rows([1])
    key(focused_view, Qt.Key.Key_Delete)
    assert texts(wb) == ["T(-3, -2)", "T(3, 2)"]
    assert editor.current_row() == 1
    wb.undo_stack.undo()
    assert wb.stack.to_text() == ROTATE_ABOUT_P
    assert editor.current_row() == 1  # the restored block is selected again


def test_context_menu_offers_every_stack_action(editor, wb):
    editor.select_rows([0])
    menu = editor.context_menu()
    names = {a.objectName() for a in menu.actions() if a.objectName()}
    assert {
        "action_delete",
        "action_duplicate",
        "action_invert",
        "action_toggle",
        "action_up",
        "action_down",
        "action_expand",
        "action_collapse",
    } <= names
    editor.action("delete").trigger()
    assert len(wb.stack.blocks) == 2


def test_duplicate_invert_and_toggle_by_keyboard(editor, focused_view, wb):
    editor.select_rows([1])
    key(focused_view, Qt.Key.Key_D, Qt.KeyboardModifier.ControlModifier)
    assert texts(wb) == ["T(-3, -2)", "R(90deg)", "R(90deg)", "T(3, 2)"]
    assert editor.current_row() == 2  # the copy
    key(focused_view, Qt.Key.Key_I, Qt.KeyboardModifier.ControlModifier)
    assert wb.stack.blocks[2].inverted
    assert "⁻¹" in editor.model.data(editor.model.index(2))
    key(focused_view, Qt.Key.Key_Space)
    assert wb.stack.blocks[2].enabled is False
    assert editor.current_row() == 2
    for _ in range(3):
        wb.undo_stack.undo()
    assert wb.stack.to_text() == ROTATE_ABOUT_P


def test_alt_up_down_move_and_the_moved_block_stays_selected(editor, focused_view, wb):
    editor.select_rows([0])
    key(focused_view, Qt.Key.Key_Down, Qt.KeyboardModifier.AltModifier)
    assert texts(wb) == ["R(90deg)", "T(-3, -2)", "T(3, 2)"]
    assert editor.current_row() == 1
    assert editor.selected_rows() == [1]
    key(focused_view, Qt.Key.Key_Down, Qt.KeyboardModifier.AltModifier)
    assert texts(wb) == ["R(90deg)", "T(3, 2)", "T(-3, -2)"]
    assert editor.selected_rows() == [2]
    assert not editor.action("down").isEnabled()
    key(focused_view, Qt.Key.Key_Up, Qt.KeyboardModifier.AltModifier)
    assert editor.selected_rows() == [1]
    assert wb.undo_stack.undo_label.startswith("Move Translate up")
    wb.undo_stack.undo()
    # Undo moves the block back, and the selection follows the block.
    assert editor.selected_rows() == [2]
    assert editor.model.data(editor.model.index(2), StackItemModel.TextRole) == "T(-3, -2)"


def test_invert_of_a_singular_block_is_refused_with_a_message(editor, wb):
    wb.add_block(parse_block("S(0, 1)"))
    editor.select_rows([3])
    with_message = []
    editor.message.connect(with_message.append)
    editor.invert()
    assert not wb.stack.blocks[3].inverted
    # Nothing was typed, so no "column 1:" of a text the student never saw.
    assert with_message == ["S(0, 1) has no inverse: a zero scale factor flattens the plane"]
    assert editor.message_label.isVisibleTo(editor)
    editor.select_rows([2, 3])  # several blocks: the same message
    editor.invert()
    assert with_message[-1] == with_message[0]


def test_block_operation_messages_are_in_the_interface_language(qtbot, czech):
    wb = Workbench()
    wb.set_stack_text("S(0, 1)")
    editor = QtStackEditor(wb)
    palette = QtPalette(wb, entries=[dataclasses.replace(PALETTE_2D[0], text="S(0, 1)^-1")])
    qtbot.addWidget(editor)
    qtbot.addWidget(palette)
    messages = []
    editor.message.connect(messages.append)
    palette.message.connect(messages.append)
    editor.select_rows([0])
    editor.invert()
    palette.append_row(0)
    expected = "S(0, 1) nemá inverzi"
    assert len(messages) == 2
    assert all(m.startswith(expected) for m in messages), messages


def test_expand_and_collapse_rotation_about_point(editor, wb):
    wb.set_stack_text("S(2, 1) R(90deg, 3, 2)")
    editor.select_rows([0])
    assert editor.action("expand").isEnabled()
    assert not editor.action("collapse").isEnabled()
    editor.action("expand").trigger()
    assert texts(wb) == ["T(-3, -2)", "R(90deg)", "T(3, 2)", "S(2, 1)"]
    assert editor.selected_rows() == [0, 1, 2]
    assert wb.stack.equivalent(parse_stack("S(2, 1) T(3, 2) R(90deg) T(-3, -2)"))
    editor.select_rows([2])  # any block of the triple
    assert editor.action("collapse").isEnabled()
    editor.action("collapse").trigger()
    assert texts(wb) == ["R(90deg, 3, 2)", "S(2, 1)"]
    assert editor.selected_rows() == [0]
    wb.undo_stack.undo()
    assert len(wb.stack.blocks) == 4
    wb.undo_stack.undo()
    assert texts(wb) == ["R(90deg, 3, 2)", "S(2, 1)"]


def test_expand_and_collapse_by_keyboard(editor, focused_view, wb):
    wb.set_stack_text("R(90deg, 3, 2)")
    editor.select_rows([0])
    key(focused_view, Qt.Key.Key_Plus)
    assert len(wb.stack.blocks) == 3
    key(focused_view, Qt.Key.Key_Minus)
    assert texts(wb) == ["R(90deg, 3, 2)"]


def test_actions_on_several_selected_blocks_are_one_undo_step_each(editor, wb):
    editor.select_rows([0, 2])
    editor.toggle()
    assert [b.enabled for b in wb.stack.blocks] == [False, True, False]
    editor.toggle()
    assert all(b.enabled for b in wb.stack.blocks)
    editor.duplicate()
    assert len(wb.stack.blocks) == 5
    assert editor.selected_rows() == [3, 4]
    editor.delete()
    assert wb.stack.to_text() == ROTATE_ABOUT_P
    before = len(wb.undo_stack)
    editor.select_rows([0, 1])
    editor.move(1)
    assert texts(wb) == ["T(3, 2)", "T(-3, -2)", "R(90deg)"]
    assert editor.selected_rows() == [1, 2]
    assert len(wb.undo_stack) == before + 1
    wb.undo_stack.undo()
    assert wb.stack.to_text() == ROTATE_ABOUT_P


def test_del_and_space_still_edit_text_in_the_fields(qtbot, editor, wb):
    editor.activateWindow()
    field = editor.text_field
    field.setFocus()
    qtbot.waitUntil(field.hasFocus)
    field.setCursorPosition(0)
    key(field, Qt.Key.Key_Delete)
    assert field.text() == ROTATE_ABOUT_P[1:]
    assert len(wb.stack.blocks) == 3


# ---- parameter editors -------------------------------------------------------------------


def test_parameters_are_named_as_in_the_lecture(editor, wb):
    wb.set_stack_text("M(1, 0, 0, 0, 1, 0) Ref(30deg) Sh(1.5, 0) S(2, 1) R(90deg, 3, 2) T(1, 2)")
    expected = [
        (["dx", "dy"], ["dx", "dy"]),
        (["a", "px", "py"], ["α", "px", "py"]),
        (["sx", "sy"], ["sx", "sy"]),
        (["shx", "shy"], ["shx", "shy"]),
        (["a"], ["α"]),
        (list("abcdef"), list("abcdef")),
    ]
    for row, (names, shown) in enumerate(expected):
        editor.select_rows([row])
        pane = editor.block_editor
        assert pane.names() == names
        labels = [pane.findChild(QWidget, f"paramLabel_{n}").text() for n in names]
        assert labels == shown
        for n in names:
            assert pane.field(n).objectName() == f"param_{n}"
            assert pane.field(n).accessibleName()


def test_sliders_where_a_range_makes_sense(editor, wb):
    wb.set_stack_text("M(1, 0, 0, 0, 1, 0) Sh(1.5, 0) S(2, 1) R(90deg, 3, 2)")
    ranges = {}
    for row in range(4):
        editor.select_rows([row])
        for n in editor.block_editor.names():
            s = editor.block_editor.slider(n)
            ranges[(row, n)] = (s.minimum(), s.maximum()) if s else None
    assert ranges[(0, "a")] == (-360, 360)  # degrees
    assert ranges[(0, "px")] == (-1000, 1000)  # -10..10 in hundredths
    assert ranges[(1, "sx")] == (-300, 300)
    assert ranges[(2, "shx")] == (-300, 300)
    assert ranges[(3, "c")] == (-1000, 1000)
    assert ranges[(3, "a")] == (-300, 300)


def test_field_accepts_expressions_on_enter_as_one_undo_step(editor, wb):
    editor.select_rows([1])
    field = editor.block_editor.field("a")
    assert field.text() == "90deg"
    before = len(wb.undo_stack)
    field.setText("pi/4")
    field.returnPressed.emit()
    assert wb.stack.blocks[1].params[0] == pytest.approx(math.pi / 4)
    assert len(wb.undo_stack) == before + 1
    assert field.text() == "pi/4"
    assert "45°" in editor.block_editor.findChild(QWidget, "paramValue_a").text()
    editor.select_rows([2])
    editor.block_editor.field("dx").setText("sqrt(2)/2")
    editor.block_editor.field("dx").returnPressed.emit()
    assert wb.stack.blocks[2].params[0] == pytest.approx(math.sqrt(2) / 2)
    editor.select_rows([1])
    editor.block_editor.field("a").setText("30deg")
    editor.block_editor.field("a").returnPressed.emit()
    assert wb.stack.blocks[1].params[0] == pytest.approx(math.radians(30))


def test_live_typing_is_one_undo_step_per_visit_of_the_field(qtbot, editor, wb):
    editor.activateWindow()
    editor.select_rows([2])
    field = editor.block_editor.field("dx")
    field.setFocus()
    qtbot.waitUntil(field.hasFocus)
    field.selectAll()
    before = len(wb.undo_stack)
    QTest.keyClicks(field, "12.5")
    # Not key by key ("1", "12", "12." are no values anyone meant) ...
    assert wb.stack.blocks[2].params[0] == 3.0
    # ... but when typing pauses, before Enter or focus-out.
    qtbot.waitUntil(lambda: wb.stack.blocks[2].params[0] == 12.5, timeout=2000)
    editor.view.setFocus()
    qtbot.waitUntil(lambda: not field.hasFocus())
    assert len(wb.undo_stack) == before + 1
    wb.undo_stack.undo()
    assert wb.stack.blocks[2].params[0] == 3.0
    assert editor.block_editor.field("dx").text() == "3"


def test_arrow_keys_page_keys_and_shift_step_the_value(qtbot, editor, wb):
    editor.activateWindow()
    editor.select_rows([1])
    angle = editor.block_editor.field("a")
    angle.setFocus()
    qtbot.waitUntil(angle.hasFocus)
    key(angle, Qt.Key.Key_Up)
    assert math.degrees(wb.stack.blocks[1].params[0]) == pytest.approx(95)
    key(angle, Qt.Key.Key_Down, Qt.KeyboardModifier.ShiftModifier)
    assert math.degrees(wb.stack.blocks[1].params[0]) == pytest.approx(94.5)
    key(angle, Qt.Key.Key_PageDown)
    assert math.degrees(wb.stack.blocks[1].params[0]) == pytest.approx(44.5)
    editor.select_rows([2])
    dx = editor.block_editor.field("dx")
    dx.setFocus()
    qtbot.waitUntil(dx.hasFocus)
    key(dx, Qt.Key.Key_Up)
    key(dx, Qt.Key.Key_Up)
    key(dx, Qt.Key.Key_Up)
    assert wb.stack.blocks[2].params[0] == pytest.approx(3.3)
    assert dx.text() == "3.3"  # no 3.3000000000000003
    key(dx, Qt.Key.Key_Up, Qt.KeyboardModifier.ShiftModifier)
    assert wb.stack.blocks[2].params[0] == pytest.approx(3.31)


def _wheel(widget, notches: int, modifiers=Qt.KeyboardModifier.NoModifier) -> None:
    pos = QPointF(widget.rect().center())
    event = QWheelEvent(
        pos,
        QPointF(widget.mapToGlobal(pos.toPoint())),
        QPoint(0, 0),
        QPoint(0, 120 * notches),
        Qt.MouseButton.NoButton,
        modifiers,
        Qt.ScrollPhase.NoScrollPhase,
        False,
    )
    QApplication.sendEvent(widget, event)


def test_mouse_wheel_steps_the_value(editor, wb):
    editor.select_rows([1])
    _wheel(editor.block_editor.field("a"), 2)
    assert math.degrees(wb.stack.blocks[1].params[0]) == pytest.approx(100)
    _wheel(editor.block_editor.field("a"), -1, Qt.KeyboardModifier.ShiftModifier)
    assert math.degrees(wb.stack.blocks[1].params[0]) == pytest.approx(99.5)
    editor.select_rows([0])
    _wheel(editor.block_editor.field("dy"), -3)
    assert wb.stack.blocks[0].params[1] == pytest.approx(-2.3)


BAD_INPUTS = ["", "abc", "1/0", "nan", "1e999", "(1+2", "2*(3"]
FIELD_CASES = [
    ("R(90deg, 3, 2)", "a"),  # an angle
    ("R(90deg, 3, 2)", "px"),  # a point
    ("T(3, 2)", "dx"),  # a translation
    ("S(2, 1)", "sy"),  # a scale
    ("Sh(1.5, 0)", "shx"),  # a shear
    ("M(1, 0, 0, 0, 1, 0)", "e"),  # a matrix entry
    ("Ref(30deg)", "a"),  # a mirror angle
]


@pytest.mark.parametrize("block_text, name", FIELD_CASES)
def test_bad_input_is_marked_with_a_reason_and_the_value_stays(editor, wb, block_text, name):
    wb.set_stack_text(block_text)
    editor.select_rows([0])
    pane = editor.block_editor
    field = pane.field(name)
    good = wb.stack.blocks[0]
    good_text = field.text()
    error_label = pane.findChild(QWidget, f"paramError_{name}")
    for bad in BAD_INPUTS:
        field.setText(bad)
        field.returnPressed.emit()
        assert wb.stack.blocks[0] == good, bad
        reason = pane.error_text(name)
        assert reason.startswith("column "), (bad, reason)
        assert field.toolTip() == reason
        assert "border" in field.styleSheet()
        assert error_label.isVisibleTo(editor) and reason in error_label.text()
        assert good_text in error_label.text()  # what is still in force
    # Escape brings the value in force back and clears the mark.
    key(field, Qt.Key.Key_Escape)
    assert field.text() == good_text
    assert pane.error_text(name) == "" and field.styleSheet() == ""
    assert not error_label.isVisibleTo(editor)


def _type(field, text: str) -> None:
    field.setText(text)
    field.textEdited.emit(text)


def test_typing_is_applied_after_a_pause_and_only_when_valid(qtbot, editor, wb):
    editor.select_rows([2])
    pane = editor.block_editor
    field = pane.field("dx")
    _type(field, "4")
    _type(field, "4/")
    assert wb.stack.blocks[2].params[0] == 3.0  # "4" was only on the way to "4/..."
    qtbot.waitUntil(lambda: pane.error_text("dx") != "", timeout=2000)
    # Invalid input is marked with the reason and the block keeps its value.
    assert pane.error_text("dx").startswith("column 3")
    assert wb.stack.blocks[2].params[0] == 3.0
    _type(field, "4/2")
    qtbot.waitUntil(lambda: wb.stack.blocks[2].params[0] == 2.0, timeout=2000)
    assert pane.error_text("dx") == ""
    assert field.text() == "4/2"  # what was typed stays while the field is being edited


def _focus(qtbot, editor, field) -> None:
    editor.activateWindow()
    field.setFocus()
    qtbot.waitUntil(field.hasFocus)


def _leave(qtbot, editor, field) -> None:
    editor.view.setFocus()
    qtbot.waitUntil(lambda: not field.hasFocus())


TYPOS = ["1e999", "1/0", "10**10**10", "9" * 400, "9" * 308, "1e99"]


@pytest.mark.parametrize(
    "typo", TYPOS, ids=["1e999", "1/0", "power", "400 nines", "308 nines", "1e99"]
)
def test_no_prefix_of_a_typo_stays_in_force(qtbot, editor, wb, typo):
    editor.select_rows([2])
    pane = editor.block_editor
    field = pane.field("dx")
    _focus(qtbot, editor, field)
    field.selectAll()
    before = wb.stack
    QTest.keyClicks(field, typo)
    qtbot.waitUntil(lambda: pane.error_text("dx") != "", timeout=2000)
    assert wb.stack == before  # not 1e99, not 1, not 1e10, not a 308-digit number
    assert "border" in field.styleSheet()
    # Leaving the field: the value in force comes back, unmarked (the reason was shown).
    _leave(qtbot, editor, field)
    assert wb.stack == before
    assert field.text() == "3"
    assert pane.error_text("dx") == "" and field.styleSheet() == ""


def test_escape_restores_the_value_from_before_the_edit_in_one_undo_step(qtbot, editor, wb):
    editor.select_rows([2])
    pane = editor.block_editor
    field = pane.field("dx")
    before = len(wb.undo_stack)
    _focus(qtbot, editor, field)
    field.selectAll()
    QTest.keyClicks(field, "5")
    qtbot.waitUntil(lambda: wb.stack.blocks[2].params[0] == 5.0, timeout=2000)
    QTest.keyClicks(field, "0")
    qtbot.waitUntil(lambda: wb.stack.blocks[2].params[0] == 50.0, timeout=2000)
    QTest.keyClicks(field, "/")  # invalid, and pending
    key(field, Qt.Key.Key_Escape)
    assert wb.stack.to_text() == ROTATE_ABOUT_P  # the value from before the visit
    assert field.text() == "3"
    assert pane.error_text("dx") == ""
    qtbot.wait(500)  # the pending "50/" is not applied after Esc
    assert wb.stack.to_text() == ROTATE_ABOUT_P
    _leave(qtbot, editor, field)
    assert len(wb.undo_stack) <= before + 1  # the visit is one step at most
    wb.undo_stack.undo()
    assert wb.stack.to_text() == ROTATE_ABOUT_P


def test_escape_after_enter_returns_to_the_value_entered(qtbot, editor, wb):
    editor.select_rows([2])
    field = editor.block_editor.field("dx")
    _focus(qtbot, editor, field)
    field.selectAll()
    QTest.keyClicks(field, "7")
    key(field, Qt.Key.Key_Return)
    assert wb.stack.blocks[2].params[0] == 7.0
    QTest.keyClicks(field, "5")
    qtbot.waitUntil(lambda: wb.stack.blocks[2].params[0] == 75.0, timeout=2000)
    key(field, Qt.Key.Key_Escape)
    assert wb.stack.blocks[2].params[0] == 7.0
    assert field.text() == "7"


@pytest.mark.parametrize(
    "block_text, name, limit_ok",
    [
        ("T(3, 2)", "dx", "1e12"),
        ("S(2, 1)", "sy", "-1e12"),
        ("Sh(1.5, 0)", "shy", "1e12"),
        ("M(1, 0, 0, 0, 1, 0)", "c", "1e12"),
        ("R(90deg, 3, 2)", "px", "1e12"),
    ],
)
def test_absurd_magnitudes_are_refused_with_a_reason(editor, wb, block_text, name, limit_ok):
    wb.set_stack_text(block_text)
    editor.select_rows([0])
    pane = editor.block_editor
    field = pane.field(name)
    good = wb.stack.blocks[0]
    for bad in ("1.5e12", "-1e13", "9" * 308):
        field.setText(bad)
        field.returnPressed.emit()
        assert wb.stack.blocks[0] == good, bad
        # The document refuses it (as it refuses the stack text and --stack), naming the value.
        assert pane.error_text(name) == (
            f"{name} of {good.kind} is too large to draw; use a value up to 1e12"
        )
    field.setText(limit_ok)
    field.returnPressed.emit()
    assert abs(wb.stack.blocks[0].params[pane.names().index(name)]) == 1e12
    assert pane.error_text(name) == ""


def test_an_angle_has_no_magnitude_limit_and_the_reason_is_translated(qtbot, czech):
    wb = Workbench()
    wb.set_stack_text("T(3, 2) R(90deg)")
    editor = QtStackEditor(wb)
    qtbot.addWidget(editor)
    editor.select_rows([0])
    editor.block_editor.field("a").setText("1e13")
    editor.block_editor.field("a").returnPressed.emit()
    assert editor.block_editor.error_text("a") == ""
    editor.select_rows([1])
    editor.block_editor.field("dx").setText("1e13")
    editor.block_editor.field("dx").returnPressed.emit()
    assert editor.block_editor.error_text("dx") == (
        "dx bloku T je příliš velké na kreslení; zadejte hodnotu nejvýše 1e12"
    )
    assert wb.stack.blocks[1].params[0] == 3.0


def test_long_numbers_never_widen_the_editor(qtbot, editor, wb):
    width = editor.minimumSizeHint().width()
    # Values beyond 1e12 are refused, but an expression in force can still be very long.
    huge = "0." + "0" * 300 + "1"
    wb.set_stack_text(f"S(0, 1) T({huge}, 1)")
    editor.select_rows([0])  # T: its value in force is 303 characters long
    pane = editor.block_editor
    field = pane.field("dx")
    field.setText("9" * 400)
    field.returnPressed.emit()
    error_label = pane.findChild(QWidget, "paramError_dx")
    assert error_label.isVisibleTo(editor)
    assert len(error_label.text()) < 150  # both long numbers elided ...
    assert "9" * 400 in error_label.toolTip() and huge in error_label.toolTip()  # ... not here
    assert "…" in error_label.text()
    # The stack text's error label and the message line alike.
    editor.text_field.setText(f"T({'9' * 400}, 1)")
    editor.text_field.returnPressed.emit()
    assert editor.text_error.isVisibleTo(editor)
    assert len(editor.text_error.text()) < 150
    assert "9" * 400 in editor.text_error_message()
    wb.set_stack_text(f"S(0, {huge})")
    editor.select_rows([0])
    editor.invert()
    assert editor.message_label.isVisibleTo(editor)
    assert len(editor.message_label.text()) < 150 and huge in editor.message_label.toolTip()
    qtbot.wait(10)  # let the layouts settle
    assert editor.minimumSizeHint().width() <= width
    assert editor.window().minimumSizeHint().width() <= width


def test_a_zero_scale_of_an_inverted_block_is_refused_at_the_field(editor, wb):
    wb.set_stack_text("S(2, 1)^-1")
    editor.select_rows([0])
    field = editor.block_editor.field("sx")
    field.setText("0")
    field.returnPressed.emit()
    assert wb.stack.blocks[0].params == (2.0, 1.0)
    assert "inverse" in editor.block_editor.error_text("sx")


def test_a_slider_drag_is_one_undo_step(editor, wb):
    editor.select_rows([1])
    slider = editor.block_editor.slider("a")
    assert slider.value() == 90
    before = len(wb.undo_stack)
    slider.setSliderDown(True)
    for value in (100, 120, 135):
        slider.setValue(value)
    slider.setSliderDown(False)
    assert math.degrees(wb.stack.blocks[1].params[0]) == pytest.approx(135)
    assert editor.block_editor.field("a").text() == "135deg"
    assert len(wb.undo_stack) == before + 1
    # The next drag is a step of its own.
    slider.setSliderDown(True)
    slider.setValue(-45)
    slider.setSliderDown(False)
    assert len(wb.undo_stack) == before + 2
    wb.undo_stack.undo()
    assert math.degrees(wb.stack.blocks[1].params[0]) == pytest.approx(135)
    wb.undo_stack.undo()
    assert math.degrees(wb.stack.blocks[1].params[0]) == pytest.approx(90)
    assert slider.value() == 90


def test_a_real_mouse_drag_of_a_slider_is_one_undo_step(qtbot, editor, wb):
    editor.select_rows([2])
    slider = editor.block_editor.slider("dx")
    before = len(wb.undo_stack)
    start = _slider_handle_center(slider)
    QTest.mousePress(slider, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, start)
    for dx in (10, 25, 40):
        QTest.mouseMove(slider, start + QPoint(dx, 0))
    QTest.mouseRelease(
        slider, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, start + QPoint(40, 0)
    )
    assert wb.stack.blocks[2].params[0] > 3.0
    assert len(wb.undo_stack) == before + 1
    wb.undo_stack.undo()
    assert wb.stack.blocks[2].params[0] == 3.0


def _slider_handle_center(slider) -> QPoint:
    from PySide6.QtWidgets import QStyle, QStyleOptionSlider

    option = QStyleOptionSlider()
    slider.initStyleOption(option)
    rect = slider.style().subControlRect(
        QStyle.ComplexControl.CC_Slider, option, QStyle.SubControl.SC_SliderHandle, slider
    )
    return rect.center()


def test_parameter_pane_follows_undo_and_other_views(editor, wb):
    editor.select_rows([1])
    wb.set_block_param(1, 0, "45")
    assert editor.block_editor.field("a").text() == "45deg"
    assert editor.block_editor.slider("a").value() == 45
    wb.undo_stack.undo()
    assert editor.block_editor.field("a").text() == "90deg"


# ---- the stack as text -------------------------------------------------------------------


def test_stack_text_shows_the_stack_in_written_order(editor, wb):
    assert editor.text_field.text() == ROTATE_ABOUT_P
    wb.add_block(parse_block("S(2, 1)"))
    assert editor.text_field.text() == "S(2, 1) " + ROTATE_ABOUT_P
    wb.undo_stack.undo()
    assert editor.text_field.text() == ROTATE_ABOUT_P


def test_editing_the_text_updates_the_stack_round_trip(editor, wb):
    editor.text_field.setText("R(pi/2,3,2)")
    editor.text_field.returnPressed.emit()
    assert len(wb.stack.blocks) == 1
    assert wb.stack.equivalent(parse_stack("R(90deg, 3, 2)"))
    assert editor.text_field.text() == wb.stack.to_text()
    assert parse_stack(editor.text_field.text()).equivalent(wb.stack)
    assert editor.block_editor.names() == ["a", "px", "py"]
    wb.undo_stack.undo()
    assert editor.text_field.text() == ROTATE_ABOUT_P


def test_a_parse_error_is_shown_with_its_column_and_the_stack_stays(editor, wb):
    editor.text_field.setText("T(3, 2) R(90deg T(-3, -2)")
    editor.text_field.returnPressed.emit()
    assert wb.stack.to_text() == ROTATE_ABOUT_P
    message = editor.text_error_message()
    assert message.startswith("column ")
    column = int(message.split()[1].rstrip(":"))
    assert editor.text_field.cursorPosition() == column - 1
    assert editor.text_error.isVisibleTo(editor)
    assert "border" in editor.text_field.styleSheet()
    # Fixing the text clears the mark.
    editor.text_field.setText("T(3, 2) R(90deg) T(-3, -2)")
    editor.text_field.returnPressed.emit()
    assert editor.text_error_message() == ""
    assert editor.text_field.styleSheet() == ""


@pytest.mark.parametrize("bad", BAD_INPUTS)
def test_bad_numbers_in_the_stack_text_are_refused_with_a_column(editor, wb, bad):
    text = f"T(3, 2) R({bad}) T(-3, -2)"
    editor.text_field.setText(text)
    editor.text_field.returnPressed.emit()
    assert wb.stack.to_text() == ROTATE_ABOUT_P
    message = editor.text_error_message()
    assert message.startswith("column ")
    column = int(message.split()[1].rstrip(":"))
    # The column points into the text the student typed, at or after the bad argument.
    assert text.index("R(") < column <= len(text) + 1


def test_text_is_applied_after_a_pause_without_echoing_into_the_field(qtbot, editor, wb):
    field = editor.text_field
    field.setText("S(2,1)")
    field.textEdited.emit("S(2,1)")
    qtbot.waitUntil(lambda: len(wb.stack.blocks) == 1, timeout=3000)
    # While typing the field keeps what was typed; Enter writes the canonical form.
    assert field.text() == "S(2,1)"
    field.returnPressed.emit()
    assert field.text() == "S(2, 1)"


def test_placeholder_is_no_lesson_solution(qtbot):
    from pathlib import Path

    from state.lessons import check_step, load_lesson
    from widgets.stack.qt_stack_editor import TEXT_EXAMPLE

    editor = QtStackEditor(Workbench())
    qtbot.addWidget(editor)
    assert editor.text_field.text() == ""
    assert editor.text_field.placeholderText() == f"e.g. {TEXT_EXAMPLE}"
    lessons = sorted((Path(__file__).parents[2] / "lessons").glob("*.toml"))
    exercises = [
        s
        for p in lessons
        for s in load_lesson(p).steps
        if s.exercise and s.lab.startswith("workbench") and not s.exercise.typed
    ]
    assert len(exercises) > 10
    for step in exercises:
        assert not check_step(step, TEXT_EXAMPLE).solved, step.index
        assert step.exercise.solution.replace(" ", "") not in TEXT_EXAMPLE.replace(" ", "")


def test_escape_in_the_stack_text_restores_the_text_in_force(qtbot, editor, wb):
    _focus(qtbot, editor, editor.text_field)
    field = editor.text_field
    field.setText("T(3, 2) R(90deg T(-3, -2)")
    field.returnPressed.emit()
    assert editor.text_error.isVisibleTo(editor)
    key(field, Qt.Key.Key_Escape)
    assert field.text() == ROTATE_ABOUT_P
    assert editor.text_error_message() == "" and field.styleSheet() == ""
    assert not editor.text_error.isVisibleTo(editor)
    # Typed but not yet applied text goes too, and is not applied later.
    field.setText("S(2, 1)")
    field.textEdited.emit("S(2, 1)")
    key(field, Qt.Key.Key_Escape)
    assert field.text() == ROTATE_ABOUT_P
    qtbot.wait(900)
    assert wb.stack.to_text() == ROTATE_ABOUT_P


def test_stack_text_typed_in_one_visit_is_one_undo_step(qtbot, editor, wb):
    editor.activateWindow()
    field = editor.text_field
    field.setFocus()
    qtbot.waitUntil(field.hasFocus)
    before = len(wb.undo_stack)
    field.setText("S(2, 1)")
    editor.commit_text(final=False)
    field.setText("S(3, 1)")
    editor.commit_text(final=False)
    field.returnPressed.emit()
    assert texts(wb) == ["S(3, 1)"]
    assert len(wb.undo_stack) == before + 1


# ---- 3D ----------------------------------------------------------------------------------


def test_3d_workbench_and_stack_do_not_crash(qtbot):
    wb = Workbench(dim=3)
    wb.set_stack(parse_stack("T(1,2,3) Rx(30deg)"))
    editor = QtStackEditor(wb)
    palette = QtPalette(wb)
    qtbot.addWidget(editor)
    qtbot.addWidget(palette)
    editor.show()
    assert editor.model.rowCount() == 2
    assert editor.text_field.text() == wb.stack.to_text()
    editor.select_rows([0])
    assert editor.block_editor.names() == ["a"]
    editor.select_rows([1])
    assert editor.block_editor.names() == ["dx", "dy", "dz"]
    field = editor.block_editor.field("dz")
    field.setText("abc")
    field.returnPressed.emit()
    assert editor.block_editor.error_text("dz").startswith("column")
    assert palette.count() == len(PALETTE_3D)
    for row in range(palette.count()):
        assert palette.append_row(row), palette.item(row).data(QtPalette.TextRole)
    for row in range(editor.model.rowCount()):
        editor.select_rows([row])
        assert editor.model.data(editor.model.index(row))
    assert not editor.action("expand").isEnabled()
    grab = editor.grab()
    assert not grab.isNull()
