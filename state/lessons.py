"""Lesson files: the schema, strict loading and the exercise checker (no Qt).

A lesson is one TOML file in ``lessons/`` (the authors' guide is ``lessons/README.md``).
Lesson files are data: strings in them are parsed by the stack notation and by the safe
expression evaluator of ``state.notation``, never executed.

Loading is strict in the manner of npe2's manifests: every key is known, every value has the
right type, every text exists in Czech and English, and every error names the file, the step
and the key path and says how to fix it. ``load_lessons`` never lets one bad file stop the
others: a bad file becomes a :class:`LessonLoadFailure` entry that the browser shows.

Checking (``check_exercise``) compares the student's stack with the goal and, when it is not
met, explains the near miss in terms of order, direction and centre. The explanations are
computed from the goal itself, so they work for any exercise an author writes; an author can
still replace the text of any of them with ``[[steps.exercise.feedback]]``.
"""

from __future__ import annotations

import difflib
import itertools
import math
import re
import tomllib
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from state.notation import KINDS, NotationError, Stack, evaluate_expression, kind_noun, parse_stack
from state.shapes import SHAPES

SCHEMA_VERSION = 1
LANGUAGES = ("cs", "en")
LANGUAGE_NAMES = {"cs": "Czech", "en": "English"}
SHIPPED_LESSONS_DIR = Path(__file__).resolve().parent.parent / "lessons"

CONVENTIONS = ("column", "row")
READINGS = ("fixed", "moving")
ANGLE_UNITS = ("deg", "rad")
PANELS = ("canvas", "stack", "palette", "matrix", "analysis")
DEFAULT_PANELS = PANELS
DEFAULT_TOLERANCE = 1e-6
POINT_SOURCES = ("shape", "points")

# The vocabulary of `when` in [[steps.exercise.feedback]]: one key per message the checker
# can give. Authors override the generic text of a key; they cannot invent new situations,
# because only the checker knows how to recognise them.
FEEDBACK_KEYS = (
    "solved",
    "empty",
    "wrong_order",
    "wrong_direction",
    "inverse",
    "wrong_centre",
    "wrong_position",
    "too_many_blocks",
    "forbidden_kind",
    "not_yet",
)

# Permutations grow as n!; beyond this many blocks the order diagnosis is skipped so that the
# live check while the student drags a slider stays instant (6! = 720 reorderings take about
# 20 ms; 7! would take seven times as long).
MAX_PERMUTED_BLOCKS = 6
ROTATION_KINDS = ("R", "Rx", "Ry", "Rz")


@dataclass(frozen=True)
class LabSpec:
    """A lab a step can open. Later issues add their labs with :func:`register_lab`."""

    name: str
    dim: int
    title_en: str
    title_cs: str


LABS: dict[str, LabSpec] = {
    "workbench2d": LabSpec("workbench2d", 2, "2D workbench", "2D pracovní plocha"),
}


def register_lab(spec: LabSpec) -> None:
    LABS[spec.name] = spec


# ---- the data -------------------------------------------------------------------------------


@dataclass(frozen=True)
class LocalizedText:
    """A text in both languages; ``text("cs")`` picks one (unknown languages get English)."""

    cs: str
    en: str

    def __call__(self, lang: str) -> str:
        return self.cs if lang == "cs" else self.en

    def get(self, lang: str) -> str:
        return self(lang)


CHAPTERS: dict[int, LocalizedText] = {
    1: LocalizedText("Úvod", "Introduction"),
    2: LocalizedText("Geometrické transformace ve 2D", "Geometric transformations in 2D"),
    3: LocalizedText("Transformace ve 3D", "Transformations in 3D"),
    4: LocalizedText("Úvod do kvaternionů", "Introduction to quaternions"),
}


@dataclass(frozen=True)
class NamedPoint:
    name: str
    at: tuple[float, ...]


@dataclass(frozen=True)
class NamedVector:
    name: str
    dir: tuple[float, ...]


@dataclass(frozen=True)
class StepState:
    """The lab's initial state for a step."""

    stack_text: str
    stack: Stack
    shape: str | None  # the shipped shape's name, None when the step gives vertices
    vertices: tuple[tuple[float, ...], ...]  # always filled, from the shape when named
    points: tuple[NamedPoint, ...]
    vectors: tuple[NamedVector, ...]
    convention: str
    reading: str
    show_intermediates: bool
    panels: tuple[str, ...]
    angle_unit: str

    def vertex_array(self) -> np.ndarray:
        return np.array(self.vertices, dtype=float)

    def point_array(self) -> np.ndarray:
        dim = len(self.vertices[0]) if self.vertices else 2
        return np.array([p.at for p in self.points], dtype=float).reshape(-1, dim)


@dataclass(frozen=True)
class Goal:
    """What the stack must achieve; only the keys given are checked."""

    matrix: tuple[tuple[float, ...], ...] | None = None  # column-vector form, (d+1)x(d+1)
    points: tuple[tuple[float, ...], ...] | None = None
    of: str = "shape"  # the points are the images of the shape's vertices, or of state.points
    max_blocks: int | None = None
    kinds: tuple[str, ...] | None = None
    orientation: tuple[float, float, float, float] | None = None  # (w, x, y, z), 3D labs

    def matrix_array(self) -> np.ndarray | None:
        return None if self.matrix is None else np.array(self.matrix, dtype=float)


@dataclass(frozen=True)
class Feedback:
    when: str
    text: LocalizedText


@dataclass(frozen=True)
class Exercise:
    goal: Goal
    tolerance: float
    hints: tuple[LocalizedText, ...]
    solution: str
    solution_stack: Stack
    feedback: tuple[Feedback, ...]
    dim: int
    angle_unit: str

    def feedback_for(self, key: str) -> LocalizedText | None:
        for fb in self.feedback:
            if fb.when == key:
                return fb.text
        return None


@dataclass(frozen=True)
class Step:
    index: int  # 1-based, as shown to students and in error messages
    lab: str
    title: LocalizedText | None
    text: LocalizedText
    state: StepState
    exercise: Exercise | None

    @property
    def dim(self) -> int:
        return LABS[self.lab].dim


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


# ---- loading --------------------------------------------------------------------------------

_ID_RE = re.compile(r"^[a-z0-9]+(?:-[a-z0-9]+)*$")
_TOML_POS_RE = re.compile(r"\s*\(at line (\d+), column (\d+)\)\s*$")
_TOML_END_RE = re.compile(r"\s*\(at end of document\)\s*$")

_TOP_KEYS = ("schema_version", "id", "order", "chapter", "title", "summary", "steps")
_STEP_KEYS = ("lab", "title", "text", "state", "exercise")
_STATE_KEYS = (
    "stack",
    "shape",
    "vertices",
    "points",
    "vectors",
    "convention",
    "reading",
    "show_intermediates",
    "panels",
    "angle_unit",
)
_EXERCISE_KEYS = ("goal", "tolerance", "hints", "solution", "feedback")
_GOAL_KEYS = ("matrix", "points", "of", "max_blocks", "kinds", "orientation")
_POINT_KEYS = ("name", "at")
_VECTOR_KEYS = ("name", "dir")


def display_path(path: str | Path) -> str:
    """The path as an author would type it: relative to the working directory when inside it."""
    p = Path(path)
    try:
        return str(p.resolve().relative_to(Path.cwd().resolve()))
    except (ValueError, OSError):
        return str(p)


class _Invalid(Exception):
    """A value was reported as bad; the caller skips what depends on it."""


class _Reader:
    """Collects every problem of one file, so an author fixes them in one pass."""

    def __init__(self, file: str) -> None:
        self.file = file
        self.errors: list[LessonError] = []

    def error(self, step: int | None, key: str | None, message: str) -> _Invalid:
        self.errors.append(LessonError(self.file, step, key, message))
        return _Invalid()

    def keys(
        self,
        table: Mapping[str, Any],
        allowed: Sequence[str],
        required: Sequence[str],
        step: int | None,
        prefix: str,
        what: str,
    ) -> None:
        for key in table:
            if key not in allowed:
                self.error(step, _join(prefix, key), _unknown_key(key, allowed, what))
        for key in required:
            if key not in table:
                self.error(
                    step,
                    _join(prefix, key),
                    f"missing required key `{key}` in {what}; add it (lessons/README.md "
                    "describes every key)",
                )

    def table(self, value, step, key, what, example) -> dict:
        if not isinstance(value, dict):
            raise self.error(
                step, key, f"must be a table ({what}), got {_type_name(value)}; write {example}"
            )
        return value

    def localized(self, value, step, key, what) -> LocalizedText:
        example = f'[{_join("steps" if step else "", key)}] with cs = "…" and en = "…"'
        table = self.table(value, step, key, f"{what} in Czech and English", example)
        ok = True
        for k in table:
            if k not in LANGUAGES:
                ok = False
                self.error(step, _join(key, k), _unknown_key(k, LANGUAGES, f"the {what}"))
        texts = {}
        for lang in LANGUAGES:
            text = table.get(lang)
            if text is None:
                ok = False
                self.error(
                    step,
                    _join(key, lang),
                    f'missing {LANGUAGE_NAMES[lang]} text: add `{lang} = "…"`; every text '
                    "ships in Czech and English",
                )
            elif not isinstance(text, str):
                ok = False
                self.error(
                    step, _join(key, lang), f"must be a string (the text), got {_type_name(text)}"
                )
            elif not text.strip():
                ok = False
                self.error(
                    step,
                    _join(key, lang),
                    f"the {LANGUAGE_NAMES[lang]} text is empty; write the {what}",
                )
            else:
                texts[lang] = text.strip()
        if not ok:
            raise _Invalid()
        return LocalizedText(cs=texts["cs"], en=texts["en"])

    def integer(self, value, step, key, hint, minimum=None, maximum=None) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.error(step, key, f"must be an integer ({hint}), got {_type_name(value)}")
        if (minimum is not None and value < minimum) or (maximum is not None and value > maximum):
            if maximum is None:
                bounds = f"at least {minimum}"
            else:
                bounds = f"from {minimum} to {maximum}"
            raise self.error(step, key, f"must be {bounds} ({hint}), got {value}")
        return value

    def string(self, value, step, key, hint) -> str:
        if not isinstance(value, str):
            raise self.error(step, key, f"must be a string ({hint}), got {_type_name(value)}")
        return value

    def choice(self, value, step, key, choices) -> str:
        options = " or ".join(f'"{c}"' for c in choices)
        if not isinstance(value, str):
            raise self.error(step, key, f"must be one of {options}, got {_type_name(value)}")
        if value not in choices:
            raise self.error(step, key, _unknown_value(value, choices))
        return value

    def boolean(self, value, step, key) -> bool:
        if not isinstance(value, bool):
            raise self.error(
                step, key, f"must be true or false (no quotes), got {_type_name(value)}"
            )
        return value

    def number(self, value, step, key, hint) -> float:
        """A number, or a string with a safe expression such as "sqrt(3)/2" or "cos(30deg)"."""
        if isinstance(value, bool):
            raise self.error(step, key, f"must be a number ({hint}), got a boolean")
        if isinstance(value, (int, float)):
            x = float(value)
        elif isinstance(value, str):
            try:
                x = evaluate_expression(value, angle=False)
            except NotationError as e:
                raise self.error(
                    step, key, f"the expression {value!r} is not valid: {e.localized('en')}; {hint}"
                ) from None
        else:
            raise self.error(step, key, f"must be a number ({hint}), got {_type_name(value)}")
        if not math.isfinite(x):
            raise self.error(step, key, f"must be a finite number ({hint}), got {value!r}")
        return x

    def coords(self, value, step, key, dim, what) -> tuple[float, ...]:
        example = "[3, 2]" if dim == 2 else "[3, 2, 1]"
        if not isinstance(value, list):
            raise self.error(
                step,
                key,
                f"must be {what} as an array of {dim} numbers like {example}, "
                f"got {_type_name(value)}",
            )
        if len(value) != dim:
            raise self.error(
                step,
                key,
                f"must have {dim} coordinates ({what} in this {dim}D lab, like {example}), "
                f"got {len(value)}",
            )
        ok, out = True, []
        for i, v in enumerate(value, 1):
            try:
                out.append(self.number(v, step, f"{key}[{i}]", f"a coordinate of {what}"))
            except _Invalid:
                ok = False
        if not ok:
            raise _Invalid()
        return tuple(out)

    def coord_list(self, value, step, key, dim, what, allow_empty=False):
        example = "[[0, 0], [2, 0], [0, 2]]" if dim == 2 else "[[0, 0, 0], [1, 0, 0]]"
        if not isinstance(value, list) or (value and not all(isinstance(v, list) for v in value)):
            raise self.error(
                step,
                key,
                f"must be an array of {what}, each an array of {dim} numbers, like {example}; "
                f"got {_type_name(value)}",
            )
        if not value and not allow_empty:
            raise self.error(step, key, f"is empty; give at least one of the {what}")
        ok, out = True, []
        for i, v in enumerate(value, 1):
            try:
                out.append(self.coords(v, step, f"{key}[{i}]", dim, f"one of the {what}"))
            except _Invalid:
                ok = False
        if not ok:
            raise _Invalid()
        return tuple(out)

    def stack(self, value, step, key, dim, angle_unit, what) -> tuple[str, Stack]:
        text = self.string(value, step, key, f'{what} in the stack notation, e.g. "T(3, 2)"')
        try:
            stack = _parse(text, dim, angle_unit)
        except NotationError as e:
            raise self.error(
                step,
                key,
                f"{e.localized('en')} in {text!r}; write {what} in the stack notation "
                "of lessons/README.md, "
                f'e.g. "T(3, 2) R(90deg) T(-3, -2)"',
            ) from None
        if stack.blocks and stack.dim != dim:
            raise self.error(step, key, f"{text!r} is a {stack.dim}D stack but this lab is {dim}D")
        return text, stack


def _parse(text: str, dim: int, angle_unit: str) -> Stack:
    return parse_stack(text, dim=dim, angle_unit=angle_unit)


def _join(prefix: str | None, key: str) -> str:
    return f"{prefix}.{key}" if prefix else key


def _type_name(value) -> str:
    if isinstance(value, bool):
        return f"a boolean ({str(value).lower()})"
    if isinstance(value, int):
        return f"an integer ({value})"
    if isinstance(value, float):
        return f"a number ({value})"
    if isinstance(value, str):
        shown = value if len(value) <= 30 else value[:27] + "…"
        return f'a string ("{shown}")'
    if isinstance(value, list):
        return "an array"
    if isinstance(value, dict):
        return "a table"
    return f"a {type(value).__name__}"


def _unknown_key(key: str, allowed: Sequence[str], what: str) -> str:
    close = difflib.get_close_matches(key, allowed, n=1, cutoff=0.6)
    hint = f"did you mean `{close[0]}`? " if close else ""
    known = ", ".join(f"`{k}`" for k in allowed)
    return f"unknown key `{key}` in {what}; {hint}the keys allowed here are {known}"


def _unknown_value(value: str, choices: Sequence[str]) -> str:
    close = difflib.get_close_matches(value, choices, n=1, cutoff=0.6)
    hint = f'did you mean "{close[0]}"? ' if close else ""
    options = ", ".join(f'"{c}"' for c in choices)
    return f'unknown value "{value}"; {hint}use one of {options}'


def _read_toml(path: Path, reader: _Reader) -> dict | None:
    try:
        raw = path.read_bytes()
    except OSError as e:
        reader.error(None, None, f"cannot read the file: {e.strerror or e}")
        return None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        reader.error(None, None, f"not UTF-8 text (byte {e.start}); save the file as UTF-8")
        return None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        msg = str(e)
        line = column = None
        m = _TOML_POS_RE.search(msg)
        if m:
            line, column = int(m.group(1)), int(m.group(2))
            msg = msg[: m.start()]
        else:
            end = _TOML_END_RE.search(msg)
            if end:
                msg = msg[: end.start()] + " at the end of the file"
        reader.errors.append(
            LessonError(
                reader.file,
                None,
                None,
                f'TOML syntax error: {msg}; fix the TOML there (text needs "quotes", '
                "each step starts with [[steps]])",
                line=line,
                column=column,
            )
        )
        return None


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
    reader = _Reader(display_path(path))
    data = _read_toml(path, reader)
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


def _lesson(path: Path, data: dict, r: _Reader) -> Lesson | None:
    values: dict[str, Any] = {}

    def field(key, fn):
        if key in data:
            try:
                values[key] = fn(data[key])
            except _Invalid:
                pass

    if "schema_version" in data:
        try:
            values["schema_version"] = _schema_version(data["schema_version"], r)
        except _Invalid:
            # Another version's keys mean other things: checking them against this schema
            # would only bury the one message that matters.
            return None
    r.keys(data, _TOP_KEYS, _TOP_KEYS, None, "", "the lesson (top level)")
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
                f"must be an array of tables, got {_type_name(raw_steps)}; start each step "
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


def _schema_version(value, r: _Reader) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise r.error(
            None,
            "schema_version",
            f"must be the integer {SCHEMA_VERSION}, got {_type_name(value)}; "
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


def _lesson_id(value, r: _Reader) -> str:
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


def _step(index: int, raw: dict, r: _Reader) -> Step | None:
    before = len(r.errors)
    r.keys(raw, _STEP_KEYS, ("lab", "text"), index, "", "a step")
    lab = title = text = state = exercise = None
    if "lab" in raw:
        try:
            lab = r.choice(raw["lab"], index, "lab", tuple(LABS))
        except _Invalid:
            pass
    if "title" in raw:
        try:
            title = r.localized(raw["title"], index, "title", "step title")
        except _Invalid:
            pass
    if "text" in raw:
        try:
            text = r.localized(raw["text"], index, "text", "step text")
        except _Invalid:
            pass
    if lab is not None:
        try:
            state = _state(index, raw.get("state", {}), LABS[lab], r)
        except _Invalid:
            pass
        if "exercise" in raw and state is not None:
            try:
                exercise = _exercise(index, raw["exercise"], LABS[lab], state, r)
            except _Invalid:
                pass
    if len(r.errors) > before or lab is None or text is None or state is None:
        return None
    return Step(index, lab, title, text, state, exercise)


def _state(index: int, raw, lab: LabSpec, r: _Reader) -> StepState:
    raw = r.table(raw, index, "state", "the lab's initial state", "[steps.state]")
    before = len(r.errors)
    r.keys(raw, _STATE_KEYS, (), index, "state", "[steps.state]")
    dim = lab.dim

    def get(key, fn, default):
        if key not in raw:
            return default
        try:
            return fn(raw[key])
        except _Invalid:
            return default

    angle_unit = get(
        "angle_unit", lambda v: r.choice(v, index, "state.angle_unit", ANGLE_UNITS), "deg"
    )
    stack_text, stack = get(
        "stack",
        lambda v: r.stack(v, index, "state.stack", dim, angle_unit, "the initial stack"),
        ("", Stack((), dim)),
    )
    shape_name: str | None = None
    vertices: tuple = ()
    if "shape" in raw and "vertices" in raw:
        r.error(
            index,
            "state.vertices",
            "give either `shape` (a shipped shape's name) or `vertices`, not both",
        )
    elif "vertices" in raw:
        vertices = get(
            "vertices",
            lambda v: r.coord_list(v, index, "state.vertices", dim, "vertices"),
            (),
        )
    else:
        shape_name = get("shape", lambda v: _shape_name(v, index, dim, r), None)
        if "shape" not in raw:
            shape_name = "triangle" if dim == 2 else None
        if shape_name is not None:
            vertices = tuple(tuple(float(c) for c in v) for v in SHAPES[shape_name].vertices)
    points = get("points", lambda v: _named(v, index, "state.points", dim, r, vector=False), ())
    vectors = get("vectors", lambda v: _named(v, index, "state.vectors", dim, r, vector=True), ())
    convention = get(
        "convention", lambda v: r.choice(v, index, "state.convention", CONVENTIONS), "column"
    )
    reading = get("reading", lambda v: r.choice(v, index, "state.reading", READINGS), "fixed")
    show = get(
        "show_intermediates", lambda v: r.boolean(v, index, "state.show_intermediates"), False
    )
    panels = get("panels", lambda v: _panels(v, index, r), DEFAULT_PANELS)
    if len(r.errors) > before:
        raise _Invalid()
    return StepState(
        stack_text=stack_text,
        stack=stack,
        shape=shape_name,
        vertices=vertices,
        points=points,
        vectors=vectors,
        convention=convention,
        reading=reading,
        show_intermediates=show,
        panels=panels,
        angle_unit=angle_unit,
    )


def _shape_name(value, index, dim, r: _Reader) -> str:
    names = tuple(SHAPES)
    if not isinstance(value, str):
        raise r.error(
            index,
            "state.shape",
            f"must be a shape's name ({', '.join(names)}) or use `vertices = [[x, y], …]`; "
            f"got {_type_name(value)}",
        )
    if value not in SHAPES:
        raise r.error(
            index,
            "state.shape",
            _unknown_value(value, names) + ", or give explicit `vertices = [[x, y], …]`",
        )
    if SHAPES[value].vertices.shape[1] != dim:
        raise r.error(index, "state.shape", f'the shape "{value}" does not fit a {dim}D lab')
    return value


def _named(value, index, key, dim, r: _Reader, vector: bool):
    coord = "dir" if vector else "at"
    what = "vectors (w = 0)" if vector else "points (w = 1)"
    example = '[{ name = "v", dir = [1, 1] }]' if vector else '[{ name = "P", at = [3, 2] }]'
    if not isinstance(value, list) or not all(isinstance(v, dict) for v in value):
        raise r.error(
            index, key, f"must be an array of {what} like {example}, got {_type_name(value)}"
        )
    out, ok = [], True
    for i, item in enumerate(value, 1):
        item_key = f"{key}[{i}]"
        allowed = _VECTOR_KEYS if vector else _POINT_KEYS
        n = len(r.errors)
        r.keys(item, allowed, (coord,), index, item_key, f"one of the {what}")
        name = ""
        if "name" in item:
            try:
                name = r.string(item["name"], index, f"{item_key}.name", 'a label such as "P"')
            except _Invalid:
                pass
        xy = None
        if coord in item:
            try:
                xy = r.coords(item[coord], index, f"{item_key}.{coord}", dim, what)
            except _Invalid:
                pass
        if len(r.errors) > n or xy is None:
            ok = False
            continue
        out.append(NamedVector(name, xy) if vector else NamedPoint(name, xy))
    if not ok:
        raise _Invalid()
    return tuple(out)


def _panels(value, index, r: _Reader) -> tuple[str, ...]:
    if not isinstance(value, list):
        raise r.error(
            index,
            "state.panels",
            f'must be an array such as ["canvas", "stack"], got {_type_name(value)}',
        )
    out, ok = [], True
    for i, p in enumerate(value, 1):
        try:
            name = r.choice(p, index, f"state.panels[{i}]", PANELS)
        except _Invalid:
            ok = False
            continue
        if name in out:
            ok = False
            r.error(index, f"state.panels[{i}]", f'"{name}" is listed twice; list each panel once')
        out.append(name)
    if not ok:
        raise _Invalid()
    return tuple(out)


def _exercise(index: int, raw, lab: LabSpec, state: StepState, r: _Reader) -> Exercise:
    raw = r.table(raw, index, "exercise", "an exercise", "[steps.exercise]")
    before = len(r.errors)
    r.keys(raw, _EXERCISE_KEYS, ("goal", "solution"), index, "exercise", "[steps.exercise]")
    goal = tolerance = solution = None
    hints: tuple = ()
    feedback: tuple = ()
    if "goal" in raw:
        try:
            goal = _goal(index, raw["goal"], lab, state, r)
        except _Invalid:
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
        except _Invalid:
            pass
    if "hints" in raw:
        try:
            hints = _hints(index, raw["hints"], r)
        except _Invalid:
            pass
    if "solution" in raw:
        try:
            solution = r.stack(
                raw["solution"],
                index,
                "exercise.solution",
                lab.dim,
                state.angle_unit,
                "the solution",
            )
        except _Invalid:
            pass
        else:
            if not solution[1].blocks:
                r.error(
                    index, "exercise.solution", "is empty; write the stack that solves the exercise"
                )
    if "feedback" in raw:
        try:
            feedback = _feedback(index, raw["feedback"], r)
        except _Invalid:
            pass
    if "stack" not in state.panels:
        r.error(
            index,
            "state.panels",
            'an exercise step needs the "stack" panel so the student can build a stack; '
            'add "stack" to `panels`',
        )
    if len(r.errors) > before or goal is None or solution is None:
        raise _Invalid()
    return Exercise(
        goal=goal,
        tolerance=tolerance,
        hints=hints,
        solution=solution[0],
        solution_stack=solution[1],
        feedback=feedback,
        dim=lab.dim,
        angle_unit=state.angle_unit,
    )


def _goal(index: int, raw, lab: LabSpec, state: StepState, r: _Reader) -> Goal:
    key = "exercise.goal"
    raw = r.table(raw, index, key, "what the stack must achieve", "[steps.exercise.goal]")
    before = len(r.errors)
    r.keys(raw, _GOAL_KEYS, (), index, key, "[steps.exercise.goal]")
    dim = lab.dim
    values: dict[str, Any] = {}

    def field(name, fn):
        if name in raw:
            try:
                values[name] = fn(raw[name])
            except _Invalid:
                pass

    field("matrix", lambda v: _goal_matrix(v, index, dim, r))
    field("of", lambda v: r.choice(v, index, f"{key}.of", POINT_SOURCES))
    field("points", lambda v: r.coord_list(v, index, f"{key}.points", dim, "target points"))
    field(
        "max_blocks",
        lambda v: r.integer(v, index, f"{key}.max_blocks", "the most blocks allowed", 1),
    )
    field("kinds", lambda v: _kinds(v, index, dim, r))
    field("orientation", lambda v: _orientation(v, index, lab, r))
    if not any(k in raw for k in ("matrix", "points", "orientation")):
        r.error(
            index,
            key,
            "the goal checks nothing about the result; give `matrix`, `points` or (in 3D labs) "
            "`orientation` (max_blocks and kinds only restrict how it is reached)",
        )
    of = values.get("of", "shape")
    if "of" in raw and "points" not in raw:
        r.error(
            index, f"{key}.of", "`of` says whose images `points` are; add `points` or remove `of`"
        )
    if "points" in values:
        sources = state.vertices if of == "shape" else tuple(p.at for p in state.points)
        where = "vertices of the shape" if of == "shape" else "points in state.points"
        if of == "points" and not state.points:
            r.error(
                index,
                f"{key}.of",
                'of = "points" needs points in [steps.state] '
                '(points = [{ name = "P", at = [1, 1] }])',
            )
        elif len(values["points"]) != len(sources):
            r.error(
                index,
                f"{key}.points",
                f"gives {len(values['points'])} target points but there are {len(sources)} "
                f"{where}; give one target for each, in order",
            )
    if len(r.errors) > before:
        raise _Invalid()
    return Goal(
        matrix=values.get("matrix"),
        points=values.get("points"),
        of=of,
        max_blocks=values.get("max_blocks"),
        kinds=values.get("kinds"),
        orientation=values.get("orientation"),
    )


def _goal_matrix(value, index, dim, r: _Reader):
    key = "exercise.goal.matrix"
    n = dim + 1
    example = "[[0, -1, 5], [1, 0, -1], [0, 0, 1]]" if dim == 2 else "four rows of four numbers"
    if (
        not isinstance(value, list)
        or len(value) != n
        or not all(isinstance(row, list) and len(row) == n for row in value)
    ):
        raise r.error(
            index,
            key,
            f"must be a {n}×{n} matrix written as a list of {n} rows of {n} numbers "
            f"(column-vector form, P' = M·P), like {example}",
        )
    rows, ok = [], True
    for i, row in enumerate(value, 1):
        out = []
        for j, v in enumerate(row, 1):
            try:
                out.append(r.number(v, index, f"{key}[{i}][{j}]", "a matrix entry"))
            except _Invalid:
                ok = False
        rows.append(tuple(out))
    if not ok:
        raise _Invalid()
    last = rows[-1]
    if any(abs(x) > 1e-12 for x in last[:-1]) or abs(last[-1] - 1) > 1e-12:
        bottom = ", ".join(["0"] * dim + ["1"])
        raise r.error(
            index,
            key,
            f"the last row must be [{bottom}]: blocks only make affine maps, so no stack "
            "could reach this matrix",
        )
    return tuple(rows)


def _kinds(value, index, dim, r: _Reader):
    key = "exercise.goal.kinds"
    usable = tuple(k for k, spec in KINDS.items() if dim in spec.dims)
    if not isinstance(value, list) or not value:
        raise r.error(
            index,
            key,
            f'must be a non-empty array of block kinds such as ["T", "R"] '
            f"(kinds of this lab: {', '.join(usable)}), got {_type_name(value)}",
        )
    out, ok = [], True
    for i, k in enumerate(value, 1):
        if not isinstance(k, str):
            ok = False
            r.error(
                index, f"{key}[{i}]", f'must be a kind\'s name such as "T", got {_type_name(k)}'
            )
        elif k not in usable:
            ok = False
            close = difflib.get_close_matches(k, usable, n=1, cutoff=0.5)
            hint = f'did you mean "{close[0]}"? ' if close else ""
            r.error(
                index,
                f"{key}[{i}]",
                f'"{k}" is not a block kind of a {dim}D lab; {hint}use some of {", ".join(usable)}',
            )
        elif k not in out:
            out.append(k)
    if not ok:
        raise _Invalid()
    return tuple(out)


def _orientation(value, index, lab: LabSpec, r: _Reader):
    key = "exercise.goal.orientation"
    if lab.dim != 3:
        raise r.error(
            index,
            key,
            f"`orientation` is a goal for the 3D labs; {lab.name} is {lab.dim}D: use `matrix` "
            "or `points` instead",
        )
    q = r.coords(value, index, key, 4, "a unit quaternion [w, x, y, z]")
    norm = math.sqrt(sum(c * c for c in q))
    if norm < 1e-9:
        raise r.error(index, key, "is the zero quaternion; give a rotation as [w, x, y, z]")
    return tuple(c / norm for c in q)


def _hints(index, value, r: _Reader):
    key = "exercise.hints"
    if not isinstance(value, list) or not all(isinstance(h, dict) for h in value):
        raise r.error(
            index,
            key,
            f"must be an array of tables, got {_type_name(value)}; write each hint as "
            '[[steps.exercise.hints]] with cs = "…" and en = "…"',
        )
    out, ok = [], True
    for i, h in enumerate(value, 1):
        try:
            out.append(r.localized(h, index, f"{key}[{i}]", "hint"))
        except _Invalid:
            ok = False
    if not ok:
        raise _Invalid()
    return tuple(out)


def _feedback(index, value, r: _Reader):
    key = "exercise.feedback"
    if not isinstance(value, list) or not all(isinstance(h, dict) for h in value):
        raise r.error(
            index,
            key,
            f"must be an array of tables, got {_type_name(value)}; write each as "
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
                when = r.choice(fb["when"], index, f"{item}.when", FEEDBACK_KEYS)
            except _Invalid:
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
        except _Invalid:
            text = None
        if len(r.errors) > n or when is None or text is None:
            ok = False
            continue
        out.append(Feedback(when, text))
    if not ok:
        raise _Invalid()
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


def check_lesson(lesson: Lesson) -> list[LessonError]:
    """What ``check-lessons`` adds to loading: every solution solves its exercise and no
    exercise is solved before the student has done anything."""
    problems = []
    file = display_path(lesson.path)
    for step in lesson.steps:
        ex = step.exercise
        if ex is None:
            continue
        result = check_step(step, ex.solution_stack)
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
        initial = check_step(step, step.state.stack)
        if initial.solved:
            problems.append(
                LessonError(
                    file,
                    step.index,
                    "state.stack",
                    f"the initial stack {step.state.stack_text!r} already solves the exercise; "
                    "start from a stack that does not meet the goal",
                )
            )
    return problems


# ---- checking -------------------------------------------------------------------------------


@dataclass(frozen=True)
class Message:
    key: str  # one of FEEDBACK_KEYS
    text: LocalizedText

    def __call__(self, lang: str) -> str:
        return self.text(lang)


@dataclass(frozen=True)
class GoalDetail:
    """One part of the goal: ``name`` is "matrix", "points", "orientation", "max_blocks" or
    "kinds"; ``distance`` is the largest miss for the geometric parts (0 when met), the
    number of blocks for max_blocks and the number of forbidden blocks for kinds."""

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


def check_step(step: Step, stack: Stack | str) -> CheckResult:
    """Check ``stack`` against the exercise of ``step`` with the step's own shape and points."""
    if step.exercise is None:
        raise ValueError(f"step {step.index} has no exercise")
    return check_exercise(
        step.exercise,
        stack,
        step.state.vertex_array(),
        step.state.point_array(),
        convention=step.state.convention,
    )


def check_exercise(
    exercise: Exercise,
    stack: Stack | str,
    vertices,
    points=None,
    *,
    convention: str = "column",
) -> CheckResult:
    """Does ``stack`` meet the goal? If not, the most specific explanation of the miss.

    ``vertices`` are the shape's (untransformed) vertices and ``points`` the step's extra
    points, both cartesian (N, d). A string is parsed as the stack notation (it may raise
    NotationError). Disabled blocks are ignored, as on the canvas.
    """
    if isinstance(stack, str):
        stack = _parse(stack, exercise.dim, exercise.angle_unit)
    ctx = _Context(exercise, vertices, points)
    blocks = [b for b in stack.blocks if b.enabled]
    matrix = _product(blocks, exercise.dim)
    geometric = ctx.details(matrix)
    geometric_ok = all(d.passed for d in geometric)
    goal = exercise.goal
    details = list(geometric)
    too_many = goal.max_blocks is not None and len(blocks) > goal.max_blocks
    if goal.max_blocks is not None:
        details.append(GoalDetail("max_blocks", not too_many, len(blocks), goal.max_blocks))
    forbidden = [b for b in blocks if goal.kinds is not None and b.kind not in goal.kinds]
    if goal.kinds is not None:
        details.append(GoalDetail("kinds", not forbidden, len(forbidden), 0))

    messages: list[Message] = []
    if geometric_ok and not too_many and not forbidden:
        messages.append(_message(exercise, "solved"))
    else:
        if not geometric_ok:
            messages.append(_diagnose(ctx, blocks, matrix, convention))
        if forbidden:
            messages.append(
                _message(exercise, "forbidden_kind", kinds=goal.kinds, blocks=forbidden)
            )
        if too_many and geometric_ok:
            messages.append(
                _message(exercise, "too_many_blocks", n=len(blocks), limit=goal.max_blocks)
            )
    return CheckResult(
        solved=messages[0].key == "solved",
        key=messages[0].key,
        messages=tuple(messages),
        details=tuple(details),
    )


class _Context:
    def __init__(self, exercise: Exercise, vertices, points) -> None:
        self.exercise = exercise
        self.goal = exercise.goal
        self.dim = exercise.dim
        self.tol = exercise.tolerance
        d = self.dim
        if self.goal.points is not None:
            src = vertices if self.goal.of == "shape" else points
            self.sources = np.asarray(src, dtype=float).reshape(-1, d)
            self.targets = np.array(self.goal.points, dtype=float).reshape(-1, d)
            if self.sources.shape != self.targets.shape:
                raise ValueError(
                    f"the goal has {len(self.targets)} target points but "
                    f"{len(self.sources)} {'vertices' if self.goal.of == 'shape' else 'points'}"
                    " were given"
                )
        self.target_matrix = self.goal.matrix_array()
        self.target_rotation = (
            None if self.goal.orientation is None else _quaternion_matrix(self.goal.orientation)
        )

    def details(self, matrix: np.ndarray) -> list[GoalDetail]:
        out = []
        if self.target_matrix is not None:
            dist = float(np.max(np.abs(matrix - self.target_matrix)))
            out.append(GoalDetail("matrix", dist <= self.tol, dist, self.tol))
        if self.goal.points is not None:
            dist = float(np.max(np.linalg.norm(self.images(matrix) - self.targets, axis=1)))
            out.append(GoalDetail("points", dist <= self.tol, dist, self.tol))
        if self.target_rotation is not None:
            dist = float(np.max(np.abs(matrix[:3, :3] - self.target_rotation)))
            out.append(GoalDetail("orientation", dist <= self.tol, dist, self.tol))
        return out

    def met(self, matrix: np.ndarray) -> bool:
        # The same test as details(), without building them: the order diagnosis calls this
        # for every permutation of the student's blocks.
        tol = self.tol
        if self.target_matrix is not None:
            if np.max(np.abs(matrix - self.target_matrix)) > tol:
                return False
        if self.goal.points is not None:
            diff = self.images(matrix) - self.targets
            if np.max(np.einsum("ij,ij->i", diff, diff)) > tol * tol:
                return False
        if self.target_rotation is not None:
            if np.max(np.abs(matrix[:3, :3] - self.target_rotation)) > tol:
                return False
        return True

    def images(self, matrix: np.ndarray) -> np.ndarray:
        return _transform(matrix, self.sources)

    def offset(self, matrix: np.ndarray) -> np.ndarray | None:
        """The common displacement from the target when only the position is wrong."""
        d = self.dim
        if self.target_matrix is not None:
            if np.max(np.abs(matrix[:d, :d] - self.target_matrix[:d, :d])) > self.tol:
                return None
            return matrix[:d, d] - self.target_matrix[:d, d]
        if self.goal.points is not None:
            diff = self.images(matrix) - self.targets
            mean = diff.mean(axis=0)
            if np.max(np.abs(diff - mean)) > self.tol:
                return None
            return mean
        return None


def _product(blocks, dim: int) -> np.ndarray:
    m = np.eye(dim + 1)
    for b in blocks:
        m = np.asarray(b.matrix, dtype=float) @ m
    return m


def _transform(matrix: np.ndarray, pts: np.ndarray) -> np.ndarray:
    h = np.hstack([pts, np.ones((len(pts), 1))]) @ matrix.T
    return h[:, :-1] / h[:, -1:]


def _quaternion_matrix(q) -> np.ndarray:
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def _diagnose(ctx: _Context, blocks, matrix, convention: str) -> Message:
    ex = ctx.exercise
    if not blocks:
        return _message(ex, "empty")
    order = _wrong_order(ctx, blocks)
    if order is not None:
        return _message(ex, "wrong_order", pair=order, convention=convention)
    turned = _wrong_direction(ctx, blocks)
    if turned is not None:
        return _message(ex, "wrong_direction", blocks=turned)
    if abs(np.linalg.det(matrix)) > 1e-12 and ctx.met(np.linalg.inv(matrix)):
        return _message(ex, "inverse")
    offset = ctx.offset(matrix)
    if offset is not None and ctx.target_rotation is None:
        linear = matrix[: ctx.dim, : ctx.dim]
        if np.max(np.abs(linear - np.eye(ctx.dim))) <= ctx.tol:
            return _message(ex, "wrong_position", offset=offset)
        return _message(ex, "wrong_centre", offset=offset, rotation=_is_rotation(linear))
    return _message(ex, "not_yet", ctx=ctx, matrix=matrix)


def _is_rotation(linear: np.ndarray) -> bool:
    n = len(linear)
    return bool(
        np.allclose(linear.T @ linear, np.eye(n), atol=1e-9)
        and np.linalg.det(linear) > 0
        and not np.allclose(linear, np.eye(n), atol=1e-9)
    )


def _wrong_order(ctx: _Context, blocks):
    """The pair (first, second) of blocks the student applies in the wrong order, taken from
    the reordering closest to theirs that meets the goal; None when no reordering does."""
    n = len(blocks)
    if n < 2 or n > MAX_PERMUTED_BLOCKS:
        return None
    matrices = [np.asarray(b.matrix, dtype=float) for b in blocks]
    # Equal blocks are interchangeable: a reordering that only swaps them is not a new one.
    labels = [b.label for b in blocks]
    classes = [labels.index(label) for label in labels]
    best = None
    seen = set()
    identity = tuple(range(n))
    for perm in itertools.permutations(range(n)):
        if perm == identity:
            continue
        signature = tuple(classes[i] for i in perm)
        if signature in seen:
            continue
        seen.add(signature)
        m = np.eye(ctx.dim + 1)
        for i in perm:
            m = matrices[i] @ m
        if not ctx.met(m):
            continue
        cost = _inversions(perm)
        if best is None or cost < best[0]:
            best = (cost, perm)
    if best is None:
        return None
    position = {block: pos for pos, block in enumerate(best[1])}
    for i in range(n):
        for j in range(i + 1, n):
            if position[i] > position[j]:
                return blocks[i], blocks[j]
    return None


def _inversions(perm) -> int:
    return sum(1 for i, j in itertools.combinations(range(len(perm)), 2) if perm[i] > perm[j])


def _wrong_direction(ctx: _Context, blocks):
    """The rotation blocks whose angle has the wrong sign, if flipping them meets the goal."""
    rotations = [i for i, b in enumerate(blocks) if b.kind in ROTATION_KINDS and b.params]
    if not rotations or len(rotations) > 4:
        return None
    for size in range(1, len(rotations) + 1):
        for subset in itertools.combinations(rotations, size):
            trial = list(blocks)
            try:
                for i in subset:
                    b = blocks[i]
                    trial[i] = b.with_params(-b.params[0], *b.params[1:])
            except (TypeError, ValueError):
                return None
            if ctx.met(_product(trial, ctx.dim)):
                return [blocks[i] for i in subset]
    return None


# ---- messages -------------------------------------------------------------------------------


def _noun(block, lang: str) -> str:
    # The nouns are on the kinds' specs (state.notation.kinds), in the nominative only.
    return f"{kind_noun(block, lang)} {block.label}"


def _num(x: float, lang: str) -> str:
    x = round(float(x), 3)
    if x == 0:
        x = 0.0
    text = f"{x:.3f}".rstrip("0").rstrip(".")
    text = text.replace("-", "−")
    return text.replace(".", ",") if lang == "cs" else text


def _vec(v, lang: str) -> str:
    # A decimal comma would make "(1,5, 2)" ambiguous, so Czech separates with a semicolon.
    sep = "; " if lang == "cs" else ", "
    return "(" + sep.join(_num(c, lang) for c in v) + ")"


def _blocks_word(n: int) -> str:
    if n == 1:
        return "1 blok"
    if 2 <= n <= 4:
        return f"{n} bloky"
    return f"{n} bloků"


def _labels(blocks) -> str:
    return ", ".join(b.label for b in blocks)


def _message(exercise: Exercise, key: str, **kw) -> Message:
    custom = exercise.feedback_for(key)
    if custom is not None:
        return Message(key, custom)
    return Message(key, LocalizedText(_text(key, "cs", kw), _text(key, "en", kw)))


def _text(key: str, lang: str, kw: dict) -> str:
    cs = lang == "cs"
    if key == "solved":
        return "Vyřešeno!" if cs else "Solved!"
    if key == "empty":
        if cs:
            return "Zásobník je prázdný: přidejte bloky z palety nebo je napište do zásobníku."
        return "The stack is empty: add blocks from the palette or type them into the stack."
    if key == "wrong_order":
        first, second = kw["pair"]
        if cs:
            rule = (
                "Se sloupcovými vektory (P′ = M·P) se blok, který se provede první, píše "
                "úplně vpravo."
                if kw["convention"] == "column"
                else "V řádkovém zápisu P′ = P·Mᵀ se matice, která se provede první, píše "
                "úplně vlevo (v zápisu zásobníku je stále vpravo)."
            )
            return (
                f"Správné bloky, špatné pořadí: {_noun(first, lang)} se provede dříve než "
                f"{_noun(second, lang)}, má to být naopak. {rule}"
            )
        rule = (
            "With column vectors (P′ = M·P) the block applied first is written rightmost."
            if kw["convention"] == "column"
            else "In the row-vector form P′ = P·Mᵀ the matrix applied first is written "
            "leftmost (in the stack notation it is still the rightmost block)."
        )
        return (
            f"Right blocks, wrong order: {_noun(first, lang)} is applied before "
            f"{_noun(second, lang)}; it should be the other way round. {rule}"
        )
    if key == "wrong_direction":
        labels = _labels(kw["blocks"])
        if cs:
            return (
                f"Otočení na opačnou stranu: {labels} otáčí špatným směrem. Kladný úhel otáčí "
                "proti směru hodinových ručiček (od osy +x k ose +y)."
            )
        return (
            f"Rotation in the wrong direction: {labels} turns the wrong way. A positive angle "
            "turns counter-clockwise (from the +x axis towards +y)."
        )
    if key == "inverse":
        if cs:
            return (
                "Sestavili jste inverzní transformaci: váš zásobník cílovou transformaci "
                "ruší. Pro inverzi platí (A·B)⁻¹ = B⁻¹·A⁻¹: invertujte bloky a obraťte "
                "jejich pořadí."
            )
        return (
            "You built the inverse: your stack undoes the goal transformation. Remember "
            "(A·B)⁻¹ = B⁻¹·A⁻¹: invert the blocks and reverse their order."
        )
    if key == "wrong_centre":
        off = _vec(kw["offset"], lang)
        if kw["rotation"]:
            if cs:
                return (
                    f"Správné otočení, špatný střed: obrazec je natočený správně, ale od cíle je "
                    f"posunutý o {off}. Samotné R(a) otáčí kolem počátku; chcete-li otáčet kolem "
                    "středu c, posuňte c do počátku, otočte a posuňte zpět: T(c)·R·T(−c)."
                )
            return (
                f"Right rotation, wrong centre: the shape is turned correctly but lies {off} "
                "off target. R(a) alone rotates about the origin; to rotate about a centre c, "
                "move c to the origin, rotate and move it back: T(c)·R·T(−c)."
            )
        if cs:
            return (
                f"Lineární část je správně, poloha ne: obrazec má správný tvar, velikost i "
                f"natočení, ale od cíle je posunutý o {off}. Opravte posunutí; má-li "
                "transformace nechat na místě bod c, použijte T(c)·…·T(−c)."
            )
        return (
            f"Right linear part, wrong position: the shape has the right form, size and turn "
            f"but lies {off} off target. Fix the translation; if the transformation must keep "
            "a point c fixed, use T(c)·…·T(−c)."
        )
    if key == "wrong_position":
        off = _vec(kw["offset"], lang)
        if cs:
            return (
                f"Velikost i natočení sedí, poloha ne: obrazec je od cíle posunutý o {off}. "
                "Opravte posunutí."
            )
        return (
            f"Right size and orientation, wrong place: the shape lies {off} off target. "
            "Fix the translation."
        )
    if key == "too_many_blocks":
        n, limit = kw["n"], kw["limit"]
        if cs:
            return (
                f"Výsledek je správný, ale použili jste {_blocks_word(n)}; v této úloze "
                f"smíte použít nejvýše {_blocks_word(limit)}."
            )
        plural = "block" if limit == 1 else "blocks"
        return (
            f"The result is right, but you used {n} blocks; this exercise allows at most "
            f"{limit} {plural}."
        )
    if key == "forbidden_kind":
        kinds = ", ".join(kw["kinds"])
        labels = _labels(kw["blocks"])
        if cs:
            return (
                f"V této úloze jsou povoleny jen bloky {kinds}; odstraňte nebo nahraďte {labels}."
            )
        return f"This exercise allows only the blocks {kinds}; remove or replace {labels}."
    if key == "not_yet":
        ctx: _Context = kw["ctx"]
        matrix = kw["matrix"]
        parts = []
        if ctx.goal.points is not None:
            dists = np.linalg.norm(ctx.images(matrix) - ctx.targets, axis=1)
            hit = int(np.sum(dists <= ctx.tol))
            worst = _num(float(dists.max()), lang)
            if cs:
                parts.append(f"Bodů v cíli: {hit}/{len(dists)}, největší odchylka: {worst}.")
            else:
                parts.append(f"Points on target: {hit}/{len(dists)}, largest miss: {worst}.")
        elif ctx.target_matrix is not None:
            worst = _num(float(np.max(np.abs(matrix - ctx.target_matrix))), lang)
            if cs:
                parts.append(f"Matice se od cílové liší, největší rozdíl v prvku: {worst}.")
            else:
                parts.append(f"The matrix differs from the target; largest difference: {worst}.")
        else:
            parts.append(
                "Natočení zatím neodpovídá cíli." if cs else "The orientation is not there yet."
            )
        return ("Zatím ne. " if cs else "Not yet. ") + " ".join(parts)
    raise KeyError(key)


__all__ = [
    "ANGLE_UNITS",
    "CHAPTERS",
    "CONVENTIONS",
    "DEFAULT_TOLERANCE",
    "FEEDBACK_KEYS",
    "LABS",
    "LANGUAGES",
    "PANELS",
    "READINGS",
    "SCHEMA_VERSION",
    "SHIPPED_LESSONS_DIR",
    "CheckResult",
    "Exercise",
    "Feedback",
    "Goal",
    "GoalDetail",
    "LabSpec",
    "Lesson",
    "LessonError",
    "LessonLoadFailure",
    "LocalizedText",
    "Message",
    "NamedPoint",
    "NamedVector",
    "Step",
    "StepState",
    "check_exercise",
    "check_lesson",
    "check_step",
    "display_path",
    "load_lesson",
    "load_lesson_files",
    "load_lessons",
    "register_lab",
]
