"""Czech and English for the whole UI, without Qt.

Source strings are English. Each module registers its own Czech strings with
``register`` next to the code that shows them, so that no single catalogue
file is edited by everyone; ``tr`` looks them up for the current language.
A missing Czech string falls back to English rather than failing: a half
translated label is better than a crash in front of a class.
"""

from __future__ import annotations

import locale
import os

LANGUAGES = ("cs", "en")
_catalog: dict[str, str] = {}
_lang = "en"


def register(cs: dict[str, str]) -> None:
    _catalog.update(cs)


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


def tr(text: str, /, **fields) -> str:
    out = _catalog.get(text, text) if _lang == "cs" else text
    return out.format(**fields) if fields else out


def pick(texts: dict[str, str] | None, lang: str | None = None) -> str:
    """The text for the current language from a {"cs": ..., "en": ...} table."""
    if not texts:
        return ""
    lang = lang or _lang
    return texts.get(lang) or texts.get("en") or next(iter(texts.values()))
