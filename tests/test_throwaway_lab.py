"""A lab slots in through the lab contract alone: no edit of the main window, the player or files.

This test defines a whole lab of its own — a "counter": a Qt-free document holding one integer,
its lesson kind, its tab — registers it with ``state.labs.register`` (``BUILTIN_LABS`` is not
touched), and takes it where a real lab goes: a tab in the main window with a menu shown only
while it is current, a lesson step with a live-checked exercise, Edit → Undo and Copy, File →
Save and Open, the autosave, ``check-lessons``' checks and ``grade``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

import pytest
from PySide6.QtCore import Qt
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QApplication, QMenu, QSpinBox, QVBoxLayout

import app
from cli import grade
from state import files, i18n, labs
from state.events import Signal
from state.i18n import tr
from state.lessons import check_lesson, load_lesson
from state.lessons.kinds import LessonKind
from state.lessons.model import (
    CheckResult,
    GoalDetail,
    LocalizedText,
    WorkError,
    message,
    solved_message,
)
from state.undo import SetValueCommand, UndoStack
from widgets.common.binding import acting_as, subscribe, updating
from widgets.common.lab import QtLab
from widgets.lessons.player import install_lesson_player

LAB = "counter"
i18n.register({"Counter": "Počítadlo", "&Counter": "&Počítadlo", "Reset to zero": "Vynulovat"})

# ---- the state side: a document and its lesson kind, without Qt -------------------------------


class Counter:
    """The counter lab's document: one integer, changed only through undoable intents."""

    def __init__(self) -> None:
        self.value = 0
        self.undo_stack = UndoStack()
        self.changed = Signal()

    def _set(self, value: int) -> None:
        if value == self.value:
            return
        self.value = value
        self.changed.emit()

    def set_value(self, value: int, label: str = "Set counter") -> None:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ValueError(f"the counter holds a whole number, not {value!r}")
        if value != self.value:
            self.undo_stack.push(SetValueCommand(self._set, self.value, value, label=tr(label)))

    def to_dict(self) -> dict:
        return {"value": self.value}

    def load_dict(self, data: dict, *, undoable: bool = True) -> None:
        if not isinstance(data, dict) or set(data) - {"value"}:
            raise files.FileFormatError("the counter's document has only the key 'value'")
        value = data.get("value", 0)
        if isinstance(value, bool) or not isinstance(value, int):
            raise files.FileFormatError(f"'value' must be a whole number, not {value!r}")
        if undoable:
            self.set_value(value, "Open file")
        else:
            self._set(value)

    def reset(self) -> None:
        self.set_value(0, "New document")


@dataclass(frozen=True)
class CounterState:
    value: int
    panels: tuple[str, ...]


@dataclass(frozen=True)
class CounterGoal:
    at_least: int


class CounterKind(LessonKind):
    lab_id = LAB
    state_keys = ("value", "panels")
    goal_keys = ("at_least",)
    feedback_keys = ("solved", "not_yet", "too_small")
    exercise_panels = ("counter",)
    solution_hint = "the value that solves it, e.g. 5"
    initial_key = "state.value"

    def read_state(self, raw, r, step, panels):
        value = r.integer(raw["value"], step, "state.value", "the start") if "value" in raw else 0
        if "panels" in raw:
            panels = r.panels(raw["panels"], step, "state.panels", panels)
        return CounterState(value, tuple(panels))

    def read_goal(self, raw, state, r, step):
        # Unknown keys are the loader's to reject (goal_keys); a missing one is the kind's.
        if "at_least" not in raw:
            raise r.error(step, "exercise.goal", "give `at_least`, the value to reach")
        return CounterGoal(r.integer(raw["at_least"], step, "exercise.goal.at_least", "a target"))

    def read_solution(self, value, state, r, step):
        return str(value), r.integer(value, step, "exercise.solution", self.solution_hint)

    def check(self, step, work, *, view=None) -> CheckResult:
        ex, goal = step.exercise, step.exercise.goal
        detail = GoalDetail("value", work >= goal.at_least, max(goal.at_least - work, 0), 0)
        if work >= goal.at_least:
            return CheckResult(True, "solved", (solved_message(ex),), (detail,))
        if work < step.state.value:
            msg = message(ex, "too_small", "Počítejte nahoru, ne dolů.", "Count up, not down.")
            return CheckResult(False, "too_small", (msg,), (detail,))
        left = goal.at_least - work
        msg = message(ex, "not_yet", f"Ještě {left}.", f"{left} to go.")
        return CheckResult(False, "not_yet", (msg,), (detail,))

    def initial_work(self, state):
        return state.value

    def goal_text(self, step, lang):
        n = step.exercise.goal.at_least
        return f"Napočítejte aspoň do {n}." if lang == "cs" else f"Count to at least {n}."

    def apply_state(self, document, state, *, label=None):
        document.set_value(state.value, label or "Open lesson step")
        if label is None:
            document.undo_stack.clear()

    def apply_work(self, document, work, label):
        document.set_value(work, label)

    def work_of(self, document):
        return document.value

    def work_to_text(self, work):
        return str(work)

    def work_from_text(self, text, step):
        try:
            return int(text.strip())
        except ValueError:
            raise WorkError(
                LocalizedText(f"{text!r} není celé číslo", f"{text!r} is not a whole number")
            ) from None


# ---- the widget side: the tab -------------------------------------------------------------------


class QtCounterLab(QtLab):
    def __init__(self, info, parent=None, document=None) -> None:
        super().__init__(info, parent, document)
        self.spin = QSpinBox()
        self.spin.setObjectName("counterSpin")
        self.spin.setAccessibleName(tr("Counter"))
        self.spin.setRange(-1000, 1000)
        self.spin.setValue(self.document.value)
        layout = QVBoxLayout(self)
        layout.addWidget(self.spin)
        layout.addStretch(1)
        self.spin.valueChanged.connect(self._on_spin)
        subscribe(self, [(self.document.changed, self._on_value_change)], ignore_own=True)
        self._menu = QMenu(tr("&Counter"), self)
        self._menu.setObjectName("counterMenu")
        self.reset_action = QAction(tr("Reset to zero"), self._menu)
        self.reset_action.setObjectName("actionCounterReset")
        self.reset_action.triggered.connect(lambda: self.document.set_value(0, "Reset to zero"))
        self._menu.addAction(self.reset_action)

    def _on_spin(self, value: int) -> None:
        with acting_as(self):
            self.document.set_value(value)

    def _on_value_change(self) -> None:
        # An undo, a lesson step or a file: showing the value is not the user changing it.
        with updating(self.spin):
            self.spin.setValue(self.document.value)

    def menus(self):
        return [self._menu]

    def panel_widgets(self):
        return {"counter": (self.spin,)}

    def copy_formats(self):
        return {"text": tr("Text")}

    def copy(self, fmt):
        text = str(self.document.value)
        QApplication.clipboard().setText(text)
        return text


LESSON = """
schema_version = 1
id = "counting"
order = 1
chapter = 1
title = { cs = "Počítání", en = "Counting" }
summary = { cs = "Počítadlo.", en = "The counter." }

[[steps]]
lab = "counter"
text = { cs = "Napočítejte do pěti.", en = "Count to five." }

[steps.state]
value = 1

[steps.exercise]
solution = 5

[steps.exercise.goal]
at_least = 5

[[steps.exercise.hints]]
cs = "Šipka nahoru přičte jedničku."
en = "The up arrow adds one."
"""


@pytest.fixture
def counter_lab():
    info = labs.LabInfo(
        lab_id=LAB,
        title="Counter",
        new_document=Counter,
        lesson_kind=CounterKind(),
        widget=f"{__name__}:QtCounterLab",
        panels=("counter",),
    )
    builtin = labs.BUILTIN_LABS
    labs.register(info)
    yield info
    labs.unregister(LAB)
    assert labs.BUILTIN_LABS == builtin and LAB not in labs.lab_ids()


@pytest.fixture
def lesson_dir(tmp_path):
    folder = tmp_path / "lessons"
    folder.mkdir()
    (folder / "counting.toml").write_text(LESSON, encoding="utf-8")
    return folder


def _window(qtbot):
    window = app.build_main_window([])
    qtbot.addWidget(window)
    return window


def _menu_titles(window) -> list[str]:
    return [a.text().replace("&", "") for a in window.menuBar().actions()]


def _clean(window) -> None:
    for lab in window.labs.values():
        lab.undo_stack.set_clean()


def test_the_lesson_loads_and_checks_like_a_shipped_one(counter_lab, lesson_dir):
    lesson = load_lesson(lesson_dir / "counting.toml")
    (step,) = lesson.exercises
    assert step.lab == LAB and step.state == CounterState(1, ("counter",))
    assert check_lesson(lesson) == []  # the solution solves it, the start does not
    bad = lesson_dir / "bad.toml"
    bad.write_text(LESSON.replace("at_least = 5", "at_lest = 5"), encoding="utf-8")
    with pytest.raises(ValueError, match="did you mean `at_least`"):
        load_lesson(bad)


def test_a_registered_lab_goes_everywhere_a_lab_goes(
    counter_lab, lesson_dir, qtbot, tmp_path, capsys
):
    # ---- the tab, and its menu only while it is current ----
    window = _window(qtbot)
    titles = [window.tabs.tabText(i) for i in range(window.tabs.count())]
    assert "Counter" in titles and "2D workbench" in titles
    assert "actionLab_counter" in [a.objectName() for a in window.lab_menu.actions()]
    window.show_lab("workbench2d")
    assert "Counter" not in _menu_titles(window)
    lab = window.show_lab(LAB)
    assert isinstance(lab, QtCounterLab) and window.current_lab is lab
    assert _menu_titles(window) == ["File", "Edit", "View", "Lab", "Counter", "Help"]
    window.show_lab("workbench2d")
    assert _menu_titles(window) == ["File", "Edit", "View", "Lab", "Help"]
    window.show_lab(LAB)
    assert "Counter" in _menu_titles(window)
    assert [a.objectName() for a in window.copy_menu.actions()] == ["actionCopy_text"]

    # ---- a lesson step: the state is applied, the check is live ----
    player = install_lesson_player(
        window, restore=False, show=True, lessons_dir=lesson_dir, progress_dir=tmp_path / "p"
    )
    player.open_step("counting", 1)
    assert window.current_lab is lab and lab.spin.value() == 1
    assert lab.visible_panels() == ("counter",)
    assert not lab.undo_stack.can_undo  # opening a step is not an edit to undo
    assert player.result.key == "not_yet" and "Count to at least 5." in player.status.text()
    lab.spin.setFocus()
    qtbot.keyClick(lab.spin, Qt.Key.Key_Down)
    assert lab.document.value == 0 and player.result.key == "too_small"
    assert "Count up, not down." in player.status.text()
    for _ in range(5):
        qtbot.keyClick(lab.spin, Qt.Key.Key_Up)
    assert lab.document.value == 5
    assert player.is_solved and "Solved!" in player.status.text()
    assert player.progress.step("counting", 1).solved

    # ---- Edit → Undo, Redo and Copy go to the current lab ----
    window.undo_action.trigger()
    assert lab.spin.value() == 4 and not player.is_solved
    assert window.redo_action.text() == "Redo Set counter"
    window.redo_action.trigger()
    assert lab.spin.value() == 5 and player.is_solved
    assert window.copy_matrix("text") == "5" == QApplication.clipboard().text()
    lab.reset_action.trigger()
    assert lab.spin.value() == 0 and window.undo_action.text() == "Undo Reset to zero"
    window.undo_action.trigger()
    assert lab.spin.value() == 5

    # ---- a new language rebuilds the tab around the same document ----
    window.set_language("cs")
    rebuilt = window.lab(LAB)
    assert rebuilt is not lab and rebuilt.document is lab.document
    assert window.current_lab is rebuilt and rebuilt.spin.value() == 5
    assert "Počítadlo" in _menu_titles(window)
    player = install_lesson_player(window, restore=False)
    assert player.is_solved and "Vyřešeno!" in player.status.text()
    qtbot.keyClick(rebuilt.spin, Qt.Key.Key_Down)
    assert player.result.key == "not_yet" and "Ještě 1." in player.status.text()
    window.undo_action.trigger()
    assert rebuilt.spin.value() == 5
    window.set_language("en")
    lab = window.lab(LAB)
    assert "Counter" in _menu_titles(window)

    # ---- File → Save through the window ----
    path = tmp_path / "homework.tlab"
    assert window.save_to(path)
    data = json.loads(path.read_text(encoding="utf-8"))
    assert data == {"format": "transformlab", "version": 2, "lab": LAB, "document": {"value": 5}}
    assert "*" not in window.windowTitle().replace("[*]", "")
    assert not window.isWindowModified()

    # ---- the autosave keeps the counter's unsaved work as well ----
    lab.spin.setValue(7)
    assert window.autosave(force=True)
    entries = files.autosave_entries(files.read_autosave(mw_data_dir()))
    assert entries[LAB][0]["document"] == {"value": 7}
    lab.spin.setValue(5)
    _clean(window)

    # ---- File → Open in a fresh window switches to the file's lab ----
    other = _window(qtbot)
    other.show_lab("workbench2d")
    assert other.open_file(path)
    assert other.current_lab.lab_id == LAB and other.current_lab.spin.value() == 5
    assert other.document_name() == "homework.tlab" and not other.isWindowModified()
    other.undo_action.trigger()  # opening is one undoable change
    assert other.current_lab.spin.value() == 0
    _clean(other)

    # ---- grade: the saved file, a typed answer, a file of another lab, a damaged one ----
    lesson_file = lesson_dir / "counting.toml"
    assert grade.main([str(lesson_file), str(path)]) == grade.EXIT_OK
    assert capsys.readouterr().out.splitlines() == [f"PASS  {path}", "1 of 1 passed"]
    short = tmp_path / "short.tlab"
    lab.spin.setValue(3)
    assert window.save_to(short)
    workbench_file = tmp_path / "workbench.tlab"
    assert window.save_to(workbench_file, "workbench2d")
    damaged = tmp_path / "damaged.tlab"
    damaged.write_text(_v2({"value": "five"}), encoding="utf-8")
    argv = [str(lesson_file), str(path), str(short), str(workbench_file), str(damaged)]
    argv += ["--answer", "9", "--answer", "many", "--format", "json"]
    assert grade.main(argv) == grade.EXIT_FAILED
    rows = json.loads(capsys.readouterr().out)
    assert [(r["passed"], r["key"]) for r in rows] == [
        (True, "solved"),
        (False, "not_yet"),
        (False, "wrong_lab"),
        (False, "unreadable"),
        (True, "solved"),
        (False, "unreadable"),
    ]
    assert rows[1]["feedback"] == "2 to go."
    assert rows[2]["feedback"] == (
        "The file is from the 2D workbench, but step 1 is an exercise in the Counter."
    )
    assert "'value' must be a whole number" in rows[3]["feedback"]
    assert rows[5]["feedback"] == "The answer cannot be read: 'many' is not a whole number."
    assert grade.main([str(lesson_file), str(short), "--lang", "cs"]) == grade.EXIT_FAILED
    assert capsys.readouterr().out.splitlines()[0] == f"FAIL  {short}: Ještě 2."
    _clean(window)


def _v2(document) -> str:
    return json.dumps({"format": "transformlab", "version": 2, "lab": LAB, "document": document})


def mw_data_dir():
    from widgets.main_window import data_dir

    return data_dir()


def test_a_registered_lab_gets_hand_outs_from_the_contract_defaults(
    counter_lab, lesson_dir, qapp, tmp_path, capsys
):
    """No hand-out method of its own: the page prints the lab (its export_widget()), the task,
    the goal line (goal_text) and the box to write in, and no matrices."""
    import subprocess
    import unicodedata

    from cli import screenshot

    layout: list = []
    write_sheet = screenshot.write_sheet

    def recording(path, lesson, *args, **kwargs):
        return write_sheet(path, lesson, *args, layout=layout, **kwargs)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(screenshot, "write_sheet", recording)
        out = tmp_path / "sheets"
        rc = screenshot.main([str(lesson_dir / "counting.toml"), "--sheet", "--out", str(out),
                              "--lang", "en"])  # fmt: skip
    assert rc == 0, capsys.readouterr().err
    (page,) = layout
    assert page.figure == LAB and page.matrices == () and page.answer_mm >= 40
    text = subprocess.run(["pdftotext", str(out / "counting.pdf"), "-"], capture_output=True,
                          text=True, check=True).stdout  # fmt: skip
    text = unicodedata.normalize("NFKC", text)  # "ﬁ" is "fi"
    assert "Count to five." in text and "Count to at least 5." in text
    assert "Your solution:" in text
