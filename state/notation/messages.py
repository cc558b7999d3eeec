"""Notation errors and their words: English templates with fields, put into words per
language (counts, alternatives, transforms/' reasons) when they are shown.

Every message is an English literal template with named fields (``_t(template, **fields)``,
``_tn(singular, plural, n, **fields)`` for a count, ``NotationError.build``); its Czech is in
the translation catalogue (docs/translations.md), where tests/test_translations.py finds each
template by reading the code.
"""

from __future__ import annotations

import difflib
from typing import NamedTuple

from state import i18n


class _Text(NamedTuple):
    """A message as an English template and its fields, put into words in either language.

    A field may itself be a ``_Text`` (or anything ``i18n.localize`` words: a
    ``transforms.errors.Reason``, anything with ``localized(lang)``), so nested parts such
    as "the end of the text" are translated too; other fields print as they are. With a
    ``plural``, ``template`` is the singular and the count ``n`` picks the form.
    """

    template: str
    fields: tuple[tuple[str, object], ...] = ()
    plural: str | None = None
    n: int | None = None

    def localized(self, lang: str = "en") -> str:
        fields = {k: i18n.localize(v, lang) for k, v in self.fields}
        if self.plural is not None:
            return i18n.tr_n_lang(lang, self.template, self.plural, self.n, **fields)
        return i18n.tr_lang(lang, self.template, **fields)


def _t(template: str, /, **fields) -> _Text:
    return _Text(template, tuple(fields.items()))


def _tn(singular: str, plural: str, n: int, /, **fields) -> _Text:
    return _Text(singular, tuple(fields.items()), plural, n)


def _or(items: list[str], lang: str) -> str:
    """ "1.5 or 5.2", "1, 2 or 3" in ``lang``."""
    return i18n.tr_lang(lang, "{items} or {last}", items=", ".join(items[:-1]), last=items[-1])


class _Counts(NamedTuple):
    """Allowed argument counts, "1, 2 or 3" / "1, 2 nebo 3"."""

    counts: tuple[int, ...]

    def localized(self, lang: str = "en") -> str:
        counts = [str(c) for c in sorted(self.counts)]
        return counts[0] if len(counts) == 1 else _or(counts, lang)


class _Choices(NamedTuple):
    """Alternatives, "1.5 or 5.2" / "1.5 nebo 5.2"."""

    items: tuple[str, ...]

    def localized(self, lang: str = "en") -> str:
        out = self.items[0]
        for item in self.items[1:]:
            out = _or([out, item], lang)
        return out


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
        """An error from an English template (a literal: the catalogue has its Czech)."""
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
        if lang == "en":
            return f"column {self.column}: {self.message}"
        return i18n.tr_lang(
            lang,
            "column {column}: {message}",
            column=self.column,
            message=self.text.localized(lang),
        )

    def __str__(self) -> str:
        return self.localized()

    def __reduce__(self):
        return (type(self), (self.column, self.message, self.param_index, self.text))


def register_messages(cs: dict[str, str]) -> None:
    """Deprecated (a kind's ``messages``): the Czech belongs in the catalogue."""
    if cs:
        i18n.deprecated_czech(cs, stacklevel=4)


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
