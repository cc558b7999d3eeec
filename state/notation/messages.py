"""Notation errors and their words: English templates, the Czech of each, and the parts of a
message that are put into words per language (counts, alternatives, transforms/' reasons).

Every message is an English literal template with named fields (``_t(template, **fields)``),
so a later extraction of UI strings finds them; the Czech is registered with
``state.i18n.register`` by ``register_messages`` (this module's own below; a kind's
messages come with its entry, see ``registry.KindSpec.messages``).
"""

from __future__ import annotations

import difflib
from typing import NamedTuple

from state import i18n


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
    know the sentence. state.analysis_i18n registers itself when it is imported.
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


def register_messages(cs: dict[str, str]) -> None:
    """Add English template -> Czech pairs for notation errors (and register them with i18n)."""
    _CS.update(cs)
    i18n.register(cs)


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


def _decimal_hint(message: _Text, fixes: list[str]) -> _Text:
    return _t(
        "{message} — in the notation the decimal point is '.', write {fix}",
        message=message,
        fix=_Choices(tuple(fixes)),
    )


_EULER_RULE = (
    " (three axes from X, Y, Z, no axis twice in a row: upper case intrinsic, lower case extrinsic)"
)
_EULER_RULE_CS = (
    " (tři osy z X, Y, Z, žádná dvakrát za sebou: velká písmena pro vnitřní, malá pro vnější"
    " otočení)"
)

# Every message of the parser and of the generic Block and Stack checks, English template ->
# Czech. The checks of one kind (a zero axis, a zero quaternion) come with its entry.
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
    "{kind} needs an axis sequence such as ZYX first, for example {example}": "{kind} "
    "potřebuje na prvním místě posloupnost os, třeba ZYX, například {example}",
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
    "{kind} takes an axis sequence and {counts} {noun}, for example {example}; got {count} "
    "angle": "{kind} potřebuje posloupnost os a {counts} {noun_cs}, například {example}; "
    "zadáno úhlů: {count}",
    "{kind} takes an axis sequence and {counts} {noun}, for example {example}; got {count} "
    "angles": "{kind} potřebuje posloupnost os a {counts} {noun_cs}, například {example}; "
    "zadáno úhlů: {count}",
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
    "only {kinds} takes a sequence, not {kind}": "posloupnost os má jen {kinds}, ne {kind}",
    "{n} expressions for {m} parameters": "počet výrazů ({n}) nesouhlasí s počtem parametrů ({m})",
    "{name} of {kind} is not a number (NaN); give a finite number": "{name} bloku {kind} není "
    "číslo (NaN); zadejte konečné číslo",
    "{name} of {kind} is infinite; give a finite number": "{name} bloku {kind} je nekonečno; "
    "zadejte konečné číslo",
    "{block} has no inverse: {reason}": "{block} nemá inverzi: {reason}",
    "{block}: {error}": "{block}: {error}",
    "a stack is 2D or 3D, not {dim}": "zásobník je 2D nebo 3D, ne {dim}",
    "{block} is a {dim}D block but the stack is {stack_dim}D": "{block} je {dim}D blok, ale "
    "zásobník je {stack_dim}D",
    "the expression is nested too deeply to read; simplify it": "výraz je vnořený příliš "
    "hluboko; zjednodušte ho",
}
i18n.register(_CS)
