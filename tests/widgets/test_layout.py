"""The window at the sizes students have: usable down to 1024×680, nothing squashed, cut or
overlapping, and the stack editor's controls staying where they are."""

from __future__ import annotations

import pytest
from PySide6.QtCore import QPoint, QRect
from PySide6.QtWidgets import (
    QAbstractButton,
    QAbstractScrollArea,
    QApplication,
    QComboBox,
    QLabel,
    QLineEdit,
    QSlider,
    QWidget,
)

import app
from state import i18n
from widgets.lessons.player import install_lesson_player

LEAVES = (QLabel, QLineEdit, QAbstractButton, QComboBox, QSlider)


def _visible_rect(widget: QWidget, window: QWidget) -> QRect:
    """The part of ``widget`` a student sees, in window coordinates (clipped by every
    ancestor, so a widget scrolled out of a scroll area's viewport is empty)."""
    rect = QRect(widget.mapTo(window, QPoint(0, 0)), widget.size())
    parent = widget.parentWidget()
    while parent is not None and parent is not window:
        rect = rect.intersected(QRect(parent.mapTo(window, QPoint(0, 0)), parent.size()))
        parent = parent.parentWidget()
    return rect


def _in_scroll_area(widget: QWidget, window: QWidget) -> bool:
    parent = widget.parentWidget()
    while parent is not None and parent is not window:
        if isinstance(parent, QAbstractScrollArea):
            return True
        parent = parent.parentWidget()
    return False


def leaves(window: QWidget) -> list[QWidget]:
    out = []
    for w in window.findChildren(QWidget):
        if not isinstance(w, LEAVES) or not w.isVisibleTo(window):
            continue
        if isinstance(w.parentWidget(), (QComboBox, QLineEdit)) or w.objectName().startswith("qt_"):
            continue  # parts of a compound widget (a combo's line edit, a clear button)
        if w.width() == 0 or w.height() == 0:
            continue
        out.append(w)
    return out


def layout_problems(window: QWidget) -> list[str]:
    """Squashed or cut controls and controls on top of one another."""
    problems = []
    shown = []
    for w in leaves(window):
        name = w.objectName() or f"{type(w).__name__}({getattr(w, 'text', lambda: '')()!r})"
        hint = w.minimumSizeHint()
        visible = _visible_rect(w, window)
        if visible.isEmpty():
            continue  # scrolled out of view: the student scrolls to it
        if not isinstance(w, QLabel) and w.height() < hint.height() - 1:
            problems.append(f"{name} squashed to {w.height()} px (needs {hint.height()})")
        if isinstance(w, (QAbstractButton, QComboBox)) and w.width() < hint.width() - 1:
            problems.append(f"{name} cut to {w.width()} px (needs {hint.width()})")
        if not _in_scroll_area(w, window) and visible.size() != w.size():
            problems.append(f"{name} cut off by its container ({visible.size()} of {w.size()})")
        shown.append((w, name, visible))
    # A box that got less room than its contents need cuts them off at its edge (a matrix
    # panel under the canvas, the fields of a parameter pane): every widget not inside a
    # scroll area lies wholly inside its container.
    for w in window.findChildren(QWidget):
        if not w.isVisibleTo(window) or w.width() == 0 or w.height() == 0:
            continue
        if _in_scroll_area(w, window) or isinstance(w.parentWidget(), QAbstractScrollArea):
            continue
        if w.objectName().startswith("qt_") or w.isWindow():
            continue
        if _visible_rect(w, window).size() != w.size():
            problems.append(f"{w.objectName() or type(w).__name__} is cut off by its container")
    for i, (a, na, ra) in enumerate(shown):
        for b, nb, rb in shown[i + 1 :]:
            if a.isAncestorOf(b) or b.isAncestorOf(a):
                continue
            overlap = ra.intersected(rb)
            if overlap.width() > 2 and overlap.height() > 2:
                problems.append(f"{na} overlaps {nb}")
    return problems


@pytest.fixture
def small_window(qtbot, tmp_path, monkeypatch):
    monkeypatch.setenv("TRANSFORMLAB_DATA_DIR", str(tmp_path / "data"))
    monkeypatch.setenv("TRANSFORMLAB_NO_PROMPTS", "1")

    def build(lang: str):
        window = app.build_main_window(["--lang", lang])
        qtbot.addWidget(window)
        install_lesson_player(window, restore=False, show=True, progress_dir=tmp_path / lang)
        window.resize(1024, 680)
        window.show()
        qtbot.waitExposed(window)
        return window

    yield build
    for widget in QApplication.topLevelWidgets():
        for lab in getattr(widget, "labs", {}).values():
            lab.undo_stack.set_clean()
    i18n.set_language("en")


@pytest.mark.parametrize("lang", ["en", "cs"])
@pytest.mark.parametrize(
    "stack, row",
    [
        ("T(3, 2) R(90deg) T(-3, -2)", 1),
        ("R(90deg, 3, 2)", 0),
        ("M(1, 2, 3, 4, 5, 6)", 0),
        ("R(30deg) S(1.5, 0.5)", 1),  # √3/2 entries make a wide product
    ],
)
def test_usable_at_1024_by_680(qtbot, small_window, lang, stack, row):
    window = small_window(lang)
    assert (window.width(), window.height()) == (1024, 680), "the window shrinks that far"
    from widgets.lessons.player import lesson_player

    lesson_player(window).open_step("composing-transformations", 5)
    lab = window.current_lab
    lab.workbench.set_stack_text(stack)
    lab.stack_editor.select_rows([row])
    qtbot.wait(50)
    # The first field of the selected block is in sight without scrolling.
    editor = lab.stack_editor.block_editor
    first = editor.field(editor.names()[0])
    assert _visible_rect(first, window).size() == first.size()
    problems = layout_problems(window)
    assert problems == [], "\n".join(problems)
    # An invalid value shows its reason: still nothing on top of anything.
    field = lab.stack_editor.block_editor.field(lab.stack_editor.block_editor.names()[0])
    field.setFocus()
    field.setText("1/0")
    field.textEdited.emit("1/0")
    qtbot.wait(500)
    assert lab.stack_editor.block_editor.error_text(lab.stack_editor.block_editor.names()[0])
    problems = layout_problems(window)
    assert problems == [], "\n".join(problems)


def test_the_stack_buttons_and_parameters_stay_in_place(qtbot):
    from state.workbench import Workbench
    from widgets.stack.qt_stack_editor import QtStackEditor

    wb = Workbench()
    wb.set_stack_text("T(1, 2) R(30deg) M(1, 2, 3, 4, 5, 6) R(90deg, 3, 2) S(0, 1)")
    editor = QtStackEditor(wb)
    qtbot.addWidget(editor)
    editor.resize(260, 640)
    editor.show()
    qtbot.waitExposed(editor)
    buttons = editor.findChild(QWidget, "stackButtons")
    params = editor.findChild(QWidget, "parametersBox")

    def where():
        qtbot.wait(20)
        return (buttons.geometry(), params.geometry(), editor.text_field.geometry())

    places = set()
    for row in range(5):  # 2, 3, 6, 1 and 2 parameters (the rightmost block is row 0)
        editor.select_rows([row])
        places.add(where())
    # A parameter shows an error; an action is refused with a message.
    editor.select_rows([1])
    field = editor.block_editor.field("a")
    field.setFocus()
    field.setText("1/0")
    field.textEdited.emit("1/0")
    qtbot.waitUntil(lambda: bool(editor.block_editor.error_text("a")), timeout=2000)
    places.add(where())
    editor.select_rows([0])  # S(0, 1) has no inverse
    editor.invert()
    assert editor.message_label.text()
    places.add(where())
    assert len(places) == 1, places
    # Every field of the six-parameter block is as tall as a field should be (it scrolls).
    editor.select_rows([2])
    qtbot.wait(20)
    for name in editor.block_editor.names():
        f = editor.block_editor.field(name)
        assert f.height() >= f.minimumSizeHint().height() - 1, name


@pytest.mark.parametrize("lang", ["en", "cs"])
@pytest.mark.parametrize("size", [(1024, 680), (1280, 800)])
@pytest.mark.parametrize("lesson, step", [("rotation-3d", 3), ("rotation-about-axis", 2)])
def test_the_3d_lab_fits_and_a_4x4_block_never_grows_the_window(
    qtbot, tmp_path, monkeypatch, lang, size, lesson, step
):
    from PySide6.QtGui import QGuiApplication

    if QGuiApplication.platformName() == "offscreen":
        pytest.skip("the 3D view needs OpenGL")
    monkeypatch.setenv("TRANSFORMLAB_DATA_DIR", str(tmp_path / "data"))
    window = app.build_main_window(["--lang", lang])
    qtbot.addWidget(window)
    install_lesson_player(window, restore=False, show=True, progress_dir=tmp_path / lang)
    window.resize(*size)
    window.show()
    qtbot.waitExposed(window)
    from widgets.lessons.player import lesson_player

    lesson_player(window).open_step(lesson, step)
    qtbot.wait(50)
    lab = window.current_lab
    assert lab.lab_id == "workbench3d"
    assert (window.width(), window.height()) == size, "the 3D lab fits the window"
    # rotation-3d step 3 asks for Ry(90°) as one Custom 4×4 block.
    lab.workbench.set_stack_text("M(0, 0, 1, 0, 0, 1, 0, 0, -1, 0, 0, 0)")
    lab.stack_editor.select_rows([0])
    qtbot.wait(100)
    assert (window.width(), window.height()) == size, "selecting the 4×4 block grew the window"
    editor = lab.stack_editor.block_editor
    assert len(editor.names()) == 12
    for name in editor.names():
        field = editor.field(name)
        # Readable: as tall as a field, wide enough for "-0.5", and in sight without scrolling.
        assert field.height() >= field.minimumSizeHint().height() - 1, name
        assert field.width() >= field.fontMetrics().horizontalAdvance("-0.50") + 8, name
        assert _visible_rect(field, window).size() == field.size(), name
    # The three rows of the matrix are rows on the screen.
    tops = [editor.field(n).mapTo(window, QPoint(0, 0)).y() for n in editor.names()]
    assert len(set(tops)) == 3 and tops == sorted(tops)
    problems = layout_problems(window)
    assert problems == [], "\n".join(problems)
    # The view's toolbar shows whole texts (or folds into its View menu) and the view has room.
    canvas = lab.canvas
    for combo in canvas.findChildren(QComboBox):
        if combo.isVisibleTo(window):
            assert combo.width() >= combo.sizeHint().width() - 1, combo.currentText()
    view = canvas.view
    assert view.width() >= 220 and view.height() >= 150, view.size()
    for widget in QApplication.topLevelWidgets():
        for each in getattr(widget, "labs", {}).values():
            each.undo_stack.set_clean()
