"""The lesson player in the main window's left dock: outline, step text, exercise, navigation.

The player owns no lab: it configures the main window's labs (``widgets.lessons.apply``),
listens to the lab's Workbench signals and asks ``state.lessons.check_exercise`` after every
change, so the check the student sees is the one ``check-lessons`` runs. Progress (ticks,
hints, the position) lives in ``state.progress`` and is written on every change.

The main window installs it with :func:`install_lesson_player`.
"""

from __future__ import annotations

import html
from pathlib import Path

import shiboken6
from PySide6.QtCore import QEvent, QObject, QSize, Qt, QTimer, Signal
from PySide6.QtGui import (
    QBrush,
    QColor,
    QFont,
    QKeySequence,
    QPalette,
    QShortcut,
    QTextCharFormat,
    QTextCursor,
    QTextFormat,
)
from PySide6.QtWidgets import (
    QFrame,
    QHBoxLayout,
    QHeaderView,
    QLabel,
    QLineEdit,
    QPushButton,
    QSizePolicy,
    QSplitter,
    QTextBrowser,
    QTreeWidget,
    QTreeWidgetItem,
    QVBoxLayout,
    QWidget,
)

from state import i18n
from state.i18n import N_, tr, tr_ctx
from state.labs import lab_ids
from state.lessons import (
    CheckResult,
    Exercise,
    Lesson,
    LessonLoadFailure,
    Step,
    check_step,
    display_path,
    load_lesson,
    load_lessons,
)
from state.lessons.answers import answer_text
from state.progress import Progress
from widgets import style
from widgets.common.binding import subscribe, unsubscribe

DONE_MARK = "✓"
SHOWN_MARK = "◐"  # half a mark: the student saw the solution, did not solve it
ROLE = Qt.ItemDataRole.UserRole
WORK_SAVE_DELAY_MS = 700  # a slider drag is one save, not sixty


class _PageKeys(QObject):
    """PgDown/PgUp in the step text: scroll while there is more to read, then turn the page."""

    def __init__(self, player: QtLessonPlayer) -> None:
        super().__init__(player)
        self._player = player

    def eventFilter(self, obj, event) -> bool:  # noqa: N802 - Qt override
        if event.type() != QEvent.Type.KeyPress or event.modifiers() not in (
            Qt.KeyboardModifier.NoModifier,
            Qt.KeyboardModifier.KeypadModifier,
        ):
            return False
        bar = self._player.text.verticalScrollBar()
        if event.key() == Qt.Key.Key_PageDown and bar.value() >= bar.maximum():
            self._player.next_step()
            return True
        if event.key() == Qt.Key.Key_PageUp and bar.value() <= bar.minimum():
            self._player.previous_step()
            return True
        return False


class _Resized(QObject):
    def __init__(self, callback, parent=None) -> None:
        super().__init__(parent)
        self._callback = callback

    def eventFilter(self, obj, event) -> bool:  # noqa: N802 - Qt override
        if event.type() == QEvent.Type.Resize:
            self._callback()
        return False


CODE_FONT_FLOOR = 0.7  # formulas shrink to fit the pane, down to this part of the text size
# Why the exercise no longer checks the lab, by what replaced the step's document.
_DETACHED_NOTES = {
    "open": N_("You opened another document, so this exercise no longer checks the lab."),
    "new": N_("You started a new document, so this exercise no longer checks the lab."),
    "restored": N_("The restored work is not this step's, so this exercise does not check it."),
}


class QtLessonPlayer(QWidget):
    """Browse lessons, read a step, solve its exercise in the lab it configures."""

    step_opened = Signal(str, int)  # lesson id, 1-based step
    solved = Signal(str, int)  # an exercise solved by the student

    def __init__(
        self,
        window,
        *,
        lessons_dir=None,
        progress_dir=None,
        entries: list[Lesson | LessonLoadFailure] | None = None,
        lang: str | None = None,
        parent: QWidget | None = None,
    ) -> None:
        super().__init__(parent)
        self.setObjectName("lessonPlayer")
        self.setAccessibleName(tr("Lessons"))
        self.window_ = window
        self.lang = lang or i18n.language()
        if progress_dir is None:
            from widgets.main_window import data_dir

            progress_dir = data_dir()
        self.progress = Progress(progress_dir)
        self.entries: list[Lesson | LessonLoadFailure] = (
            list(entries) if entries is not None else load_lessons(lessons_dir)
        )
        self.lesson: Lesson | None = None
        self.step: Step | None = None
        self.result: CheckResult | None = None
        self._lab = None
        self._attached = False  # the lab shows the step's document, not one opened since
        self._detached_by = "open"  # what replaced it: "open", "new" or "restored"
        # The step's work when its document was last clean (opened, saved): what "Discard
        # your changes" leaves in the progress file.
        self._clean_work: str | None = None
        self._shown = True  # the dock is shown (a hidden player leaves the lab alone)
        self._applying = False
        self._pristine = True  # nothing done in the open step yet: show its goal, no verdict
        self._syncing_tree = False
        self._credit_blocked = False  # the stack came from "Show solution"
        self._items: dict[tuple, QTreeWidgetItem] = {}
        self._owned: set[str] = set()  # labs whose content the player put there
        self._work_timer = QTimer(self)
        self._work_timer.setSingleShot(True)
        self._work_timer.setInterval(WORK_SAVE_DELAY_MS)
        self._work_timer.timeout.connect(self._save_work)
        self._build()
        self._fill_tree()
        self._show_welcome()
        replacing = getattr(window, "document_replacing", None)
        if replacing is not None:
            replacing.connect(self._on_document_replacing)
        replaced = getattr(window, "document_replaced", None)
        if replaced is not None:
            replaced.connect(self._on_document_replaced)
        discarded = getattr(window, "document_discarded", None)
        if discarded is not None:
            discarded.connect(self._on_document_discarded)

    # ---- construction ----

    def _build(self) -> None:
        self.browser = QTreeWidget()
        self.browser.setObjectName("lessonBrowser")
        self.browser.setAccessibleName(tr("Lesson outline"))
        self.browser.setColumnCount(2)
        self.browser.setHeaderHidden(True)
        self.browser.setUniformRowHeights(True)
        self.browser.setExpandsOnDoubleClick(False)
        header = self.browser.header()
        header.setStretchLastSection(False)
        header.setSectionResizeMode(0, QHeaderView.ResizeMode.Stretch)
        header.setSectionResizeMode(1, QHeaderView.ResizeMode.ResizeToContents)
        self.browser.itemClicked.connect(self._on_item_activated)
        self.browser.itemActivated.connect(self._on_item_activated)

        self.header = QLabel()
        self.header.setObjectName("lessonHeader")
        self.header.setWordWrap(True)
        self.header.setTextFormat(Qt.TextFormat.RichText)

        self.text = QTextBrowser()
        self.text.setObjectName("lessonText")
        self.text.setAccessibleName(tr("Lesson text"))
        self.text.setOpenExternalLinks(True)
        self.text.installEventFilter(_PageKeys(self))
        self.text.viewport().installEventFilter(_Resized(self._fit_code_blocks, self))
        self._code_size: float | None = None

        self.status = QLabel()
        self.status.setObjectName("exerciseStatus")
        self.status.setWordWrap(True)
        self.status.setTextFormat(Qt.TextFormat.RichText)
        self.status.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.status.setSizePolicy(QSizePolicy.Policy.Preferred, QSizePolicy.Policy.Minimum)
        self.hint_text = QLabel()
        self.hint_text.setObjectName("hintText")
        self.hint_text.setWordWrap(True)
        self.hint_text.setTextFormat(Qt.TextFormat.MarkdownText)
        self.hint_button = QPushButton()
        self.hint_button.setObjectName("hintButton")
        self.hint_button.setToolTip(tr("Reveal the next hint"))
        self.hint_button.setAccessibleName(tr("Reveal the next hint"))
        self.hint_button.clicked.connect(self.reveal_hint)
        self.solution_button = QPushButton(tr("Show solution"))
        self.solution_button.setObjectName("solutionButton")
        self.solution_button.setAccessibleName(tr("Show solution"))
        self.solution_button.setToolTip(
            tr(
                "Put the solution on the stack (Undo takes it back); the step is marked as "
                "solution shown, not as solved"
            )
        )
        self.solution_button.clicked.connect(self.show_solution)
        buttons = QHBoxLayout()
        buttons.setContentsMargins(0, 0, 0, 0)
        buttons.addWidget(self.hint_button)
        buttons.addWidget(self.solution_button)
        buttons.addStretch(1)
        self.answer_edit = QLineEdit()
        self.answer_edit.setObjectName("answerField")
        self.answer_edit.setAccessibleName(tr("Your answer"))
        self.answer_edit.setPlaceholderText(tr("Your answer"))
        self.answer_edit.returnPressed.connect(self.check_answer)
        self.answer_edit.textEdited.connect(lambda _text: self._work_timer.start())
        self.check_button = QPushButton(tr("Check"))
        self.check_button.setObjectName("checkAnswer")
        self.check_button.setAccessibleName(tr("Check"))
        self.check_button.clicked.connect(self.check_answer)
        self.answer_row = QWidget()
        answer_layout = QHBoxLayout(self.answer_row)
        answer_layout.setContentsMargins(0, 0, 0, 0)
        answer_layout.addWidget(self.answer_edit, 1)
        answer_layout.addWidget(self.check_button)
        self.back_button = QPushButton(tr("Back to the step"))
        self.back_button.setObjectName("backToStep")
        self.back_button.setAccessibleName(tr("Back to the step"))
        self.back_button.setToolTip(
            tr("Put the step's state back into the lab (your document is offered for saving first)")
        )
        self.back_button.clicked.connect(self.back_to_step)
        self.exercise_box = QFrame()
        self.exercise_box.setObjectName("exerciseBox")
        box = QVBoxLayout(self.exercise_box)
        box.setContentsMargins(0, 0, 0, 0)
        box.addWidget(self.status)
        box.addWidget(self.answer_row)
        box.addWidget(self.back_button)
        box.addWidget(self.hint_text)
        box.addLayout(buttons)

        self.prev_button = QPushButton("◀ " + tr("Previous"))
        self.prev_button.setObjectName("prevStep")
        self.prev_button.setAccessibleName(tr("Previous"))
        self.prev_button.setToolTip(tr("Previous step (Alt+Left)"))
        self.prev_button.clicked.connect(self.previous_step)
        self.reset_button = QPushButton(tr("Reset step"))
        self.reset_button.setObjectName("resetButton")
        self.reset_button.setAccessibleName(tr("Reset step"))
        self.reset_button.setToolTip(tr("Put the lab back as this step starts"))
        self.reset_button.clicked.connect(self.reset_step)
        self.next_button = QPushButton(tr("Next") + " ▶")
        self.next_button.setObjectName("nextStep")
        self.next_button.setAccessibleName(tr("Next"))
        self.next_button.setToolTip(tr("Next step (Alt+Right)"))
        self.next_button.clicked.connect(self.next_step)
        nav = QHBoxLayout()
        nav.setContentsMargins(0, 0, 0, 0)
        nav.addWidget(self.prev_button)
        nav.addStretch(1)
        nav.addWidget(self.reset_button)
        nav.addStretch(1)
        nav.addWidget(self.next_button)

        page = QWidget()
        page.setObjectName("lessonPage")
        col = QVBoxLayout(page)
        col.setContentsMargins(0, 4, 0, 0)
        col.addWidget(self.header)
        col.addWidget(self.text, 1)
        col.addWidget(self.exercise_box)
        col.addLayout(nav)

        self.splitter = QSplitter(Qt.Orientation.Vertical)
        self.splitter.setObjectName("lessonSplitter")
        self.splitter.setChildrenCollapsible(False)
        self.splitter.addWidget(self.browser)
        self.splitter.addWidget(page)
        self.splitter.setStretchFactor(0, 3)
        self.splitter.setStretchFactor(1, 5)
        # The outline shows a whole expanded lesson at once; the text scrolls.
        self.splitter.setSizes([270, 480])
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addWidget(self.splitter)

        # Window-wide, so they work while the student types in the stack editor too.
        self._shortcuts = []
        for key, slot in (("Alt+Left", self.previous_step), ("Alt+Right", self.next_step)):
            sc = QShortcut(QKeySequence(key), self)
            sc.setContext(Qt.ShortcutContext.WindowShortcut)
            sc.activated.connect(slot)
            self._shortcuts.append(sc)

    def _fill_tree(self) -> None:
        self.browser.clear()
        self._items.clear()
        for entry in self.entries:
            if isinstance(entry, LessonLoadFailure):
                self._add_failure(entry)
                continue
            item = QTreeWidgetItem([entry.title(self.lang), ""])
            item.setData(0, ROLE, ("lesson", entry.id))
            item.setToolTip(0, entry.summary(self.lang))
            bold = QFont(item.font(0))
            bold.setBold(True)
            item.setFont(0, bold)
            self.browser.addTopLevelItem(item)
            self._items[("lesson", entry.id)] = item
            for step in entry.steps:
                child = QTreeWidgetItem([self._step_title(step), ""])
                child.setData(0, ROLE, ("step", entry.id, step.index))
                child.setToolTip(0, self._step_title(step))
                item.addChild(child)
                self._items[("step", entry.id, step.index)] = child
            self._update_marks(entry)

    def _add_failure(self, failure: LessonLoadFailure) -> None:
        name = failure.path.name
        title = failure.title(self.lang) if failure.title is not None else name
        red = QBrush(QColor(style.COLORS["error"]))
        item = QTreeWidgetItem(["⚠ " + title, ""])
        item.setData(0, ROLE, ("error", str(failure.path)))
        item.setForeground(0, red)
        item.setToolTip(0, failure.message)
        for error in failure.errors:
            child = QTreeWidgetItem([str(error), ""])
            child.setData(0, ROLE, ("error", str(failure.path)))
            child.setForeground(0, red)
            child.setToolTip(0, str(error))
            item.addChild(child)
        self.browser.addTopLevelItem(item)
        self._items[("error", str(failure.path))] = item

    def _step_title(self, step: Step) -> str:
        title = step.title(self.lang) if step.title is not None else tr("Step {n}", n=step.index)
        return f"{step.index}. {title}"

    def _update_marks(self, lesson: Lesson) -> None:
        done = self.progress.completed_steps(lesson.id)
        green = QBrush(QColor(style.COLORS["ok"]))
        orange = QBrush(QColor(style.COLORS["highlight"]))
        for step in lesson.steps:
            item = self._items.get(("step", lesson.id, step.index))
            if item is None:
                continue
            rec = self.progress.step(lesson.id, step.index)
            if step.index in done:
                mark, brush = DONE_MARK, green
                tip = tr("Solved") if step.exercise is not None else tr("Completed")
            elif rec.solution_shown:
                mark, brush, tip = SHOWN_MARK, orange, tr("Solution shown")
            else:
                mark, brush, tip = "", QBrush(), ""
            item.setText(1, mark)
            item.setForeground(1, brush)
            item.setToolTip(1, tip)
        top = self._items.get(("lesson", lesson.id))
        if top is not None:
            n = len(lesson.steps)
            count = len(done & {s.index for s in lesson.steps})
            top.setText(1, DONE_MARK if count == n else f"{count}/{n}")
            top.setForeground(1, green if count == n else QBrush())
            top.setToolTip(1, tr("{done} of {n} steps completed", done=count, n=n))

    # ---- lessons ----

    def lessons(self) -> list[Lesson]:
        return [e for e in self.entries if isinstance(e, Lesson)]

    def failures(self) -> list[LessonLoadFailure]:
        return [e for e in self.entries if isinstance(e, LessonLoadFailure)]

    def find_lesson(self, lesson_id: str) -> Lesson | None:
        return next((e for e in self.lessons() if e.id == lesson_id), None)

    def add_lesson(self, lesson: Lesson) -> None:
        """Add (or replace, by id) a lesson loaded from elsewhere, e.g. ``app.py lesson``."""
        self.entries = [
            e
            for e in self.entries
            if not (isinstance(e, Lesson) and e.id == lesson.id)
            and Path(e.path).resolve() != Path(lesson.path).resolve()
        ]
        self.entries.append(lesson)
        self.entries.sort(key=lambda e: (e.order if e.order is not None else 1e9, e.path.name))
        self._fill_tree()
        self._select_current()

    def open_lesson_file(self, path, step: int = 1) -> Lesson:
        """Load ``path`` (raises LessonError or IndexError) and open it at ``step``."""
        lesson = load_lesson(path)
        lesson.step(step)  # IndexError with a clear message before anything changes
        self.add_lesson(lesson)
        self.open_step(lesson.id, step)
        return lesson

    # ---- opening steps ----

    def restore(self) -> bool:
        """Open the lesson and step the student had open last time (if it still exists)."""
        pos = self.progress.position()
        if pos is None:
            return False
        lesson = self.find_lesson(pos[0])
        if lesson is None or not 1 <= pos[1] <= len(lesson.steps):
            return False
        return self.open_step(lesson.id, pos[1])

    def open_step(self, lesson_id: str, number: int, *, restore_work: bool = True) -> bool:
        lesson = self.find_lesson(lesson_id)
        if lesson is None:
            raise KeyError(f"no lesson with the id {lesson_id!r}")
        step = lesson.step(number)
        self._flush_work()
        lab = self._lab_for(step)
        if lab is not None and not self._leave_document(lab):
            return False
        self._connect_lab(lab)
        self.lesson, self.step = lesson, step
        self._credit_blocked = False
        self.result = None
        self.answer_edit.clear()
        if lab is not None:
            self._applying = True
            try:
                self.window_.show_lab(step.lab)
                lab.apply_step(step)
                self._owned.add(step.lab)
                work = self.progress.step(lesson.id, number).work if restore_work else None
                if work and step.exercise is not None:
                    self._restore_work(lab, work)
                self._attach(lab)
            finally:
                self._applying = False
            # A verdict before the student has done anything reads as a reproach: until the
            # first edit the box shows the goal only (work brought back is the student's).
            self._pristine = not (work and step.exercise is not None)
        self.progress.set_position(lesson.id, number)
        if step.exercise is None:
            self.progress.mark_completed(lesson.id, number)
        self._show_step_text(lab is not None)
        self._update_marks(lesson)
        self._select_current()
        self._refresh_exercise()
        self._update_nav()
        self._show_target()
        self.step_opened.emit(lesson.id, number)
        return lab is not None

    def _leave_document(self, lab) -> bool:
        """Before a step replaces what a lab shows: a document of the student's own is offered
        for saving, and then let go, so that Save cannot write the lesson into that file."""
        window = self.window_
        lab_id = lab.lab_id
        path = window.path_of(lab_id) if hasattr(window, "path_of") else None
        if lab_id in self._owned and path is None and self._attached:
            return True  # the lab shows the lesson's own work, kept in the progress file
        confirm = getattr(window, "confirm_discard", None)
        if callable(confirm) and not confirm(lab_id, "lesson"):
            return False
        # Asked again: "Save" in that question has just given the document a file, and the
        # step's state must never be attached to it (Ctrl+S would write the lesson there).
        if hasattr(window, "path_of") and window.path_of(lab_id) is not None:
            window.detach_document(lab_id)
        return True

    def _owner(self) -> dict | None:
        """The step as the window records it for a document (autosave, recovery)."""
        if self.lesson is None or self.step is None:
            return None
        return {"lesson": self.lesson.id, "step": self.step.index}

    def _attach(self, lab) -> None:
        """The lab's document is the step's from now on; the window records whose it is (an
        autosave says so, and recovery gives it back to this step only)."""
        self._attached = True
        set_owner = getattr(self.window_, "set_document_owner", None)
        if callable(set_owner):
            set_owner(lab.lab_id, self._owner())
        self._note_clean(lab)

    def _note_clean(self, lab=None) -> None:
        lab = lab or self._lab
        if lab is None or not self._attached or self.step is None or self.step.exercise is None:
            return
        if self.step.exercise.typed or not lab.undo_stack.is_clean:
            return
        kind = lab.lesson_kind
        work = kind.work_of(lab.document)
        self._clean_work = kind.work_to_text(work) if kind.work_changed(self.step, work) else None

    def _on_undo_change(self, *_args) -> None:
        if not self._applying:
            self._note_clean()

    def _restore_work(self, lab, work: str) -> None:
        step = self.step if self.step is not None else None
        exercise = step.exercise if step is not None else None
        if exercise is None:
            return
        if exercise.typed:
            self.answer_edit.setText(work)
        else:
            kind = lab.lesson_kind
            try:
                value = kind.work_from_text(work, step)
                kind.apply_work(lab.document, value, tr_ctx("undo", "Open lesson step"))
            except ValueError:
                return  # an old work text the lab no longer accepts: keep the step's start
            lab.undo_stack.clear()
        # Work saved after "Show solution" is still the shown solution.
        self._credit_blocked = self.progress.step(self.lesson.id, step.index).solution_shown

    def _show_target(self) -> None:
        """The open exercise's target in its lab (where the shape must land), or none: a
        text step, a typed answer (that is what the student predicts), a detached exercise
        or a hidden player show nothing."""
        lab = self._lab
        if lab is None or not shiboken6.isValid(lab):
            return
        step = self.step
        target = None
        if step is not None and step.exercise is not None and self._attached and self._shown:
            target = lab.lesson_kind.target(step)
        lab.show_target(target)

    def _lab_for(self, step: Step):
        if step.lab not in lab_ids() or not hasattr(self.window_, "lab"):
            return None
        return self.window_.lab(step.lab)

    def _connect_lab(self, lab) -> None:
        if lab is self._lab:
            return
        if self._lab is not None and shiboken6.isValid(self._lab):
            unsubscribe(self, [(sig, self._on_lab_change) for sig in self._lab.check_signals()])
            unsubscribe(self, [(self._lab.undo_stack.changed, self._on_undo_change)])
            self._lab.show_target(None)
        self._lab = lab
        if lab is not None:
            subscribe(self, [(sig, self._on_lab_change) for sig in lab.check_signals()])
            subscribe(self, [(lab.undo_stack.changed, self._on_undo_change)])

    @property
    def _document(self):
        return self._lab.document if self._lab is not None else None

    def _on_lab_change(self, *_args) -> None:
        # No live check without an open exercise: a text step (or none) costs an edit nothing;
        # opening a step already showed or hid the exercise box.
        if self._applying or self.step is None or self.step.exercise is None:
            return
        if self.step.exercise.typed or not self._attached:
            return  # a typed answer is checked on Enter; a detached exercise judges nothing
        self._pristine = False
        self._refresh_exercise()
        self._work_timer.start()

    def _on_document_replacing(self, lab_id: str) -> None:
        """File → New or Open is about to replace the lab's document: the work done for the
        step so far is saved, and the exercise lets go (it judges nothing it did not set)."""
        if self.step is None or self.step.lab != lab_id or not self._attached:
            return
        self._flush_work()
        self._attached = False

    def _on_document_replaced(self, lab_id: str, how: str = "open") -> None:
        """``how``: "new", "open", or "restored" (crash recovery). Only a restored document
        the window records as this step's is the step's again; anything else is another
        document, which the exercise does not judge."""
        if self.step is None or self.step.lab != lab_id:
            return
        owner = getattr(self.window_, "document_owner", None)
        mine = how == "restored" and callable(owner) and owner(lab_id) == self._owner()
        lab = self._lab
        if mine and lab is not None:
            self._attach(lab)
            self._work_timer.start()  # the recovered work is the step's work
        else:
            self._attached = False
            self._detached_by = how
            if how == "restored" and lab is not None:
                lab.leave_lesson_view()
        self._refresh_exercise()
        self._update_nav()
        self._show_target()

    def _on_document_discarded(self, lab_id: str) -> None:
        """The student chose "Discard" for the step's document: its changes do not come back
        as the step's work either (the work is what it was when the document was clean)."""
        step = self.step
        if step is None or step.lab != lab_id or not self._attached:
            return
        if step.exercise is None or step.exercise.typed:
            return
        self._work_timer.stop()
        self.progress.set_work(self.lesson.id, step.index, self._clean_work)

    # ---- the step text ----

    def _show_welcome(self) -> None:
        # No heading: the dock's title says "Lessons" already.
        self.header.clear()
        self.header.hide()
        self.text.setMarkdown(tr("Choose a lesson in the outline above and a step to start."))
        self.exercise_box.hide()
        self._update_nav()

    def _show_step_text(self, lab_ok: bool) -> None:
        lesson, step = self.lesson, self.step
        big = self.font().pointSizeF() * 1.25
        title = step.title(self.lang) if step.title is not None else ""
        position = tr("Step {k} of {n}", k=step.index, n=len(lesson.steps))
        sub = f"{position} · {html.escape(title)}" if title else position
        self.header.setText(
            f"<span style='font-size:{big:.1f}pt; font-weight:600'>"
            f"{html.escape(lesson.title(self.lang))}</span><br>{sub}"
        )
        self.header.show()
        text = step.text(self.lang)
        if not lab_ok:
            missing = tr(
                "This step needs the {lab} lab, which this version does not have.", lab=step.lab
            )
            text = f"{missing}\n\n{text}"
        self.text.setMarkdown(text)
        self._code_size = None
        self._code_fit_key = None
        self._fit_code_blocks()
        self.text.verticalScrollBar().setValue(0)

    def _fit_code_blocks(self) -> None:
        """Shrink the formulas (the text's code blocks, which never wrap) until their widest
        line fits the pane, down to CODE_FONT_FLOOR; beyond that the pane scrolls sideways.
        A derivation cut off at the pane's edge reads as a different formula."""
        doc = self.text.document()
        room = self.text.viewport().width() - 2 * doc.documentMargin() - 4
        key = (id(doc), doc.revision(), room)
        if key == getattr(self, "_code_fit_key", None):
            return
        blocks = []
        block = doc.begin()
        while block.isValid():
            if block.blockFormat().hasProperty(QTextFormat.Property.BlockCodeFence):
                blocks.append(block)
            block = block.next()
        if not blocks:
            self._code_size = None
            return
        base = self.text.font().pointSizeF()
        floor = base * CODE_FONT_FLOOR
        # From the full size down in half points, measured as laid out: font sizes snap to
        # whole pixels, so a width does not scale smoothly with the point size.
        size = base
        self._set_code_size(blocks, size)
        while self._code_width(blocks) > room and size > floor:
            size = max(floor, size - 0.5)
            self._set_code_size(blocks, size)
        self._code_fit_key = (id(doc), doc.revision(), room)

    def _code_width(self, blocks) -> float:
        layout = self.text.document().documentLayout()
        widest = 0.0
        for b in blocks:
            layout.blockBoundingRect(b)  # lays the block out if it is not yet
            lines = b.layout()
            for i in range(lines.lineCount()):
                widest = max(
                    widest, lines.lineAt(i).naturalTextWidth() + b.blockFormat().leftMargin()
                )
        return widest

    def _set_code_size(self, blocks, size: float) -> None:
        if size == self._code_size:
            return
        self._code_size = size
        fmt = QTextCharFormat()
        fmt.setFontPointSize(size)
        cursor = QTextCursor(self.text.document())
        cursor.beginEditBlock()
        for b in blocks:
            cursor.setPosition(b.position())
            cursor.setPosition(b.position() + b.length() - 1, QTextCursor.MoveMode.KeepAnchor)
            cursor.mergeCharFormat(fmt)
        cursor.endEditBlock()

    def shortcut_rows(self) -> list[tuple[str, str]]:
        """The player's keys, for Help → Keyboard shortcuts."""
        native = QKeySequence.SequenceFormat.NativeText
        prev, nxt = (sc.key().toString(native) for sc in self._shortcuts)
        return [
            (f"<b>{tr('Lessons')}</b>", ""),
            (tr("Previous / next step"), f"{prev} / {nxt}"),
            (tr("Scroll the text, then turn the page"), tr("Page Up / Page Down")),
            (tr("Check a typed answer"), tr("Enter")),
        ]

    def code_font_size(self) -> float | None:
        """The point size the step's formulas are shown at (None: the text has none)."""
        return self._code_size

    def _show_failure(self, path: str) -> None:
        failure = next((f for f in self.failures() if str(f.path) == path), None)
        if failure is None:
            return
        self._flush_work()
        self.lesson = self.step = None
        self.result = None
        self._show_target()
        self.header.setText(
            f"<b style='color:{style.COLORS['error']}'>"
            f"{html.escape(tr('This lesson could not be loaded'))}</b>"
        )
        self.header.show()
        color = style.COLORS["error"]
        lines = "".join(f"<p>{html.escape(str(e))}</p>" for e in failure.errors)
        self.text.setHtml(
            f"<p><b>{html.escape(display_path(failure.path))}</b></p>"
            f"<div style='color:{color}'>{lines}</div>"
        )
        self.exercise_box.hide()
        self._update_nav()

    # ---- the exercise ----

    def check(self) -> CheckResult | None:
        """Check the lab's current work (or the typed answer) against the open exercise;
        None for a text step, an unanswered typed exercise or a detached exercise."""
        step, lab = self.step, self._lab
        if step is None or step.exercise is None:
            return None
        if step.exercise.typed:
            text = self.answer_edit.text()
            return check_step(step, text) if text.strip() else None
        if lab is None or not self._attached:
            return None
        work = lab.lesson_kind.work_of(lab.document)
        return check_step(step, work, view=lab.view_settings())

    def check_answer(self) -> CheckResult | None:
        """Enter or Check in the answer field."""
        if self.step is None or self.step.exercise is None or not self.step.exercise.typed:
            return None
        self._pristine = False
        self._refresh_exercise()
        self._flush_work()
        self._save_work()
        return self.result

    @property
    def is_solved(self) -> bool:
        return bool(self.result and self.result.solved)

    def goal_html(self) -> str:
        step = self.step
        ex = step.exercise
        if ex.typed:
            names = ", ".join(ex.answer.labels)
            return f"<b>{html.escape(tr('Goal:'))}</b> " + html.escape(
                tr("Type the answer ({names}) and press Enter.", names=names)
            )
        if self._lab is not None:
            return self._lab.goal_html(step, self.lang)
        return ""

    def _refresh_exercise(self) -> None:
        step = self.step
        if step is None or step.exercise is None:
            self.exercise_box.hide()
            return
        self.exercise_box.show()
        typed = step.exercise.typed
        self.answer_row.setVisible(typed)
        detached = not typed and not self._attached and self._lab is not None
        self.back_button.setVisible(detached)
        self.solution_button.setToolTip(
            tr(
                "Put the answer into the field (the step is marked as solution shown, not as "
                "solved)"
            )
            if typed
            else tr(
                "Put the solution on the stack (Undo takes it back); the step is marked as "
                "solution shown, not as solved"
            )
        )
        if detached:
            self.result = None
            note = tr(_DETACHED_NOTES.get(self._detached_by, _DETACHED_NOTES["open"]))
            self._set_status("open", f"{self.goal_html()}<br><br><i>{html.escape(note)}</i>")
            self._update_hints()
            return
        try:
            self.result = self.check()
        except Exception as exc:  # the student must never see a traceback for a live check
            self.result = None
            self._set_status("error", html.escape(str(exc)))
            return
        if self.result is None:
            self._set_status("open", self.goal_html())
            self._update_hints()
            return
        if self.result.solved and not self._credit_blocked:
            if self.progress.mark_solved(self.lesson.id, step.index):
                self._update_marks(self.lesson)
                self.solved.emit(self.lesson.id, step.index)
                self._status_bar(tr("Exercise solved: {title}", title=self._step_title(step)))
        self._render_status(step.exercise)
        self._update_hints()

    def _render_status(self, exercise: Exercise) -> None:
        goal = self.goal_html()
        extra = ""
        note = None
        if not exercise.typed and self._lab is not None:
            note = self._lab.lesson_kind.shape_note(self.step, self._lab.document)
        if note is not None:
            extra = f"<br><i>{html.escape(note(self.lang))}</i>"
        if self.result.solved:
            ok = style.COLORS["ok"]
            head = (
                f"<span style='color:{ok}; font-size:{self.font().pointSizeF() * 1.2:.1f}pt;"
                f" font-weight:700'>{DONE_MARK} {html.escape(self.result.message(self.lang))}"
                "</span>"
            )
            if self._credit_blocked:
                head += "<br>" + html.escape(
                    tr("Solved with the shown solution. Reset the step to try it yourself.")
                )
            self._set_status("solved", f"{head}<br>{goal}{extra}")
            return
        if self._pristine and not self._credit_blocked:
            self._set_status("open", f"{goal}{extra}")
            return
        feedback = html.escape(self.result.message(self.lang))
        solution = ""
        if self._credit_blocked:
            if exercise.typed:
                shown = tr("Answer: {answer}", answer=answer_text(exercise.answer, self.lang))
            else:
                shown = tr("Solution: {stack}", stack=exercise.solution)
            solution = "<br>" + html.escape(shown)
        self._set_status("open", f"{goal}<br><br>{feedback}{solution}{extra}")

    def _set_status(self, kind: str, text: str) -> None:
        # Tinted backgrounds with alpha stay legible on the light and the dark palette.
        colors = {
            "solved": (style.COLORS["ok"], "rgba(44, 160, 44, 38)"),
            "open": (self.palette().color(QPalette.ColorRole.Mid).name(), "transparent"),
            "error": (style.COLORS["error"], "rgba(214, 39, 40, 30)"),
        }
        border, background = colors[kind]
        self.status.setProperty("state", kind)
        # The text colour is named too: a label with a style sheet keeps the palette it was
        # polished with, so after Dark → Light its text stayed white on the light tint.
        text_color = self.palette().color(QPalette.ColorRole.WindowText).name()
        sheet = (
            f"QLabel#exerciseStatus {{ border: 1px solid {border}; border-radius: 4px;"
            f" background: {background}; color: {text_color}; padding: 6px; }}"
        )
        # The live check runs on every edit; setting even the same style sheet re-polishes
        # the label and lays out the dock again, so only a change of state restyles it.
        if self.status.styleSheet() != sheet:
            self.status.setStyleSheet(sheet)
        self.status.setText(text)

    def changeEvent(self, event) -> None:  # noqa: N802 - Qt override
        super().changeEvent(event)
        if event.type() == QEvent.Type.PaletteChange and self.status.property("state"):
            # A new theme: the status box is styled again in the new palette's colours.
            self._set_status(self.status.property("state"), self.status.text())

    def _update_hints(self) -> None:
        step = self.step
        hints = step.exercise.hints
        shown = min(self.progress.step(self.lesson.id, step.index).hints, len(hints))
        self.hint_button.setVisible(bool(hints))
        if shown < len(hints):
            self.hint_button.setText(tr("Hint {k} of {n}", k=shown + 1, n=len(hints)))
            self.hint_button.setEnabled(True)
        else:
            self.hint_button.setText(tr("All hints shown"))
            self.hint_button.setEnabled(False)
        self.hint_button.setAccessibleName(self.hint_button.text())
        parts = [f"**{tr('Hint {k}.', k=i + 1)}** {h(self.lang)}" for i, h in enumerate(hints)]
        self.hint_text.setText("\n\n".join(parts[:shown]))
        self.hint_text.setVisible(shown > 0)

    @property
    def hints_shown(self) -> int:
        if self.step is None or self.step.exercise is None:
            return 0
        n = len(self.step.exercise.hints)
        return min(self.progress.step(self.lesson.id, self.step.index).hints, n)

    def reveal_hint(self) -> int:
        """Show the next hint; the number of hints shown."""
        if self.step is None or self.step.exercise is None:
            return 0
        n = self.hints_shown
        if n < len(self.step.exercise.hints):
            self.progress.set_hints(self.lesson.id, self.step.index, n + 1)
        self._update_hints()
        return self.hints_shown

    def show_solution(self) -> None:
        step = self.step
        if step is None or step.exercise is None:
            return
        ex = step.exercise
        if not ex.typed and (self._lab is None or not self._attached):
            return
        self._credit_blocked = True
        self.progress.mark_solution_shown(self.lesson.id, step.index)
        if ex.typed:
            self.answer_edit.setText(answer_text(ex.answer, self.lang))
        else:
            # Undoable; the document's signal checks again.
            label = tr_ctx("undo", "Show solution")
            self._lab.lesson_kind.apply_work(self._lab.document, ex.solution_work, label)
        self._refresh_exercise()
        self._update_marks(self.lesson)
        self._work_timer.start()

    def reset_step(self) -> None:
        """Put the lab back as the step starts, as one undo step. A document the student
        opened since is never overwritten: it is offered for saving and let go first."""
        self._reapply(restore_work=False)

    def back_to_step(self) -> bool:
        """After another document was opened: the step's state and the work saved for it come
        back (the opened document is offered for saving first), as an undo step."""
        return self._reapply(restore_work=True)

    def _reapply(self, *, restore_work: bool) -> bool:
        step = self.step
        if step is None:
            return False
        self._work_timer.stop()
        lab = self._lab
        # A document opened (or started) since is not the step's: it is offered for saving
        # and let go, and the step starts a history of its own, so that no Undo can bring
        # that document's content back as the step's work.
        fresh = lab is not None and not self._attached
        if fresh and not self._leave_document(lab):
            return False
        saved = self.progress.step(self.lesson.id, step.index).work
        built = step.exercise is not None and not step.exercise.typed
        self.answer_edit.clear()
        if lab is not None:
            label = tr_ctx("undo", "Return to the step" if restore_work else "Reset step")
            self._applying = True
            try:
                if fresh:
                    lab.apply_step(step)  # its undo history starts here
                    self._clean_work = None
                    if built and saved and not restore_work:
                        # What Reset step replaces is the work saved for the step: Undo
                        # brings that back.
                        self._apply_work_text(lab, saved, label)
                        lab.undo_stack.clear()
                        self._clean_work = saved
                        lab.apply_step(step, label=label)
                else:
                    lab.apply_step(step, label=label)
                self._owned.add(step.lab)
                if built and saved and restore_work:
                    self._apply_work_text(lab, saved, label)
                self._attach(lab)
            finally:
                self._applying = False
        self._pristine = not (saved and restore_work)
        if saved and restore_work and step.exercise is not None and step.exercise.typed:
            self.answer_edit.setText(saved)
        if restore_work:
            self._credit_blocked = self.progress.step(self.lesson.id, step.index).solution_shown
        else:
            self._credit_blocked = False
            self.progress.set_work(self.lesson.id, step.index, None)
        self._refresh_exercise()
        self._update_nav()
        self._show_target()
        return True

    def _apply_work_text(self, lab, text: str, label: str) -> None:
        kind = lab.lesson_kind
        try:
            kind.apply_work(lab.document, kind.work_from_text(text, self.step), label)
        except ValueError:
            pass  # an old work text the lab no longer accepts: the step's start

    def _flush_work(self) -> None:
        if self._work_timer.isActive():
            self._work_timer.stop()
            self._save_work()

    def _save_work(self) -> None:
        step = self.step
        if step is None or step.exercise is None:
            return
        if step.exercise.typed:
            text = self.answer_edit.text().strip() or None
        else:
            lab = self._lab
            if lab is None or not self._attached:
                return
            kind = lab.lesson_kind
            work = kind.work_of(lab.document)
            text = kind.work_to_text(work) if kind.work_changed(step, work) else None
        self.progress.set_work(self.lesson.id, step.index, text)

    # ---- navigation ----

    def _sequence(self) -> list[tuple[str, int]]:
        return [(lesson.id, s.index) for lesson in self.lessons() for s in lesson.steps]

    def _neighbour(self, delta: int) -> tuple[str, int] | None:
        if self.step is None:
            return None
        seq = self._sequence()
        try:
            i = seq.index((self.lesson.id, self.step.index)) + delta
        except ValueError:
            return None
        return seq[i] if 0 <= i < len(seq) else None

    def next_step(self) -> bool:
        target = self._neighbour(+1)
        if target is None:
            return False
        self.open_step(*target)
        return True

    def previous_step(self) -> bool:
        target = self._neighbour(-1)
        if target is None:
            return False
        self.open_step(*target)
        return True

    def _update_nav(self) -> None:
        self.prev_button.setEnabled(self._neighbour(-1) is not None)
        self.next_button.setEnabled(self._neighbour(+1) is not None)
        self.reset_button.setEnabled(
            self.step is not None and (self._lab is not None or self._is_typed())
        )

    def _is_typed(self) -> bool:
        return self.step is not None and self.step.exercise is not None and self.step.exercise.typed

    def _select_current(self) -> None:
        if self.step is None:
            return
        item = self._items.get(("step", self.lesson.id, self.step.index))
        if item is None:
            return
        self._syncing_tree = True
        try:
            parent = item.parent()
            if parent is not None:
                parent.setExpanded(True)
            self.browser.setCurrentItem(item)
            self.browser.scrollToItem(item)
        finally:
            self._syncing_tree = False

    def _on_item_activated(self, item: QTreeWidgetItem, _column: int = 0) -> None:
        if self._syncing_tree:
            return
        data = item.data(0, ROLE)
        if not data:
            return
        if data[0] == "error":
            self._show_failure(data[1])
        elif data[0] == "lesson":
            item.setExpanded(True)
            lesson = self.find_lesson(data[1])
            if lesson is not None and (self.lesson is None or self.lesson.id != lesson.id):
                self.open_step(lesson.id, self.progress.last_step(lesson.id) or 1)
        elif data[0] == "step":
            if self.step is None or (self.lesson.id, self.step.index) != (data[1], data[2]):
                self.open_step(data[1], data[2])

    def _status_bar(self, text: str) -> None:
        bar = getattr(self.window_, "statusBar", None)
        if callable(bar):
            bar().showMessage(text, 6000)

    # ---- a new language ----

    def resume_from(self, old: QtLessonPlayer) -> None:
        """Take over the step ``old`` had open (the window was rebuilt in another language):
        the lab keeps its document, so nothing is applied again."""
        self.progress = old.progress
        self._owned = set(old._owned)
        self._attached = old._attached
        self._detached_by = old._detached_by
        self._clean_work = old._clean_work
        self._credit_blocked = old._credit_blocked
        if old.lesson is None or old.step is None:
            return
        self.lesson = self.find_lesson(old.lesson.id)
        if self.lesson is None:
            return
        self.step = self.lesson.step(old.step.index)
        self.answer_edit.setText(old.answer_edit.text())
        lab = self._lab_for(self.step)
        self._connect_lab(lab)
        self._show_step_text(lab is not None)
        self._update_marks(self.lesson)
        self._select_current()
        self._refresh_exercise()
        self._update_nav()
        self._show_target()

    # ---- the dock ----

    def on_dock_visibility(self, visible: bool) -> None:
        """A lab without the player shows all its panels; with it, the step's panels."""
        self._shown = bool(visible)
        if self._lab is None or not shiboken6.isValid(self._lab):
            return
        if visible and self.step is not None and self._attached:
            self._lab.set_visible_panels(self.step.state.panels)
        elif not visible:
            self._lab.set_visible_panels(self._lab.info.panels)
        if shiboken6.isValid(self.window_) and self.window_.isVisible():
            self._show_target()  # not while the window closes and takes its views down

    def sizeHint(self) -> QSize:  # noqa: N802 - Qt override
        # The dock's first width: room for the lessons' formula blocks without scrolling.
        return QSize(DOCK_WIDTH, 600)

    def _remember_dock_visible(self, visible: bool) -> None:
        if not shiboken6.isValid(self.window_) or not self.window_.isVisible():
            return  # hidden while the window is built or closed: not the student's choice
        from widgets.application import settings

        settings().setValue(_VISIBLE_KEY, bool(visible))

    def closeEvent(self, event) -> None:  # noqa: N802 - Qt override
        self._flush_work()
        super().closeEvent(event)


# ---- installing into the main window ----------------------------------------------------------

DOCK_WIDTH = 440
_VISIBLE_KEY = "lessons/dock_visible"


def lesson_player(window) -> QtLessonPlayer | None:
    """The player installed in ``window``'s lesson dock, if any."""
    dock = getattr(window, "lesson_dock", None)
    widget = dock.widget() if dock is not None else None
    return widget if isinstance(widget, QtLessonPlayer) else None


def install_lesson_player(
    window,
    *,
    restore: bool = True,
    show: bool | None = None,
    lessons_dir=None,
    progress_dir=None,
) -> QtLessonPlayer:
    """Put a lesson player into ``window.lesson_dock`` (idempotent) and return it.

    ``restore`` reopens the step the student had open last time (applying its lab state, so
    call it before applying ``--stack``/``--open``); ``show=None`` keeps the dock as the
    student left it (shown the first time).
    """
    player = lesson_player(window)
    if player is not None and player.lang != i18n.language():
        # The window changed its language: a player in the new one takes over the step.
        old = player
        player = QtLessonPlayer(window, entries=old.entries, progress_dir=None)
        player.resume_from(old)
        _put_in_dock(window, player)
        old._flush_work()
        old.setParent(None)
        old.deleteLater()
    if player is not None and (lessons_dir is not None or progress_dir is not None):
        # Asked for other lessons or another progress file (tests, a teacher's folder):
        # replace the player the window was built with.
        window.lesson_dock.setWidget(None)
        player.deleteLater()
        player = None
    if player is None:
        player = QtLessonPlayer(window, lessons_dir=lessons_dir, progress_dir=progress_dir)
        _put_in_dock(window, player)
    if show is None:
        from widgets.application import settings

        show = settings().value(_VISIBLE_KEY, True, type=bool)
    window.lesson_dock.setVisible(bool(show))
    if restore:
        player.restore()
    return player


def _put_in_dock(window, player: QtLessonPlayer) -> None:
    dock = window.lesson_dock
    dock.setWidget(player)
    dock.setMinimumWidth(320)
    action = dock.toggleViewAction()
    action.toggled.connect(player.on_dock_visibility)
    action.toggled.connect(player._remember_dock_visible)
    from PySide6.QtWidgets import QApplication

    app = QApplication.instance()
    if app is not None:
        app.aboutToQuit.connect(player._flush_work)


__all__ = ["QtLessonPlayer", "install_lesson_player", "lesson_player"]
