"""Notation errors in Czech: str(e) follows the interface language, e.message stays English.

Also the decimal-comma hint: "Sh(1,5, 0)" is a Czech 1.5, and the error says so.
"""

from __future__ import annotations

import ast
import functools
import math
import pickle
import re
from pathlib import Path

import pytest

from state import i18n, notation
from state.notation import (
    Block,
    NotationError,
    Stack,
    evaluate_expression,
    parse_block,
    parse_stack,
)
from state.workbench import Workbench
from tools.translations import read_catalogue
from transforms.errors import Reason

# Every module of the package: the parser's, the blocks' and each kind's own messages.
NOTATION_SOURCES = sorted(Path(notation.__file__).parent.glob("*.py"))


@functools.cache
def catalogue_ids() -> frozenset[str]:
    """The English texts the Czech catalogue has (a plural entry by its singular)."""
    return frozenset(m.id if isinstance(m.id, str) else m.id[0] for m in read_catalogue() if m.id)


@pytest.fixture
def czech():
    i18n.set_language("cs")
    yield
    i18n.set_language("en")


def error_of(fn, *args, **kwargs) -> NotationError:
    with pytest.raises(NotationError) as info:
        fn(*args, **kwargs)
    return info.value


def templates(value) -> list[str]:
    """Every template in a message, nested ones included."""
    if isinstance(value, notation._Text):
        out = [value.template]
        for _, field in value.fields:
            out += templates(field)
        return out
    return []


# Inputs that reach every message of the parser, the Block checks and the Stack checks.
STACK_TEXTS = [
    "T(3, 2",
    "R(90",
    "T(3 4)",
    "T(3, 2, 1, 4)",
    "R(1, 2)",
    "M(1, 2, 3)",
    "Sh(1, 2, 3)",
    "Rx(1, 2)",
    "T()",
    "E(ZYX, 1)",
    "E(ZYX, 1, 2)",
    "E(ZYX)",
    "Rq(3)",
    "Foo(1)",
    "T 3",
    "3",
    "T(1, 2) )",
    "T(1, 2) $",
    "T(1 × 2, 3)",
    "T(1 ÷ 2, 3)",
    "T[1, 2]",
    "T(1; 2)",
    "T(3, , 2)",
    "T(3, 2",
    "T((1 + 2, 3)",
    "T(sqrt(2, 3)",
    "T(1/0, 2)",
    "T(0/0, 2)",
    "T(sqrt(-1), 2)",
    "T(1e400, 1)",
    "T(10**400, 1)",
    "T(1e300 * 1e300, 1)",
    "T((-8)**(1/3), 1)",
    "T(0**-1, 1)",
    "R(90, 0, 0, 0)",
    "S(0, 1)^-1",
    "S(1, 0, 2)⁻¹",
    "Sh(1, 1)^-1",
    "Q(0, 0, 0, 0)",
    "T(1, 2, 3) Sh(1, 0)",
    "Rx(30) T(1, 2)",
    "S(2) T(1, 2, 3)",
    "E(XYQ, 1, 2, 3)",
    "E(ABC, 1, 2, 3)",
    "E(30, 1, 2, 3)",
    "E(ZYX 1, 2, 3)",
    "T(1deg, 2)",
    "R(pi/2 + 10deg)",
    "R(10deg * 2deg)",
    "R(10 / 2deg)",
    "R(90degrees)",
    "R(90xyz)",
    "R(90deg rad)",
    "R(deg)",
    "R(°)",
    "R(2 ** 1deg)",
    "R(sqrt(1deg))",
    "T(x, 1)",
    "T(sinn(1), 1)",
    "T(sin 1, 1)",
    "T(R, 1)",
    "T(2sin(1), 1)",
    "T(2^3, 1)",
    "T(1, 2)^2",
    "T(1, 2)^-1^-1",
    "~~T(1, 2)",
    "T(1, 2) ~",
    "· T(1, 2)",
    "T(1, 2) ·",
    "T(1, 2) · · R(1)",
    "Sh(1,5, 0)",
]
EXPRESSIONS = ["1 + 2)", "", "3deg", "2 +", "2^3", "1,5"]
BLOCKS = [
    dict(kind="X", params=(1,), dim=2),
    dict(kind="Rq", params=(1,), dim=2),
    dict(kind="Rx", params=(1,), dim=2),
    dict(kind="T", params=(1,), dim=2),
    dict(kind="Sh", params=(1,), dim=2),
    dict(kind="T", params=(math.nan, 1), dim=2),
    dict(kind="T", params=(1, math.inf), dim=2),
    dict(kind="E", params=(1, 2, 3), dim=3, seq="XYW"),
    dict(kind="T", params=(1, 2), dim=2, seq="XYZ"),
    dict(kind="T", params=(1, 2), dim=2, exprs=("1",)),
    dict(kind="S", params=(1, 0), dim=2, inverted=True),
    dict(kind="M", params=(1, 2, 3, 2, 4, 6), dim=2, inverted=True),
]


def corpus() -> list[NotationError]:
    errors = [error_of(parse_stack, t) for t in STACK_TEXTS]
    errors += [error_of(evaluate_expression, t) for t in EXPRESSIONS]
    errors += [error_of(Block, **kw) for kw in BLOCKS]
    errors.append(error_of(parse_stack, "T(1, 2)", dim=3))
    errors.append(error_of(parse_block, "T(1, 2) R(3)"))
    errors.append(error_of(parse_block, "  "))
    errors.append(error_of(Stack, (), dim=4))
    errors.append(error_of(Stack, (parse_block("T(1, 2, 3)"),), dim=2))
    return errors


# Words of the English templates that must not be left in a Czech message ("argument" is
# Czech too).
ENGLISH = {
    "after", "and", "angle", "angles", "arguments", "before", "between", "block",
    "blocks", "cannot", "close", "column", "declared", "did", "divide", "division", "empty",
    "example", "expected", "factor", "flattens", "for", "found", "give", "has", "infinite",
    "inverse", "inverted", "is", "mean", "more", "multiply", "name", "needs", "not", "nothing",
    "number", "numbers", "of", "one", "only", "or", "parameters", "plane", "power", "second",
    "sequence", "space", "stack", "such", "takes", "the", "to", "too", "unexpected", "unit",
    "unknown", "use", "value", "with", "write", "zero",
}  # fmt: skip


def english_words(text: str) -> set[str]:
    # Quoted parts are the student's own text ('degrees', 'x'); E(ZYX, 30deg, ...) is notation.
    text = re.sub(r"'[^']*'", "", text)
    return {w for w in re.findall(r"[^\W\d_]+", text) if w in ENGLISH}


# ---- str(e) follows the language ---------------------------------------------------------------


def test_message_is_english_and_str_follows_the_language(czech):
    e = error_of(parse_stack, "T(3, 2")
    assert (e.column, e.message) == (7, "expected ')' after 2 arguments of T")
    assert str(e) == "sloupec 7: očekávána ')' po 2 argumentech T"
    assert e.localized("en") == "column 7: expected ')' after 2 arguments of T"
    assert e.template == "expected ')' after {n} arguments of {kind}"
    assert e.fields == {"n": 2, "kind": "T"}
    i18n.set_language("en")
    assert str(e) == "column 7: expected ')' after 2 arguments of T"
    assert e.localized("cs") == "sloupec 7: očekávána ')' po 2 argumentech T"


def test_czech_examples(czech):
    cases = {
        "R(90": "sloupec 5: očekávána ')' po 1 argumentu R",
        "Sh(1, 2, 3)": "sloupec 1: Sh potřebuje 2 čísla (jen ve 2D), zadáno: 3",
        "M(1, 2, 3)": "sloupec 1: M potřebuje 6 čísel ve 2D nebo 12 ve 3D, zadáno: 3",
        "Rx(1, 2)": "sloupec 1: Rx potřebuje 1 číslo (jen ve 3D), zadáno: 2",
        "R(1, 2)": "sloupec 1: R potřebuje 1 nebo 3 čísla ve 2D nebo 4 nebo 7 ve 3D, zadáno: 2",
        "S(0, 1)^-1": "sloupec 1: S(0, 1) nemá inverzi: nulový faktor měřítka zploští rovinu",
        "T(1, 2) $": "sloupec 9: nečekaný znak '$'",
        "T(1 × 2, 3)": "sloupec 5: nečekaný znak '×'; pro násobení pište *",
        "T(3 4)": "sloupec 5: očekávána ',' nebo ')' po argumentu 1 bloku T; nalezeno: '4'",
        "T(2 +, 1)": "sloupec 6: očekáváno číslo; nalezeno: ','",
        "T(1, 2) rx(3)": "sloupec 9: neznámý blok 'rx'; měli jste na mysli Rx?",
        "Rx(30) T(1, 2)": "sloupec 8: T s 2 čísly je 2D blok, ale zásobník je 3D "
        "(Rx ve sloupci 1 je 3D blok)",
        "T(1, 2, 3) Sh(1, 0)": "sloupec 12: Sh je 2D blok, ale zásobník je 3D "
        "(T ve sloupci 1 má 3 čísla)",
    }
    for text, expected in cases.items():
        assert str(error_of(parse_stack, text)) == expected
    assert str(error_of(evaluate_expression, "2 +")) == (
        "sloupec 4: očekáváno číslo; nalezeno: konec textu"
    )
    assert str(error_of(parse_stack, "T(1, 2)", dim=3)) == (
        "sloupec 1: T s 2 čísly je 2D blok, ale zásobník je 3D (zásobník byl zadán jako 3D)"
    )


def test_every_message_has_czech(czech):
    missing, leftovers = set(), {}
    for e in corpus():
        text = str(e)
        assert text.startswith(f"sloupec {e.column}: "), text
        assert e.localized("en") == f"column {e.column}: {e.message}"
        missing.update(t for t in templates(e.text) if t not in catalogue_ids())
        words = english_words(text)
        # A singular M's reason comes from transforms/: it is worded by the catalogue too.
        if words:
            leftovers[text] = words
    assert not missing
    assert not leftovers


def test_every_template_in_the_source_is_registered():
    """Literal templates of _t(...), NotationError.build(...), NotationError(col, "...")."""
    found = set()
    nodes = [
        node
        for path in NOTATION_SOURCES
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8")))
    ]
    assert len(NOTATION_SOURCES) >= 5  # the package, not one module
    for node in nodes:
        arg = None
        if isinstance(node, ast.Call):
            func = node.func
            if isinstance(func, ast.Name) and func.id == "_t" and node.args:
                arg = node.args[0]
            elif isinstance(func, ast.Attribute) and func.attr == "build" and len(node.args) > 1:
                arg = node.args[1]
            elif isinstance(func, ast.Name) and func.id == "NotationError" and len(node.args) > 1:
                arg = node.args[1]
        elif isinstance(node, ast.Assign) and any(
            isinstance(t, ast.Name) and t.id == "template" for t in node.targets
        ):
            arg = node.value
        if arg is None:
            continue
        for part in [arg.body, arg.orelse] if isinstance(arg, ast.IfExp) else [arg]:
            try:
                value = ast.literal_eval(part)
            except ValueError:
                continue  # a variable or a concatenation: the corpus test covers those
            if isinstance(value, str):
                found.add(value)
    assert len(found) > 60  # not vacuous
    assert sorted(found - catalogue_ids()) == []


def test_czech_templates_use_the_english_fields():
    names = re.compile(r"\{(\w+)\}")
    checked = 0
    for msg in read_catalogue():
        if not msg.id or not any(str(p).startswith("state/notation/") for p, _ in msg.locations):
            continue
        english = msg.id if isinstance(msg.id, str) else msg.id[1]
        forms = [msg.string] if isinstance(msg.string, str) else list(msg.string)
        for cs in forms:
            assert set(names.findall(cs)) == set(names.findall(english)), english
        checked += 1
    assert checked > 60


def test_registered_with_i18n(czech):
    assert i18n.tr("expected a number, found nothing") == "očekáváno číslo, nenalezeno nic"


def test_plain_messages_of_other_modules_still_work(czech):
    e = NotationError(3, "some other module's words")
    assert (e.message, e.template, e.fields) == ("some other module's words", e.message, {})
    assert str(e) == "sloupec 3: some other module's words"
    # A module that still registers its Czech (deprecated) is still shown in Czech.
    with pytest.warns(DeprecationWarning):
        i18n.register({"{kind} is busy": "{kind} je zaneprázdněn"})
    e = NotationError.build(2, "{kind} is busy", kind="T")
    assert (e.message, str(e)) == ("T is busy", "sloupec 2: T je zaneprázdněn")


def test_pickling_keeps_the_template(czech):
    e = error_of(parse_stack, "Sh(1,5, 0)")
    back = pickle.loads(pickle.dumps(e))
    assert (back.column, back.message, back.param_index) == (e.column, e.message, e.param_index)
    assert str(back) == str(e)
    assert "napište 1.5" in str(back)


def test_block_errors_keep_their_template_when_the_parser_repoints_them(czech):
    e = error_of(parse_stack, "T(1, 2, 3) R(90, 0, 0, 0)")
    assert e.column == 18
    assert str(e) == "sloupec 18: osa otočení je nulový vektor (0, 0, 0); zadejte směr"


def test_reasons_from_transforms_are_worded_by_the_catalogue(czech):
    e = error_of(parse_stack, "M(1, 2, 3, 2, 4, 6)^-1")
    reason = e.fields["reason"]
    assert isinstance(reason, Reason) and reason.template == "det = 0: {cause}, so {collapse}"
    assert str(e).startswith("sloupec 1: M(1, 2, 3, 2, 4, 6) nemá inverzi: det = 0: řádky")
    assert e.message.startswith("M(1, 2, 3, 2, 4, 6) has no inverse: det = 0: the rows")


# ---- the decimal comma -----------------------------------------------------------------------

HINT_EN = "— in the notation the decimal point is '.', write "
HINT_CS = "— v zápisu se desetinná místa oddělují tečkou: napište "


@pytest.mark.parametrize(
    "text,column,message,fix",
    [
        ("Sh(1,5, 0)", 1, "Sh takes 2 numbers (2D only), got 3", "1.5"),
        ("Sh(0, 1,5)", 1, "Sh takes 2 numbers (2D only), got 3", "1.5"),
        ("R(1,5)", 1, "R takes 1 or 3 numbers in 2D or 4 or 7 in 3D, got 2", "1.5"),
        ("T(1, 2) Sh(-2,25, 0)", 9, "Sh takes 2 numbers (2D only), got 3", "-2.25"),
        ("Sh(1,5,2)", 1, "Sh takes 2 numbers (2D only), got 3", "1.5 or 5.2"),
        ("E(ZYX, 1,5, 2, 3)", 1, "E takes an axis sequence and 3 angles", "1.5"),
        ("T(1, 2) T(1, 0,5)", 9, "T with 3 numbers is a 3D block but the stack is 2D", "0.5"),
    ],
)
def test_decimal_comma_hint(text, column, message, fix):
    e = error_of(parse_stack, text)
    assert e.column == column
    assert e.message.startswith(message)
    assert e.message.endswith(" " + HINT_EN + fix)
    i18n.set_language("cs")
    assert str(e).endswith(" " + HINT_CS + fix.replace(" or ", " nebo "))


def test_decimal_comma_in_a_declared_2d_stack():
    e = error_of(parse_stack, "T(1,5, 2)", dim=2)
    assert e.message == (
        "T with 3 numbers is a 3D block but the stack is 2D (the stack was declared 2D) "
        + HINT_EN
        + "1.5"
    )


@pytest.mark.parametrize(
    "text",
    [
        "Sh(1, 5, 0)",  # a space after the comma: three arguments were meant
        "Sh(1 ,5, 0)",
        "Sh(a,5, 0)",
        "Sh(1.5,5, 0)",
        "Sh(1,5, 0, 0)",  # two too many: not one decimal comma
        "M(1, 2, 3)",
    ],
)
def test_no_hint_without_a_czech_decimal(text):
    assert "decimal" not in error_of(parse_stack, text).message


def test_the_hint_does_not_change_parsing():
    # "T(1,5, 2)" is a valid 3D translation and stays one; "S(1,5)" is S(1, 5).
    assert parse_stack("T(1,5, 2)").blocks[0].params == (1.0, 5.0, 2.0)
    assert parse_stack("S(1,5)").blocks[0].params == (1.0, 5.0)


def test_decimal_comma_in_a_parameter_field():
    e = error_of(evaluate_expression, "1,5")
    assert (e.column, e.message) == (2, "unexpected ',' after the expression " + HINT_EN + "1.5")
    assert "decimal" not in error_of(evaluate_expression, "1, 5").message
    assert "decimal" not in error_of(evaluate_expression, "1,5,2").message
    assert "decimal" not in error_of(evaluate_expression, "1,5e3").message


def test_workbench_field_edit_in_czech(czech):
    wb = Workbench()
    wb.set_stack_text("Sh(1, 0)")
    # A field takes the Czech decimal comma (one expression: the comma can mean nothing else);
    # stack text, where the comma separates arguments, says to write the point.
    e = error_of(wb.set_stack_text, "Sh(1,5, 0)")
    assert str(e) == "sloupec 1: Sh potřebuje 2 čísla (jen ve 2D), zadáno: 3 " + HINT_CS + "1.5"
    assert wb.stack.to_text() == "Sh(1, 0)"
    wb.set_block_param(0, 0, "1,5")
    assert wb.stack.to_text() == "Sh(1.5, 0)"
    e = error_of(wb.set_block_param, 0, 0, "1,5,")
    assert HINT_CS in str(e) or "sloupec" in str(e)


def test_a_czech_field_takes_the_decimal_comma(czech):
    # QA: typing sx = "0,25" in Czech was refused ("napište 0.25"), while the gimbal's fields
    # and the typed answers take it. A field holds one expression, so its comma can only be
    # a decimal comma; the block keeps the notation's form.
    import math

    from state.notation import parse_block
    from state.workbench.document import replace_param

    s = replace_param(parse_block("S(2, 1)"), 0, "0,25", "deg")
    assert s.params[0] == 0.25 and s.to_text() == "S(0.25, 1)"
    r = replace_param(parse_block("R(30deg)"), 0, "−54,7356°", "deg")
    assert math.isclose(math.degrees(r.params[0]), -54.7356)
    with pytest.raises(NotationError):
        replace_param(parse_block("S(2, 1)"), 0, "1,2,3", "deg")  # not one number


def test_an_english_field_keeps_the_point():
    from state.notation import parse_block
    from state.workbench.document import replace_param

    i18n.set_language("en")
    with pytest.raises(NotationError) as e:
        replace_param(parse_block("S(2, 1)"), 0, "0,25", "deg")
    assert "write 0.25" in str(e.value)
