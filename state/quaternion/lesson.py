"""The quaternion lab's lesson kind: a step's state, goals on the arcball's orientation, on the
calculator's values (signed quaternions), the complex product and the interpolation, with
parameter constraints; the student's work is the lab's content (``QuaternionContent``).

Goals (``[steps.exercise.goal]``), all the keys given must be met:

- ``orientation = [w, x, y, z]``: the object's orientation, up to sign (q and −q are the
  same orientation); ``directions = [{ of = [1, 0, 0], to = [0, 0, 1] }]``: the object's own
  vectors must point that way; ``within_deg`` how far off either may be (default: the
  exercise's tolerance as a quaternion distance for ``orientation``, 5° for ``directions``);
- ``value`` names a computed value (``CALCULATOR_VALUES``, ``"zw"`` or ``"w"`` of the complex
  numbers, ``"slerp"`` the SLERP at t) and ``quaternion`` (signed!), ``vector`` or ``complex``
  gives what it must equal;
- ``t`` and ``shortest``: the interpolation's parameter and switch;
- constraints: ``forbid`` / ``require`` name functions or names (``inv``, ``R``, ``i``) the
  texts ``in`` (default: the texts of the value) must not / must use; ``factors`` names the
  factors the text must be the product of, each exactly once and nothing else (``["i", "j",
  "k"]``: ``k * i * j``, not ``-(k * j * i)``); ``keep`` names texts that must still have the
  step's value (the data of the exercise);
- ``text`` (cs, en): the goal in words, shown instead of the line made from the keys. The made
  line never names a quaternion, an orientation or a t the student has to find.
"""

from __future__ import annotations

import dataclasses
import math
import re
from dataclasses import dataclass
from typing import Any

import numpy as np

from state.i18n import N_, tr_ctx, tr_lang
from state.lessons.kinds import LessonKind
from state.lessons.model import (
    CheckResult,
    GoalDetail,
    LocalizedText,
    Message,
    Step,
    message,
    solved_message,
    translated,
)
from state.lessons.reader import Invalid, Reader, type_name, unknown_value
from state.notation import NotationError
from state.quat_expr import FUNCTIONS
from state.quaternion.calculator import CALCULATOR_VALUES, calculate
from state.quaternion.complex import ComplexProduct
from state.quaternion.document import (
    ANGLE_UNIT,
    OBJECTS,
    TEXT_FIELDS,
    QuaternionContent,
    QuaternionDocument,
    evaluate_field,
    evaluate_fields,
    validate_content,
)
from state.quaternion.interpolation import Interpolation
from transforms import quaternion as Q

PANELS = ("arcball", "readout", "calculator", "complex", "slerp", "opcount")
STATE_KEYS = (
    "object",
    "orientation",
    *TEXT_FIELDS,
    "t",
    "shortest",
    "compare",
    "constraint_frame",
    "panels",
)
GOAL_KEYS = (
    "orientation",
    "directions",
    "within_deg",
    "value",
    "quaternion",
    "vector",
    "complex",
    "t",
    "shortest",
    "forbid",
    "require",
    "factors",
    "in",
    "keep",
    "text",
)
COMPLEX_VALUES = ("z", "w", "zw")
VALUES = (*CALCULATOR_VALUES, *COMPLEX_VALUES, "slerp")
QUATERNION_VALUES = tuple(
    v for v in VALUES if v not in ("v", "rotated", "z", "w", "zw")
)  # values a `quaternion` goal may name
VECTOR_VALUES = ("v", "rotated")
# The texts each value is computed from: the default of `in` for forbid and require.
VALUE_FIELDS = {
    "q": ("q",),
    "r": ("r",),
    "v": ("v",),
    "rotated": ("q", "v"),
    "z": ("z",),
    "w": ("w",),
    "zw": ("z", "w"),
    "slerp": ("key0", "key1"),
}
FEEDBACK_KEYS = (
    "solved",
    "not_yet",
    "negated",
    "conjugate",
    "wrong_order",
    "not_unit",
    "too_far",
    "wrong_path",
    "forbidden_name",
    "missing_name",
    "wrong_factors",
    "changed_input",
)
DIRECTION_KEYS = ("of", "to")
DEFAULT_DIRECTION_DEG = 5.0
_NAME = re.compile(r"[^\W\d]\w*")
# Names a text can use: the functions, i j k, pi and the field names it may refer to.
KNOWN_NAMES = (*FUNCTIONS, "i", "j", "k", "pi", *TEXT_FIELDS)


@dataclass(frozen=True)
class StepState:
    content: QuaternionContent
    panels: tuple[str, ...]
    compare: bool = False
    constraint_frame: str = "view"


@dataclass(frozen=True)
class Direction:
    of: tuple[float, float, float]
    to: tuple[float, float, float]


@dataclass(frozen=True)
class Goal:
    orientation: tuple[float, ...] | None = None
    directions: tuple[Direction, ...] = ()
    within_deg: float | None = None
    value: str | None = None
    quaternion: tuple[float, ...] | None = None
    vector: tuple[float, ...] | None = None
    complex: tuple[float, float] | None = None
    t: float | None = None
    shortest: bool | None = None
    forbid: tuple[str, ...] = ()
    require: tuple[str, ...] = ()
    factors: tuple[str, ...] = ()
    fields: tuple[str, ...] = ()  # where forbid, require and factors look
    keep: tuple[str, ...] = ()
    text: LocalizedText | None = None


# ---- work as text -----------------------------------------------------------------------------

WORK_KEYS = ("object", "orientation", *TEXT_FIELDS, "t", "shortest")


def content_to_text(content: QuaternionContent) -> str:
    """One ``key = value`` line per part of the content; :func:`content_from_text` reads it."""
    o = content.orientation
    lines = [
        f"object = {content.object}",
        "orientation = Q(" + ", ".join(repr(float(c)) for c in o) + ")",
    ]
    lines += [f"{name} = {getattr(content, name)}" for name in TEXT_FIELDS]
    lines += [f"t = {content.t!r}", f"shortest = {'true' if content.shortest else 'false'}"]
    return "\n".join(lines)


def content_from_text(text: str, base: QuaternionContent) -> QuaternionContent:
    """``base`` with the parts ``text`` gives (``key = value`` per line or separated by ';').

    ValueError with a readable message for an unknown key or a bad value."""
    if not isinstance(text, str):
        raise ValueError("the work must be text of `key = value` lines")
    values: dict[str, Any] = {}
    for raw in re.split(r"[;\n]", text):
        line = raw.strip()
        if not line:
            continue
        key, sep, value = line.partition("=")
        key, value = key.strip(), value.strip()
        if not sep or not key:
            raise ValueError(f"{line!r} is not `key = value` (the keys are {', '.join(WORK_KEYS)})")
        if key not in WORK_KEYS:
            raise ValueError(unknown_value(key, WORK_KEYS).replace("value", "key", 1))
        if key in values:
            raise ValueError(f"`{key}` is given twice")
        if key == "object":
            if value not in OBJECTS:
                raise ValueError(f"object: {unknown_value(value, OBJECTS)}")
            values[key] = value
        elif key == "orientation":
            try:
                values[key] = tuple(evaluate_field("key0", value, ANGLE_UNIT).tolist())
            except NotationError as exc:
                raise ValueError(f"orientation: {exc.localized('en')}") from None
        elif key == "t":
            try:
                from state.notation import evaluate_expression

                values[key] = evaluate_expression(value, angle=False)
            except NotationError as exc:
                raise ValueError(f"t: {exc.localized('en')}") from None
        elif key == "shortest":
            if value.lower() not in ("true", "false"):
                raise ValueError(f"shortest must be true or false, not {value!r}")
            values[key] = value.lower() == "true"
        else:
            values[key] = value
    content = dataclasses.replace(base, **values)
    try:
        return validate_content(content)
    except NotationError as exc:
        raise ValueError(f"{getattr(exc, 'field', 'text')}: {exc.localized('en')}") from None


def names_in(text: str) -> set[str]:
    """The names a text uses (functions, i, j, k, pi, field names, units)."""
    return set(_NAME.findall(text))


_PRODUCT_PUNCTUATION = re.compile(r"[\s()*·⋅∙]+")


def is_product_of(text: str, factors) -> bool:
    """``text`` is a product of exactly ``factors``, each once, in any order and grouping
    (``(k * i) * j``): nothing but those names, ``*`` and parentheses, so neither a sign
    (``-(k * j * i)``) nor a number nor a factor more (``i * j * k * i * i * -1``)."""
    rest = _PRODUCT_PUNCTUATION.sub(" ", text).split()
    return sorted(rest) == sorted(factors) and "**" not in text


# ---- the kind ---------------------------------------------------------------------------------


class QuaternionLessonKind(LessonKind):
    lab_id = "quaternion"
    state_keys = STATE_KEYS
    goal_keys = GOAL_KEYS
    feedback_keys = FEEDBACK_KEYS
    solution_hint = 'the work that solves it as `key = value` lines, e.g. "q = R(120, 1, 1, 1)"'
    initial_key = "state"

    # -- reading --

    def read_state(self, raw, r: Reader, step: int, panels) -> StepState:
        return _read_state(raw, r, step, panels)

    def read_goal(self, raw, state: StepState, r: Reader, step: int) -> Goal:
        return _read_goal(raw, state, r, step)

    def read_solution(self, value, state: StepState, r: Reader, step: int):
        text = r.string(value, step, "exercise.solution", self.solution_hint)
        if not text.strip():
            raise r.error(step, "exercise.solution", f"is empty; write {self.solution_hint}")
        try:
            work = content_from_text(text, state.content)
        except ValueError as exc:
            raise r.error(step, "exercise.solution", f"{exc}; write {self.solution_hint}") from None
        return text, work

    # -- checking --

    def check(self, step: Step, work, *, view=None) -> CheckResult:
        return check_work(step, work)

    def initial_work(self, state: StepState) -> QuaternionContent:
        return state.content

    def goal_text(self, step: Step, lang: str) -> str:
        return goal_text(step, lang)

    # -- the document --

    def new_document(self) -> QuaternionDocument:
        return QuaternionDocument()

    def apply_state(self, document: QuaternionDocument, state: StepState, *, label=None, **_):
        document.update_settings(
            compare_trackball=state.compare, constraint_frame=state.constraint_frame
        )
        document.replace_content(state.content, label or tr_ctx("undo", "Open lesson step"))
        if label is None:
            document.undo_stack.clear()

    def apply_work(self, document: QuaternionDocument, work: QuaternionContent, label: str):
        document.replace_content(work, label)

    def work_of(self, document: QuaternionDocument) -> QuaternionContent:
        return document.content

    def work_to_text(self, work: QuaternionContent) -> str:
        return content_to_text(work)

    def work_from_text(self, text: str, step: Step) -> QuaternionContent:
        return content_from_text(text, step.state.content)


# ---- reading a step ---------------------------------------------------------------------------


def _read_state(raw, r: Reader, index: int, panel_names) -> StepState:
    before = len(r.errors)
    values: dict[str, Any] = {}
    base = QuaternionContent()
    for key in raw:
        value = raw[key]
        where = f"state.{key}"
        try:
            if key == "object":
                values["object"] = r.choice(value, index, where, OBJECTS)
            elif key == "orientation":
                values["orientation"] = _orientation(value, r, index, where)
            elif key in TEXT_FIELDS:
                values[key] = r.string(value, index, where, _FIELD_HINTS[key])
            elif key == "t":
                values["t"] = r.number(value, index, where, "the interpolation parameter t")
            elif key == "shortest":
                values["shortest"] = r.boolean(value, index, where)
        except Invalid:
            pass
    compare, frame, panels = False, "view", tuple(panel_names)
    try:
        if "compare" in raw:
            compare = r.boolean(raw["compare"], index, "state.compare")
        if "constraint_frame" in raw:
            frame = r.choice(
                raw["constraint_frame"], index, "state.constraint_frame", ("view", "object")
            )
        if "panels" in raw:
            panels = r.panels(raw["panels"], index, "state.panels", panel_names)
    except Invalid:
        pass
    if len(r.errors) > before:
        raise Invalid()
    content = dataclasses.replace(base, **values)
    try:
        content = validate_content(content)
    except NotationError as exc:
        field = getattr(exc, "field", "q")
        raise r.error(
            index,
            f"state.{field}",
            f"{exc.localized('en')} in {getattr(content, field)!r}; {_FIELD_HINTS[field]}",
        ) from None
    except ValueError as exc:
        raise r.error(index, "state", str(exc)) from None
    return StepState(content, panels, compare, frame)


_FIELD_HINTS = {
    "q": 'a quaternion in the calculator\'s notation, e.g. "Q(1, 0, 0, 0)" or "R(90, 0, 0, 1)"',
    "r": 'a quaternion in the calculator\'s notation, e.g. "R(90, 1, 0, 0)"',
    "v": 'a vector, e.g. "V(1, 2, 3)"',
    "z": 'a complex number, e.g. "2 + i"',
    "w": 'a complex number, e.g. "1 + i"',
    "key0": 'a rotation, e.g. "Q(1, 0, 0, 0)" or "E(ZYX, 90, 0, 0)"',
    "key1": 'a rotation, e.g. "R(120, 0, 0, 1)"',
}


def _orientation(value, r: Reader, index: int, where: str) -> tuple[float, ...]:
    """A rotation as [w, x, y, z] or as text ("R(90, 0, 0, 1)"), normalised."""
    if isinstance(value, str):
        try:
            return tuple(evaluate_field("key0", value, ANGLE_UNIT).tolist())
        except NotationError as exc:
            raise r.error(
                index,
                where,
                f"{exc.localized('en')} in {value!r}; give a rotation such as "
                '"R(90, 0, 0, 1)" or [w, x, y, z]',
            ) from None
    q = r.coords(value, index, where, 4, "a quaternion [w, x, y, z]")
    if math.hypot(*q) < 1e-12:
        raise r.error(index, where, "is the zero quaternion, which is no orientation")
    return tuple(Q.normalize(q).tolist())


def _names(value, r: Reader, index: int, key: str) -> tuple[str, ...]:
    if not isinstance(value, list) or not value or not all(isinstance(v, str) for v in value):
        raise r.error(
            index,
            key,
            f'must be a non-empty array of names such as ["inv", "R"], got {type_name(value)}',
        )
    out = []
    for i, name in enumerate(value, 1):
        if name not in KNOWN_NAMES:
            raise r.error(index, f"{key}[{i}]", unknown_value(name, KNOWN_NAMES))
        out.append(name)
    return tuple(out)


def _fields(value, r: Reader, index: int, key: str) -> tuple[str, ...]:
    if not isinstance(value, list) or not value:
        raise r.error(
            index, key, f'must be a non-empty array of texts such as ["q"], got {type_name(value)}'
        )
    return tuple(r.choice(v, index, f"{key}[{i}]", TEXT_FIELDS) for i, v in enumerate(value, 1))


def _read_goal(raw, state: StepState, r: Reader, index: int) -> Goal:
    key = "exercise.goal"
    before = len(r.errors)
    values: dict[str, Any] = {}

    def field(name, fn):
        if name in raw:
            try:
                values[name] = fn(raw[name])
            except Invalid:
                pass

    where = lambda name: f"{key}.{name}"  # noqa: E731
    field("orientation", lambda v: _orientation(v, r, index, where("orientation")))
    field("directions", lambda v: _directions(v, r, index, where("directions")))
    field(
        "within_deg",
        lambda v: _positive(
            r.number(v, index, where("within_deg"), "degrees, e.g. 5"),
            r,
            index,
            where("within_deg"),
        ),
    )
    field("value", lambda v: r.choice(v, index, where("value"), VALUES))
    field(
        "quaternion",
        lambda v: r.coords(v, index, where("quaternion"), 4, "a quaternion [w, x, y, z]"),
    )
    field("vector", lambda v: r.coords(v, index, where("vector"), 3, "a vector [x, y, z]"))
    field("complex", lambda v: r.coords(v, index, where("complex"), 2, "a complex number [re, im]"))
    field("t", lambda v: r.number(v, index, where("t"), "the interpolation parameter t"))
    field("shortest", lambda v: r.boolean(v, index, where("shortest")))
    field("forbid", lambda v: _names(v, r, index, where("forbid")))
    field("require", lambda v: _names(v, r, index, where("require")))
    field("factors", lambda v: _names(v, r, index, where("factors")))
    field("in", lambda v: _fields(v, r, index, where("in")))
    field("keep", lambda v: _fields(v, r, index, where("keep")))
    field("text", lambda v: r.localized(v, index, where("text"), "goal in words"))
    if len(r.errors) > before:
        raise Invalid()
    value = values.get("value")
    targets = [k for k in ("quaternion", "vector", "complex") if k in values]
    if len(targets) > 1:
        raise r.error(
            index, key, f"give one of `quaternion`, `vector` or `complex`, not {', '.join(targets)}"
        )
    if targets and value is None:
        raise r.error(
            index,
            where("value"),
            f"`{targets[0]}` needs `value`, the value it is about ({', '.join(VALUES)})",
        )
    if value is not None and not targets:
        raise r.error(
            index,
            where("value"),
            "`value` needs `quaternion`, `vector` or `complex`: what it must equal",
        )
    if targets:
        allowed = {
            "quaternion": QUATERNION_VALUES,
            "vector": VECTOR_VALUES,
            "complex": COMPLEX_VALUES,
        }[targets[0]]
        if value not in allowed:
            raise r.error(
                index,
                where("value"),
                f'"{value}" is not a {targets[0]}; a `{targets[0]}` goal is about one of '
                + ", ".join(allowed),
            )
    checks = ("orientation", "directions", "quaternion", "vector", "complex", "t", "shortest")
    if not any(k in values for k in checks):
        raise r.error(
            index,
            key,
            "the goal checks nothing about the work; give `orientation`, `directions`, `value` "
            "with `quaternion`/`vector`/`complex`, `t` or `shortest` (forbid, require and keep "
            "only restrict how it is reached)",
        )
    if "within_deg" in values and not ("orientation" in values or "directions" in values):
        raise r.error(
            index,
            where("within_deg"),
            "applies to `orientation` and `directions`; add one or remove it",
        )
    fields = values.get("in") or (VALUE_FIELDS.get(value, ("q", "r")) if value else TEXT_FIELDS)
    return Goal(
        orientation=values.get("orientation"),
        directions=values.get("directions", ()),
        within_deg=values.get("within_deg"),
        value=value,
        quaternion=values.get("quaternion"),
        vector=values.get("vector"),
        complex=values.get("complex"),
        t=values.get("t"),
        shortest=values.get("shortest"),
        forbid=values.get("forbid", ()),
        require=values.get("require", ()),
        factors=values.get("factors", ()),
        fields=tuple(fields),
        keep=values.get("keep", ()),
        text=values.get("text"),
    )


def _positive(x: float, r: Reader, index: int, key: str) -> float:
    if not 0 < x <= 180:
        raise r.error(index, key, f"must be above 0 and at most 180 degrees, got {x:g}")
    return x


def _directions(value, r: Reader, index: int, key: str) -> tuple[Direction, ...]:
    example = "[{ of = [1, 0, 0], to = [0, 0, 1] }]"
    if not isinstance(value, list) or not value or not all(isinstance(d, dict) for d in value):
        raise r.error(index, key, f"must be an array like {example}, got {type_name(value)}")
    out, ok = [], True
    for i, item in enumerate(value, 1):
        item_key = f"{key}[{i}]"
        n = len(r.errors)
        r.keys(item, DIRECTION_KEYS, DIRECTION_KEYS, index, item_key, "a direction")
        vecs = []
        for k in DIRECTION_KEYS:
            if k in item:
                try:
                    v = r.coords(item[k], index, f"{item_key}.{k}", 3, "a direction [x, y, z]")
                    if math.hypot(*v) < 1e-12:
                        raise r.error(
                            index, f"{item_key}.{k}", "is the zero vector; give a direction"
                        )
                    vecs.append(v)
                except Invalid:
                    pass
        if len(r.errors) > n or len(vecs) != 2:
            ok = False
            continue
        out.append(Direction(*vecs))
    if not ok:
        raise Invalid()
    return tuple(out)


# ---- checking ---------------------------------------------------------------------------------


def value_of(content: QuaternionContent, name: str):
    """The computed value ``name`` of ``content`` (see :data:`VALUES`), or None."""
    fields = evaluate_fields(content)
    if name in COMPLEX_VALUES:
        if name == "zw":
            p = ComplexProduct.of(fields["z"], fields["w"]).product
            return np.array([p.real, p.imag])
        return fields[name]
    if name == "slerp":
        return Interpolation(fields["key0"], fields["key1"], content.shortest).slerp_quaternion(
            content.t
        )
    return calculate(fields["q"], fields["r"], fields["v"]).value(name)


def _angle_deg(q0, q1) -> float:
    return math.degrees(Q.to_axis_angle(Q.qmul(q1, Q.conjugate(q0)))[1])


def _m(exercise, key: str, msgid: str, /, **fields) -> Message:
    """The message for ``key`` in both languages (the author's own when the exercise has
    one); ``msgid`` is an English literal with its Czech in the catalogue."""
    text = translated(msgid, **fields)
    return message(exercise, key, text.cs, text.en)


def check_work(step: Step, work: QuaternionContent) -> CheckResult:
    ex = step.exercise
    goal: Goal = ex.goal
    tol = ex.tolerance
    details: list[GoalDetail] = []
    problems: list[Message] = []  # why the result is not right, most specific first
    constraints: list[Message] = []  # how it was reached, when that is not allowed

    q_now = np.array(work.orientation)
    if goal.orientation is not None:
        want = np.array(goal.orientation)
        if goal.within_deg is not None:
            miss, limit = _angle_deg(q_now, want), goal.within_deg
        else:
            miss = min(float(np.linalg.norm(q_now - want)), float(np.linalg.norm(q_now + want)))
            limit = tol
        details.append(GoalDetail("orientation", miss <= limit, miss, limit))
        if miss > limit:
            problems.append(
                _m(ex, "too_far", N_("The object is not in the target orientation yet."))
            )
    if goal.directions:
        limit = goal.within_deg or DEFAULT_DIRECTION_DEG
        rot = Q.to_matrix(q_now)
        worst = 0.0
        for d in goal.directions:
            got = rot @ np.array(d.of)
            want = np.array(d.to) / np.linalg.norm(d.to)
            cos = float(got @ want) / float(np.linalg.norm(got))
            worst = max(worst, math.degrees(math.acos(max(-1.0, min(1.0, cos)))))
        details.append(GoalDetail("directions", worst <= limit, worst, limit))
        if worst > limit:
            problems.append(
                _m(
                    ex,
                    "too_far",
                    N_("The object does not point the right way yet: about {angle}° off."),
                    angle=f"{worst:.0f}",
                )
            )
    if goal.value is not None:
        got = value_of(work, goal.value)
        want = np.array(goal.quaternion or goal.vector or goal.complex, dtype=float)
        miss = math.inf if got is None else float(np.linalg.norm(np.asarray(got) - want))
        details.append(GoalDetail(goal.value, miss <= tol, miss, tol))
        if miss > tol:
            problems.append(_value_miss(ex, goal, work, got, want, tol))
    if goal.t is not None:
        miss = abs(work.t - goal.t)
        details.append(GoalDetail("t", miss <= tol, miss, tol))
        if miss > tol:
            problems.append(_m(ex, "not_yet", N_("The parameter t is not right yet.")))
    if goal.shortest is not None:
        ok = work.shortest == goal.shortest
        details.append(GoalDetail("shortest", ok, 0.0 if ok else 1.0, 0.0))
        if not ok:
            problems.append(
                _m(
                    ex,
                    "wrong_path",
                    N_("The shortest-path switch is the other way from what the exercise asks."),
                )
            )
    # Constraints: how the work may be reached.
    used = set()
    for name in goal.fields:
        used |= names_in(getattr(work, name))
    forbidden = [n for n in goal.forbid if n in used]
    if forbidden:
        details.append(GoalDetail("forbid", False, float(len(forbidden)), 0.0))
        constraints.append(
            _m(
                ex,
                "forbidden_name",
                N_("This exercise does not allow {names}; write it another way."),
                names=", ".join(forbidden),
            )
        )
    missing = [n for n in goal.require if n not in used]
    if missing:
        details.append(GoalDetail("require", False, float(len(missing)), 0.0))
        constraints.append(
            _m(
                ex,
                "missing_name",
                N_("This exercise asks you to use {names}."),
                names=", ".join(missing),
            )
        )
    if goal.factors:
        texts = [getattr(work, name) for name in goal.fields]
        if not all(is_product_of(text, goal.factors) for text in texts):
            details.append(GoalDetail("factors", False, 1.0, 0.0))
            constraints.append(
                _m(
                    ex,
                    "wrong_factors",
                    N_(
                        "Write a product of {names}, each exactly once, and nothing else: no "
                        "sign, no number, no other factor."
                    ),
                    names=", ".join(goal.factors),
                )
            )
    changed = []
    if goal.keep:
        # The data as values, not as texts: Q(1,1,1,1) is Q(1, 1, 1, 1).
        now, start = evaluate_fields(work), evaluate_fields(step.state.content)
        changed = [n for n in goal.keep if not np.allclose(now[n], start[n], rtol=0, atol=1e-12)]
    if changed:
        details.append(GoalDetail("keep", False, float(len(changed)), 0.0))
        constraints.append(
            _m(
                ex,
                "changed_input",
                N_("The exercise's data changed ({names}); Reset step brings them back."),
                names=", ".join(changed),
            )
        )
    solved = not problems and not constraints
    if solved:
        return CheckResult(True, "solved", (solved_message(ex),), tuple(details))
    messages = tuple(problems[:1] + constraints) if problems else tuple(constraints)
    return CheckResult(False, messages[0].key, messages, tuple(details))


def _value_miss(ex, goal: Goal, work, got, want, tol) -> Message:
    if got is None:
        return _m(
            ex,
            "not_yet",
            N_(
                "This value does not exist yet (the zero quaternion has no inverse and no "
                "direction)."
            ),
        )
    got = np.asarray(got, dtype=float)
    if goal.quaternion is not None:
        if np.linalg.norm(-got - want) <= tol:
            return _m(
                ex,
                "negated",
                N_(
                    "That is −q: the same rotation (q and −q rotate alike), but the exercise asks "
                    "for the quaternion of the other sign."
                ),
            )
        conj = np.array([got[0], -got[1], -got[2], -got[3]])
        if np.linalg.norm(conj - want) <= tol:
            return _m(
                ex,
                "conjugate",
                N_("That is the conjugate of the target: the same axis, turning the other way."),
            )
        if goal.value in ("product", "reverse"):
            other = value_of(work, "reverse" if goal.value == "product" else "product")
            if other is not None and np.linalg.norm(np.asarray(other) - want) <= tol:
                return _m(
                    ex,
                    "wrong_order",
                    N_(
                        "Right factors, wrong order: q·r ≠ r·q. The rotation “first q, then r” "
                        "is r·q."
                    ),
                )
        n_got, n_want = np.linalg.norm(got), np.linalg.norm(want)
        if n_got > 0 and n_want > 0 and np.linalg.norm(got / n_got - want / n_want) <= tol:
            return _m(
                ex,
                "not_unit",
                N_(
                    "Right direction, wrong length: the quaternion has |q| = {got}, the target "
                    "{want}."
                ),
                got=f"{n_got:.3g}",
                want=f"{n_want:.3g}",
            )
        return _m(ex, "not_yet", N_("The quaternion is not right yet."))
    if goal.vector is not None:
        return _m(ex, "not_yet", N_("The vector is not right yet."))
    return _m(ex, "not_yet", N_("The complex number is not right yet."))


# ---- the goal in words ------------------------------------------------------------------------

_VALUE_WORDS = {
    "q": "q",
    "r": "r",
    "v": "v",
    "product": "q·r",
    "reverse": "r·q",
    "conjugate": "q*",
    "inverse": "q⁻¹",
    "normalized": "q/|q|",
    "q_times_conjugate": "q·q*",
    "rotated": "q·v·q*",
    "z": "z",
    "w": "w",
    "zw": "z·w",
    "slerp": "SLERP(t)",
}


def _num(x: float, lang: str) -> str:
    x = round(float(x), 4)
    text = f"{x:.4f}".rstrip("0").rstrip(".") if x != 0 else "0"
    text = text.replace("-", "−")
    return text.replace(".", ",") if lang == "cs" else text


def _vec(v, lang: str) -> str:
    sep = "; " if lang == "cs" else ", "
    return "(" + sep.join(_num(c, lang) for c in v) + ")"


def _goal_parts(goal: Goal, lang: str) -> list[str]:
    """The goal's keys in words. A quaternion, an orientation or a t the student must find
    is not named: it would be the answer ("q = (0.7071, 0, 0, 0.7071)" for 90° about z). A
    vector or complex target is the task's own data (where v must go) and is named."""
    parts = []
    if goal.orientation is not None:
        parts.append(tr_lang(lang, "the object in the orientation the task asks for"))
    for d in goal.directions:
        a, b = _vec(d.of, lang), _vec(d.to, lang)
        parts.append(tr_lang(lang, "the object's {a} points along {b}", a=a, b=b))
    if goal.value is not None:
        word = _VALUE_WORDS[goal.value]
        if goal.complex is not None:
            a, b = goal.complex
            sign = "+" if b >= 0 else "−"
            parts.append(f"{word} = {_num(a, lang)} {sign} {_num(abs(b), lang)}i")
        elif goal.vector is not None:
            parts.append(f"{word} = {_vec(goal.vector, lang)}")
        else:
            parts.append(tr_lang(lang, "{value} as the task asks, with its sign", value=word))
    if goal.t is not None:
        parts.append(tr_lang(lang, "t as the task asks"))
    if goal.shortest is not None:
        parts.append(
            tr_lang(lang, "the shortest path on")
            if goal.shortest
            else tr_lang(lang, "the shortest path off")
        )
    return parts


def goal_text(step: Step, lang: str) -> str:
    """The goal in one or two plain lines (the player, hand-outs, grade)."""
    goal: Goal = step.exercise.goal
    if goal.text is not None:
        text = tr_lang(lang, "Goal: {parts}.", parts=goal.text(lang).rstrip("."))
    else:
        text = tr_lang(lang, "Goal: {parts}.", parts="; ".join(_goal_parts(goal, lang)))
    limits = []
    if goal.forbid:
        limits.append(tr_lang(lang, "Without {names}.", names=", ".join(goal.forbid)))
    if goal.require:
        limits.append(tr_lang(lang, "Use {names}.", names=", ".join(goal.require)))
    if goal.factors:
        limits.append(
            tr_lang(lang, "A product of {names}, each once.", names=", ".join(goal.factors))
        )
    if goal.keep:
        names = ", ".join(_field_title(name, lang) for name in goal.keep)
        limits.append(tr_lang(lang, "Keep {names} as given.", names=names))
    return text + ((" " + " ".join(limits)) if limits else "")


# The document's field names as the lab's views title them (key0 is "key 1 (t = 0)").
_FIELD_TITLES = {"key0": N_("key 1"), "key1": N_("key 2")}


def _field_title(name: str, lang: str) -> str:
    title = _FIELD_TITLES.get(name)
    return tr_lang(lang, title) if title else name


__all__ = [
    "FEEDBACK_KEYS",
    "GOAL_KEYS",
    "PANELS",
    "STATE_KEYS",
    "Goal",
    "QuaternionLessonKind",
    "StepState",
    "check_work",
    "content_from_text",
    "content_to_text",
    "goal_text",
    "is_product_of",
    "value_of",
]
