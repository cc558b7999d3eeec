"""The gimbal lab's lesson kind: a step's pose and view, goals on the orientation, the lock
and the angle triple, with feedback on the mistakes Euler angles invite (order, frame).

A step's state::

    [steps.state]
    euler = "E(ZYX, 0, 0, 0)"         # the pose the step starts from (degrees unless a unit)
    lock_tolerance = 1                # degrees from the pole that count as gimbal lock
    path = "spin"                     # what the plot shows: "slerp" or "spin"
    path_start = "E(ZYX, -40, 20, 30)"; path_end = "E(ZYX, 70, 86, -40)"; spin_axis = [0, 1, 0]
    panels = ["view", "angles", "lock"]

A goal (only the keys given are checked)::

    [steps.exercise.goal]
    orientation = "E(xyz, 10, 20, 30)"  # or [w, x, y, z], or a product of rotations
                                        # ("Rz(60) Ry(30) Rx(45)"): whatever angles reach it
    tolerance_deg = 1                   # how close the orientation must be (default 1°)
    sequence = "ZYX"                    # the gimbal the student must use
    lock = true                         # the rings must be in lock (within lock_tolerance)
    new_triple = true                   # not the step's own angles (a second solution)
    show_target = false                 # no see-through airplane: the student works the
                                        # orientation out (default true)
    keep = ["β", "γ"]                   # these angles stay as the step set them
    forbid = ["sequence", "other_solution"]  # controls that would skip the thinking

The solution is written as an E block: ``solution = "E(ZYX, 30, 20, 10)"``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from state.gimbal.document import (
    PATHS,
    Gimbal,
    GimbalError,
    GimbalSettings,
    Pose,
    check_sequence,
    euler_text,
    list_separator,
    number_text,
    parse_euler,
)
from state.i18n import N_, tr_lang
from state.lessons.kinds import LessonKind
from state.lessons.model import (
    CheckResult,
    GoalDetail,
    Message,
    Step,
    message,
    solved_message,
    translated,
)
from state.lessons.reader import Invalid, Reader, type_name
from state.notation import NotationError, parse_stack
from transforms import euler, gimbal
from transforms import quaternion as Q

PANELS = ("view", "angles", "lock", "matrix", "plot", "table")
STATE_KEYS = (
    "euler",
    "lock_tolerance",
    "path",
    "path_start",
    "path_end",
    "spin_axis",
    "panels",
)
GOAL_KEYS = (
    "orientation",
    "tolerance_deg",
    "sequence",
    "lock",
    "new_triple",
    "show_target",
    "keep",
    "forbid",
)
#: What ``forbid`` may name: ways to an answer that skip the thinking an exercise asks for.
#: "sequence": the Sequence and Frame menus and another sequence typed or clicked (the gimbal
#: stays the step's); "other_solution": Gimbal → Switch to the other solution and the Names
#: table's other-solution column.
FORBIDDEN = ("sequence", "other_solution")
GREEK = ("α", "β", "γ")
FEEDBACK_KEYS = (
    "solved",
    "not_yet",
    "close",
    "wrong_sequence",
    "wrong_order",
    "wrong_frame",
    "not_locked",
    "same_triple",
    "wrong_combination",
    "kept_changed",
)
DEFAULT_TOLERANCE_DEG = 1.0
#: A miss within this many tolerances is "close".
CLOSE_FACTOR = 5.0


@dataclass(frozen=True)
class GimbalWork:
    """What the student made: a pose (immutable)."""

    sequence: str
    angles: tuple[float, float, float]

    def matrix(self) -> np.ndarray:
        return euler.euler_to_matrix(self.sequence, self.angles)


@dataclass(frozen=True)
class GimbalStepState:
    euler_text: str
    sequence: str
    angles: tuple[float, float, float]
    lock_tolerance: float
    path: str
    path_start: tuple[float, float, float]
    path_end: tuple[float, float, float]
    spin_axis: tuple[float, float, float]
    panels: tuple[str, ...]


@dataclass(frozen=True)
class GimbalGoal:
    orientation: tuple[float, float, float, float] | None  # (w, x, y, z)
    orientation_text: str | None  # as the author wrote it, for the goal's line
    tolerance_deg: float
    sequence: str | None
    lock: bool
    new_triple: bool
    lock_tolerance: float
    show_target: bool = True  # the see-through airplane at the orientation
    pose: tuple[str, tuple[float, float, float]] | None = None  # the orientation's E block
    keep: tuple[int, ...] = ()  # written angles (0, 1, 2) that must stay the step's
    forbid: tuple[str, ...] = ()  # of FORBIDDEN


@dataclass(frozen=True)
class GimbalTarget:
    """What the lab shows and holds while an exercise is open (``GimbalLessonKind.target``):
    the see-through airplane's orientation (or None), the angles whose controls are held at
    the step's values, and the controls that are off (``FORBIDDEN``)."""

    orientation: tuple[float, float, float, float] | None = None
    keep: tuple[int, ...] = ()
    forbid: tuple[str, ...] = ()


def _settings_of(state: GimbalStepState, base: GimbalSettings | None) -> GimbalSettings:
    import dataclasses

    return dataclasses.replace(
        base or GimbalSettings(),
        lock_tolerance=state.lock_tolerance,
        path=state.path,
        path_start=state.path_start,
        path_end=state.path_end,
        spin_axis=state.spin_axis,
    ).validated()


class GimbalLessonKind(LessonKind):
    lab_id = "gimbal"
    state_keys = STATE_KEYS
    goal_keys = GOAL_KEYS
    feedback_keys = FEEDBACK_KEYS
    exercise_panels = ("angles",)
    solution_hint = 'the pose that solves it as an E block, e.g. "E(ZYX, 30, 20, 10)"'
    initial_key = "state.euler"

    # -- reading --

    def read_state(self, raw, r: Reader, step: int, panels) -> GimbalStepState:
        before = len(r.errors)
        text, seq, angles = "E(ZYX, 0°, 0°, 0°)", "ZYX", (0.0, 0.0, 0.0)
        if "euler" in raw:
            try:
                text, (seq, angles) = (
                    raw["euler"],
                    _read_euler(r, raw["euler"], step, "state.euler"),
                )
            except Invalid:
                pass
        tol = 1.0
        if "lock_tolerance" in raw:
            try:
                tol = r.number(raw["lock_tolerance"], step, "state.lock_tolerance", "degrees")
                if not 0.001 <= tol <= 30:
                    r.error(
                        step,
                        "state.lock_tolerance",
                        f"must be from 0.001 to 30 degrees, got {tol:g}",
                    )
            except Invalid:
                pass
        path = "slerp"
        if "path" in raw:
            try:
                path = r.choice(raw["path"], step, "state.path", PATHS)
            except Invalid:
                pass
        defaults = GimbalSettings()
        ends = {}
        for key in ("path_start", "path_end"):
            ends[key] = getattr(defaults, key)
            if key in raw:
                try:
                    s, a = _read_euler(r, raw[key], step, f"state.{key}")
                    zyx = euler.matrix_to_euler("ZYX", euler.euler_to_matrix(s, a)).degrees
                    ends[key] = tuple(float(v) for v in zyx)
                except Invalid:
                    pass
        axis = defaults.spin_axis
        if "spin_axis" in raw:
            try:
                axis = r.coords(raw["spin_axis"], step, "state.spin_axis", 3, "the spin axis")
                if math.hypot(*axis) < 1e-9:
                    r.error(
                        step,
                        "state.spin_axis",
                        "is the zero vector; give a direction such as [0, 1, 0]",
                    )
            except Invalid:
                pass
        shown = tuple(panels)
        if "panels" in raw:
            try:
                shown = r.panels(raw["panels"], step, "state.panels", panels)
            except Invalid:
                pass
        if len(r.errors) > before:
            raise Invalid()
        return GimbalStepState(
            euler_text=text,
            sequence=seq,
            angles=angles,
            lock_tolerance=float(tol),
            path=path,
            path_start=ends["path_start"],
            path_end=ends["path_end"],
            spin_axis=tuple(float(c) for c in axis),
            panels=shown,
        )

    def read_goal(self, raw, state: GimbalStepState, r: Reader, step: int) -> GimbalGoal:
        key = "exercise.goal"
        before = len(r.errors)
        r.keys(raw, GOAL_KEYS, (), step, key, "[steps.exercise.goal]")
        q = text = pose = None
        if "orientation" in raw:
            try:
                q, text, pose = _read_orientation(r, raw["orientation"], step, f"{key}.orientation")
            except Invalid:
                pass
        tol = DEFAULT_TOLERANCE_DEG
        if "tolerance_deg" in raw:
            try:
                tol = r.number(raw["tolerance_deg"], step, f"{key}.tolerance_deg", "degrees")
                if not 0.001 <= tol <= 45:
                    r.error(
                        step,
                        f"{key}.tolerance_deg",
                        f"must be from 0.001 to 45 degrees, got {tol:g}",
                    )
            except Invalid:
                pass
        seq = None
        if "sequence" in raw:
            value = raw["sequence"]
            if not isinstance(value, str):
                r.error(
                    step,
                    f"{key}.sequence",
                    f'must be a sequence such as "ZYX", got {type_name(value)}',
                )
            else:
                try:
                    seq = check_sequence(value)
                except GimbalError as exc:
                    r.error(step, f"{key}.sequence", exc.en)
        flags = {}
        for name in ("lock", "new_triple", "show_target"):
            flags[name] = name == "show_target"
            if name in raw:
                try:
                    flags[name] = r.boolean(raw[name], step, f"{key}.{name}")
                except Invalid:
                    pass
        if "orientation" not in raw and not flags["lock"]:
            r.error(
                step,
                key,
                "the goal checks nothing; give `orientation` (an E block or [w, x, y, z]) "
                "and/or `lock = true`",
            )
        keep: tuple[int, ...] = ()
        if "keep" in raw:
            try:
                names = _names(r, raw["keep"], step, f"{key}.keep", GREEK, "angle")
                keep = tuple(sorted(GREEK.index(n) for n in names))
                if len(keep) == 3:
                    r.error(step, f"{key}.keep", "keeps all three angles; leave one to change")
            except Invalid:
                pass
        forbid: tuple[str, ...] = ()
        if "forbid" in raw:
            try:
                forbid = _names(r, raw["forbid"], step, f"{key}.forbid", FORBIDDEN, "control")
            except Invalid:
                pass
        if "show_target" in raw and "orientation" not in raw:
            r.error(
                step,
                f"{key}.show_target",
                "there is no target to show without `orientation`",
            )
        if flags["new_triple"] and "orientation" not in raw:
            r.error(
                step,
                f"{key}.new_triple",
                "a second triple needs the orientation it must reach: add `orientation`",
            )
        if len(r.errors) > before:
            raise Invalid()
        return GimbalGoal(
            orientation=q,
            orientation_text=text,
            tolerance_deg=float(tol),
            sequence=seq,
            lock=flags["lock"],
            new_triple=flags["new_triple"],
            lock_tolerance=state.lock_tolerance,
            show_target=flags["show_target"],
            pose=pose,
            keep=keep,
            forbid=forbid,
        )

    def read_solution(self, value, state, r: Reader, step: int):
        seq, angles = _read_euler(r, value, step, "exercise.solution")
        return value, GimbalWork(seq, angles)

    # -- checking --

    def check(self, step: Step, work, *, view=None) -> CheckResult:
        return check_work(step, work)

    def initial_work(self, state: GimbalStepState) -> GimbalWork:
        return GimbalWork(state.sequence, state.angles)

    def goal_text(self, step: Step, lang: str) -> str:
        return goal_text(step.exercise.goal, lang)

    def target(self, step: Step) -> GimbalTarget | None:
        """What the lab shows and holds while the exercise is open: the see-through airplane
        at the goal's orientation (not for a goal that asks the student to work it out), the
        angles the goal keeps and the controls it forbids; None for a typed answer or a goal
        with none of them."""
        return goal_target(step)

    # -- the document --

    def new_document(self) -> Gimbal:
        return Gimbal()

    def apply_state(
        self, document: Gimbal, state: GimbalStepState, *, base_settings=None, label=None
    ):
        document.update_settings(
            **_settings_dict(_settings_of(state, base_settings or document.settings))
        )
        document.set_pose(state.sequence, state.angles, label or "Open lesson step")
        if label is None:
            document.undo_stack.clear()

    def apply_work(self, document: Gimbal, work: GimbalWork, label: str) -> None:
        document.set_pose(work.sequence, work.angles, label)

    def work_of(self, document: Gimbal) -> GimbalWork:
        return GimbalWork(document.sequence, document.angles)

    def work_to_text(self, work: GimbalWork) -> str:
        return euler_text(work.sequence, work.angles)

    def work_from_text(self, text: str, step: Step) -> GimbalWork:
        try:
            seq, angles = parse_euler(text)
        except GimbalError as exc:
            raise ValueError(exc.en) from None
        return GimbalWork(seq, angles)

    def work_changed(self, step: Step, work: GimbalWork) -> bool:
        start = self.initial_work(step.state)
        if work.sequence != start.sequence:
            return True
        return _angle_gap(work.angles, start.angles) > 1e-9


def _settings_dict(s: GimbalSettings) -> dict:
    import dataclasses

    return dataclasses.asdict(s)


def _read_euler(r: Reader, value, step, key) -> tuple[str, tuple[float, float, float]]:
    text = r.string(value, step, key, 'an E block such as "E(ZYX, 30, 20, 10)" (degrees)')
    try:
        return parse_euler(text)
    except GimbalError as exc:
        raise r.error(
            step, key, f'{exc.en} in {text!r}; write an E block such as "E(ZYX, 30, 20, 10)"'
        ) from None


def _read_orientation(r: Reader, value, step, key):
    if isinstance(value, str):
        if _one_e_block(value):
            seq, angles = _read_euler(r, value, step, key)
            q = Q.from_matrix(euler.euler_to_matrix(seq, angles))
            return tuple(q.tolist()), value, (seq, angles)
        return _read_product(r, value, step, key), value, None
    if isinstance(value, list):
        q = r.coords(value, step, key, 4, "a unit quaternion [w, x, y, z]")
        n = math.sqrt(sum(c * c for c in q))
        if n < 1e-9:
            raise r.error(step, key, "is the zero quaternion; give a rotation as [w, x, y, z]")
        return tuple(c / n for c in q), None, None
    raise r.error(
        step,
        key,
        f'must be an E block such as "E(xyz, 10, 20, 30)", a product of rotations such as '
        f'"Rz(60) Ry(30) Rx(45)" or a quaternion [w, x, y, z], got {type_name(value)}',
    )


def _names(r: Reader, value, step, key, names, what) -> tuple[str, ...]:
    """A list of some of ``names``, each once (``what`` names one in the messages)."""
    if not isinstance(value, list):
        example = ", ".join(f'"{n}"' for n in names[:2])
        raise r.error(step, key, f"must be an array such as [{example}], got {type_name(value)}")
    out, ok = [], True
    for i, item in enumerate(value, 1):
        try:
            name = r.choice(item, step, f"{key}[{i}]", tuple(names))
        except Invalid:
            ok = False
            continue
        if name in out:
            ok = False
            r.error(step, f"{key}[{i}]", f'"{name}" is listed twice; list each {what} once')
        out.append(name)
    if not ok:
        raise Invalid()
    return tuple(out)


def _one_e_block(text: str) -> bool:
    try:
        blocks = parse_stack(text, dim=3, angle_unit="deg").blocks
    except NotationError:
        return text.strip().startswith("E(")  # its message comes from the E reader
    return len(blocks) == 1 and blocks[0].kind == "E"


def _read_product(r: Reader, text: str, step, key) -> tuple[float, float, float, float]:
    """A product of 3D rotations in the stack notation, as a unit quaternion."""
    try:
        m = parse_stack(text, dim=3, angle_unit="deg").matrix
    except NotationError as exc:
        raise r.error(
            step,
            key,
            f'{exc.localized("en")} in {text!r}; write an E block such as "E(ZYX, 30, 20, 10)" '
            'or a product of rotations such as "Rz(60) Ry(30) Rx(45)"',
        ) from None
    R = m[:3, :3]
    rotation = (
        np.allclose(m[:3, 3], 0.0, atol=1e-9)
        and np.allclose(m[3], (0.0, 0.0, 0.0, 1.0), atol=1e-9)
        and np.allclose(R.T @ R, np.eye(3), atol=1e-9)
        and np.linalg.det(R) > 0
    )
    if not rotation:
        raise r.error(
            step, key, f"{text!r} is not a rotation (it moves, scales or mirrors); the airplane "
            "can only be turned",
        )  # fmt: skip
    return tuple(Q.from_matrix(R).tolist())


def _angle_gap(a, b) -> float:
    return max(abs(math.remainder(x - y, 2 * math.pi)) for x, y in zip(a, b))


def _miss_deg(work_matrix: np.ndarray, q_goal) -> float:
    return math.degrees(gimbal.geodesic_angle(Q.from_matrix(work_matrix), q_goal))


def _m(exercise, key: str, msgid: str, /, **fields) -> Message:
    """The message for ``key`` in both languages (the author's own when the exercise has one);
    ``msgid`` is an English literal with its Czech in the catalogue."""
    text = translated(msgid, **fields)
    return message(exercise, key, text.cs, text.en)


class _Word(str):
    """A catalogue word put into a message in the message's language."""

    def localized(self, lang: str) -> str:
        return tr_lang(lang, str(self))


class _Number(float):
    """A number put into a message as that language writes it (1,5 in Czech)."""

    def localized(self, lang: str) -> str:
        return number_text(float(self), 1, lang)


FRAME_WORDS = {
    "intrinsic": N_("intrinsic (turning axes)"),
    "extrinsic": N_("extrinsic (fixed axes)"),
}


def _sequence_message(exercise, want: str, have: str) -> Message:
    """Which menus make ``have`` into ``want``: the letters are the Sequence menu's, upper or
    lower case is the Frame menu's."""
    frame = _Word(FRAME_WORDS["intrinsic" if want.isupper() else "extrinsic"])
    if want.upper() == have.upper():
        return _m(
            exercise,
            "wrong_sequence",
            N_("Use the {want} sequence: set the Frame menu to {frame}; it is {have} now."),
            want=want,
            have=have,
            frame=frame,
        )
    if want.isupper() != have.isupper():
        return _m(
            exercise,
            "wrong_sequence",
            N_(
                "Use the {want} sequence: {letters} in the Sequence menu and {frame} in the "
                "Frame menu; it is {have} now."
            ),
            want=want,
            have=have,
            letters=want.upper(),
            frame=frame,
        )
    return _m(
        exercise,
        "wrong_sequence",
        N_("Use the {want} sequence (the Sequence menu); it is {have} now."),
        want=want,
        have=have,
    )


def check_work(step: Step, work: GimbalWork) -> CheckResult:
    ex = step.exercise
    goal: GimbalGoal = ex.goal
    details = []
    R = work.matrix()
    ok = True
    main: Message | None = None  # the first unmet part
    if goal.sequence is not None:
        right = work.sequence == goal.sequence
        details.append(GoalDetail("sequence", right, 0.0 if right else 1.0, 0.0))
        if not right:
            ok = False
            main = _sequence_message(ex, goal.sequence, work.sequence)
    if goal.keep:
        start = step.state.angles
        moved = [
            i
            for i in goal.keep
            if math.degrees(abs(math.remainder(work.angles[i] - start[i], 2 * math.pi))) > 1e-6
        ]
        details.append(GoalDetail("keep", not moved, float(len(moved)), 0.0))
        if moved:
            ok = False
            if main is None:
                main = _m(
                    ex,
                    "kept_changed",
                    N_("Keep {names} as the step set them; change only {others}."),
                    names=", ".join(GREEK[i] for i in goal.keep),
                    others=", ".join(GREEK[i] for i in range(3) if i not in goal.keep),
                )
    if goal.orientation is not None:
        miss = _miss_deg(R, goal.orientation)
        met = miss <= goal.tolerance_deg
        details.append(GoalDetail("orientation", met, miss, goal.tolerance_deg))
        if not met:
            ok = False
            if main is None:
                main = _orientation_feedback(ex, work, goal, miss)
        elif goal.new_triple:
            start = step.state.angles
            same = work.sequence == step.state.sequence and math.degrees(
                _angle_gap(work.angles, start)
            ) <= max(goal.tolerance_deg, 1e-6)
            details.append(GoalDetail("new_triple", not same, 0.0 if not same else 1.0, 0.0))
            if same:
                ok = False
                if main is None:
                    main = _m(
                        ex,
                        "same_triple",
                        N_(
                            "Those are the angles the step started with. Find another triple "
                            "for the same orientation."
                        ),
                    )
    if goal.lock:
        distance = math.degrees(gimbal.lock_distance(work.sequence, work.angles))
        met = distance <= goal.lock_tolerance
        details.append(GoalDetail("lock", met, distance, goal.lock_tolerance))
        if not met:
            ok = False
            if main is None:
                pole = "±90°" if euler.is_tait_bryan(work.sequence) else _Word(N_("0° or 180°"))
                main = _m(
                    ex,
                    "not_locked",
                    N_("The middle angle is {distance}° from lock ({pole})."),
                    distance=_Number(distance),
                    pole=pole,
                )
    if ok:
        return CheckResult(True, "solved", (solved_message(ex),), tuple(details))
    return CheckResult(False, main.key, (main,), tuple(details))


def _num(x: float, lang: str) -> str:
    return number_text(x, 1, lang)


def _wrong_combination(work: GimbalWork, goal: GimbalGoal) -> str | None:
    """At lock R depends on α + γ or on α − γ only: "α + γ" when the goal's pose is at a lock
    whose R depends on α + γ and the work put the goal's α − γ there (or the other way
    round), the classic slip of adding where the difference counts; else None."""
    if goal.pose is None or goal.pose[0] != work.sequence:
        return None
    seq, angles = goal.pose
    if gimbal.lock_distance(seq, angles) > 1e-9 or gimbal.lock_distance(seq, work.angles) > 1e-9:
        return None
    pole = gimbal.lock_pole(seq, angles)
    if abs(math.remainder(gimbal.lock_pole(seq, work.angles) - pole, 2 * math.pi)) > 1e-9:
        return None
    sign = gimbal.lock_combination(seq, pole)  # +1: R depends on α + γ, −1: on α − γ
    a, _, c = angles
    wrong = a - sign * c  # the combination that does not count, the goal's value
    x, _, z = work.angles
    if abs(math.remainder((x + sign * z) - wrong, 2 * math.pi)) < math.radians(0.5):
        return "α − γ" if sign < 0 else "α + γ"
    return None


def _orientation_feedback(ex, work: GimbalWork, goal: GimbalGoal, miss: float) -> Message:
    tol = goal.tolerance_deg
    q = goal.orientation
    reversed_angles = tuple(reversed(work.angles))
    if _miss_deg(euler.euler_to_matrix(work.sequence, reversed_angles), q) <= tol:
        return _m(
            ex,
            "wrong_order",
            N_("The right angles in the wrong order: in {seq} the first angle turns about {axis}."),
            seq=work.sequence,
            axis=work.sequence[0].upper(),
        )
    if _miss_deg(euler.euler_to_matrix(work.sequence.swapcase(), work.angles), q) <= tol:
        if work.sequence.isupper():
            text = N_(
                "These angles would fit as an extrinsic (lower case) sequence: it matters "
                "whether the turns are about fixed or about turned axes."
            )
        else:
            text = N_(
                "These angles would fit as an intrinsic (upper case) sequence: it matters "
                "whether the turns are about fixed or about turned axes."
            )
        return _m(ex, "wrong_frame", text)
    counts = _wrong_combination(work, goal)
    if counts is not None:
        other = "α + γ" if counts == "α − γ" else "α − γ"
        return _m(
            ex,
            "wrong_combination",
            N_(
                "At this lock R depends only on {counts}, not on {other}: keep {counts} as "
                "it is in the goal."
            ),
            counts=counts,
            other=other,
        )
    if miss <= CLOSE_FACTOR * tol:
        return _m(
            ex,
            "close",
            N_("Close: the orientation is {miss}° off (within {tol}° counts)."),
            miss=_Number(miss),
            tol=_Number(tol),
        )
    return _m(ex, "not_yet", N_("The orientation is still {miss}° off."), miss=_Number(miss))


def goal_text(goal: GimbalGoal, lang: str) -> str:
    parts = []
    if goal.orientation is not None:
        if goal.orientation_text:
            what = goal.orientation_text
        elif goal.show_target:
            # Chapter 3 has not taught quaternions: the goal is the drawn airplane.
            what = tr_lang(lang, "the orientation of the see-through airplane")
        else:
            what = (
                "q = ("
                + list_separator(lang).join(number_text(c, 4, lang) for c in goal.orientation)
                + ")"
            )
        parts.append(
            tr_lang(
                lang,
                "turn the airplane to {what} (within {tol}°)",
                what=what,
                tol=_num(goal.tolerance_deg, lang),
            )
        )
    if goal.sequence is not None:
        parts.append(tr_lang(lang, "on the {seq} gimbal", seq=goal.sequence))
    if goal.new_triple:
        parts.append(tr_lang(lang, "with angles other than the step's own"))
    if goal.keep:
        parts.append(
            tr_lang(
                lang,
                "change only {others}",
                others=", ".join(GREEK[i] for i in range(3) if i not in goal.keep),
            )
        )
    if "sequence" in goal.forbid:
        parts.append(tr_lang(lang, "without switching the sequence or the frame"))
    if "other_solution" in goal.forbid:
        parts.append(tr_lang(lang, "without Switch to the other solution"))
    if goal.lock:
        parts.append(
            tr_lang(
                lang,
                "bring the rings into lock (within {tol}°)",
                tol=_num(goal.lock_tolerance, lang),
            )
        )
    return tr_lang(lang, "Goal: {parts}.", parts="; ".join(parts))


def goal_target(step: Step) -> GimbalTarget | None:
    """The open exercise's GimbalTarget, or None when it shows and holds nothing."""
    ex = step.exercise
    if ex is None or ex.typed or ex.goal is None:
        return None
    goal: GimbalGoal = ex.goal
    shown = goal.orientation if goal.show_target else None
    if shown is None and not goal.keep and not goal.forbid:
        return None
    return GimbalTarget(shown, goal.keep, goal.forbid)


def goal_pose(goal: GimbalGoal, sequence: str) -> Pose | None:
    """The goal's orientation as angles of ``sequence`` (hand-outs, tests)."""
    if goal.orientation is None:
        return None
    ea = euler.matrix_to_euler(sequence, Q.to_matrix(goal.orientation))
    return Pose(sequence, tuple(ea.angles.tolist()))
