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
from state.notation import Stack, kind_noun, parse_stack

# One key per message the checker can give. Authors override the generic text of a key; they
# cannot invent new situations, because only the checker knows how to recognise them.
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
    "inverted_block",
    "not_yet",
)

# Permutations grow as n!; beyond this many blocks the order diagnosis is skipped so that the
# live check while the student drags a slider stays instant (6! = 720 reorderings take about
# 20 ms; 7! would take seven times as long).
MAX_PERMUTED_BLOCKS = 6
ROTATION_KINDS = ("R", "Rx", "Ry", "Rz")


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
        stack = parse_stack(stack, dim=exercise.goal.dim, angle_unit=exercise.goal.angle_unit)
    ctx = _Context(exercise, vertices, points)
    blocks = [b for b in stack.blocks if b.enabled]
    matrix = _product(blocks, exercise.goal.dim)
    geometric = ctx.details(matrix)
    geometric_ok = all(d.passed for d in geometric)
    goal = exercise.goal
    details = list(geometric)
    too_many = goal.max_blocks is not None and len(blocks) > goal.max_blocks
    if goal.max_blocks is not None:
        details.append(GoalDetail("max_blocks", not too_many, len(blocks), goal.max_blocks))
    forbidden = [b for b in blocks if goal.kinds is not None and goal_kind(b) not in goal.kinds]
    if goal.kinds is not None:
        details.append(GoalDetail("kinds", not forbidden, len(forbidden), 0))
    inverted = [] if goal.allow_inverted else [b for b in blocks if b.inverted]
    if not goal.allow_inverted:
        details.append(GoalDetail("inverted", not inverted, len(inverted), 0))

    messages: list[Message] = []
    if geometric_ok and not too_many and not forbidden and not inverted:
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
    if key == "wrong_centre":
        off = _vec(kw["offset"], lang)
        if kw["rotation"]:
            return tr(
                "Right rotation, wrong centre: the shape is turned correctly but lies {offset} "
                "off target. R(a) alone rotates about the origin; to rotate about a centre c, "
                "move c to the origin, rotate and move it back: T(c)·R·T(−c).",
                offset=off,
            )
        return tr(
            "Right linear part, wrong position: the shape has the right form, size and turn "
            "but lies {offset} off target. Fix the translation; if the transformation must "
            "keep a point c fixed, use T(c)·…·T(−c).",
            offset=off,
        )
    if key == "wrong_position":
        return tr(
            "Right size and orientation, wrong place: the shape lies {offset} off target. "
            "Fix the translation.",
            offset=_vec(kw["offset"], lang),
        )
    if key == "too_many_blocks":
        n, limit = kw["n"], kw["limit"]
        return tr(
            "The result is right, but you used {used}; this exercise allows at most {allowed}.",
            used=tr_n_lang(lang, "{n} block", "{n} blocks", n),
            allowed=tr_n_lang(lang, "{n} block", "{n} blocks", limit),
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
            kinds=", ".join(kw["kinds"]),
            blocks=_labels(kw["blocks"]),
        )
    if key == "not_yet":
        ctx: _Context = kw["ctx"]
        matrix = kw["matrix"]
        if ctx.goal.points is not None:
            dists = np.linalg.norm(ctx.images(matrix) - ctx.targets, axis=1)
            part = tr(
                "Points on target: {hit}/{n}, largest miss: {worst}.",
                hit=int(np.sum(dists <= ctx.tol)),
                n=len(dists),
                worst=_num(float(dists.max()), lang),
            )
        elif ctx.target_matrix is not None:
            part = tr(
                "The matrix differs from the target; largest difference: {worst}.",
                worst=_num(float(np.max(np.abs(matrix - ctx.target_matrix))), lang),
            )
        else:
            part = tr("The orientation is not there yet.")
        return tr("Not yet. {details}", details=part)
    raise KeyError(key)
