"""The lesson player as a student meets it, and ``app.py lesson``.

Every shipped lesson is loaded and stepped through (pyqtgraph's test_examples idea): each step
must open its lab with the step's state, and each exercise must be unsolved at the start and
solved by its solution, through the same live check the student sees.
"""

import argparse
import html
import shutil
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QApplication, QPushButton

import app
from cli import lesson as lesson_cli
from state import i18n
from state.lessons import PANELS, SHIPPED_LESSONS_DIR, Lesson, load_lessons
from state.progress import Progress
from widgets.lessons.player import DONE_MARK, SHOWN_MARK, install_lesson_player, lesson_player

SHIPPED = [e for e in load_lessons() if isinstance(e, Lesson)]
WORKBENCH_EXERCISES = [
    (lesson, step)
    for lesson in SHIPPED
    for step in lesson.exercises
    if step.lab.startswith("workbench")
]
EXERCISES = [(lesson, step) for lesson, step in WORKBENCH_EXERCISES if not step.exercise.typed]
BUILT = EXERCISES
TYPED = [(lesson, step) for lesson, step in WORKBENCH_EXERCISES if step.exercise.typed]
# Every lab's exercises and every typed answer, stepped through in the player by
# test_every_exercise_of_every_lab_is_solvable_in_the_player.
ALL_EXERCISES = [(lesson, step) for lesson in SHIPPED for step in lesson.exercises]
COMPOSING = "composing-transformations"


def _build(qtbot, progress_dir, *argv, lessons_dir=None, restore=False):
    window = app.build_main_window(list(argv))
    qtbot.addWidget(window)
    player = install_lesson_player(
        window, restore=restore, show=True, progress_dir=progress_dir, lessons_dir=lessons_dir
    )
    return window, player


@pytest.fixture
def player(qtbot, tmp_path):
    window, player = _build(qtbot, tmp_path / "progress")
    yield player
    for lab in window.labs.values():
        lab.undo_stack.set_clean()


def _rotation_about_p(lesson):
    return next(s for s in lesson.exercises if s.exercise.solution.startswith("T(3, 2) R(90"))


def _composing():
    return next(lesson for lesson in SHIPPED if lesson.id == COMPOSING)


def _assert_lab_has_step_state(player, step, *, undoable=False):
    window = player.window_
    lab = window.current_lab
    assert lab is window.labs[step.lab]
    if step.lab not in ("gimbal",) and not step.lab.startswith("workbench"):
        # Any other lab: its document holds the step's work, nothing to undo, its panels.
        assert lab.lesson_kind.work_of(lab.document) == lab.lesson_kind.initial_work(step.state)
        assert lab.undo_stack.can_undo == undoable
        assert set(lab.visible_panels()) == set(step.state.panels)
        return
    if step.lab == "gimbal":
        doc = lab.document
        assert doc.sequence == step.state.sequence
        assert np.allclose(doc.angles, step.state.angles)
        assert doc.settings.lock_tolerance == step.state.lock_tolerance
        assert doc.undo_stack.can_undo == undoable
        assert set(lab.visible_panels()) == set(step.state.panels)
        return
    wb = lab.workbench
    s = step.state
    assert wb.stack.equivalent(s.stack) and len(wb.stack.blocks) == len(s.stack.blocks)
    assert np.allclose(wb.shape.array(), s.vertex_array())
    assert wb.shape.name == s.shape
    assert wb.settings.convention == s.convention
    assert wb.settings.reading == s.reading
    assert wb.settings.show_intermediates == s.show_intermediates
    assert wb.settings.angle_unit == s.angle_unit
    assert [(p.x, p.y) for p in wb.points if not p.is_vector] == [p.at[:2] for p in s.points]
    assert [(p.x, p.y) for p in wb.points if p.is_vector] == [v.dir[:2] for v in s.vectors]
    assert wb.step is None
    # Opening a step is not an edit the student can undo; Reset step is.
    assert wb.undo_stack.can_undo == undoable
    assert lab.visible_panels() == tuple(p for p in PANELS if p in s.panels)


def test_the_shipped_lessons_are_enough_and_all_load():
    failures = [e for e in load_lessons() if not isinstance(e, Lesson)]
    assert not failures, [f.message for f in failures]
    assert len(SHIPPED) >= 5 and len(EXERCISES) >= 12


@pytest.mark.parametrize(
    "lesson, step", TYPED, ids=[f"{lesson.id}-{s.index}" for lesson, s in TYPED]
)
def test_each_typed_exercise_is_checked_when_the_student_types_it(player, qtbot, lesson, step):
    from state.lessons.answers import answer_text

    player.open_step(lesson.id, step.index)
    assert not player.is_solved and player.answer_row.isVisibleTo(player)
    player.answer_edit.setText("(9, 9, 9)")
    player.check_answer()
    assert not player.is_solved
    player.answer_edit.setText(answer_text(step.exercise.answer, "en"))
    player.check_answer()
    assert player.is_solved


def test_the_outline_lists_every_lesson_in_order_with_its_steps(player):
    tree = player.browser
    assert tree.objectName() == "lessonBrowser"
    assert lesson_player(player.window_) is player
    assert player.window_.lesson_dock.isVisibleTo(player.window_)
    orders = [lesson.order for lesson in SHIPPED]
    assert orders == sorted(orders)
    assert tree.topLevelItemCount() == len(SHIPPED)
    for i, lesson in enumerate(SHIPPED):
        item = tree.topLevelItem(i)
        assert item.text(0) == lesson.title("en")
        assert item.childCount() == len(lesson.steps)
        assert item.child(0).text(0).startswith("1. ")
        assert item.text(1) == f"0/{len(lesson.steps)}"


def test_every_step_of_every_lesson_opens_its_lab_with_the_steps_state(player):
    for lesson in SHIPPED:
        for step in lesson.steps:
            assert player.open_step(lesson.id, step.index)
            _assert_lab_has_step_state(player, step)
            assert player.text.toPlainText().strip()
            assert player.exercise_box.isVisibleTo(player) == (step.exercise is not None)
            assert f"{step.index} of {len(lesson.steps)}" in player.header.text()


@pytest.mark.parametrize(
    "lesson, step",
    ALL_EXERCISES,
    ids=[f"{lesson.id}-{s.index}" for lesson, s in ALL_EXERCISES],
)
def test_every_exercise_of_every_lab_is_solvable_in_the_player(player, qtbot, lesson, step):
    player.open_step(lesson.id, step.index)
    assert not player.is_solved
    assert "Goal:" in player.status.text() or step.exercise.typed
    lab = player.window_.current_lab
    qtbot.mouseClick(player.solution_button, Qt.MouseButton.LeftButton)
    assert player.is_solved and player.status.property("state") == "solved"
    qtbot.mouseClick(player.reset_button, Qt.MouseButton.LeftButton)
    if step.exercise.typed:
        from state.lessons.answers import answer_text

        player.answer_edit.setText("0")
        player.check_answer()
        assert not player.is_solved
        player.answer_edit.setText(answer_text(step.exercise.answer, "en"))
        player.check_answer()
    else:
        assert not player.is_solved
        # The student's own work, through the lab's document: the live check follows it.
        lab.lesson_kind.apply_work(lab.document, step.exercise.solution_work, "Edit")
    assert player.is_solved
    assert player.progress.step(lesson.id, step.index).solved


@pytest.mark.parametrize(
    "lesson, step", EXERCISES, ids=[f"{lesson.id}-{s.index}" for lesson, s in EXERCISES]
)
def test_each_exercise_starts_unsolved_and_its_solution_solves_it(player, qtbot, lesson, step):
    player.open_step(lesson.id, step.index)
    assert not player.is_solved
    assert player.status.property("state") == "open"
    assert "Goal:" in player.status.text()
    wb = player.window_.current_lab.workbench

    qtbot.mouseClick(player.solution_button, Qt.MouseButton.LeftButton)
    assert player.is_solved and player.status.property("state") == "solved"
    assert "Solved" in player.status.text()
    record = player.progress.step(lesson.id, step.index)
    assert record.solution_shown and not record.solved  # shown, not solved by the student
    item = player._items[("step", lesson.id, step.index)]
    assert item.text(1) == SHOWN_MARK
    assert wb.undo_stack.undo_label == "Show solution"
    wb.undo_stack.undo()  # "Show solution" is one undo step
    assert not player.is_solved

    # The student builds it: the live check follows the workbench's own signal.
    qtbot.mouseClick(player.reset_button, Qt.MouseButton.LeftButton)
    wb.set_stack(step.exercise.solution_stack)
    assert player.is_solved
    assert player.progress.step(lesson.id, step.index).solved
    assert item.text(1) == DONE_MARK


def test_the_live_check_explains_a_near_miss(player):
    lesson = _composing()
    step = _rotation_about_p(lesson)
    player.open_step(lesson.id, step.index)
    wb = player.window_.current_lab.workbench
    wb.set_stack_text("R(90deg)")
    assert not player.is_solved
    assert player.result.key == "wrong_centre"
    assert player.result.message("en")[:40] in player.status.text().replace("&quot;", '"')
    wb.set_stack_text("T(-3, -2) R(90deg) T(3, 2)")  # the right blocks in the wrong order
    assert not player.is_solved
    assert player.status.property("state") == "open"


def test_hints_are_revealed_one_at_a_time(player, qtbot):
    lesson, step = next((le, s) for le, s in EXERCISES if len(s.exercise.hints) >= 2)
    player.open_step(lesson.id, step.index)
    hints = step.exercise.hints
    button = player.hint_button
    assert button.objectName() == "hintButton"
    assert button.text() == f"Hint 1 of {len(hints)}"
    assert not player.hint_text.isVisibleTo(player)
    for k in range(1, len(hints) + 1):
        qtbot.mouseClick(button, Qt.MouseButton.LeftButton)
        assert player.hints_shown == k
        shown = player.hint_text.text()
        assert hints[k - 1]("en")[:30] in shown
        if k < len(hints):
            assert hints[k]("en")[:30] not in shown
            assert button.text() == f"Hint {k + 1} of {len(hints)}"
    assert not button.isEnabled()
    assert player.progress.step(lesson.id, step.index).hints == len(hints)


def test_reset_step_restores_the_initial_state(player, qtbot):
    lesson = _composing()
    step = _rotation_about_p(lesson)
    player.open_step(lesson.id, step.index)
    wb = player.window_.current_lab.workbench
    wb.set_stack_text("S(2, 3) T(1, 1)")
    wb.set_shape_name("square")
    wb.update_settings(convention="row", show_intermediates=True)
    qtbot.mouseClick(player.reset_button, Qt.MouseButton.LeftButton)
    _assert_lab_has_step_state(player, step, undoable=True)
    assert not player.is_solved
    # Reset step is one undo step: Undo brings the student's own stack and shape back.
    assert wb.undo_stack.undo_label == "Reset step"
    wb.undo_stack.undo()
    assert wb.stack.to_text() == "S(2, 3) T(1, 1)" and wb.shape.name == "square"


def test_the_check_uses_the_steps_shape_not_an_edited_one(player):
    lesson = _composing()
    step = _rotation_about_p(lesson)
    player.open_step(lesson.id, step.index)
    wb = player.window_.current_lab.workbench
    # Moving the vertices onto the targets is not solving a transformation exercise.
    wb.set_vertices(step.exercise.goal.points)
    assert not player.is_solved
    assert "original shape" in player.status.text()


def test_progress_survives_a_restart(qtbot, tmp_path):
    progress_dir = tmp_path / "progress"
    lesson = _composing()
    step = _rotation_about_p(lesson)
    window, player = _build(qtbot, progress_dir)
    player.open_step(lesson.id, 1)
    player.open_step(lesson.id, step.index)
    player.reveal_hint()
    window.current_lab.workbench.set_stack(step.exercise.solution_stack)
    assert player.is_solved
    window.current_lab.undo_stack.set_clean()
    window.close()

    window2, player2 = _build(qtbot, progress_dir, restore=True)
    assert (player2.lesson.id, player2.step.index) == (lesson.id, step.index)
    assert player2.hints_shown == 1
    assert player2.progress.step(lesson.id, step.index).solved
    assert player2._items[("step", lesson.id, step.index)].text(1) == DONE_MARK
    assert player2._items[("step", lesson.id, 1)].text(1) == DONE_MARK  # a text step, read
    assert player2._items[("lesson", lesson.id)].text(1) == f"2/{len(lesson.steps)}"
    current = player2.browser.currentItem()
    assert current.data(0, Qt.ItemDataRole.UserRole) == ("step", lesson.id, step.index)
    window2.current_lab.undo_stack.set_clean()


def test_unfinished_work_comes_back_when_the_step_is_reopened(qtbot, tmp_path):
    lesson = _composing()
    step = _rotation_about_p(lesson)
    window, player = _build(qtbot, tmp_path / "progress")
    player.open_step(lesson.id, step.index)
    window.current_lab.workbench.set_stack_text("T(-3, -2)")
    player.next_step()  # leaving the step saves the work at once
    assert Progress(tmp_path / "progress").step(lesson.id, step.index).work == "T(-3, -2)"
    player.previous_step()
    assert window.current_lab.workbench.stack.to_text() == "T(-3, -2)"
    player.reset_step()
    assert not window.current_lab.workbench.stack.blocks
    assert player.progress.step(lesson.id, step.index).work is None
    window.current_lab.undo_stack.set_clean()


def test_previous_and_next_cross_lesson_boundaries(player, qtbot):
    first, second = SHIPPED[0], SHIPPED[1]
    player.open_step(first.id, 1)
    assert not player.prev_button.isEnabled()
    for n in range(2, len(first.steps) + 1):
        qtbot.mouseClick(player.next_button, Qt.MouseButton.LeftButton)
        assert player.step.index == n
    qtbot.mouseClick(player.next_button, Qt.MouseButton.LeftButton)
    assert (player.lesson.id, player.step.index) == (second.id, 1)
    qtbot.mouseClick(player.prev_button, Qt.MouseButton.LeftButton)
    assert (player.lesson.id, player.step.index) == (first.id, len(first.steps))
    last = SHIPPED[-1]
    player.open_step(last.id, len(last.steps))
    assert not player.next_button.isEnabled() and not player.next_step()


def test_keyboard_shortcuts_turn_the_page(player, qtbot):
    window = player.window_
    window.show()
    qtbot.waitExposed(window)
    player.open_step(SHIPPED[0].id, 1)
    keys = {sc.key().toString() for sc in player._shortcuts}
    assert keys == {"Alt+Left", "Alt+Right"}
    window.activateWindow()
    player.text.setFocus()
    qtbot.waitUntil(lambda: QApplication.focusWidget() is player.text, timeout=2000)
    qtbot.keyClick(player.text, Qt.Key.Key_Right, Qt.KeyboardModifier.AltModifier)
    assert player.step.index == 2
    qtbot.keyClick(player.text, Qt.Key.Key_Left, Qt.KeyboardModifier.AltModifier)
    assert player.step.index == 1
    # PgDown scrolls a long text first, then turns the page.
    player.text.setMarkdown("\n\n".join(f"paragraph {i}" for i in range(300)))
    bar = player.text.verticalScrollBar()
    assert bar.maximum() > 0
    qtbot.keyClick(player.text, Qt.Key.Key_PageDown)
    assert player.step.index == 1 and bar.value() > 0
    bar.setValue(bar.maximum())
    qtbot.keyClick(player.text, Qt.Key.Key_PageDown)
    assert player.step.index == 2
    qtbot.keyClick(player.text, Qt.Key.Key_PageUp)
    assert player.step.index == 1


def test_clicking_the_outline_opens_steps_and_lessons(player, qtbot):
    lesson = _composing()
    item = player._items[("step", lesson.id, 2)]
    player.browser.itemClicked.emit(item, 0)
    assert (player.lesson.id, player.step.index) == (lesson.id, 2)
    other = SHIPPED[0]
    player.browser.itemActivated.emit(player._items[("lesson", other.id)], 0)
    assert (player.lesson.id, player.step.index) == (other.id, 1)


def test_a_broken_lesson_is_a_red_entry_and_the_others_still_work(qtbot, tmp_path):
    lessons = tmp_path / "lessons"
    lessons.mkdir()
    for lesson in SHIPPED[:2]:
        shutil.copy(lesson.path, lessons / lesson.path.name)
    (lessons / "broken.toml").write_text('schema_version = 1\nid = "broken\n', encoding="utf-8")
    text = SHIPPED[0].path.read_text(encoding="utf-8")
    (lessons / "typo.toml").write_text(
        text.replace('id = "', 'idd = "x"\nid = "typo-', 1).replace("order = ", "order = 9", 1),
        encoding="utf-8",
    )
    window, player = _build(qtbot, tmp_path / "progress", lessons_dir=lessons)
    errors = [
        player.browser.topLevelItem(i)
        for i in range(player.browser.topLevelItemCount())
        if player.browser.topLevelItem(i).data(0, Qt.ItemDataRole.UserRole)[0] == "error"
    ]
    assert len(errors) == 2
    for item in errors:
        assert item.text(0).startswith("⚠")
        assert item.foreground(0).color().red() > 150
        assert item.childCount() >= 1
    messages = " ".join(item.toolTip(0) for item in errors)
    assert "TOML syntax error" in messages
    assert "did you mean `id`" in messages
    player._on_item_activated(errors[0], 0)
    assert "could not be loaded" in player.header.text()
    assert player.text.toPlainText().strip()
    assert player.open_step(SHIPPED[1].id, 1)
    _assert_lab_has_step_state(player, SHIPPED[1].steps[0])
    window.current_lab.undo_stack.set_clean()


def test_czech_shows_czech_titles_texts_and_buttons(qtbot, tmp_path):
    window, player = _build(qtbot, tmp_path / "progress", "--lang", "cs")
    assert i18n.language() == "cs" and player.lang == "cs"
    for i, lesson in enumerate(SHIPPED):
        assert player.browser.topLevelItem(i).text(0) == lesson.title("cs")
    lesson = _composing()
    step = _rotation_about_p(lesson)
    player.open_step(lesson.id, step.index)
    assert step.text("cs").split()[0] in player.text.toPlainText()
    assert "Cíl:" in player.status.text()
    assert player.hint_button.text() == f"Nápověda 1 z {len(step.exercise.hints)}"
    assert player.next_button.text().startswith("Další")
    assert player.solution_button.text() == "Zobrazit řešení"
    window.current_lab.workbench.set_stack(step.exercise.solution_stack)
    assert "Vyřešeno" in player.status.text()
    window.current_lab.undo_stack.set_clean()


def test_a_students_own_document_is_let_go_before_a_step_replaces_it(player, tmp_path):
    window = player.window_
    path = tmp_path / "homework.tlab"
    window.current_lab.workbench.set_stack_text("S(2, 2)")
    window.save_to(path)
    window.current_lab.workbench.set_stack_text("S(3, 3)")  # unsaved (no prompt in tests)
    assert window.document_path == path
    player.open_step(SHIPPED[0].id, 1)
    assert window.document_path is None  # Save must not write the lesson into homework.tlab
    assert "S(2, 2)" in path.read_text(encoding="utf-8")


def test_closing_the_dock_gives_the_lab_all_its_panels_back(player):
    lesson = next(le for le in SHIPPED for s in le.steps if len(s.state.panels) < len(PANELS))
    step = next(s for s in lesson.steps if len(s.state.panels) < len(PANELS))
    window = player.window_
    window.show()
    player.open_step(lesson.id, step.index)
    lab = window.current_lab
    assert lab.visible_panels() != PANELS
    window.lesson_dock.toggleViewAction().trigger()
    assert lab.visible_panels() == PANELS
    window.lesson_dock.toggleViewAction().trigger()
    assert lab.visible_panels() == tuple(p for p in PANELS if p in step.state.panels)


def test_installing_twice_keeps_one_player(player):
    assert install_lesson_player(player.window_, restore=False, show=True) is player
    assert player.window_.lesson_dock.widget() is player
    buttons = {b.objectName() for b in player.findChildren(QPushButton)}
    assert {"prevStep", "nextStep", "hintButton", "solutionButton", "resetButton"} <= buttons
    for b in player.findChildren(QPushButton):
        assert b.accessibleName(), b.objectName()


# ---- app.py lesson ---------------------------------------------------------------------------


def _lesson_args(path, step=1, lang=None):
    return argparse.Namespace(path=str(path), step=step, lang=lang, stack=None, open=None)


@pytest.mark.parametrize(
    "path, step, expected",
    [
        (SHIPPED_LESSONS_DIR / "no-such.toml", 1, "no such lesson file"),
        (SHIPPED_LESSONS_DIR, 1, "is a folder"),
        (SHIPPED_LESSONS_DIR / "rotation.toml", 99, "has steps 1 to"),
        (SHIPPED_LESSONS_DIR / "rotation.toml", 0, "not 0"),
    ],
)
def test_lesson_command_bad_input_is_one_line_and_exit_2(capsys, path, step, expected):
    assert lesson_cli.run(_lesson_args(path, step)) == 2
    err = capsys.readouterr().err
    assert expected in err and err.count("\n") == 1 and "Traceback" not in err


def test_lesson_command_with_a_broken_file(capsys, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("schema_version = 7\n", encoding="utf-8")
    assert lesson_cli.main([str(bad)]) == 2
    err = capsys.readouterr().err
    assert "bad.toml" in err and err.count("\n") == 1


def test_lesson_command_opens_the_gui_at_the_step_in_czech(qtbot, tmp_path, monkeypatch):
    monkeypatch.setenv("TRANSFORMLAB_DATA_DIR", str(tmp_path / "data"))
    lesson = _composing()
    step = _rotation_about_p(lesson)
    path = Path(lesson.path)
    args = _lesson_args(path, step.index, "cs")
    loaded, problem = lesson_cli.load(args)
    assert problem is None
    window, player = lesson_cli.open_window(args, loaded)
    qtbot.addWidget(window)
    assert (player.lesson.id, player.step.index) == (lesson.id, step.index)
    assert player.browser.topLevelItem(0).text(0) == SHIPPED[0].title("cs")
    _assert_lab_has_step_state(player, step)
    window.current_lab.undo_stack.set_clean()


def test_lesson_command_accepts_a_file_outside_the_shipped_lessons(qtbot, tmp_path, monkeypatch):
    monkeypatch.setenv("TRANSFORMLAB_DATA_DIR", str(tmp_path / "data"))
    source = SHIPPED[0].path.read_text(encoding="utf-8")
    mine = tmp_path / "mine.toml"
    mine.write_text(
        source.replace(f'id = "{SHIPPED[0].id}"', 'id = "my-draft"', 1), encoding="utf-8"
    )
    args = _lesson_args(mine, 2)
    loaded, problem = lesson_cli.load(args)
    assert problem is None
    window, player = lesson_cli.open_window(args, loaded)
    qtbot.addWidget(window)
    assert (player.lesson.id, player.step.index) == ("my-draft", 2)
    assert ("lesson", "my-draft") in player._items
    window.current_lab.undo_stack.set_clean()


def test_the_dock_stays_as_the_student_left_it(qtbot, tmp_path):
    from widgets.application import settings

    window = app.build_main_window([])
    qtbot.addWidget(window)
    window.show()
    install_lesson_player(window, restore=False, progress_dir=tmp_path)
    assert window.lesson_dock.isVisible()
    window.lesson_dock.toggleViewAction().trigger()  # the student closes it
    assert settings().value("lessons/dock_visible", type=bool) is False
    window2 = app.build_main_window([])
    qtbot.addWidget(window2)
    install_lesson_player(window2, restore=False, progress_dir=tmp_path)
    assert window2.lesson_dock.isHidden()
    settings().remove("lessons/dock_visible")


# ---- the exercise's target on the canvas ------------------------------------------------------


def test_an_exercise_draws_its_target_and_the_view_holds_shape_and_target(player, qtbot):
    from PySide6.QtCore import QPointF

    window = player.window_
    window.show()
    lesson = _composing()
    step = _rotation_about_p(lesson)
    player.open_step(lesson.id, 1)  # a text step: nothing to reach
    canvas = window.current_lab.canvas
    assert canvas.target is None
    player.open_step(lesson.id, step.index)
    assert canvas.target is not None
    np.testing.assert_allclose(canvas.target.vertices, step.exercise.goal.points)
    view = canvas.view_box.viewRect()
    for x, y in list(step.exercise.goal.points) + list(step.state.vertices):
        assert view.contains(QPointF(x, y)), (x, y)
    # Reset step keeps it; a document of the student's own (File → New) lets it go.
    player.reset_step()
    assert canvas.target is not None
    window.new_document()
    assert canvas.target is None
    player.back_to_step()
    assert canvas.target is not None
    # Hiding the player leaves a plain workbench.
    window.lesson_dock.toggleViewAction().trigger()
    assert canvas.target is None
    window.lesson_dock.toggleViewAction().trigger()
    assert canvas.target is not None
    player.next_step()
    assert canvas.target is None  # step 5 explains; it has no exercise


# ---- predict first --------------------------------------------------------------------------


def test_a_predict_first_step_takes_a_typed_answer_then_the_next_builds_it(player, qtbot):
    from PySide6.QtTest import QTest

    window = player.window_
    window.show()
    lesson = next(le for le in SHIPPED if le.id == "rotation")
    step = next(s for s in lesson.exercises if s.exercise.typed)
    player.open_step(lesson.id, step.index)
    lab = window.current_lab
    # Only the canvas: nothing to build the answer with, and no target that would show it.
    assert lab.visible_panels() == ("canvas",)
    assert lab.canvas.target is None
    assert player.answer_row.isVisibleTo(player)
    player.answer_edit.setFocus()
    QTest.keyClicks(player.answer_edit, "(0, 2.8) (1.4, 4.2) (-0.7, 3.5)")  # too rough
    QTest.keyClick(player.answer_edit, Qt.Key.Key_Return)
    assert not player.is_solved
    assert "2.8" not in player.status.text()  # says which entries, not what they should be
    player.answer_edit.clear()
    # Czech style, with the minus sign a word processor writes (QTest types ASCII only).
    player.answer_edit.setText("(0; 2,83) (1,41; 4,24) (−0,71; 3,54)")
    QTest.keyClick(player.answer_edit, Qt.Key.Key_Return)
    assert player.is_solved, player.status.text()
    assert player.progress.step(lesson.id, step.index).solved
    player.next_step()
    assert lab.canvas.target is not None
    np.testing.assert_allclose(lab.canvas.target.vertices, step.exercise.answer.values)
    lab.workbench.set_stack_text("R(pi/4)")
    assert player.is_solved


@pytest.mark.parametrize("lesson, step", TYPED, ids=[f"{le.id}-{s.index}" for le, s in TYPED])
def test_a_typed_answer_is_shown_and_reset_like_a_built_one(player, qtbot, lesson, step):
    from state.lessons.answers import answer_text

    player.open_step(lesson.id, step.index)
    assert not player.is_solved and player.status.property("state") == "open"
    assert "Type" in player.status.text()
    qtbot.mouseClick(player.solution_button, Qt.MouseButton.LeftButton)
    assert player.answer_edit.text() == answer_text(step.exercise.answer, "en")
    assert player.is_solved
    record = player.progress.step(lesson.id, step.index)
    assert record.solution_shown and not record.solved
    qtbot.mouseClick(player.reset_button, Qt.MouseButton.LeftButton)
    assert player.answer_edit.text() == ""
    player.answer_edit.setText(answer_text(step.exercise.answer, "en"))
    player.check_answer()
    assert player.is_solved and player.progress.step(lesson.id, step.index).solved


# ---- work is never lost ----------------------------------------------------------------------


def _saved_file(tmp_path, text="S(3, 3)"):
    from state import files
    from state.workbench import Workbench

    wb = Workbench()
    wb.set_stack_text(text)
    path = tmp_path / "mine.tlab"
    files.save_workbench(path, wb)
    return path


def test_opening_a_file_detaches_the_exercise_and_reset_never_writes_into_it(
    player, tmp_path, monkeypatch
):
    from widgets import main_window as mw

    window = player.window_
    asked = []
    monkeypatch.setattr(
        mw.QFileDialog, "getSaveFileName", lambda *a, **k: asked.append(a) or ("", "")
    )
    lesson = _composing()
    step = _rotation_about_p(lesson)
    player.open_step(lesson.id, step.index)
    wb = window.lab("workbench2d").document
    wb.set_stack_text("T(-3, -2)")  # the student's work on the step
    path = _saved_file(tmp_path)
    before = path.read_bytes()
    assert window.open_file(path)
    # The exercise lets go of the opened document and says so; it judges nothing there.
    assert player.check() is None
    assert "no longer checks" in player.status.text()
    assert player.back_button.isVisibleTo(player)
    wb.set_stack(step.exercise.solution_stack)
    assert not player.is_solved
    # Reset step: the step's state comes back, the file is let go, and it is one undo step
    # in the step's own history.
    player.reset_step()
    assert not wb.stack.blocks and window.document_path is None
    assert wb.undo_stack.can_undo and wb.undo_stack.undo_label == "Reset step"
    wb.set_stack_text("T(1, 1)")
    assert not window.save()  # no file any more: Save asks where (cancelled here)
    assert asked and path.read_bytes() == before
    wb.undo_stack.undo()
    wb.undo_stack.undo()
    # Undo of Reset step gives back what it replaced of the step: its work, not the file.
    assert wb.stack.to_text() == "T(-3, -2)"
    assert not wb.undo_stack.can_undo
    wb.undo_stack.set_clean()


def test_undoing_reset_step_never_makes_another_documents_content_the_steps_work(
    player, qtbot, tmp_path
):
    # Reset step after File → Open was an undo step on the opened file's history: Ctrl+Z
    # brought the file's stack back as an "Untitled" document with the exercise attached
    # ("Not yet… remove S(0.43, 1)"), and a moment later it was stored as the step's work.
    from widgets.lessons.player import WORK_SAVE_DELAY_MS

    window = player.window_
    lesson = _composing()
    step = _rotation_about_p(lesson)
    player.open_step(lesson.id, step.index)
    assert window.open_file(_saved_file(tmp_path))
    wb = window.lab("workbench2d").document
    wb.set_stack_text("S(0.43, 1) S(3, 3)")
    player.reset_step()
    assert player.check() is not None  # attached again, to the step's own document
    while wb.undo_stack.can_undo:
        wb.undo_stack.undo()
        assert "S(" not in wb.stack.to_text()
    assert window.document_path is None
    qtbot.wait(WORK_SAVE_DELAY_MS + 200)
    player._flush_work()
    work = player.progress.step(lesson.id, step.index).work
    assert work is None or "S(" not in work
    on_disk = Progress(player.progress.path.parent).step(lesson.id, step.index).work
    assert on_disk is None or "S(" not in on_disk
    wb.undo_stack.set_clean()


def test_new_document_detaches_and_back_to_the_step_restores_the_saved_work(player):
    window = player.window_
    lesson = _composing()
    step = _rotation_about_p(lesson)
    player.open_step(lesson.id, step.index)
    wb = window.lab("workbench2d").document
    wb.set_stack_text("T(-3, -2)")  # not saved yet: the save waits for a pause in editing
    window.new_document()  # ... and is made before the document is replaced
    assert player.check() is None and not wb.stack.blocks
    assert player.back_to_step()
    assert wb.stack.to_text() == "T(-3, -2)"
    assert player.check() is not None
    assert wb.undo_stack.undo_label == "Return to the step"
    wb.undo_stack.set_clean()


def test_the_unsaved_changes_question_fits_the_action(player, tmp_path, monkeypatch):
    from PySide6.QtWidgets import QMessageBox

    from widgets import main_window as mw

    window = player.window_
    asked = []

    def question(parent, title, text, buttons):
        asked.append(text)
        return QMessageBox.StandardButton.Discard

    monkeypatch.delenv("TRANSFORMLAB_NO_PROMPTS", raising=False)
    monkeypatch.setattr(mw.QMessageBox, "question", question)
    wb = window.lab("workbench2d").document
    path = _saved_file(tmp_path)
    wb.set_stack_text("R(10deg)")
    window.open_file(path)
    wb.set_stack_text("R(20deg)")
    window.new_document()
    wb.set_stack_text("R(30deg)")
    lesson = _composing()
    player.open_step(lesson.id, _rotation_about_p(lesson).index)
    assert asked == [
        "Save your changes to the untitled document before opening another file?",
        "Save your changes to mine.tlab before starting a new document?",
        "Save your changes to the untitled document before the lesson step replaces them?",
    ]
    wb.undo_stack.set_clean()


# ---- formulas that fit the pane ------------------------------------------------------------


def test_every_formula_fits_the_lesson_pane(player, qtbot):
    from widgets.lessons.player import CODE_FONT_FLOOR

    window = player.window_
    window.resize(1400, 900)
    window.show()
    qtbot.waitExposed(window)
    base = player.text.font().pointSizeF()
    bar = player.text.horizontalScrollBar()
    for lesson in SHIPPED:
        for step in lesson.steps:
            if "```" not in step.text("en"):
                continue
            player.open_step(lesson.id, step.index)
            qtbot.wait(1)
            # No formula line is cut at the pane's edge: nothing to scroll sideways to, and
            # the formulas are no smaller than they need to be.
            assert bar.maximum() == 0, (lesson.id, step.index)
            assert player.code_font_size() >= CODE_FONT_FLOOR * base
    # At the narrowest dock the rotation's derivation still fits (it is written in lines
    # short enough for it).
    window.resizeDocks([window.lesson_dock], [320], Qt.Orientation.Horizontal)
    player.open_step("rotation", 1)
    qtbot.wait(20)
    assert bar.maximum() == 0


# ---- crash recovery, the step's document and "Discard" --------------------------------------


def _restart(qtbot, progress_dir, monkeypatch, *, restore_answer="yes"):
    """A new window over the same data, as after a kill: the step the student had open comes
    back first, then the autosave is offered (and accepted)."""
    monkeypatch.setenv("TRANSFORMLAB_RESTORE", restore_answer)
    window, player = _build(qtbot, progress_dir, restore=True)
    return window, player


def _pretend_another_process_wrote_the_autosave():
    import json
    import os

    from state import files
    from widgets.main_window import data_dir

    path = data_dir() / files.AUTOSAVE_NAME
    data = json.loads(path.read_text(encoding="utf-8"))
    data["pid"] = os.getpid() + 1  # a killed process's, not this one's
    path.write_text(json.dumps(data), encoding="utf-8")


def test_recovery_never_attaches_the_lesson_to_a_document_opened_since(
    qtbot, tmp_path, monkeypatch
):
    # Solve the step, Ctrl+O a file, edit, autosave, kill, restart, accept the recovery: the
    # lesson judged the recovered file and wrote it over the step's solution in progress.
    from widgets.lessons.player import WORK_SAVE_DELAY_MS

    progress_dir = tmp_path / "progress"
    lesson = _composing()
    step = _rotation_about_p(lesson)
    window, player = _build(qtbot, progress_dir)
    player.open_step(lesson.id, step.index)
    wb = window.lab("workbench2d").document
    wb.set_stack(step.exercise.solution_stack)
    assert player.is_solved
    player._flush_work()
    solved_work = player.progress.step(lesson.id, step.index).work
    path = _saved_file(tmp_path)
    assert window.open_file(path)
    wb.set_stack_text("S(2, 1) T(1, 0)")
    assert window.autosave()
    _pretend_another_process_wrote_the_autosave()

    window2, player2 = _restart(qtbot, progress_dir, monkeypatch)
    assert (player2.lesson.id, player2.step.index) == (lesson.id, step.index)
    assert window2.offer_recovery()
    wb2 = window2.lab("workbench2d").document
    assert wb2.stack.to_text() == "S(2, 1) T(1, 0)"
    assert window2.path_of("workbench2d") == path  # still the opened file, unsaved
    assert not wb2.undo_stack.is_clean
    # Not the step's document: the exercise does not judge it, and says why.
    assert player2.check() is None and not player2.is_solved
    assert "restored work is not this step" in player2.status.text()
    assert player2.back_button.isVisibleTo(player2)
    qtbot.wait(WORK_SAVE_DELAY_MS + 200)
    player2._flush_work()
    assert Progress(progress_dir).step(lesson.id, step.index).work == solved_work
    for lab in (*window.labs.values(), *window2.labs.values()):
        lab.undo_stack.set_clean()


def test_recovery_gives_a_lesson_step_back_its_own_work(qtbot, tmp_path, monkeypatch):
    progress_dir = tmp_path / "progress"
    lesson = _composing()
    step = _rotation_about_p(lesson)
    window, player = _build(qtbot, progress_dir)
    player.open_step(lesson.id, step.index)
    window.lab("workbench2d").document.set_stack_text("T(-3, -2)")
    assert window.autosave()
    from state import files
    from widgets.main_window import data_dir

    owners = files.autosave_owners(files.read_autosave(data_dir()))
    assert owners == {"workbench2d": {"lesson": lesson.id, "step": step.index}}
    _pretend_another_process_wrote_the_autosave()
    window.lab("workbench2d").undo_stack.set_clean()

    window2, player2 = _restart(qtbot, progress_dir, monkeypatch)
    assert window2.offer_recovery()
    wb2 = window2.lab("workbench2d").document
    assert wb2.stack.to_text() == "T(-3, -2)"
    assert player2.check() is not None  # the step's own work: judged as before the crash
    assert not player2.back_button.isVisibleTo(player2)
    wb2.undo_stack.set_clean()


def test_an_autosave_without_an_owner_is_no_lesson_steps_work(qtbot, tmp_path, monkeypatch):
    # An autosave of an older version does not say whose its document was: not the step's.
    from state import files
    from widgets.main_window import data_dir

    progress_dir = tmp_path / "progress"
    lesson = _composing()
    step = _rotation_about_p(lesson)
    window, player = _build(qtbot, progress_dir)
    player.open_step(lesson.id, step.index)
    window.lab("workbench2d").document.set_stack_text("R(10deg)")
    assert window.autosave()
    data = files.read_autosave(data_dir())
    del data["labs"]["workbench2d"]["owner"]
    files.write_autosave(data_dir(), data["labs"])
    _pretend_another_process_wrote_the_autosave()
    window.lab("workbench2d").undo_stack.set_clean()
    window2, player2 = _restart(qtbot, progress_dir, monkeypatch)
    assert window2.offer_recovery()
    assert player2.check() is None
    window2.lab("workbench2d").undo_stack.set_clean()


def _answer(monkeypatch, button):
    from PySide6.QtWidgets import QMessageBox

    from widgets import main_window as mw

    asked = []

    def question(parent, title, text, buttons):
        asked.append(text)
        return button

    monkeypatch.delenv("TRANSFORMLAB_NO_PROMPTS", raising=False)
    monkeypatch.setattr(mw.QMessageBox, "question", question)
    return asked, QMessageBox.StandardButton


def test_discard_on_quit_means_the_lesson_work_does_not_come_back(qtbot, tmp_path, monkeypatch):
    from PySide6.QtWidgets import QMessageBox

    progress_dir = tmp_path / "progress"
    lesson = _composing()
    step = _rotation_about_p(lesson)
    window, player = _build(qtbot, progress_dir)
    player.open_step(lesson.id, step.index)
    wb = window.lab("workbench2d").document
    wb.set_stack_text("T(-3, -2)")
    player._flush_work()  # the work is in the progress file already
    window.close()  # NO_PROMPTS: nothing asked, the work is kept
    assert Progress(progress_dir).step(lesson.id, step.index).work == "T(-3, -2)"

    window2, player2 = _build(qtbot, progress_dir, restore=True)
    wb2 = window2.lab("workbench2d").document
    assert wb2.stack.to_text() == "T(-3, -2)" and wb2.undo_stack.is_clean
    wb2.set_stack_text("T(-3, -2) S(5, 5)")
    asked, _ = _answer(monkeypatch, QMessageBox.StandardButton.Discard)
    assert window2.close()
    assert asked == ["Save your changes to the untitled document before closing?"]
    # Discard: this session's changes are gone, also from the lesson's copy of the work.
    assert Progress(progress_dir).step(lesson.id, step.index).work == "T(-3, -2)"
    window3, player3 = _build(qtbot, progress_dir, restore=True)
    assert window3.lab("workbench2d").document.stack.to_text() == "T(-3, -2)"
    wb2.undo_stack.set_clean()
    window3.lab("workbench2d").undo_stack.set_clean()


def test_a_file_saved_from_the_lesson_question_is_let_go_before_the_step_replaces_it(
    player, tmp_path, monkeypatch
):
    # 3D workbench: "Save your changes … before the lesson step replaces them?" → Save; the
    # step then showed its state in singular.tlab, so Next asked to save to singular.tlab
    # (Save the default) and Enter wrote the lesson's stack into the user's file.
    from PySide6.QtWidgets import QMessageBox

    from state import files
    from widgets import main_window as mw

    window = player.window_
    lesson, step = next(
        (le, s) for le in SHIPPED for s in le.steps if s.lab == "workbench3d" and le.steps[-1] != s
    )
    lab = window.show_lab("workbench3d")
    lab.document.set_stack_text("Rx(30deg)")
    path = tmp_path / "singular.tlab"
    dialogs = []
    monkeypatch.setattr(
        mw.QFileDialog,
        "getSaveFileName",
        lambda *a, **k: dialogs.append(a) or (str(path) if len(dialogs) == 1 else "", ""),
    )
    asked, _ = _answer(monkeypatch, QMessageBox.StandardButton.Save)
    assert player.open_step(lesson.id, step.index)
    assert len(asked) == 1 and dialogs  # saved through Save As
    mine = path.read_bytes()
    assert files.read_document(path)[1]["stack"] == "Rx(30deg)"
    assert window.path_of("workbench3d") is None  # the step's state is not the file's
    assert "singular" not in window.windowTitle()
    lab.document.set_stack_text("Ry(10deg)")
    player.next_step()  # the lesson's own work: kept for the step, nothing asked
    assert len(asked) == 1
    lab.document.set_stack_text("Rz(10deg)")
    assert not window.save()  # asks where (cancelled), never writes singular.tlab
    assert len(dialogs) == 2 and path.read_bytes() == mine
    lab.undo_stack.set_clean()


def test_new_says_what_happened_and_starts_from_the_users_view_settings(player):
    window = player.window_
    lesson = _composing()
    wb = window.lab("workbench2d").document
    assert not wb.settings.show_intermediates  # the user's own setting
    wb.update_settings(decimals=2)
    step = next(s for s in lesson.exercises if s.state.show_intermediates and not s.exercise.typed)
    player.open_step(lesson.id, step.index)
    assert wb.settings.show_intermediates  # the step's
    wb.update_settings(exact=False)  # the user changes a setting meanwhile
    window.new_document()
    assert "You started a new document" in player.status.text()
    assert "opened another" not in player.status.text()
    assert not wb.settings.show_intermediates  # back to the user's
    assert wb.settings.decimals == 2 and wb.settings.exact is False  # the user's choices stay
    player.back_to_step()
    assert wb.settings.show_intermediates
    # What is remembered for the next start is the user's, not the step's.
    from widgets.application import settings

    window.current_lab.save_settings(settings())
    assert str(settings().value("workbench2d/show_intermediates")).lower() in ("false", "0")
    wb.undo_stack.set_clean()


def test_the_welcome_page_has_no_second_lessons_heading(player):
    # The dock's title says "Lessons"; the page under it does not say it again.
    assert player.window_.lesson_dock.windowTitle() == "Lessons"
    assert not player.header.isVisibleTo(player) or "Lessons" not in player.header.text()
    player.open_step(SHIPPED[0].id, 1)
    assert player.header.isVisibleTo(player) and SHIPPED[0].title("en") in player.header.text()


def test_czech_questions_and_notes_read_well(qtbot, tmp_path, monkeypatch):
    from PySide6.QtWidgets import QMessageBox

    window, player = _build(qtbot, tmp_path / "progress", "--lang", "cs")
    asked, _ = _answer(monkeypatch, QMessageBox.StandardButton.Discard)
    lesson = _composing()
    step = _rotation_about_p(lesson)
    player.open_step(lesson.id, step.index)
    wb = window.lab("workbench2d").document
    wb.set_stack_text("R(10deg)")
    window.new_document()
    assert asked == ["Uložit změny v dokumentu bez názvu před založením nového dokumentu?"]
    note = player.status.text()
    assert "Začali jste nový dokument" in note and "laboratoř už" not in note
    path = _saved_file(tmp_path)
    window.open_file(path)
    assert "Otevřeli jste jiný dokument" in player.status.text()
    wb.set_stack_text("R(20deg)")
    window.new_document()
    assert asked[-1] == "Uložit změny v souboru mine.tlab před založením nového dokumentu?"
    wb.undo_stack.set_clean()


def test_a_step_shows_its_goal_and_no_verdict_until_the_student_acts(player):
    # QA: "… is not right yet" stood in the box as soon as a step opened, before any attempt.
    lesson, step = next(
        (le, s) for le, s in EXERCISES if le.id == COMPOSING and s.exercise.goal.kinds is not None
    )
    player.open_step(lesson.id, step.index)
    lab = player.window_.current_lab
    before = player.status.text()
    assert "Goal:" in before and not player.is_solved
    assert player.result is not None and player.result.message("en") not in before
    lab.workbench.set_stack_text("S(2, 2)")  # an attempt: now the verdict says what is wrong
    after = player.status.text()
    assert player.result.message("en").split("<")[0][:20] in html.unescape(after)
    # Reset step starts afresh: the goal only again.
    player.reset_step()
    assert player.result is not None and player.result.message("en") not in player.status.text()


def test_a_typed_step_asks_for_its_answer_by_name(player):
    lesson, step = next((le, s) for le, s in TYPED)
    player.open_step(lesson.id, step.index)
    names = ", ".join(step.exercise.answer.labels)
    assert f"Type the answer ({names}) and press Enter." in html.unescape(player.status.text())


def test_a_state_on_the_command_line_is_not_judged_by_the_step_left_open(
    qtbot, tmp_path, monkeypatch
):
    # QA: the app restarted on the lesson step left open last time, --euler then set the
    # gimbal, and the exercise judged the command line's angles as the student's attempt.
    monkeypatch.setenv("TRANSFORMLAB_DATA_DIR", str(tmp_path / "data"))
    monkeypatch.setenv("TRANSFORMLAB_CONFIG_DIR", str(tmp_path / "config"))
    window = app.build_main_window([])
    qtbot.addWidget(window)
    player = lesson_player(window)
    lesson = player.find_lesson("euler-angles")
    step = next(s for s in lesson.exercises if s.lab == "gimbal" and not s.exercise.typed)
    player.open_step(lesson.id, step.index)
    assert player._attached
    for lab in window.labs.values():
        lab.undo_stack.set_clean()
    window.close()

    window2 = app.build_main_window(["--euler", "E(ZYX, 40, 90, 10)"])
    qtbot.addWidget(window2)
    player2 = lesson_player(window2)
    assert (player2.lesson.id, player2.step.index) == (lesson.id, step.index)
    gimbal = window2.lab("gimbal")
    assert window2.current_lab is gimbal
    np.testing.assert_allclose(np.degrees(gimbal.document.angles), (40, 90, 10))
    assert not player2._attached and player2.check() is None  # it judges nothing
    assert "another document" in player2.status.text()
    for lab in window2.labs.values():
        lab.undo_stack.set_clean()


def test_discard_before_opening_a_file_leaves_the_lessons_work(qtbot, tmp_path, monkeypatch):
    # QA: solve a step, Ctrl+O, answer Discard, Back to the step: the solution was gone from
    # the progress file, though only the untitled document was let go, not the lesson's work.
    from PySide6.QtWidgets import QMessageBox

    window, player = _build(qtbot, tmp_path / "progress")
    _answer(monkeypatch, QMessageBox.StandardButton.Discard)
    lesson = _composing()
    step = _rotation_about_p(lesson)
    player.open_step(lesson.id, step.index)
    wb = window.lab("workbench2d").document
    wb.set_stack(step.exercise.solution_stack)
    assert player.is_solved
    player._flush_work()
    solved_work = player.progress.step(lesson.id, step.index).work
    assert solved_work
    window.open_file(_saved_file(tmp_path))
    assert player.progress.step(lesson.id, step.index).work == solved_work
    assert player.back_to_step()
    assert player.is_solved and wb.stack.to_text() == step.exercise.solution_stack.to_text()
    window.lab("workbench2d").undo_stack.set_clean()


@pytest.mark.parametrize("lab_id", ["gimbal", "quaternion"])
def test_every_labs_goal_line_starts_with_a_bold_goal(player, lab_id):
    # QA: "Goal:" was bold in the workbench's dock only.
    lesson, step = next(
        (le, s) for le, s in ALL_EXERCISES if s.lab == lab_id and not s.exercise.typed
    )
    player.open_step(lesson.id, step.index)
    assert player.status.text().lstrip().startswith("<") and "<b>Goal:</b>" in player.status.text()
