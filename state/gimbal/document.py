"""The gimbal lab's document: one Euler sequence and its three angles, no Qt.

The pose (sequence, angles) is the content: it is undone, saved and checked. Every change goes
through an intent (``set_angle``, ``set_sequence``, ``set_orientation`` ...) that validates,
pushes one undoable command with a translated label and announces the change only when the
pose really changed. Changing the sequence or the frame keeps the object's orientation: the
angles are read again for the new sequence (``transforms.euler.matrix_to_euler``), so a
student sees the same airplane on a new set of rings.

View settings (the lock tolerance, the plotted path, toggles) are not content: no undo step,
not in files; the widgets keep them in QSettings. Everything the views draw is derived here
once per pose (:meth:`Gimbal.derived`), from ``transforms.gimbal``.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import re
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from state import i18n
from state.events import Signal
from state.i18n import N_, tr, tr_lang
from state.notation import NotationError, evaluate_expression, parse_block
from state.undo import SetValueCommand, UndoStack
from transforms import euler, gimbal
from transforms import quaternion as Q
from transforms.errors import TransformError

FRAMES = ("intrinsic", "extrinsic")
PATHS = ("slerp", "spin")
FILE_KEYS = ("sequence", "angles_deg")
#: Outer, middle, inner ring radii (world units); the airplane (1.6 long) fits in the inner.
RING_RADII = (1.55, 1.3, 1.05)
RING_TUBE = 0.035
#: A lost direction this close (cos) to a world axis's positive half is drawn the other way.
LOST_OFF_AXIS_COS = math.cos(math.radians(25.0))
#: Beyond this many times the object's rate the angles are said to race (about 11.5° from lock).
NEAR_LOCK_RATE = 5.0
RING_LABELS = (N_("Turn the outer ring"), N_("Turn the middle ring"), N_("Turn the inner ring"))
# The other undo labels, given as literals where the intents are called (tr() in _push).
UNDO_LABELS = (
    N_("Set Euler angles"),
    N_("Change sequence"),
    N_("Change frame"),
    N_("Rotate the airplane"),
    N_("Switch to the other solution"),
    N_("Follow the path"),
    N_("Open file"),
    N_("New document"),
    N_("Open lesson step"),
    N_("Go to gimbal lock"),
)
# A slerp right through lock (its end is E(ZYX, −30°, 130°, 20°), the other triple of which
# this is): at β = 90° α and γ jump by exactly 180°.
DEFAULT_PATH_START = (-30.0, 45.0, 20.0)  # ZYX degrees
DEFAULT_PATH_END = (150.0, 50.0, -160.0)
DEFAULT_SPIN_AXIS = (0.0, 1.0, 0.2)
#: Angles beyond this many degrees either way are refused: 1e20 rad leaves no digit of the
#: turn it names (the rotation would be float noise) and its label would cross the view.
MAX_ANGLE_DEG = 36000.0


class GimbalError(ValueError):
    """A value the gimbal cannot take; ``str()`` is in the interface language, ``en`` in
    English (the command line, lesson files)."""

    def __init__(self, en: str, cs: str | None = None) -> None:
        super().__init__(cs if (cs and i18n.language() == "cs") else en)
        self.en, self.cs = en, cs or en

    def localized(self, lang: str) -> str:
        return self.cs if lang == "cs" else self.en


def _both(template: str, **fields) -> GimbalError:
    """A GimbalError in both languages from one registered template."""
    lang = i18n.language()
    try:
        i18n.set_language("en")
        en = tr(template, **fields)
        i18n.set_language("cs")
        cs = tr(template, **fields)
    finally:
        i18n.set_language(lang)
    return GimbalError(en, cs)


def _deg_text(x: float) -> str:
    d = math.degrees(x)
    r = round(d, 6)
    text = f"{r:.6f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def number_text(x: float, decimals: int = 1, lang: str | None = None) -> str:
    """``x`` with ``decimals`` decimals as the lab shows numbers: a real minus sign, never
    "−0.0", and the decimal comma in Czech (``lang``; default the interface language)."""
    text = f"{x:.{decimals}f}"
    if float(text) == 0.0:
        text = text.lstrip("-")
    if (lang or i18n.language()) == "cs":
        text = text.replace(".", ",")
    return text.replace("-", "−")


def degrees_text(x: float, decimals: int = 1, lang: str | None = None) -> str:
    """An angle (radians) as the lab shows it in degrees, without the degree sign."""
    return number_text(math.degrees(x), decimals, lang)


def list_separator(lang: str | None = None) -> str:
    """Between numbers of a list: "; " in Czech (where the comma is the decimal one)."""
    return "; " if (lang or i18n.language()) == "cs" else ", "


def euler_text(seq: str, angles) -> str:
    """``E(ZYX, 40°, 90°, 10°)``: the notation of a pose, in degrees, parses back to it."""
    return f"E({seq}, " + ", ".join(f"{_deg_text(a)}°" for a in angles) + ")"


def check_sequence(seq) -> str:
    """``seq`` if it is one of the 24 names, else GimbalError with a suggestion."""
    if isinstance(seq, str) and seq in euler.SEQUENCES:
        return seq
    names = ", ".join(euler.SEQUENCES[:12])
    text = str(seq)
    candidates = [s for s in euler.SEQUENCES if s.isupper() == (text.upper() == text)]
    hint = None
    if isinstance(seq, str) and seq.upper() in euler.SEQUENCES:
        hint = seq.upper()
    else:
        close = difflib.get_close_matches(text, candidates, n=1, cutoff=0.5)
        hint = close[0] if close else None
    if hint:
        return _raise(
            N_(
                "unknown Euler sequence {seq}; did you mean {hint}? Use one of the twelve {names} "
                "(upper case intrinsic, lower case extrinsic)"
            ),
            seq=repr(text),
            hint=hint,
            names=names,
        )
    return _raise(
        N_(
            "unknown Euler sequence {seq}; use one of the twelve {names} (upper case intrinsic, "
            "lower case extrinsic)"
        ),
        seq=repr(text),
        names=names,
    )


def _raise(template, **fields):
    raise _both(template, **fields)


def check_angles(angles, first: int = 1) -> tuple[float, float, float]:
    """Three finite floats (radians) of at most MAX_ANGLE_DEG, or GimbalError naming the bad
    one (counted from ``first``)."""
    try:
        values = [float(a) for a in angles]
    except (TypeError, ValueError):
        raise GimbalError("the Euler angles must be three numbers") from None
    if len(values) != 3:
        raise GimbalError(f"the Euler angles must be three numbers, got {len(values)}")
    for i, v in enumerate(values, first):
        check_angle(v, i)
    return tuple(v + 0.0 for v in values)


def check_angle(value: float, n: int) -> float:
    """One angle (radians) as check_angles takes it; ``n`` names it in the message."""
    if not math.isfinite(value):
        raise _both(
            N_("angle {n} is not a finite number (NaN or infinite); the angles stay as they were"),
            n=n,
        )
    if abs(value) > math.radians(MAX_ANGLE_DEG):
        raise _both(
            N_(
                "angle {n} is {value}°; an angle may be at most {limit}° either way (100 turns); "
                "the angles stay as they were"
            ),
            n=n,
            value=f"{math.degrees(value):.10g}".replace("e+", "e"),
            limit=f"{MAX_ANGLE_DEG:.0f}",
        )
    return value


def parse_euler(text: str, angle_unit: str = "deg") -> tuple[str, tuple[float, float, float]]:
    """``"E(ZYX, 40, 90, 10)"`` → ("ZYX", radians); GimbalError with the notation's message."""
    try:
        block = parse_block(str(text), dim=3, angle_unit=angle_unit)
    except NotationError as exc:
        raise GimbalError(exc.localized("en"), exc.localized("cs")) from None
    if block.kind != "E" or block.inverted or not block.enabled:
        raise _both(
            N_("give Euler angles as E(SEQ, a, b, c), e.g. E(ZYX, 40, 90, 10); got {kind}"),
            kind=block.to_text(),
        )
    return block.seq, check_angles(block.params)


def parse_angle(text: str, index: int, angle_unit: str = "deg") -> float:
    """One angle typed in a field: an expression ("90/2", "pi/4", "45deg"); in Czech with
    the decimal comma too ("80,5": one angle has no other use for a comma)."""
    text = str(text)
    if i18n.language() == "cs":
        text = re.sub(r"(?<=\d),(?=\d)", ".", text)
    try:
        value = evaluate_expression(str(text), angle=True, angle_unit=angle_unit)
    except NotationError as exc:
        raise GimbalError(
            *(
                tr_lang(lang, "angle {n}: {reason}", n=index + 1, reason=exc.localized(lang))
                for lang in ("en", "cs")
            )
        ) from None
    return check_angle(value, index + 1)


@dataclass(frozen=True)
class Pose:
    """The content of the document: a sequence and its written angles (radians)."""

    sequence: str = "ZYX"
    angles: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self):
        object.__setattr__(self, "sequence", check_sequence(self.sequence))
        object.__setattr__(self, "angles", check_angles(self.angles))

    @property
    def frame(self) -> str:
        return "intrinsic" if self.sequence.isupper() else "extrinsic"

    def matrix(self) -> np.ndarray:
        return euler.euler_to_matrix(self.sequence, self.angles)

    def quaternion(self) -> np.ndarray:
        return Q.from_matrix(self.matrix())

    def text(self) -> str:
        return euler_text(self.sequence, self.angles)

    def with_sequence(self, seq: str) -> Pose:
        """The same orientation named in ``seq`` (principal angles, scipy's lock rule)."""
        seq = check_sequence(seq)
        if seq == self.sequence:
            return self
        ea = euler.matrix_to_euler(seq, self.matrix())
        return Pose(seq, tuple(ea.angles.tolist()))


@dataclass(frozen=True)
class GimbalSettings:
    """How the lab shows things: view state, never undo steps, never in files."""

    lock_tolerance: float = 1.0  # degrees from the lock pole that count as locked
    decimals: int = 1  # of the angles shown
    show_axes: bool = True  # the three current rotation axes as arrows
    show_labels: bool = True
    path: str = "slerp"  # the plotted rotation: "slerp" from start to end, or "spin"
    path_start: tuple[float, float, float] = DEFAULT_PATH_START  # E(ZYX, …) in degrees
    path_end: tuple[float, float, float] = DEFAULT_PATH_END
    spin_axis: tuple[float, float, float] = DEFAULT_SPIN_AXIS

    def validated(self) -> GimbalSettings:
        problems = []
        tol = self.lock_tolerance
        if not (isinstance(tol, (int, float)) and math.isfinite(tol) and 0.001 <= tol <= 30):
            problems.append(f"lock_tolerance must be from 0.001° to 30°, not {tol!r}")
        if not isinstance(self.decimals, int) or not 0 <= self.decimals <= 6:
            problems.append(f"decimals must be a whole number from 0 to 6, not {self.decimals!r}")
        if self.path not in PATHS:
            problems.append(f"path must be one of {PATHS}, not {self.path!r}")
        for name in ("path_start", "path_end", "spin_axis"):
            v = getattr(self, name)
            if len(v) != 3 or not all(isinstance(c, (int, float)) and math.isfinite(c) for c in v):
                problems.append(f"{name} must be three finite numbers")
            elif name != "spin_axis" and any(abs(c) > MAX_ANGLE_DEG for c in v):
                problems.append(f"{name} must be angles of at most {MAX_ANGLE_DEG:g}° either way")
        if not problems and math.hypot(*self.spin_axis) < 1e-9:
            problems.append("spin_axis must not be the zero vector")
        if problems:
            raise ValueError("; ".join(problems))
        return self


class Derived:
    """What the views draw for one pose, computed on first use and kept until it changes."""

    def __init__(self, pose: Pose, tolerance_deg: float) -> None:
        self.pose = pose
        self.tolerance = math.radians(tolerance_deg)

    @cached_property
    def matrix(self) -> np.ndarray:
        return self.pose.matrix()

    @cached_property
    def quaternion(self) -> np.ndarray:
        return Q.from_matrix(self.matrix)

    @cached_property
    def intrinsic(self) -> tuple[str, tuple[int, int, int]]:
        return gimbal.intrinsic_form(self.pose.sequence)

    @cached_property
    def factors(self) -> list[tuple[str, int, np.ndarray]]:
        """The product R = R₁·R₂·R₃ from the outer ring in: (axis, written angle, 3x3)."""
        axes, order = self.intrinsic
        return [(a, i, euler.axis_rotation(a, self.pose.angles[i])) for a, i in zip(axes, order)]

    @cached_property
    def frames(self) -> list[np.ndarray]:
        return gimbal.ring_frames(self.pose.sequence, self.pose.angles)

    @cached_property
    def axes(self) -> np.ndarray:
        return gimbal.rotation_axes(self.pose.sequence, self.pose.angles, self.frames)

    @cached_property
    def scene(self):
        """Where the view puts its items (``state.gimbal.scene.Scene``)."""
        from state.gimbal.scene import build_scene  # the scene module builds on this one

        return build_scene(self)

    @cached_property
    def lock_distance(self) -> float:
        return gimbal.lock_distance(self.pose.sequence, self.pose.angles)

    @property
    def locked(self) -> bool:
        """Within the tolerance the student sees of gimbal lock."""
        return self.lock_distance <= self.tolerance

    @cached_property
    def rate_factor(self) -> float:
        return gimbal.rate_factor(self.pose.sequence, self.pose.angles)

    @property
    def near_lock(self) -> bool:
        return self.locked or self.rate_factor >= NEAR_LOCK_RATE

    @cached_property
    def lock_pole(self) -> float:
        return gimbal.lock_pole(self.pose.sequence, self.pose.angles)

    @cached_property
    def lock_sign(self) -> int:
        """+1: at the nearest lock R depends only on α + γ; −1: only on α − γ."""
        return gimbal.lock_combination(self.pose.sequence, self.lock_pole)

    @cached_property
    def lost_direction(self) -> np.ndarray:
        """The direction no small change of the angles turns about (a line: either sign is
        it). The sign drawn is the one off the world axes' positive halves, where the view
        draws the axes: along one, its arrow and the axis's would hide each other."""
        v = gimbal.lost_direction(self.pose.sequence, self.pose.angles, self.axes)
        return -v if float(np.max(v)) > LOST_OFF_AXIS_COS else v

    @cached_property
    def extraction(self) -> euler.EulerAngles:
        """The angles as read back from the matrix: ``locked`` when they sit exactly at lock,
        where the third written angle is 0 (as scipy does)."""
        return euler.matrix_to_euler(self.pose.sequence, self.matrix)

    @property
    def exactly_locked(self) -> bool:
        return self.extraction.locked

    @cached_property
    def other_solution(self) -> tuple[float, float, float]:
        return tuple(gimbal.other_solution(self.pose.sequence, self.pose.angles).tolist())

    def rates_for(self, omega) -> np.ndarray | None:
        """The written angles' rates for the world angular velocity ``omega`` (None at lock)."""
        try:
            return gimbal.angle_rates(self.pose.sequence, self.pose.angles, omega)
        except TransformError:
            return None

    @cached_property
    def names(self) -> list[NameRow]:
        """The orientation in all 24 sequences (the "one orientation, many names" table)."""
        rows = []
        for seq in euler.SEQUENCES:
            ea = euler.matrix_to_euler(seq, self.matrix)
            angles = tuple(ea.angles.tolist())
            distance = gimbal.lock_distance(seq, angles)
            rows.append(
                NameRow(
                    seq,
                    angles,
                    ea.locked,
                    distance <= self.tolerance,
                    tuple(gimbal.other_solution(seq, angles).tolist()),
                )
            )
        return rows


@dataclass(frozen=True)
class NameRow:
    sequence: str
    angles: tuple[float, float, float]
    exactly_locked: bool  # the extraction set the third angle to 0
    near: bool  # within the lock tolerance
    other: tuple[float, float, float]


class Gimbal:
    """What the student works on in the gimbal lab."""

    def __init__(self) -> None:
        self.pose = Pose()
        self.settings = GimbalSettings()
        self.undo_stack = UndoStack()
        self.pose_changed = Signal()  # (old, new)
        self.settings_changed = Signal()  # (old, new)
        self.changed = Signal()  # any change of content
        self._derived: Derived | None = None

    # -- reading --

    @property
    def sequence(self) -> str:
        return self.pose.sequence

    @property
    def angles(self) -> tuple[float, float, float]:
        return self.pose.angles

    @property
    def frame(self) -> str:
        return self.pose.frame

    def derived(self) -> Derived:
        d = self._derived
        if d is None or d.pose is not self.pose:
            d = self._derived = Derived(self.pose, self.settings.lock_tolerance)
        return d

    # -- low-level setters --

    def _set_pose(self, pose: Pose) -> None:
        if pose == self.pose:
            return
        old, self.pose = self.pose, pose
        self.pose_changed.emit(old, pose)
        self.changed.emit()

    def _set_settings(self, settings: GimbalSettings) -> None:
        settings.validated()
        if settings == self.settings:
            return
        old, self.settings = self.settings, settings
        if old.lock_tolerance != settings.lock_tolerance:
            self._derived = None
        self.settings_changed.emit(old, settings)

    def _push(self, new: Pose, label: str, merge_key=None) -> None:
        if new == self.pose:
            return
        self.undo_stack.push(
            SetValueCommand(self._set_pose, self.pose, new, label=tr(label), merge_key=merge_key)
        )

    # -- intents (undoable) --

    def set_pose(self, sequence: str, angles, label: str = "Set Euler angles", merge_key=None):
        self._push(Pose(sequence, check_angles(angles)), label, merge_key)

    def set_angle(self, index: int, value: float, merge_key=None) -> None:
        """Written angle ``index`` (0, 1, 2) to ``value`` radians; the label names its ring."""
        if index not in (0, 1, 2):
            raise GimbalError(f"there are angles 0, 1 and 2, not {index!r}")
        if not isinstance(value, (int, float)):
            raise GimbalError(f"angle {index + 1} must be a number, not {value!r}")
        check_angle(float(value), index + 1)
        angles = list(self.pose.angles)
        angles[index] = float(value)
        ring = self.ring_of_angle(index)
        self._push(Pose(self.sequence, tuple(angles)), RING_LABELS[ring], merge_key)

    def set_angle_text(self, index: int, text: str, merge_key=None) -> None:
        self.set_angle(index, parse_angle(text, index), merge_key)

    def set_angles(self, angles, label: str = "Set Euler angles", merge_key=None) -> None:
        self._push(Pose(self.sequence, check_angles(angles)), label, merge_key)

    def set_sequence(self, seq: str, label: str = "Change sequence") -> None:
        """Another sequence for the same orientation (the rings are rebuilt)."""
        self._push(self.pose.with_sequence(seq), label)

    def set_frame(self, frame: str) -> None:
        """Intrinsic (upper case) or extrinsic (lower case) with the same letters."""
        if frame not in FRAMES:
            raise GimbalError(f"the frame is intrinsic or extrinsic, not {frame!r}")
        seq = self.sequence.upper() if frame == "intrinsic" else self.sequence.lower()
        self.set_sequence(seq, "Change frame")

    def set_orientation(self, q, label: str = "Rotate the airplane", merge_key=None) -> None:
        """The airplane to orientation ``q`` (w, x, y, z); the angles follow (principal
        values of the current sequence, so they jump where the extraction does)."""
        try:
            R = Q.to_matrix(q)
        except TransformError as exc:
            raise GimbalError(str(exc)) from None
        ea = euler.matrix_to_euler(self.sequence, R)
        self._push(Pose(self.sequence, tuple(ea.angles.tolist())), label, merge_key)

    def set_euler_text(self, text: str, label: str = "Set Euler angles") -> None:
        seq, angles = parse_euler(text)
        self._push(Pose(seq, angles), label)

    def switch_to_other_solution(self) -> None:
        self.set_angles(self.derived().other_solution, "Switch to the other solution")

    def end_drag(self) -> None:
        """A slider or ring drag ended: the next change is a new undo step."""
        self.undo_stack.end_merge()

    def update_settings(self, **changes) -> None:
        """View settings: no undo step, the document stays as saved."""
        self._set_settings(dataclasses.replace(self.settings, **changes).validated())

    # -- helpers for the views --

    def ring_of_angle(self, index: int) -> int:
        """Which ring (0 outer, 1 middle, 2 inner) carries written angle ``index``."""
        _, order = gimbal.intrinsic_form(self.sequence)
        return order.index(index)

    def angle_of_ring(self, ring: int) -> int:
        _, order = gimbal.intrinsic_form(self.sequence)
        return order[ring]

    # -- the file section and a fresh start (the lab contract) --

    def to_dict(self) -> dict:
        return {
            "sequence": self.sequence,
            "angles_deg": [math.degrees(a) for a in self.angles],
        }

    def load_dict(self, data: dict, *, undoable: bool = True, label: str = "Open file") -> None:
        pose = read_pose_dict(data)
        if undoable:
            self._push(pose, label)
        else:
            self._set_pose(pose)

    def reset(self, label: str = "New document") -> None:
        self._push(Pose(), label)


def read_pose_dict(data) -> Pose:
    """A file's document section as a Pose; ValueError naming the key."""
    if not isinstance(data, dict):
        raise ValueError("the document section must be a JSON object")
    unknown = set(data) - set(FILE_KEYS)
    if unknown:
        raise ValueError(
            f"unknown keys in the gimbal document: {', '.join(sorted(unknown))} "
            f"(known: {', '.join(FILE_KEYS)})"
        )
    seq = data.get("sequence", "ZYX")
    try:
        seq = check_sequence(seq)
    except GimbalError as exc:
        raise ValueError(f"'sequence': {exc.en}") from None
    raw = data.get("angles_deg", [0, 0, 0])
    if (
        not isinstance(raw, list)
        or len(raw) != 3
        or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in raw)
    ):
        raise ValueError("'angles_deg' must be a list of three numbers (degrees)")
    try:
        angles = check_angles([math.radians(v) for v in raw])
    except GimbalError as exc:
        raise ValueError(f"'angles_deg': {exc.en}") from None
    return Pose(seq, angles)
