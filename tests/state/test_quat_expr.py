"""The quaternion expression language: the lecture's examples, the algebra (hypothesis), scipy and
PyGLM as independent oracles, and every kind of bad input with its column, in both languages."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from pyglm import glm
from scipy.spatial.transform import Rotation

from state import i18n
from state.notation import SEQUENCES, NotationError, evaluate_expression
from state.quat_expr import FUNCTIONS, UNIT_TOL, Note, Result, evaluate
from transforms import euler
from transforms import quaternion as Q

SETTINGS = settings(max_examples=60, deadline=None)


def value(text: str, **kw) -> np.ndarray:
    return evaluate(text, **kw).value


def err(text: str, **kw) -> NotationError:
    with pytest.raises(NotationError) as info:
        evaluate(text, **kw)
    return info.value


def lit(x: float) -> str:
    """A float as text the language reads back exactly."""
    return repr(float(x))


def q_text(q) -> str:
    return "Q(" + ", ".join(lit(c) for c in q) + ")"


def v_text(v) -> str:
    return "V(" + ", ".join(lit(c) for c in v) + ")"


# ---- the lecture -------------------------------------------------------------------------------


def test_120_degrees_about_1_1_1_is_half_of_1_1_1_1():
    r = evaluate("R(120, 1, 1, 1)")
    assert r.kind == "quaternion" and r.is_rotation
    np.testing.assert_allclose(r.value, [0.5, 0.5, 0.5, 0.5], atol=1e-15)
    axis, angle = r.axis_angle()
    np.testing.assert_allclose(axis, np.ones(3) / math.sqrt(3), atol=1e-15)
    assert math.degrees(angle) == pytest.approx(120, abs=1e-12)
    np.testing.assert_allclose(r.matrix(), [[0, 0, 1], [1, 0, 0], [0, 1, 0]], atol=1e-15)


def test_rotating_1_2_3_by_half_of_1_1_1_1_gives_3_1_2():
    for text in ("rotate(R(120, 1, 1, 1), V(1, 2, 3))", "rotate(Q(0.5, 0.5, 0.5, 0.5), V(1,2,3))"):
        r = evaluate(text)
        assert r.kind == "vector" and r.notes == ()
        np.testing.assert_allclose(r.vector, [3, 1, 2], atol=1e-14)
    # rotate is the literal product q·v·q*.
    q = "Q(0.5, 0.5, 0.5, 0.5)"
    np.testing.assert_allclose(value(f"{q} * V(1, 2, 3) * conj({q})"), [0, 3, 1, 2], atol=1e-15)


def test_q_times_its_conjugate_is_the_squared_norm_erratum_6():
    np.testing.assert_allclose(value("Q(1,1,1,1) * conj(Q(1,1,1,1))"), [4, 0, 0, 0])
    np.testing.assert_allclose(value("conj(Q(1,1,1,1)) * Q(1,1,1,1)"), [4, 0, 0, 0])
    assert evaluate("norm(Q(1, 1, 1, 1))**2").scalar == 4
    np.testing.assert_allclose(value("inv(Q(1, 1, 1, 1))"), [0.25, -0.25, -0.25, -0.25])
    np.testing.assert_allclose(value("Q(1,1,1,1) * inv(Q(1,1,1,1))"), [1, 0, 0, 0], atol=1e-15)


def test_complex_numbers_are_the_quaternions_a_plus_bi():
    np.testing.assert_allclose(value("(2 + i) * (1 + i)"), [1, 3, 0, 0])
    np.testing.assert_allclose(value("(2+i)*(1+i)"), value("1 + 3i"))
    # Multiplying by e^{iα} rotates the plane (the lecture's start): i·i = −1 is a half turn.
    z = value("(3 + 4i) * (cos(90deg) + sin(90deg)*i)")
    np.testing.assert_allclose(z, [-4, 3, 0, 0], atol=1e-15)


def test_units_multiply_as_hamilton_wrote():
    for text, expected in [
        ("i*i", [-1, 0, 0, 0]),
        ("j*j", [-1, 0, 0, 0]),
        ("k*k", [-1, 0, 0, 0]),
        ("i*j*k", [-1, 0, 0, 0]),
        ("i*j", [0, 0, 0, 1]),
        ("j*i", [0, 0, 0, -1]),
        ("j*k", [0, 1, 0, 0]),
        ("k*i", [0, 0, 1, 0]),
    ]:
        np.testing.assert_array_equal(value(text), expected, err_msg=text)


# ---- numbers are the notation's ---------------------------------------------------------------


@pytest.mark.parametrize(
    "text",
    ["90", "90deg", "90°", "pi/2", "(pi/2)rad", "1.5707963267948966rad", "45 + 45", "(45+45)deg"],
)
def test_angles_follow_the_notation(text):
    expected = evaluate_expression(text, angle=True)
    q = value(f"R({text}, 0, 0, 1)")
    np.testing.assert_allclose(q, Q.from_axis_angle((0, 0, 1), expected), atol=1e-15)
    np.testing.assert_allclose(q, [math.sqrt(0.5), 0, 0, math.sqrt(0.5)], atol=1e-15)


def test_angle_unit_rad_reads_bare_numbers_as_radians():
    np.testing.assert_allclose(
        value("R(1.5707963267948966, 0, 0, 1)", angle_unit="rad"), value("R(90, 0, 0, 1)")
    )
    np.testing.assert_allclose(value("R(90deg, 0,0,1)", angle_unit="rad"), value("R(90, 0,0,1)"))
    with pytest.raises(ValueError, match="angle_unit"):
        evaluate("i", angle_unit="grad")


def test_number_expressions_and_implicit_products():
    assert evaluate("sqrt(3)/2").scalar == pytest.approx(math.sqrt(3) / 2, abs=0)
    assert evaluate("2pi").scalar == 2 * math.pi
    assert evaluate("2 ** -1").scalar == 0.5
    assert evaluate("-2**2").scalar == -4  # as the notation: the power binds tighter
    np.testing.assert_array_equal(value("3i - 2j + 0.5k"), [0, 3, -2, 0.5])
    np.testing.assert_array_equal(value("1e-3k"), [0, 0, 0, 1e-3])
    np.testing.assert_allclose(value("sqrt(2)/2 + sqrt(2)/2 * k"), value("R(90, 0, 0, 1)"))
    # The typographic forms of the lecture: · for the product, − for minus.
    np.testing.assert_array_equal(value("Q(1,1,1,1)·conj(Q(1,1,1,1))"), [4, 0, 0, 0])
    np.testing.assert_array_equal(value("−i"), [0, -1, 0, 0])


def test_kinds():
    kinds = {
        "2 * 3": "scalar",
        "norm(i)": "scalar",
        "V(1, 2, 3)": "vector",
        "2 * V(1, 2, 3) - V(1, 1, 1)": "vector",
        "-V(1,2,3) / 2": "vector",
        "conj(V(1, 2, 3))": "vector",
        "rotate(i, V(1, 2, 3))": "vector",
        "V(1,0,0) + 1": "quaternion",
        "V(1,0,0) * V(0,1,0)": "quaternion",
        "i": "quaternion",
        "Q(1,2,3,4)": "quaternion",
    }
    for text, kind in kinds.items():
        assert evaluate(text).kind == kind, text
    np.testing.assert_array_equal(value("V(1,0,0) * V(0,1,0)"), [0, 0, 0, 1])  # −v⋅u + v×u
    r = evaluate("V(3, 4, 0)")
    assert r.scalar is None and r.norm == 5 and not r.is_rotation and r.axis_angle() is None
    np.testing.assert_array_equal(r.vector, [3, 4, 0])
    assert evaluate("norm(Q(1,2,2,4))").scalar == 5


def test_powers_of_quaternions_are_repeated_products():
    q = "Q(1, 2, 3, 4)"
    np.testing.assert_allclose(value(f"{q}**3"), value(f"{q}*{q}*{q}"))
    np.testing.assert_allclose(value(f"{q}**-1"), value(f"inv({q})"))
    np.testing.assert_array_equal(value(f"{q}**0"), [1, 0, 0, 0])
    assert evaluate("V(1,2,3)**1").kind == "vector"


def test_euler_angles_all_24_sequences_against_scipy():
    for seq in SEQUENCES:
        q = value(f"E({seq}, 30, -50, 70)")
        np.testing.assert_allclose(
            Q.to_matrix(q), euler.euler_to_matrix(seq, np.radians([30, -50, 70])), atol=1e-12
        )
        x, y, z, w = Rotation.from_euler(seq, [30, -50, 70], degrees=True).as_quat()
        assert abs(abs(q @ [w, x, y, z]) - 1) < 1e-12, seq
    np.testing.assert_allclose(value("E(ZYX, 90, 0, 0)"), value("R(90, 0, 0, 1)"), atol=1e-15)
    np.testing.assert_allclose(value("E(zyx, pi/2, 0, 0)"), value("R(90, 0, 0, 1)"), atol=1e-15)


def test_names_from_the_calculator():
    r = evaluate(
        "rotate(q, v) + t*V(1,0,0)", names={"q": value("R(90, 0, 0, 1)"), "v": (1, 0, 0), "t": 2}
    )
    np.testing.assert_allclose(r.vector, [2, 1, 0], atol=1e-15)
    assert err("rotte(q, v)", names={"q": (1, 0, 0, 0), "v": (1, 0, 0)}).message.endswith(
        "did you mean rotate?"
    )
    assert "did you mean alpha?" in err("alpah", names={"alpha": (1, 0, 0, 0)}).message
    for bad in ({"i": 1}, {"sin": 1}, {"2x": 1}, {"ZYX": 1}, {"q": (1, 2)}, {"q": math.nan}):
        with pytest.raises(ValueError):
            evaluate("1", names=bad)


# ---- rotate, slerp and the notes ---------------------------------------------------------------


def test_rotate_with_a_non_unit_q_also_scales_and_says_so():
    r = evaluate("rotate(Q(1, 1, 1, 1), V(1, 2, 3))")
    np.testing.assert_allclose(r.vector, [12, 4, 8])
    (note,) = r.notes
    assert note.message == (
        "|q| = 2, not 1: q·v·q* rotates v and also scales it by |q|² = 4; "
        "rotate(normalize(q), v) only rotates"
    )
    np.testing.assert_allclose(value("rotate(normalize(Q(1,1,1,1)), V(1,2,3))"), [0, 3, 1, 2])
    # A pure quaternion written as such is a vector for rotate.
    np.testing.assert_allclose(value("rotate(R(90, 0,0,1), 1i)"), [0, 0, 1, 0], atol=1e-15)


def test_slerp_endpoints_midpoint_and_extrapolation():
    a, b = "Q(1, 0, 0, 0)", "R(90, 0, 0, 1)"
    np.testing.assert_allclose(value(f"slerp({a}, {b}, 0)"), [1, 0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(value(f"slerp({a}, {b}, 1)"), value(b), atol=1e-15)
    np.testing.assert_allclose(value(f"slerp({a}, {b}, 0.5)"), value("R(45, 0, 0, 1)"), atol=1e-15)
    r = evaluate(f"slerp({a}, {b}, 1.5)")
    np.testing.assert_allclose(r.value, value("R(135, 0, 0, 1)"), atol=1e-15)
    assert [n.message for n in r.notes] == ["t = 1.5 > 1: slerp extrapolates on beyond r"]
    r = evaluate(f"nlerp({a}, {b}, -0.25)")
    assert [n.message for n in r.notes] == ["t = -0.25 < 0: nlerp extrapolates back beyond q"]
    assert evaluate(f"slerp({a}, {b}, 0.3)").notes == ()


def test_slerp_flips_slerp_long_does_not():
    a, b = "Q(1, 0, 0, 0)", "-R(90, 0, 0, 1)"
    short = evaluate(f"slerp({a}, {b}, 0.5)")
    np.testing.assert_allclose(short.value, value("R(45, 0, 0, 1)"), atol=1e-15)
    assert "slerp uses −r" in short.notes[0].message
    long = evaluate(f"slerp_long({a}, {b}, 0.5)")
    # From 0° the long way to 90° turns through −270°: half of it is −135°.
    np.testing.assert_allclose(long.value, value("R(-135, 0, 0, 1)"), atol=1e-15)
    assert long.notes[0].message.endswith("the long way round, 270° instead of 90°")
    same = evaluate(f"slerp_long({a}, R(90, 0, 0, 1), 0.5)")
    np.testing.assert_allclose(same.value, value("R(45, 0, 0, 1)"), atol=1e-15)
    assert same.notes[0].message == "q·r = 0.707 ≥ 0: slerp_long takes the same path as slerp"
    np.testing.assert_allclose(value(f"nlerp({a}, {b}, 0.5)"), value("R(45, 0, 0, 1)"), atol=1e-15)


def test_slerp_normalises_its_ends_and_says_so():
    r = evaluate("slerp(Q(2, 0, 0, 0), R(90, 0, 0, 1), 1)")
    np.testing.assert_allclose(r.value, value("R(90, 0, 0, 1)"), atol=1e-15)
    assert r.notes[0].message == (
        "slerp uses the unit quaternions normalize(q) and normalize(r) (|q| = 2, |r| = 1)"
    )


def test_notes_speak_the_interface_language():
    r = evaluate("slerp(Q(1,0,0,0), R(90,0,0,1), 2)")
    i18n.set_language("cs")
    assert str(r.notes[0]) == "t = 2 > 1: slerp extrapoluje dál za r"
    assert r.notes[0].message == "t = 2 > 1: slerp extrapolates on beyond r"
    assert isinstance(r.notes[0], Note)


def test_result_is_a_copy_without_negative_zeros():
    r = evaluate("-Q(0, 1, 0, 0)")
    assert str(r.value[0]) == "0.0"
    r.quaternion[1] = 5
    assert r.value[1] == -1
    assert isinstance(r, Result)


# ---- the algebra (hypothesis) ------------------------------------------------------------------

# No tiny non-zero numbers: their products underflow, in the oracles too, which is not the
# algebra under test.
coord = st.floats(-10, 10, allow_nan=False).filter(lambda x: x == 0 or abs(x) > 1e-100)
quats = st.tuples(coord, coord, coord, coord).map(np.array)
nonzero = quats.filter(lambda q: np.linalg.norm(q) > 1e-2)
vectors = st.tuples(coord, coord, coord).map(np.array)
axes = vectors.filter(lambda v: np.linalg.norm(v) > 1e-2)
angles = st.floats(-720, 720, allow_nan=False)


def tol(*qs) -> float:
    return 1e-12 * max(1.0, *(float(np.linalg.norm(q)) for q in qs)) ** len(qs)


@SETTINGS
@given(quats, quats, quats)
def test_the_product_is_associative(p, q, r):
    left = value(f"({q_text(p)} * {q_text(q)}) * {q_text(r)}")
    right = value(f"{q_text(p)} * ({q_text(q)} * {q_text(r)})")
    np.testing.assert_allclose(left, right, rtol=0, atol=tol(p, q, r) * 10)


@SETTINGS
@given(quats, quats)
def test_the_norm_is_multiplicative(p, q):
    pq = evaluate(f"norm({q_text(p)} * {q_text(q)})").scalar
    assert pq == pytest.approx(math.hypot(*p) * math.hypot(*q), rel=1e-12, abs=1e-300)
    # and the product agrees with PyGLM's
    g = glm.dquat(*p) * glm.dquat(*q)
    np.testing.assert_allclose(
        value(f"{q_text(p)} * {q_text(q)}"), [g.w, g.x, g.y, g.z], atol=tol(p, q)
    )


@SETTINGS
@given(nonzero)
def test_q_times_its_inverse_is_one(q):
    for text in (f"{q_text(q)} * inv({q_text(q)})", f"inv({q_text(q)}) * {q_text(q)}"):
        np.testing.assert_allclose(value(text), [1, 0, 0, 0], atol=1e-12)
    np.testing.assert_allclose(
        value(f"{q_text(q)} * conj({q_text(q)})"), [float(q @ q), 0, 0, 0], rtol=1e-12, atol=1e-12
    )


@SETTINGS
@given(angles, axes, vectors)
def test_rotate_equals_the_matrix_times_v_and_the_oracles(angle, axis, v):
    q = f"R({lit(angle)}deg, {', '.join(lit(c) for c in axis)})"
    r = evaluate(q)
    rotated = evaluate(f"rotate({q}, {v_text(v)})")
    assert rotated.notes == ()  # R(...) is a unit quaternion
    scale = max(1.0, float(np.linalg.norm(v)))
    np.testing.assert_allclose(rotated.vector, r.matrix() @ v, rtol=0, atol=1e-12 * scale)
    x, y, z, w = Rotation.from_rotvec(math.radians(angle) * axis / np.linalg.norm(axis)).as_quat()
    assert abs(abs(r.value @ [w, x, y, z]) - 1) < 1e-12
    np.testing.assert_allclose(
        rotated.vector, Rotation.from_quat([x, y, z, w]).apply(v), rtol=0, atol=1e-12 * scale
    )
    g = glm.dquat(*r.value)
    m = glm.mat3_cast(g)  # column-major: m[c][r]
    np.testing.assert_allclose(
        r.matrix(), [[m[c][r] for c in range(3)] for r in range(3)], atol=1e-12
    )
    gv = g * glm.dvec3(*v)
    np.testing.assert_allclose(rotated.vector, [gv.x, gv.y, gv.z], rtol=0, atol=1e-12 * scale)


@SETTINGS
@given(angles, axes, angles, axes)
def test_slerp_hits_its_ends_and_matches_glm(a1, ax1, a2, ax2):
    q = f"R({lit(a1)}, {', '.join(lit(c) for c in ax1)})"
    r = f"R({lit(a2)}, {', '.join(lit(c) for c in ax2)})"
    q0, r0 = value(q), value(r)
    same = 1 if q0 @ r0 >= 0 else -1  # slerp ends at r or −r: the same orientation
    np.testing.assert_allclose(value(f"slerp({q}, {r}, 0)"), q0, atol=1e-12)
    np.testing.assert_allclose(value(f"slerp({q}, {r}, 1)"), same * r0, atol=1e-12)
    for t in (0.25, 0.5, 0.8):
        g = glm.slerp(glm.dquat(*q0), glm.dquat(*r0), t)
        np.testing.assert_allclose(value(f"slerp({q}, {r}, {t})"), [g.w, g.x, g.y, g.z], atol=1e-9)


@SETTINGS
@given(angles, axes, angles, axes, st.floats(-1, 2), st.floats(-1, 2))
def test_slerp_turns_at_constant_angular_speed(a1, ax1, a2, ax2, s, t):
    q = f"R({lit(a1)}, {', '.join(lit(c) for c in ax1)})"
    r = f"R({lit(a2)}, {', '.join(lit(c) for c in ax2)})"
    d = abs(float(value(q) @ value(r)))
    assume(d < 1 - 1e-6)  # distinct orientations
    full = math.acos(d)  # half the angle between the two orientations
    assume(abs(s - t) * full < math.pi - 1e-6)  # beyond a half circle the 4D angle wraps
    qs, qt = value(f"slerp({q}, {r}, {lit(s)})"), value(f"slerp({q}, {r}, {lit(t)})")
    # The 4D angle between slerp(s) and slerp(t) is |s − t| times the whole one.
    between = 2 * math.atan2(np.linalg.norm(qs - qt), np.linalg.norm(qs + qt))
    assert between == pytest.approx(abs(s - t) * full, abs=1e-9)


# ---- bad input: where and why ------------------------------------------------------------------


@pytest.mark.parametrize(
    "text, column, message",
    [
        ("", 1, "expected an expression, found nothing"),
        ("   ", 4, "expected an expression, found nothing"),
        ("Q(1, 2, 3)", 1, "Q takes 4 arguments (w, x, y, z), got 3"),
        ("norm(i, j)", 1, "norm takes 1 argument (q), got 2"),
        ("slerp(i, j)", 1, "slerp takes 3 arguments (q, r, t), got 2"),
        ("Q(1,5, 0, 0, 0)", 1, "got 5 — the decimal point is '.', write 1.5"),
        ("1,5", 2, "unexpected ',' after the expression — the decimal point is '.', write 1.5"),
        ("Q(1, 2, 3, 4", 13, "expected ')' to close Q( at column 1, found the end of the text"),
        ("Q(1,,3,4)", 5, "empty argument 2 of Q"),
        ("(1 + i", 7, "expected ')' to close the '(' at column 1"),
        ("(2+i)(1+i)", 6, "expected an operator before '(': write * for a product"),
        ("2 q", 3, "expected an operator before 'q'"),
        ("i j", 3, "expected an operator before 'j'"),
        ("1 + ", 5, "expected a value, found the end of the text"),
        ("i ^ 2", 3, "unexpected character '^'; use ** for powers"),
        ("i × j", 3, "unexpected character '×'; write * for the product"),
        ("inv(i)⁻¹", 7, "unexpected character '⁻¹'; write inv(q) for the inverse q⁻¹"),
        ("i # j", 3, "unexpected character '#'"),
        ("conjj(i)", 1, "unknown name 'conjj'; did you mean conj?"),
        ("Rotate(i, V(1,0,0))", 1, "unknown name 'Rotate'; did you mean rotate?"),
        ("q", 1, "unknown name 'q'; did you mean Q?"),
        ("i + xyz", 5, "unknown name 'xyz'; the names are Q, R, E, V, conj"),
        ("nan", 1, "'nan' is not a finite number"),
        ("inf * i", 1, "'inf' is not a finite number"),
        ("norm", 5, "expected '(' after norm: norm(q)"),
        ("deg", 1, "the unit 'deg' must follow a number"),
        ("i deg", 3, "the unit 'deg' must follow a number"),
        ("2deg * i", 2, "a unit on a number that is not an angle"),
        ("Q(90deg, 0, 0, 0)", 5, "a unit on a number that is not an angle"),
        ("90degrees * i", 3, "unknown unit 'degrees'; did you mean deg?"),
        ("2sqrt(2)", 2, "write * between a number and sqrt"),
        ("1e400 * i", 1, "the number 1e400 is too large (infinite)"),
        ("1/0 * i", 2, "division by zero"),
        ("i/(norm(i) - 1)", 2, "division by zero"),
        ("sqrt(-1)", 1, "sqrt of a negative number (-1) is not a real number (NaN)"),
        ("sqrt(norm(i) - 2)", 1, "sqrt of a negative number (-1) is not a real number (NaN)"),
        ("sqrt(i)", 1, "sqrt takes a number, got a quaternion"),
        ("Q(1e200,0,0,0) * Q(1e200,0,0,0)", 16, "the value at '*' is too large (infinite)"),
        ("Q(1e300,0,0,0) + Q(1e308,0,0,0)*10", 32, "the value at '*' is too large (infinite)"),
        ("Q(1e300,1,0,0)**5", 15, "the value at '**' is too large (infinite)"),
        ("norm(Q(1e300,0,0,0)) ** 2", 22, "the value at '**' is too large (infinite)"),
        ("R(90, 0, 0, 0)", 7, "the rotation axis of R is the zero vector (0, 0, 0)"),
        ("R(norm(i), 1, 0, 0)", 3, "the angle of R must be a number expression"),
        ("E(ZYX, norm(i), 0, 0)", 8, "the angle of E must be a number expression"),
        ("E(ZZY, 1, 2, 3)", 3, "unknown Euler sequence 'ZZY'; did you mean XZY?"),
        ("E(Zyx, 1, 2, 3)", 3, "did you mean ZYX?"),
        ("E(30, 1, 2, 3)", 3, "E needs an axis sequence such as ZYX first"),
        ("E(XYZ 1, 2, 3)", 7, "expected ',' between the sequence XYZ and the angles, found '1'"),
        ("E(XYZ, 1, 2)", 1, "E takes 4 arguments (SEQ, a, b, c), got 3"),
        ("inv(Q(0, 0, 0, 0))", 1, "the zero quaternion has no inverse"),
        ("inv(0)", 1, "0 has no inverse"),
        ("normalize(V(0, 0, 0))", 1, "the zero quaternion has no direction"),
        ("Q(0,0,0,0) ** -1", 12, "the zero quaternion to a negative power has no inverse"),
        ("rotate(Q(0, 0, 0, 0), V(1, 2, 3))", 8, "rotate needs a rotation for q, got the zero"),
        ("rotate(V(1, 0, 0), V(1, 2, 3))", 8, "got the vector V(1, 0, 0); a vector is the pure"),
        ("rotate(2, V(1, 2, 3))", 8, "rotate needs a rotation for q, got the number 2"),
        ("rotate(i, 2)", 11, "its second argument must be V(x, y, z), got the number 2"),
        ("rotate(i, Q(1, 2, 3, 4))", 11, "got a quaternion with w = 1"),
        ("slerp(i, V(0, 1, 0), 0.5)", 10, "slerp needs a rotation for r, got the vector"),
        ("slerp(i, j, V(1, 0, 0))", 13, "t of slerp must be a number, got a vector"),
        ("slerp(i, j, k)", 13, "t of slerp must be a number, got a quaternion"),
        ("slerp_long(i, -i, 0.5)", 1, "slerp_long: the second quaternion is the negative"),
        ("V(1, i, 0)", 6, "y of V must be a number, got a quaternion"),
        ("Q(1, 2, 3, 4) / Q(1, 1, 0, 0)", 15, "dividing by a quaternion is ambiguous"),
        ("(1 + i) / (0 * i)", 9, "division by zero"),
        ("1e-200 * Q(1e-200, 0, 0, 0)", 8, "too small to compute with (it underflows to 0)"),
        ("inv(Q(1e-320, 0, 0, 0))", 1, "is too large (infinite)"),
        ("i ** j", 3, "the exponent must be a number, got a quaternion"),
        ("i ** 0.5", 3, "a quaternion to a power needs a whole exponent"),
        ("(norm(i) - 2) ** 0.5", 15, "a negative number to a fractional power"),
        ("(norm(i) - 1) ** -1", 15, "0 to a negative power is a division by zero"),
        ("(" * 5000 + "1" + ")" * 5000, 1, "nested too deeply"),
    ],
)
def test_bad_input_names_the_column(text, column, message):
    e = err(text)
    assert e.column == column, e.message
    assert message in e.message
    assert str(e).startswith(f"column {column}: ")


def test_every_message_is_also_czech():
    texts = [
        "",
        "Q(1, 2, 3)",
        "Q(1,5, 0, 0, 0)",
        "Q(1, 2, 3, 4",
        "(2+i)(1+i)",
        "i × j",
        "conjj(i)",
        "nan",
        "R(90, 0, 0, 0)",
        "R(norm(i), 1, 0, 0)",
        "rotate(V(1, 0, 0), V(1, 2, 3))",
        "rotate(i, Q(1, 2, 3, 4))",
        "slerp(i, j, k)",
        "i / j",
        "i ** 0.5",
        "inv(Q(0, 0, 0, 0))",
        "Q(1e200,0,0,0) * Q(1e200,0,0,0)",
        "E(XYZ 1, 2, 3)",
        "E(ZZY, 1, 2, 3)",
        "1e400 * i",
        "1,5",
    ]
    english = {t: err(t) for t in texts}
    i18n.set_language("cs")
    for text, e in english.items():
        czech = str(e)
        assert czech.startswith(f"sloupec {e.column}: "), czech
        assert czech != e.localized("en"), (text, czech)
        assert e.message == err(text).message  # the English message does not change
    assert str(err("Q(1, 2, 3)")) == "sloupec 1: Q potřebuje 4 argumenty (w, x, y, z), zadáno: 3"
    assert str(err("Q(1,5, 0, 0, 0)")).endswith("— desetinná místa se oddělují tečkou: napište 1.5")
    assert "konec textu" in str(err("Q(1, 2"))


def test_a_message_asked_for_in_czech_is_czech_in_every_part_whatever_the_interface():
    # A lesson check words an error in the lesson's language, not the interface's: the nested
    # parts (the end of the text, a hint, an inner message, the alternatives) follow it.
    assert i18n.language() == "en"
    assert err("Q(1, 2").localized("cs").endswith("nalezeno: konec textu")
    assert (
        err("i × j")
        .localized("cs")
        .endswith("součin (čísel i Hamiltonův součin kvaternionů) pište *")
    )
    assert err("2 ⁻¹").localized("cs").endswith("inverzi q⁻¹ pište inv(q)")
    assert err("V(1,5,2,0)").localized("cs") == (
        "sloupec 1: V potřebuje 3 argumenty (x, y, z), zadáno: 4 — desetinná místa se oddělují "
        "tečkou: napište 1.5 nebo 5.2 nebo 2.0"
    )
    assert err("V(1,5,2,0)").message == (
        "V takes 3 arguments (x, y, z), got 4 — the decimal point is '.', write 1.5 or 5.2 or 2.0"
    )
    i18n.set_language("cs")
    assert err("Q(1, 2").localized("en").endswith("found the end of the text")


def test_functions_describe_themselves():
    assert FUNCTIONS["slerp"].signature == "slerp(q, r, t)"
    assert set(FUNCTIONS) >= {"Q", "R", "E", "V", "conj", "inv", "norm", "normalize", "rotate"}
    i18n.set_language("cs")
    for spec in FUNCTIONS.values():
        assert i18n.tr(spec.summary) != spec.summary, spec.name
    assert UNIT_TOL == 1e-9


def test_dividing_by_a_quaternion_that_commutes_is_the_one_quotient():
    # QA: w = (1 + 3i)/(2 + i) was refused as ambiguous, but complex numbers commute, and so
    # do quaternions whose vector parts are parallel: q·r⁻¹ = r⁻¹·q.
    z = complex(1, 3) / complex(2, 1)
    np.testing.assert_allclose(value("(1 + 3i) / (2 + i)"), [z.real, z.imag, 0, 0], atol=1e-15)
    np.testing.assert_allclose(value("2 / (1 + i)"), [1, -1, 0, 0], atol=1e-15)
    q, r = np.array([1.0, 2, 4, 6]), np.array([3.0, 1, 2, 3])
    got = value(f"{q_text(q)} / {q_text(r)}")
    np.testing.assert_allclose(got, Q.qmul(q, Q.inverse(r)), atol=1e-15)
    np.testing.assert_allclose(got, Q.qmul(Q.inverse(r), q), atol=1e-15)


def test_locate_points_at_the_part_that_holds():
    from state.quat_expr import locate

    def has_jk(q):
        return q[2] != 0 or q[3] != 0

    assert locate("2+3j", has_jk) == 4
    assert locate("2 + 3i + k * 1", has_jk) == 10
    assert locate("Q(1, 0, 2, 0)", has_jk) == 1
    assert locate("2 + 3i", has_jk) is None
    assert locate("E(ZYX, 90, 0, 0) * 2", lambda q: q[3] != 0) == 1
