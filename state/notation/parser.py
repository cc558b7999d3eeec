"""The parser of blocks and stacks (written order in, application order out).

``_Parser`` extends the expression parser with blocks: ``~``, a kind's name, its arguments
(after an axis sequence when the kind takes one), ``^-1``; which signature, and so which
dimension, the count of arguments means; and the dots between blocks. A stack's dimension is
the first block's that has only one, and every later block is held to it.
"""

from __future__ import annotations

import re

from state.notation.blocks import Block, Stack
from state.notation.expressions import _Arg, _ExpressionParser, _too_deep
from state.notation.lexer import _describe, _Tok
from state.notation.messages import (
    NotationError,
    _decimal_hint,
    _suggest,
    _t,
    _Text,
    _tn,
)
from state.notation.registry import KINDS, SEQUENCES, KindSpec, _arity_message


def _suggest_sequence(seq: str) -> str | None:
    if len(seq) != 3:
        return None
    if seq.upper() in SEQUENCES and not (seq.isupper() or seq.islower()):
        return seq.upper()
    same_case = [s for s in SEQUENCES if s.isupper() == (sum(c.isupper() for c in seq) >= 2)]
    best = max(same_case, key=lambda s: sum(a == b for a, b in zip(s.upper(), seq.upper())))
    return best if sum(a == b for a, b in zip(best.upper(), seq.upper())) >= 2 else None


class _Parser(_ExpressionParser):
    def block(self, dim_ref: list) -> tuple[Block, int]:
        """Parse one block; ``dim_ref`` is [dim or None, reason] and is updated in place."""
        enabled = True
        if self.at("op", "~"):
            tilde = self.advance()
            enabled = False
            if self.at("op", "~"):
                raise NotationError(self.tok.col, "a second '~'; one '~' disables a block")
            if self.at("end"):
                raise NotationError.build(
                    self.tok.col, "expected a block after '~' at column {column}", column=tilde.col
                )
        tok = self.tok
        if tok.kind != "name":
            if tok.kind == "num":
                raise NotationError.build(
                    tok.col,
                    "expected a block such as T(1, 2), found the number {number}",
                    number=tok.text,
                )
            raise NotationError.build(
                tok.col, "expected a block such as T(1, 2), found {found}", found=_describe(tok)
            )
        kind = tok.text
        if kind not in KINDS:
            hint = _suggest(kind, KINDS)
            if hint:
                raise NotationError.build(
                    tok.col, "unknown block '{kind}'; did you mean {hint}?", kind=kind, hint=hint
                )
            raise NotationError.build(
                tok.col,
                "unknown block '{kind}'; the blocks are {kinds}",
                kind=kind,
                kinds=", ".join(KINDS),
            )
        spec = KINDS[kind]
        self.advance()
        if not self.at("op", "("):
            raise NotationError.build(
                self.tok.col,
                "expected '(' after {kind}, found {found}",
                kind=kind,
                found=_describe(self.tok),
            )
        self.advance()

        seq = None
        args: list[_Arg] = []
        # An axis sequence is argument 1 of its kind, and the angles must follow it.
        lead = 1 if spec.takes_sequence else 0
        if lead:
            seq = self.sequence(spec)
        if not self.at("op", ")") or lead:
            while True:
                if self.at("op", ",") or self.at("op", ")"):
                    n = len(args) + 1 + lead
                    raise NotationError.build(
                        self.tok.col, "empty argument {n} of {kind}", n=n, kind=kind
                    )
                if self.at("end"):
                    raise NotationError.build(
                        self.tok.col,
                        "expected argument {n} of {kind}, found the end of the text",
                        n=len(args) + 1,
                        kind=kind,
                    )
                args.append(self.argument())
                if self.at("op", ","):
                    self.advance()
                    continue
                if self.at("op", ")"):
                    break
                n_args = len(args) + lead
                if self.at("end"):
                    template = (
                        "expected ')' after {n} argument of {kind}"
                        if n_args == 1
                        else "expected ')' after {n} arguments of {kind}"
                    )
                    raise NotationError.build(self.tok.col, template, n=n_args, kind=kind)
                if self.at("op", "^"):
                    raise NotationError(
                        self.tok.col, "use ** for powers ('^' is only for ^-1 after a block)"
                    )
                raise NotationError.build(
                    self.tok.col,
                    "expected ',' or ')' after argument {n} of {kind}, found {found}",
                    n=n_args,
                    kind=kind,
                    found=_describe(self.tok),
                )
        self.advance()  # the ')'
        inverted = self.inversion(kind)

        count = len(args)
        dims = spec.dims_for_count(count)
        if not dims:
            message = _arity_message(spec, count)
            if any(count - 1 in spec.counts(d) for d in spec.dims):
                message = self.decimal_comma_hint(message, args)
            raise NotationError(tok.col, message)
        block_dim = dims[0] if len(dims) == 1 else None
        if block_dim is not None:
            if dim_ref[0] is None:
                dim_ref[0] = block_dim
                dim_ref[1] = (
                    _t(
                        "{kind} at column {column} is a {dim}D block",
                        kind=kind,
                        column=tok.col,
                        dim=block_dim,
                    )
                    if len(spec.dims) == 1
                    else _tn(
                        "{kind} at column {column} has {count} number",
                        "{kind} at column {column} has {count} numbers",
                        count,
                        kind=kind,
                        column=tok.col,
                        count=count,
                    )
                )
            elif dim_ref[0] != block_dim:
                what = (
                    kind
                    if len(spec.dims) == 1
                    else _tn(
                        "{kind} with {count} number",
                        "{kind} with {count} numbers",
                        count,
                        kind=kind,
                        count=count,
                    )
                )
                message = _t(
                    "{what} is a {dim}D block but the stack is {stack_dim}D ({reason})",
                    what=what,
                    dim=block_dim,
                    stack_dim=dim_ref[0],
                    reason=dim_ref[1],
                )
                if count - 1 in spec.counts(dim_ref[0]):
                    message = self.decimal_comma_hint(message, args)
                raise NotationError(tok.col, message)
        dim = block_dim if block_dim is not None else (dim_ref[0] or 2)
        sig = spec.signature(dim, count)

        params = []
        for name, arg in zip(sig, args):
            if name in spec.angle_params:
                params.append(self.angle_value(arg))
            else:
                if arg.value.unit:
                    raise NotationError.build(
                        arg.value.unit_col,
                        "a unit on {name} of {kind}, which is not an angle",
                        name=name,
                        kind=kind,
                    )
                params.append(arg.value.v)
        try:
            block = Block(
                kind=kind,
                params=tuple(params),
                dim=dim,
                inverted=inverted,
                enabled=enabled,
                exprs=tuple(a.text for a in args),
                seq=seq,
            )
        except NotationError as e:
            col = tok.col if e.param_index is None else args[e.param_index].col
            raise NotationError(col, e.message, text=e.text) from None
        return block, tok.col

    def decimal_comma_hint(self, message: _Text, args: list[_Arg]) -> _Text:
        """``message`` with a hint when two arguments read like a Czech decimal, "1,5".

        Only a hint: the parser still reads "1,5" as two arguments. Called when the block has
        exactly one argument too many, which is what one decimal comma does.
        """
        fixes = []
        for a, b in zip(args, args[1:]):
            comma = a.col - 1 + len(a.text)  # 0-based index just after a's text
            if (
                re.fullmatch(r"[+-]?\d+", a.text)
                and re.fullmatch(r"\d+", b.text)
                and self.text[comma : b.col - 1] == ","
            ):
                fixes.append(f"{a.text}.{b.text}")
        if not fixes:
            return message
        return _decimal_hint(message, fixes)

    def sequence(self, spec: KindSpec) -> str:
        """The Euler axis sequence a kind takes first, and the ',' after it."""
        tok = self.tok
        if tok.kind != "name":
            raise NotationError.build(
                tok.col,
                "{kind} needs an axis sequence such as ZYX first, for example {example}",
                kind=spec.kind,
                example=spec.examples[spec.dims[0]],
            )
        seq = tok.text
        if seq not in SEQUENCES:
            hint = _suggest_sequence(seq)
            if hint:
                raise NotationError.build(
                    tok.col,
                    "unknown Euler sequence '{seq}'; did you mean {hint}? (three axes from X, "
                    "Y, Z, no axis twice in a row: upper case intrinsic, lower case extrinsic)",
                    seq=seq,
                    hint=hint,
                )
            raise NotationError.build(
                tok.col,
                "unknown Euler sequence '{seq}' (three axes from X, Y, Z, no axis twice in a "
                "row: upper case intrinsic, lower case extrinsic)",
                seq=seq,
            )
        self.advance()
        if self.at("op", ")"):
            raise NotationError(self.tok.col, _arity_message(spec, 0))
        if not self.at("op", ","):
            raise NotationError.build(
                self.tok.col,
                "expected ',' after the sequence {seq}, found {found}",
                seq=seq,
                found=_describe(self.tok),
            )
        self.advance()
        return seq

    def inversion(self, kind: str) -> bool:
        inverted = False
        while self.at("op", "^") or self.at("op", "⁻¹"):
            tok = self.advance()
            if inverted:
                raise NotationError.build(
                    tok.col, "{kind} is already inverted; invert once", kind=kind
                )
            inverted = True
            if tok.text == "⁻¹":
                continue
            close = None
            if self.at("op", "(") or self.at("op", "{"):
                close = ")" if self.advance().text == "(" else "}"
            ok = self.at("op", "-")
            if ok:
                self.advance()
                ok = self.at("num") and float(self.tok.text) == 1
            if ok:
                self.advance()
                if close is not None:
                    ok = self.at("op", close)
                    if ok:
                        self.advance()
            if not ok:
                raise NotationError(self.tok.col, "only ^-1 (the inverse) may follow a block")
        return inverted


def _declared(dim: int | None) -> _Text | str:
    return _t("the stack was declared {dim}D", dim=dim) if dim else ""


def _parse_stack(text: str, dim: int | None, angle_unit: str) -> Stack:
    if dim not in (None, 2, 3):
        raise ValueError(f"dim must be 2, 3 or None, not {dim!r}")
    p = _Parser(text, angle_unit)
    dim_ref: list = [dim, _declared(dim)]
    written: list[Block] = []
    sep: _Tok | None = None
    while not p.at("end"):
        if p.at("op", "·") or p.at("op", "*"):
            tok = p.advance()
            if not written:
                raise NotationError.build(tok.col, "expected a block before '{op}'", op=tok.text)
            if sep is not None:
                raise NotationError.build(
                    tok.col,
                    "expected a block after '{op}' at column {column}",
                    op=sep.text,
                    column=sep.col,
                )
            sep = tok
            continue
        block, _ = p.block(dim_ref)
        written.append(block)
        sep = None
    if sep is not None:
        raise NotationError.build(
            p.tok.col,
            "expected a block after '{op}' at column {column}",
            op=sep.text,
            column=sep.col,
        )
    return Stack(tuple(reversed(written)), dim_ref[0] or 2)


def _parse_block(text: str, dim: int | None, angle_unit: str) -> Block:
    if dim not in (None, 2, 3):
        raise ValueError(f"dim must be 2, 3 or None, not {dim!r}")
    p = _Parser(text, angle_unit)
    if p.at("end"):
        raise NotationError(p.tok.col, "expected a block such as T(1, 2), found nothing")
    dim_ref: list = [dim, _declared(dim)]
    block, _ = p.block(dim_ref)
    if not p.at("end"):
        raise NotationError.build(
            p.tok.col, "expected one block, found more: {found}", found=_describe(p.tok)
        )
    return block


def parse_stack(text: str, dim: int | None = None, angle_unit: str = "deg") -> Stack:
    """Parse the notation into a Stack (README.md, "The stack notation")."""
    try:
        return _parse_stack(text, dim, angle_unit)
    except RecursionError:
        # Thousands of nested brackets or signs exhaust Python's stack in the recursive
        # descent; that is bad input like any other, not a crash.
        raise _too_deep(text) from None


def parse_block(text: str, dim: int | None = None, angle_unit: str = "deg") -> Block:
    """Parse exactly one block (``~`` and ``^-1`` allowed)."""
    try:
        return _parse_block(text, dim, angle_unit)
    except RecursionError:
        raise _too_deep(text) from None
