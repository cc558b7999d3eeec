"""The stack notation: parsing, matrices, printing, interpolation and every error message."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from state.notation import (
    KINDS,
    SEQUENCES,
    Block,
    KindSpec,
    NotationError,
    Stack,
    evaluate_expression,
    parse_block,
    parse_stack,
)
from transforms import euler, matrices2d, matrices3d, quaternion

D = math.radians


def close(a, b, tol=1e-12):
    return np.allclose(np.asarray(a, float), np.asarray(b, float), atol=tol, rtol=0)


# ---- the registry ---------------------------------------------------------------------------


def test_kinds_are_the_contract_kinds():
    assert set(KINDS) == {
        "T", "R", "S", "Sh", "Ref", "M", "Rx", "Ry", "Rz", "ShX", "ShY", "ShZ", "Q", "E",
    }  # fmt: skip


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_kind_spec_fields(kind):
    spec = KINDS[kind]
    assert isinstance(spec, KindSpec)
    assert spec.kind == kind
    assert spec.title_en and spec.formula
    assert spec.title("cs") and spec.title("cs") != spec.title_en  # the catalogue has it
    assert set(spec.dims) == set(spec.arities) == set(spec.formulas) == set(spec.examples)
    for dim in spec.dims:
        for sig in spec.arities[dim]:
            assert all(isinstance(name, str) for name in sig)
        block = parse_block(spec.examples[dim])
        assert block.kind == kind and block.dim == dim
        assert spec.formulas[dim] in spec.formula
    for name in spec.angle_params:
        assert any(name in sig for sigs in spec.arities.values() for sig in sigs)


def test_kind_spec_details():
    assert KINDS["T"].arities == {2: (("dx", "dy"),), 3: (("dx", "dy", "dz"),)}
    assert KINDS["R"].counts(2) == (1, 3) and KINDS["R"].counts(3) == (4, 7)
    assert KINDS["S"].counts(2) == (2, 1) and KINDS["S"].counts(3) == (3,)
    assert KINDS["M"].counts(2) == (6,) and KINDS["M"].counts(3) == (12,)
    assert KINDS["E"].angle_params == {"a", "b", "c"}
    assert KINDS["R"].angle_params == {"a"} and KINDS["T"].angle_params == frozenset()
    assert KINDS["T"].title("cs") == "Posunutí"
    assert "dx" in KINDS["T"].formulas[2] and "⎡" in KINDS["T"].formulas[2]
    assert KINDS["Sh"].dims == (2,) and KINDS["Q"].dims == (3,)


def test_sequences_match_transforms_euler():
    assert set(SEQUENCES) == set(euler.SEQUENCES) and len(SEQUENCES) == 24


# ---- every kind, its matrix -----------------------------------------------------------------

CASES_2D = [
    ("T(3, 2)", matrices2d.translate2d(3, 2)),
    ("R(30)", matrices2d.rotate2d(D(30))),
    ("R(30, 3, 2)", matrices2d.rotate2d_about(D(30), 3, 2)),
    ("S(2, 3)", matrices2d.scale2d(2, 3)),
    ("S(2)", matrices2d.scale2d(2, 2)),
    ("Sh(1.5, 0)", matrices2d.shear2d(1.5, 0)),
    ("Ref(30)", matrices2d.reflect2d(D(30))),
    ("M(1, 2, 3, 4, 5, 6)", matrices2d.affine2d(1, 2, 3, 4, 5, 6)),
]

CASES_3D = [
    ("T(1, 2, 3)", matrices3d.translate3d(1, 2, 3)),
    ("S(1, 2, 3)", matrices3d.scale3d(1, 2, 3)),
    ("R(60, 1, 1, 0)", matrices3d.rotate_axis(D(60), (1, 1, 0))),
    ("R(60, 1, 1, 0, 2, 0, 0)", matrices3d.rotate_axis(D(60), (1, 1, 0), (2, 0, 0))),
    ("Rx(30)", matrices3d.rotate_x(D(30))),
    ("Ry(30)", matrices3d.rotate_y(D(30))),
    ("Rz(30)", matrices3d.rotate_z(D(30))),
    ("ShX(1, 2)", matrices3d.shear_x(1, 2)),
    ("ShY(1, 2)", matrices3d.shear_y(1, 2)),
    ("ShZ(1, 2)", matrices3d.shear_z(1, 2)),
    ("Q(1, 0, 0, 1)", matrices3d.rotate_z(D(90))),
    (
        "M(1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12)",
        np.array([[1, 2, 3, 4], [5, 6, 7, 8], [9, 10, 11, 12], [0, 0, 0, 1]], float),
    ),
]


@pytest.mark.parametrize("text,expected", CASES_2D + CASES_3D, ids=lambda x: str(x)[:24])
def test_every_kind_has_its_matrix(text, expected):
    block = parse_block(text)
    assert block.dim == expected.shape[0] - 1
    assert close(block.matrix, expected)
    assert close(block.forward_matrix, expected)
    if abs(np.linalg.det(expected)) > 1e-9:
        assert close(block.inverse_matrix, np.linalg.inv(expected), 1e-9)
        inv = parse_block(text + "^-1")
        assert inv.inverted and close(inv.matrix, np.linalg.inv(expected), 1e-9)


def test_block_fields():
    b = parse_block("R(90deg)")
    assert b == Block("R", (math.pi / 2,), 2, exprs=("90deg",))
    assert b.params == (math.pi / 2,) and b.exprs == ("90deg",) and b.seq is None
    assert not b.inverted and b.enabled


def test_euler_block_is_the_product_of_its_axes():
    e = parse_block("E(ZYX, 30, 20, 10)")
    assert e.seq == "ZYX" and close(e.params, [D(30), D(20), D(10)])
    assert e.exprs == ("30", "20", "10")
    expected = parse_stack("Rz(30) Ry(20) Rx(10)").matrix
    assert close(e.matrix, expected)
    ext = parse_block("E(zyx, 30, 20, 10)")
    assert close(ext.matrix, parse_stack("Rx(10) Ry(20) Rz(30)").matrix)
    assert close(e.matrix[:3, :3], euler.euler_to_matrix("ZYX", [D(30), D(20), D(10)]))


def test_quaternion_is_normalised_for_its_matrix():
    assert close(parse_block("Q(2, 0, 0, 0)").matrix, np.eye(4))
    q = parse_block("Q(3, 1, 2, 0.5)")
    assert q.params == (3, 1, 2, 0.5)  # stored as written
    assert close(q.matrix, quaternion.to_matrix4(quaternion.normalize([3, 1, 2, 0.5])))


def test_rotation_about_a_point_is_t_r_t():
    assert close(parse_block("R(90, 3, 2)").matrix, parse_stack("T(3,2) R(90) T(-3,-2)").matrix)
    a = parse_block("R(60, 1, 1, 0, 2, 0, 0)").matrix
    assert close(a, parse_stack("T(2,0,0) R(60, 1,1,0) T(-2,0,0)").matrix)


# ---- the lecture's worked examples ------------------------------------------------------------


def test_rotation_about_p_worked_example():
    s = parse_stack("T(3, 2) R(90deg) T(-3, -2)")
    assert close(s.matrix, [[0, -1, 5], [1, 0, -1], [0, 0, 1]])
    pts = np.array([[2, 2, 1], [4, 2, 1], [2, 3, 1]], float).T
    assert close((s.matrix @ pts)[:2].T, [[3, 1], [3, 3], [2, 1]])
    assert close(parse_stack("R(pi/2, 3, 2)").matrix, s.matrix)


def test_shear_worked_example():
    m = parse_stack("Sh(1.5, 0)").matrix
    pts = np.array([[0, 0, 1], [2, 0, 1], [0, 2, 1]], float).T
    assert close((m @ pts)[:2].T, [[0, 0], [2, 0], [3, 2]])


# ---- order, dims, dots, inverse, disabled -----------------------------------------------------


def test_blocks_are_in_application_order():
    s = parse_stack("T(3, 2) R(90) S(2, 1)")
    assert [b.kind for b in s.blocks] == ["S", "R", "T"]
    expected = matrices2d.translate2d(3, 2) @ matrices2d.rotate2d(D(90)) @ matrices2d.scale2d(2, 1)
    assert close(s.matrix, expected)
    pre = s.prefix_matrices()
    assert len(pre) == 4 and close(pre[0], np.eye(3))
    assert close(pre[1], matrices2d.scale2d(2, 1)) and close(pre[3], s.matrix)


@pytest.mark.parametrize(
    "text,dim",
    [
        ("T(1, 2)", 2),
        ("T(1, 2, 3)", 3),
        ("S(2)", 2),
        ("R(1)", 2),
        ("R(1, 0, 0, 1)", 3),
        ("Rx(1)", 3),
        ("Q(1, 0, 0, 0)", 3),
        ("M(1,0,0,0,1,0)", 2),
        ("", 2),
        ("S(2) T(1, 2, 3)", None),  # S(k) is 2D only
    ],
)
def test_dimension_is_inferred(text, dim):
    if dim is None:
        with pytest.raises(NotationError):
            parse_stack(text)
    else:
        assert parse_stack(text).dim == dim


def test_declared_dimension():
    assert parse_stack("", dim=3).dim == 3
    assert parse_stack("T(1, 2, 3)", dim=3).matrix.shape == (4, 4)
    with pytest.raises(NotationError) as e:
        parse_stack("T(1, 2)", dim=3)
    assert e.value.column == 1
    assert e.value.message == (
        "T with 2 numbers is a 2D block but the stack is 3D (the stack was declared 3D)"
    )


@pytest.mark.parametrize(
    "text", ["T(1,2)R(30)", "T(1,2) R(30)", "T(1,2) · R(30)", "T(1,2)*R(30)", "T(1,2) ⋅ R(30)"]
)
def test_dots_and_spacing_between_blocks(text):
    assert parse_stack(text).equivalent(parse_stack("T(1, 2) R(30)"))


@pytest.mark.parametrize("suffix", ["^-1", "⁻¹", "^(-1)", "^{-1}", " ^ -1", "^-1.0"])
def test_inverse_spellings(suffix):
    b = parse_block("T(3, 2)" + suffix)
    assert b.inverted
    assert close(b.matrix, matrices2d.translate2d(-3, 2 * -1))
    assert b.label == "T(3, 2)⁻¹" and b.latex == "T(3, 2)^{-1}" and b.to_text() == "T(3, 2)^-1"


def test_inverse_of_shear_is_the_true_inverse_not_the_slide():
    b = parse_block("Sh(1, 0.5)^-1")
    assert close(b.matrix @ matrices2d.shear2d(1, 0.5), np.eye(3))
    assert not close(b.matrix, matrices2d.shear2d(-1, -0.5))  # erratum 2


def test_disabled_block_is_kept_but_left_out():
    s = parse_stack("T(3, 2) ~R(90) S(2, 1)")
    assert len(s.blocks) == 3 and not s.blocks[1].enabled
    assert close(s.matrix, parse_stack("T(3, 2) S(2, 1)").matrix)
    pre = s.prefix_matrices()
    assert close(pre[2], pre[1])
    assert s.to_text() == "T(3, 2) ~R(90deg) S(2, 1)"
    both = parse_block("~T(1, 2)^-1")
    assert not both.enabled and both.inverted and both.to_text() == "~T(1, 2)^-1"


def test_stack_equality_and_dim_checks():
    s = parse_stack("T(1, 2) R(30)")
    assert s == parse_stack("T(1, 2) R(30)")
    assert Stack((), 3).dim == 3
    with pytest.raises(NotationError, match="is a 3D block but the stack is 2D"):
        Stack((parse_block("Rx(1)"),), 2)


# ---- numbers, units and the pi rule ----------------------------------------------------------


@pytest.mark.parametrize(
    "expr,value",
    [
        ("1 + 2 * 3", 7),
        ("(1 + 2) * 3", 9),
        ("2 ** 3 ** 2", 512),
        ("-2 ** 2", -4),
        ("2 ** -1", 0.5),
        ("--3", 3),
        ("+3", 3),
        ("7 / 2", 3.5),
        ("1 - 2 - 3", -4),
        ("8 / 4 / 2", 1),
        ("sqrt(2) / 2", math.sqrt(2) / 2),
        ("sin(pi / 6)", 0.5),
        ("cos(0)", 1),
        ("tan(pi / 4)", 1),
        ("2pi", 2 * math.pi),
        ("π / 2", math.pi / 2),
        ("1e-3", 0.001),
        ("2.5E2", 250),
        (".5", 0.5),
        ("3.", 3),
        ("−1", -1),  # a Unicode minus pasted from a slide
        ("sin(30deg)", 0.5),
    ],
)
def test_expressions(expr, value):
    assert evaluate_expression(expr) == pytest.approx(value, abs=1e-15)


@pytest.mark.parametrize(
    "expr,unit,degrees",
    [
        ("90", "deg", 90),
        ("1", "rad", math.degrees(1)),
        ("pi/2", "deg", 90),  # mentions pi: radians
        ("pi/2", "rad", 90),
        ("90deg", "rad", 90),  # explicit suffix wins
        ("90°", "rad", 90),
        ("90 deg", "rad", 90),
        ("1rad", "deg", math.degrees(1)),
        ("(pi/2)rad", "deg", 90),
        ("45deg + 45deg", "rad", 90),
        ("2 * 45deg", "rad", 90),
        ("180deg / 2", "rad", 90),
        ("-90deg", "rad", -90),
        ("45 + 45", "deg", 90),
        ("2π/4", "deg", 90),
    ],
)
def test_angle_units_and_the_pi_rule(expr, unit, degrees):
    assert math.degrees(evaluate_expression(expr, angle=True, angle_unit=unit)) == pytest.approx(
        degrees, abs=1e-12
    )
    block = parse_block(f"R({expr})", angle_unit=unit)
    assert math.degrees(block.params[0]) == pytest.approx(degrees, abs=1e-12)


def test_angle_unit_applies_to_every_angle_param():
    e = parse_block("E(XYZ, 1, 2, 3)", angle_unit="rad")
    assert e.params == (1, 2, 3)
    assert parse_block("Ref(1)", angle_unit="rad").params == (1,)
    assert parse_block("R(1, 0, 0, 1)", angle_unit="rad").params == (1, 0, 0, 1)
    # only the angle: the axis is not an angle
    assert parse_block("R(90, 3, 2)").params == (math.pi / 2, 3, 2)


def test_bad_angle_unit_argument():
    with pytest.raises(ValueError, match="angle_unit"):
        parse_stack("R(1)", angle_unit="grad")


# ---- labels, latex, printing -------------------------------------------------------------------


@pytest.mark.parametrize(
    "text,label,latex",
    [
        ("R(90)", "R(90°)", r"R(90^\circ)"),
        ("T(3, 2)", "T(3, 2)", "T(3, 2)"),
        ("Sh(1.5, 0)", "Sh(1.5, 0)", "S_H(1.5, 0)"),
        ("Rx(30)", "Rx(30°)", r"R_x(30^\circ)"),
        ("T(3, 2)^-1", "T(3, 2)⁻¹", "T(3, 2)^{-1}"),
        ("S(1/3, -0)", "S(⅓, 0)", r"S(\tfrac{1}{3}, 0)"),
        # The exact forms the matrix panel shows: T(√2, ⅓), not T(1.414, 0.333).
        ("T(sqrt(2), 1/3)", "T(√2, ⅓)", r"T(\sqrt{2}, \tfrac{1}{3})"),
        ("S(0.1234, 2)", "S(0.123, 2)", "S(0.123, 2)"),
        ("R(pi/2, 3, 2)", "R(90°, 3, 2)", r"R(90^\circ, 3, 2)"),
        ("E(ZYX, 30, 20, 10)", "E(ZYX, 30°, 20°, 10°)", r"E_{ZYX}(30^\circ, 20^\circ, 10^\circ)"),
        ("ShX(1, 2)", "ShX(1, 2)", "S_{HX}(1, 2)"),
        ("Ref(45)", "Ref(45°)", r"\mathrm{Ref}(45^\circ)"),
    ],
)
def test_labels_and_latex(text, label, latex):
    b = parse_block(text)
    assert b.label == label
    assert b.latex == latex


def test_stack_label_and_latex_in_written_order():
    s = parse_stack("T(3,2) R(90) T(-3,-2)")
    assert s.label == "T(3, 2) · R(90°) · T(-3, -2)"
    assert s.latex == r"T(3, 2) \cdot R(90^\circ) \cdot T(-3, -2)"


@pytest.mark.parametrize(
    "text,printed",
    [
        ("T(3,2) R(90deg) T(-3,-2)", "T(3, 2) R(90deg) T(-3, -2)"),
        ("R(90)", "R(90deg)"),
        ("R(pi/2)", "R(pi/2)"),
        ("R(90°)", "R(90°)"),
        ("R(45+45)", "R((45+45)deg)"),
        ("R((45+45))", "R((45+45)deg)"),
        ("R(-30)", "R(-30deg)"),
        ("Rx(30) · Ry(20) * Rz(10)", "Rx(30deg) Ry(20deg) Rz(10deg)"),
        ("E(zyx,1,2,3)", "E(zyx, 1deg, 2deg, 3deg)"),
        ("~Sh(sqrt(2), 0)⁻¹", "~Sh(sqrt(2), 0)^-1"),
        ("T(2**3, 1/2)", "T(2**3, 1/2)"),
    ],
)
def test_printing_keeps_the_users_expressions(text, printed):
    s = parse_stack(text)
    assert s.to_text() == printed
    for unit in ("deg", "rad"):
        assert parse_stack(printed, angle_unit=unit).equivalent(s)


def test_printing_an_angle_read_in_radians():
    s = parse_stack("R(1)", angle_unit="rad")
    assert s.to_text() == "R(1rad)"
    assert parse_stack(s.to_text(), angle_unit="deg").equivalent(s)


def test_printing_values_from_code():
    b = Block("R", (math.radians(12.5),), 2)
    assert b.to_text() == "R(12.5deg)"
    b = Block("T", (0.1, -3.0), 2)
    assert b.to_text() == "T(0.1, -3)"
    b = Block("R", (1.0,), 2)
    assert b.to_text() == "R(57.2957795131deg)"  # 12 significant digits in degrees
    assert parse_block(b.to_text(), angle_unit="rad").equivalent(b)


def test_printing_ignores_expressions_that_no_longer_match():
    b = parse_block("T(1, 2)")
    moved = Block("T", (5.0, 2.0), 2, exprs=b.exprs)
    assert moved.to_text() == "T(5, 2)"
    partial = Block("R", (math.pi,), 2, exprs=(None,))
    assert partial.to_text() == "R(180deg)"
    garbage = Block("T", (1.0, 2.0), 2, exprs=("oops(", "2"))
    assert garbage.to_text() == "T(1, 2)"


def test_with_params():
    b = parse_block("R(90, 3, 2)")
    c = b.with_params(a=math.pi)
    assert c.params == (math.pi, 3, 2) and c.exprs == (None, "3", "2")
    assert c.to_text() == "R(180deg, 3, 2)"
    d = b.with_params(0.5, 1, 1)
    assert d.params == (0.5, 1, 1) and d.exprs is None
    assert b.with_params(1.0).params == (1.0,)
    with pytest.raises(TypeError):
        b.with_params(q=1)


# ---- interpolation for the animation ---------------------------------------------------------

INTERPOLATE = [
    "T(3, 2)",
    "R(90)",
    "R(90, 3, 2)",
    "S(2, 3)",
    "S(2)",
    "Sh(1.5, 0)",
    "Ref(30)",
    "M(1, 2, 3, 4, 5, 6)",
    "T(1, 2, 3)",
    "S(2, 1, 3)",
    "R(60, 1, 1, 0, 2, 0, 0)",
    "Rx(30)",
    "Ry(30)",
    "Rz(30)",
    "ShX(1, 2)",
    "ShY(1, 2)",
    "ShZ(1, 2)",
    "Q(1, 1, 0, 0)",
    "E(ZYX, 30, 20, 10)",
    "M(1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12)",
    "T(3, 2)^-1",
    "S(-1, 2)^-1",
    "S(2, 4)^-1",
    "Sh(2, 2)^-1",
    "Sh(1, 0.5)^-1",
    "M(2, 0, 1, 0, 1, 0)^-1",
    "Q(0, 0, 1, 0)^-1",
]


@pytest.mark.parametrize("text", INTERPOLATE)
def test_interpolated_runs_from_identity_to_itself(text):
    b = parse_block(text)
    assert close(b.interpolated(0).matrix, np.eye(b.dim + 1))
    assert b.interpolated(1) == b
    for t in np.linspace(0, 1, 11):
        mid = b.interpolated(t)  # every intermediate block is a valid block
        assert mid.dim == b.dim and mid.enabled == b.enabled
    assert close(b.interpolated(0.999999).matrix, b.matrix, 1e-4)


def test_interpolated_values():
    assert parse_block("R(90)").interpolated(0.5).params == (math.pi / 4,)
    assert parse_block("T(4, 2)").interpolated(0.25).params == (1, 0.5)
    assert parse_block("S(3, 1)").interpolated(0.5).params == (2, 1)
    assert parse_block("Sh(1.5, 0)").interpolated(0.5).params == (0.75, 0)
    half = parse_block("Q(0, 0, 0, 1)").interpolated(0.5)  # 180° about z: halfway is 90°
    assert close(half.matrix, matrices3d.rotate_z(D(90)))
    lerp = parse_block("M(3, 0, 0, 0, 1, 0)").interpolated(0.5)
    assert close(lerp.matrix, matrices2d.scale2d(2, 1))
    assert not parse_block("~T(1, 2)").interpolated(0.5).enabled


def test_is_identity_at_zero():
    assert parse_block("T(1, 2)").is_identity_at_zero
    assert parse_block("Rx(1)").is_identity_at_zero
    assert not parse_block("S(2, 1)").is_identity_at_zero
    assert not parse_block("Q(1, 0, 0, 0)").is_identity_at_zero


# ---- round trips with hypothesis --------------------------------------------------------------

finite = st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False)
nonzero = finite.filter(lambda x: abs(x) > 1e-6)


@st.composite
def blocks(draw, dim):
    kinds = [k for k, spec in KINDS.items() if dim in spec.dims]
    kind = draw(st.sampled_from(kinds))
    spec = KINDS[kind]
    sig = draw(st.sampled_from(spec.arities[dim]))
    seq = draw(st.sampled_from(SEQUENCES)) if kind == "E" else None
    inverted = draw(st.booleans())
    values = [draw(nonzero if inverted and kind == "S" else finite) for _ in sig]
    if kind == "R" and dim == 3:
        assume(math.hypot(*values[1:4]) > 1e-6)
    if kind == "Q":
        assume(math.hypot(*values) > 1e-6)
    if inverted and kind == "Sh":
        assume(abs(1 - values[0] * values[1]) > 1e-6)
    if inverted and kind == "M":
        assume(False)  # a random 6- or 12-number matrix is rarely well conditioned
    return Block(kind, tuple(values), dim, inverted, draw(st.booleans()), None, seq)


@st.composite
def stacks(draw):
    dim = draw(st.sampled_from((2, 3)))
    return Stack(tuple(draw(st.lists(blocks(dim), min_size=1, max_size=5))), dim)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(stacks(), st.sampled_from(("deg", "rad")))
def test_print_then_parse_is_equivalent(stack, unit):
    text = stack.to_text()
    again = parse_stack(text, angle_unit=unit)
    assert again.equivalent(stack), (text, again.to_text())
    assert again.to_text() == parse_stack(again.to_text(), angle_unit="rad").to_text()


plain_number = st.one_of(
    st.integers(-360, 360).map(str),
    st.floats(-100, 100, allow_nan=False).map(lambda x: f"{x:.3f}"),
)
number_text = st.one_of(
    plain_number,
    st.sampled_from(["pi", "π/2", "2pi/3", "sqrt(2)", "sin(1)", "(1+2)", "2**3", "-pi/4"]),
)


@st.composite
def expressions(draw):
    left = draw(number_text)
    if draw(st.booleans()):
        op = draw(st.sampled_from(["+", "-", "*", "/"]))
        right = draw(number_text)
        assume(not (op == "/" and evaluate_expression(right) == 0))
        return f"{left} {op} {right}"
    return left


@st.composite
def stack_texts(draw):
    """Random stack text as a student might type it (2D, to keep the axis valid)."""
    parts = []
    for _ in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(["T", "R", "Rp", "Sh", "Ref", "S"]))
        if kind == "T":
            body = f"T({draw(expressions())}, {draw(expressions())})"
        elif kind == "R":
            unit = draw(st.sampled_from(["", "deg", "°", "rad"]))
            angle = draw(plain_number) + unit if unit else draw(expressions())
            body = f"R({angle})"
        elif kind == "Rp":
            body = f"R({draw(expressions())}, {draw(number_text)}, {draw(number_text)})"
        elif kind == "Sh":
            body = f"Sh({draw(number_text)}, 0)"
        elif kind == "Ref":
            body = f"Ref({draw(expressions())})"
        else:
            body = f"S({draw(number_text)})"
        if kind in ("T", "R", "Rp") and draw(st.booleans()):
            body += draw(st.sampled_from(["^-1", "⁻¹"]))
        if draw(st.booleans()):
            body = "~" + body
        parts.append(body)
    sep = draw(st.sampled_from([" ", " · ", "*", "  "]))
    return sep.join(parts)


@settings(max_examples=300, deadline=None)
@given(stack_texts(), st.sampled_from(("deg", "rad")), st.sampled_from(("deg", "rad")))
def test_parse_print_parse_of_typed_text(text, unit1, unit2):
    first = parse_stack(text, angle_unit=unit1)
    printed = first.to_text()
    second = parse_stack(printed, angle_unit=unit2)
    assert second.equivalent(first), (text, printed)
    assert second.to_text() == printed
    assert close(second.matrix, first.matrix, 1e-9 * max(1, np.max(np.abs(first.matrix))))


# ---- errors: column and wording -----------------------------------------------------------

ERRORS = [
    ("T(3, 2", 7, "expected ')' after 2 arguments of T"),
    ("R(90", 5, "expected ')' after 1 argument of R"),
    ("T(3 4)", 5, "expected ',' or ')' after argument 1 of T, found '4'"),
    ("T(3, 2, 1, 4)", 1, "T takes 2 numbers in 2D or 3 in 3D, got 4"),
    ("R(1, 2)", 1, "R takes 1 or 3 numbers in 2D or 4 or 7 in 3D, got 2"),
    ("S(1, 2, 3, 4)", 1, "S takes 1 or 2 numbers in 2D or 3 in 3D, got 4"),
    ("M(1, 2, 3)", 1, "M takes 6 numbers in 2D or 12 in 3D, got 3"),
    ("Sh(1, 2, 3)", 1, "Sh takes 2 numbers (2D only), got 3"),
    ("Rx(1, 2)", 1, "Rx takes 1 number (3D only), got 2"),
    ("Q(1, 0, 0)", 1, "Q takes 4 numbers (3D only), got 3"),
    ("T()", 1, "T takes 2 numbers in 2D or 3 in 3D, got 0"),
    (
        "E(ZYX, 1)",
        1,
        "E takes an axis sequence and 3 angles, for example E(ZYX, 30deg, 20deg, 10deg); "
        "got 1 angle",
    ),
    ("Rq(3)", 1, "unknown block 'Rq'; did you mean R?"),
    ("T(1, 2) rx(3)", 9, "unknown block 'rx'; did you mean Rx?"),
    ("Shx(1, 2)", 1, "unknown block 'Shx'; did you mean ShX?"),
    ("Foo(1)", 1, "unknown block 'Foo'; the blocks are T, R, S, Sh, Ref, M, Rx, Ry, Rz, "),
    ("T 3", 3, "expected '(' after T, found '3'"),
    ("3", 1, "expected a block such as T(1, 2), found the number 3"),
    ("T(1, 2) )", 9, "expected a block such as T(1, 2), found ')'"),
    ("T(1, 2) $", 9, "unexpected character '$'"),
    ("T(1 × 2, 3)", 5, "unexpected character '×'; use * for multiplication"),
    ("T(3, , 2)", 6, "empty argument 2 of T"),
    ("T(3,)", 5, "empty argument 2 of T"),
    ("T(, 3)", 3, "empty argument 1 of T"),
    ("E(ZYX, , 1, 2)", 8, "empty argument 2 of E"),
    ("T((1 + 2, 3)", 9, "expected ')' to close the '(' at column 3, found ','"),
    ("T(sqrt(2, 3)", 9, "expected ')' to close sqrt( at column 3, found ','"),
    ("T(1/0, 2)", 4, "division by zero: the value would be infinite"),
    ("T(0/0, 2)", 4, "0/0 is not a number (NaN)"),
    ("T(sqrt(-1), 2)", 3, "sqrt of a negative number (-1) is not a real number (NaN)"),
    ("T(1e400, 1)", 3, "the number 1e400 is too large (infinite)"),
    ("T(10**400, 1)", 5, "the power is too large: infinite"),
    ("T(1e300 * 1e300, 1)", 9, "the value at '*' is too large (infinite)"),
    ("T((-8)**(1/3), 1)", 7, "a negative number to a fractional power is not a real number (NaN)"),
    ("T(0**-1, 1)", 4, "0 to a negative power is a division by zero (infinite)"),
    ("R(90, 0, 0, 0)", 7, "the rotation axis is the zero vector (0, 0, 0); give a direction"),
    ("R(90, 0, 0, 0, 1, 2, 3)", 7, "the rotation axis is the zero vector (0, 0, 0)"),
    ("S(0, 1)^-1", 1, "S(0, 1) has no inverse: a zero scale factor flattens the plane"),
    ("S(0)^-1", 1, "S(0) has no inverse: a zero scale factor flattens the plane"),
    ("S(1, 0, 2)⁻¹", 1, "S(1, 0, 2) has no inverse: a zero scale factor flattens space"),
    ("Sh(1, 1)^-1", 1, "Sh(1, 1) has no inverse: shx·shy = 1, so the plane collapses onto a line"),
    ("T(1,2) Sh(2, 0.5)^-1", 8, "Sh(2, 0.5) has no inverse: shx·shy = 1"),
    ("M(1, 2, 3, 2, 4, 6)^-1", 1, "M(1, 2, 3, 2, 4, 6) has no inverse: det = 0"),
    ("Q(0, 0, 0, 0)", 1, "Q(0, 0, 0, 0) is the zero quaternion, which is no rotation"),
    (
        "T(1, 2, 3) Sh(1, 0)",
        12,
        "Sh is a 2D block but the stack is 3D (T at column 1 has 3 numbers)",
    ),
    (
        "Rx(30) T(1, 2)",
        8,
        "T with 2 numbers is a 2D block but the stack is 3D (Rx at column 1 is a 3D block)",
    ),
    ("T(1, 2) · Q(1, 0, 0, 0)", 11, "Q is a 3D block but the stack is 2D (T at column 1 has 2"),
    ("E(XYQ, 1, 2, 3)", 3, "unknown Euler sequence 'XYQ'; did you mean XYZ?"),
    ("E(ZyX, 1, 2, 3)", 3, "unknown Euler sequence 'ZyX'; did you mean ZYX?"),
    ("E(ABC, 1, 2, 3)", 3, "unknown Euler sequence 'ABC' (three axes from X, Y, Z"),
    ("E(30, 1, 2, 3)", 3, "E needs an axis sequence such as ZYX first"),
    ("E(ZYX 1, 2, 3)", 7, "expected ',' after the sequence ZYX, found '1'"),
    ("T(1deg, 2)", 4, "a unit on dx of T, which is not an angle"),
    ("S(2°)", 4, "a unit on k of S, which is not an angle"),
    ("R(pi/2 + 10deg)", 8, "'+' mixes an angle with a unit and a plain number"),
    ("R(10deg * 2deg)", 9, "cannot multiply an angle by an angle"),
    ("R(10 / 2deg)", 6, "cannot divide by an angle with a unit"),
    ("R(90degdeg)", 5, "unknown unit 'degdeg'; did you mean deg?"),
    ("R(90degrees)", 5, "unknown unit 'degrees'; did you mean deg?"),
    ("R(90xyz)", 5, "unknown unit 'xyz'; the units are deg, ° and rad"),
    ("R(90deg rad)", 9, "a second unit 'rad'; the value has one"),
    ("R(deg)", 3, "the unit 'deg' must follow a number"),
    ("R(2 ** 1deg)", 5, "an angle with a unit cannot be used in a power"),
    ("R(sqrt(1deg))", 3, "sqrt of an angle with a unit"),
    ("T(x, 1)", 3, "unknown name 'x'; numbers may use pi, π, sqrt, sin, cos, tan"),
    ("T(sinn(1), 1)", 3, "unknown name 'sinn'; did you mean sin?"),
    ("T(Pi, 1)", 3, "unknown name 'Pi'; did you mean pi?"),
    ("T(sin 1, 1)", 7, "expected '(' after sin"),
    ("T(R, 1)", 3, "expected a number, found the block name R"),
    ("T(2sin(1), 1)", 4, "write * between a number and sin, e.g. 2*sin(x)"),
    ("T(2^3, 1)", 4, "use ** for powers ('^' is only for ^-1 after a block)"),
    ("T(1, 2)^2", 9, "only ^-1 (the inverse) may follow a block"),
    ("T(1, 2)^-2", 10, "only ^-1 (the inverse) may follow a block"),
    ("T(1, 2)^-1^-1", 11, "T is already inverted; invert once"),
    ("~~T(1, 2)", 2, "a second '~'; one '~' disables a block"),
    ("T(1, 2) ~", 10, "expected a block after '~' at column 9"),
    ("· T(1, 2)", 1, "expected a block before '·'"),
    ("T(1, 2) ·", 10, "expected a block after '·' at column 9"),
    ("T(1, 2) · · R(1)", 11, "expected a block after '·' at column 9"),
    ("T(1, 2) * * R(1)", 11, "expected a block after '*' at column 9"),
]


@pytest.mark.parametrize("text,column,message", ERRORS, ids=[e[0] for e in ERRORS])
def test_error_column_and_wording(text, column, message):
    with pytest.raises(NotationError) as info:
        parse_stack(text)
    e = info.value
    assert e.message.startswith(message), e.message
    assert e.column == column, str(e)
    assert str(e) == f"column {column}: {e.message}"
    assert isinstance(e, ValueError)


def test_errors_survive_pickling_and_specs_hash():
    import pickle

    e = pickle.loads(pickle.dumps(NotationError(7, "expected ')'")))
    assert (e.column, e.message, str(e)) == (7, "expected ')'", "column 7: expected ')'")
    assert len({KINDS["T"], KINDS["R"], KINDS["T"]}) == 2


def test_parse_block_errors():
    with pytest.raises(NotationError) as e:
        parse_block("T(1, 2) R(3)")
    assert (e.value.column, e.value.message) == (9, "expected one block, found more: 'R'")
    with pytest.raises(NotationError) as e:
        parse_block("   ")
    assert e.value.column == 4 and "found nothing" in e.value.message


def test_evaluate_expression_errors():
    with pytest.raises(NotationError) as e:
        evaluate_expression("1 + 2)")
    assert (e.value.column, e.value.message) == (6, "unexpected ')' after the expression")
    with pytest.raises(NotationError) as e:
        evaluate_expression("")
    assert e.value.message == "expected a number, found nothing"
    with pytest.raises(NotationError) as e:
        evaluate_expression("3deg")
    assert (e.value.column, e.value.message) == (2, "a unit on a number that is not an angle")
    with pytest.raises(NotationError) as e:
        evaluate_expression("2 +")
    assert (e.value.column, e.value.message) == (4, "expected a number, found the end of the text")


def test_no_eval_of_python():
    for text in ("__import__('os')", "T(__import__, 1)", "T((1).real, 2)", "T([1][0], 2)"):
        with pytest.raises(NotationError):
            parse_stack(text)


@pytest.mark.parametrize(
    "kwargs,message",
    [
        (dict(kind="X", params=(1,), dim=2), "unknown block 'X'"),
        (dict(kind="Rx", params=(1,), dim=2), "Rx is a 3D block, not 2D"),
        (dict(kind="T", params=(1,), dim=2), "T takes 2 numbers in 2D or 3 in 3D, got 1"),
        (dict(kind="T", params=(math.nan, 1), dim=2), "dx of T is not a number (NaN)"),
        (dict(kind="T", params=(1, math.inf), dim=2), "dy of T is infinite"),
        (dict(kind="E", params=(1, 2, 3), dim=3, seq="XYW"), "unknown Euler sequence 'XYW'"),
        (dict(kind="T", params=(1, 2), dim=2, seq="XYZ"), "only E takes a sequence"),
        (dict(kind="T", params=(1, 2), dim=2, exprs=("1",)), "1 expressions for 2 parameters"),
        (dict(kind="S", params=(1, 0), dim=2, inverted=True), "S(1, 0) has no inverse"),
    ],
)
def test_block_construction_is_checked(kwargs, message):
    with pytest.raises(NotationError) as e:
        Block(**kwargs)
    assert e.value.message.startswith(message)


def test_singular_forward_block_is_allowed_but_has_no_inverse_matrix():
    from transforms.errors import SingularMatrixError

    b = parse_block("S(0, 1)")
    assert close(b.matrix, np.diag([0.0, 1, 1]))
    with pytest.raises(SingularMatrixError):
        b.inverse_matrix  # noqa: B018


def test_matrices_are_fresh_copies():
    b = parse_block("T(1, 2)")
    b.matrix[0, 2] = 99
    assert b.matrix[0, 2] == 1
    s = parse_stack("T(1, 2)")
    s.matrix[0, 2] = 99
    assert s.matrix[0, 2] == 1
