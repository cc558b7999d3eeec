"""The registry of block kinds: ``KindSpec``, everything the notation, the views and the
lessons know about one kind, and the functions over the registry.

A kind is one ``KindSpec`` given to ``register_kind`` (the built-in kinds are the entries of
``kinds.py``). ``Block``, ``Stack`` and the parser ask the spec and never name a kind, so a
new kind needs its entry and nothing else.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from state import i18n
from state.notation.lexer import _NAME, EXPRESSION_NAMES
from state.notation.messages import _Counts, _Text, _tn, register_messages

if TYPE_CHECKING:
    from state.notation.blocks import Block

_TAIT_BRYAN = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")
_PROPER = ("XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ")
# Kept here (not only in transforms.euler) so the parser can validate and suggest without
# computing anything; tests check that it equals euler.SEQUENCES.
SEQUENCES = _TAIT_BRYAN + _PROPER + tuple(s.lower() for s in _TAIT_BRYAN + _PROPER)


@dataclass(frozen=True)
class Variant:
    """A signature of a kind that exercises treat as a kind of its own.

    ``counts`` maps a dimension to the number of parameters that make a block this variant:
    R with 3 numbers in 2D, or 7 in 3D, is "Rp", the rotation about a point.
    """

    name: str
    counts: Mapping[int, int]
    title_en: str
    title_cs: str = ""  # deprecated: the catalogue has the Czech of title_en

    def title(self, lang: str = "en") -> str:
        return _translated(self.title_en, self.title_cs, lang)


def _translated(en: str, cs: str, lang: str) -> str:
    out = i18n.tr_lang(lang, en)
    # A kind registered with its Czech inline (before the catalogue) still shows it.
    return cs if lang == "cs" and cs and out == en else out


@dataclass(frozen=True, kw_only=True)
class KindSpec:
    """One kind of block, for the parser, Block, the palette, tooltips and lessons.

    The functions receive the ``Block`` (its ``params`` in radians, ``dim``, ``seq``,
    ``inverted``) after the generic checks (a known kind, a signature, finite numbers) passed:

    - ``arities``: dimension -> the allowed signatures (tuples of parameter names, numeric
      parameters only); ``dims`` follows from it. ``angle_params``: the names read as angles.
    - ``forward(block)``: the matrix, (dim+1)×(dim+1).
    - the inverse, closed form where one exists (exact, no numeric inverse):
      ``inverse_values(block)``, the values whose forward matrix is the inverse (T(−d),
      R(−a), S(1/k)); or ``inverse(block)``, the inverse matrix itself (Rᵀ of a quaternion);
      with neither, the numeric inverse of transforms.analysis.
    - ``check(block)``: the kind's own value checks, None or (index of the parameter at fault
      or None, message), the message built with ``messages._t`` from a literal template
      (its Czech is in the catalogue; ``messages``, template -> Czech, is deprecated).
    - ``interpolate(block, t)``: the block a fraction t of the way from the identity, or None
      to interpolate the matrix (as a general matrix M); so is a kind without one.
    - ``identity_at_zero``: zero values give the identity (T, R), so an animation may scale
      the parameters.
    - ``latex``: the LaTeX name (the kind by default); ``formulas``: dimension -> the unicode
      matrix for a tooltip (``formula`` joins them); ``examples``: dimension -> a block
      in the notation (the palette's default, and it must parse).
    - ``takes_sequence``: an Euler axis sequence comes first, ``E(ZYX, a, b, c)``, and the
      parameters are its angles.
    - ``title_en``: the palette's name; ``noun_en``: the noun in feedback sentences ("the
      rotation"), both English literals marked with ``N_`` and translated where shown. The
      Czech feedback needs the nominative only, thanks to the phrasing "X is done earlier
      than Y" chosen to avoid declension. ``title_cs``/``noun_cs`` are deprecated (the
      catalogue has the Czech).
    - ``variants``: signatures that lessons name as kinds of their own (R about a point).
    """

    kind: str
    arities: dict[int, tuple[tuple[str, ...], ...]]
    title_en: str
    noun_en: str
    title_cs: str = ""
    noun_cs: str = ""
    forward: Callable[[Block], np.ndarray] = field(compare=False)
    formulas: dict[int, str] = field(compare=False)
    examples: dict[int, str] = field(compare=False)
    angle_params: frozenset[str] = frozenset()
    latex: str = ""
    inverse_values: Callable[[Block], tuple[float, ...]] | None = field(default=None, compare=False)
    inverse: Callable[[Block], np.ndarray] | None = field(default=None, compare=False)
    check: Callable[[Block], tuple[int | None, _Text] | None] | None = field(
        default=None, compare=False
    )
    interpolate: Callable[[Block, float], Block | None] | None = field(default=None, compare=False)
    identity_at_zero: bool = False
    takes_sequence: bool = False
    variants: tuple[Variant, ...] = ()
    messages: Mapping[str, str] = field(default_factory=dict, compare=False)
    dims: tuple[int, ...] = field(init=False)
    formula: str = field(init=False, compare=False)

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "angle_params", frozenset(self.angle_params))
        set_(self, "latex", self.latex or self.kind)
        set_(self, "dims", tuple(sorted(self.arities)))
        if len(self.formulas) == 1:
            formula = next(iter(self.formulas.values()))
        else:
            formula = "\n\n".join(f"{d}D:\n{text}" for d, text in sorted(self.formulas.items()))
        set_(self, "formula", formula)

    def __hash__(self) -> int:
        # The kind names the spec; the dict fields would make the generated hash fail.
        return hash(self.kind)

    def counts(self, dim: int) -> tuple[int, ...]:
        return tuple(len(sig) for sig in self.arities.get(dim, ()))

    def signature(self, dim: int, count: int) -> tuple[str, ...] | None:
        for sig in self.arities.get(dim, ()):
            if len(sig) == count:
                return sig
        return None

    def dims_for_count(self, count: int) -> tuple[int, ...]:
        return tuple(d for d in self.dims if count in self.counts(d))

    def title(self, lang: str = "en") -> str:
        return _translated(self.title_en, self.title_cs, lang)

    def noun(self, lang: str = "en") -> str:
        return _translated(self.noun_en, self.noun_cs, lang)

    def goal_kind(self, dim: int, count: int) -> str:
        """The kind an exercise sees in a block of this kind with ``count`` parameters."""
        for v in self.variants:
            if v.counts.get(dim) == count:
                return v.name
        return self.kind


KINDS: dict[str, KindSpec] = {}


def register_kind(spec: KindSpec) -> KindSpec:
    """Add a kind to the notation; ValueError when the entry is inconsistent or its name is
    taken."""
    problems = []
    name = spec.kind
    if not _NAME.fullmatch(name) or name in EXPRESSION_NAMES:
        problems.append(f"{name!r} is not a name the notation can read as a block")
    taken = set(KINDS) | set(goal_kinds(2)) | set(goal_kinds(3))
    if name in taken:
        problems.append(f"{name!r} is registered already")
    if not spec.dims or not set(spec.dims) <= {2, 3}:
        problems.append(f"dimensions must be 2 and/or 3, not {spec.dims}")
    if set(spec.formulas) != set(spec.dims) or set(spec.examples) != set(spec.dims):
        problems.append("formulas and examples need one entry per dimension of arities")
    names = {n for sigs in spec.arities.values() for sig in sigs for n in sig}
    if not spec.angle_params <= names:
        problems.append(f"angle parameters {sorted(spec.angle_params - names)} are in no signature")
    for v in spec.variants:
        if v.name in taken or v.name == name:
            problems.append(f"variant {v.name!r} is registered already")
        if any(c not in spec.counts(d) for d, c in v.counts.items()):
            problems.append(f"variant {v.name!r} counts {dict(v.counts)} match no signature")
    if problems:
        raise ValueError(f"kind {name}: " + "; ".join(problems))
    register_messages(dict(spec.messages))
    KINDS[name] = spec
    return spec


def unregister_kind(kind: str) -> KindSpec:
    """Remove a kind (tests that add one of their own)."""
    return KINDS.pop(kind)


def _sequence_kinds() -> tuple[str, ...]:
    return tuple(k for k, spec in KINDS.items() if spec.takes_sequence)


def _goal_entry(name: str) -> KindSpec | Variant | None:
    if name in KINDS:
        return KINDS[name]
    for spec in KINDS.values():
        for v in spec.variants:
            if v.name == name:
                return v
    return None


def goal_kinds(dim: int) -> tuple[str, ...]:
    """The names a lesson's ``kinds`` list may use in ``dim``: every kind of that dimension,
    each followed by its variants there: T, R, Rp, S, ..."""
    out: list[str] = []
    for spec in KINDS.values():
        if dim in spec.dims:
            out.append(spec.kind)
            out.extend(v.name for v in spec.variants if dim in v.counts)
    return tuple(out)


def kind_title(block: Block | str, lang: str | None = None) -> str:
    """The student-facing name of a block's goal kind ("Rotate about point" for R(a, px, py)),
    or of a kind or goal-kind name, in ``lang`` (the interface language by default)."""
    lang = lang or i18n.language()
    name = block if isinstance(block, str) else block.goal_kind
    entry = _goal_entry(name)
    return entry.title(lang) if entry is not None else name


def kind_noun(block: Block | str, lang: str | None = None) -> str:
    """The noun for a block's kind in feedback sentences: "the translation"."""
    lang = lang or i18n.language()
    spec = KINDS.get(block if isinstance(block, str) else block.kind)
    if spec is None:
        return i18n.tr_lang(lang, "the block")
    return spec.noun(lang)


def _arity_message(spec: KindSpec, count: int) -> _Text:
    """Why ``count`` parameters fit no signature of ``spec``, with the counts that do.

    The noun's form follows the largest allowed count: "1 number", "1 or 3 numbers" (and so
    in Czech, whose three forms are for 1, for 2-4 and for 5 or more)."""
    if spec.takes_sequence:
        counts = tuple(sorted({c for d in spec.dims for c in spec.counts(d)}))
        fields = dict(
            kind=spec.kind,
            counts=_Counts(counts),
            example=spec.examples[spec.dims[0]],
            count=count,
        )
        if count == 1:
            return _tn(
                "{kind} takes an axis sequence and {counts} angle, for example {example}; got "
                "{count} angle",
                "{kind} takes an axis sequence and {counts} angles, for example {example}; got "
                "{count} angle",
                max(counts),
                **fields,
            )
        return _tn(
            "{kind} takes an axis sequence and {counts} angle, for example {example}; got "
            "{count} angles",
            "{kind} takes an axis sequence and {counts} angles, for example {example}; got "
            "{count} angles",
            max(counts),
            **fields,
        )
    if len(spec.dims) == 1:
        d = spec.dims[0]
        c = spec.counts(d)
        return _tn(
            "{kind} takes {counts} number ({dim}D only), got {count}",
            "{kind} takes {counts} numbers ({dim}D only), got {count}",
            max(c),
            kind=spec.kind,
            counts=_Counts(c),
            dim=d,
            count=count,
        )
    # "T takes 2 numbers in 2D or 3 in 3D": the noun once reads better.
    (d1, d2) = spec.dims
    return _tn(
        "{kind} takes {counts1} number in {dim1}D or {counts2} in {dim2}D, got {count}",
        "{kind} takes {counts1} numbers in {dim1}D or {counts2} in {dim2}D, got {count}",
        max(spec.counts(d1)),
        kind=spec.kind,
        counts1=_Counts(spec.counts(d1)),
        dim1=d1,
        counts2=_Counts(spec.counts(d2)),
        dim2=d2,
        count=count,
    )
