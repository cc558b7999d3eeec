"""The lesson kind: what a lab contributes to lesson files, checking, progress and grading.

A lab's lesson kind reads the lab's part of a step (``[steps.state]``, ``[steps.exercise.goal]``
and the exercise's ``solution``), strictly and with messages that name file, step and key;
puts a step's state into the lab's document; says what the student's *work* is (a stack, an
orientation, a quaternion); checks work against a goal with feedback; and writes work as text
(progress, ``grade --answer``). Everything generic (titles, texts, hints, typed answers,
feedback overrides, tolerances) is read by ``state.lessons.loader``.

Work values are plain immutable data, so checking needs no document: ``check-lessons`` and
``grade`` check without a window.
"""

from __future__ import annotations

from typing import Any

from state.lessons.model import CheckResult, Exercise, LocalizedText, Step
from state.lessons.reader import Reader


class LessonKind:
    """Base of every lab's lesson kind; a subclass overrides everything that raises."""

    lab_id: str = ""
    # Keys allowed in [steps.state] and [steps.exercise.goal]; unknown ones are rejected.
    state_keys: tuple[str, ...] = ("panels",)
    goal_keys: tuple[str, ...] = ()
    # What `when` may say in [[steps.exercise.feedback]]: the situations this kind's checker
    # recognises (an author rewords them; only the checker can detect them).
    feedback_keys: tuple[str, ...] = ("solved", "not_yet")
    # Whether an exercise of this kind needs the "stack" panel, and similar needs, say the
    # panels an exercise cannot do without.
    exercise_panels: tuple[str, ...] = ()
    # How the solution is written, for the message when it is missing or wrong.
    solution_hint: str = "the solution"
    # The key path check-lessons names when a step's start already solves its exercise.
    initial_key: str = "state"

    # ---- reading (raise state.lessons.reader.Invalid after reporting with r.error) ----

    def read_state(self, raw: dict, r: Reader, step: int, panels: tuple[str, ...]) -> Any:
        raise NotImplementedError

    def read_goal(self, raw: dict, state: Any, r: Reader, step: int) -> Any:
        raise NotImplementedError

    def read_solution(self, value: Any, state: Any, r: Reader, step: int) -> tuple[str, Any]:
        """(the solution's text, its work)."""
        raise NotImplementedError

    # ---- checking ----

    def check(self, step: Step, work: Any, *, view: Any = None) -> CheckResult:
        """Does ``work`` meet the goal of ``step``'s exercise? ``view`` is the lab's view
        settings where they change only the wording (row or column vectors)."""
        raise NotImplementedError

    def initial_work(self, state: Any) -> Any:
        """The work a student starts from (check-lessons: no exercise may be solved by it)."""
        raise NotImplementedError

    def goal_text(self, step: Step, lang: str) -> str:
        """The goal in one or two plain lines (the player, hand-outs, grade)."""
        return ""

    # ---- the document ----

    def apply_state(self, document: Any, state: Any, *, label: str | None = None) -> None:
        """Put ``state`` into ``document`` through its intents; the undo stack is cleared,
        or with a ``label`` the whole change is one undo step (Reset step)."""
        raise NotImplementedError

    def apply_work(self, document: Any, work: Any, label: str) -> None:
        """Put ``work`` into ``document`` as one undo step labelled ``label``."""
        raise NotImplementedError

    def work_of(self, document: Any) -> Any:
        raise NotImplementedError

    def work_changed(self, step: Step, work: Any) -> bool:
        """Whether ``work`` is the student's own (worth saving), not the step's start."""
        return self.work_to_text(work) != self.work_to_text(self.initial_work(step.state))

    def work_to_text(self, work: Any) -> str:
        raise NotImplementedError

    def work_from_text(self, text: str, step: Step) -> Any:
        """Raises ValueError with a readable message (a ``WorkError`` says it in both
        languages)."""
        raise NotImplementedError

    def work_from_document_dict(self, data: dict, step: Step) -> Any:
        """The work in a saved file's document section (``grade``): the section is loaded into
        a fresh document, as File → Open would, so a file the app cannot open fails here too.
        Raises ``state.files.FileFormatError`` (a ValueError) saying what is wrong."""
        from state.files import load_document

        document = self.new_document()
        load_document(document, data, undoable=False)
        return self.work_of(document)

    def new_document(self) -> Any:
        from state.labs import lab_info

        return lab_info(self.lab_id).new_document()

    def shape_note(self, step: Step, document: Any) -> LocalizedText | None:
        """A note when the document differs from the step in a way the check ignores."""
        return None


def default_exercise_needs(kind: LessonKind, exercise: Exercise) -> tuple[str, ...]:
    return () if exercise.typed else kind.exercise_panels
