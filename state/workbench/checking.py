"""Checking a workbench stack against a goal, and the near-miss feedback.

When the goal is not met, the miss is explained in terms of order, direction and centre; the
explanations are computed from the goal itself, so they work for any exercise an author
writes, and an author can replace the text of any of them with
``[[steps.exercise.feedback]]``.
"""

from __future__ import annotations

import itertools
from functools import partial

import numpy as np

from state.formatting import prose_number
from state.i18n import tr_lang, tr_n_lang
from state.lessons.model import (
    CheckResult,
    Exercise,
    GoalDetail,
    Message,
    Step,
    message,
    solved_message,
)
from state.notation import Stack, kind_noun, kind_title, parse_stack

# One key per message the checker can give. Authors override the generic text of a key; they
# cannot invent new situations, because only the checker knows how to recognise them.
FEEDBACK_KEYS = (
    "solved",
    "empty",
    "wrong_order",
    "wrong_direction",
    "inverse",
    "transpose",
    "transpose_of_start",
    "wrong_centre",
    "wrong_position",
    "too_many_blocks",
    "too_few_blocks",
    "forbidden_kind",
    "inverted_block",
    "not_yet",
)
# The 3D labs also recognise a rotation about the wrong coordinate axis.
FEEDBACK_KEYS_3D = ("wrong_axis",)

# Permutations grow as n!; beyond this many blocks the order diagnosis is skipped so that the
# live check while the student drags a slider stays instant (6! = 720 reorderings take about
# 20 ms; 7! would take seven times as long).
MAX_PERMUTED_BLOCKS = 6
ROTATION_KINDS = ("R", "Rx", "Ry", "Rz")
AXIS_KINDS = ("Rx", "Ry", "Rz")


def goal_kind(block) -> str:
    """The kind a goal's ``kinds`` names a block by: "Rp" for a rotation about a point (R with
    a centre, 3 numbers in 2D, 7 in 3D), otherwise the block's own kind."""
    return block.goal_kind


def _message(exercise: Exercise, key: str, **kw) -> Message:
    if key == "solved":
        return solved_message(exercise)
    return message(exercise, key, _text(key, "cs", kw), _text(key, "en", kw))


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
        vectors=step.state.vector_array(),
        start=step.state.stack,
        point_names=point_names(step.state),
    )


def point_names(state) -> tuple[str, ...]:
    """The names of a step's points as the canvas labels them (P, or P1, P2 … unnamed)."""
    return tuple(p.name or f"P{i + 1}" for i, p in enumerate(state.points))


def check_exercise(
    exercise: Exercise,
    stack: Stack | str,
    vertices,
    points=None,
    *,
    convention: str = "column",
    vectors=None,
    start: Stack | None = None,
    point_names=None,
) -> CheckResult:
    """Does ``stack`` meet the goal? If not, the most specific explanation of the miss.

    ``vertices`` are the shape's (untransformed) vertices, ``points`` the step's extra
    points, both cartesian (N, d), and ``vectors`` its vectors (w = 0). A string is parsed as
    the stack notation (it may raise NotationError). Disabled blocks are ignored, as on the
    canvas. ``start`` is the step's initial stack (an exercise such as "the normal matrix
    (M⁻¹)ᵀ of the M on the stack" is explained in terms of it) and ``point_names`` the names
    of the step's points (a goal of ``of = "points"`` names what is off).
    """
    if isinstance(stack, str):
        stack = parse_stack(stack, dim=exercise.goal.dim, angle_unit=exercise.goal.angle_unit)
    ctx = _Context(exercise, vertices, points, vectors)
    ctx.start = None if start is None else _product([b for b in start.blocks if b.enabled], ctx.dim)
    ctx.point_names = tuple(point_names or ())
    blocks = [b for b in stack.blocks if b.enabled]
    matrix = _product(blocks, exercise.goal.dim)
    geometric = ctx.details(matrix)
    geometric_ok = all(d.passed for d in geometric)
    goal = exercise.goal
    details = list(geometric)
    too_many = goal.max_blocks is not None and len(blocks) > goal.max_blocks
    if goal.max_blocks is not None:
        details.append(GoalDetail("max_blocks", not too_many, len(blocks), goal.max_blocks))
    min_blocks = getattr(goal, "min_blocks", None)
    working = sum(1 for b in blocks if not _is_identity(b))
    too_few = min_blocks is not None and working < min_blocks
    if min_blocks is not None:
        details.append(GoalDetail("min_blocks", not too_few, working, min_blocks))
    forbidden = [b for b in blocks if goal.kinds is not None and goal_kind(b) not in goal.kinds]
    if goal.kinds is not None:
        details.append(GoalDetail("kinds", not forbidden, len(forbidden), 0))
    inverted = [] if goal.allow_inverted else [b for b in blocks if b.inverted]
    if not goal.allow_inverted:
        details.append(GoalDetail("inverted", not inverted, len(inverted), 0))

    messages: list[Message] = []
    if geometric_ok and not too_many and not too_few and not forbidden and not inverted:
        messages.append(_message(exercise, "solved"))
    else:
        if not geometric_ok:
            messages.append(_diagnose(ctx, blocks, matrix, convention))
        if forbidden:
            messages.append(
                _message(exercise, "forbidden_kind", kinds=goal.kinds, blocks=forbidden)
            )
        if inverted:
            messages.append(_message(exercise, "inverted_block", blocks=inverted))
        if too_many and geometric_ok:
            messages.append(
                _message(exercise, "too_many_blocks", n=len(blocks), limit=goal.max_blocks)
            )
        if too_few and geometric_ok:
            messages.append(_message(exercise, "too_few_blocks", n=working, limit=min_blocks))
    return CheckResult(
        solved=messages[0].key == "solved",
        key=messages[0].key,
        messages=tuple(messages),
        details=tuple(details),
    )


class _Context:
    def __init__(self, exercise: Exercise, vertices, points, vectors=None) -> None:
        self.exercise = exercise
        self.goal = exercise.goal
        self.dim = exercise.goal.dim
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
        self.vector_targets = None
        if getattr(self.goal, "vectors", None) is not None:
            self.vector_sources = np.asarray(
                vectors if vectors is not None else [], dtype=float
            ).reshape(-1, d)
            self.vector_targets = np.array(self.goal.vectors, dtype=float).reshape(-1, d)
            if self.vector_sources.shape != self.vector_targets.shape:
                raise ValueError(
                    f"the goal has {len(self.vector_targets)} target vectors but "
                    f"{len(self.vector_sources)} vectors were given"
                )
        self.target_matrix = self.goal.matrix_array()
        self.target_rotation = (
            None if self.goal.orientation is None else _quaternion_matrix(self.goal.orientation)
        )
        self.start: np.ndarray | None = None  # the step's starting matrix, when known
        self.point_names: tuple[str, ...] = ()

    def details(self, matrix: np.ndarray) -> list[GoalDetail]:
        out = []
        if self.target_matrix is not None:
            dist = float(np.max(np.abs(matrix - self.target_matrix)))
            out.append(GoalDetail("matrix", dist <= self.tol, dist, self.tol))
        if self.goal.points is not None:
            dist = float(np.max(np.linalg.norm(self.images(matrix) - self.targets, axis=1)))
            out.append(GoalDetail("points", dist <= self.tol, dist, self.tol))
        if self.vector_targets is not None:
            dist = float(
                np.max(np.linalg.norm(self.vector_images(matrix) - self.vector_targets, axis=1))
            )
            out.append(GoalDetail("vectors", dist <= self.tol, dist, self.tol))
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
        if self.vector_targets is not None:
            diff = self.vector_images(matrix) - self.vector_targets
            if np.max(np.einsum("ij,ij->i", diff, diff)) > tol * tol:
                return False
        if self.target_rotation is not None:
            if np.max(np.abs(matrix[:3, :3] - self.target_rotation)) > tol:
                return False
        return True

    def images(self, matrix: np.ndarray) -> np.ndarray:
        return _transform(matrix, self.sources)

    def normal_start(self) -> np.ndarray | None:
        """The step's starting matrix M when the goal is its normal matrix (M⁻¹)ᵀ (and M
        itself is not), else None."""
        start = self.start
        if start is None:
            return None
        d = self.dim
        if abs(np.linalg.det(start[:d, :d])) < 1e-9 or self.met(start):
            return None
        normal = np.eye(d + 1)
        normal[:d, :d] = np.linalg.inv(start[:d, :d]).T
        return start if self.met(normal) else None

    def is_transpose(self, matrix: np.ndarray) -> bool:
        """Whether the stack's matrix is the goal matrix with its linear part transposed."""
        if self.target_matrix is None:
            return False
        d = self.dim
        flipped = self.target_matrix.copy()
        flipped[:d, :d] = flipped[:d, :d].T
        return bool(np.max(np.abs(matrix - flipped)) <= self.tol)

    def determined(self) -> bool:
        """Whether the goal fixes the linear part, so that "the turn is right, the place is
        not" can be said: a matrix, or target points that span a plane."""
        if self.target_matrix is not None:
            return True
        if self.goal.points is None:
            return False
        spread = self.sources - self.sources.mean(axis=0)
        return int(np.linalg.matrix_rank(spread, tol=1e-9)) >= 2

    def image_names(self) -> tuple[str, ...] | None:
        """The names of the images a points goal is about (P′, Q′), None for the shape."""
        if self.goal.points is None or self.goal.of != "points":
            return None
        names = list(self.point_names)
        names += [f"P{i + 1}" for i in range(len(names), len(self.targets))]
        return tuple(f"{n}′" for n in names[: len(self.targets)])

    def vector_images(self, matrix: np.ndarray) -> np.ndarray:
        d = self.dim
        return self.vector_sources @ matrix[:d, :d].T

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


def _is_identity(block) -> bool:
    return bool(np.allclose(block.matrix, np.eye(block.dim + 1), rtol=0, atol=1e-12))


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
        return _message(ex, "wrong_direction", blocks=turned, dim=ctx.dim)
    swapped = _wrong_axis(ctx, blocks) if ctx.dim == 3 else None
    if swapped is not None:
        return _message(ex, "wrong_axis", block=swapped[0], axis=swapped[1])
    start = ctx.normal_start()
    if start is not None:
        # "Build (M⁻¹)ᵀ of the M on the stack": the two halves of the recipe, each forgotten.
        d = ctx.dim
        linear, m_linear = matrix[:d, :d], start[:d, :d]
        if np.max(np.abs(linear - m_linear.T)) <= ctx.tol:
            return _message(ex, "transpose_of_start")
        if np.max(np.abs(linear - np.linalg.inv(m_linear))) <= ctx.tol:
            return _message(ex, "transpose", normal=True)
    if abs(np.linalg.det(matrix)) > 1e-12 and ctx.met(np.linalg.inv(matrix)):
        return _message(ex, "inverse")
    if ctx.is_transpose(matrix):
        return _message(ex, "transpose", normal=False)
    offset = ctx.offset(matrix)
    if offset is not None and ctx.target_rotation is None:
        linear = matrix[: ctx.dim, : ctx.dim]
        identity = np.max(np.abs(linear - np.eye(ctx.dim))) <= ctx.tol
        common = dict(offset=offset, dim=ctx.dim, kinds=ctx.goal.kinds, tol=ctx.tol)
        if not ctx.determined():
            # One point (or points on a line) does not show whether the turn is right: only a
            # stack of translations is known to be wrong in its translation alone.
            if identity:
                return _message(ex, "wrong_position", names=ctx.image_names(), **common)
        elif identity:
            return _message(ex, "wrong_position", names=ctx.image_names(), **common)
        else:
            return _message(
                ex,
                "wrong_centre",
                rotation=_is_rotation(linear),
                points=ctx.goal.of == "points",
                **common,
            )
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


def _wrong_axis(ctx: _Context, blocks):
    """(block, the axis it should turn about) when turning one Rx/Ry/Rz block about another
    coordinate axis by the same angle meets the goal; None otherwise."""
    for i, b in enumerate(blocks):
        if b.kind not in AXIS_KINDS:
            continue
        for kind in AXIS_KINDS:
            if kind == b.kind:
                continue
            trial = list(blocks)
            trial[i] = type(b)(kind, b.params, b.dim, b.inverted, b.enabled, None, None)
            if ctx.met(_product(trial, ctx.dim)):
                return b, kind[1]
    return None


# ---- messages -------------------------------------------------------------------------------


def _noun(block, lang: str) -> str:
    # The nouns are on the kinds' specs (state.notation.kinds), in the nominative only.
    return f"{kind_noun(block, lang)} {block.label}"


def _num(x: float, lang: str) -> str:
    return prose_number(x, lang)


_SUPERSCRIPTS = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def _miss(x: float, tol: float, lang: str) -> str:
    """A miss (or a tolerance) with as many significant digits as it takes to show it larger
    than ``tol``: a check that failed never reads "largest miss: 0". Small values as
    2.1·10⁻⁵."""
    x = float(x)
    if x >= 1 or x == 0:
        return _num(x, lang)
    for digits in range(2, 10):
        text = f"{x:.{digits}g}"
        if float(text) > tol:
            break
    if "e" in text:
        mantissa, exponent = text.split("e")
        power = "10" + str(int(exponent)).translate(_SUPERSCRIPTS)
        text = power if mantissa == "1" else f"{mantissa}·{power}"
    return text.replace(".", ",") if lang == "cs" else text


def _vec(v, lang: str, tol: float = 0.0) -> str:
    # A decimal comma would make "(1,5, 2)" ambiguous, so Czech separates with a semicolon.
    sep = "; " if lang == "cs" else ", "
    if tol:
        # An offset smaller than three decimals show must not read as (0, 0).
        parts = ["0" if abs(c) <= tol * 1e-3 else _miss(abs(c), 0, lang) for c in map(float, v)]
        parts = [("−" + p if c < 0 and p != "0" else p) for p, c in zip(parts, map(float, v))]
        return "(" + sep.join(parts) + ")"
    return "(" + sep.join(_num(c, lang) for c in v) + ")"


def kind_titles(kinds, lang: str) -> str:
    """The palette's names of goal kinds, "Translate, Rotate" (never an internal "Rp")."""
    return ", ".join(kind_title(k, lang) for k in kinds)


def _allows(kw: dict, kind: str) -> bool:
    kinds = kw.get("kinds")
    return kinds is None or kind in kinds


def _placed(key: str, lang: str, kw: dict) -> str:
    """wrong_centre / wrong_position: what is off, then the advice the step's blocks allow."""
    tr = partial(tr_lang, lang)
    offset = _vec(kw["offset"], lang, kw.get("tol") or 1e-6)
    three = kw.get("dim") == 3
    names = kw.get("names")
    if key == "wrong_position":
        if names:
            said = tr_n_lang(
                lang,
                "{names} lies {offset} off target.",
                "{names} lie {offset} off target.",
                len(names),
                names=", ".join(names),
                offset=offset,
            )
        else:
            said = tr(
                "Right size and orientation, wrong place: the shape lies {offset} off target.",
                offset=offset,
            )
        advice = tr("Fix the translation.") if _allows(kw, "T") else ""
    elif kw["rotation"] and three:
        said = (
            tr(
                "Right rotation, wrong place of the axis: the points are turned correctly but "
                "lie {offset} off target.",
                offset=offset,
            )
            if kw.get("points")
            else tr(
                "Right rotation, wrong place of the axis: the object is turned correctly but "
                "lies {offset} off target.",
                offset=offset,
            )
        )
        if _allows(kw, "T"):
            advice = tr(
                "R(ω, v) alone turns about an axis through the origin; for an axis through P, "
                "move P to the origin, rotate and move it back: T(P)·R·T(−P)."
            )
        elif _allows(kw, "Rp"):
            advice = tr(
                "Check the axis' point: R(ω, vx, vy, vz, px, py, pz) turns about the axis "
                "through (px, py, pz)."
            )
        else:
            advice = ""
    elif kw["rotation"]:
        said = (
            tr(
                "Right rotation, wrong centre: the points are turned correctly but lie "
                "{offset} off target.",
                offset=offset,
            )
            if kw.get("points")
            else tr(
                "Right rotation, wrong centre: the shape is turned correctly but lies {offset} "
                "off target.",
                offset=offset,
            )
        )
        if _allows(kw, "T"):
            advice = tr(
                "R(a) alone rotates about the origin; to rotate about a centre c, move c to "
                "the origin, rotate and move it back: T(c)·R·T(−c)."
            )
        elif _allows(kw, "Rp"):
            advice = tr("Check the centre: R(a, cx, cy) rotates about the point (cx, cy).")
        else:
            advice = ""
    else:
        said = (
            tr(
                "Right linear part, wrong position: the points have the right form, size and "
                "turn but lie {offset} off target.",
                offset=offset,
            )
            if kw.get("points")
            else tr(
                "Right linear part, wrong position: the shape has the right form, size and "
                "turn but lies {offset} off target.",
                offset=offset,
            )
        )
        advice = (
            tr(
                "Fix the translation; if the transformation must keep a point c fixed, use "
                "T(c)·…·T(−c)."
            )
            if _allows(kw, "T")
            else ""
        )
    return f"{said} {advice}".strip()


def _labels(blocks) -> str:
    return ", ".join(b.label for b in blocks)


def _text(key: str, lang: str, kw: dict) -> str:
    # Both languages are built for every message (the lesson's language decides which is
    # shown), so ``tr`` here is tr_lang in ``lang``; the msgids are literals all the same.
    tr = partial(tr_lang, lang)
    if key == "solved":
        return tr("Solved!")
    if key == "empty":
        return tr("The stack is empty: add blocks from the palette or type them into the stack.")
    if key == "wrong_order":
        first, second = kw["pair"]
        rule = (
            tr("With column vectors (P′ = M·P) the block applied first is written rightmost.")
            if kw["convention"] == "column"
            else tr(
                "In the row-vector form P′ = P·Mᵀ the matrix applied first is written "
                "leftmost (in the stack notation it is still the rightmost block)."
            )
        )
        return tr(
            "Right blocks, wrong order: {first} is applied before {second}; it should be the "
            "other way round. {rule}",
            first=_noun(first, lang),
            second=_noun(second, lang),
            rule=rule,
        )
    if key == "wrong_direction" and kw.get("dim") == 3:
        return tr(
            "Rotation in the wrong direction: {blocks} turns the wrong way. A positive angle "
            "turns by the right-hand rule: thumb along the axis, fingers show the turn (Rx: "
            "from +y towards +z, Ry: from +z towards +x, Rz: from +x towards +y).",
            blocks=_labels(kw["blocks"]),
        )
    if key == "wrong_axis":
        block = kw["block"]
        return tr(
            "Right angle, wrong axis: {block} turns about the {axis} axis; the goal turns by "
            "the same angle about the {goal} axis.",
            block=block.label,
            axis=block.kind[1],
            goal=kw["axis"],
        )
    if key == "wrong_direction":
        return tr(
            "Rotation in the wrong direction: {blocks} turns the wrong way. A positive angle "
            "turns counter-clockwise (from the +x axis towards +y).",
            blocks=_labels(kw["blocks"]),
        )
    if key == "inverse":
        return tr(
            "You built the inverse: your stack undoes the goal transformation. Remember "
            "(A·B)⁻¹ = B⁻¹·A⁻¹: invert the blocks and reverse their order."
        )
    if key == "transpose_of_start":
        return tr(
            "You built Mᵀ, not (M⁻¹)ᵀ: the matrix M is transposed but not inverted. Invert M "
            "first, then transpose the inverse."
        )
    if key == "transpose" and kw.get("normal"):
        return tr(
            "You built M⁻¹, not (M⁻¹)ᵀ: the inverse is right, now transpose it (mirror it "
            "about its diagonal)."
        )
    if key == "transpose":
        return tr(
            "You built the transpose: your matrix is the goal's mirrored about its diagonal "
            "(rows and columns swapped)."
        )
    if key in ("wrong_centre", "wrong_position"):
        return _placed(key, lang, kw)
    if key == "too_many_blocks":
        n, limit = kw["n"], kw["limit"]
        return tr(
            "The result is right, but you used {used}; this exercise allows at most {allowed}.",
            used=tr_n_lang(lang, "{n} block", "{n} blocks", n),
            allowed=tr_n_lang(lang, "{n} block", "{n} blocks", limit),
        )
    if key == "too_few_blocks":
        n, limit = kw["n"], kw["limit"]
        return tr(
            "The result is right, but you used {used}; this exercise asks for at least "
            "{wanted} (a block that changes nothing does not count).",
            used=tr_n_lang(lang, "{n} block", "{n} blocks", n),
            wanted=tr_n_lang(lang, "{n} block", "{n} blocks", limit),
        )
    if key == "inverted_block":
        return tr(
            "Build the inverse yourself: the Invert button (^-1) does not count here. Replace "
            "{blocks} with a block whose own parameters make the inverse.",
            blocks=_labels(kw["blocks"]),
        )
    if key == "forbidden_kind":
        return tr(
            "This exercise allows only the blocks {kinds}; remove or replace {blocks}.",
            kinds=kind_titles(kw["kinds"], lang),
            blocks=_labels(kw["blocks"]),
        )
    if key == "not_yet":
        ctx: _Context = kw["ctx"]
        matrix = kw["matrix"]
        tol = ctx.tol
        if ctx.goal.points is not None:
            dists = np.linalg.norm(ctx.images(matrix) - ctx.targets, axis=1)
            part = tr(
                "Points on target: {hit}/{n}, largest miss: {worst} (on target means within "
                "{tol}).",
                hit=int(np.sum(dists <= tol)),
                n=len(dists),
                worst=_miss(float(dists.max()), tol, lang),
                tol=_miss(tol, 0, lang),
            )
        elif ctx.vector_targets is not None:
            dists = np.linalg.norm(ctx.vector_images(matrix) - ctx.vector_targets, axis=1)
            part = tr(
                "Vectors on target: {hit}/{n}, largest miss: {worst} (on target means within "
                "{tol}).",
                hit=int(np.sum(dists <= tol)),
                n=len(dists),
                worst=_miss(float(dists.max()), tol, lang),
                tol=_miss(tol, 0, lang),
            )
        elif ctx.target_matrix is not None:
            part = tr(
                "The matrix differs from the target; largest difference: {worst} (the "
                "exercise allows {tol}).",
                worst=_miss(float(np.max(np.abs(matrix - ctx.target_matrix))), tol, lang),
                tol=_miss(tol, 0, lang),
            )
        else:
            part = tr("The orientation is not there yet.")
        return tr("Not yet. {details}", details=part)
    raise KeyError(key)
