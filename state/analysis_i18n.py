"""Czech for the reasons ``transforms.analysis`` gives (no inverse, no decomposition).

transforms/ is the bottom layer: it knows no languages and words its reasons in English with
f-strings, for the command line and the tests. This module reads those sentences back with a
table of regular expressions (named groups for the parts that vary) and words them in Czech.
Parts that are sentences of their own (the cause, the collapse, the row relations) are
translated by their own tables. Anything the tables do not know comes back in English,
whole: a correct English sentence is better than a half-translated one.

Keep the tables in step with ``transforms/analysis.py`` (``_singular_reason``, ``_collapse``,
``_combo``, ``_finite_inverse``, ``_check_decomposable``, ``_check_finite_decomposition``);
tests/widgets/test_analysis_i18n.py feeds real ``analyze()`` output through them.

Importing this module also registers :func:`translate` with ``state.notation``, so a block
that has no inverse ("M(1, 2, 2, 4, 0, 0) has no inverse: det = 0: ...") explains it in Czech.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from typing import NamedTuple

from state import notation

__all__ = ["translate"]

# A number as transforms.matrices2d._fmt prints it: "2", "0.5", "−0.333" (a real minus).
_NUM = r"[−-]?\d+(?:\.\d+)?"


class _Rule(NamedTuple):
    pattern: re.Pattern[str]
    cs: str
    # Named groups that are translated further; the other groups are copied as they are.
    # A converter returns None for text it does not know, and then the rule does not apply.
    parts: dict[str, Callable[[str], str | None]]


def _rule(pattern: str, cs: str, **parts: Callable[[str], str | None]) -> _Rule:
    return _Rule(re.compile(pattern), cs, parts)


def _apply(rules: list[_Rule], text: str) -> str | None:
    for rule in rules:
        m = rule.pattern.fullmatch(text)
        if m is None:
            continue
        values = {}
        for name, value in m.groupdict().items():
            convert = rule.parts.get(name)
            if convert is not None:
                value = convert(value)
                if value is None:
                    break
            values[name] = value
        else:
            return rule.cs.format(**values)
    return None


def _table(rules: list[_Rule]) -> Callable[[str], str | None]:
    return lambda text: _apply(rules, text)


# ---- the plane collapses onto a line -------------------------------------------------------

# Czech puts the reflexive "se" second in the clause, so the collapse is worded without it
# and the sentence around it supplies "takže se": "takže se rovina zploští do přímky".
_WHERE = {"the plane": "rovina", "space": "prostor"}
_INTO = {"a single point": "do jediného bodu", "a line": "do přímky", "a plane": "do roviny"}
_ONTO = {"a single point": "na jediný bod", "a line": "na přímku", "a plane": "na rovinu"}
_PLACES = "a single point|a line|a plane"

_COLLAPSE = [
    _rule(
        rf"(?P<where>the plane|space) collapses onto (?P<onto>{_PLACES})",
        "{where} zploští {onto}",
        where=_WHERE.get,
        onto=_INTO.get,
    ),
    _rule(
        rf"(?P<where>the plane|space) is projected onto (?P<onto>{_PLACES})",
        "{where} promítne {onto}",
        where=_WHERE.get,
        onto=_ONTO.get,
    ),
]

# ---- row relations: "row 1 = 2·row 0", "row 1 = −row 0 + row 2", "row 2 = 0" -----------------

_TERM = rf"(?:{_NUM}·)?row \d+"
_RELATION = re.compile(rf"row \d+ = (?:0|−?{_TERM}(?: [+−] {_TERM})*)")


def _relations(text: str) -> str | None:
    """One relation, or several joined by " and " (the rows that are multiples of row 0)."""
    parts = text.split(" and ")
    if not all(_RELATION.fullmatch(p) for p in parts):
        return None
    return " a ".join(re.sub(r"\brow (\d+)", r"řádek \1", p) for p in parts)


def _scale_names(text: str) -> str | None:
    return text if re.fullmatch(r"s[xyz](?:, s[xyz])*", text) else None


# ---- why det = 0 -----------------------------------------------------------------------------

_CAUSE = [
    _rule(r"every entry is 0", "všechny prvky jsou 0"),
    _rule(r"the scale factor (?P<name>s[xyz]) is 0", "faktor měřítka {name} je 0"),
    _rule(
        r"the scale factors (?P<names>.+) and (?P<last>s[xyz]) are 0",
        "faktory měřítka {names} a {last} jsou 0",
        names=_scale_names,
    ),
    _rule(
        rf"the shear factors satisfy shx\*shy = 1 \((?P<a>{_NUM}) × (?P<b>{_NUM}) = 1\)",
        "faktory zkosení splňují shx*shy = 1 ({a} × {b} = 1)",
    ),
    _rule(
        r"the last row is all zeros \(every point gets w = 0\)",
        "poslední řádek je celý nulový (každý bod dostane w = 0)",
    ),
    _rule(
        r"row (?P<i>\d+) is all zeros \(every point gets the same (?P<axis>[xyz])\)",
        "řádek {i} je celý nulový (všechny body dostanou stejnou souřadnici {axis})",
    ),
    _rule(r"row (?P<i>\d+) is all zeros", "řádek {i} je celý nulový"),
    _rule(
        r"column (?P<j>\d+) is all zeros \(the (?P<axis>[xyz]) direction is squashed to "
        r"nothing\)",
        "sloupec {j} je celý nulový (směr {axis} se smrskne na nic)",
    ),
    _rule(
        r"the rows are multiples of each other \((?P<rows>.+)\)",
        "řádky jsou navzájem svými násobky ({rows})",
        rows=_relations,
    ),
    _rule(
        r"the rows are dependent \((?P<relation>.+)\)",
        "řádky jsou lineárně závislé ({relation})",
        relation=_relations,
    ),
]

_SINGULAR = [
    _rule(
        r"det = 0: (?P<cause>.+), so (?P<collapse>(?:the plane|space) [a-z ]+)",
        "det = 0: {cause}, takže se {collapse}",
        cause=_table(_CAUSE),
        collapse=_table(_COLLAPSE),
    ),
]

_FLOATS = "čísla s pohyblivou řádovou čárkou"

_REASONS = [
    *_SINGULAR,
    _rule(
        r"the matrix is invertible in principle, but its entries are so tiny that the inverse "
        r"is too large for floating-point numbers",
        "matice je v principu invertibilní, ale její prvky jsou tak malé, že by inverze byla "
        f"příliš velká pro {_FLOATS}",
    ),
    # decomposition
    _rule(
        r"(?P<reason>det = 0: .+); a collapsed map has no T·R·Sh·S decomposition \(one scale "
        r"factor would be 0 and the rotation undefined\)",
        "{reason}; zploštělé zobrazení nemá rozklad T·R·Sh·S (jeden faktor měřítka by byl 0 "
        "a otočení by nebylo určené)",
        reason=_table(_SINGULAR),
    ),
    _rule(
        r"the last row is \((?P<last>[^()]*)\), not \((?P<want>[^()]*)\): a projective matrix "
        r"has no T·R·Sh·S decomposition",
        "poslední řádek je ({last}), a ne ({want}): projektivní matice nemá rozklad T·R·Sh·S",
    ),
    _rule(
        r"the matrix is so close to singular that its shear factor is too large for "
        r"floating-point numbers; no T·R·Sh·S decomposition can be shown",
        f"matice je tak blízko singulární, že její faktor zkosení je příliš velký pro {_FLOATS}; "
        "rozklad T·R·Sh·S nelze zobrazit",
    ),
]


def translate(reason: str) -> str:
    """The Czech for one of transforms.analysis's reasons; the English text if unknown.

    A final full stop (the panel adds one) and surrounding spaces are kept.
    """
    text = reason.strip()
    stop = "." if text.endswith(".") else ""
    if stop:
        text = text[:-1]
    out = _apply(_REASONS, text)
    if out is None:
        return reason
    lead = reason[: len(reason) - len(reason.lstrip())]
    tail = reason[len(reason.rstrip()) :]
    return f"{lead}{out}{stop}{tail}"


notation.register_reason_translator(translate)
