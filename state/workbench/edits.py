"""Pure edits of immutable stacks: they return new stacks, and the document's commands wrap
them (so undo keeps the old and the new stack and is exact)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from state.notation import Block, NotationError, Stack, parse_block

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
        raise NotationError.build(
            1,
            "{block} is a {dim}D block but the stack is {stack_dim}D",
            block=block.kind,
            dim=block.dim,
            stack_dim=stack.dim,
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
