"""The 2D (and later 3D) workbench document: a stack of blocks, a shape, points, settings.

Everything a student changes goes through an intent method here (``add_block``,
``move_block``, ``set_block_params`` ...) that pushes an undoable command; the
low-level ``_set_*`` setters validate, store and announce the change only when
the value really changed. Views subscribe to one signal per kind of change and
never compute mathematics themselves: they ask the derived accessors below,
which ask ``transforms/``.

Stacks are immutable (``state.notation.Stack``), so a command keeps the old and
the new stack and undo is exact.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from state import i18n
from state.events import Signal
from state.i18n import tr
from state.notation import Block, NotationError, Stack, parse_block, parse_stack
from state.shapes import DEFAULT_SHAPE, SHAPES
from state.undo import SetValueCommand, UndoStack
from transforms import homogeneous
from transforms.analysis import analyze

i18n.register(
    {
        "Add {kind}": "Přidat: {kind}",
        "Delete {kind}": "Smazat: {kind}",
        "Delete {n} blocks": "Smazat bloky ({n})",
        "Move {kind} up": "Posunout nahoru: {kind}",
        "Move {kind} down": "Posunout dolů: {kind}",
        "Duplicate {kind}": "Zdvojit: {kind}",
        "Enable {kind}": "Zapnout: {kind}",
        "Disable {kind}": "Vypnout: {kind}",
        "Invert {kind}": "Invertovat: {kind}",
        "Change {kind}": "Změnit: {kind}",
        "Move vertex {name}": "Posunout vrchol {name}",
        "Rotate about point": "Otočení kolem bodu",
        "Edit stack": "Úprava zásobníku",
        "Edit stack text": "Úprava textu zásobníku",
        "Expand rotation": "Rozložit otočení",
        "Collapse rotation": "Složit otočení",
        "Change shape": "Změnit tvar",
        "Edit vertices": "Upravit vrcholy",
        "Add point": "Přidat bod",
        "Add vector": "Přidat vektor",
        "Delete point": "Smazat bod",
        "Delete vector": "Smazat vektor",
        "Edit points": "Upravit body",
        "Change settings": "Změna nastavení",
        "Open file": "Otevření souboru",
        "Open lesson step": "Otevření kroku lekce",
        "Show solution": "Zobrazit řešení",
        "the product of these blocks overflows (an entry becomes infinite); use smaller values": (
            "součin těchto bloků přeteče (některý prvek je nekonečný); použijte menší hodnoty"
        ),
    }
)

CONVENTIONS = ("column", "row")
READINGS = ("fixed", "moving")
ANGLE_UNITS = ("deg", "rad")


@dataclass(frozen=True)
class WorkbenchSettings:
    angle_unit: str = "deg"
    decimals: int = 3
    exact: bool = True
    convention: str = "column"  # P' = M·P (GLM) or P' = P·Mᵀ
    reading: str = "fixed"  # "fixed": the object moves in fixed axes; "moving": the axes move
    show_intermediates: bool = False
    show_frame: bool = True
    show_ghost: bool = True
    seconds_per_block: float = 1.0

    def validated(self) -> WorkbenchSettings:
        problems = []
        if self.angle_unit not in ANGLE_UNITS:
            problems.append(f"angle_unit must be one of {ANGLE_UNITS}, not {self.angle_unit!r}")
        if self.convention not in CONVENTIONS:
            problems.append(f"convention must be one of {CONVENTIONS}, not {self.convention!r}")
        if self.reading not in READINGS:
            problems.append(f"reading must be one of {READINGS}, not {self.reading!r}")
        if not isinstance(self.decimals, int) or not 0 <= self.decimals <= 12:
            problems.append(f"decimals must be a whole number from 0 to 12, not {self.decimals!r}")
        if not (
            isinstance(self.seconds_per_block, (int, float))
            and 0.05 <= self.seconds_per_block <= 60
        ):
            problems.append("seconds_per_block must be between 0.05 and 60")
        if problems:
            raise ValueError("; ".join(problems))
        return self


@dataclass(frozen=True)
class ExtraPoint:
    """A point (w = 1) or a vector (w = 0) the student added to the canvas."""

    x: float
    y: float
    w: float = 1.0
    z: float = 0.0
    name: str | None = None  # a lesson's "P"; unnamed ones are numbered P1, v1, ...

    @property
    def is_vector(self) -> bool:
        return self.w == 0.0


@dataclass(frozen=True)
class Shape2D:
    name: str | None  # a shipped shape's name, or None once the student edited the vertices
    vertices: tuple[tuple[float, float], ...]

    def array(self) -> np.ndarray:
        return np.array(self.vertices, dtype=float).reshape(-1, 2)


def _shape_from_name(name: str) -> Shape2D:
    return Shape2D(name, tuple(map(tuple, SHAPES[name].vertices.tolist())))


def _finite(*values) -> bool:
    return all(isinstance(v, (int, float)) and math.isfinite(v) for v in values)


@dataclass
class _Derived:
    stack: Stack | None = None
    matrix: np.ndarray | None = None
    prefixes: list[np.ndarray] = field(default_factory=list)
    analysis: object = None


# ---- pure stack edits (they return new stacks; commands wrap them) --------------------------


def stack_insert(stack: Stack, index: int, block: Block) -> Stack:
    _check_dim(stack, block)
    blocks = list(stack.blocks)
    index = max(0, min(index, len(blocks)))
    blocks.insert(index, block)
    return dataclasses.replace(stack, blocks=tuple(blocks))


def stack_remove(stack: Stack, indices) -> Stack:
    drop = set(indices)
    return dataclasses.replace(
        stack, blocks=tuple(b for i, b in enumerate(stack.blocks) if i not in drop)
    )


def stack_move(stack: Stack, src: int, dst: int) -> Stack:
    """Move block ``src`` so that it ends up at index ``dst`` (indices of the result)."""
    blocks = list(stack.blocks)
    block = blocks.pop(src)
    dst = max(0, min(dst, len(blocks)))
    blocks.insert(dst, block)
    return dataclasses.replace(stack, blocks=tuple(blocks))


def stack_replace(stack: Stack, index: int, block: Block) -> Stack:
    _check_dim(stack, block)
    blocks = list(stack.blocks)
    blocks[index] = block
    return dataclasses.replace(stack, blocks=tuple(blocks))


def _check_dim(stack: Stack, block: Block) -> None:
    if stack.blocks and block.dim != stack.dim:
        raise NotationError(
            1, f"{block.kind} is a {block.dim}D block but the stack is {stack.dim}D"
        )


def expand_rotate_about_point(block: Block) -> list[Block] | None:
    """R(a, px, py) as its three blocks in application order: T(-p), R(a), T(p)."""
    if block.kind != "R" or block.dim != 2 or len(block.params) != 3:
        return None
    angle, px, py = block.params
    exprs = block.exprs or (None, None, None)
    a_expr = exprs[0]
    t_back = _make_block(f"T({_neg(exprs[1], px)}, {_neg(exprs[2], py)})")
    rot = _make_block(f"R({a_expr or repr(math.degrees(angle)) + 'deg'})", angle_param=angle)
    t_there = _make_block(f"T({exprs[1] or repr(px)}, {exprs[2] or repr(py)})")
    blocks = [t_back, rot, t_there]
    if block.inverted:
        blocks = [dataclasses.replace(b, inverted=not b.inverted) for b in reversed(blocks)]
    if not block.enabled:
        blocks = [dataclasses.replace(b, enabled=False) for b in blocks]
    return blocks


def collapse_rotate_about_point(blocks: list[Block]) -> Block | None:
    """The inverse of ``expand_rotate_about_point`` for T(-p), R(a), T(p); None if no match."""
    if len(blocks) != 3:
        return None
    t1, r, t2 = blocks
    if not (t1.kind == "T" and r.kind == "R" and t2.kind == "T"):
        return None
    if any(b.dim != 2 or b.inverted for b in blocks) or len(r.params) != 1:
        return None
    if not np.allclose(t1.matrix[:2, 2], -t2.matrix[:2, 2], atol=1e-12):
        return None
    px, py = t2.params
    ex = t2.exprs or (repr(px), repr(py))
    rexpr = (r.exprs or (repr(math.degrees(r.params[0])) + "deg",))[0]
    block = _make_block(f"R({rexpr}, {ex[0]}, {ex[1]})", angle_param=r.params[0])
    enabled = all(b.enabled for b in blocks)
    return dataclasses.replace(block, enabled=enabled)


def _neg(expr: str | None, value: float) -> str:
    if expr is None:
        return repr(-value)
    expr = expr.strip()
    if expr.startswith("-") and _is_atom(expr[1:]):
        return expr[1:]
    return f"-{expr}" if _is_atom(expr) else f"-({expr})"


def _is_atom(expr: str) -> bool:
    return all(ch.isalnum() or ch in "._°π" for ch in expr) and expr != ""


def _make_block(text: str, angle_param: float | None = None) -> Block:
    # The expressions are carried over verbatim; angles already carry their unit
    # ("deg" is appended when needed by the printer), so "rad" here only matters
    # for a bare repr() of an angle in radians, which we never produce.
    block = parse_block(text, dim=2, angle_unit="deg")
    if angle_param is not None and not math.isclose(block.params[0], angle_param, abs_tol=1e-12):
        block = dataclasses.replace(block, params=(angle_param, *block.params[1:]))
    return block


# ---- the document -------------------------------------------------------------------------


class Workbench:
    """What the student is working on in one workbench tab."""

    def __init__(self, dim: int = 2) -> None:
        self.dim = dim
        self.stack = Stack((), dim)
        self.shape = _shape_from_name(DEFAULT_SHAPE)
        self.points: tuple[ExtraPoint, ...] = ()
        self.settings = WorkbenchSettings()
        self.step: float | None = None  # blocks applied on the canvas; None = all of them
        self.undo_stack = UndoStack()
        self.stack_changed = Signal()  # (old_stack, new_stack)
        self.shape_changed = Signal()
        self.points_changed = Signal()
        self.settings_changed = Signal()  # (old, new)
        self.step_changed = Signal()
        self._derived = _Derived()

    # -- low-level setters: validate, store, announce real changes only --

    def _set_stack(self, stack: Stack) -> None:
        if stack == self.stack:
            return
        old, self.stack = self.stack, stack
        if self.step is not None and self.step > len(stack.blocks):
            self.step = float(len(stack.blocks))
        self.stack_changed.emit(old, stack)

    def _set_shape(self, shape: Shape2D) -> None:
        if shape == self.shape:
            return
        arr = shape.array()
        if arr.shape[0] < 1 or not np.all(np.isfinite(arr)):
            raise ValueError("a shape needs at least one vertex with finite coordinates")
        self.shape = shape
        self.shape_changed.emit()

    def _set_points(self, points: tuple[ExtraPoint, ...]) -> None:
        if points == self.points:
            return
        for p in points:
            if not _finite(p.x, p.y, p.w, p.z) or p.w not in (0.0, 1.0):
                raise ValueError(f"bad point {p}: coordinates must be finite and w 0 or 1")
        self.points = points
        self.points_changed.emit()

    def _set_settings(self, settings: WorkbenchSettings) -> None:
        settings.validated()
        if settings == self.settings:
            return
        old, self.settings = self.settings, settings
        self.settings_changed.emit(old, settings)

    def _set_document(self, values) -> None:
        """Stack, shape, points and settings at once (opening a file is one undo step)."""
        stack, shape, points, settings = values
        self._set_stack(stack)
        self._set_shape(shape)
        self._set_points(points)
        self._set_settings(settings)

    def set_step(self, step: float | None) -> None:
        """Scrub the step-through (not an undo step: it only changes what is shown)."""
        if step is not None:
            if not math.isfinite(step):
                raise ValueError("step must be a finite number")
            step = float(min(max(step, 0.0), len(self.stack.blocks)))
            if step == len(self.stack.blocks) and not self.stack.blocks:
                step = None
        if step == self.step:
            return
        self.step = step
        self.step_changed.emit()

    # -- intents (undoable) --

    def _push(self, setter, old, new, label, merge_key=None) -> None:
        if old == new:
            return
        label = tr(label)  # fixed labels; composed ones arrive translated already
        self.undo_stack.push(SetValueCommand(setter, old, new, label=label, merge_key=merge_key))

    def set_stack(self, stack: Stack, label: str = "Edit stack", merge_key=None) -> None:
        if stack.blocks and stack.dim != self.dim:
            raise NotationError(1, f"this workbench is {self.dim}D but the stack is {stack.dim}D")
        stack = dataclasses.replace(stack, dim=self.dim)
        with np.errstate(over="ignore", invalid="ignore"):
            finite = all(np.all(np.isfinite(m)) for m in stack.prefix_matrices())
        if stack.blocks and not finite:
            # Each block is finite, but e.g. S(1e308, 1) twice overflows: nothing could be drawn.
            raise NotationError(
                1,
                "the product of these blocks overflows (an entry becomes infinite); "
                "use smaller values",
            )
        self._push(self._set_stack, self.stack, stack, label, merge_key)

    def set_stack_text(self, text: str, merge_key=None) -> None:
        """Parse and apply; a NotationError leaves the stack as it was."""
        stack = parse_stack(text, dim=self.dim, angle_unit=self.settings.angle_unit)
        self.set_stack(stack, "Edit stack text", merge_key)

    def add_block(self, block: Block, index: int | None = None) -> None:
        index = len(self.stack.blocks) if index is None else index
        self.set_stack(
            stack_insert(self.stack, index, block), tr("Add {kind}", kind=kind_title(block))
        )

    def remove_blocks(self, indices) -> None:
        indices = sorted(set(indices))
        if not indices:
            return
        label = (
            tr("Delete {kind}", kind=kind_title(self.stack.blocks[indices[0]]))
            if len(indices) == 1
            else tr("Delete {n} blocks", n=len(indices))
        )
        self.set_stack(stack_remove(self.stack, indices), label)

    def move_block(self, src: int, dst: int) -> None:
        if src == dst or not 0 <= src < len(self.stack.blocks):
            return
        template = "Move {kind} up" if dst < src else "Move {kind} down"
        label = tr(template, kind=kind_title(self.stack.blocks[src]))
        self.set_stack(stack_move(self.stack, src, dst), label)

    def duplicate_block(self, index: int) -> None:
        block = self.stack.blocks[index]
        self.set_stack(
            stack_insert(self.stack, index + 1, block),
            tr("Duplicate {kind}", kind=kind_title(block)),
        )

    def set_block_enabled(self, index: int, enabled: bool) -> None:
        block = self.stack.blocks[index]
        template = "Enable {kind}" if enabled else "Disable {kind}"
        new = dataclasses.replace(block, enabled=enabled)
        self.set_stack(stack_replace(self.stack, index, new), tr(template, kind=kind_title(block)))

    def invert_block(self, index: int) -> None:
        block = self.stack.blocks[index]
        new = dataclasses.replace(block, inverted=not block.inverted)
        new.matrix  # noqa: B018 - a singular block refuses inversion here, before the change
        self.set_stack(
            stack_replace(self.stack, index, new), tr("Invert {kind}", kind=kind_title(block))
        )

    def set_block(self, index: int, block: Block, merge_key=None) -> None:
        """Replace block ``index`` (a parameter edit); a drag passes a merge_key."""
        label = tr("Change {kind}", kind=kind_title(block))
        self.set_stack(stack_replace(self.stack, index, block), label, merge_key)

    def set_block_param(self, index: int, param: int, text: str, merge_key=None) -> Block:
        """Set one parameter from the text of an editor; raises NotationError, keeps the old."""
        block = self.stack.blocks[index]
        new = replace_param(block, param, text, self.settings.angle_unit)
        self.set_block(index, new, merge_key)
        return new

    def expand_block(self, index: int) -> bool:
        parts = expand_rotate_about_point(self.stack.blocks[index])
        if parts is None:
            return False
        blocks = list(self.stack.blocks)
        blocks[index : index + 1] = parts
        self.set_stack(dataclasses.replace(self.stack, blocks=tuple(blocks)), "Expand rotation")
        return True

    def collapse_blocks(self, index: int) -> bool:
        """Collapse the T·R·T⁻¹ triple containing block ``index`` back into one block."""
        for start in (index - 2, index - 1, index):
            if start < 0:
                continue
            triple = list(self.stack.blocks[start : start + 3])
            merged = collapse_rotate_about_point(triple)
            if merged is not None:
                blocks = list(self.stack.blocks)
                blocks[start : start + 3] = [merged]
                self.set_stack(
                    dataclasses.replace(self.stack, blocks=tuple(blocks)), "Collapse rotation"
                )
                return True
        return False

    def set_shape_name(self, name: str) -> None:
        if name not in SHAPES:
            raise ValueError(f"unknown shape {name!r}; known: {', '.join(SHAPES)}")
        self._push(self._set_shape, self.shape, _shape_from_name(name), "Change shape")

    def set_vertices(self, vertices, label: str = "Edit vertices", merge_key=None) -> None:
        verts = tuple((float(x), float(y)) for x, y in vertices)
        if not verts or not all(_finite(x, y) for x, y in verts):
            raise ValueError("every vertex needs two finite coordinates")
        name = self.shape.name if verts == self.shape.vertices else None
        self._push(self._set_shape, self.shape, Shape2D(name, verts), label, merge_key)

    def move_vertex(self, index: int, x: float, y: float, merge_key=None) -> None:
        if not _finite(x, y):
            raise ValueError("vertex coordinates must be finite numbers")
        verts = list(self.shape.vertices)
        verts[index] = (float(x), float(y))
        from state.shapes import vertex_name

        self.set_vertices(verts, tr("Move vertex {name}", name=vertex_name(index)), merge_key)

    def add_point(self, x: float, y: float, vector: bool = False) -> None:
        p = ExtraPoint(float(x), float(y), 0.0 if vector else 1.0)
        self._push(
            self._set_points,
            self.points,
            (*self.points, p),
            "Add vector" if vector else "Add point",
        )

    def remove_point(self, index: int) -> None:
        pts = list(self.points)
        p = pts.pop(index)
        self._push(
            self._set_points,
            self.points,
            tuple(pts),
            "Delete vector" if p.is_vector else "Delete point",
        )

    def set_points(self, points, label: str = "Edit points") -> None:
        self._push(self._set_points, self.points, tuple(points), label)

    def update_settings(self, label: str = "Change settings", **changes) -> None:
        new = dataclasses.replace(self.settings, **changes).validated()
        self._push(self._set_settings, self.settings, new, label)

    # -- derived values (views ask these; cached per stack) --

    def _refresh(self) -> _Derived:
        d = self._derived
        if d.stack is not self.stack:
            d.stack = self.stack
            d.prefixes = self.stack.prefix_matrices()
            d.matrix = d.prefixes[-1]
            d.analysis = None
        return d

    @property
    def matrix(self) -> np.ndarray:
        return self._refresh().matrix

    def prefix_matrices(self) -> list[np.ndarray]:
        """I, B1, B2·B1, ... : the product after each block in application order."""
        return self._refresh().prefixes

    def analysis(self):
        d = self._refresh()
        if d.analysis is None:
            d.analysis = analyze(d.matrix)
        return d.analysis

    def moving_frames(self) -> list[np.ndarray]:
        """I, Bn, Bn·Bn-1, ... : the frames when reading left to right (axes move)."""
        frames = [np.eye(self.dim + 1)]
        for block in reversed(self.stack.blocks):
            m = block.matrix if block.enabled else np.eye(self.dim + 1)
            frames.append(frames[-1] @ m)
        return frames

    def matrix_at(self, position: float | None = None) -> np.ndarray:
        """The matrix shown at a step-through position: k blocks and a fraction of the next.

        In the fixed-axes reading that is the first k blocks of application order;
        in the moving-axes reading the first k blocks of written order (left to right).
        """
        n = len(self.stack.blocks)
        if position is None or position >= n:
            return self.matrix
        position = max(0.0, float(position))
        k = int(math.floor(position))
        t = position - k
        blocks = self.stack.blocks
        if self.settings.reading == "moving":
            base = self.moving_frames()[k]
            nxt = blocks[n - 1 - k]
            part = _partial(nxt, t, self.dim)
            return base @ part
        base = self.prefix_matrices()[k]
        return _partial(blocks[k], t, self.dim) @ base

    def shown_matrix(self) -> np.ndarray:
        return self.matrix_at(self.step)

    def transformed_vertices(self, matrix: np.ndarray | None = None) -> np.ndarray:
        m = self.shown_matrix() if matrix is None else matrix
        return homogeneous.transform_points(m, self.shape.array())

    def intermediate_vertices(self) -> list[np.ndarray]:
        """The shape after block 1, after blocks 1-2, ... (application order)."""
        prefixes = self.prefix_matrices()[1:]
        if not prefixes:
            return []
        return list(homogeneous.transform_points_each(prefixes, self.shape.array()))

    def point_name(self, index: int) -> str:
        """The point's own name, or P1, P2 ... for points and v1, v2 ... for vectors."""
        p = self.points[index]
        if p.name:
            return p.name
        number = sum(1 for q in self.points[: index + 1] if q.is_vector == p.is_vector)
        return f"{'v' if p.is_vector else 'P'}{number}"

    def transformed_points(self, matrix: np.ndarray | None = None) -> list[np.ndarray]:
        m = self.shown_matrix() if matrix is None else matrix
        out = []
        for p in self.points:
            xy = np.array([[p.x, p.y]])
            if p.is_vector:
                out.append(homogeneous.transform_vectors(m, xy)[0])
            else:
                out.append(homogeneous.transform_points(m, xy)[0])
        return out


def _partial(block: Block, t: float, dim: int) -> np.ndarray:
    if not block.enabled or t <= 0:
        return np.eye(dim + 1)
    if t >= 1:
        return block.matrix
    return block.interpolated(t).matrix


def kind_title(block: Block) -> str:
    from state.notation import KINDS

    spec = KINDS.get(block.kind)
    if block.kind == "R" and block.dim == 2 and len(block.params) == 3:
        return tr("Rotate about point")
    if spec is None:
        return block.kind
    return spec.title_cs if i18n.language() == "cs" else spec.title_en


def replace_param(block: Block, param: int, text: str, angle_unit: str) -> Block:
    """A copy of ``block`` with parameter ``param`` read from ``text``, checked as a whole.

    The block is re-parsed from its own printed form with the new argument, so every
    check of the notation (NaN, zero axis, singular inverse) applies to field edits too.
    """
    from state.notation import evaluate_expression

    spec_angle = _is_angle_param(block, param)
    value = evaluate_expression(text, angle=spec_angle, angle_unit=angle_unit)
    exprs = list(block.exprs or [None] * len(block.params))
    exprs[param] = text.strip()
    if spec_angle and _bare_number(text):
        exprs[param] = text.strip() + angle_unit
    params = list(block.params)
    params[param] = value
    new = dataclasses.replace(block, params=tuple(params), exprs=tuple(exprs))
    new = parse_block(new.to_text(), dim=block.dim, angle_unit=angle_unit)
    return new


def _bare_number(text: str) -> bool:
    try:
        float(text.strip())
        return True
    except ValueError:
        return False


def _is_angle_param(block: Block, index: int) -> bool:
    return block.names[index] in block.spec.angle_params
