"""Loading lesson files: the schema, strict loading, and check-lessons' checks.

A lesson is one TOML file in ``lessons/`` (the authors' guide is ``lessons/README.md``).
Lesson files are data: strings in them are parsed by the stack notation and by the safe
expression evaluator of ``state.notation``, never executed.

Loading is strict in the manner of npe2's manifests: every key is known, every value has the
right type, every text exists in Czech and English, and every error names the file, the step
and the key path and says how to fix it. The lab of each step (``lab = "workbench2d"``) reads
its own part through its lesson kind. ``load_lessons`` never lets one bad file stop the
others: a bad file becomes a :class:`LessonLoadFailure` entry that the browser shows.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from state import labs
from state.lessons.answers import FEEDBACK_KEYS as ANSWER_FEEDBACK_KEYS
from state.lessons.answers import read_answer
from state.lessons.model import (
    CHAPTERS,
    DEFAULT_TOLERANCE,
    LANGUAGES,
    Exercise,
    Feedback,
    Lesson,
    LessonError,
    LessonLoadFailure,
    LocalizedText,
    Step,
    display_path,
)
from state.lessons.reader import (
    Invalid,
    Reader,
    read_toml,
    type_name,
)

SCHEMA_VERSION = 1
SHIPPED_LESSONS_DIR = Path(__file__).resolve().parents[2] / "lessons"

_ID_RE = re.compile(r"^[a-z0-9]+(?:-[a-z0-9]+)*$")
TOP_KEYS = ("schema_version", "id", "order", "chapter", "title", "summary", "steps")
STEP_KEYS = ("lab", "title", "text", "state", "exercise")
EXERCISE_KEYS = ("goal", "answer", "tolerance", "hints", "solution", "feedback")


def load_lesson(path: str | Path) -> Lesson:
    """Load and validate one lesson file; raise :class:`LessonError` (with all problems)."""
    lesson, errors, _partial = _load(Path(path))
    if errors:
        first = errors[0]
        first.problems = tuple(errors)
        raise first
    assert lesson is not None
    return lesson


def _load(path: Path) -> tuple[Lesson | None, list[LessonError], dict]:
    reader = Reader(display_path(path))
    data = read_toml(path, reader)
    if data is None:
        return None, reader.errors, {}
    lesson = _lesson(path, data, reader)
    partial = _partial_info(data)
    return (None if reader.errors else lesson), reader.errors, partial


def _partial_info(data: dict) -> dict:
    info: dict[str, Any] = {}
    if isinstance(data.get("id"), str):
        info["id"] = data["id"]
    order = data.get("order")
    if isinstance(order, int) and not isinstance(order, bool):
        info["order"] = order
    title = data.get("title")
    if isinstance(title, dict) and all(isinstance(title.get(k), str) for k in LANGUAGES):
        info["title"] = LocalizedText(title["cs"], title["en"])
    return info


def _lesson(path: Path, data: dict, r: Reader) -> Lesson | None:
    values: dict[str, Any] = {}

    def field(key, fn):
        if key in data:
            try:
                values[key] = fn(data[key])
            except Invalid:
                pass

    if "schema_version" in data:
        try:
            values["schema_version"] = _schema_version(data["schema_version"], r)
        except Invalid:
            # Another version's keys mean other things: checking them against this schema
            # would only bury the one message that matters.
            return None
    r.keys(data, TOP_KEYS, TOP_KEYS, None, "", "the lesson (top level)")
    field("id", lambda v: _lesson_id(v, r))
    field("order", lambda v: r.integer(v, None, "order", "its position in the course, e.g. 30", 0))
    field(
        "chapter",
        lambda v: r.integer(
            v,
            None,
            "chapter",
            "the lecture's chapter: 1 introduction, 2 2D, 3 3D, 4 quaternions",
            1,
            max(CHAPTERS),
        ),
    )
    field("title", lambda v: r.localized(v, None, "title", "title"))
    field("summary", lambda v: r.localized(v, None, "summary", "summary"))
    steps: list[Step] = []
    if "steps" in data:
        raw_steps = data["steps"]
        if not isinstance(raw_steps, list) or not all(isinstance(s, dict) for s in raw_steps):
            r.error(
                None,
                "steps",
                f"must be an array of tables, got {type_name(raw_steps)}; start each step "
                "with a [[steps]] header",
            )
        elif not raw_steps:
            r.error(None, "steps", "the lesson has no steps; add at least one [[steps]]")
        else:
            for i, raw in enumerate(raw_steps, 1):
                step = _step(i, raw, r)
                if step is not None:
                    steps.append(step)
    if r.errors:
        return None
    return Lesson(
        path=path,
        schema_version=values["schema_version"],
        id=values["id"],
        order=values["order"],
        chapter=values["chapter"],
        title=values["title"],
        summary=values["summary"],
        steps=tuple(steps),
    )


def _schema_version(value, r: Reader) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise r.error(
            None,
            "schema_version",
            f"must be the integer {SCHEMA_VERSION}, got {type_name(value)}; "
            f"write schema_version = {SCHEMA_VERSION}",
        )
    if value != SCHEMA_VERSION:
        newer = " (written for a newer TransformLab: update the app)" if value > 1 else ""
        raise r.error(
            None,
            "schema_version",
            f"unsupported schema_version {value}{newer}; this TransformLab reads "
            f"schema_version = {SCHEMA_VERSION}",
        )
    return value


def _lesson_id(value, r: Reader) -> str:
    text = r.string(value, None, "id", 'a kebab-case name such as "composing-transformations"')
    if not _ID_RE.match(text):
        suggestion = re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-") or "my-lesson"
        raise r.error(
            None,
            "id",
            f'"{text}" is not kebab-case (lower-case letters, digits and single hyphens); '
            f'use e.g. "{suggestion}"',
        )
    return text


def _step(index: int, raw: dict, r: Reader) -> Step | None:
    before = len(r.errors)
    r.keys(raw, STEP_KEYS, ("lab", "text"), index, "", "a step")
    lab = title = text = state = exercise = None
    if "lab" in raw:
        try:
            lab = r.choice(raw["lab"], index, "lab", labs.lab_ids())
        except Invalid:
            pass
    if "title" in raw:
        try:
            title = r.localized(raw["title"], index, "title", "step title")
        except Invalid:
            pass
    if "text" in raw:
        try:
            text = r.localized(raw["text"], index, "text", "step text")
        except Invalid:
            pass
    if lab is not None:
        info = labs.lab_info(lab)
        kind = info.lesson_kind
        try:
            state = _state(index, raw.get("state", {}), info, r)
        except Invalid:
            pass
        if "exercise" in raw and state is not None:
            try:
                exercise = _exercise(index, raw["exercise"], info, state, r)
            except Invalid:
                pass
        del kind
    if len(r.errors) > before or lab is None or text is None or state is None:
        return None
    return Step(index, lab, title, text, state, exercise)


def _state(index: int, raw, info, r: Reader):
    raw = r.table(raw, index, "state", "the lab's initial state", "[steps.state]")
    before = len(r.errors)
    kind = info.lesson_kind
    r.keys(raw, kind.state_keys, (), index, "state", "[steps.state]")
    if len(r.errors) > before:
        # Read what is known anyway, so that every problem is reported in one pass.
        raw = {k: v for k, v in raw.items() if k in kind.state_keys}
    state = kind.read_state(raw, r, index, info.panels)
    if len(r.errors) > before:
        raise Invalid()
    return state


def _exercise(index: int, raw, info, state, r: Reader) -> Exercise:
    kind = info.lesson_kind
    raw = r.table(raw, index, "exercise", "an exercise", "[steps.exercise]")
    before = len(r.errors)
    typed = "answer" in raw
    required = () if typed else ("goal", "solution")
    r.keys(raw, EXERCISE_KEYS, required, index, "exercise", "[steps.exercise]")
    goal = solution = answer = None
    hints: tuple = ()
    feedback: tuple = ()
    if typed:
        for key in ("goal", "solution"):
            if key in raw:
                r.error(
                    index,
                    f"exercise.{key}",
                    "an exercise with a typed `answer` has no `"
                    + key
                    + "`: the answer is what the student types (put the stack to build in the "
                    "next step)",
                )
        try:
            answer = read_answer(raw["answer"], r, index, info.dim)
        except Invalid:
            pass
    if "goal" in raw and not typed:
        try:
            goal = _kind_goal(index, raw["goal"], kind, state, r)
        except Invalid:
            pass
    tolerance = DEFAULT_TOLERANCE
    if "tolerance" in raw:
        try:
            tolerance = r.number(
                raw["tolerance"],
                index,
                "exercise.tolerance",
                "how far a result may be off, e.g. 1e-6",
            )
            if not 0 < tolerance <= 0.5:
                r.error(
                    index, "exercise.tolerance", f"must be above 0 and at most 0.5, got {tolerance}"
                )
        except Invalid:
            pass
    if "hints" in raw:
        try:
            hints = _hints(index, raw["hints"], r)
        except Invalid:
            pass
    if "solution" in raw and not typed:
        try:
            solution = kind.read_solution(raw["solution"], state, r, index)
        except Invalid:
            pass
    if "feedback" in raw:
        keys = ANSWER_FEEDBACK_KEYS if typed else kind.feedback_keys
        try:
            feedback = _feedback(index, raw["feedback"], r, keys)
        except Invalid:
            pass
    if not typed:
        for panel in kind.exercise_panels:
            if panel not in state.panels:
                r.error(
                    index,
                    "state.panels",
                    f'an exercise step needs the "{panel}" panel so the student can work on it; '
                    f'add "{panel}" to `panels`',
                )
    if len(r.errors) > before:
        raise Invalid()
    if typed:
        if answer is None:
            raise Invalid()
        return Exercise(
            goal=None,
            tolerance=tolerance,
            hints=hints,
            solution="",
            solution_work=None,
            feedback=feedback,
            answer=answer,
        )
    if goal is None or solution is None:
        raise Invalid()
    return Exercise(
        goal=goal,
        tolerance=tolerance,
        hints=hints,
        solution=solution[0],
        solution_work=solution[1],
        feedback=feedback,
    )


def _kind_goal(index: int, raw, kind, state, r: Reader):
    key = "exercise.goal"
    raw = r.table(raw, index, key, "what the work must achieve", "[steps.exercise.goal]")
    before = len(r.errors)
    # As for [steps.state]: the kind lists its keys, the loader rejects the others, so no
    # kind can forget to (a typo would otherwise reach the kind as a missing key).
    r.keys(raw, kind.goal_keys, (), index, key, "[steps.exercise.goal]")
    if len(r.errors) > before:
        raw = {k: v for k, v in raw.items() if k in kind.goal_keys}
    goal = kind.read_goal(raw, state, r, index)
    if len(r.errors) > before:
        raise Invalid()
    return goal


def _hints(index, value, r: Reader):
    key = "exercise.hints"
    if not isinstance(value, list) or not all(isinstance(h, dict) for h in value):
        raise r.error(
            index,
            key,
            f"must be an array of tables, got {type_name(value)}; write each hint as "
            '[[steps.exercise.hints]] with cs = "…" and en = "…"',
        )
    out, ok = [], True
    for i, h in enumerate(value, 1):
        try:
            out.append(r.localized(h, index, f"{key}[{i}]", "hint"))
        except Invalid:
            ok = False
    if not ok:
        raise Invalid()
    return tuple(out)


def _feedback(index, value, r: Reader, keys):
    key = "exercise.feedback"
    if not isinstance(value, list) or not all(isinstance(h, dict) for h in value):
        raise r.error(
            index,
            key,
            f"must be an array of tables, got {type_name(value)}; write each as "
            '[[steps.exercise.feedback]] with when = "wrong_order", cs = "…" and en = "…"',
        )
    out, ok, seen = [], True, set()
    for i, fb in enumerate(value, 1):
        item = f"{key}[{i}]"
        n = len(r.errors)
        r.keys(fb, ("when", "cs", "en"), ("when",), index, item, "a feedback entry")
        when = None
        if "when" in fb:
            try:
                when = r.choice(fb["when"], index, f"{item}.when", tuple(keys))
            except Invalid:
                pass
        if when is not None and when in seen:
            r.error(
                index,
                f"{item}.when",
                f'"{when}" already has feedback; merge the two entries into one',
            )
        seen.add(when)
        texts = {k: fb[k] for k in LANGUAGES if k in fb}
        try:
            text = r.localized(texts, index, item, "feedback")
        except Invalid:
            text = None
        if len(r.errors) > n or when is None or text is None:
            ok = False
            continue
        out.append(Feedback(when, text))
    if not ok:
        raise Invalid()
    return tuple(out)


def load_lessons(
    directory: str | Path | None = None, *, verify: bool = False
) -> list[Lesson | LessonLoadFailure]:
    """Every ``*.toml`` in ``directory`` (default: the shipped lessons), sorted by order.

    A bad file becomes a :class:`LessonLoadFailure`; it never stops the others. A lesson
    whose id is already taken by an earlier file (by file name) fails too. With
    ``verify=True`` the problems of :func:`check_lesson` also turn a lesson into a failure.
    """
    directory = SHIPPED_LESSONS_DIR if directory is None else Path(directory)
    return load_lesson_files(sorted(Path(directory).glob("*.toml")), verify=verify)


def load_lesson_files(
    paths: Iterable[str | Path], *, verify: bool = False
) -> list[Lesson | LessonLoadFailure]:
    out: list[Lesson | LessonLoadFailure] = []
    seen: dict[str, str] = {}
    for path in paths:
        path = Path(path)
        lesson, errors, partial = _load(path)
        if lesson is not None:
            if lesson.id in seen:
                errors = [
                    LessonError(
                        display_path(path),
                        None,
                        "id",
                        f'the id "{lesson.id}" is already used by {seen[lesson.id]}; give this '
                        "lesson another id (and name its file after it)",
                    )
                ]
            elif verify:
                errors = check_lesson(lesson)
        if errors:
            for e in errors:
                e.problems = tuple(errors)
            out.append(LessonLoadFailure(path, tuple(errors), **partial))
            continue
        assert lesson is not None
        seen[lesson.id] = display_path(path)
        out.append(lesson)
    out.sort(key=_sort_key)
    return out


def _sort_key(entry: Lesson | LessonLoadFailure):
    order = entry.order if entry.order is not None else math.inf
    return (order, entry.path.name)


class LessonNotFound(LookupError):
    """A lesson named on the command line that is neither a lesson file nor a shipped id."""


def find_lessons(names: Iterable[str], directory: str | Path | None = None) -> list[Lesson]:
    """The lessons a command line names, in order and each once: a lesson file's path, or the
    id of a lesson in ``directory`` (default: the shipped lessons). A file that does not load
    raises its :class:`LessonError`; a name that is neither raises :class:`LessonNotFound`
    with a one-line message that lists the ids there are."""
    shipped: list[Lesson | LessonLoadFailure] | None = None
    chosen: list[Lesson] = []
    seen: set[str] = set()
    for name in names:
        path = Path(name)
        if path.is_file() or name.endswith(".toml") or os.sep in name or "/" in name:
            if path.is_dir():
                raise LessonNotFound(f"{name}: is a folder, not a lesson file")
            if not path.is_file():
                raise LessonNotFound(f"{name}: no such lesson file")
            lesson = load_lesson(path)
        else:
            if shipped is None:
                shipped = load_lessons(directory)
            lesson = next((e for e in shipped if isinstance(e, Lesson) and e.id == name), None)
            if lesson is None:
                failed = next(
                    (e for e in shipped if isinstance(e, LessonLoadFailure) and e.id == name),
                    None,
                )
                if failed is not None:
                    raise failed.errors[0]
                known = ", ".join(e.id for e in shipped if isinstance(e, Lesson))
                raise LessonNotFound(f"unknown lesson {name!r}; the shipped lessons are: {known}")
        if lesson.id not in seen:
            seen.add(lesson.id)
            chosen.append(lesson)
    return chosen


def check_lesson(lesson: Lesson) -> list[LessonError]:
    """What ``check-lessons`` adds to loading: every solution solves its exercise and no
    exercise is solved before the student has done anything."""
    from state.lessons.answers import answer_text
    from state.lessons.checking import check_step

    problems = []
    file = display_path(lesson.path)
    for step in lesson.steps:
        ex = step.exercise
        if ex is None:
            continue
        if ex.typed:
            # The answer, typed as a student would in either language, must be accepted.
            for lang in LANGUAGES:
                typed = answer_text(ex.answer, lang)
                result = check_step(step, typed)
                if not result.solved:
                    problems.append(
                        LessonError(
                            file,
                            step.index,
                            "exercise.answer",
                            f"the answer typed as {typed!r} is not accepted "
                            f'("{result.message("en")}"); check the values and the tolerance',
                        )
                    )
            continue
        result = check_step(step, ex.solution_work)
        if not result.solved:
            failed = "; ".join(d.describe() for d in result.details if not d.passed)
            problems.append(
                LessonError(
                    file,
                    step.index,
                    "exercise.solution",
                    f"{ex.solution!r} does not solve the exercise ({failed}; the student "
                    f'would be told "{result.message("en")}"); fix the solution or the goal',
                )
            )
        start = step.kind.initial_work(step.state)
        initial = check_step(step, start)
        if initial.solved:
            problems.append(
                LessonError(
                    file,
                    step.index,
                    step.kind.initial_key,
                    f"the step's initial state ({step.kind.work_to_text(start)!r}) already "
                    "solves the exercise; start from a state that does not meet the goal",
                )
            )
    return problems
