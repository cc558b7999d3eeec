"""Czech and English for the whole UI, without Qt.

Source strings are English literals in the code; their Czech is a gettext catalogue,
``state/locale/cs/LC_MESSAGES/transformlab.po`` (docs/translations.md says how to edit it).
The app reads the compiled ``transformlab.mo`` next to it with the standard library, once,
the first time a Czech text is asked for: Babel, which reads the ``.po`` itself, takes longer
to import than the whole catalogue takes to load from the ``.mo``, so it is used only when
the ``.mo`` is missing (and by ``tools/translations.py``, which compiles it).

- ``tr(msgid, **fields)``: the text in the interface language, ``{field}`` filled in;
- ``tr_n(singular, plural, n, **fields)``: the form for the count ``n`` (Czech has three:
  for 1, for 2-4, for 0 and 5+); ``n`` is a field too;
- ``tr_ctx(context, msgid, **fields)``: where one English text needs two Czech ones (the
  button "Reset step" says what it does, the undo label of that name what was done);
- ``tr_lang``, ``tr_n_lang``, ``tr_ctx_lang``: the same in a given language, for texts that
  are needed in both at once (a check result is shown in the lesson's language);
- ``N_(msgid)``, ``NC_(context, msgid)``: mark a literal that is translated later, where it
  is shown.

Always pass a literal (never an f-string) as the msgid: tests/test_translations.py extracts
them from the code and fails on one without exactly one Czech entry. A text missing from the
catalogue falls back to English rather than failing: a half translated label is better than a
crash in front of a class.
"""

from __future__ import annotations

import gettext
import io
import locale
import os
import warnings
from pathlib import Path

LANGUAGES = ("cs", "en")
DOMAIN = "transformlab"
LOCALE_DIR = Path(__file__).with_name("locale")

_lang = "en"
_catalogues: dict[str, gettext.NullTranslations] = {}
# Texts looked up in Czech and not found, for developers (``missing()``).
_missing: set[tuple[str | None, str]] = set()
# Deprecated: what ``register`` was given (modules written before the catalogue).
_registered: dict[str, str] = {}


def set_language(lang: str) -> None:
    global _lang
    if lang not in LANGUAGES:
        raise ValueError(f"unknown language {lang!r}; use one of {', '.join(LANGUAGES)}")
    _lang = lang


def language() -> str:
    return _lang


def system_language() -> str:
    """cs when the user's locale is Czech (or Slovak, who read Czech), else en."""
    for var in ("LC_ALL", "LC_MESSAGES", "LANG", "LANGUAGE"):
        value = os.environ.get(var, "")
        if value:
            return "cs" if value.lower().startswith(("cs", "sk")) else "en"
    try:
        loc = locale.getlocale()[0] or ""
    except ValueError:
        loc = ""
    return "cs" if loc.lower().startswith(("cs", "sk")) else "en"


def catalogue_path(lang: str, suffix: str = ".po") -> Path:
    return LOCALE_DIR / lang / "LC_MESSAGES" / f"{DOMAIN}{suffix}"


class _Fallback(gettext.NullTranslations):
    """What a catalogue answers for a text it lacks: the deprecated ``register`` table, else
    the English text itself; either way the miss is remembered."""

    def gettext(self, message):
        _missing.add((None, message))
        return _registered.get(message, message)

    def ngettext(self, msgid1, msgid2, n):
        _missing.add((None, msgid1))
        return _registered.get(msgid1 if n == 1 else msgid2, msgid1 if n == 1 else msgid2)

    def pgettext(self, context, message):
        _missing.add((context, message))
        return _registered.get(message, message)

    def npgettext(self, context, msgid1, msgid2, n):
        _missing.add((context, msgid1))
        return self.ngettext(msgid1, msgid2, n)


def _read(lang: str) -> gettext.NullTranslations:
    mo = catalogue_path(lang, ".mo")
    try:
        with open(mo, "rb") as fp:
            return gettext.GNUTranslations(fp)
    except FileNotFoundError:
        pass
    po = catalogue_path(lang, ".po")
    if not po.exists():
        return gettext.NullTranslations()
    # A checkout whose .mo was not compiled (tools/translations.py compile writes it).
    from babel.messages.mofile import write_mo
    from babel.messages.pofile import read_po

    with open(po, "rb") as fp:
        catalog = read_po(fp, locale=lang, domain=DOMAIN)
    buf = io.BytesIO()
    write_mo(buf, catalog)
    buf.seek(0)
    return gettext.GNUTranslations(buf)


def catalogue(lang: str) -> gettext.NullTranslations:
    """The loaded catalogue of ``lang`` (read on first use, then kept)."""
    found = _catalogues.get(lang)
    if found is None:
        found = _read(lang)
        found.add_fallback(_Fallback())
        _catalogues[lang] = found
    return found


def _fill(text: str, fields: dict) -> str:
    return text.format(**fields) if fields else text


def tr_lang(lang: str, msgid: str, /, **fields) -> str:
    if lang == "en":
        return _fill(msgid, fields)
    return _fill(catalogue(lang).gettext(msgid), fields)


def tr_n_lang(lang: str, singular: str, plural: str, n: int, /, **fields) -> str:
    fields.setdefault("n", n)
    if lang == "en":
        return (singular if n == 1 else plural).format(**fields)
    return catalogue(lang).ngettext(singular, plural, n).format(**fields)


def tr_ctx_lang(lang: str, context: str, msgid: str, /, **fields) -> str:
    if lang == "en":
        return _fill(msgid, fields)
    return _fill(catalogue(lang).pgettext(context, msgid), fields)


def tr(msgid: str, /, **fields) -> str:
    """``msgid`` (an English literal) in the interface language, with ``fields`` filled in."""
    return tr_lang(_lang, msgid, **fields)


def tr_n(singular: str, plural: str, n: int, /, **fields) -> str:
    """The form of ``singular``/``plural`` for the count ``n``, which is also the field n."""
    return tr_n_lang(_lang, singular, plural, n, **fields)


def tr_ctx(context: str, msgid: str, /, **fields) -> str:
    """``msgid`` as translated in ``context`` (gettext's msgctxt)."""
    return tr_ctx_lang(_lang, context, msgid, **fields)


def localize(value, lang: str | None = None) -> str:
    """A message kept as an English template with fields, in ``lang`` (the interface
    language by default).

    ``value`` may have ``localized(lang)`` (notation messages), or ``template`` and
    ``fields`` (``transforms.errors.Reason``: its template is a msgid, its fields are
    localized in turn); a tuple is its parts one after another; anything else is printed as
    it is.
    """
    return str(localized_field(value, lang or _lang))


def localized_field(value, lang: str):
    """``value`` as a field of a message in ``lang``: a message in words (see ``localize``),
    anything else unchanged (so that ``{x:.2f}`` still gets a number)."""
    if hasattr(value, "localized"):
        return value.localized(lang)
    template = getattr(value, "template", None)
    fields = getattr(value, "fields", None)
    if isinstance(template, str) and isinstance(fields, dict):
        return tr_lang(lang, template, **{k: localized_field(v, lang) for k, v in fields.items()})
    if isinstance(value, tuple):
        return "".join(str(localized_field(v, lang)) for v in value)
    return value


def N_(msgid: str, /) -> str:  # noqa: N802 - gettext's name for it
    """Marks a literal for the catalogue where it is defined; ``tr`` translates it where it is
    shown (palette entries, undo labels kept as data)."""
    return msgid


def NC_(context: str, msgid: str, /) -> str:  # noqa: N802 - as N_
    """Marks a literal of a context (``tr_ctx`` translates it where it is shown)."""
    return msgid


def missing() -> list[tuple[str | None, str]]:
    """(context, msgid) of every text looked up in another language and not found."""
    return sorted(_missing, key=lambda k: (k[0] or "", k[1]))


def register(cs: dict[str, str]) -> None:
    """Deprecated: put the Czech into the catalogue instead (docs/translations.md).

    Kept so that modules written before the catalogue still show their Czech; the
    catalogue wins where both have a text, and tests/test_translations.py lists every caller.
    """
    deprecated_czech(cs, stacklevel=3)


def deprecated_czech(cs: dict[str, str], stacklevel: int = 2) -> None:
    """Czech handed over in the code (``register``, a kind's ``messages``): shown, with a
    warning to move it into the catalogue."""
    warnings.warn(
        "state.i18n.register is deprecated: put the Czech into the catalogue, "
        "state/locale/cs/LC_MESSAGES/transformlab.po (docs/translations.md)",
        DeprecationWarning,
        stacklevel=stacklevel,
    )
    _registered.update(cs)


def pick(texts: dict[str, str] | None, lang: str | None = None) -> str:
    """The text for the current language from a {"cs": ..., "en": ...} table."""
    if not texts:
        return ""
    lang = lang or _lang
    return texts.get(lang) or texts.get("en") or next(iter(texts.values()))
