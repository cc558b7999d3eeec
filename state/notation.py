"""The stack notation: one text form for a stack of transformations.

Written as the lecture writes the matrix product: the rightmost block is applied first::

    T(3, 2) R(90deg) T(-3, -2)        rotate 90° about (3, 2)
    ~S(2, 1) · Sh(1.5, 0)^-1           a disabled scale, an inverted shear

Parameters are arithmetic expressions read by the small recursive-descent parser below
(never ``eval``). Angles are stored in radians. A bare-number angle follows ``angle_unit``;
an angle expression that mentions pi is in radians; an explicit ``deg``/``°``/``rad`` suffix
always wins. Every error is a :class:`NotationError` naming the 1-based column.

``Stack.blocks`` is in APPLICATION order: ``blocks[0]`` is the rightmost block of the text.
"""

from __future__ import annotations

import difflib
import math
import re
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from state import i18n
from transforms import analysis, euler, matrices2d, matrices3d, quaternion
from transforms.errors import SingularMatrixError, TransformError

__all__ = [
    "KINDS",
    "SEQUENCES",
    "Block",
    "KindSpec",
    "NotationError",
    "Stack",
    "evaluate_expression",
    "parse_block",
    "parse_stack",
]

ANGLE_UNITS = ("deg", "rad")

_TAIT_BRYAN = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")
_PROPER = ("XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ")
# Kept here (not only in transforms.euler) so the parser can validate and suggest without
# computing anything; tests check that it equals euler.SEQUENCES.
SEQUENCES = _TAIT_BRYAN + _PROPER + tuple(s.lower() for s in _TAIT_BRYAN + _PROPER)


class _Text(NamedTuple):
    """A message as an English template and its fields, put into words in either language.

    The Czech template is looked up by the English one (``_CS``, registered with i18n). A
    field may itself be a ``_Text`` (or anything with ``localized(lang)``), so nested parts
    such as "the end of the text" are translated too; other fields print as they are. Fields
    that the English template does not use may carry Czech-only words (plural forms).
    """

    template: str
    fields: tuple[tuple[str, object], ...] = ()

    def localized(self, lang: str = "en") -> str:
        template = _cs_template(self.template) if lang == "cs" else self.template
        if not self.fields:
            return template
        return template.format(**{k: _localize(v, lang) for k, v in self.fields})


def _t(template: str, /, **fields) -> _Text:
    return _Text(template, tuple(fields.items()))


def _localize(value, lang: str) -> str:
    return value.localized(lang) if hasattr(value, "localized") else str(value)


def _cs_template(template: str) -> str:
    if template in _CS:
        return _CS[template]
    # Templates other modules registered with i18n (for their own NotationErrors).
    return i18n.tr(template) if i18n.language() == "cs" else template


def _cs_plural(n: int, one: str, few: str, many: str) -> str:
    """The Czech form for a count: 1 číslo, 2-4 čísla, 0 and 5+ čísel."""
    return one if n == 1 else few if 2 <= n <= 4 else many


class _Counts(NamedTuple):
    """Allowed argument counts, "1, 2 or 3" / "1, 2 nebo 3"."""

    counts: tuple[int, ...]

    def localized(self, lang: str = "en") -> str:
        counts = sorted(self.counts)
        if len(counts) == 1:
            return str(counts[0])
        word = "nebo" if lang == "cs" else "or"
        return ", ".join(str(c) for c in counts[:-1]) + f" {word} {counts[-1]}"


class _Choices(NamedTuple):
    """Alternatives, "1.5 or 5.2" / "1.5 nebo 5.2"."""

    items: tuple[str, ...]

    def localized(self, lang: str = "en") -> str:
        word = " nebo " if lang == "cs" else " or "
        return word.join(self.items)


class _Reason(NamedTuple):
    """A reason worded by transforms/ (English only; transforms knows no languages)."""

    text: str

    def localized(self, lang: str = "en") -> str:
        if lang == "cs" and _reason_translators:
            return _reason_translators[-1](self.text)
        return self.text


_reason_translators: list = []


def register_reason_translator(translate) -> None:
    """Put transforms/' English reasons ("det = 0: ...") into Czech inside notation errors.

    ``translate(text) -> str`` returns the Czech text, or the English one when it does not
    know the sentence. widgets.analysis_i18n registers itself: state/ cannot import widgets/.
    """
    _reason_translators.append(translate)


class NotationError(ValueError):
    """Bad stack text or bad block values; ``column`` is 1-based.

    ``message`` is always English (tests, the command line, lesson checks); ``str(e)`` is in
    the interface language (``localized()``), built from ``template`` and ``fields``.
    ``message`` may be given as a ``_Text``; a plain string is its own template.
    """

    def __init__(
        self,
        column: int,
        message: str | _Text,
        param_index: int | None = None,
        text: _Text | None = None,
    ):
        if isinstance(message, _Text):
            text, message = message, message.localized("en")
        super().__init__(f"column {column}: {message}")
        self.column = column
        self.message = message
        self.text = text if text is not None else _Text(message)
        # Which parameter the problem is in, so the parser can point at that argument when
        # the check ran inside Block (which knows values, not columns).
        self.param_index = param_index

    @classmethod
    def build(cls, column: int, template: str, /, param_index: int | None = None, **fields):
        """An error from an English template; register its Czech with i18n.register."""
        return cls(column, _t(template, **fields), param_index)

    @property
    def template(self) -> str:
        return self.text.template

    @property
    def fields(self) -> dict[str, object]:
        return dict(self.text.fields)

    def localized(self, lang: str | None = None) -> str:
        """ "column 7: ..." in ``lang`` (the interface language by default)."""
        lang = lang or i18n.language()
        if lang != "cs":
            return f"column {self.column}: {self.message}"
        return _CS["column {column}: {message}"].format(
            column=self.column, message=self.text.localized("cs")
        )

    def __str__(self) -> str:
        return self.localized()

    def __reduce__(self):
        return (type(self), (self.column, self.message, self.param_index, self.text))


_EULER_RULE = (
    " (three axes from X, Y, Z, no axis twice in a row: upper case intrinsic, lower case extrinsic)"
)
_EULER_RULE_CS = (
    " (tři osy z X, Y, Z, žádná dvakrát za sebou: velká písmena pro vnitřní, malá pro vnější"
    " otočení)"
)
_E_ARITY = "E takes an axis sequence and 3 angles, for example E(ZYX, 30deg, 20deg, 10deg); "
_E_ARITY_CS = (
    "E potřebuje posloupnost os a 3 úhly, například E(ZYX, 30deg, 20deg, 10deg); "
    "zadáno úhlů: {count}"
)

# Every message of the parser and of the Block and Stack checks, English template -> Czech.
_CS = {
    "column {column}: {message}": "sloupec {column}: {message}",
    # tokens
    "the end of the text": "konec textu",
    "unexpected character '{char}'": "nečekaný znak '{char}'",
    "unexpected character '{char}'; {hint}": "nečekaný znak '{char}'; {hint}",
    "use * for multiplication": "pro násobení pište *",
    "use / for division": "pro dělení pište /",
    "use ( ) around arguments": "argumenty pište do kulatých závorek ( )",
    "separate arguments with ','": "argumenty oddělujte čárkou ','",
    # expressions
    "'{op}' mixes an angle with a unit and a plain number; give both sides a unit (for "
    "example pi/2 rad + 10deg)": "'{op}' spojuje úhel s jednotkou a číslo bez jednotky; "
    "dejte jednotku oběma stranám (například pi/2 rad + 10deg)",
    "cannot multiply an angle by an angle": "úhel nelze násobit úhlem",
    "cannot divide by an angle with a unit": "nelze dělit úhlem s jednotkou",
    "0/0 is not a number (NaN)": "0/0 není číslo (NaN)",
    "division by zero: the value would be infinite": "dělení nulou: hodnota by byla nekonečná",
    "an angle with a unit cannot be used in a power": "úhel s jednotkou nelze použít v mocnině",
    "the power is too large: infinite": "mocnina je příliš velká: nekonečno",
    "0 to a negative power is a division by zero (infinite)": "0 na zápornou mocninu je "
    "dělení nulou (nekonečno)",
    "a negative number to a fractional power is not a real number (NaN)": "záporné číslo na "
    "neceločíselnou mocninu není reálné číslo (NaN)",
    "write * between a number and {name}, e.g. 2*{name}(x)": "mezi číslo a {name} napište *, "
    "např. 2*{name}(x)",
    "unknown unit '{unit}'; did you mean {hint}?": "neznámá jednotka '{unit}'; měli jste na "
    "mysli {hint}?",
    "unknown unit '{unit}'; the units are deg, ° and rad": "neznámá jednotka '{unit}'; "
    "jednotky jsou deg, ° a rad",
    "a second unit '{unit}'; the value has one": "druhá jednotka '{unit}'; hodnota už jednu má",
    "the number {number} is too large (infinite)": "číslo {number} je příliš velké (nekonečno)",
    "expected '(' after {name}": "očekávána '(' za {name}",
    "expected ')' to close {name}( at column {column}, found {found}": "očekávána ')', která "
    "uzavře {name}( ze sloupce {column}; nalezeno: {found}",
    "the unit '{unit}' must follow a number": "jednotka '{unit}' musí stát za číslem",
    "expected a number, found the block name {kind}": "očekáváno číslo, nalezen název bloku {kind}",
    "unknown name '{name}'; did you mean {hint}?": "neznámý název '{name}'; měli jste na mysli "
    "{hint}?",
    "unknown name '{name}'; numbers may use pi, π, sqrt, sin, cos, tan": "neznámý název "
    "'{name}'; v číslech lze použít pi, π, sqrt, sin, cos, tan",
    "expected ')' to close the '(' at column {column}, found {found}": "očekávána ')', která "
    "uzavře '(' ze sloupce {column}; nalezeno: {found}",
    "expected a number, found {found}": "očekáváno číslo; nalezeno: {found}",
    "sqrt of an angle with a unit": "sqrt nelze počítat z úhlu s jednotkou",
    "sqrt of a negative number ({number}) is not a real number (NaN)": "sqrt záporného čísla "
    "({number}) není reálné číslo (NaN)",
    "the value at '{op}' is not a number (NaN)": "hodnota u '{op}' není číslo (NaN)",
    "the value at '{op}' is too large (infinite)": "hodnota u '{op}' je příliš velká (nekonečno)",
    # blocks
    "a second '~'; one '~' disables a block": "druhá '~'; blok vypíná jediná '~'",
    "expected a block after '~' at column {column}": "za '~' ve sloupci {column} očekáván blok",
    "expected a block such as T(1, 2), found the number {number}": "očekáván blok, například "
    "T(1, 2), nalezeno číslo {number}",
    "expected a block such as T(1, 2), found {found}": "očekáván blok, například T(1, 2); "
    "nalezeno: {found}",
    "expected a block such as T(1, 2), found nothing": "očekáván blok, například T(1, 2); "
    "nenalezeno nic",
    "unknown block '{kind}'": "neznámý blok '{kind}'",
    "unknown block '{kind}'; did you mean {hint}?": "neznámý blok '{kind}'; měli jste na mysli "
    "{hint}?",
    "unknown block '{kind}'; the blocks are {kinds}": "neznámý blok '{kind}'; bloky jsou {kinds}",
    "expected '(' after {kind}, found {found}": "očekávána '(' za {kind}; nalezeno: {found}",
    "empty argument {n} of {kind}": "prázdný argument {n} bloku {kind}",
    "expected argument {n} of {kind}, found the end of the text": "očekáván argument {n} bloku "
    "{kind}, nalezen konec textu",
    "expected ')' after {n} argument of {kind}": "očekávána ')' po {n} argumentu {kind}",
    "expected ')' after {n} arguments of {kind}": "očekávána ')' po {n} argumentech {kind}",
    "use ** for powers ('^' is only for ^-1 after a block)": "pro mocniny pište ** ('^' slouží "
    "jen pro ^-1 za blokem)",
    "expected ',' or ')' after argument {n} of {kind}, found {found}": "očekávána ',' nebo ')' "
    "po argumentu {n} bloku {kind}; nalezeno: {found}",
    "{kind} at column {column} is a {dim}D block": "{kind} ve sloupci {column} je {dim}D blok",
    "{kind} at column {column} has {count} numbers": "{kind} ve sloupci {column} má {count} "
    "{numbers_cs}",
    "{kind} with {count} numbers": "{kind} s {count} {numbers_cs}",
    "{what} is a {dim}D block but the stack is {stack_dim}D ({reason})": "{what} je {dim}D blok, "
    "ale zásobník je {stack_dim}D ({reason})",
    "the stack was declared {dim}D": "zásobník byl zadán jako {dim}D",
    "a unit on {name} of {kind}, which is not an angle": "jednotka u parametru {name} bloku "
    "{kind}, který není úhel",
    "E needs an axis sequence such as ZYX first, for example E(ZYX, 30deg, 20deg, 10deg)": "E "
    "potřebuje na prvním místě posloupnost os, třeba ZYX, například E(ZYX, 30deg, 20deg, 10deg)",
    "unknown Euler sequence '{seq}'" + _EULER_RULE: "neznámá posloupnost Eulerových úhlů "
    "'{seq}'" + _EULER_RULE_CS,
    "unknown Euler sequence '{seq}'; did you mean {hint}?" + _EULER_RULE: "neznámá posloupnost "
    "Eulerových úhlů '{seq}'; měli jste na mysli {hint}?" + _EULER_RULE_CS,
    "unknown Euler sequence {seq}": "neznámá posloupnost Eulerových úhlů {seq}",
    "expected ',' after the sequence {seq}, found {found}": "očekávána ',' za posloupností "
    "{seq}; nalezeno: {found}",
    "{kind} is already inverted; invert once": "{kind} už je invertovaný; invertujte jen jednou",
    "only ^-1 (the inverse) may follow a block": "za blokem smí stát jen ^-1 (inverze)",
    # how many arguments
    _E_ARITY + "got {count} angle": _E_ARITY_CS,
    _E_ARITY + "got {count} angles": _E_ARITY_CS,
    "{kind} takes {counts} {noun} ({dim}D only), got {count}": "{kind} potřebuje {counts} "
    "{noun_cs} (jen ve {dim}D), zadáno: {count}",
    "{kind} takes {counts1} {noun} in {dim1}D or {counts2} in {dim2}D, got {count}": "{kind} "
    "potřebuje {counts1} {noun_cs} ve {dim1}D nebo {counts2} ve {dim2}D, zadáno: {count}",
    "{message} (for a {dim}D block)": "{message} (pro {dim}D blok)",
    "{message} — in the notation the decimal point is '.', write {fix}": "{message} — v zápisu "
    "se desetinná místa oddělují tečkou: napište {fix}",
    # the whole text
    "expected a block before '{op}'": "před '{op}' očekáván blok",
    "expected a block after '{op}' at column {column}": "za '{op}' ve sloupci {column} očekáván "
    "blok",
    "expected one block, found more: {found}": "očekáván jeden blok, nalezeno více: {found}",
    "expected a number, found nothing": "očekáváno číslo, nenalezeno nic",
    "use ** for powers": "pro mocniny pište **",
    "unexpected {found} after the expression": "za výrazem nečekaně následuje {found}",
    "a unit on a number that is not an angle": "jednotka u čísla, které není úhel",
    # Block and Stack checks
    "{kind} is a {dim}D block, not {block_dim}D": "{kind} je {dim}D blok, ne {block_dim}D",
    "only E takes a sequence, not {kind}": "posloupnost os má jen E, ne {kind}",
    "{n} expressions for {m} parameters": "počet výrazů ({n}) nesouhlasí s počtem parametrů ({m})",
    "{name} of {kind} is not a number (NaN); give a finite number": "{name} bloku {kind} není "
    "číslo (NaN); zadejte konečné číslo",
    "{name} of {kind} is infinite; give a finite number": "{name} bloku {kind} je nekonečno; "
    "zadejte konečné číslo",
    "the rotation axis is the zero vector ({axis}); give a direction": "osa otočení je nulový "
    "vektor ({axis}); zadejte směr",
    "{block} is the zero quaternion, which is no rotation; give a nonzero (w, x, y, z)": "{block} "
    "je nulový kvaternion, který není žádným otočením; zadejte nenulové (w, x, y, z)",
    "{block} has no inverse: a zero scale factor flattens the plane": "{block} nemá inverzi: "
    "nulový faktor měřítka zploští rovinu",
    "{block} has no inverse: a zero scale factor flattens space": "{block} nemá inverzi: "
    "nulový faktor měřítka zploští prostor",
    "{block} has no inverse: shx·shy = 1, so the plane collapses onto a line": "{block} nemá "
    "inverzi: shx·shy = 1, takže se rovina zploští do přímky",
    "{block} has no inverse: {reason}": "{block} nemá inverzi: {reason}",
    "{block}: {error}": "{block}: {error}",
    "a stack is 2D or 3D, not {dim}": "zásobník je 2D nebo 3D, ne {dim}",
    "{block} is a {dim}D block but the stack is {stack_dim}D": "{block} je {dim}D blok, ale "
    "zásobník je {stack_dim}D",
}
_CS["the expression is nested too deeply to read; simplify it"] = (
    "výraz je vnořený příliš hluboko; zjednodušte ho"
)
i18n.register(_CS)


# ---- the registry of kinds ------------------------------------------------------------------


@dataclass(frozen=True)
class KindSpec:
    """One kind of block, for the parser, the palette, tooltips and lessons.

    ``arities`` maps a dimension to the allowed signatures (tuples of parameter names, numeric
    parameters only: E additionally takes its axis sequence first). ``formula`` is the unicode
    matrix for a tooltip (both dimensions when the kind has both); ``formulas`` and
    ``examples`` hold one per dimension.
    """

    kind: str
    dims: tuple[int, ...]
    arities: dict[int, tuple[tuple[str, ...], ...]]
    angle_params: frozenset[str]
    title_en: str
    title_cs: str
    formula: str
    formulas: dict[int, str] = field(default_factory=dict, compare=False)
    examples: dict[int, str] = field(default_factory=dict, compare=False)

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


def _pretty(rows: list[list[str]]) -> str:
    widths = [max(len(r[c]) for r in rows) for c in range(len(rows[0]))]
    lines = []
    for i, row in enumerate(rows):
        left, right = ("⎡", "⎤") if i == 0 else ("⎣", "⎦") if i == len(rows) - 1 else ("⎢", "⎥")
        cells = "  ".join(cell.ljust(w) for cell, w in zip(row, widths))
        lines.append(f"{left}{cells}{right}")
    return "\n".join(lines)


def _m(text: str) -> list[list[str]]:
    return [row.split() for row in text.strip().split(";")]


_FORMULAS: dict[str, dict[int, str]] = {
    "T": {
        2: _pretty(_m("1 0 dx; 0 1 dy; 0 0 1")),
        3: _pretty(_m("1 0 0 dx; 0 1 0 dy; 0 0 1 dz; 0 0 0 1")),
    },
    "R": {
        2: _pretty(_m("cos·a −sin·a 0; sin·a cos·a 0; 0 0 1")).replace("·", " ")
        + "\nR(a, px, py) = T(px, py) · R(a) · T(−px, −py)",
        3: "R(a, ax, ay, az) = cos a·I + (1 − cos a)·u·uᵀ + sin a·[u]ₓ,  u = (ax, ay, az)/|…|"
        "\nR(a, ax, ay, az, px, py, pz) = T(p) · R(a, u) · T(−p)",
    },
    "S": {
        2: _pretty(_m("sx 0 0; 0 sy 0; 0 0 1")) + "\nS(k) = S(k, k)",
        3: _pretty(_m("sx 0 0 0; 0 sy 0 0; 0 0 sz 0; 0 0 0 1")),
    },
    "Sh": {2: _pretty(_m("1 shx 0; shy 1 0; 0 0 1")) + "\nx' = x + shx·y,  y' = y + shy·x"},
    "Ref": {
        2: _pretty(_m("cos·2a sin·2a 0; sin·2a −cos·2a 0; 0 0 1")).replace("·", " ")
        + "\nmirror about the line through the origin at angle a from +x"
    },
    "M": {
        2: _pretty(_m("a b c; d e f; 0 0 1")),
        3: _pretty(_m("a b c d; e f g h; i j k l; 0 0 0 1")),
    },
    "Rx": {3: _pretty(_m("1 0 0 0; 0 cos·a −sin·a 0; 0 sin·a cos·a 0; 0 0 0 1")).replace("·", " ")},
    "Ry": {3: _pretty(_m("cos·a 0 sin·a 0; 0 1 0 0; −sin·a 0 cos·a 0; 0 0 0 1")).replace("·", " ")},
    "Rz": {3: _pretty(_m("cos·a −sin·a 0 0; sin·a cos·a 0 0; 0 0 1 0; 0 0 0 1")).replace("·", " ")},
    "ShX": {3: _pretty(_m("1 hy hz 0; 0 1 0 0; 0 0 1 0; 0 0 0 1"))},
    "ShY": {3: _pretty(_m("1 0 0 0; hx 1 hz 0; 0 0 1 0; 0 0 0 1"))},
    "ShZ": {3: _pretty(_m("1 0 0 0; 0 1 0 0; hx hy 1 0; 0 0 0 1"))},
    "Q": {
        3: _pretty(
            [
                ["1 − 2(y² + z²)", "2(xy − wz)", "2(xz + wy)"],
                ["2(xy + wz)", "1 − 2(x² + z²)", "2(yz − wx)"],
                ["2(xz − wy)", "2(yz + wx)", "1 − 2(x² + y²)"],
            ]
        )
        + "\nq = w + xi + yj + zk, normalised first"
    },
    "E": {
        3: "E(ZYX, a, b, c) = Rz(a) · Ry(b) · Rx(c)   (upper case: intrinsic, rotating axes)"
        "\nE(zyx, a, b, c) = Rx(c) · Ry(b) · Rz(a)   (lower case: extrinsic, fixed axes)"
    },
}


def _spec(kind, arities, angles, title_en, title_cs, examples) -> KindSpec:
    formulas = _FORMULAS[kind]
    if len(formulas) == 1:
        formula = next(iter(formulas.values()))
    else:
        formula = "\n\n".join(f"{d}D:\n{text}" for d, text in sorted(formulas.items()))
    return KindSpec(
        kind=kind,
        dims=tuple(sorted(arities)),
        arities=arities,
        angle_params=frozenset(angles),
        title_en=title_en,
        title_cs=title_cs,
        formula=formula,
        formulas=formulas,
        examples=examples,
    )


_M3_NAMES = tuple("abcdefghijkl")

KINDS: dict[str, KindSpec] = {
    s.kind: s
    for s in (
        _spec(
            "T",
            {2: (("dx", "dy"),), 3: (("dx", "dy", "dz"),)},
            (),
            "Translate",
            "Posunutí",
            {2: "T(1, 0)", 3: "T(1, 0, 0)"},
        ),
        _spec(
            "R",
            {
                2: (("a",), ("a", "px", "py")),
                3: (("a", "ax", "ay", "az"), ("a", "ax", "ay", "az", "px", "py", "pz")),
            },
            ("a",),
            "Rotate",
            "Rotace",
            {2: "R(30deg)", 3: "R(30deg, 0, 0, 1)"},
        ),
        _spec(
            "S",
            {2: (("sx", "sy"), ("k",)), 3: (("sx", "sy", "sz"),)},
            (),
            "Scale",
            "Změna měřítka",
            {2: "S(2, 1)", 3: "S(2, 1, 1)"},
        ),
        _spec("Sh", {2: (("shx", "shy"),)}, (), "Shear", "Zkosení", {2: "Sh(1, 0)"}),
        _spec("Ref", {2: (("a",),)}, ("a",), "Reflect", "Zrcadlení", {2: "Ref(0deg)"}),
        _spec(
            "M",
            {2: (tuple("abcdef"),), 3: (_M3_NAMES,)},
            (),
            "General affine matrix",
            "Obecná afinní matice",
            {2: "M(1, 0, 0, 0, 1, 0)", 3: "M(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0)"},
        ),
        _spec(
            "Rx", {3: (("a",),)}, ("a",), "Rotate about X", "Rotace kolem osy x", {3: "Rx(30deg)"}
        ),
        _spec(
            "Ry", {3: (("a",),)}, ("a",), "Rotate about Y", "Rotace kolem osy y", {3: "Ry(30deg)"}
        ),
        _spec(
            "Rz", {3: (("a",),)}, ("a",), "Rotate about Z", "Rotace kolem osy z", {3: "Rz(30deg)"}
        ),
        _spec(
            "ShX",
            {3: (("hy", "hz"),)},
            (),
            "Shear along X (S_HX)",
            "Zkosení ve směru x (S_HX)",
            {3: "ShX(1, 0)"},
        ),
        _spec(
            "ShY",
            {3: (("hx", "hz"),)},
            (),
            "Shear along Y (S_HY)",
            "Zkosení ve směru y (S_HY)",
            {3: "ShY(1, 0)"},
        ),
        _spec(
            "ShZ",
            {3: (("hx", "hy"),)},
            (),
            "Shear along Z (S_HZ)",
            "Zkosení ve směru z (S_HZ)",
            {3: "ShZ(1, 0)"},
        ),
        _spec(
            "Q",
            {3: (("w", "x", "y", "z"),)},
            (),
            "Rotate by a quaternion",
            "Rotace kvaternionem",
            {3: "Q(1, 0, 0, 0)"},
        ),
        _spec(
            "E",
            {3: (("a", "b", "c"),)},
            ("a", "b", "c"),
            "Euler angles",
            "Eulerovy úhly",
            {3: "E(ZYX, 30deg, 20deg, 10deg)"},
        ),
    )
}

_LATEX_NAMES = {
    "T": "T",
    "R": "R",
    "S": "S",
    "Sh": "S_H",
    "Ref": r"\mathrm{Ref}",
    "M": "M",
    "Rx": "R_x",
    "Ry": "R_y",
    "Rz": "R_z",
    "ShX": "S_{HX}",
    "ShY": "S_{HY}",
    "ShZ": "S_{HZ}",
    "Q": "Q",
    "E": "E",
}


# ---- number helpers -------------------------------------------------------------------------


def _close(a: float, b: float, tol: float = 1e-12) -> bool:
    return abs(a - b) <= tol * max(1.0, abs(a), abs(b))


def _short(x: float) -> str:
    """A compact number for labels: up to 3 decimals, no trailing zeros, never -0."""
    if x != 0 and (abs(x) < 1e-3 or abs(x) >= 1e7):
        s = f"{x:.3g}"
    else:
        s = f"{x:.3f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "", "0") else s


def _float_text(x: float) -> str:
    """Exact (round-tripping) text for a number that came from code, not from the user."""
    if x == 0:
        return "0"
    if float(x).is_integer() and abs(x) < 1e15:
        return str(int(x))
    return repr(float(x))


def _degrees_text(angle: float) -> str:
    """Degrees with up to 12 significant digits, or all of them when 12 would not read back
    within 1e-12 (Stack.equivalent's tolerance)."""
    d = math.degrees(angle)
    s = f"{d:.12g}"
    if not _close(math.radians(float(s)), angle):
        s = repr(d)
    return ("0" if s in ("-0", "0", "-0.0", "0.0") else s) + "deg"


_PLAIN_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")


def _wrapped(expr: str) -> bool:
    """True when the whole expression is one parenthesised group, "(45+45)"."""
    if not (expr.startswith("(") and expr.endswith(")")):
        return False
    depth = 0
    for i, ch in enumerate(expr):
        depth += ch == "("
        depth -= ch == ")"
        if depth == 0 and i < len(expr) - 1:
            return False
    return True


def _with_unit(expr: str, unit: str) -> str:
    expr = expr.strip()
    if _PLAIN_NUMBER.match(expr) or _wrapped(expr):
        return expr + unit
    return f"({expr}){unit}"


# ---- the tokenizer --------------------------------------------------------------------------


class _Tok(NamedTuple):
    kind: str  # "num", "name", "op", "end", "bad"
    text: str
    col: int  # 1-based
    end: int  # 1-based column just after the token


_NUMBER = re.compile(r"(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")
_NAME = re.compile(r"[^\W\d]\w*")
_OPS = ("**", "⁻¹", "+", "-", "*", "/", "(", ")", ",", "^", "~", "·", "°", "{", "}")
# Characters pasted from slides, word processors or LaTeX output.
_ALIASES = {"−": "-", "⋅": "·", "∙": "·"}
_HINTS = {
    "×": _t("use * for multiplication"),
    "÷": _t("use / for division"),
    "[": _t("use ( ) around arguments"),
    "]": _t("use ( ) around arguments"),
    ";": _t("separate arguments with ','"),
}


def _tokenize(text: str) -> list[_Tok]:
    toks: list[_Tok] = []
    i, n = 0, len(text)
    while i < n:
        ch = text[i]
        if ch.isspace():
            i += 1
            continue
        col = i + 1
        m = _NUMBER.match(text, i)
        if m:
            toks.append(_Tok("num", m.group(), col, m.end() + 1))
            i = m.end()
            continue
        m = _NAME.match(text, i)
        if m:
            toks.append(_Tok("name", m.group(), col, m.end() + 1))
            i = m.end()
            continue
        ch = _ALIASES.get(ch, ch)
        for op in _OPS:
            if text.startswith(op, i) or (len(op) == 1 and ch == op):
                toks.append(_Tok("op", op, col, col + len(op)))
                i += len(op)
                break
        else:
            toks.append(_Tok("bad", text[i], col, col + 1))
            i += 1
    toks.append(_Tok("end", "", n + 1, n + 1))
    return toks


def _describe(tok: _Tok) -> str | _Text:
    if tok.kind == "end":
        return _t("the end of the text")
    return f"'{tok.text}'"


# ---- the expression and stack parser ---------------------------------------------------------


class _Value(NamedTuple):
    v: float
    unit: bool  # carries an explicit angle unit (value already in radians)
    unit_col: int | None


class _Arg(NamedTuple):
    value: _Value
    text: str
    col: int
    mentions_pi: bool


_FUNCTIONS = ("sqrt", "sin", "cos", "tan")
_CONSTANTS = ("pi", "π")
_UNITS = ("deg", "rad")
_EXPR_NAMES = _CONSTANTS + _FUNCTIONS + _UNITS


def _suggest(name: str, choices) -> str | None:
    choices = list(choices)
    for c in choices:
        if c.lower() == name.lower():
            return c
    close = difflib.get_close_matches(name, choices, n=1, cutoff=0.5)
    if not close:
        close = difflib.get_close_matches(
            name.lower(), [c.lower() for c in choices], n=1, cutoff=0.5
        )
        close = [c for c in choices if close and c.lower() == close[0]]
    return close[0] if close else None


def _suggest_sequence(seq: str) -> str | None:
    if len(seq) != 3:
        return None
    if seq.upper() in SEQUENCES and not (seq.isupper() or seq.islower()):
        return seq.upper()
    same_case = [s for s in SEQUENCES if s.isupper() == (sum(c.isupper() for c in seq) >= 2)]
    best = max(same_case, key=lambda s: sum(a == b for a, b in zip(s.upper(), seq.upper())))
    return best if sum(a == b for a, b in zip(best.upper(), seq.upper())) >= 2 else None


class _Parser:
    def __init__(self, text: str, angle_unit: str):
        if angle_unit not in ANGLE_UNITS:
            raise ValueError(f"angle_unit must be 'deg' or 'rad', not {angle_unit!r}")
        self.text = text
        self.angle_unit = angle_unit
        self.toks = _tokenize(text)
        self.pos = 0
        self.pi_seen = False
        self.last_end = 1

    # -- token access --

    @property
    def tok(self) -> _Tok:
        tok = self.toks[self.pos]
        if tok.kind == "bad":
            hint = _HINTS.get(tok.text)
            if hint:
                raise NotationError.build(
                    tok.col, "unexpected character '{char}'; {hint}", char=tok.text, hint=hint
                )
            raise NotationError.build(tok.col, "unexpected character '{char}'", char=tok.text)
        return tok

    def advance(self) -> _Tok:
        tok = self.tok
        if tok.kind != "end":
            self.pos += 1
            self.last_end = tok.end
        return tok

    def at(self, kind: str, text: str | None = None) -> bool:
        tok = self.tok
        return tok.kind == kind and (text is None or tok.text == text)

    # -- expressions --

    def expression(self) -> _Value:
        left = self.term()
        while self.at("op", "+") or self.at("op", "-"):
            op = self.advance()
            right = self.term()
            if left.unit != right.unit:
                raise NotationError.build(
                    op.col,
                    "'{op}' mixes an angle with a unit and a plain number; "
                    "give both sides a unit (for example pi/2 rad + 10deg)",
                    op=op.text,
                )
            v = left.v + right.v if op.text == "+" else left.v - right.v
            left = _Value(self.finite(v, op), left.unit, left.unit_col or right.unit_col)
        return left

    def term(self) -> _Value:
        left = self.unary()
        while self.at("op", "*") or self.at("op", "/"):
            op = self.advance()
            right = self.unary()
            if op.text == "*":
                if left.unit and right.unit:
                    raise NotationError(op.col, "cannot multiply an angle by an angle")
                v = left.v * right.v
            else:
                if right.unit:
                    raise NotationError(op.col, "cannot divide by an angle with a unit")
                if right.v == 0:
                    if left.v == 0:
                        raise NotationError(op.col, "0/0 is not a number (NaN)")
                    raise NotationError(op.col, "division by zero: the value would be infinite")
                v = left.v / right.v
            unit = left.unit or right.unit
            left = _Value(self.finite(v, op), unit, left.unit_col or right.unit_col)
        return left

    def unary(self) -> _Value:
        if self.at("op", "-") or self.at("op", "+"):
            op = self.advance()
            val = self.unary()
            return val._replace(v=-val.v) if op.text == "-" else val
        return self.power()

    def power(self) -> _Value:
        base = self.postfix()
        if self.at("op", "**"):
            op = self.advance()
            exp = self.unary()
            if base.unit or exp.unit:
                raise NotationError(op.col, "an angle with a unit cannot be used in a power")
            try:
                v = math.pow(base.v, exp.v)
            except OverflowError:
                raise NotationError(op.col, "the power is too large: infinite") from None
            except ValueError:
                if base.v == 0:
                    raise NotationError(
                        op.col, "0 to a negative power is a division by zero (infinite)"
                    ) from None
                raise NotationError(
                    op.col,
                    "a negative number to a fractional power is not a real number (NaN)",
                ) from None
            return _Value(self.finite(v, op), False, None)
        return base

    def postfix(self) -> _Value:
        val = self.primary()
        while True:
            tok = self.tok
            is_unit = tok.text in _UNITS if tok.kind == "name" else tok.text == "°"
            if tok.kind == "name" and not is_unit and tok.col == self.last_end:
                if tok.text in _FUNCTIONS:
                    raise NotationError.build(
                        tok.col,
                        "write * between a number and {name}, e.g. 2*{name}(x)",
                        name=tok.text,
                    )
                # Glued to the number ("90degrees"), so it was meant as a unit.
                hint = _suggest(tok.text, _UNITS)
                if hint:
                    raise NotationError.build(
                        tok.col,
                        "unknown unit '{unit}'; did you mean {hint}?",
                        unit=tok.text,
                        hint=hint,
                    )
                raise NotationError.build(
                    tok.col, "unknown unit '{unit}'; the units are deg, ° and rad", unit=tok.text
                )
            if not (is_unit and tok.kind in ("name", "op")):
                return val
            self.advance()
            if val.unit:
                raise NotationError.build(
                    tok.col, "a second unit '{unit}'; the value has one", unit=tok.text
                )
            v = val.v if tok.text == "rad" else math.radians(val.v)
            val = _Value(v, True, tok.col)

    def primary(self) -> _Value:
        tok = self.tok
        if tok.kind == "num":
            self.advance()
            v = float(tok.text)
            if not math.isfinite(v):
                raise NotationError.build(
                    tok.col, "the number {number} is too large (infinite)", number=tok.text
                )
            nxt = self.tok
            # "2pi" and "2π" are how students write it; allow that one implicit product.
            if nxt.kind == "name" and nxt.text in _CONSTANTS:
                self.advance()
                self.pi_seen = True
                v *= math.pi
            return _Value(v, False, None)
        if tok.kind == "name":
            name = tok.text
            if name in _CONSTANTS:
                self.advance()
                self.pi_seen = True
                return _Value(math.pi, False, None)
            if name in _FUNCTIONS:
                self.advance()
                if not self.at("op", "("):
                    raise NotationError.build(self.tok.col, "expected '(' after {name}", name=name)
                self.advance()
                arg = self.expression()
                if not self.at("op", ")"):
                    raise NotationError.build(
                        self.tok.col,
                        "expected ')' to close {name}( at column {column}, found {found}",
                        name=name,
                        column=tok.col,
                        found=_describe(self.tok),
                    )
                self.advance()
                return self.function(name, arg, tok)
            if name in _UNITS:
                raise NotationError.build(
                    tok.col, "the unit '{unit}' must follow a number", unit=name
                )
            if name in KINDS:
                raise NotationError.build(
                    tok.col, "expected a number, found the block name {kind}", kind=name
                )
            hint = _suggest(name, _EXPR_NAMES)
            if hint:
                raise NotationError.build(
                    tok.col, "unknown name '{name}'; did you mean {hint}?", name=name, hint=hint
                )
            raise NotationError.build(
                tok.col,
                "unknown name '{name}'; numbers may use pi, π, sqrt, sin, cos, tan",
                name=name,
            )
        if tok.kind == "op" and tok.text == "(":
            self.advance()
            val = self.expression()
            if not self.at("op", ")"):
                raise NotationError.build(
                    self.tok.col,
                    "expected ')' to close the '(' at column {column}, found {found}",
                    column=tok.col,
                    found=_describe(self.tok),
                )
            self.advance()
            return val
        if tok.kind == "op" and tok.text == "°":
            raise NotationError.build(tok.col, "the unit '{unit}' must follow a number", unit="°")
        raise NotationError.build(tok.col, "expected a number, found {found}", found=_describe(tok))

    def function(self, name: str, arg: _Value, tok: _Tok) -> _Value:
        if name == "sqrt":
            if arg.unit:
                raise NotationError(tok.col, "sqrt of an angle with a unit")
            if arg.v < 0:
                raise NotationError.build(
                    tok.col,
                    "sqrt of a negative number ({number}) is not a real number (NaN)",
                    number=_short(arg.v),
                )
            return _Value(math.sqrt(arg.v), False, None)
        # sin, cos and tan read radians; an argument with a unit is already in radians.
        v = {"sin": math.sin, "cos": math.cos, "tan": math.tan}[name](arg.v)
        return _Value(self.finite(v, tok), False, None)

    def finite(self, v: float, tok: _Tok) -> float:
        if math.isnan(v):
            raise NotationError.build(
                tok.col, "the value at '{op}' is not a number (NaN)", op=tok.text
            )
        if math.isinf(v):
            raise NotationError.build(
                tok.col, "the value at '{op}' is too large (infinite)", op=tok.text
            )
        return v

    def argument(self) -> _Arg:
        start = self.tok
        self.pi_seen = False
        val = self.expression()
        text = self.text[start.col - 1 : self.last_end - 1].strip()
        return _Arg(val, text, start.col, self.pi_seen)

    def angle_value(self, arg: _Arg) -> float:
        if arg.value.unit or arg.mentions_pi or self.angle_unit == "rad":
            return arg.value.v
        return math.radians(arg.value.v)

    # -- blocks --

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
        if kind == "E":
            seq = self.euler_sequence(tok)
        if not self.at("op", ")") or kind == "E":
            while True:
                if self.at("op", ",") or self.at("op", ")"):
                    n = len(args) + 1 + (1 if kind == "E" else 0)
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
                n_args = len(args) + (1 if kind == "E" else 0)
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
                    else _t(
                        "{kind} at column {column} has {count} numbers",
                        kind=kind,
                        column=tok.col,
                        count=count,
                        numbers_cs=_cs_plural(count, "číslo", "čísla", "čísel"),
                    )
                )
            elif dim_ref[0] != block_dim:
                what = (
                    kind
                    if len(spec.dims) == 1
                    else _t(
                        "{kind} with {count} numbers",
                        kind=kind,
                        count=count,
                        numbers_cs=_cs_plural(count, "číslem", "čísly", "čísly"),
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

    def euler_sequence(self, kind_tok: _Tok) -> str:
        tok = self.tok
        if tok.kind != "name":
            raise NotationError.build(
                tok.col,
                "E needs an axis sequence such as ZYX first, "
                "for example E(ZYX, 30deg, 20deg, 10deg)",
            )
        seq = tok.text
        if seq not in SEQUENCES:
            hint = _suggest_sequence(seq)
            rule = _EULER_RULE
            if hint:
                raise NotationError.build(
                    tok.col,
                    "unknown Euler sequence '{seq}'; did you mean {hint}?" + rule,
                    seq=seq,
                    hint=hint,
                )
            raise NotationError.build(tok.col, "unknown Euler sequence '{seq}'" + rule, seq=seq)
        self.advance()
        if self.at("op", ")"):
            raise NotationError(self.tok.col, _arity_message(KINDS["E"], 0))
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


def _arity_message(spec: KindSpec, count: int) -> _Text:
    if spec.kind == "E":
        return _t(
            _E_ARITY + ("got {count} angle" if count == 1 else "got {count} angles"),
            count=count,
        )

    def noun(counts: tuple[int, ...]) -> tuple[str, str]:
        # English by the counts ("1 number", "1 or 3 numbers"), Czech by the last one.
        en = "number" if counts == (1,) else "numbers"
        return en, _cs_plural(max(counts), "číslo", "čísla", "čísel")

    if len(spec.dims) == 1:
        d = spec.dims[0]
        c = spec.counts(d)
        en, cs = noun(c)
        return _t(
            "{kind} takes {counts} {noun} ({dim}D only), got {count}",
            kind=spec.kind,
            counts=_Counts(c),
            noun=en,
            noun_cs=cs,
            dim=d,
            count=count,
        )
    # "T takes 2 numbers in 2D or 3 in 3D": the noun once reads better.
    (d1, d2) = spec.dims
    en, cs = noun(spec.counts(d1))
    return _t(
        "{kind} takes {counts1} {noun} in {dim1}D or {counts2} in {dim2}D, got {count}",
        kind=spec.kind,
        counts1=_Counts(spec.counts(d1)),
        noun=en,
        noun_cs=cs,
        dim1=d1,
        counts2=_Counts(spec.counts(d2)),
        dim2=d2,
        count=count,
    )


def _decimal_hint(message: _Text, fixes: list[str]) -> _Text:
    return _t(
        "{message} — in the notation the decimal point is '.', write {fix}",
        message=message,
        fix=_Choices(tuple(fixes)),
    )


def _declared(dim: int | None) -> _Text | str:
    return _t("the stack was declared {dim}D", dim=dim) if dim else ""


def _parse_stack(text: str, dim: int | None = None, angle_unit: str = "deg") -> Stack:
    """Parse stack text (written order) into a Stack (application order)."""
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


def _parse_block(text: str, dim: int | None = None, angle_unit: str = "deg") -> Block:
    """Parse exactly one block (``~`` and ``^-1`` allowed)."""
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


def _evaluate_expression(text: str, angle: bool = False, angle_unit: str = "deg") -> float:
    """The value of one parameter expression; for an angle, in radians."""
    p = _Parser(text, angle_unit)
    if p.at("end"):
        raise NotationError(p.tok.col, "expected a number, found nothing")
    arg = p.argument()
    if not p.at("end"):
        if p.at("op", "^"):
            raise NotationError(p.tok.col, "use ** for powers")
        message = _t("unexpected {found} after the expression", found=_describe(p.tok))
        after = p.toks[p.pos + 1]
        if (
            p.at("op", ",")
            and re.fullmatch(r"[+-]?\d+", arg.text)
            and after.kind == "num"
            and after.col == p.tok.end
            and re.fullmatch(r"\d+", after.text)
            and p.toks[p.pos + 2].kind == "end"
        ):
            # "1,5" typed into a parameter field: the Czech decimal comma.
            message = _decimal_hint(message, [f"{arg.text}.{after.text}"])
        raise NotationError(p.tok.col, message)
    if angle:
        return p.angle_value(arg)
    if arg.value.unit:
        raise NotationError(arg.value.unit_col, "a unit on a number that is not an angle")
    return arg.value.v


def _analyze_expr(text: str) -> _Arg | None:
    """Value, unit and pi-mention of an expression, or None when it does not parse alone."""
    try:
        p = _Parser(text, "rad")
        if p.at("end"):
            return None
        arg = p.argument()
        return arg if p.at("end") else None
    except NotationError:
        return None


# ---- blocks ---------------------------------------------------------------------------------


def _embed3(r: np.ndarray) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3] = r
    return m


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
            object.__setattr__(self, "_fwd", self._forward())
            object.__setattr__(self, "_mat", self._inverse() if self.inverted else self._fwd)
        except SingularMatrixError as e:
            raise NotationError.build(
                1, "{block} has no inverse: {reason}", block=self._plain(), reason=_Reason(e.reason)
            ) from None
        except TransformError as e:
            raise NotationError.build(
                1, "{block}: {error}", block=self._plain(), error=_Reason(str(e))
            ) from None

    # -- checks --

    @property
    def spec(self) -> KindSpec:
        return KINDS[self.kind]

    @property
    def names(self) -> tuple[str, ...]:
        """The parameter names of this block's signature."""
        return self.spec.signature(self.dim, len(self.params)) or ()

    def _problem(self) -> tuple[int | None, str] | None:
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
        if self.kind == "E":
            if self.seq not in SEQUENCES:
                return None, _t("unknown Euler sequence {seq}", seq=repr(self.seq))
        elif self.seq is not None:
            return None, _t("only E takes a sequence, not {kind}", kind=self.kind)
        if self.exprs is not None and len(self.exprs) != len(self.params):
            return None, _t(
                "{n} expressions for {m} parameters", n=len(self.exprs), m=len(self.params)
            )
        for i, (name, x) in enumerate(zip(self.names, self.params)):
            if not math.isfinite(x):
                template = (
                    "{name} of {kind} is not a number (NaN); give a finite number"
                    if math.isnan(x)
                    else "{name} of {kind} is infinite; give a finite number"
                )
                return i, _t(template, name=name, kind=self.kind)
        p = self.params
        if self.kind == "R" and self.dim == 3 and math.hypot(*p[1:4]) <= 1e-12:
            return 1, _t(
                "the rotation axis is the zero vector ({axis}); give a direction",
                axis=", ".join(_short(x) for x in p[1:4]),
            )
        if self.kind == "Q" and math.hypot(*p) <= 1e-12:
            return None, _t(
                "{block} is the zero quaternion, which is no rotation; give a nonzero (w, x, y, z)",
                block=self._plain(),
            )
        if self.inverted:
            if self.kind == "S" and any(x == 0 for x in p):
                template = (
                    "{block} has no inverse: a zero scale factor flattens the plane"
                    if self.dim == 2
                    else "{block} has no inverse: a zero scale factor flattens space"
                )
                return None, _t(template, block=self._plain())
            if self.kind == "Sh" and abs(1 - p[0] * p[1]) <= 1e-12:
                return None, _t(
                    "{block} has no inverse: shx·shy = 1, so the plane collapses onto a line",
                    block=self._plain(),
                )
        return None

    def _plain(self) -> str:
        """The block as written, without ~ and ^-1, for messages."""
        if self.exprs is not None and all(e is not None for e in self.exprs):
            args = list(self.exprs)
        else:
            args = [_short(x) for x in self.params]
        if self.seq is not None:
            args.insert(0, self.seq)
        return f"{self.kind}({', '.join(args)})"

    # -- matrices --

    def _forward(self) -> np.ndarray:
        k, p, d = self.kind, self.params, self.dim
        if k == "T":
            return matrices2d.translate2d(*p) if d == 2 else matrices3d.translate3d(*p)
        if k == "R":
            if d == 2:
                if len(p) == 1:
                    return matrices2d.rotate2d(p[0])
                return matrices2d.rotate2d_about(p[0], p[1], p[2])
            point = p[4:7] if len(p) == 7 else (0.0, 0.0, 0.0)
            return matrices3d.rotate_axis(p[0], p[1:4], point)
        if k == "S":
            if d == 2:
                return matrices2d.scale2d(p[0], p[0]) if len(p) == 1 else matrices2d.scale2d(*p)
            return matrices3d.scale3d(*p)
        if k == "Sh":
            return matrices2d.shear2d(*p)
        if k == "Ref":
            return matrices2d.reflect2d(p[0])
        if k == "M":
            if d == 2:
                return matrices2d.affine2d(*p)
            return np.vstack([np.array(p, dtype=float).reshape(3, 4), [0.0, 0.0, 0.0, 1.0]])
        if k in ("Rx", "Ry", "Rz"):
            fn = {"Rx": matrices3d.rotate_x, "Ry": matrices3d.rotate_y, "Rz": matrices3d.rotate_z}
            return fn[k](p[0])
        if k in ("ShX", "ShY", "ShZ"):
            fn = {"ShX": matrices3d.shear_x, "ShY": matrices3d.shear_y, "ShZ": matrices3d.shear_z}
            return fn[k](*p)
        if k == "Q":
            return quaternion.to_matrix4(quaternion.normalize(np.array(p)))
        if k == "E":
            return _embed3(euler.euler_to_matrix(self.seq, np.array(p)))
        raise AssertionError(k)

    def _inverse(self) -> np.ndarray:
        k, p, d = self.kind, self.params, self.dim
        # Closed forms where they exist: exact, and they never go through a numeric inverse.
        if k == "T":
            return Block(k, tuple(-x for x in p), d)._fwd
        if k in ("R", "Rx", "Ry", "Rz"):
            return Block(k, (-p[0], *p[1:]), d)._fwd
        if k == "S":
            if any(x == 0 for x in p):
                space = "the plane" if d == 2 else "space"
                raise SingularMatrixError(f"a zero scale factor flattens {space}")
            return Block(k, tuple(1.0 / x for x in p), d)._fwd
        if k == "Ref":
            return self._fwd.copy()
        if k in ("ShX", "ShY", "ShZ"):
            # A shear that changes one coordinate only is undone by the opposite shear.
            return Block(k, tuple(-x for x in p), d)._fwd
        if k in ("Q", "E"):
            return self._fwd.T.copy()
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

    def _label_args(self, degree: str) -> list[str]:
        args = [
            _short(math.degrees(x)) + degree if is_angle else _short(x)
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
        name = _LATEX_NAMES[self.kind]
        if self.seq is not None:
            name = f"{name}_{{{self.seq}}}"
        args = self._label_args(r"^\circ")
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
        return self.kind in ("T", "R", "Rx", "Ry", "Rz", "Sh", "ShX", "ShY", "ShZ", "E")

    def interpolated(self, t: float) -> Block:
        """The block a fraction ``t`` of the way from the identity (t=0) to itself (t=1).

        Angles turn and translations slide (values times t), scale factors grow from 1,
        shear factors from 0, a quaternion slerps from the identity; M and Ref lerp the
        matrix from the identity. Inverted blocks whose path would pass through a singular
        matrix (a negative scale, a shear with shx·shy > 1) interpolate their inverse instead,
        so every intermediate block is valid.
        """
        t = float(t)
        if t == 1:
            return self
        k, p = self.kind, self.params
        keep = {"dim": self.dim, "inverted": self.inverted, "enabled": self.enabled}
        if k == "T" or k == "ShX" or k == "ShY" or k == "ShZ":
            return Block(k, tuple(t * x for x in p), **keep)
        if k in ("R", "Rx", "Ry", "Rz"):
            return Block(k, (t * p[0], *p[1:]), **keep)
        if k == "E":
            return Block(k, tuple(t * x for x in p), seq=self.seq, **keep)
        if k == "S":
            if self.inverted and any(x < 0 for x in p):
                keep["inverted"] = False
                return Block(k, tuple(1 + t * (1 / x - 1) for x in p), **keep)
            return Block(k, tuple(1 + t * (x - 1) for x in p), **keep)
        if k == "Sh" and not (self.inverted and p[0] * p[1] > 1):
            return Block(k, tuple(t * x for x in p), **keep)
        if k == "Q":
            q = quaternion.normalize(np.array(p))
            qt = quaternion.slerp(quaternion.identity(), q, t)
            return Block(k, tuple(float(x) for x in qt), **keep)
        # M, Ref and the inverted shear that would cross a singular matrix.
        m = np.eye(self.dim + 1) + t * (self._mat - np.eye(self.dim + 1))
        values = m[: self.dim].ravel()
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


def _too_deep(text: str) -> NotationError:
    return NotationError(1, "the expression is nested too deeply to read; simplify it")


def parse_stack(text: str, dim: int | None = None, angle_unit: str = "deg") -> Stack:
    """Parse the notation into a Stack (see DESIGN.md, "The stack notation")."""
    try:
        return _parse_stack(text, dim, angle_unit)
    except RecursionError:
        # Thousands of nested brackets or signs exhaust Python's stack in the recursive
        # descent; that is bad input like any other, not a crash.
        raise _too_deep(text) from None


def parse_block(text: str, dim: int | None = None, angle_unit: str = "deg") -> Block:
    try:
        return _parse_block(text, dim, angle_unit)
    except RecursionError:
        raise _too_deep(text) from None


def evaluate_expression(text: str, angle: bool = False, angle_unit: str = "deg") -> float:
    try:
        return _evaluate_expression(text, angle, angle_unit)
    except RecursionError:
        raise _too_deep(text) from None
