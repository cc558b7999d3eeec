"""The registry of kinds: a new kind is one KindSpec entry; goal kinds, titles and nouns."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import numpy as np
import pytest

from state import i18n, notation
from state.notation import (
    KINDS,
    KindSpec,
    NotationError,
    Variant,
    goal_kinds,
    kind_noun,
    kind_title,
    parse_block,
    parse_stack,
    register_kind,
    unregister_kind,
)
from transforms import matrices2d


def close(a, b, tol=1e-12):
    return np.allclose(np.asarray(a, float), np.asarray(b, float), atol=tol, rtol=0)


@pytest.fixture
def czech():
    i18n.set_language("cs")
    yield
    i18n.set_language("en")


# ---- a kind of the test's own: the squeeze S(k, 1/k), one entry and nothing else --------------


def _squeeze_check(b):
    if b.params[0] == 0:
        return 0, notation.messages._t("{block} squeezes by 0; give a nonzero k", block=b.plain)
    return None


SQUEEZE = KindSpec(
    kind="Sq",
    arities={2: (("k",),)},
    title_en="Squeeze",
    title_cs="Stlačení",
    noun_en="the squeeze",
    noun_cs="stlačení",
    latex="S_q",
    forward=lambda b: np.diag([b.params[0], 1 / b.params[0], 1.0]),
    inverse_values=lambda b: (1 / b.params[0],),
    check=_squeeze_check,
    interpolate=lambda b, t: dataclasses.replace(
        b, params=(1 + t * (b.params[0] - 1),), exprs=None
    ),
    formulas={2: "⎡k  0    0⎤\n⎢0  1/k  0⎥\n⎣0  0    1⎦"},
    examples={2: "Sq(2)"},
    messages={
        "{block} squeezes by 0; give a nonzero k": "{block} stlačuje nulou; zadejte nenulové k"
    },
)


@pytest.fixture
def squeeze():
    # Its Czech comes inline, as kinds written before the catalogue had it (deprecated, but
    # still shown).
    with pytest.warns(DeprecationWarning, match="catalogue"):
        register_kind(SQUEEZE)
    try:
        yield SQUEEZE
    finally:
        unregister_kind("Sq")


def test_a_new_kind_is_one_entry(squeeze):
    b = parse_block("Sq(2)")
    assert (b.kind, b.dim, b.params, b.names) == ("Sq", 2, (2.0,), ("k",))
    assert close(b.matrix, np.diag([2, 0.5, 1]))
    s = parse_stack("T(1, 2) · Sq(4)^-1")
    assert close(s.matrix, matrices2d.translate2d(1, 2) @ np.diag([0.25, 4, 1]))
    inv = s.blocks[0]
    assert inv.inverted and close(inv.matrix @ inv.forward_matrix, np.eye(3))
    assert close(b.inverse_matrix, np.diag([0.5, 2, 1]))
    # text: printed, labelled, typeset, and read back
    assert s.to_text() == "T(1, 2) Sq(4)^-1"
    assert (inv.label, inv.latex) == ("Sq(4)⁻¹", "S_q(4)^{-1}")
    for unit in ("deg", "rad"):
        assert parse_stack(s.to_text(), angle_unit=unit).equivalent(s)
    assert parse_stack("~Sq(sqrt(2))").to_text() == "~Sq(sqrt(2))"
    # interpolation from the identity
    assert close(b.interpolated(0).matrix, np.eye(3))
    assert b.interpolated(0.5).params == (1.5,) and b.interpolated(1) == b
    assert not b.is_identity_at_zero
    # the palette, the tooltip, titles, nouns and goal kinds
    assert squeeze.dims == (2,) and squeeze.formula == squeeze.formulas[2]
    assert parse_block(squeeze.examples[2]).kind == "Sq"
    assert kind_title(b, "en") == "Squeeze" and b.goal_kind == "Sq"
    assert kind_title("Sq", "cs") == "Stlačení" and kind_noun(b, "cs") == "stlačení"
    assert goal_kinds(2)[-1] == "Sq" and "Sq" not in goal_kinds(3)


def test_a_new_kind_brings_its_checks_and_their_czech(squeeze, czech):
    e = pytest.raises(NotationError, parse_stack, "T(1, 2) Sq(2 - 2)").value
    assert (e.column, e.message) == (12, "Sq(2 - 2) squeezes by 0; give a nonzero k")
    assert str(e) == "sloupec 12: Sq(2 - 2) stlačuje nulou; zadejte nenulové k"
    czech = i18n.tr_lang("cs", "{block} squeezes by 0; give a nonzero k")
    assert czech.startswith("{block} stlačuje")
    # the generic messages know it too
    e = pytest.raises(NotationError, parse_stack, "Sq(1, 2)").value
    assert e.message == "Sq takes 1 number (2D only), got 2"
    assert str(e) == "sloupec 1: Sq potřebuje 1 číslo (jen ve 2D), zadáno: 2"
    e = pytest.raises(NotationError, parse_stack, "Sqq(1)").value
    assert e.message == "unknown block 'Sqq'; did you mean Sq?"
    e = pytest.raises(NotationError, parse_stack, "T(1, 2, 3) Sq(2)").value
    assert e.message.startswith("Sq is a 2D block but the stack is 3D")
    e = pytest.raises(NotationError, parse_stack, "T(Sq, 1)").value
    assert e.message == "expected a number, found the block name Sq"


def test_the_kind_is_gone_after_the_test():
    assert "Sq" not in KINDS and "Sq" not in goal_kinds(2)
    with pytest.raises(NotationError, match="unknown block 'Sq'"):
        parse_block("Sq(2)")


@pytest.mark.parametrize(
    "change,problem",
    [
        (dict(kind="T"), "registered already"),
        (dict(kind="pi"), "not a name the notation can read"),
        (dict(kind="2x"), "not a name the notation can read"),
        (dict(examples={}), "one entry per dimension"),
        (dict(formulas={2: "", 3: ""}), "one entry per dimension"),
        (dict(angle_params={"a"}), "angle parameters ['a'] are in no signature"),
        (dict(arities={4: (("k",),)}, formulas={4: ""}, examples={4: ""}), "must be 2 and/or 3"),
        (dict(variants=(Variant("Rp", {2: 1}, "", ""),)), "variant 'Rp' is registered already"),
        (dict(variants=(Variant("Sqv", {2: 2}, "", ""),)), "match no signature"),
    ],
)
def test_register_kind_refuses_an_inconsistent_entry(change, problem):
    with pytest.raises(ValueError, match=re.escape(problem)):
        register_kind(dataclasses.replace(SQUEEZE, **change))
    assert "Sq" not in KINDS


# ---- the built-in specs -------------------------------------------------------------------------


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_every_builtin_spec_has_its_behaviour(kind):
    spec = KINDS[kind]
    assert spec.noun_en.startswith("the ") and spec.latex
    assert spec.noun("cs") and spec.noun("cs") != spec.noun_en  # the catalogue has it
    assert callable(spec.forward)
    assert not (spec.inverse is not None and spec.inverse_values is not None)
    for dim in spec.dims:
        b = parse_block(spec.examples[dim])
        assert b.matrix.shape == (dim + 1, dim + 1)
        assert close(b.inverse_matrix @ b.matrix, np.eye(dim + 1), 1e-12)
        if spec.identity_at_zero:
            # The angles of a rotation (its axis stays), every value of the others.
            zeroed = spec.angle_params or set(b.names)
            zero = b.with_params(**{name: 0.0 for name in zeroed})
            assert close(zero.matrix, np.eye(dim + 1))


def test_the_inverse_is_a_closed_form_where_one_exists():
    closed = {k for k, s in KINDS.items() if s.inverse or s.inverse_values}
    assert closed == set(KINDS) - {"Sh", "M"}
    assert KINDS["E"].takes_sequence and not any(
        s.takes_sequence for k, s in KINDS.items() if k != "E"
    )


def test_no_module_but_the_kinds_names_a_kind():
    # Block, Stack and the parser ask the spec: a kind named anywhere else would be a
    # second place to edit for a new kind. The one exception: an interpolation that has no
    # path of its own falls back to the general matrix M.
    package = Path(notation.__file__).parent
    names = "|".join(sorted(KINDS, key=len, reverse=True))
    allowed = {"blocks.py": ["M"]}
    for path in sorted(package.glob("*.py")):
        if path.name == "kinds.py":
            continue
        found = re.findall(rf"[\"']({names})[\"']", path.read_text(encoding="utf-8"))
        assert found == allowed.get(path.name, []), path.name


# ---- goal kinds, titles, nouns -------------------------------------------------------------------


@pytest.mark.parametrize(
    "text,goal",
    [
        ("R(30deg)", "R"),
        ("R(90deg, 3, 2)", "Rp"),
        ("R(90deg, 3, 2)^-1", "Rp"),
        ("R(60deg, 1, 1, 0)", "R"),
        ("R(60deg, 1, 1, 0, 2, 0, 0)", "Rp"),
        ("T(1, 2)", "T"),
        ("Rx(30deg)", "Rx"),
        ("E(ZYX, 1, 2, 3)", "E"),
    ],
)
def test_goal_kind(text, goal):
    assert parse_block(text).goal_kind == goal


def test_goal_kinds():
    assert goal_kinds(2) == ("T", "R", "Rp", "S", "Sh", "Ref", "M")
    assert goal_kinds(3) == (
        "T", "R", "Rp", "S", "M", "Rx", "Ry", "Rz", "ShX", "ShY", "ShZ", "Q", "E",
    )  # fmt: skip
    assert set(goal_kinds(2)) | set(goal_kinds(3)) == set(KINDS) | {"Rp"}


def test_kind_title():
    rp = parse_block("R(90deg, 3, 2)")
    assert kind_title(rp, "en") == "Rotate about point"
    assert kind_title(rp, "cs") == "Otočení kolem bodu"
    assert kind_title(parse_block("R(60deg, 1, 1, 0, 2, 0, 0)"), "en") == "Rotate about point"
    assert kind_title(parse_block("R(30deg)"), "en") == "Rotate"
    assert kind_title(parse_block("T(1, 2)"), "cs") == "Posunutí"
    assert kind_title("Rp", "cs") == "Otočení kolem bodu"
    assert kind_title("Rx", "en") == "Rotate about X"
    assert kind_title("Nope", "en") == "Nope"
    assert kind_title(rp) == "Rotate about point"
    i18n.set_language("cs")
    try:
        assert kind_title(rp) == "Otočení kolem bodu"
    finally:
        i18n.set_language("en")


def test_kind_noun():
    t = parse_block("T(1, 2)")
    assert (kind_noun(t, "en"), kind_noun(t, "cs")) == ("the translation", "posunutí")
    assert kind_noun(parse_block("R(90deg, 3, 2)"), "en") == "the rotation"
    assert kind_noun(parse_block("E(ZYX, 1, 2, 3)"), "cs") == "otočení Eulerovými úhly"
    assert kind_noun("Nope", "cs") == "blok" and kind_noun("Nope", "en") == "the block"
    assert kind_noun("Q") == "the quaternion rotation"


def test_the_benchmark_runs():
    # Its rows are timings (judged by a person, never asserted); here only that it still runs.
    import importlib.util

    path = Path(__file__).resolve().parents[2] / "bench" / "notation.py"
    spec = importlib.util.spec_from_file_location("bench_notation", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    rows = module.figure_notation(2)
    assert [r.split()[0] for r in rows[:3]] == [
        "notation_parse_100_2d",
        "notation_parse_100_3d",
        "notation_matrix_100_3d",
    ]
