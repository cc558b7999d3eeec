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
from state.notation import EXPRESSION_FUNCTIONS, NotationError, evaluate_expression

ANSWER_KINDS = ("points", "numbers", "quaternion")
ANSWER_KEYS = ANSWER_KINDS + ("labels",)
FEEDBACK_KEYS = ("solved", "not_yet", "wrong_count", "unreadable", "negated", "wrong_order")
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
#
# The text is read at its top level only, outside the parentheses of a function call, so that
# sqrt(2)/2 and atan2(1, 2) stay whole. A group in parentheses, (3, 1), is a point. Numbers are
# separated in one of three ways:
#
# - by ';', the Czech way: "(3; 1,5)", "0,7071; 0,3333" (a ',' is then a decimal comma);
# - by ',' or spaces: "(3, 1) (3, 3)", "21, 18", "0.5 0.25", "1 -2" (two numbers; "1 - 2"
#   is one);
# - by spaces, with a ',' only between digits: the Czech "0,5 0,25" (a decimal comma again).
#
# The last two can read one text in two ways ("1,5 2,5" is two numbers or four): the reading
# that gives as many numbers as the exercise asks for wins; if neither does, the Czech one for
# a text of numbers separated by spaces only.

_TIGHT_DECIMAL = re.compile(r"\d,\d")


def _depths(text: str) -> list[int]:
    """The bracket depth at each character; a bracket itself counts as the outside."""
    out, depth = [], 0
    for ch in text:
        if ch == ")":
            depth = max(0, depth - 1)
        out.append(depth)
        if ch == "(":
            depth += 1
    return out


def _split_top(text: str, sep: str | None) -> list[str]:
    """``text`` split at ``sep`` (None: at whitespace) outside parentheses. Pieces between two
    separators are kept even when empty ("1,,2" has an empty number); whitespace only
    separates."""
    pieces, buf = [], []
    for ch, depth in zip(text, _depths(text)):
        if depth == 0 and (ch == sep if sep is not None else ch.isspace()):
            pieces.append("".join(buf).strip())
            buf = []
        else:
            buf.append(ch)
    pieces.append("".join(buf).strip())
    if sep is None:
        return [p for p in pieces if p]
    return pieces


def _top_has(text: str, char: str) -> bool:
    return any(ch == char and depth == 0 for ch, depth in zip(text, _depths(text)))


def _decimal_commas(text: str) -> str:
    return "".join("." if ch == "," and d == 0 else ch for ch, d in zip(text, _depths(text)))


def _is_call(name: str) -> bool:
    return name in EXPRESSION_FUNCTIONS


def _joined(text: str) -> str:
    """Spaces inside one expression removed ("1 + 2", "sqrt (2) / 2", "( 3, 1 )"), so that a
    space left over separates two numbers ("1 -2" is two numbers, "1 - 2" is one)."""
    text = re.sub(r"\s*(\*\*|[*/^])\s*", r"\1", text)
    text = re.sub(r"\s+([+-])\s+", r"\1", text)
    text = re.sub(r"([+\-(])\s+", r"\1", text)
    text = re.sub(r"\s+([),;])", r"\1", text)
    return re.sub(
        r"([^\W\d]\w*)\s+\(",
        lambda m: m.group(1) + "(" if _is_call(m.group(1)) else m.group(0),
        text,
    )


def _readings(text: str) -> list[list[str]]:
    """The ways ``text`` splits into number texts, the likelier first."""
    if not text:
        return [[]]
    if _top_has(text, ";"):
        return [[q for p in _split_top(text, ";") for q in _words(_decimal_commas(p))]]
    plain = [q for p in _split_top(text, ",") for q in _words(p)]
    commas = [i for i, (ch, d) in enumerate(zip(text, _depths(text))) if ch == "," and d == 0]
    if not commas or not all(_TIGHT_DECIMAL.match(text, i - 1) for i in commas):
        return [plain]
    czech = _words(_decimal_commas(text))
    return [czech, plain] if len(czech) > 1 else [plain, czech]


def _words(text: str) -> list[str]:
    return _split_top(text, None) or [""]


def _evaluate(part: str, where) -> float:
    if not part:
        raise AnswerError("an empty number in {where}", where=where)
    try:
        value = evaluate_expression(part)
    except NotationError as exc:
        raise AnswerError(
            "{part} is not a number ({reason})", part=repr(part), reason=exc.text
        ) from None
    return value


def _numbers(text: str, where, expected: int | None = None) -> list[float]:
    """The numbers of ``text`` in the first reading that has ``expected`` of them (or, when
    none has, the likeliest reading that can be read at all)."""
    found, error = [], None
    for parts in _readings(text.strip()):
        try:
            found.append([_evaluate(part, where) for part in parts])
        except AnswerError as exc:
            error = error or exc
    if not found:
        raise error
    for values in found:
        if len(values) == expected:
            return values
    return found[0]


def _groups(text: str) -> list[tuple[int, int]]:
    """(start, end) of each group in parentheses at the top level that is not a function's
    argument list: "(3, 1)" in "A′ = (3, 1)", not "(2)" in "sqrt(2)"."""
    out = []
    depths = _depths(text)
    for i, ch in enumerate(text):
        if ch != "(" or depths[i] != 0:
            continue
        name = re.search(r"[^\W\d]\w*$", text[:i])
        if name and _is_call(name.group()):
            continue
        # parse_answer checked that the brackets pair up, so this one is closed.
        j = next(k for k in range(i + 1, len(text)) if text[k] == ")" and depths[k] == 0)
        out.append((i, j + 1))
    return out


def parse_answer(answer: Answer, text: str) -> tuple[tuple[float, ...], ...]:
    """The values the student typed, in the shape of ``answer``; AnswerError if unreadable.

    Accepted: "(3, 1) (3, 3)", "A′ = (3, 1), B′ = (3, 3)", the Czech "(3; 1,5)", numbers
    separated by commas, semicolons or spaces ("21, 18", "0.5 0.25", the Czech "0,5 0,25" and
    "0,5; 0,25"), expressions of the stack notation in each (sqrt(2)/2, 1/3, cos(30deg),
    acos(1/3)), and for a quaternion Q(w, x, y, z), (w, x, y, z) or a factor in front,
    1/2 (1, 1, 1, 1)."""
    if not isinstance(text, str) or not text.strip():
        raise AnswerError("type your answer first")
    if len(text) > 2000:
        raise AnswerError("the answer is too long")
    text = _joined(text.replace("−", "-").strip())
    if text.count("(") != text.count(")"):
        raise AnswerError("the parentheses do not pair up in {where}", where=_THE_ANSWER)
    if answer.kind == "quaternion":
        values = _quaternion(text)
    elif answer.kind == "numbers":
        values = _plain_numbers(text, len(answer.values))
    else:
        values = _points(text, answer.dim, len(answer.values))
    for entry in values:
        if not all(math.isfinite(x) for x in entry):
            raise AnswerError("a value is too large to compute with (infinite)")
    return values


def _plain_numbers(text: str, count: int) -> tuple[tuple[float, ...], ...]:
    # Parentheses around a list, "(21, 18)", only group it; around one expression, "(1+2)*3",
    # they belong to it.
    for start, end in reversed(_groups(text)):
        inner = text[start + 1 : end - 1]
        if any(_top_has(inner, sep) for sep in ",;") or len(_split_top(inner, None)) > 1:
            text = f"{text[:start]} {inner} {text[end:]}"
    return tuple((x,) for x in _numbers(text, _THE_ANSWER, count))


def _points(text: str, dim: int, count: int) -> tuple[tuple[float, ...], ...]:
    groups = _groups(text)
    if groups:
        points = []
        for start, end in groups:
            inner = text[start + 1 : end - 1]
            p = _numbers(inner, f"({inner})", dim)
            if len(p) != dim:
                raise AnswerError(
                    "({group}) has {count} coordinates; a point here has {dim}",
                    group=inner,
                    count=len(p),
                    dim=dim,
                )
            points.append(tuple(p))
        return tuple(points)
    flat = _numbers(text, _THE_ANSWER, count * dim)
    if len(flat) % dim:
        raise AnswerError(
            "{count} numbers do not make points of {dim} coordinates; write them as (x, y)",
            count=len(flat),
            dim=dim,
        )
    return tuple(tuple(flat[i : i + dim]) for i in range(0, len(flat), dim))


def _quaternion(text: str) -> tuple[tuple[float, ...], ...]:
    body, factor = text, 1.0
    groups = _groups(text)
    if len(groups) == 1 and groups[0][1] == len(text):
        start, end = groups[0]
        body = text[start + 1 : end - 1]
        prefix = text[:start].strip().removesuffix("*").strip()
        if prefix not in ("", "Q", "q"):
            factor = _evaluate(prefix, prefix)
    values = _numbers(body, _THE_QUATERNION, 4)
    if len(values) != 4:
        raise AnswerError(
            "a quaternion has 4 components (w, x, y, z), you typed {count}", count=len(values)
        )
    return (tuple(factor * v for v in values),)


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
    if len(want) > 1 and _reordered(typed, want, tol):
        msg = _message(
            exercise,
            "wrong_order",
            translated(
                "The values are right but in another order: type them in the order {order}.",
                order=", ".join(answer.labels),
            ),
        )
        return CheckResult(False, "wrong_order", (msg,), (detail,))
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


def _reordered(typed, want, tol: float) -> bool:
    """Whether each typed entry is some other expected entry (each used once)."""
    free = list(range(len(typed)))
    for w in want:
        match = next((i for i in free if _distance(typed[i], w) <= tol), None)
        if match is None:
            return False
        free.remove(match)
    return True


def _distance(a, b) -> float:
    # hypot, not a sum of squares: an answer of 1e300 is far off, not an overflow.
    return math.hypot(*(x - y for x, y in zip(a, b)))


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
