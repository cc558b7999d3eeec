"""What a loaded lesson is: lessons, steps, exercises, results of a check, errors.

A step's ``state`` and an exercise's ``goal`` and ``solution`` belong to the step's lab: their
types are the lab's lesson kind's (``state.lessons.kinds``). Everything else here is the same
for every lab.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from state import i18n
from state.i18n import N_

LANGUAGES = ("cs", "en")
LANGUAGE_NAMES = {"cs": "Czech", "en": "English"}
DEFAULT_TOLERANCE = 1e-6

# The messages every checker can give; a lab's kind adds the situations it recognises.
COMMON_FEEDBACK_KEYS = ("solved", "not_yet")


@dataclass(frozen=True)
class LocalizedText:
    """A text in both languages; ``text("cs")`` picks one (unknown languages get English)."""

    cs: str
    en: str

    def __call__(self, lang: str) -> str:
        return self.cs if lang == "cs" else self.en

    def get(self, lang: str) -> str:
        return self(lang)


def translated(msgid: str, /, **fields) -> LocalizedText:
    """A text of the code (an English literal, its Czech in the catalogue) in both languages
    at once, as the lessons' own texts are: a check result is shown in the lesson's language,
    whatever the interface's."""
    return LocalizedText(*(i18n.tr_lang(lang, msgid, **_fields(fields, lang)) for lang in _CS_EN))


def translated_n(singular: str, plural: str, n: int, /, **fields) -> LocalizedText:
    """``translated`` with the form for the count ``n`` (``i18n.tr_n``)."""
    return LocalizedText(
        *(i18n.tr_n_lang(lang, singular, plural, n, **_fields(fields, lang)) for lang in _CS_EN)
    )


_CS_EN = ("cs", "en")  # LocalizedText's order


def _fields(fields: dict, lang: str) -> dict:
    # A field may be a message itself (a notation error's text): it is put into each language.
    return {k: i18n.localized_field(v, lang) for k, v in fields.items()}


# The lecture's chapters (their titles are translated where shown: chapter_title).
CHAPTERS: dict[int, str] = {
    1: N_("Introduction"),
    2: N_("Geometric transformations in 2D"),
    3: N_("Transformations in 3D"),
    4: N_("Introduction to quaternions"),
}


def chapter_title(chapter: int) -> LocalizedText:
    return translated(CHAPTERS[chapter])


@dataclass(frozen=True)
class Feedback:
    when: str
    text: LocalizedText


@dataclass(frozen=True)
class Answer:
    """A typed answer ("predict A′ before you build the stack"): what the student must type.

    ``kind`` is "points", "numbers" or "quaternion"; ``values`` the expected values (rows of
    coordinates, numbers, or one signed (w, x, y, z)); ``labels`` name each entry for the
    form ("A′", "multiplications").
    """

    kind: str
    values: tuple[tuple[float, ...], ...]
    labels: tuple[str, ...]

    @property
    def dim(self) -> int:
        return len(self.values[0]) if self.values else 0


@dataclass(frozen=True)
class Exercise:
    """An exercise of a step. ``goal``, ``solution_work`` are the lab's (None for a typed
    ``answer``); ``solution`` is the solution as an author wrote it."""

    goal: Any
    tolerance: float
    hints: tuple[LocalizedText, ...]
    solution: str
    solution_work: Any
    feedback: tuple[Feedback, ...]
    answer: Answer | None = None

    def feedback_for(self, key: str) -> LocalizedText | None:
        for fb in self.feedback:
            if fb.when == key:
                return fb.text
        return None

    @property
    def solution_stack(self):
        """The solution of a workbench exercise (a ``Stack``)."""
        return self.solution_work

    @property
    def typed(self) -> bool:
        return self.answer is not None


@dataclass(frozen=True)
class Step:
    index: int  # 1-based, as shown to students and in error messages
    lab: str
    title: LocalizedText | None
    text: LocalizedText
    state: Any  # the lab's step state; every kind's has ``panels``
    exercise: Exercise | None

    @property
    def dim(self) -> int | None:
        from state.labs import lab_info

        return lab_info(self.lab).dim

    @property
    def kind(self):
        """The lesson kind of the step's lab."""
        from state.labs import lab_info

        return lab_info(self.lab).lesson_kind


@dataclass(frozen=True)
class Lesson:
    path: Path
    schema_version: int
    id: str
    order: int
    chapter: int
    title: LocalizedText
    summary: LocalizedText
    steps: tuple[Step, ...]

    @property
    def exercises(self) -> tuple[Step, ...]:
        return tuple(s for s in self.steps if s.exercise is not None)

    def step(self, number: int) -> Step:
        """The step with 1-based ``number``."""
        if not 1 <= number <= len(self.steps):
            raise IndexError(f"lesson {self.id} has steps 1 to {len(self.steps)}, not {number}")
        return self.steps[number - 1]


# ---- errors ---------------------------------------------------------------------------------


class LessonError(ValueError):
    """One problem in a lesson file.

    ``step`` is 1-based (None for the lesson's own keys); ``key`` is the path inside the step
    ("exercise.goal.points") or inside the file when there is no step ("title.cs"); list
    items are numbered from 1 like steps. ``line``/``column`` come with TOML syntax errors.
    ``problems`` holds every problem found in the same file, this one first.
    """

    def __init__(
        self,
        file: str | Path,
        step: int | None,
        key: str | None,
        message: str,
        *,
        line: int | None = None,
        column: int | None = None,
    ) -> None:
        self.file = str(file)
        self.step = step
        self.key = key
        self.message = message
        self.line = line
        self.column = column
        self.problems: tuple[LessonError, ...] = (self,)
        super().__init__(str(self))

    @property
    def path(self) -> str | None:
        """The key path from the top of the file: ``steps[3].exercise.goal.points``."""
        if self.step is None:
            return self.key
        return f"steps[{self.step}]" + (f".{self.key}" if self.key else "")

    def __str__(self) -> str:
        parts = [self.file]
        if self.line is not None:
            parts.append(f"line {self.line}" + (f", column {self.column}" if self.column else ""))
        if self.step is not None:
            parts.append(f"step {self.step}")
        if self.key:
            parts.append(self.key)
        return ": ".join(parts + [self.message])

    def __reduce__(self):
        return (
            _rebuild_error,
            (self.file, self.step, self.key, self.message, self.line, self.column),
        )


def _rebuild_error(file, step, key, message, line, column) -> LessonError:
    return LessonError(file, step, key, message, line=line, column=column)


class WorkError(ValueError):
    """A student's work that cannot be read: a typed stack that does not parse, a saved
    document section that is damaged. ``text`` says why in both languages, so ``grade`` and
    the player word it like the rest of the feedback; ``str()`` is the English."""

    def __init__(self, text: LocalizedText) -> None:
        super().__init__(text.en)
        self.text = text

    def localized(self, lang: str) -> str:
        return self.text(lang)


@dataclass(frozen=True)
class LessonLoadFailure:
    """A lesson file that could not be loaded, shown in the browser as an error entry."""

    path: Path
    errors: tuple[LessonError, ...]
    id: str | None = None  # whatever could be read, so the entry sits in the right place
    order: int | None = None
    title: LocalizedText | None = None

    @property
    def message(self) -> str:
        return "\n".join(str(e) for e in self.errors)


def display_path(path: str | Path) -> str:
    """The path as an author would type it: relative to the working directory when inside it."""
    p = Path(path)
    try:
        return str(p.resolve().relative_to(Path.cwd().resolve()))
    except (ValueError, OSError):
        return str(p)


# ---- results of a check ---------------------------------------------------------------------


@dataclass(frozen=True)
class Message:
    key: str  # one of the kind's feedback keys
    text: LocalizedText

    def __call__(self, lang: str) -> str:
        return self.text(lang)


@dataclass(frozen=True)
class GoalDetail:
    """One part of the goal: ``name`` is "matrix", "points", "orientation", "max_blocks",
    "kinds", "answer", ...; ``distance`` is the largest miss for the geometric parts (0 when
    met), the number of blocks for max_blocks and the number of forbidden blocks for kinds."""

    name: str
    passed: bool
    distance: float
    limit: float

    def describe(self) -> str:
        if self.name == "max_blocks":
            return f"max_blocks: {int(self.distance)} blocks, at most {int(self.limit)} allowed"
        if self.name == "kinds":
            return f"kinds: {int(self.distance)} block(s) of a kind not allowed"
        return f"{self.name}: off by {self.distance:.6g} (tolerance {self.limit:g})"


@dataclass(frozen=True)
class CheckResult:
    solved: bool
    key: str  # the main message's key
    messages: tuple[Message, ...]  # the main message first
    details: tuple[GoalDetail, ...]

    def message(self, lang: str) -> str:
        return " ".join(m(lang) for m in self.messages)


def message(exercise: Exercise, key: str, cs: str, en: str) -> Message:
    """The message for ``key``: the author's own text when the exercise has one."""
    custom = exercise.feedback_for(key)
    if custom is not None:
        return Message(key, custom)
    return Message(key, LocalizedText(cs, en))


def solved_message(exercise: Exercise) -> Message:
    text = translated("Solved!")
    return message(exercise, "solved", text.cs, text.en)
