"""The quaternion lab's state: the document's intents, undo and bad input; what the calculator,
the complex numbers and the interpolation show, against PyGLM and scipy; the arcball session."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from pyglm import glm
from scipy.spatial.transform import Rotation

from state import files
from state.notation import NotationError
from state.quaternion.arcball import ArcballSession, readout
from state.quaternion.calculator import IJK_TABLE, UNITS, calculate
from state.quaternion.complex import ComplexProduct
from state.quaternion.document import (
    QuaternionContent,
    QuaternionDocument,
    evaluate_field,
)
from state.quaternion.interpolation import Interpolation
from transforms import quaternion as Q

SETTINGS = settings(max_examples=80, deadline=None)
comp = st.floats(-3.0, 3.0, allow_nan=False)
quats = st.tuples(comp, comp, comp, comp).map(np.array)


def glm_q(q):
    return glm.dquat(*[float(c) for c in q])  # glm.dquat(w, x, y, z): our order


def glm_mat3(q):
    m = glm.mat3_cast(glm.normalize(glm_q(q)))
    return np.array([[m[c][r] for c in range(3)] for r in range(3)])  # column-major


def scipy_rot(q) -> Rotation:
    w, x, y, z = q
    return Rotation.from_quat([x, y, z, w])  # scipy: (x, y, z, w)


# ---- the document ---------------------------------------------------------------------------


def test_a_fresh_document_is_valid_and_its_values_are_computed_once():
    doc = QuaternionDocument()
    v = doc.values()
    np.testing.assert_allclose(v["q"], [0.5, 0.5, 0.5, 0.5], atol=1e-15)
    np.testing.assert_allclose(v["v"], [1, 2, 3])
    assert doc.calculator() is doc.calculator()
    assert doc.interpolation() is doc.interpolation()
    assert doc.complex().product == (1 + 3j)


def test_set_text_is_one_undo_step_and_announces_only_its_part():
    doc = QuaternionDocument()
    heard = []
    doc.calculator_changed.connect(lambda: heard.append("calc"))
    doc.interpolation_changed.connect(lambda: heard.append("interp"))
    doc.changed.connect(lambda: heard.append("changed"))
    doc.set_text("q", "Q(1, 1, 1, 1)")
    assert heard == ["calc", "changed"]
    assert doc.undo_stack.undo_label == "Edit q"
    doc.set_text("q", "Q(1, 1, 1, 1)")  # no change, no step
    assert len(doc.undo_stack) == 1
    doc.undo_stack.undo()
    assert doc.content.q == QuaternionContent().q


def test_typing_merges_into_one_step_per_visit():
    doc = QuaternionDocument()
    for text in ("Q(", "Q(1", "Q(1, 0, 0, 0)"):
        try:
            doc.set_text("q", text, merge_key=("field", "q", 1))
        except NotationError:
            pass
    assert doc.content.q == "Q(1, 0, 0, 0)" and len(doc.undo_stack) == 1


@pytest.mark.parametrize(
    "field, text, column, words",
    [
        ("q", "Q(1, 2, 3", 10, "expected ')'"),
        ("q", "Q(1, 2, 3, nan)", 12, "not a finite number"),
        ("q", "inv(Q(0, 0, 0, 0))", 1, "no inverse"),
        ("q", "normalize(0)", 1, "normalised"),
        ("q", "R(30, 0, 0, 0)", 1, "zero vector"),
        ("q", "Q(1, 2) ~ 3", 1, "takes 4 arguments"),
        ("v", "Q(1, 0, 0, 0)", 1, "must be a vector"),
        ("z", "1 + j", 5, "no j or k part"),
        ("z", "2+3j", 4, "no j or k part"),
        ("key0", "Q(0, 0, 0, 0)", 1, "zero quaternion is none"),
        ("key1", "2", 1, "got the number 2"),
        ("key1", "V(1, 0, 0)", 1, "got the vector"),
    ],
)
def test_bad_input_names_the_column_and_keeps_the_last_good_state(field, text, column, words):
    doc = QuaternionDocument()
    before = doc.content
    with pytest.raises(NotationError) as info:
        doc.set_text(field, text)
    assert words in str(info.value)
    if column > 1:
        assert info.value.column == column, str(info.value)
    assert doc.content == before and len(doc.undo_stack) == 0


def test_a_zero_q_is_fine_for_the_algebra_but_no_rotation():
    doc = QuaternionDocument()
    doc.set_text("q", "Q(0, 0, 0, 0)")
    c = doc.calculator()
    assert c.norm == 0 and c.inverse is None and c.normalized is None and c.rotation_q is None
    assert "no inverse" in c.problems["inverse"] and c.vector is None


@pytest.mark.parametrize("text", ["Q(1e300, 0, 0, 0)", "1e-300 * i", "Q(1e101, 0, 0, 0)"])
def test_a_q_whose_square_or_inverse_would_not_be_a_number_is_refused(text):
    # QA: q = Q(1e300, 0, 0, 0) showed q⁻¹ = 0, |q|² = ∞ and q·q* = ∞; quat refuses such
    # results ("too large"), and so does the calculator, at the field.
    doc = QuaternionDocument()
    before = doc.content
    with pytest.raises(NotationError) as info:
        doc.set_text("q", text)
    assert ("too large" in str(info.value)) != ("too small" in str(info.value))
    assert doc.content == before
    for field in ("r", "v", "z", "w"):
        big = "V(1e300, 0, 0)" if field == "v" else "1e300"
        with pytest.raises(NotationError, match="too large"):
            doc.set_text(field, big)
    # Up to the limit, every value the calculator shows is a finite number.
    doc.set_text("q", "Q(1e99, 0, 0, 0)")
    doc.set_text("v", "V(1e99, 0, 0)")
    c = doc.calculator()
    for value in (
        c.norm_squared,
        c.q_times_conjugate,
        c.inverse,
        c.vector.qvq,
        c.product.components,
    ):
        assert np.all(np.isfinite(value)) and np.any(value)


def test_r_may_use_q_and_the_edit_that_breaks_r_is_refused():
    doc = QuaternionDocument()
    doc.set_text("q", "Q(1, 1, 1, 1)")
    doc.set_text("r", "conj(q) / 4")
    np.testing.assert_allclose(doc.values()["r"], [0.25, -0.25, -0.25, -0.25])
    with pytest.raises(NotationError) as info:
        doc.set_text("r", "q * z")  # z is not a name r may use
    assert "unknown name" in str(info.value)


def test_orientation_t_and_shortest():
    doc = QuaternionDocument()
    doc.set_orientation([0, 0, 0, 2])
    assert doc.content.orientation == (0.0, 0.0, 0.0, 1.0)
    with pytest.raises(ValueError, match="non-zero"):
        doc.set_orientation([0, 0, 0, 0])
    with pytest.raises(ValueError, match="finite"):
        doc.set_t(float("nan"))
    doc.set_t(1.5)  # extrapolation is allowed (with a note)
    assert any("extrapolates" in n.message for n in doc.interpolation().notes(1.5))
    doc.set_shortest(False)
    assert doc.content.shortest is False
    with pytest.raises(ValueError, match="unknown object"):
        doc.set_object("teapot")


def test_set_key_from_the_arcball_writes_an_exact_text():
    doc = QuaternionDocument()
    q = Q.from_axis_angle((1, 2, 3), 0.7)
    doc.set_key(1, q)
    np.testing.assert_array_equal(doc.values()["key1"], q)


def test_file_round_trip_and_damaged_files(tmp_path):
    doc = QuaternionDocument()
    doc.set_text("q", "R(45, 0, 1, 0)")
    doc.set_orientation(Q.from_axis_angle((0, 0, 1), 1.0))
    path = tmp_path / "q.tlab"
    files.save_document(path, "quaternion", doc)
    data = json.loads(path.read_text())
    assert data["lab"] == "quaternion" and data["version"] == 2
    other = QuaternionDocument()
    files.open_document(path, "quaternion", other)
    assert other.content == doc.content
    other.undo_stack.undo()
    assert other.content == QuaternionContent()
    for bad, words in (
        ({"q": "Q(1,"}, "'q'"),
        ({"colour": 1}, "unknown keys"),
        ({"orientation": [0, 0, 0, 0]}, "orientation"),
        ({"t": "half"}, "t must be"),
        ({"q": 5}, "'q' must be a text"),
    ):
        with pytest.raises(ValueError, match=words):
            other.load_dict(bad)
    assert other.content == QuaternionContent()


def test_reset_is_one_undo_step():
    doc = QuaternionDocument()
    doc.set_text("q", "i")
    doc.reset()
    assert doc.content == QuaternionContent() and doc.undo_stack.undo_label == "New document"


def test_settings_are_no_content():
    doc = QuaternionDocument()
    heard = []
    doc.changed.connect(lambda: heard.append(1))
    doc.update_settings(decimals=5, compare_trackball=True)
    assert heard == [] and len(doc.undo_stack) == 0
    with pytest.raises(ValueError, match="constraint_frame"):
        doc.update_settings(constraint_frame="world")


# ---- the calculator, against PyGLM and scipy ------------------------------------------------


@SETTINGS
@given(quats, quats)
def test_the_product_in_both_forms_is_glms(q, r):
    c = calculate(q, r, (1, 2, 3))
    expected = glm_q(q) * glm_q(r)
    np.testing.assert_allclose(
        c.product.components, [expected.w, expected.x, expected.y, expected.z], atol=1e-9
    )
    np.testing.assert_allclose(c.product.scalar_vector, c.product.components, atol=1e-9)
    assert c.product.forms_agree
    # The parts of ⟨s1s2 − v1·v2, s1v2 + s2v1 + v1×v2⟩ add up to the product.
    p = c.product
    np.testing.assert_allclose(p.s1s2 - p.v1_dot_v2, p.components[0], atol=1e-9)
    np.testing.assert_allclose(p.s1v2 + p.s2v1 + p.v1_cross_v2, p.components[1:], atol=1e-9)


@SETTINGS
@given(quats)
def test_conjugate_norm_inverse_and_q_qstar(q):
    assume(np.linalg.norm(q) > 1e-3)
    c = calculate(q, (1, 0, 0, 0), (1, 0, 0))
    g = glm_q(q)
    assert math.isclose(c.norm, glm.length(g), rel_tol=1e-12)
    inv = glm.inverse(g)
    np.testing.assert_allclose(c.inverse, [inv.w, inv.x, inv.y, inv.z], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(Q.qmul(q, c.inverse), [1, 0, 0, 0], atol=1e-9)
    # Erratum 6: q·q* = q*·q = |q|², a real number, 1 only for a unit q.
    np.testing.assert_allclose(c.q_times_conjugate, [c.norm_squared, 0, 0, 0], atol=1e-9)
    np.testing.assert_allclose(c.conjugate_times_q, [c.norm_squared, 0, 0, 0], atol=1e-9)
    assert c.is_unit == (abs(c.norm - 1) <= 1e-9)


def test_erratum_6_for_the_lectures_example():
    c = calculate((1, 1, 1, 1), (1, 0, 0, 0), (0, 0, 1))
    assert c.norm_squared == 4 and not c.is_unit
    np.testing.assert_array_equal(c.q_times_conjugate, [4, 0, 0, 0])
    np.testing.assert_allclose(c.inverse, [0.25, -0.25, -0.25, -0.25])


@SETTINGS
@given(quats, st.tuples(comp, comp, comp).map(np.array))
def test_q_v_qstar_step_by_step_against_scipy(q, v):
    assume(np.linalg.norm(q) > 1e-2)
    c = calculate(q, (1, 0, 0, 0), v)
    s = c.vector
    expected = scipy_rot(q / np.linalg.norm(q)).apply(v)
    np.testing.assert_allclose(s.rotated, expected, atol=1e-9)
    np.testing.assert_allclose(s.by_matrix, expected, atol=1e-9)
    assert abs(s.qvq[0]) < 1e-9 * max(1.0, s.scale)  # the real part of q·v·q* is 0
    np.testing.assert_allclose(s.qvq[1:], s.scale * expected, atol=1e-8 * max(1, s.scale))
    np.testing.assert_allclose(s.qv, Q.qmul(q, (0, *v)), atol=1e-12)


def test_the_lectures_vector_example():
    c = calculate((0.5, 0.5, 0.5, 0.5), (1, 0, 0, 0), (1, 2, 3))
    np.testing.assert_allclose(c.vector.rotated, [3, 1, 2], atol=1e-12)
    np.testing.assert_allclose(c.rotation_q.matrix, [[0, 0, 1], [1, 0, 0], [0, 1, 0]], atol=1e-15)


@SETTINGS
@given(quats)
def test_q_and_minus_q_and_the_slides_transpose(q):
    assume(np.linalg.norm(q) > 1e-2)
    c = calculate(q, (1, 0, 0, 0), (1, 0, 0))
    np.testing.assert_allclose(c.rotation_q.matrix, glm_mat3(q), atol=1e-12)
    np.testing.assert_allclose(c.rotation_neg_q.matrix, c.rotation_q.matrix, atol=1e-12)
    # Erratum 4: the slide's R(q) is the transpose, which is the rotation of q*.
    np.testing.assert_allclose(c.slide_matrix, c.rotation_q.matrix.T, atol=1e-12)
    np.testing.assert_allclose(c.slide_rotation.matrix, c.slide_matrix, atol=1e-12)
    np.testing.assert_allclose(
        c.slide_matrix, scipy_rot(q / np.linalg.norm(q)).inv().as_matrix(), atol=1e-9
    )


def test_composition_r_after_q_is_r_times_q():
    q = Q.from_axis_angle((0, 0, 1), math.pi / 2)
    r = Q.from_axis_angle((1, 0, 0), math.pi / 2)
    c = calculate(q, r, (1, 0, 0))
    first_q_then_r = scipy_rot(r) * scipy_rot(q)  # scipy: a * b applies b first
    np.testing.assert_allclose(c.first_q_then_r.matrix, first_q_then_r.as_matrix(), atol=1e-12)
    np.testing.assert_allclose(c.reverse.components, [0.5, 0.5, -0.5, 0.5], atol=1e-12)
    np.testing.assert_allclose(c.product.components, [0.5, 0.5, 0.5, 0.5], atol=1e-12)


def test_the_ijk_table_is_hamiltons():
    units = {"1": (1, 0, 0, 0), "i": (0, 1, 0, 0), "j": (0, 0, 1, 0), "k": (0, 0, 0, 1)}
    for a, row in zip(UNITS, IJK_TABLE):
        for b, (sign, unit) in zip(UNITS, row):
            expected = (-1 if sign == "-" else 1) * np.array(units[unit])
            np.testing.assert_array_equal(Q.qmul(units[a], units[b]), expected)


# ---- complex numbers ------------------------------------------------------------------------


def test_complex_product_and_its_blocks():
    c = ComplexProduct.of((2, 1), (1, 1))
    assert c.product == 1 + 3j and math.isclose(c.modulus, math.sqrt(2))
    assert math.isclose(c.angle, math.pi / 4)
    np.testing.assert_allclose(c.matrix @ [2, 1], [1, 3])
    assert c.blocks() == "R(45deg) S(1.41421)" and not c.is_unit
    unit = ComplexProduct.of((1, 0), (math.cos(0.3), math.sin(0.3)))
    assert unit.is_unit and unit.blocks() == f"R({math.degrees(0.3):.6g}deg)"
    np.testing.assert_allclose([unit.product.real, unit.product.imag], Q.rotate_complex(1, 0, 0.3))
    zero = ComplexProduct.of((2, 1), (0, 0))
    assert zero.angle is None and zero.product == 0


# ---- the interpolation's samples ------------------------------------------------------------


def test_interpolation_samples_notes_and_the_shortest_path():
    q0, q1 = Q.identity(), Q.from_axis_angle((0, 0, 1), math.radians(240))
    short = Interpolation(q0, q1, True)
    assert short.flipped and math.isclose(math.degrees(short.slerp_angle), 120)
    np.testing.assert_allclose(short.speeds["slerp"], 120, rtol=1e-9)
    long = Interpolation(q0, q1, False)
    assert not long.flipped and math.isclose(math.degrees(long.slerp_angle), 240)
    np.testing.assert_allclose(long.speeds["slerp"], 240, rtol=1e-9)
    assert "long way" in long.notes(0.5)[0].message
    assert "uses −q₂" in short.notes(0.5)[0].message
    paths = short.paths["slerp"]
    np.testing.assert_allclose(np.linalg.norm(paths, axis=1), 1)
    np.testing.assert_allclose(paths[0], [1, 0, 0]) and np.testing.assert_allclose(
        paths[-1], Q.rotate_vector(q1, [1, 0, 0]), atol=1e-12
    )
    # The matrix lerp leaves the sphere: its nose path is shorter than 1 in between.
    assert np.linalg.norm(short.paths["matrix"][50]) < 0.9
    assert short.determinant(0.5) < 0.5
    mats = short.matrices(0.25)
    assert set(mats) == {"slerp", "nlerp", "matrix", "euler"}


def test_nlerp_of_q_and_minus_q_without_the_flip_has_no_middle():
    q = Q.from_axis_angle((0, 1, 0), 0.5)
    interp = Interpolation(q, -q, False)
    assert interp.matrices(0.5)["nlerp"] is None
    assert np.isnan(interp.paths["nlerp"][50]).all()
    assert any("zero quaternion" in n.message for n in interp.notes(0.5))


# ---- the arcball session --------------------------------------------------------------------


def _drag(session, points, constrained=False):
    session.press(*points[0], constrained=constrained)
    for p in points[1:]:
        session.move(*p)
    session.release(*points[-1])


def test_a_drag_is_one_undo_step_and_turns_twice_the_arc():
    doc = QuaternionDocument()
    s = ArcballSession(doc, 400, 400)
    s.press(200, 200)
    s.move(300, 200)
    drag = s.drag
    theta = drag.arc_angle
    assert math.isclose(math.degrees(drag.rotation_angle), 2 * math.degrees(theta))
    axis, angle = Q.to_axis_angle(doc.orientation)
    assert math.isclose(angle, 2 * theta) and np.allclose(axis, [0, 1, 0])
    r = readout(s)
    assert math.isclose(r.dot, math.cos(theta)) and np.allclose(r.cross, [0, math.sin(theta), 0])
    s.move(380, 200)
    s.release(380, 200)
    assert s.drag is None and len(doc.undo_stack) == 1
    assert doc.undo_stack.undo_label == "Drag arcball"
    doc.undo_stack.undo()
    np.testing.assert_array_equal(doc.orientation, [1, 0, 0, 0])


def test_a_drag_back_to_its_start_leaves_no_step_and_a_loop_no_turn():
    doc = QuaternionDocument()
    s = ArcballSession(doc, 400, 400)
    loop = [
        (200 + 80 * math.cos(a), 200 + 80 * math.sin(a)) for a in np.linspace(0, 2 * math.pi, 50)
    ]
    loop[-1] = loop[0]  # back on the very pixel, as a mouse comes back
    doc.update_settings(compare_trackball=True)
    _drag(s, loop)
    np.testing.assert_allclose(doc.orientation, [1, 0, 0, 0], atol=1e-12)
    assert len(doc.undo_stack) == 0
    assert math.degrees(s.trackball_difference()) > 5  # the naive trackball stayed turned
    s.reset_trackball()
    assert s.trackball_difference() == 0


def test_a_constrained_drag_turns_about_the_nearest_axis_only():
    doc = QuaternionDocument()
    s = ArcballSession(doc, 400, 400)
    # Near the vertical line through the centre: the circle of the x axis.
    _drag(s, [(205, 40), (190, 200), (230, 330)], constrained=True)
    axis, angle = Q.to_axis_angle(doc.orientation)
    assert np.allclose(np.abs(axis), [1, 0, 0], atol=1e-9) and angle > 1
    doc.update_settings(constraint_frame="object")
    axes = s.constraint_axes()
    np.testing.assert_allclose(axes, Q.to_matrix(doc.orientation).T)


def test_cancel_restores_the_start_and_undo_moves_the_trackball_along():
    doc = QuaternionDocument()
    s = ArcballSession(doc, 400, 400)
    s.press(200, 200)
    s.move(250, 260)
    s.cancel()
    np.testing.assert_array_equal(doc.orientation, [1, 0, 0, 0])
    assert len(doc.undo_stack) == 0
    doc.set_orientation(Q.from_axis_angle((1, 0, 0), 1.0))
    np.testing.assert_allclose(s.trackball, doc.orientation)


def test_evaluate_field_reads_vectors_and_complex_numbers():
    np.testing.assert_array_equal(evaluate_field("v", "V(1, 2, 3)"), [1, 2, 3])
    np.testing.assert_array_equal(
        evaluate_field("v", "rotate(R(120, 1,1,1), V(1, 2, 3))").round(12), [3, 1, 2]
    )
    np.testing.assert_array_equal(evaluate_field("z", "(2 + i) * (1 + i)"), [1, 3])
    np.testing.assert_allclose(evaluate_field("key0", "Q(2, 0, 0, 0)"), [1, 0, 0, 0])
