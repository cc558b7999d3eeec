"""The workbench's lesson kind (2D and 3D): a step's stack, shape and points; goals as a
matrix, images of points, an orientation, with limits on the blocks; near-miss feedback.

Checking compares the student's stack with the goal and, when it is not met, explains the near
miss in terms of order, direction and centre. The explanations are computed from the goal
itself, so they work for any exercise an author writes; an author can still replace the text
of any of them with ``[[steps.exercise.feedback]]``.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from state.formatting import vertex_name
from state.i18n import tr_ctx
from state.lessons.kinds import LessonKind
from state.lessons.model import (
    CheckResult,
    LocalizedText,
    Step,
    WorkError,
    translated,
)
from state.lessons.reader import Invalid, Reader, type_name, unknown_value
from state.notation import NotationError, Stack, goal_kinds, parse_stack
from state.workbench.checking import (
    FEEDBACK_KEYS,
    FEEDBACK_KEYS_3D,
    check_exercise,
    point_names,
)
from state.workbench.document import (
    ExtraPoint,
    Shape,
    Workbench,
    WorkbenchSettings,
    shape_from_name,
)
from state.workbench.shapes import DEFAULT_SHAPES, shapes_for

CONVENTIONS = ("column", "row")
READINGS = ("fixed", "moving")
ANGLE_UNITS = ("deg", "rad")
PANELS = ("canvas", "stack", "palette", "matrix", "analysis")
POINT_SOURCES = ("shape", "points")
STATE_KEYS = (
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
    "camera",
    "normal_face",
)
GOAL_KEYS = (
    "matrix",
    "points",
    "of",
    "max_blocks",
    "min_blocks",
    "kinds",
    "allow_inverted",
    "orientation",
    "vectors",
    "text",
)
# The camera presets a 3D step may start from ("side" is the view from +x, "right").
CAMERA_PRESETS = ("front", "back", "left", "right", "side", "top", "bottom", "isometric")
POINT_KEYS = ("name", "at")
VECTOR_KEYS = ("name", "dir")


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
    """The workbench's initial state for a step."""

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
    camera: str | None = None  # 3D: the camera preset the step starts from (None: keep)
    normal_face: str = ""  # 3D: the face whose normal the view draws both ways

    def vertex_array(self) -> np.ndarray:
        return np.array(self.vertices, dtype=float)

    @property
    def dim(self) -> int:
        return len(self.vertices[0]) if self.vertices else 2

    def point_array(self) -> np.ndarray:
        return np.array([p.at for p in self.points], dtype=float).reshape(-1, self.dim)

    def vector_array(self) -> np.ndarray:
        return np.array([v.dir for v in self.vectors], dtype=float).reshape(-1, self.dim)


@dataclass(frozen=True)
class Goal:
    """What the stack must achieve; only the keys given are checked."""

    matrix: tuple[tuple[float, ...], ...] | None = None  # column-vector form, (d+1)x(d+1)
    points: tuple[tuple[float, ...], ...] | None = None
    of: str = "shape"  # the points are the images of the shape's vertices, or of state.points
    vectors: tuple[tuple[float, ...], ...] | None = None  # images of state.vectors (w = 0)
    max_blocks: int | None = None
    # The fewest blocks that change something (T(0, 0) and R(0) do not count): "build it
    # from T and R", where the shortcut of fewer blocks copies a panel's decomposition.
    min_blocks: int | None = None
    kinds: tuple[str, ...] | None = None
    allow_inverted: bool = True  # False: an inverted block (^-1) does not count
    orientation: tuple[float, float, float, float] | None = None  # (w, x, y, z), 3D labs
    # The points as the lesson gives them homogeneously, [X, Y, w] (``points`` holds them
    # Cartesian): the goal names them so, and no target is drawn, since the conversion is
    # the exercise.
    homogeneous: tuple[tuple[float, ...], ...] | None = None
    # The goal in words, shown instead of its numbers where they would give the answer away
    # (a matrix the student must find, a quaternion chapter 3 has not taught).
    text: LocalizedText | None = None
    dim: int = 2
    angle_unit: str = "deg"

    def matrix_array(self) -> np.ndarray | None:
        return None if self.matrix is None else np.array(self.matrix, dtype=float)

    def orientation_axes(self) -> np.ndarray | None:
        """(3, 3): where ``orientation`` takes the object's x, y and z axes, as rows (a goal
        said without quaternions: "the nose +x must point along (0, 0, 1)")."""
        if self.orientation is None:
            return None
        from transforms import quaternion

        return quaternion.to_matrix(np.array(self.orientation, dtype=float)).T


@dataclass(frozen=True)
class Target:
    """Where a goal wants things to land, for the canvas to draw: the images of the shape's
    vertices (a polygon, in the shape's order) and of the step's named points."""

    vertices: tuple[tuple[float, ...], ...] = ()
    vertex_labels: tuple[str, ...] = ()
    points: tuple[tuple[float, ...], ...] = ()
    point_labels: tuple[str, ...] = ()

    def coordinates(self) -> np.ndarray:
        """Every target position as rows (the view's fit includes them)."""
        rows = list(self.vertices) + list(self.points)
        dim = len(rows[0]) if rows else 2
        return np.array(rows, dtype=float).reshape(-1, dim)


def goal_target(step: Step) -> Target | None:
    """The target of ``step``'s exercise: its goal's ``points`` (a matrix or an orientation
    alone has no place to draw), None for a typed answer or a step without an exercise."""
    ex = step.exercise
    if ex is None or ex.typed or ex.goal is None or ex.goal.points is None:
        return None
    if ex.goal.homogeneous is not None:
        return None  # where [6, 4, 2] lies is what the student works out
    points = tuple(tuple(float(c) for c in p) for p in ex.goal.points)
    if ex.goal.of == "shape":
        labels = tuple(vertex_name(i) + "′" for i in range(len(points)))
        return Target(vertices=points, vertex_labels=labels)
    names = tuple((p.name or f"P{i + 1}") + "′" for i, p in enumerate(step.state.points))
    return Target(points=points, point_labels=names)


def step_settings(step: Step, base: WorkbenchSettings) -> WorkbenchSettings:
    """``base`` (the student's own display preferences) with the keys the step sets."""
    s = step.state if isinstance(step, Step) else step
    return dataclasses.replace(
        base,
        convention=s.convention,
        reading=s.reading,
        show_intermediates=s.show_intermediates,
        angle_unit=s.angle_unit,
        normal_face=s.normal_face,
    ).validated()


class WorkbenchLessonKind(LessonKind):
    state_keys = STATE_KEYS
    goal_keys = GOAL_KEYS
    feedback_keys = FEEDBACK_KEYS
    exercise_panels = ("stack",)
    initial_key = "state.stack"

    def __init__(self, lab_id: str, dim: int) -> None:
        self.lab_id = lab_id
        self.dim = dim
        example = "T(3, 2) R(90deg) T(-3, -2)" if dim == 2 else "T(1, 0, 1) Ry(90deg) T(-1, 0, -1)"
        self.solution_hint = f'the stack that solves it, in the notation, e.g. "{example}"'
        if dim == 3:
            self.feedback_keys = FEEDBACK_KEYS + FEEDBACK_KEYS_3D

    # -- reading --

    def read_state(self, raw, r: Reader, step: int, panels) -> StepState:
        return _state(step, raw, self.dim, r, panels)

    def read_goal(self, raw, state: StepState, r: Reader, step: int) -> Goal:
        goal = _goal(step, raw, self.dim, self.lab_id, state, r)
        return dataclasses.replace(goal, dim=self.dim, angle_unit=state.angle_unit)

    def read_solution(self, value, state: StepState, r: Reader, step: int):
        text, stack = read_stack(
            r, value, step, "exercise.solution", self.dim, state.angle_unit, "the solution"
        )
        if not stack.blocks:
            raise r.error(
                step, "exercise.solution", "is empty; write the stack that solves the exercise"
            )
        return text, stack

    # -- checking --

    def check(self, step: Step, work, *, view=None) -> CheckResult:
        convention = getattr(view, "convention", None) or step.state.convention
        return check_exercise(
            step.exercise,
            work,
            step.state.vertex_array(),
            step.state.point_array(),
            convention=convention,
            vectors=step.state.vector_array(),
            start=step.state.stack,
            point_names=point_names(step.state),
        )

    def initial_work(self, state: StepState) -> Stack:
        return state.stack

    def target(self, step: Step) -> Target | None:
        return goal_target(step)

    # -- the document --

    def new_document(self) -> Workbench:
        return Workbench(self.dim)

    def apply_state(
        self, document: Workbench, state: StepState, *, base_settings=None, label=None
    ) -> None:
        """The step's state through the document's intents; ``base_settings=WorkbenchSettings()``
        gives the defaults for everything the step leaves open (deterministic screenshots).
        Without a ``label`` the undo stack is cleared ("undo the lesson" is nothing a student
        should reach by pressing Ctrl+Z once too often); with one it is one undo step."""
        wb = document
        wb.update_settings(**dataclasses.asdict(step_settings(state, base_settings or wb.settings)))
        if state.shape is not None:
            shape = shape_from_name(state.shape, wb.dim)
        else:
            shape = Shape(None, tuple(tuple(float(c) for c in v) for v in state.vertices))
        points = tuple(ExtraPoint.at(p.at, False, p.name) for p in state.points) + tuple(
            ExtraPoint.at(v.dir, True, v.name) for v in state.vectors
        )
        wb.replace_content(state.stack, shape, points, label or tr_ctx("undo", "Open lesson step"))
        wb.set_step(None)
        if label is None:
            wb.undo_stack.clear()

    def apply_work(self, document: Workbench, work: Stack, label: str) -> None:
        document.set_stack(work, label)
        document.set_step(None)

    def work_of(self, document: Workbench) -> Stack:
        return document.stack

    def work_changed(self, step: Step, work: Stack) -> bool:
        start = step.state.stack
        if not work.blocks and not start.blocks:
            return False
        return not (start.blocks and work.equivalent(start))

    def work_to_text(self, work: Stack) -> str:
        return work.to_text()

    def work_from_text(self, text: str, step: Step) -> Stack:
        try:
            return parse_stack(text, dim=self.dim, angle_unit=step.state.angle_unit)
        except NotationError as exc:
            raise WorkError(LocalizedText(exc.localized("cs"), exc.localized("en"))) from None

    def shape_note(self, step: Step, document: Workbench) -> LocalizedText | None:
        goal = step.exercise.goal if step.exercise is not None else None
        if goal is None or goal.points is None or goal.of != "shape":
            return None
        now = document.shape.array()
        start = step.state.vertex_array()
        if now.shape == start.shape and np.allclose(now, start):
            return None
        return translated("The check uses the step's original shape; Reset step brings it back.")


def _state(index: int, raw, dim: int, r: Reader, panel_names) -> StepState:
    before = len(r.errors)

    def get(key, fn, default):
        if key not in raw:
            return default
        try:
            return fn(raw[key])
        except Invalid:
            return default

    angle_unit = get(
        "angle_unit", lambda v: r.choice(v, index, "state.angle_unit", ANGLE_UNITS), "deg"
    )
    stack_text, stack = get(
        "stack",
        lambda v: read_stack(r, v, index, "state.stack", dim, angle_unit, "the initial stack"),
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
            shape_name = DEFAULT_SHAPES[dim]
        if shape_name is not None:
            vertices = tuple(
                tuple(float(c) for c in v) for v in shapes_for(dim)[shape_name].vertices
            )
    points = get("points", lambda v: _named(v, index, "state.points", dim, r, vector=False), ())
    vectors = get("vectors", lambda v: _named(v, index, "state.vectors", dim, r, vector=True), ())
    convention = get(
        "convention", lambda v: r.choice(v, index, "state.convention", CONVENTIONS), "column"
    )
    reading = get("reading", lambda v: r.choice(v, index, "state.reading", READINGS), "fixed")
    show = get(
        "show_intermediates", lambda v: r.boolean(v, index, "state.show_intermediates"), False
    )
    panels = get(
        "panels", lambda v: r.panels(v, index, "state.panels", panel_names), tuple(panel_names)
    )
    camera = None
    normal_face = ""
    for key in ("camera", "normal_face"):
        if key in raw and dim != 3:
            r.error(index, f"state.{key}", f"`{key}` is for the 3D labs; this lab is {dim}D")
    if dim == 3:
        camera = get("camera", lambda v: r.choice(v, index, "state.camera", CAMERA_PRESETS), None)
        normal_face = get("normal_face", lambda v: _face_name(v, index, shape_name, r), "")
    if len(r.errors) > before:
        raise Invalid()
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
        camera=camera,
        normal_face=normal_face,
    )


def _face_name(value, index, shape_name, r: Reader) -> str:
    key = "state.normal_face"
    info = shapes_for(3).get(shape_name) if shape_name else None
    faces = tuple(f.name for f in info.faces) if info is not None else ()
    if not faces:
        raise r.error(
            index,
            key,
            f"the shape {shape_name or '(given by vertices)'} has no faces whose normal can be "
            'shown; use a shipped solid such as "cube"',
        )
    if not isinstance(value, str):
        raise r.error(index, key, f"must be one of {', '.join(faces)}, got {type_name(value)}")
    if value not in faces:
        raise r.error(index, key, unknown_value(value, faces))
    return value


def _shape_name(value, index, dim, r: Reader) -> str:
    SHAPES = shapes_for(dim)
    names = tuple(SHAPES)
    if not isinstance(value, str):
        raise r.error(
            index,
            "state.shape",
            f"must be a shape's name ({', '.join(names)}) or use `vertices = [[x, y], …]`; "
            f"got {type_name(value)}",
        )
    if value not in SHAPES:
        raise r.error(
            index,
            "state.shape",
            unknown_value(value, names) + ", or give explicit `vertices = [[x, y], …]`",
        )
    if SHAPES[value].vertices.shape[1] != dim:
        raise r.error(index, "state.shape", f'the shape "{value}" does not fit a {dim}D lab')
    return value


def _named(value, index, key, dim, r: Reader, vector: bool):
    coord = "dir" if vector else "at"
    what = "vectors (w = 0)" if vector else "points (w = 1)"
    example = '[{ name = "v", dir = [1, 1] }]' if vector else '[{ name = "P", at = [3, 2] }]'
    if not isinstance(value, list) or not all(isinstance(v, dict) for v in value):
        raise r.error(
            index, key, f"must be an array of {what} like {example}, got {type_name(value)}"
        )
    out, ok = [], True
    for i, item in enumerate(value, 1):
        item_key = f"{key}[{i}]"
        allowed = VECTOR_KEYS if vector else POINT_KEYS
        n = len(r.errors)
        r.keys(item, allowed, (coord,), index, item_key, f"one of the {what}")
        name = ""
        if "name" in item:
            try:
                name = r.string(item["name"], index, f"{item_key}.name", 'a label such as "P"')
            except Invalid:
                pass
        xy = None
        if coord in item:
            try:
                xy = r.coords(item[coord], index, f"{item_key}.{coord}", dim, what)
            except Invalid:
                pass
        if len(r.errors) > n or xy is None:
            ok = False
            continue
        out.append(NamedVector(name, xy) if vector else NamedPoint(name, xy))
    if not ok:
        raise Invalid()
    return tuple(out)


def read_stack(r: Reader, value, step, key, dim, angle_unit, what) -> tuple[str, Stack]:
    text = r.string(value, step, key, f'{what} in the stack notation, e.g. "T(3, 2)"')
    try:
        stack = parse_stack(text, dim=dim, angle_unit=angle_unit)
    except NotationError as e:
        raise r.error(
            step,
            key,
            f"{e.localized('en')} in {text!r}; write {what} in the stack notation "
            "of lessons/README.md, "
            f'e.g. "T(3, 2) R(90deg) T(-3, -2)"',
        ) from None
    if stack.blocks and stack.dim != dim:
        raise r.error(step, key, f"{text!r} is a {stack.dim}D stack but this lab is {dim}D")
    return text, stack


def _goal(index: int, raw, dim: int, lab_id: str, state: StepState, r: Reader) -> Goal:
    key = "exercise.goal"
    raw = r.table(raw, index, key, "what the stack must achieve", "[steps.exercise.goal]")
    before = len(r.errors)
    values: dict[str, Any] = {}

    def field(name, fn):
        if name in raw:
            try:
                values[name] = fn(raw[name])
            except Invalid:
                pass

    field("matrix", lambda v: _goal_matrix(v, index, dim, r))
    field("of", lambda v: r.choice(v, index, f"{key}.of", POINT_SOURCES))
    field("points", lambda v: _goal_points(v, index, dim, r))
    field(
        "vectors",
        lambda v: r.coord_list(v, index, f"{key}.vectors", dim, "target vectors (w = 0)"),
    )
    field(
        "max_blocks",
        lambda v: r.integer(v, index, f"{key}.max_blocks", "the most blocks allowed", 1),
    )
    field(
        "min_blocks",
        lambda v: r.integer(v, index, f"{key}.min_blocks", "the fewest blocks allowed", 1),
    )
    if values.get("min_blocks", 0) > values.get("max_blocks", math.inf):
        r.error(
            index,
            f"{key}.min_blocks",
            f"is {values['min_blocks']} but max_blocks is {values['max_blocks']}: "
            "no stack can meet both",
        )
    field("kinds", lambda v: _kinds(v, index, dim, r))
    field("allow_inverted", lambda v: r.boolean(v, index, f"{key}.allow_inverted"))
    field("orientation", lambda v: _orientation(v, index, dim, lab_id, r))
    field("text", lambda v: r.localized(v, index, f"{key}.text", "goal in words"))
    if not any(k in raw for k in ("matrix", "points", "vectors", "orientation")):
        r.error(
            index,
            key,
            "the goal checks nothing about the result; give `matrix`, `points`, `vectors` or "
            "(in 3D labs) `orientation` (max_blocks and kinds only restrict how it is reached)",
        )
    if "vectors" in values:
        if not state.vectors:
            r.error(
                index,
                f"{key}.vectors",
                "needs vectors in [steps.state] "
                '(vectors = [{ name = "v", dir = [1, 0, 0] }]) whose images these are',
            )
        elif len(values["vectors"]) != len(state.vectors):
            r.error(
                index,
                f"{key}.vectors",
                f"gives {len(values['vectors'])} target vectors but there are "
                f"{len(state.vectors)} vectors in state.vectors; give one target for each, "
                "in order",
            )
    of = values.get("of", "shape")
    if "of" in raw and "points" not in raw:
        r.error(
            index, f"{key}.of", "`of` says whose images `points` are; add `points` or remove `of`"
        )
    if "points" in values:
        values["points"] = points_given = values["points"]
        sources = state.vertices if of == "shape" else tuple(p.at for p in state.points)
        where = "vertices of the shape" if of == "shape" else "points in state.points"
        if of == "points" and not state.points:
            r.error(
                index,
                f"{key}.of",
                'of = "points" needs points in [steps.state] '
                '(points = [{ name = "P", at = [1, 1] }])',
            )
        elif len(points_given[0]) != len(sources):
            r.error(
                index,
                f"{key}.points",
                f"gives {len(points_given[0])} target points but there are {len(sources)} "
                f"{where}; give one target for each, in order",
            )
    if len(r.errors) > before:
        raise Invalid()
    points, homogeneous = values.get("points", (None, None))
    return Goal(
        matrix=values.get("matrix"),
        points=points,
        homogeneous=homogeneous,
        of=of,
        vectors=values.get("vectors"),
        max_blocks=values.get("max_blocks"),
        min_blocks=values.get("min_blocks"),
        kinds=values.get("kinds"),
        allow_inverted=values.get("allow_inverted", True),
        orientation=values.get("orientation"),
        text=values.get("text"),
    )


def _goal_points(value, index, dim, r: Reader):
    """(Cartesian points, the homogeneous rows as given or None): a row of dim + 1 numbers
    is [X, Y, w] (in 3D [X, Y, Z, w]) with w ≠ 0."""
    key = "exercise.goal.points"
    rows = value if isinstance(value, list) else None
    if rows and all(isinstance(v, list) and len(v) == dim + 1 for v in rows):
        given = r.coord_list(value, index, key, dim + 1, "target points in homogeneous form")
        if any(abs(p[-1]) < 1e-12 for p in given):
            raise r.error(
                index,
                key,
                "a homogeneous point needs a weight w ≠ 0 (w = 0 is a vector, not a place)",
            )
        return tuple(tuple(c / p[-1] for c in p[:-1]) for p in given), given
    return r.coord_list(value, index, key, dim, "target points"), None


def _goal_matrix(value, index, dim, r: Reader):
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
            except Invalid:
                ok = False
        rows.append(tuple(out))
    if not ok:
        raise Invalid()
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


def _kinds(value, index, dim, r: Reader):
    key = "exercise.goal.kinds"
    usable = goal_kinds(dim)
    if not isinstance(value, list) or not value:
        raise r.error(
            index,
            key,
            f'must be a non-empty array of block kinds such as ["T", "R"] '
            f"(kinds of this lab: {', '.join(usable)}), got {type_name(value)}",
        )
    out, ok = [], True
    for i, k in enumerate(value, 1):
        if not isinstance(k, str):
            ok = False
            r.error(index, f"{key}[{i}]", f'must be a kind\'s name such as "T", got {type_name(k)}')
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
        raise Invalid()
    return tuple(out)


def _orientation(value, index, dim: int, lab_id: str, r: Reader):
    key = "exercise.goal.orientation"
    if dim != 3:
        raise r.error(
            index,
            key,
            f"`orientation` is a goal for the 3D labs; {lab_id} is {dim}D: use `matrix` "
            "or `points` instead",
        )
    q = r.coords(value, index, key, 4, "a unit quaternion [w, x, y, z]")
    norm = math.sqrt(sum(c * c for c in q))
    if norm < 1e-9:
        raise r.error(index, key, "is the zero quaternion; give a rotation as [w, x, y, z]")
    return tuple(c / norm for c in q)
