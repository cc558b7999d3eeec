"""``Block`` (one transformation) and ``Stack`` (blocks in application order).

A block asks its kind's spec (``registry.KindSpec``) for its matrix, inverse, value checks and
interpolation; what is the same for every kind (the signature, finite numbers, printing,
labels) is here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from state.formatting import exact_text
from state.notation.expressions import _analyze_expr
from state.notation.messages import NotationError, _Choices, _suggest, _t, _Text
from state.notation.numbers import _close, _degrees_text, _float_text, _short, _with_unit
from state.notation.registry import (
    KINDS,
    SEQUENCES,
    KindSpec,
    _arity_message,
    _sequence_kinds,
)
from transforms import analysis
from transforms.errors import SingularMatrixError, TransformError


@dataclass(frozen=True)
class Block:
    """One transformation of a stack. Angles in ``params`` are radians.

    Construction checks the values (finite, the right count, a nonzero axis, an inverse
    that exists) and raises NotationError (column 1; the parser re-points it).
    """

    kind: str
    params: tuple[float, ...]
    dim: int
    inverted: bool = False
    enabled: bool = True
    exprs: tuple[str | None, ...] | None = None
    seq: str | None = None

    def __post_init__(self):
        object.__setattr__(self, "params", tuple(float(p) for p in self.params))
        if self.exprs is not None:
            object.__setattr__(self, "exprs", tuple(self.exprs))
        problem = self._problem()
        if problem is not None:
            index, message = problem
            raise NotationError(1, message, index)
        try:
            object.__setattr__(self, "_fwd", self.spec.forward(self))
            object.__setattr__(self, "_mat", self._inverse() if self.inverted else self._fwd)
        except SingularMatrixError as e:
            # e.reason is a transforms.errors.Reason: the message words it in either language.
            raise NotationError.build(
                1, "{block} has no inverse: {reason}", block=self.plain, reason=e.reason
            ) from None
        except TransformError as e:
            raise NotationError.build(
                1, "{block}: {error}", block=self.plain, error=e.reason
            ) from None

    # -- checks --

    @property
    def spec(self) -> KindSpec:
        return KINDS[self.kind]

    @property
    def names(self) -> tuple[str, ...]:
        """The parameter names of this block's signature."""
        return self.spec.signature(self.dim, len(self.params)) or ()

    def _problem(self) -> tuple[int | None, _Text] | None:
        if self.kind not in KINDS:
            hint = _suggest(self.kind, KINDS)
            if hint:
                return None, _t(
                    "unknown block '{kind}'; did you mean {hint}?", kind=self.kind, hint=hint
                )
            return None, _t("unknown block '{kind}'", kind=self.kind)
        spec = self.spec
        if self.dim not in spec.dims:
            return None, _t(
                "{kind} is a {dim}D block, not {block_dim}D",
                kind=self.kind,
                dim=spec.dims[0],
                block_dim=self.dim,
            )
        if spec.signature(self.dim, len(self.params)) is None:
            msg = _arity_message(spec, len(self.params))
            if len(spec.dims) > 1:
                msg = _t("{message} (for a {dim}D block)", message=msg, dim=self.dim)
            return None, msg
        if spec.takes_sequence:
            if self.seq not in SEQUENCES:
                return None, _t("unknown Euler sequence {seq}", seq=repr(self.seq))
        elif self.seq is not None:
            return None, _t(
                "only {kinds} takes a sequence, not {kind}",
                kinds=_Choices(_sequence_kinds()),
                kind=self.kind,
            )
        if self.exprs is not None and len(self.exprs) != len(self.params):
            return None, _t(
                "{n} expressions for {m} parameters", n=len(self.exprs), m=len(self.params)
            )
        for i, (name, x) in enumerate(zip(self.names, self.params)):
            if not math.isfinite(x):
                return i, _t(
                    "{name} of {kind} is not a number (NaN); give a finite number"
                    if math.isnan(x)
                    else "{name} of {kind} is infinite; give a finite number",
                    name=name,
                    kind=self.kind,
                )
        return spec.check(self) if spec.check is not None else None

    @property
    def plain(self) -> str:
        """The block as written, without ~ and ^-1, for messages: "S(0, 1)"."""
        if self.exprs is not None and all(e is not None for e in self.exprs):
            args = list(self.exprs)
        else:
            args = [_short(x) for x in self.params]
        if self.seq is not None:
            args.insert(0, self.seq)
        return f"{self.kind}({', '.join(args)})"

    # -- matrices --

    def _inverse(self) -> np.ndarray:
        # Closed forms where they exist: exact, and they never go through a numeric inverse.
        spec = self.spec
        if spec.inverse_values is not None:
            return Block(self.kind, spec.inverse_values(self), self.dim, seq=self.seq)._fwd
        if spec.inverse is not None:
            return spec.inverse(self)
        return analysis.inverse(self._fwd)

    @property
    def forward_matrix(self) -> np.ndarray:
        return self._fwd.copy()

    @property
    def inverse_matrix(self) -> np.ndarray:
        """The inverse of the forward matrix; SingularMatrixError when there is none."""
        if self.inverted:
            return self._mat.copy()
        return self._inverse()

    @property
    def matrix(self) -> np.ndarray:
        """The block's matrix, inversion included (a disabled block still has one)."""
        return self._mat.copy()

    # -- text --

    def _angle_flags(self) -> list[bool]:
        angles = self.spec.angle_params
        return [name in angles for name in self.names]

    def _label_args(self, degree: str, latex: bool = False) -> list[str]:
        # Lengths and factors in their exact forms where they have one (√2, ⅓, as the matrix
        # panel shows them), angles in degrees.
        args = [
            _short(math.degrees(x)) + degree if is_angle else exact_text(x, latex) or _short(x)
            for x, is_angle in zip(self.params, self._angle_flags())
        ]
        if self.seq is not None:
            args.insert(0, self.seq)
        return args

    @property
    def label(self) -> str:
        """Short unicode label: "R(90°)", "T(3, 2)⁻¹"."""
        text = f"{self.kind}({', '.join(self._label_args('°'))})"
        return text + "⁻¹" if self.inverted else text

    @property
    def latex(self) -> str:
        name = self.spec.latex
        if self.seq is not None:
            name = f"{name}_{{{self.seq}}}"
        args = self._label_args(r"^\circ", latex=True)
        if self.seq is not None:
            args = args[1:]
        text = f"{name}({', '.join(args)})"
        return text + "^{-1}" if self.inverted else text

    def _param_text(self, i: int, is_angle: bool) -> str:
        x = self.params[i]
        expr = self.exprs[i] if self.exprs is not None else None
        info = _analyze_expr(expr) if expr else None
        if info is not None:
            raw, unit = info.value.v, info.value.unit
            if is_angle:
                if unit or info.mentions_pi:
                    if _close(raw, x):
                        return info.text
                elif _close(math.radians(raw), x):
                    return _with_unit(info.text, "deg")
                elif _close(raw, x):
                    return _with_unit(info.text, "rad")
            elif not unit and _close(raw, x):
                return info.text
        return _degrees_text(x) if is_angle else _float_text(x)

    def to_text(self) -> str:
        """Canonical text; parses back to an equivalent block whatever the angle unit."""
        args = [self._param_text(i, a) for i, a in enumerate(self._angle_flags())]
        if self.seq is not None:
            args.insert(0, self.seq)
        text = f"{self.kind}({', '.join(args)})"
        if self.inverted:
            text += "^-1"
        return text if self.enabled else "~" + text

    def __str__(self) -> str:
        return self.to_text()

    # -- edits --

    def with_params(self, *params: float, **named: float) -> Block:
        """A copy with new values (radians for angles): all positionally, or some by name.

        Expressions of the untouched parameters are kept; the new ones have none.
        """
        values = list(self.params)
        exprs = list(self.exprs) if self.exprs is not None else [None] * len(values)
        if params:
            if named:
                raise TypeError("give the parameters positionally or by name, not both")
            values = [float(x) for x in params]
            exprs = [None] * len(values)
            if len(values) != len(self.params):
                # A different signature (R(a) -> R(a, px, py)); nothing to keep.
                return Block(
                    self.kind, tuple(values), self.dim, self.inverted, self.enabled, None, self.seq
                )
        names = self.names
        for name, x in named.items():
            if name not in names:
                raise TypeError(f"{self.kind} has no parameter {name!r}; it has {names}")
            i = names.index(name)
            values[i] = float(x)
            exprs[i] = None
        kept = None if all(e is None for e in exprs) else tuple(exprs)
        return Block(
            self.kind, tuple(values), self.dim, self.inverted, self.enabled, kept, self.seq
        )

    @property
    def is_identity_at_zero(self) -> bool:
        """True when zero values of the parameters give the identity (T, R, Sh, ...).

        False for S (identity at 1), Q (at 1, 0, 0, 0), M and Ref; their animation starts
        from the identity by interpolating, not by scaling the parameters.
        """
        return self.spec.identity_at_zero

    @property
    def goal_kind(self) -> str:
        """The kind an exercise sees: "Rp" for R about a point (R(a, px, py) in 2D, an axis
        through a point in 3D), otherwise the kind itself."""
        return self.spec.goal_kind(self.dim, len(self.params))

    def interpolated(self, t: float) -> Block:
        """The block a fraction ``t`` of the way from the identity (t=0) to itself (t=1).

        Angles turn and translations slide (values times t), scale factors grow from 1,
        shear factors from 0, a quaternion slerps from the identity; M and Ref lerp the
        matrix from the identity. Inverted blocks whose path would pass through a singular
        matrix (a negative scale, a shear with shx·shy > 1) interpolate their inverse instead,
        so every intermediate block is valid. Each kind says how (``KindSpec.interpolate``).
        """
        t = float(t)
        if t == 1:
            return self
        interpolate = self.spec.interpolate
        block = interpolate(self, t) if interpolate is not None else None
        if block is not None:
            return block
        # Any matrix: the straight line from the identity, as a general matrix M.
        eye = np.eye(self.dim + 1)
        values = (eye + t * (self._mat - eye))[: self.dim].ravel()
        return Block("M", tuple(float(x) for x in values), self.dim, enabled=self.enabled)

    def equivalent(self, other: Block, tol: float = 1e-12) -> bool:
        return (
            self.kind == other.kind
            and self.dim == other.dim
            and self.inverted == other.inverted
            and self.enabled == other.enabled
            and self.seq == other.seq
            and len(self.params) == len(other.params)
            and all(_close(a, b, tol) for a, b in zip(self.params, other.params))
        )


@dataclass(frozen=True)
class Stack:
    """Blocks in APPLICATION order (blocks[0] is applied first, the rightmost in text)."""

    blocks: tuple[Block, ...]
    dim: int = 2

    def __post_init__(self):
        object.__setattr__(self, "blocks", tuple(self.blocks))
        if self.dim not in (2, 3):
            raise NotationError.build(1, "a stack is 2D or 3D, not {dim}", dim=repr(self.dim))
        for b in self.blocks:
            if b.dim != self.dim:
                raise NotationError.build(
                    1,
                    "{block} is a {dim}D block but the stack is {stack_dim}D",
                    block=b.label,
                    dim=b.dim,
                    stack_dim=self.dim,
                )

    @property
    def matrix(self) -> np.ndarray:
        return self.prefix_matrices()[-1]

    def prefix_matrices(self) -> list[np.ndarray]:
        """I, B0, B1·B0, ...: n+1 products in application order (disabled blocks skipped)."""
        out = [np.eye(self.dim + 1)]
        for b in self.blocks:
            out.append(b._mat @ out[-1] if b.enabled else out[-1].copy())
        return out

    def to_text(self) -> str:
        """Written order (rightmost applied first); parses back to an equivalent stack.

        An empty stack prints as "", which parses as 2D: pass dim= for an empty 3D stack.
        """
        return " ".join(b.to_text() for b in reversed(self.blocks))

    @property
    def label(self) -> str:
        return " · ".join(b.label for b in reversed(self.blocks))

    @property
    def latex(self) -> str:
        return r" \cdot ".join(b.latex for b in reversed(self.blocks))

    def __str__(self) -> str:
        return self.to_text()

    def equivalent(self, other: Stack, tol: float = 1e-12) -> bool:
        return (
            self.dim == other.dim
            and len(self.blocks) == len(other.blocks)
            and all(a.equivalent(b, tol) for a, b in zip(self.blocks, other.blocks))
        )
