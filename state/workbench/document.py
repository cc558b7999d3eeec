"""The workbench document (2D and 3D): a stack of blocks, a shape, points and vectors.

Everything a student changes goes through an intent method here (``add_block``,
``move_blocks``, ``set_block_param`` ...) that pushes an undoable command with a translated
label (the catalogue's context "undo": the Undo menu shows "Undo <label>"; a caller that
passes a label passes it translated); the low-level ``_set_*`` setters validate, store and
announce the change only when the value really changed. Views subscribe to one signal per
kind of change and never compute mathematics themselves: they ask the derived accessors below
(matrices, prefixes, frames, the step-through state of each block, the analysis), which are
computed once per stack.

The same code serves ``dim`` 2 and 3: coordinates are tuples of ``dim`` numbers.

View settings (units, decimals, convention, reading, toggles) are held here for the views to
read, but they are not document content: changing them is no undo step and does not mark the
document unsaved; the widgets keep them in QSettings. Stacks are immutable
(``state.notation.Stack``), so a command keeps the old and the new stack and undo is exact.
"""

from __future__ import annotations

import dataclasses
import math
import re
from dataclasses import dataclass, field

import numpy as np

from state.events import Signal
from state.expansion import COLLAPSE_SIZES, axis_runs, collapse_blocks, expand_block
from state.i18n import NC_, tr, tr_ctx
from state.notation import Block, NotationError, Stack, parse_block, parse_stack
from state.undo import SetValueCommand, UndoStack
from state.workbench.edits import (
    stack_insert,
    stack_move,
    stack_remove,
    stack_replace,
)
from state.workbench.shapes import DEFAULT_SHAPES, shapes_for, vertex_name
from transforms import homogeneous
from transforms.analysis import analyze

CONVENTIONS = ("column", "row")
READINGS = ("fixed", "moving")
ANGLE_UNITS = ("deg", "rad")
FILE_KEYS = ("dim", "stack", "shape", "points", "step")

# Lengths, factors, matrix entries and rotation centres beyond this cannot be drawn (a view's
# range and tick labels lose every digit); angles are unbounded (they wrap).
MAX_MAGNITUDE = 1e12
_BOUNDED_KINDS = frozenset({"T", "S", "Sh", "ShX", "ShY", "ShZ", "M"})
_BOUNDED_NAMES = frozenset({"px", "py", "pz"})


@dataclass(frozen=True)
class WorkbenchSettings:
    """How the document is shown: view state, never undo steps, never in files."""

    angle_unit: str = "deg"
    decimals: int = 3
    exact: bool = True
    convention: str = "column"  # P' = M·P (GLM) or P' = P·Mᵀ
    reading: str = "fixed"  # "fixed": the object moves in fixed axes; "moving": the axes move
    show_intermediates: bool = False
    show_frame: bool = True
    show_ghost: bool = True
    seconds_per_block: float = 1.0
    # 3D: the face whose normal is drawn both ways, M·n and (M⁻¹)ᵀ·n ("" draws none).
    normal_face: str = ""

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
        if not isinstance(self.normal_face, str):
            problems.append(f"normal_face must be a face's name, not {self.normal_face!r}")
        if problems:
            raise ValueError("; ".join(problems))
        return self


@dataclass(frozen=True)
class ExtraPoint:
    """A point (w = 1) or a vector (w = 0) the student added; z is 0 in 2D."""

    x: float
    y: float
    w: float = 1.0
    z: float = 0.0
    name: str | None = None  # a lesson's "P"; unnamed ones are numbered P1, v1, ...

    @property
    def is_vector(self) -> bool:
        return self.w == 0.0

    def coords(self, dim: int) -> tuple[float, ...]:
        return (self.x, self.y) if dim == 2 else (self.x, self.y, self.z)

    @classmethod
    def at(cls, coords, vector: bool = False, name: str | None = None) -> ExtraPoint:
        x, y, *rest = (float(c) for c in coords)
        return cls(x, y, 0.0 if vector else 1.0, rest[0] if rest else 0.0, name or None)


@dataclass(frozen=True)
class Shape:
    """The object being transformed: a shipped shape's ``name`` (None once edited) and its
    vertices, tuples of ``dim`` coordinates."""

    name: str | None
    vertices: tuple[tuple[float, ...], ...]

    @property
    def dim(self) -> int:
        return len(self.vertices[0]) if self.vertices else 2

    def array(self) -> np.ndarray:
        return np.array(self.vertices, dtype=float).reshape(-1, self.dim)


Shape2D = Shape  # the name of the 2D-only days, kept for saved code and tests


def shape_from_name(name: str, dim: int = 2) -> Shape:
    shapes = shapes_for(dim)
    if name not in shapes:
        raise ValueError(f"unknown shape {name!r}; known: {', '.join(shapes)}")
    return Shape(name, tuple(map(tuple, shapes[name].vertices.tolist())))


def _finite(*values) -> bool:
    return all(isinstance(v, (int, float)) and math.isfinite(v) for v in values)


def too_large_param(block: Block) -> int | None:
    """The index of a parameter of ``block`` beyond MAX_MAGNITUDE (None if there is none)."""
    for i, (name, x) in enumerate(zip(block.names, block.params)):
        if name in block.spec.angle_params:
            continue
        if (block.kind in _BOUNDED_KINDS or name in _BOUNDED_NAMES) and abs(x) > MAX_MAGNITUDE:
            return i
    return None


@dataclass
class _Derived:
    stack: Stack | None = None
    matrix: np.ndarray | None = None
    prefixes: list[np.ndarray] = field(default_factory=list)
    frames: list[np.ndarray] | None = None
    analysis: object = None
    shown_key: tuple | None = None
    shown_analysis: object = None
    axis_runs: list | None = None


def _blocks_label(blocks, one: str, many: str) -> str:
    """The undo label for ``blocks``: ``one`` names the kind of a single block, ``many`` counts
    several (msgids of the context "undo", marked with NC_ by the caller)."""
    if len(blocks) == 1:
        return tr_ctx("undo", one, kind=kind_title(blocks[0]))
    return tr_ctx("undo", many, n=len(blocks))


# ---- the document -------------------------------------------------------------------------


class Workbench:
    """What the student is working on in one workbench tab (2D or 3D)."""

    def __init__(self, dim: int = 2) -> None:
        if dim not in (2, 3):
            raise ValueError(f"a workbench is 2D or 3D, not {dim!r}")
        self.dim = dim
        self.stack = Stack((), dim)
        self.shape = shape_from_name(DEFAULT_SHAPES[dim], dim)
        self.points: tuple[ExtraPoint, ...] = ()
        self.settings = WorkbenchSettings()
        self.step: float | None = None  # blocks applied in the views; None = all of them
        self.undo_stack = UndoStack()
        self.stack_changed = Signal()  # (old_stack, new_stack)
        self.shape_changed = Signal()
        self.points_changed = Signal()
        self.settings_changed = Signal()  # (old, new)
        self.step_changed = Signal()
        self.changed = Signal()  # any change of content (stack, shape, points)
        self._derived = _Derived()
        self._expanded: dict[tuple, Block] = {}  # factors -> the block they were expanded from

    # -- low-level setters: validate, store, announce real changes only --

    def _set_stack(self, stack: Stack) -> None:
        if stack == self.stack:
            return
        old, self.stack = self.stack, stack
        if self.step is not None and self.step > len(stack.blocks):
            self.step = float(len(stack.blocks))
        self.stack_changed.emit(old, stack)
        self.changed.emit()

    def _set_shape(self, shape: Shape) -> None:
        if shape == self.shape:
            return
        arr = shape.array()
        if arr.shape[0] < 1 or arr.shape[1] != self.dim or not np.all(np.isfinite(arr)):
            raise ValueError(
                f"a shape needs at least one vertex with {self.dim} finite coordinates"
            )
        self.shape = shape
        self.shape_changed.emit()
        self.changed.emit()

    def _set_points(self, points: tuple[ExtraPoint, ...]) -> None:
        if points == self.points:
            return
        for p in points:
            if not _finite(p.x, p.y, p.w, p.z) or p.w not in (0.0, 1.0):
                raise ValueError(f"bad point {p}: coordinates must be finite and w 0 or 1")
            if self.dim == 2 and p.z != 0.0:
                raise ValueError(f"bad point {p}: a 2D point has no z")
        self.points = points
        self.points_changed.emit()
        self.changed.emit()

    def _set_settings(self, settings: WorkbenchSettings) -> None:
        settings.validated()
        if settings == self.settings:
            return
        old, self.settings = self.settings, settings
        self.settings_changed.emit(old, settings)

    def _set_document(self, values) -> None:
        """Stack, shape and points at once (opening a file is one undo step)."""
        stack, shape, points = values
        self._set_stack(stack)
        self._set_shape(shape)
        self._set_points(points)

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
        self.undo_stack.push(SetValueCommand(setter, old, new, label=label, merge_key=merge_key))

    def check_stack(self, stack: Stack) -> Stack:
        """``stack`` as this document takes it, or NotationError saying what is wrong."""
        if stack.blocks and stack.dim != self.dim:
            raise NotationError.build(
                1,
                "this workbench is {dim}D but the stack is {stack_dim}D",
                dim=self.dim,
                stack_dim=stack.dim,
            )
        stack = dataclasses.replace(stack, dim=self.dim)
        for block in stack.blocks:
            index = too_large_param(block)
            if index is not None:
                raise NotationError.build(
                    1,
                    "{name} of {kind} is too large to draw; use a value up to 1e12",
                    param_index=index,
                    name=block.names[index],
                    kind=block.kind,
                )
        with np.errstate(over="ignore", invalid="ignore"):
            finite = all(np.all(np.isfinite(m)) for m in stack.prefix_matrices())
        if stack.blocks and not finite:
            # Each block is finite, but e.g. S(1e12, 1) a few times overflows: nothing to draw.
            raise NotationError.build(
                1,
                "the product of these blocks overflows (an entry becomes infinite); "
                "use smaller values",
            )
        return stack

    def set_stack(self, stack: Stack, label: str | None = None, merge_key=None) -> None:
        stack = self.check_stack(stack)
        label = label or tr_ctx("undo", "Edit stack")
        self._push(self._set_stack, self.stack, stack, label, merge_key)

    def set_stack_text(self, text: str, merge_key=None) -> None:
        """Parse and apply; a NotationError leaves the stack as it was."""
        stack = parse_stack(text, dim=self.dim, angle_unit=self.settings.angle_unit)
        self.set_stack(stack, tr_ctx("undo", "Edit stack text"), merge_key)

    def add_block(self, block: Block, index: int | None = None) -> None:
        self.insert_blocks(len(self.stack.blocks) if index is None else index, [block])

    def insert_blocks(self, index: int, blocks, label: str | None = None) -> None:
        """Insert ``blocks`` (application order) at ``index`` as one undo step."""
        blocks = list(blocks)
        if not blocks:
            return
        stack = self.stack
        for offset, block in enumerate(blocks):
            stack = stack_insert(stack, index + offset, block)
        label = label or _blocks_label(
            blocks, NC_("undo", "Add {kind}"), NC_("undo", "Add {n} blocks")
        )
        self.set_stack(stack, label)

    def remove_blocks(self, indices) -> None:
        indices = sorted({i for i in indices if 0 <= i < len(self.stack.blocks)})
        if not indices:
            return
        label = _blocks_label(
            [self.stack.blocks[i] for i in indices],
            NC_("undo", "Delete {kind}"),
            NC_("undo", "Delete {n} blocks"),
        )
        self.set_stack(stack_remove(self.stack, indices), label)

    def move_block(self, src: int, dst: int) -> None:
        if src == dst or not 0 <= src < len(self.stack.blocks):
            return
        label = tr_ctx(
            "undo",
            "Move {kind} up" if dst < src else "Move {kind} down",
            kind=kind_title(self.stack.blocks[src]),
        )
        self.set_stack(stack_move(self.stack, src, dst), label)

    def move_blocks(self, indices, dst: int) -> list[int]:
        """Move the blocks at ``indices`` together so that the first lands at ``dst`` (an
        index of the result); the new indices of the moved blocks."""
        blocks = list(self.stack.blocks)
        rows = sorted({i for i in indices if 0 <= i < len(blocks)})
        if not rows:
            return []
        if len(rows) == 1:
            self.move_block(rows[0], dst)
            return [max(0, min(dst, len(blocks) - 1))]
        moved = [blocks[r] for r in rows]
        rest = [b for i, b in enumerate(blocks) if i not in set(rows)]
        dst = max(0, min(dst, len(rest)))
        rest[dst:dst] = moved
        if dst < rows[0]:
            label = tr_ctx("undo", "Move {n} blocks up", n=len(rows))
        elif dst > rows[0]:
            label = tr_ctx("undo", "Move {n} blocks down", n=len(rows))
        else:
            label = tr_ctx("undo", "Move {n} blocks", n=len(rows))
        self.set_stack(dataclasses.replace(self.stack, blocks=tuple(rest)), label)
        return list(range(dst, dst + len(moved)))

    def duplicate_block(self, index: int) -> None:
        self.duplicate_blocks([index])

    def duplicate_blocks(self, indices) -> list[int]:
        """Copies of the blocks at ``indices`` right after the last of them; their indices."""
        blocks = list(self.stack.blocks)
        rows = sorted({i for i in indices if 0 <= i < len(blocks)})
        if not rows:
            return []
        copies = [blocks[r] for r in rows]
        at = rows[-1] + 1
        label = _blocks_label(
            copies, NC_("undo", "Duplicate {kind}"), NC_("undo", "Duplicate {n} blocks")
        )
        self.insert_blocks(at, copies, label)
        return list(range(at, at + len(copies)))

    def set_block_enabled(self, index: int, enabled: bool) -> None:
        self.set_blocks_enabled([index], enabled)

    def set_blocks_enabled(self, indices, enabled: bool) -> None:
        blocks = list(self.stack.blocks)
        rows = sorted({i for i in indices if 0 <= i < len(blocks)})
        if not rows:
            return
        for r in rows:
            blocks[r] = dataclasses.replace(blocks[r], enabled=enabled)
        one, many = (
            (NC_("undo", "Enable {kind}"), NC_("undo", "Enable {n} blocks"))
            if enabled
            else (NC_("undo", "Disable {kind}"), NC_("undo", "Disable {n} blocks"))
        )
        label = _blocks_label([self.stack.blocks[r] for r in rows], one, many)
        self.set_stack(dataclasses.replace(self.stack, blocks=tuple(blocks)), label)

    def toggle_blocks(self, indices) -> None:
        """Like a group of check boxes: if any is on, all go off; otherwise all on."""
        rows = [i for i in indices if 0 <= i < len(self.stack.blocks)]
        if rows:
            self.set_blocks_enabled(rows, not any(self.stack.blocks[r].enabled for r in rows))

    def invert_block(self, index: int) -> None:
        self.invert_blocks([index])

    def invert_blocks(self, indices) -> None:
        blocks = list(self.stack.blocks)
        rows = sorted({i for i in indices if 0 <= i < len(blocks)})
        if not rows:
            return
        for r in rows:
            blocks[r] = dataclasses.replace(blocks[r], inverted=not blocks[r].inverted)
            blocks[r].matrix  # noqa: B018 - a singular block refuses inversion here, before the change
        label = _blocks_label(
            [self.stack.blocks[r] for r in rows],
            NC_("undo", "Invert {kind}"),
            NC_("undo", "Invert {n} blocks"),
        )
        self.set_stack(dataclasses.replace(self.stack, blocks=tuple(blocks)), label)

    def set_block(self, index: int, block: Block, merge_key=None) -> None:
        """Replace block ``index`` (a parameter edit); a drag passes a merge_key."""
        label = tr_ctx("undo", "Change {kind}", kind=kind_title(block))
        self.set_stack(stack_replace(self.stack, index, block), label, merge_key)

    def set_block_param(self, index: int, param: int, text: str, merge_key=None) -> Block:
        """Set one parameter from the text of an editor; raises NotationError, keeps the old."""
        block = self.stack.blocks[index]
        new = replace_param(block, param, text, self.settings.angle_unit)
        self.set_block(index, new, merge_key)
        return new

    def expandable(self, index: int) -> bool:
        return self.expansion(index) is not None

    def expansion(self, index: int) -> list | None:
        """The factors block ``index`` expands into (application order), or None."""
        blocks = self.stack.blocks
        return expand_block(blocks[index]) if 0 <= index < len(blocks) else None

    def expand_block(self, index: int) -> bool:
        block = self.stack.blocks[index] if 0 <= index < len(self.stack.blocks) else None
        parts = self.expansion(index)
        if parts is None:
            return False
        # Collapsing these very factors gives back the block as it was written (its axis as
        # typed, not the direction read back from α and β).
        self._expanded[tuple(parts)] = block
        blocks = list(self.stack.blocks)
        blocks[index : index + 1] = parts
        if block.kind == "E":
            label = tr_ctx("undo", "Expand Euler angles")
        elif block.kind == "Q":
            label = tr_ctx("undo", "Expand quaternion")
        else:
            label = tr_ctx("undo", "Expand rotation")
        self.set_stack(dataclasses.replace(self.stack, blocks=tuple(blocks)), label)
        return True

    def _collapsed(self, run) -> Block | None:
        run = tuple(run)
        remembered = self._expanded.get(run)
        return remembered if remembered is not None else collapse_blocks(run)

    def collapse_start(self, index: int) -> int | None:
        """Where the expanded rotation that contains block ``index`` starts, or None."""
        return (self._collapse_run(index) or (None, None))[0]

    def _collapse_run(self, index: int):
        blocks = self.stack.blocks
        if not 0 <= index < len(blocks):
            return None
        for start in range(max(0, index - 6), index + 1):
            for size in COLLAPSE_SIZES:
                if start <= index < start + size and start + size <= len(blocks):
                    merged = self._collapsed(blocks[start : start + size])
                    if merged is not None:
                        return start, size, merged
        return None

    def collapse_blocks(self, index: int) -> bool:
        """Collapse the expanded rotation containing block ``index`` back into one block."""
        found = self._collapse_run(index)
        if found is None:
            return False
        start, size, merged = found
        blocks = list(self.stack.blocks)
        blocks[start : start + size] = [merged]
        self.set_stack(
            dataclasses.replace(self.stack, blocks=tuple(blocks)),
            tr_ctx("undo", "Collapse rotation"),
        )
        return True

    def axis_runs(self):
        """The rotations about an axis written as the lecture's factors (``state.expansion``),
        cached per stack."""
        d = self._refresh()
        if d.axis_runs is None:
            d.axis_runs = axis_runs(self.stack)
        return d.axis_runs

    def set_shape_name(self, name: str, label: str | None = None) -> None:
        label = label or tr_ctx("undo", "Change shape")
        self._push(self._set_shape, self.shape, shape_from_name(name, self.dim), label)

    def set_vertices(self, vertices, label: str | None = None, merge_key=None) -> None:
        verts = tuple(tuple(float(c) for c in v) for v in vertices)
        if not verts or not all(len(v) == self.dim and _finite(*v) for v in verts):
            raise ValueError(f"every vertex needs {self.dim} finite coordinates")
        name = self.shape.name if verts == self.shape.vertices else None
        label = label or tr_ctx("undo", "Edit vertices")
        self._push(self._set_shape, self.shape, Shape(name, verts), label, merge_key)

    def move_vertex(self, index: int, *coords: float, merge_key=None) -> None:
        if len(coords) != self.dim or not _finite(*coords):
            raise ValueError(f"a vertex needs {self.dim} finite coordinates")
        verts = list(self.shape.vertices)
        verts[index] = tuple(float(c) for c in coords)
        label = tr_ctx("undo", "Move vertex {name}", name=vertex_name(index))
        self.set_vertices(verts, label, merge_key)

    def add_point(self, *coords: float, vector: bool = False) -> None:
        if len(coords) != self.dim or not _finite(*coords):
            raise ValueError(f"a point needs {self.dim} finite coordinates")
        p = ExtraPoint.at(coords, vector)
        self._push(
            self._set_points,
            self.points,
            (*self.points, p),
            tr_ctx("undo", "Add vector" if vector else "Add point"),
        )

    def remove_point(self, index: int) -> None:
        pts = list(self.points)
        p = pts.pop(index)
        self._push(
            self._set_points,
            self.points,
            tuple(pts),
            tr_ctx("undo", "Delete vector" if p.is_vector else "Delete point"),
        )

    def set_points(self, points, label: str | None = None) -> None:
        label = label or tr_ctx("undo", "Edit points")
        self._push(self._set_points, self.points, tuple(points), label)

    def update_settings(self, **changes) -> None:
        """Change view settings: no undo step, the document stays as saved."""
        self._set_settings(dataclasses.replace(self.settings, **changes).validated())

    # -- the file section and a fresh start (the lab contract) --

    def to_dict(self) -> dict:
        return {
            "dim": self.dim,
            "stack": self.stack.to_text(),
            "shape": {"name": self.shape.name, "vertices": [list(v) for v in self.shape.vertices]},
            "points": [
                {
                    "x": p.x,
                    "y": p.y,
                    "w": p.w,
                    **({"z": p.z} if p.z else {}),
                    **({"name": p.name} if p.name else {}),
                }
                for p in self.points
            ],
            "step": self.step,
        }

    def load_dict(self, data: dict, *, undoable: bool = True, label: str | None = None) -> None:
        """Load a file section; everything is validated before anything changes (ValueError
        whose message names the key)."""
        stack, shape, points, step = self._read_dict(data)
        new = (stack, shape, points)
        if undoable:
            # One intent, one undo step: Undo after Open brings back all of the previous work.
            label = label or tr_ctx("undo", "Open file")
            self._push(self._set_document, (self.stack, self.shape, self.points), new, label)
        else:
            self._set_document(new)
        self.set_step(step)

    def _read_dict(self, data: dict):
        if not isinstance(data, dict):
            raise ValueError("the document section must be a JSON object")
        unknown = set(data) - set(FILE_KEYS)
        if unknown:
            raise ValueError(f"unknown keys in the document: {', '.join(sorted(unknown))}")
        try:
            dim = int(data.get("dim", self.dim))
        except (TypeError, ValueError):
            raise ValueError("'dim' must be 2 or 3") from None
        if dim != self.dim:
            raise ValueError(f"this is a {dim}D workbench; open it in the {dim}D workbench")
        try:
            stack = self.check_stack(parse_stack(str(data.get("stack", "")), dim=dim))
        except NotationError as exc:
            raise ValueError(f"'stack': {exc.localized('en')}") from None
        try:
            shape = data.get("shape") or {}
            verts = tuple(tuple(float(c) for c in v) for v in shape.get("vertices", []))
            if not verts:
                raise ValueError("'shape' has no vertices")
            if any(len(v) != dim for v in verts):
                raise ValueError(f"'shape' needs vertices of {dim} coordinates")
            if not all(math.isfinite(c) for v in verts for c in v):
                raise ValueError("'shape' has a vertex that is not a finite number")
            points = []
            for i, p in enumerate(data.get("points", []), start=1):
                point = ExtraPoint(
                    float(p["x"]),
                    float(p["y"]),
                    float(p.get("w", 1.0)),
                    float(p.get("z", 0.0)),
                    name=str(p["name"]) if p.get("name") else None,
                )
                if not _finite(point.x, point.y, point.z) or point.w not in (0.0, 1.0):
                    raise ValueError(
                        f"'points' entry {i} needs finite coordinates and w = 1 (point) or "
                        "0 (vector)"
                    )
                if dim == 2 and point.z:
                    raise ValueError(f"'points' entry {i} has a z in a 2D workbench")
                points.append(point)
            step = data.get("step")
            step = None if step is None else float(step)
            if step is not None and not math.isfinite(step):
                raise ValueError("'step' must be a finite number or null")
        except (TypeError, KeyError, AttributeError) as exc:
            raise ValueError(f"damaged workbench document: {exc}") from None
        name = shape.get("name")
        return stack, Shape(name if isinstance(name, str) else None, verts), tuple(points), step

    def replace_content(self, stack: Stack, shape: Shape, points, label: str) -> None:
        """Stack, shape and points at once, as one undo step (a lesson step, Reset step)."""
        stack = self.check_stack(stack)
        points = tuple(points)
        self._push(
            self._set_document, (self.stack, self.shape, self.points), (stack, shape, points), label
        )

    def reset(self, label: str | None = None) -> None:
        """A fresh document (File → New) as one undo step; view settings stay."""
        fresh = Workbench(self.dim)
        label = label or tr_ctx("undo", "New document")
        self._push(
            self._set_document,
            (self.stack, self.shape, self.points),
            (fresh.stack, fresh.shape, fresh.points),
            label,
        )
        self.set_step(None)

    # -- derived values (views ask these; cached per stack) --

    def _refresh(self) -> _Derived:
        d = self._derived
        if d.stack is not self.stack:
            d.stack = self.stack
            d.prefixes = self.stack.prefix_matrices()
            d.matrix = d.prefixes[-1]
            d.frames = None
            d.analysis = None
            d.shown_key = None
            d.shown_analysis = None
            d.axis_runs = None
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

    def shown_analysis(self):
        """The analysis of what the views show: M, or the partial product while stepping."""
        d = self._refresh()
        if self.step is None or self.step >= len(self.stack.blocks):
            return self.analysis()
        key = (self.step, self.settings.reading)
        if d.shown_key != key:
            d.shown_key = key
            d.shown_analysis = analyze(self.matrix_at(self.step))
        return d.shown_analysis

    def moving_frames(self) -> list[np.ndarray]:
        """I, Bn, Bn·Bn-1, ... : the frames when reading left to right (axes move)."""
        d = self._refresh()
        if d.frames is None:
            frames = [np.eye(self.dim + 1)]
            for block in reversed(self.stack.blocks):
                m = block.matrix if block.enabled else np.eye(self.dim + 1)
                frames.append(frames[-1] @ m)
            d.frames = frames
        return d.frames

    # -- the step-through: one reading order for every view --

    def reading_index(self, k: int) -> int:
        """The block index of the k-th block (0-based) in the current reading order:
        application order for fixed axes, written order (left to right) for moving axes."""
        n = len(self.stack.blocks)
        return n - 1 - k if self.settings.reading == "moving" else k

    def reading_position(self, index: int) -> int:
        """Where block ``index`` comes in the current reading order (0-based)."""
        return self.reading_index(index)  # the map is its own inverse

    def block_state(self, index: int) -> tuple[str, float]:
        """("applied" | "partial" | "pending", fraction) of block ``index`` at the step."""
        n = len(self.stack.blocks)
        step = self.step
        if step is None or step >= n:
            return "applied", 1.0
        k = int(math.floor(step))
        t = step - k
        order = self.reading_position(index)
        if order < k:
            return "applied", 1.0
        if order == k and t > 0:
            return "partial", t
        return "pending", 0.0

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
        nxt = blocks[self.reading_index(k)]
        if self.settings.reading == "moving":
            return self.moving_frames()[k] @ _partial(nxt, t, self.dim)
        return _partial(nxt, t, self.dim) @ self.prefix_matrices()[k]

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

    # -- rotation axes (3D): what the view draws and the line it says per step --

    def _current_block(self) -> int | None:
        """The block being applied or last applied at the step (None: all, or none yet)."""
        n = len(self.stack.blocks)
        if self.step is None or self.step >= n:
            return None
        k = int(math.floor(self.step))
        if self.step > k:
            return self.reading_index(k)
        return self.reading_index(k - 1) if k >= 1 else None

    def _partial_run(self, run) -> np.ndarray:
        """The product of the run's blocks applied so far at the step (fixed axes)."""
        m = np.eye(4)
        n = len(self.stack.blocks)
        pos = float(n) if self.step is None else float(self.step)
        for i in run.indices:
            if pos <= i:
                break
            m = _partial(self.stack.blocks[i], min(pos - i, 1.0), 3) @ m
        return m

    def rotation_axes(self) -> list[ShownAxis]:
        """The axes of the 3D rotations about an axis, for the view to draw.

        A block R(ω, v[, p]) has its axis through p (the origin) along v. The seven (five)
        factors of such a rotation carry their axis with them while the step-through applies
        them, as the lecture draws it: to the origin, into the XY plane, onto +x, and back.
        In the moving-axes reading an axis is drawn in the frame its block acts in.
        """
        if self.dim != 3:
            return []
        current = self._current_block()
        moving = self.settings.reading == "moving"
        out = []
        runs = self.axis_runs()
        in_run = {i for run in runs for i in run.indices}
        for run in runs:
            if moving:
                frame = self.moving_frames()[len(self.stack.blocks) - run.start - run.size]
            else:
                frame = self._partial_run(run)
            out.append(_shown_axis(frame, run.point, run.axis, current in run.indices))
        for i, block in enumerate(self.stack.blocks):
            if block.kind != "R" or i in in_run or not block.enabled:
                continue
            p = block.params
            point = np.array(p[4:7] if len(p) == 7 else (0.0, 0.0, 0.0))
            frame = self.moving_frames()[self.reading_position(i)] if moving else np.eye(4)
            out.append(_shown_axis(frame, point, np.array(p[1:4]), current == i))
        return out

    def step_note(self) -> str:
        """What the block at the step does, when it is a factor of a rotation about an axis
        (or such a rotation): "" otherwise (translated). With every block applied (the end of
        the step-through, or not stepping) the last factor's line comes with the run's
        formula and numbers on a second line, so "T⁻¹: move P back …" is read whether the
        student plays the run or steps it with the keys or the slider."""
        if self.dim != 3:
            return ""
        current = self._current_block()
        runs = self.axis_runs()
        if current is None and self.step is None:
            n = len(self.stack.blocks)
            last = self.reading_index(n - 1) if n else None
            for run in runs:
                if last in run.indices:
                    return run.note(last) + "\n" + _run_summary(run)
            if runs:
                return _run_summary(runs[0])
        for run in runs:
            if current in run.indices:
                return run.note(current)
        if current is not None:
            block = self.stack.blocks[current]
            if block.kind == "R" and block.dim == 3:
                return _axis_block_note(block)
        return ""

    def step_notes(self) -> list[str]:
        """Every text ``step_note`` can give for this stack, whatever the step (the view makes
        room for the longest once, so the step-through never moves the picture)."""
        if self.dim != 3:
            return []
        out = []
        runs = self.axis_runs()
        in_run = {i for run in runs for i in run.indices}
        for run in runs:
            out += [run.note(i) for i in run.indices]
            out.append(run.note(run.indices[-1]) + "\n" + _run_summary(run))
            out.append(run.note(run.indices[0]) + "\n" + _run_summary(run))
        for i, block in enumerate(self.stack.blocks):
            if i not in in_run and block.kind == "R" and block.dim == 3:
                out.append(_axis_block_note(block))
        return out

    def shape_info(self):
        """The shipped shape (``shapes.Shape``) the document's shape is, or None once edited."""
        name = self.shape.name
        return shapes_for(self.dim).get(name) if name else None

    def face_normal(self, matrix: np.ndarray | None = None) -> FaceNormal | None:
        """The chosen face's normal (settings.normal_face) after the shown matrix, or None."""
        info = self.shape_info()
        wanted = self.settings.normal_face
        if self.dim != 3 or info is None or not wanted:
            return None
        face = next((f for f in info.faces if f.name == wanted), None)
        if face is None:
            return None
        return face_normal(face, self.shown_matrix() if matrix is None else matrix)

    def transformed_points(self, matrix: np.ndarray | None = None) -> list[np.ndarray]:
        m = self.shown_matrix() if matrix is None else matrix
        out = []
        for p in self.points:
            xy = np.array([p.coords(self.dim)])
            if p.is_vector:
                out.append(homogeneous.transform_vectors(m, xy)[0])
            else:
                out.append(homogeneous.transform_points(m, xy)[0])
        return out


def _run_summary(run) -> str:
    return tr(
        "T⁻¹·Rx(α)⁻¹·Rz(β)⁻¹·Rx(ω)·Rz(β)·Rx(α)·T: ω = {omega}, v = {v}, P = {p}, "
        "α = {alpha}, β = {beta}",
        **run.note_fields(),
    )


def _axis_block_note(block) -> str:
    return tr(
        "{block}: a rotation about an axis; select it in the stack and press + to see the "
        "lecture's seven factors",
        block=block.label,
    )


@dataclass(frozen=True, eq=False)
class ShownAxis:
    """An axis of rotation as the 3D view draws it: a point on it, its unit direction, and
    whether the step-through is applying its rotation now."""

    point: np.ndarray
    direction: np.ndarray
    active: bool


def _shown_axis(frame: np.ndarray, point, direction, active: bool) -> ShownAxis:
    p = homogeneous.transform_points(frame, np.asarray(point, dtype=float)[None, :])[0]
    d = homogeneous.transform_vectors(frame, np.asarray(direction, dtype=float)[None, :])[0]
    n = float(np.linalg.norm(d))
    return ShownAxis(p, d / n if n > 1e-12 else np.asarray(direction, dtype=float), active)


@dataclass(frozen=True, eq=False)
class FaceNormal:
    """The normal of a face after the shown matrix M, both ways (3D).

    ``at`` is the image of the face's point; ``wrong`` = M·n (n as a direction: wrong for a
    normal unless M is a rotation times a uniform scale); ``right`` = (M⁻¹)ᵀ·n, None when M
    has no inverse (``reason`` says why); ``angle`` between the two, radians (None without
    ``right``). Both normals are scaled to unit length for drawing; a face flattened to a line
    or a point has no ``wrong`` direction (None).
    """

    face: object
    at: np.ndarray
    wrong: np.ndarray | None
    right: np.ndarray | None
    angle: float | None
    reason: str = ""


def face_normal(face, matrix: np.ndarray) -> FaceNormal:
    """``face`` (a ``shapes.Face``) carried by ``matrix``: see FaceNormal."""
    from transforms.errors import SingularMatrixError, TransformError

    n = np.asarray(face.normal, dtype=float)
    at = homogeneous.transform_points(matrix, np.array([face.centre], dtype=float))[0]
    wrong = homogeneous.transform_vectors(matrix, n[None, :])[0]
    wrong = _unit(wrong)
    try:
        right = _unit(homogeneous.transform_normals(matrix, n[None, :])[0])
    except (SingularMatrixError, TransformError, np.linalg.LinAlgError):
        right = None
    reason = "" if right is not None else _no_normal_matrix(matrix)
    angle = None
    if right is not None and wrong is not None:
        angle = math.atan2(float(np.linalg.norm(np.cross(wrong, right))), float(wrong @ right))
    return FaceNormal(face, at, wrong, right, angle, reason)


def _no_normal_matrix(matrix: np.ndarray) -> str:
    """Why (M⁻¹)ᵀ cannot be drawn, in the interface language (the view puts "no normal
    matrix:" before it)."""
    from state.i18n import localize
    from transforms.analysis import inverse
    from transforms.errors import SingularMatrixError

    try:
        inverse(matrix)
    except SingularMatrixError as exc:
        return tr("M has no inverse ({reason})", reason=localize(exc.reason))
    with np.errstate(all="ignore"):
        det = float(np.linalg.det(np.asarray(matrix, dtype=float)[:3, :3]))
    return tr(
        "M is so close to having no inverse (det M = {det}) that (M⁻¹)ᵀ does not fit in "
        "floating-point numbers",
        det=f"{det:.3g}",
    )


def _unit(v: np.ndarray) -> np.ndarray | None:
    """``v`` scaled to length 1, or None for a zero or non-finite vector. Scaled by its largest
    component first, so (1e300, 0, 0) and (1e-300, 0, 0) have the direction they have (the
    normals of S(1e-300, 1, 1)), not an overflow or a "zero"."""
    v = np.asarray(v, dtype=float)
    big = float(np.max(np.abs(v))) if v.size else 0.0
    if not math.isfinite(big) or big == 0.0:
        return None
    v = v / big
    return v / float(np.linalg.norm(v))


def _partial(block: Block, t: float, dim: int) -> np.ndarray:
    if not block.enabled or t <= 0:
        return np.eye(dim + 1)
    if t >= 1:
        return block.matrix
    return block.interpolated(t).matrix


def kind_title(block: Block) -> str:
    """The block's kind in words, in the interface language (undo labels)."""
    from state.notation import kind_title as notation_kind_title

    return notation_kind_title(block)


def replace_param(block: Block, param: int, text: str, angle_unit: str) -> Block:
    """A copy of ``block`` with parameter ``param`` read from ``text``, checked as a whole.

    The block is re-parsed from its own printed form with the new argument, so every
    check of the notation (NaN, zero axis, singular inverse) applies to field edits too.
    """
    from state.notation import evaluate_expression

    text = _field_decimal_comma(text)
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


_DECIMAL_COMMA = re.compile(r"\s*([+\-−]?\d+),(\d+)\s*(deg|rad|°)?\s*")


def _field_decimal_comma(text: str) -> str:
    """A Czech number typed into a field, "0,25" or "-54,7356°", as the notation writes it.
    A field holds one expression, so its comma can only be a decimal comma here; in stack
    text the comma separates arguments and the notation says to write the point. Only in
    Czech: in English "1,000" would more likely be a thousands separator than 1.0."""
    from state import i18n

    match = _DECIMAL_COMMA.fullmatch(text)
    if match is None or i18n.language() != "cs":
        return text
    whole, fraction, unit = match.groups()
    return f"{whole.replace('−', '-')}.{fraction}{unit or ''}"


def _bare_number(text: str) -> bool:
    try:
        float(text.strip())
        return True
    except ValueError:
        return False


def _is_angle_param(block: Block, index: int) -> bool:
    return block.names[index] in block.spec.angle_params
