"""Czech for transforms.analysis's reasons, fed with real analyze() output.

transforms/ words its reasons as ``transforms.errors.Reason`` (an English template with
fields, nested); state.i18n.localize puts them into Czech with the catalogue.
"""

from __future__ import annotations

import math
import pickle
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from state import analysis_i18n, i18n
from state.decomposition import factor_text
from state.notation import NotationError, parse_stack
from state.workbench import Workbench
from transforms import analysis
from transforms.analysis import analyze
from transforms.errors import Reason, SingularMatrixError

ROOT = Path(__file__).resolve().parents[2]


def translate(reason) -> str:
    return i18n.localize(reason, "cs")


# Words of analysis.py's English sentences; none may be left in the Czech.
ENGLISH = {
    "all", "and", "are", "but", "can", "collapsed", "collapses", "column", "decomposition",
    "dependent", "direction", "each", "entries", "entry", "every", "factor", "factors",
    "floating", "gets", "has", "in", "inverse", "invertible", "is", "its", "large", "last",
    "line", "map", "matrix", "multiples", "no", "not", "nothing", "of", "one", "onto", "other",
    "plane", "point", "principle", "projected", "projective", "rotation", "row", "rows",
    "same", "satisfy", "scale", "shear", "shown", "single", "singular", "so", "space",
    "squashed", "that", "the", "tiny", "to", "too", "undefined", "would", "zeros",
}  # fmt: skip

NUMBER = re.compile(r"[−-]?\d+(?:\.\d+)?")

STACKS_2D = [
    "S(0, 1)", "S(1, 0)", "S(0, 0)", "S(0)", "Sh(2, 0.5)", "Sh(1, 1)", "Sh(-2, -0.5)",
    "Sh(4, 0.25) T(3, 2)", "M(1, 2, 3, 2, 4, 6)", "M(1, 2, 0, 3, 6, 0)", "M(0, 0, 1, 0, 0, 2)",
    "M(1, 0, 0, 0, 0, 0)", "M(0, 1, 0, 0, 1, 0)", "M(0, 0, 0, 1, 2, 0)", "M(1, 1, 0, 1, 1, 0)",
    "M(2, -1, 0, -4, 2, 0)", "M(1, 3, 0, 1/3, 1, 0)", "R(30deg) S(0, 2) T(1, 1)",
]  # fmt: skip
STACKS_3D = [
    "S(0, 1, 1)", "S(0, 0, 1)", "S(1, 0, 0)", "S(0, 0, 0)", "S(1, 1, 0) Rx(30deg)",
    "M(1, 2, 3, 0, 2, 4, 6, 0, 0, 1, 1, 0)", "M(1, 2, 3, 0, 2, 4, 6, 0, 3, 6, 9, 0)",
    "M(1, 0, 1, 0, 0, 1, 1, 0, 1, 1, 2, 0)", "M(1, 0, 0, 0, 0, 1, 0, 0, 1, 1, 0, 0)",
    "M(1, 0, 1, 0, 0, 1, 1, 0, -1, 1, 0, 0)",
    "M(1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0)", "M(1, 0, 0, 0, 2, 0, 0, 0, 3, 0, 0, 0)",
    "M(0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0)", "M(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 5)",
    "M(1, 2, 3, 0, 0, 0, 0, 0, 4, 5, 6, 0)",
]  # fmt: skip
PROJECTIVE = [
    [[1, 0, 0], [0, 1, 0], [0, 0, 0]],  # the last row is zero
    [[0, 0, 0], [0, 1, 0], [1, 0, 1]],  # another row is zero
    [[1, 2, 3], [2, 4, 6], [1, 1, 1]],
    [[0, 0, 0], [0, 0, 0], [0, 0, 0]],
    [[1, 0, 0], [0, 1, 0], [1, 1, 0]],
    [[1, 0, 0], [0, 1, 0], [1, 1, 1]],  # invertible, but no decomposition
    [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 0]],
    [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 0]],
]


def matrices():
    for text in STACKS_2D:
        yield text, parse_stack(text, dim=2).matrix
    for text in STACKS_3D:
        yield text, parse_stack(text, dim=3).matrix
    for m in PROJECTIVE:
        yield str(m), np.array(m, dtype=float)


def reasons() -> list[str]:
    out = []
    for _, m in matrices():
        a = analyze(m)
        out += [r for r in (a.inverse_reason, a.decomposition_reason) if r]
    # The two that need floating-point trouble to happen.
    for fn, arg in [
        (analysis._finite_inverse, np.array([[math.inf]])),
        (analysis._check_finite_decomposition, (math.inf,)),
    ]:
        with pytest.raises(SingularMatrixError) as info:
            fn(arg)
        out.append(info.value.reason)
    return list(dict.fromkeys(out))


REASONS = reasons()


def english_words(text: str) -> set[str]:
    return {w for w in re.findall(r"[^\W\d_]+", text) if w.lower() in ENGLISH}


def test_the_corpus_reaches_every_sentence_shape():
    text = "\n".join(REASONS)
    for shape in [
        "every entry is 0",
        "the scale factor sx is 0",
        "the scale factors sx and sy are 0",
        "the shear factors satisfy",
        "the last row is all zeros",
        "row 0 is all zeros, so",  # projective: no coordinate named
        "row 1 is all zeros (every point gets the same y)",
        "column 0 is all zeros",
        "the rows are multiples of each other",
        " and row 2 = 3·row 0",
        "the rows are dependent",
        "(row 2 = row 0 + row 1)",
        "(row 2 = −row 0 + row 1)",
        "collapses onto a single point",
        "collapses onto a line",
        "collapses onto a plane",
        "is projected onto a line",
        "is projected onto a plane",
        "is projected onto a single point",
        "a collapsed map has no T·R·Sh·S decomposition",
        "a projective matrix has no T·R·Sh·S decomposition",
        "the inverse is too large for floating-point numbers",
        "no T·R·Sh·S decomposition can be shown",
    ]:
        assert shape in text, shape


@pytest.mark.parametrize("reason", REASONS)
def test_every_reason_is_translated(reason):
    assert english_words(reason)  # the check below is not vacuous
    cs = translate(reason)
    assert cs != reason
    assert not english_words(cs), (cs, english_words(cs))
    # The numbers (rows, columns, factors, the last row) are all still there, in order.
    assert NUMBER.findall(cs) == NUMBER.findall(reason)


def test_random_singular_matrices_are_all_translated():
    rng = np.random.default_rng(7)
    seen = 0
    for _ in range(600):
        d = int(rng.integers(2, 4))
        a = rng.integers(-3, 4, size=(d, d)).astype(float)
        pick = rng.random()
        if pick < 0.4:
            i, j = rng.choice(d, 2, replace=False)
            a[i] = rng.integers(-3, 4) * a[j]
        elif pick < 0.6:
            a[rng.integers(d)] = 0
        elif pick < 0.8:
            a[:, rng.integers(d)] = 0
        m = np.eye(d + 1)
        m[:d, :d] = a
        if rng.random() < 0.3:
            m[d] = rng.integers(-1, 2, size=d + 1)
        result = analyze(m)
        for reason in (result.inverse_reason, result.decomposition_reason):
            if reason:
                seen += 1
                cs = translate(reason)
                assert cs != reason and not english_words(cs), (reason, cs)
    assert seen > 300


@pytest.mark.parametrize(
    "text,dim,czech",
    [
        ("S(0, 1)", 2, "det = 0: faktor měřítka sx je 0, takže se rovina zploští do přímky"),
        ("S(0, 0)", 2, "det = 0: všechny prvky jsou 0, takže se rovina zploští do jediného bodu"),
        (
            "Sh(2, 0.5)",
            2,
            "det = 0: faktory zkosení splňují shx*shy = 1 (2 × 0.5 = 1), takže se rovina "
            "zploští do přímky",
        ),
        (
            "M(1, 2, 3, 2, 4, 6)",
            2,
            "det = 0: řádky jsou navzájem svými násobky (řádek 1 = 2·řádek 0), takže se rovina "
            "zploští do přímky",
        ),
        (
            "M(0, 1, 0, 0, 1, 0)",
            2,
            "det = 0: sloupec 0 je celý nulový (směr x se smrskne na nic), takže se rovina "
            "zploští do přímky",
        ),
        (
            "M(0, 0, 0, 1, 2, 0)",
            2,
            "det = 0: řádek 0 je celý nulový (všechny body dostanou stejnou souřadnici x), "
            "takže se rovina zploští do přímky",
        ),
        (
            "S(1, 0, 0)",
            3,
            "det = 0: faktory měřítka sy a sz jsou 0, takže se prostor zploští do přímky",
        ),
        (
            "M(1, 0, 1, 0, 0, 1, 1, 0, 1, 1, 2, 0)",
            3,
            "det = 0: řádky jsou lineárně závislé (řádek 2 = řádek 0 + řádek 1), takže se "
            "prostor zploští do roviny",
        ),
    ],
)
def test_czech_wording(text, dim, czech):
    a = analyze(parse_stack(text, dim=dim).matrix)
    assert translate(a.inverse_reason) == czech
    assert translate(a.decomposition_reason) == (
        czech + "; zploštělé zobrazení nemá rozklad T·R·Sh·S (jeden faktor měřítka by byl 0 "
        "a otočení by nebylo určené)"
    )


def test_projective_wording():
    a = analyze(np.array([[1, 0, 0], [0, 1, 0], [0, 0, 0.0]]))
    assert translate(a.inverse_reason) == (
        "det = 0: poslední řádek je celý nulový (každý bod dostane w = 0), takže se rovina "
        "promítne na přímku"
    )
    assert translate(a.decomposition_reason) == (
        "poslední řádek je (0, 0, 0), a ne (0, 0, 1): projektivní matice nemá rozklad T·R·Sh·S"
    )


@pytest.mark.parametrize(
    "text",
    [
        "",
        "something transforms/ will say one day",
        # Plain text (not a Reason) is not parsed: it comes back whole, never half translated.
        "det = 0: a brand new cause, so the plane collapses onto a line",
        "det = 0: the scale factor sx is 0, so the plane collapses onto a line",
    ],
)
def test_plain_text_stays_as_it_is(text):
    assert translate(text) == text


def test_a_reason_is_its_english_sentence():
    a = analyze(parse_stack("S(0, 1)").matrix)
    reason = a.inverse_reason
    assert isinstance(reason, Reason) and isinstance(reason, str)
    assert reason == "det = 0: the scale factor sx is 0, so the plane collapses onto a line"
    assert reason.template == "det = 0: {cause}, so {collapse}"
    assert reason.fields["cause"].template == "the scale factor {name} is 0"
    back = pickle.loads(pickle.dumps(reason))
    assert back == reason and translate(back) == translate(reason)
    # The analysis panel's sentence: Czech, with the full stop.
    from widgets.common.analysis_panel import _sentence

    i18n.set_language("cs")
    assert _sentence(reason) == (
        "det = 0: faktor měřítka sx je 0, takže se rovina zploští do přímky."
    )


def test_decomposition_captions_are_notation_in_both_languages():
    # The captions have no words left to translate: they are blocks of the notation.
    d = analysis.decompose3d(parse_stack("Rz(90deg)", dim=3).matrix)
    i18n.set_language("cs")
    assert factor_text(d.factors()[1], 3) == "R(90°, 0, 0, 1)"


def test_notation_errors_use_it():
    with pytest.raises(NotationError) as info:
        parse_stack("M(1, 2, 3, 2, 4, 6)^-1")
    e = info.value
    assert e.message.startswith("M(1, 2, 3, 2, 4, 6) has no inverse: det = 0: the rows")
    i18n.set_language("cs")
    assert str(e) == (
        "sloupec 1: M(1, 2, 3, 2, 4, 6) nemá inverzi: det = 0: řádky jsou navzájem svými "
        "násobky (řádek 1 = 2·řádek 0), takže se rovina zploští do přímky"
    )


def test_the_czech_does_not_depend_on_what_was_imported():
    # Before the catalogue, a notation error said its reason in English until a widget
    # module had been imported; the command line and a bare state/ import get the Czech now.
    code = (
        "from state import i18n\n"
        "from state.notation import NotationError, parse_stack\n"
        "i18n.set_language('cs')\n"
        "try:\n"
        "    parse_stack('M(1, 2, 3, 2, 4, 6)^-1')\n"
        "except NotationError as e:\n"
        "    print(e)\n"
        "import sys\n"
        "print(sorted(m for m in sys.modules if m.startswith(('widgets', 'PySide6'))))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True
    ).stdout.splitlines()
    assert out == [
        "sloupec 1: M(1, 2, 3, 2, 4, 6) nemá inverzi: det = 0: řádky jsou navzájem svými "
        "násobky (řádek 1 = 2·řádek 0), takže se rovina zploští do přímky",
        "[]",
    ]


def test_the_deprecated_module_still_translates():
    a = analyze(parse_stack("S(0, 1)").matrix)
    assert analysis_i18n.translate(a.inverse_reason) == translate(a.inverse_reason)


# ---- in the panel ------------------------------------------------------------------------------


def panel_texts(qtbot, stack: str, lang: str) -> dict[str, str]:
    from widgets.common.analysis_panel import QtAnalysisPanel

    i18n.set_language(lang)
    try:
        wb = Workbench()
        panel = QtAnalysisPanel(wb)
        qtbot.addWidget(panel)
        wb.set_stack_text(stack)
        return panel.texts()
    finally:
        i18n.set_language("en")


def test_panel_shows_czech_reasons(qtbot):
    t = panel_texts(qtbot, "T(1, 2) S(0, 1)", "cs")
    assert t["inverseMissing"] == "Inverze neexistuje."
    assert t["inverseReason"] == (
        "det = 0: faktor měřítka sx je 0, takže se rovina zploští do přímky."
    )
    assert t["decompositionReason"].startswith(
        "det = 0: faktor měřítka sx je 0, takže se rovina zploští do přímky; zploštělé "
    )
    assert t["decompositionReason"].endswith("by nebylo určené).")


def test_panel_keeps_english_reasons_in_english(qtbot):
    t = panel_texts(qtbot, "S(0, 1)", "en")
    assert t["inverseReason"] == (
        "det = 0: the scale factor sx is 0, so the plane collapses onto a line."
    )
