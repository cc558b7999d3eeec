"""Strict reading of a lesson file's values, in the manner of npe2's manifests.

A :class:`Reader` collects every problem of one file, so an author fixes them in one pass;
each message names the file, the step and the key path and says how to fix the entry. Lesson
kinds use the same reader for their own keys.
"""

from __future__ import annotations

import difflib
import math
import re
import tomllib
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from state.lessons.model import LANGUAGE_NAMES, LANGUAGES, LessonError, LocalizedText
from state.notation import NotationError, evaluate_expression


class Invalid(Exception):
    """A value was reported as bad; the caller skips what depends on it."""


class Reader:
    """Collects every problem of one file, so an author fixes them in one pass."""

    def __init__(self, file: str) -> None:
        self.file = file
        self.errors: list[LessonError] = []

    def error(self, step: int | None, key: str | None, message: str) -> Invalid:
        self.errors.append(LessonError(self.file, step, key, message))
        return Invalid()

    def keys(
        self,
        table: Mapping[str, Any],
        allowed: Sequence[str],
        required: Sequence[str],
        step: int | None,
        prefix: str,
        what: str,
    ) -> None:
        for key in table:
            if key not in allowed:
                self.error(step, join_key(prefix, key), unknown_key(key, allowed, what))
        for key in required:
            if key not in table:
                self.error(
                    step,
                    join_key(prefix, key),
                    f"missing required key `{key}` in {what}; add it (lessons/README.md "
                    "describes every key)",
                )

    def table(self, value, step, key, what, example) -> dict:
        if not isinstance(value, dict):
            raise self.error(
                step, key, f"must be a table ({what}), got {type_name(value)}; write {example}"
            )
        return value

    def localized(self, value, step, key, what) -> LocalizedText:
        example = f'[{join_key("steps" if step else "", key)}] with cs = "…" and en = "…"'
        table = self.table(value, step, key, f"{what} in Czech and English", example)
        ok = True
        for k in table:
            if k not in LANGUAGES:
                ok = False
                self.error(step, join_key(key, k), unknown_key(k, LANGUAGES, f"the {what}"))
        texts = {}
        for lang in LANGUAGES:
            text = table.get(lang)
            if text is None:
                ok = False
                self.error(
                    step,
                    join_key(key, lang),
                    f'missing {LANGUAGE_NAMES[lang]} text: add `{lang} = "…"`; every text '
                    "ships in Czech and English",
                )
            elif not isinstance(text, str):
                ok = False
                self.error(
                    step, join_key(key, lang), f"must be a string (the text), got {type_name(text)}"
                )
            elif not text.strip():
                ok = False
                self.error(
                    step,
                    join_key(key, lang),
                    f"the {LANGUAGE_NAMES[lang]} text is empty; write the {what}",
                )
            else:
                texts[lang] = text.strip()
        if not ok:
            raise Invalid()
        return LocalizedText(cs=texts["cs"], en=texts["en"])

    def integer(self, value, step, key, hint, minimum=None, maximum=None) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.error(step, key, f"must be an integer ({hint}), got {type_name(value)}")
        if (minimum is not None and value < minimum) or (maximum is not None and value > maximum):
            if maximum is None:
                bounds = f"at least {minimum}"
            else:
                bounds = f"from {minimum} to {maximum}"
            raise self.error(step, key, f"must be {bounds} ({hint}), got {value}")
        return value

    def string(self, value, step, key, hint) -> str:
        if not isinstance(value, str):
            raise self.error(step, key, f"must be a string ({hint}), got {type_name(value)}")
        return value

    def choice(self, value, step, key, choices) -> str:
        options = " or ".join(f'"{c}"' for c in choices)
        if not isinstance(value, str):
            raise self.error(step, key, f"must be one of {options}, got {type_name(value)}")
        if value not in choices:
            raise self.error(step, key, unknown_value(value, choices))
        return value

    def boolean(self, value, step, key) -> bool:
        if not isinstance(value, bool):
            raise self.error(
                step, key, f"must be true or false (no quotes), got {type_name(value)}"
            )
        return value

    def number(self, value, step, key, hint) -> float:
        """A number, or a string with a safe expression such as "sqrt(3)/2" or "cos(30deg)"."""
        if isinstance(value, bool):
            raise self.error(step, key, f"must be a number ({hint}), got a boolean")
        if isinstance(value, (int, float)):
            x = float(value)
        elif isinstance(value, str):
            try:
                x = evaluate_expression(value, angle=False)
            except NotationError as e:
                raise self.error(
                    step, key, f"the expression {value!r} is not valid: {e.localized('en')}; {hint}"
                ) from None
        else:
            raise self.error(step, key, f"must be a number ({hint}), got {type_name(value)}")
        if not math.isfinite(x):
            raise self.error(step, key, f"must be a finite number ({hint}), got {value!r}")
        return x

    def coords(self, value, step, key, dim, what) -> tuple[float, ...]:
        example = "[3, 2]" if dim == 2 else "[3, 2, 1]"
        if not isinstance(value, list):
            raise self.error(
                step,
                key,
                f"must be {what} as an array of {dim} numbers like {example}, "
                f"got {type_name(value)}",
            )
        if len(value) != dim:
            raise self.error(
                step,
                key,
                f"must have {dim} coordinates ({what} in this {dim}D lab, like {example}), "
                f"got {len(value)}",
            )
        ok, out = True, []
        for i, v in enumerate(value, 1):
            try:
                out.append(self.number(v, step, f"{key}[{i}]", f"a coordinate of {what}"))
            except Invalid:
                ok = False
        if not ok:
            raise Invalid()
        return tuple(out)

    def coord_list(self, value, step, key, dim, what, allow_empty=False):
        example = "[[0, 0], [2, 0], [0, 2]]" if dim == 2 else "[[0, 0, 0], [1, 0, 0]]"
        if not isinstance(value, list) or (value and not all(isinstance(v, list) for v in value)):
            raise self.error(
                step,
                key,
                f"must be an array of {what}, each an array of {dim} numbers, like {example}; "
                f"got {type_name(value)}",
            )
        if not value and not allow_empty:
            raise self.error(step, key, f"is empty; give at least one of the {what}")
        ok, out = True, []
        for i, v in enumerate(value, 1):
            try:
                out.append(self.coords(v, step, f"{key}[{i}]", dim, f"one of the {what}"))
            except Invalid:
                ok = False
        if not ok:
            raise Invalid()
        return tuple(out)

    def panels(self, value, step, key, names: Sequence[str]) -> tuple[str, ...]:
        """A list of the lab's panel names, each once."""
        if not isinstance(value, list):
            example = ", ".join(f'"{n}"' for n in names[:2])
            raise self.error(
                step, key, f"must be an array such as [{example}], got {type_name(value)}"
            )
        out, ok = [], True
        for i, p in enumerate(value, 1):
            try:
                name = self.choice(p, step, f"{key}[{i}]", tuple(names))
            except Invalid:
                ok = False
                continue
            if name in out:
                ok = False
                self.error(step, f"{key}[{i}]", f'"{name}" is listed twice; list each panel once')
            out.append(name)
        if not ok:
            raise Invalid()
        return tuple(out)


def join_key(prefix: str | None, key: str) -> str:
    return f"{prefix}.{key}" if prefix else key


def type_name(value) -> str:
    if isinstance(value, bool):
        return f"a boolean ({str(value).lower()})"
    if isinstance(value, int):
        return f"an integer ({value})"
    if isinstance(value, float):
        return f"a number ({value})"
    if isinstance(value, str):
        shown = value if len(value) <= 30 else value[:27] + "…"
        return f'a string ("{shown}")'
    if isinstance(value, list):
        return "an array"
    if isinstance(value, dict):
        return "a table"
    return f"a {type(value).__name__}"


def unknown_key(key: str, allowed: Sequence[str], what: str) -> str:
    close = difflib.get_close_matches(key, allowed, n=1, cutoff=0.6)
    hint = f"did you mean `{close[0]}`? " if close else ""
    known = ", ".join(f"`{k}`" for k in allowed)
    return f"unknown key `{key}` in {what}; {hint}the keys allowed here are {known}"


def unknown_value(value: str, choices: Sequence[str]) -> str:
    close = difflib.get_close_matches(value, choices, n=1, cutoff=0.6)
    hint = f'did you mean "{close[0]}"? ' if close else ""
    options = ", ".join(f'"{c}"' for c in choices)
    return f'unknown value "{value}"; {hint}use one of {options}'


TOML_POS_RE = re.compile(r"\s*\(at line (\d+), column (\d+)\)\s*$")
TOML_END_RE = re.compile(r"\s*\(at end of document\)\s*$")


def read_toml(path: Path, reader: Reader) -> dict | None:
    try:
        raw = path.read_bytes()
    except OSError as e:
        reader.error(None, None, f"cannot read the file: {e.strerror or e}")
        return None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        reader.error(None, None, f"not UTF-8 text (byte {e.start}); save the file as UTF-8")
        return None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        msg = str(e)
        line = column = None
        m = TOML_POS_RE.search(msg)
        if m:
            line, column = int(m.group(1)), int(m.group(2))
            msg = msg[: m.start()]
        else:
            end = TOML_END_RE.search(msg)
            if end:
                msg = msg[: end.start()] + " at the end of the file"
        reader.errors.append(
            LessonError(
                reader.file,
                None,
                None,
                f'TOML syntax error: {msg}; fix the TOML there (text needs "quotes", '
                "each step starts with [[steps]])",
                line=line,
                column=column,
            )
        )
        return None
