"""Typed answers: exercises where the student types numbers instead of building something.

"Predict A′ before you build the stack", "how many multiplications?", "which quaternion?":
``[steps.exercise.answer]`` gives the expected values, in any lab::

    [steps.exercise.answer]
    points = [[3, 1], [3, 3], [2, 1]]        # or numbers = [21, 18], or quaternion = [w, x, y, z]
    labels = ["A′", "B′", "C′"]              # optional: how the form names each entry

The student's text is read leniently — ``(3, 1) (3, 3) (2, 1)``, the Czech ``(3; 1)``, with a
decimal comma where a semicolon separates, expressions such as ``sqrt(2)/2``, and for a
quaternion ``Q(w, x, y, z)`` or a factor in front, ``1/2 (1, 1, 1, 1)`` — and checked within the
exercise's tolerance. Feedback says which entries are off, never what they should be.
"""

from __future__ import annotations

import math
import re
from typing import NamedTuple

from state import i18n
from state.formatting import vertex_name
from state.i18n import NC_
from state.lessons.model import (
    Answer,
    CheckResult,
    Exercise,
    GoalDetail,
    LocalizedText,
    message,
    solved_message,
    translated,
    translated_n,
)
from state.lessons.reader import Invalid, Reader, type_name
from state.notation import NotationError, evaluate_expression

ANSWER_KINDS = ("points", "numbers", "quaternion")
ANSWER_KEYS = ANSWER_KINDS + ("labels",)
FEEDBACK_KEYS = ("solved", "not_yet", "wrong_count", "unreadable", "negated")
MAX_ENTRIES = 32


class AnswerError(ValueError):
    """The typed text cannot be read; ``localized(lang)`` says why (an English template with
    fields, its Czech in the catalogue)."""

    def __init__(self, template: str, /, **fields) -> None:
        self.template, self.fields = template, fields
        super().__init__(self.localized("en"))

    def localized(self, lang: str) -> str:
        return i18n.tr_lang(
            lang,
            self.template,
            **{k: i18n.localized_field(v, lang) for k, v in self.fields.items()},
        )

    @property
    def en(self) -> str:
        return self.localized("en")

    @property
    def cs(self) -> str:
        return self.localized("cs")


class _Place(NamedTuple):
    """Where in the typed text a number is missing ("in the answer"): a msgid of the context
    "in", because Czech puts the place after its "in" in the locative case."""

    msgid: str

    def localized(self, lang: str) -> str:
        return i18n.tr_ctx_lang(lang, "in", self.msgid)


_THE_ANSWER = _Place(NC_("in", "the answer"))
_THE_QUATERNION = _Place(NC_("in", "the quaternion"))


# ---- reading the lesson file ------------------------------------------------------------------


def read_answer(raw, r: Reader, step: int, dim: int | None) -> Answer:
    key = "exercise.answer"
    raw = r.table(raw, step, key, "the answer the student types", "[steps.exercise.answer]")
    before = len(r.errors)
    r.keys(raw, ANSWER_KEYS, (), step, key, "[steps.exercise.answer]")
    given = [k for k in ANSWER_KINDS if k in raw]
    if len(given) != 1:
        raise r.error(
            step,
            key,
            "give exactly one of `points` (e.g. [[3, 1], [2, 2]]), `numbers` (e.g. [21, 18]) or "
            "`quaternion` (e.g. [0.5, 0.5, 0.5, 0.5])"
            + (f"; found {', '.join(given)}" if given else ""),
        )
    kind = given[0]
    values: tuple[tuple[float, ...], ...] = ()
    try:
        if kind == "points":
            point_dim = dim or (len(raw["points"][0]) if raw["points"] else 2)
            values = r.coord_list(raw["points"], step, f"{key}.points", point_dim, "points")
        elif kind == "numbers":
            numbers = raw["numbers"]
            if not isinstance(numbers, list) or not numbers:
                raise r.error(
                    step,
                    f"{key}.numbers",
                    f"must be a non-empty array of numbers, got {type_name(numbers)}",
                )
            values = tuple(
                (r.number(v, step, f"{key}.numbers[{i}]", "a number"),)
                for i, v in enumerate(numbers, 1)
            )
        else:
            q = r.coords(
                raw["quaternion"], step, f"{key}.quaternion", 4, "a quaternion [w, x, y, z]"
            )
            if math.hypot(*q) < 1e-12:
                raise r.error(step, f"{key}.quaternion", "is the zero quaternion")
            values = (q,)
    except Invalid:
        pass
    if len(values) > MAX_ENTRIES:
        r.error(step, f"{key}.{kind}", f"has {len(values)} entries; at most {MAX_ENTRIES}")
    labels: tuple[str, ...] = ()
    if "labels" in raw:
        items = raw["labels"]
        if not isinstance(items, list) or not all(isinstance(x, str) and x for x in items):
            r.error(step, f"{key}.labels", 'must be an array of names such as ["A′", "B′"]')
        elif values and len(items) != (1 if kind == "quaternion" else len(values)):
            r.error(
                step,
                f"{key}.labels",
                f"names {len(items)} entries but the answer has "
                f"{1 if kind == 'quaternion' else len(values)}",
            )
        else:
            labels = tuple(items)
    if len(r.errors) > before or not values:
        raise Invalid()
    if not labels:
        labels = default_labels(kind, len(values))
    return Answer(kind, values, labels)


def default_labels(kind: str, count: int) -> tuple[str, ...]:
    if kind == "points":
        return tuple(vertex_name(i) + "′" for i in range(count))
    if kind == "quaternion":
        return ("q",)
    return tuple(str(i + 1) for i in range(count))


# ---- reading what the student typed -----------------------------------------------------------

_GROUP = re.compile(r"\(([^()]*)\)")
_LEADING_NAME = re.compile(r"^\s*[A-Za-z][\w′']*\s*(?:=\s*)?")


def _numbers(text: str, where) -> list[float]:
    """Numbers in ``text``: separated by ';' (then ',' is a decimal comma) or by ',' and spaces."""
    text = text.strip()
    if not text:
        return []
    if ";" in text:
        parts = [p.strip().replace(",", ".") for p in text.split(";")]
    elif "," in text:
        parts = [p.strip() for p in text.split(",")]
    else:
        parts = text.split()
    out = []
    for part in parts:
        if not part:
            raise AnswerError("an empty number in {where}", where=where)
        try:
            value = evaluate_expression(part)
        except NotationError as exc:
            raise AnswerError(
                "{part} is not a number ({reason})", part=repr(part), reason=exc.text
            ) from None
        out.append(value)
    return out


def parse_answer(answer: Answer, text: str) -> tuple[tuple[float, ...], ...]:
    """The values the student typed, in the shape of ``answer``; AnswerError if unreadable."""
    if not isinstance(text, str) or not text.strip():
        raise AnswerError("type your answer first")
    if len(text) > 2000:
        raise AnswerError("the answer is too long")
    text = text.replace("−", "-").strip()
    if answer.kind == "quaternion":
        return (_quaternion(text),)
    dim = answer.dim
    if answer.kind == "numbers":
        body = _GROUP.sub(lambda m: m.group(1), text)
        if len(answer.values) == 1 and ";" not in body and re.fullmatch(r"[-+]?\d+,\d+", body):
            body = body.replace(",", ".")  # one number asked for: "5,76" is the Czech 5.76
        flat = _numbers(body, _THE_ANSWER)
        return tuple((x,) for x in flat)
    groups = _GROUP.findall(text)
    if groups:
        points = [_numbers(g, f"({g})") for g in groups]
        for g, p in zip(groups, points):
            if len(p) != dim:
                raise AnswerError(
                    "({group}) has {count} coordinates; a point here has {dim}",
                    group=g,
                    count=len(p),
                    dim=dim,
                )
        return tuple(tuple(p) for p in points)
    flat = _numbers(text, _THE_ANSWER)
    if len(flat) % dim:
        raise AnswerError(
            "{count} numbers do not make points of {dim} coordinates; write them as (x, y)",
            count=len(flat),
            dim=dim,
        )
    return tuple(tuple(flat[i : i + dim]) for i in range(0, len(flat), dim))


def _quaternion(text: str) -> tuple[float, ...]:
    body = text
    factor = 1.0
    m = re.fullmatch(r"\s*([Qq])?\s*\((.*)\)\s*", body)
    if m:
        body = m.group(2)
    else:
        m = re.fullmatch(r"\s*([^()]+?)\s*\*?\s*\((.*)\)\s*", body)
        if m:
            factor = _numbers(m.group(1), m.group(1))[0]
            body = m.group(2)
    values = _numbers(body, _THE_QUATERNION)
    if len(values) != 4:
        raise AnswerError(
            "a quaternion has 4 components (w, x, y, z), you typed {count}", count=len(values)
        )
    return tuple(factor * v for v in values)


# ---- checking ---------------------------------------------------------------------------------


def check_answer(exercise: Exercise, text: str) -> CheckResult:
    answer = exercise.answer
    tol = exercise.tolerance
    try:
        typed = parse_answer(answer, text)
    except AnswerError as exc:
        msg = _message(
            exercise, "unreadable", translated("The answer cannot be read: {reason}.", reason=exc)
        )
        return CheckResult(
            False, "unreadable", (msg,), (GoalDetail("answer", False, math.inf, tol),)
        )
    want = answer.values
    if len(typed) != len(want):
        n, m = len(typed), len(want)
        msg = _message(
            exercise,
            "wrong_count",
            translated_n(
                "You typed {n} value; the exercise asks for {m}.",
                "You typed {n} values; the exercise asks for {m}.",
                n,
                m=m,
            ),
        )
        return CheckResult(
            False, "wrong_count", (msg,), (GoalDetail("answer", False, math.inf, tol),)
        )
    misses = [_distance(a, b) for a, b in zip(typed, want)]
    worst = max(misses)
    detail = GoalDetail("answer", worst <= tol, worst, tol)
    if worst <= tol:
        return CheckResult(True, "solved", (solved_message(exercise),), (detail,))
    if answer.kind == "quaternion" and _distance(tuple(-x for x in typed[0]), want[0]) <= tol:
        msg = _message(
            exercise,
            "negated",
            translated(
                "That is −q: the same rotation (q and −q rotate alike), but the exercise asks for "
                "the quaternion of the other sign."
            ),
        )
        return CheckResult(False, "negated", (msg,), (detail,))
    wrong = [label for label, d in zip(answer.labels, misses) if d > tol]
    right = len(misses) - len(wrong)
    if answer.kind == "quaternion":
        text = translated("The quaternion is not right yet.")
    else:
        text = translated(
            "Right: {right} of {n}; not yet: {wrong}.",
            right=right,
            n=len(misses),
            wrong=", ".join(wrong),
        )
    return CheckResult(False, "not_yet", (_message(exercise, "not_yet", text),), (detail,))


def _message(exercise: Exercise, key: str, text: LocalizedText):
    return message(exercise, key, text.cs, text.en)


def _distance(a, b) -> float:
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def answer_text(answer: Answer, lang: str) -> str:
    """The expected answer written as a student would type it (solutions, hand-outs)."""
    sep = "; " if lang == "cs" else ", "
    values = [text for _label, text in answer_entries(answer, lang)]
    return sep.join(values) if answer.kind == "numbers" else " ".join(values)


def answer_entries(answer: Answer, lang: str) -> list[tuple[str, str]]:
    """(label, value) for each entry of the expected answer: ("A′", "(3, 1)"), ("α", "30")."""
    sep = "; " if lang == "cs" else ", "

    def num(x: float) -> str:
        text = f"{x:.6g}"
        return text.replace(".", ",") if lang == "cs" else text

    texts = [
        num(v[0]) if answer.kind == "numbers" else "(" + sep.join(num(c) for c in v) + ")"
        for v in answer.values
    ]
    return list(zip(answer.labels, texts))


def answer_blanks(answer: Answer) -> list[tuple[str, int]]:
    """(label, how many numbers) for each entry of the answer form: ("A′", 2), ("α", 1)."""
    if answer.kind == "numbers":
        return [(label, 1) for label in answer.labels]
    return [(label, len(v)) for label, v in zip(answer.labels, answer.values)]
