"""The quaternion lab's document: the arcball's orientation, the calculator's inputs, the
complex numbers, the two key orientations of the interpolation, and the object.

Content is one immutable :class:`QuaternionContent`; every intent validates its input first
(the calculator's texts through ``state.quat_expr``, so an error names its column), pushes an
undoable command and announces the change only when the value really changed, so a bad input
leaves the last good state. View settings (:class:`QuaternionSettings`) are not content.

The derived values the views show (the calculator's results, the interpolation's samples,
the complex product) are computed once per content in ``state.quaternion.calculator``,
``interpolation`` and ``complex`` and cached here.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from state.events import Signal
from state.i18n import NC_, tr_ctx
from state.notation import NotationError
from state.quat_expr import evaluate, locate
from state.undo import SetValueCommand, UndoStack
from transforms import quaternion as Q

OBJECTS = ("airplane", "letter_f")
# A bare angle in the texts is in degrees, as in the notation's default; pi means radians and
# a deg/°/rad suffix always wins. Output angles are shown in both units, so no unit setting
# changes what a saved text means.
ANGLE_UNIT = "deg"
CONSTRAINT_FRAMES = ("view", "object")
#: The calculator's and the interpolation's text inputs, in the order the lab shows them.
TEXT_FIELDS = ("q", "r", "v", "z", "w", "key0", "key1")
#: What each text must be: a quaternion, a vector, a complex number, or a rotation.
FIELD_KINDS = {
    "q": "quaternion",
    "r": "quaternion",
    "v": "vector",
    "z": "complex",
    "w": "complex",
    "key0": "rotation",
    "key1": "rotation",
}
_LABELS = {
    "q": NC_("undo", "Edit q"),
    "r": NC_("undo", "Edit r"),
    "v": NC_("undo", "Edit v"),
    "z": NC_("undo", "Edit z"),
    "w": NC_("undo", "Edit w"),
    "key0": NC_("undo", "Edit key 1"),
    "key1": NC_("undo", "Edit key 2"),
}
#: The names a field's expression may use: the values of the fields before it.
FIELD_NAMES = {"r": ("q",), "v": ("q", "r"), "key1": ("key0",)}
MAX_TEXT = 500
FILE_KEYS = ("object", "orientation", *TEXT_FIELDS, "t", "shortest")
# The interpolation parameter may extrapolate, within reason (the view keeps the objects).
T_RANGE = (-10.0, 10.0)
_PURE_TOL = 1e-12
#: The largest size (and the inverse of the smallest, but 0) of q, r, v, z and w: the
#: calculator's products of three of them stay finite and its inverses non-zero.
SIZE_LIMIT = 1e100


@dataclass(frozen=True)
class QuaternionContent:
    """Everything a student changes in the lab (immutable; the lesson kind's "work")."""

    object: str = "airplane"
    orientation: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    q: str = "R(120, 1, 1, 1)"
    r: str = "R(90, 0, 0, 1)"
    v: str = "V(1, 2, 3)"
    z: str = "2 + i"
    w: str = "1 + i"
    key0: str = "Q(1, 0, 0, 0)"
    key1: str = "E(ZYX, 150, 40, 60)"
    t: float = 0.5
    shortest: bool = True


@dataclass(frozen=True)
class QuaternionSettings:
    """How the lab is shown: view state, never undo steps, never in files."""

    decimals: int = 3
    exact: bool = True
    compare_trackball: bool = False
    constraint_frame: str = "view"  # Shift-drag turns about the view's or the object's axes
    show_double_arc: bool = True  # draw where the drag takes p0: twice the arc

    def validated(self) -> QuaternionSettings:
        problems = []
        if self.constraint_frame not in CONSTRAINT_FRAMES:
            problems.append(
                f"constraint_frame must be one of {CONSTRAINT_FRAMES}, "
                f"not {self.constraint_frame!r}"
            )
        if not isinstance(self.decimals, int) or not 0 <= self.decimals <= 12:
            problems.append(f"decimals must be a whole number from 0 to 12, not {self.decimals!r}")
        if problems:
            raise ValueError("; ".join(problems))
        return self


def _short(x: float) -> str:
    return f"{x:.6g}"


def _value_text(q: np.ndarray) -> str:
    return "(" + ", ".join(_short(c) for c in q) + ")"


def evaluate_field(
    name: str, text: str, angle_unit: str = "deg", names: dict | None = None
) -> np.ndarray:
    """The value of field ``name`` (a quaternion (4,), a vector (3,), a complex number (2,) as
    (re, im), or a unit quaternion for a rotation), or NotationError naming the column.

    ``names`` are the values the expression may use (``FIELD_NAMES``)."""
    if name not in FIELD_KINDS:
        raise ValueError(f"unknown field {name!r}; the fields are {', '.join(TEXT_FIELDS)}")
    if not isinstance(text, str):
        raise NotationError.build(1, "expected an expression, found nothing")
    if len(text) > MAX_TEXT:
        raise NotationError.build(1, "the text is too long (at most {n} characters)", n=MAX_TEXT)
    result = evaluate(text, angle_unit, names=names)
    value = result.quaternion
    kind = FIELD_KINDS[name]
    if kind != "rotation":
        _within_reach(name, value)
    if kind == "quaternion":
        return value
    if kind == "vector":
        if abs(value[0]) > _PURE_TOL * max(1.0, float(np.max(np.abs(value)))):
            raise NotationError.build(
                1,
                "{field} must be a vector V(x, y, z) (a quaternion with real part 0), got {value}",
                field=name,
                value=_value_text(value),
            )
        return value[1:] + 0.0
    if kind == "complex":
        if value[2] != 0.0 or value[3] != 0.0:
            column = locate(text, lambda q: q[2] != 0.0 or q[3] != 0.0, angle_unit, names)
            raise NotationError.build(
                column or 1,
                "{field} is a complex number a + bi, so it has no j or k part; got {value}",
                field=name,
                value=_value_text(value),
            )
        return value[:2] + 0.0
    # A rotation: a non-zero quaternion, used normalised.
    if result.kind == "scalar" and value[0] != 0.0:
        raise NotationError.build(
            1,
            "{field} must be a rotation (a quaternion), got the number {value}; give e.g. "
            "R(90, 0, 0, 1)",
            field=_field_word(name),
            value=_short(value[0]),
        )
    if result.kind == "vector":
        raise NotationError.build(
            1,
            "{field} must be a rotation (a quaternion), got the vector {value}; write "
            "Q(0, x, y, z) for the half turn about it",
            field=_field_word(name),
            value=_value_text(value[1:]),
        )
    if Q.norm(value) == 0.0:
        raise NotationError.build(
            1,
            "{field} must be a rotation: the zero quaternion is none; give e.g. R(90, 0, 0, 1)",
            field=_field_word(name),
        )
    return Q.normalize(value)


def _within_reach(name: str, value: np.ndarray) -> None:
    """The calculator squares, multiplies and inverts what it is given (|q|², q·q*, q·v·q*,
    q⁻¹ = q*/|q|²): a value beyond ``SIZE_LIMIT`` (or, not 0, below its inverse) would show
    ∞ or 0 there, so it is refused, as ``quat`` refuses a result that overflows."""
    size = Q.norm(value)
    if size > SIZE_LIMIT:
        raise NotationError.build(
            1,
            "{field} is too large for the calculator (|{field}| = {value}): its square and its "
            "products would overflow; keep it below {limit}",
            field=name,
            value=f"{size:.3g}",
            limit=f"{SIZE_LIMIT:g}",
        )
    if 0.0 < size < 1.0 / SIZE_LIMIT:
        raise NotationError.build(
            1,
            "{field} is too small for the calculator (|{field}| = {value}): its square would "
            "underflow to 0 and its inverse overflow; keep it above {limit} (or exactly 0)",
            field=name,
            value=f"{size:.3g}",
            limit=f"{1.0 / SIZE_LIMIT:g}",
        )


def _field_word(name: str) -> str:
    return {"key0": "key 1", "key1": "key 2"}.get(name, name)


def evaluate_fields(content: QuaternionContent) -> dict:
    """Every field's value (see :func:`evaluate_field`), each with the values before it.

    A NotationError says in ``field`` which text it is about."""
    out: dict[str, np.ndarray] = {}
    for name in TEXT_FIELDS:
        names = {n: out[n] for n in FIELD_NAMES.get(name, ()) if n in out}
        try:
            out[name] = evaluate_field(name, getattr(content, name), ANGLE_UNIT, names)
        except NotationError as exc:
            exc.field = name
            raise
    return out


def unit_orientation(q) -> tuple[float, float, float, float]:
    """A valid orientation: 4 finite numbers, not all zero, normalised (ValueError if not)."""
    try:
        u = Q.normalize(q)
    except Exception as exc:  # noqa: BLE001 - TransformError or worse: one message
        raise ValueError(
            f"the orientation must be a non-zero quaternion (w, x, y, z): {exc}"
        ) from None
    return tuple(float(c) + 0.0 for c in u)


def validate_content(content: QuaternionContent) -> QuaternionContent:
    """``content`` with its orientation normalised, or an error saying what is wrong:
    ValueError for the object, the orientation or t; NotationError (with the column and the
    ``field``) for a text."""
    if content.object not in OBJECTS:
        raise ValueError(f"unknown object {content.object!r}; use one of {', '.join(OBJECTS)}")
    orientation = unit_orientation(content.orientation)
    t = content.t
    if isinstance(t, bool) or not isinstance(t, (int, float)) or not math.isfinite(t):
        raise ValueError(f"t must be a finite number, not {t!r}")
    if not T_RANGE[0] <= t <= T_RANGE[1]:
        raise ValueError(f"t must lie between {T_RANGE[0]:g} and {T_RANGE[1]:g}, not {t:g}")
    if not isinstance(content.shortest, bool):
        raise ValueError("shortest must be true or false")
    evaluate_fields(content)
    return dataclasses.replace(content, orientation=orientation, t=float(t))


@dataclass
class _Derived:
    content: QuaternionContent | None = None
    fields: dict | None = None
    calculator: object = None
    interpolation: object = None
    complex: object = None


class QuaternionDocument:
    """What the student works on in the quaternion lab (the lab contract's document)."""

    def __init__(self) -> None:
        self.content = QuaternionContent()
        self.settings = QuaternionSettings()
        self.undo_stack = UndoStack()
        self.orientation_changed = Signal()
        self.object_changed = Signal()
        self.calculator_changed = Signal()  # q, r or v
        self.complex_changed = Signal()  # z or w
        self.interpolation_changed = Signal()  # keys, t, shortest
        self.settings_changed = Signal()  # (old, new)
        self.changed = Signal()  # any change of content
        self._derived = _Derived()

    # -- the one low-level setter: validate, store, announce real changes only --

    def _set_content(self, content: QuaternionContent) -> None:
        if content == self.content:
            return
        old, self.content = self.content, content
        if old.orientation != content.orientation:
            self.orientation_changed.emit()
        if old.object != content.object:
            self.object_changed.emit()
        if (old.q, old.r, old.v) != (content.q, content.r, content.v):
            self.calculator_changed.emit()
        if (old.z, old.w) != (content.z, content.w):
            self.complex_changed.emit()
        if (old.key0, old.key1, old.t, old.shortest) != (
            content.key0,
            content.key1,
            content.t,
            content.shortest,
        ):
            self.interpolation_changed.emit()
        self.changed.emit()

    def _push(self, new: QuaternionContent, label: str, merge_key=None) -> None:
        # ``label`` arrives in the interface language (undo labels are tr_ctx("undo", ...)).
        if new == self.content:
            return
        self.undo_stack.push(
            SetValueCommand(self._set_content, self.content, new, label, merge_key)
        )

    def check(self, content: QuaternionContent) -> QuaternionContent:
        """``content`` as the document takes it (see :func:`validate_content`)."""
        return validate_content(content)

    def set_content(self, content: QuaternionContent, label: str, merge_key=None) -> None:
        self._push(self.check(content), label, merge_key)

    # -- intents --

    def set_orientation(self, q, label: str | None = None, merge_key=None) -> None:
        """A new orientation of the object (an arcball drag passes a merge_key)."""
        new = dataclasses.replace(self.content, orientation=unit_orientation(q))
        self._push(new, label or tr_ctx("undo", "Turn object"), merge_key)

    def set_text(self, name: str, text: str, merge_key=None) -> None:
        """Set a text field (``TEXT_FIELDS``); a NotationError keeps the last good value.

        The fields after it that use its value (``FIELD_NAMES``) are checked again, so an
        edit that would break one of them is refused with that field's message."""
        if name not in TEXT_FIELDS:
            raise ValueError(f"unknown field {name!r}; the fields are {', '.join(TEXT_FIELDS)}")
        new = dataclasses.replace(self.content, **{name: text.strip()})
        self.set_content(new, tr_ctx("undo", _LABELS[name]), merge_key)

    def check_text(self, name: str, text: str) -> None:
        """Raise what :meth:`set_text` would raise for ``text``, and change nothing."""
        if name not in TEXT_FIELDS:
            raise ValueError(f"unknown field {name!r}; the fields are {', '.join(TEXT_FIELDS)}")
        self.check(dataclasses.replace(self.content, **{name: text.strip()}))

    def set_object(self, name: str) -> None:
        self.set_content(
            dataclasses.replace(self.content, object=name), tr_ctx("undo", "Change object")
        )

    def set_t(self, t: float, merge_key=None) -> None:
        self.set_content(
            dataclasses.replace(self.content, t=t), tr_ctx("undo", "Change t"), merge_key
        )

    def set_shortest(self, on: bool) -> None:
        self.set_content(
            dataclasses.replace(self.content, shortest=bool(on)), tr_ctx("undo", "Shortest path")
        )

    def set_key(self, index: int, q) -> None:
        """Key ``index`` (0 or 1) of the interpolation from a quaternion (the arcball's)."""
        name = ("key0", "key1")[index]
        u = unit_orientation(q)
        text = "Q(" + ", ".join(repr(c) for c in u) + ")"
        label = tr_ctx("undo", _LABELS[name])
        self.set_content(dataclasses.replace(self.content, **{name: text}), label)

    def update_settings(self, **changes) -> None:
        """Change view settings: no undo step, the document stays as saved."""
        new = dataclasses.replace(self.settings, **changes).validated()
        if new == self.settings:
            return
        old, self.settings = self.settings, new
        self.settings_changed.emit(old, new)

    # -- the file section and a fresh start (the lab contract) --

    def to_dict(self) -> dict:
        c = self.content
        return {
            "object": c.object,
            "orientation": list(c.orientation),
            **{name: getattr(c, name) for name in TEXT_FIELDS},
            "t": c.t,
            "shortest": c.shortest,
        }

    def content_from_dict(self, data: dict) -> QuaternionContent:
        """The content of a file section, validated (ValueError naming the key)."""
        if not isinstance(data, dict):
            raise ValueError("the document section must be a JSON object")
        unknown = set(data) - set(FILE_KEYS)
        if unknown:
            raise ValueError(f"unknown keys in the document: {', '.join(sorted(unknown))}")
        base = QuaternionContent()
        values = {}
        for key in FILE_KEYS:
            if key in data:
                values[key] = data[key]
        for name in TEXT_FIELDS:
            if name in values and not isinstance(values[name], str):
                raise ValueError(f"'{name}' must be a text in the calculator's notation")
        if "orientation" in values:
            o = values["orientation"]
            if not isinstance(o, list) or len(o) != 4:
                raise ValueError("'orientation' must be 4 numbers [w, x, y, z]")
            try:
                values["orientation"] = unit_orientation([float(c) for c in o])
            except (TypeError, ValueError) as exc:
                raise ValueError(f"'orientation': {exc}") from None
        content = dataclasses.replace(base, **values)
        try:
            return self.check(content)
        except NotationError as exc:
            where = getattr(exc, "field", "text")
            raise ValueError(f"'{where}': {exc.localized('en')}") from None

    def load_dict(self, data: dict, *, undoable: bool = True, label: str | None = None) -> None:
        """Load a file section; everything is validated before anything changes."""
        content = self.content_from_dict(data)
        if undoable:
            self._push(content, label or tr_ctx("undo", "Open file"))
        else:
            self._set_content(content)

    def replace_content(self, content: QuaternionContent, label: str) -> None:
        """All of the content at once, as one undo step (a lesson step, Reset step)."""
        self.set_content(content, label)

    def reset(self, label: str | None = None) -> None:
        """A fresh document (File → New) as one undo step; view settings stay."""
        self._push(QuaternionContent(), label or tr_ctx("undo", "New document"))

    # -- derived values (views ask these; computed once per content) --

    def _refresh(self) -> _Derived:
        d = self._derived
        if d.content is not self.content:
            d.content = self.content
            d.fields = evaluate_fields(self.content)
            d.calculator = d.interpolation = d.complex = None
        return d

    def values(self) -> dict:
        """Every field's value (the content is valid, so this never raises)."""
        return self._refresh().fields

    def calculator(self):
        from state.quaternion.calculator import calculate

        d = self._refresh()
        if d.calculator is None:
            d.calculator = calculate(d.fields["q"], d.fields["r"], d.fields["v"])
        return d.calculator

    def interpolation(self):
        from state.quaternion.interpolation import Interpolation

        d = self._refresh()
        if d.interpolation is None:
            c = self.content
            d.interpolation = Interpolation(d.fields["key0"], d.fields["key1"], c.shortest)
        return d.interpolation

    def complex(self):
        from state.quaternion.complex import ComplexProduct

        d = self._refresh()
        if d.complex is None:
            d.complex = ComplexProduct.of(d.fields["z"], d.fields["w"])
        return d.complex

    @property
    def orientation(self) -> np.ndarray:
        return np.array(self.content.orientation)
