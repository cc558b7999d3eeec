"""The shorthand blocks written as the lecture's factors, and the factors read back.

A shorthand block is one block that the lecture builds from several::

    2D  R(a, px, py)          T(p)·R(a)·T(−p)
    3D  R(ω, vx, vy, vz, px, py, pz)
                              T⁻¹·Rx(α)⁻¹·Rz(β)⁻¹·Rx(ω)·Rz(β)·Rx(α)·T,   T = T(−p)
    3D  R(ω, vx, vy, vz)      the same without T (the axis passes through the origin)
    3D  E(seq, a, b, c)       its three rotations about coordinate axes
    3D  Q(w, x, y, z)         R(angle, axis) of the quaternion, then as above

``expand_block`` writes one block as its factors (one level: Q becomes one R block, which
expands again), ``expanded_stack`` expands until nothing is shorthand (``compose --expand``),
``collapse_blocks`` reads a run of factors back into the one block (the rotations about a
point or an axis; three Euler rotations could be anything, so they stay), and ``axis_runs``
finds the seven (five) factors of a rotation about an axis in a stack, with the axis and what
each factor does, for the views that draw the axis and say what a step does.

The lecture calls α and β "direction cosines". They are angles: α turns the axis about x into
the XY plane and β turns it about z onto +x, with cos α = v_y/√(v_y² + v_z²) and
cos β = v_x/|v| (``transforms.matrices3d.rotate_axis_factors`` computes them).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from state import i18n
from state.i18n import tr
from state.notation import Block, Stack, parse_block
from state.notation.numbers import _degrees_text, _float_text, _short
from transforms import matrices3d, quaternion

__all__ = [
    "AXIS_ROLES",
    "AxisRun",
    "axis_runs",
    "collapse_blocks",
    "collapse_rotate_about_axis",
    "collapse_rotate_about_point",
    "expand_block",
    "expand_rotate_about_axis",
    "expand_rotate_about_point",
    "expanded_stack",
    "nice_axis",
]

# What each of the seven factors does, in application order (the rightmost T first).
AXIS_ROLES = ("to_origin", "into_plane", "onto_x", "rotate", "off_x", "out_of_plane", "back")
_ROLES_5 = AXIS_ROLES[1:-1]


def _note_text(role: str, f: dict) -> str:
    """What the factor of ``role`` does, in one translated line (``f``: the run's numbers)."""
    if role == "to_origin":
        return tr("T: move the axis' point P = {p} to the origin; the object moves with it", **f)
    if role == "into_plane":
        return tr(
            "Rx(α), α = {alpha}: turn about x until the axis lies in the XY plane "
            "(cos α = v_y/√(v_y² + v_z²))",
            **f,
        )
    if role == "onto_x":
        return tr(
            "Rz(β), β = {beta}: turn about z until the axis lies along +x (cos β = v_x/|v|)",
            **f,
        )
    if role == "rotate":
        return tr("Rx(ω), ω = {omega}: the rotation itself, about x, where the axis now lies", **f)
    if role == "off_x":
        return tr("Rz(β)⁻¹: turn back about z; the axis leaves +x and returns to the XY plane", **f)
    if role == "out_of_plane":
        return tr("Rx(α)⁻¹: turn back about x; the axis points along v = {v} again", **f)
    return tr("T⁻¹: move P back to {p}; the axis is where it was, the object turned about it", **f)


# Two matrices this close are the same factor (the angles are printed to 12 digits).
_MATCH_TOL = 1e-9


# ---- the 2D rotation about a point --------------------------------------------------------


def expand_rotate_about_point(block: Block) -> list[Block] | None:
    """R(a, px, py) as its three blocks in application order: T(-p), R(a), T(p)."""
    if block.kind != "R" or block.dim != 2 or len(block.params) != 3:
        return None
    angle, px, py = block.params
    exprs = block.exprs or (None, None, None)
    a_expr = exprs[0]
    t_back = _make_block(f"T({_neg(exprs[1], px, repr)}, {_neg(exprs[2], py, repr)})")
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


# ---- the 3D rotation about an axis --------------------------------------------------------


def expand_rotate_about_axis(block: Block) -> list[Block] | None:
    """R(ω, v[, p]) as the lecture's factors in application order:

    T(−p), Rx(α), Rz(β), Rx(ω), Rz(β)⁻¹, Rx(α)⁻¹, T(−p)⁻¹   (written: T⁻¹·Rx(α)⁻¹·…·T)

    and without the two T when the block has no point. The inverse of the block is the same
    run with Rx(ω)⁻¹ in the middle (the other factors undo each other either way).
    """
    if block.kind != "R" or block.dim != 3:
        return None
    params = block.params
    exprs = block.exprs or (None,) * len(params)
    omega, axis = params[0], params[1:4]
    point = params[4:7] if len(params) == 7 else (0.0, 0.0, 0.0)
    factors = matrices3d.rotate_axis_factors(omega, axis, point)
    alpha, beta = factors[5].angle, factors[4].angle
    w_text = exprs[0] or _degrees_text(omega)
    rx_a = _make_block(f"Rx({_degrees_text(alpha)})", 3, alpha)
    rz_b = _make_block(f"Rz({_degrees_text(beta)})", 3, beta)
    rx_w = _make_block(f"Rx({w_text})", 3, omega)
    middle = [
        rx_a,
        rz_b,
        dataclasses.replace(rx_w, inverted=block.inverted),
        dataclasses.replace(rz_b, inverted=True),
        dataclasses.replace(rx_a, inverted=True),
    ]
    if len(params) == 7:
        coords = ", ".join(_neg(exprs[4 + i], params[4 + i]) for i in range(3))
        t = _make_block(f"T({coords})", 3)
        blocks = [t, *middle, dataclasses.replace(t, inverted=True)]
    else:
        blocks = middle
    if not block.enabled:
        blocks = [dataclasses.replace(b, enabled=False) for b in blocks]
    return blocks


def _axis_parts(blocks: list[Block]) -> tuple[Block, Block, Block] | None:
    """(Rx(α), Rz(β), Rx(ω)) when ``blocks`` are Rx(α), Rz(β), Rx(ω), Rz(β)⁻¹, Rx(α)⁻¹."""
    if len(blocks) != 5 or any(b.dim != 3 for b in blocks):
        return None
    rx_a, rz_b, rx_w, rz_back, rx_back = blocks
    if [b.kind for b in blocks] != ["Rx", "Rz", "Rx", "Rz", "Rx"]:
        return None
    if rx_a.inverted or rz_b.inverted:
        return None
    if not (_same(rz_back.matrix, rz_b.matrix.T) and _same(rx_back.matrix, rx_a.matrix.T)):
        return None
    return rx_a, rz_b, rx_w


def _run_geometry(blocks: list[Block]):
    """(ω, inverted, unit axis, point, α, β) of a 5- or 7-run, or None."""
    if len(blocks) == 7:
        t, t_back = blocks[0], blocks[6]
        if t.kind != "T" or t_back.kind != "T" or t.dim != 3 or t.inverted:
            return None
        if not _same(t_back.matrix @ t.matrix, np.eye(4)):
            return None
        point = -t.matrix[:3, 3]
        inner = blocks[1:6]
    elif len(blocks) == 5:
        point = np.zeros(3)
        inner = blocks
    else:
        return None
    parts = _axis_parts(inner)
    if parts is None:
        return None
    rx_a, rz_b, rx_w = parts
    alpha, beta, omega = rx_a.params[0], rz_b.params[0], rx_w.params[0]
    # The axis is where Rx(α)⁻¹·Rz(β)⁻¹ takes +x: the set-up turned it onto +x.
    axis = (rx_a.matrix.T @ rz_b.matrix.T)[:3, 0]
    return omega, rx_w.inverted, axis, point, alpha, beta


def collapse_rotate_about_axis(blocks: list[Block]) -> Block | None:
    """The one R block of a run ``expand_rotate_about_axis`` made (or any run of that form:
    every α and β give some axis); None if ``blocks`` is no such run."""
    geometry = _run_geometry(list(blocks))
    if geometry is None:
        return None
    omega, inverted, axis, point, _alpha, _beta = geometry
    rx_w = blocks[3] if len(blocks) == 7 else blocks[2]
    w_text = (rx_w.exprs or (None,))[0] or _degrees_text(omega)
    args = [w_text, *nice_axis(axis)]
    if len(blocks) == 7:
        t = blocks[0]
        exprs = t.exprs or (None, None, None)
        args += [_neg(exprs[i], t.params[i]) for i in range(3)]
    block = _make_block(f"R({', '.join(args)})", 3, omega)
    enabled = all(b.enabled for b in blocks)
    return dataclasses.replace(block, inverted=inverted, enabled=enabled)


def nice_axis(axis) -> list[str]:
    """A direction as the shortest text that means it: (1, 1, 1), not (0.577, 0.577, 0.577).

    Components below 1e-12 of the largest are rounding noise and become 0; the direction is
    scaled to small whole numbers when some multiple up to 12 of it has them, otherwise so
    that its largest component is ±1 (the notation normalises the axis anyway).
    """
    v = np.asarray(axis, dtype=float)
    v = v / np.max(np.abs(v))
    v[np.abs(v) < 1e-12] = 0.0
    smallest = float(np.min(np.abs(v[v != 0])))
    base = v / smallest
    for k in range(1, 13):
        scaled = base * k
        if np.all(np.abs(scaled - np.round(scaled)) <= 1e-9 * np.maximum(1.0, np.abs(scaled))):
            if np.max(np.abs(scaled)) <= 100:
                return [_float_text(float(c) + 0.0) for c in np.round(scaled)]
    return [_float_text(float(c) + 0.0) for c in v]


# ---- Euler angles and quaternions ---------------------------------------------------------


def expand_euler(block: Block) -> list[Block] | None:
    """E(seq, a, b, c) as its three rotations about coordinate axes, in application order.

    Intrinsic "ZYX" (a, b, c) is Rz(a)·Ry(b)·Rx(c) as written (Rx(c) applied first);
    extrinsic "zyx" (a, b, c) turns by a about z first, then b about y, then c about x.
    """
    if block.kind != "E" or block.dim != 3:
        return None
    exprs = block.exprs or (None,) * 3
    parts = [
        _make_block(f"R{axis.lower()}({expr or _degrees_text(a)})", 3, a)
        for axis, a, expr in zip(block.seq, block.params, exprs)
    ]
    blocks = list(reversed(parts)) if block.seq.isupper() else parts
    if block.inverted:
        blocks = [dataclasses.replace(b, inverted=True) for b in reversed(blocks)]
    if not block.enabled:
        blocks = [dataclasses.replace(b, enabled=False) for b in blocks]
    return blocks


def expand_quaternion(block: Block) -> list[Block] | None:
    """Q(w, x, y, z) as the one rotation R(angle, axis) it is (q = cos(α/2) + a·sin(α/2))."""
    if block.kind != "Q" or block.dim != 3:
        return None
    axis, angle = quaternion.to_axis_angle(np.array(block.params))
    r = _make_block(f"R({_degrees_text(angle)}, {', '.join(nice_axis(axis))})", 3, angle)
    return [dataclasses.replace(r, inverted=block.inverted, enabled=block.enabled)]


# ---- any block ----------------------------------------------------------------------------


def expand_block(block: Block) -> list[Block] | None:
    """One level of factors of a shorthand block (application order), or None."""
    for expand in (
        expand_rotate_about_point,
        expand_rotate_about_axis,
        expand_euler,
        expand_quaternion,
    ):
        parts = expand(block)
        if parts is not None:
            return parts
    return None


def expanded_stack(stack: Stack) -> Stack:
    """Every shorthand block of ``stack`` written as the lecture's factors, recursively (a
    quaternion becomes its rotation about an axis, and that its five factors)."""
    out: list[Block] = []
    todo = list(stack.blocks)
    while todo:
        block = todo.pop(0)
        parts = expand_block(block)
        if parts is None:
            out.append(block)
        else:
            todo[:0] = parts
    return Stack(tuple(out), stack.dim)


COLLAPSE_SIZES = (7, 5, 3)


def collapse_blocks(blocks) -> Block | None:
    """The one block a run of factors stands for (sizes 3 in 2D, 5 or 7 in 3D), or None."""
    blocks = list(blocks)
    if len(blocks) == 3:
        return collapse_rotate_about_point(blocks)
    if len(blocks) in (5, 7):
        return collapse_rotate_about_axis(blocks)
    return None


# ---- the seven factors in a stack ---------------------------------------------------------


@dataclass(frozen=True, eq=False)
class AxisRun:
    """Five or seven blocks of a stack that rotate about one axis, as the lecture writes it.

    ``start`` is the index (application order) of the first block; ``axis`` is the unit
    direction and ``point`` the point P of the axis, in the coordinates the run acts on.
    """

    start: int
    size: int
    angle: float
    inverted: bool
    axis: np.ndarray
    point: np.ndarray
    alpha: float
    beta: float

    @property
    def indices(self) -> range:
        return range(self.start, self.start + self.size)

    def role(self, index: int) -> str | None:
        """What block ``index`` of the stack does in this run (see AXIS_ROLES), or None."""
        if index not in self.indices:
            return None
        roles = AXIS_ROLES if self.size == 7 else _ROLES_5
        return roles[index - self.start]

    def note_fields(self, lang: str | None = None) -> dict[str, str]:
        """The run's numbers as text: p, v, alpha, beta, omega (ω with the inverse's sign),
        written as the interface language writes numbers: Czech (1; 0; 1) and −35,264°."""
        lang = lang or i18n.language()
        omega = -self.angle if self.inverted else self.angle
        return {
            "p": _tuple((_short(c) for c in self.point), lang),
            "v": _tuple(nice_axis(self.axis), lang),
            "alpha": _deg(self.alpha, lang),
            "beta": _deg(self.beta, lang),
            "omega": _deg(omega, lang),
        }

    def note(self, index: int) -> str:
        """One line saying what block ``index`` does (translated), "" outside the run."""
        role = self.role(index)
        if role is None:
            return ""
        text = _note_text(role, self.note_fields())
        if self.size == 5 and role == "into_plane":
            text += " " + tr("(the axis passes through the origin, so no T is needed)")
        return text


def axis_runs(stack: Stack) -> list[AxisRun]:
    """The rotations about an axis written as factors in ``stack``, first come first."""
    if stack.dim != 3 or sum(b.kind == "Rx" for b in stack.blocks) < 2:
        return []
    blocks = stack.blocks
    runs: list[AxisRun] = []
    i = 0
    while i < len(blocks):
        for size in (7, 5):
            geometry = (
                _run_geometry(list(blocks[i : i + size])) if i + size <= len(blocks) else None
            )
            if geometry is not None:
                omega, inverted, axis, point, alpha, beta = geometry
                runs.append(AxisRun(i, size, omega, inverted, axis, point, alpha, beta))
                i += size
                break
        else:
            i += 1
    return runs


# ---- helpers --------------------------------------------------------------------------------


def _deg(angle: float, lang: str = "en") -> str:
    return _local(_minus(_short(math.degrees(angle))), lang) + "°"


def _local(text: str, lang: str) -> str:
    """A number as the language writes it: the decimal comma in Czech."""
    return text.replace(".", ",") if lang == "cs" else text


def _tuple(numbers, lang: str) -> str:
    # A decimal comma would make "(1,5, 2)" ambiguous, so Czech separates with a semicolon.
    sep = "; " if lang == "cs" else ", "
    return "(" + sep.join(_local(_minus(c), lang) for c in numbers) + ")"


def _minus(text: str) -> str:
    return text.replace("-", "−")


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    return bool(np.max(np.abs(np.asarray(a) - np.asarray(b))) <= _MATCH_TOL)


def _neg(expr: str | None, value: float, number=None) -> str:
    if expr is None:
        return number(-value) if number is not None else _float_text(-value + 0.0)
    expr = expr.strip()
    if value == 0 and expr.lstrip("-") in ("0", "0.0"):
        return "0"
    if expr.startswith("-") and _is_atom(expr[1:]):
        return expr[1:]
    return f"-{expr}" if _is_atom(expr) else f"-({expr})"


def _is_atom(expr: str) -> bool:
    return all(ch.isalnum() or ch in "._°π" for ch in expr) and expr != ""


def _make_block(text: str, dim: int = 2, angle_param: float | None = None) -> Block:
    # Expressions are carried over verbatim and angles carry their unit, so the angle unit
    # setting does not matter here; the exact angle (not its 12-digit text) is kept.
    block = parse_block(text, dim=dim, angle_unit="deg")
    if angle_param is None or block.params[0] == angle_param:
        return block
    if dim == 3 or not math.isclose(block.params[0], angle_param, abs_tol=1e-12):
        block = dataclasses.replace(block, params=(angle_param, *block.params[1:]))
    return block
