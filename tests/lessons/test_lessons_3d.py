"""The chapter-3 lessons' answers, recomputed without the notation: with scipy's Rotation and
PyGLM (the library the lecture names) as independent oracles, so a lesson cannot drift away
from the mathematics."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pyglm import glm
from scipy.spatial.transform import Rotation

from state.lessons import LANGUAGES, SHIPPED_LESSONS_DIR, check_step, load_lesson
from state.lessons.answers import check_answer

SEVEN = (
    "T(-1, -2, -3)^-1 Rx(-45deg)^-1 Rz(-54.7356103172deg)^-1 Rx(120deg) "
    "Rz(-54.7356103172deg) Rx(-45deg) T(-1, -2, -3)"
)
CUBE = np.array([(x, y, z) for z in (0, 1) for y in (0, 1) for x in (0, 1)], dtype=float)


def lesson(id_: str):
    return load_lesson(SHIPPED_LESSONS_DIR / f"{id_}.toml")


def step_with(id_: str, solution: str):
    for step in lesson(id_).exercises:
        if step.exercise.solution.replace(" ", "") == solution.replace(" ", ""):
            return step
    raise AssertionError(f"{id_} has no exercise with the solution {solution}")


def typed(id_: str, index: int):
    step = lesson(id_).step(index)
    assert step.exercise is not None and step.exercise.typed
    return step


def glm_matrix(m) -> np.ndarray:
    return np.array([[m[c][r] for c in range(4)] for r in range(4)])


def apply(m, pts):
    pts = np.atleast_2d(np.asarray(pts, dtype=float))
    return (np.hstack([pts, np.ones((len(pts), 1))]) @ np.asarray(m).T)[:, :3]


def rotation_about(angle_deg, axis, point):
    """4×4 of a rotation about an axis through a point, from scipy."""
    r = Rotation.from_rotvec(
        math.radians(angle_deg) * np.asarray(axis, float) / np.linalg.norm(axis)
    )
    m = np.eye(4)
    m[:3, :3] = r.as_matrix()
    p = np.asarray(point, dtype=float)
    m[:3, 3] = p - m[:3, :3] @ p
    return m


def test_translate_the_cube():
    step = step_with("homogeneous-3d", "T(2, -1, 1)")
    m = glm_matrix(glm.translate(glm.dmat4(1), glm.dvec3(2, -1, 1)))
    np.testing.assert_allclose(step.exercise.goal.points, apply(m, CUBE))
    assert check_step(step, "T(2, -1, 1)").solved


def test_a_point_and_a_vector():
    step = typed("homogeneous-3d", 3)
    m = glm_matrix(
        glm.translate(glm.dmat4(1), glm.dvec3(1, 2, 3)) * glm.scale(glm.dmat4(1), glm.dvec3(2))
    )
    p = m @ [1, 0, 0, 1]
    v = m @ [1, 0, 0, 0]
    np.testing.assert_allclose(step.exercise.answer.values, [p[:3], v[:3]])


def test_the_mirror_of_the_f():
    step = step_with("homogeneous-3d", "S(-1, 1, 1)")
    m = glm_matrix(glm.scale(glm.dmat4(1), glm.dvec3(-1, 1, 1)))
    np.testing.assert_allclose(step.exercise.goal.matrix, m)
    assert not check_step(step, "Ry(180deg)").solved  # a half turn is no mirror


def test_ry_90_takes_z_to_x_and_x_to_minus_z():
    step = typed("rotation-3d", 2)
    r = Rotation.from_euler("y", 90, degrees=True).as_matrix()
    np.testing.assert_allclose(
        step.exercise.answer.values, [r @ [0, 0, 1], r @ [1, 0, 0]], atol=1e-12
    )
    g = glm_matrix(glm.rotate(glm.dmat4(1), math.pi / 2, glm.dvec3(0, 1, 0)))
    np.testing.assert_allclose(g[:3, :3], r, atol=1e-12)


def test_the_slides_ry_is_ry_of_minus_alpha():
    step = step_with("rotation-3d", "M(0, 0, 1, 0, 0, 1, 0, 0, -1, 0, 0, 0)")
    a = math.radians(37.0)
    c, s = math.cos(a), math.sin(a)
    slide = np.array([[c, 0, -s], [0, 1, 0], [s, 0, c]])
    np.testing.assert_allclose(
        slide, Rotation.from_euler("y", -37, degrees=True).as_matrix(), atol=1e-12
    )
    oracle = glm_matrix(glm.rotate(glm.dmat4(1), math.pi / 2, glm.dvec3(0, 1, 0)))
    np.testing.assert_allclose(step.exercise.goal.matrix, oracle, atol=1e-12)
    assert check_step(step, "M(0, 0, 1, 0, 0, 1, 0, 0, -1, 0, 0, 0)").solved
    assert not check_step(step, "M(0, 0, -1, 0, 0, 1, 0, 0, 1, 0, 0, 0)").solved


def test_the_order_of_two_right_angles():
    step = step_with("rotation-3d", "Rx(90deg) Rz(90deg)")
    rx = Rotation.from_euler("x", 90, degrees=True)
    rz = Rotation.from_euler("z", 90, degrees=True)
    np.testing.assert_allclose((rx * rz).apply([1, 0, 0]), [0, 0, 1], atol=1e-12)  # Rx·Rz
    np.testing.assert_allclose((rz * rx).apply([1, 0, 0]), [0, 1, 0], atol=1e-12)  # Rz·Rx
    np.testing.assert_allclose(step.exercise.goal.points, [[0, 0, 1]])
    assert check_step(step, "Rz(90deg) Rx(90deg)").key == "wrong_order"


def test_the_airplane_nose_up():
    step = step_with("rotation-3d", "Ry(-90deg)")
    r = Rotation.from_euler("y", -90, degrees=True)
    np.testing.assert_allclose(r.apply([1, 0, 0]), [0, 0, 1], atol=1e-12)  # the nose up
    np.testing.assert_allclose(r.apply([0, 1, 0]), [0, 1, 0], atol=1e-12)  # wings level
    x, y, z, w = r.as_quat()  # scipy: scalar last
    np.testing.assert_allclose(step.exercise.goal.orientation, [w, x, y, z], atol=1e-12)
    assert check_step(step, "Ry(90deg)").key == "wrong_direction"
    result = check_step(step, "Rx(-90deg)")
    assert result.key == "wrong_axis" and "y axis" in result.message("en")
    assert "osy y" in result.message("cs")


def test_the_three_shears():
    top = step_with("shear-3d", "ShX(0, 1)")
    m = np.eye(4)
    m[0, 2] = 1  # x' = x + z
    np.testing.assert_allclose(top.exercise.goal.points, apply(m, CUBE))
    inv = step_with("shear-3d", "ShX(-1, -2)")
    shx = np.eye(4)
    shx[0, 1:3] = (1, 2)
    np.testing.assert_allclose(inv.exercise.goal.matrix, np.linalg.inv(shx))
    two = step_with("shear-3d", "ShX(-1, 0) ShY(-1, 0)")
    a, b = np.eye(4), np.eye(4)
    a[1, 0] = 1  # ShY(1, 0)
    b[0, 1] = 1  # ShX(1, 0)
    np.testing.assert_allclose(two.exercise.goal.matrix, np.linalg.inv(a @ b))
    assert check_step(two, "ShY(-1, 0) ShX(-1, 0)").key == "wrong_order"


def test_ninety_degrees_about_the_axis_parallel_to_y_through_1_0_1():
    step = step_with("rotation-about-axis", "T(1, 0, 1) Ry(90deg) T(-1, 0, -1)")
    m = rotation_about(90, (0, 1, 0), (1, 0, 1))
    np.testing.assert_allclose(apply(m, [2, 0, 1])[0], [1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(step.exercise.goal.points, apply(m, CUBE), atol=1e-12)
    g = (
        glm.translate(glm.dmat4(1), glm.dvec3(1, 0, 1))
        * glm.rotate(glm.dmat4(1), math.pi / 2, glm.dvec3(0, 1, 0))
        * glm.translate(glm.dmat4(1), glm.dvec3(-1, 0, -1))
    )
    np.testing.assert_allclose(glm_matrix(g), m, atol=1e-12)
    one_block = check_step(step, "R(90deg, 0, 1, 0, 1, 0, 1)")
    assert not one_block.solved and one_block.key == "forbidden_kind"
    assert check_step(step, "Ry(90deg)").key == "wrong_centre"
    assert "T(P)·R·T(−P)" in check_step(step, "Ry(90deg)").message("en")


@pytest.mark.parametrize("solution", ["R(120deg, 1, 1, 1, 1, 2, 3)", SEVEN])
def test_120_degrees_about_1_1_1_through_p(solution):
    step = step_with("rotation-about-axis", solution)
    m = rotation_about(120, (1, 1, 1), (1, 2, 3))
    sources = [p.at for p in step.state.points]
    assert sources == [(1, 2, 3), (2, 2, 3), (1, 2, 4)]
    np.testing.assert_allclose(apply(m, sources), [[1, 2, 3], [1, 3, 3], [2, 2, 3]], atol=1e-12)
    np.testing.assert_allclose(step.exercise.goal.points, apply(m, sources), atol=1e-12)
    assert check_step(step, solution).solved
    if solution.startswith("R("):
        assert check_step(step, "R(-120deg, 1, 1, 1, 1, 2, 3)").key == "wrong_direction"


def test_the_seven_factors_of_the_lesson_are_glms_rotation():
    step = step_with("rotation-about-axis", SEVEN)
    g = (
        glm.translate(glm.dmat4(1), glm.dvec3(1, 2, 3))
        * glm.rotate(glm.dmat4(1), math.radians(120), glm.dvec3(1, 1, 1))
        * glm.translate(glm.dmat4(1), glm.dvec3(-1, -2, -3))
    )
    np.testing.assert_allclose(step.exercise.solution_stack.matrix, glm_matrix(g), atol=1e-9)


def test_cos_alpha_and_cos_beta_of_1_2_2():
    step = typed("rotation-about-axis", 6)
    v = np.array([1.0, 2.0, 2.0])
    cos_a = v[1] / math.hypot(v[1], v[2])
    cos_b = v[0] / np.linalg.norm(v)
    np.testing.assert_allclose([c for (c,) in step.exercise.answer.values], [cos_a, cos_b])
    # The angles themselves: Rx(α) puts v in the XY plane, Rz(β) onto +x (scipy).
    alpha, beta = -math.acos(cos_a), -math.acos(cos_b)
    in_plane = Rotation.from_euler("x", alpha).apply(v)
    assert in_plane[2] == pytest.approx(0, abs=1e-12)
    np.testing.assert_allclose(
        Rotation.from_euler("z", beta).apply(in_plane), [3, 0, 0], atol=1e-12
    )
    for lang in LANGUAGES:
        assert "cos α = v_y/√(v_y² + v_z²)" in step.text(lang)
        assert "cos β = v_x/|v|" in step.text(lang)
        assert "směrový kosinus" in step.text(lang)  # the slide, quoted
    assert check_answer(step.exercise, "0.7071 0.3333").solved
    assert check_answer(step.exercise, "0,7071; 0,3333").solved


def test_the_normal_matrix_of_shx_1_0():
    step = step_with("normals-3d", "ShY(-1, 0)")
    m = np.eye(4)
    m[0, 1] = 1
    normal = np.linalg.inv(m).T
    np.testing.assert_allclose(step.exercise.goal.matrix, normal)
    n = normal[:3, :3] @ [1, 0, 0]
    np.testing.assert_allclose(n, [1, -1, 0])
    np.testing.assert_allclose(step.exercise.goal.vectors, [n])
    g = glm.transpose(glm.inverse(glm.dmat3(glm_mat3(m))))
    np.testing.assert_allclose(
        np.array([[g[c][r] for c in range(3)] for r in range(3)]), normal[:3, :3]
    )
    # The edges of the tilted face stay perpendicular to n′.
    for t in ([0, 1, 0], [0, 0, 1]):
        assert np.dot(m[:3, :3] @ t, n) == pytest.approx(0)
    # The view draws the cube under the stack, (M⁻¹)ᵀ, not under M: the texts say which
    # face n′ is perpendicular to, and that the drawn cube is not that one.
    solved = next(f for f in step.exercise.feedback if f.when == "solved")
    assert "M = ShX(1, 0) tilts" in solved.text("en") and "not by M" in solved.text("en")
    assert "(M⁻¹)ᵀ, ne M" in solved.text("cs")
    words = {lang: " ".join(step.text(lang).split()) for lang in LANGUAGES}
    assert "not the sheared one" in words["en"] and "ne tu zkosenou" in words["cs"]
    # The face M tilts, x = 1 sheared to (1 + y, y, z), has the edges (1, 1, 0) and (0, 0, 1).
    for edge in ([1, 1, 0], [0, 0, 1]):
        assert np.dot(edge, n) == pytest.approx(0)


def glm_mat3(m):
    return glm.dmat3(*[glm.dvec3(*m[:3, c]) for c in range(3)])


def test_the_normal_matrix_of_a_rotation_and_a_scale():
    step = step_with("normals-3d", "Rz(30deg) S(0.5, 1, 1)")
    r = np.eye(4)
    r[:3, :3] = Rotation.from_euler("z", 30, degrees=True).as_matrix()
    m = r @ np.diag([2.0, 1, 1, 1])
    np.testing.assert_allclose(step.exercise.goal.matrix, np.linalg.inv(m).T, atol=1e-12)


def test_m_n_and_the_right_normal_under_shz():
    step = typed("normals-3d", 4)
    m = np.eye(3)
    m[2, 0] = 1  # ShZ(1, 0): z' = x + z
    n = np.array([0.0, 0, 1])
    np.testing.assert_allclose(step.exercise.answer.values, [m @ n, np.linalg.inv(m).T @ n])


# ---- goals that do not give the answer away --------------------------------------------------


@pytest.mark.parametrize(
    "id_, solution, numbers",
    [
        # The matrix the student must find would be printed in the goal.
        ("rotation-3d", "M(0, 0, 1, 0, 0, 1, 0, 0, -1, 0, 0, 0)", "−1"),
        ("normals-3d", "ShY(-1, 0)", "<table"),
        ("normals-3d", "Rz(30deg) S(0.5, 1, 1)", "0.433"),
        ("shear-3d", "ShX(-1, -2)", "−2"),
        ("shear-3d", "ShX(-1, 0) ShY(-1, 0)", "<table"),
        # A quaternion, which chapter 3 has not taught.
        ("rotation-3d", "Ry(-90deg)", "0.707"),
    ],
)
def test_a_goal_is_said_without_the_numbers_that_are_the_answer(id_, solution, numbers):
    from widgets.workbench.lab import goal_html

    step = step_with(id_, solution)
    assert step.exercise.goal.text is not None
    for lang in LANGUAGES:
        html = goal_html(step, lang)
        assert step.exercise.goal.text(lang).split(" ")[0] in html
        assert numbers not in html and "<table" not in html and "q =" not in html
        assert "0,707" not in html and "0.707" not in html


def test_an_orientation_goal_without_words_names_where_the_axes_point():
    import dataclasses

    from widgets.workbench.lab import goal_html

    step = step_with("rotation-3d", "Ry(-90deg)")
    goal = dataclasses.replace(step.exercise.goal, text=None)
    bare = dataclasses.replace(step, exercise=dataclasses.replace(step.exercise, goal=goal))
    html = goal_html(bare, "en")
    # Ry(−90°): the nose +x goes up to +z, the wing +y stays (scipy as the oracle).
    r = Rotation.from_quat([0, -math.sqrt(0.5), 0, math.sqrt(0.5)])  # x, y, z, w
    np.testing.assert_allclose(r.apply([1, 0, 0]), [0, 0, 1], atol=1e-12)
    assert "x axis points along (0, 0, 1) and its y axis along (0, 1, 0)" in html
    assert "q =" not in html


def test_a_goal_text_needs_both_languages(tmp_path):
    from state.lessons import LessonError

    text = (SHIPPED_LESSONS_DIR / "rotation-3d.toml").read_text(encoding="utf-8")
    broken = text.replace(
        'cs = "zapište správnou matici Ry(90°) jako jeden blok M; vektor z = (0; 0; 1) musí '
        'ukazovat k +x a osa y se nemění"\n',
        "",
    )
    assert broken != text
    path = tmp_path / "rotation-3d.toml"
    path.write_text(broken, encoding="utf-8")
    with pytest.raises(LessonError) as err:
        load_lesson(path)
    assert "exercise.goal.text.cs" in str(err.value) and "missing Czech text" in str(err.value)


def test_the_slides_two_lines_on_alpha_and_beta_stay_two_lines():
    # Markdown joins the lines of one quote paragraph: "…(YZ) β …" ran together.
    from PySide6.QtGui import QTextDocument

    step = lesson("rotation-about-axis").step(6)
    for lang in LANGUAGES:
        doc = QTextDocument()
        doc.setMarkdown(step.text(lang))
        blocks = []
        block = doc.begin()
        while block.isValid():
            blocks.append(block.text())
            block = block.next()
        alpha = next(b for b in blocks if b.startswith("α ... "))
        assert "β" not in alpha
        assert any(b.startswith("β ... ") for b in blocks)
