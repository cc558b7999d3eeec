"""Pure edits of immutable stacks: they return new stacks, and the document's commands wrap
them (so undo keeps the old and the new stack and is exact)."""

from __future__ import annotations

import dataclasses

from state.expansion import (  # noqa: F401 - the workbench's expansions live there
    collapse_blocks,
    collapse_rotate_about_point,
    expand_block,
    expand_rotate_about_point,
)
from state.notation import Block, NotationError, Stack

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
