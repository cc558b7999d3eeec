"""The stack notation: one text form for a stack of transformations.

Written as the lecture writes the matrix product: the rightmost block is applied first::

    T(3, 2) R(90deg) T(-3, -2)        rotate 90° about (3, 2)
    ~S(2, 1) · Sh(1.5, 0)^-1           a disabled scale, an inverted shear

Parameters are arithmetic expressions read by a small recursive-descent parser (never
``eval``). Angles are stored in radians. A bare-number angle follows ``angle_unit``; an angle
expression that mentions pi is in radians; an explicit ``deg``/``°``/``rad`` suffix always
wins. Every error is a :class:`NotationError` naming the 1-based column. The notation itself
is described in README.md ("The stack notation").

``Stack.blocks`` is in APPLICATION order: ``blocks[0]`` is the rightmost block of the text.

The modules, by concept: ``lexer`` (tokens), ``expressions`` (the arithmetic, units, pi),
``parser`` (blocks and stacks), ``registry`` (``KindSpec`` and the functions over the kinds),
``kinds`` (one entry per built-in kind), ``blocks`` (``Block``, ``Stack``), ``messages``
(``NotationError`` and its templates; their Czech is in the translation catalogue),
``numbers`` (numbers as text). A new kind is one ``KindSpec`` given to ``register_kind``
(docs/architecture.md, "The stack notation").
"""

from __future__ import annotations

from state.notation import kinds  # noqa: F401  (registers the built-in kinds)
from state.notation.blocks import Block, Stack
from state.notation.expressions import ANGLE_UNITS, evaluate_expression
from state.notation.lexer import FUNCTIONS as EXPRESSION_FUNCTIONS
from state.notation.messages import (
    NotationError,
    _Text,  # noqa: F401  (tests/state/test_notation_cs.py walks messages' templates)
)
from state.notation.parser import parse_block, parse_stack
from state.notation.registry import (
    KINDS,
    SEQUENCES,
    KindSpec,
    Variant,
    goal_kinds,
    kind_noun,
    kind_title,
    register_kind,
    unregister_kind,
)

__all__ = [
    "ANGLE_UNITS",
    "EXPRESSION_FUNCTIONS",
    "KINDS",
    "SEQUENCES",
    "Block",
    "KindSpec",
    "NotationError",
    "Stack",
    "Variant",
    "evaluate_expression",
    "goal_kinds",
    "kind_noun",
    "kind_title",
    "parse_block",
    "parse_stack",
    "register_kind",
    "unregister_kind",
]
